//! Lorenz–Mie speed: the two workloads of issue 3.
//! - S1, S2 at 20,000 angles in 80°…150° for x = 9942, m = 1.3317 (coefficients included).
//! - Q's for 1,000 sizes x ∈ [1, 1000], m = 1.3317 (no angles).
//!
//! - the amplitude kernel alone on the 20,000 angles (coefficients computed once).
//! - the coefficients a_n, b_n alone (Riccati–Bessel sweep + BH algebra) at x = 9942 and 1e5,
//!   real m = 1.3317 (blocked real loop) and complex m = 1.33+1e-8i, and the complex ratio
//!   sweep `psi_ratio_difference` alone at x = 1e4, 1e5.
//!
//! Times are CPU time of the process (all threads, `getrusage`; see `common`), so the 2-thread
//! kernel benches report the sum over both threads. Peer times are not kept here: `references/bench_peers.py` measures them beside
//! `glare bench mie` in one run. `GLARE_SIMD=avx2` benches the AVX2 kernel on an AVX-512 CPU.

mod common;

use common::CpuTime;
use criterion::{criterion_group, criterion_main, Criterion};
use glare::mie::{self, TermRule};
use num_complex::Complex64;
use rayon::prelude::*;
use std::hint::black_box;

fn angles_20000() -> Vec<f64> {
    (0..20_000)
        .map(|i| 80.0 + 70.0 * i as f64 / 19_999.0)
        .collect()
}

fn bench_angles(c: &mut Criterion<CpuTime>) {
    let angles = angles_20000();
    let m = Complex64::new(1.3317, 0.0);
    let mut group = c.benchmark_group("mie");
    group.sample_size(10);
    group.bench_function("s1_s2_20000_angles_x9942", |b| {
        b.iter(|| {
            let coeffs = mie::coefficients(9942.0, m, TermRule::default()).unwrap();
            black_box(mie::amplitudes(&coeffs, &angles).unwrap())
        })
    });
    let coeffs = mie::coefficients(9942.0, m, TermRule::default()).unwrap();
    group.bench_function("kernel_20000_angles_x9942", |b| {
        b.iter(|| black_box(mie::amplitudes(&coeffs, &angles).unwrap()))
    });
    group.bench_function("q_1000_sizes_x1_1000", |b| {
        b.iter(|| {
            let q: Vec<f64> = (0..1000)
                .into_par_iter()
                .map(|i| {
                    let x = 1.0 + 999.0 * i as f64 / 999.0;
                    mie::sphere_efficiencies(x, m, TermRule::default())
                        .unwrap()
                        .qext
                })
                .collect();
            black_box(q)
        })
    });
    group.finish();
}

fn bench_coefficients(c: &mut Criterion<CpuTime>) {
    let mut group = c.benchmark_group("mie_coefficients");
    group.sample_size(20);
    let real = Complex64::new(1.3317, 0.0);
    let complex = Complex64::new(1.33, 1e-8);
    for (x, xs) in [(9942.0, "x9942"), (1e5, "x1e5")] {
        for (m, ms) in [(real, "real_m"), (complex, "complex_m")] {
            group.bench_function(format!("coefficients_{xs}_{ms}"), |b| {
                b.iter(|| {
                    mie::coefficients(black_box(x), black_box(m), TermRule::default()).unwrap()
                })
            });
        }
        let n_max = mie::wiscombe_terms(x) + 200;
        group.bench_function(format!("sweep_complex_{xs}"), |b| {
            b.iter(|| mie::psi_ratio_difference(black_box(x), black_box(complex), n_max))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().with_measurement(CpuTime);
    targets = bench_angles, bench_coefficients
}
criterion_main!(benches);
