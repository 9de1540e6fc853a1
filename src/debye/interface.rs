//! Interface (Fresnel-like) coefficients of the Debye series per partial wave n
//! (Hovenac & Lock 1992, J. Opt. Soc. Am. A 9, 781, eqs. 21–24; Lock 1988; PHYSICS.md).
//!
//! BH conventions: ξ⁽¹⁾ = ψ − iχ = z h⁽¹⁾ (outgoing), ξ⁽²⁾ = ψ + iχ = z h⁽²⁾ (incoming), e^{-iωt};
//! x outside, y = m x inside. With D1z = ξ⁽¹⁾'/ξ⁽¹⁾, D2z = ξ⁽²⁾'/ξ⁽²⁾ and
//! (β, γ) = (1, 1/m) for a_n (TM), (1/m, 1) for b_n (TE), den = β D1x − γ D2y:
//!   R²² = [ξ⁽²⁾(x)/ξ⁽¹⁾(x)] (γ D2y − β D2x)/den
//!   R¹¹ = [ξ⁽¹⁾(y)/ξ⁽²⁾(y)] (γ D1y − β D1x)/den
//!   T²¹T¹² = −4βγ / (ξ⁽¹⁾(x)² ξ⁽²⁾(y)² den²)          (Wronskian ξ⁽¹⁾ξ⁽²⁾' − ξ⁽¹⁾'ξ⁽²⁾ = −2i)
//! and, from ψ = (ξ⁽¹⁾ + ξ⁽²⁾)/2 (so no subtraction 1 − R ever happens):
//!   1 − R²² = 2 [β ψ'(x) − γ D2y ψ(x)] / (ξ⁽¹⁾(x) den)
//!   1 − R¹¹ = 2 [β D1x ψ(y) − γ ψ'(y)] / (ξ⁽²⁾(y) den).
//!
//! Nothing is carried as an absolute Riccati–Bessel value. With ξ⁽¹⁾_n(x) = e^{ix} A_n,
//! ξ⁽²⁾_n(y) = e^{−iy} B_n, ξ⁽¹⁾_n(y) = e^{iy} C_n, the exponentials are applied analytically
//! (as `Scaled` numbers, so e^{2iy} with Im y = 10⁶ is exact, not 0·∞), and A_n, B_n, C_n/B_n,
//! ψ_n(x)/ξ⁽¹⁾_n(x), ψ_n(y)/ξ⁽²⁾_n(y) are products of one-step ratios
//! ξ_n/ξ_{n−1} = n/z − D_{n−1} and ψ_n/ψ_{n−1} = 1/(Dψ_n + n/z), kept with a separate exponent.
//!
//! Directions of the recurrences (an error in a log-derivative of f grows like (f_k/f_n)² from
//! step k to step n, so a recurrence is stable in the direction in which |f| does not shrink):
//! - Dψ (x and y): downward from an exact Lentz start (riccati.rs): ψ_n shrinks upward for n > |z|.
//! - D1x = ξ⁽¹⁾'/ξ⁽¹⁾ at real x: upward; |ξ⁽¹⁾_n(x)|² = ψ² + χ² never decreases with n.
//! - D1y: upward; for Im y ≥ 0, |ξ⁽¹⁾_n(y)| ≈ e^{−Im y} e^{n² Im y/2|y|²} grows with n.
//! - D2y: |ξ⁽²⁾_n(y)| ≈ e^{Im y} e^{−n² Im y/2|y|²} SHRINKS with n below n ≈ |y|, so upward
//!   amplifies errors by up to ~e^{Im y}. For Im y < 1 (amplification ≤ e) it is run upward;
//!   otherwise D2y = Dψy − i/(ψ ξ⁽²⁾)(y) with the product 1/(ψξ⁽²⁾) built from ratios (only
//!   rounding accumulates; no cancellation since |ψ_n(y)| ≥ sinh(1)-ish has no near-zeros there).
//!
//! The ψ-zero trap (Dψ = ∞ where ψ_n = 0 on the real axis) is avoided by using only
//! g = ψ_n/ψ_{n−1} and ψ_n'/ψ_{n−1} = 1 − (n/z) g, finite and well-conditioned at such zeros.

use super::riccati::{log_derivative_psi, log_derivative_psi_dd, Reciprocal};
use super::scaled::Scaled;
use num_complex::Complex64;

const I: Complex64 = Complex64 { re: 0.0, im: 1.0 };

/// The interface coefficients of one partial wave n and one polarization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InterfaceCoefficients {
    /// R²²_n: external reflection (wave from outside reflected back outside).
    pub r22: Complex64,
    /// 1 − R²²_n from its own expression (the p = 0 coefficient is ½ of it).
    pub one_minus_r22: Complex64,
    /// R¹¹_n: internal reflection (wave inside reflected back inside).
    pub r11: Complex64,
    /// 1 − R¹¹_n from its own expression (→ 0 for n ≫ x: evanescent wave).
    pub one_minus_r11: Complex64,
    /// T²¹_n T¹²_n: transmission in times transmission out.
    pub t21t12: Complex64,
    /// Σ_{p≥1} T²¹T¹²(R¹¹)^{p−1} = T²¹T¹²/(1 − R¹¹), formed before anything under/overflows.
    pub transmitted_all: Complex64,
}

