//! `glare index` end to end: JSON keys and values, exit status 2 with one stderr line on bad input.

mod common;
use common::{glare, json_of};
use std::io::Write;

/// Exit status 2 and exactly one non-empty stderr line, which is returned.
fn fails(args: &[&str]) -> String {
    let out = glare(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?}: stdout not empty");
    lines[0].to_string()
}

#[test]
fn index_json_default_water_in_air() {
    let v = json_of(&[
        "index",
        "--wavelength",
        "632",
        "--temperature",
        "20",
        "--json",
    ]);
    for key in [
        "wavelength_nm",
        "n",
        "k",
        "n_surrounding",
        "m_relative",
        "model",
        "citation",
        "wavelength_convention",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert_eq!(v["wavelength_nm"], 632.0);
    assert_eq!(v["wavelength_convention"], "vacuum");
    let n = v["n"].as_f64().unwrap();
    // IAPWS R9-97 at 20 °C, 632 nm (eq. 7 with ρ = 998.2067): 1.332128.
    assert!((n - 1.332128).abs() < 2e-6, "{n}");
    assert_eq!(v["k"], 0.0);
    let n_air = v["n_surrounding"].as_f64().unwrap();
    // NIST Ciddor calculator: 1.0002718 at 633 nm (dispersion adds ~1e-8 at 632 nm).
    assert!((n_air - 1.0002718).abs() < 3e-8, "{n_air}");
    let m = v["m_relative"].as_array().unwrap();
    assert!((m[0].as_f64().unwrap() - n / n_air).abs() < 1e-12);
    assert_eq!(m[1], 0.0);
    let model = v["model"].as_str().unwrap();
    assert!(
        model.contains("water-iapws") && model.contains("air-ciddor"),
        "{model}"
    );
    assert!(v["citation"].as_str().unwrap().contains("R9-97"));
    assert!(v["elapsed_s"].as_f64().unwrap() >= 0.0);
}

#[test]
fn index_bubble_and_absorbing_models() {
    let v = json_of(&[
        "index",
        "--wavelength",
        "521",
        "--medium",
        "air",
        "--surrounding",
        "water-iapws",
        "--json",
    ]);
    let m = v["m_relative"][0].as_f64().unwrap();
    assert!(m < 1.0 && m > 0.74, "{m}");
    let v = json_of(&[
        "index",
        "--wavelength",
        "632",
        "--medium",
        "water-hale-querry",
        "--surrounding",
        "vacuum",
        "--json",
    ]);
    assert!((v["n"].as_f64().unwrap() - 1.33172).abs() < 1e-12);
    assert!(v["k"].as_f64().unwrap() > 1e-8);
    assert_eq!(v["n_surrounding"], 1.0);
    let v = json_of(&[
        "index",
        "--wavelength",
        "632",
        "--medium",
        "constant:1.5+0.1i",
        "--json",
    ]);
    assert_eq!(
        v["m_relative"][1].as_f64().unwrap(),
        0.1 / v["n_surrounding"].as_f64().unwrap()
    );
}

#[test]
fn index_table_and_list() {
    let out = glare(&["index", "--wavelength", "455"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("1.3392") && text.contains("air-ciddor"),
        "{text}"
    );
    let out = glare(&["index", "--list"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for name in [
        "water-iapws",
        "water-hale-querry",
        "water-daimon",
        "air-edlen",
        "csv:PATH",
    ] {
        assert!(text.contains(name), "{text}");
    }
    let v = json_of(&["index", "--list", "--json"]);
    assert!(v["models"].as_array().unwrap().len() >= 10);
    assert!(v.get("model").is_some() && v.get("elapsed_s").is_some());
}

#[test]
fn index_bad_input_exits_2() {
    let line = fails(&["index", "--wavelength", "-632", "--json"]);
    assert!(
        line.contains("wavelength") && line.contains("-632"),
        "{line}"
    );
    let line = fails(&["index", "--wavelength", "0"]);
    assert!(
        line.contains("wavelength") && line.contains("> 0"),
        "{line}"
    );
    let line = fails(&["index", "--wavelength", "1500", "--json"]);
    assert!(
        line.contains("water-iapws") && line.contains("1500") && line.contains("1100"),
        "{line}"
    );
    let line = fails(&["index", "--wavelength", "250", "--medium", "vacuum"]);
    assert!(
        line.contains("air-ciddor") && line.contains("250"),
        "{line}"
    );
    let line = fails(&["index", "--wavelength", "632", "--temperature", "150"]);
    assert!(
        line.contains("temperature") && line.contains("150") && line.contains("100"),
        "{line}"
    );
    let line = fails(&[
        "index",
        "--wavelength",
        "632",
        "--temperature",
        "-50",
        "--medium",
        "vacuum",
    ]);
    assert!(
        line.contains("air-ciddor") && line.contains("-50"),
        "{line}"
    );
    let line = fails(&[
        "index",
        "--wavelength",
        "632",
        "--medium",
        "water-daimon",
        "--temperature",
        "22",
    ]);
    assert!(
        line.contains("water-daimon") && line.contains("21.5"),
        "{line}"
    );
    let line = fails(&["index", "--wavelength", "632", "--medium", "glycerol"]);
    assert!(
        line.contains("glycerol") && line.contains("water-iapws"),
        "{line}"
    );
    let line = fails(&["index", "--wavelength", "nan"]);
    assert!(line.contains("wavelength"), "{line}");
}

#[test]
fn index_malformed_csv_names_its_line() {
    let mut f = tempfile::Builder::new().suffix(".csv").tempfile().unwrap();
    f.write_all(b"wavelength_nm,n,k\n400,1.50,0\n500,1.49,0\n600,1.4x8,0\n")
        .unwrap();
    let medium = format!("csv:{}", f.path().display());
    let line = fails(&[
        "index",
        "--wavelength",
        "450",
        "--medium",
        &medium,
        "--json",
    ]);
    assert!(line.contains("line 4") && line.contains("1.4x8"), "{line}");
    // The same table, well formed, interpolates.
    let mut g = tempfile::Builder::new().suffix(".csv").tempfile().unwrap();
    g.write_all(b"# oil\n400,1.50,0\n500,1.49,1e-6\n").unwrap();
    let medium = format!("csv:{}", g.path().display());
    let v = json_of(&[
        "index",
        "--wavelength",
        "450",
        "--medium",
        &medium,
        "--json",
    ]);
    assert!((v["n"].as_f64().unwrap() - 1.495).abs() < 1e-12);
    assert!((v["k"].as_f64().unwrap() - 5e-7).abs() < 1e-18);
    let line = fails(&["index", "--wavelength", "650", "--medium", &medium]);
    assert!(
        line.contains("650") && line.contains("[400, 500]"),
        "{line}"
    );
}
