//! What the colour, render, measure and bench commands present, as library calls: the typed
//! reports and their text (the CLI only prints them), the shared parsers and validators, the
//! frame-work progress and the up-front estimates.

mod colour_common;

use colour_common::{asc_matrix, droplet_lights, only};
use glare::imaging::{
    self, mix_frame, write_frame, CorrectReport, CorrectionOptions, Corrector, FrameWork,
    MetricReport, MixOptions, OutputFormat, Recording, SequenceOptions,
};
use glare::measure::{measure_recording, MeasureSetup, JSON_FILE};
use glare::mie::bench::{self, BenchOptions, PeerTimes, Workloads};
use glare::progress::Tracker;
use glare::render::{RenderJob, RenderSettings, Schedule, ScheduleText};
use glare::scene::text::named_path;
use glare::spectrum::{MatrixReport, TransferMatrix};
use std::path::{Path, PathBuf};

fn tracker() -> Tracker<impl Fn(u64, u64) + Sync> {
    Tracker::new(|_, _| {})
}

/// `n` frames of the synthetic droplet mixed by the ASC matrix (only `light` on, if given).
fn write_frames(dir: &Path, n: usize, light: Option<usize>) {
    std::fs::create_dir_all(dir).unwrap();
    for j in 0..n {
        let mut l = droplet_lights(96, 64, 1.0, j, 1.0);
        if let Some(i) = light {
            l = only(l, i);
        }
        let options = MixOptions {
            dark: 100.0,
            read_noise: 3.0,
            seed: j as u64,
            ..MixOptions::default()
        };
        let frame = mix_frame(&l, &asc_matrix(), &options).unwrap();
        write_frame(&dir.join(format!("f{j:03}.png")), &frame).unwrap();
    }
}

#[test]
fn named_path_forms_and_errors_name_field_value_and_form() {
    let (n, p) = named_path("--lights", "red=spectra/red_632.csv").unwrap();
    assert_eq!(
        (n.as_str(), p),
        ("red", PathBuf::from("spectra/red_632.csv"))
    );
    let (n, p) = named_path("--light", " spectra/green_521.csv ").unwrap();
    assert_eq!(
        (n.as_str(), p),
        ("green_521", PathBuf::from("spectra/green_521.csv"))
    );
    assert_eq!(named_path("--light", "a = dir").unwrap().0, "a");
    for bad in ["=x.csv", "red=", " = ", ""] {
        let e = named_path("--lights", bad).unwrap_err().to_string();
        assert!(
            e.contains("--lights") && e.contains(bad) && e.contains("name=path"),
            "{bad:?}: {e}"
        );
    }
}

#[test]
fn matrix_report_writes_the_file_reads_truth_files_and_tables_its_numbers() {
    let tmp = tempfile::tempdir().unwrap();
    let m = asc_matrix();
    let file = tmp.path().join("T.json");
    let r = MatrixReport::<()>::write(&m, Some(&file), None, "model M".into(), 0.25).unwrap();
    assert_eq!(
        r.matrix_file.as_deref(),
        Some(file.display().to_string().as_str())
    );
    let back = TransferMatrix::from_json_file(&file).unwrap();
    assert_eq!(back.correction(), m.correction());
    let text = r.table();
    // three tables of 3 rows (title, header, rows), the condition line, the file, the model
    for row in m.normalized().iter().chain(m.correction()) {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:>12.5e}")).collect();
        assert!(text.contains(&cells.join(" ")), "{cells:?} in\n{text}");
    }
    let o = &r.matrix.overlap;
    let condition = format!(
        "condition number {:.4} (raw T: {:.4e}); worst-separated lights: {} and {}",
        m.condition_number(),
        m.condition_number_raw(),
        o.lights[0],
        o.lights[1]
    );
    assert!(text.contains(&condition), "{text}");
    assert!(text.contains(&format!("matrix file: {}", file.display())));
    assert!(text.ends_with("model: model M  (0.250 s)\n"), "{text}");
    assert!(text.contains("correction C (Inverse;"));
    // a truth file's transfer_matrix, a plain matrix file, and errors naming the file
    let truth = tmp.path().join("frame.truth.json");
    let doc = serde_json::json!({ "aspect": 1.0, "transfer_matrix": m.record() });
    std::fs::write(&truth, doc.to_string()).unwrap();
    let (t, origin) = TransferMatrix::from_matrix_or_truth_file(&truth).unwrap();
    assert_eq!(
        (t.correction(), origin),
        (m.correction(), truth.display().to_string())
    );
    let (t, _) = TransferMatrix::from_matrix_or_truth_file(&file).unwrap();
    assert_eq!(t.normalized(), m.normalized());
    let junk = tmp.path().join("junk.json");
    std::fs::write(&junk, "not json").unwrap();
    for p in [junk, tmp.path().join("missing.json")] {
        let e = TransferMatrix::from_matrix_or_truth_file(&p)
            .unwrap_err()
            .to_string();
        assert!(e.contains(&p.display().to_string()), "{e}");
    }
}

