//! The model hierarchy (glare::hierarchy): every GO and Airy error estimate bounds the measured
//! distance from the Debye term of the same order (itself checked against Mie and mpmath), the
//! choice picks the cheapest model meeting the tolerance, `orders_at` answers near a rainbow
//! with Airy intensities, and bad input gives clear errors.

use glare::airy::{ray_sum, AiryRainbow};
use glare::debye::{amplitudes, Component, DebyeCoefficients};
use glare::hierarchy::{
    choose, estimates, model_convergence, orders_at, Model, Selection, Sphere, BOW_REACH_Z,
};
use num_complex::Complex64;

const WATER: f64 = 1.3317;

/// Worst measured/estimated ratio of the GO and Airy estimates over θ = 5…175° (step 0.1°),
/// orders 0…5, with the hierarchy's normalization: near a bow (|z| ≤ BOW_REACH_Z) relative to
/// the order's Airy peak per polarization, elsewhere max(|ΔI∥|, |ΔI⊥|) over the unpolarized
/// GO intensity.
fn worst_ratios(m: f64, x: f64) -> (f64, String, f64, String, usize) {
    let sphere = Sphere::new(x, m).unwrap();
    let thetas: Vec<f64> = (0..1701).map(|i| 5.0 + 0.1 * i as f64).collect();
    let c = DebyeCoefficients::new(x, Complex64::new(m, 0.0)).unwrap();
    let parts: Vec<Component> = (0..6).map(Component::Order).collect();
    let d = amplitudes(&c, &parts, &thetas).unwrap();
    let (mut go, mut go_at, mut airy_w, mut airy_at, mut checked) =
        (0.0, String::new(), 0.0, String::new(), 0);
    for p in 0..6u32 {
        let bow = AiryRainbow::new(p, m, x).ok();
        let peak = bow.as_ref().map(|b| b.maxima(1).unwrap()[0]);
        for (i, &t) in thetas.iter().enumerate() {
            let est = estimates(sphere, p, t, 1).unwrap();
            let error_of = |model| est.iter().find(|e| e.model == model).unwrap().error;
            let (r1, r2) = (
                d.s1()[p as usize][i].norm_sqr(),
                d.s2()[p as usize][i].norm_sqr(),
            );
            let near = bow.as_ref().filter(|b| b.z(t).abs() <= BOW_REACH_Z);
            // An estimate ≥ 1 (100 %) says "no accuracy": never chosen for a tolerance < 1.
            let useful = |e: Option<f64>| e.filter(|v| *v < 1.0);
            if let Some(e) = useful(error_of(Model::Go)) {
                let (g1, g2) = ray_sum(p, m, x, t).unwrap();
                let (g1, g2) = (g1.norm_sqr(), g2.norm_sqr());
                let measured = match (near, peak) {
                    (Some(_), Some(pk)) => ((g1 - r1).abs() / pk.intensity_perp)
                        .max((g2 - r2).abs() / pk.intensity_par),
                    _ => (g1 - r1).abs().max((g2 - r2).abs()) / (0.5 * (g1 + g2)),
                };
                checked += 1;
                if measured / e > go {
                    go = measured / e;
                    go_at =
                        format!("p = {p}, θ = {t:.1}: measured {measured:.2e}, estimate {e:.2e}");
                }
            }
            if let (Some(e), Some(b), Some(pk)) = (useful(error_of(Model::Airy)), near, peak) {
                let a = b.amplitude(t).unwrap();
                let measured = ((a.s1.norm_sqr() - r1).abs() / pk.intensity_perp)
                    .max((a.s2.norm_sqr() - r2).abs() / pk.intensity_par);
                if measured / e > airy_w {
                    airy_w = measured / e;
                    airy_at =
                        format!("p = {p}, θ = {t:.1}: measured {measured:.2e}, estimate {e:.2e}");
                }
            }
        }
    }
    (go, go_at, airy_w, airy_at, checked)
}

