//! Stability suite for the Lorenz–Mie module: the D_n start index, smoothness in x, extremes of
//! x and m, domain errors, and "no panic, no NaN" under proptest.

use glare::mie::{self, TermRule};
use glare::GlareError;
use num_complex::Complex64;
use proptest::prelude::*;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// Max relative difference of D_n(z), n ≤ n_max, between a start index and a far start
/// (twice ours + 500), which is exact to rounding.
fn start_error(z: Complex64, n_max: usize, start: usize) -> f64 {
    let far = mie::log_derivative_from(z, n_max, 2 * mie::downward_start(z.norm(), n_max) + 500);
    let d = mie::log_derivative_from(z, n_max, start);
    (0..=n_max)
        .map(|n| (d[n] - far[n]).norm() / far[n].norm())
        .fold(0.0, f64::max)
}

#[test]
fn downward_start_index_is_enough_and_mx_plus_16_is_not() {
    // PHYSICS.md: a start at |mx| + 16 fails for x ≳ 1000 (the start error is not damped through
    // the turning point |mx| ± |mx|^{1/3} and then persists through the neutral region n < |mx|).
    for &(x, m) in &[
        (10.0, c(1.3317, 0.0)),
        (1000.0, c(1.3317, 1e-8)),
        (5000.0, c(1.3317, 1e-8)),
        (5000.0, c(0.75, 0.0)),
        (5000.0, c(1.0001, 0.0)),
        (20000.0, c(1.3317, 1e-8)),
        (1000.0, c(10.0, 10.0)),
    ] {
        let z = m * x;
        let n_max = mie::wiscombe_terms(x) + 50;
        let ours = start_error(z, n_max, mie::downward_start(z.norm(), n_max));
        assert!(ours < 1e-15, "x={x}, m={m}: our start leaves {ours:e}");
        if x >= 1000.0 && m.im < 1.0 {
            let naive = start_error(z, n_max, (z.norm() + 16.0) as usize);
            assert!(
                naive > 1e-6,
                "x={x}, m={m}: |mx|+16 unexpectedly fine ({naive:e})"
            );
        }
    }
}

/// Residual of each interior point against the cubic through its four neighbours, relative to
/// the range of the scan: ~h⁴ Q'''' for a smooth curve, O(1) at a numerical spike.
fn worst_spike(values: &[f64]) -> f64 {
    let range = values.iter().cloned().fold(f64::MIN, f64::max)
        - values.iter().cloned().fold(f64::MAX, f64::min);
    (2..values.len() - 2)
        .map(|i| {
            let interp =
                (-values[i - 2] + 4.0 * values[i - 1] + 4.0 * values[i + 1] - values[i + 2]) / 6.0;
            (values[i] - interp).abs() / range
        })
        .fold(0.0, f64::max)
}

#[test]
fn smooth_in_x_across_resonances() {
    // Steps well below the resonance widths (set by the absorption here), so a smooth curve
    // interpolates to ~1e-8 and any numerical spike (a bad D_n start, a jump in the term count,
    // a lost digit) stands out. The term count changes many times inside each scan.
    let scans = [
        (c(1.33, 1e-3), 50.0, 1e-3, 600),
        (c(1.3317, 1e-3), 1000.0, 1e-3, 800),
        (c(0.75, 1e-3), 200.0, 2e-3, 600),
    ];
    for (m, x0, h, count) in scans {
        let mut q_ext = Vec::with_capacity(count);
        let mut s90 = Vec::with_capacity(count);
        let mut terms = std::collections::BTreeSet::new();
        for i in 0..count {
            let x = x0 + h * i as f64;
            let sol = mie::solve(x, m, &[90.0], TermRule::default()).unwrap();
            terms.insert(sol.coefficients.terms());
            q_ext.push(sol.efficiencies.qext);
            s90.push(sol.amplitudes.s1[0].norm_sqr());
        }
        assert!(
            terms.len() > 1,
            "scan at x0={x0} did not cross a term-count change"
        );
        let (sq, ss) = (worst_spike(&q_ext), worst_spike(&s90));
        println!(
            "m={m}, x0={x0}: worst spike Q_ext {sq:.1e}, |S1(90)|² {ss:.1e}, term counts {terms:?}"
        );
        assert!(sq < 1e-6, "m={m}, x0={x0}: Q_ext spike {sq:e}");
        // The detector sees a 1e-5 glitch at one point.
        let mut glitched = q_ext.clone();
        glitched[count / 2] += 1e-5 * (q_ext[count / 2]);
        assert!(worst_spike(&glitched) > 1e-6);
        assert!(ss < 1e-6, "m={m}, x0={x0}: |S1(90°)|² spike {ss:e}");
    }
}

