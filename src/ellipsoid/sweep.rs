//! Δ against φ, one curve per aspect ratio A, for each light (paper Figs. 15 and 17).

use super::drop::EllipsoidShape;
use super::rig::{EllipsoidRig, ForwardOptions};
use crate::error::{GlareError, Result};
use crate::plot::{palette, Figure, Series};
use crate::progress::CostEstimate;
use crate::progress::{Progress, Silent};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Δ(φ) of one light at one aspect ratio; `None` where the light has no glare point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepCurve {
    pub aspect: f64,
    pub delta_px: Vec<Option<f64>>,
}

/// All curves of one light.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepLight {
    pub name: String,
    /// Debye order of its glare point (0 lateral, 1 backlight).
    pub order: u32,
    pub curves: Vec<SweepCurve>,
    /// max |Δ| over the sweep (the normalisation of paper Fig. 15), pixels.
    pub max_abs_delta_px: f64,
    /// Sweep points without a glare point of this light.
    pub missing: usize,
}

/// A sweep over A × φ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepResult {
    pub aspects: Vec<f64>,
    pub rotations_deg: Vec<f64>,
    pub vertical_half_axis_mm: Option<f64>,
    pub lights: Vec<SweepLight>,
    pub model: String,
}

impl SweepResult {
    /// The text of `glare ellipsoid sweep`: per light its order, max |Δ| and missing points.
    pub fn table(&self) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        for light in &self.lights {
            let _ = writeln!(
                out,
                "{:<8} p = {}: max |Δ| = {:.3} px over {} A × {} φ ({} without a glare point)",
                light.name,
                light.order,
                light.max_abs_delta_px,
                self.aspects.len(),
                self.rotations_deg.len(),
                light.missing
            );
        }
        out
    }
}

/// Writes the sweep's plot (PNG or SVG by the extension), one panel per light
/// ([`sweep_figures`]), through a temporary and a rename.
pub fn write_sweep_plot(
    path: &std::path::Path,
    result: &SweepResult,
    normalised: bool,
    lights: &[String],
) -> Result<()> {
    let format = crate::plot::format_from_path(path)?;
    let figures = sweep_figures(result, normalised, lights)?;
    let size = (1400, 520 * figures.len() as u32);
    let bytes = crate::plot::render_grid(&figures, 1, size, format)?;
    crate::report::write_atomic(path, &bytes)
}

/// Writes the sweep's JSON (`--data`) through a temporary and a rename; refuses a non-finite
/// value (serde_json would write it as null). Keys in the struct's order, as before.
pub fn write_sweep_data(path: &std::path::Path, result: &SweepResult) -> Result<()> {
    crate::report::require_finite(result, "ellipsoid sweep data")?;
    let mut bytes = serde_json::to_vec_pretty(result)
        .map_err(|e| GlareError::serialize("ellipsoid sweep data", e))?;
    bytes.push(b'\n');
    crate::report::write_atomic(path, &bytes)
}

/// At most this many forward solutions per sweep.
pub const MAX_SWEEP_POINTS: usize = 2_000_000;

/// CPU seconds of one lean sweep point (8-point contour, no uniqueness check) before its lateral
/// lights: the contour and the backlight's p = 1 transmission (counted even without a
/// backlight, an upper bound). Measured with `glare ellipsoid sweep --aspect 1:1.4:0.0005`
/// (801 A × 181 φ, the section 4.2 rig, release build) as user time over points on an Intel
/// Xeon @ 2.00GHz, 2 cores, AVX-512: 8.0 µs with one lateral light, 9.2 µs with two (three
/// runs each, ±2 %). The cost grows with A: 12.5 µs at A = 1.5…2.4, 10.4 µs at 2.6…3 (three
/// lights), so wider sweeps run up to ~1.4× the estimate. Wall time of the 145 k points was
/// 1.3–1.6 s at a load average of 4 (other jobs held a core), 0.67 s by this estimate.
pub const SWEEP_POINT_BASE_S: f64 = 6.8e-6;
/// CPU seconds of one lateral light's p = 0 reflection at one sweep point (same measurement).
pub const SWEEP_POINT_LIGHT_S: f64 = 1.2e-6;
/// CPU seconds of one forward solution with the uniqueness check (the study's views, 120-point
/// contour): criterion `ellipsoid/forward (uniqueness checked, 360-point contour)` on the same
/// CPU, 62 µs, an upper bound.
pub const CHECKED_FORWARD_S: f64 = 6.2e-5;

