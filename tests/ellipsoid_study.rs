//! The figure study of the ellipsoidal drop (paper Figs. 13–17, `studies/ellipsoid.toml`): what
//! the paper says about the curves, and the committed plots' data against a fresh run.

use glare::ellipsoid::{
    paper_encoding_scene, run_study, run_study_tracked, study_plots, sweep, sweep_tracked,
    write_study, EllipsoidRig, EllipsoidStudy, EllipsoidStudyResult, SweepEstimate, Timed,
};
use glare::plot::{render_grid, ImageFormat};
use glare::progress::Tracker;
use glare::scene::Scene;
use std::path::Path;
use std::sync::Mutex;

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

#[test]
fn load_resolves_the_scene_next_to_the_study_file() {
    let (study, rig, name) = shipped();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let loaded = EllipsoidStudy::load(&root.join("studies/ellipsoid.toml")).unwrap();
    assert_eq!(
        (loaded.study, loaded.rig, loaded.scene.name),
        (study, rig, name)
    );
    // No scene named: the built-in rig of section 4.2.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, "name = \"s\"\n").unwrap();
    let loaded = EllipsoidStudy::load(&file).unwrap();
    assert_eq!(loaded.scene, paper_encoding_scene());
    // Errors name the file that is missing (the scene relative to the study file).
    std::fs::write(&file, "name = \"s\"\nscene = \"nope.toml\"\n").unwrap();
    let e = EllipsoidStudy::load(&file).unwrap_err().to_string();
    assert!(
        e.contains(&dir.path().join("nope.toml").display().to_string()),
        "{e}"
    );
    let e = EllipsoidStudy::load(&dir.path().join("absent.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("absent.toml") && e.contains("study file"), "{e}");
}

/// Every (done, total) a tracker reported.
type Calls = &'static Mutex<Vec<(u64, u64)>>;

/// A tracker recording every (done, total) it reports.
fn recorder() -> (Tracker<impl Fn(u64, u64) + Sync>, Calls) {
    let calls: Calls = Box::leak(Box::new(Mutex::new(Vec::new())));
    (
        Tracker::new(move |d, n| calls.lock().unwrap().push((d, n))),
        calls,
    )
}

fn check_counts(calls: &[(u64, u64)], total: u64) {
    assert!(!calls.is_empty());
    for w in calls.windows(2) {
        assert!(w[1].0 >= w[0].0 && w[1].1 >= w[0].1, "{w:?}");
    }
    assert_eq!(*calls.last().unwrap(), (total, total));
}

#[test]
fn tracked_sweep_and_study_give_the_untracked_answers_and_count_every_point() {
    let rig = EllipsoidRig::from_scene(&paper_encoding_scene()).unwrap();
    // 7 × 23 = 161 points: not a multiple of the 64-point chunks
    let aspects: Vec<f64> = (0..7).map(|i| 1.0 + 0.06 * i as f64).collect();
    let rotations: Vec<f64> = (0..23).map(|i| 8.0 * i as f64).collect();
    let (tracker, calls) = recorder();
    let tracked = sweep_tracked(&rig, &aspects, &rotations, None, &tracker).unwrap();
    assert_eq!(tracked, sweep(&rig, &aspects, &rotations, None).unwrap());
    check_counts(&calls.lock().unwrap(), 161);
    // each curve's value is the forward answer at its (A, φ)
    let f = rig
        .forward(
            glare::ellipsoid::EllipsoidShape::new(aspects[5], rotations[17]),
            &Default::default(),
        )
        .unwrap();
    let red = &tracked.lights[0];
    assert_eq!(red.name, "red");
    assert!((red.curves[5].delta_px[17].unwrap() - f.point("red").unwrap().delta_px).abs() < 1e-9);

    let (study, rig, name) = shipped();
    let (tracker, calls) = recorder();
    let mut t = run_study_tracked(&study, &rig, &name, &tracker).unwrap();
    let u = run_study(&study, &rig, &name).unwrap();
    t.elapsed_s = u.elapsed_s;
    assert_eq!(t, u);
    // 9 A × 181 φ sweep points, the reference view, five views and the Fig. 14 shape
    check_counts(&calls.lock().unwrap(), 9 * 181 + 7);
}

#[test]
fn estimates_count_the_work_and_budgets_name_the_cheaper_choices() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let loaded = EllipsoidStudy::load(&root.join("studies/ellipsoid.toml")).unwrap();
    let e = loaded.estimate().unwrap();
    assert_eq!(
        (e.aspects, e.rotations, e.lights, e.checked_forwards),
        (9, 181, 3, 7)
    );
    assert!(e.estimated_s > 0.0 && e.estimated_s < 1.0, "{e:?}");
    assert!(e.model.contains("Xeon"), "{}", e.model);
    e.check_budget(10.0).unwrap();
    // the largest sweep allowed: 2e6 points, seconds not minutes
    let big = SweepEstimate::new(&loaded.rig, 2000, 1000, 0);
    assert!(
        big.estimated_s > 10.0 * e.estimated_s && big.estimated_s < 300.0,
        "{big:?}"
    );
    let msg = big.check_budget(1.0).unwrap_err().to_string();
    for part in [
        "max-seconds",
        "fewer aspects",
        "fewer rotations",
        "fewer lights",
    ] {
        assert!(msg.contains(part), "{msg}");
    }
    for bad in [0.0, -1.0, f64::NAN] {
        let msg = e.check_budget(bad).unwrap_err().to_string();
        assert!(msg.contains("max-seconds"), "{msg}");
    }
    // cost grows with the lights: one lateral light fewer is cheaper
    let mut one = loaded.rig.clone();
    one.lights.truncate(1);
    assert!(
        SweepEstimate::new(&one, 9, 181, 0).estimated_s
            < SweepEstimate::new(&loaded.rig, 9, 181, 0).estimated_s
    );
}

#[test]
fn timed_results_and_written_files() {
    let rig = EllipsoidRig::from_scene(&paper_encoding_scene()).unwrap();
    let shape = glare::ellipsoid::EllipsoidShape::new(1.2, 30.0);
    let timed = Timed::run(|| rig.forward(shape, &Default::default())).unwrap();
    let v = serde_json::to_value(&timed).unwrap();
    assert!(v["elapsed_s"].as_f64().unwrap() >= 0.0);
    assert_eq!(
        v["glare_points"],
        serde_json::to_value(&timed.result.glare_points).unwrap()
    );
    let (study, rig, name) = shipped();
    let mut small = study.clone();
    small.aspects = [1.0, 1.2, 0.1];
    small.rotations_deg = [0.0, 180.0, 30.0];
    let r = run_study(&small, &rig, &name).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("new");
    let written = write_study(&r, &out, ImageFormat::Svg).unwrap();
    let names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into())
        .collect();
    assert_eq!(
        names,
        ["fig13", "fig14", "fig15", "fig16", "fig17"]
            .iter()
            .map(|k| format!("ellipsoid-{k}.svg"))
            .chain(["ellipsoid.json".to_string()])
            .collect::<Vec<_>>()
    );
    let back: EllipsoidStudyResult =
        serde_json::from_slice(&std::fs::read(out.join("ellipsoid.json")).unwrap()).unwrap();
    assert_eq!(back, r);
}