#[test]
fn finite_and_sane_at_the_extremes() {
    let sizes = [1e-8, 1e-6, 1e-3, 1.0, 1e3, 1e5];
    let indices = [
        c(1.0 + 1e-6, 0.0),
        c(10.0, 10.0),
        c(1.33, 10.0),
        c(0.75, 0.0),
        c(1.33, 0.0),
        c(1.33, 1e-9),
        c(1.0, 0.0),
        c(1e-3, 0.0),
    ];
    let angles = [0.0, 1e-7, 45.0, 90.0, 137.5, 179.9999999, 180.0];
    for &x in &sizes {
        for &m in &indices {
            let sol = mie::solve(x, m, &angles, TermRule::default())
                .unwrap_or_else(|e| panic!("x={x}, m={m}: {e}"));
            let e = sol.efficiencies;
            let id = format!("x={x}, m={m}");
            for v in [
                e.qext,
                e.qsca,
                e.qabs,
                e.qback,
                e.qpr,
                e.g,
                sol.error_estimate,
            ] {
                assert!(v.is_finite(), "{id}: non-finite {e:?}");
            }
            assert!(
                e.qsca >= 0.0 && e.qabs >= 0.0 && e.qback >= 0.0,
                "{id}: {e:?}"
            );
            assert!(e.g.abs() <= 1.0 + 1e-12, "{id}: g = {}", e.g);
            // Large spheres: extinction paradox Q_ext → 2.
            if x >= 1e3 && m != c(1.0, 0.0) && (m - 1.0).norm() > 1e-3 {
                assert!((e.qext - 2.0).abs() < 0.1, "{id}: Q_ext = {}", e.qext);
            }
            if m == c(1.0, 0.0) {
                assert_eq!(e.qext, 0.0, "{id}: m = 1 scatters nothing");
            }
            for z in sol.amplitudes.s1.iter().chain(&sol.amplitudes.s2) {
                assert!(z.re.is_finite() && z.im.is_finite(), "{id}: S = {z}");
            }
            // Rayleigh limit (BH (5.8)): Q_sca = (8/3) x⁴ |(m²−1)/(m²+2)|².
            if x <= 1e-3 && m != c(1.0, 0.0) {
                let m2 = m * m;
                let rayleigh = 8.0 / 3.0 * x.powi(4) * ((m2 - 1.0) / (m2 + 2.0)).norm_sqr();
                assert!(
                    (e.qsca - rayleigh).abs() <= 1e-4 * rayleigh + 1e-300,
                    "{id}: Q_sca {} vs Rayleigh {rayleigh}",
                    e.qsca
                );
            }
        }
    }
    // The largest accepted sphere, a few angles.
    let sol = mie::solve(1e6, c(1.33, 0.0), &[0.0, 90.0, 180.0], TermRule::default()).unwrap();
    assert!(sol.efficiencies.qext.is_finite() && (sol.efficiencies.qext - 2.0).abs() < 0.01);
}

fn field_of(err: GlareError) -> String {
    match err {
        GlareError::InvalidInput { field, .. } => field,
        other => panic!("expected InvalidInput, got {other}"),
    }
}

#[test]
fn clear_errors_outside_the_domain() {
    let ok_m = c(1.33, 0.0);
    let cases: Vec<(f64, Complex64, Vec<f64>, TermRule, &str)> = vec![
        (0.0, ok_m, vec![0.0], TermRule::default(), "x"),
        (-1.0, ok_m, vec![0.0], TermRule::default(), "x"),
        (f64::NAN, ok_m, vec![0.0], TermRule::default(), "x"),
        (f64::INFINITY, ok_m, vec![0.0], TermRule::default(), "x"),
        (1e-9, ok_m, vec![0.0], TermRule::default(), "x"),
        (2e6, ok_m, vec![0.0], TermRule::default(), "x"),
        (10.0, c(f64::NAN, 0.0), vec![0.0], TermRule::default(), "m"),
        (
            10.0,
            c(1.33, f64::INFINITY),
            vec![0.0],
            TermRule::default(),
            "m",
        ),
        (10.0, c(1.33, -1e-3), vec![0.0], TermRule::default(), "m"),
        (10.0, c(-1.33, 0.0), vec![0.0], TermRule::default(), "m"),
        (10.0, c(0.0, 0.0), vec![0.0], TermRule::default(), "m"),
        (10.0, c(2e3, 0.0), vec![0.0], TermRule::default(), "m"),
        (1e6, c(500.0, 0.0), vec![0.0], TermRule::default(), "|m|·x"),
        (10.0, ok_m, vec![], TermRule::default(), "angles"),
        (10.0, ok_m, vec![-0.1], TermRule::default(), "angle"),
        (10.0, ok_m, vec![180.1], TermRule::default(), "angle"),
        (10.0, ok_m, vec![f64::NAN], TermRule::default(), "angle"),
        (10.0, ok_m, vec![0.0], TermRule::Fixed(0), "terms"),
        (10.0, ok_m, vec![0.0], TermRule::Tolerance(0.0), "tolerance"),
        (
            10.0,
            ok_m,
            vec![0.0],
            TermRule::Tolerance(f64::NAN),
            "tolerance",
        ),
    ];
    for (x, m, angles, rule, field) in cases {
        let err = mie::solve(x, m, &angles, rule).expect_err(&format!("x={x}, m={m}, {angles:?}"));
        let text = err.to_string();
        assert_eq!(field_of(err), field, "{text}");
        assert!(text.contains("invalid"), "{text}");
    }
}