fn assert_estimates_bound(m: f64, x: f64) {
    let (go, go_at, airy, airy_at, checked) = worst_ratios(m, x);
    println!("m = {m}, x = {x:e}: GO worst ratio {go:.2} ({go_at}); Airy {airy:.2} ({airy_at}); {checked} GO points");
    assert!(
        checked > 1500,
        "m = {m}, x = {x:e}: only {checked} GO points had an estimate"
    );
    assert!(
        go <= 1.0,
        "m = {m}, x = {x:e}: GO estimate exceeded: {go_at}"
    );
    assert!(
        airy <= 1.0,
        "m = {m}, x = {x:e}: Airy estimate exceeded: {airy_at}"
    );
}

#[test]
fn go_and_airy_estimates_bound_the_debye_distance() {
    for m in [WATER, 1.5] {
        for x in [1e3, 1e4, 1e5] {
            assert_estimates_bound(m, x);
        }
    }
}

#[test]
fn choice_is_the_cheapest_model_meeting_the_tolerance() {
    let sphere = Sphere::new(1e4, WATER).unwrap();
    let bow = AiryRainbow::new(2, WATER, 1e4).unwrap();
    let peak = bow.maxima(1).unwrap()[0].theta_deg;
    // At the p = 2 peak: GO diverges-ish, Airy is good to ~1e-2 (⊥) but ∥ (Brewster) is poor.
    let loose = choose(sphere, 2, peak, 0.3, 1).unwrap();
    assert!(loose.meets_tolerance);
    assert_eq!(loose.chosen, Model::Airy, "{loose:?}");
    let strict = choose(sphere, 2, peak, 1e-6, 1).unwrap();
    assert_eq!(strict.chosen, Model::DebyeOrder, "{strict:?}");
    assert!(strict.meets_tolerance);
    let impossible = choose(sphere, 2, peak, 1e-14, 1).unwrap();
    assert!(!impossible.meets_tolerance);
    assert_eq!(impossible.chosen, Model::DebyeOrder);
    // Far from every bow and edge, reflection (p = 0) at 90°: GO meets 5 %.
    let far = choose(sphere, 0, 90.0, 0.05, 1).unwrap();
    assert_eq!(far.chosen, Model::Go, "{far:?}");
    // Every estimate carries a cost; Debye's grows with x, GO's does not.
    let big = Sphere::new(1e5, WATER).unwrap();
    let cost = |s: Sphere, model| {
        estimates(s, 0, 90.0, 100)
            .unwrap()
            .into_iter()
            .find(|e| e.model == model)
            .unwrap()
            .cost_seconds
    };
    assert!(cost(big, Model::DebyeOrder) > 5.0 * cost(sphere, Model::DebyeOrder));
    assert_eq!(cost(big, Model::Go), cost(sphere, Model::Go));
    // Mie answers the total only: never chosen for one order.
    assert!(far
        .estimates
        .iter()
        .any(|e| e.model == Model::Mie && e.error.is_none()));
}

#[test]
fn estimates_refuse_where_models_fail() {
    let sphere = Sphere::new(1e4, WATER).unwrap();
    let go_error = |p, t| {
        estimates(sphere, p, t, 1)
            .unwrap()
            .into_iter()
            .find(|e| e.model == Model::Go)
            .unwrap()
            .error
    };
    assert_eq!(go_error(2, 179.5), None, "glory");
    assert_eq!(go_error(0, 0.5), None, "forward axis");
    let edge = glare::go::edge_ray_p1_deg(WATER).unwrap();
    assert_eq!(go_error(1, edge - 0.01), None, "p = 1 edge");
    assert_eq!(go_error(1, edge + 10.0), None, "p = 1 shadow");
    assert!(go_error(1, edge - 20.0).is_some());
    // Bubbles: no rainbow (no Airy), GO of transmitted orders not validated.
    let bubble = Sphere::new(1e4, 0.75).unwrap();
    let e = estimates(bubble, 2, 120.0, 1).unwrap();
    assert!(
        e.iter()
            .all(|e| e.model == Model::DebyeOrder || e.error.is_none()),
        "{e:?}"
    );
}

