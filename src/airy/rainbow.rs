//! The Airy approximation of the Debye term S_p(θ) near the rainbow of order p ≥ 2.
//!
//! Derivation (van de Hulst 1957 §13.2 for p = 2; Wang & van de Hulst 1991, Appl. Opt. 30, 106,
//! for every p; Nussenzveig 1969, J. Math. Phys. 10, 82 and 125, for the partial-wave form):
//! for n, x ≫ 1 the Debye coefficient of order p ≥ 1 is, with the Debye asymptotic forms of
//! ξ⁽¹⁾, ξ⁽²⁾ (DLMF 10.19.6) and the impact parameter b = (n + ½)/x = cos τ = m cos τ',
//!
//!   `c_n^p = −½ T21T12 (R11)^{p−1} ≈ −½ T_j(b) r'_j(b)^{p−1} e^{−i(p−1)π/2} e^{i 2δ_p(b)}`,
//!   `2δ_p(b) = 2x[p m sin τ' − sin τ + b(τ − pτ')]`,  `d(2δ_p)/db = x θ'(b)`,
//!
//! where T_j is the Fresnel transmittance and r'_j = −r_j the internal amplitude reflection
//! coefficient of polarization j (Born & Wolf §1.5.2; S1 ↔ b_n ↔ TE ⊥, S2 ↔ a_n ↔ TM ∥). With
//! τ_n ≈ ν² P_n, P_n ≈ √(2/(πν sin θ)) cos(νθ − π/4) and the Poisson sum over n (index k of
//! paper Eq. 2 enters as (−1)^k), S_p becomes an integral over b whose phase
//! `F(b) = 2δ_p(b) − q x b θ − 2πk x b` is stationary on the GO rays θ'(b) = 2πk + qθ.
//! Expanding F to third order about the rainbow ray b_r (θ'_b = 0, θ'_bb = c < 0):
//!
//!   `S_p(θ) ≈ (−1)^{k+1} π x |α| T_j r'_j^{p−1} √(2x b_r/(π sin θ)) Ai(z)
//!             · exp i[x(2p m sin τ'_r − 2 sin τ_r) + x b_r q(θ_r − θ) + qπ/4 − (p−1)π/2]`,
//!   `α = (2/(x|c|))^{1/3}`, `z = q(θ − θ_r)(2x²/|c|)^{1/3}`,
//!
//! the Airy integral (van de Hulst 1957 eq. 13.2.(13)). Its phase is that of the Debye term
//! itself (same origin, the sphere's centre; Bohren & Huffman's e^{−iωt}), so the two compare
//! term by term, and far from the bow it joins the two GO rays of [`super::rays`].
//! |S_p|² ∝ x^{7/3} Ai(z)²; the maxima sit at the zeros a'_k of Ai' and the minima at the
//! zeros a_k of Ai: the Airy shift of the primary maximum is `θ_1 − θ_r = −a'_1/(qK)` with
//! K = (2x²/|c|)^{1/3}, i.e. ∝ x^{−2/3}.
//!
//! **First-order correction** (used for the error estimate): the amplitude's slope g'(b_r)/g
//! and the quartic term of F (x θ'_bbb t⁴/24) each add a term of relative order x^{−1/3}:
//! `Ai(z) → Ai(z) + iα (g'/g) Ai'(z) + i (x θ'_bbb/24) α⁴ (2Ai'(z) + z² Ai(z))`
//! (∫ s e^{i(s³/3+zs)} ds = −2πi Ai', ∫ s⁴ e^{…} ds = 2π Ai'''' = 2π(2Ai' + z²Ai), DLMF 9.2.1).
//! The quartic term grows as z², which is why Airy theory fails far from the bow (its phase
//! error ∝ x Δθ², Nussenzveig 1992 "Diffraction Effects in Semiclassical Scattering" ch. 6),
//! and the slope term dominates where g_r ≈ 0: the parallel polarization of a rainbow ray
//! near Brewster's angle (water, p = 2).

use super::function::{ai_prime_zero, ai_zero, airy_ai};
use crate::error::{GlareError, Result};
use crate::go;
use crate::units::{deg_to_rad, rad_to_deg};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Smallest and largest size parameter accepted (Airy theory is an x ≫ 1 asymptotic; below
/// ~50 its error is of order one, which the error estimate says).
pub const X_MIN: f64 = 10.0;
pub const X_MAX: f64 = 1e8;

/// Smallest ν sin θ_r = x b_r sin θ_r and distance (in z) from the bow to the axis accepted.
const AXIS_MIN_NU_SIN: f64 = 30.0;
const AXIS_MIN_Z: f64 = 5.0;

/// κ z² at which the corrected expansion stops being the better reference (see z_switch).
const Z_SWITCH_FIT: f64 = 0.45;

/// Fresnel factors of one polarization along the rays of order p, as a function of b.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Polarization {
    /// TM, field in the scattering plane: S2 (a_n).
    Parallel,
    /// TE, field normal to the scattering plane: S1 (b_n).
    Perpendicular,
}

