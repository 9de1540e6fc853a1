//! `glare measure`: the paper's evaluation of real or rendered recordings. Parses, calls
//! `glare::measure`, presents.

use crate::cli::common::{self, Timer};
use crate::cli::render::progress_bar;
use anyhow::{Context, Result};
use clap::Args;
use glare::measure::{frames_json, list_frames, measure_recording, CorrectionMatrix, MeasureSetup};
use glare::render::scene_transfer_matrix;
use glare::scene::Scene;
use serde_json::json;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct MeasureArgs {
    /// A frame file or a directory of frames (16-bit or 8-bit RGB PNG); only read.
    #[arg(long)]
    pub input: PathBuf,
    /// Transfer-matrix file (`glare crosstalk`/`calibrate` format, or a truth file's
    /// `transfer_matrix`); default: the ASC matrix of the scene's LEDs and camera.
    #[arg(long)]
    pub matrix: Option<PathBuf>,
    /// Scene file (TOML) of the rig that recorded the frames; default: the paper's section 4.2 rig (as `glare render`).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Output directory: measurements.csv, the plots and frames/<stem>.json (resume data).
    #[arg(long)]
    pub out: PathBuf,
    /// A raw sample at or above this stored value is clipped.
    #[arg(long, default_value_t = 65535)]
    pub saturation: u16,
    /// Measure every frame again instead of reusing frames/<stem>.json.
    #[arg(long)]
    pub fresh: bool,
    /// Also write overlays/<stem>.png: the frame and each corrected image with contour and points.
    #[arg(long)]
    pub overlay: bool,
    /// Print the measurements as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: MeasureArgs) -> Result<()> {
    let timer = Timer::start();
    let scene = match &args.scene {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading scene file {}", path.display()))?;
            Scene::from_toml(&text, &path.display().to_string())?
        }
        None => glare::ellipsoid::paper_encoding_scene(),
    };
    let (matrix_json, origin) = match &args.matrix {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading matrix file {}", path.display()))?;
            let mut v: serde_json::Value = serde_json::from_str(&text)
                .with_context(|| format!("parsing matrix file {}", path.display()))?;
            if v.get("transfer_matrix").is_some() {
                v = v["transfer_matrix"].take();
            }
            (v, path.display().to_string())
        }
        None => (
            scene_transfer_matrix(&scene)?,
            "the scene's ASC matrix".to_string(),
        ),
    };
    let matrix = CorrectionMatrix::from_matrix_json(&matrix_json, &origin)?;
    let setup = MeasureSetup::new(&scene, matrix, args.saturation)?;
    let inputs = list_frames(&args.input)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating output directory {}", args.out.display()))?;
    let bar = progress_bar(inputs.len() as u64, "measuring");
    let report = measure_recording(
        &setup,
        &inputs,
        &args.out,
        !args.fresh,
        args.overlay,
        &|| bar.inc(1),
    )?;
    bar.finish_and_clear();
    let mut doc = frames_json(&report);
    doc["model"] = json!({
        "matrix": origin,
        "saturation": args.saturation,
        "scene": scene.name,
    });
    doc["reused_frames"] = json!(report.reused);
    doc["outputs"] = json!(report.files);
    doc["elapsed_s"] = json!(timer.elapsed_s());
    glare::render::io::write_atomic(
        &args.out.join("measurements.json"),
        serde_json::to_string_pretty(&doc)?.as_bytes(),
    )?;
    if args.json {
        return common::print_json(&doc);
    }
    println!(
        "{:<16} {:>9} {:>9} {:>7} {:>7} {:>8}  flags",
        "frame", "axis_u", "A", "±A", "φ", "±φ"
    );
    for m in &report.frames {
        let axis = m
            .silhouette
            .as_ref()
            .map_or("-".into(), |s| format!("{:.2}", s.axis_u_px));
        let (a, da, p, dp) =
            m.shape
                .as_ref()
                .map_or(("-".into(), "-".into(), "-".into(), "-".into()), |s| {
                    (
                        format!("{:.3}", s.aspect),
                        format!("{:.3}", s.uncertainty_aspect),
                        format!("{:.1}", s.rotation_deg),
                        format!("{:.1}", s.uncertainty_rotation_deg),
                    )
                });
        println!(
            "{:<16} {axis:>9} {a:>9} {da:>7} {p:>7} {dp:>8}  {}",
            m.frame,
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
