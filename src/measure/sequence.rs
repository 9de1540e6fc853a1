//! A recording measured frame by frame: parallel, resumable (each frame's result is kept in
//! `DIR/frames/<stem>.json`, written atomically, and reused when the input file is unchanged),
//! inputs only read; `measurements.csv`, the JSON document and the plots over frames.

use super::frame::{measure_frame, FrameMeasurement, MeasureSetup};
use super::report::{MeasureModel, JSON_FILE};
use crate::error::{GlareError, Result};
use crate::imaging::{write_atomic, FrameInput, FrameRef, Recording};
use crate::plot::{self, Figure, ImageFormat, Series};
use crate::progress::Progress;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// Name of the table of results.
pub const CSV_FILE: &str = "measurements.csv";

/// What a measured recording produced; serialised as `measurements.json` (see
/// [`super::report`]).
#[derive(Debug, Clone)]
pub struct MeasureReport {
    /// One row per frame, in recording order (file, page).
    pub frames: Vec<FrameMeasurement>,
    /// Frames taken from an earlier run.
    pub reused: usize,
    /// The CSV and the plots written (`outputs`).
    pub files: Vec<PathBuf>,
    /// The output directory.
    pub out_dir: PathBuf,
    pub model: MeasureModel,
    pub elapsed_s: f64,
}

/// What the measurement of a frame depends on besides the file: the scene, the matrix, the
/// saturation level and the program version (FNV-1a of their JSON), so that a changed setup
/// measures the frames again.
fn setup_key(setup: &MeasureSetup) -> String {
    let text = json!({
        "scene": setup.scene,
        "matrix": setup.matrix.to_json(),
        "saturation": setup.saturation,
        "version": env!("CARGO_PKG_VERSION"),
    })
    .to_string();
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    });
    format!("{hash:016x}")
}

/// A fingerprint of an input file (size and modification time) for resuming.
fn fingerprint(p: &Path) -> String {
    std::fs::metadata(p)
        .map(|m| {
            let t = m
                .modified()
                .ok()
                .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok());
            format!("{}:{}", m.len(), t.map_or(0, |d| d.as_nanos()))
        })
        .unwrap_or_default()
}

