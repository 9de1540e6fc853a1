//! CLI of `glare ellipsoid forward|inverse|sweep`: the JSON keys the issue names, an independent
//! check of the reflection law and the projection from those keys alone, plots, bad input.

mod common;
use common::{glare, json_of};
use serde_json::Value;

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
        (vec!["ellipsoid", "forward", "--aspect", "nan"], "aspect"),
        (
            vec![
                "ellipsoid",
                "forward",
                "--aspect",
                "1.2",
                "--rotation-deg",
                "inf",
            ],
            "rotation_deg",
        ),
        (
            vec![
                "ellipsoid",
                "forward",
                "--aspect",
                "1.2",
                "--contour-points",
                "0",
            ],
            "contour_points",
        ),
        (
            vec![
                "ellipsoid",
                "forward",
                "--aspect",
                "1.2",
                "--vertical-half-axis-mm",
                "0",
            ],
            "vertical_half_axis_mm",
        ),
        (
            vec![
                "ellipsoid",
                "inverse",
                "--delta-red",
                "50",
                "--delta-green",
                "-40",
                "--pixel-error",
                "-1",
            ],
            "pixel_error_px",
        ),
        (
            vec![
                "ellipsoid",
                "inverse",
                "--delta-red",
                "50",
                "--delta-green",
                "-40",
                "--aspect-max",
                "0.5",
            ],
            "aspect_max",
        ),
        (
            vec![
                "ellipsoid",
                "inverse",
                "--delta-red",
                "nan",
                "--delta-green",
                "1",
            ],
            "delta_px",
        ),
        (
            vec!["ellipsoid", "inverse", "--height-red", "3"],
            "--delta-red",
        ),
        (
            vec!["ellipsoid", "sweep", "--rotation", "0:180:0"],
            "--rotation",
        ),
        (
            vec!["ellipsoid", "sweep", "--aspect", "1:2:x"],
            "--aspect = 1:2:x",
        ),
        (
            // ≈ 1.8e6 points: seconds, above a half-second budget
            vec![
                "ellipsoid",
                "sweep",
                "--aspect",
                "1:3:0.001",
                "--rotation",
                "0:180:0.2",
                "--max-seconds",
                "0.5",
                "--quiet",
            ],
            "fewer aspects",
        ),
        (
            vec![
                "ellipsoid",
                "study",
                concat!(env!("CARGO_MANIFEST_DIR"), "/studies/ellipsoid.toml"),
                "--out",
                "/nonexistent/never-written",
                "--max-seconds",
                "1e-6",
            ],
            "fewer rotations",
        ),
        (
            vec![
                "ellipsoid",
                "sweep",
                "--lights",
                "purple",
                "--plot",
                "x.png",
            ],
            "purple",
        ),
        (
            vec![
                "ellipsoid",
                "forward",
                "--aspect",
                "1",
                "--scene",
                "/nonexistent.toml",
            ],
            "/nonexistent.toml",
        ),
    ] {
        let out = glare(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(field), "{args:?}: {err}");
    }
}

#[test]
fn study_writes_figs_13_to_17_and_refuses_a_bad_file() {
    let dir = tempfile::tempdir().unwrap();
    let study = concat!(env!("CARGO_MANIFEST_DIR"), "/studies/ellipsoid.toml");
    let out = dir.path().join("out");
    let o = glare(&["ellipsoid", "study", study, "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for k in 13..=17 {
        let png = std::fs::read(out.join(format!("ellipsoid-fig{k}.png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }
    let v: Value =
        serde_json::from_slice(&std::fs::read(out.join("ellipsoid.json")).unwrap()).unwrap();
    assert_eq!(v["sweep"]["aspects"].as_array().unwrap().len(), 9);
    assert!(v["model"].as_str().unwrap().contains("Newton"));
    assert!(v["elapsed_s"].as_f64().unwrap() >= 0.0);
    // Unknown field, bad grid, missing scene: exit 2, the field named, nothing written.
    for (text, field) in [
        ("name = \"bad\"\nrotation = 3\n", "rotation"),
        (
            "name = \"bad\"\nrotations_deg = [0.0, 180.0, -1.0]\n",
            "rotations_deg",
        ),
        ("name = \"bad\"\nscene = \"missing.toml\"\n", "missing.toml"),
    ] {
        let file = dir.path().join("bad.toml");
        std::fs::write(&file, text).unwrap();
        let bad_out = dir.path().join("bad-out");
        let o = glare(&[
            "ellipsoid",
            "study",
            file.to_str().unwrap(),
            "--out",
            bad_out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{text}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(field), "{text}: {err}");
        assert!(!bad_out.join("bad-fig13.png").exists());
    }
}

#[test]
fn readme_examples_are_what_the_commands_print() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let mut checked = 0;
    let mut lines = readme.lines().peekable();
    while let Some(line) = lines.next() {
        let Some(cmd) = line.strip_prefix("$ glare ellipsoid ") else {
            continue;
        };
        let mut want = Vec::new();
        while let Some(next) = lines.peek() {
            if next.starts_with('$') || next.starts_with("```") {
                break;
            }
            want.push(lines.next().unwrap().to_string());
        }
        let mut args = vec!["ellipsoid"];
        args.extend(cmd.split_whitespace());
        let out = glare(&args);
        assert!(out.status.success(), "{cmd}");
        let got = String::from_utf8_lossy(&out.stdout);
        let got: Vec<&str> = got.lines().take(want.len()).collect();
        assert_eq!(got, want, "README: glare ellipsoid {cmd}");
        checked += 1;
    }
    assert_eq!(checked, 2);
}