#[test]
fn correct_and_metric_reports_present_the_library_numbers_and_count_frames() {
    let tmp = tempfile::tempdir().unwrap();
    let input = tmp.path().join("rec");
    write_frames(&input, 3, Some(2));
    let m = asc_matrix();
    let options = CorrectionOptions {
        dark: vec![100.0],
        saturation: None,
    };
    let c = Corrector::new(&m, &options).unwrap();
    let rec = Recording::open(&input).unwrap();
    let seq = SequenceOptions {
        output: tmp.path().join("out"),
        format: OutputFormat::Png16,
        resume: false,
    };
    let t = tracker();
    let report = imaging::correct_recording(&rec, &c, &seq, &t).unwrap();
    assert_eq!(t.counts(), (3, 3));
    let r = CorrectReport::new(&c, &rec, &seq, report, 1.5);
    let text = r.summary();
    assert!(text.starts_with("3 frames corrected, 0 skipped (already done), 0 failed, in 1.50 s"));
    assert!(text.contains("frame size 96×64; outputs per frame: .blue.png .green.png .red.png"));
    for (i, l) in r.lights.iter().enumerate() {
        let line = format!(
            "  {l}: {} pixels below 0, {} above 65535",
            r.report.below_zero[i], r.report.above_max[i]
        );
        assert!(text.contains(&line), "{line} in\n{text}");
    }
    // the crosstalk metric of the red-only frames
    let t = tracker();
    let metric = imaging::crosstalk_metric_with_progress(&rec, &m, &c, "red", &t).unwrap();
    assert_eq!(t.counts(), (3, 3));
    let (plot, csv) = (tmp.path().join("fig6.png"), tmp.path().join("metric.csv"));
    metric.write_files(Some(&plot), Some(&csv)).unwrap();
    assert!(plot.metadata().unwrap().len() > 1000);
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), metric.to_csv());
    let report = MetricReport::new(metric, &c, None, None, 0.1);
    let text = report.text();
    let table = report.metric.to_csv().replace(',', "\t");
    assert!(text.starts_with(&table), "{text}");
    let median = 100.0 * report.metric.median_residual_crosstalk.unwrap();
    assert!(text.contains(&format!("after {median:.3}%")), "{text}");
    assert!(
        text.contains("light red (brightest channel R): 3 frames, 0 clipped"),
        "{text}"
    );
    assert!(text.ends_with(&format!("model: {}\n", report.model)));
}

