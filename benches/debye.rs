//! Debye-series speed at x = 9942 (water, m = 1.3317), 2,000 angles over a 7.2° window
//! (θ0 = 125° ± 3.6°, the glare-image use of issue 4):
//! - `coefficients_x9942_all_n`: interface coefficients for all n;
//! - `old_per_component_p0to7_rest`: p = 0…7 + remainder the old way, each component's a_n, b_n
//!   through `mie::amplitude_sums` on its own (π_n, τ_n recomputed nine times);
//! - `shared_kernel_p0to7_rest`: the same nine components in one pass (`debye::amplitudes`);
//! - `mie_s_full`: the full Mie S at the same angles (`mie::amplitudes`), the reference cost.
//!
//! The machine is shared, so wall-clock times swing with the load: criterion measures CPU time
//! (all threads, `getrusage`, see `common`), and `cpu_time_report` prints the CPU time per call
//! of the three amplitude paths side by side.

mod common;

use common::CpuTime;
use criterion::{criterion_group, criterion_main, Criterion};
use glare::debye::{amplitudes, Component, DebyeCoefficients};
use glare::mie::{self, TermRule};
use num_complex::Complex64;
use std::hint::black_box;

/// The bench's sphere, angles and components.
struct Case {
    mie_c: mie::Coefficients,
    d: DebyeCoefficients,
    angles: Vec<f64>,
    mu: Vec<f64>,
    comps: Vec<Component>,
}

fn case() -> Case {
    let m = Complex64::new(1.3317, 0.0);
    let mie_c = mie::coefficients(9942.0, m, TermRule::default()).unwrap();
    let d = DebyeCoefficients::for_mie(&mie_c).unwrap();
    let angles: Vec<f64> = (0..2000)
        .map(|i| 125.0 - 3.6 + 7.2 * i as f64 / 1999.0)
        .collect();
    let mu = angles.iter().map(|t| t.to_radians().cos()).collect();
    let mut comps: Vec<Component> = (0..=7).map(Component::Order).collect();
    comps.push(Component::AllExcept((0..=7).collect()));
    Case {
        mie_c,
        d,
        angles,
        mu,
        comps,
    }
}

/// The replaced path: each component on its own through the mie module's angular sum.
fn old_per_component(d: &DebyeCoefficients, comps: &[Component], mu: &[f64]) -> usize {
    comps
        .iter()
        .map(|comp| {
            let (a, b): (Vec<Complex64>, Vec<Complex64>) = (1..=d.terms())
                .map(|n| d.coefficient(comp, n).unwrap())
                .unzip();
            mie::amplitude_sums(&a, &b, mu).len()
        })
        .sum()
}

fn bench(c: &mut Criterion<CpuTime>) {
    let Case {
        mie_c,
        d,
        angles,
        mu,
        comps,
    } = case();
    let (x, m, terms) = (mie_c.x(), mie_c.m(), mie_c.terms());
    let mut group = c.benchmark_group("debye");
    group.sample_size(10);
    group.bench_function("coefficients_x9942_all_n", |b| {
        b.iter(|| DebyeCoefficients::with_terms(black_box(x), black_box(m), terms).unwrap())
    });
    group.bench_function("old_per_component_p0to7_rest", |b| {
        b.iter(|| old_per_component(&d, black_box(&comps), black_box(&mu)))
    });
    group.bench_function("shared_kernel_p0to7_rest", |b| {
        b.iter(|| amplitudes(&d, black_box(&comps), black_box(&angles)).unwrap())
    });
    group.bench_function("mie_s_full", |b| {
        b.iter(|| mie::amplitudes(&mie_c, black_box(&angles)).unwrap())
    });
    group.finish();
}

/// CPU time of this process (ns, all threads), if the kernel exposes it.
fn cpu_ns() -> Option<u64> {
    let mut total = 0;
    for entry in std::fs::read_dir("/proc/self/task").ok()? {
        let text = std::fs::read_to_string(entry.ok()?.path().join("schedstat")).ok()?;
        total += text.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(total)
}

fn cpu_ms_per_call(reps: usize, mut f: impl FnMut()) -> Option<f64> {
    f();
    let start = cpu_ns()?;
    (0..reps).for_each(|_| f());
    Some((cpu_ns()? - start) as f64 / reps as f64 / 1e6)
}

fn cpu_time_report(_: &mut Criterion<CpuTime>) {
    let Case {
        mie_c,
        d,
        angles,
        mu,
        comps,
    } = case();
    let mie_ms = cpu_ms_per_call(20, || {
        black_box(mie::amplitudes(&mie_c, black_box(&angles)).unwrap());
    });
    let new_ms = cpu_ms_per_call(10, || {
        black_box(amplitudes(&d, black_box(&comps), black_box(&angles)).unwrap());
    });
    let old_ms = cpu_ms_per_call(3, || {
        black_box(old_per_component(&d, black_box(&comps), black_box(&mu)));
    });
    if let (Some(mie_ms), Some(new_ms), Some(old_ms)) = (mie_ms, new_ms, old_ms) {
        println!(
            "CPU time per call (x = 9942, 2000 angles, p = 0..7 + rest, kernel {}): \
             Mie S {mie_ms:.2} ms, shared kernel {new_ms:.2} ms ({:.2}x Mie), \
             old per-component {old_ms:.2} ms ({:.2}x Mie, {:.2}x the shared kernel)",
            glare::debye::simd_kernel_name(),
            new_ms / mie_ms,
            old_ms / mie_ms,
            old_ms / new_ms
        );
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().with_measurement(CpuTime);
    targets = bench, cpu_time_report
}
criterion_main!(benches);
