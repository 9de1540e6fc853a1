//! The error estimate of Airy theory against the Debye term of the same order.
//!
//! Model (fitted to the measurements of validation.rs, see the module doc of `airy`): the error
//! of the Airy |S_p|² at θ, relative to the order's primary peak, is its distance from the best
//! cheap reference available there,
//! - within |z| ≤ z_switch: the corrected Airy form (x^{−1/3} and x^{−2/3} terms, rainbow.rs),
//!   which is 20–200× closer to Debye than Airy itself for |z| ≲ 3;
//! - beyond, on the lit side: the GO ray sum (rays.rs), whose own error, 2·(5/72)/ζ of the local
//!   intensity (first term of DLMF 9.7.9), is added;
//! - beyond, on the dark side: the Airy tail itself (the truth is smaller still),
//!
//! taken as the largest value over z ± 0.5 (so the estimate does not vanish where two
//! oscillating curves cross) and multiplied by [`SAFETY`]. Measured against Debye for
//! p = 2, 3, 4, m = 1.3317 and 1.5, x = 1e3…1e5, the estimate's maximum over a window |z| ≤ Z
//! bounds the measured maximum error in that window (tests/airy.rs holds it at x = 1e4, 5e4).

use super::function::ai_prime_zero;
use super::rainbow::AiryRainbow;
use crate::error::Result;

/// Factor on the reference distance, fitted so that the estimate bounds the measured error in
/// every window |z| ≤ 1, 2, 4, 8, 16 of the validation runs (largest measured ratio 1.3).
pub const SAFETY: f64 = 1.5;

/// Estimated |I_airy − I_debye| / I_peak at one angle, per polarization (I_peak: the order's
/// primary maximum).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct AiryErrorEstimate {
    pub theta_deg: f64,
    pub z: f64,
    pub parallel: f64,
    pub perpendicular: f64,
}

impl AiryRainbow {
    /// Estimated error of the Airy |S_p|² at θ (degrees), relative to the primary peak, per
    /// polarization (model in the doc of this file).
    pub fn error_estimate(&self, theta_deg: f64) -> Result<AiryErrorEstimate> {
        self.estimate_with(theta_deg, &|t| self.reference_distance(t))
    }

    /// max over z ± 0.5 of `distance`(θ) / peak, times SAFETY.
    fn estimate_with(
        &self,
        theta_deg: f64,
        distance: &dyn Fn(f64) -> Result<(f64, f64)>,
    ) -> Result<AiryErrorEstimate> {
        let peak = self.amplitude(self.theta_at_z(ai_prime_zero(1)?))?;
        let (peak_par, peak_perp) = (peak.s2_corrected.norm_sqr(), peak.s1_corrected.norm_sqr());
        let z0 = self.z(theta_deg);
        let mut worst = (0.0f64, 0.0f64);
        for dz in [-0.5, -0.25, 0.0, 0.25, 0.5] {
            let theta = self.theta_at_z(z0 + dz);
            if !(theta > 0.0 && theta < 180.0) {
                continue;
            }
            let (par, perp) = distance(theta)?;
            worst = (worst.0.max(par / peak_par), worst.1.max(perp / peak_perp));
        }
        Ok(AiryErrorEstimate {
            theta_deg,
            z: z0,
            parallel: SAFETY * worst.0,
            perpendicular: SAFETY * worst.1,
        })
    }

    /// Estimated error of the GO ray sum of order p (rays.rs) at θ near this bow, relative to
    /// the primary peak, per polarization: its distance from the corrected Airy form within
    /// z_switch, beyond it 2(5/72)/ζ of its own intensity on the lit side (first term of DLMF
    /// 9.7.9) and the Airy tail it misses on the dark side; envelope and SAFETY as for Airy.
    pub fn go_error_estimate(&self, theta_deg: f64) -> Result<AiryErrorEstimate> {
        self.estimate_with(theta_deg, &|t| self.go_distance(t))
    }

    fn go_distance(&self, theta_deg: f64) -> Result<(f64, f64)> {
        let (go_perp, go_par) = super::rays::ray_sum(self.p, self.m, self.x, theta_deg)?;
        let (go_par, go_perp) = (go_par.norm_sqr(), go_perp.norm_sqr());
        let a = self.amplitude(theta_deg)?;
        if a.z.abs() <= self.z_switch() {
            return Ok((
                (a.s2_corrected.norm_sqr() - go_par).abs(),
                (a.s1_corrected.norm_sqr() - go_perp).abs(),
            ));
        }
        if a.z > 0.0 {
            return Ok((
                (a.s2.norm_sqr() - go_par).abs(),
                (a.s1.norm_sqr() - go_perp).abs(),
            ));
        }
        let go_error = 2.0 * (5.0 / 72.0) / (2.0 / 3.0 * (-a.z).powf(1.5));
        Ok((go_error * go_par, go_error * go_perp))
    }

    /// |I_airy − I_reference| (+ the reference's own error) for (∥, ⊥) at θ.
    fn reference_distance(&self, theta_deg: f64) -> Result<(f64, f64)> {
        let a = self.amplitude(theta_deg)?;
        let (airy_par, airy_perp) = (a.s2.norm_sqr(), a.s1.norm_sqr());
        if a.z.abs() <= self.z_switch() {
            return Ok((
                (a.s2_corrected.norm_sqr() - airy_par).abs(),
                (a.s1_corrected.norm_sqr() - airy_perp).abs(),
            ));
        }
        if a.z > 0.0 {
            return Ok((airy_par, airy_perp));
        }
        let (go_perp, go_par) = super::rays::ray_sum(self.p, self.m, self.x, theta_deg)?;
        let zeta = 2.0 / 3.0 * (-a.z).powf(1.5);
        let go_error = 2.0 * (5.0 / 72.0) / zeta;
        let one = |airy: f64, go: f64| (airy - go).abs() + go_error * go;
        Ok((
            one(airy_par, go_par.norm_sqr()),
            one(airy_perp, go_perp.norm_sqr()),
        ))
    }
}
