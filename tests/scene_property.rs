//! Property: every scene the validator accepts plans and runs without a panic, and its results,
//! JSON and Markdown hold no NaN or infinity. Scenes are drawn across the validator's domains
//! (lights anywhere on the hemisphere including grazing and Φ near ±90°, contact angles near 0°
//! and 180°, m < 1 and m near 1, tiny to large drops, any pmax and threshold); a scene the
//! validator refuses is skipped (the refusal itself must be an error, not a panic).
//!
//! The default suite runs a few dozen GO-only scenes plus a few with wave-optics images at small
//! x; `cargo test --test scene_property -- --ignored` runs many more, images and plots on.

use glare::geometry::Side;
use glare::scene::{Droplet, Light, Scene};
use proptest::prelude::*;

/// Drop diameters, mm: with images the size parameter stays below ~400 (fast Mie images).
fn diameter(images: bool) -> BoxedStrategy<f64> {
    if images {
        (1e-3f64..0.08).boxed()
    } else {
        prop_oneof![1e-6f64..1e-3, 1e-3f64..1.0, 1.0f64..20.0].boxed()
    }
}

fn medium() -> impl Strategy<Value = (String, String, f64)> {
    prop_oneof![
        // IAPWS water covers 0…100 °C
        (0.0f64..100.0).prop_map(|t| ("water-iapws".to_string(), "air".to_string(), t)),
        // m < 1 (a bubble-like sphere), m → 1, a high index, an absorbing one
        (-50.0f64..500.0).prop_map(|t| ("constant:0.75".into(), "vacuum".into(), t)),
        (-50.0f64..500.0).prop_map(|t| ("constant:1.0001".into(), "vacuum".into(), t)),
        (-50.0f64..500.0).prop_map(|t| ("constant:2.4".into(), "vacuum".into(), t)),
        (-50.0f64..500.0).prop_map(|t| ("constant:1.5+0.01i".into(), "vacuum".into(), t)),
    ]
}

fn angle_near_edges(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        lo..hi,
        Just(lo),
        Just(hi),
        (0.0f64..1e-3).prop_map(move |d| lo + d),
        (0.0f64..1e-3).prop_map(move |d| hi - d),
    ]
}

fn light(name: &'static str) -> impl Strategy<Value = Light> {
    (
        250.0f64..1100.0,
        0.5f64..80.0,
        angle_near_edges(0.0, 180.0),
        angle_near_edges(-90.0, 90.0),
        any::<bool>(),
    )
        .prop_map(
            move |(peak_nm, fwhm_nm, azimuth_deg, elevation_deg, right)| Light {
                name: name.into(),
                peak_nm,
                fwhm_nm,
                azimuth_deg,
                elevation_deg,
                side: if right { Side::Right } else { Side::Left },
            },
        )
}

fn contact_angles() -> impl Strategy<Value = (Option<f64>, Option<f64>)> {
    prop_oneof![
        Just((None, None)),
        angle_near_edges(1e-3, 180.0 - 1e-3).prop_map(|g| (Some(g), None)),
        (angle_near_edges(1e-3, 180.0 - 1e-3), 0.01f64..1.0)
            .prop_map(|(g, f)| (Some(g), Some((g * f).max(1e-3)))),
    ]
}

