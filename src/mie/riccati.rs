//! Riccati–Bessel functions ψ_n(x) = x j_n(x), χ_n(x) = −x y_n(x), ξ_n = ψ_n − iχ_n
//! (Bohren & Huffman 1983, §4.8) and the logarithmic derivative D_n(z) = ψ_n'(z)/ψ_n(z).

use num_complex::Complex64;
use std::ops::{Add, Div, Mul, Sub};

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

/// The number types of the sweep: f64 (real m, and the argument x) and Complex64 (complex m).
/// Both instantiations of [`ratio_sweep`], [`pair_sweep`] and [`Recip`] compile to the code
/// written out for each before (everything `#[inline(always)]`).
pub(crate) trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    fn real(v: f64) -> Self;
    /// |z|.
    fn modulus(self) -> f64;
    /// 1/w with one division.
    fn recip(self) -> Self;
    /// 1/z as hi + lo, correct to about twice double precision.
    fn recip_dd(self) -> (Self, Self);
    /// self·b as p + e exactly, per component (FMA two-product).
    fn two_prod(self, b: f64) -> (Self, Self);
    /// w·hi + w·lo with one rounding per component (FMA).
    fn fused_times(w: f64, hi: Self, lo: Self) -> Self;
}

impl Scalar for f64 {
    #[inline(always)]
    fn real(v: f64) -> f64 {
        v
    }
    #[inline(always)]
    fn modulus(self) -> f64 {
        self.abs()
    }
    #[inline(always)]
    fn recip(self) -> f64 {
        1.0 / self
    }
    #[inline(always)]
    fn recip_dd(self) -> (f64, f64) {
        let hi = 1.0 / self;
        (hi, (-hi).mul_add(self, 1.0) / self) // exact residual by FMA
    }
    #[inline(always)]
    fn two_prod(self, b: f64) -> (f64, f64) {
        two_prod(self, b)
    }
    #[inline(always)]
    fn fused_times(w: f64, hi: f64, lo: f64) -> f64 {
        w.mul_add(hi, w * lo)
    }
}

impl Scalar for Complex64 {
    #[inline(always)]
    fn real(v: f64) -> Complex64 {
        Complex64::new(v, 0.0)
    }
    #[inline(always)]
    fn modulus(self) -> f64 {
        self.norm()
    }
    /// One division (num-complex's `inv` divides twice).
    #[inline(always)]
    fn recip(self) -> Complex64 {
        let s = 1.0 / self.norm_sqr();
        Complex64::new(self.re * s, -self.im * s)
    }
    fn recip_dd(self) -> (Complex64, Complex64) {
        let z = self;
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
        (hi, Complex64::new(r_re, r_im) * hi)
    }
    #[inline(always)]
    fn two_prod(self, b: f64) -> (Complex64, Complex64) {
        let (re, e_re) = two_prod(self.re, b);
        let (im, e_im) = two_prod(self.im, b);
        (Complex64::new(re, im), Complex64::new(e_re, e_im))
    }
    #[inline(always)]
    fn fused_times(w: f64, hi: Complex64, lo: Complex64) -> Complex64 {
        Complex64::new(w.mul_add(hi.re, w * lo.re), w.mul_add(hi.im, w * lo.im))
    }
}

/// 1/z as an unevaluated sum hi + lo (double-double), so (2n+1)/z = (2n+1)·hi + (2n+1)·lo is
/// correct to rounding at every n. The one reciprocal of the Mie and Debye recurrences.
///
/// Why: a recurrence over N steps of the oscillating region (n < |z|) is neutrally stable and
/// keeps the phase it is given. A plain rounded 1/z reused at every step is a systematic error:
/// it computes the recurrence for z(1 + ε), which moves ψ_n's phase by ~|z|ε (1e-12 at x = 1e4,
/// 3e-12 in D_0(13317) against cot z, and Q_back at m → 1 is 1e4 times more sensitive still).
/// With k/z rounded once the per-step errors are independent and add like √N ε.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Recip<T> {
    hi: T,
    lo: T,
}

impl<T: Scalar> Recip<T> {
    pub(crate) fn new(z: T) -> Self {
        let (hi, lo) = z.recip_dd();
        Recip { hi, lo }
    }

    /// 1/(m x) from 1/m and 1/x, each double-double.
    pub(crate) fn of_product(m: T, x: f64) -> Self {
        let rm = Recip::new(m);
        let rx = Recip::<f64>::new(x);
        let (hi, e) = rm.hi.two_prod(rx.hi);
        Recip {
            hi,
            lo: e + rm.hi * rx.lo + rm.lo * rx.hi,
        }
    }

    /// 1/(z_hi + z_lo) for a z given as an unevaluated sum (|z_lo| ≲ ε|z_hi|): first order in
    /// z_lo/z_hi is exact to the precision kept.
    pub(crate) fn new_dd(z_hi: T, z_lo: T) -> Self {
        let r = Recip::new(z_hi);
        Recip {
            hi: r.hi,
            lo: r.lo - r.hi * r.hi * z_lo,
        }
    }

    /// w/z for an integer-valued w, rounded once (FMA). Hot loops are compiled with FMA
    /// (`simd::fma_dispatch!`); elsewhere `mul_add` is a correct but slower libm call.
    #[inline(always)]
    pub(crate) fn times(self, w: f64) -> T {
        T::fused_times(w, self.hi, self.lo)
    }

