//! `glare recommend` and the placement section of `glare run`: the JSON contract, the plots, the
//! words, and bad scenes that name the field.

use std::process::Command;

fn glare() -> Command {
    Command::new(env!("CARGO_BIN_EXE_glare"))
}

#[test]
fn recommend_json_contract_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let (plot, uv) = (dir.path().join("elev.png"), dir.path().join("uv.svg"));
    let out = glare()
        .args(["recommend", "--json", "--plot"])
        .arg(&plot)
        .arg("--plot-uv")
        .arg(&uv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let lights = v["lights"].as_array().unwrap();
    assert_eq!(lights.len(), 2);
    for l in lights {
        for key in [
            "name",
            "scattering_angle_deg",
            "elevation_min_deg",
            "elevation_deg",
            "azimuth_deg",
            "separation_radii",
            "tolerance",
        ] {
            assert!(!l[key].is_null(), "{key} missing");
        }
        let phi_min = l["elevation_min_deg"].as_f64().unwrap();
        let phi = l["elevation_deg"].as_f64().unwrap();
        assert!((37.0..38.0).contains(&phi_min) && phi > phi_min && phi < 41.0);
        assert!(l["tolerance"]["sensitivity"][0]["duv_dazimuth_per_deg"].is_array());
        assert!(l["separation_px"].as_f64().unwrap() > 90.0);
    }
    assert_eq!(v["paper_rule_elevation_deg"], 24.0);
    assert!(v["model"].as_str().unwrap().contains("water-iapws"));
    assert!(v["elapsed_s"].as_f64().unwrap() >= 0.0);
    assert_eq!(&std::fs::read(&plot).unwrap()[1..4], b"PNG");
    let svg = std::fs::read_to_string(&uv).unwrap();
    assert!(svg.contains("contact line") && svg.contains("red p = 0"));

    let md = glare().arg("recommend").output().unwrap();
    assert!(md.status.success());
    let text = String::from_utf8(md.stdout).unwrap();
    assert!(
        text.contains("90° − γ_r = 24°") && text.contains("Φ_min"),
        "{text}"
    );
}

#[test]
fn recommend_bad_scenes_name_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let template = String::from_utf8(
        glare()
            .args(["run", "--print-scene"])
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    assert!(template.contains("receding_contact_angle_deg = 66.0"));
    for (from, to, field) in [
        (
            "receding_contact_angle_deg = 66.0",
            "receding_contact_angle_deg = 81.0",
            "droplet.receding_contact_angle_deg",
        ),
        (
            "contact_angle_deg = 80.0",
            "contact_angle_deg = 190.0",
            "droplet.contact_angle_deg",
        ),
        (
            "elevation_deg = 45.0",
            "elevation_deg = 95.0",
            "lights[0].elevation_deg",
        ),
        ("side = \"left\"", "side = \"behind\"", "behind"),
    ] {
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, template.replacen(from, to, 1)).unwrap();
        let out = glare().arg("recommend").arg(&path).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{to}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains(field), "{to}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    let out = glare()
        .args(["recommend", "--tolerance", "-1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("alignment_tolerance_deg"));
}

#[test]
fn run_report_has_the_placement_section_and_the_camera_view() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let run = glare().args(["run", "--out"]).arg(&out).output().unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("## Placement of the lights in (θ, Φ)"));
    assert!(md.contains("![camera_view.png](camera_view.png)"));
    assert!(md.contains("![placement_elevation.png](placement_elevation.png)"));
    assert!(md.contains("the rule underestimates the elevation"));
    for f in ["camera_view.png", "placement_elevation.png"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 5000, "{f}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let red = &json["placement"]["lights"][0];
    assert_eq!(red["name"], "red");
    assert!(red["elevation_deg"].as_f64().unwrap() > 37.0);
    // The light as set: θ = 95°, Φ = 45° → Θ = 93.53°, its glare points on the image plane.
    let light = &json["lights"][0];
    assert!((light["scattering_angle_deg"].as_f64().unwrap() - 93.53).abs() < 0.01);
    let p0 = &light["image_plane"]["glare_points"][0];
    assert_eq!(p0["p"], 0);
    assert_eq!(p0["status"], "on_drop");
    assert!(p0["uv"][0].as_f64().unwrap() > 0.0 && p0["uv"][1].as_f64().unwrap() > 0.4);
}
