//! Sweeps as library calls: shards merged equal the unsharded run, an interrupted run (torn
//! last line, or a real kill -9 of `glare sweep`) resumed equals an uninterrupted one, points
//! share Mie coefficients, bad input names the field.

use glare::report::sweep::{merge, points_to_run, read_points, run_sweep, RunOptions, Shard};
use glare::scene::Scene;
use glare::study::plan::{plan_sweep, plan_sweep_run};
use glare::study::sweep::{Sweep, SweepFile};
use serde_json::Value;
use std::path::Path;

const GO_SWEEP: &str = r#"
name = "test"
scene = "default"
[sweep]
azimuth_deg = { start = 95.0, stop = 145.0, step = 10.0 }
elevation_deg = [0.0, 30.0]
side = ["right", "left"]
wavelength_nm = [521.0, 632.0]
[outputs]
glare_points = true
images = false
"#;

fn sweep(text: &str) -> Sweep {
    Sweep::new(
        SweepFile::from_toml_str(text, "test").unwrap(),
        Scene::paper_rig(),
    )
    .unwrap()
}

/// points.jsonl without the `elapsed_s` keys (the only ones allowed to differ).
fn stripped(dir: &Path) -> Vec<Value> {
    read_points(&dir.join("points.jsonl"))
        .unwrap()
        .values()
        .map(|l| {
            let mut v: Value = serde_json::from_str(l).unwrap();
            v.as_object_mut().unwrap().remove("elapsed_s");
            v
        })
        .collect()
}

#[test]
fn shards_merged_equal_the_unsharded_run() {
    let s = sweep(GO_SWEEP);
    assert_eq!(s.points.len(), 6 * 2 * 2 * 2);
    let tmp = tempfile::tempdir().unwrap();
    let full = tmp.path().join("full");
    let summary = run_sweep(&s, &full, RunOptions::default(), &glare::progress::Silent).unwrap();
    assert_eq!(summary.computed, 48);
    assert!(full.join("plots/visibility.png").exists());
    let mut dirs = Vec::new();
    for i in 0..3 {
        let d = tmp.path().join(format!("shard{i}"));
        let shard = Some(Shard::parse(&format!("{i}/3")).unwrap());
        let r = run_sweep(
            &s,
            &d,
            RunOptions {
                shard,
                resume: false,
            },
            &glare::progress::Silent,
        )
        .unwrap();
        assert_eq!(r.computed, 16);
        dirs.push(d);
    }
    // an incomplete union is refused
    let msg = merge(&dirs[..2], &tmp.path().join("bad"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("missing"), "{msg}");
    let merged = tmp.path().join("merged");
    assert_eq!(merge(&dirs, &merged).unwrap(), 48);
    assert_eq!(stripped(&full), stripped(&merged));
    // sorted by index, one JSON object per line with index and point
    let v = stripped(&merged);
    assert!(v
        .iter()
        .enumerate()
        .all(|(i, r)| r["index"] == i && r["point"].is_object()));
    // swept values land where they should: left puts the p = 0 point at u < 0
    let left = v.iter().find(|r| r["point"]["side"] == "left").unwrap();
    let p0 = &left["glare_points"].as_array().unwrap()[0];
    assert!(p0["uv"][0].as_f64().unwrap() < 0.0, "{p0}");
}

#[test]
fn a_torn_run_resumed_equals_an_uninterrupted_run() {
    let s = sweep(GO_SWEEP);
    let tmp = tempfile::tempdir().unwrap();
    let full = tmp.path().join("full");
    run_sweep(&s, &full, RunOptions::default(), &glare::progress::Silent).unwrap();
    // an interrupted run: 17 finished lines (out of order), then half a line
    let part = tmp.path().join("part");
    std::fs::create_dir_all(&part).unwrap();
    let lines = read_points(&full.join("points.jsonl")).unwrap();
    let mut text = String::new();
    for (i, l) in lines.iter().rev().take(17) {
        assert!(*i >= 31);
        text.push_str(l);
        text.push('\n');
    }
    let torn = lines.values().next().unwrap();
    text.push_str(&torn[..torn.len() / 2]);
    std::fs::write(part.join("points.jsonl"), text).unwrap();
    // without --resume the directory is refused
    let msg = run_sweep(&s, &part, RunOptions::default(), &glare::progress::Silent)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("--resume"), "{msg}");
    let resume = RunOptions {
        shard: None,
        resume: true,
    };
    // the estimate of the resumed run covers the 31 points still to compute, not all 48
    let todo = points_to_run(&s, &part, resume).unwrap();
    assert_eq!(todo, (0..31).collect::<Vec<_>>());
    let rest = plan_sweep_run(&s, &todo).unwrap();
    let whole = plan_sweep(&s, None).unwrap();
    let ratio = rest.estimated_total_s / whole.estimated_total_s;
    assert!((ratio - 31.0 / 48.0).abs() < 1e-9, "{ratio}");
    // the progress counts only the points still to compute, and ends at its total
    let tracker = glare::progress::Tracker::new(|_, _| {});
    let r = run_sweep(&s, &part, resume, &tracker).unwrap();
    assert_eq!((r.already_done, r.computed), (17, 31));
    assert_eq!(tracker.counts(), (31, 31));
    assert_eq!(stripped(&full), stripped(&part));
    // the file ends with a newline and holds no torn line
    let text = std::fs::read_to_string(part.join("points.jsonl")).unwrap();
    assert!(text.ends_with('\n') && text.lines().count() == 48);
    // resuming a finished run computes nothing
    let r = run_sweep(&s, &part, resume, &glare::progress::Silent).unwrap();
    assert_eq!(r.computed, 0);
    // another sweep cannot resume this directory
    let other = sweep(&GO_SWEEP.replace("[0.0, 30.0]", "[0.0, 31.0]"));
    assert!(run_sweep(&other, &part, resume, &glare::progress::Silent).is_err());
}

