//! The per-pixel correction `l = C·(I − dark)` (paper Eq. 13) of an in-memory frame, with the
//! clipping mask (paper Fig. 7) and the per-frame statistics, in one pass over the pixels.
//!
//! Blocks of rows run in parallel (rayon). On x86-64 with AVX2 (checked at run time) a hand
//! vectorised kernel takes 8 pixels per step: the interleaved u16 samples are split into R, G
//! and B with byte shuffles, the mask and channel sums are taken on the u16 lanes, and each light
//! is computed, counted (below 0, above 65535), clamped and packed in f32×8 registers, with the
//! same operations in the same order as the portable kernel, so both give identical bits. The
//! portable kernel (other CPUs, row tails) splits chunks of [`CHUNK`] pixels into three f32 rows
//! and runs a planar multiply–add per light. f32 is exact enough: a 16-bit count times a
//! coefficient keeps 24 significant bits, i.e. < 0.01 count of rounding error.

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
    matrix: TransferMatrix,
    matrix_file: Option<std::path::PathBuf>,
}

impl Corrector {
    /// Reads the matrix file at `path` (written by `glare crosstalk --out` or `glare calibrate
    /// --out`) and makes its correction with `options`; [`Corrector::matrix`] is the matrix.
    pub fn from_matrix_file(path: &std::path::Path, options: &CorrectionOptions) -> Result<Self> {
        let matrix = TransferMatrix::from_json_file(path)?;
        let mut corrector = Self::new(&matrix, options)?;
        corrector.matrix_file = Some(path.to_path_buf());
        Ok(corrector)
    }

    /// The transfer matrix the correction comes from.
    pub fn matrix(&self) -> &TransferMatrix {
        &self.matrix
    }

    /// The matrix file, when made by [`Corrector::from_matrix_file`].
    pub fn matrix_file(&self) -> Option<&std::path::Path> {
        self.matrix_file.as_deref()
    }

    /// The model line of results made with this correction.
    pub fn model(&self) -> String {
        format!(
            "l = C·(I − dark) per pixel (paper Eq. 13), C from {} ({:?}, condition number {:.3}); f32 arithmetic",
            self.matrix_file
                .as_ref()
                .map_or("the given matrix".into(), |p| p.display().to_string()),
            self.matrix.method(),
            self.matrix.condition_number()
        )
    }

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
            matrix: matrix.clone(),
            matrix_file: None,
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
pub trait Output: Copy + Send + Sync + simd::Lane {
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
        let done = match outs.len() {
            3 => simd::run::<T, 3>(self, input, outs, mask, acc),
            2 => simd::run::<T, 2>(self, input, outs, mask, acc),
            1 => simd::run::<T, 1>(self, input, outs, mask, acc),
            _ => 0,
        };
        let n = mask.len();
        let mut rest: Vec<&mut [T]> = outs.iter_mut().map(|o| &mut o[done..n]).collect();
        self.run_generic(&input[3 * done..3 * n], &mut rest, &mut mask[done..], acc);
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

/// The AVX2 kernel and the per-type store of its f32×8 results.
mod simd {
    #[cfg(target_arch = "x86_64")]
    use super::{Accumulator, Kernel};
    #[cfg(target_arch = "x86_64")]
    use std::arch::x86_64::*;

    /// How the AVX2 kernel stores a light: the rounding offset and the thresholds of the
    /// below-zero / above-max counts (as in [`super::Output::store`]).
    pub trait Lane: Sized {
        /// Added to the offset before storing (+0.5 then truncation rounds to u16).
        const ROUND: f32;
        /// `v < LOW` counts as below zero.
        const LOW: f32;
        /// `v ≥ HIGH` counts as above 65535.
        const HIGH: f32;
        /// Stores 8 values at `dst`.
        ///
        /// # Safety
        /// AVX2 must be available and `dst` valid for 8 writes.
        #[cfg(target_arch = "x86_64")]
        unsafe fn store8(dst: *mut Self, v: __m256);
    }

    impl Lane for u16 {
        const ROUND: f32 = 0.5;
        const LOW: f32 = 0.0;
        const HIGH: f32 = 65536.0;
        #[cfg(target_arch = "x86_64")]
        #[inline(always)]
        unsafe fn store8(dst: *mut u16, v: __m256) {
            // clamp as `f32::clamp(0, 65535) as u16`: truncation of a value in range
            let v = _mm256_min_ps(
                _mm256_max_ps(v, _mm256_setzero_ps()),
                _mm256_set1_ps(65535.0),
            );
            let q = _mm256_cvttps_epi32(v);
            let packed =
                _mm_packus_epi32(_mm256_castsi256_si128(q), _mm256_extracti128_si256::<1>(q));
            _mm_storeu_si128(dst as *mut __m128i, packed);
        }
    }

