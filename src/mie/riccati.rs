//! Riccati–Bessel functions ψ_n(x) = x j_n(x), χ_n(x) = −x y_n(x), ξ_n = ψ_n − iχ_n
//! (Bohren & Huffman 1983, §4.8) and the logarithmic derivative D_n(z) = ψ_n'(z)/ψ_n(z).

use num_complex::Complex64;

/// Start index of the downward recurrence for D_n(z) that gives full double precision for every
/// n ≤ `n_max`.
///
/// Why: an error in the start value is damped, going down, by the ratio of the minimal to the
/// dominant solution, ψ_n/χ_n. Above the turning point, n = |z| + t·(|z|/2)^{1/3}, that ratio is
/// ≈ exp(−(4/3)(2^{1/3} t')^{3/2}) (Airy asymptotics of J_ν(ν + τν^{1/3}), Abramowitz & Stegun
/// 9.3.23); a damping of 1e-19 needs n − |z| ≳ 7.5 |z|^{1/3}. We start 8 |z|^{1/3} + 20 above
/// max(n_max, |z|). The popular |z| + 16 gives only ~16/|z|^{1/3} of that distance, which is
/// < 1.6 for |z| > 1000 and leaves ~1e-9 errors there (tested in `tests/mie_stability.rs`).
pub fn downward_start(z_abs: f64, n_max: usize) -> usize {
    let base = (n_max as f64).max(z_abs);
    (base + 8.0 * z_abs.cbrt() + 20.0).ceil() as usize
}

/// 1/x as an unevaluated sum hi + lo (double-double), so (2n+1)/x = (2n+1)·hi + (2n+1)·lo is
/// correct to rounding at every n. A plain rounded 1/x reused at every step is a systematic
/// error: it computes the recurrence for x(1 + ε), which moves ψ_n's phase by ~xε (1e-12 at
/// x = 1e4, and Q_back at m → 1 is 1e4 times more sensitive still).
#[derive(Clone, Copy)]
pub(crate) struct RecipReal {
    hi: f64,
    lo: f64,
}

impl RecipReal {
    pub(crate) fn new(x: f64) -> Self {
        let hi = 1.0 / x;
        let lo = (-hi).mul_add(x, 1.0) / x; // exact residual by FMA
        RecipReal { hi, lo }
    }
    /// 1/(m x) from 1/m and 1/x, each double-double (the real form of
    /// [`RecipComplex::of_product`]).
    pub(crate) fn of_product(m: f64, x: f64) -> Self {
        let rm = RecipReal::new(m);
        let rx = RecipReal::new(x);
        let (hi, e) = two_prod(rm.hi, rx.hi);
        RecipReal {
            hi,
            lo: e + rm.hi * rx.lo + rm.lo * rx.hi,
        }
    }
    pub(crate) fn value(self) -> f64 {
        self.hi + self.lo
    }
    /// w/x for an integer-valued w, rounded once (FMA). Hot loops are compiled with FMA
    /// enabled (see [`has_fma`]); elsewhere `mul_add` is a correct but slower libm call.
    #[inline(always)]
    pub(crate) fn times(self, w: f64) -> f64 {
        w.mul_add(self.hi, w * self.lo)
    }
}

/// 1/w with one division (num-complex's `inv` divides twice).
#[inline(always)]
pub(crate) fn recip(w: Complex64) -> Complex64 {
    let s = 1.0 / w.norm_sqr();
    Complex64::new(w.re * s, -w.im * s)
}

/// Error-free product: a·b = p + e exactly.
#[inline(always)]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// Error-free sum: a + b = s + e exactly (Knuth).
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// 1/z as hi + lo for complex z (see [`RecipReal`]).
#[derive(Clone, Copy)]
pub(crate) struct RecipComplex {
    hi: Complex64,
    lo: Complex64,
}

