//! `glare crosstalk-metric`: on a recording with one light on, the mean of every channel before
//! and of every light after correction, per frame, with clipped frames flagged (paper Fig. 6).

use crate::cli::common::{self, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::imaging::{self, CorrectionOptions, Corrector, Recording};
use glare::plot;
use glare::spectrum::TransferMatrix;
use glare::GlareError;
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CrosstalkMetricArgs {
    /// Matrix file from `glare crosstalk --out` or `glare calibrate --out`.
    #[arg(long)]
    pub matrix: PathBuf,
    /// Frames recorded with only --light on (directory or file).
    #[arg(long)]
    pub input: PathBuf,
    /// The light that was on (one of the matrix's lights).
    #[arg(long)]
    pub light: String,
    /// Saturation level in counts (default: 255 or 65535 by bit depth).
    #[arg(long)]
    pub saturation: Option<u16>,
    /// Dark level in counts: one value or R,G,B.
    #[arg(long, value_delimiter = ',')]
    pub dark: Vec<f64>,
    /// Write the Fig. 6-style plot (.png or .svg): mean intensities, and the crosstalk ratio.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the per-frame table as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: CrosstalkMetricArgs) -> Result<()> {
    let timer = Timer::start();
    let matrix = TransferMatrix::from_json_file(&args.matrix)?;
    let corrector = Corrector::new(
        &matrix,
        &CorrectionOptions {
            dark: args.dark.clone(),
            saturation: args.saturation,
        },
    )?;
    let recording = Recording::open(&args.input)?;
    let bar = crate::cli::correct::frame_bar(recording.frame_count());
    let metric = imaging::crosstalk_metric_with_progress(
        &recording,
        &matrix,
        &corrector,
        &args.light,
        &|| bar.inc(1),
    )?;
    bar.finish_and_clear();
    if let Some(path) = &args.plot {
        let format = plot::format_from_path(path)?;
        let figures = [
            imaging::crosstalk_figure(&metric),
            imaging::crosstalk_ratio_figure(&metric),
        ];
        common::write_atomic(path, &plot::render_grid(&figures, 2, (2000, 650), format)?)?;
    }
    if let Some(path) = &args.csv {
        common::write_atomic(path, csv_table(&metric).as_bytes())?;
    }
    let model = format!(
        "means over each frame: raw channels minus dark; corrected lights = C·(means) (linear, not clamped), \
         C from {}; residual = max |other light| / active light",
        args.matrix.display()
    );
    if args.json {
        common::print_json(&json!({
            "metric": metric,
            "plot": args.plot.as_ref().map(|p| p.display().to_string()),
            "csv": args.csv.as_ref().map(|p| p.display().to_string()),
            "model": model,
            "elapsed_s": timer.elapsed_s(),
        }))?;
    } else {
        print!("{}", csv_table(&metric).replace(',', "\t"));
        let pct = |v: Option<f64>| v.map_or("—".into(), |v| format!("{:.3}%", 100.0 * v));
        println!(
            "\nlight {} (brightest channel {}): {} frames, {} clipped; median crosstalk before {} → after {} \
             (max after {}; clipped frames: median after {})",
            metric.light,
            metric.brightest_channel,
            metric.frames.len(),
            metric.clipped_frames,
            pct(metric.median_raw_crosstalk),
            pct(metric.median_residual_crosstalk),
            pct(metric.max_residual_crosstalk),
            pct(metric.median_residual_crosstalk_clipped)
        );
        println!("model: {model}");
    }
    if !metric.failed.is_empty() {
        for (name, e) in &metric.failed {
            eprintln!("failed: {name}: {e}");
        }
        bail!(GlareError::invalid(
            "frames",
            format!("{} failed", metric.failed.len()),
            "readable 8/16-bit RGB frames (the metric covers the others)",
        ));
    }
    Ok(())
}

fn csv_table(m: &imaging::CrosstalkMetric) -> String {
    let mut s = String::from("frame,name");
    for c in &m.channels {
        let _ = write!(s, ",raw_{c}");
    }
    for l in &m.lights {
        let _ = write!(s, ",corrected_{l}");
    }
    s.push_str(",saturated_pixels,raw_crosstalk,residual_crosstalk\n");
    for f in &m.frames {
        let _ = write!(s, "{},{}", f.index, f.name);
        for v in f.channel_means.iter().chain(&f.light_means) {
            let _ = write!(s, ",{v:.4}");
        }
        let _ = writeln!(
            s,
            ",{},{:.6},{:.6}",
            f.saturated_pixels, f.raw_crosstalk, f.residual_crosstalk
        );
    }
    s
}
