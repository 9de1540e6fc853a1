//! Lorenz–Mie against the committed references: the mpmath arbiter (40–55 digits), Wiscombe's
//! published MIEV0 values, and the identities of PHYSICS.md at every reference case.

mod common;

use common::{amplitude_error, load, pointwise_error, rel, RefCase};
use glare::mie::{self, TermRule};
use num_complex::Complex64;

struct Errors {
    s: f64,
    qback: f64,
    s_pointwise: f64,
    q: f64,
    coeff: f64,
}

fn compare(case: &RefCase) -> Errors {
    let sol = mie::solve(case.x, case.m, &case.angles_deg, TermRule::default()).unwrap();
    let e = sol.efficiencies;
    let s = amplitude_error(&sol.amplitudes.s1, &case.s1)
        .max(amplitude_error(&sol.amplitudes.s2, &case.s2));
    let s_pointwise = pointwise_error(&sol.amplitudes.s1, &case.s1)
        .max(pointwise_error(&sol.amplitudes.s2, &case.s2));
    let q = [
        rel(e.qext, case.qext),
        rel(e.qsca, case.qsca),
        rel(e.qabs, case.qabs),
        rel(e.g, case.g),
    ]
    .into_iter()
    .fold(0.0, f64::max);
    let qback = rel(e.qback, case.qback);
    let c = &sol.coefficients;
    let coeff = case
        .an_first
        .iter()
        .zip(c.a())
        .chain(case.bn_first.iter().zip(c.b()))
        .map(|(r, v)| (r - v).norm() / r.norm().max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max);
    Errors {
        s,
        qback,
        s_pointwise,
        q,
        coeff,
    }
}

/// Bounds at x = 1e5, from the measured errors over the eleven x = 1e5 cases: S 2.2e-14, Q 2.6e-14,
/// Q_back 4.6e-12 (before ψ_0 came from the Wronskian, `riccati::psi0_consistent`: 6.2e-13,
/// 1.2e-12, 8.7e-11, a systematic η cot x with sin(1e5) = 0.036).
const X_1E5_S_TOL: f64 = 5e-14;
const X_1E5_Q_TOL: f64 = 1e-13;
const X_1E5_QBACK_TOL: f64 = 2e-11;

