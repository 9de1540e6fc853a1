//! Estimates before long work and progress during it, as library calls: the convergence studies,
//! a study file and the wave answer of `glare orders --wave` each estimate their cost from the
//! cost model, refuse a smaller budget naming cheaper choices, and report progress that ends at
//! its total without changing the result. A few CLI checks that a budget refuses before work.

mod common;

use glare::hierarchy::{model_convergence, model_convergence_estimate, model_convergence_with};
use glare::progress::{announcement, Tracker, ANNOUNCE_ABOVE_S};
use glare::spectrum::SpectralCurve;
use glare::study::convergence::{
    image_convergence, image_convergence_estimate, image_convergence_tracked, mie_convergence,
    mie_convergence_estimate, mie_convergence_tracked, ImageConvergenceRequest,
};
use glare::study::cost::{estimate_study, CostEstimate};
use glare::study::orders::{wave_estimate, WaveQuery};
use glare::study::StudyFile;
use num_complex::Complex64;
use std::sync::Mutex;

/// Every (done, total) seen: monotone, done ≤ total, ending at done == total. Returns total.
fn check_calls(calls: &[(u64, u64)]) -> u64 {
    assert!(!calls.is_empty());
    for pair in calls.windows(2) {
        assert!(pair[1].0 >= pair[0].0 && pair[1].1 >= pair[0].1, "{pair:?}");
    }
    assert!(calls.iter().all(|(d, t)| d <= t));
    let (done, total) = *calls.last().unwrap();
    assert_eq!(done, total);
    total
}

fn refuses(estimate: &CostEstimate, cheaper: &str) {
    let budget = 0.5 * estimate.estimated_s;
    let msg = estimate.check_budget(budget).unwrap_err().to_string();
    assert!(
        msg.contains("max-seconds") && msg.contains("cheaper"),
        "{msg}"
    );
    assert!(msg.contains(cheaper), "{msg}");
    estimate.check_budget(2.0 * estimate.estimated_s).unwrap();
    assert_eq!(
        estimate.checked(Some(2.0 * estimate.estimated_s)).unwrap(),
        estimate.estimated_s
    );
    assert!(estimate.check_budget(0.0).is_err() && estimate.check_budget(f64::NAN).is_err());
}

#[test]
fn long_estimates_are_announced_and_short_ones_not() {
    assert!(announcement(0.9 * ANNOUNCE_ABOVE_S).is_none());
    let line = announcement(125.0).unwrap();
    assert!(
        line.contains("125 s") && line.contains("--max-seconds"),
        "{line}"
    );
}

#[test]
fn mie_convergence_tracked_counts_every_run_and_gives_the_same_study() {
    let angles: Vec<f64> = (0..=180).map(f64::from).collect();
    let m = Complex64::new(1.33, 0.0);
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    let tracked = mie_convergence_tracked(300.0, m, &angles, 12, &tracker).unwrap();
    let total = check_calls(&calls.into_inner().unwrap());
    // three timing runs of every count, one unit per term
    let terms: u64 = tracked.points.iter().map(|p| p.terms as u64).sum();
    assert_eq!(total, 3 * terms);
    let plain = mie_convergence(300.0, m, &angles, 12).unwrap();
    let errors = |c: &glare::study::convergence::MieConvergence| -> Vec<(usize, f64, f64)> {
        c.points
            .iter()
            .map(|p| (p.terms, p.error_s1, p.error_s2))
            .collect()
    };
    assert_eq!(errors(&plain), errors(&tracked));
    // the estimate grows with x and with the angles, and refuses a smaller budget
    let small = mie_convergence_estimate(300.0, 181, 12).unwrap();
    let large = mie_convergence_estimate(1e6, 721, 40).unwrap();
    assert!(small.estimated_s > 0.0 && large.estimated_s > 1e3 * small.estimated_s);
    assert!(mie_convergence_estimate(1e6, 7210, 40).unwrap().estimated_s > large.estimated_s);
    refuses(&large, "fewer --points");
    assert!(mie_convergence_estimate(0.0, 10, 10).is_err());
}

fn image_request() -> ImageConvergenceRequest {
    ImageConvergenceRequest {
        theta_deg: 125.0,
        diameter_mm: 0.1,
        wavelength_nm: 632.0,
        medium: "water".into(),
        surrounding: "air".into(),
        temperature_c: 20.0,
        half_aperture_deg: 3.6,
        w: glare::glare::w_grid(-1.2, 1.2, 0.01).unwrap(),
        max_order: 4,
        spectrum: SpectralCurve::led_ohno(632.0, 20.0).unwrap(),
        max_wavelengths: 17,
    }
}