fn scene(images: bool, plots: bool) -> impl Strategy<Value = Scene> {
    (
        diameter(images),
        medium(),
        contact_angles(),
        prop::collection::vec(0usize..3, 1..3),
        (light("a"), light("b")),
        0.2f64..20.0,
        (0.0f64..170.0, 0.0f64..1.0, 0.5f64..5.0),
        prop::collection::vec(0.0f64..180.0, 0..4),
        0usize..14,
        prop_oneof![1e-6f64..1.0, Just(1.0)],
    )
        .prop_map(
            move |(
                d,
                (medium, surrounding, t),
                (g, gr),
                lights,
                (a, b),
                half,
                map,
                sweep,
                pmax,
                vis,
            )| {
                let mut s = Scene::paper_rig();
                s.name = "property".into();
                s.temperature_c = t;
                s.droplet = Droplet {
                    diameter_mm: d,
                    medium,
                    contact_angle_deg: g,
                    receding_contact_angle_deg: gr,
                };
                s.surrounding = surrounding;
                s.lights = if lights.len() == 1 {
                    vec![a]
                } else {
                    vec![a, b]
                };
                s.camera.half_aperture_deg = half;
                let (start, frac, step) = map;
                s.study.map_theta_deg = [start, start + frac * (180.0 - start), step];
                s.study.theta_sweep_deg = sweep;
                s.study.pmax = pmax;
                s.study.visibility_threshold = vis;
                s.outputs.images = images;
                s.outputs.plots = plots;
                s
            },
        )
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Outcome {
    /// The validator refused it.
    Refused,
    /// Accepted, then a model refused it with an error.
    ModelError,
    Ran,
}

/// The property for one scene.
fn runs_clean(scene: &Scene, plots: bool) -> Result<Outcome, TestCaseError> {
    // the validator decides; a refusal is an error value, never a panic
    let Ok(plan) = glare::study::plan::plan_scene(scene) else {
        return Ok(Outcome::Refused);
    };
    prop_assert!(plan.estimated_total_s.is_finite() && plan.estimated_total_s >= 0.0);
    prop_assert!(glare::report::first_non_finite(&plan).is_none());
    let result = match plan.compute() {
        Ok(r) => r,
        // an accepted scene may still be refused by a model (named), not crash
        Err(e) => {
            prop_assert!(!e.to_string().is_empty());
            return Ok(Outcome::ModelError);
        }
    };
    if let Some(path) = glare::report::first_non_finite(&result) {
        return Err(TestCaseError::fail(format!("non-finite value at {path}")));
    }
    let json = glare::report::scene_json(&result, &[])
        .map_err(|e| TestCaseError::fail(format!("scene JSON refused: {e}")))?;
    prop_assert!(!json.to_string().contains("NaN"));
    let md = glare::report::scene_markdown(&result, &[]);
    prop_assert!(!md.contains("NaN") && !md.contains("inf"), "{}", md);
    if plots {
        glare::report::scene_plots(&result)
            .map_err(|e| TestCaseError::fail(format!("plots: {e}")))?;
    }
    Ok(Outcome::Ran)
}

/// `cases` scenes drawn from a fixed seed: each must run clean, and most must be accepted and
/// run (else the property would hold vacuously).
fn draw_and_run(images: bool, cases: usize) {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{RngAlgorithm, TestRng, TestRunner};
    let mut runner = TestRunner::new_with_rng(
        ProptestConfig::default(),
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    );
    let strategy = scene(images, false);
    let mut ran = 0;
    for _ in 0..cases {
        let s = strategy.new_tree(&mut runner).unwrap().current();
        match runs_clean(&s, false) {
            Ok(Outcome::Ran) => ran += 1,
            Ok(_) => {}
            Err(e) => panic!("{e}\nscene:\n{}", s.to_toml()),
        }
    }
    eprintln!("{ran} of {cases} drawn scenes ran");
    assert!(2 * ran >= cases, "only {ran} of {cases} drawn scenes ran");
}

#[test]
fn accepted_go_only_scenes_run_without_nan() {
    draw_and_run(false, 32);
}

#[test]
fn accepted_small_scenes_with_images_run_without_nan() {
    draw_and_run(true, 6);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]
    #[test]
    #[ignore = "long: ~400 scenes with images and plots (cargo test --test scene_property -- --ignored)"]
    fn many_accepted_scenes_with_images_and_plots_run_without_nan(s in scene(true, true)) {
        runs_clean(&s, true)?;
    }

    #[test]
    #[ignore = "long: ~400 GO-only scenes"]
    fn many_accepted_go_scenes_run_without_nan(s in scene(false, true)) {
        runs_clean(&s, true)?;
    }
}