crate::simd::fma_dispatch! {
    /// Interface coefficients for n = 1..=terms, (TM / a_n, TE / b_n).
    pub(crate) fn interface_coefficients(
        x: f64,
        m: Complex64,
        terms: usize,
    ) -> (Vec<InterfaceCoefficients>, Vec<InterfaceCoefficients>) => interface_coefficients_body
}

#[inline(always)]
fn interface_coefficients_body(
    x: f64,
    m: Complex64,
    terms: usize,
) -> (Vec<InterfaceCoefficients>, Vec<InterfaceCoefficients>) {
    let xc = Complex64::new(x, 0.0);
    // y = m x as an unevaluated sum y + y_lo (exact products by FMA). Rounding y to a double moves
    // it by ε|y| ~ 1.5e-11 at |y| = 1.3e5, which shifts the phases e^{±iy} (and D_n(y)) by as much;
    // a_n of the sphere actually asked for needs y to better than that.
    let two_prod = |a: f64| {
        let p = a * x;
        (p, a.mul_add(x, -p))
    };
    let ((yr, yr_lo), (yi, yi_lo)) = (two_prod(m.re), two_prod(m.im));
    let y = Complex64::new(yr, yi);
    let y_lo = Complex64::new(yr_lo, yi_lo);
    let inv_y = Reciprocal::new_dd(y, y_lo);
    let dpsi_x = log_derivative_psi(xc, terms);
    let dpsi_y = log_derivative_psi_dd(y, &inv_y, terms);
    let big_im = y.im >= 1.0;

    // e^{2iy} = e^{2iy_hi} e^{2iy_lo}; e^{2i(y−x)} = e^{2iy} e^{−2ix} (no rounded y − x).
    let e2iy = Scaled::exp(2.0 * I * y).mul((2.0 * I * y_lo).exp());
    let e2iy_value = e2iy.value();
    let phase_x = Complex64::from_polar(1.0, -2.0 * x); // e^{−2ix}
    let e2i_y_minus_x = e2iy.mul(phase_x);

    // n = 0: ξ⁽¹⁾_0 = −i e^{iz}, ξ⁽²⁾_0 = i e^{−iz}, ψ_0 = sin z.
    let mut d1x = I;
    let mut d1y = I;
    let mut d2y = -I;
    let mut a_x = Scaled::new(-I); // ξ⁽¹⁾_n(x) e^{−ix}
    let mut b_y = Scaled::new(I); // ξ⁽²⁾_n(y) e^{iy}
    let mut c_over_b = Scaled::new(Complex64::new(-1.0, 0.0)); // ξ⁽¹⁾_n(y)/ξ⁽²⁾_n(y) e^{−2iy}
                                                               // ψ_0(x)/ξ⁽¹⁾_0(x) = i sin x e^{−ix}
    let mut psi_over_xi_x = Scaled::new(I * x.sin() * Complex64::from_polar(1.0, -x));
    // ψ_0(y)/ξ⁽²⁾_0(y) = −i e^{iy} sin y = (1 − e^{2iy})/2 (the second form when e^{2iy} is small)
    let s0 = if big_im {
        (1.0 - e2iy_value) * 0.5
    } else {
        let sin_y = y.sin() * y_lo.cos() + y.cos() * y_lo.sin();
        -I * (I * y).exp() * (I * y_lo).exp() * sin_y
    };
    let mut psi_over_xi_y = Scaled::new(s0);
    // 1/(ψ_0 ξ⁽²⁾_0)(y) = 2 e^{2iy}/(e^{2iy} − 1), used only when big_im.
    let mut inv_psi_xi2_y = if big_im {
        e2iy.mul(2.0 / (e2iy_value - 1.0))
    } else {
        Scaled::new(Complex64::new(0.0, 0.0))
    };

    let mut tm = Vec::with_capacity(terms);
    let mut te = Vec::with_capacity(terms);
    let inv_m = 1.0 / m;
    // Δ = γ/y − β/x: TM (β, γ) = (1, 1/m) gives (1 − m²)/(m² x), formed as (1 − m)(1 + m) so that
    // m → 1 keeps its digits; TE (1/m, 1) gives exactly 0.
    let delta_tm = (1.0 - m) * (1.0 + m) / (m * m * x);
    for n in 1..=terms {
        let nf = n as f64;
        let nx = nf / x; // correctly rounded: no systematic phase drift (riccati::Reciprocal)
        let ny = inv_y.times(nf);

        let rho1x = nx - d1x; // ξ⁽¹⁾_n/ξ⁽¹⁾_{n−1} at x
        d1x = 1.0 / rho1x - nx;
        let g_x = psi_step(dpsi_x[n], Complex64::new(nx, 0.0));
        let t_prev = psi_over_xi_x;
        psi_over_xi_x = psi_over_xi_x.mul(g_x / rho1x);
        a_x = a_x.mul(rho1x);

        let rho1y = ny - d1y;
        d1y = 1.0 / rho1y - ny;
        // ξ⁽²⁾ has zeros in the upper half plane (e.g. ξ⁽²⁾_1(i) = 0, hit by m = 1000i, x = 1e-3):
        // an exact zero ratio is moved off by 1e-140; every quantity below is continuous there
        // (den ∝ 1/ρ, ξ⁽²⁾ den finite) and only exact 0 would give ∞/∞.
        let rho2y = nonzero(ny - d2y);
        let g_y = psi_step(dpsi_y[n], ny);
        d2y = if big_im {
            inv_psi_xi2_y = inv_psi_xi2_y.div(g_y * rho2y);
            dpsi_y[n] - I * inv_psi_xi2_y.value()
        } else {
            1.0 / rho2y - ny
        };
        b_y = b_y.mul(rho2y);
        c_over_b = c_over_b.mul(rho1y / rho2y);
        let s_prev = psi_over_xi_y;
        psi_over_xi_y = psi_over_xi_y.mul(g_y / rho2y);

        let u = a_x.mantissa();
        let u = u / u.norm();
        let ratio_x = phase_x * u.conj() * u.conj(); // ξ⁽²⁾(x)/ξ⁽¹⁾(x), |·| = 1
        let ratio_y = e2iy.mul_s(c_over_b); // ξ⁽¹⁾(y)/ξ⁽²⁾(y)
        let ab = a_x.mul_s(b_y);

        // Every D enters as D_n + n/z = ξ_{n−1}/ξ_n = 1/ρ_n plus n·Δ, Δ = γ/y − β/x, so the
        // leading −n/z terms that cancel between x and y (exactly, for TE) are never formed:
        // for x = 1e-6 that cancellation alone would cost x² = 1e-12 of relative accuracy.
        let one = |beta: Complex64, gamma: Complex64, delta: Complex64| {
            let nd = nf * delta;
            let den = nonzero(beta / rho1x - gamma / rho2y + nd); // β D1x − γ D2y
            let num22 = gamma / rho2y - beta / rho1x.conj() - nd; // γ D2y − β D2x
            let num11 = gamma / rho1y - beta / rho1x - nd; // γ D1y − β D1x
            let r22 = ratio_x * num22 / den;
            // β ψ'(x)/ψ_{n−1}(x) − γ D2y ψ_n(x)/ψ_{n−1}(x), with ψ_n'/ψ_{n−1} = 1 − (n/x) g_x
            let f22 = beta - gamma * g_x / rho2y + nd * g_x;
            let one_minus_r22 = t_prev.mul(2.0 * f22 / (rho1x * den)).value();
            let r11 = ratio_y.mul(num11 / den).value();
            // β D1x ψ_n(y)/ψ_{n−1}(y) − γ ψ_n'(y)/ψ_{n−1}(y)
            let f11 = beta * g_y / rho1x - gamma + nd * g_y;
            let omr11 = s_prev.mul(2.0 * f11 / (rho2y * den));
            let abd = ab.mul(den);
            let t = e2i_y_minus_x.div_s(abd.mul_s(abd)).mul(-4.0 * beta * gamma);
            InterfaceCoefficients {
                r22,
                one_minus_r22,
                r11,
                one_minus_r11: omr11.value(),
                t21t12: t.value(),
                transmitted_all: t.div_s(omr11).value(),
            }
        };
        tm.push(one(Complex64::new(1.0, 0.0), inv_m, delta_tm));
        te.push(one(
            inv_m,
            Complex64::new(1.0, 0.0),
            Complex64::new(0.0, 0.0),
        ));
    }
    (tm, te)
}

/// `z`, or 1e-140 if |z| < 1e-140: a divisor that must not be 0 (num-complex division forms
/// |z|², so a smaller stand-in would underflow to 0 again).
#[inline]
fn nonzero(z: Complex64) -> Complex64 {
    if z.norm() < 1e-140 {
        Complex64::new(1e-140, 0.0)
    } else {
        z
    }
}

/// ψ_n/ψ_{n−1} = 1/(Dψ_n + n/z) (from ψ_{n−1}/ψ_n = D_n + n/z); 0 where ψ_n = 0 (D = ∞).
#[inline]
fn psi_step(d: Complex64, nz: Complex64) -> Complex64 {
    if !d.is_finite() {
        return Complex64::new(0.0, 0.0);
    }
    let mut s = d + nz;
    if s.norm() == 0.0 {
        s = Complex64::new(1e-300, 0.0);
    }
    1.0 / s
}
