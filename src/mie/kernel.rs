//! The amplitude kernel of the crate: S1, S2 (Bohren & Huffman (4.74)) of one or many
//! coefficient sets ("components": the Mie a_n, b_n, or Debye-series parts) at many angles, with
//! the angular functions π_n, τ_n computed once per angle and shared.
//!
//! S1 ± S2 = Σ_n (2n+1)/(n(n+1)) (a_n ± b_n)(π_n ± τ_n) (BH (4.74) added and subtracted), so each
//! component costs 4 real FMAs per (n, angle) instead of 8 multiply–adds for S1, S2 apart; the
//! Mie weights take a_n − b_n from its own closed form (m → 1 keeps its digits).
//!
//! Shapes (angles per block `L`, all state in registers, measured on an Intel Xeon with AVX-512,
//! 2 cores, the AVX2 version through `GLARE_SIMD=avx2`; see the crate's notes for the numbers):
//! - one component (Mie): π, π_prev, μ and the four sums of `L` lanes stay in registers, n runs
//!   outside. 7 arrays of `L/lanes` registers: AVX-512 L = 32 (28 zmm of 32), AVX2 L = 8
//!   (14 ymm of 16, with the short π chain: t = μπ − π_prev in one FMA), portable (SSE2) L = 4.
//!   Measured one thread, thread CPU time, 10,109 terms × 9,600 angles, 16 flops per term and
//!   angle: AVX-512 70 GFLOP/s (of a measured FMA peak ≈ 100), AVX2 37 GFLOP/s (of ≈ 55).
//! - many components (Debye): angles in blocks of `L`, n in chunks of `CHUNK`, outermost within a
//!   task of up to `MAX_BLOCKS` blocks: per block, π ± τ of the chunk go to a cache-line-aligned
//!   stack buffer (the recurrence runs once), then every component sweeps the chunk with its four
//!   accumulators in registers, the chunk's weights staying in L1 across the task's blocks.
//!   AVX-512 L = 32, AVX2 and portable L = 8.
//!
//! Rayon runs the tasks in parallel; the weight table and the output slab are allocated once,
//! nothing inside the loops. Compiled for AVX-512, AVX2+FMA and portably ([`crate::simd`]).

use num_complex::Complex64;
use rayon::prelude::*;

/// Terms per chunk: π ± τ of `CHUNK` × `L` angles (16 KiB at L = 32) and the chunk's weights of
/// ~10 components stay in L1 together.
const CHUNK: usize = 32;

/// (2n+1)/(n(n+1)) (a_n + b_n) and (2n+1)/(n(n+1)) (a_n − b_n) of one component at one n.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C)]
pub(crate) struct Weight {
    plus_re: f64,
    plus_im: f64,
    minus_re: f64,
    minus_im: f64,
}

impl Weight {
    /// From the component's (a_n, b_n) at partial wave n (1-based).
    pub(crate) fn new(n: usize, a: Complex64, b: Complex64) -> Self {
        Self::from_sum_difference(n, a + b, a - b)
    }

    /// The direct form of [`Form::Direct`]: (2n+1)/(n(n+1)) a_n and (2n+1)/(n(n+1)) b_n in the
    /// places of the sum and the difference.
    pub(crate) fn direct(n: usize, a: Complex64, b: Complex64) -> Self {
        let nf = n as f64;
        let c = (2.0 * nf + 1.0) / (nf * (nf + 1.0));
        let (p, m) = (a * c, b * c);
        Weight {
            plus_re: p.re,
            plus_im: p.im,
            minus_re: m.re,
            minus_im: m.im,
        }
    }

    /// From a_n + b_n and a_n − b_n (the latter computed apart where a_n ≈ b_n).
    pub(crate) fn from_sum_difference(n: usize, sum: Complex64, difference: Complex64) -> Self {
        let nf = n as f64;
        let c = (2.0 * nf + 1.0) / (nf * (nf + 1.0));
        let (p, m) = (sum * c, difference * c);
        Weight {
            plus_re: p.re,
            plus_im: p.im,
            minus_re: m.re,
            minus_im: m.im,
        }
    }
}