impl RecipComplex {
    pub(crate) fn new(z: Complex64) -> Self {
        let hi = z.inv();
        // residual r = 1 − z·hi, computed exactly up to the final additions
        let (a, ea) = two_prod(z.re, hi.re);
        let (b, eb) = two_prod(z.im, hi.im);
        let (c, ec) = two_prod(z.re, hi.im);
        let (d, ed) = two_prod(z.im, hi.re);
        let (s, es) = two_sum(a, -b);
        let r_re = (1.0 - s) - es - ea + eb;
        let (t, et) = two_sum(c, d);
        let r_im = -(t + et + ec + ed);
        RecipComplex {
            hi,
            lo: Complex64::new(r_re, r_im) * hi,
        }
    }
    /// 1/(m x) from 1/m and 1/x, each double-double.
    pub(crate) fn of_product(m: Complex64, x: f64) -> Self {
        let rm = RecipComplex::new(m);
        let rx = RecipReal::new(x);
        let (hr, er) = two_prod(rm.hi.re, rx.hi);
        let (hi_, ei) = two_prod(rm.hi.im, rx.hi);
        let lo = Complex64::new(er, ei) + rm.hi * rx.lo + rm.lo * rx.hi;
        RecipComplex {
            hi: Complex64::new(hr, hi_),
            lo,
        }
    }
    #[inline(always)]
    pub(crate) fn times(self, w: f64) -> Complex64 {
        Complex64::new(
            w.mul_add(self.hi.re, w * self.lo.re),
            w.mul_add(self.hi.im, w * self.lo.im),
        )
    }
    pub(crate) fn value(self) -> Complex64 {
        self.hi + self.lo
    }
}

/// D_n(z) for n = 0 … n_max (index n), from the ratios of [`psi_ratios`]:
/// D_n = (n+1)/z − ψ_{n+1}/ψ_n (Bohren & Huffman (4.89) rewritten for the ratio).
pub fn log_derivative(z: Complex64, n_max: usize) -> Vec<Complex64> {
    log_derivative_from(z, n_max, downward_start(z.norm(), n_max))
}

/// As [`log_derivative`] with an explicit start index (raised to n_max + 1 if lower).
// Hidden: it exists for the tests that show what a too-low start (the popular |z| + 16) costs;
// users want `log_derivative`, whose start is always sufficient.
#[doc(hidden)]
pub fn log_derivative_from(z: Complex64, n_max: usize, start: usize) -> Vec<Complex64> {
    let rho = psi_ratios_from(z, n_max, start);
    let z_inv = RecipComplex::new(z);
    (0..=n_max)
        .map(|n| z_inv.times(n as f64 + 1.0) - rho[n])
        .collect()
}

/// ρ_n(z) = ψ_{n+1}(z)/ψ_n(z) for n = 0 … n_max (index n), by the downward recurrence
/// ρ_{n−1} = 1/((2n+1)/z − ρ_n) (from ψ_{n+1} + ψ_{n−1} = (2n+1)/z ψ_n, Bohren & Huffman (4.11)),
/// stable because ψ_n is the minimal solution for n > |z|; started at [`downward_start`].
pub fn psi_ratios(z: Complex64, n_max: usize) -> Vec<Complex64> {
    psi_ratios_from(z, n_max, downward_start(z.norm(), n_max))
}

