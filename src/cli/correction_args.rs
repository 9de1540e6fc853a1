//! The correction arguments shared by `glare correct`, `crosstalk-metric` (matrix file and
//! levels) and `calibrate` (levels only).

use anyhow::Result;
use clap::Args;
use glare::imaging::{CorrectionOptions, Corrector};
use std::path::PathBuf;

/// Saturation and dark levels of the recorded frames.
#[derive(Args, Debug, Clone)]
pub struct LevelArgs {
    /// Saturation level in counts: a pixel with any channel at or above it is clipped (masked,
    /// or excluded from a calibration) (default: 255 or 65535 by bit depth).
    #[arg(long)]
    pub saturation: Option<u16>,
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
            saturation: self.levels.saturation,
        };
        Ok(Corrector::from_matrix_file(&self.matrix, &options)?)
    }
}
