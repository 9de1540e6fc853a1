//! Debye series against Mie: identities of the interface coefficients, the closed-form sum of all
//! orders against the mie module and the mpmath reference, absorption, the primary rainbow (Airy
//! offset), the geometrical-optics intensity of p = 0, bad input and the CLI.

mod common;
use common::glare;
use glare::debye::{amplitudes, Component, DebyeCoefficients, MAX_ORDER};
use glare::mie::{self, TermRule};
use num_complex::Complex64;
use serde_json::Value;
use std::f64::consts::PI;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// The stiff indices of PHYSICS.md.
const STIFF_M: [(f64, f64); 7] = [
    (1.000001, 0.0),
    (1.0001, 0.0),
    (10.0, 10.0),
    (1.5, 1.0),
    (0.75, 0.0),
    (1.3317, 1e-8),
    (1.33, 10.0),
];
const GRID_X: [f64; 10] = [1e-6, 1e-4, 0.01, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5];

#[test]
fn real_m_conserves_energy_at_each_interface() {
    // Lossless interface: |R²²|² + |T²¹T¹²| = 1 and |R¹¹|² + |T²¹T¹²| = 1 per n and polarization.
    for &mr in &[1.000001, 1.0001, 0.75, 1.3317, 10.0] {
        for &x in &[1e-6, 0.01, 1.0, 100.0, 1e4, 1e5] {
            let d = DebyeCoefficients::new(x, c(mr, 0.0)).unwrap();
            let mut worst = 0.0f64;
            for n in 1..=d.terms() {
                let (tm, te) = d.interface(n).unwrap();
                for i in [tm, te] {
                    worst = worst.max((i.r22.norm_sqr() + i.t21t12.norm() - 1.0).abs());
                    worst = worst.max((i.r11.norm_sqr() + i.t21t12.norm() - 1.0).abs());
                }
            }
            assert!(worst < 2e-13, "m = {mr}, x = {x}: {worst:.2e}");
        }
    }
}

#[test]
fn one_minus_r_from_own_expressions() {
    // Where 1 − R is not small, the own expressions equal the subtraction; in the evanescent tail
    // (n ≫ x) R¹¹, R²² → 1 while 1 − R stays relatively exact: a_n there is tiny and correct.
    for &(mr, mi) in &[(1.5, 1.0), (0.75, 0.0), (1.3317, 1e-8), (10.0, 10.0)] {
        let x = 10.0;
        let d = DebyeCoefficients::with_terms(x, c(mr, mi), 80).unwrap();
        for n in 1..=8 {
            let (tm, te) = d.interface(n).unwrap();
            for i in [tm, te] {
                assert!((i.one_minus_r22 - (1.0 - i.r22)).norm() < 1e-14);
                assert!((i.one_minus_r11 - (1.0 - i.r11)).norm() < 1e-14);
            }
        }
        // n = 80 ≫ x = 10: evanescent outside; inside too unless |m x| > n (10+10i: |y| = 141).
        for i in [d.interface(80).unwrap().0, d.interface(80).unwrap().1] {
            assert!((i.r22 - 1.0).norm() < 1e-13);
            assert!(i.one_minus_r22.norm() > 0.0 && i.one_minus_r22.norm() < 1e-100);
            if c(mr, mi).norm() * x < 80.0 {
                assert!((i.r11 - 1.0).norm() < 1e-13);
                assert!(i.one_minus_r11.norm() > 0.0 && i.one_minus_r11.norm() < 1e-60);
            }
        }
        // Against Mie in its tail, where |a_n| ~ 1e-17 and a subtraction would leave no digit.
        let mc = mie::coefficients(x, c(mr, mi), TermRule::default()).unwrap();
        let n = mc.terms();
        let (a, b) = d.mie(n).unwrap();
        let rel = ((a - mc.a()[n - 1]).norm() / mc.a()[n - 1].norm())
            .max((b - mc.b()[n - 1]).norm() / mc.b()[n - 1].norm());
        assert!(mc.a()[n - 1].norm() < 1e-14, "tail not reached");
        assert!(rel < 1e-11, "m = {mr}+{mi}i, n = {n}: relative {rel:.2e}");
    }
}