#[test]
fn orders_at_a_rainbow_use_airy_and_agree_with_debye() {
    let sphere = Sphere::new(1e4, WATER).unwrap();
    let peak = AiryRainbow::new(2, WATER, 1e4).unwrap().maxima(1).unwrap()[0].theta_deg;
    let airy = orders_at(sphere, peak, 4, Selection::Fixed(Model::Airy), 1e-3).unwrap();
    let debye = orders_at(sphere, peak, 4, Selection::Fixed(Model::DebyeOrder), 1e-3).unwrap();
    let a2 = airy.iter().find(|o| o.p == 2).unwrap();
    let d2 = debye.iter().find(|o| o.p == 2).unwrap();
    assert_eq!(a2.model, Model::Airy);
    assert!(a2.rainbow_deg.is_some());
    // ⊥ at the peak: measured 8.3e-3 (tests/airy.rs); within the stated estimate.
    let e = (a2.intensity_perp - d2.intensity_perp).abs() / d2.intensity_perp;
    assert!(e < a2.error_estimate.unwrap() && e < 2e-2, "Airy ⊥ {e:.3e}");
    // The bow is the brightest thing at its peak.
    assert!(a2.visible && a2.relative_intensity == 1.0, "{airy:?}");
    // Auto with a loose tolerance picks Airy there too; GO at the peak is flagged by its estimate.
    let auto = orders_at(sphere, peak, 4, Selection::Auto { tolerance: 0.3 }, 1e-3).unwrap();
    assert_eq!(auto.iter().find(|o| o.p == 2).unwrap().model, Model::Airy);
    let go = orders_at(sphere, peak, 4, Selection::Fixed(Model::Go), 1e-3).unwrap();
    let g2 = go.iter().find(|o| o.p == 2).unwrap();
    assert!(g2.intensity_perp.is_finite());
    for o in airy.iter().chain(&debye).chain(&go) {
        assert!(
            o.intensity_par.is_finite() && o.intensity_perp.is_finite(),
            "{o:?}"
        );
    }
}

#[test]
fn reflected_ray_matches_debye_p0() {
    // p = 0 away from the forward lobe: GO reflection against the Debye p = 0 term.
    let x = 1e4;
    let c = DebyeCoefficients::new(x, Complex64::new(WATER, 0.0)).unwrap();
    let thetas = [40.0, 90.0, 150.0];
    let d = amplitudes(&c, &[Component::Order(0)], &thetas).unwrap();
    for (i, &t) in thetas.iter().enumerate() {
        let (s1, s2) = ray_sum(0, WATER, x, t).unwrap();
        for (g, r) in [(s1, d.s1()[0][i]), (s2, d.s2()[0][i])] {
            assert!(
                (g.norm_sqr() / r.norm_sqr() - 1.0).abs() < 1e-4,
                "θ = {t}: {g} vs {r}"
            );
            // Same phase origin as the Debye term (measured ≤ 1e-3 rad).
            assert!(
                (g / r).arg().abs() < 1e-2,
                "θ = {t}: phase {}",
                (g / r).arg()
            );
        }
    }
}

#[test]
fn bad_input_is_refused_with_the_field_named() {
    let sphere = Sphere::new(1e4, WATER).unwrap();
    let msg = |r: glare::Result<_>| r.map(|_: ()| ()).unwrap_err().to_string();
    assert!(msg(choose(sphere, 2, 138.0, 0.0, 1).map(|_| ())).contains("tolerance"));
    assert!(msg(choose(sphere, 2, 138.0, f64::NAN, 1).map(|_| ())).contains("tolerance"));
    assert!(msg(choose(sphere, 2, 190.0, 0.1, 1).map(|_| ())).contains("theta"));
    assert!(msg(choose(sphere, 999, 90.0, 0.1, 1).map(|_| ())).contains("p"));
    assert!(msg(Sphere::new(0.1, WATER).map(|_| ())).contains("x"));
    assert!(msg(Sphere::new(1e4, 1.0).map(|_| ())).contains("m_relative"));
    assert!(
        msg(orders_at(sphere, 90.0, 4, Selection::Fixed(Model::Mie), 1e-3).map(|_| ()))
            .contains("model")
    );
    assert!(
        msg(orders_at(sphere, 90.0, 4, Selection::Fixed(Model::Go), 0.0).map(|_| ()))
            .contains("threshold")
    );
    assert!(msg(model_convergence(WATER, &[1e3], &[1], (-8.0, 6.0), 50).map(|_| ())).contains("p"));
}

