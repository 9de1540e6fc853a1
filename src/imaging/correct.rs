//! The per-pixel correction `l = C·(I − dark)` (paper Eq. 13) of an in-memory frame, with the
//! clipping mask (paper Fig. 7) and the per-frame statistics, in one pass over the pixels.
//!
//! The hot loop works on rows in chunks of [`CHUNK`] pixels: the interleaved u16 samples are
//! split into three f32 rows (and the mask and channel sums computed on the way), then each
//! light is a planar multiply–add over the chunk, clamped and rounded to u16. Both loops are
//! written for the auto-vectoriser; on x86-64 the same code is also compiled with AVX2 and
//! chosen at run time. Blocks of rows run in parallel (rayon). f32 is exact enough: a 16-bit
//! count times a coefficient keeps 24 significant bits, i.e. < 0.01 count of rounding error.

use super::frame::{Frame, Plane};
use crate::error::{GlareError, Result};
use crate::spectrum::TransferMatrix;
use rayon::prelude::*;

/// Pixels per inner chunk (the f32 scratch rows stay in L1).
pub const CHUNK: usize = 256;
/// Target pixels per parallel task.
const BLOCK_PIXELS: usize = 1 << 16;

/// Options of the correction.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CorrectionOptions {
    /// Dark/offset level subtracted from each channel before the correction, counts: empty = 0,
    /// one value = every channel, or one value per channel.
    pub dark: Vec<f64>,
    /// Saturation level, counts: a pixel with any channel ≥ it is set in the clipping mask.
    /// `None`: the largest count of the frame's bit depth (255 or 65535).
    pub saturation: Option<u16>,
}

/// Per-frame numbers of a correction.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrameStats {
    pub width: u32,
    pub height: u32,
    /// Pixels with a channel at or above the saturation level (set in the mask).
    pub saturated_pixels: u64,
    /// The saturation level used.
    pub saturation: u16,
    /// Mean of each input channel, counts (before the dark level is subtracted).
    pub channel_means: Vec<f64>,
    /// Mean of each light's corrected image before any clamping: C·(channel means − dark).
    pub light_means: Vec<f64>,
    /// Per light: pixels whose corrected value is below −0.5 (they would round to a negative
    /// count; set to 0 in 16-bit output, kept in float output).
    pub below_zero: Vec<u64>,
    /// Per light: pixels whose corrected value rounds above 65535 (set to 65535 in 16-bit
    /// output, kept in float output).
    pub above_max: Vec<u64>,
}

/// A corrected frame: one image per light, the clipping mask (255 where clipped), the numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Corrected<T> {
    pub lights: Vec<Plane<T>>,
    pub mask: Plane<u8>,
    pub stats: FrameStats,
}

/// A correction ready to apply: C as f32 with the dark level folded into an offset.
#[derive(Debug, Clone)]
pub struct Corrector {
    lights: Vec<String>,
    channels: usize,
    correction: Vec<Vec<f64>>,
    coeff: Vec<[f32; 3]>,
    offset: Vec<f32>,
    dark: Vec<f64>,
    saturation: Option<u16>,
}

impl Corrector {
    /// The correction of `matrix` (its C, on the normalised scale) with `options`. The frames
    /// must have as many channels as the matrix (3: R, G, B in that order).
    pub fn new(matrix: &TransferMatrix, options: &CorrectionOptions) -> Result<Self> {
        let channels = matrix.channels().len();
        if channels != 3 {
            return Err(GlareError::invalid(
                "matrix channels",
                matrix.channels().join(","),
                "3 channels (the frames are RGB)",
            ));
        }
        let dark = match options.dark.len() {
            0 => vec![0.0; channels],
            1 => vec![options.dark[0]; channels],
            n if n == channels => options.dark.clone(),
            n => {
                return Err(GlareError::invalid(
                    "dark level",
                    format!("{n} values"),
                    format!("one value, or one per channel ({channels})"),
                ))
            }
        };
        for &d in &dark {
            if !(d.is_finite() && (0.0..=65535.0).contains(&d)) {
                return Err(GlareError::invalid("dark level", d, "a count in 0..=65535"));
            }
        }
        if options.saturation == Some(0) {
            return Err(GlareError::invalid(
                "saturation level",
                0,
                "a count in 1..=65535",
            ));
        }
        let correction = matrix.correction().to_vec();
        let coeff = correction
            .iter()
            .map(|row| [row[0] as f32, row[1] as f32, row[2] as f32])
            .collect();
        let offset = correction
            .iter()
            .map(|row| -(row.iter().zip(&dark).map(|(c, d)| c * d).sum::<f64>()) as f32)
            .collect();
        Ok(Corrector {
            lights: matrix.lights().to_vec(),
            channels,
            correction,
            coeff,
            offset,
            dark,
            saturation: options.saturation,
        })
    }

    /// The lights, in the order of the output planes.
    pub fn lights(&self) -> &[String] {
        &self.lights
    }

    /// The dark level per channel.
    pub fn dark(&self) -> &[f64] {
        &self.dark
    }

