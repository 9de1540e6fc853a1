//! `glare crosstalk-metric`: on a recording with one light on, the mean of every channel before
//! and of every light after correction, per frame, with clipped frames flagged (paper Fig. 6).

use crate::cli::common::{self, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::imaging::{self, CorrectionOptions, Corrector, MetricReport, Recording};
use glare::plot;
use glare::GlareError;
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
    let options = CorrectionOptions {
        dark: args.dark.clone(),
        saturation: args.saturation,
    };
    let corrector = Corrector::from_matrix_file(&args.matrix, &options)?;
    let recording = Recording::open(&args.input)?;
    let bar = crate::cli::correct::frame_bar(recording.frame_count());
    let metric = imaging::crosstalk_metric_with_progress(
        &recording,
        corrector.matrix(),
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
        common::write_atomic(path, metric.to_csv().as_bytes())?;
    }
    let shown = |p: &Option<PathBuf>| p.as_ref().map(|p| p.display().to_string());
    let (plot, csv) = (shown(&args.plot), shown(&args.csv));
    let r = MetricReport::new(metric, &corrector, plot, csv, timer.elapsed_s());
    let m = &r.metric;
    if args.json {
        common::print_json(&r)?;
    } else {
        print!("{}", m.to_csv().replace(',', "\t"));
        let pct = |v: Option<f64>| v.map_or("—".into(), |v| format!("{:.3}%", 100.0 * v));
        println!(
            "\nlight {} (brightest channel {}): {} frames, {} clipped; median crosstalk before {} → after {} \
             (max after {}; clipped frames: median after {})",
            m.light,
            m.brightest_channel,
            m.frames.len(),
            m.clipped_frames,
            pct(m.median_raw_crosstalk),
            pct(m.median_residual_crosstalk),
            pct(m.max_residual_crosstalk),
            pct(m.median_residual_crosstalk_clipped)
        );
        println!("model: {}", r.model);
    }
    if !m.failed.is_empty() {
        for (name, e) in &m.failed {
            eprintln!("failed: {name}: {e}");
        }
        bail!(GlareError::invalid(
            "frames",
            format!("{} failed", m.failed.len()),
            "readable 8/16-bit RGB frames (the metric covers the others)",
        ));
    }
    Ok(())
}
