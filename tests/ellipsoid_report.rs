//! The text and files of `glare ellipsoid forward|inverse|sweep`, built by the library.

use glare::ellipsoid::{
    self as el, paper_encoding_scene, EllipsoidRig, EllipsoidShape, ForwardOptions, Measurement,
};
use glare::geometry::{LightPosition, Side};

fn rig() -> EllipsoidRig {
    EllipsoidRig::from_scene(&paper_encoding_scene()).unwrap()
}

#[test]
fn forward_table_has_one_line_per_glare_point_with_its_numbers() {
    let f = rig()
        .forward(EllipsoidShape::new(1.3, 30.0), &ForwardOptions::default())
        .unwrap();
    let table = f.table();
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 2 + f.glare_points.len() + f.rejected.len());
    assert!(
        lines[0].starts_with("ellipsoid A = 1.3, φ = 30°"),
        "{}",
        lines[0]
    );
    for (g, line) in f.glare_points.iter().zip(&lines[2..]) {
        assert!(line.starts_with(&g.light), "{line}");
        assert!(line.contains(&format!("{:.3}", g.delta_px)), "{line}");
        assert!(
            line.contains(&format!("{:.4}", g.cross_section_mm2_per_sr)),
            "{line}"
        );
    }
}

#[test]
fn forward_table_lists_rejected_lights() {
    let mut rig = rig();
    // a light directly behind the drop (Θ = 0): its reflection grazes the rim
    rig.lights[0].position = LightPosition::new(0.0, 0.0, Side::Right).unwrap();
    let f = rig
        .forward(EllipsoidShape::new(1.2, 20.0), &ForwardOptions::default())
        .unwrap();
    assert!(!f.rejected.is_empty());
    let table = f.table();
    assert!(
        table.contains("red      0  no glare point (LightBehindDrop): "),
        "{table}"
    );
}

#[test]
fn inverse_text_is_the_statement_then_each_solution() {
    let rig = rig();
    let truth = rig
        .forward(EllipsoidShape::new(1.2, 40.0), &ForwardOptions::default())
        .unwrap();
    let measurements: Vec<Measurement> = ["red", "green"]
        .iter()
        .map(|l| Measurement {
            light: l.to_string(),
            delta_px: truth.point(l).unwrap().delta_px,
            height_px: None,
        })
        .collect();
    let r = el::inverse(&rig, &measurements, el::InverseOptions::default()).unwrap();
    let text = r.table();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], r.statement);
    assert_eq!(lines.len(), 1 + r.solutions.len());
    assert!(lines[1].contains(&format!("A = {:.6}", r.solutions[0].aspect)));
    assert!(lines[1].contains("fits: true"), "{}", lines[1]);
}

#[test]
fn sweep_text_and_data_file() {
    let rig = rig();
    let r = el::sweep(&rig, &[1.0, 1.2], &[0.0, 45.0, 90.0], None).unwrap();
    let text = r.table();
    assert_eq!(text.lines().count(), r.lights.len());
    for (light, line) in r.lights.iter().zip(text.lines()) {
        assert!(line.starts_with(&light.name));
        assert!(line.contains(&format!(
            "max |Δ| = {:.3} px over 2 A × 3 φ",
            light.max_abs_delta_px
        )));
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sub/data.json");
    el::write_sweep_data(&path, &r).unwrap();
    let back: el::SweepResult =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(back, r);
    // a NaN is refused (serde_json would write null) and no file is left
    let mut bad = r.clone();
    bad.lights[0].max_abs_delta_px = f64::NAN;
    let nan_path = dir.path().join("nan.json");
    let e = el::write_sweep_data(&nan_path, &bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("max_abs_delta_px"), "{e}");
    assert!(!nan_path.exists());
    let plot = dir.path().join("p.svg");
    el::write_sweep_plot(&plot, &r, true, &[]).unwrap();
    assert!(std::fs::read_to_string(&plot).unwrap().contains("<svg"));
}

#[test]
fn measurements_pair_each_delta_with_its_height() {
    use glare::ellipsoid::Measurement;
    let m =
        Measurement::from_lights(&[("red", Some(2.5), Some(-1.0)), ("green", Some(-3.0), None)])
            .unwrap();
    assert_eq!(m.len(), 2);
    assert_eq!(
        (m[0].light.as_str(), m[0].delta_px, m[0].height_px),
        ("red", 2.5, Some(-1.0))
    );
    assert_eq!((m[1].light.as_str(), m[1].height_px), ("green", None));
    // a light without Δ is left out; a height without Δ is refused naming its field
    assert!(Measurement::from_lights(&[("red", None, None)])
        .unwrap()
        .is_empty());
    let msg = Measurement::from_lights(&[("green", None, Some(1.0))])
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("height-green") && msg.contains("--delta-green"),
        "{msg}"
    );
}
