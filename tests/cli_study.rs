//! `glare study`: files written, JSON keys, errors naming the field (exit 2).

mod common;
use common::glare;
use serde_json::Value;

const SMALL: &str = "name = \"small\"\nwavelength_nm = 632.0\ndiameter_mm = 0.2\n\
orders = [0, 3]\nattribution_orders = [0, 2, 3]\n[w]\nstart = -1.1\nstop = 1.1\nstep = 0.005\n\
[[panel]]\ntheta0_deg = 115.0\n[[panel]]\ntheta0_deg = 145.0\nlabel = \"right\"\norders = [0, 2]\n";

#[test]
fn writes_png_and_json_summary() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("small.toml");
    std::fs::write(&file, SMALL).unwrap();
    let out = dir.path().join("plots");
    let o = glare(&[
        "study",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "model",
        "elapsed_s",
        "quadrature_points",
        "panels",
        "x",
        "m_relative",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let panels = v["panels"].as_array().unwrap();
    assert_eq!(panels.len(), 2);
    assert_eq!(panels[1]["label"], "right");
    assert_eq!(panels[1]["shown_orders"], serde_json::json!([0, 2]));
    for p in panels {
        for key in [
            "theta0_deg",
            "peaks",
            "orders",
            "quadrature_points",
            "error_estimate",
            "elapsed_s",
        ] {
            assert!(p.get(key).is_some(), "panel missing {key}");
        }
        let orders = p["orders"].as_array().unwrap();
        let p0 = orders.iter().find(|o| o["p"] == 0).unwrap();
        // p = 0 at w = cos(θ0/2), inside its GO sweep
        let theta: f64 = p["theta0_deg"].as_f64().unwrap();
        let w0 = (theta.to_radians() / 2.0).cos();
        let r = &p0["go"]["sweep_ranges"][0];
        assert!(r[0].as_f64().unwrap() < w0 && w0 < r[1].as_f64().unwrap());
        assert!((p0["peak_w"].as_f64().unwrap() - w0).abs() < 0.06);
        for pk in p["peaks"].as_array().unwrap() {
            assert!(pk["w"].is_f64() && pk["intensity"].is_f64() && pk.get("p").is_some());
        }
    }
    let png = std::fs::read(out.join("small.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let saved: Value =
        serde_json::from_slice(&std::fs::read(out.join("small.json")).unwrap()).unwrap();
    assert_eq!(saved["panels"], v["panels"]);
    // the table form runs too
    let o = glare(&[
        "study",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("θ0 = 145°"));
}

#[test]
fn bad_files_exit_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (SMALL.replace("115.0", "-5.0"), "panel[0].theta0_deg"),
        (format!("lens = 3\n{SMALL}"), "lens"),
        (SMALL.replace("632.0", "0.0"), "wavelength_nm"),
        (
            format!("half_aperture_deg = 95.0\n{SMALL}"),
            "half_aperture_deg",
        ),
    ];
    for (i, (text, field)) in cases.iter().enumerate() {
        let file = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&file, text).unwrap();
        let o = glare(&[
            "study",
            file.to_str().unwrap(),
            "--out",
            dir.path().to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "case {i}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(field), "case {i}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    let o = glare(&["study", "/nonexistent/study.toml"]);
    assert_eq!(o.status.code(), Some(2));
}
