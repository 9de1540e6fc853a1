//! The main job: `glare run` on the default scene writes the report and plots; bad scenes exit 2.

use std::process::Command;

fn glare() -> Command {
    Command::new(env!("CARGO_BIN_EXE_glare"))
}

#[test]
fn default_scene_writes_report_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    let status = glare().args(["run", "--out"]).arg(&out).output().unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    for file in [
        "report.md",
        "report.json",
        "orders_map_red.png",
        "orders_map_green.png",
        "rainbow_dispersion.png",
    ] {
        let meta = std::fs::metadata(out.join(file)).unwrap_or_else(|_| panic!("{file} missing"));
        assert!(meta.len() > 500, "{file} is too small");
    }
    // the numbers themselves are tested as library calls in tests/scene_run.rs
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("96.50°"),
        "red optimal azimuth missing from report"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert!(json["elapsed_s"].as_f64().unwrap() >= 0.0);
    assert_eq!(json["lights"].as_array().unwrap().len(), 2);
    assert_eq!(
        json["lights"][0]["wave"]["panels"]
            .as_array()
            .unwrap()
            .len(),
        2
    );
}

#[test]
fn scene_file_round_trip_and_errors() {
    let dir = tempfile::tempdir().unwrap();
    let template = glare().args(["run", "--print-scene"]).output().unwrap();
    assert!(template.status.success());
    let text = String::from_utf8(template.stdout).unwrap();
    let good = dir.path().join("scene.toml");
    std::fs::write(
        &good,
        text.replace("azimuth_deg = 95.0", "azimuth_deg = 96.5"),
    )
    .unwrap();
    let out = dir.path().join("r");
    let run = glare()
        .args(["run", "--json", "--out"])
        .arg(&out)
        .arg(&good)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(json["lights"][0]["azimuth_deg"], 96.5);

    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        text.replace("diameter_mm = 2.0", "diameter_mm = -2.0"),
    )
    .unwrap();
    let run = glare()
        .args(["run", "--out"])
        .arg(dir.path().join("x"))
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8(run.stderr).unwrap();
    assert!(
        err.contains("droplet.diameter_mm") && err.contains("-2"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        !dir.path().join("x").join("report.md").exists(),
        "no report for a bad scene"
    );
}
