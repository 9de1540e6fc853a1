//! Frame correction and ISC against the independent pure-Python reference
//! `references/imaging/make_recording.py`: frames written by its own PNG (all five row filters)
//! and two-page TIFF encoders, corrected with its Gauss–Jordan C (paper Eq. 13), and the ISC
//! statistics (paper section 2.3) it computes. Also: the recording is never modified.

use glare::imaging::{
    self, calibrate, CalibrationOptions, CorrectionOptions, Corrector, FrameStatus, OutputFormat,
    Recording, SequenceOptions, Statistic,
};
use glare::spectrum::TransferMatrix;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("references/imaging")
}

fn expected() -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir().join("expected.json")).unwrap()).unwrap()
}

fn matrix_close(a: &[Vec<f64>], b: &Value, tol: f64, what: &str) {
    for (k, row) in a.iter().enumerate() {
        for (i, v) in row.iter().enumerate() {
            let r = b[k][i].as_f64().unwrap();
            assert!(
                (v - r).abs() <= tol * r.abs().max(1.0),
                "{what}[{k}][{i}]: {v} vs {r}"
            );
        }
    }
}

fn corrector(m: &TransferMatrix, e: &Value) -> Corrector {
    Corrector::new(
        m,
        &CorrectionOptions {
            dark: vec![e["dark"].as_f64().unwrap()],
            saturation: None,
        },
    )
    .unwrap()
}

#[test]
fn correction_matches_the_python_reference_frame_by_frame() {
    let e = expected();
    let m = TransferMatrix::from_json_file(&dir().join("matrix.json")).unwrap();
    assert_eq!(m.lights(), ["blue", "green", "red"]);
    matrix_close(m.normalized(), &e["transfer_normalized"], 1e-12, "T̂");
    matrix_close(m.correction(), &e["correction"], 1e-12, "C");
    let c = corrector(&m, &e);
    let rec = Recording::open(&dir().join("recording")).unwrap();
    assert_eq!(rec.frame_count(), 6, "4 PNG + 2 TIFF pages");
    let frames = e["frames"].as_object().unwrap();
    let mut seen = 0;
    let (mut pixels, mut exact) = (0usize, 0usize);
    let decoded = std::sync::Mutex::new(Vec::new());
    rec.for_each_frame(&|_| false, |frame, input| {
        decoded.lock().unwrap().push((frame, input));
    });
    for (frame, input) in decoded.into_inner().unwrap() {
        let imaging::FrameInput::Read(Ok(f)) = input else {
            panic!("{} unreadable", frame.name)
        };
        let want = &frames[&frame.name];
        // the decoders see the reference's samples
        let sum: u64 = f.data().iter().map(|&v| u64::from(v)).sum();
        assert_eq!(sum, want["input_sum"].as_u64().unwrap(), "{}", frame.name);
        let out = c.correct(&f).unwrap();
        for (i, plane) in out.lights.iter().enumerate() {
            for (p, &v) in plane.data.iter().enumerate() {
                let r = want["lights"][i][p].as_i64().unwrap();
                // f32 arithmetic against f64: a value at a half count may round either way
                assert!(
                    (i64::from(v) - r).abs() <= 1,
                    "{} light {i} px {p}",
                    frame.name
                );
                pixels += 1;
                exact += usize::from(i64::from(v) == r);
            }
        }
        let mask: Vec<u64> = (0..out.mask.data.len())
            .filter(|&p| out.mask.data[p] == 255)
            .map(|p| p as u64)
            .collect();
        let want_mask: Vec<u64> = want["mask"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect();
        assert_eq!(mask, want_mask, "{} mask", frame.name);
        for i in 0..3 {
            assert_eq!(
                out.stats.below_zero[i],
                want["below_zero"][i].as_u64().unwrap()
            );
            assert_eq!(
                out.stats.above_max[i],
                want["above_max"][i].as_u64().unwrap()
            );
        }
        seen += 1;
    }
    assert_eq!(seen, 6);
    assert!(
        exact as f64 >= 0.999 * pixels as f64,
        "{exact} of {pixels} exact"
    );
    assert_eq!(
        frames["frame_04"]["mask"].as_array().unwrap().len(),
        3,
        "the overexposed frame has clipped pixels"
    );
}

/// A 16-bit grayscale PNG's samples (the png crate directly, not glare's reader).
fn gray16(path: &Path) -> Vec<u16> {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0u8; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(
        (info.color_type, info.bit_depth),
        (png::ColorType::Grayscale, png::BitDepth::Sixteen)
    );
    buf[..info.buffer_size()]
        .chunks_exact(2)
        .map(|b| u16::from_be_bytes([b[0], b[1]]))
        .collect()
}

fn snapshot(root: &Path) -> Vec<(PathBuf, Vec<u8>, std::time::SystemTime)> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(root).unwrap() {
        let p = entry.unwrap().path();
        let meta = std::fs::metadata(&p).unwrap();
        out.push((
            p.clone(),
            std::fs::read(&p).unwrap(),
            meta.modified().unwrap(),
        ));
    }
    out.sort();
    out
}

