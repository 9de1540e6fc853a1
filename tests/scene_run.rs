//! The scene pipeline as library calls: `study::run_scene` computes the paper's rig, `report`
//! lays it out (the CLI test `cli_run.rs` only checks files and exit codes).

use glare::report;
use glare::scene::Scene;
use glare::study::{run_scene, SceneResult};
use std::sync::OnceLock;

fn paper() -> &'static SceneResult {
    static RESULT: OnceLock<SceneResult> = OnceLock::new();
    RESULT.get_or_init(|| run_scene(&Scene::paper_rig()).unwrap())
}

#[test]
fn the_paper_rig_gives_the_papers_landmarks() {
    let result = paper();
    assert_eq!(result.lights.len(), 2);
    let red = &result.lights[0];
    assert_eq!(red.light.name, "red");
    // p = 2 rainbow of water at 632 nm, 137.74° (README table); optimal azimuth 96.50°
    let bow2 = red.rainbows.iter().find(|r| r.p == 2).unwrap();
    assert!((bow2.theta_deg - 137.74).abs() < 0.01);
    assert!((red.optimal_azimuth_deg.unwrap() - 96.50).abs() < 0.005);
    // At 95° the paper sees only p = 0 (p = 3 lies inside its spot); at 145° p = 2 has appeared.
    let at = |theta: f64| {
        red.sweep
            .iter()
            .find(|s| s.theta_deg == theta)
            .unwrap()
            .visible_orders
            .clone()
    };
    assert!(at(95.0).contains(&0) && !at(95.0).contains(&2));
    assert!(at(145.0).contains(&2));
    // The band of the red LED (632 ± 8.5 nm) moves the p = 2 rainbow by a few hundredths of a
    // degree: dθ/dλ of the primary bow of water is ≈ −0.01…−0.02 °/nm in the red.
    let band2 = red.band.rainbows.iter().find(|b| b.p == 2).unwrap();
    let spread = band2.theta_deg[0] - band2.theta_deg[1];
    assert!(spread > 0.05 && spread < 0.4, "{spread}");
    // the dispersion curve passes through the rainbow at the LED peak
    let curve = &result.rainbow_dispersion[0];
    assert_eq!(curve.p, 2);
    let at_632 = curve.points.iter().find(|(l, _)| *l == 632.0).unwrap().1;
    assert!((at_632 - bow2.theta_deg).abs() < 1e-9);
}

#[test]
fn the_wave_image_puts_the_brightest_peak_at_the_p0_glare_point() {
    // Wave optics at the light's azimuth (95°) and at the optimal azimuth: the brightest peak of
    // the image is the p = 0 glare point near w = cos(θ0/2) (paper Fig. 18a).
    for light in &paper().lights {
        let wave = light.wave.as_ref().expect("images are on by default");
        assert_eq!(wave.panels.len(), 2);
        for panel in &wave.panels {
            let brightest = panel
                .peaks
                .iter()
                .max_by(|a, b| a.intensity.total_cmp(&b.intensity))
                .unwrap();
            assert_eq!(brightest.p, Some(0), "θ0 = {}", panel.theta0_deg);
            let w0 = (panel.theta0_deg.to_radians() / 2.0).cos();
            assert!((brightest.w - w0).abs() < 0.03, "θ0 = {}", panel.theta0_deg);
        }
    }
}

#[test]
fn the_report_keeps_its_keys_and_says_what_it_computed() {
    let result = paper();
    let plots = vec!["orders_map_red.png".to_string()];
    let json = report::scene_json(result, &plots).unwrap();
    for key in [
        "scene",
        "lights",
        "plots",
        "model",
        "alignment_tolerance_deg",
        "elapsed_s",
    ] {
        assert!(json.get(key).is_some(), "{key}");
    }
    let red = &json["lights"][0];
    for key in [
        "name",
        "peak_nm",
        "fwhm_nm",
        "azimuth_deg",
        "n_particle",
        "n_surrounding",
        "m_relative",
        "x",
        "model",
        "rainbows",
        "edge_ray_p1_deg",
        "optimal_azimuth_deg",
        "critical_scattering_angle_deg",
        "glare_points_at_azimuth",
        "sweep",
        "placement",
        "wave",
        "band",
    ] {
        assert!(red.get(key).is_some(), "lights[0].{key}");
    }
    assert!(json["model"].as_str().unwrap().contains("water-iapws"));
    let md = report::scene_markdown(result, &plots);
    assert!(
        md.contains("96.50°"),
        "red optimal azimuth missing from report"
    );
    assert!(md.contains("![orders_map_red.png](orders_map_red.png)"));
    let summary = report::scene_summary(result);
    assert!(summary.contains("137.74°"), "{summary}");
}

#[test]
fn a_scene_without_images_runs_no_wave_optics() {
    let mut scene = Scene::paper_rig();
    scene.outputs.images = false;
    let result = run_scene(&scene).unwrap();
    assert!(result.lights.iter().all(|l| l.wave.is_none()));
    let md = report::scene_markdown(&result, &[]);
    assert!(md.contains("images = false"), "{md}");
    let plots = report::scene_plots(&result).unwrap();
    assert!(plots.iter().all(|p| !p.name.starts_with("image_")));
    assert!(plots.iter().any(|p| p.name == "orders_map_red.png"));
}
