//! The Airy function Ai(x) and its derivative Ai'(x) for real x, and the zeros a_k, a'_k.
//!
//! - |x| ≤ [`X_BESSEL`]: from real-order Bessel functions of order 1/3 and 2/3 (`puruspe`,
//!   Temme's series and Steed's continued fractions): DLMF 9.6.1–9.6.2 for x > 0,
//!   `Ai(x) = √(x/3) K_{1/3}(ζ)/π`, `Ai'(x) = −x K_{2/3}(ζ)/(π√3)`, and DLMF 9.6.6–9.6.7 for
//!   x < 0 written with Y instead of J_{−ν}: `Ai(−z) = (√z/2)[J_{1/3}(ζ) − Y_{1/3}(ζ)/√3]`,
//!   `Ai'(−z) = (z/2)[J_{2/3}(ζ) + Y_{2/3}(ζ)/√3]`, ζ = (2/3)|x|^{3/2}.
//! - |x| < [`X_SERIES`]: the Maclaurin series (DLMF 9.4.1), since the Bessel forms take ζ → 0.
//! - |x| > [`X_BESSEL`]: the asymptotic expansions DLMF 9.7.5–9.7.6 (x > 0) and 9.7.9–9.7.10
//!   (x < 0) in powers of 1/ζ with u_k, v_k (DLMF 9.7.2). At |x| = 12 (ζ = 27.7) the smallest term
//!   is ~e^{−2ζ} ≈ 1e-24, so the series is summed until its terms fall below 1e-17 of the sum.
//!
//! Ai underflows to 0 for x ≳ 104 (e^{−ζ} < 1e-308); that is returned as 0, not an error.
//! Checked against mpmath (references/airy_mpmath.py) and the tabulated zeros and values
//! (Abramowitz & Stegun Tables 10.11, 10.13; tests/airy_function.rs).

use crate::error::{GlareError, Result};

/// Below this |x| the Maclaurin series is used.
pub const X_SERIES: f64 = 0.25;
/// Above this |x| the asymptotic expansions are used.
pub const X_BESSEL: f64 = 12.0;

const SQRT3: f64 = 1.732_050_807_568_877_2;
const PI: f64 = std::f64::consts::PI;

/// Ai(0) = 1/(3^{2/3} Γ(2/3)) (DLMF 9.2.3), Ai'(0) = −1/(3^{1/3} Γ(1/3)) (DLMF 9.2.4).
pub fn ai0() -> (f64, f64) {
    (
        1.0 / (3f64.powf(2.0 / 3.0) * puruspe::gamma(2.0 / 3.0)),
        -1.0 / (3f64.cbrt() * puruspe::gamma(1.0 / 3.0)),
    )
}

/// Ai(x) and Ai'(x). Errors only for a non-finite x.
pub fn airy_ai(x: f64) -> Result<(f64, f64)> {
    if !x.is_finite() {
        return Err(GlareError::invalid(
            "airy argument",
            x,
            "a finite real number",
        ));
    }
    let ax = x.abs();
    Ok(if ax < X_SERIES {
        maclaurin(x)
    } else if ax <= X_BESSEL {
        bessel_form(x)
    } else if x > 0.0 {
        asymptotic_positive(x)
    } else {
        asymptotic_negative(-x)
    })
}

