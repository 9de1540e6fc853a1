//! `glare crosstalk-metric`: on a recording with one light on, the mean of every channel before
//! and of every light after correction, per frame, with clipped frames flagged (paper Fig. 6).

use super::common::CostArgs;
use super::correction_args::{self, CorrectionArgs};
use crate::cli::common::{self, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::imaging::{self, FrameWork, MetricReport, Recording};
use glare::GlareError;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CrosstalkMetricArgs {
    #[command(flatten)]
    pub correction: CorrectionArgs,
    /// Frames recorded with only --light on (directory or file).
    #[arg(long)]
    pub input: PathBuf,
    /// The light that was on (one of the matrix's lights).
    #[arg(long)]
    pub light: String,
    /// Write the Fig. 6-style plot (.png or .svg): mean intensities, and the crosstalk ratio.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the per-frame table as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    #[command(flatten)]
    pub cost: CostArgs,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: CrosstalkMetricArgs) -> Result<()> {
    let timer = Timer::start();
    let corrector = args.correction.corrector()?;
    let recording = Recording::open(&args.input)?;
    let (bar, tracker) =
        correction_args::start(&args.cost, &recording.estimate(FrameWork::Statistics))?;
    let metric = imaging::crosstalk_metric_with_progress(
        &recording,
        corrector.matrix(),
        &corrector,
        &args.light,
        &tracker,
    )?;
    bar.finish_and_clear();
    metric.write_files(args.plot.as_deref(), args.csv.as_deref())?;
    let shown = |p: &Option<PathBuf>| p.as_ref().map(|p| p.display().to_string());
    let (plot, csv) = (shown(&args.plot), shown(&args.csv));
    let r = MetricReport::new(metric, &corrector, plot, csv, timer.elapsed_s());
    if args.json {
        common::print_json(&r)?;
    } else {
        print!("{}", r.text());
    }
    let failed = &r.metric.failed;
    if !failed.is_empty() {
        for (name, e) in failed {
            eprintln!("failed: {name}: {e}");
        }
        bail!(GlareError::invalid(
            "frames",
            format!("{} failed", failed.len()),
            "readable 8/16-bit RGB frames (the metric covers the others)",
        ));
    }
    Ok(())
}
