//! The colour commands end to end: `glare crosstalk`, `calibrate`, `correct`,
//! `crosstalk-metric`, `dispersion` (JSON keys, files written, bad frames reported by name with
//! exit status 2 while the rest is processed, resume, inputs untouched).

mod colour_common;
mod common;

use colour_common::{asc_matrix, droplet_lights, only, spectra_dir};
use common::{glare, json_of as ok_json};
use glare::imaging::{mix_frame, write_frame, write_tiff_pages, Frame, MixOptions};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn fails_with_2(args: &[&str]) -> (String, String) {
    let out = glare(args);
    assert_eq!(
        out.status.code(),
        Some(2),
        "glare {args:?} should exit 2: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

fn lights_arg() -> String {
    let d = spectra_dir();
    format!(
        "blue={},green={},red={}",
        s(&d.join("blue_455.csv")),
        s(&d.join("green_521.csv")),
        s(&d.join("red_632.csv"))
    )
}

fn write_matrix(dir: &Path) -> PathBuf {
    let t = dir.join("T.json");
    let cam = s(&spectra_dir().join("camera_rgb.csv"));
    let lens = s(&spectra_dir().join("lens_apo.csv"));
    let v = ok_json(&[
        "crosstalk",
        "--lights",
        &lights_arg(),
        "--camera",
        &cam,
        "--lens",
        &lens,
        "--out",
        &s(&t),
        "--json",
    ]);
    assert!(t.is_file(), "{v}");
    t
}

fn frame(j: usize, hot: f64, light: Option<usize>) -> Frame {
    let t = asc_matrix();
    let mut l = droplet_lights(96, 64, 1.0, j, hot);
    if let Some(i) = light {
        l = only(l, i);
    }
    mix_frame(
        &l,
        &t,
        &MixOptions {
            dark: 100.0,
            read_noise: 3.0,
            seed: j as u64,
            ..MixOptions::default()
        },
    )
    .unwrap()
}

#[test]
fn crosstalk_json_keys_matrix_file_and_errors() {
    let dir = tempfile::tempdir().unwrap();
    let t = write_matrix(dir.path());
    let cam = s(&spectra_dir().join("camera_rgb.csv"));
    let v = ok_json(&[
        "crosstalk",
        "--lights",
        &lights_arg(),
        "--camera",
        &cam,
        "--json",
    ]);
    for key in [
        "lights",
        "channels",
        "transfer",
        "transfer_normalized",
        "correction",
        "condition_number",
        "correction_method",
        "model",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["lights"], serde_json::json!(["blue", "green", "red"]));
    assert_eq!(v["channels"], serde_json::json!(["R", "G", "B"]));
    let file: Value = serde_json::from_str(&std::fs::read_to_string(&t).unwrap()).unwrap();
    assert_eq!(file["format"], "glare-transfer-matrix");
    // the table form
    let out = glare(&["crosstalk", "--lights", &lights_arg(), "--camera", &cam]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && text.contains("condition number") && text.contains("correction C")
    );
    // the same LED twice: singular, named
    let blue = s(&spectra_dir().join("blue_455.csv"));
    let twice = format!(
        "a={blue},b={blue},red={}",
        s(&spectra_dir().join("red_632.csv"))
    );
    let (_, err) = fails_with_2(&["crosstalk", "--lights", &twice, "--camera", &cam]);
    assert!(
        err.contains("lights a and b") || err.contains("lights b and a"),
        "{err}"
    );
    // --max-condition makes the condition number a hard limit
    let (_, err) = fails_with_2(&[
        "crosstalk",
        "--lights",
        &lights_arg(),
        "--camera",
        &cam,
        "--max-condition",
        "1.2",
    ]);
    assert!(err.contains("max-condition"), "{err}");
    // a CSV with a negative and a non-monotonic wavelength
    let bad = dir.path().join("bad.csv");
    std::fs::write(
        &bad,
        "wavelength_nm,R,G,B\n400,0.1,0.2,0.3\n390,0.1,0.2,0.3\n",
    )
    .unwrap();
    let (_, err) = fails_with_2(&["crosstalk", "--lights", &lights_arg(), "--camera", &s(&bad)]);
    assert!(
        err.contains("bad.csv, line 3") && err.contains("increase"),
        "{err}"
    );
    std::fs::write(&bad, "wavelength_nm,value\n400,0.1\n410,-0.2\n").unwrap();
    let (_, err) = fails_with_2(&[
        "crosstalk",
        "--lights",
        &format!("x={}", s(&bad)),
        "--camera",
        &cam,
    ]);
    assert!(err.contains("line 3") && err.contains("-0.2"), "{err}");
}

#[test]
fn correct_reports_bad_frames_by_name_processes_the_rest_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let t = write_matrix(dir.path());
    let rec = dir.path().join("rec");
    for j in 0..4 {
        write_frame(&rec.join(format!("f{j:03}.png")), &frame(j, 1.0, None)).unwrap();
    }
    // corrupt, another size, not RGB
    let good = std::fs::read(rec.join("f000.png")).unwrap();
    std::fs::write(rec.join("f004.png"), &good[..good.len() / 3]).unwrap();
    let small = Frame::new(8, 8, 3, 16, vec![500; 192]).unwrap();
    write_frame(&rec.join("f005.png"), &small).unwrap();
    let gray = glare::imaging::encode_png_gray16(&glare::imaging::Plane {
        width: 96,
        height: 64,
        data: vec![7u16; 96 * 64],
    })
    .unwrap();
    std::fs::write(rec.join("f006.png"), gray).unwrap();
    let before: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(&rec)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let b = std::fs::read(&p).unwrap();
            (p, b)
        })
        .collect();
    let out = dir.path().join("out");
    let args = [
        "correct",
        "--matrix",
        &s(&t),
        "--input",
        &s(&rec),
        "--output",
        &s(&out),
        "--dark",
        "100",
        "--quiet",
        "--json",
    ];
    let (stdout, err) = fails_with_2(&args);
    for name in ["f004", "f005", "f006"] {
        assert!(err.contains(&format!("failed: {name}")), "{name}: {err}");
    }
    assert!(
        err.contains("corrupt PNG") && err.contains("96×64") && err.contains("Grayscale"),
        "{err}"
    );
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["report"]["corrected"], 4);
    assert_eq!(v["report"]["failed"], 3);
    for j in 0..4 {
        for suffix in ["blue.png", "green.png", "red.png", "mask.png"] {
            assert!(
                out.join(format!("f{j:03}.{suffix}")).is_file(),
                "f{j:03}.{suffix}"
            );
        }
    }
    assert!(!out.join("f004.blue.png").exists());
    // the corrected image is 16-bit gray in the input's counts
    let blue = glare::imaging::read_frame(&out.join("f000.blue.png"));
    assert!(blue.unwrap_err().to_string().contains("Grayscale"));
    // no temporary files, inputs untouched
    assert!(std::fs::read_dir(&out).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with('.')));
    for (p, b) in &before {
        assert_eq!(&std::fs::read(p).unwrap(), b, "{} changed", p.display());
    }
    // resume: the 4 done frames are skipped, the 3 bad ones fail again
    let mut resume = args.to_vec();
    resume.push("--resume");
    let (stdout, _) = fails_with_2(&resume);
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(
        (
            v["report"]["skipped"].as_u64(),
            v["report"]["corrected"].as_u64()
        ),
        (Some(4), Some(0))
    );
    // removing one output redoes that frame only
    std::fs::remove_file(out.join("f002.mask.png")).unwrap();
    let (stdout, _) = fails_with_2(&resume);
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(
        (
            v["report"]["skipped"].as_u64(),
            v["report"]["corrected"].as_u64()
        ),
        (Some(3), Some(1))
    );
    // resuming with other options is refused
    let mut other = resume.clone();
    other[8] = "90";
    let (_, err) = fails_with_2(&other);
    assert!(
        err.contains("glare-correct.json") && err.contains("--resume"),
        "{err}"
    );
    // outputs never go next to the inputs
    let (_, err) = fails_with_2(&[
        "correct",
        "--matrix",
        &s(&t),
        "--input",
        &s(&rec),
        "--output",
        &s(&rec),
    ]);
    assert!(err.contains("output directory"), "{err}");
}

