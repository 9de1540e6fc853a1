//! CLI of `glare ellipsoid forward|inverse|sweep`: the JSON keys the issue names, an independent
//! check of the reflection law and the projection from those keys alone, plots, bad input.

use serde_json::Value;
use std::process::{Command, Output};

fn glare(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glare"))
        .args(args)
        .output()
        .expect("run glare")
}

fn json_of(args: &[&str]) -> Value {
    let out = glare(args);
    assert!(
        out.status.success(),
        "glare {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

fn vec3(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap();
    [
        a[0].as_f64().unwrap(),
        a[1].as_f64().unwrap(),
        a[2].as_f64().unwrap(),
    ]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

#[test]
fn forward_json_carries_what_a_reflection_check_needs() {
    let v = json_of(&[
        "ellipsoid",
        "forward",
        "--aspect",
        "1.25",
        "--rotation-deg",
        "30",
        "--json",
    ]);
    for key in [
        "glare_points",
        "contour_px",
        "rig",
        "ellipsoid",
        "model",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let pinhole = vec3(&v["rig"]["pinhole_mm"]);
    let d_image = v["rig"]["image_distance_mm"].as_f64().unwrap();
    let pitch = v["rig"]["pixel_pitch_mm"].as_f64().unwrap();
    let axes = v["ellipsoid"]["axes_mm"].as_array().unwrap();
    assert_eq!(axes.len(), 3);
    assert_eq!(vec3(&v["ellipsoid"]["center_mm"]), [0.0, 0.0, 0.0]);
    let mut lateral = 0;
    for g in v["glare_points"].as_array().unwrap() {
        for key in ["light", "surface_point", "normal", "sensor_px", "delta_px"] {
            assert!(g.get(key).is_some(), "missing glare_points[].{key}");
        }
        let p = vec3(&g["surface_point"]);
        let n = vec3(&g["normal"]);
        // The point is on the ellipsoid: Σ (p·f_i / |f_i|²)² = 1.
        let level: f64 = axes
            .iter()
            .map(|f| {
                let f = vec3(f);
                (dot(p, f) / dot(f, f)).powi(2)
            })
            .sum();
        assert!((level - 1.0).abs() < 1e-12);
        // Projection through the pinhole (paper Eqs. 21–22), picture orientation.
        let s = d_image / (pinhole[0] - p[0]) / pitch;
        let px = g["sensor_px"].as_array().unwrap();
        assert!((px[0].as_f64().unwrap() - p[1] * s).abs() < 1e-9);
        assert!((px[1].as_f64().unwrap() - p[2] * s).abs() < 1e-9);
        if g["order"] != 0 {
            continue;
        }
        lateral += 1;
        let light = v["rig"]["lights"]
            .as_array()
            .unwrap()
            .iter()
            .find(|l| l["name"] == g["light"])
            .unwrap();
        let d1 = vec3(&light["direction"]);
        let d0 = unit(sub(pinhole, p));
        // Reflection law: d1 − 2(d1·n)n = d0.
        let k = 2.0 * dot(d1, n);
        let r = [d1[0] - k * n[0], d1[1] - k * n[1], d1[2] - k * n[2]];
        assert!(dot(sub(r, d0), sub(r, d0)).sqrt() < 1e-12);
    }
    assert_eq!(lateral, 2);
    let contour = v["contour_px"].as_array().unwrap();
    assert_eq!(contour.len(), 360);
    let axis = v["contour"]["axis_u_px"].as_f64().unwrap();
    let red = &v["glare_points"][0];
    let du = red["sensor_px"][0].as_f64().unwrap() - axis;
    assert!((du - red["delta_px"].as_f64().unwrap()).abs() < 1e-12);
}

#[test]
fn inverse_json_keys_and_round_trip() {
    let f = json_of(&[
        "ellipsoid",
        "forward",
        "--aspect",
        "1.3",
        "--rotation-deg",
        "140",
        "--json",
    ]);
    let delta = |i: usize| {
        f["glare_points"][i]["delta_px"]
            .as_f64()
            .unwrap()
            .to_string()
    };
    let (r, g) = (delta(0), delta(1));
    let v = json_of(&[
        "ellipsoid",
        "inverse",
        "--delta-red",
        &r,
        "--delta-green",
        &g,
        "--pixel-error",
        "0.5",
        "--json",
    ]);
    for key in [
        "aspect",
        "rotation_deg",
        "residual_px",
        "uncertainty",
        "ambiguous",
        "solutions",
        "model",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v["uncertainty"]["aspect"].as_f64().unwrap() > 0.0);
    assert!(v["uncertainty"]["rotation_deg"].as_f64().unwrap() > 0.0);
    assert!((v["aspect"].as_f64().unwrap() - 1.3).abs() < 1e-6);
    assert!((v["rotation_deg"].as_f64().unwrap() - 140.0).abs() < 1e-5);
    assert_eq!(v["ambiguous"], false);
    // Out of reach: a flagged result, not a crash.
    let v = json_of(&[
        "ellipsoid",
        "inverse",
        "--delta-red",
        "400",
        "--delta-green",
        "-400",
        "--json",
    ]);
    assert_eq!(v["fits"], false);
    assert!(v["statement"].as_str().unwrap().starts_with("No ellipsoid"));
}

#[test]
fn sweep_draws_a_plot_and_writes_data() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("fig.png");
    let data = dir.path().join("fig.json");
    let out = glare(&[
        "ellipsoid",
        "sweep",
        "--aspect",
        "1.0:1.4:0.2",
        "--rotation",
        "0:180:10",
        "--plot",
        png.to_str().unwrap(),
        "--data",
        data.to_str().unwrap(),
        "--normalised",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let v: Value = serde_json::from_slice(&std::fs::read(&data).unwrap()).unwrap();
    assert_eq!(v["aspects"].as_array().unwrap().len(), 3);
    assert_eq!(v["rotations_deg"].as_array().unwrap().len(), 19);
    assert_eq!(v["lights"].as_array().unwrap().len(), 3);
}

#[test]
fn bad_input_exits_2_naming_the_field() {
    for (args, field) in [
        (vec!["ellipsoid", "forward", "--aspect", "0"], "aspect"),
        (vec!["ellipsoid", "forward", "--aspect", "-1.2"], "aspect"),
        (
            vec!["ellipsoid", "inverse", "--delta-red", "3"],
            "two measured values",
        ),
        (
            vec![
                "ellipsoid",
                "inverse",
                "--delta-red",
                "3",
                "--delta-green",
                "1",
                "--pixel-error",
                "0",
            ],
            "pixel_error_px",
        ),
        (
            vec!["ellipsoid", "sweep", "--aspect", "1.4:1.0:0.1"],
            "--aspect",
        ),
        (vec!["ellipsoid", "sweep", "--plot", "x.gif"], "png or .svg"),
    ] {
        let out = glare(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(field), "{args:?}: {err}");
    }
}
