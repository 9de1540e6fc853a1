//! CLI of the geometrical-optics commands: `glare orders`, `glare rainbow` (JSON keys, values,
//! plots, exit status 2 on bad input).

mod common;
use common::{fails_with_2, glare, json_of};

// Water (IAPWS 20 °C, vacuum λ) in air at 632 nm as constant models.
const WATER: &[&str] = &[
    "--medium",
    "constant:1.3321256",
    "--surrounding",
    "constant:1.000271",
    "--wavelength",
    "632",
];

#[test]
fn orders_json_keys_and_values() {
    let mut args = vec!["orders", "--theta", "105", "--json"];
    args.extend_from_slice(WATER);
    let v = json_of(&args);
    for key in [
        "theta_deg",
        "m_relative",
        "glare_points",
        "model",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v["model"]
        .as_str()
        .unwrap()
        .contains("constant(n=1.3321256)"));
    let pts = v["glare_points"].as_array().unwrap();
    for g in pts {
        for key in [
            "p",
            "q",
            "w",
            "tau_deg",
            "tau_prime_deg",
            "k",
            "intensity_par",
            "intensity_perp",
            "relative_intensity",
            "visible",
            "divergent",
        ] {
            assert!(g.get(key).is_some(), "missing glare point key {key}");
        }
    }
    // Paper Fig. 9b: p = 0 and a visible p = 3 at w ≈ 0.73.
    let p3 = pts.iter().find(|g| g["p"] == 3).unwrap();
    assert!((p3["w"].as_f64().unwrap() - 0.73).abs() < 0.01);
    assert_eq!(p3["visible"], true);
    let p0 = pts.iter().find(|g| g["p"] == 0).unwrap();
    assert_eq!(p0["relative_intensity"].as_f64(), Some(1.0));
}

#[test]
fn orders_given_index_and_divergent_nulls() {
    let v = json_of(&["orders", "--theta", "180", "--index", "1.3317", "--json"]);
    assert!(v["model"]
        .as_str()
        .unwrap()
        .contains("given relative index"));
    for g in v["glare_points"].as_array().unwrap() {
        assert_eq!(g["divergent"], true);
        assert!(g["intensity_par"].is_null() && g["relative_intensity"].is_null());
        assert_eq!(g["visible"], true);
    }
    let v = json_of(&[
        "orders", "--theta", "40", "--index", "0.75", "--pmax", "50", "--json",
    ]);
    assert!(!v["glare_points"].as_array().unwrap().is_empty());
}

#[test]
fn orders_range_json_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["map.png", "map.svg"] {
        let path = dir.path().join(name);
        let path_s = path.to_str().unwrap();
        let mut args = vec![
            "orders",
            "--theta-range",
            "80:160:1",
            "--plot",
            path_s,
            "--json",
        ];
        args.extend_from_slice(WATER);
        let v = json_of(&args);
        assert!(v.get("theta_range").is_some() && v.get("model").is_some());
        let results = v["results"].as_array().unwrap();
        assert_eq!(results.len(), 81);
        assert!(results[0].get("glare_points").is_some());
        let bytes = std::fs::read(&path).unwrap();
        if name.ends_with("png") {
            assert_eq!(&bytes[1..4], b"PNG");
        } else {
            assert!(String::from_utf8_lossy(&bytes).contains("<svg"));
        }
        assert!(bytes.len() > 10_000);
    }
    // Default step 0.25°.
    let v = json_of(&[
        "orders",
        "--theta-range",
        "90:100",
        "--index",
        "1.33",
        "--json",
    ]);
    assert_eq!(v["results"].as_array().unwrap().len(), 41);
}

