//! Airy theory near the rainbows against the Debye term of the same order (glare::debye, itself
//! checked against Mie and mpmath): intensities within the stated error estimate, the peak
//! position, the phase, the x^{−2/3} Airy shift, bubbles and bad input.

use glare::airy::{compare_with_debye, ray_sum, AiryRainbow, DebyeComparison, PolarizationErrors};
use glare::debye::{amplitudes, Component, DebyeCoefficients};
use num_complex::Complex64;

/// Water at 632 nm (IAPWS, relative to air: 1.33177; the tests use 1.3317).
const WATER: f64 = 1.3317;

fn compare(p: u32, x: f64) -> DebyeComparison {
    compare_with_debye(p, WATER, x, (-8.0, 6.0), 561).unwrap()
}

/// The measured max error within each window |z| ≤ Z is bounded by the stated estimate.
fn assert_within_estimate(label: &str, e: &PolarizationErrors) {
    for (measured, estimated) in e.max_error_within.iter().zip(&e.max_estimate_within) {
        if measured.0 > 8.0 {
            continue; // the window was only 8 wide
        }
        assert!(
            measured.1 <= estimated.1,
            "{label}: |z| ≤ {}: measured {:.3e} > estimate {:.3e}",
            measured.0,
            measured.1,
            estimated.1
        );
        // …and not grossly pessimistic (the factor SAFETY = 1.5 times the envelope).
        assert!(
            estimated.1 <= 4.0 * measured.1 + 1e-4,
            "{label}: |z| ≤ {}: estimate {:.3e} ≫ measured {:.3e}",
            measured.0,
            estimated.1,
            measured.1
        );
    }
}

#[test]
fn against_debye_at_1e4_and_5e4_within_the_stated_error() {
    for x in [1e4, 5e4] {
        for p in [2, 3] {
            let c = compare(p, x);
            for (name, e) in [("∥", &c.parallel), ("⊥", &c.perpendicular)] {
                let label = format!("p = {p}, x = {x:e}, {name}");
                assert_within_estimate(&label, e);
                // Peak position within a small fraction of the bow's width (measured ≤ 0.023).
                assert!(
                    e.peak_shift_error_over_width.abs() < 0.05,
                    "{label}: peak off by {:.4} widths",
                    e.peak_shift_error_over_width
                );
            }
            // ⊥ near the primary maximum: a few per mille at 5e4, ≲ 3 % at 1e4 (measured
            // 8.3e-3 and 2.5e-2 for p = 2, 3 at 1e4; 2.8e-3 and 8.5e-3 at 5e4).
            let limit = if x < 2e4 { 3e-2 } else { 1e-2 };
            assert!(
                c.perpendicular.peak_intensity_error.abs() < limit,
                "p = {p}, x = {x:e}: ⊥ peak error {:.3e}",
                c.perpendicular.peak_intensity_error
            );
            assert!(c.perpendicular.max_error_within[1].1 < limit * 1.3);
        }
    }
}

/// Airy is poor for ∥ near the Brewster-angle rainbow (water p = 2: the internal reflection at
/// the rainbow ray is close to Brewster's angle) — the minima fill in — and the estimate says so.
#[test]
fn parallel_polarization_near_brewster_is_poor_and_flagged() {
    let c = compare(2, 1e4);
    let (par, perp) = (&c.parallel, &c.perpendicular);
    assert!(
        par.max_error_within[1].1 > 0.2,
        "{:?}",
        par.max_error_within
    );
    assert!(par.max_estimate_within[1].1 > 0.2);
    assert!(perp.max_error_within[1].1 < 0.02);
    // Still, the maximum itself is fine for ∥ (the slope term vanishes at Ai' = 0).
    assert!(par.peak_intensity_error.abs() < 0.02);
}

/// The previous session's measurement of the p = 2 Debye peak: +0.214° at x = 1e4 (Airy
/// 0.2143°), +0.620° at x = 2000 (Airy 0.627°); and the x^{−2/3} law of the shift.
#[test]
fn airy_shift_scales_as_x_to_the_minus_two_thirds() {
    let xs = [2e3, 1e4, 5e4];
    let mut airy_shift = Vec::new();
    let mut debye_shift = Vec::new();
    for &x in &xs {
        let c = compare(2, x);
        airy_shift.push(c.airy_shift_deg);
        debye_shift.push(c.perpendicular.debye_peak_deg - c.rainbow_deg);
    }
    assert!((airy_shift[1] - 0.2143).abs() < 5e-4, "{airy_shift:?}");
    assert!((airy_shift[0] - 0.627).abs() < 2e-3, "{airy_shift:?}");
    assert!((debye_shift[1] - 0.214).abs() < 3e-3, "{debye_shift:?}");
    assert!((debye_shift[0] - 0.620).abs() < 3e-3, "{debye_shift:?}");
    // Airy: exactly x^{-2/3}; Debye: the fitted exponent is within 0.02 of −2/3.
    let ratio = airy_shift[0] / airy_shift[2];
    assert!((ratio - 25f64.powf(2.0 / 3.0)).abs() < 1e-9 * ratio);
    let exponent = (debye_shift[2] / debye_shift[0]).ln() / 25f64.ln();
    assert!(
        (exponent + 2.0 / 3.0).abs() < 0.02,
        "Debye shift exponent {exponent}"
    );
}

