//! Shared by the integration tests: running the `glare` binary (the CLI tests), and loading the
//! committed reference data (references/mie/*.json, Bohren & Huffman conventions).
#![allow(dead_code)]

use num_complex::Complex64;
use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `glare` binary with `args`.
pub fn glare(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glare"))
        .args(args)
        .output()
        .expect("run glare")
}

/// stdout of a run that must succeed, as one JSON object.
pub fn json_of(args: &[&str]) -> Value {
    let out = glare(args);
    assert!(
        out.status.success(),
        "glare {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

/// stderr of a run that must fail with exit status 2 and say why.
pub fn fails_with_2(args: &[&str]) -> String {
    let out = glare(args);
    assert_eq!(out.status.code(), Some(2), "glare {args:?} should exit 2");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!err.trim().is_empty(), "glare {args:?}: empty stderr");
    err
}

pub struct RefCase {
    pub id: String,
    pub x: f64,
    pub m: Complex64,
    pub terms: usize,
    pub qext: f64,
    pub qsca: f64,
    pub qabs: f64,
    pub qback: f64,
    pub g: f64,
    pub angles_deg: Vec<f64>,
    pub s1: Vec<Complex64>,
    pub s2: Vec<Complex64>,
    pub an_first: Vec<Complex64>,
    pub bn_first: Vec<Complex64>,
}

fn num(v: &Value) -> f64 {
    match v {
        Value::Number(n) => n.as_f64().unwrap(),
        Value::String(s) => s.parse().unwrap(),
        other => panic!("not a number: {other}"),
    }
}

fn complex(v: &Value) -> Complex64 {
    let a = v.as_array().expect("[re, im]");
    Complex64::new(num(&a[0]), num(&a[1]))
}

fn complex_list(v: Option<&Value>) -> Vec<Complex64> {
    v.and_then(Value::as_array)
        .map(|a| a.iter().map(complex).collect())
        .unwrap_or_default()
}

/// Cases of references/mie/NAME.json; None if the file is not there.
pub fn load(name: &str) -> Option<Vec<RefCase>> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("references/mie")
        .join(format!("{name}.json"));
    let text = std::fs::read_to_string(&path).ok()?;
    let root: Value = serde_json::from_str(&text).expect("reference JSON");
    let cases = root["cases"].as_array().expect("cases");
    Some(
        cases
            .iter()
            .map(|c| RefCase {
                id: c["id"].as_str().unwrap_or("?").to_string(),
                x: num(&c["x"]),
                m: complex(&c["m"]),
                terms: num(&c["terms"]) as usize,
                qext: num(&c["qext"]),
                qsca: num(&c["qsca"]),
                qabs: num(&c["qabs"]),
                qback: num(&c["qback"]),
                g: num(&c["g"]),
                angles_deg: c["angles_deg"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(num)
                    .collect(),
                s1: complex_list(c.get("s1")),
                s2: complex_list(c.get("s2")),
                an_first: complex_list(c.get("an_first")),
                bn_first: complex_list(c.get("bn_first")),
            })
            .collect(),
    )
}

/// max over angles |S − S_ref| / max |S_ref| for both S1 and S2.
pub fn amplitude_error(s: &[Complex64], s_ref: &[Complex64]) -> f64 {
    let peak = s_ref.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let worst = s
        .iter()
        .zip(s_ref)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    if peak > 0.0 {
        worst / peak
    } else {
        worst
    }
}

/// Worst pointwise relative error |S − S_ref| / |S_ref| over angles.
pub fn pointwise_error(s: &[Complex64], s_ref: &[Complex64]) -> f64 {
    s.iter()
        .zip(s_ref)
        .map(|(a, b)| (a - b).norm() / b.norm().max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max)
}

/// |q − q_ref| / |q_ref| (absolute when q_ref = 0).
pub fn rel(q: f64, q_ref: f64) -> f64 {
    if q_ref == 0.0 {
        q.abs()
    } else {
        (q - q_ref).abs() / q_ref.abs()
    }
}