/// Measures every frame of `recording` (PNG/TIFF files, every page of a multi-page TIFF) into
/// `out_dir`, in parallel and streaming; writes the CSV, the plots, `measurements.json` and,
/// per frame, `frames/<name>.json` (reused when `resume` and the input file and setup are
/// unchanged). A frame that cannot be read gets a flagged row; the others go on. `progress`
/// counts frames (the total is announced first).
pub fn measure_recording(
    setup: &MeasureSetup,
    recording: &Recording,
    out_dir: &Path,
    resume: bool,
    overlays: bool,
    progress: &dyn Progress,
) -> Result<MeasureReport> {
    let start = Instant::now();
    progress.add_work(recording.frame_count() as u64);
    let cache = out_dir.join("frames");
    let mut dirs = vec![cache.clone()];
    if overlays {
        dirs.push(out_dir.join("overlays"));
    }
    for dir in &dirs {
        std::fs::create_dir_all(dir).map_err(|e| GlareError::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
    }
    let key = setup_key(setup);
    let prints: Vec<String> = recording.files.iter().map(|p| fingerprint(p)).collect();
    let print_of = |r: &FrameRef| format!("{}/{}/{key}", prints[r.file_index], r.page);
    let cached = |name: &str, print: &str| -> Option<FrameMeasurement> {
        let text = std::fs::read_to_string(cache.join(format!("{name}.json"))).ok()?;
        let v: Value = serde_json::from_str(&text).ok()?;
        (v["input_fingerprint"] == json!(print))
            .then(|| serde_json::from_value(v["measurement"].clone()).ok())
            .flatten()
    };
    // the skip test sees only the name: find the frame's file by the name's stem
    let skip = |name: &str| {
        resume
            && recording.files.iter().enumerate().any(|(i, f)| {
                let page = name
                    .strip_prefix(&format!("{}.", file_stem(f)))
                    .and_then(|p| p.parse::<usize>().ok());
                let page = if name == file_stem(f) { Some(0) } else { page };
                page.is_some_and(|page| {
                    cached(name, &format!("{}/{page}/{key}", prints[i])).is_some()
                })
            })
    };
    let results: Mutex<Vec<(FrameRef, FrameMeasurement, bool)>> = Mutex::new(Vec::new());
    let failure: Mutex<Option<GlareError>> = Mutex::new(None);
    recording.for_each_frame(&skip, |r, input| {
        let print = print_of(&r);
        let file = r.path.display().to_string();
        let outcome = match input {
            FrameInput::Skipped => cached(&r.name, &print).map(|m| Ok((m, true))),
            FrameInput::Read(read) => Some((|| {
                let m = match read {
                    Err(e) => FrameMeasurement::unreadable(&r.name, &file, &e.to_string()),
                    Ok(frame) => {
                        let m = measure_frame(setup, &r.name, &file, &frame);
                        if overlays {
                            let png = super::overlay::overlay_png(setup, &frame, &m, 2)?;
                            let path = out_dir.join("overlays").join(format!("{}.png", r.name));
                            write_atomic(&path, &png)?;
                        }
                        m
                    }
                };
                let doc = json!({ "input_fingerprint": print, "measurement": m });
                let text = serde_json::to_string(&doc).unwrap_or_default();
                write_atomic(&cache.join(format!("{}.json", r.name)), text.as_bytes())?;
                Ok((m, false))
            })()),
        };
        match outcome {
            Some(Ok((m, reused))) => {
                if let Ok(mut v) = results.lock() {
                    v.push((r, m, reused));
                }
            }
            Some(Err(e)) => {
                if let Ok(mut f) = failure.lock() {
                    f.get_or_insert(e);
                }
            }
            // the cache went away between the skip test and now
            None => {
                if let Ok(mut f) = failure.lock() {
                    f.get_or_insert(GlareError::invalid(
                        "resume data",
                        cache.join(format!("{}.json", r.name)).display(),
                        "a cached measurement that stays while measuring (run with --fresh)",
                    ));
                }
            }
        }
        progress.work_done(1);
    });
    if let Some(e) = failure.into_inner().ok().flatten() {
        return Err(e);
    }
    let mut results = results.into_inner().unwrap_or_default();
    results.sort_by_key(|(r, _, _)| (r.file_index, r.page));
    let reused = results.iter().filter(|r| r.2).count();
    // (A, φ) of the truth files beside rendered single-image frames, for the plots
    let truth: Vec<Option<(f64, f64)>> = results
        .iter()
        .map(|(r, _, _)| {
            let path = r.path.with_extension("truth.json");
            let v: Value = serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
            (r.name == file_stem(&r.path))
                .then(|| Some((v["aspect"].as_f64()?, v["rotation_deg"].as_f64()?)))
                .flatten()
        })
        .collect();
    let frames: Vec<FrameMeasurement> = results.into_iter().map(|r| r.1).collect();
    let mut files = vec![out_dir.join(CSV_FILE)];
    write_atomic(&files[0], csv_table(setup, &frames).as_bytes())?;
    for (name, fig) in figures(setup, &frames, &truth)
        .into_iter()
        .filter(|(_, f)| !f.series.is_empty())
    {
        let path = out_dir.join(name);
        write_atomic(&path, &plot::render(&fig, ImageFormat::Png)?)?;
        files.push(path);
    }
    let mut report = MeasureReport {
        frames,
        reused,
        files,
        out_dir: out_dir.to_path_buf(),
        model: MeasureModel {
            matrix: setup.matrix_origin.clone(),
            saturation: setup.saturation,
            scene: setup.scene.name.clone(),
        },
        elapsed_s: 0.0,
    };
    report.elapsed_s = start.elapsed().as_secs_f64();
    write_atomic(
        &out_dir.join(JSON_FILE),
        report.to_json_string()?.as_bytes(),
    )?;
    Ok(report)
}

fn file_stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default()
}

fn lights(setup: &MeasureSetup) -> Vec<String> {
    setup
        .scene
        .lights
        .iter()
        .map(|l| l.name.clone())
        .chain([setup.scene.backlight.name.clone()])
        .collect()
}

/// One row per frame.
fn csv_table(setup: &MeasureSetup, frames: &[FrameMeasurement]) -> String {
    let names = lights(setup);
    let mut out = String::from("frame,axis_u_px,centre_v_px,width_px,height_px");
    for n in &names {
        let _ = write!(
            out,
            ",{n}_u_px,{n}_v_px,{n}_p,{n}_intensity,delta_{n}_px,mean_{n}"
        );
    }
    out.push_str(",aspect,rotation_deg,aspect_uncertainty,rotation_uncertainty_deg,residual_px,clipped_pixels,flags,error\n");
    let f = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
    for m in frames {
        let s = m.silhouette.as_ref();
        let _ = write!(
            out,
            "{},{},{},{},{}",
            m.frame,
            f(s.map(|s| s.axis_u_px)),
            f(s.map(|s| s.centre_v_px)),
            f(s.map(|s| s.width_px)),
            f(s.map(|s| s.height_px))
        );
        for n in &names {
            let main = m
                .glare_points
                .iter()
                .find(|p| &p.light == n && matches!(p.p, Some(0) | Some(1)));
            let _ = write!(
                out,
                ",{},{},{},{},{},{}",
                f(main.map(|p| p.sensor_px[0])),
                f(main.map(|p| p.sensor_px[1])),
                main.and_then(|p| p.p)
                    .map_or(String::new(), |p| p.to_string()),
                f(main.map(|p| p.intensity)),
                f(m.delta_px.get(n).copied()),
                f(m.mean_intensity.get(n).copied()),
            );
        }
        let sh = m.shape.as_ref();
        let quote = |t: &str| format!("\"{}\"", t.replace('"', "'"));
        let _ = writeln!(
            out,
            ",{},{},{},{},{},{},{},{}",
            f(sh.map(|s| s.aspect)),
            f(sh.map(|s| s.rotation_deg)),
            f(sh.map(|s| s.uncertainty_aspect)),
            f(sh.map(|s| s.uncertainty_rotation_deg)),
            f(sh.map(|s| s.residual_px)),
            m.clipped_pixels,
            quote(&m.flags.join(";")),
            quote(m.error.as_deref().unwrap_or("")),
        );
    }
    out
}

