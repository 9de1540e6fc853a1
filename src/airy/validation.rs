//! Airy theory measured against the Debye term of the same order (the exact |S_p|² of that
//! order): errors per polarization as a function of x and of the distance z from the bow.
//! This is the measurement the error model of error.rs was fitted to (tests/airy.rs repeats
//! it at x = 1e4 and 5e4; `glare convergence models` at 1e3, 1e4, 1e5).

use super::function::{ai_prime_zero, ai_zero};
use super::rainbow::AiryRainbow;
use crate::debye::{amplitudes, Component, DebyeCoefficients};
use crate::error::{GlareError, Result};
use num_complex::Complex64;
use std::time::Instant;

/// Half-widths Z of the windows |z| ≤ Z over which [`PolarizationErrors::max_error_within`]
/// is taken.
pub const Z_WINDOWS: [f64; 5] = [1.0, 2.0, 4.0, 8.0, 16.0];

/// Errors of one polarization.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PolarizationErrors {
    /// Primary maximum of the Debye term (refined on the grid), degrees, and its |S|².
    pub debye_peak_deg: f64,
    pub debye_peak_intensity: f64,
    /// Primary maximum of the Airy |S|² on the same grid, degrees, and its |S|².
    pub airy_peak_deg: f64,
    pub airy_peak_intensity: f64,
    /// (airy − debye) peak intensity / debye peak intensity.
    pub peak_intensity_error: f64,
    /// airy − debye peak angle, degrees, and as a fraction of the bow width (a'_1 − a_1)/K.
    pub peak_shift_error_deg: f64,
    pub peak_shift_error_over_width: f64,
    /// For each Z of [`Z_WINDOWS`]: max over |z| ≤ Z of |I_airy − I_debye| / I_debye,peak.
    pub max_error_within: Vec<(f64, f64)>,
    /// The same for the error estimate of error.rs (its max over the window), for comparison.
    pub max_estimate_within: Vec<(f64, f64)>,
    /// Pointwise: z, |I_airy − I_debye|/I_peak, the estimate.
    pub pointwise: Vec<(f64, f64, f64)>,
    /// The corrected Airy form (rainbow.rs, to x^{−2/3}): its max error within each window.
    pub corrected_max_error_within: Vec<(f64, f64)>,
}

/// Airy against Debye order p over a window of z.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DebyeComparison {
    pub p: u32,
    pub m: f64,
    pub x: f64,
    pub rainbow_deg: f64,
    pub width_deg: f64,
    pub airy_shift_deg: f64,
    pub parallel: PolarizationErrors,
    pub perpendicular: PolarizationErrors,
    /// Run time of the Debye term (coefficients + amplitudes) and of Airy at the same angles.
    pub debye_seconds: f64,
    pub airy_seconds: f64,
    pub angles: usize,
    pub debye_terms: usize,
}

