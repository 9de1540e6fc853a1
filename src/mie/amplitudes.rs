//! Angular functions π_n, τ_n and the amplitude sums S1, S2 (Bohren & Huffman (4.74), (4.47)).
//!
//! The sum is N × M complex multiply–adds (N terms, M angles). It is laid out for SIMD: angles in
//! blocks of `LANES` held in registers (structure of arrays), the loop over n outside, the loop
//! over the block's angles inside, so the compiler vectorises across angles; rayon runs the blocks
//! in parallel. The kernel is compiled for AVX-512 and AVX2+FMA and picked at run time.

use num_complex::Complex64;
use rayon::prelude::*;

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

/// Per-term constants of the kernel, one cache line per n.
#[derive(Clone, Copy)]
#[repr(C)]
struct Term {
    e_re: f64,
    e_im: f64,
    f_re: f64,
    f_im: f64,
    n: f64,
    /// (n+1)/n, the factor in π_{n+1} = s + (n+1)/n · t.
    ratio_next: f64,
}

fn terms_table(a: &[Complex64], b: &[Complex64]) -> Vec<Term> {
    (0..a.len().min(b.len()))
        .map(|i| {
            let n = (i + 1) as f64;
            let c = (2.0 * n + 1.0) / (n * (n + 1.0));
            let e = a[i] * c;
            let f = b[i] * c;
            Term {
                e_re: e.re,
                e_im: e.im,
                f_re: f.re,
                f_im: f.im,
                n,
                ratio_next: (n + 1.0) / n,
            }
        })
        .collect()
}

/// Flops per (term, angle) in the kernel: 8 FMAs for S1, S2; 1 mul, 1 sub, 2 FMAs for π, τ.
pub const FLOPS_PER_TERM_ANGLE: f64 = 22.0;

const LANES: usize = 16;

/// S1, S2 for one block of `LANES` cosines (one generic body, inlined into each target version).
#[inline(always)]
fn block_generic(terms: &[Term], mu: &[f64; LANES], out: &mut [[f64; 4]; LANES]) {
    let mut pi = [1.0f64; LANES]; // π_1
    let mut pi_prev = [0.0f64; LANES]; // π_0
    let mut s1r = [0.0f64; LANES];
    let mut s1i = [0.0f64; LANES];
    let mut s2r = [0.0f64; LANES];
    let mut s2i = [0.0f64; LANES];
    for t in terms {
        for l in 0..LANES {
            // Wiscombe's difference form, see `angular_functions`.
            let s = mu[l] * pi[l];
            let d = s - pi_prev[l];
            let tau = t.n * d - pi_prev[l];
            s1r[l] += t.e_re * pi[l] + t.f_re * tau;
            s1i[l] += t.e_im * pi[l] + t.f_im * tau;
            s2r[l] += t.e_re * tau + t.f_re * pi[l];
            s2i[l] += t.e_im * tau + t.f_im * pi[l];
            let next = s + t.ratio_next * d;
            pi_prev[l] = pi[l];
            pi[l] = next;
        }
    }
    for l in 0..LANES {
        out[l] = [s1r[l], s1i[l], s2r[l], s2i[l]];
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
unsafe fn block_avx512(terms: &[Term], mu: &[f64; LANES], out: &mut [[f64; 4]; LANES]) {
    block_generic(terms, mu, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn block_avx2(terms: &[Term], mu: &[f64; LANES], out: &mut [[f64; 4]; LANES]) {
    block_generic(terms, mu, out)
}

use crate::simd::Isa;

/// Which SIMD version of the amplitude kernel runs ("avx512", "avx2" or "portable"; see
/// [`crate::simd`]).
pub fn simd_kernel_name() -> &'static str {
    crate::simd::active().name()
}

fn run_block(kernel: Isa, terms: &[Term], mu: &[f64; LANES], out: &mut [[f64; 4]; LANES]) {
    match kernel {
        // SAFETY: `simd::active` only selects instruction sets detected on this CPU.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { block_avx512(terms, mu, out) },
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { block_avx2(terms, mu, out) },
        _ => block_generic(terms, mu, out),
    }
}

/// S1(μ), S2(μ) = Σ_n (2n+1)/(n(n+1)) (a_n π_n + b_n τ_n), (a_n τ_n + b_n π_n) at every cosine
/// μ = cos θ in `mu`, for any coefficient arrays `a`, `b` (n = 1 … len, index n − 1): Mie
/// coefficients or a Debye-series part of them. Parallel over blocks of angles.
pub fn amplitude_sums(a: &[Complex64], b: &[Complex64], mu: &[f64]) -> Vec<(Complex64, Complex64)> {
    let terms = terms_table(a, b);
    let kernel = crate::simd::active();
    let blocks: Vec<&[f64]> = mu.chunks(LANES).collect();
    let per_block: Vec<[[f64; 4]; LANES]> = blocks
        .par_iter()
        .with_min_len(if terms.len() * LANES < 20_000 { 64 } else { 1 })
        .map(|chunk| {
            let mut lanes = [0.0f64; LANES];
            lanes[..chunk.len()].copy_from_slice(chunk);
            let mut out = [[0.0f64; 4]; LANES];
            run_block(kernel, &terms, &lanes, &mut out);
            out
        })
        .collect();
    let mut result = Vec::with_capacity(mu.len());
    for (chunk, out) in blocks.iter().zip(per_block.iter()) {
        for o in out.iter().take(chunk.len()) {
            result.push((Complex64::new(o[0], o[1]), Complex64::new(o[2], o[3])));
        }
    }
    result
}