#[test]
fn correct_multi_page_tiff_float_output() {
    let dir = tempfile::tempdir().unwrap();
    let t = write_matrix(dir.path());
    let stack = dir.path().join("in/stack.tiff");
    let frames: Vec<Frame> = (0..3).map(|j| frame(j, 1.0, None)).collect();
    write_tiff_pages(&stack, &frames).unwrap();
    let out = dir.path().join("out");
    let v = ok_json(&[
        "correct",
        "--matrix",
        &s(&t),
        "--input",
        &s(&stack),
        "--output",
        &s(&out),
        "--float",
        "--dark",
        "100",
        "--json",
    ]);
    assert_eq!(v["report"]["corrected"], 3);
    for page in 0..3 {
        for light in ["blue", "green", "red"] {
            let p = out.join(format!("stack.{page:05}.{light}.tiff"));
            let mut dec = tiff::decoder::Decoder::new(std::fs::File::open(&p).unwrap()).unwrap();
            assert!(matches!(
                dec.read_image().unwrap(),
                tiff::decoder::DecodingResult::F32(_)
            ));
        }
    }
    assert!(out.join("glare-correct-report.json").is_file());
}

#[test]
fn calibrate_builds_the_matrix_and_reports_frames_and_excluded_pixels() {
    let dir = tempfile::tempdir().unwrap();
    let mut args: Vec<String> = vec!["calibrate".into()];
    for (i, name) in ["blue", "green", "red"].iter().enumerate() {
        let d = dir.path().join(name);
        for j in 0..3 {
            let hot = if i == 1 { 8.0 } else { 1.0 };
            write_frame(&d.join(format!("c{j}.tif")), &frame(j, hot, Some(i))).unwrap();
        }
        args.push("--light".into());
        args.push(format!("{name}={}", s(&d)));
    }
    let t = dir.path().join("T_isc.json");
    args.extend(
        [
            "--percentile",
            "99.9",
            "--dark",
            "100",
            "--quiet",
            "--json",
            "--out",
            &s(&t),
        ]
        .map(String::from),
    );
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let v = ok_json(&refs);
    for key in [
        "lights",
        "channels",
        "transfer",
        "transfer_normalized",
        "correction",
        "condition_number",
        "calibration",
        "model",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let cal = v["calibration"].as_array().unwrap();
    assert_eq!(cal[1]["frames_used"], 3);
    assert!(cal[1]["pixels_excluded"].as_u64().unwrap() > 0);
    assert_eq!(cal[0]["pixels_excluded"], 0);
    assert!(t.is_file());
    // the ISC matrix is on the ASC scale
    let asc = asc_matrix();
    for k in 0..3 {
        for i in 0..3 {
            let got = v["transfer_normalized"][k][i].as_f64().unwrap();
            assert!(
                (got - asc.normalized()[k][i]).abs() < 0.01,
                "[{k}][{i}] {got}"
            );
        }
    }
    // a corrupt calibration frame: reported, the matrix still made from the rest, exit 2
    std::fs::write(dir.path().join("red/c9.tif"), b"II*\0garbage").unwrap();
    let (stdout, err) = fails_with_2(&refs);
    assert!(
        err.contains("c9") && serde_json::from_str::<Value>(&stdout).is_ok(),
        "{err}"
    );
}

#[test]
fn crosstalk_metric_table_plot_and_unknown_light() {
    let dir = tempfile::tempdir().unwrap();
    let t = write_matrix(dir.path());
    let rec = dir.path().join("green-only");
    for j in 0..12 {
        // frames 4 and 9 overexposed (paper Fig. 7)
        let hot = if j == 4 || j == 9 { 8.0 } else { 1.0 };
        write_frame(&rec.join(format!("g{j:02}.png")), &frame(j, hot, Some(1))).unwrap();
    }
    let plot = dir.path().join("fig6.png");
    let csv = dir.path().join("fig6.csv");
    let v = ok_json(&[
        "crosstalk-metric",
        "--matrix",
        &s(&t),
        "--input",
        &s(&rec),
        "--light",
        "green",
        "--dark",
        "100",
        "--plot",
        &s(&plot),
        "--csv",
        &s(&csv),
        "--quiet",
        "--json",
    ]);
    let m = &v["metric"];
    assert_eq!(m["frames"].as_array().unwrap().len(), 12);
    assert_eq!(m["clipped_frames"], 2);
    assert!(
        m["frames"][4]["clipped"].as_bool().unwrap()
            && !m["frames"][3]["clipped"].as_bool().unwrap()
    );
    let before = m["median_raw_crosstalk"].as_f64().unwrap();
    let after = m["median_residual_crosstalk"].as_f64().unwrap();
    // raw: the blue channel sees 29 % of the green light; corrected: noise level only
    assert!(before > 0.2 && after < 0.01, "{before} → {after}");
    assert!(m["median_residual_crosstalk_clipped"].as_f64().unwrap() > after);
    assert!(m["frames"][0]["raw_crosstalk"].as_f64().is_some());
    assert_eq!(&std::fs::read(&plot).unwrap()[1..4], b"PNG");
    let table = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(table.lines().count(), 13);
    assert!(table.starts_with("frame,name,raw_R,raw_G,raw_B,corrected_blue"));
    // a frame with the light off (dark level only): its ratios are undefined, shown as null
    // and as empty CSV fields, never inf/NaN; the medians come from the other frames
    let off = Frame::new(96, 64, 3, 16, vec![100; 96 * 64 * 3]).unwrap();
    write_frame(&rec.join("g99.png"), &off).unwrap();
    let out = glare(&[
        "crosstalk-metric",
        "--matrix",
        &s(&t),
        "--input",
        &s(&rec),
        "--light",
        "green",
        "--dark",
        "100",
        "--csv",
        &s(&csv),
        "--json",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_str(&text).unwrap();
    let last = &v["metric"]["frames"][12];
    assert_eq!(last["name"], "g99");
    assert!(last["raw_crosstalk"].is_null() && last["residual_crosstalk"].is_null());
    assert_eq!(
        v["metric"]["median_residual_crosstalk"].as_f64(),
        Some(after)
    );
    let table = std::fs::read_to_string(&csv).unwrap();
    assert!(table.lines().last().unwrap().ends_with(",0,,"), "{table}");
    assert!(!table.contains("inf") && !table.contains("NaN"));
    let (_, err) = fails_with_2(&[
        "crosstalk-metric",
        "--matrix",
        &s(&t),
        "--input",
        &s(&rec),
        "--light",
        "purple",
    ]);
    assert!(
        err.contains("purple") && err.contains("blue, green, red"),
        "{err}"
    );
}

#[test]
fn dispersion_command() {
    let red = s(&spectra_dir().join("red_632.csv"));
    let v = ok_json(&["dispersion", "--spectrum", &red, "--json"]);
    for key in [
        "band_nm",
        "n_particle",
        "m",
        "rainbows_deg",
        "edge_ray_p1_deg",
        "p1_max_angular_dispersion_deg",
        "optimal_azimuth_deg",
        "model",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["within_paper_bound"], true);
    let band = v["band_nm"].as_array().unwrap();
    assert!(
        (band[0].as_f64().unwrap() - 623.0).abs() < 0.1
            && (band[1].as_f64().unwrap() - 641.0).abs() < 0.1
    );
    let v = ok_json(&["dispersion", "--peak", "632", "--fwhm", "18", "--json"]);
    assert!((v["band_nm"][0].as_f64().unwrap() - 623.0).abs() < 1e-12);
    let (_, err) = fails_with_2(&["dispersion", "--spectrum", &red, "--band", "power=2"]);
    assert!(err.contains("power fraction"), "{err}");
    let (_, err) = fails_with_2(&["dispersion", "--spectrum", &red, "--medium", "nope"]);
    assert!(err.contains("nope"), "{err}");
}

#[test]
fn measured_camera_curves_give_a_well_conditioned_asc_matrix() {
    let d = spectra_dir();
    let v = ok_json(&[
        "crosstalk",
        "--lights",
        &lights_arg(),
        "--camera",
        &s(&d.join("camera_nikon_d5100_npl.csv")),
        "--lens",
        &s(&d.join("lens_iso7589.csv")),
        "--json",
    ]);
    // each LED is brightest in its own channel (rows R, G, B; columns blue, green, red)
    let tn = &v["transfer_normalized"];
    for (light, channel) in [(0, 2), (1, 1), (2, 0)] {
        assert_eq!(tn[channel][light].as_f64(), Some(1.0), "{tn}");
    }
    let k = v["condition_number"].as_f64().unwrap();
    assert!(k > 1.0 && k < 3.0, "{k}");
    assert!(v["source"]["camera"]
        .as_str()
        .unwrap()
        .ends_with("camera_nikon_d5100_npl.csv"));
}

#[test]
fn bad_matrix_files_are_named_and_failed_runs_keep_what_was_written() {
    let dir = tempfile::tempdir().unwrap();
    let t = write_matrix(dir.path());
    let kept = std::fs::read(&t).unwrap();
    let cam = s(&spectra_dir().join("camera_rgb.csv"));
    // a failing `crosstalk --out` leaves the existing matrix file as it was
    let blue = s(&spectra_dir().join("blue_455.csv"));
    let twice = format!("a={blue},b={blue}");
    let (_, err) = fails_with_2(&[
        "crosstalk",
        "--lights",
        &twice,
        "--camera",
        &cam,
        "--out",
        &s(&t),
    ]);
    assert!(err.contains("condition number"), "{err}");
    let bad = dir.path().join("bad.csv");
    std::fs::write(
        &bad,
        "wavelength_nm,R,G,B\n-400,0.1,0.2,0.3\n500,0.1,0.2,0.3\n",
    )
    .unwrap();
    let (_, err) = fails_with_2(&[
        "crosstalk",
        "--lights",
        &lights_arg(),
        "--camera",
        &s(&bad),
        "--out",
        &s(&t),
    ]);
    assert!(err.contains("bad.csv") && err.contains("-400"), "{err}");
    assert_eq!(std::fs::read(&t).unwrap(), kept);

    let rec = dir.path().join("rec");
    write_frame(&rec.join("f0.png"), &frame(0, 1.0, None)).unwrap();
    // lights that do not match the matrix's columns, for correct and for the metric
    let mut v: Value = serde_json::from_slice(&kept).unwrap();
    v["lights"] = serde_json::json!(["blue", "green"]);
    let edited = dir.path().join("edited.json");
    std::fs::write(&edited, v.to_string()).unwrap();
    let out = dir.path().join("out");
    let correct = |m: &Path| {
        fails_with_2(&[
            "correct",
            "--matrix",
            &s(m),
            "--input",
            &s(&rec),
            "--output",
            &s(&out),
        ])
        .1
    };
    let err = correct(&edited);
    assert!(
        err.contains("edited.json") && err.contains("lights blue,green"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written for a refused matrix");
    let (_, err) = fails_with_2(&[
        "crosstalk-metric",
        "--matrix",
        &s(&edited),
        "--input",
        &s(&rec),
        "--light",
        "green",
    ]);
    assert!(err.contains("edited.json"), "{err}");
    // a two-channel matrix cannot correct RGB frames
    let two = dir.path().join("two.json");
    std::fs::write(
        &two,
        r#"{"lights":["a","b"],"channels":["R","G"],"transfer":[[1,0.1],[0.2,1]]}"#,
    )
    .unwrap();
    let err = correct(&two);
    assert!(
        err.contains("matrix channels") && err.contains("R,G") && err.contains("3 channels"),
        "{err}"
    );
    // a run that fails on a frame keeps the outputs of an earlier run of the good frames
    let ok = ok_json(&[
        "correct",
        "--matrix",
        &s(&t),
        "--input",
        &s(&rec),
        "--output",
        &s(&out),
        "--json",
    ]);
    assert_eq!(ok["report"]["corrected"], 1);
    let first = std::fs::read(out.join("f0.green.png")).unwrap();
    std::fs::write(rec.join("f1.png"), b"\x89PNG\r\n\x1a\nbroken").unwrap();
    let err = correct(&t);
    assert!(err.contains("failed: f1"), "{err}");
    assert_eq!(std::fs::read(out.join("f0.green.png")).unwrap(), first);
    assert!(out.join(glare::imaging::REPORT).is_file());
}
