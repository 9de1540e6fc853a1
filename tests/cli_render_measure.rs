//! `glare render` and `glare measure` on the default scene (the paper's sessile rig): files, JSON keys (issue 11's
//! contract), the round trip on the sphere, resume, bad input.

use std::process::Command;

fn glare() -> Command {
    Command::new(env!("CARGO_BIN_EXE_glare"))
}

fn run_ok(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn default_scene_renders_and_measures_back() {
    let dir = tempfile::tempdir().unwrap();
    let (frames, measured) = (dir.path().join("frames"), dir.path().join("measured"));
    run_ok(glare().args(["render", "--quiet", "--out"]).arg(&frames));
    let png = frames.join("frame_00000.png");
    let truth: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(frames.join("frame_00000.truth.json")).unwrap(),
    )
    .unwrap();
    for key in [
        "glare_points",
        "contour_px",
        "aspect",
        "rotation_deg",
        "transfer_matrix",
        "noise_seed",
    ] {
        assert!(truth.get(key).is_some(), "truth lacks {key}");
    }
    for g in truth["glare_points"].as_array().unwrap() {
        for key in ["light", "p", "sensor_px"] {
            assert!(g.get(key).is_some(), "truth glare point lacks {key}");
        }
    }
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (1024, 1024));
    assert!(matches!(img.color(), image::ColorType::Rgb16));
    let before = std::fs::read(&png).unwrap();

    let text = run_ok(
        glare()
            .args(["measure", "--quiet", "--json", "--input"])
            .arg(&frames)
            .arg("--out")
            .arg(&measured),
    );
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let frame = &doc["frames"][0];
    for key in [
        "frame",
        "glare_points",
        "delta_px",
        "aspect",
        "rotation_deg",
        "uncertainty",
        "residual_px",
        "flags",
    ] {
        assert!(frame.get(key).is_some(), "measurement lacks {key}");
    }
    assert_eq!(frame["frame"], "frame_00000");
    for key in ["aspect", "rotation_deg"] {
        assert!(frame["uncertainty"].get(key).is_some());
    }
    // every rendered main glare point (lateral p = 0, backlight p = 1) is found within 0.5 px
    for t in truth["glare_points"].as_array().unwrap() {
        let (light, p) = (t["light"].as_str().unwrap(), t["p"].as_u64().unwrap());
        if !(p == 0 || (light == "blue" && p == 1)) {
            continue;
        }
        let tp: Vec<f64> = serde_json::from_value(t["sensor_px"].clone()).unwrap();
        let best = frame["glare_points"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|m| m["light"] == light && m["p"].as_u64() == Some(p))
            .map(|m| {
                let mp: Vec<f64> = serde_json::from_value(m["sensor_px"].clone()).unwrap();
                (mp[0] - tp[0]).hypot(mp[1] - tp[1])
            })
            .fold(f64::INFINITY, f64::min);
        assert!(best < 0.5, "{light} p={p}: {best} px");
        assert!(frame["glare_points"][0].get("intensity").is_some());
    }
    for file in [
        "measurements.csv",
        "measurements.json",
        "glare_intensity.png",
        "delta.png",
    ] {
        assert!(measured.join(file).is_file(), "{file} missing");
    }
    assert_eq!(
        std::fs::read(&png).unwrap(),
        before,
        "the recording was modified"
    );
    // resume: the second run reuses the frame
    let again: serde_json::Value = serde_json::from_str(&run_ok(
        glare()
            .args(["measure", "--json", "--input"])
            .arg(&frames)
            .arg("--out")
            .arg(&measured),
    ))
    .unwrap();
    assert_eq!(again["reused_frames"], 1);
}

#[test]
fn bad_input_names_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let out = glare()
        .args(["measure", "--input"])
        .arg(dir.path().join("missing"))
        .arg("--out")
        .arg(dir.path().join("o"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("missing"), "{err}");
    let out = glare()
        .args(["render", "--aspect", "0.5", "--out"])
        .arg(dir.path().join("r"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("aspect") && err.contains("0.5"), "{err}");
    assert!(!dir.path().join("r").join("frame_00000.png").exists());
    let out = glare()
        .args(["render", "--format", "bmp", "--out"])
        .arg(dir.path().join("r"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("--format") && err.contains("bmp"),
        "{err}"
    );
    // a budget below the estimate refuses before any frame is written, naming the cheaper choice
    let out = glare()
        .args(["render", "--frames", "3", "--max-seconds", "0.01", "--out"])
        .arg(dir.path().join("budget"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("max-seconds") && err.contains("fewer --frames"),
        "{err}"
    );
    assert!(!dir.path().join("budget").exists());
}