#[test]
fn term_rules_and_truncation() {
    let m = c(1.3317, 1e-8);
    let x = 1000.0;
    let full = mie::coefficients(x, m, TermRule::default()).unwrap();
    let wiscombe = mie::coefficients(x, m, TermRule::Wiscombe).unwrap();
    assert_eq!(wiscombe.terms(), mie::wiscombe_terms(x));
    assert!(full.terms() > wiscombe.terms());
    // Wiscombe's N leaves ~1e-7 at dim angles (PHYSICS.md); the default reaches rounding.
    let angles: Vec<f64> = (0..=180).map(|i| i as f64).collect();
    let reference = mie::coefficients(x, m, TermRule::Fixed(full.terms() + 100)).unwrap();
    let pointwise = |c: &mie::Coefficients| {
        let a = mie::amplitudes(c, &angles).unwrap();
        let r = mie::amplitudes(&reference, &angles).unwrap();
        a.s1.iter()
            .zip(&r.s1)
            .map(|(s, t)| (s - t).norm() / t.norm())
            .fold(0.0, f64::max)
    };
    let (e_full, e_wisc) = (pointwise(&full), pointwise(&wiscombe));
    assert!(e_full < 1e-14, "default rule pointwise error {e_full:e}");
    assert!(e_wisc > 1e-9, "Wiscombe's N pointwise error {e_wisc:e}");
    // A truncated set equals a fresh fixed-term computation.
    let cut = reference.truncated(wiscombe.terms());
    assert_eq!(cut.terms(), wiscombe.terms());
    for i in 0..cut.terms() {
        assert!(
            (cut.a()[i] - wiscombe.a()[i]).norm() <= 1e-15 * wiscombe.a()[i].norm().max(1e-300)
        );
    }
    assert!(cut.tail_bound() > reference.tail_bound());
}

#[test]
fn angular_functions_closed_forms() {
    // π_2 = 3μ, τ_2 = 3 cos 2θ; π_n(1) = τ_n(1) = n(n+1)/2 exactly (BH (4.47)).
    for &mu in &[-1.0, -0.3, 0.0, 0.5, 1.0] {
        let (pi, tau) = mie::angular_functions(mu, 3000);
        assert!((pi[2] - 3.0 * mu).abs() < 1e-15);
        assert!((tau[2] - 3.0 * (2.0 * mu * mu - 1.0)).abs() < 1e-15);
        if mu == 1.0 {
            for n in [10usize, 1000, 3000] {
                let exact = (n * (n + 1) / 2) as f64;
                assert!(
                    (pi[n] - exact).abs() <= 1e-14 * exact,
                    "pi_{n}(1) = {}",
                    pi[n]
                );
                assert!(
                    (tau[n] - exact).abs() <= 1e-14 * exact,
                    "tau_{n}(1) = {}",
                    tau[n]
                );
            }
        }
    }
    // The SIMD amplitude kernel equals the plain sum over the scalar angular functions.
    let coeffs = mie::coefficients(300.0, c(1.5, 0.01), TermRule::default()).unwrap();
    let angles = [0.0, 12.5, 77.0, 90.0, 133.3, 180.0];
    let amp = mie::amplitudes(&coeffs, &angles).unwrap();
    for (i, &t) in angles.iter().enumerate() {
        let (pi, tau) = mie::angular_functions(t.to_radians().cos(), coeffs.terms());
        let mut s1 = c(0.0, 0.0);
        for n in 1..=coeffs.terms() {
            let w = (2 * n + 1) as f64 / (n * (n + 1)) as f64;
            s1 += (coeffs.a()[n - 1] * pi[n] + coeffs.b()[n - 1] * tau[n]) * w;
        }
        assert!((amp.s1[i] - s1).norm() <= 1e-11 * amp.s1[0].norm(), "θ={t}");
    }
}