#[test]
fn bench_options_validate_and_parse_and_the_table_shows_the_report() {
    let options = |peak_seconds: f64| BenchOptions {
        workloads: Workloads::Sizes,
        repeat: 1,
        peak_seconds,
        peers: None,
    };
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let e = options(bad).validate().unwrap_err().to_string();
        assert!(e.contains("peak-seconds") && e.contains("≥ 0"), "{e}");
        assert!(bench::run(options(bad)).is_err());
    }
    assert!(options(0.0).validate().is_ok());
    assert_eq!(Workloads::parse("w", "angles").unwrap(), Workloads::Angles);
    let e = Workloads::parse("--workload", "both")
        .unwrap_err()
        .to_string();
    assert!(e.contains("--workload") && e.contains("both") && e.contains("sizes"));
    assert_eq!(PeerTimes::choose(None, None, None).unwrap(), None);
    let given = PeerTimes::choose(None, Some(2.0), None).unwrap().unwrap();
    assert_eq!(given.miepython_angles_s, Some(2.0));
    assert!(PeerTimes::choose(None, Some(-2.0), None).is_err());
    let mut o = options(0.0);
    o.peers = Some(PeerTimes::given(None, Some(1.0)).unwrap());
    let r = bench::run(o).unwrap();
    let text = r.table();
    let s = r.sizes.as_ref().unwrap();
    let line = format!(
        "  Q's for 1000 sizes x ∈ [1, 1000]: {:.4} s (CPU {:.4} s/run)  → {:.1}× miepython-JIT",
        s.timing.best_wall_s, s.timing.cpu_s_per_run, r.ratios[0].ratio
    );
    assert!(text.contains(&line), "{line}\n{text}");
    assert!(text.contains(&format!("kernel {}", r.model.kernel)));
    assert!(text.contains("peer times from command line") && !text.contains("S1, S2"));
}

#[test]
fn estimates_scale_with_frames_and_pixels() {
    let threads = rayon::current_num_threads();
    for w in [
        FrameWork::Render,
        FrameWork::Measure,
        FrameWork::Correct,
        FrameWork::Statistics,
    ] {
        let one = w.estimate_s(threads, 1 << 20);
        assert!(one > 0.0 && one.is_finite());
        assert!((w.estimate_s(2 * threads, 1 << 20) - 2.0 * one).abs() < 1e-12 * one);
        assert!((w.estimate_s(threads, 1 << 22) - 4.0 * one).abs() < 1e-12 * one);
        assert_eq!(w.estimate_s(0, 1 << 20), 0.0);
    }
    // render costs most per frame, statistics least (the measured constants)
    let c = |w: FrameWork| w.core_seconds_per_megapixel();
    assert!(c(FrameWork::Render) > c(FrameWork::Measure));
    assert!(c(FrameWork::Measure) > c(FrameWork::Correct));
    assert!(c(FrameWork::Correct) > c(FrameWork::Statistics));
    let tmp = tempfile::tempdir().unwrap();
    write_frames(tmp.path(), 3, None);
    let rec = Recording::open(tmp.path()).unwrap();
    let e = rec.estimate(FrameWork::Measure);
    assert_eq!(e, FrameWork::Measure.estimate(3, 96 * 64));
    assert_eq!(e.estimated_s, FrameWork::Measure.estimate_s(3, 96 * 64));
    let both = FrameWork::Statistics.estimate_all([&rec, &rec]);
    assert_eq!((both.frames, both.pixels), (6, 96 * 64));
    let single = rec.estimate(FrameWork::Statistics).estimated_s;
    assert!((both.estimated_s - 2.0 * single).abs() < 1e-15);
    // the budget: none, above, below (naming the estimate and the cheaper choice), invalid
    assert!(e.check_budget(None).is_ok());
    assert!(e.check_budget(Some(2.0 * e.estimated_s)).is_ok());
    let err = e
        .check_budget(Some(0.5 * e.estimated_s))
        .unwrap_err()
        .to_string();
    let shown = format!("estimate {:.1} s (3 frames of 0.01 Mpixel", e.estimated_s);
    assert!(err.contains("max-seconds") && err.contains(&shown), "{err}");
    assert!(err.contains("cheaper: fewer frames in --input"), "{err}");
    for bad in [0.0, -1.0, f64::NAN] {
        assert!(e.check_budget(Some(bad)).is_err());
    }
}