#[test]
fn image_convergence_tracked_counts_every_image() {
    let request = image_request();
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    let tracked = image_convergence_tracked(&request, &tracker).unwrap();
    let total = check_calls(&calls.into_inner().unwrap());
    // adaptive + reference + the fixed-panel sweep + default + orders 0..=4 + 17 wavelengths
    let expected = 2 + tracked.quadrature.len() + 1 + 5 + 17;
    assert_eq!(total, expected as u64);
    let plain = image_convergence(&request).unwrap();
    let errors = |c: &glare::study::convergence::ImageConvergence| -> Vec<f64> {
        c.quadrature
            .iter()
            .chain(&c.orders)
            .chain(&c.wavelengths)
            .map(|p| p.error)
            .collect()
    };
    assert_eq!(errors(&plain), errors(&tracked));
    // the estimate counts the spectral rule: 4× the wavelengths cost more
    let est = image_convergence_estimate(&request).unwrap();
    let finer = image_convergence_estimate(&ImageConvergenceRequest {
        max_wavelengths: 65,
        ..request.clone()
    })
    .unwrap();
    assert!(est.estimated_s > 0.0 && finer.estimated_s > 1.5 * est.estimated_s);
    refuses(&finer, "--max-wavelengths");
    // bad requests are refused by the estimate as by the study
    let bad = ImageConvergenceRequest {
        max_wavelengths: 20,
        ..request
    };
    let msg = image_convergence_estimate(&bad).unwrap_err().to_string();
    assert!(msg.contains("max-wavelengths"), "{msg}");
}

#[test]
fn model_convergence_reports_each_case() {
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    let window = (-4.0, 3.0);
    let tracked =
        model_convergence_with(1.3317, &[1e3, 2e3], &[2, 3], window, 41, &tracker).unwrap();
    assert_eq!(check_calls(&calls.into_inner().unwrap()), 4);
    let plain = model_convergence(1.3317, &[1e3, 2e3], &[2, 3], window, 41).unwrap();
    let errors = |c: &glare::hierarchy::ModelConvergence| -> Vec<f64> {
        c.cases
            .iter()
            .flat_map(|k| k.models.iter().map(|m| m.error))
            .collect()
    };
    assert_eq!(errors(&plain), errors(&tracked));
    let small = model_convergence_estimate(&[1e3], &[2], 561).unwrap();
    let large = model_convergence_estimate(&[1e3, 1e4, 1e5, 1e6], &[2, 3], 561).unwrap();
    assert!(large.estimated_s > 100.0 * small.estimated_s);
    refuses(&large, "smaller --x");
    assert!(model_convergence_estimate(&[-1.0], &[2], 561).is_err());
}

#[test]
fn a_study_estimate_adds_its_panels_and_orders() {
    let one = StudyFile::with_defaults("one", 632.0, &[95.0]);
    let three = StudyFile::with_defaults("three", 632.0, &[95.0, 115.0, 135.0]);
    let (e1, e3) = (
        estimate_study(&one).unwrap(),
        estimate_study(&three).unwrap(),
    );
    // panels run in parallel: three cost more than one, at most three times as much
    assert!(e3.estimated_s > e1.estimated_s && e3.estimated_s <= 3.0 * e1.estimated_s + 1e-12);
    let mut one_order = one.clone();
    one_order.orders = vec![0];
    one_order.attribution_orders = Vec::new();
    assert!(estimate_study(&one_order).unwrap().estimated_s < e1.estimated_s);
    refuses(&e3, "fewer panels");
    // a bigger drop costs more (terms and quadrature points both grow with x)
    let mut big = one.clone();
    big.diameter_mm = 8.0;
    assert!(estimate_study(&big).unwrap().estimated_s > 4.0 * e1.estimated_s);
}

#[test]
fn the_wave_answer_is_estimated_before_it_runs() {
    let query = WaveQuery {
        wavelength_nm: 632.0,
        diameter_mm: 2.0,
        half_aperture_deg: 3.6,
        medium: "water-iapws".into(),
        surrounding: "air".into(),
        temperature_c: 20.0,
        pmax: 7,
        threshold: 1e-3,
    };
    let est = wave_estimate(&query, 95.0).unwrap();
    let fewer = wave_estimate(
        &WaveQuery {
            pmax: 2,
            ..query.clone()
        },
        95.0,
    )
    .unwrap();
    assert!(est.estimated_s > fewer.estimated_s && fewer.estimated_s > 0.0);
    refuses(&est, "fewer Debye orders");
    // the same checks as the wave answer itself
    let bad = WaveQuery {
        half_aperture_deg: 95.0,
        ..query
    };
    assert!(wave_estimate(&bad, 95.0).is_err());
}