/// DLMF 9.4.1: Ai(x) = Ai(0) f(x) + Ai'(0) g(x), f = Σ 3^k (1/3)_k x^{3k}/(3k)!,
/// g = Σ 3^k (2/3)_k x^{3k+1}/(3k+1)!; differentiated term by term for Ai'.
fn maclaurin(x: f64) -> (f64, f64) {
    let (c1, c2) = ai0();
    let x3 = x * x * x;
    // f, g and their derivatives by the ratio of successive terms.
    let (mut tf, mut tg) = (1.0, x);
    let (mut f, mut g) = (1.0, x);
    let (mut df, mut dg) = (0.0, 1.0);
    for k in 1..40 {
        let kf = k as f64;
        tf *= x3 / ((3.0 * kf - 1.0) * (3.0 * kf));
        tg *= x3 / ((3.0 * kf) * (3.0 * kf + 1.0));
        f += tf;
        g += tg;
        if x != 0.0 {
            df += 3.0 * kf * tf / x;
            dg += (3.0 * kf + 1.0) * tg / x;
        }
        if tf.abs() < 1e-18 * f.abs() && tg.abs() <= 1e-18 * g.abs().max(f64::MIN_POSITIVE) {
            break;
        }
    }
    (c1 * f + c2 * g, c1 * df + c2 * dg)
}

/// DLMF 9.6.1–9.6.2 and 9.6.6–9.6.7 with puruspe's Bessel functions (X_SERIES ≤ |x| ≤ X_BESSEL,
/// where puruspe's arguments ζ ∈ [0.083, 27.7] are inside its convergent range).
fn bessel_form(x: f64) -> (f64, f64) {
    let ax = x.abs();
    let root = ax.sqrt();
    let zeta = 2.0 / 3.0 * ax * root;
    if x > 0.0 {
        let (_, k13, _, _) = puruspe::besselik(1.0 / 3.0, zeta);
        let (_, k23, _, _) = puruspe::besselik(2.0 / 3.0, zeta);
        (root * k13 / (PI * SQRT3), -x * k23 / (PI * SQRT3))
    } else {
        let (j13, y13, _, _) = puruspe::besseljy(1.0 / 3.0, zeta);
        let (j23, y23, _, _) = puruspe::besseljy(2.0 / 3.0, zeta);
        (
            0.5 * root * (j13 - y13 / SQRT3),
            0.5 * ax * (j23 + y23 / SQRT3),
        )
    }
}

/// Terms u_k, v_k of DLMF 9.7.2: u_k = (6k−5)(6k−3)(6k−1)/((2k−1)·216·k) u_{k−1},
/// v_k = −(6k+1)/(6k−1) u_k, u_0 = v_0 = 1. Returns the sums of (±1)^k u_k/ζ^k and v_k/ζ^k
/// split into even and odd k, each with its sign (−1)^{⌊k/2⌋} (for x < 0) or (−1)^k (x > 0).
struct Series {
    u_even: f64,
    u_odd: f64,
    v_even: f64,
    v_odd: f64,
}

fn series(zeta: f64, alternate_all: bool) -> Series {
    let mut s = Series {
        u_even: 1.0,
        u_odd: 0.0,
        v_even: 1.0,
        v_odd: 0.0,
    };
    let mut u = 1.0;
    let mut power = 1.0; // ζ^{-k}
    let mut last = f64::INFINITY;
    for k in 1..60 {
        let kf = k as f64;
        u *= (6.0 * kf - 5.0) * (6.0 * kf - 3.0) * (6.0 * kf - 1.0)
            / ((2.0 * kf - 1.0) * 216.0 * kf);
        let v = -(6.0 * kf + 1.0) / (6.0 * kf - 1.0) * u;
        power /= zeta;
        let (tu, tv) = (u * power, v * power);
        // The series is asymptotic: stop at the smallest term.
        if tu.abs() > last {
            break;
        }
        last = tu.abs();
        let sign = if alternate_all {
            if k % 2 == 0 {
                1.0
            } else {
                -1.0
            }
        } else if (k / 2) % 2 == 0 {
            1.0
        } else {
            -1.0
        };
        if k % 2 == 0 {
            s.u_even += sign * tu;
            s.v_even += sign * tv;
        } else {
            s.u_odd += sign * tu;
            s.v_odd += sign * tv;
        }
        if tu.abs() < 1e-17 && tv.abs() < 1e-17 {
            break;
        }
    }
    s
}