/// Plots over frames: intensity per light (paper Fig. 11), Δ per light, (A, φ).
fn figures(
    setup: &MeasureSetup,
    frames: &[FrameMeasurement],
    truth: &[Option<(f64, f64)>],
) -> Vec<(String, Figure)> {
    let names = lights(setup);
    let color = |n: &str, i: usize| match n {
        "red" => plot::Rgb(200, 30, 30),
        "green" => plot::Rgb(20, 150, 40),
        "blue" => plot::Rgb(30, 60, 200),
        _ => plot::palette(i),
    };
    let series = |value: &dyn Fn(&FrameMeasurement, &str) -> Option<f64>| -> Vec<Series> {
        names
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let pts = frames
                    .iter()
                    .enumerate()
                    .filter_map(|(k, m)| value(m, n).map(|v| (k as f64, v)))
                    .collect();
                let mut s = Series::line(n.clone(), pts, color(n, i));
                if frames.len() < 30 {
                    s = Series::points(n.clone(), s.points, color(n, i));
                }
                s
            })
            .filter(|s| !s.points.is_empty())
            .collect()
    };
    let mut out = Vec::new();
    let mut fig = Figure::new(
        "Mean corrected intensity per light's image over the frames (paper Fig. 11)",
        "frame",
        "mean corrected intensity, counts",
    );
    fig.series = series(&|m, n| m.mean_intensity.get(n).copied());
    out.push(("intensity.png".to_string(), fig));
    let mut fig = Figure::new(
        "Glare-point intensity per light (summed over the spot)",
        "frame",
        "counts",
    );
    fig.series = series(&|m, n| {
        m.glare_points
            .iter()
            .find(|p| p.light == n && matches!(p.p, Some(0) | Some(1)))
            .map(|p| p.intensity)
    });
    out.push(("glare_intensity.png".to_string(), fig));
    let mut fig = Figure::new(
        "Δ: glare point − symmetry axis of the contour (paper Fig. 14b)",
        "frame",
        "Δ, px",
    );
    fig.series = series(&|m, n| m.delta_px.get(n).copied());
    out.push(("delta.png".to_string(), fig));
    let pts = |f: &dyn Fn(&super::ShapeEstimate) -> f64| -> Vec<(f64, f64)> {
        frames
            .iter()
            .enumerate()
            .filter_map(|(k, m)| m.shape.as_ref().map(|s| (k as f64, f(s))))
            .collect()
    };
    let truth_series = |k: usize, color: plot::Rgb| -> Vec<Series> {
        let pts: Vec<(f64, f64)> = truth
            .iter()
            .enumerate()
            .filter_map(|(i, t)| t.map(|t| (i as f64, if k == 0 { t.0 } else { t.1 })))
            .collect();
        if pts.is_empty() {
            Vec::new()
        } else {
            vec![Series::line("truth", pts, color)]
        }
    };
    let mut fig = Figure::new("Aspect ratio A from the ellipsoid inverse", "frame", "A");
    fig.series = vec![Series::points(
        "A measured",
        pts(&|s| s.aspect),
        plot::Rgb(40, 40, 40),
    )];
    fig.series.retain(|s| !s.points.is_empty());
    fig.series.extend(truth_series(0, plot::Rgb(200, 120, 0)));
    // at least ±0.01 around the values, so that the ticks are readable
    let ys = fig.series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
    let (lo, hi) = ys.fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
    if lo <= hi {
        let (mid, half) = (0.5 * (lo + hi), (0.5 * (hi - lo)).max(0.01) * 1.2);
        fig.y_range = Some((mid - half, mid + half));
    }
    out.push(("aspect.png".to_string(), fig));
    let mut fig = Figure::new(
        "Rotation φ from the ellipsoid inverse",
        "frame",
        "φ, degrees",
    );
    // φ is defined modulo 180°: shown on the branch nearest the truth where there is one
    let phi: Vec<(f64, f64)> = pts(&|s| s.rotation_deg)
        .into_iter()
        .map(|(k, p)| match truth.get(k as usize).copied().flatten() {
            Some((_, t)) => (k, p + 180.0 * ((t - p) / 180.0).round()),
            None => (k, p),
        })
        .collect();
    fig.series = vec![Series::points(
        "φ measured (mod 180°)",
        phi,
        plot::Rgb(120, 40, 160),
    )];
    fig.series.retain(|s| !s.points.is_empty());
    fig.series.extend(truth_series(1, plot::Rgb(200, 120, 0)));
    out.push(("rotation.png".to_string(), fig));
    out
}