/// What a sweep or study will compute and its estimated wall time, before running it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepEstimate {
    pub aspects: usize,
    pub rotations: usize,
    /// Lateral lights (p = 0) plus the backlight (p = 1).
    pub lights: usize,
    /// Forward solutions with the uniqueness check (the study's views), besides the sweep.
    pub checked_forwards: usize,
    /// Rayon threads the estimate divides the work over.
    pub threads: usize,
    pub estimated_s: f64,
    /// How the estimate is made (the per-point constants and their CPU).
    pub model: String,
}

impl SweepEstimate {
    /// The estimate for `aspects` × `rotations` lean points on `rig`, plus `checked_forwards`.
    pub fn new(
        rig: &EllipsoidRig,
        aspects: usize,
        rotations: usize,
        checked_forwards: usize,
    ) -> SweepEstimate {
        let threads = rayon::current_num_threads().max(1);
        let lateral = rig.lights.len();
        let point_s = SWEEP_POINT_BASE_S + lateral as f64 * SWEEP_POINT_LIGHT_S;
        let points = (aspects * rotations) as f64;
        // the points run in parallel; the checked views run one after another
        let estimated_s =
            points * point_s / threads as f64 + checked_forwards as f64 * CHECKED_FORWARD_S;
        SweepEstimate {
            aspects,
            rotations,
            lights: lateral + usize::from(rig.backlight.is_some()),
            checked_forwards,
            threads,
            estimated_s,
            model: format!(
                "{point_s:.1e} CPU s per (A, φ) point ({SWEEP_POINT_BASE_S:.1e} s + \
                 {SWEEP_POINT_LIGHT_S:.1e} s per lateral light) over {threads} threads, \
                 {CHECKED_FORWARD_S:.1e} s per checked view; measured on an Intel Xeon @ \
                 2.00GHz, 2 cores, AVX-512"
            ),
        }
    }

    /// The estimate as every command's budget check takes it, with the cheaper choices.
    pub fn cost(&self) -> CostEstimate {
        CostEstimate {
            estimated_s: self.estimated_s,
            basis: format!(
                "{} A × {} φ points, {} lights, {} checked views over {} threads; cost ∝ \
                 aspects × rotations",
                self.aspects, self.rotations, self.lights, self.checked_forwards, self.threads
            ),
            cheaper: vec![
                "fewer aspects (a coarser --aspect / aspects step)".into(),
                "fewer rotations (a coarser --rotation / rotations_deg step)".into(),
                "fewer lights (a scene with fewer [[lights]])".into(),
            ],
        }
    }

    /// Refuses an estimate above `max_seconds`, naming the cheaper choices.
    pub fn check_budget(&self, max_seconds: f64) -> Result<()> {
        self.cost().check_budget(max_seconds)
    }
}

/// Sweep points per progress report (and per rayon task).
const CHUNK_POINTS: usize = 64;

/// Computes Δ for every light over `aspects` × `rotations_deg` (rayon over the points).
pub fn sweep(
    rig: &EllipsoidRig,
    aspects: &[f64],
    rotations_deg: &[f64],
    vertical_half_axis_mm: Option<f64>,
) -> Result<SweepResult> {
    sweep_tracked(rig, aspects, rotations_deg, vertical_half_axis_mm, &Silent)
}

