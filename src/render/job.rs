//! A render run as `glare render` makes it: scene, settings and schedule resolved into a
//! [`Renderer`] and per-frame parameters, its cost estimate, and the typed summary it returns.

use super::frame::{RenderSettings, Renderer};
use super::schedule::{FrameParams, Schedule};
use super::sequence::{render_sequence, FrameFormat, FrameOutcome};
use crate::error::Result;
use crate::imaging::{FrameEstimate, FrameWork};
use crate::progress::Progress;
use crate::scene::Scene;
use crate::spectrum::MatrixRecord;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A sequence ready to render.
pub struct RenderJob {
    pub scene: Scene,
    pub settings: RenderSettings,
    pub schedule: Schedule,
    pub frames: Vec<FrameParams>,
    pub renderer: Renderer,
    start: Instant,
}

/// What `glare render --json` prints: the frames written or kept, and everything they were
/// made from (scene, settings, schedule, lights, transfer matrix).
#[derive(Debug, Clone, Serialize)]
pub struct RenderSummary {
    /// The output directory.
    pub out: PathBuf,
    pub frames: Vec<FrameOutcome>,
    pub rendered: usize,
    pub skipped: usize,
    pub scene: String,
    pub settings: RenderSettings,
    pub schedule: Schedule,
    /// Light names in the matrix's order (lateral lights, then the backlight).
    pub lights: Vec<String>,
    /// The scene's ASC matrix the lights are mixed with (paper Eqs. 10–12).
    pub transfer_matrix: MatrixRecord,
    /// The up-front estimate ([`RenderJob::estimate`]).
    pub estimated_s: f64,
    /// From the job's set-up to the last frame.
    pub elapsed_s: f64,
}

impl RenderJob {
    /// Validates the scene and settings and lays out the schedule's frames.
    pub fn new(scene: &Scene, settings: &RenderSettings, schedule: Schedule) -> Result<Self> {
        let start = Instant::now();
        let frames = schedule.frames(scene)?;
        let renderer = Renderer::new(scene, settings)?;
        Ok(RenderJob {
            scene: scene.clone(),
            settings: settings.clone(),
            schedule,
            frames,
            renderer,
            start,
        })
    }

    /// The cost of every frame before rendering ([`FrameWork::Render`]).
    pub fn estimate(&self) -> FrameEstimate {
        let r = self.renderer.raster();
        FrameWork::Render.estimate(self.frames.len(), r.width as u64 * r.height as u64)
    }

    /// Renders into `out_dir` ([`render_sequence`]); `progress` counts frames.
    pub fn run(
        &self,
        out_dir: &Path,
        format: FrameFormat,
        resume: bool,
        progress: &dyn Progress,
    ) -> Result<RenderSummary> {
        let estimated_s = self.estimate().estimated_s;
        let report = render_sequence(
            &self.renderer,
            &self.frames,
            out_dir,
            format,
            resume,
            progress,
        )?;
        Ok(RenderSummary {
            out: out_dir.to_path_buf(),
            frames: report.frames,
            rendered: report.rendered,
            skipped: report.skipped,
            scene: self.scene.name.clone(),
            settings: self.settings.clone(),
            schedule: self.schedule.clone(),
            lights: self.renderer.light_names().to_vec(),
            transfer_matrix: self.renderer.transfer_matrix().record(),
            estimated_s,
            elapsed_s: self.start.elapsed().as_secs_f64(),
        })
    }
}

impl RenderSummary {
    /// One line per frame (rendered or kept, time, clipped pixels) and a closing line.
    pub fn text(&self) -> String {
        let mut out = String::new();
        for f in &self.frames {
            let how = if f.skipped { "kept" } else { "rendered" };
            let (file, t, clip) = (f.file.display(), f.elapsed_s, &f.clipped_pixels);
            let _ = writeln!(
                out,
                "{how:>8} {file}  ({t:.3} s)  clipped px R/G/B {clip:?}"
            );
        }
        let (n, r, k) = (self.frames.len(), self.rendered, self.skipped);
        let (dir, t) = (self.out.display(), self.elapsed_s);
        let _ = writeln!(
            out,
            "{n} frames ({r} rendered, {k} kept) in {dir} in {t:.2} s"
        );
        out
    }
}