/// g(b) = T(b) r'(b)^{p−1} √b (Born & Wolf §1.5.2 in grazing angles; r' = −r is the internal
/// reflection of the ray that entered).
pub(super) fn ray_factor(p: u32, m: f64, b: f64, pol: Polarization) -> f64 {
    let sin_t = ((1.0 - b) * (1.0 + b)).max(0.0).sqrt();
    let msin_tp = ((m - b) * (m + b)).max(0.0).sqrt(); // m sin τ'
    let r = match pol {
        // r⊥ = (sin τ − m sin τ')/(sin τ + m sin τ')
        Polarization::Perpendicular => (sin_t - msin_tp) / (sin_t + msin_tp),
        // r∥ = (m sin τ − sin τ')/(m sin τ + sin τ') = (m² sin τ − m sin τ')/(m² sin τ + m sin τ')
        Polarization::Parallel => (m * m * sin_t - msin_tp) / (m * m * sin_t + msin_tp),
    };
    let t = (1.0 - r) * (1.0 + r);
    t * (-r).powi(p as i32 - 1) * b.sqrt()
}

/// dθ'/db … d⁴θ'/db⁴ of θ'(b) = 2(τ − pτ'), b = cos τ = m cos τ' (paper Eqs. 1–2):
/// θ'_b = −2(1 − b²)^{−1/2} + 2p(m² − b²)^{−1/2}, differentiated in closed form.
pub(super) fn deviation_derivatives(p: u32, m: f64, b: f64) -> [f64; 4] {
    // Derivatives of (K − b²)^{−1/2} with respect to b, orders 0…3, at w = K − b².
    let h = |w: f64| {
        let r = w.sqrt();
        let (w3, w5, w7) = (w * r, w * w * r, w * w * w * r);
        [
            1.0 / r,
            b / w3,
            1.0 / w3 + 3.0 * b * b / w5,
            9.0 * b / w5 + 15.0 * b.powi(3) / w7,
        ]
    };
    let pf = f64::from(p);
    let (u, v) = (h((1.0 - b) * (1.0 + b)), h((m - b) * (m + b)));
    std::array::from_fn(|k| -2.0 * u[k] + 2.0 * pf * v[k])
}

/// Ai^{(n)}(z), n = 0…8, from Ai, Ai' by Ai^{(n+2)} = z Ai^{(n)} + n Ai^{(n−1)} (Leibniz on
/// Ai'' = z Ai, DLMF 9.2.1).
fn airy_derivatives(z: f64, ai: f64, aip: f64) -> [f64; 9] {
    let mut d = [0.0; 9];
    d[0] = ai;
    d[1] = aip;
    for n in 0..7 {
        let previous = if n == 0 { 0.0 } else { n as f64 * d[n - 1] };
        d[n + 2] = z * d[n] + previous;
    }
    d
}

/// The Airy approximation near the rainbow of order p for one sphere (x, real m).
#[derive(Clone, Debug, serde::Serialize)]
pub struct AiryRainbow {
    pub p: u32,
    pub m: f64,
    pub x: f64,
    /// The GO rainbow (angle, side q, integer k, rainbow ray).
    pub rainbow: go::Rainbow,
    /// Impact parameter of the rainbow ray, b_r = cos τ_r.
    pub b_rainbow: f64,
    /// d²θ'/db² at the rainbow ray (< 0).
    pub curvature: f64,
    /// d³θ'/db³ and d⁴θ'/db⁴ at the rainbow ray.
    pub third_derivative: f64,
    pub fourth_derivative: f64,
    /// K = (2x²/|c|)^{1/3}: z = q(θ − θ_r) K with θ in radians.
    pub scale_per_rad: f64,
    /// α = (2/(x|c|))^{1/3}, the width of the stationary zone in b.
    pub alpha: f64,
    /// g(b_r) = T r'^{p−1} √b_r, g'(b_r), g''(b_r) for ∥.
    pub ray_factor_par: [f64; 3],
    /// The same for ⊥.
    pub ray_factor_perp: [f64; 3],
}