/// As [`psi_ratios`] with an explicit start index. The start value is the large-n asymptote
/// ρ_n ≈ z/(2n+3) (ψ_n ∝ z^{n+1}/(2n+1)!!).
// Hidden for the reason of `log_derivative_from`.
#[doc(hidden)]
pub fn psi_ratios_from(z: Complex64, n_max: usize, start: usize) -> Vec<Complex64> {
    #[cfg(target_arch = "x86_64")]
    if has_fma() {
        // SAFETY: FMA support was detected at run time.
        return unsafe { psi_ratios_fma(z, n_max, start) };
    }
    psi_ratios_body(z, n_max, start)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn psi_ratios_fma(z: Complex64, n_max: usize, start: usize) -> Vec<Complex64> {
    psi_ratios_body(z, n_max, start)
}

#[inline(always)]
fn psi_ratios_body(z: Complex64, n_max: usize, start: usize) -> Vec<Complex64> {
    let start = start.max(n_max + 1);
    let z_inv = RecipComplex::new(z);
    let mut rho = vec![Complex64::new(0.0, 0.0); n_max + 1];
    let mut r = z / (2.0 * start as f64 + 3.0);
    for n in (1..=start).rev() {
        // r holds ρ_n; compute ρ_{n−1}.
        r = recip(z_inv.times(2.0 * n as f64 + 1.0) - r);
        if n - 1 <= n_max {
            rho[n - 1] = r;
        }
    }
    rho
}

/// Ratios for a real argument: ρ_n(x) = ψ_{n+1}(x)/ψ_n(x), n = 0 … n_max, as in [`psi_ratios`].
pub fn psi_ratios_real(x: f64, n_max: usize) -> Vec<f64> {
    let mut rho = vec![0.0; n_max + 1];
    let mut rho_z = Vec::new();
    let mut diff = Vec::new();
    sweep(x, None, n_max, &mut rho, &mut rho_z, &mut diff);
    rho
}

/// Δ_n = ρ_n(x) − ρ_n(mx), n = 0 … n_max, without the cancellation of the plain difference when
/// m → 1: subtracting the recurrences of [`psi_ratios`] at x and mx gives
/// Δ_{n−1} = ((2n+1)(1/m − 1)/x + Δ_n) ρ_{n−1}(x) ρ_{n−1}(mx), with 1/m − 1 = (1 − m)/m exact
/// to rounding.
pub fn psi_ratio_difference(x: f64, m: Complex64, n_max: usize) -> Vec<Complex64> {
    let mut rho = vec![0.0; n_max + 1];
    let mut rho_z = vec![Complex64::new(0.0, 0.0); n_max + 1];
    let mut diff = vec![Complex64::new(0.0, 0.0); n_max + 1];
    sweep(x, Some(m), n_max, &mut rho, &mut rho_z, &mut diff);
    diff
}

/// |m − 1| below which Δ_n is carried by its own recurrence (above, ρ(x) − ρ(mx) is exact
/// enough: the difference is O(1), and the small-x cancellation is handled by the caller).
const NEAR_ONE: f64 = 0.25;

/// One downward sweep for ρ_n(x), and with `m` also ρ_n(mx) and Δ_n = ρ_n(x) − ρ_n(mx), all
/// from one start index above max(n_max, x, |mx|). Outputs have length n_max + 1.
pub(crate) fn sweep(
    x: f64,
    m: Option<Complex64>,
    n_max: usize,
    rho_x: &mut [f64],
    rho_z: &mut [Complex64],
    diff: &mut [Complex64],
) {
    #[cfg(target_arch = "x86_64")]
    if has_fma() {
        // SAFETY: FMA support was detected at run time.
        return unsafe { sweep_fma(x, m, n_max, rho_x, rho_z, diff) };
    }
    sweep_body(x, m, n_max, rho_x, rho_z, diff)
}

/// Whether the CPU has FMA: `mul_add` (used for the double-double products) is then one
/// instruction instead of a libm call, and the hot loops are compiled for it.
#[inline]
pub(crate) fn has_fma() -> bool {
    crate::simd::active() != crate::simd::Isa::Portable
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn sweep_fma(
    x: f64,
    m: Option<Complex64>,
    n_max: usize,
    rho_x: &mut [f64],
    rho_z: &mut [Complex64],
    diff: &mut [Complex64],
) {
    sweep_body(x, m, n_max, rho_x, rho_z, diff)
}

#[inline(always)]
fn sweep_body(
    x: f64,
    m: Option<Complex64>,
    n_max: usize,
    rho_x: &mut [f64],
    rho_z: &mut [Complex64],
    diff: &mut [Complex64],
) {
    let z_abs = m.map_or(x, |m| m.norm() * x).max(x);
    let start = downward_start(z_abs, n_max).max(n_max + 1);
    let x_inv = RecipReal::new(x);
    let denom = 2.0 * start as f64 + 3.0;
    let mut r_x = x / denom;
    match m {
        None => {
            for n in (1..=start).rev() {
                r_x = 1.0 / (x_inv.times(2.0 * n as f64 + 1.0) - r_x);
                if n - 1 <= n_max {
                    rho_x[n - 1] = r_x;
                }
            }
        }
        Some(m) => {
            let z = m * x;
            let z_inv = RecipComplex::of_product(m, x);
            let one = Complex64::new(1.0, 0.0);
            let delta = (one - m) / m; // 1/m − 1
            let mut r_z = z / denom;
            if (m - one).norm() >= NEAR_ONE {
                // Far from m = 1 the plain difference loses nothing. (A Miller form on
                // unnormalised ψ, with a multiply–add chain instead of the division, was tried:
                // no faster here and 10–25× less accurate at the resonant n ≈ x of x = 1e4.)
                for n in (1..=start).rev() {
                    let w = 2.0 * n as f64 + 1.0;
                    r_x = 1.0 / (x_inv.times(w) - r_x);
                    r_z = recip(z_inv.times(w) - r_z);
                    if n - 1 <= n_max {
                        rho_x[n - 1] = r_x;
                        rho_z[n - 1] = r_z;
                        diff[n - 1] = r_x - r_z;
                    }
                }
                return;
            }
            let mut d = (one - m) * (x / denom);
            for n in (1..=start).rev() {
                let w = 2.0 * n as f64 + 1.0;
                let w_x = x_inv.times(w);
                r_x = 1.0 / (w_x - r_x);
                r_z = recip(z_inv.times(w) - r_z);
                d = (delta * w_x + d) * r_z * r_x;
                if n - 1 <= n_max {
                    rho_x[n - 1] = r_x;
                    rho_z[n - 1] = r_z;
                    diff[n - 1] = d;
                }
            }
        }
    }
}

/// [`sweep`] for a real m > 0 (Im m = 0): ρ_n(mx) and Δ_n are then real, so the complex
/// reciprocals become real divisions. Same start index, same double-double 1/x and 1/(mx) (the
/// phase-drift argument of [`RecipReal`] holds for mx as for x), same Δ_n recurrence near m = 1.
pub(crate) fn sweep_real(
    x: f64,
    m: f64,
    n_max: usize,
    rho_x: &mut [f64],
    rho_z: &mut [f64],
    diff: &mut [f64],
) {
    #[cfg(target_arch = "x86_64")]
    if has_fma() {
        // SAFETY: FMA support was detected at run time.
        return unsafe { sweep_real_fma(x, m, n_max, rho_x, rho_z, diff) };
    }
    sweep_real_body(x, m, n_max, rho_x, rho_z, diff)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn sweep_real_fma(
    x: f64,
    m: f64,
    n_max: usize,
    rho_x: &mut [f64],
    rho_z: &mut [f64],
    diff: &mut [f64],
) {
    sweep_real_body(x, m, n_max, rho_x, rho_z, diff)
}

#[inline(always)]
fn sweep_real_body(
    x: f64,
    m: f64,
    n_max: usize,
    rho_x: &mut [f64],
    rho_z: &mut [f64],
    diff: &mut [f64],
) {
    let z = m * x;
    let start = downward_start(z.max(x), n_max).max(n_max + 1);
    let x_inv = RecipReal::new(x);
    let z_inv = RecipReal::of_product(m, x);
    let denom = 2.0 * start as f64 + 3.0;
    let mut r_x = x / denom;
    let mut r_z = z / denom;
    let (rho_x, rho_z, diff) = (
        &mut rho_x[..=n_max],
        &mut rho_z[..=n_max],
        &mut diff[..=n_max],
    );
    if (m - 1.0).abs() < NEAR_ONE {
        // Near m = 1, Δ_n by its own recurrence (see [`psi_ratio_difference`]).
        let delta = (1.0 - m) / m; // 1/m − 1
        let mut d = (1.0 - m) * (x / denom);
        for n in (1..=start).rev() {
            let w = 2.0 * n as f64 + 1.0;
            let w_x = x_inv.times(w);
            r_x = 1.0 / (w_x - r_x);
            r_z = 1.0 / (z_inv.times(w) - r_z);
            d = (delta * w_x + d) * r_z * r_x;
            if n - 1 <= n_max {
                rho_x[n - 1] = r_x;
                rho_z[n - 1] = r_z;
                diff[n - 1] = d;
            }
        }
        return;
    }
    // Above n_max only the ratios are carried (no stores).
    for n in (n_max + 2..=start).rev() {
        let w = 2.0 * n as f64 + 1.0;
        r_x = 1.0 / (x_inv.times(w) - r_x);
        r_z = 1.0 / (z_inv.times(w) - r_z);
    }
    for n in (1..=n_max + 1).rev() {
        let w = 2.0 * n as f64 + 1.0;
        r_x = 1.0 / (x_inv.times(w) - r_x);
        r_z = 1.0 / (z_inv.times(w) - r_z);
        rho_x[n - 1] = r_x;
        rho_z[n - 1] = r_z;
        diff[n - 1] = r_x - r_z;
    }
}

/// ψ_n(x) and χ_n(x) for real x > 0, n = 0 … n_max (index n).
///
/// ψ_n is chained upward from ψ_0 (sin x to rounding, see `psi0_consistent`) with the ratios of
/// the stable downward recurrence ([`psi_ratios_real`]): no cancellation for tiny x (the upward ψ_1 = sin x/x − cos x loses all
/// digits at x = 1e-6) and no instability for n > x, where ψ is the minimal solution; values
/// underflow gracefully to 0. χ_n (dominant for n > x) by the upward recurrence
/// χ_{n+1} = (2n+1)/x χ_n − χ_{n−1} (Bohren & Huffman (4.11)); once |χ_n| ≥ 1e150 (`CHI_LIMIT`) the
/// rest is set to ∞ and callers truncate the series there.
pub fn psi_chi(x: f64, n_max: usize) -> (Vec<f64>, Vec<f64>) {
    let rho = psi_ratios_real(x, n_max);
    let x_inv = RecipReal::new(x);
    let mut psi = vec![0.0; n_max + 1];
    let mut chi = vec![0.0; n_max + 1];
    let (s, c) = x.sin_cos();
    let chi1 = c / x + s;
    psi[0] = psi0_consistent(rho[0], c, chi1);
    chi[0] = c;
    for n in 1..=n_max {
        psi[n] = psi[n - 1] * rho[n - 1];
    }
    if n_max >= 1 {
        chi[1] = chi1;
    }
    for n in 1..n_max {
        chi[n + 1] = x_inv.times(2.0 * n as f64 + 1.0) * chi[n] - chi[n - 1];
        if chi[n + 1].is_nan() || chi[n + 1].abs() >= CHI_LIMIT {
            for v in chi.iter_mut().skip(n + 1) {
                *v = f64::INFINITY;
            }
            break;
        }
    }
    (psi, chi)
}

/// ψ_0 for the upward chain ψ_n = ψ_0 ρ_0 ⋯ ρ_{n−1}, from the Wronskian ψ_0χ_1 − ψ_1χ_0 = 1
/// (Bohren & Huffman (4.11) family) instead of sin x: ψ_0 = 1/(χ_1 − ρ_0χ_0).
///
/// Why: the computed ratios ρ_n are those of a solution ψ + ηχ with η ≈ √N ε from the N rounded
/// steps of the downward sweep. Chained from the exact sin x, ψ_n comes out scaled by
/// 1 − ηχ_0/ψ_0 = 1 + η cot x at every n, a systematic error of η cot x in every a_n, b_n: at
/// x = 1e5 (sin x = 0.036) it was 3e-13 in Q_ext and S(0) for every m. From the Wronskian, ψ_0 is
/// that of the solution the ratios belong to, and only the admixture η itself remains.
#[inline]
pub(crate) fn psi0_consistent(rho0: f64, chi0: f64, chi1: f64) -> f64 {
    1.0 / (chi1 - rho0 * chi0)
}

/// |χ_n| above which the series is truncated: there |ψ_n/χ_n| < 1e-150·(2n+1)!!-scale factors,
/// so a_n, b_n are far below the double-precision resolution of every sum.
pub const CHI_LIMIT: f64 = 1e150;

/// ξ_n(x) = ψ_n(x) − iχ_n(x) (Bohren & Huffman: ξ_n = x h_n^{(1)}(x), outgoing for e^{−iωt}).
pub fn xi(psi: f64, chi: f64) -> Complex64 {
    Complex64::new(psi, -chi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_order_closed_forms() {
        // ψ_1 = sin x/x − cos x, χ_1 = cos x/x + sin x (Bohren & Huffman (4.11)-(4.12)).
        for &x in &[0.3, 1.0, 7.5, 50.0] {
            let (psi, chi) = psi_chi(x, 3);
            let p1 = x.sin() / x - x.cos();
            let c1 = x.cos() / x + x.sin();
            assert!((psi[1] - p1).abs() < 1e-14 * p1.abs().max(1.0), "x={x}");
            assert!((chi[1] - c1).abs() < 1e-14 * c1.abs().max(1.0), "x={x}");
        }
        // Tiny x: ψ_1 ≈ x²/3 − x⁴/30, where the upward formula loses every digit.
        let x = 1e-6;
        let (psi, _) = psi_chi(x, 2);
        let series = x * x / 3.0 - x.powi(4) / 30.0;
        assert!((psi[1] - series).abs() < 1e-15 * series);
    }
}
