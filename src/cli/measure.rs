//! `glare measure`: the paper's evaluation of real or rendered recordings. Parses, calls
//! `glare::measure`, presents.

use crate::cli::common::{self, Timer};
use crate::cli::render::{load_scene, progress_bar};
use anyhow::{Context, Result};
use clap::Args;
use glare::imaging::{write_atomic, Recording};
use glare::measure::{frames_json, measure_recording, MeasureSetup};
use glare::render::scene_transfer_matrix;
use glare::spectrum::TransferMatrix;
use serde_json::json;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct MeasureArgs {
    /// A frame file or a directory of frames (PNG or TIFF, 8- or 16-bit RGB; every page of a
    /// multi-page TIFF is a frame); only read.
    #[arg(long)]
    pub input: PathBuf,
    /// Transfer-matrix file (`glare crosstalk`/`calibrate` format, or a truth file, whose
    /// `transfer_matrix` is used); default: the ASC matrix of the scene's LEDs and the shipped
    /// camera and lens curves.
    #[arg(long)]
    pub matrix: Option<PathBuf>,
    /// Scene file (TOML) of the rig that recorded the frames; default: as `glare render`.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Output directory: measurements.csv, the plots and frames/<name>.json (resume data).
    #[arg(long)]
    pub out: PathBuf,
    /// A raw sample at or above this count is clipped (default: the bit depth's largest count).
    #[arg(long)]
    pub saturation: Option<u16>,
    /// Measure every frame again instead of reusing frames/<name>.json.
    #[arg(long)]
    pub fresh: bool,
    /// Also write overlays/<name>.png: the frame and each corrected image with contour and points.
    #[arg(long)]
    pub overlay: bool,
    /// Print the measurements as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: MeasureArgs) -> Result<()> {
    let timer = Timer::start();
    let scene = load_scene(args.scene.as_deref())?;
    let (matrix, origin) = match &args.matrix {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading matrix file {}", path.display()))?;
            let v: serde_json::Value = serde_json::from_str(&text)
                .with_context(|| format!("parsing matrix file {}", path.display()))?;
            let inner = v.get("transfer_matrix").map(|m| m.to_string());
            let name = path.display().to_string();
            let m = TransferMatrix::from_json_str(inner.as_deref().unwrap_or(&text), &name)?;
            (m, name)
        }
        None => (
            scene_transfer_matrix(&scene)?,
            "the scene's ASC matrix".into(),
        ),
    };
    let setup = MeasureSetup::new(&scene, matrix, args.saturation)?;
    let recording = Recording::open(&args.input)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating output directory {}", args.out.display()))?;
    let bar = progress_bar(recording.frame_count() as u64, "measuring");
    let report = measure_recording(
        &setup,
        &recording,
        &args.out,
        !args.fresh,
        args.overlay,
        &|| bar.inc(1),
    )?;
    bar.finish_and_clear();
    let mut doc = frames_json(&report);
    doc["model"] = json!({ "matrix": origin, "saturation": args.saturation, "scene": scene.name });
    doc["reused_frames"] = json!(report.reused);
    doc["outputs"] = json!(report.files);
    doc["elapsed_s"] = json!(timer.elapsed_s());
    let text = serde_json::to_string_pretty(&doc)?;
    write_atomic(&args.out.join("measurements.json"), text.as_bytes())?;
    if args.json {
        return common::print_json(&doc);
    }
    println!(
        "{:<16} {:>9} {:>9} {:>7} {:>7} {:>8}  flags",
        "frame", "axis_u", "A", "±A", "φ", "±φ"
    );
    let f = |v: Option<f64>, d: usize| v.map_or("-".into(), |v| format!("{v:.d$}"));
    for m in &report.frames {
        let s = m.shape.as_ref();
        println!(
            "{:<16} {:>9} {:>9} {:>7} {:>7} {:>8}  {}",
            m.frame,
            f(m.silhouette.as_ref().map(|s| s.axis_u_px), 2),
            f(s.map(|s| s.aspect), 3),
            f(s.map(|s| s.uncertainty_aspect), 3),
            f(s.map(|s| s.rotation_deg), 1),
            f(s.map(|s| s.uncertainty_rotation_deg), 1),
            m.flags.join(" ")
        );
    }
    println!(
        "{} frames ({} reused) → {} in {:.2} s",
        report.frames.len(),
        report.reused,
        args.out.display(),
        timer.elapsed_s()
    );
    Ok(())
}