/// Airy S1 (⊥) and S2 (∥) of order p at one angle.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct AiryAmplitude {
    pub theta_deg: f64,
    /// The Airy variable z (lit side z < 0).
    pub z: f64,
    /// S1 (⊥, TE) of order p: the Airy rainbow pair plus the order's other GO rays at θ.
    pub s1: Complex64,
    /// S2 (∥, TM), likewise.
    pub s2: Complex64,
    /// The order's GO rays at θ that are not the rainbow pair (other q, k; coherent sum, rays.rs),
    /// included in `s1`, `s2`; zero near the p = 2 and p = 3 bows of water.
    pub s1_other_rays: Complex64,
    pub s2_other_rays: Complex64,
    /// `s1`, `s2` with the pair's x^{−1/3} and x^{−2/3} corrections (slope and curvature of
    /// the amplitude, quartic and quintic phase): ~100× closer to Debye within |z| ≲ 3, but the
    /// expansion diverges beyond z_switch ([`AiryRainbow::z_switch`]).
    pub s1_corrected: Complex64,
    pub s2_corrected: Complex64,
}

impl AiryRainbow {
    /// The rainbow of order p for relative index m and size parameter x. Errors name what is
    /// wrong: p < 2 (no rainbow ray), m < 1 (a bubble: θ'(τ) is monotonic, no rainbow), m ≥ p
    /// (cos²τ_r = (p² − m²)/(p² − 1) < 0), x outside [X_MIN, X_MAX].
    pub fn new(p: u32, m: f64, x: f64) -> Result<Self> {
        check_order(p, m)?;
        if !(x.is_finite() && (X_MIN..=X_MAX).contains(&x)) {
            return Err(GlareError::invalid(
                "x",
                x,
                format!("a size parameter in [{X_MIN}, {X_MAX:e}] (Airy theory needs x ≫ 1)"),
            ));
        }
        let rainbow = go::rainbow(p, m)?.ok_or_else(|| no_rainbow(p, m))?;
        let b = deg_to_rad(rainbow.tau_deg).cos();
        let [_, c, d, e] = deviation_derivatives(p, m, b);
        let scale = (2.0 * x * x / c.abs()).cbrt();
        // The Legendre asymptotics behind the Airy form need ν sin θ ≫ 1 (ν = x b_r), and the
        // bow must not reach the axis (0°/180°: glory or forward focus, Nussenzveig 1992 ch. 9).
        let theta_r = deg_to_rad(rainbow.theta_deg);
        let axis_distance = theta_r.min(PI - theta_r);
        if x * b * theta_r.sin() < AXIS_MIN_NU_SIN || axis_distance * scale < AXIS_MIN_Z {
            return Err(GlareError::invalid(
                "rainbow",
                format!("p = {p}, m = {m}, x = {x}: θ_r = {:.4}°", rainbow.theta_deg),
                format!(
                    "a bow away from the axis: Airy theory needs x·b_r·sin θ_r ≥ \
                     {AXIS_MIN_NU_SIN} and {AXIS_MIN_Z} Airy units between the bow and \
                     0°/180° (here {:.1} and {:.1}); use the Debye term",
                    x * b * theta_r.sin(),
                    axis_distance * scale
                ),
            ));
        }
        let alpha = (2.0 / (x * c.abs())).cbrt();
        let g = |pol| {
            // Central differences on a closed form (smooth at b_r): errors ~h² ≈ 1e-8 relative.
            let f = |bb| ray_factor(p, m, bb, pol);
            let h = 1e-4 * b.min(1.0 - b);
            let (lo, mid, hi) = (f(b - h), f(b), f(b + h));
            [mid, (hi - lo) / (2.0 * h), (hi - 2.0 * mid + lo) / (h * h)]
        };
        Ok(AiryRainbow {
            p,
            m,
            x,
            rainbow,
            b_rainbow: b,
            curvature: c,
            third_derivative: d,
            fourth_derivative: e,
            scale_per_rad: scale,
            alpha,
            ray_factor_par: g(Polarization::Parallel),
            ray_factor_perp: g(Polarization::Perpendicular),
        })
    }

    /// The GO rainbow angle θ_r, degrees.
    pub fn rainbow_deg(&self) -> f64 {
        self.rainbow.theta_deg
    }

    /// The Airy variable z at θ (degrees): z = q(θ − θ_r) K; the lit side is z < 0.
    pub fn z(&self, theta_deg: f64) -> f64 {
        f64::from(self.rainbow.q)
            * deg_to_rad(theta_deg - self.rainbow.theta_deg)
            * self.scale_per_rad
    }

