//! The GO rays of order p as complex amplitudes with the Debye term's phase: the stationary
//! points of the integral that Airy theory (rainbow.rs) evaluates uniformly. Each ray (side q,
//! integer k of paper Eq. 2, impact parameter b = cos τ) contributes
//!
//!   `S = (−1)^{k+1} x T r'^{p−1} √(b/(sin θ |θ'_b|)) exp i[x(2p m sin τ' − 2 sin τ) + qπ/4 + σπ/4 − (p−1)π/2]`,
//!
//! σ = sign(θ'_b) (stationary phase, van de Hulst 1957 §12.3; Nussenzveig 1969), whose |S|² is
//! the GO intensity x² ε_p² D of the `go` module. The coherent sum over the rays of one order
//! gives the supernumerary interference that the incoherent GO sum leaves out.

use super::rainbow::{deviation_derivatives, ray_factor, Polarization};
use crate::error::Result;
use crate::go::{self, GoOptions};
use crate::units::deg_to_rad;
use num_complex::Complex64;
use std::f64::consts::PI;

/// One GO ray of order p with its complex amplitudes.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct RayAmplitude {
    pub q: i32,
    pub k: i64,
    pub w: f64,
    /// S1 (⊥) and S2 (∥) of this ray.
    pub s1: Complex64,
    pub s2: Complex64,
}

/// The rays of order p ≥ 1 at θ (degrees, 0 < θ < 180) for a sphere (x, real m > 1 or < 1),
/// with their amplitudes. Empty where no ray of order p leaves towards θ (the dark side of a
/// rainbow). Rays exactly on a caustic (θ'_b = 0) are left out: their amplitude is infinite.
pub fn ray_amplitudes(p: u32, m: f64, x: f64, theta_deg: f64) -> Result<Vec<RayAmplitude>> {
    crate::error::require_positive("x", x)?;
    crate::error::require_in_range("theta_deg", theta_deg, 1e-9, 180.0 - 1e-9)?;
    if p == 0 {
        return Err(crate::GlareError::invalid(
            "p",
            p,
            "p ≥ 1 (the ray form here is that of the transmitted orders)",
        ));
    }
    let options = GoOptions {
        pmax: p,
        threshold: 1.0,
        divergence_tolerance_deg: 0.0,
    };
    let theta = deg_to_rad(theta_deg);
    let pf = f64::from(p);
    let mut out = Vec::new();
    for point in go::glare_points(m, theta_deg, &options)? {
        if point.p != p {
            continue;
        }
        let b = point.w.abs();
        let d1 = deviation_derivatives(p, m, b)[0];
        if !(d1.is_finite() && d1 != 0.0) || b <= 0.0 || b >= 1.0 {
            continue;
        }
        let tau = deg_to_rad(point.tau_deg);
        let msin_tp = ((m - b) * (m + b)).max(0.0).sqrt();
        let path = x * (2.0 * pf * msin_tp - 2.0 * tau.sin());
        let q = f64::from(point.q);
        let sigma = d1.signum();
        let phase = path + q * PI / 4.0 + sigma * PI / 4.0 - (pf - 1.0) * PI / 2.0;
        let sign = if point.k % 2 == 0 { -1.0 } else { 1.0 };
        let scale = sign * x / (theta.sin() * d1.abs()).sqrt();
        let unit = Complex64::from_polar(scale, phase);
        out.push(RayAmplitude {
            q: point.q,
            k: point.k,
            w: point.w,
            s1: unit * ray_factor(p, m, b, Polarization::Perpendicular),
            s2: unit * ray_factor(p, m, b, Polarization::Parallel),
        });
    }
    Ok(out)
}

/// The coherent sum of the rays of order p at θ: (S1, S2).
pub fn ray_sum(p: u32, m: f64, x: f64, theta_deg: f64) -> Result<(Complex64, Complex64)> {
    let rays = ray_amplitudes(p, m, x, theta_deg)?;
    Ok(rays.iter().fold(
        (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0)),
        |(a, b), r| (a + r.s1, b + r.s2),
    ))
}
