//! The `glare mie` and `glare bench mie` commands, run as a user would (the convergence study
//! is tested as library calls in tests/convergence.rs).

mod common;
use serde_json::Value;

/// Exit status, stdout and stderr of `glare args`.
fn glare(args: &[&str]) -> (i32, String, String) {
    let out = common::glare(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn mie_json_has_the_issue_keys_and_agrees_with_the_library() {
    let (code, stdout, stderr) = glare(&[
        "mie",
        "--x",
        "1000",
        "--m",
        "1.3317+1e-8i",
        "--angles",
        "0,90:150:0.5,180",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).expect("one JSON object");
    for key in [
        "x",
        "m",
        "terms",
        "qext",
        "qsca",
        "qabs",
        "qback",
        "qpr",
        "g",
        "angles_deg",
        "s1",
        "s2",
        "error_estimate",
        "model",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["angles_deg"].as_array().unwrap().len(), 123);
    assert_eq!(v["s1"].as_array().unwrap().len(), 123);
    let m = num_complex::Complex64::new(1.3317, 1e-8);
    let c = glare::mie::coefficients(1000.0, m, glare::mie::TermRule::default()).unwrap();
    let e = glare::mie::efficiencies(&c);
    assert_eq!(v["terms"].as_u64().unwrap() as usize, c.terms());
    assert!((v["qext"].as_f64().unwrap() - e.qext).abs() < 1e-15);
    // S1(0) = S2(0) in the printed numbers too.
    assert_eq!(v["s1"][0], v["s2"][0]);
}

#[test]
fn mie_from_diameter_and_wavelength() {
    let (code, stdout, stderr) = glare(&[
        "mie",
        "--diameter-mm",
        "0.01",
        "--wavelength",
        "632",
        "--medium",
        "constant:1.3317",
        "--surrounding",
        "vacuum",
        "--angles",
        "90",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    let x = std::f64::consts::PI * 0.01e-3 / 632e-9;
    assert!((v["x"].as_f64().unwrap() - x).abs() < 1e-9 * x);
    assert!((v["m"][0].as_f64().unwrap() - 1.3317).abs() < 1e-15);
}

#[test]
fn mie_csv_plot_and_table() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("s.csv");
    let png = dir.path().join("s.png");
    let (code, stdout, stderr) = glare(&[
        "mie",
        "--x",
        "50",
        "--m",
        "1.33",
        "--angles",
        "0:180:0.5",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("Q_ext") && stdout.contains("every"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 361);
    assert!(text.starts_with("theta_deg,s1_re,s1_im,s2_re,s2_im,s11,s12,s33,s34,phase_function"));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
}

#[test]
fn mie_bad_input_exits_2_with_one_line() {
    for args in [
        vec!["mie", "--x", "-1", "--m", "1.33"],
        vec!["mie", "--x", "10", "--m", "1.33-0.1i"],
        vec!["mie", "--x", "10", "--m", "nan"],
        vec!["mie", "--x", "10", "--m", "1.33", "--angles", "190"],
        vec!["mie", "--x", "10", "--m", "1.33", "--angles", ""],
        vec!["mie", "--x", "10"],
        vec!["mie", "--x", "10", "--m", "1.33", "--plot", "out.gif"],
        vec!["convergence", "mie", "--x", "0", "--m", "1.33"],
    ] {
        let (code, stdout, stderr) = glare(&args);
        assert_eq!(code, 2, "{args:?}: {stdout} {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with("error:"), "{stderr}");
    }
}

#[test]
fn bench_mie_json_keys() {
    let (code, stdout, stderr) = glare(&[
        "bench",
        "mie",
        "--json",
        "--repeat",
        "1",
        "--peak-seconds",
        "0.05",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    for key in [
        "angles20000_s",
        "sizes1000_s",
        "terms",
        "gflops",
        "model",
        "elapsed_s",
        "efficiency",
        "cpu",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v["gflops"].as_f64().unwrap() > 0.0);
    // No peer was measured in this run, so no peer time or ratio is printed.
    assert!(v["peers"].is_null(), "{}", v["peers"]);
    assert_eq!(v["ratios"].as_array().unwrap().len(), 0);
    assert!(!stdout.contains("miepython_jit_s"), "{stdout}");
}

#[test]
fn bench_mie_peer_ratios_only_from_times_given() {
    let (code, stdout, stderr) = glare(&[
        "bench",
        "mie",
        "--workload",
        "sizes",
        "--repeat",
        "1",
        "--miepython-sizes-s",
        "0.5",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("miepython-JIT (0.500 s)"), "{stdout}");
    assert!(stdout.contains("from command line"), "{stdout}");
    let (code, _, stderr) = glare(&["bench", "mie", "--miepython-angles-s", "-2"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("miepython-angles-s"), "{stderr}");
    // A peers file from another CPU is refused, naming what it says.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("peers.json");
    std::fs::write(
        &path,
        r#"{"machine": {"cpu_model": "Elsewhere CPU 9000"}, "miepython": {"angles20000_s": 3.8}}"#,
    )
    .unwrap();
    let (code, _, stderr) = glare(&["bench", "mie", "--peers", path.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("Elsewhere CPU 9000"), "{stderr}");
}

#[test]
fn bench_mie_follows_glare_simd() {
    let run = |simd: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_glare"))
            .args([
                "bench",
                "mie",
                "--workload",
                "sizes",
                "--repeat",
                "1",
                "--json",
            ])
            .env("GLARE_SIMD", simd)
            .output()
            .unwrap()
    };
    let out = run("portable");
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["model"]["kernel"], "portable");
    let out = run("sse9");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("GLARE_SIMD") && err.contains("sse9"), "{err}");
}
