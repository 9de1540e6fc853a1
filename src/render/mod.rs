//! Synthetic frames of a scene as its camera records them: the backlight's shadowgraph with
//! the p = 1 spot, each lateral light's glare points, colour crosstalk, exposure, noise, bit
//! depth and clipping — with the truth each frame was made from.
//!
//! The chain for one frame:
//! 1. **Light transport** `l_i(pixel)` per light, as irradiance in the focus plane relative to
//!    the backlight's (1 = clear background), integrated over each pixel:
//!    [`backlight`] (silhouette + p = 1 spot) and [`lateral`] (the van de Hulst–Wang image of
//!    each lateral light along its scattering-plane trace, the pupil's spread across it).
//! 2. **Colour** (paper Eq. 10): expected electrons in channel k,
//!    `e_k = full_well · level · Σ_i T̂_ki g_i l_i`, with T̂ the column-normalised transfer
//!    matrix of the LED spectra through the camera's channel sensitivities and lens and
//!    `g_i = max_k t_ki / max_k t_kb` the channel efficiency of light i per unit irradiance
//!    relative to the backlight's (spectra normalised to unit power), so crosstalk and the
//!    lights' relative brightness are those of the spectra. `level` puts the clear background
//!    at a fraction of full well in the backlight's brightest channel (the exposure).
//! 3. **Sensor** ([`noise::SensorModel`]): Poisson shot noise, Gaussian read noise, full-well
//!    saturation, ADC quantisation and clipping, stored as 16-bit counts.
//!
//! Sensor coordinates follow the ellipsoid and geometry modules: `(u, v)` pixels from the
//! principal point at the frame centre, u right, v up. The pixel in column c, row r (row 0 at the
//! top of the stored image) has its centre at `u = c + ½ − W/2`, `v = H/2 − r − ½`.
//!
//! Every frame is a pure function of (scene, settings, frame parameters, seed, frame index).

pub mod backlight;
pub mod body;
mod colour;
pub mod lateral;

mod frame;
mod job;
pub mod noise;
pub mod optics;
pub mod preview;
mod schedule;
mod sequence;
mod truth;

pub use colour::{light_names, scene_transfer_matrix, CAMERA_CSV, LENS_CSV};
pub use frame::{frame_stem, render_frame, RenderSettings, RenderedFrame, Renderer};
pub use job::{RenderJob, RenderSummary};
pub use schedule::{FrameParams, Schedule, ScheduleText, ScheduleValue};
pub use sequence::{render_sequence, FrameFormat, FrameOutcome, SequenceReport};
pub use truth::{FrameTruth, TruthGlarePoint};

/// The sensor raster: frame size and the object-plane scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Raster {
    pub width: u32,
    pub height: u32,
    /// Pixels per mm in the focus plane (magnification / pixel pitch).
    pub px_per_mm: f64,
}

impl Raster {
    /// Sensor coordinates (u, v) of the centre of pixel (col, row).
    pub fn centre_uv(&self, col: usize, row: usize) -> (f64, f64) {
        (
            col as f64 + 0.5 - 0.5 * self.width as f64,
            0.5 * self.height as f64 - row as f64 - 0.5,
        )
    }

    /// Continuous image coordinates (x right from the left edge, y down from the top, pixel
    /// centres at i + ½) of sensor (u, v).
    pub fn image_xy(&self, uv: [f64; 2]) -> [f64; 2] {
        [
            uv[0] + 0.5 * self.width as f64,
            0.5 * self.height as f64 - uv[1],
        ]
    }

    /// Sensor (u, v) of continuous image coordinates (x, y).
    pub fn uv_of_xy(&self, xy: [f64; 2]) -> [f64; 2] {
        [
            xy[0] - 0.5 * self.width as f64,
            0.5 * self.height as f64 - xy[1],
        ]
    }

    /// The (col, row) of the pixel that contains sensor point (u, v) (may be outside the frame).
    pub fn pixel_of(&self, u: f64, v: f64) -> (i64, i64) {
        let [x, y] = self.image_xy([u, v]);
        (x.floor() as i64, y.floor() as i64)
    }

    /// Adds `weight` at sensor point `uv`, shared bilinearly among the four nearest pixel
    /// centres (weights outside the frame are lost).
    pub fn splat(&self, plane: &mut [f32], uv: [f64; 2], weight: f64) {
        let [x, y] = self.image_xy(uv);
        let (fx, fy) = (x - 0.5, y - 0.5);
        let (c, r) = (fx.floor(), fy.floor());
        let (dx, dy) = (fx - c, fy - r);
        let (w, h) = (self.width as i64, self.height as i64);
        for (cc, rr, f) in [
            (c as i64, r as i64, (1.0 - dx) * (1.0 - dy)),
            (c as i64 + 1, r as i64, dx * (1.0 - dy)),
            (c as i64, r as i64 + 1, (1.0 - dx) * dy),
            (c as i64 + 1, r as i64 + 1, dx * dy),
        ] {
            if cc >= 0 && cc < w && rr >= 0 && rr < h {
                plane[(rr * w + cc) as usize] += (weight * f) as f32;
            }
        }
    }
}