    /// The angle (degrees) at which the Airy variable is z.
    pub fn theta_at_z(&self, z: f64) -> f64 {
        self.rainbow.theta_deg + rad_to_deg(z / (f64::from(self.rainbow.q) * self.scale_per_rad))
    }

    /// Angular width of the bow, degrees: from the primary maximum (z = a'_1) to the first
    /// minimum (z = a_1), (a'_1 − a_1)/K.
    pub fn width_deg(&self) -> Result<f64> {
        Ok(rad_to_deg(
            (ai_prime_zero(1)? - ai_zero(1)?) / self.scale_per_rad,
        ))
    }

    /// Airy S1, S2 (Bohren & Huffman normalization, the Debye term's phase) at θ in degrees,
    /// 0 < θ < 180 (the √(1/sin θ) of the Legendre asymptotics needs sin θ > 0).
    pub fn amplitude(&self, theta_deg: f64) -> Result<AiryAmplitude> {
        if !(theta_deg.is_finite() && theta_deg > 0.0 && theta_deg < 180.0) {
            return Err(GlareError::invalid(
                "theta_deg",
                theta_deg,
                "a scattering angle in (0°, 180°) (the Airy form needs sin θ > 0)",
            ));
        }
        let theta = deg_to_rad(theta_deg);
        let (q, k) = (f64::from(self.rainbow.q), self.rainbow.k);
        let x = self.x;
        let p = f64::from(self.p);
        let b = self.b_rainbow;
        let tau = deg_to_rad(self.rainbow.tau_deg);
        let msin_tp = ((self.m - b) * (self.m + b)).sqrt();
        let z = self.z(theta_deg);
        let (ai, aip) = airy_ai(z)?;
        // Phase: ray path through the rainbow ray, linear term, Legendre and R11 constants.
        let path = x * (2.0 * p * msin_tp - 2.0 * tau.sin());
        let linear = x * b * q * deg_to_rad(self.rainbow.theta_deg - theta_deg);
        let phase = path + linear + q * PI / 4.0 - (p - 1.0) * PI / 2.0;
        let sign = if k % 2 == 0 { -1.0 } else { 1.0 }; // (−1)^{k+1}
        let magnitude = sign * PI * x * self.alpha * (2.0 * x / (PI * theta.sin())).sqrt();
        let unit = Complex64::from_polar(1.0, phase);
        let scale = magnitude * unit;
        let d = airy_derivatives(z, ai, aip);
        let (s1_other, s2_other) = self.other_rays(theta_deg)?;
        let (pair1, pair2) = (
            scale * self.ray_factor_perp[0] * ai,
            scale * self.ray_factor_par[0] * ai,
        );
        Ok(AiryAmplitude {
            theta_deg,
            z,
            s1: pair1 + s1_other,
            s2: pair2 + s2_other,
            s1_other_rays: s1_other,
            s2_other_rays: s2_other,
            s1_corrected: scale * self.corrected(&self.ray_factor_perp, &d) + s1_other,
            s2_corrected: scale * self.corrected(&self.ray_factor_par, &d) + s2_other,
        })
    }

    /// The coherent sum of the order's GO rays at θ other than the rainbow pair (q, k ≠ the bow's).
    fn other_rays(&self, theta_deg: f64) -> Result<(Complex64, Complex64)> {
        let zero = Complex64::new(0.0, 0.0);
        let rays = super::rays::ray_amplitudes(self.p, self.m, self.x, theta_deg)?;
        Ok(rays
            .iter()
            .filter(|r| (r.q, r.k) != (self.rainbow.q, self.rainbow.k))
            .fold((zero, zero), |(a, b), r| (a + r.s1, b + r.s2)))
    }

    /// Beyond |z| = z_switch the corrected expansion is no longer the better reference (its
    /// quartic phase κz² with κ = xθ'_bbb α⁴/24 ∝ x^{−1/3} is no longer small): z_switch =
    /// √(0.45/|κ|), clamped to [1.5, 12]. The 0.45 is fitted to where the corrected form and
    /// the GO ray sum err equally against Debye (validation.rs: |z| ≈ 4 for p = 2 at x = 1e4,
    /// ≈ 5 at 1e5, ≈ 2 at 1e3).
    pub fn z_switch(&self) -> f64 {
        let kappa = self.x * self.third_derivative * self.alpha.powi(4) / 24.0;
        (Z_SWITCH_FIT / kappa.abs()).sqrt().clamp(1.5, 12.0)
    }