    impl Lane for f32 {
        const ROUND: f32 = 0.0;
        const LOW: f32 = -0.5;
        const HIGH: f32 = 65535.5;
        #[cfg(target_arch = "x86_64")]
        #[inline(always)]
        unsafe fn store8(dst: *mut f32, v: __m256) {
            _mm256_storeu_ps(dst, v);
        }
    }

    /// `pshufb` control moving u16 lane `i` to lane `o` for each `(o, i)`; other lanes zero.
    #[cfg(target_arch = "x86_64")]
    const fn shuffle(pairs: &[(usize, usize)]) -> [i8; 16] {
        let mut m = [-128i8; 16];
        let mut k = 0;
        while k < pairs.len() {
            let (o, i) = pairs[k];
            m[2 * o] = (2 * i) as i8;
            m[2 * o + 1] = (2 * i + 1) as i8;
            k += 1;
        }
        m
    }

    /// 8 RGB pixels = 24 u16 in three 128-bit loads: `SPLIT[channel][load]` gathers one
    /// channel's lanes of one load (pixel p, channel k is sample 3p + k).
    #[cfg(target_arch = "x86_64")]
    const SPLIT: [[[i8; 16]; 3]; 3] = [
        [
            shuffle(&[(0, 0), (1, 3), (2, 6)]),
            shuffle(&[(3, 1), (4, 4), (5, 7)]),
            shuffle(&[(6, 2), (7, 5)]),
        ],
        [
            shuffle(&[(0, 1), (1, 4), (2, 7)]),
            shuffle(&[(3, 2), (4, 5)]),
            shuffle(&[(5, 0), (6, 3), (7, 6)]),
        ],
        [
            shuffle(&[(0, 2), (1, 5)]),
            shuffle(&[(2, 0), (3, 3), (4, 6)]),
            shuffle(&[(5, 1), (6, 4), (7, 7)]),
        ],
    ];

    /// Steps of 8 pixels between flushes of the u32 lane sums (8192 × 65535 < 2³²).
    #[cfg(target_arch = "x86_64")]
    const FLUSH: usize = 8192;

