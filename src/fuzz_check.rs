//! What the fuzz targets (`fuzz/`, docs/FUZZING.md) do with arbitrary text: parse, validate and
//! plan a scene, study or sweep file. The regression tests (`tests/fuzz_regressions.rs`) call
//! the same functions on every input the fuzzer ever crashed, so `cargo test` replays them on
//! stable. Each returns Ok or an error; a panic, a hang or a non-finite plan is a bug.

use crate::error::{GlareError, Result};
use crate::scene::Scene;
use crate::study::sweep::{Sweep, SweepFile};
use crate::study::{plan, StudyFile};

/// Sweeps up to this many points are also planned (planning visits every point).
pub const PLAN_SWEEP_POINTS: usize = 512;

fn finite_plan(plan: &plan::Plan) -> Result<()> {
    match crate::report::first_non_finite(plan) {
        None if plan.estimated_total_s.is_finite() => Ok(()),
        path => Err(GlareError::invalid(
            "plan",
            path.unwrap_or_else(|| "estimated_total_s".into()),
            "finite numbers (a fuzz check)",
        )),
    }
}

/// A scene file: parse + validate, then plan.
pub fn scene(text: &str) -> Result<()> {
    let scene = Scene::from_toml(text, "fuzz")?;
    finite_plan(&plan::plan_scene(&scene)?)
}

/// A study file: parse + validate, and its w grid.
pub fn study(text: &str) -> Result<()> {
    let study = StudyFile::from_toml_str(text, "fuzz")?;
    study.w.grid()?;
    Ok(())
}

/// A sweep file over the built-in rig: parse, validate every value, expand the points, and
/// plan when there are at most [`PLAN_SWEEP_POINTS`].
pub fn sweep(text: &str) -> Result<()> {
    let file = SweepFile::from_toml_str(text, "fuzz")?;
    let sweep = Sweep::new(file, Scene::paper_rig())?;
    if sweep.points.len() <= PLAN_SWEEP_POINTS {
        finite_plan(&plan::plan_sweep(&sweep, None)?)?;
    }
    Ok(())
}

/// Draws values from fuzzer bytes (zeros once they run out; a zero byte keeps a value as it is).
struct Draw<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Draw<'_> {
    fn byte(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    /// A replacement for the number `v`: kept, raw bits (NaN, ∞, subnormals), scaled by a
    /// power of ten, negated, a special value, nudged, or nudged by a few ulps (edges).
    fn number(&mut self, v: f64) -> f64 {
        const SPECIAL: [f64; 16] = [
            0.0,
            -0.0,
            1e-300,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            90.0,
            180.0,
            -90.0,
            1e-9,
            1.0,
            89.999999,
            179.999999,
            1e-6,
            0.5,
        ];
        match self.byte() % 8 {
            0 => v,
            1 => {
                let bytes: [u8; 8] = std::array::from_fn(|_| self.byte());
                f64::from_bits(u64::from_le_bytes(bytes))
            }
            2 => v * 10f64.powi(i32::from(self.byte() % 25) - 12),
            3 => -v,
            4 => SPECIAL[usize::from(self.byte()) % SPECIAL.len()],
            5 => v + (f64::from(self.byte()) - 128.0) / 8.0,
            6 => v * (1.0 + (f64::from(self.byte()) - 128.0) * f64::EPSILON),
            _ => f64::from(self.byte()),
        }
    }

    fn value(&mut self, value: &mut toml::Value) {
        match value {
            toml::Value::Float(f) => *f = self.number(*f),
            toml::Value::Integer(i) => {
                if self.byte() % 4 == 3 {
                    *i = i64::from(self.byte() as i8) * 10i64.pow(u32::from(self.byte() % 7));
                }
            }
            toml::Value::Boolean(b) => *b ^= self.byte() % 4 == 3,
            toml::Value::String(s) => {
                const WORDS: [&str; 8] =
                    ["right", "left", "up", "air", "water", "glycerol", "", "x"];
                if self.byte() % 8 == 7 {
                    *s = WORDS[usize::from(self.byte()) % WORDS.len()].to_string();
                }
            }
            toml::Value::Array(items) => {
                match self.byte() % 16 {
                    14 => items.truncate(usize::from(self.byte()) % (items.len() + 1)),
                    15 if !items.is_empty() => {
                        let copy = items[usize::from(self.byte()) % items.len()].clone();
                        items.push(copy);
                    }
                    _ => {}
                }
                items.iter_mut().for_each(|v| self.value(v));
            }
            toml::Value::Table(table) => {
                let keys: Vec<String> = table.keys().cloned().collect();
                for key in keys {
                    // now and then a key is left out (optional fields, or a missing one)
                    if self.byte() % 32 == 31 {
                        table.remove(&key);
                    } else if let Some(v) = table.get_mut(&key) {
                        self.value(v);
                    }
                }
            }
            toml::Value::Datetime(_) => {}
        }
    }
}

/// A scene drawn from bytes: the paper rig with every number, flag, name and list length
/// replaced as the bytes say (NaN, ∞, extremes, edges, missing keys), so the input is always
/// well-formed TOML with the right keys and reaches validation and planning. A valid scene is
/// planned and its lights' GO glare points are placed on the (possibly sessile) drop.
pub fn scene_values(data: &[u8]) -> Result<()> {
    let text = Scene::paper_rig().to_toml();
    let mut value: toml::Value =
        toml::from_str(&text).map_err(|e| GlareError::invalid("paper rig", e, "TOML"))?;
    Draw { data, pos: 0 }.value(&mut value);
    let text = toml::to_string(&value).map_err(|e| GlareError::serialize("scene", e))?;
    let scene = Scene::from_toml(&text, "fuzz")?;
    finite_plan(&plan::plan_scene(&scene)?)?;
    let media = crate::scene::Media::resolve(
        &scene.droplet.medium,
        &scene.surrounding,
        &[scene.temperature_c],
    )?;
    let options = crate::study::scene::go_options(&scene)?;
    let cap = scene.droplet.cap()?;
    for light in &scene.lights {
        let m = media
            .relative_index(scene.temperature_c, light.peak_nm)?
            .m_relative
            .re;
        let placed = crate::rig::glare_points(m, &light.position(), cap.as_ref(), &options)?;
        if let Some(path) = crate::report::first_non_finite(&placed) {
            return Err(GlareError::invalid(
                "glare points",
                path,
                "finite numbers (a fuzz check)",
            ));
        }
    }
    Ok(())
}
