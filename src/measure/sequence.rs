//! A recording measured frame by frame: parallel, resumable (each frame's result is kept in
//! `DIR/frames/<stem>.json`, written atomically, and reused when the input file is unchanged),
//! inputs only read; `measurements.csv`, the JSON document and the plots over frames.

use super::frame::{measure_frame, FrameMeasurement, MeasureSetup};
use crate::error::{GlareError, Result};
use crate::plot::{self, Figure, ImageFormat, Series};
use crate::render::io::{read_png_rgb16, write_atomic};
use rayon::prelude::*;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Name of the table of results.
pub const CSV_FILE: &str = "measurements.csv";

/// The frames of `input`: the file itself, or a directory's `*.png` (not `*.truth.json`,
/// not hidden), in natural order.
pub fn list_frames(input: &Path) -> Result<Vec<PathBuf>> {
    let io = |e: std::io::Error| GlareError::Io {
        path: input.display().to_string(),
        message: e.to_string(),
    };
    if input.is_file() {
        return Ok(vec![input.to_path_buf()]);
    }
    if !input.is_dir() {
        return Err(GlareError::Io {
            path: input.display().to_string(),
            message: "no such file or directory".into(),
        });
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(input)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p
                .file_name()
                .map(|n| n.to_string_lossy().to_lowercase())
                .unwrap_or_default();
            p.is_file() && !name.starts_with('.') && (name.ends_with(".png"))
        })
        .collect();
    files.sort_by_key(|p| natural_key(p));
    if files.is_empty() {
        return Err(GlareError::invalid(
            "--input",
            input.display(),
            "a frame file or a directory with *.png frames",
        ));
    }
    Ok(files)
}

fn natural_key(p: &Path) -> Vec<(String, u64)> {
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let mut out = Vec::new();
    let mut text = String::new();
    let mut digits = String::new();
    for ch in name.chars() {
        if ch.is_ascii_digit() {
            digits.push(ch);
        } else {
            if !digits.is_empty() {
                out.push((
                    std::mem::take(&mut text),
                    digits.parse().unwrap_or(u64::MAX),
                ));
                digits.clear();
            }
            text.push(ch);
        }
    }
    out.push((text, digits.parse().unwrap_or(0)));
    out
}

/// What a measured recording produced.
#[derive(Debug, Clone)]
pub struct MeasureReport {
    pub frames: Vec<FrameMeasurement>,
    /// Frames taken from an earlier run.
    pub reused: usize,
    pub files: Vec<PathBuf>,
    pub elapsed_s: f64,
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default()
}

