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

/// The rays of order p ≥ 0 at θ (degrees, 0 < θ < 180) for a sphere (x, real m > 1 or < 1),
/// with their amplitudes. Empty where no ray of order p leaves towards θ (the dark side of a
/// rainbow). Rays exactly on a caustic (θ'_b = 0) are left out: their amplitude is infinite.
pub fn ray_amplitudes(p: u32, m: f64, x: f64, theta_deg: f64) -> Result<Vec<RayAmplitude>> {
    crate::error::require_positive("x", x)?;
    if !(m.is_finite() && m > 0.0 && m != 1.0) {
        return Err(crate::GlareError::invalid(
            "m_relative",
            m,
            "a real relative index > 0, ≠ 1",
        ));
    }
    crate::error::require_in_range("theta_deg", theta_deg, 1e-9, 180.0 - 1e-9)?;
    if p > crate::go::PMAX_LIMIT {
        return Err(crate::GlareError::invalid(
            "p",
            p,
            format!("0 ≤ p ≤ {}", crate::go::PMAX_LIMIT),
        ));
    }
    if p == 0 {
        return Ok(vec![reflected_ray(m, x, theta_deg)?]);
    }
    let theta = deg_to_rad(theta_deg);
    let pf = f64::from(p);
    let mut out = Vec::new();
    for (q, k, tau) in rays_of_order(p, m, theta) {
        let b = tau.cos();
        let d1 = deviation_derivatives(p, m, b)[0];
        if !(d1.is_finite() && d1 != 0.0) || b <= 0.0 || b >= 1.0 {
            continue;
        }
        let msin_tp = ((m - b) * (m + b)).max(0.0).sqrt();
        let path = x * (2.0 * pf * msin_tp - 2.0 * tau.sin());
        let (qi, q) = (q, f64::from(q));
        let sigma = d1.signum();
        let phase = path + q * PI / 4.0 + sigma * PI / 4.0 - (pf - 1.0) * PI / 2.0;
        let sign = if k % 2 == 0 { -1.0 } else { 1.0 };
        let scale = sign * x / (theta.sin() * d1.abs()).sqrt();
        let unit = Complex64::from_polar(scale, phase);
        out.push(RayAmplitude {
            q: qi,
            k,
            w: q * b,
            s1: unit * ray_factor(p, m, b, Polarization::Perpendicular),
            s2: unit * ray_factor(p, m, b, Polarization::Parallel),
        });
    }
    Ok(out)
}

/// The externally reflected ray (p = 0, q = +1, k = 0, τ = θ/2): −½R²² ≈ −½ r e^{i2δ_0} e^{iπ/2}
/// from the same Debye asymptotics (ξ⁽²⁾/ξ⁽¹⁾ and the log-derivatives give the external Fresnel
/// r), so the ray form above holds with g = r √b; r is complex under total reflection (bubbles,
/// go::fresnel). |S|² = x² R/4.
fn reflected_ray(m: f64, x: f64, theta_deg: f64) -> Result<RayAmplitude> {
    let tau_deg = 0.5 * theta_deg;
    let tau = deg_to_rad(tau_deg);
    let b = tau.cos();
    let fresnel = crate::go::fresnel(m, tau_deg)?;
    // θ'_b = −2/sin τ (σ = −1), path −2x sin τ, phase −2x sin τ + π/4 − π/4 + π/2.
    let theta = deg_to_rad(theta_deg);
    let scale = -x * (b * tau.sin() / (2.0 * theta.sin())).sqrt();
    let unit = Complex64::from_polar(scale, -2.0 * x * tau.sin() + PI / 2.0);
    Ok(RayAmplitude {
        q: 1,
        k: 0,
        w: b,
        s1: unit * fresnel.r_perp,
        s2: unit * fresnel.r_par,
    })
}

/// The coherent sum of the rays of order p at θ: (S1, S2).
pub fn ray_sum(p: u32, m: f64, x: f64, theta_deg: f64) -> Result<(Complex64, Complex64)> {
    let rays = ray_amplitudes(p, m, x, theta_deg)?;
    Ok(rays.iter().fold(
        (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0)),
        |(a, b), r| (a + r.s1, b + r.s2),
    ))
}

/// θ'(τ) = 2(τ − pτ') with cos τ = m cos τ' (paper Eqs. 1–2), τ in radians; None if the ray
/// does not enter (bubble, cos τ > m).
fn deviation(p: u32, m: f64, tau: f64) -> Option<f64> {
    let c = tau.cos();
    let prod = (m - c) * (m + c);
    (prod >= 0.0).then(|| 2.0 * (tau - f64::from(p) * (prod.sqrt() / m).atan2(c / m)))
}

/// (q, k, τ) of every ray of order p leaving towards θ (radians): θ'(τ) = 2πk + qθ on each
/// monotonic branch (split at the rainbow ray, as in the `go` module), by bisection.
fn rays_of_order(p: u32, m: f64, theta: f64) -> Vec<(i32, i64, f64)> {
    use std::f64::consts::{FRAC_PI_2, TAU};
    let lo = if m > 1.0 {
        0.0
    } else {
        m.acos() * (1.0 + 4.0 * f64::EPSILON)
    };
    let rainbow = (m > 1.0 && f64::from(p) > m && p >= 2).then(|| {
        let pf = f64::from(p);
        (((m - 1.0) * (m + 1.0)) / ((pf - 1.0) * (pf + 1.0)))
            .sqrt()
            .asin()
    });
    let branches: Vec<(f64, f64)> = match rainbow {
        Some(tr) => vec![(lo, tr), (tr, FRAC_PI_2)],
        None => vec![(lo, FRAC_PI_2)],
    };
    let f = |t: f64| deviation(p, m, t).unwrap_or(f64::NAN);
    let mut out = Vec::new();
    for (a, b) in branches {
        let (fa, fb) = (f(a), f(b));
        if !(fa.is_finite() && fb.is_finite()) {
            continue;
        }
        let (min, max) = (fa.min(fb), fa.max(fb));
        for q in [1i32, -1] {
            let qt = f64::from(q) * theta;
            let k_lo = ((min - qt) / TAU).ceil() as i64;
            let k_hi = ((max - qt) / TAU).floor() as i64;
            for k in k_lo..=k_hi {
                let target = TAU * k as f64 + qt;
                let (mut x0, mut x1) = (a, b);
                let mut g0 = f(x0) - target;
                for _ in 0..200 {
                    let mid = 0.5 * (x0 + x1);
                    if mid <= x0 || mid >= x1 {
                        break;
                    }
                    let gm = f(mid) - target;
                    if gm == 0.0 {
                        x0 = mid;
                        x1 = mid;
                        break;
                    }
                    if gm.signum() == g0.signum() {
                        x0 = mid;
                        g0 = gm;
                    } else {
                        x1 = mid;
                    }
                }
                let tau = 0.5 * (x0 + x1);
                if !out.iter().any(|&(q2, k2, t2): &(i32, i64, f64)| {
                    q2 == q && k2 == k && (t2 - tau).abs() < 1e-12
                }) {
                    out.push((q, k, tau));
                }
            }
        }
    }
    out
}