#[test]
fn matches_mpmath_reference() {
    let Some(cases) = load("mpmath") else {
        panic!("references/mie/mpmath.json missing");
    };
    assert!(
        cases.len() > 100,
        "reference grid too small: {}",
        cases.len()
    );
    let ranges = [
        (0.0, 1e-3),
        (1e-3, 1.0),
        (1.0, 100.0),
        (100.0, 2e3),
        (2e3, 2.1e4),
        (2.1e4, 2e5),
    ];
    let mut failures = Vec::new();
    for &(lo, hi) in &ranges {
        let (mut s_max, mut q_max, mut pw_max, mut c_max, mut qb_max, mut count) =
            (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0);
        for case in cases.iter().filter(|c| c.x >= lo && c.x < hi) {
            let err = compare(case);
            s_max = s_max.max(err.s);
            q_max = q_max.max(err.q);
            pw_max = pw_max.max(err.s_pointwise);
            c_max = c_max.max(err.coeff);
            count += 1;
            let (s_tol, q_tol) = if case.x <= 2e4 {
                (1e-11, 1e-10)
            } else {
                (X_1E5_S_TOL, X_1E5_Q_TOL)
            };
            // Q_back at m → 1 cancels 1e4-fold in its alternating sum; it holds the same bound
            // because a_n − b_n is computed from its own closed form.
            let qback_tol = if case.x <= 2e4 {
                q_tol
            } else {
                X_1E5_QBACK_TOL
            };
            if err.s > s_tol || err.q > q_tol || err.qback > qback_tol {
                failures.push(format!(
                    "{}: S err {:.2e}, Q err {:.2e}, Q_back err {:.2e} (allowed {qback_tol:.1e})",
                    case.id, err.s, err.q, err.qback
                ));
            }
            q_max = q_max.max(err.q);
            qb_max = qb_max.max(err.qback);
            if err.qback > q_tol {
                println!(
                    "  {}: Q_back err {:.2e} (above {q_tol:.0e})",
                    case.id, err.qback
                );
            }
        }
        println!(
            "x in [{lo:e}, {hi:e}): {count} cases, max S err {s_max:.2e} (pointwise {pw_max:.2e}), max Q rel err {q_max:.2e} (Q_back {qb_max:.2e}), a_n/b_n rel err {c_max:.2e}"
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn identities_at_every_reference_case() {
    let cases = load("mpmath").expect("references/mie/mpmath.json");
    for case in &cases {
        let sol = mie::solve(case.x, case.m, &[0.0, 180.0], TermRule::default()).unwrap();
        let e = sol.efficiencies;
        let (s1, s2) = (&sol.amplitudes.s1, &sol.amplitudes.s2);
        // Optical theorem Q_ext = (4/x²) Re S(0) (BH (4.76)): independent of the Q sums.
        let q_ext_theorem = 4.0 / (case.x * case.x) * s1[0].re;
        assert!(
            rel(q_ext_theorem, e.qext) < 1e-12,
            "{}: optical theorem {q_ext_theorem} vs {}",
            case.id,
            e.qext
        );
        if case.m.im == 0.0 {
            assert_eq!(e.qabs, 0.0, "{}", case.id);
            assert!(rel(e.qext, e.qsca) < 1e-14, "{}", case.id);
        }
        let scale = s1[0].norm().max(s1[1].norm());
        assert!(
            (s1[0] - s2[0]).norm() <= 1e-14 * scale,
            "{}: S1(0) ≠ S2(0)",
            case.id
        );
        assert!(
            (s1[1] + s2[1]).norm() <= 1e-13 * s1[1].norm().max(1e-300),
            "{}: S1(180) ≠ −S2(180)",
            case.id
        );
        // Q_back = 4|S1(π)|²/x² (BH (4.82)).
        let qback = 4.0 * s1[1].norm_sqr() / (case.x * case.x);
        assert!(
            rel(qback, e.qback) < 1e-12,
            "{}: qback {qback} vs {}",
            case.id,
            e.qback
        );
    }
}

/// Wiscombe (1979/1980) MIEV0 test values, quoted in PHYSICS.md in his notation m = n − ik, which
/// is this crate's m = n + ik. Published to 7 digits: compare at 5e-7 relative.
#[test]
fn wiscombe_miev0_published_values() {
    // (n, k in our convention, x, Q_ext or None, Q_sca, g)
    let table: [(f64, f64, f64, Option<f64>, f64, f64); 6] = [
        (0.75, 0.0, 10.0, None, 2.232265, 0.896473),
        (0.75, 0.0, 1000.0, None, 1.997908, 0.844944),
        (1.33, 1e-5, 100.0, None, 2.096594, 0.868959),
        (1.33, 1e-5, 10000.0, None, 1.723857, 0.907840),
        (1.5, 1.0, 100.0, Some(2.097502), 1.283697, 0.850252),
        (10.0, 10.0, 10000.0, None, 1.795393, 0.548194),
    ];
    for (n, k, x, qext, qsca, g) in table {
        let c = mie::coefficients(x, Complex64::new(n, k), TermRule::default()).unwrap();
        let e = mie::efficiencies(&c);
        let close = |a: f64, b: f64| (a - b).abs() <= 5.1e-7 * b.abs().max(1.0) + 5e-7;
        assert!(
            close(e.qsca, qsca),
            "m={n}+{k}i x={x}: Q_sca {} vs {qsca}",
            e.qsca
        );
        assert!(close(e.g, g), "m={n}+{k}i x={x}: g {} vs {g}", e.g);
        if let Some(q) = qext {
            assert!(
                close(e.qext, q),
                "m={n}+{k}i x={x}: Q_ext {} vs {q}",
                e.qext
            );
        }
    }
}

/// The reported error estimate bounds the actual error against the arbiter, measured where it is
/// hardest: at side and back angles only (θ ≥ 60°), so max |S| is a dim-angle scale.
#[test]
fn error_estimate_bounds_the_actual_error() {
    let cases = load("mpmath").expect("references/mie/mpmath.json");
    for case in cases.iter().filter(|c| c.x <= 2e4) {
        let keep: Vec<usize> = (0..case.angles_deg.len())
            .filter(|&i| case.angles_deg[i] >= 60.0)
            .collect();
        let angles: Vec<f64> = keep.iter().map(|&i| case.angles_deg[i]).collect();
        let s1_ref: Vec<Complex64> = keep.iter().map(|&i| case.s1[i]).collect();
        let s2_ref: Vec<Complex64> = keep.iter().map(|&i| case.s2[i]).collect();
        let sol = mie::solve(case.x, case.m, &angles, TermRule::default()).unwrap();
        let err = amplitude_error(&sol.amplitudes.s1, &s1_ref)
            .max(amplitude_error(&sol.amplitudes.s2, &s2_ref));
        assert!(
            err <= sol.error_estimate,
            "{}: error {err:.2e} above the estimate {:.2e}",
            case.id,
            sol.error_estimate
        );
    }
}
