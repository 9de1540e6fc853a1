//! Logic moved out of `src/cli` (issue 8), tested as library calls: study file loading and
//! writing, the dispersion report, the sweep summary text, the shared defaults.

use glare::report::sweep::RunSummary;
use glare::scene::input::MediaChoice;
use glare::spectrum::{self, DispersionReport};
use glare::study::{self, StudyFile};
use std::path::Path;

const SMALL: &str = "name = \"small\"\nwavelength_nm = 632.0\ndiameter_mm = 0.05\n\
    orders = [0]\n[w]\nstart = -1.1\nstop = 1.1\nstep = 0.01\n[[panel]]\ntheta0_deg = 120.0\n";

#[test]
fn a_study_file_loads_and_writes_name_png_and_name_json() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("small.toml");
    std::fs::write(&file, SMALL).unwrap();
    let spec = StudyFile::load(&file).unwrap();
    assert_eq!((spec.name.as_str(), spec.panel.len()), ("small", 1));
    let result = study::run_study(&spec).unwrap();
    let out = tmp.path().join("plots");
    let started = std::time::Instant::now();
    let w = study::write_study(&spec, &result, "small.toml", &out, started).unwrap();
    assert_eq!(
        (w.png.clone(), w.json.clone()),
        (out.join("small.png"), out.join("small.json"))
    );
    let png = std::fs::read(&w.png).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&w.json).unwrap()).unwrap();
    assert_eq!(json, w.summary);
    assert_eq!(json["study_file"], "small.toml");
    assert_eq!(json["plot"], w.png.display().to_string());
    assert!(json["elapsed_s"].as_f64().unwrap() >= 0.0);
    // no temporaries left beside the outputs
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn a_missing_or_bad_study_file_names_the_path() {
    let e = StudyFile::load(Path::new("no/such/study.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no/such/study.toml") && e.contains("study file"),
        "{e}"
    );
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("bad.toml");
    std::fs::write(&file, "name = 3\n").unwrap();
    let e = StudyFile::load(&file).unwrap_err().to_string();
    assert!(e.contains(&file.display().to_string()), "{e}");
}

fn water_in_air() -> MediaChoice {
    MediaChoice {
        medium: "water-iapws".into(),
        surrounding: "air".into(),
        temperature_c: 20.0,
    }
}

#[test]
fn dispersion_report_compute_matches_band_dispersion() {
    let band = (623.5, 640.5);
    let r = DispersionReport::compute(
        &water_in_air(),
        band,
        "peak ± FWHM/2".into(),
        None,
        spectrum::DEFAULT_PMAX,
        21,
    )
    .unwrap();
    let water = glare::medium::model_by_name("water-iapws", 20.0).unwrap();
    let air = glare::medium::model_by_name("air", 20.0).unwrap();
    let d = spectrum::band_dispersion(water.as_ref(), air.as_ref(), band, 7, 21).unwrap();
    assert_eq!(r.dispersion, d);
    // paper section 4.3: the red LED's p = 1 dispersion is below 0.25°
    assert!(r.within_paper_bound);
    assert_eq!(r.band_definition, "peak ± FWHM/2");
}

#[test]
fn dispersion_report_names_a_bad_medium_and_temperature() {
    let mut media = water_in_air();
    media.medium = "unobtainium".into();
    let e = DispersionReport::compute(&media, (600.0, 610.0), "x".into(), None, 7, 9)
        .unwrap_err()
        .to_string();
    assert!(e.contains("unobtainium"), "{e}");
    let mut media = water_in_air();
    media.temperature_c = 1e4;
    let e = DispersionReport::compute(&media, (600.0, 610.0), "x".into(), None, 7, 9)
        .unwrap_err()
        .to_string();
    assert!(e.contains("temperature"), "{e}");
}

#[test]
fn sweep_summary_text() {
    let s = RunSummary {
        total_points: 12,
        shard_points: 6,
        already_done: 2,
        computed: 4,
        coefficient_sets: 1,
        plots: vec!["plots/visibility.png".into()],
        elapsed_s: 1.234,
    };
    let text = s.text("demo", Path::new("out"));
    assert_eq!(
        text,
        "demo: 4 of 6 points computed (2 already done), 1 coefficient sets, 1.23 s → \
         out/points.jsonl\nplot: out/plots/visibility.png\n"
    );
}

#[test]
fn library_defaults_read_back_as_valid_inputs() {
    use glare::hierarchy::{MODEL_STUDY_ORDERS, MODEL_STUDY_XS, MODEL_STUDY_Z_WINDOW};
    use glare::scene::text;
    let xs: Vec<f64> = text::list("x", MODEL_STUDY_XS, "x").unwrap();
    assert_eq!(xs, [1e3, 1e4, 1e5]);
    let orders: Vec<u32> = text::list("orders", MODEL_STUDY_ORDERS, "p").unwrap();
    assert_eq!(orders, [2, 3]);
    assert_eq!(text::lo_hi("z", MODEL_STUDY_Z_WINDOW).unwrap(), (-4.0, 3.0));
    let m = glare::scene::paper::WATER_IN_AIR_RED;
    let bows = glare::airy::airy_bows(m, 1e4, 3, glare::airy::DEFAULT_SUPERNUMERARIES);
    assert!(bows.is_ok(), "{bows:?}");
}