    pub(crate) fn value(self) -> T {
        self.hi + self.lo
    }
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
    let z_inv = Recip::new(z);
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
    let mut rho = vec![Complex64::new(0.0, 0.0); n_max + 1];
    ratio_sweep(z, n_max, start, &mut rho);
    rho
}

/// Ratios for a real argument: ρ_n(x) = ψ_{n+1}(x)/ψ_n(x), n = 0 … n_max, as in [`psi_ratios`].
pub fn psi_ratios_real(x: f64, n_max: usize) -> Vec<f64> {
    let mut rho = vec![0.0; n_max + 1];
    ratio_sweep(x, n_max, downward_start(x, n_max), &mut rho);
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
    pair_sweep(x, m, n_max, &mut rho, &mut rho_z, &mut diff);
    diff
}

/// |m − 1| below which Δ_n is carried by its own recurrence (above, ρ(x) − ρ(mx) is exact
/// enough: the difference is O(1), and the small-x cancellation is handled by the caller).
const NEAR_ONE: f64 = 0.25;

crate::simd::fma_dispatch! {
    /// ρ_n(z), n = 0 … n_max, into `rho` (length ≥ n_max + 1), by the downward recurrence of
    /// [`psi_ratios`] from `start` (raised to n_max + 1).
    pub(crate) fn ratio_sweep<T: Scalar>(z: T, n_max: usize, start: usize, rho: &mut [T])
        => ratio_sweep_body
}

#[inline(always)]
fn ratio_sweep_body<T: Scalar>(z: T, n_max: usize, start: usize, rho: &mut [T]) {
    let start = start.max(n_max + 1);
    let z_inv = Recip::new(z);
    let rho = &mut rho[..=n_max];
    let mut r = z / (2.0 * start as f64 + 3.0);
    // r holds ρ_n; compute ρ_{n−1}. Above n_max only the ratio is carried (no stores).
    for n in (n_max + 2..=start).rev() {
        r = (z_inv.times(2.0 * n as f64 + 1.0) - r).recip();
    }
    for n in (1..=n_max + 1).rev() {
        r = (z_inv.times(2.0 * n as f64 + 1.0) - r).recip();
        rho[n - 1] = r;
    }
}

crate::simd::fma_dispatch! {
    /// One downward sweep for ρ_n(x), ρ_n(mx) and Δ_n = ρ_n(x) − ρ_n(mx), all from one start
    /// index above max(n_max, x, |mx|), for real (`T = f64`: real divisions) or complex m. The
    /// outputs have length ≥ n_max + 1. Same double-double 1/x and 1/(mx) (the phase-drift
    /// argument of [`Recip`] holds for mx as for x); near m = 1 Δ_n by its own recurrence (see
    /// [`psi_ratio_difference`]).
    pub(crate) fn pair_sweep<T: Scalar>(
        x: f64,
        m: T,
        n_max: usize,
        rho_x: &mut [f64],
        rho_z: &mut [T],
        diff: &mut [T],
    ) => pair_sweep_body
}

#[inline(always)]
fn pair_sweep_body<T: Scalar>(
    x: f64,
    m: T,
    n_max: usize,
    rho_x: &mut [f64],
    rho_z: &mut [T],
    diff: &mut [T],
) {
    let z = m * x;
    let start = downward_start(z.modulus().max(x), n_max).max(n_max + 1);
    let x_inv = Recip::<f64>::new(x);
    let z_inv = Recip::of_product(m, x);
    let denom = 2.0 * start as f64 + 3.0;
    let mut r_x = x / denom;
    let mut r_z = z / denom;
    let (rho_x, rho_z, diff) = (
        &mut rho_x[..=n_max],
        &mut rho_z[..=n_max],
        &mut diff[..=n_max],
    );
    let one = T::real(1.0);
    if (m - one).modulus() < NEAR_ONE {
        let delta = (one - m) / m; // 1/m − 1
        let mut d = (one - m) * (x / denom);
        let mut step = |n: usize| {
            let w = 2.0 * n as f64 + 1.0;
            let w_x = x_inv.times(w);
            r_x = 1.0 / (w_x - r_x);
            r_z = (z_inv.times(w) - r_z).recip();
            d = (delta * w_x + d) * r_z * r_x;
            (r_x, r_z, d)
        };
        for n in (n_max + 2..=start).rev() {
            step(n);
        }
        for n in (1..=n_max + 1).rev() {
            (rho_x[n - 1], rho_z[n - 1], diff[n - 1]) = step(n);
        }
        return;
    }
    // Far from m = 1 the plain difference loses nothing. (A Miller form on unnormalised ψ, with
    // a multiply–add chain instead of the division, was tried: no faster here and 10–25× less
    // accurate at the resonant n ≈ x of x = 1e4.)
    let mut step = |n: usize| {
        let w = 2.0 * n as f64 + 1.0;
        r_x = 1.0 / (x_inv.times(w) - r_x);
        r_z = (z_inv.times(w) - r_z).recip();
        (r_x, r_z)
    };
    for n in (n_max + 2..=start).rev() {
        step(n);
    }
    for n in (1..=n_max + 1).rev() {
        let (a, b) = step(n);
        rho_x[n - 1] = a;
        rho_z[n - 1] = b;
        diff[n - 1] = T::real(a) - b;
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
    let x_inv = Recip::<f64>::new(x);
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
