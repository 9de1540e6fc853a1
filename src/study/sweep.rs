//! Sweeps: one scene's light and drop swept over azimuth θ, elevation Φ, side, wavelength,
//! diameter, temperature and contact angle (lists or ranges, a TOML file), computed point by
//! point. Each point gives the glare points per order on the image plane (visibility, GO
//! intensity, on-drop/substrate status), how far it is from each rainbow, and — when images are
//! asked for — the wave-optics image peaks with their orders.
//!
//! [`SweepFile::from_toml_str`] parses; [`Sweep::new`] validates every value with the shared
//! validators of [`crate::scene::limits`] and resolves the media once for every temperature;
//! [`Sweep::compute_point`] computes one point (pure: identical inputs give identical records).
//! [`crate::report::sweep`] runs a sweep into a directory (resume, shards, merge).

use super::scene::{go_options, wave_study};
use super::{run_study_cached, CoefficientCache, PanelPeak};
use crate::error::{GlareError, Result};
use crate::geometry::Side;
use crate::go::{self, GoOptions};
use crate::rig::{self, DropStatus};
use crate::scene::{limits, Media, Scene};
use crate::units::size_parameter;
use serde::{Deserialize, Serialize};

/// Most points one sweep may hold.
pub const MAX_SWEEP_POINTS: usize = 1_000_000;

/// Values of one swept quantity: a list, or a range `{ start, stop, step }` (stop included).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Values {
    List(Vec<f64>),
    Range { start: f64, stop: f64, step: f64 },
}

impl Values {
    /// The values, checked finite and non-empty (`field` names them in errors).
    pub fn expand(&self, field: &str) -> Result<Vec<f64>> {
        let v = match self {
            Values::List(v) => v.clone(),
            Values::Range { start, stop, step } => {
                limits::grid(field, *start, *stop, *step, MAX_SWEEP_POINTS)?
            }
        };
        if v.is_empty() {
            return Err(GlareError::invalid(field, "[]", "at least one value"));
        }
        for (i, x) in v.iter().enumerate() {
            crate::error::require_finite(&format!("{field}[{i}]"), *x)?;
        }
        Ok(v)
    }
}

/// The swept quantities; an absent one keeps the scene's value.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepAxes {
    pub azimuth_deg: Option<Values>,
    pub elevation_deg: Option<Values>,
    pub side: Option<Vec<Side>>,
    pub wavelength_nm: Option<Values>,
    pub diameter_mm: Option<Values>,
    pub temperature_c: Option<Values>,
    pub contact_angle_deg: Option<Values>,
}

/// What each point records beyond its GO glare points.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepOutputs {
    #[serde(default = "yes")]
    pub glare_points: bool,
    /// Wave-optics image (Mie + Debye orders through the lens) at the point's Θ.
    #[serde(default)]
    pub images: bool,
}

fn yes() -> bool {
    true
}

fn default_scene() -> String {
    "default".into()
}

/// A sweep file.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    pub name: String,
    /// `default` (the built-in paper rig) or a scene file, relative to the sweep file.
    #[serde(default = "default_scene")]
    pub scene: String,
    /// Name of the scene light that is swept (default: its first light).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub light: Option<String>,
    pub sweep: SweepAxes,
    pub outputs: SweepOutputs,
}

impl SweepFile {
    /// Parses a sweep file; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<SweepFile> {
        toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].lines().count().max(1))
                .unwrap_or(0);
            GlareError::Parse {
                path: origin.to_string(),
                line,
                message: e.message().to_string(),
            }
        })
    }

    /// Whether TOML text is a sweep file (it has a `[sweep]` table) rather than a scene.
    pub fn looks_like_sweep(text: &str) -> bool {
        toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("sweep"))
    }
}

/// One point's swept values.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct SweepPoint {
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    pub side: Side,
    pub wavelength_nm: f64,
    pub diameter_mm: f64,
    pub temperature_c: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_angle_deg: Option<f64>,
}

/// A glare point of one point.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct PointGlare {
    pub p: u32,
    pub q: i32,
    pub w: f64,
    /// Image-plane position (u, v), drop radii.
    pub uv: [f64; 2],
    /// GO's relative intensity (over the brightest point); `None` where divergent.
    pub relative_intensity: Option<f64>,
    /// Unpolarized GO intensity (ε² D, mean of ∥ and ⊥).
    pub intensity: Option<f64>,
    pub visible: bool,
    pub status: DropStatus,
}

/// Distance of a point's Θ from the rainbow of order p.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RainbowDistance {
    pub p: u32,
    pub rainbow_deg: f64,
    /// Θ − θ_rainbow, degrees (> 0: on the bright side for m > 1 primary/secondary conventions
    /// aside — the sign says which side).
    pub distance_deg: f64,
}

/// Wave-optics image peaks at a point's Θ.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct PointImage {
    pub peaks: Vec<ImagePeak>,
    /// Orders whose own image reaches the visibility threshold.
    pub visible_orders: Vec<usize>,
    pub mie_terms: usize,
    pub quadrature_points: usize,
    pub relative_error_estimate: f64,
}

