//! The figure study of the ellipsoidal drop (paper Figs. 13–17, `studies/ellipsoid.toml`): what
//! the paper says about the curves, and the committed plots' data against a fresh run.

use glare::ellipsoid::{
    run_study, study_plots, EllipsoidRig, EllipsoidStudy, EllipsoidStudyResult,
};
use glare::plot::{render_grid, ImageFormat};
use glare::scene::Scene;
use std::path::Path;

fn shipped() -> (EllipsoidStudy, EllipsoidRig, String) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let file = root.join("studies/ellipsoid.toml");
    let study =
        EllipsoidStudy::from_toml_str(&std::fs::read_to_string(&file).unwrap(), "ellipsoid.toml")
            .unwrap();
    let scene_file = root.join("studies").join(study.scene.as_ref().unwrap());
    let scene = Scene::from_toml(&std::fs::read_to_string(scene_file).unwrap(), "rig").unwrap();
    let rig = EllipsoidRig::from_scene(&scene).unwrap();
    (study, rig, scene.name)
}

#[test]
fn the_shipped_study_matches_the_paper_and_its_committed_data() {
    let (study, rig, name) = shipped();
    let r = run_study(&study, &rig, &name).unwrap();
    // Paper section 4.2: A = 1.0 … 1.4 by 0.05, θ = 95°, Φ = 45° for both lateral lights.
    assert_eq!(r.sweep.aspects.len(), 9);
    for l in &r.shape.rig.lights[..2] {
        assert_eq!((l.azimuth_deg, l.elevation_deg), (95.0, 45.0));
    }
    let ext = |light: &str, a: f64| {
        r.extremes
            .iter()
            .find(|e| e.light == light && (e.aspect - a).abs() < 1e-9)
            .unwrap()
            .clone()
    };
    for k in 1..=8 {
        let a = 1.0 + 0.05 * k as f64;
        let (red, green) = (ext("red", a), ext("green", a));
        // Mirrored and phase-shifted (paper Fig. 15a, b): green(φ) = −red(180° − φ).
        assert!((red.max_delta_px + green.min_delta_px).abs() < 1e-9);
        assert!((red.rotation_at_max_deg + green.rotation_at_min_deg - 180.0).abs() < 1e-9);
        // The amplitude and the position of the maxima depend on A (paper: "three mutually
        // independent families"): the amplitude grows with A.
        let prev = ext("red", a - 0.05);
        assert!(red.max_delta_px - red.min_delta_px > prev.max_delta_px - prev.min_delta_px);
        // Blue p = 1 is odd about φ = 90° and zero at φ = 0 (the drop symmetric to the camera).
        let b = ext("blue", a);
        assert!((b.max_delta_px + b.min_delta_px).abs() < 1e-6);
        assert!((b.rotation_at_max_deg + b.rotation_at_min_deg - 180.0).abs() < 1e-9);
        let blue = r.sweep.lights.iter().find(|l| l.name == "blue").unwrap();
        assert!(blue.curves[k].delta_px[0].unwrap().abs() < 1e-9);
    }
    // A = 1: a sphere, Δ independent of φ.
    let s = ext("red", 1.0);
    assert!((s.max_delta_px - s.min_delta_px).abs() < 1e-9);
    // Fig. 13: φ = 0 (a) and 180° (e) are the same drop.
    let (a, e) = (&r.views[1], &r.views[5]);
    for (g, h) in a.glare_points.iter().zip(&e.glare_points) {
        assert!((g.delta_px - h.delta_px).abs() < 1e-9 && g.light == h.light);
    }
    // Every image renders.
    for p in study_plots(&r).unwrap() {
        let png = render_grid(&p.figures, p.columns, p.size, ImageFormat::Png).unwrap();
        assert!(png.len() > 10_000, "{}", p.key);
    }
    // The committed plots/ellipsoid.json is what this code computes.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("plots/ellipsoid.json")).unwrap();
    let committed: EllipsoidStudyResult = serde_json::from_str(&text).unwrap();
    assert_eq!(committed.study, study);
    for (c, n) in committed.sweep.lights.iter().zip(&r.sweep.lights) {
        for (cc, nc) in c.curves.iter().zip(&n.curves) {
            for (x, y) in cc.delta_px.iter().zip(&nc.delta_px) {
                assert!((x.unwrap() - y.unwrap()).abs() < 1e-9, "{}", c.name);
            }
        }
    }
}
