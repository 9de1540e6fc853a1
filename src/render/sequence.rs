//! A rendered sequence on disk: `<stem>.png` (or `.tiff`) + `<stem>.truth.json` per frame,
//! written atomically, in parallel, resumable (frames whose two files exist are kept).

use super::frame::{frame_stem, Renderer};
use super::schedule::FrameParams;
use crate::error::{GlareError, Result};
use crate::imaging::{write_atomic, write_frame};
use crate::progress::Progress;
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The file format of rendered frames: 16-bit RGB PNG or uncompressed 16-bit RGB TIFF.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FrameFormat {
    #[default]
    Png,
    Tiff,
}

impl FrameFormat {
    /// `png` or `tiff`; anything else is an error naming `field`.
    pub fn parse(field: &str, text: &str) -> Result<Self> {
        match text.to_ascii_lowercase().as_str() {
            "png" => Ok(FrameFormat::Png),
            "tif" | "tiff" => Ok(FrameFormat::Tiff),
            _ => Err(GlareError::invalid(field, text, "png or tiff")),
        }
    }

    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            FrameFormat::Png => "png",
            FrameFormat::Tiff => "tiff",
        }
    }
}

/// One frame's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct FrameOutcome {
    pub frame: String,
    pub file: PathBuf,
    pub truth_file: PathBuf,
    /// Kept from an earlier run (resume).
    pub skipped: bool,
    pub elapsed_s: f64,
    /// Saturated pixels per channel (R, G, B); empty when skipped.
    pub clipped_pixels: Vec<usize>,
}

/// The sequence written.
#[derive(Debug, Clone, Serialize)]
pub struct SequenceReport {
    pub frames: Vec<FrameOutcome>,
    pub rendered: usize,
    pub skipped: usize,
    pub elapsed_s: f64,
}

/// Renders `frames` into `out_dir` (created if missing) as `format` files. With `resume`,
/// frames whose image and truth file both exist are skipped. `progress` counts frames (the
/// total is announced first).
pub fn render_sequence(
    renderer: &Renderer,
    frames: &[FrameParams],
    out_dir: &Path,
    format: FrameFormat,
    resume: bool,
    progress: &dyn Progress,
) -> Result<SequenceReport> {
    let start = Instant::now();
    progress.add_work(frames.len() as u64);
    std::fs::create_dir_all(out_dir).map_err(|e| GlareError::Io {
        path: out_dir.display().to_string(),
        message: e.to_string(),
    })?;
    let outcomes: Vec<FrameOutcome> = frames
        .par_iter()
        .enumerate()
        .map(|(index, params)| {
            let stem = frame_stem(index);
            let file = out_dir.join(format!("{stem}.{}", format.extension()));
            let truth_file = out_dir.join(format!("{stem}.truth.json"));
            if resume && file.is_file() && truth_file.is_file() {
                progress.work_done(1);
                return Ok(FrameOutcome {
                    frame: stem,
                    file,
                    truth_file,
                    skipped: true,
                    elapsed_s: 0.0,
                    clipped_pixels: Vec::new(),
                });
            }
            let t = Instant::now();
            let frame = renderer.render(params, index)?;
            let truth = serde_json::to_vec_pretty(&frame.truth).map_err(|e| {
                GlareError::invalid("truth", e, "a serialisable truth (finite numbers)")
            })?;
            // truth last: a frame counts as done only when both files are there
            write_frame(&file, &frame.frame)?;
            write_atomic(&truth_file, &truth)?;
            progress.work_done(1);
            Ok(FrameOutcome {
                frame: stem,
                file,
                truth_file,
                skipped: false,
                elapsed_s: t.elapsed().as_secs_f64(),
                clipped_pixels: frame.truth.clipped_pixels.clone(),
            })
        })
        .collect::<Result<_>>()?;
    let skipped = outcomes.iter().filter(|o| o.skipped).count();
    Ok(SequenceReport {
        rendered: outcomes.len() - skipped,
        skipped,
        frames: outcomes,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}
