//! Round trip: rendered frames of known shape, measured back (issue 11). Small frames keep the
//! suite fast; the 1024² default is exercised by the CLI tests and `glare render`.

use glare::imaging::{Frame, Recording};
use glare::measure::{measure_frame, measure_recording, MeasureSetup};
use glare::render::{FrameFormat, FrameParams, RenderSettings, Renderer};
use glare::scene::Scene;
use std::path::Path;

/// The paper's section 4.2 rig: red on the right, green on the left, both θ = 95°, Φ = 45°.
fn encoding_scene(frame_px: u32) -> Scene {
    let mut scene = glare::ellipsoid::paper_encoding_scene();
    scene.camera.frame_px = [frame_px, frame_px];
    scene
}

fn setup_for(renderer: &Renderer, scene: &Scene) -> MeasureSetup {
    MeasureSetup::new(scene, renderer.transfer_matrix().clone(), None).unwrap()
}

#[test]
fn ellipsoid_round_trip_recovers_points_and_shape_with_clipping() {
    let scene = encoding_scene(320);
    let settings = RenderSettings {
        lateral_irradiance: 40.0, // bright enough to clip the p = 0 spots (paper Fig. 7)
        seed: 7,
        ..RenderSettings::default()
    };
    let renderer = Renderer::new(&scene, &settings).unwrap();
    let setup = setup_for(&renderer, &scene);
    let mut clipped_frames = 0;
    for (k, &(aspect, phi)) in [(1.25, 20.0), (1.15, 75.0), (1.3, 130.0)]
        .iter()
        .enumerate()
    {
        let params = FrameParams {
            aspect,
            rotation_deg: phi,
            ..FrameParams::of_scene(&scene)
        };
        let frame = renderer.render(&params, k).unwrap();
        let m = measure_frame(&setup, "f", "f.png", &frame.frame);
        assert!(m.error.is_none(), "{m:?}");
        for t in &frame.truth.glare_points {
            let near = m
                .glare_points
                .iter()
                .filter(|p| p.light == t.light && p.p == Some(t.p))
                .map(|p| (p.sensor_px[0] - t.sensor_px[0]).hypot(p.sensor_px[1] - t.sensor_px[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(
                near < 0.5,
                "A {aspect} φ {phi}: {} p={} off by {near} px",
                t.light,
                t.p
            );
        }
        let shape = m.shape.as_ref().expect("a shape");
        // within 2σ of the reported (1σ) uncertainty
        let (da, dphi) = (shape.aspect - aspect, shape.rotation_deg - phi);
        assert!(
            da.abs() <= 2.0 * shape.uncertainty_aspect,
            "A {} vs {aspect}: {shape:?}",
            shape.aspect
        );
        assert!(
            dphi.abs() <= 2.0 * shape.uncertainty_rotation_deg,
            "φ {} vs {phi}: {shape:?}",
            shape.rotation_deg
        );
        assert!(
            shape.uncertainty_aspect < 0.02 && shape.uncertainty_rotation_deg < 2.0,
            "{shape:?}"
        );
        let clipped_truth = frame.truth.clipped_pixels.iter().take(2).sum::<usize>() > 0;
        if clipped_truth {
            clipped_frames += 1;
            assert!(
                m.flags.iter().any(|f| f.starts_with("clipped_glare_point")),
                "{:?}",
                m.flags
            );
        }
        assert!(serde_json::to_string(&m).unwrap().find("NaN").is_none());
    }
    assert!(clipped_frames > 0, "the test needs clipped frames");
}

#[test]
fn unclipped_frame_has_no_clipping_flag() {
    let scene = encoding_scene(320);
    let settings = RenderSettings {
        lateral_irradiance: 2.0,
        ..RenderSettings::default()
    };
    let renderer = Renderer::new(&scene, &settings).unwrap();
    let setup = setup_for(&renderer, &scene);
    let params = FrameParams {
        aspect: 1.2,
        rotation_deg: 40.0,
        ..FrameParams::of_scene(&scene)
    };
    let frame = renderer.render(&params, 0).unwrap();
    assert_eq!(frame.truth.clipped_pixels, vec![0, 0, 0]);
    let m = measure_frame(&setup, "f", "f.png", &frame.frame);
    assert!(!m.flags.iter().any(|f| f.contains("clip")), "{:?}", m.flags);
    assert!(m.shape.is_some(), "{:?}", m.flags);
}

#[test]
fn empty_and_glare_free_frames_give_flagged_rows() {
    let scene = encoding_scene(256);
    let renderer = Renderer::new(&scene, &RenderSettings::default()).unwrap();
    let setup = setup_for(&renderer, &scene);
    // no drop: a uniform background
    let flat = Frame::new(256, 256, 3, 16, vec![20_000u16; 256 * 256 * 3]).unwrap();
    let m = measure_frame(&setup, "flat", "flat.png", &flat);
    assert!(m.flags.iter().any(|f| f == "no_drop"), "{:?}", m.flags);
    assert!(m.shape.is_none() && m.glare_points.is_empty());
    // all black
    let black = Frame::new(256, 256, 3, 16, vec![0u16; 256 * 256 * 3]).unwrap();
    let m = measure_frame(&setup, "black", "black.png", &black);
    assert!(m.flags.iter().any(|f| f == "no_drop"), "{:?}", m.flags);
    // a drop without lateral lights
    let dark = RenderSettings {
        lateral_irradiance: 0.0,
        ..RenderSettings::default()
    };
    let renderer = Renderer::new(&scene, &dark).unwrap();
    let frame = renderer.render(&FrameParams::of_scene(&scene), 0).unwrap();
    let m = measure_frame(&setup, "dark", "dark.png", &frame.frame);
    assert!(m.silhouette.is_some());
    for light in ["red", "green"] {
        assert!(
            m.flags.contains(&format!("no_glare_point:{light}")),
            "{:?} {:?}",
            m.flags,
            m.glare_points
        );
    }
    assert!(m.shape.is_none());
    // a frame the correction cannot take (one channel)
    let gray = Frame::new(256, 256, 1, 16, vec![1000u16; 256 * 256]).unwrap();
    let m = measure_frame(&setup, "gray", "gray.png", &gray);
    assert_eq!(m.flags, vec!["unreadable".to_string()]);
    assert!(m.error.as_deref().is_some_and(|e| e.contains("channels")));
}

fn file_digest(path: &Path) -> (u64, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap();
    let meta = std::fs::metadata(path).unwrap();
    (meta.len(), bytes)
}

#[test]
fn a_recording_with_corrupt_and_empty_files_keeps_the_other_frames_and_is_not_modified() {
    let dir = std::env::temp_dir().join(format!("glare-measure-{}", std::process::id()));
    let (input, out) = (dir.join("in"), dir.join("out"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&input).unwrap();
    let scene = encoding_scene(256);
    let renderer = Renderer::new(&scene, &RenderSettings::default()).unwrap();
    let params = FrameParams {
        aspect: 1.2,
        rotation_deg: 30.0,
        ..FrameParams::of_scene(&scene)
    };
    let sequence = [params.clone(), params];
    let report = glare::render::render_sequence(
        &renderer,
        &sequence,
        &input,
        FrameFormat::Png,
        false,
        &glare::progress::Silent,
    )
    .unwrap();
    assert_eq!(report.rendered, 2);
    std::fs::write(input.join("frame_00002.png"), b"not a png").unwrap();
    std::fs::write(input.join("frame_00003.png"), b"").unwrap();
    let recording = Recording::open(&input).unwrap();
    let files = recording.files.clone();
    assert_eq!(files.len(), 4);
    let before: Vec<_> = files.iter().map(|f| file_digest(f)).collect();
    let setup = setup_for(&renderer, &scene);
    let first = measure_recording(
        &setup,
        &recording,
        &out,
        true,
        true,
        &glare::progress::Silent,
    )
    .unwrap();
    let flags: Vec<_> = first.frames.iter().map(|m| m.flags.clone()).collect();
    assert!(
        first.frames[0].shape.is_some() && first.frames[1].shape.is_some(),
        "{flags:?}"
    );
    for m in &first.frames[2..] {
        assert_eq!(m.flags, vec!["unreadable".to_string()]);
        assert!(
            m.error.as_deref().is_some_and(|e| e.contains(&m.frame)),
            "{:?}",
            m.error
        );
    }
    let csv = std::fs::read_to_string(out.join("measurements.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    assert!(out.join("overlays/frame_00000.png").is_file() && out.join("aspect.png").is_file());
    // resume: every frame reused, same results
    let again = measure_recording(
        &setup,
        &recording,
        &out,
        true,
        true,
        &glare::progress::Silent,
    )
    .unwrap();
    assert_eq!(again.reused, 4);
    for (a, b) in again.frames.iter().zip(&first.frames) {
        assert_eq!(
            (&a.frame, &a.flags, &a.error),
            (&b.frame, &b.flags, &b.error)
        );
        let (sa, sb) = (
            a.shape.as_ref().map(|s| s.aspect),
            b.shape.as_ref().map(|s| s.aspect),
        );
        assert!(
            sa.zip(sb).is_none_or(|(x, y)| (x - y).abs() < 1e-12),
            "{sa:?} {sb:?}"
        );
    }
    let after: Vec<_> = files.iter().map(|f| file_digest(f)).collect();
    assert_eq!(before, after, "inputs modified");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn tiff_frames_8_and_16_bit_and_multi_page_are_measured() {
    let dir = tempfile::tempdir().unwrap();
    let (rendered, pages, out) = (
        dir.path().join("tiff"),
        dir.path().join("pages"),
        dir.path().join("out"),
    );
    let scene = encoding_scene(256);
    let renderer = Renderer::new(&scene, &RenderSettings::default()).unwrap();
    let params: Vec<FrameParams> = [(1.2, 30.0), (1.3, 60.0)]
        .iter()
        .map(|&(aspect, rotation_deg)| FrameParams {
            aspect,
            rotation_deg,
            ..FrameParams::of_scene(&scene)
        })
        .collect();
    glare::render::render_sequence(
        &renderer,
        &params,
        &rendered,
        FrameFormat::Tiff,
        false,
        &glare::progress::Silent,
    )
    .unwrap();
    let frames: Vec<Frame> = (0..2)
        .map(|k| glare::imaging::read_frame(&rendered.join(format!("frame_{k:05}.tiff"))).unwrap())
        .collect();
    assert!(frames
        .iter()
        .all(|f| f.bit_depth() == 16 && f.channels() == 3));
    // one multi-page TIFF of both frames, and an 8-bit copy of the first
    std::fs::create_dir_all(&pages).unwrap();
    glare::imaging::write_tiff_pages(&pages.join("seq.tiff"), &frames).unwrap();
    let eight: Vec<u16> = frames[0].data().iter().map(|&v| v >> 8).collect();
    let eight = Frame::new(256, 256, 3, 8, eight).unwrap();
    glare::imaging::write_frame(&pages.join("eight.tif"), &eight).unwrap();
    let setup = setup_for(&renderer, &scene);
    let direct = measure_recording(
        &setup,
        &Recording::open(&rendered).unwrap(),
        &out.join("a"),
        false,
        false,
        &glare::progress::Silent,
    )
    .unwrap();
    let paged = measure_recording(
        &setup,
        &Recording::open(&pages).unwrap(),
        &out.join("b"),
        false,
        false,
        &glare::progress::Silent,
    )
    .unwrap();
    let names: Vec<&str> = paged.frames.iter().map(|m| m.frame.as_str()).collect();
    assert_eq!(names, ["eight", "seq.00000", "seq.00001"]);
    for (m, (a, phi)) in direct.frames.iter().zip([(1.2, 30.0), (1.3, 60.0)]) {
        let s = m.shape.as_ref().unwrap_or_else(|| panic!("{:?}", m.flags));
        assert!(
            (s.aspect - a).abs() < 0.02 && (s.rotation_deg - phi).abs() < 2.0,
            "{s:?}"
        );
    }
    // the pages measure as the single files; the 8-bit frame within 0.5 px
    for (p, d) in paged.frames[1..].iter().zip(&direct.frames) {
        assert_eq!(p.glare_points, d.glare_points);
    }
    for (e, d) in paged.frames[0]
        .glare_points
        .iter()
        .zip(&direct.frames[0].glare_points)
    {
        let off = (e.sensor_px[0] - d.sensor_px[0]).hypot(e.sensor_px[1] - d.sensor_px[1]);
        assert!(e.light == d.light && off < 0.5, "{e:?} {d:?}");
    }
}

#[test]
fn sessile_cap_round_trip_recovers_substrate_axis_points_and_shape() {
    // the paper's rig: 2 mm water drop on SiOx, γ = 80°
    let mut scene = Scene::paper_rig();
    scene.camera.frame_px = [320, 320];
    let settings = RenderSettings {
        lateral_irradiance: 8.0,
        seed: 3,
        ..RenderSettings::default()
    };
    let renderer = Renderer::new(&scene, &settings).unwrap();
    let setup = setup_for(&renderer, &scene);
    for (k, &(aspect, phi)) in [(1.0, 0.0), (1.25, 30.0), (1.2, 115.0)].iter().enumerate() {
        let params = FrameParams {
            aspect,
            rotation_deg: phi,
            ..FrameParams::of_scene(&scene)
        };
        let frame = renderer.render(&params, k).unwrap();
        let truth = &frame.truth;
        // the cap's p = 0 points; the backlight's p = 1 is hidden by the base (z < z_s)
        assert_eq!(truth.glare_points.len(), 2, "{:?}", truth.glare_points);
        let m = measure_frame(&setup, "f", "f.png", &frame.frame);
        assert!(
            !m.flags
                .iter()
                .any(|f| f.starts_with("no_") || f.contains("border")),
            "{:?}",
            m.flags
        );
        let sil = m.silhouette.as_ref().unwrap();
        let v_sub = truth.contour.substrate_v_px.unwrap();
        assert!(
            (sil.substrate_v_px.unwrap() - v_sub).abs() < 0.3,
            "{sil:?} vs {v_sub}"
        );
        assert!(
            (sil.axis_u_px - truth.contour.axis_u_px).abs() < 0.2,
            "{sil:?}"
        );
        assert!(
            (sil.centre_v_px - truth.contour.centre_v_px).abs() < 0.3,
            "{sil:?}"
        );
        for t in &truth.glare_points {
            let p = m
                .glare_points
                .iter()
                .find(|p| p.light == t.light && p.p == Some(t.p))
                .unwrap_or_else(|| panic!("{} missing: {:?}", t.light, m.glare_points));
            let off = (p.sensor_px[0] - t.sensor_px[0]).hypot(p.sensor_px[1] - t.sensor_px[1]);
            assert!(off < 0.5, "A {aspect} φ {phi}: {} off by {off} px", t.light);
        }
        let shape = m.shape.as_ref().expect("a shape");
        assert!(
            (shape.aspect - aspect).abs() <= 2.0 * shape.uncertainty_aspect.max(0.002),
            "A {aspect}: {shape:?}"
        );
        if aspect > 1.0 {
            let dphi = shape.rotation_deg - phi;
            assert!(
                dphi.abs() <= 2.0 * shape.uncertainty_rotation_deg,
                "φ {phi}: {shape:?}"
            );
        }
    }
}