    /// g Ai(z) with the corrections of relative order x^{−1/3} and x^{−2/3}: amplitude slope and
    /// curvature g', g'', quartic and quintic phase ε4 t⁴, ε5 t⁵ (ε4 = xθ'_bbb/24,
    /// ε5 = xθ'_bbbb/120), their product and ε4². With t = α_s s, α_s = −α (c < 0),
    /// ∫ tⁿ e^{iF} dt = α_sⁿ |α| (−i)ⁿ 2π Ai^{(n)}(z).
    pub(super) fn corrected(&self, g: &[f64; 3], d: &[f64; 9]) -> Complex64 {
        let a = self.alpha;
        let e4 = self.x * self.third_derivative / 24.0;
        let e5 = self.x * self.fourth_derivative / 120.0;
        let first = Complex64::new(0.0, a * g[1] * d[1] + e4 * g[0] * a.powi(4) * d[4]);
        let second = -0.5 * g[2] * a * a * d[2]
            - e5 * g[0] * a.powi(5) * d[5]
            - e4 * g[1] * a.powi(5) * d[5]
            - 0.5 * e4 * e4 * g[0] * a.powi(8) * d[8];
        g[0] * d[0] + first + second
    }

    /// Airy |S2|² (∥) and |S1|² (⊥) at θ in degrees.
    pub fn intensity(&self, theta_deg: f64) -> Result<(f64, f64)> {
        let a = self.amplitude(theta_deg)?;
        Ok((a.s2.norm_sqr(), a.s1.norm_sqr()))
    }

    /// The first `count` maxima (k = 1: the primary bow, k ≥ 2: supernumeraries) at the zeros
    /// a'_k of Ai', with the Airy |S2|², |S1|² there.
    pub fn maxima(&self, count: usize) -> Result<Vec<AiryMaximum>> {
        (1..=count)
            .map(|k| {
                let z = ai_prime_zero(k)?;
                let theta = self.theta_at_z(z);
                let (par, perp) = if theta > 0.0 && theta < 180.0 {
                    self.intensity(theta)?
                } else {
                    (f64::NAN, f64::NAN)
                };
                Ok(AiryMaximum {
                    k,
                    z,
                    theta_deg: theta,
                    intensity_par: par,
                    intensity_perp: perp,
                })
            })
            .collect()
    }

    /// The Airy shift of the primary maximum, θ_1 − θ_r in degrees (∝ x^{−2/3}).
    pub fn shift_deg(&self) -> Result<f64> {
        Ok(self.theta_at_z(ai_prime_zero(1)?) - self.rainbow.theta_deg)
    }
}

/// One Airy maximum.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct AiryMaximum {
    /// 1 = primary maximum, 2, 3, … supernumeraries.
    pub k: usize,
    /// a'_k.
    pub z: f64,
    pub theta_deg: f64,
    /// Airy |S2|² (∥) and |S1|² (⊥) at the maximum (NaN when it falls outside 0…180°).
    pub intensity_par: f64,
    pub intensity_perp: f64,
}

fn no_rainbow(p: u32, m: f64) -> GlareError {
    if m < 1.0 {
        GlareError::invalid(
            "m_relative",
            m,
            format!(
                "m > 1 for a rainbow of order p = {p}: for a bubble (m < 1) the deviation \
                 θ'(τ) is monotonic for every p (dθ'/dτ < 2 − 2p), so no order has a rainbow; \
                 its caustic-like feature is critical-angle scattering near 2 arccos(m) (Marston 1979)"
            ),
        )
    } else {
        GlareError::invalid(
            "m_relative",
            m,
            format!(
                "1 < m < p for a rainbow of order p = {p} (cos²τ_r = (p² − m²)/(p² − 1) must \
                 lie in (0, 1)); orders p > m have one"
            ),
        )
    }
}

/// p ≥ 2 and a rainbow for this m.
pub(super) fn check_order(p: u32, m: f64) -> Result<()> {
    if !(m.is_finite() && m > 0.0 && m != 1.0) {
        return Err(GlareError::invalid(
            "m_relative",
            m,
            "a real relative index > 0, ≠ 1",
        ));
    }
    if p < 2 {
        return Err(GlareError::invalid(
            "p",
            p,
            "an order p ≥ 2: p = 0 (reflection) and p = 1 (two refractions) have no rainbow \
             ray (dθ'/dτ ≠ 0), so Airy theory does not apply",
        ));
    }
    if p > go::PMAX_LIMIT {
        return Err(GlareError::invalid(
            "p",
            p,
            format!("an order 2 ≤ p ≤ {}", go::PMAX_LIMIT),
        ));
    }
    if m < 1.0 || m >= f64::from(p) {
        return Err(no_rainbow(p, m));
    }
    Ok(())
}
