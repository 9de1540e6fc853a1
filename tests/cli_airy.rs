//! CLI of Airy theory and the model hierarchy: `glare rainbow --airy`, `glare orders --model`,
//! `glare convergence models` (JSON keys of the contract, values against the library,
//! exit status 2 on bad input).

mod common;
use common::{glare, json_of};
use serde_json::Value;

fn fails_with_2(args: &[&str], needle: &str) {
    let out = glare(args);
    assert_eq!(out.status.code(), Some(2), "glare {args:?} should exit 2");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(needle), "glare {args:?}: {err}");
}

#[test]
fn rainbow_airy_json_has_the_per_order_keys() {
    let v = json_of(&[
        "rainbow",
        "--airy",
        "--diameter-mm",
        "2",
        "--wavelength",
        "632",
        "--json",
    ]);
    let x = v["airy"]["x"].as_f64().unwrap();
    assert!((x - 9944.0).abs() < 2.0, "x = {x}");
    assert!(v["airy"]["model"].as_str().unwrap().contains("Airy"));
    let bows = v["rainbows"].as_array().unwrap();
    let p2 = bows.iter().find(|b| b["p"] == 2).unwrap();
    for key in [
        "airy_peak_deg",
        "airy_shift_deg",
        "supernumeraries_deg",
        "airy_peak_intensity_par",
        "airy_peak_intensity_perp",
        "airy_peak_error_par",
        "airy_peak_error_perp",
    ] {
        assert!(!p2[key].is_null(), "missing {key}: {p2}");
    }
    // The developers' measured p = 2 Airy offset: +0.214° at x = 1e4 (∝ x^{−2/3}: 0.2149 here).
    let shift = p2["airy_shift_deg"].as_f64().unwrap();
    assert!((shift - 0.2149).abs() < 2e-3, "shift {shift}");
    let peak = p2["airy_peak_deg"].as_f64().unwrap();
    let theta = p2["theta_deg"].as_f64().unwrap();
    assert!((peak - theta - shift).abs() < 1e-12);
    // Supernumeraries on the bright (larger θ) side of the p = 2 bow, increasing.
    let sn: Vec<f64> = p2["supernumeraries_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    assert_eq!(sn.len(), 3);
    assert!(sn[0] > peak && sn.windows(2).all(|w| w[1] > w[0]), "{sn:?}");
    // Same numbers as the library.
    let m = v["m_relative"].as_f64().unwrap();
    let lib = glare::airy::airy_bows(m, x, 10, 3).unwrap();
    assert_eq!(lib.bows[0].airy_peak_deg, peak);
    // Without --airy the keys are absent.
    let plain = json_of(&["rainbow", "--wavelength", "632", "--json"]);
    assert!(plain["rainbows"][0]["airy_peak_deg"].is_null() && plain["airy"].is_null());
}

#[test]
fn rainbow_airy_bad_input() {
    fails_with_2(
        &["rainbow", "--airy", "--wavelength", "632"],
        "--diameter-mm",
    );
    fails_with_2(&["rainbow", "--airy", "--index", "1.33", "--x", "5"], "x");
    fails_with_2(
        &[
            "rainbow",
            "--airy",
            "--x",
            "1e4",
            "--index",
            "1.33",
            "--supernumeraries",
            "99",
        ],
        "supernumeraries",
    );
    // A bubble has no bow: a table that says so, no failure.
    let v = json_of(&[
        "rainbow", "--airy", "--x", "1e4", "--index", "0.75", "--json",
    ]);
    assert!(v["rainbows"].as_array().unwrap().is_empty());
}

#[test]
fn orders_model_answers_near_a_rainbow() {
    let peak = json_of(&[
        "rainbow",
        "--airy",
        "--diameter-mm",
        "2",
        "--wavelength",
        "632",
        "--json",
    ])["rainbows"][0]["airy_peak_deg"]
        .as_f64()
        .unwrap()
        .to_string();
    let run = |model: &str| {
        json_of(&[
            "orders",
            "--model",
            model,
            "--theta",
            &peak,
            "--wavelength",
            "632",
            "--diameter-mm",
            "2",
            "--pmax",
            "4",
            "--json",
        ])
    };
    let p2 = |v: &Value| {
        v["orders"]
            .as_array()
            .unwrap()
            .iter()
            .find(|o| o["p"] == 2)
            .unwrap()
            .clone()
    };
    let airy = run("airy");
    let debye = run("debye");
    let go = run("go");
    assert_eq!(p2(&airy)["model"], "airy");
    assert_eq!(p2(&debye)["model"], "debye_order");
    assert_eq!(p2(&go)["model"], "go");
    let perp = |v: &Value| p2(v)["intensity_perp"].as_f64().unwrap();
    // Airy ⊥ within 2 % of Debye at its peak; GO off by more (it diverges at the bow nearby).
    assert!((perp(&airy) / perp(&debye) - 1.0).abs() < 2e-2);
    assert!((perp(&go) / perp(&debye) - 1.0).abs() > (perp(&airy) / perp(&debye) - 1.0).abs());
    // auto shows the choice with every model's estimate.
    let auto = json_of(&[
        "orders",
        "--model",
        "auto",
        "--tolerance",
        "0.3",
        "--theta",
        &peak,
        "--wavelength",
        "632",
        "--json",
    ]);
    let c = &p2(&auto)["choice"];
    assert_eq!(c["chosen"], "airy");
    assert_eq!(c["estimates"].as_array().unwrap().len(), 4);
    assert!(auto["model"]
        .as_str()
        .unwrap()
        .contains("hierarchy::choose"));
    let table = glare(&[
        "orders",
        "--model",
        "auto",
        "--theta",
        "100",
        "--wavelength",
        "632",
    ]);
    assert!(table.status.success() && String::from_utf8_lossy(&table.stdout).contains("model"));
}

#[test]
fn orders_model_bad_input() {
    fails_with_2(
        &[
            "orders",
            "--model",
            "mie",
            "--theta",
            "137",
            "--wavelength",
            "632",
        ],
        "model",
    );
    fails_with_2(
        &[
            "orders",
            "--model",
            "nonsense",
            "--theta",
            "137",
            "--wavelength",
            "632",
        ],
        "model",
    );
    fails_with_2(
        &[
            "orders", "--model", "airy", "--theta", "137", "--index", "1.33",
        ],
        "wavelength",
    );
    fails_with_2(
        &[
            "orders",
            "--model",
            "airy",
            "--theta-range",
            "130:140",
            "--wavelength",
            "632",
        ],
        "theta",
    );
    fails_with_2(
        &[
            "orders",
            "--model",
            "auto",
            "--tolerance",
            "0",
            "--theta",
            "137",
            "--wavelength",
            "632",
        ],
        "tolerance",
    );
    fails_with_2(
        &[
            "orders",
            "--model",
            "go",
            "--theta",
            "200",
            "--wavelength",
            "632",
        ],
        "theta",
    );
}

#[test]
fn convergence_models_writes_plot_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("models.png");
    let v = json_of(&[
        "convergence",
        "models",
        "--x",
        "1e3,3e3",
        "--orders",
        "2,3",
        "--points",
        "80",
        "--plot",
        plot.to_str().unwrap(),
        "--json",
    ]);
    assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
    let cases = v["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 4);
    for c in cases {
        let names: Vec<&str> = c["models"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["model"].as_str().unwrap())
            .collect();
        assert_eq!(names, ["go", "airy", "airy_corrected", "debye", "mie"]);
    }
    assert!(v["cpu"].as_str().is_some() && v["model"].as_str().is_some());
    fails_with_2(&["convergence", "models", "--orders", "1"], "p");
    fails_with_2(&["convergence", "models", "--z-window", "3:-4"], "z_window");
    fails_with_2(&["convergence", "models", "--x", "abc"], "x");
}
