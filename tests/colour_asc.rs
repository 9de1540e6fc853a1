//! Camera curves and the transfer matrix (ASC, paper Eqs. 11–13): closed-form integrals, the
//! independent Python reference, normalisation, inverse and pseudo-inverse, conditioning and the
//! overlap diagnostics, the matrix file, and bad input.

mod colour_common;

use colour_common::{asc_matrix, spectra_dir};
use glare::spectrum::{
    transmittance_from_csv_str, CameraResponse, CorrectionMethod, SpectralCurve, TransferMatrix,
};
use glare::GlareError;
use serde_json::{json, Value};

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

#[test]
fn camera_table_any_number_of_channels_named_by_the_header() {
    let text = "# a 4-channel camera\nwavelength_nm;Red;Green;Blue;NIR\n400;0;0.1;0.9;0\n500;0.1;0.8;0.2;0\n600;0.9;0.1;0;0.05\n700;0.2;0;0;0.6\n";
    let cam = CameraResponse::from_csv_str(text, "cam4").unwrap();
    assert_eq!(cam.channels(), &names(&["Red", "Green", "Blue", "NIR"]));
    assert_eq!(cam.len(), 4);
    assert!((cam.curve(3).value_at(650.0) - 0.325).abs() < 1e-12);
    let shipped = CameraResponse::from_csv_file(&spectra_dir().join("camera_rgb.csv")).unwrap();
    assert_eq!(shipped.channels(), &names(&["R", "G", "B"]));
    // the header states how it was made
    let head = std::fs::read_to_string(spectra_dir().join("camera_rgb.csv")).unwrap();
    assert!(head.lines().next().unwrap().contains("PARAMETRIC STAND-IN"));
}

fn err_text(e: GlareError) -> String {
    e.to_string()
}

#[test]
fn camera_and_lens_bad_input_names_line_and_value() {
    let bad = [
        ("400,0.1,0.2,0.3\n500,0.1,0.2,0.3\n", "header"),
        (
            "wavelength_nm,R,G,B\n400,0.1,-0.2,0.3\n500,0.1,0.2,0.3\n",
            "G = -0.2",
        ),
        (
            "wavelength_nm,R,G,B\n500,0.1,0.2,0.3\n400,0.1,0.2,0.3\n",
            "must increase strictly",
        ),
        (
            "wavelength_nm,R,G,B\n-5,0.1,0.2,0.3\n400,0.1,0.2,0.3\n",
            "wavelength -5",
        ),
        ("wavelength_nm,R,R\n400,0.1,0.2\n500,0.1,0.2\n", "twice"),
        (
            "wavelength_nm,R,G\n400,0.1\n500,0.1,0.2\n",
            "expected 3 columns",
        ),
        ("wavelength_nm,R,G\n400,0.1,0\n500,0.1,0\n", "all zeros"),
        (
            "wavelength_nm,R,G\n400,0.1,abc\n500,0.1,0.2\n",
            "not a number",
        ),
    ];
    for (text, want) in bad {
        let e = err_text(CameraResponse::from_csv_str(text, "cam.csv").unwrap_err());
        assert!(e.contains(want) && e.contains("cam.csv"), "{text:?}: {e}");
    }
    let e = err_text(
        CameraResponse::from_csv_str("wavelength_nm,R,G,B\n500,0.1,0.2,0.3\n", "c").unwrap_err(),
    );
    assert!(e.contains("line 2"), "{e}");
    let e = err_text(
        transmittance_from_csv_str("wavelength_nm,transmittance\n400,92\n500,93\n", "lens.csv")
            .unwrap_err(),
    );
    assert!(e.contains("percent") && e.contains("400 nm"), "{e}");
    let e = err_text(
        transmittance_from_csv_str("wavelength_nm,t\n400,0.9\n390,0.9\n", "lens.csv").unwrap_err(),
    );
    assert!(e.contains("line 3"), "{e}");
    assert!(transmittance_from_csv_str("wavelength_nm,t\n400,0.9\n700,1.0\n", "l").is_ok());
}

/// ∫ a e^{−(λ−μ1)²/2s1²} · b e^{−(λ−μ2)²/2s2²} dλ = ab √(2π) s1 s2/√(s1²+s2²) e^{−(μ1−μ2)²/2(s1²+s2²)}.
fn gauss_product(mu1: f64, s1: f64, mu2: f64, s2: f64) -> f64 {
    let v = s1 * s1 + s2 * s2;
    (2.0 * std::f64::consts::PI).sqrt() * s1 * s2 / v.sqrt()
        * (-(mu1 - mu2).powi(2) / (2.0 * v)).exp()
}