/// max_n |Σ Debye − Mie| / max_n max(|c_n|, ½|1 − R²²| + ½|T/(1 − R¹¹)|): the error relative to
/// the size of what is summed ("to rounding"). For m → 1 the parts are O(1) while a_n → 0, so a
/// pure per-coefficient relative error is not a meaningful target there.
fn closed_sum_error(x: f64, m: Complex64) -> f64 {
    let mc = mie::coefficients(x, m, TermRule::default()).unwrap();
    let d = DebyeCoefficients::for_mie(&mc).unwrap();
    let mut err = 0.0f64;
    let mut scale = 0.0f64;
    for n in 1..=mc.terms() {
        let (a, b) = d.mie(n).unwrap();
        let (tm, te) = d.interface(n).unwrap();
        for (v, r, i) in [(a, mc.a()[n - 1], tm), (b, mc.b()[n - 1], te)] {
            assert!(
                v.re.is_finite() && v.im.is_finite(),
                "x = {x}, m = {m}, n = {n}"
            );
            err = err.max((v - r).norm());
            let parts = 0.5 * i.one_minus_r22.norm() + 0.5 * i.transmitted_all.norm();
            scale = scale.max(r.norm()).max(parts);
        }
    }
    err / scale
}

#[test]
fn closed_sum_equals_mie_coefficients_over_the_grid() {
    let mut report = Vec::new();
    for &(mr, mi) in &STIFF_M {
        for &x in &GRID_X {
            let m = c(mr, mi);
            let e = closed_sum_error(x, m);
            // Measured: ≤ 2e-14 for x ≤ 1e3, ≤ 5e-14 at 1e4, ≤ 7e-13 at 1e5 (rounding accumulated
            // over 1e5 recurrence steps in both codes). Water (nearly real m > 1) at x ≥ 1e4 has
            // partial waves near n ≈ x resonating with widths ~1e-10, which amplify the rounding
            // of D_n(mx) in either code ~1e2-fold: 2e-12 measured there.
            let resonant = mi < 1e-6 && mr > 1.2;
            let tol = match (x <= 1e4, resonant && x >= 1e4) {
                (_, true) => 5e-12,
                (true, false) => 1e-13,
                (false, false) => 2e-12,
            };
            report.push(format!("x = {x:e}, m = {m}: {e:.1e}"));
            assert!(e < tol, "x = {x}, m = {m}: {e:.2e} (tolerance {tol:.0e})");
        }
    }
    println!("{}", report.join("\n"));
}

struct RefCase {
    x: f64,
    m: Complex64,
    angles_deg: Vec<f64>,
    s1: Vec<Complex64>,
    s2: Vec<Complex64>,
    an_first: Vec<Complex64>,
    bn_first: Vec<Complex64>,
}