/// A peak of the total image and the order dominating it.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ImagePeak {
    pub w: f64,
    pub relative: f64,
    pub p: Option<usize>,
}

impl From<&PanelPeak> for ImagePeak {
    fn from(p: &PanelPeak) -> Self {
        ImagePeak {
            w: p.w,
            relative: p.relative,
            p: p.p,
        }
    }
}

/// Everything computed at one point (one line of `points.jsonl`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct PointRecord {
    pub index: usize,
    pub point: SweepPoint,
    pub scattering_angle_deg: f64,
    pub x: f64,
    pub m_relative: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub glare_points: Option<Vec<PointGlare>>,
    pub visible_orders: Vec<u32>,
    pub rainbows: Vec<RainbowDistance>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub image: Option<PointImage>,
    pub elapsed_s: f64,
}

/// A validated sweep over a scene.
#[derive(Debug)]
pub struct Sweep {
    pub file: SweepFile,
    pub scene: Scene,
    /// Index of the swept light in `scene.lights`.
    pub light: usize,
    pub points: Vec<SweepPoint>,
    media: Media,
    options: GoOptions,
}

fn axis(v: &Option<Values>, field: &str, base: f64) -> Result<Vec<f64>> {
    v.as_ref()
        .map_or(Ok(vec![base]), |v| v.expand(&format!("sweep.{field}")))
}

impl Sweep {
    /// The sweep file at `path` with its scene: `default` (the paper rig) or a scene file named
    /// relative to the sweep file.
    pub fn load(path: &std::path::Path) -> Result<Sweep> {
        let text = crate::scene::read_text(path, "sweep file")?;
        let file = SweepFile::from_toml_str(&text, &path.display().to_string())?;
        let scene = if file.scene == "default" {
            Scene::paper_rig()
        } else {
            let dir = path.parent().unwrap_or(std::path::Path::new("."));
            Scene::load(Some(&dir.join(&file.scene)))?
        };
        Sweep::new(file, scene)
    }