/// A Gaussian of standard deviation `s` tabulated every 0.05 nm over ±9 s (tails < 3e-18).
fn fine_gaussian(peak: f64, s: f64) -> SpectralCurve {
    let n = (18.0 * s / 0.05).ceil() as usize;
    let grid: Vec<f64> = (0..=n).map(|j| peak - 9.0 * s + 0.05 * j as f64).collect();
    let values = grid
        .iter()
        .map(|l| (-(l - peak).powi(2) / (2.0 * s * s)).exp())
        .collect();
    SpectralCurve::new(grid, values).unwrap()
}

#[test]
fn gaussian_led_times_gaussian_sensitivity_matches_the_closed_form() {
    let sigma = |fwhm: f64| fwhm / (8.0 * std::f64::consts::LN_2).sqrt();
    let leds = [(455.0, 25.0), (521.0, 35.0), (632.0, 18.0)];
    let chans = [(600.0, 80.0), (535.0, 90.0), (460.0, 75.0)];
    let lights: Vec<(String, SpectralCurve)> = leds
        .iter()
        .enumerate()
        .map(|(i, &(p, f))| (format!("L{i}"), fine_gaussian(p, sigma(f))))
        .collect();
    let cam = CameraResponse::new(
        chans
            .iter()
            .enumerate()
            .map(|(k, &(p, f))| (format!("C{k}"), fine_gaussian(p, sigma(f))))
            .collect(),
    )
    .unwrap();
    let t = TransferMatrix::from_spectra(&lights, &cam, None, Value::Null).unwrap();
    for (k, &(pc, fc)) in chans.iter().enumerate() {
        for (i, &(pl, fl)) in leds.iter().enumerate() {
            let exact = gauss_product(pl, sigma(fl), pc, sigma(fc));
            let got = t.raw()[k][i];
            // the integral of the tables is exact; the tables differ from the Gaussians by the
            // interpolation error h²/8·|g''/g| ≤ 0.05²/8 · (x²/σ⁴ + 1/σ²) ≈ 5e-6 relative where
            // the product lives (x ≤ 4σ of the channel)
            let tol = 2e-5 * exact;
            assert!(
                (got - exact).abs() <= tol,
                "t[{k}][{i}] = {got}, closed form {exact}"
            );
        }
    }
}

#[test]
fn disjoint_curves_give_zero_entries() {
    // a light outside a channel's table contributes exactly 0 (zero outside the range)
    let lights = vec![
        (
            "a".to_string(),
            SpectralCurve::gaussian(450.0, 10.0).unwrap(),
        ),
        (
            "b".to_string(),
            SpectralCurve::gaussian(650.0, 10.0).unwrap(),
        ),
    ];
    let cam = CameraResponse::new(vec![
        (
            "lo".into(),
            SpectralCurve::new(vec![400.0, 500.0], vec![1.0, 1.0]).unwrap(),
        ),
        (
            "hi".into(),
            SpectralCurve::new(vec![600.0, 700.0], vec![1.0, 1.0]).unwrap(),
        ),
    ])
    .unwrap();
    let t = TransferMatrix::from_spectra(&lights, &cam, None, Value::Null).unwrap();
    assert_eq!(t.raw()[0][1], 0.0);
    assert_eq!(t.raw()[1][0], 0.0);
    assert!((t.condition_number() - 1.0).abs() < 1e-12);
    assert_eq!(t.correction()[0], vec![1.0, 0.0]);
}

#[test]
fn asc_of_the_shipped_curves_matches_the_independent_python_reference() {
    let text = std::fs::read_to_string(spectra_dir().join("asc_reference.json")).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let dir = spectra_dir();
    let cases = reference["cases"].as_array().unwrap();
    // the parametric and the measured (Nikon D5100, NPL) camera, each without and with a lens
    assert_eq!(cases.len(), 4);
    for case in cases {
        let camera =
            CameraResponse::from_csv_file(&dir.join(case["camera"].as_str().unwrap())).unwrap();
        let lights: Vec<(String, SpectralCurve)> = case["lights"]
            .as_array()
            .unwrap()
            .iter()
            .zip(case["light_files"].as_array().unwrap())
            .map(|(n, f)| {
                (
                    n.as_str().unwrap().to_string(),
                    SpectralCurve::from_csv_file(&dir.join(f.as_str().unwrap())).unwrap(),
                )
            })
            .collect();
        let lens = case["lens"]
            .as_str()
            .map(|f| glare::spectrum::transmittance_from_csv_file(&dir.join(f)).unwrap());
        let t = TransferMatrix::from_spectra(&lights, &camera, lens.as_ref(), Value::Null).unwrap();
        let cmp = |key: &str, ours: &[Vec<f64>], rel: f64| {
            let want = case[key].as_array().unwrap();
            for (r, row) in ours.iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    let w = want[r][c].as_f64().unwrap();
                    assert!(
                        (v - w).abs() <= rel * w.abs().max(1e-3),
                        "{key}[{r}][{c}] {v} vs {w}"
                    );
                }
            }
        };
        cmp("transfer", t.raw(), 1e-11);
        cmp("transfer_normalized", t.normalized(), 1e-11);
        cmp("correction", t.correction(), 1e-10);
        let k = case["condition_number"].as_f64().unwrap();
        assert!(
            (t.condition_number() / k - 1.0).abs() < 1e-9,
            "{} vs {k}",
            t.condition_number()
        );
        assert_eq!(t.method(), CorrectionMethod::Inverse);
        assert_eq!(t.channels(), &names(&["R", "G", "B"]));
    }
}