    /// Corrects the first `mask.len() / 8 * 8` pixels of 3-channel `input` into `L` lights;
    /// returns that count (the caller does the tail).
    ///
    /// # Safety
    /// AVX2 must be available.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn run<T: super::Output, const L: usize>(
        k: &Kernel,
        input: &[u16],
        outs: &mut [&mut [T]],
        mask: &mut [u8],
        acc: &mut Accumulator,
    ) -> usize {
        let n = mask.len() / 8 * 8;
        // the raw-pointer accesses below stay inside these bounds
        assert!(
            input.len() >= 3 * n
                && outs.len() == L
                && outs.iter().all(|o| o.len() >= n)
                && k.coeff.len() >= L
                && k.offset.len() >= L
        );
        let load = |m: &[i8; 16]| _mm_loadu_si128(m.as_ptr() as *const __m128i);
        let split: [[__m128i; 3]; 3] =
            std::array::from_fn(|c| std::array::from_fn(|l| load(&SPLIT[c][l])));
        let coeff: [[__m256; 3]; L] =
            std::array::from_fn(|i| std::array::from_fn(|c| _mm256_set1_ps(k.coeff[i][c])));
        let offset: [__m256; L] = std::array::from_fn(|i| _mm256_set1_ps(k.offset[i] + T::ROUND));
        let (low_at, high_at) = (_mm256_set1_ps(T::LOW), _mm256_set1_ps(T::HIGH));
        let sat = _mm_set1_epi16(k.saturation as i16);
        let src = input.as_ptr();
        let dst: [*mut T; L] = std::array::from_fn(|i| outs[i].as_mut_ptr());
        let mptr = mask.as_mut_ptr();
        let mut j = 0;
        while j < n {
            let end = (j + 8 * FLUSH).min(n);
            let mut sums = [_mm256_setzero_si256(); 3];
            let mut low = [_mm256_setzero_si256(); L];
            let mut high = [_mm256_setzero_si256(); L];
            let mut saturated = _mm_setzero_si128();
            while j < end {
                let p = src.add(3 * j) as *const __m128i;
                let a = [
                    _mm_loadu_si128(p),
                    _mm_loadu_si128(p.add(1)),
                    _mm_loadu_si128(p.add(2)),
                ];
                let ch: [__m128i; 3] = std::array::from_fn(|c| {
                    _mm_or_si128(
                        _mm_or_si128(
                            _mm_shuffle_epi8(a[0], split[c][0]),
                            _mm_shuffle_epi8(a[1], split[c][1]),
                        ),
                        _mm_shuffle_epi8(a[2], split[c][2]),
                    )
                });
                // mask: max channel ≥ saturation (unsigned: max(m, sat) == m); 0xFFFF lanes
                let m = _mm_max_epu16(_mm_max_epu16(ch[0], ch[1]), ch[2]);
                let clipped = _mm_cmpeq_epi16(_mm_max_epu16(m, sat), m);
                saturated = _mm_sub_epi16(saturated, clipped);
                _mm_storel_epi64(
                    mptr.add(j) as *mut __m128i,
                    _mm_packs_epi16(clipped, clipped),
                );
                let wide: [__m256i; 3] = std::array::from_fn(|c| _mm256_cvtepu16_epi32(ch[c]));
                for c in 0..3 {
                    sums[c] = _mm256_add_epi32(sums[c], wide[c]);
                }
                let f: [__m256; 3] = std::array::from_fn(|c| _mm256_cvtepi32_ps(wide[c]));
                for i in 0..L {
                    // ((c0·r + c1·g) + c2·b) + o: the portable kernel's order, no FMA
                    let v = _mm256_add_ps(
                        _mm256_add_ps(
                            _mm256_add_ps(
                                _mm256_mul_ps(coeff[i][0], f[0]),
                                _mm256_mul_ps(coeff[i][1], f[1]),
                            ),
                            _mm256_mul_ps(coeff[i][2], f[2]),
                        ),
                        offset[i],
                    );
                    let lo = _mm256_cmp_ps::<_CMP_LT_OQ>(v, low_at);
                    let hi = _mm256_cmp_ps::<_CMP_GE_OQ>(v, high_at);
                    low[i] = _mm256_sub_epi32(low[i], _mm256_castps_si256(lo));
                    high[i] = _mm256_sub_epi32(high[i], _mm256_castps_si256(hi));
                    T::store8(dst[i].add(j), v);
                }
                j += 8;
            }
            let total = |v: __m256i| {
                let mut t = [0u32; 8];
                _mm256_storeu_si256(t.as_mut_ptr() as *mut __m256i, v);
                t.iter().map(|&x| u64::from(x)).sum::<u64>()
            };
            for (a, &v) in acc.sums.iter_mut().zip(&sums) {
                *a += total(v);
            }
            for i in 0..L {
                acc.low[i] += total(low[i]);
                acc.high[i] += total(high[i]);
            }
            let mut t = [0u16; 8];
            _mm_storeu_si128(t.as_mut_ptr() as *mut __m128i, saturated);
            acc.saturated += t.iter().map(|&x| u64::from(x)).sum::<u64>();
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pseudo-random counts with runs at 0 and at the top, and a saturation level inside.
    fn samples(n: usize, seed: u64) -> Vec<u16> {
        let mut s = seed;
        (0..3 * n)
            .map(|i| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                match i % 97 {
                    0..=4 => 0,
                    5..=9 => u16::MAX,
                    _ => (s >> 48) as u16,
                }
            })
            .collect()
    }

    fn run_both<T: Output + Default + PartialEq + std::fmt::Debug>(lights: usize, n: usize) {
        let coeff = [
            [1.2f32, -0.31, -0.07],
            [-0.2, 1.33, -0.21],
            [-0.05, -0.26, 1.1],
        ];
        let offset = [-100.0f32, -37.5, 0.0];
        let kernel = Kernel {
            coeff: &coeff[..lights],
            offset: &offset[..lights],
            saturation: 60000,
        };
        let input = samples(n, n as u64 + lights as u64);
        let mut results = Vec::new();
        for simd in [false, true] {
            let mut planes = vec![vec![T::default(); n]; lights];
            let mut outs: Vec<&mut [T]> = planes.iter_mut().map(|p| &mut p[..]).collect();
            let mut mask = vec![7u8; n];
            let mut acc = Accumulator::new(lights);
            if simd {
                #[cfg(target_arch = "x86_64")]
                if std::is_x86_feature_detected!("avx2") {
                    // SAFETY: AVX2 checked just above
                    unsafe { kernel.run_avx2(&input, &mut outs, &mut mask, &mut acc) };
                } else {
                    return;
                }
                #[cfg(not(target_arch = "x86_64"))]
                return;
            } else {
                kernel.run_generic(&input, &mut outs, &mut mask, &mut acc);
            }
            let (sums, sat) = (acc.sums, acc.saturated);
            results.push((planes, mask, sums, sat, acc.low, acc.high));
        }
        assert_eq!(results[0], results[1], "{lights} lights, {n} pixels");
        let (_, mask, _, sat, low, high) = &results[0];
        assert!(mask.iter().all(|&m| m == 0 || m == 255));
        assert_eq!(*sat, mask.iter().filter(|&&m| m == 255).count() as u64);
        if n >= 1000 {
            // the data reach every branch: clipped pixels, values below 0 and above 65535
            assert!(*sat > 0 && low.iter().all(|&l| l > 0) && high.iter().any(|&h| h > 0));
        }
    }

    #[test]
    fn vectorised_kernel_gives_the_portable_kernels_bits() {
        // lengths around the 8-pixel step and the flush of the lane sums (8192 steps)
        for n in [1, 7, 8, 9, 255, 256, 1000, 8 * 8192 + 13] {
            for lights in 1..=3 {
                run_both::<u16>(lights, n);
                run_both::<f32>(lights, n);
            }
        }
    }
}