/// Same phase origin as the Debye term: near the maximum the complex amplitudes agree, and far
/// on the lit side the Airy form joins the GO rays (which agree with Debye there).
#[test]
fn complex_amplitudes_compare_term_by_term() {
    let x = 1e4;
    let airy = AiryRainbow::new(2, WATER, x).unwrap();
    let peak = airy.maxima(1).unwrap()[0].theta_deg;
    let far = airy.theta_at_z(-12.0);
    let d = DebyeCoefficients::new(x, Complex64::new(WATER, 0.0)).unwrap();
    let s = amplitudes(&d, &[Component::Order(2)], &[peak, far]).unwrap();
    let a = airy.amplitude(peak).unwrap();
    let phase = (a.s1 / s.s1()[0][0]).arg();
    assert!(
        phase.abs() < 0.05,
        "phase(Airy/Debye) at the peak = {phase}"
    );
    assert!((a.s1 - s.s1()[0][0]).norm() < 0.05 * s.s1()[0][0].norm());
    let (go1, go2) = ray_sum(2, WATER, x, far).unwrap();
    assert!((go1 - s.s1()[0][1]).norm() < 0.02 * s.s1()[0][1].norm());
    assert!((go2 - s.s2()[0][1]).norm() < 0.02 * s.s2()[0][1].norm());
}

/// The supernumerary maxima (zeros of Ai') sit where the Debye term has its maxima.
#[test]
fn supernumeraries_match_debye_maxima() {
    let x = 5e4;
    let airy = AiryRainbow::new(2, WATER, x).unwrap();
    let width = airy.width_deg().unwrap();
    let maxima = airy.maxima(4).unwrap();
    let d = DebyeCoefficients::new(x, Complex64::new(WATER, 0.0)).unwrap();
    for m in &maxima {
        let grid: Vec<f64> = (-100..=100)
            .map(|i| m.theta_deg + 0.4 * width * f64::from(i) / 100.0)
            .collect();
        let s = amplitudes(&d, &[Component::Order(2)], &grid).unwrap();
        let j = s.s1()[0]
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
            .unwrap()
            .0;
        let off = (grid[j] - m.theta_deg) / width;
        assert!(
            off.abs() < 0.05 * m.k as f64,
            "maximum {}: off by {off:.3} widths",
            m.k
        );
        assert!(j > 0 && j < grid.len() - 1, "maximum {} not bracketed", m.k);
    }
    // Order and spacing: primary first, supernumeraries closer and closer together.
    assert!(maxima.windows(3).all(|w| {
        let (d1, d2) = (
            (w[1].theta_deg - w[0].theta_deg).abs(),
            (w[2].theta_deg - w[1].theta_deg).abs(),
        );
        d2 < d1
    }));
}

/// The corrected form is far closer to Debye near the bow than Airy itself.
#[test]
fn corrected_form_is_closer_to_debye() {
    let c = compare(2, 1e4);
    let perp = &c.perpendicular;
    assert!(perp.corrected_max_error_within[1].1 < 1e-3);
    assert!(perp.corrected_max_error_within[1].1 < 0.05 * perp.max_error_within[1].1);
    let par = &c.parallel;
    assert!(par.corrected_max_error_within[1].1 < 0.05 * par.max_error_within[1].1);
}

/// Bubbles (m < 1): θ'(τ) is monotonic for every p, so no order has a rainbow: Airy refuses
/// with a clear error, and the Debye p = 2 term of a bubble indeed has no caustic (its peak
/// does not grow like x^{1/3} relative to GO's x², as the water drop's does).
#[test]
fn bubbles_have_no_rainbow() {
    for p in 2..=10 {
        let err = AiryRainbow::new(p, 0.75, 1e4).unwrap_err().to_string();
        assert!(
            err.contains("m_relative = 0.75") && err.contains("bubble"),
            "{err}"
        );
    }
    let angles: Vec<f64> = (50..=1750).map(|i| 0.1 * f64::from(i)).collect();
    let peak_over_x2 = |m: f64, x: f64| {
        let d = DebyeCoefficients::new(x, Complex64::new(m, 0.0)).unwrap();
        let s = amplitudes(&d, &[Component::Order(2)], &angles).unwrap();
        s.s1()[0].iter().map(|v| v.norm_sqr()).fold(0.0, f64::max) / (x * x)
    };
    let bubble = peak_over_x2(0.75, 8e3) / peak_over_x2(0.75, 1e3);
    let drop = peak_over_x2(WATER, 8e3) / peak_over_x2(WATER, 1e3);
    assert!(
        bubble < 1.3,
        "bubble p = 2 peak grows like a caustic: {bubble}"
    );
    assert!(
        (drop - 2.0).abs() < 0.2,
        "water p = 2 peak ratio {drop} (caustic: 8^(1/3) = 2)"
    );
}