#[test]
fn normalised_columns_inverse_and_single_light_scale() {
    let t = asc_matrix();
    for i in 0..3 {
        let col_max = t.normalized().iter().map(|r| r[i]).fold(0.0, f64::max);
        assert!((col_max - 1.0).abs() < 1e-15);
    }
    // C·T̂ = I
    for i in 0..3 {
        for j in 0..3 {
            let s: f64 = (0..3)
                .map(|k| t.correction()[i][k] * t.normalized()[k][j])
                .sum();
            assert!(
                (s - f64::from(u8::from(i == j))).abs() < 1e-13,
                "{i}{j}: {s}"
            );
        }
    }
    // a pixel lit by green alone comes out as its brightest channel's count
    let i = t.mix(&[0.0, 1234.0, 0.0]);
    let g = t.channels().iter().position(|c| c == "G").unwrap();
    assert!((i[g] - 1234.0).abs() < 1e-9);
    let l = t.apply(&i);
    assert!((l[1] - 1234.0).abs() < 1e-9 && l[0].abs() < 1e-9 && l[2].abs() < 1e-9);
}

#[test]
#[allow(clippy::needless_range_loop)] // matrix identities read clearer with indices
fn more_channels_than_lights_uses_the_stated_least_squares_pseudo_inverse() {
    let raw = vec![
        vec![0.9, 0.1, 0.02],
        vec![0.2, 1.0, 0.1],
        vec![0.05, 0.3, 0.8],
        vec![0.4, 0.4, 0.4],
    ];
    let t = TransferMatrix::from_raw(
        names(&["a", "b", "c"]),
        names(&["R", "G", "B", "W"]),
        raw,
        Value::Null,
    )
    .unwrap();
    assert_eq!(t.method(), CorrectionMethod::PseudoInverse);
    let file = t.to_json();
    assert!(file["correction_note"]
        .as_str()
        .unwrap()
        .contains("pseudo-inverse"));
    assert_eq!(file["correction_method"], "pseudo-inverse");
    // normal equations: C = (T̂ᵀT̂)⁻¹ T̂ᵀ ⇔ C·T̂ = I and C rows orthogonal to the residual space
    let n = t.normalized();
    for i in 0..3 {
        for j in 0..3 {
            let s: f64 = (0..4).map(|k| t.correction()[i][k] * n[k][j]).sum();
            assert!((s - f64::from(u8::from(i == j))).abs() < 1e-12);
        }
    }
    // least squares: a noisy pixel's residual is orthogonal to T̂'s columns
    let pixel = [500.0, 700.0, 300.0, 610.0];
    let l = t.apply(&pixel);
    let fit = t.mix(&l);
    for j in 0..3 {
        let dot: f64 = (0..4).map(|k| (pixel[k] - fit[k]) * n[k][j]).sum();
        assert!(dot.abs() < 1e-9, "{dot}");
    }
}

#[test]
fn singular_and_ill_conditioned_matrices_name_the_overlapping_lights() {
    // two identical LEDs: singular, an error naming both
    let lights = vec![
        (
            "blue".to_string(),
            SpectralCurve::gaussian(455.0, 25.0).unwrap(),
        ),
        (
            "cyan".to_string(),
            SpectralCurve::gaussian(455.0, 25.0).unwrap(),
        ),
        (
            "red".to_string(),
            SpectralCurve::gaussian(632.0, 18.0).unwrap(),
        ),
    ];
    let cam = CameraResponse::from_csv_file(&spectra_dir().join("camera_rgb.csv")).unwrap();
    let e = TransferMatrix::from_spectra(&lights, &cam, None, Value::Null)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("blue") && e.contains("cyan") && !e.contains("red and"),
        "{e}"
    );
    // two close LEDs: invertible but ill-conditioned, a warning naming them
    let close = vec![
        (
            "blue".to_string(),
            SpectralCurve::gaussian(455.0, 25.0).unwrap(),
        ),
        (
            "royal".to_string(),
            SpectralCurve::gaussian(455.2, 25.0).unwrap(),
        ),
        (
            "red".to_string(),
            SpectralCurve::gaussian(632.0, 18.0).unwrap(),
        ),
    ];
    let t = TransferMatrix::from_spectra(&close, &cam, None, Value::Null).unwrap();
    assert!(t.condition_number() > 1e3, "{}", t.condition_number());
    let mut pair = t.overlap().lights.clone();
    pair.sort();
    assert_eq!(pair, ["blue".to_string(), "royal".to_string()]);
    let w = t.warnings().join(" ");
    assert!(
        w.contains("ill-conditioned") && w.contains("blue") && w.contains("royal"),
        "{w}"
    );
    // the shipped set is well conditioned and has no warning
    let good = asc_matrix();
    assert!(good.condition_number() < 3.0 && good.warnings().is_empty());
    // a dependent triple (third column = sum of the others) is caught although no two columns
    // are parallel
    let dep = TransferMatrix::from_raw(
        names(&["x", "y", "z"]),
        names(&["R", "G", "B"]),
        vec![
            vec![1.0, 0.0, 0.5],
            vec![0.0, 1.0, 0.5],
            vec![0.2, 0.2, 0.2],
        ],
        Value::Null,
    );
    assert!(dep.is_err());
}