#[test]
fn mueller_and_phase_function() {
    let sol = mie::solve(
        5.0,
        c(1.5, 0.0),
        &[0.0, 30.0, 90.0, 150.0, 180.0],
        TermRule::default(),
    )
    .unwrap();
    for (s1, s2) in sol.amplitudes.s1.iter().zip(&sol.amplitudes.s2) {
        let mm = mie::mueller(*s1, *s2);
        // S11² = S12² + S33² + S34² for a single sphere (BH p. 112 / (4.77)).
        let lhs = mm.s11 * mm.s11;
        let rhs = mm.s12 * mm.s12 + mm.s33 * mm.s33 + mm.s34 * mm.s34;
        assert!((lhs - rhs).abs() <= 1e-12 * lhs);
    }
    // ∫ p dΩ = 1 by Gauss–Legendre-free trapezoid on a fine grid.
    let angles: Vec<f64> = (0..=18000).map(|i| i as f64 * 0.01).collect();
    let sol = mie::solve(5.0, c(1.5, 0.0), &angles, TermRule::default()).unwrap();
    let q = sol.efficiencies.qsca;
    let mut integral = 0.0;
    for i in 1..angles.len() {
        let f = |j: usize| {
            mie::phase_function(sol.amplitudes.s1[j], sol.amplitudes.s2[j], 5.0, q).unwrap()
                * angles[j].to_radians().sin()
        };
        integral += 0.5 * (f(i) + f(i - 1)) * (angles[i] - angles[i - 1]).to_radians();
    }
    integral *= 2.0 * std::f64::consts::PI;
    assert!((integral - 1.0).abs() < 1e-6, "∫p dΩ = {integral}");
    assert!(mie::phase_function(c(0.0, 0.0), c(0.0, 0.0), 5.0, 0.0).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn no_panic_no_nan_in_the_domain(
        log_x in -8.0f64..3.5,
        n in 0.001f64..20.0,
        log_k in -12.0f64..1.3,
        absorbing in proptest::bool::ANY,
        theta in 0.0f64..=180.0,
    ) {
        let x = 10f64.powf(log_x);
        let m = c(n, if absorbing { 10f64.powf(log_k) } else { 0.0 });
        prop_assume!(m.norm() >= 1e-3);
        let sol = mie::solve(x, m, &[0.0, theta, 180.0], TermRule::default()).unwrap();
        let e = sol.efficiencies;
        for v in [e.qext, e.qsca, e.qabs, e.qback, e.qpr, e.g, sol.error_estimate] {
            prop_assert!(v.is_finite());
        }
        prop_assert!(e.qsca >= 0.0 && e.qabs >= 0.0);
        for z in sol.amplitudes.s1.iter().chain(&sol.amplitudes.s2) {
            prop_assert!(z.re.is_finite() && z.im.is_finite());
        }
        // Optical theorem (BH (4.76)), relative to the size of the forward amplitude.
        let s0 = sol.amplitudes.s1[0];
        prop_assert!((4.0 / (x * x) * s0.re - e.qext).abs() <= 1e-10 * (4.0 / (x * x) * s0.norm()) + 1e-300);
    }

    #[test]
    fn errors_not_panics_outside_the_domain(
        x in proptest::num::f64::ANY,
        re in proptest::num::f64::ANY,
        im in proptest::num::f64::ANY,
        theta in proptest::num::f64::ANY,
    ) {
        let m = c(re, im);
        let inside = x.is_finite() && (mie::X_MIN..=mie::X_MAX).contains(&x)
            && re.is_finite() && im.is_finite() && re >= 0.0 && im >= 0.0
            && (1e-3..=1e3).contains(&m.norm()) && m.norm() * x <= 1e8
            && theta.is_finite() && (0.0..=180.0).contains(&theta);
        prop_assume!(!inside || x < 1e4);
        let result = mie::solve(x, m, &[theta], TermRule::default());
        prop_assert_eq!(result.is_ok(), inside);
    }
}

#[test]
fn far_too_many_terms_stay_finite_and_change_nothing() {
    // PHYSICS.md: NaN from 0/0 when too many terms are summed for large spheres; overflow of
    // unscaled functions for tiny spheres. Ask for 3× (and 1e4×) the needed terms.
    for &(x, n) in &[(1e4, 30_000usize), (1.0, 10_000), (1e-6, 10_000)] {
        let m = c(1.3317, 1e-8);
        let default = mie::solve(x, m, &[0.0, 90.0, 180.0], TermRule::default()).unwrap();
        let many = mie::solve(x, m, &[0.0, 90.0, 180.0], TermRule::Fixed(n)).unwrap();
        for (s, t) in many.amplitudes.s1.iter().zip(&default.amplitudes.s1) {
            assert!(s.re.is_finite() && s.im.is_finite(), "x={x}: {s}");
            // Same to rounding (the D_n start moves with the term count).
            assert!(
                (s - t).norm() <= 1e-13 * default.amplitudes.s1[0].norm(),
                "x={x}: {s} vs {t}"
            );
        }
        assert!(
            (many.efficiencies.qext - default.efficiencies.qext).abs()
                <= 1e-13 * default.efficiencies.qext
        );
    }
}