#[test]
fn model_convergence_orders_the_models() {
    let study = model_convergence(WATER, &[1e4], &[2], (-8.0, 6.0), 60).unwrap();
    let case = &study.cases[0];
    let err = |name: &str| case.models.iter().find(|m| m.model == name).unwrap().error;
    // Debye against a finer Debye: rounding level; corrected Airy better than Airy; GO worst
    // at the bow (it diverges at z = 0).
    assert!(err("debye") < 1e-8, "{case:?}");
    assert!(err("airy_corrected") <= err("airy"));
    assert!(err("go") > err("airy"));
    assert!(case
        .models
        .iter()
        .all(|m| m.seconds.is_finite() && m.seconds >= 0.0));
    assert_eq!(glare::hierarchy::convergence_figures(&study).len(), 1);
}

#[test]
fn answer_for_a_drop_resolves_x_and_m_as_the_sphere_answer() {
    use glare::hierarchy::{answer, answer_for_drop, DropQuery};
    use glare::scene::input::MediaChoice;
    let media = |medium: &str| MediaChoice {
        medium: medium.into(),
        surrounding: "constant:1.00027".into(),
        temperature_c: 20.0,
    };
    let drop = DropQuery {
        diameter_mm: 2.0,
        wavelength_nm: 632.0,
        index: None,
        media: media("constant:1.3321256"),
    };
    let selection = Selection::parse("go", 1e-2).unwrap();
    let a = answer_for_drop(&drop, 140.0, 4, selection, 1e-3).unwrap();
    // x = π d n / λ in the surrounding medium, m = n_drop / n_surrounding
    let x = std::f64::consts::PI * 2e-3 * 1.00027 / 632e-9;
    let m = 1.3321256 / 1.00027;
    assert!((a.x - x).abs() < 1e-9 * x && (a.m_relative - m).abs() < 1e-15);
    let b = answer(
        Sphere::new(a.x, a.m_relative).unwrap(),
        140.0,
        4,
        selection,
        1e-3,
    )
    .unwrap();
    assert_eq!(a.orders, b.orders);
    // the model line ends with where m came from, worded as go_index words it
    let (_, from) = drop.media.go_index(None, Some(632.0)).unwrap();
    assert_eq!(a.model, format!("{}; m from {from}", b.model));
    // absorbing: GO uses Re m and says so, as go_index does
    let wet = DropQuery {
        media: media("constant:1.33+1e-4i"),
        ..drop.clone()
    };
    let (_, from) = wet.media.go_index(None, Some(632.0)).unwrap();
    let w = answer_for_drop(&wet, 140.0, 4, selection, 1e-3).unwrap();
    assert!(
        w.model.ends_with(&format!("m from {from}")) && from.contains("Im(m)"),
        "{}",
        w.model
    );
    // a given index: m is it, x still from the surrounding medium
    let given = DropQuery {
        index: Some(1.5),
        ..drop.clone()
    };
    let g = answer_for_drop(&given, 140.0, 4, selection, 1e-3).unwrap();
    assert_eq!(g.m_relative, 1.5);
    assert!((g.x - x).abs() < 1e-9 * x);
    assert!(
        g.model.ends_with("m from given relative index"),
        "{}",
        g.model
    );
    // bad input names the field
    for (bad, field) in [
        (
            DropQuery {
                wavelength_nm: -1.0,
                ..drop.clone()
            },
            "wavelength",
        ),
        (
            DropQuery {
                diameter_mm: 0.0,
                ..drop.clone()
            },
            "diameter",
        ),
        (
            DropQuery {
                index: Some(1.0),
                ..drop.clone()
            },
            "index",
        ),
        (
            DropQuery {
                media: media("constant:1.00027"),
                ..drop.clone()
            },
            "m_relative",
        ),
        (
            DropQuery {
                media: media("unobtainium"),
                ..drop.clone()
            },
            "unobtainium",
        ),
    ] {
        let e = answer_for_drop(&bad, 140.0, 4, selection, 1e-3)
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
}