#[test]
fn bad_shapes_and_values_are_errors() {
    let e = TransferMatrix::from_raw(
        names(&["a", "b", "c"]),
        names(&["R", "G"]),
        vec![vec![1.0; 3]; 2],
        Value::Null,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("3 lights, 2 channels"), "{e}");
    let e = TransferMatrix::from_raw(
        names(&["a", "b"]),
        names(&["R", "G"]),
        vec![vec![1.0, 0.0], vec![0.0]],
        Value::Null,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("shape"), "{e}");
    let e = TransferMatrix::from_raw(
        names(&["a", "b"]),
        names(&["R", "G"]),
        vec![vec![1.0, f64::NAN], vec![0.0, 1.0]],
        Value::Null,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("transfer[R][b]"), "{e}");
    let e = TransferMatrix::from_raw(
        names(&["a", "b"]),
        names(&["R", "G"]),
        vec![vec![1.0, 0.0], vec![0.0, 0.0]],
        Value::Null,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("light b"), "{e}");
    let e = TransferMatrix::from_raw(
        names(&["a", "a"]),
        names(&["R", "G"]),
        vec![vec![1.0, 0.0], vec![0.0, 1.0]],
        Value::Null,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("unique"), "{e}");
    // negative entries (ISC after a wrong dark level) are kept with a warning
    let t = TransferMatrix::from_raw(
        names(&["a", "b"]),
        names(&["R", "G"]),
        vec![vec![1.0, -0.01], vec![0.1, 1.0]],
        Value::Null,
    )
    .unwrap();
    assert!(t.warnings()[0].contains("dark level"));
}

#[test]
fn matrix_file_round_trip_and_edited_or_mismatched_files() {
    let t = asc_matrix();
    let text = serde_json::to_string_pretty(&t.to_json()).unwrap();
    let back = TransferMatrix::from_json_str(&text, "T.json").unwrap();
    assert_eq!(back.lights(), t.lights());
    assert_eq!(back.correction(), t.correction());
    for key in [
        "lights",
        "channels",
        "transfer",
        "transfer_normalized",
        "correction",
        "condition_number",
    ] {
        assert!(t.to_json().get(key).is_some(), "{key}");
    }
    // an edited correction is refused rather than silently used
    let mut v = t.to_json();
    v["correction"][0][0] = json!(5.0);
    let e = TransferMatrix::from_json_str(&v.to_string(), "T.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("correction in T.json") && e.contains("edited"),
        "{e}"
    );
    // lights that do not match the matrix's columns
    let mut v = t.to_json();
    v["lights"] = json!(["blue", "green"]);
    let e = TransferMatrix::from_json_str(&v.to_string(), "T.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("T.json") && e.contains("lights blue,green"),
        "{e}"
    );
    // another format, broken JSON
    let mut v = t.to_json();
    v["format"] = json!("something-else");
    assert!(TransferMatrix::from_json_str(&v.to_string(), "T.json").is_err());
    let e = TransferMatrix::from_json_str("{\"lights\": [", "T.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("T.json, line"), "{e}");
    // a light that is not in the matrix
    let e = t.light_index("purple").unwrap_err().to_string();
    assert!(
        e.contains("purple") && e.contains("blue, green, red"),
        "{e}"
    );
    // a minimal hand-written file
    let minimal = r#"{"lights":["a","b"],"channels":["R","G"],"transfer":[[2,0.1],[0.4,1]]}"#;
    let m = TransferMatrix::from_json_str(minimal, "mine.json").unwrap();
    assert_eq!(m.normalized()[0], vec![1.0, 0.1]);
}