/// Compares Airy with the Debye term of order p at `points` angles spanning z ∈ [z_lo, z_hi]
/// (z < 0 the lit side). Needs the Debye coefficients: O(x) terms, O(x · points) work.
pub fn compare_with_debye(
    p: u32,
    m: f64,
    x: f64,
    (z_lo, z_hi): (f64, f64),
    points: usize,
) -> Result<DebyeComparison> {
    let airy = AiryRainbow::new(p, m, x)?;
    if !(z_lo.is_finite() && z_hi.is_finite() && z_lo < -1.5 && z_hi > z_lo) {
        return Err(GlareError::invalid(
            "z range",
            format!("{z_lo}..{z_hi}"),
            "z_lo < −1.5 < z_hi (the window must hold the primary maximum at z = −1.02)",
        ));
    }
    if !(10..=200_000).contains(&points) {
        return Err(GlareError::invalid(
            "points",
            points,
            "10 ≤ points ≤ 200000",
        ));
    }
    let zs: Vec<f64> = (0..points)
        .map(|i| z_lo + (z_hi - z_lo) * i as f64 / (points - 1) as f64)
        .collect();
    let thetas: Vec<f64> = zs.iter().map(|&z| airy.theta_at_z(z)).collect();
    if let Some(&bad) = thetas.iter().find(|t| !(**t > 0.0 && **t < 180.0)) {
        return Err(GlareError::invalid(
            "z range",
            format!("{z_lo}..{z_hi}"),
            format!("a window inside 0…180° (it reaches θ = {bad:.3}°)"),
        ));
    }
    let start = Instant::now();
    let coefficients = DebyeCoefficients::new(x, Complex64::new(m, 0.0))?;
    let debye = amplitudes(&coefficients, &[Component::Order(p as usize)], &thetas)?;
    let debye_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let airy_values = thetas
        .iter()
        .map(|&t| airy.amplitude(t))
        .collect::<Result<Vec<_>>>()?;
    let airy_seconds = start.elapsed().as_secs_f64();
    let estimates = thetas
        .iter()
        .map(|&t| airy.error_estimate(t))
        .collect::<Result<Vec<_>>>()?;
    let width = (ai_prime_zero(1)? - ai_zero(1)?) / airy.scale_per_rad;
    let width_deg = width.to_degrees();
    let pol = |debye_s: &[Complex64],
               airy_s: &dyn Fn(usize) -> f64,
               corrected_s: &dyn Fn(usize) -> f64,
               est: &dyn Fn(usize) -> f64| {
        let i_ref: Vec<f64> = debye_s.iter().map(|s| s.norm_sqr()).collect();
        let i_airy: Vec<f64> = (0..points).map(airy_s).collect();
        let lit = |z: f64| (-3.0..=0.0).contains(&z);
        let (ref_idx, ref_peak) = peak(&zs, &thetas, &i_ref, lit);
        let (airy_idx, airy_peak) = peak(&zs, &thetas, &i_airy, lit);
        let i_peak = ref_peak.1;
        let pointwise: Vec<(f64, f64, f64)> = (0..points)
            .map(|j| (zs[j], (i_airy[j] - i_ref[j]).abs() / i_peak, est(j)))
            .collect();
        let within = |pick: &dyn Fn(&(f64, f64, f64)) -> f64| {
            Z_WINDOWS
                .iter()
                .map(|&zw| {
                    let worst = pointwise
                        .iter()
                        .filter(|e| e.0.abs() <= zw)
                        .map(pick)
                        .fold(0.0, f64::max);
                    (zw, worst)
                })
                .collect::<Vec<_>>()
        };
        let _ = (ref_idx, airy_idx);
        let corrected: Vec<(f64, f64, f64)> = (0..points)
            .map(|j| (zs[j], (corrected_s(j) - i_ref[j]).abs() / i_peak, 0.0))
            .collect();
        let corrected_max_error_within = Z_WINDOWS
            .iter()
            .map(|&zw| {
                let worst = corrected
                    .iter()
                    .filter(|e| e.0.abs() <= zw)
                    .map(|e| e.1)
                    .fold(0.0, f64::max);
                (zw, worst)
            })
            .collect();
        PolarizationErrors {
            debye_peak_deg: ref_peak.0,
            debye_peak_intensity: ref_peak.1,
            airy_peak_deg: airy_peak.0,
            airy_peak_intensity: airy_peak.1,
            peak_intensity_error: (airy_peak.1 - ref_peak.1) / ref_peak.1,
            peak_shift_error_deg: airy_peak.0 - ref_peak.0,
            peak_shift_error_over_width: (airy_peak.0 - ref_peak.0) / width_deg,
            max_error_within: within(&|e| e.1),
            max_estimate_within: within(&|e| e.2),
            pointwise,
            corrected_max_error_within,
        }
    };
    let parallel = pol(
        &debye.s2()[0],
        &|j| airy_values[j].s2.norm_sqr(),
        &|j| airy_values[j].s2_corrected.norm_sqr(),
        &|j| estimates[j].parallel,
    );
    let perpendicular = pol(
        &debye.s1()[0],
        &|j| airy_values[j].s1.norm_sqr(),
        &|j| airy_values[j].s1_corrected.norm_sqr(),
        &|j| estimates[j].perpendicular,
    );
    Ok(DebyeComparison {
        p,
        m,
        x,
        rainbow_deg: airy.rainbow_deg(),
        width_deg,
        airy_shift_deg: airy.shift_deg()?,
        parallel,
        perpendicular,
        debye_seconds,
        airy_seconds,
        angles: points,
        debye_terms: coefficients.terms(),
    })
}

/// The largest value with `keep(z)`, refined by a parabola through its neighbours:
/// (index, (θ at the vertex, value at the vertex)).
fn peak(
    zs: &[f64],
    thetas: &[f64],
    values: &[f64],
    keep: impl Fn(f64) -> bool,
) -> (usize, (f64, f64)) {
    let mut best = 0;
    let mut best_value = f64::NEG_INFINITY;
    for (j, (&z, &v)) in zs.iter().zip(values).enumerate() {
        if keep(z) && v > best_value {
            best = j;
            best_value = v;
        }
    }
    if best == 0 || best + 1 >= values.len() {
        return (best, (thetas[best], best_value));
    }
    let (y0, y1, y2) = (values[best - 1], values[best], values[best + 1]);
    let denom = y0 - 2.0 * y1 + y2;
    if denom >= 0.0 {
        return (best, (thetas[best], best_value));
    }
    let offset = 0.5 * (y0 - y2) / denom; // in grid steps, |offset| ≤ 1/2
    let h = thetas[best + 1] - thetas[best];
    let vertex = y1 - 0.25 * (y0 - y2) * offset;
    (best, (thetas[best] + offset * h, vertex))
}
