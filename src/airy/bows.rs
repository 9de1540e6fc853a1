//! The Airy summary of every bow of a sphere (what `glare rainbow --airy` prints): peak,
//! Airy shift, supernumeraries and peak intensity per polarization with their error estimate.

use super::function::ai_zero;
use super::rainbow::AiryRainbow;
use crate::error::{GlareError, Result};
use crate::go;

/// The model line of an Airy answer.
pub const AIRY_MODEL: &str = "Airy theory per order p (van de Hulst 1957 §13.2; Wang & van de \
     Hulst 1991): cubic deviation about the rainbow ray, Fresnel factors of each polarization \
     at the rainbow ray, phase of the Debye term; Ai from puruspe's real-order Bessel functions; \
     error estimate fitted to the Debye term (airy::error), relative to the bow's peak";

/// The Airy summary of one bow. JSON keys are those of `glare rainbow --airy`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AiryBow {
    pub p: u32,
    /// GO rainbow angle θ_r, degrees.
    pub rainbow_deg: f64,
    /// The primary maximum (z = a'_1), degrees.
    pub airy_peak_deg: f64,
    /// Peak − θ_r, degrees (∝ x^{−2/3}; toward the bright side).
    pub airy_shift_deg: f64,
    /// Bow width (a'_1 − a_1)/K, degrees.
    pub airy_width_deg: f64,
    /// The first dark band (z = a_1), degrees.
    pub airy_first_minimum_deg: f64,
    /// The supernumerary maxima k = 2, 3, … (z = a'_k) inside 0…180°, degrees.
    pub supernumeraries_deg: Vec<f64>,
    /// Airy |S2|² (∥) and |S1|² (⊥) at the primary maximum (Bohren & Huffman normalization).
    pub airy_peak_intensity_par: f64,
    pub airy_peak_intensity_perp: f64,
    /// The error estimate at the peak relative to it, per polarization (∥ is poor near the
    /// Brewster-angle rainbow: water p = 2).
    pub airy_peak_error_par: f64,
    pub airy_peak_error_perp: f64,
}

impl AiryBow {
    /// The summary of `bow` with `supernumeraries` supernumerary maxima.
    pub fn of(bow: &AiryRainbow, supernumeraries: usize) -> Result<AiryBow> {
        let maxima = bow.maxima(supernumeraries + 1)?;
        let peak = maxima[0];
        let error = bow.error_estimate(peak.theta_deg)?;
        let rainbow_deg = bow.rainbow_deg();
        Ok(AiryBow {
            p: bow.p,
            rainbow_deg,
            airy_peak_deg: peak.theta_deg,
            airy_shift_deg: peak.theta_deg - rainbow_deg,
            airy_width_deg: bow.width_deg()?,
            airy_first_minimum_deg: bow.theta_at_z(ai_zero(1)?),
            supernumeraries_deg: maxima[1..]
                .iter()
                .map(|m| m.theta_deg)
                .filter(|t| *t > 0.0 && *t < 180.0)
                .collect(),
            airy_peak_intensity_par: peak.intensity_par,
            airy_peak_intensity_perp: peak.intensity_perp,
            airy_peak_error_par: error.parallel,
            airy_peak_error_perp: error.perpendicular,
        })
    }
}

/// Every bow of orders 2..=pmax for (m, x): those Airy theory answers, and for the others
/// (a bow at the axis, no rainbow) why not.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AiryBows {
    pub m: f64,
    pub x: f64,
    pub bows: Vec<AiryBow>,
    /// (p, reason) for orders 2..=pmax with a GO rainbow that Airy theory does not answer.
    pub unavailable: Vec<(u32, String)>,
    pub model: &'static str,
}

/// Supernumerary maxima listed per bow by default (`glare rainbow --airy`).
pub const DEFAULT_SUPERNUMERARIES: usize = 3;

/// Most supernumeraries a summary lists.
pub const MAX_SUPERNUMERARIES: usize = 20;

/// The Airy summaries of the bows of orders 2..=pmax, with `supernumeraries` supernumerary
/// maxima each (0…[`MAX_SUPERNUMERARIES`]).
pub fn airy_bows(m: f64, x: f64, pmax: u32, supernumeraries: usize) -> Result<AiryBows> {
    if supernumeraries > MAX_SUPERNUMERARIES {
        return Err(GlareError::invalid(
            "supernumeraries",
            supernumeraries,
            format!("0…{MAX_SUPERNUMERARIES}"),
        ));
    }
    if !(x.is_finite() && (super::X_MIN..=super::X_MAX).contains(&x)) {
        return Err(GlareError::invalid(
            "x",
            x,
            format!(
                "a size parameter in [{}, {:e}] (Airy theory needs x ≫ 1)",
                super::X_MIN,
                super::X_MAX
            ),
        ));
    }
    let mut bows = Vec::new();
    let mut unavailable = Vec::new();
    for r in go::rainbows(m, pmax)? {
        match AiryRainbow::new(r.p, m, x).and_then(|b| AiryBow::of(&b, supernumeraries)) {
            Ok(b) => bows.push(b),
            Err(e) => unavailable.push((r.p, e.to_string())),
        }
    }
    Ok(AiryBows {
        m,
        x,
        bows,
        unavailable,
        model: AIRY_MODEL,
    })
}
