//! `glare correct`: separates recorded RGB frames into one image per light with the matrix
//! file of `glare crosstalk` or `glare calibrate` (paper Eq. 13), plus a clipping mask per frame.

use crate::cli::common::Timer;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use glare::imaging::{
    self, CorrectReport, CorrectionOptions, Corrector, FrameStatus, OutputFormat, Recording,
    SequenceOptions,
};
use glare::GlareError;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Format {
    Png,
    Tiff,
}

#[derive(Args, Debug)]
pub struct CorrectArgs {
    /// Matrix file from `glare crosstalk --out` or `glare calibrate --out`.
    #[arg(long)]
    pub matrix: PathBuf,
    /// A directory of frames (PNG/TIFF, 8/16-bit RGB, multi-page TIFF too) or one file.
    #[arg(long)]
    pub input: PathBuf,
    /// Output directory (not the input's).
    #[arg(long)]
    pub output: PathBuf,
    /// Saturation level in counts for the clipping mask (default: 255 or 65535 by bit depth).
    #[arg(long)]
    pub saturation: Option<u16>,
    /// Dark/offset level in counts subtracted before correcting: one value or R,G,B.
    #[arg(long, value_delimiter = ',')]
    pub dark: Vec<f64>,
    /// Write 32-bit float TIFF per light (not rounded, not clamped) instead of 16-bit.
    #[arg(long)]
    pub float: bool,
    /// 16-bit output format.
    #[arg(long, value_enum, default_value = "png", conflicts_with = "float")]
    pub format: Format,
    /// Skip frames whose outputs all exist (same matrix and options required).
    #[arg(long)]
    pub resume: bool,
    /// Print the full report (every frame) as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: CorrectArgs) -> Result<()> {
    let timer = Timer::start();
    let options = CorrectionOptions {
        dark: args.dark.clone(),
        saturation: args.saturation,
    };
    let corrector = Corrector::from_matrix_file(&args.matrix, &options)?;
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
    let bar = frame_bar(recording.frame_count());
    let progress = |o: &imaging::FrameOutcome| {
        if let FrameStatus::Failed { .. } = o.status {
            bar.set_message(format!("failed: {}", o.frame.name));
        }
        bar.inc(1);
    };
    let matrix_json = corrector.matrix().to_json();
    let report =
        imaging::correct_recording(&recording, &corrector, &matrix_json, &options, &progress)?;
    bar.finish_and_clear();
    let report = CorrectReport::new(&corrector, &recording, &options, report, timer.elapsed_s());
    report.write()?;
    if args.json {
        crate::cli::common::print_json(&report)?;
    } else {
        print_summary(&report);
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

/// A frame counter on stderr when it is a terminal (hidden otherwise).
pub fn frame_bar(frames: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(frames as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} frames  {per_sec}  eta {eta}  {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

fn print_summary(r: &CorrectReport) {
    let report = &r.report;
    println!(
        "{} frames corrected, {} skipped (already done), {} failed, in {:.2} s ({:.1} frames/s, {:.1} Mpixel/s)",
        report.corrected,
        report.skipped,
        report.failed,
        r.elapsed_s,
        report.frames_per_s,
        report.megapixels_per_s
    );
    if let Some((w, h)) = report.frame_size {
        println!(
            "frame size {w}×{h}; outputs per frame: {}",
            report.outputs.join(" ")
        );
    }
    println!("clipped (masked) input pixels: {}", report.saturated_pixels);
    for (i, l) in r.lights.iter().enumerate() {
        println!(
            "  {l}: {} pixels below 0, {} above 65535 (clamped in 16-bit output)",
            report.below_zero[i], report.above_max[i]
        );
    }
}