#[test]
fn rainbow_json() {
    let v = json_of(&[
        "rainbow",
        "--medium",
        "constant:1.3321256",
        "--surrounding",
        "vacuum",
        "--wavelength",
        "632",
        "--json",
    ]);
    for key in [
        "m_relative",
        "rainbows",
        "edge_ray_p1_deg",
        "optimal_azimuth_deg",
        "critical_angle_deg",
        "model",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let rb = v["rainbows"].as_array().unwrap();
    assert_eq!(rb.len(), 9, "p = 2..=10");
    // PHYSICS.md worked row, IAPWS / vacuum, 632 nm.
    let theta = |p: u64| {
        rb.iter().find(|r| r["p"] == p).unwrap()["theta_deg"]
            .as_f64()
            .unwrap()
    };
    assert!((theta(2) - 137.80).abs() < 0.01);
    assert!((theta(3) - 129.34).abs() < 0.01);
    assert!((v["edge_ray_p1_deg"].as_f64().unwrap() - 82.70).abs() < 0.01);
    assert!((v["optimal_azimuth_deg"].as_f64().unwrap() - 96.47).abs() < 0.01);
    assert!(v["critical_angle_deg"].is_null());
    // Bubble: no rainbows, a critical angle.
    let v = json_of(&["rainbow", "--index", "0.75", "--json"]);
    assert!(v["rainbows"].as_array().unwrap().is_empty());
    assert!(v["critical_angle_deg"].as_f64().unwrap() > 48.0);
    // Large m: no optimal azimuth (null), rainbows only for p > m.
    let v = json_of(&["rainbow", "--index", "4", "--pmax", "6", "--json"]);
    assert!(v["optimal_azimuth_deg"].is_null());
    assert_eq!(v["rainbows"].as_array().unwrap().len(), 2);
}

#[test]
fn tables_print() {
    let out = glare(&["orders", "--theta", "145", "--index", "1.3317"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("visible"));
    let out = glare(&["rainbow", "--index", "1.3317"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("edge ray"));
}

#[test]
fn bad_input_exits_2() {
    let e = fails_with_2(&["orders", "--theta", "105", "--index", "1"]);
    assert!(e.contains("index"));
    let e = fails_with_2(&[
        "orders",
        "--theta",
        "105",
        "--medium",
        "constant:1.5",
        "--surrounding",
        "constant:1.5",
        "--wavelength",
        "500",
    ]);
    assert!(e.contains("m_relative"));
    let e = fails_with_2(&["orders", "--theta", "190", "--index", "1.33"]);
    assert!(e.contains("190"));
    fails_with_2(&["orders", "--theta", "-5", "--index", "1.33"]);
    let e = fails_with_2(&[
        "orders", "--theta", "100", "--index", "1.33", "--pmax", "999",
    ]);
    assert!(e.contains("pmax"));
    let e = fails_with_2(&[
        "orders",
        "--theta",
        "100",
        "--index",
        "1.33",
        "--threshold",
        "0",
    ]);
    assert!(e.contains("threshold"));
    fails_with_2(&[
        "orders",
        "--theta",
        "100",
        "--index",
        "1.33",
        "--threshold",
        "-1",
    ]);
    fails_with_2(&["orders", "--index", "1.33"]);
    fails_with_2(&["orders", "--theta", "100"]);
    fails_with_2(&["orders", "--theta-range", "170:200", "--index", "1.33"]);
    fails_with_2(&["orders", "--theta-range", "100:90", "--index", "1.33"]);
    fails_with_2(&["orders", "--theta-range", "abc", "--index", "1.33"]);
    fails_with_2(&[
        "orders",
        "--theta-range",
        "90:100",
        "--index",
        "1.33",
        "--plot",
        "map.jpg",
    ]);
    fails_with_2(&[
        "orders", "--theta", "100", "--index", "1.33", "--plot", "map.png",
    ]);
    fails_with_2(&[
        "orders",
        "--theta",
        "100",
        "--wavelength",
        "-632",
        "--medium",
        "vacuum",
    ]);
    fails_with_2(&["rainbow", "--index", "1"]);
    fails_with_2(&["rainbow", "--index", "-1.33"]);
    fails_with_2(&["rainbow", "--index", "1.33", "--pmax", "500"]);
}