#[test]
fn render_job_summary_and_measurements_json_are_typed_library_results() {
    let tmp = tempfile::tempdir().unwrap();
    let (frames, out) = (tmp.path().join("frames"), tmp.path().join("measured"));
    let mut scene = glare::ellipsoid::paper_encoding_scene();
    scene.camera.frame_px = [192, 192];
    let text = ScheduleText {
        aspect: Some("1:1.2"),
        ..ScheduleText::default()
    };
    let settings = RenderSettings::default();
    let job = RenderJob::new(&scene, &settings, Schedule::parse(2, &text).unwrap()).unwrap();
    assert_eq!(job.estimate(), FrameWork::Render.estimate(2, 192 * 192));
    let t = tracker();
    let summary = job.run(&frames, Default::default(), false, &t).unwrap();
    assert_eq!(t.counts(), (2, 2));
    assert_eq!(
        (summary.rendered, summary.skipped, summary.frames.len()),
        (2, 0, 2)
    );
    assert_eq!(summary.lights, job.renderer.light_names());
    assert_eq!(summary.estimated_s, job.estimate().estimated_s);
    assert_eq!(
        summary.transfer_matrix,
        job.renderer.transfer_matrix().record()
    );
    let v = serde_json::to_value(&summary).unwrap();
    for key in [
        "out",
        "frames",
        "rendered",
        "skipped",
        "scene",
        "settings",
        "schedule",
        "lights",
        "transfer_matrix",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "render summary lacks {key}");
    }
    let text = summary.text();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3);
    assert!(
        lines[0].starts_with("rendered ") && lines[2].starts_with("2 frames (2 rendered, 0 kept)")
    );
    // measured with the truth file's matrix; measurements.json written by the library
    let truth = frames.join("frame_00000.truth.json");
    let setup = MeasureSetup::for_scene(&scene, Some(&truth), None).unwrap();
    assert_eq!(setup.matrix_origin, truth.display().to_string());
    let rec = Recording::open(&frames).unwrap();
    let t = tracker();
    let report = measure_recording(&setup, &rec, &out, true, false, &t).unwrap();
    assert_eq!(t.counts(), (2, 2));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join(JSON_FILE)).unwrap()).unwrap();
    assert_eq!(doc, serde_json::to_value(&report).unwrap());
    assert_eq!(doc["reused_frames"], 0);
    assert_eq!(doc["model"]["matrix"], truth.display().to_string());
    assert_eq!(doc["model"]["scene"], scene.name);
    assert_eq!(doc["frames"].as_array().unwrap().len(), 2);
    assert!(doc["outputs"][0]
        .as_str()
        .unwrap()
        .ends_with("measurements.csv"));
    for key in [
        "frame",
        "file",
        "glare_points",
        "delta_px",
        "aspect",
        "rotation_deg",
        "uncertainty",
        "flags",
        "contour",
        "mean_intensity",
        "clipped_pixels",
        "shape_model",
        "error",
    ] {
        assert!(doc["frames"][0].get(key).is_some(), "frame row lacks {key}");
    }
    let aspect = report.frames[1].shape.as_ref().map(|s| s.aspect);
    assert_eq!(doc["frames"][1]["aspect"].as_f64(), aspect);
    let again = measure_recording(&setup, &rec, &out, true, false, &tracker()).unwrap();
    assert_eq!(again.reused, 2);
    let table = again.table();
    assert_eq!(table.lines().count(), 4, "{table}");
    assert!(table.lines().nth(1).unwrap().starts_with("frame_00000"));
    assert!(table.contains(&format!("2 frames (2 reused) → {}", out.display())));
    // without a file: the scene's ASC matrix
    let asc = MeasureSetup::for_scene(&scene, None, None).unwrap();
    assert_eq!(asc.matrix_origin, "the scene's ASC matrix");
}