/// DLMF 9.7.5–9.7.6: Ai(x) ~ e^{−ζ}/(2√π x^{1/4}) Σ (−1)^k u_k ζ^{−k},
/// Ai'(x) ~ −x^{1/4} e^{−ζ}/(2√π) Σ (−1)^k v_k ζ^{−k}.
fn asymptotic_positive(x: f64) -> (f64, f64) {
    let zeta = 2.0 / 3.0 * x * x.sqrt();
    let s = series(zeta, true);
    let e = (-zeta).exp() / (2.0 * PI.sqrt());
    let q = x.powf(0.25);
    (e / q * (s.u_even + s.u_odd), -e * q * (s.v_even + s.v_odd))
}

/// DLMF 9.7.9–9.7.10 at −z (z > 0), with χ = ζ − π/4:
/// Ai(−z) ~ [cos χ Σ_k (−1)^k u_{2k} ζ^{−2k} + sin χ Σ_k (−1)^k u_{2k+1} ζ^{−2k−1}]/(√π z^{1/4}),
/// Ai'(−z) ~ z^{1/4}[sin χ Σ_k (−1)^k v_{2k} ζ^{−2k} − cos χ Σ_k (−1)^k v_{2k+1} ζ^{−2k−1}]/√π.
fn asymptotic_negative(z: f64) -> (f64, f64) {
    let zeta = 2.0 / 3.0 * z * z.sqrt();
    let s = series(zeta, false);
    let chi = zeta - 0.25 * PI;
    let (sin, cos) = chi.sin_cos();
    let q = z.powf(0.25);
    let norm = 1.0 / PI.sqrt();
    (
        norm / q * (cos * s.u_even + sin * s.u_odd),
        norm * q * (sin * s.v_even - cos * s.v_odd),
    )
}

/// Largest k accepted by [`ai_zero`] and [`ai_prime_zero`].
pub const MAX_ZERO_INDEX: usize = 100_000;

fn check_zero_index(k: usize) -> Result<()> {
    if k == 0 || k > MAX_ZERO_INDEX {
        return Err(GlareError::invalid(
            "zero index k",
            k,
            format!("1 ≤ k ≤ {MAX_ZERO_INDEX}"),
        ));
    }
    Ok(())
}

/// The k-th zero a_k of Ai (k = 1, 2, …; a_1 = −2.338107…): DLMF 9.9.6 with T(t) of 9.9.18 as
/// the start, polished by Newton's method on Ai.
pub fn ai_zero(k: usize) -> Result<f64> {
    check_zero_index(k)?;
    let t = 3.0 * PI / 8.0 * (4.0 * k as f64 - 1.0);
    let t2 = 1.0 / (t * t);
    let mut a = -t.powf(2.0 / 3.0) * (1.0 + t2 * (5.0 / 48.0 - t2 * 5.0 / 36.0));
    for _ in 0..8 {
        let (f, df) = airy_ai(a)?;
        let step = f / df;
        a -= step;
        if step.abs() < 1e-16 * a.abs() {
            break;
        }
    }
    Ok(a)
}

/// The k-th zero a'_k of Ai' (k = 1, 2, …; a'_1 = −1.018793…, where Ai has its maximum):
/// DLMF 9.9.7 with U(t) of 9.9.19 as the start, polished by Newton's method on Ai'
/// (Ai'' = x Ai, DLMF 9.2.1).
pub fn ai_prime_zero(k: usize) -> Result<f64> {
    check_zero_index(k)?;
    let t = 3.0 * PI / 8.0 * (4.0 * k as f64 - 3.0);
    let t2 = 1.0 / (t * t);
    let mut a = -t.powf(2.0 / 3.0) * (1.0 - t2 * (7.0 / 48.0 - t2 * 35.0 / 288.0));
    for _ in 0..8 {
        let (f, df) = airy_ai(a)?;
        let step = df / (a * f);
        a -= step;
        if step.abs() < 1e-16 * a.abs() {
            break;
        }
    }
    Ok(a)
}
