//! Log-derivatives of the Riccati–Bessel function ψ_n(z) = z j_n(z) (Bohren & Huffman 1983 §4.8).

use num_complex::Complex64;

/// The double-double 1/z of the crate (`mie::riccati`): n/z = n·hi + n·lo rounded once, so the
/// long neutral recurrences carry no systematic phase drift.
pub(crate) type Reciprocal = crate::mie::riccati::Recip<Complex64>;

/// Smallest value used in place of an exact zero in a divisor (modified Lentz, Press et al. §5.2).
const TINY: f64 = 1e-300;

/// ψ_{n−1}/ψ_n = D_n + n/z as a continued fraction (from ψ_{n+1} = (2n+1)/z ψ_n − ψ_{n−1}):
/// r_n = (2n+1)/z − 1/((2n+3)/z − 1/((2n+5)/z − …)), evaluated by modified Lentz.
/// Used only where n > |z| + O(|z|^{1/3}), where it converges in a few dozen steps.
#[inline(always)]
fn psi_ratio_lentz(n: usize, inv_z: &Reciprocal) -> Complex64 {
    let b = |k: usize| inv_z.times((2 * (n + k) + 1) as f64);
    let mut f = b(0);
    if f.norm() == 0.0 {
        f = Complex64::new(TINY, 0.0);
    }
    let mut c = f;
    let mut d = Complex64::new(0.0, 0.0);
    for k in 1..100_000 {
        d = b(k) - d;
        if d.norm() == 0.0 {
            d = Complex64::new(TINY, 0.0);
        }
        c = b(k) - 1.0 / c;
        if c.norm() == 0.0 {
            c = Complex64::new(TINY, 0.0);
        }
        d = 1.0 / d;
        let delta = c * d;
        f *= delta;
        if (delta - 1.0).norm() < 1e-17 {
            break;
        }
    }
    f
}

/// D_n(z) = ψ_n'(z)/ψ_n(z) for n = 0..=n_max, by the downward recurrence
/// D_{n−1} = n/z − 1/(D_n + n/z) (BH 4.89).
///
/// Downward is the stable direction for ψ: above the turning point n ≈ |z| ψ_n is the minimal
/// solution and an error in D_n is damped by (ψ_n/ψ_{n−1})² at each step down; below it, the
/// recurrence is neutral. The start sits above both n_max and |z| (by 16 + 4|z|^{1/3}, beyond the
/// turning region), and its value is exact (Lentz), so no start error has to be damped at all.
pub(crate) fn log_derivative_psi(z: Complex64, n_max: usize) -> Vec<Complex64> {
    log_derivative_psi_dd(z, &Reciprocal::new(z), n_max)
}

crate::simd::fma_dispatch! {
    /// As [`log_derivative_psi`], for z = z_hi + z_lo known beyond double precision through
    /// `inv_z`.
    pub(crate) fn log_derivative_psi_dd(
        z: Complex64,
        inv_z: &Reciprocal,
        n_max: usize,
    ) -> Vec<Complex64> => log_derivative_psi_dd_body
}

#[inline(always)]
fn log_derivative_psi_dd_body(z: Complex64, inv_z: &Reciprocal, n_max: usize) -> Vec<Complex64> {
    let abs_z = z.norm();
    let start = n_max.max(abs_z.ceil() as usize) + 16 + (4.0 * abs_z.cbrt()).ceil() as usize;
    let mut d = psi_ratio_lentz(start, inv_z) - inv_z.times(start as f64);
    let mut out = vec![Complex64::new(0.0, 0.0); n_max + 1];
    for n in (1..=start).rev() {
        if n <= n_max {
            out[n] = d;
        }
        let nz = inv_z.times(n as f64);
        let mut s = d + nz;
        if s.norm() == 0.0 {
            s = Complex64::new(TINY, 0.0);
        }
        d = nz - 1.0 / s;
    }
    out[0] = d;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lentz_matches_downward_and_closed_form() {
        // D_0(z) = cot z, D_1(z) = −1/z + 1/(1/z − cot z) (BH 4.89 with n = 1).
        for &z in &[
            Complex64::new(0.7, 0.0),
            Complex64::new(13.3, 0.0),
            Complex64::new(5.0, 3.0),
            Complex64::new(150.0, 150.0),
        ] {
            let d = log_derivative_psi(z, 40);
            let cot = z.cos() / z.sin();
            assert!(
                (d[0] - cot).norm() < 1e-13 * cot.norm().max(1.0),
                "{z}: {}",
                d[0]
            );
            let d1 = -1.0 / z + 1.0 / (1.0 / z - cot);
            assert!((d[1] - d1).norm() < 1e-13 * d1.norm().max(1.0), "{z}");
        }
    }

    #[test]
    fn no_phase_drift_over_long_real_recurrences() {
        // A systematic rounding of 1/z gives ~ε z relative error at n = 0 (3e-12 at z = 13317);
        // independent roundings give ~√z ε.
        for &z in &[13317.0f64, 133170.0, 1331700.0] {
            let d = log_derivative_psi(Complex64::new(z, 0.0), 2);
            let cot = z.cos() / z.sin();
            let err = (d[0].re - cot).abs() / cot.abs().max(1.0);
            assert!(err < 1e-15 * z.sqrt(), "z = {z}: relative error {err:.2e}");
        }
    }
}