    /// The saturation level as set (`None`: each frame's largest count).
    pub fn saturation_setting(&self) -> Option<u16> {
        self.saturation
    }

    /// The saturation level used for `frame`.
    pub fn saturation_for(&self, frame: &Frame) -> u16 {
        self.saturation.unwrap_or(frame.max_count())
    }

    fn check(&self, frame: &Frame) -> Result<()> {
        if frame.channels() != self.channels {
            return Err(GlareError::invalid(
                "frame channels",
                frame.channels(),
                format!("{} (as the matrix)", self.channels),
            ));
        }
        Ok(())
    }

    /// 16-bit single-light images in the input's counts: rounded, clamped to 0..=65535.
    pub fn correct(&self, frame: &Frame) -> Result<Corrected<u16>> {
        self.check(frame)?;
        let n = frame.pixels();
        let mut planes = vec![vec![0u16; n]; self.lights.len()];
        let mut mask = vec![0u8; n];
        let stats = self.correct_into(frame, &mut planes, &mut mask)?;
        Ok(self.wrap(frame, planes, mask, stats))
    }

    /// Like [`Corrector::correct`] into caller-owned buffers (one per light, and the mask, each
    /// of `frame.pixels()` elements), for loops that reuse them.
    pub fn correct_into(
        &self,
        frame: &Frame,
        planes: &mut [Vec<u16>],
        mask: &mut [u8],
    ) -> Result<FrameStats> {
        self.run(frame, planes, mask)
    }

    /// 32-bit float single-light images: not rounded and not clamped (negative noise kept, so
    /// that averages stay unbiased).
    pub fn correct_float(&self, frame: &Frame) -> Result<Corrected<f32>> {
        self.check(frame)?;
        let n = frame.pixels();
        let mut planes = vec![vec![0f32; n]; self.lights.len()];
        let mut mask = vec![0u8; n];
        let stats = self.run(frame, &mut planes, &mut mask)?;
        Ok(self.wrap(frame, planes, mask, stats))
    }

    fn wrap<T>(
        &self,
        frame: &Frame,
        planes: Vec<Vec<T>>,
        mask: Vec<u8>,
        stats: FrameStats,
    ) -> Corrected<T> {
        let (width, height) = (frame.width(), frame.height());
        Corrected {
            lights: planes
                .into_iter()
                .map(|data| Plane {
                    width,
                    height,
                    data,
                })
                .collect(),
            mask: Plane {
                width,
                height,
                data: mask,
            },
            stats,
        }
    }

    fn run<T: Output>(
        &self,
        frame: &Frame,
        planes: &mut [Vec<T>],
        mask: &mut [u8],
    ) -> Result<FrameStats> {
        self.check(frame)?;
        let n = frame.pixels();
        if planes.len() != self.lights.len()
            || planes.iter().any(|p| p.len() != n)
            || mask.len() != n
        {
            return Err(GlareError::invalid(
                "output buffers",
                format!("{} planes", planes.len()),
                format!("{} planes and a mask of {n} pixels each", self.lights.len()),
            ));
        }
        let w = frame.width() as usize;
        let sat = self.saturation_for(frame);
        let rows_per_block = (BLOCK_PIXELS / w).max(1);
        let block = rows_per_block * w;
        let mut plane_blocks: Vec<_> = planes.iter_mut().map(|p| p.chunks_mut(block)).collect();
        type Task<'a, T> = (usize, Vec<&'a mut [T]>, &'a mut [u8]);
        let tasks: Vec<Task<T>> = mask
            .chunks_mut(block)
            .enumerate()
            .map(|(b, m)| {
                let outs = plane_blocks
                    .iter_mut()
                    .map(|c| c.next().expect("planes as long as the mask"))
                    .collect();
                (b, outs, m)
            })
            .collect();
        let data = frame.data();
        let kernel = Kernel {
            coeff: &self.coeff,
            offset: &self.offset,
            saturation: sat,
        };
        let nl = self.lights.len();
        let totals = tasks
            .into_par_iter()
            .map(|(b, mut outs, m)| {
                let start = b * block;
                let input = &data[3 * start..3 * (start + m.len())];
                let mut acc = Accumulator::new(nl);
                kernel.run(input, &mut outs, m, &mut acc);
                acc
            })
            .reduce(|| Accumulator::new(nl), Accumulator::merge);
        let channel_means: Vec<f64> = totals.sums.iter().map(|&s| s as f64 / n as f64).collect();
        let light_means = self
            .correction
            .iter()
            .map(|row| {
                row.iter()
                    .zip(&channel_means)
                    .zip(&self.dark)
                    .map(|((c, m), d)| c * (m - d))
                    .sum()
            })
            .collect();
        Ok(FrameStats {
            width: frame.width(),
            height: frame.height(),
            saturated_pixels: totals.saturated,
            saturation: sat,
            channel_means,
            light_means,
            below_zero: totals.low,
            above_max: totals.high,
        })
    }
}

