//! The fast paths of the Mie core against the general ones:
//! - `sphere_efficiencies` (fused sums, no stored coefficients) must give exactly the numbers of
//!   `efficiencies(&coefficients(..))`, bit for bit, for every rule, real and complex m;
//! - the real-m loop (Im m = 0: real sweep and algebra) must agree with the complex loop (taken
//!   for Im m = 1e-300, physically the same sphere) to rounding.
//!
//! Accuracy of both against mpmath is in tests/mie_reference.rs.

use glare::mie::{self, TermRule};
use num_complex::Complex64;

const XS: [f64; 12] = [
    1e-6, 1e-3, 0.1, 1.0, 3.7, 10.0, 57.3, 100.0, 512.0, 1000.0, 9942.0, 2e4,
];

fn indices() -> Vec<Complex64> {
    vec![
        Complex64::new(1.3317, 0.0),
        Complex64::new(1.3317, 1e-8),
        Complex64::new(1.0 + 1e-6, 0.0),
        Complex64::new(1.0001, 0.0),
        Complex64::new(0.75, 0.0),
        Complex64::new(1.2, 0.0), // |m − 1| < 0.25: Δ_n by its own recurrence
        Complex64::new(1.5, 1.0),
        Complex64::new(10.0, 10.0),
        Complex64::new(3.0, 0.0),
    ]
}

#[test]
fn sphere_efficiencies_equal_the_general_path_bit_for_bit() {
    let mut checked = 0;
    for &x in &XS {
        for m in indices() {
            let rules = [
                TermRule::default(),
                TermRule::Tolerance(1e-8),
                TermRule::Wiscombe,
                TermRule::Fixed(3),
                TermRule::Fixed(mie::wiscombe_terms(x) + 7),
            ];
            for rule in rules {
                let general = mie::efficiencies(&mie::coefficients(x, m, rule).unwrap());
                let fused = mie::sphere_efficiencies(x, m, rule).unwrap();
                assert_eq!(
                    format!("{general:?}"),
                    format!("{fused:?}"),
                    "x = {x}, m = {m}, rule = {rule:?}"
                );
                assert!(fused.qsca.is_finite() && fused.g.is_finite());
                checked += 1;
            }
        }
    }
    assert_eq!(checked, XS.len() * indices().len() * 5);
}

#[test]
fn sphere_efficiencies_reject_what_coefficients_reject() {
    let m = Complex64::new(1.33, 0.0);
    for (x, m, rule) in [
        (0.0, m, TermRule::default()),
        (f64::NAN, m, TermRule::default()),
        (10.0, Complex64::new(1.33, -1e-3), TermRule::default()),
        (10.0, m, TermRule::Fixed(0)),
        (10.0, m, TermRule::Tolerance(-1.0)),
    ] {
        assert!(mie::coefficients(x, m, rule).is_err());
        assert!(mie::sphere_efficiencies(x, m, rule).is_err());
    }
}

/// max_n |u_n − v_n| / max_n |v_n| over the common terms.
fn relative_gap(u: &[Complex64], v: &[Complex64]) -> f64 {
    let peak = v.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let gap = u
        .iter()
        .zip(v)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max);
    gap / peak
}

#[test]
fn real_index_loop_agrees_with_the_complex_loop() {
    for &x in &XS {
        for m_re in [1.3317, 1.0 + 1e-6, 1.0001, 0.75, 1.2, 3.0] {
            let real =
                mie::coefficients(x, Complex64::new(m_re, 0.0), TermRule::default()).unwrap();
            let complex =
                mie::coefficients(x, Complex64::new(m_re, 1e-300), TermRule::default()).unwrap();
            let n = real.terms().min(complex.terms());
            assert!(
                real.terms().abs_diff(complex.terms()) <= 1,
                "x = {x}, m = {m_re}"
            );
            // Rounding grows like √N ε (see `Coefficients::rounding_bound`).
            let tol = 1e-14 * (n as f64).sqrt().max(1.0) * 10.0;
            let cases = [
                ("a", relative_gap(&real.a()[..n], &complex.a()[..n])),
                ("b", relative_gap(&real.b()[..n], &complex.b()[..n])),
                (
                    "a - b",
                    relative_gap(&real.a_minus_b()[..n], &complex.a_minus_b()[..n]),
                ),
            ];
            for (what, gap) in cases {
                assert!(gap <= tol, "{what}: x = {x}, m = {m_re}: {gap:e} > {tol:e}");
            }
            assert!(real.absorption_a().iter().all(|&v| v == 0.0));
        }
    }
}