const IMAGE_SWEEP: &str = r#"
name = "images"
[sweep]
azimuth_deg = [100.0, 125.0, 140.0]
elevation_deg = [0.0]
diameter_mm = [0.1]
wavelength_nm = [632.0]
[outputs]
images = true
"#;

#[test]
fn points_share_coefficients_and_carry_image_peaks() {
    let s = sweep(IMAGE_SWEEP);
    let tmp = tempfile::tempdir().unwrap();
    let r = run_sweep(
        &s,
        tmp.path(),
        RunOptions::default(),
        &glare::progress::Silent,
    )
    .unwrap();
    assert_eq!((r.computed, r.coefficient_sets), (3, 1));
    let v = stripped(tmp.path());
    for rec in &v {
        let peaks = rec["image"]["peaks"].as_array().unwrap();
        assert!(!peaks.is_empty(), "{rec}");
        // a p = 0 peak at the reflection's w = cos(Θ/2) (paper Eq. 3)
        let theta = rec["scattering_angle_deg"].as_f64().unwrap();
        let w0 = (theta.to_radians() / 2.0).cos();
        assert!(
            peaks
                .iter()
                .any(|p| p["p"] == 0 && (p["w"].as_f64().unwrap() - w0).abs() < 0.02),
            "{rec}"
        );
        assert!(!rec["rainbows"].as_array().unwrap().is_empty());
    }
    // Θ = 140° is 2.0° from the water primary bow (≈ 137.9° at 632 nm)
    let d = v[2]["rainbows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["p"] == 2)
        .unwrap()["distance_deg"]
        .as_f64()
        .unwrap();
    assert!(d > 1.5 && d < 2.5, "{d}");
    // the plan of a GO-only sweep has no wave steps, this one has
    let plan = plan_sweep(&s, None).unwrap();
    assert!(plan.steps.iter().any(|st| st.model == "debye"));
    let go = plan_sweep(&sweep(GO_SWEEP), Some(4)).unwrap();
    assert!(go.steps.iter().all(|st| st.model == "go"));
}

#[test]
fn a_kill_9_then_resume_gives_identical_points() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("s.toml");
    let text = IMAGE_SWEEP.replace(
        "[100.0, 125.0, 140.0]",
        "[95.0, 100.0, 105.0, 110.0, 115.0, 120.0, 125.0, 130.0]",
    );
    std::fs::write(&file, &text).unwrap();
    let out = tmp.path().join("run");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_glare"))
        .args([
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .spawn()
        .unwrap();
    let points = out.join("points.jsonl");
    let started = std::time::Instant::now();
    while std::fs::read_to_string(&points).map_or(0, |t| t.lines().count()) < 2 {
        assert!(started.elapsed().as_secs() < 120, "no point written");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL on unix
    child.wait().unwrap();
    let s = sweep(&text);
    let resume = RunOptions {
        shard: None,
        resume: true,
    };
    let r = run_sweep(&s, &out, resume, &glare::progress::Silent).unwrap();
    assert!(
        r.already_done >= 2 && r.already_done + r.computed == 8,
        "{r:?}"
    );
    let full = tmp.path().join("full");
    run_sweep(&s, &full, RunOptions::default(), &glare::progress::Silent).unwrap();
    assert_eq!(stripped(&full), stripped(&out));
}

#[test]
fn bad_sweeps_name_the_field() {
    let cases = [
        ("[0.0, 30.0]", "[0.0, 95.0]", "elevation"),
        (
            "wavelength_nm = [521.0, 632.0]",
            "wavelength_nm = [-5.0]",
            "sweep.wavelength_nm[0]",
        ),
        ("step = 10.0", "step = -1.0", "sweep.azimuth_deg"),
        ("side = [\"right\", \"left\"]", "side = [\"up\"]", "up"),
        ("images = false", "images = false\nbogus = 1", "bogus"),
    ];
    for (from, to, field) in cases {
        let text = GO_SWEEP.replace(from, to);
        let err = SweepFile::from_toml_str(&text, "s.toml")
            .and_then(|f| Sweep::new(f, Scene::paper_rig()))
            .unwrap_err()
            .to_string();
        assert!(err.contains(field), "{to}: {err}");
    }
    let text = GO_SWEEP.replace("[sweep]", "[sweep]\ntemperature_c = [20.0, 900.0]");
    let err = Sweep::new(
        SweepFile::from_toml_str(&text, "s").unwrap(),
        Scene::paper_rig(),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("sweep.temperature_c[1]"), "{err}");
    let text = GO_SWEEP.replace("[sweep]", "[sweep]\ncontact_angle_deg = [180.0]");
    let err = Sweep::new(
        SweepFile::from_toml_str(&text, "s").unwrap(),
        Scene::paper_rig(),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("contact_angle_deg[0]"), "{err}");
    for bad in ["3/3", "1", "a/b", "0/0"] {
        assert!(Shard::parse(bad).unwrap_err().to_string().contains("shard"));
    }
    // shards count from 0: 3/3 is one past the last, and the message says which is last
    let err = Shard::parse("3/3").unwrap_err().to_string();
    assert!(
        err.contains("counted from 0") && err.contains("2/3"),
        "{err}"
    );
    let last = Shard::parse("2/3").unwrap();
    assert!(last.contains(5) && !last.contains(6));
}

#[test]
fn the_committed_elevation_sweep_is_the_papers_study() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/studies/elevation-sweep.toml"
    ))
    .unwrap();
    let s = sweep(&text);
    assert_eq!(s.points.len(), 6 * 5 * 2);
    assert!(s.file.outputs.images && s.file.outputs.glare_points);
}

#[test]
fn a_shard_or_a_finished_run_is_planned_for_what_it_computes() {
    let s = sweep(IMAGE_SWEEP);
    let dir = tempfile::tempdir().unwrap();
    let shard = RunOptions {
        shard: Some(Shard::parse("1/2").unwrap()),
        resume: false,
    };
    assert_eq!(points_to_run(&s, dir.path(), shard).unwrap(), vec![1]);
    let one = plan_sweep_run(&s, &[1]).unwrap();
    let all = plan_sweep_run(&s, &[0, 1, 2]).unwrap();
    assert!(one.estimated_total_s > 0.0 && one.estimated_total_s < all.estimated_total_s);
    // nothing left: a zero estimate with no window, and finite JSON
    let none = plan_sweep_run(&s, &[]).unwrap();
    assert_eq!(none.estimated_total_s, 0.0);
    assert!(glare::report::first_non_finite(&none).is_none());
    let msg = plan_sweep_run(&s, &[3]).unwrap_err().to_string();
    assert!(msg.contains("sweep point"), "{msg}");
}