#[test]
fn a_budget_below_the_estimate_refuses_before_any_work() {
    // each of these would run for minutes; the budget stops them at once with exit status 2
    for args in [
        &[
            "convergence",
            "mie",
            "--x",
            "1e6",
            "--m",
            "1.33",
            "--max-seconds",
            "0.5",
        ][..],
        &[
            "convergence",
            "models",
            "--x",
            "1e6",
            "--max-seconds",
            "0.01",
        ][..],
        &[
            "convergence",
            "image",
            "--diameter-mm",
            "8",
            "--max-seconds",
            "0.5",
        ][..],
        &[
            "orders",
            "--theta",
            "95",
            "--wavelength",
            "632",
            "--wave",
            "--diameter-mm",
            "10",
            "--max-seconds",
            "0.01",
        ][..],
    ] {
        let err = common::fails_with_2(args);
        assert!(
            err.contains("max-seconds") && err.contains("cheaper"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn mie_and_debye_amplitudes_tracked_in_chunks_equal_one_call() {
    use glare::debye::{Component, DebyeCoefficients};
    use glare::mie::{self, TermRule};
    use glare::study::cost::{estimate_debye, estimate_mie};
    // 9001 angles: above the 4096-angle chunk, so the sum is reported in several chunks
    let angles: Vec<f64> = (0..=9000).map(|i| 0.02 * f64::from(i)).collect();
    let m = Complex64::new(1.3317, 1e-8);
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    let tracked = mie::solve_tracked(500.0, m, &angles, TermRule::default(), &tracker).unwrap();
    let calls = calls.into_inner().unwrap();
    assert_eq!(check_calls(&calls), 9001);
    assert!(
        calls.iter().any(|&(d, _)| d > 0 && d < 9001),
        "reported in chunks"
    );
    let plain = mie::solve(500.0, m, &angles, TermRule::default()).unwrap();
    assert_eq!(plain.amplitudes.s1, tracked.amplitudes.s1);
    assert_eq!(plain.amplitudes.s2, tracked.amplitudes.s2);
    // backscatter (180° is in the last chunk) keeps its exact form
    assert_eq!(tracked.amplitudes.s1[9000], -tracked.amplitudes.s2[9000]);

    let c = DebyeCoefficients::new(500.0, m).unwrap();
    let comps = [
        Component::Order(0),
        Component::Order(2),
        Component::AllExcept(vec![0, 2]),
    ];
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    let tracked = glare::debye::amplitudes_tracked(&c, &comps, &angles, &tracker).unwrap();
    assert_eq!(check_calls(&calls.into_inner().unwrap()), 9001);
    let plain = glare::debye::amplitudes(&c, &comps, &angles).unwrap();
    assert_eq!(plain.s1(), tracked.s1());
    assert_eq!(plain.s2(), tracked.s2());

    // the estimates grow with the work and refuse a smaller budget
    let small = estimate_mie(1e4, 181, TermRule::default()).unwrap();
    let large = estimate_mie(1e6, 180_001, TermRule::default()).unwrap();
    assert!(large.estimated_s > 1e3 * small.estimated_s);
    assert!(
        estimate_mie(1e4, 181, TermRule::Fixed(40_000))
            .unwrap()
            .estimated_s
            > small.estimated_s
    );
    refuses(&large, "fewer --angles");
    let few = estimate_debye(1e5, &[0, 1], false, 1801).unwrap();
    let many = estimate_debye(1e5, &(0..=20).collect::<Vec<_>>(), true, 1801).unwrap();
    assert!(many.estimated_s > 2.0 * few.estimated_s);
    refuses(&many, "fewer --orders");
    assert!(estimate_mie(-1.0, 10, TermRule::default()).is_err());
}

#[test]
fn the_orders_map_is_tracked_per_angle_and_estimated() {
    use glare::go::GoOptions;
    use glare::study::orders::OrdersOverRange;
    let thetas: Vec<f64> = (0..=720).map(|i| 0.25 * f64::from(i)).collect();
    let options = GoOptions::default();
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    let tracked = OrdersOverRange::compute_tracked(1.3317, &thetas, &options, &tracker).unwrap();
    assert_eq!(check_calls(&calls.into_inner().unwrap()), 721);
    let plain = OrdersOverRange::compute(1.3317, &thetas, &options).unwrap();
    assert_eq!(
        serde_json::to_value(&plain).unwrap(),
        serde_json::to_value(&tracked).unwrap()
    );
    let table = OrdersOverRange::estimate(180_001, false);
    let json = OrdersOverRange::estimate(180_001, true);
    assert!(json.estimated_s > table.estimated_s && table.estimated_s > 0.0);
    refuses(&json, "coarser --theta-range step");
}

#[test]
fn a_budget_is_refused_where_it_cannot_apply() {
    let err = common::fails_with_2(&[
        "orders",
        "--theta",
        "95",
        "--wavelength",
        "632",
        "--model",
        "auto",
        "--max-seconds",
        "3",
    ]);
    assert!(
        err.contains("max-seconds") && err.contains("--theta-range"),
        "{err}"
    );
}
