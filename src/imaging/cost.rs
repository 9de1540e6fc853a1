//! Up-front cost of the frame-by-frame commands (render, measure, correct, calibrate,
//! crosstalk-metric), so that a long run can say how long it will take before it starts.
//!
//! The constants are core-seconds per frame megapixel, measured on this project's machine
//! (Intel Xeon @ 2.00GHz, 2 cores, AVX-512) with the release-like dev profile: 8 frames of the
//! paper's rig at 1024×1024, 2 threads, machine load ≈ 2 — `glare render` 2.0 s, `glare
//! measure --fresh` 0.9 s, `glare correct` (PNG) 0.53 s, `glare crosstalk-metric` 0.31 s,
//! `glare calibrate --mean` 1.27 s for 24 frames (load ≈ 4);
//! benches/render.rs (criterion, one frame) gave 318 ms (sessile) to 578 ms (free sphere, full
//! Mie images) per render frame and 107 ms per measured frame. An estimate, not a promise: a
//! free sphere renders up to 2× slower, a loaded machine slower still.

use super::Recording;
use crate::error::Result;

/// What is done per frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameWork {
    /// `glare render`: light transport, colour, noise, a 16-bit PNG/TIFF and the truth file.
    Render,
    /// `glare measure`: correction, contour, spots, orders, the (A, φ) inverse.
    Measure,
    /// `glare correct`: C·I per pixel, one 16-bit image per light and the mask.
    Correct,
    /// `glare calibrate`, `glare crosstalk-metric`: reading the frame and channel statistics.
    Statistics,
}

impl FrameWork {
    /// Core-seconds per megapixel of one frame (see the module's measurements).
    pub fn core_seconds_per_megapixel(self) -> f64 {
        match self {
            FrameWork::Render => 0.48,
            FrameWork::Measure => 0.22,
            FrameWork::Correct => 0.13,
            FrameWork::Statistics => 0.09,
        }
    }

    /// Estimated wall seconds for `frames` frames of `pixels` each, the frames spread over
    /// the rayon threads.
    pub fn estimate_s(self, frames: usize, pixels: u64) -> f64 {
        let threads = rayon::current_num_threads().clamp(1, frames.max(1));
        frames as f64 * pixels as f64 * 1e-6 * self.core_seconds_per_megapixel() / threads as f64
    }
}

/// The cost of one run before it starts, with what it assumes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FrameEstimate {
    #[serde(skip)]
    pub work: FrameWork,
    pub frames: usize,
    /// Pixels per frame.
    pub pixels: u64,
    pub estimated_s: f64,
}

impl FrameWork {
    /// The estimate of `frames` frames of `pixels` each.
    pub fn estimate(self, frames: usize, pixels: u64) -> FrameEstimate {
        FrameEstimate {
            work: self,
            frames,
            pixels,
            estimated_s: self.estimate_s(frames, pixels),
        }
    }

    /// The estimate over several recordings (a calibration's, one per light): frames and
    /// seconds added, the largest frame size.
    pub fn estimate_all<'a>(
        self,
        recordings: impl IntoIterator<Item = &'a Recording>,
    ) -> FrameEstimate {
        let mut total = self.estimate(0, 0);
        for r in recordings {
            let e = r.estimate(self);
            total.frames += e.frames;
            total.pixels = total.pixels.max(e.pixels);
            total.estimated_s += e.estimated_s;
        }
        total
    }
}

impl FrameEstimate {
    /// The estimate as every command's budget check takes it, with the cheaper choices.
    pub fn cost(&self) -> crate::progress::CostEstimate {
        let cheaper = match self.work {
            FrameWork::Render => {
                "fewer --frames, a smaller camera frame_px in the scene, or --resume"
            }
            FrameWork::Measure => "fewer frames in --input, or a resumed run (without --fresh)",
            FrameWork::Correct => "fewer frames in --input, or --resume",
            FrameWork::Statistics => "fewer frames in the recordings",
        };
        crate::progress::CostEstimate {
            estimated_s: self.estimated_s,
            basis: format!(
                "{} frames of {:.2} Mpixel at {} core-s/Mpixel over {} threads",
                self.frames,
                self.pixels as f64 * 1e-6,
                self.work.core_seconds_per_megapixel(),
                rayon::current_num_threads()
            ),
            cheaper: vec![cheaper.into()],
        }
    }

    /// Refuses an estimate above `max_seconds` (`--max-seconds`), naming the cheaper choices.
    pub fn check_budget(&self, max_seconds: Option<f64>) -> Result<()> {
        self.cost().checked(max_seconds).map(drop)
    }
}

impl Recording {
    /// The estimate of `work` on every frame (the frame size of the first readable header; 0
    /// pixels when none is readable).
    pub fn estimate(&self, work: FrameWork) -> FrameEstimate {
        let pixels = self
            .reference_size()
            .map_or(0, |((w, h), _)| w as u64 * h as u64);
        work.estimate(self.frame_count(), pixels)
    }
}
