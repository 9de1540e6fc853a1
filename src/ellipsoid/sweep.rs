//! Δ against φ, one curve per aspect ratio A, for each light (paper Figs. 15 and 17).

use super::drop::EllipsoidShape;
use super::rig::{EllipsoidRig, ForwardOptions};
use crate::error::{GlareError, Result};
use crate::plot::{palette, Figure, Series};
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

/// At most this many forward solutions per sweep.
pub const MAX_SWEEP_POINTS: usize = 2_000_000;

/// Computes Δ for every light over `aspects` × `rotations_deg` (rayon over the aspects).
pub fn sweep(
    rig: &EllipsoidRig,
    aspects: &[f64],
    rotations_deg: &[f64],
    vertical_half_axis_mm: Option<f64>,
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
    if aspects.len() * rotations_deg.len() > MAX_SWEEP_POINTS {
        return Err(GlareError::invalid(
            "sweep",
            aspects.len() * rotations_deg.len(),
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
    // rows[a][r][light]
    let rows: Vec<Vec<Vec<Option<f64>>>> = aspects
        .par_iter()
        .map(|&aspect| {
            rotations_deg
                .iter()
                .map(|&rotation_deg| {
                    let shape = EllipsoidShape {
                        aspect,
                        rotation_deg,
                        vertical_half_axis_mm,
                    };
                    let f = rig.forward(shape, &options)?;
                    Ok(names
                        .iter()
                        .map(|(n, _)| f.point(n).map(|g| g.delta_px))
                        .collect())
                })
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<Vec<_>>>()?;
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