/// What the measurement of a frame depends on besides the file: the scene, the matrix, the
/// saturation level and the program version (FNV-1a of their JSON), so that a changed setup
/// measures the frames again.
fn setup_key(setup: &MeasureSetup) -> String {
    let text = json!({
        "scene": setup.scene,
        "matrix": setup.matrix.source,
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

/// Measures every frame of `inputs` into `out_dir`; writes the CSV, `measurements.json` and
/// the plots. `on_frame` is called once per finished frame.
pub fn measure_recording(
    setup: &MeasureSetup,
    inputs: &[PathBuf],
    out_dir: &Path,
    resume: bool,
    overlays: bool,
    on_frame: &(dyn Fn() + Sync),
) -> Result<MeasureReport> {
    let start = Instant::now();
    let cache = out_dir.join("frames");
    if overlays {
        let dir = out_dir.join("overlays");
        std::fs::create_dir_all(&dir).map_err(|e| GlareError::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
    }
    std::fs::create_dir_all(&cache).map_err(|e| GlareError::Io {
        path: cache.display().to_string(),
        message: e.to_string(),
    })?;
    let key = setup_key(setup);
    let results: Vec<(FrameMeasurement, bool)> = inputs
        .par_iter()
        .map(|path| {
            let name = stem(path);
            let file = path.display().to_string();
            let cached = cache.join(format!("{name}.json"));
            let print = format!("{}/{key}", fingerprint(path));
            if resume {
                if let Some(m) = std::fs::read_to_string(&cached)
                    .ok()
                    .and_then(|t| serde_json::from_str::<Value>(&t).ok())
                    .filter(|v| v["input_fingerprint"] == json!(print))
                    .and_then(|v| {
                        serde_json::from_value::<FrameMeasurement>(v["measurement"].clone()).ok()
                    })
                {
                    on_frame();
                    return Ok((m, true));
                }
            }
            let m = match read_png_rgb16(path) {
                Ok((w, h, data)) => {
                    let m = measure_frame(setup, &name, &file, w, h, &data);
                    if overlays {
                        let png = super::overlay::overlay_png(setup, w, h, &data, &m, 2)?;
                        write_atomic(&out_dir.join("overlays").join(format!("{name}.png")), &png)?;
                    }
                    m
                }
                Err(e) => FrameMeasurement::unreadable(&name, &file, &e.to_string()),
            };
            let doc = json!({ "input_fingerprint": print, "measurement": m });
            write_atomic(
                &cached,
                serde_json::to_string(&doc).unwrap_or_default().as_bytes(),
            )?;
            on_frame();
            Ok((m, false))
        })
        .collect::<Result<_>>()?;
    let reused = results.iter().filter(|r| r.1).count();
    let frames: Vec<FrameMeasurement> = results.into_iter().map(|r| r.0).collect();
    let mut files = vec![out_dir.join(CSV_FILE)];
    write_atomic(&files[0], csv_table(setup, &frames).as_bytes())?;
    // (A, φ) of the truth files beside rendered frames, for the plots
    let truth: Vec<Option<(f64, f64)>> = inputs
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p.with_extension("truth.json")).ok()?;
            let v: Value = serde_json::from_str(&text).ok()?;
            Some((v["aspect"].as_f64()?, v["rotation_deg"].as_f64()?))
        })
        .collect();
    for (name, fig) in figures(setup, &frames, &truth)
        .into_iter()
        .filter(|(_, f)| !f.series.is_empty())
    {
        let path = out_dir.join(name);
        write_atomic(&path, &plot::render(&fig, ImageFormat::Png)?)?;
        files.push(path);
    }
    Ok(MeasureReport {
        frames,
        reused,
        files,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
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

/// The JSON document of `--json`: `frames` with the keys (and more).
pub fn frames_json(report: &MeasureReport) -> Value {
    let frames: Vec<Value> = report
        .frames
        .iter()
        .map(|m| {
            json!({
                "frame": m.frame,
                "file": m.file,
                "glare_points": m.glare_points.iter().map(|p| json!({
                    "light": p.light, "p": p.p, "sensor_px": p.sensor_px,
                    "intensity": p.intensity, "peak": p.peak, "clipped": p.clipped,
                })).collect::<Vec<_>>(),
                "delta_px": m.delta_px,
                "aspect": m.shape.as_ref().map(|s| s.aspect),
                "rotation_deg": m.shape.as_ref().map(|s| s.rotation_deg),
                "uncertainty": {
                    "aspect": m.shape.as_ref().map(|s| s.uncertainty_aspect),
                    "rotation_deg": m.shape.as_ref().map(|s| s.uncertainty_rotation_deg),
                },
                "residual_px": m.shape.as_ref().map(|s| s.residual_px),
                "flags": m.flags,
                "contour": m.silhouette.as_ref().map(|s| json!({
                    "axis_u_px": s.axis_u_px, "centre_v_px": s.centre_v_px,
                    "width_px": s.width_px, "height_px": s.height_px, "points": s.contour_px.len(),
                })),
                "mean_intensity": m.mean_intensity,
                "clipped_pixels": m.clipped_pixels,
                "shape_model": m.shape.as_ref().map(|s| s.statement.clone()),
                "error": m.error,
            })
        })
        .collect();
    json!({ "frames": frames })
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
    out.push(("aspect.png".to_string(), fig));
    let mut fig = Figure::new(
        "Rotation φ from the ellipsoid inverse",
        "frame",
        "φ, degrees",
    );
    fig.series = vec![Series::points(
        "φ measured",
        pts(&|s| s.rotation_deg),
        plot::Rgb(120, 40, 160),
    )];
    fig.series.retain(|s| !s.points.is_empty());
    fig.series.extend(truth_series(1, plot::Rgb(200, 120, 0)));
    out.push(("rotation.png".to_string(), fig));
    out
}
