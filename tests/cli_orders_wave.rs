//! `glare orders --wave` on the command line: JSON keys, table, errors. The physics of the
//! comparison is tested as library calls in `orders_wave.rs`.

mod common;
use common::glare;
use serde_json::Value;

fn wave_json(theta: &str) -> Value {
    let o = glare(&[
        "orders",
        "--theta",
        theta,
        "--wavelength",
        "632",
        "--pmax",
        "7",
        "--wave",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn keeps_the_go_keys_and_adds_wave() {
    let plain = glare(&[
        "orders",
        "--theta",
        "135",
        "--wavelength",
        "632",
        "--pmax",
        "7",
        "--json",
    ]);
    let plain: Value = serde_json::from_slice(&plain.stdout).unwrap();
    let v = wave_json("135");
    for key in plain.as_object().unwrap().keys() {
        assert!(v.get(key).is_some(), "--wave dropped {key}");
    }
    assert_eq!(v["glare_points"], plain["glare_points"]);
    let wave = &v["wave"];
    for key in [
        "orders",
        "visible_orders",
        "peaks",
        "differences",
        "x",
        "half_aperture_deg",
        "window_deg",
        "quadrature_points",
        "error_estimate",
        "model",
        "elapsed_s",
    ] {
        assert!(wave.get(key).is_some(), "wave missing {key}");
    }
    assert_eq!(wave["half_aperture_deg"], 3.6);
    assert_eq!(wave["diameter_mm"], 2.0);
    // ranks 1…8, by decreasing image peak
    let orders = wave["orders"].as_array().unwrap();
    assert_eq!(orders.len(), 8);
    for (i, o) in orders.iter().enumerate() {
        assert_eq!(o["rank"], i as u64 + 1);
        if i > 0 {
            assert!(o["peak_intensity"].as_f64() <= orders[i - 1]["peak_intensity"].as_f64());
        }
    }
}

#[test]
fn table_and_errors() {
    let o = glare(&[
        "orders",
        "--theta",
        "145",
        "--wavelength",
        "632",
        "--pmax",
        "3",
        "--wave",
    ]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("wave optics") && text.contains("rank"));
    let bad: [&[&str]; 4] = [
        &["orders", "--theta", "135", "--index", "1.33", "--wave"],
        &[
            "orders",
            "--theta-range",
            "90:100",
            "--wavelength",
            "632",
            "--wave",
        ],
        &[
            "orders",
            "--theta",
            "135",
            "--wavelength",
            "632",
            "--wave",
            "--half-aperture-deg",
            "0",
        ],
        &[
            "orders",
            "--theta",
            "135",
            "--wavelength",
            "632",
            "--wave",
            "--pmax",
            "60",
        ],
    ];
    let fields = ["wavelength", "theta-range", "half_aperture_deg", "pmax"];
    for (args, field) in bad.iter().zip(fields) {
        let o = glare(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(field), "{args:?}: {err}");
    }
}