/// [`sweep`], counting the (A, φ) points in `progress` (the total is announced first).
pub fn sweep_tracked(
    rig: &EllipsoidRig,
    aspects: &[f64],
    rotations_deg: &[f64],
    vertical_half_axis_mm: Option<f64>,
    progress: &dyn Progress,
) -> Result<SweepResult> {
    if aspects.is_empty() || rotations_deg.is_empty() {
        return Err(GlareError::invalid(
            "sweep",
            format!(
                "{} aspects × {} rotations",
                aspects.len(),
                rotations_deg.len()
            ),
            "at least one aspect ratio and one rotation",
        ));
    }
    let total = aspects.len().saturating_mul(rotations_deg.len());
    if total > MAX_SWEEP_POINTS {
        return Err(GlareError::invalid(
            "sweep",
            total,
            format!("at most {MAX_SWEEP_POINTS} (A, φ) points"),
        ));
    }
    let options = ForwardOptions {
        contour_points: 8,
        check_uniqueness: false,
    };
    let mut names: Vec<(String, u32)> = rig.lights.iter().map(|l| (l.name.clone(), 0)).collect();
    if let Some(b) = &rig.backlight {
        names.push((b.name.clone(), 1));
    }
    progress.add_work(total as u64);
    let nr = rotations_deg.len();
    // point i is (aspects[i / nr], rotations_deg[i % nr]); each is independent, so the result
    // does not depend on how rayon splits them
    let chunks: Vec<Vec<Vec<Option<f64>>>> = (0..total.div_ceil(CHUNK_POINTS))
        .into_par_iter()
        .map(|c| {
            let points = (c * CHUNK_POINTS..((c + 1) * CHUNK_POINTS).min(total))
                .map(|i| {
                    let shape = EllipsoidShape {
                        aspect: aspects[i / nr],
                        rotation_deg: rotations_deg[i % nr],
                        vertical_half_axis_mm,
                    };
                    let f = rig.forward(shape, &options)?;
                    Ok(names
                        .iter()
                        .map(|(n, _)| f.point(n).map(|g| g.delta_px))
                        .collect())
                })
                .collect::<Result<Vec<_>>>()?;
            progress.work_done(points.len() as u64);
            Ok(points)
        })
        .collect::<Result<Vec<_>>>()?;
    let flat: Vec<Vec<Option<f64>>> = chunks.into_iter().flatten().collect();
    // rows[a][r][light]
    let rows: Vec<&[Vec<Option<f64>>]> = flat.chunks(nr).collect();
    let lights = names
        .iter()
        .enumerate()
        .map(|(k, (name, order))| {
            let curves: Vec<SweepCurve> = aspects
                .iter()
                .zip(&rows)
                .map(|(&aspect, row)| SweepCurve {
                    aspect,
                    delta_px: row.iter().map(|v| v[k]).collect(),
                })
                .collect();
            let values = curves.iter().flat_map(|c| c.delta_px.iter().flatten());
            let max_abs = values.clone().fold(0.0f64, |m, v| m.max(v.abs()));
            let missing = curves
                .iter()
                .map(|c| c.delta_px.iter().filter(|v| v.is_none()).count())
                .sum();
            SweepLight {
                name: name.clone(),
                order: *order,
                curves,
                max_abs_delta_px: max_abs,
                missing,
            }
        })
        .collect();
    Ok(SweepResult {
        aspects: aspects.to_vec(),
        rotations_deg: rotations_deg.to_vec(),
        vertical_half_axis_mm,
        lights,
        model: rig.model(),
    })
}

/// The plot panels of a sweep: one per light (those named in `only`, or all), Δ in pixels
/// (paper Fig. 17) or divided by each light's max |Δ| (`normalised`, paper Fig. 15).
pub fn sweep_figures(
    result: &SweepResult,
    normalised: bool,
    only: &[String],
) -> Result<Vec<Figure>> {
    for name in only {
        if !result.lights.iter().any(|l| &l.name == name) {
            let names: Vec<&str> = result.lights.iter().map(|l| l.name.as_str()).collect();
            return Err(GlareError::invalid(
                "lights",
                name,
                format!("a light of the scene ({})", names.join(", ")),
            ));
        }
    }
    let mut figures = Vec::new();
    for (k, light) in result.lights.iter().enumerate() {
        if !only.is_empty() && !only.contains(&light.name) {
            continue;
        }
        let scale = if normalised && light.max_abs_delta_px > 0.0 {
            1.0 / light.max_abs_delta_px
        } else {
            1.0
        };
        let label = (b'a' + (k % 26) as u8) as char;
        let what = if light.order == 0 {
            "p = 0 glare point"
        } else {
            "p = 1 glare point (GO through the ellipsoid)"
        };
        let mut fig = Figure::new(
            format!(
                "({label}) {}: {what}, relative to the contour's symmetry axis",
                light.name
            ),
            "rotation φ (degrees)",
            if normalised {
                format!("Δ / max|Δ| (max |Δ| = {:.2} px)", light.max_abs_delta_px)
            } else {
                "Δ (pixels)".to_string()
            },
        );
        if let (Some(first), Some(last)) =
            (result.rotations_deg.first(), result.rotations_deg.last())
        {
            if last > first {
                fig.x_range = Some((*first, *last));
            }
        }
        for (i, curve) in light.curves.iter().enumerate() {
            // A missing glare point is a NaN, which the plot draws as a gap.
            let points = result
                .rotations_deg
                .iter()
                .zip(&curve.delta_px)
                .map(|(phi, d)| (*phi, d.map_or(f64::NAN, |d| d * scale)))
                .collect();
            fig.series.push(Series::line(
                format!("A = {:.2}", curve.aspect),
                points,
                palette(i),
            ));
        }
        figures.push(fig);
    }
    Ok(figures)
}
