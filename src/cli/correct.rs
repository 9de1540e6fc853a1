//! `glare correct`: separates recorded RGB frames into one image per light with the matrix
//! file of `glare crosstalk` or `glare calibrate` (paper Eq. 13), plus a clipping mask per frame.

use super::common::CostArgs;
use super::correction_args::{self, CorrectionArgs};
use crate::cli::common::Timer;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use glare::imaging::{self, CorrectReport, FrameWork, OutputFormat, Recording, SequenceOptions};
use glare::GlareError;
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Format {
    Png,
    Tiff,
}

#[derive(Args, Debug)]
pub struct CorrectArgs {
    #[command(flatten)]
    pub correction: CorrectionArgs,
    /// A directory of frames (PNG/TIFF, 8/16-bit RGB, multi-page TIFF too) or one file.
    #[arg(long)]
    pub input: PathBuf,
    /// Output directory (not the input's).
    #[arg(long)]
    pub output: PathBuf,
    /// Write 32-bit float TIFF per light (not rounded, not clamped) instead of 16-bit.
    #[arg(long)]
    pub float: bool,
    /// 16-bit output format.
    #[arg(long, value_enum, default_value = "png", conflicts_with = "float")]
    pub format: Format,
    /// Skip frames whose outputs all exist (same matrix and options required).
    #[arg(long)]
    pub resume: bool,
    #[command(flatten)]
    pub cost: CostArgs,
    /// Print the full report (every frame) as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: CorrectArgs) -> Result<()> {
    let timer = Timer::start();
    let corrector = args.correction.corrector()?;
    let recording = Recording::open(&args.input)?;
    let format = match (args.float, args.format) {
        (true, _) => OutputFormat::TiffF32,
        (false, Format::Png) => OutputFormat::Png16,
        (false, Format::Tiff) => OutputFormat::Tiff16,
    };
    let options = SequenceOptions {
        output: args.output.clone(),
        format,
        resume: args.resume,
    };
    let (bar, tracker) =
        correction_args::start(&args.cost, &recording.estimate(FrameWork::Correct))?;
    let report = imaging::correct_recording(&recording, &corrector, &options, &tracker)?;
    bar.finish_and_clear();
    let report = CorrectReport::new(&corrector, &recording, &options, report, timer.elapsed_s());
    report.write()?;
    if args.json {
        crate::cli::common::print_json(&report)?;
    } else {
        print!("{}", report.summary());
    }
    let failures = report.report.failures();
    if !failures.is_empty() {
        for (name, e) in &failures {
            eprintln!("failed: {name}: {e}");
        }
        bail!(GlareError::invalid(
            "frames",
            format!(
                "{} of {} failed",
                failures.len(),
                report.report.frames.len()
            ),
            "readable 8/16-bit RGB frames of the sequence's size (the others were corrected)",
        ));
    }
    Ok(())
}
