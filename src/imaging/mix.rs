//! The forward camera model: single-light images mixed into a recorded frame by T (paper
//! Eq. 12), with a dark offset, read and shot noise, rounding and clipping at the saturation
//! level. It makes synthetic recordings with a known answer (tests, benches, rendering).

use super::frame::{Frame, Plane};
use crate::error::{GlareError, Result};
use crate::spectrum::TransferMatrix;
use rayon::prelude::*;

/// Camera settings of [`mix_frame`].
#[derive(Debug, Clone, PartialEq)]
pub struct MixOptions {
    /// 8 or 16 bits per sample.
    pub bit_depth: u8,
    /// Offset added to every channel, counts.
    pub dark: f64,
    /// Clip level, counts (`None`: the bit depth's largest count).
    pub saturation: Option<u16>,
    /// Gaussian read noise σ, counts.
    pub read_noise: f64,
    /// Shot noise: electrons per count (the variance of a signal of s counts is s / gain);
    /// `None` for no shot noise.
    pub gain_e_per_count: Option<f64>,
    /// Seed of the noise (the same seed gives the same frame).
    pub seed: u64,
}

impl Default for MixOptions {
    fn default() -> Self {
        MixOptions {
            bit_depth: 16,
            dark: 0.0,
            saturation: None,
            read_noise: 0.0,
            gain_e_per_count: None,
            seed: 1,
        }
    }
}

/// The frame a camera records of single-light images `lights` (one plane per light of
/// `matrix`, in its order, on the normalised scale: a light's image in the counts of its
/// brightest channel): `I_k = Σ_i t̂_ki l_i + dark + noise`, rounded, clipped to
/// `0..=saturation`.
pub fn mix_frame(
    lights: &[Plane<f32>],
    matrix: &TransferMatrix,
    options: &MixOptions,
) -> Result<Frame> {
    let n = matrix.lights().len();
    if lights.len() != n {
        return Err(GlareError::invalid(
            "single-light images",
            lights.len(),
            format!("one per light of the matrix ({n})"),
        ));
    }
    let (w, h) = (lights[0].width, lights[0].height);
    if lights
        .iter()
        .any(|p| p.width != w || p.height != h || p.data.len() != w as usize * h as usize)
    {
        return Err(GlareError::invalid(
            "single-light images",
            "planes of different sizes",
            "planes of one size",
        ));
    }
    let max = match options.bit_depth {
        8 => 255u16,
        16 => u16::MAX,
        b => {
            return Err(GlareError::invalid(
                "bit depth",
                b,
                "8 or 16 bits per sample",
            ))
        }
    };
    let sat = f64::from(options.saturation.unwrap_or(max).min(max));
    for (field, v) in [("dark", options.dark), ("read noise", options.read_noise)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(GlareError::invalid(field, v, "a finite number >= 0"));
        }
    }
    if let Some(g) = options.gain_e_per_count {
        crate::error::require_positive("gain (electrons per count)", g)?;
    }
    let t = matrix.normalized();
    let k = t.len();
    let width = w as usize;
    let mut data = vec![0u16; width * h as usize * k];
    data.par_chunks_mut(width * k)
        .enumerate()
        .for_each(|(y, row)| {
            let mut rng =
                SplitMix64::new(options.seed ^ (y as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            for x in 0..width {
                let i = y * width + x;
                for (c, out) in row[x * k..(x + 1) * k].iter_mut().enumerate() {
                    let s: f64 = t[c]
                        .iter()
                        .zip(lights)
                        .map(|(tc, p)| tc * f64::from(p.data[i]))
                        .sum();
                    let mut v = s + options.dark;
                    if let Some(g) = options.gain_e_per_count {
                        v += (s.max(0.0) / g).sqrt() * rng.gaussian();
                    }
                    if options.read_noise > 0.0 {
                        v += options.read_noise * rng.gaussian();
                    }
                    *out = v.round().clamp(0.0, sat) as u16;
                }
            }
        });
    Frame::new(w, h, k, options.bit_depth, data)
}

/// SplitMix64 (Steele, Lea & Flood 2014) with Box–Muller normals: small, seedable, no
/// dependency.
struct SplitMix64(u64);

impl SplitMix64 {
    fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in (0, 1].
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }
    fn gaussian(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}