/// Weights of K components over n = 1..=terms, component-major: `weights[k * terms + n − 1]`.
/// Mie is the case K = 1.
pub(crate) struct WeightTable {
    pub(crate) terms: usize,
    pub(crate) components: usize,
    pub(crate) weights: Vec<Weight>,
    pub(crate) form: Form,
}

/// How the four sums of a component are formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Form {
    /// S1 ± S2 from w± (π ± τ): 4 FMAs per (n, angle).
    SumDifference,
    /// S1 = Σ w_a π + w_b τ, S2 = Σ w_a τ + w_b π (weights from [`Weight::direct`]): 8 FMAs, but
    /// S2 keeps its relative digits where |S2| ≪ |S1| (S2(90°) of a Rayleigh sphere, where
    /// S1 − S2 from S1 ± S2 would leave only ε|S1|). One component only.
    Direct,
}

/// Terms below which the one-component kernel uses [`Form::Direct`]: small spheres, where the
/// sum is cheap and the polarisation zeros of S2 are deep.
pub(crate) const DIRECT_BELOW_TERMS: usize = 64;

/// n and (n+1)/n for the recurrence, index n − 1.
#[derive(Clone, Copy)]
struct Step {
    n: f64,
    ratio_next: f64,
}

/// a·b + c: one fused instruction where the target has FMA, two operations where it has not
/// (there `f64::mul_add` would be a slow library call).
#[inline(always)]
fn madd<const FUSED: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FUSED {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// π + τ and π − τ of one chunk of n for one block of angles, aligned to cache lines so no
/// vector load of a row straddles two of them (that halves the load rate).
#[repr(C, align(64))]
struct ChunkBuffer<const L: usize> {
    plus: [[f64; L]; CHUNK],
    minus: [[f64; L]; CHUNK],
}

/// Most angle blocks one task sweeps per chunk of n (the chunk's weights are reused from L1
/// by each of them instead of streaming the whole table, 2.9 MB for 9 components at x = 1e4,
/// once per block).
const MAX_BLOCKS: usize = 8;

/// All components for up to `MAX_BLOCKS` blocks of `L` cosines (`mu.len() ≤ MAX_BLOCKS · L`).
/// `acc` holds, per block and then per component, the four sums Σ Re/Im[w⁺ (π+τ)],
/// Σ Re/Im[w⁻ (π−τ)] as `[plus_re; L], [plus_im; L], [minus_re; L], [minus_im; L]`.
#[inline(always)]
fn blocks_generic<const L: usize, const FUSED: bool>(
    table: &WeightTable,
    steps: &[Step],
    mu: &[f64],
    acc: &mut [f64],
) {
    let terms = table.terms;
    let stride = 4 * L * table.components;
    let blocks = mu.len().div_ceil(L);
    debug_assert!(blocks <= MAX_BLOCKS && acc.len() == blocks * stride);
    acc.fill(0.0);
    let mut cosines = [[0.0f64; L]; MAX_BLOCKS];
    for (lanes, chunk) in cosines.iter_mut().zip(mu.chunks(L)) {
        lanes[..chunk.len()].copy_from_slice(chunk);
    }
    let mut pi = [[1.0f64; L]; MAX_BLOCKS]; // π_1
    let mut pi_prev = [[0.0f64; L]; MAX_BLOCKS]; // π_0
    let mut buffer = ChunkBuffer {
        plus: [[0.0f64; L]; CHUNK],
        minus: [[0.0f64; L]; CHUNK],
    };
    let (plus, minus) = (&mut buffer.plus, &mut buffer.minus);
    let mut start = 0; // n − 1 of the chunk's first term
    while start < terms {
        let len = CHUNK.min(terms - start);
        for blk in 0..blocks {
            let (mu, pi, pi_prev) = (&cosines[blk], &mut pi[blk], &mut pi_prev[blk]);
            // π_n, τ_n in Wiscombe's (1979) difference form, as in the mie module's kernel:
            // s = μπ_n, t = s − π_{n−1}, τ_n = n t − π_{n−1}, π_{n+1} = s + (n+1)/n · t.
            for (c, step) in steps[start..start + len].iter().enumerate() {
                for l in 0..L {
                    let s = mu[l] * pi[l];
                    let t = s - pi_prev[l];
                    let tau = madd::<FUSED>(step.n, t, -pi_prev[l]);
                    plus[c][l] = pi[l] + tau;
                    minus[c][l] = pi[l] - tau;
                    pi_prev[l] = pi[l];
                    pi[l] = madd::<FUSED>(step.ratio_next, t, s);
                }
            }
            let block_acc = &mut acc[blk * stride..(blk + 1) * stride];
            for (k, out) in block_acc.chunks_exact_mut(4 * L).enumerate() {
                let w = &table.weights[k * terms + start..k * terms + start + len];
                let mut pr = [0.0f64; L];
                let mut pim = [0.0f64; L];
                let mut mr = [0.0f64; L];
                let mut mim = [0.0f64; L];
                pr.copy_from_slice(&out[..L]);
                pim.copy_from_slice(&out[L..2 * L]);
                mr.copy_from_slice(&out[2 * L..3 * L]);
                mim.copy_from_slice(&out[3 * L..]);
                for (c, wc) in w.iter().enumerate() {
                    for l in 0..L {
                        pr[l] = madd::<FUSED>(wc.plus_re, plus[c][l], pr[l]);
                        pim[l] = madd::<FUSED>(wc.plus_im, plus[c][l], pim[l]);
                        mr[l] = madd::<FUSED>(wc.minus_re, minus[c][l], mr[l]);
                        mim[l] = madd::<FUSED>(wc.minus_im, minus[c][l], mim[l]);
                    }
                }
                out[..L].copy_from_slice(&pr);
                out[L..2 * L].copy_from_slice(&pim);
                out[2 * L..3 * L].copy_from_slice(&mr);
                out[3 * L..].copy_from_slice(&mim);
            }
        }
        start += len;
    }
}

/// Flops per (term, angle) of the angular recurrence (mul, sub, 2 FMAs; π ± τ: add, sub).
pub const FLOPS_RECURRENCE: f64 = 8.0;
/// Flops per (term, angle, component): 4 FMAs.
pub const FLOPS_PER_COMPONENT: f64 = 8.0;

/// S1 ± S2 of one component for one block of `L` cosines, everything in registers.
/// `out` = `[plus_re; L], [plus_im; L], [minus_re; L], [minus_im; L]`.
#[inline(always)]
fn block_one<const L: usize, const FUSED: bool, const DIRECT: bool, const SHORT: bool>(
    weights: &[Weight],
    steps: &[Step],
    mu: &[f64; L],
    out: &mut [f64],
) {
    let mut pi = [1.0f64; L]; // π_1
    let mut pi_prev = [0.0f64; L]; // π_0
    let mut pr = [0.0f64; L];
    let mut pim = [0.0f64; L];
    let mut mr = [0.0f64; L];
    let mut mim = [0.0f64; L];
    for (wc, step) in weights.iter().zip(steps) {
        for l in 0..L {
            // Wiscombe's (1979) difference form, as in `angular_functions`. SHORT: t = μπ − π_prev
            // in one FMA (one rounding, not two), so the π chain is FMA → FMA, not mul → sub → FMA.
            let s = mu[l] * pi[l];
            let t = if SHORT {
                madd::<FUSED>(mu[l], pi[l], -pi_prev[l])
            } else {
                s - pi_prev[l]
            };
            let tau = madd::<FUSED>(step.n, t, -pi_prev[l]);
            if DIRECT {
                // S1 += w_a π + w_b τ, S2 += w_a τ + w_b π (`pr, pim` hold S1, `mr, mim` S2).
                let p = pi[l];
                pr[l] = madd::<FUSED>(wc.plus_re, p, madd::<FUSED>(wc.minus_re, tau, pr[l]));
                pim[l] = madd::<FUSED>(wc.plus_im, p, madd::<FUSED>(wc.minus_im, tau, pim[l]));
                mr[l] = madd::<FUSED>(wc.plus_re, tau, madd::<FUSED>(wc.minus_re, p, mr[l]));
                mim[l] = madd::<FUSED>(wc.plus_im, tau, madd::<FUSED>(wc.minus_im, p, mim[l]));
            } else {
                let (plus, minus) = (pi[l] + tau, pi[l] - tau);
                pr[l] = madd::<FUSED>(wc.plus_re, plus, pr[l]);
                pim[l] = madd::<FUSED>(wc.plus_im, plus, pim[l]);
                mr[l] = madd::<FUSED>(wc.minus_re, minus, mr[l]);
                mim[l] = madd::<FUSED>(wc.minus_im, minus, mim[l]);
            }
            pi_prev[l] = pi[l];
            pi[l] = madd::<FUSED>(step.ratio_next, t, s);
        }
    }
    out[..L].copy_from_slice(&pr);
    out[L..2 * L].copy_from_slice(&pim);
    out[2 * L..3 * L].copy_from_slice(&mr);
    out[3 * L..4 * L].copy_from_slice(&mim);
}

/// One component over up to `MAX_BLOCKS` blocks of `L` cosines (same `acc` layout as
/// [`blocks_generic`]).
#[inline(always)]
fn blocks_one<const L: usize, const FUSED: bool, const SHORT: bool>(
    table: &WeightTable,
    steps: &[Step],
    mu: &[f64],
    acc: &mut [f64],
) {
    for (chunk, out) in mu.chunks(L).zip(acc.chunks_exact_mut(4 * L)) {
        let mut lanes = [0.0f64; L];
        lanes[..chunk.len()].copy_from_slice(chunk);
        match table.form {
            Form::Direct => block_one::<L, FUSED, true, SHORT>(&table.weights, steps, &lanes, out),
            Form::SumDifference => {
                block_one::<L, FUSED, false, SHORT>(&table.weights, steps, &lanes, out)
            }
        }
    }
}

/// Angles per block of the one-component kernel (see the module doc). AVX2 runs the short π
/// chain: with 8 angles (two ymm per array, the most that fits 16 registers) mul → sub → FMA
/// left it latency-bound (measured 25.7 against 36.7 GFLOP/s); AVX-512 hides the latency with
/// 32 angles and keeps the two-rounding form (70 against 64 GFLOP/s).
const ONE_L512: usize = 32;
const ONE_L256: usize = 8;
const ONE_L128: usize = 4;

/// Angles per block for AVX-512 (four zmm registers per accumulator: 16 independent FMA chains
/// per component; with 16 angles the recurrence's latency showed).
const L512: usize = 32;
/// Angles per block for AVX2 and the portable version (two ymm registers per accumulator).
const L256: usize = 8;

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
unsafe fn blocks_avx512(table: &WeightTable, steps: &[Step], mu: &[f64], acc: &mut [f64]) {
    blocks_generic::<L512, true>(table, steps, mu, acc)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn blocks_avx2(table: &WeightTable, steps: &[Step], mu: &[f64], acc: &mut [f64]) {
    blocks_generic::<L256, true>(table, steps, mu, acc)
}

fn blocks_portable(table: &WeightTable, steps: &[Step], mu: &[f64], acc: &mut [f64]) {
    blocks_generic::<L256, false>(table, steps, mu, acc)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
unsafe fn one_avx512(table: &WeightTable, steps: &[Step], mu: &[f64], acc: &mut [f64]) {
    blocks_one::<ONE_L512, true, false>(table, steps, mu, acc)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn one_avx2(table: &WeightTable, steps: &[Step], mu: &[f64], acc: &mut [f64]) {
    blocks_one::<ONE_L256, true, true>(table, steps, mu, acc)
}

fn one_portable(table: &WeightTable, steps: &[Step], mu: &[f64], acc: &mut [f64]) {
    blocks_one::<ONE_L128, false, false>(table, steps, mu, acc)
}

/// Runs `blocks` over groups of angle blocks in parallel; returns the accumulator slab
/// (block-major, then component, then the four sums of `L` lanes).
fn run_blocks<const L: usize>(
    table: &WeightTable,
    steps: &[Step],
    mu: &[f64],
    blocks: impl Fn(&WeightTable, &[Step], &[f64], &mut [f64]) + Sync,
) -> Vec<f64> {
    let stride = 4 * L * table.components;
    let n_blocks = mu.len().div_ceil(L);
    let mut slab = vec![0.0f64; n_blocks * stride];
    // Blocks per task: up to MAX_BLOCKS, but at least ~8 tasks per thread for load balance.
    let per_task = n_blocks
        .div_ceil(8 * rayon::current_num_threads())
        .clamp(1, MAX_BLOCKS);
    // Small problems in one task: rayon's overhead would dominate.
    let tasks_min = if table.terms * table.components * L * per_task < 20_000 {
        64
    } else {
        1
    };
    slab.par_chunks_mut(per_task * stride)
        .zip(mu.par_chunks(per_task * L))
        .with_min_len(tasks_min)
        .for_each(|(acc, chunk)| blocks(table, steps, chunk, acc));
    slab
}

use crate::simd::{available, Isa};

/// S1, S2 of every component of `table` at every cosine μ = cos θ: `result[k] = (s1, s2)`.
pub(crate) fn amplitude_sums(
    table: &WeightTable,
    mu: &[f64],
) -> Vec<(Vec<Complex64>, Vec<Complex64>)> {
    amplitude_sums_with(crate::simd::active(), table, mu)
}

/// As [`amplitude_sums`] with a chosen version (which must be in [`available`]).
pub(crate) fn amplitude_sums_with(
    simd: Isa,
    table: &WeightTable,
    mu: &[f64],
) -> Vec<(Vec<Complex64>, Vec<Complex64>)> {
    let steps: Vec<Step> = (1..=table.terms)
        .map(|n| {
            let n = n as f64;
            Step {
                n,
                ratio_next: (n + 1.0) / n,
            }
        })
        .collect();
    let k = table.components;
    assert!(
        available().contains(&simd),
        "{simd:?} not available on this CPU"
    );
    assert!(
        k == 1 || table.form == Form::SumDifference,
        "Form::Direct is one component"
    );
    match (simd, k == 1) {
        // SAFETY (all unsafe calls): the CPU features were checked just above.
        #[cfg(target_arch = "x86_64")]
        (Isa::Avx512, true) => {
            let slab = run_blocks::<ONE_L512>(table, &steps, mu, |t, s, m, a| unsafe {
                one_avx512(t, s, m, a)
            });
            unpack::<ONE_L512>(table.form, k, mu.len(), &slab)
        }
        #[cfg(target_arch = "x86_64")]
        (Isa::Avx512, false) => {
            let slab = run_blocks::<L512>(table, &steps, mu, |t, s, m, a| unsafe {
                blocks_avx512(t, s, m, a)
            });
            unpack::<L512>(table.form, k, mu.len(), &slab)
        }
        #[cfg(target_arch = "x86_64")]
        (Isa::Avx2, true) => {
            let slab = run_blocks::<ONE_L256>(table, &steps, mu, |t, s, m, a| unsafe {
                one_avx2(t, s, m, a)
            });
            unpack::<ONE_L256>(table.form, k, mu.len(), &slab)
        }
        #[cfg(target_arch = "x86_64")]
        (Isa::Avx2, false) => {
            let slab = run_blocks::<L256>(table, &steps, mu, |t, s, m, a| unsafe {
                blocks_avx2(t, s, m, a)
            });
            unpack::<L256>(table.form, k, mu.len(), &slab)
        }
        (_, true) => {
            let slab = run_blocks::<ONE_L128>(table, &steps, mu, one_portable);
            unpack::<ONE_L128>(table.form, k, mu.len(), &slab)
        }
        (_, false) => {
            let slab = run_blocks::<L256>(table, &steps, mu, blocks_portable);
            unpack::<L256>(table.form, k, mu.len(), &slab)
        }
    }
}

/// S1 = (Σ⁺ + Σ⁻)/2, S2 = (Σ⁺ − Σ⁻)/2 (or S1, S2 themselves in [`Form::Direct`]) from the
/// slab of `run_blocks`.
fn unpack<const L: usize>(
    form: Form,
    components: usize,
    angles: usize,
    slab: &[f64],
) -> Vec<(Vec<Complex64>, Vec<Complex64>)> {
    let stride = 4 * L * components;
    (0..components)
        .map(|k| {
            let mut s1 = Vec::with_capacity(angles);
            let mut s2 = Vec::with_capacity(angles);
            for j in 0..angles {
                let base = (j / L) * stride + k * 4 * L + j % L;
                let first = Complex64::new(slab[base], slab[base + L]);
                let second = Complex64::new(slab[base + 2 * L], slab[base + 3 * L]);
                match form {
                    Form::Direct => {
                        s1.push(first);
                        s2.push(second);
                    }
                    Form::SumDifference => {
                        s1.push(0.5 * (first + second));
                        s2.push(0.5 * (first - second));
                    }
                }
            }
            (s1, s2)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every compiled version, one and many components, against a plain scalar sum of BH (4.74)
    /// over the mie module's π_n, τ_n (only the selected version runs in the other tests).
    #[test]
    fn every_version_matches_the_scalar_sum() {
        for (components, form) in [
            (1, Form::SumDifference),
            (1, Form::Direct),
            (3, Form::SumDifference),
        ] {
            every_version_matches_the_scalar_sum_with(components, form);
        }
    }

    fn every_version_matches_the_scalar_sum_with(components: usize, form: Form) {
        let terms = 300;
        let coefficient = |k: usize, n: usize| {
            let t = (n * (k + 1)) as f64;
            (
                Complex64::new((0.37 * t).sin(), (0.11 * t).cos()) / (1.0 + k as f64),
                Complex64::new((0.23 * t).cos(), -(0.05 * t).sin()),
            )
        };
        let mut weights = Vec::new();
        for k in 0..components {
            for n in 1..=terms {
                let (a, b) = coefficient(k, n);
                weights.push(match form {
                    Form::Direct => Weight::direct(n, a, b),
                    Form::SumDifference => Weight::new(n, a, b),
                });
            }
        }
        let table = WeightTable {
            terms,
            components,
            weights,
            form,
        };
        // 77 angles: partial blocks for L = 4, 8 and 32; both poles and 90°.
        let mu: Vec<f64> = (0..77)
            .map(|j| (std::f64::consts::PI * j as f64 / 76.0).cos())
            .collect();
        let mut reference = vec![(vec![], vec![]); components];
        for &m in &mu {
            let (pi, tau) = crate::mie::angular_functions(m, terms);
            for (k, (r1, r2)) in reference.iter_mut().enumerate() {
                let (mut s1, mut s2) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
                for n in 1..=terms {
                    let (a, b) = coefficient(k, n);
                    let c = (2 * n + 1) as f64 / (n * (n + 1)) as f64;
                    s1 += c * (a * pi[n] + b * tau[n]);
                    s2 += c * (a * tau[n] + b * pi[n]);
                }
                r1.push(s1);
                r2.push(s2);
            }
        }
        let peak = reference
            .iter()
            .flat_map(|(a, b)| a.iter().chain(b))
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        for simd in available() {
            let got = amplitude_sums_with(simd, &table, &mu);
            let mut worst = 0.0f64;
            for ((g1, g2), (r1, r2)) in got.iter().zip(&reference) {
                for (g, r) in g1.iter().zip(r1).chain(g2.iter().zip(r2)) {
                    worst = worst.max((g - r).norm() / peak);
                }
            }
            println!("{simd:?}, {components} components, {form:?}: max |kernel − scalar| / peak = {worst:.1e}");
            assert!(
                worst < 1e-14,
                "{simd:?}, {components}, {form:?}: {worst:.2e}"
            );
        }
    }
}