#[test]
fn correct_recording_writes_every_frame_resumes_and_leaves_the_recording_untouched() {
    let e = expected();
    let tmp = tempfile::tempdir().unwrap();
    // a copy of the reference recording, so that the check cannot be fooled by read-only files
    let input = tmp.path().join("rec");
    std::fs::create_dir(&input).unwrap();
    for f in std::fs::read_dir(dir().join("recording")).unwrap() {
        let p = f.unwrap().path();
        std::fs::copy(&p, input.join(p.file_name().unwrap())).unwrap();
    }
    let before = snapshot(&input);
    let m = TransferMatrix::from_json_file(&dir().join("matrix.json")).unwrap();
    let c = corrector(&m, &e);
    let rec = Recording::open(&input).unwrap();
    let out = tmp.path().join("out");
    let run = |resume: bool| {
        let options = SequenceOptions {
            output: out.clone(),
            format: OutputFormat::Png16,
            resume,
        };
        imaging::correct_recording(&rec, &c, &options, &glare::progress::Silent).unwrap()
    };
    let report = run(false);
    assert_eq!((report.corrected, report.failed), (6, 0));
    for name in e["frames"].as_object().unwrap().keys() {
        for s in [".blue.png", ".green.png", ".red.png", ".mask.png"] {
            assert!(out.join(format!("{name}{s}")).is_file(), "{name}{s}");
        }
        let green = gray16(&out.join(format!("{name}.green.png")));
        let want = &e["frames"][name]["lights"][1];
        assert_eq!(green.len(), want.as_array().unwrap().len());
        for (p, &v) in green.iter().enumerate() {
            assert!((i64::from(v) - want[p].as_i64().unwrap()).abs() <= 1);
        }
    }
    // one output lost: --resume redoes that frame only
    std::fs::remove_file(out.join("frame_02.red.png")).unwrap();
    let again = run(true);
    assert_eq!((again.corrected, again.skipped), (1, 5));
    let redone = again
        .frames
        .iter()
        .find(|o| matches!(o.status, FrameStatus::Corrected(_)))
        .unwrap();
    assert_eq!(redone.frame.name, "frame_02");
    // the output may not be the input directory
    let into_input = SequenceOptions {
        output: input.clone(),
        format: OutputFormat::Png16,
        resume: false,
    };
    let err = imaging::correct_recording(&rec, &c, &into_input, &glare::progress::Silent)
        .unwrap_err()
        .to_string();
    assert!(err.contains("output directory"), "{err}");
    assert_eq!(snapshot(&input), before, "the recording was modified");
}

#[test]
fn isc_matches_the_python_reference() {
    let e = expected();
    for (statistic, key) in [
        (Statistic::Max, "isc_max"),
        (Statistic::Percentile(99.0), "isc_p99"),
    ] {
        let sets: Vec<(String, Recording)> = ["blue", "green", "red"]
            .iter()
            .map(|l| {
                let rec = Recording::open(&dir().join("calibration").join(l)).unwrap();
                (l.to_string(), rec)
            })
            .collect();
        let options = CalibrationOptions {
            statistic,
            saturation: None,
            dark: vec![e["dark"].as_f64().unwrap()],
            channels: vec!["R".into(), "G".into(), "B".into()],
        };
        let cal = calibrate(&sets, &options).unwrap();
        matrix_close(cal.matrix.raw(), &e[key]["transfer"], 1e-12, key);
        matrix_close(
            cal.matrix.normalized(),
            &e[key]["transfer_normalized"],
            1e-12,
            key,
        );
        matrix_close(cal.matrix.correction(), &e[key]["correction"], 1e-9, key);
        for (l, want) in cal.lights.iter().zip(e["calibration"].as_array().unwrap()) {
            assert_eq!(l.light, want["light"].as_str().unwrap());
            assert_eq!(l.frames_used as u64, want["frames_used"].as_u64().unwrap());
            assert_eq!(l.pixels_excluded, want["pixels_excluded"].as_u64().unwrap());
        }
    }
    // ISC recovers the ASC matrix that mixed the frames: noise ±2 counts, max statistic
    let isc = &e["isc_max"]["transfer_normalized"];
    for k in 0..3 {
        for i in 0..3 {
            let (a, b) = (
                isc[k][i].as_f64().unwrap(),
                e["transfer_normalized"][k][i].as_f64().unwrap(),
            );
            assert!((a - b).abs() < 2e-3, "T̂[{k}][{i}]: ISC {a} vs ASC {b}");
        }
    }
}
