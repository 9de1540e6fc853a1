//! The plan of a scene as library calls: a GO-only scene plans no Mie/Debye/image step, the
//! planned quadrature is the run's, computing the plan gives the scene's results, coefficients
//! are shared, and a budget below the estimate is refused naming the cheaper choice.

use glare::scene::Scene;
use glare::study::plan::plan_scene;
use glare::study::{run_scene, run_scene_cached, CoefficientCache};

fn go_only() -> Scene {
    let mut scene = Scene::paper_rig();
    scene.outputs.images = false;
    scene
}

#[test]
fn a_go_only_scene_plans_no_mie() {
    let plan = plan_scene(&go_only()).unwrap();
    for step in &plan.steps {
        assert!(
            !matches!(step.model.as_str(), "mie" | "debye" | "image" | "spectral"),
            "{step:?}"
        );
    }
    assert!(plan.skipped.iter().any(|s| s.name.contains("mie")));
    let v = serde_json::to_value(&plan).unwrap();
    for key in ["steps", "skipped", "estimated_total_s"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in ["name", "model", "reason", "estimated_s", "accuracy"] {
        assert!(v["steps"][0].get(key).is_some(), "missing steps[].{key}");
    }
    let total: f64 = plan.steps.iter().map(|s| s.estimated_s).sum();
    assert!((plan.estimated_total_s - total).abs() < 1e-12);
    // the result has no wave images
    let result = plan.compute().unwrap();
    assert!(result.lights.iter().all(|l| l.wave.is_none()));
}

#[test]
fn the_paper_rig_plan_matches_what_the_run_computes() {
    let scene = Scene::paper_rig();
    let plan = plan_scene(&scene).unwrap();
    let images: Vec<_> = plan.steps.iter().filter(|s| s.model == "image").collect();
    // two lights × (light's Θ, optimal Θ)
    assert_eq!(images.len(), 4);
    assert_eq!(plan.steps.iter().filter(|s| s.model == "debye").count(), 4);
    let cache = CoefficientCache::default();
    let result = plan.compute_with(&cache).unwrap();
    // one coefficient set per (wavelength, size): two lights, four panels
    assert_eq!(cache.computed(), 2);
    let planned: Vec<usize> = images
        .iter()
        .map(|s| s.inputs.quadrature_points.unwrap())
        .collect();
    let ran: Vec<usize> = result
        .lights
        .iter()
        .flat_map(|l| l.wave.as_ref().unwrap().panels.iter())
        .map(|p| p.quadrature_points)
        .collect();
    // the adaptive quadrature starts where the plan says and refines only if it must
    for (p, r) in planned.iter().zip(&ran) {
        assert!(r >= p && *r <= 4 * p, "planned {p}, ran {r}");
    }
    // terms: the plan quotes Wiscombe's count, the run's default rule adds a few
    for (light, step) in result
        .lights
        .iter()
        .zip(plan.steps.iter().filter(|s| s.model == "mie"))
    {
        let (planned, ran) = (
            step.inputs.terms.unwrap(),
            light.wave.as_ref().unwrap().mie_terms,
        );
        assert!(
            ran >= planned && ran < planned + planned / 10,
            "{planned} {ran}"
        );
    }
    // computing the plan is running the scene
    let direct = run_scene(&scene).unwrap();
    for (a, b) in result.lights.iter().zip(&direct.lights) {
        assert_eq!(
            serde_json::to_value(&a.image_plane).unwrap(),
            serde_json::to_value(&b.image_plane).unwrap()
        );
    }
    // a cached second run computes nothing new
    run_scene_cached(&scene, &cache).unwrap();
    assert_eq!(cache.computed(), 2);
    // each visible glare point carries the hierarchy's choice
    assert!(!plan.glare_point_models.is_empty());
    assert!(plan.glare_point_models.iter().any(|g| g.p == 0));
}

#[test]
fn a_budget_below_the_estimate_names_the_cheaper_choice() {
    let plan = plan_scene(&Scene::paper_rig()).unwrap();
    let msg = plan.check_budget(1e-3).unwrap_err().to_string();
    assert!(
        msg.contains("max-seconds") && msg.contains("GO only"),
        "{msg}"
    );
    plan.check_budget(1e6).unwrap();
    assert!(plan.check_budget(f64::NAN).is_err());
    let go = plan_scene(&go_only()).unwrap();
    let msg = go.check_budget(1e-3).unwrap_err().to_string();
    assert!(!msg.contains("GO only") && msg.contains("coarser"), "{msg}");
    // the GO-only plan is cheaper than the full one
    assert!(go.estimated_total_s < plan.estimated_total_s);
}

#[test]
fn bad_scenes_are_refused_by_the_planner() {
    let mut scene = Scene::paper_rig();
    scene.droplet.diameter_mm = -1.0;
    let msg = plan_scene(&scene).unwrap_err().to_string();
    assert!(msg.contains("droplet.diameter_mm"), "{msg}");
}

#[test]
fn plan_file_reads_a_scene_or_a_sweep_once_and_names_a_missing_file() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let default = glare::study::plan::plan_file(None).unwrap();
    assert_eq!(default.name, Scene::paper_rig().name);
    let sweep =
        glare::study::plan::plan_file(Some(&root.join("studies/elevation-sweep.toml"))).unwrap();
    assert_eq!(sweep.name, "elevation-sweep");
    assert!(sweep.steps.iter().any(|s| s.name == "go_points"));
    let dir = tempfile::tempdir().unwrap();
    let scene_path = dir.path().join("scene.toml");
    std::fs::write(&scene_path, go_only().to_toml()).unwrap();
    let scene = glare::study::plan::plan_file(Some(&scene_path)).unwrap();
    assert!(scene.steps.iter().all(|s| s.model != "mie"));
    let missing = dir.path().join("no-such.toml");
    let msg = glare::study::plan::plan_file(Some(&missing))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("no-such.toml") && msg.contains("reading"),
        "{msg}"
    );
    // a sweep naming a scene file that is not there names that file
    let sweep_path = dir.path().join("sweep.toml");
    std::fs::write(
        &sweep_path,
        "name = \"s\"\nscene = \"absent.toml\"\n[sweep]\nazimuth_deg = [95.0]\n[outputs]\nglare_points = true\n",
    )
    .unwrap();
    let msg = glare::study::plan::plan_file(Some(&sweep_path))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("absent.toml"), "{msg}");
}