#[test]
fn bad_input_gives_clear_errors() {
    for p in [0, 1] {
        let err = AiryRainbow::new(p, WATER, 1e4).unwrap_err().to_string();
        assert!(
            err.contains(&format!("invalid p = {p}")) && err.contains("p ≥ 2"),
            "{err}"
        );
    }
    // m ≥ p: no rainbow of that order (water has one for every p ≥ 2; m = 2.5 has none for p = 2).
    let err = AiryRainbow::new(2, 2.5, 1e4).unwrap_err().to_string();
    assert!(err.contains("1 < m < p"), "{err}");
    assert!(AiryRainbow::new(3, 2.5, 1e4).is_ok());
    // A bow at the axis (m → 2 puts the p = 2 bow at 180°): Airy theory does not apply there.
    let err = AiryRainbow::new(2, 1.99, 1e4).unwrap_err().to_string();
    assert!(err.contains("axis"), "{err}");
    for (m, x) in [
        (f64::NAN, 1e4),
        (1.0, 1e4),
        (-1.3, 1e4),
        (WATER, 1.0),
        (WATER, f64::INFINITY),
    ] {
        assert!(AiryRainbow::new(2, m, x).is_err(), "m = {m}, x = {x}");
    }
    let airy = AiryRainbow::new(2, WATER, 1e4).unwrap();
    for theta in [0.0, 180.0, -1.0, f64::NAN] {
        let err = airy.amplitude(theta).unwrap_err().to_string();
        assert!(err.contains("theta_deg"), "{err}");
    }
    // p = 0 (reflection) is a ray order too; beyond go::PMAX_LIMIT it is refused.
    assert!(ray_sum(0, WATER, 1e4, 100.0).is_ok());
    let err = ray_sum(999, WATER, 1e4, 100.0).unwrap_err().to_string();
    assert!(err.contains('p') && err.contains("999"), "{err}");
}

/// Extremes: huge x, x at its lower limit, m near 1 (bow near the forward axis), large m,
/// high orders; everything finite.
#[test]
fn extreme_inputs_stay_finite() {
    for (p, m, x) in [
        (2, WATER, 1e8),
        (2, WATER, 100.0),
        (2, 1.01, 1e5),
        (2, 1.9, 1e6),
        (3, 2.5, 1e4),
        (10, WATER, 1e4),
        (200, WATER, 1e6),
    ] {
        let airy = AiryRainbow::new(p, m, x).unwrap_or_else(|e| panic!("p {p} m {m} x {x}: {e}"));
        for z in [-30.0, -1.0188, 0.0, 5.0, 40.0] {
            let theta = airy.theta_at_z(z);
            if !(theta > 0.0 && theta < 180.0) {
                continue;
            }
            let a = airy.amplitude(theta).unwrap();
            assert!(
                a.s1.is_finite() && a.s2.is_finite(),
                "p {p} m {m} x {x} z {z}"
            );
            let e = airy.error_estimate(theta).unwrap();
            assert!(e.parallel.is_finite() && e.perpendicular.is_finite());
        }
        let maxima = airy.maxima(3).unwrap();
        assert!(maxima[0].intensity_perp.is_finite() || p == 200);
    }
}

/// |S|² of each GO ray is the `go` module's intensity x² ε_p² D (an independent
/// implementation: its own root finder, Fresnel factors and divergence factor), drops and bubbles.
#[test]
fn ray_amplitudes_carry_the_go_intensities() {
    use glare::airy::ray_amplitudes;
    use glare::go::{glare_points, GoOptions};
    let x = 1e4;
    let options = GoOptions {
        pmax: 6,
        threshold: 1.0,
        divergence_tolerance_deg: 0.0,
    };
    let mut compared = 0;
    for m in [WATER, 1.5, 0.75] {
        for theta in [20.0, 60.0, 100.0, 128.0, 137.0, 150.0, 170.0] {
            let points = glare_points(m, theta, &options).unwrap();
            for p in 1..=6u32 {
                let rays = ray_amplitudes(p, m, x, theta).unwrap();
                let go: Vec<_> = points.iter().filter(|g| g.p == p).collect();
                assert_eq!(rays.len(), go.len(), "m {m} θ {theta} p {p}");
                for r in &rays {
                    let g = go
                        .iter()
                        .find(|g| g.q == r.q && g.k == r.k && (g.w - r.w).abs() < 1e-9)
                        .unwrap_or_else(|| panic!("m {m} θ {theta} p {p}: ray {r:?} not in GO"));
                    let (par, perp) = (g.intensity_par.unwrap(), g.intensity_perp.unwrap());
                    assert!((r.s2.norm_sqr() / (x * x) - par).abs() <= 1e-9 * par.max(1e-300));
                    assert!((r.s1.norm_sqr() / (x * x) - perp).abs() <= 1e-9 * perp.max(1e-300));
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 50, "{compared}");
}