/// Counts of one block.
struct Accumulator {
    sums: [u64; 3],
    saturated: u64,
    low: Vec<u64>,
    high: Vec<u64>,
}

impl Accumulator {
    fn new(lights: usize) -> Self {
        Accumulator {
            sums: [0; 3],
            saturated: 0,
            low: vec![0; lights],
            high: vec![0; lights],
        }
    }
    fn merge(mut self, other: Self) -> Self {
        for (a, b) in self.sums.iter_mut().zip(other.sums) {
            *a += b;
        }
        self.saturated += other.saturated;
        for (a, b) in self.low.iter_mut().zip(&other.low) {
            *a += b;
        }
        for (a, b) in self.high.iter_mut().zip(&other.high) {
            *a += b;
        }
        self
    }
}

/// An output sample type: how one chunk of one light is computed and stored.
pub trait Output: Copy + Send + Sync {
    /// Writes `c·(r, g, b) + o` into `out`; returns the counts (below −0.5, at or above 65535.5).
    fn store(r: &[f32], g: &[f32], b: &[f32], c: [f32; 3], o: f32, out: &mut [Self]) -> (u32, u32);
}

impl Output for u16 {
    #[inline(always)]
    fn store(r: &[f32], g: &[f32], b: &[f32], c: [f32; 3], o: f32, out: &mut [u16]) -> (u32, u32) {
        let (mut low, mut high) = (0u32, 0u32);
        // +0.5 and truncation = round half up for the non-negative values kept
        let o = o + 0.5;
        for j in 0..out.len() {
            let v = c[0] * r[j] + c[1] * g[j] + c[2] * b[j] + o;
            low += u32::from(v < 0.0);
            high += u32::from(v >= 65536.0);
            out[j] = v.clamp(0.0, 65535.0) as u16;
        }
        (low, high)
    }
}

impl Output for f32 {
    #[inline(always)]
    fn store(r: &[f32], g: &[f32], b: &[f32], c: [f32; 3], o: f32, out: &mut [f32]) -> (u32, u32) {
        let (mut low, mut high) = (0u32, 0u32);
        for j in 0..out.len() {
            let v = c[0] * r[j] + c[1] * g[j] + c[2] * b[j] + o;
            low += u32::from(v < -0.5);
            high += u32::from(v >= 65535.5);
            out[j] = v;
        }
        (low, high)
    }
}

struct Kernel<'a> {
    coeff: &'a [[f32; 3]],
    offset: &'a [f32],
    saturation: u16,
}

impl Kernel<'_> {
    fn run<T: Output>(
        &self,
        input: &[u16],
        outs: &mut [&mut [T]],
        mask: &mut [u8],
        acc: &mut Accumulator,
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2 (checked just above).
                unsafe { self.run_avx2(input, outs, mask, acc) };
                return;
            }
        }
        self.run_generic(input, outs, mask, acc);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn run_avx2<T: Output>(
        &self,
        input: &[u16],
        outs: &mut [&mut [T]],
        mask: &mut [u8],
        acc: &mut Accumulator,
    ) {
        self.run_generic(input, outs, mask, acc);
    }

    #[inline(always)]
    fn run_generic<T: Output>(
        &self,
        input: &[u16],
        outs: &mut [&mut [T]],
        mask: &mut [u8],
        acc: &mut Accumulator,
    ) {
        let mut r = [0f32; CHUNK];
        let mut g = [0f32; CHUNK];
        let mut b = [0f32; CHUNK];
        let sat = self.saturation;
        let n = mask.len();
        let mut start = 0;
        while start < n {
            let len = (n - start).min(CHUNK);
            let inp = &input[3 * start..3 * (start + len)];
            let m = &mut mask[start..start + len];
            let (rr, gg, bb) = (&mut r[..len], &mut g[..len], &mut b[..len]);
            // CHUNK × 65535 < 2³², so u32 sums cannot overflow within a chunk
            let (mut sr, mut sg, mut sb, mut ns) = (0u32, 0u32, 0u32, 0u32);
            for (j, px) in inp.chunks_exact(3).enumerate() {
                let (x, y, z) = (px[0], px[1], px[2]);
                rr[j] = f32::from(x);
                gg[j] = f32::from(y);
                bb[j] = f32::from(z);
                let s = u8::from(x.max(y).max(z) >= sat);
                m[j] = s.wrapping_neg();
                ns += u32::from(s);
                sr += u32::from(x);
                sg += u32::from(y);
                sb += u32::from(z);
            }
            acc.sums[0] += u64::from(sr);
            acc.sums[1] += u64::from(sg);
            acc.sums[2] += u64::from(sb);
            acc.saturated += u64::from(ns);
            for (i, out) in outs.iter_mut().enumerate() {
                let (lo, hi) = T::store(
                    rr,
                    gg,
                    bb,
                    self.coeff[i],
                    self.offset[i],
                    &mut out[start..start + len],
                );
                acc.low[i] += u64::from(lo);
                acc.high[i] += u64::from(hi);
            }
            start += len;
        }
    }
}
