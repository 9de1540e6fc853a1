//! Angular functions π_n, τ_n and the amplitude sums S1, S2 (Bohren & Huffman (4.74), (4.47)).
//!
//! The sums run in the crate's one amplitude kernel ([`super::kernel`]), as its one-component
//! case.

use super::kernel::{self, Form, Weight, WeightTable, DIRECT_BELOW_TERMS};
use num_complex::Complex64;

/// π_n(μ), τ_n(μ) for n = 0 … n_max (index n; π_0 = τ_0 = 0) at μ = cos θ.
///
/// The recurrences π_{n+1} = ((2n+1) μ π_n − (n+1) π_{n−1})/n, τ_n = n μ π_n − (n+1) π_{n−1}
/// (Bohren & Huffman (4.47)) in Wiscombe's (1979, MIEV0) difference form: with s = μ π_n and
/// t = s − π_{n−1}, τ_n = n t − π_{n−1} and π_{n+1} = s + (n+1)/n · t. Near μ = ±1, where
/// π_n ≈ n²/2, the plain form loses ~n·ε (3e-11 at n = 1e4); this one keeps ~ε.
pub fn angular_functions(mu: f64, n_max: usize) -> (Vec<f64>, Vec<f64>) {
    let mut pi = vec![0.0; n_max + 2];
    let mut tau = vec![0.0; n_max + 1];
    if n_max >= 1 {
        pi[1] = 1.0;
    }
    for n in 1..=n_max {
        let nf = n as f64;
        let s = mu * pi[n];
        let t = s - pi[n - 1];
        tau[n] = nf * t - pi[n - 1];
        pi[n + 1] = s + (nf + 1.0) / nf * t;
    }
    pi.truncate(n_max + 1);
    (pi, tau)
}

/// Flops per (term, angle) of the one-component kernel (Mie S1, S2): the angular recurrence and
/// π ± τ (8), 4 FMAs (8). See [`super::kernel`].
pub const FLOPS_PER_TERM_ANGLE: f64 = kernel::FLOPS_RECURRENCE + kernel::FLOPS_PER_COMPONENT;

/// Which SIMD version of the amplitude kernel runs ("avx512", "avx2" or "portable"; see
/// [`crate::simd`]).
pub fn simd_kernel_name() -> &'static str {
    crate::simd::active().name()
}

/// S1(μ), S2(μ) = Σ_n (2n+1)/(n(n+1)) (a_n π_n + b_n τ_n), (a_n τ_n + b_n π_n) at every cosine
/// μ = cos θ in `mu`, for any coefficient arrays `a`, `b` (n = 1 … len, index n − 1): Mie
/// coefficients or a Debye-series part of them. Parallel over blocks of angles.
pub fn amplitude_sums(a: &[Complex64], b: &[Complex64], mu: &[f64]) -> Vec<(Complex64, Complex64)> {
    let terms = a.len().min(b.len());
    if terms < DIRECT_BELOW_TERMS {
        return direct(a, b, mu);
    }
    let weights = (0..terms).map(|i| Weight::new(i + 1, a[i], b[i])).collect();
    one_component(terms, weights, Form::SumDifference, mu)
}

/// As [`amplitude_sums`] with a_n − b_n given apart (`difference`, from its own closed form).
pub(crate) fn amplitude_sums_with_difference(
    a: &[Complex64],
    b: &[Complex64],
    difference: &[Complex64],
    mu: &[f64],
) -> Vec<(Complex64, Complex64)> {
    let terms = a.len().min(b.len()).min(difference.len());
    if terms < DIRECT_BELOW_TERMS {
        return direct(a, b, mu);
    }
    let weights = (0..terms)
        .map(|i| Weight::from_sum_difference(i + 1, a[i] + b[i], difference[i]))
        .collect();
    one_component(terms, weights, Form::SumDifference, mu)
}

/// Small spheres: S1, S2 summed apart ([`Form::Direct`]).
fn direct(a: &[Complex64], b: &[Complex64], mu: &[f64]) -> Vec<(Complex64, Complex64)> {
    let terms = a.len().min(b.len());
    let weights = (0..terms)
        .map(|i| Weight::direct(i + 1, a[i], b[i]))
        .collect();
    one_component(terms, weights, Form::Direct, mu)
}

fn one_component(
    terms: usize,
    weights: Vec<Weight>,
    form: Form,
    mu: &[f64],
) -> Vec<(Complex64, Complex64)> {
    let table = WeightTable {
        terms,
        components: 1,
        weights,
        form,
    };
    let (s1, s2) = kernel::amplitude_sums(&table, mu).pop().unwrap_or_default();
    s1.into_iter().zip(s2).collect()
}
