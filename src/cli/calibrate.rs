//! `glare calibrate`: the transfer matrix from calibration recordings, one per light with only
//! that light on (ISC, paper section 2.3).

use super::common::CostArgs;
use super::correction_args::{self, LevelArgs};
use crate::cli::common::Timer;
use crate::cli::crosstalk::{check_condition, report_matrix};
use anyhow::{bail, Result};
use clap::Args;
use glare::imaging::{self, CalibrationOptions, FrameWork, Recording, Statistic};
use glare::scene::text::named_path;
use glare::GlareError;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CalibrateArgs {
    /// `name=DIR` (or a file) per light, recorded with only that light on; repeat for every
    /// light, in the order of the matrix's lights.
    #[arg(long = "light", required = true)]
    pub lights: Vec<String>,
    /// Use this percentile of each channel (e.g. 99.9) instead of its maximum.
    #[arg(long, conflicts_with = "mean")]
    pub percentile: Option<f64>,
    /// Use the mean of each channel instead of its maximum (unbiased by noise).
    #[arg(long)]
    pub mean: bool,
    #[command(flatten)]
    pub levels: LevelArgs,
    /// Channel names of the frames.
    #[arg(long, value_delimiter = ',', default_value = "R,G,B")]
    pub channels: Vec<String>,
    /// Write the matrix file that `glare correct` reads.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Make a condition number above this an error (default: a warning above 1e3).
    #[arg(long)]
    pub max_condition: Option<f64>,
    #[command(flatten)]
    pub cost: CostArgs,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: CalibrateArgs) -> Result<()> {
    let timer = Timer::start();
    let mut sets = Vec::new();
    for text in &args.lights {
        let (name, path) = named_path("--light", text)?;
        sets.push((name, Recording::open(&path)?));
    }
    let statistic = match (args.percentile, args.mean) {
        (Some(p), _) => Statistic::Percentile(p),
        (None, true) => Statistic::Mean,
        (None, false) => Statistic::Max,
    };
    let options = CalibrationOptions {
        statistic,
        saturation: args.levels.saturation.saturation,
        dark: args.levels.dark.clone(),
        channels: args.channels.clone(),
    };
    let estimate = FrameWork::Statistics.estimate_all(sets.iter().map(|(_, r)| r));
    let (bar, tracker) = correction_args::start(&args.cost, &estimate)?;
    let cal = imaging::calibrate_with_progress(&sets, &options, &tracker)?;
    bar.finish_and_clear();
    check_condition(&cal.matrix, args.max_condition)?;
    let mut failures = Vec::new();
    for l in &cal.lights {
        eprintln!("{}", l.summary());
        for (name, e) in &l.frames_failed {
            failures.push(format!("{} frame {name}: {e}", l.light));
        }
    }
    report_matrix(
        &cal.matrix,
        args.out.as_deref(),
        args.json,
        &timer,
        statistic.isc_model(),
        Some(&cal.lights),
    )?;
    if !failures.is_empty() {
        for f in &failures {
            eprintln!("failed: {f}");
        }
        bail!(GlareError::invalid(
            "calibration frames",
            format!("{} unreadable", failures.len()),
            "readable 8/16-bit RGB frames (the matrix was computed from the others)",
        ));
    }
    Ok(())
}