    /// Validates `file` over `scene` (the scene its `scene` key names) and lists its points:
    /// wavelength, diameter, temperature, contact angle, side, elevation, azimuth (fastest).
    pub fn new(file: SweepFile, scene: Scene) -> Result<Sweep> {
        scene.validate()?;
        let light = match &file.light {
            None => 0,
            Some(name) => scene
                .lights
                .iter()
                .position(|l| &l.name == name)
                .ok_or_else(|| {
                    GlareError::invalid("light", name, "the name of one of the scene's lights")
                })?,
        };
        let base = &scene.lights[light];
        let s = &file.sweep;
        let az = axis(&s.azimuth_deg, "azimuth_deg", base.azimuth_deg)?;
        let el = axis(&s.elevation_deg, "elevation_deg", base.elevation_deg)?;
        let sides = s.side.clone().unwrap_or_else(|| vec![base.side]);
        if sides.is_empty() {
            return Err(GlareError::invalid("sweep.side", "[]", "left and/or right"));
        }
        let wl = axis(&s.wavelength_nm, "wavelength_nm", base.peak_nm)?;
        let d = axis(&s.diameter_mm, "diameter_mm", scene.droplet.diameter_mm)?;
        let t = axis(&s.temperature_c, "temperature_c", scene.temperature_c)?;
        let gamma: Vec<Option<f64>> = match &s.contact_angle_deg {
            None => vec![scene.droplet.contact_angle_deg],
            Some(v) => v
                .expand("sweep.contact_angle_deg")?
                .into_iter()
                .map(Some)
                .collect(),
        };
        // the shared validators, once per value
        for (i, v) in az.iter().enumerate() {
            limits::azimuth_deg(&format!("sweep.azimuth_deg[{i}]"), *v)?;
        }
        for (i, v) in el.iter().enumerate() {
            limits::elevation_deg(&format!("sweep.elevation_deg[{i}]"), *v)?;
        }
        for (i, v) in wl.iter().enumerate() {
            limits::wavelength_nm(&format!("sweep.wavelength_nm[{i}]"), *v)?;
        }
        for (i, v) in d.iter().enumerate() {
            limits::diameter_mm(&format!("sweep.diameter_mm[{i}]"), *v)?;
        }
        for (i, v) in t.iter().enumerate() {
            limits::temperature_c(&format!("sweep.temperature_c[{i}]"), *v)?;
        }
        for (i, g) in gamma.iter().enumerate() {
            if let Some(g) = g {
                limits::contact_angle_deg(&format!("sweep.contact_angle_deg[{i}]"), *g)?;
            }
        }
        let total = [
            az.len(),
            el.len(),
            sides.len(),
            wl.len(),
            d.len(),
            t.len(),
            gamma.len(),
        ]
        .iter()
        .try_fold(1usize, |a, n| a.checked_mul(*n))
        .filter(|n| *n <= MAX_SWEEP_POINTS)
        .ok_or_else(|| {
            GlareError::invalid(
                "sweep",
                "too many points",
                format!("at most {MAX_SWEEP_POINTS} points (the product of the axes)"),
            )
        })?;
        let mut points = Vec::with_capacity(total);
        for &wavelength_nm in &wl {
            for &diameter_mm in &d {
                for &temperature_c in &t {
                    for &contact_angle_deg in &gamma {
                        for &side in &sides {
                            for &elevation_deg in &el {
                                for &azimuth_deg in &az {
                                    points.push(SweepPoint {
                                        azimuth_deg,
                                        elevation_deg,
                                        side,
                                        wavelength_nm,
                                        diameter_mm,
                                        temperature_c,
                                        contact_angle_deg,
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
        // media resolved once for every temperature; every (λ, T) checked against its models
        let media = Media::resolve(&scene.droplet.medium, &scene.surrounding, &t)?;
        for &temp in &t {
            for &lambda in &wl {
                media.relative_index(temp, lambda)?;
            }
        }
        let options = go_options(&scene)?;
        Ok(Sweep {
            file,
            scene,
            light,
            points,
            media,
            options,
        })
    }

    /// The scene of point `index`: the swept light alone, with the point's values.
    pub fn point_scene(&self, index: usize) -> Result<Scene> {
        let pt = self.points.get(index).ok_or_else(|| {
            GlareError::invalid("index", index, format!("0..{}", self.points.len()))
        })?;
        let mut scene = self.scene.clone();
        let mut light = scene.lights[self.light].clone();
        light.azimuth_deg = pt.azimuth_deg;
        light.elevation_deg = pt.elevation_deg;
        light.side = pt.side;
        light.peak_nm = pt.wavelength_nm;
        scene.lights = vec![light];
        scene.droplet.diameter_mm = pt.diameter_mm;
        scene.temperature_c = pt.temperature_c;
        scene.droplet.contact_angle_deg = pt.contact_angle_deg;
        if let (Some(r), Some(g)) = (
            scene.droplet.receding_contact_angle_deg,
            pt.contact_angle_deg,
        ) {
            scene.droplet.receding_contact_angle_deg = Some(r.min(g));
        }
        Ok(scene)
    }

    /// Size parameter x and real relative index m of point `index`.
    pub fn size(&self, index: usize) -> Result<(f64, f64)> {
        let pt = self.points.get(index).ok_or_else(|| {
            GlareError::invalid("index", index, format!("0..{}", self.points.len()))
        })?;
        let rel = self
            .media
            .relative_index(pt.temperature_c, pt.wavelength_nm)?;
        let x = size_parameter(pt.diameter_mm, pt.wavelength_nm, rel.n_surrounding.re)?;
        Ok((x, rel.m_relative.re))
    }

    /// Computes point `index`, the Mie coefficients taken from `cache`.
    pub fn compute_point(&self, index: usize, cache: &CoefficientCache) -> Result<PointRecord> {
        let start = std::time::Instant::now();
        let scene = self.point_scene(index)?;
        let pt = self.points[index];
        let light = &scene.lights[0];
        let rel = self
            .media
            .relative_index(pt.temperature_c, pt.wavelength_nm)?;
        let m = rel.m_relative.re;
        let x = size_parameter(pt.diameter_mm, pt.wavelength_nm, rel.n_surrounding.re)?;
        let cap = scene.droplet.cap()?;
        let rig = rig::glare_points(m, &light.position(), cap.as_ref(), &self.options)?;
        let theta_s = rig.scattering_angle_deg;
        let glare: Vec<PointGlare> = rig
            .glare_points
            .iter()
            .map(|g| PointGlare {
                p: g.go.p,
                q: g.go.q,
                w: g.go.w,
                uv: g.uv,
                relative_intensity: g.go.relative_intensity,
                intensity: g
                    .go
                    .intensity_par
                    .zip(g.go.intensity_perp)
                    .map(|(a, b)| 0.5 * (a + b)),
                visible: g.go.visible,
                status: g.status,
            })
            .collect();
        let rainbows = go::rainbows(m, self.options.pmax)?
            .into_iter()
            .map(|r| RainbowDistance {
                p: r.p,
                rainbow_deg: r.theta_deg,
                distance_deg: theta_s - r.theta_deg,
            })
            .collect();
        let image = if self.file.outputs.images {
            let spec = wave_study(&scene, light, None);
            let study = run_study_cached(&spec, &self.media, cache)?;
            let panel = &study.panels[0];
            Some(PointImage {
                peaks: panel.peaks.iter().map(ImagePeak::from).collect(),
                visible_orders: panel
                    .orders
                    .iter()
                    .filter(|o| o.visible)
                    .map(|o| o.p)
                    .collect(),
                mie_terms: study.mie_terms,
                quadrature_points: panel.quadrature_points,
                relative_error_estimate: panel.relative_error_estimate,
            })
        } else {
            None
        };
        Ok(PointRecord {
            index,
            point: pt,
            scattering_angle_deg: theta_s,
            x,
            m_relative: m,
            visible_orders: rig.visible_orders(),
            glare_points: self.file.outputs.glare_points.then_some(glare),
            rainbows,
            image,
            elapsed_s: start.elapsed().as_secs_f64(),
        })
    }
}
