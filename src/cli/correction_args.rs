//! The arguments shared by the frame-by-frame commands: the correction (`glare correct`,
//! `crosstalk-metric`: matrix file and levels; `calibrate`: levels only) and the budget and
//! progress (those three, `render` and `measure`).

use super::common::CostArgs;
use anyhow::Result;
use clap::Args;
use glare::imaging::{CorrectionOptions, Corrector, FrameEstimate};
use glare::progress::Progress;
use indicatif::ProgressBar;
use std::path::PathBuf;

/// `--saturation` of every command that reads recorded frames.
#[derive(Args, Debug, Clone)]
pub struct SaturationArg {
    /// Saturation level in counts: a pixel with any channel at or above it is clipped (masked,
    /// or excluded from a calibration or measurement) (default: 255 or 65535 by bit depth).
    #[arg(long)]
    pub saturation: Option<u16>,
}

/// Saturation and dark levels of the recorded frames.
#[derive(Args, Debug, Clone)]
pub struct LevelArgs {
    #[command(flatten)]
    pub saturation: SaturationArg,
    /// Dark/offset level in counts, subtracted first: one value or R,G,B.
    #[arg(long, value_delimiter = ',')]
    pub dark: Vec<f64>,
}

/// The matrix file and the levels.
#[derive(Args, Debug, Clone)]
pub struct CorrectionArgs {
    /// Matrix file from `glare crosstalk --out` or `glare calibrate --out`.
    #[arg(long)]
    pub matrix: PathBuf,
    #[command(flatten)]
    pub levels: LevelArgs,
}

impl CorrectionArgs {
    /// The corrector of the matrix file with the levels.
    pub fn corrector(&self) -> Result<Corrector> {
        let options = CorrectionOptions {
            dark: self.levels.dark.clone(),
            saturation: self.levels.saturation.saturation,
        };
        Ok(Corrector::from_matrix_file(&self.matrix, &options)?)
    }
}

/// Checks `--max-seconds` against the estimate, prints a long estimate (unless `--quiet`),
/// and returns the frame bar and the progress that drives it.
pub fn start(cost: &CostArgs, estimate: &FrameEstimate) -> Result<(ProgressBar, impl Progress)> {
    estimate.check_budget(cost.max_seconds)?;
    Ok(super::progress::start(
        cost.quiet,
        estimate.estimated_s,
        "frames",
    ))
}