fn cplx(v: &Value) -> Complex64 {
    c(v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

fn list(v: &Value) -> Vec<Complex64> {
    v.as_array().unwrap().iter().map(cplx).collect()
}

fn reference_cases() -> Vec<RefCase> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/references/mie/mpmath.json");
    let text = std::fs::read_to_string(path).expect("references/mie/mpmath.json (refs branch)");
    let data: Value = serde_json::from_str(&text).unwrap();
    data["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|case| RefCase {
            x: case["x"].as_f64().unwrap(),
            m: cplx(&case["m"]),
            angles_deg: case["angles_deg"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect(),
            s1: list(&case["s1"]),
            s2: list(&case["s2"]),
            an_first: list(&case["an_first"]),
            bn_first: list(&case["bn_first"]),
        })
        .collect()
}

#[test]
fn orders_plus_remainder_equal_the_mpmath_reference() {
    let cases = reference_cases();
    assert!(cases.len() >= 150, "reference grid incomplete");
    let mut worst_by_range = [0.0f64; 3]; // x < 1, 1 ≤ x ≤ 100, x > 100
    for case in &cases {
        let d = DebyeCoefficients::new(case.x, case.m).unwrap();
        // A gap (p = 2 missing) goes into the remainder, as the CLI documents.
        let comps = vec![
            Component::Order(0),
            Component::Order(1),
            Component::Order(3),
            Component::AllExcept(vec![0, 1, 3]),
        ];
        let amp = amplitudes(&d, &comps, &case.angles_deg).unwrap();
        let peak = case
            .s1
            .iter()
            .chain(&case.s2)
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        // Size of the parts: for m → 1 the orders are much larger than their sum.
        let parts = (0..comps.len())
            .flat_map(|k| amp.s1()[k].iter().chain(&amp.s2()[k]))
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        let mut err = 0.0f64;
        for j in 0..case.angles_deg.len() {
            let s1: Complex64 = (0..comps.len()).map(|k| amp.s1()[k][j]).sum();
            let s2: Complex64 = (0..comps.len()).map(|k| amp.s2()[k][j]).sum();
            err = err.max((s1 - case.s1[j]).norm().max((s2 - case.s2[j]).norm()));
        }
        let rel = err / peak.max(parts);
        assert!(rel < 2e-12, "x = {}, m = {}: {rel:.2e}", case.x, case.m);
        // The first coefficients, per n, scaled as in `closed_sum_error`.
        // (the reference lists 5 coefficients even where fewer terms are needed)
        let d5 = DebyeCoefficients::with_terms(case.x, case.m, d.terms().max(5)).unwrap();
        for (n, (ra, rb)) in case.an_first.iter().zip(&case.bn_first).enumerate() {
            let (a, b) = d5.mie(n + 1).unwrap();
            let (tm, te) = d5.interface(n + 1).unwrap();
            for (v, r, i) in [(a, ra, tm), (b, rb, te)] {
                let scale = r
                    .norm()
                    .max(0.5 * i.one_minus_r22.norm() + 0.5 * i.transmitted_all.norm());
                let e = (v - r).norm() / scale;
                assert!(
                    e < 1e-12,
                    "x = {}, m = {}, n = {}: {e:.2e}",
                    case.x,
                    case.m,
                    n + 1
                );
            }
        }
        let range = if case.x < 1.0 {
            0
        } else if case.x <= 100.0 {
            1
        } else {
            2
        };
        worst_by_range[range] = worst_by_range[range].max(rel);
    }
    println!(
        "max |Σ S_p − S_mpmath| / max(|S_ref|, |S_p|): x<1 {:.1e}, 1..100 {:.1e}, >100 {:.1e}",
        worst_by_range[0], worst_by_range[1], worst_by_range[2]
    );
}

#[test]
fn with_absorption_eight_orders_are_all_of_mie() {
    // k = 1e-3 at x = 1e4: one chord attenuates by ≳ e^{−2kx cos τ'} ≤ e^{−13}; p = 0…7 is Mie.
    let x = 1e4;
    let m = c(1.3317, 1e-3);
    let angles: Vec<f64> = (0..=360).map(|i| i as f64 * 0.5).collect();
    let sol = mie::solve(x, m, &angles, TermRule::default()).unwrap();
    let d = DebyeCoefficients::for_mie(&sol.coefficients).unwrap();
    let mut comps: Vec<Component> = (0..=7).map(Component::Order).collect();
    comps.push(Component::AllExcept((0..=7).collect()));
    let amp = amplitudes(&d, &comps, &angles).unwrap();
    let peak = sol
        .amplitudes
        .s1
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    let mut err = 0.0f64;
    let mut rest = 0.0f64;
    for j in 0..angles.len() {
        let s1: Complex64 = (0..8).map(|k| amp.s1()[k][j]).sum();
        let s2: Complex64 = (0..8).map(|k| amp.s2()[k][j]).sum();
        // pointwise, relative to the local Mie value: the dim side angles count too
        let local = sol.amplitudes.s1[j].norm().max(sol.amplitudes.s2[j].norm());
        err = err.max(
            (s1 - sol.amplitudes.s1[j])
                .norm()
                .max((s2 - sol.amplitudes.s2[j]).norm())
                / local,
        );
        rest = rest.max(amp.s1()[8][j].norm().max(amp.s2()[8][j].norm()) / peak);
    }
    println!("p = 0..7 vs Mie pointwise {err:.1e}; p > 7 / peak {rest:.1e}");
    assert!(err < 1e-9, "p = 0..7 against Mie: {err:.2e}");
    assert!(rest < 1e-14, "orders beyond 7: {rest:.2e}");
}

/// Deviation of the p = 2 ray (one internal reflection) and its second derivative with respect to
/// the impact parameter b = sin i at the rainbow, cos² i = (n² − 1)/3 (PHYSICS.md).
fn primary_rainbow(n: f64) -> (f64, f64) {
    let cos_i = ((n * n - 1.0) / 3.0).sqrt();
    let b = (1.0 - cos_i * cos_i).sqrt();
    let (i, r) = (b.asin(), (b / n).asin());
    let theta = PI + 2.0 * i - 4.0 * r;
    // D''(b) = 2b/cos³i − 4b/(n³ cos³r) (derivative of 2/cos i − 4/(n cos r))
    let d2 = 2.0 * b / cos_i.powi(3) - 4.0 * b / (n.powi(3) * r.cos().powi(3));
    (theta, d2)
}

#[test]
fn p2_alone_shows_the_primary_rainbow_with_its_airy_offset() {
    let n = 1.3317 / 1.00027;
    let (theta_go, d2) = primary_rainbow(n);
    assert!((theta_go.to_degrees() - 137.7).abs() < 0.1);
    for &x in &[2000.0f64, 1e4] {
        // Airy theory (van de Hulst 1981 §13.2; Walker 1976): the main maximum of Ai²(−t) at
        // t = 1.0188, t = x^{2/3} (2/D'')^{1/3} (θ − θ_GO), on the lit side θ > θ_GO.
        let airy = 1.0188 * (d2 / 2.0).cbrt() * x.powf(-2.0 / 3.0);
        let lo = theta_go.to_degrees() - 0.3;
        let angles: Vec<f64> = (0..=1000)
            .map(|i| lo + i as f64 * 2.0e-3 * (1.0 + 4.0 * (2000.0 / x).cbrt()))
            .collect();
        let d = DebyeCoefficients::new(x, c(n, 0.0)).unwrap();
        let amp = amplitudes(&d, &[Component::Order(2)], &angles).unwrap();
        let (mut best, mut at) = (0.0, 0.0);
        for (j, &t) in angles.iter().enumerate() {
            let i = amp.s1()[0][j].norm_sqr(); // ⊥: Airy theory's scalar amplitude
            if i > best {
                best = i;
                at = t;
            }
        }
        let offset = (at.to_radians() - theta_go).to_degrees();
        println!(
            "x = {x}: GO rainbow {:.4}°, max |S1,p=2|² at {at:.4}°, offset {offset:.4}° (Airy {:.4}°)",
            theta_go.to_degrees(),
            airy.to_degrees()
        );
        assert!(offset > 0.0, "maximum on the dark side");
        // Airy theory neglects O(x^{-2/3}) corrections of the offset itself: ±15 %.
        let ratio = offset / airy.to_degrees();
        assert!(
            (0.85..1.15).contains(&ratio),
            "x = {x}: offset/Airy = {ratio:.3}"
        );
    }
}

/// Fresnel reflectances (⊥, ∥) at incidence angle i from the normal.
fn fresnel(n: f64, i: f64) -> (f64, f64) {
    let cos_i = i.cos();
    let cos_t = (1.0 - (i.sin() / n).powi(2)).sqrt();
    let perp = (cos_i - n * cos_t) / (cos_i + n * cos_t);
    let par = (n * cos_i - cos_t) / (n * cos_i + cos_t);
    (perp * perp, par * par)
}

#[test]
fn p0_matches_geometrical_optics_reflection() {
    // |S_0(θ)|² ≈ x² ε_0² D_0 with D_0 = 1/4 (sphere) and ε_0² the Fresnel reflectance at
    // i = (π − θ)/2 (PHYSICS.md, van de Hulst 1981 §12.3); S1 ↔ ⊥, S2 ↔ ∥. Averaged over 1°.
    let x = 1e4;
    let n = 1.3317 / 1.00027;
    let d = DebyeCoefficients::new(x, c(n, 0.0)).unwrap();
    for &theta in &[60.0f64, 120.0] {
        let angles: Vec<f64> = (0..=100).map(|i| theta - 0.5 + 0.01 * i as f64).collect();
        let amp = amplitudes(&d, &[Component::Order(0)], &angles).unwrap();
        let mean = |v: &[Complex64]| v.iter().map(|z| z.norm_sqr()).sum::<f64>() / v.len() as f64;
        let (r_perp, r_par) = fresnel(n, (PI - theta.to_radians()) / 2.0);
        let go_perp = x * x * r_perp / 4.0;
        let go_par = x * x * r_par / 4.0;
        let e_perp = mean(&amp.s1()[0]) / go_perp - 1.0;
        let e_par = mean(&amp.s2()[0]) / go_par - 1.0;
        println!("θ = {theta}: ⟨|S1|²⟩/GO − 1 = {e_perp:.2e}, ⟨|S2|²⟩/GO − 1 = {e_par:.2e}");
        assert!(e_perp.abs() < 0.03, "θ = {theta}: ⊥ {e_perp:.3}");
        // ∥ at 60° sits near Brewster (R_∥ ≈ 1e-4 of R_⊥): there the wave correction of order
        // 1/x relative to R_⊥ is no longer small against R_∥; assert it only where R_∥ is not tiny.
        if r_par > 0.05 * r_perp {
            assert!(e_par.abs() < 0.03, "θ = {theta}: ∥ {e_par:.3}");
        }
    }
}

/// Grazing angle τ of the p = 1 ray (two refractions) deviated into θ: |θ'| = 2(τ' − τ),
/// n cos τ' = cos τ (paper Eqs. 1, 2), decreasing from the edge ray 2 arccos(1/n) at τ = 0 to 0 at
/// τ = π/2; by bisection.
fn p1_grazing_angle(n: f64, theta: f64) -> f64 {
    let dev = |tau: f64| 2.0 * ((tau.cos() / n).acos() - tau);
    let (mut lo, mut hi) = (0.0f64, PI / 2.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if dev(mid) > theta {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn p1_matches_geometrical_optics_transmission() {
    // |S_1|² ≈ x² ε² D, ε² = (1 − R)² per polarization (in and out at the same angle),
    // D = cos τ sin τ/(sin θ |dθ'/dτ|), dθ'/dτ = 2(1 − sin τ/(n sin τ')) (PHYSICS.md).
    let x = 1e4;
    let n = 1.3317 / 1.00027;
    let d = DebyeCoefficients::new(x, c(n, 0.0)).unwrap();
    for &theta_deg in &[30.0f64, 60.0] {
        let theta = theta_deg.to_radians();
        let tau = p1_grazing_angle(n, theta);
        let tau_in = (tau.cos() / n).acos();
        let dev_rate = 2.0 * (1.0 - tau.sin() / (n * tau_in.sin()));
        let div = tau.cos() * tau.sin() / (theta.sin() * dev_rate.abs());
        let (r_perp, r_par) = fresnel(n, PI / 2.0 - tau);
        let angles: Vec<f64> = (0..=100)
            .map(|i| theta_deg - 0.5 + 0.01 * i as f64)
            .collect();
        let amp = amplitudes(&d, &[Component::Order(1)], &angles).unwrap();
        let mean = |v: &[Complex64]| v.iter().map(|z| z.norm_sqr()).sum::<f64>() / v.len() as f64;
        let e_perp = mean(&amp.s1()[0]) / (x * x * (1.0 - r_perp).powi(2) * div) - 1.0;
        let e_par = mean(&amp.s2()[0]) / (x * x * (1.0 - r_par).powi(2) * div) - 1.0;
        println!(
            "p = 1, θ = {theta_deg}: ⟨|S1|²⟩/GO − 1 = {e_perp:.2e}, ⟨|S2|²⟩/GO − 1 = {e_par:.2e}"
        );
        assert!(e_perp.abs() < 0.03 && e_par.abs() < 0.03, "θ = {theta_deg}");
    }
}

#[test]
fn split_p0_sums_to_p0_and_diffraction_peaks_forward() {
    let x = 300.0;
    let d = DebyeCoefficients::new(x, c(1.3317, 0.0)).unwrap();
    let angles = [0.0, 1.0, 30.0, 90.0, 150.0, 180.0];
    let comps = [
        Component::Order(0),
        Component::Diffraction,
        Component::ExternalReflection,
    ];
    let amp = amplitudes(&d, &comps, &angles).unwrap();
    for j in 0..angles.len() {
        let s = amp.s1()[1][j] + amp.s1()[2][j];
        assert!((s - amp.s1()[0][j]).norm() <= 1e-12 * amp.s1()[0][j].norm().max(1.0));
    }
    // Fraunhofer: S(0) = x²/2 for the diffracted wave (localization principle cut at n + ½ ≤ x).
    let s0 = amp.s1()[1][0];
    assert!((s0.re / (x * x / 2.0) - 1.0).abs() < 2.0 / x, "{s0}");
    assert_eq!(amp.s1()[1][5], Complex64::new(0.0, 0.0)); // π_n + τ_n = 0 at 180°
}

#[test]
fn bad_input_is_an_error_naming_the_field() {
    let d = DebyeCoefficients::new(10.0, c(1.33, 0.0)).unwrap();
    let msg = |r: glare::Result<glare::debye::ComponentAmplitudes>| r.unwrap_err().to_string();
    assert!(msg(amplitudes(&d, &[], &[10.0])).contains("components"));
    assert!(msg(amplitudes(&d, &[Component::Order(MAX_ORDER + 1)], &[10.0])).contains("order"));
    assert!(msg(amplitudes(
        &d,
        &[Component::AllExcept(vec![0, MAX_ORDER + 1])],
        &[10.0]
    ))
    .contains("order"));
    assert!(msg(amplitudes(&d, &[Component::Order(0)], &[])).contains("angle"));
    assert!(msg(amplitudes(&d, &[Component::Order(0)], &[181.0])).contains("angle"));
    assert!(msg(amplitudes(&d, &[Component::Order(0)], &[f64::NAN])).contains("angle"));
    for (x, m) in [
        (0.0, c(1.33, 0.0)),
        (-1.0, c(1.33, 0.0)),
        (f64::NAN, c(1.33, 0.0)),
        (10.0, c(f64::NAN, 0.0)),
        (10.0, c(1.33, -0.1)),
        (10.0, c(1.33, f64::INFINITY)),
    ] {
        let e = DebyeCoefficients::new(x, m).unwrap_err().to_string();
        assert!(e.contains('x') || e.contains('m'), "{e}");
    }
    assert!(DebyeCoefficients::with_terms(10.0, c(1.33, 0.0), 0).is_err());
}

#[test]
fn finite_everywhere_on_the_stiff_grid_and_high_orders() {
    // No NaN/∞ in any component, including high orders and m < 1 (total internal reflection).
    for &(mr, mi) in &STIFF_M {
        for &x in &[1e-6, 1.0, 1e3] {
            let d = DebyeCoefficients::new(x, c(mr, mi)).unwrap();
            let comps = [
                Component::Order(0),
                Component::Order(1),
                Component::Order(MAX_ORDER),
                Component::AllExcept(vec![MAX_ORDER]),
                Component::Diffraction,
                Component::ExternalReflection,
            ];
            let amp = amplitudes(&d, &comps, &[0.0, 45.0, 90.0, 137.7, 180.0]).unwrap();
            for v in amp.s1().iter().chain(amp.s2()).flatten() {
                assert!(
                    v.re.is_finite() && v.im.is_finite(),
                    "x = {x}, m = {mr}+{mi}i"
                );
            }
        }
    }
}

#[test]
fn extremes_of_the_domain_stay_finite_and_sum_to_mie() {
    // Edges of the mie domain (1e-8 ≤ x, 1e-3 ≤ |m| ≤ 1e3, Re m ≥ 0), and y = m x = i, 2i·0.5,
    // where ξ⁽²⁾_1(y) = 0 exactly (a zero of h⁽²⁾ in the upper half plane).
    let cases = [
        (1e-8, c(1.33, 0.0)),
        (1.0, c(0.0, 1.0)),
        (1e-3, c(0.0, 1000.0)),
        (0.5, c(0.0, 2.0)),
        (50.0, c(1e-3, 0.0)),
        (3.0, c(1.0, 0.0)),
        (3.0, c(1.0, 1e-12)),
        (50.0, c(700.0, 700.0)),
        (50.0, c(1000.0, 0.0)),
        (2000.0, c(1000.0, 0.0)),
    ];
    for (x, m) in cases {
        let e = closed_sum_error(x, m);
        // |m| = 1000 real: |mx| = 2e6 and internal resonances of extreme Q: 1.5e-10 measured.
        let tol = if m.norm() >= 100.0 && m.im == 0.0 {
            1e-9
        } else {
            1e-13
        };
        assert!(e < tol, "x = {x}, m = {m}: {e:.2e}");
        let d = DebyeCoefficients::new(x, m).unwrap();
        let comps = [
            Component::Order(0),
            Component::Order(2),
            Component::AllExcept(vec![0, 2]),
            Component::ExternalReflection,
        ];
        let amp = amplitudes(&d, &comps, &[0.0, 90.0, 180.0]).unwrap();
        for v in amp.s1().iter().chain(amp.s2()).flatten() {
            assert!(v.re.is_finite() && v.im.is_finite(), "x = {x}, m = {m}");
        }
    }
}

#[test]
fn cli_orders_plus_remainder_equal_mie() {
    let out = glare(&[
        "debye",
        "--x",
        "200",
        "--m",
        "1.33+0.001i",
        "--orders",
        "0,1,3",
        "--angles",
        "0,30,90,137.5,180",
        "--split-p0",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "x",
        "m",
        "terms",
        "angles_deg",
        "orders",
        "remainder",
        "model",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let angles: Vec<f64> = v["angles_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_f64().unwrap())
        .collect();
    let sol = mie::solve(200.0, c(1.33, 0.001), &angles, TermRule::default()).unwrap();
    let peak = sol
        .amplitudes
        .s1
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    for j in 0..angles.len() {
        let mut s1 = list(&v["remainder"]["s1"])[j];
        let mut s2 = list(&v["remainder"]["s2"])[j];
        for p in ["0", "1", "3"] {
            s1 += list(&v["orders"][p]["s1"])[j];
            s2 += list(&v["orders"][p]["s2"])[j];
        }
        assert!((s1 - sol.amplitudes.s1[j]).norm() < 1e-12 * peak);
        assert!((s2 - sol.amplitudes.s2[j]).norm() < 1e-12 * peak);
        let split = list(&v["p0_split"]["diffraction"]["s1"])[j]
            + list(&v["p0_split"]["reflection"]["s1"])[j];
        assert!((split - list(&v["orders"]["0"]["s1"])[j]).norm() < 1e-12 * peak);
    }
    // The table form runs too.
    assert!(
        glare(&["debye", "--x", "50", "--m", "1.5", "--angles", "0:180:45"])
            .status
            .success()
    );
}

#[test]
fn cli_bad_input_exits_2_with_one_line() {
    for args in [
        vec!["debye", "--x", "10", "--m", "1.33", "--orders", ""],
        vec!["debye", "--x", "10", "--m", "1.33", "--orders", "1001"],
        vec!["debye", "--x=-1", "--m", "1.33"],
        vec!["debye", "--x", "10", "--m", "1.33-0.1i"],
        vec!["debye", "--x", "10", "--m", "1.33", "--angles", "190"],
        vec!["debye", "--x", "10"],
    ] {
        let out = glare(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    }
}

/// The per-component path the shared kernel replaced: each component's (a_n, b_n) from
/// `DebyeCoefficients::coefficient`, then the mie module's angular sum, one component at a time.
fn per_component_amplitudes(
    d: &DebyeCoefficients,
    comps: &[Component],
    mu: &[f64],
) -> Vec<(Vec<Complex64>, Vec<Complex64>)> {
    comps
        .iter()
        .map(|comp| {
            let (a, b): (Vec<Complex64>, Vec<Complex64>) = (1..=d.terms())
                .map(|n| d.coefficient(comp, n).unwrap())
                .unzip();
            mie::amplitude_sums(&a, &b, mu).into_iter().unzip()
        })
        .collect()
}

/// max over the angles of Σ_n (2n+1)/(n(n+1)) (|a_n| + |b_n|)(|π_n| + |τ_n|) for one component.
fn term_scale(d: &DebyeCoefficients, comp: &Component, mu: &[f64]) -> f64 {
    let ab: Vec<f64> = (1..=d.terms())
        .map(|n| {
            let (a, b) = d.coefficient(comp, n).unwrap();
            (2 * n + 1) as f64 / (n * (n + 1)) as f64 * (a.norm() + b.norm())
        })
        .collect();
    mu.iter()
        .map(|&m| {
            let (pi, tau) = mie::angular_functions(m, d.terms());
            (1..=d.terms())
                .map(|n| ab[n - 1] * (pi[n].abs() + tau[n].abs()))
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

#[test]
fn shared_kernel_agrees_with_the_per_component_path() {
    // Orders, remainder with gaps, the p = 0 split, a high order and the closed sum, on angles
    // spanning 0…π (both poles, 90°) plus a dense 7.2° window (the glare-image use); 241 angles, so the last angle block and
    // the last group of blocks are partial.
    let comps: Vec<Component> = (0..=7)
        .map(Component::Order)
        .chain([
            Component::AllExcept((0..=7).collect()),
            Component::AllExcept(vec![0, 2, 5]),
            Component::Diffraction,
            Component::ExternalReflection,
            Component::Order(40),
        ])
        .chain((8..=12).map(Component::Order)) // 19 components: more than one kernel pass
        .chain([Component::All])
        .collect();
    let mut angles: Vec<f64> = (0..=36).map(|i| PI * i as f64 / 36.0).collect();
    let (center, half) = (95f64.to_radians(), 3.6f64.to_radians());
    angles.extend((0..204).map(|i| center - half + 2.0 * half * i as f64 / 203.0));
    let mu: Vec<f64> = angles.iter().map(|t| t.cos()).collect();
    let cases = [
        (0.1, c(1.3317, 0.0)),
        (3.0, c(1.5, 0.1)),
        (1e4, c(1.3317, 0.0)),
        (1e4, c(1.3317, 1e-3)),
        (100.0, c(1.5, 1.0)),
        (1000.0, c(0.75, 0.0)),
    ];
    for (x, m) in cases {
        let d = DebyeCoefficients::new(x, m).unwrap();
        let new = glare::debye::amplitudes_rad(&d, &comps, &angles).unwrap();
        let old = per_component_amplitudes(&d, &comps, &mu);
        let (all1, all2) = &old[comps.len() - 1]; // Component::All = Mie
        let mie_peak = all1
            .iter()
            .chain(all2)
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        let (mut worst, mut worst_rounding, mut worst_mie) = (0.0f64, 0.0f64, 0.0f64);
        for (k, ((n1, n2), (o1, o2))) in new.iter().zip(&old).enumerate() {
            let peak = o1.iter().chain(o2).map(|z| z.norm()).fold(0.0, f64::max);
            let diff = n1
                .iter()
                .zip(o1)
                .chain(n2.iter().zip(o2))
                .map(|(a, b)| (a - b).norm())
                .fold(0.0, f64::max);
            // Against the full Mie S (the scale of a glare image; at tiny x the orders are larger
            // than their sum, so the larger of the two): always to 1e-13. Against the
            // component's own peak: to 1e-13, or, where the component is a small remainder of
            // much larger terms (p = 11 at x = 1e4: Σ|terms| ≈ 200 max|S_11|), to a few ε of the
            // sum's own rounding scale, which neither path can beat; components so dim that their
            // terms are subnormal (p = 5 with absorption peaks at 1e-316) only against Mie.
            let scale = term_scale(&d, &comps[k], &mu);
            let (rel, rounding) = (diff / peak, diff / (f64::EPSILON * scale));
            assert!(
                diff <= 1e-13 * mie_peak.max(peak),
                "x = {x}, m = {m}, {:?}",
                comps[k]
            );
            assert!(
                peak == 0.0 && diff == 0.0 || rel <= 1e-13 || rounding <= 8.0 || peak < 1e-280,
                "x = {x}, m = {m}, {:?}: {rel:.2e} of its peak, {rounding:.1} ε·Σ|terms|",
                comps[k]
            );
            if peak >= 1e-280 {
                worst = worst.max(rel);
                worst_rounding = worst_rounding.max(rounding);
            }
            worst_mie = worst_mie.max(diff / mie_peak.max(peak));
        }
        println!(
            "x = {x}, m = {m}: max |new − old| = {worst_mie:.1e} of max(max|S_Mie|, max|S_k|), \
             {worst:.1e} of the component's own peak, {worst_rounding:.1} ε·Σ|terms|"
        );
    }
}

#[test]
fn shared_kernel_orders_plus_remainder_equal_mie_in_radians() {
    // Water at the bench's size, p = 0…7 + remainder through the radian entry point, against the
    // mie module's own S at the same cosines.
    let (x, m) = (9942.0, c(1.3317, 1e-8));
    let mie_c = mie::coefficients(x, m, TermRule::default()).unwrap();
    let d = DebyeCoefficients::for_mie(&mie_c).unwrap();
    let mut comps: Vec<Component> = (0..=7).map(Component::Order).collect();
    comps.push(Component::AllExcept((0..=7).collect()));
    let angles: Vec<f64> = (0..301)
        .map(|i| (133.0 + 7.2 * i as f64 / 300.0).to_radians())
        .collect();
    let mu: Vec<f64> = angles.iter().map(|t| t.cos()).collect();
    let s = glare::debye::amplitudes_rad(&d, &comps, &angles).unwrap();
    let exact = mie::amplitude_sums(mie_c.a(), mie_c.b(), &mu);
    let peak = exact
        .iter()
        .map(|(a, b)| a.norm().max(b.norm()))
        .fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for (j, (e1, e2)) in exact.iter().enumerate() {
        let s1: Complex64 = s.iter().map(|(v, _)| v[j]).sum();
        let s2: Complex64 = s.iter().map(|(_, v)| v[j]).sum();
        worst = worst.max((s1 - e1).norm().max((s2 - e2).norm()) / peak);
    }
    println!("Σ_p S_p + rest vs Mie over 133…140.2°: {worst:.1e} of max|S|");
    assert!(worst < 1e-12, "{worst:.2e}");
}

#[test]
fn radian_entry_point_rejects_bad_angles() {
    let d = DebyeCoefficients::new(10.0, c(1.33, 0.0)).unwrap();
    let msg = |a: &[f64]| {
        glare::debye::amplitudes_rad(&d, &[Component::Order(0)], a)
            .unwrap_err()
            .to_string()
    };
    assert!(msg(&[]).contains("angle"));
    assert!(msg(&[-1e-3]).contains("angle_rad"));
    assert!(msg(&[3.2]).contains("angle_rad"));
    assert!(msg(&[f64::NAN]).contains("angle_rad"));
    assert!(glare::debye::amplitudes_rad(&d, &[], &[1.0])
        .unwrap_err()
        .to_string()
        .contains("components"));
    assert!(glare::debye::amplitudes_rad(&d, &[Component::Order(0)], &[0.0, PI]).is_ok());
}

/// Per-n accessors refuse n outside 1..=terms (and orders above MAX_ORDER) with an error naming
/// the value, instead of panicking on an index.
#[test]
fn per_n_accessors_refuse_out_of_range_n() {
    let d = DebyeCoefficients::with_terms(10.0, c(1.33, 0.0), 12).unwrap();
    assert_eq!(d.terms(), 12);
    for n in [1, 12] {
        assert!(d.interface(n).is_ok() && d.mie(n).is_ok());
        assert!(d.coefficient(&Component::Order(3), n).is_ok());
    }
    for n in [0, 13, usize::MAX] {
        let e = d.interface(n).unwrap_err().to_string();
        assert!(
            e.contains(&format!("n = {n}")) && e.contains("1 ≤ n ≤ 12"),
            "{e}"
        );
        assert!(d.mie(n).is_err());
        assert!(d.coefficient(&Component::Diffraction, n).is_err());
    }
    let e = d
        .coefficient(&Component::Order(MAX_ORDER + 1), 1)
        .unwrap_err()
        .to_string();
    assert!(e.contains("order"), "{e}");
    // The amplitude rows have one value per angle for every component.
    let parts = [Component::Order(0), Component::All];
    let s = amplitudes(&d, &parts, &[10.0, 20.0, 30.0]).unwrap();
    assert_eq!(s.components(), &parts);
    assert_eq!(s.angles_deg(), &[10.0, 20.0, 30.0]);
    assert!(s.s1().iter().chain(s.s2()).all(|row| row.len() == 3));
    assert_eq!(s.s1().len(), 2);
}
