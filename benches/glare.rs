//! The glare-image engine at the paper's size: x = 9942, half-aperture 3.6°, 1,000 w points,
//! tolerance 1e-6 of the peak, with a cheap synthetic amplitude source whose bandwidth is like
//! Mie's (local frequencies x·w_p up to |w_p| ≈ 1). Reports the number of S evaluations the rule
//! needs: the Mie cost of the image is that count × the cost of one Mie angle.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use glare::debye::Component;
use glare::glare::{
    glare_image, w_grid, DebyeComponents, FnAmplitudes, ImageSetup, Lens, MieAmplitudes,
};
use glare::mie::{self, TermRule};
use num_complex::Complex64;

const X: f64 = 9942.0;
const THETA0_DEG: f64 = 95.0;

/// p = 0-like reflection (w = cos(θ/2)), a curved p = 3-like term, a near-grazing term at
/// w ≈ −0.995 (the highest local frequency Mie amplitudes have) and a smooth background.
fn synthetic(theta: f64) -> (Complex64, Complex64) {
    let t0 = THETA0_DEG.to_radians();
    let d = theta - t0;
    let p0 = Complex64::from_polar(0.5 * X * (1.0 + 0.2 * d), -2.0 * X * (0.5 * theta).sin());
    let p3 = Complex64::from_polar(0.03 * X, X * (0.6 * theta + 0.3 * d * d));
    let edge = Complex64::from_polar(0.002 * X, X * 0.995 * theta);
    let bg = Complex64::new(0.01 * X, 0.0);
    (p0 + p3 + edge + bg, -p0 + 0.8 * p3 - edge + bg)
}

fn setup() -> ImageSetup {
    let mut s = ImageSetup::new(X, THETA0_DEG, Lens::HalfAngleDeg(3.6));
    s.w = w_grid(-1.2, 1.2, 2.4 / 999.0).unwrap();
    s.w.truncate(1000);
    s.tolerance = 1e-6;
    s
}

fn report() {
    let s = setup();
    let src = FnAmplitudes(synthetic);
    let img = glare_image(&s, &src).unwrap();
    // converged reference: 4× the panels
    let mut r = s.clone();
    r.fixed_panels = Some(img.panels() * 4);
    let reference = glare_image(&r, &src).unwrap();
    let peak = reference.intensity().iter().fold(0.0f64, |m, v| m.max(*v));
    let err = img
        .intensity()
        .iter()
        .zip(reference.intensity())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / peak;
    let t = std::time::Instant::now();
    let n = 20;
    for _ in 0..n {
        black_box(glare_image(&s, &src).unwrap());
    }
    println!(
        "glare image x={X} half-aperture 3.6° w points {}: {} S evaluations ({} in the final rule, \
         {} panels × {}), error estimate {:.2e} of peak, true error vs 4× panels {:.2e}, \
         {:.2} ms per image (mean of {n})",
        s.w.len(),
        img.amplitude_evaluations(),
        img.quadrature_points(),
        img.panels(),
        img.panel_order(),
        img.relative_error_estimate(),
        err,
        t.elapsed().as_secs_f64() * 1e3 / n as f64
    );
}

/// The paper's drop: 2 mm, 632 nm in air (x ≈ 9944), water m = 1.3317 + 1.5e-8 i.
fn mie_report_and_bench(c: &mut Criterion) {
    let x = 9944.45;
    let m = Complex64::new(1.3317, 1.5e-8);
    let mut s = setup();
    s.x = x;
    let run = || {
        let src = MieAmplitudes::new(x, m, TermRule::default()).unwrap();
        glare_image(&s, &src).unwrap()
    };
    let img = run();
    let t = std::time::Instant::now();
    let n = 10;
    for _ in 0..n {
        black_box(run());
    }
    let mie_s = t.elapsed().as_secs_f64() / n as f64;
    // per-order Debye images p = 0..7 (+ everything beyond), each to 1e-6 of the total's peak
    let coef = mie::coefficients(x, m, TermRule::default()).unwrap();
    let peak = img.intensity().iter().fold(0.0f64, |a, v| a.max(*v));
    let mut order_setup = s.clone();
    order_setup.reference_intensity = Some(peak);
    // all eight orders from one pass of the shared Debye kernel per node set
    let orders = || {
        let shared = DebyeComponents::new(&coef, (0..=7).map(Component::Order).collect()).unwrap();
        let mut evaluations = 0;
        for k in 0..=7 {
            evaluations += glare_image(&order_setup, &shared.view(k).unwrap())
                .unwrap()
                .amplitude_evaluations();
        }
        evaluations
    };
    let t = std::time::Instant::now();
    let order_evaluations = orders();
    let orders_s = t.elapsed().as_secs_f64();
    println!(
        "Mie glare image x={x} θ0={THETA0_DEG}° 3.6° 1000 w tol 1e-6: {} Mie angles ({} panels × {}), \
         {:.1} ms per image incl. coefficients (mean of {n}), estimate {:.1e} of peak; \
         Debye p = 0..7 images: {order_evaluations} angles in total, {:.1} ms ({:.1}× the Mie image)",
        img.amplitude_evaluations(),
        img.panels(),
        img.panel_order(),
        mie_s * 1e3,
        img.relative_error_estimate(),
        orders_s * 1e3,
        orders_s / mie_s
    );
    c.bench_function("glare_image Mie x=9944 3.6deg 1000w tol1e-6", |b| {
        b.iter(|| black_box(run()))
    });
}

fn bench(c: &mut Criterion) {
    report();
    let s = setup();
    let src = FnAmplitudes(synthetic);
    c.bench_function("glare_image x=9942 3.6deg 1000w tol1e-6", |b| {
        b.iter(|| glare_image(black_box(&s), &src).unwrap())
    });
}

criterion_group!(benches, bench, mie_report_and_bench);
criterion_main!(benches);
