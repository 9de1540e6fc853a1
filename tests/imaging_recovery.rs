//! Synthetic recordings with a known answer: single-light images of a droplet mixed by a known
//! T (paper Eq. 12) with a dark level, noise and clipped glare points. ASC and ISC must recover
//! the single-light images within the stated tolerances away from clipping, and the mask must
//! find exactly the clipped pixels.
//!
//! Tolerances (16-bit, droplet frames 160×120, T from the shipped example curves, κ = 1.65):
//! - noiseless, ASC: |error| ≤ ½ Σ_k |C_ik| + ½ count (the rounding of the recorded channels
//!   and of the output), i.e. ≤ 1.2 counts, at every unclipped pixel;
//! - noisy (read σ = 4, shot noise 2 e⁻/count), ASC, float output: the error is unbiased and
//!   distributed as the propagated noise σ_i = √(Σ_k C_ik² σ_k²): RMS(error/σ) within 10 % of 1,
//!   |mean(error/σ)| < 0.05, max |error/σ| < 6;
//! - ISC from 6 calibration frames per light: |T̂_ISC − T̂| ≤ 0.001 (mean; measured 2.6e-4),
//!   0.015 (percentile 99.9; measured 9.7e-3), 0.02 (max; measured 1.25e-2). Max and percentile
//!   are biased upward by the noise on the weak channels (worst: the red and green channels'
//!   response to the backlight, 3 % and 19 % of its counts); the images are then within
//!   6σ_i + 1.5·tol·Σ_j l_j (the propagated noise plus the crosstalk left by T̂_ISC − T̂).
#![allow(clippy::needless_range_loop)] // per-light/per-channel loops index several arrays at once

mod colour_common;

use colour_common::{asc_matrix, droplet_lights, only};
use glare::imaging::{
    calibrate, frame_statistic, mix_frame, write_frame, CalibrationOptions, CorrectionOptions,
    Corrector, Frame, MixOptions, Plane, Recording, Statistic,
};
use glare::spectrum::TransferMatrix;
use serde_json::Value;

const W: u32 = 160;
const H: u32 = 120;
const DARK: f64 = 100.0;

fn corrector(t: &TransferMatrix, dark: f64) -> Corrector {
    Corrector::new(
        t,
        &CorrectionOptions {
            dark: vec![dark],
            saturation: None,
        },
    )
    .unwrap()
}

#[test]
fn asc_recovers_a_noiseless_recording_and_the_mask_finds_the_clipped_pixels() {
    let t = asc_matrix();
    // the green light's upper glare point is 8× too bright: 96000 counts, clipped
    let lights = droplet_lights(W, H, 1.0, 0, 8.0);
    let frame = mix_frame(
        &lights,
        &t,
        &MixOptions {
            dark: DARK,
            ..MixOptions::default()
        },
    )
    .unwrap();
    let out = corrector(&t, DARK).correct(&frame).unwrap();
    let n = t.normalized();
    let (mut clipped, mut max_err_unclipped, mut max_err_clipped) = (0, 0.0f64, 0.0f64);
    for p in 0..(W * H) as usize {
        // independent of the kernel: a recorded channel is 65535 iff its exact value ≥ 65534.5
        let expect_clipped = (0..3).any(|k| {
            (0..3)
                .map(|i| n[k][i] * f64::from(lights[i].data[p]))
                .sum::<f64>()
                + DARK
                >= 65534.5
        });
        assert_eq!(out.mask.data[p] == 255, expect_clipped, "mask at pixel {p}");
        assert!(out.mask.data[p] == 0 || out.mask.data[p] == 255);
        for i in 0..3 {
            let err = (f64::from(out.lights[i].data[p]) - f64::from(lights[i].data[p])).abs();
            if expect_clipped {
                max_err_clipped = max_err_clipped.max(err);
            } else {
                let bound =
                    0.5 * t.correction()[i].iter().map(|c| c.abs()).sum::<f64>() + 0.5 + 1e-3;
                assert!(err <= bound, "light {i} pixel {p}: error {err} > {bound}");
                max_err_unclipped = max_err_unclipped.max(err);
            }
        }
        clipped += usize::from(expect_clipped);
    }
    assert!(clipped > 20, "{clipped}");
    assert_eq!(out.stats.saturated_pixels, clipped as u64);
    assert!(max_err_unclipped <= 1.2, "{max_err_unclipped}");
    // inside the mask the linear model is broken: the error is thousands of counts
    assert!(max_err_clipped > 1000.0, "{max_err_clipped}");
    // channel means and the linear light means
    for k in 0..3 {
        let m = frame
            .data()
            .iter()
            .skip(k)
            .step_by(3)
            .map(|&v| f64::from(v))
            .sum::<f64>()
            / (W * H) as f64;
        assert!((out.stats.channel_means[k] - m).abs() < 1e-9);
    }
}

/// Per-pixel σ of light i's corrected value for read noise σ_r and gain g (e⁻/count).
fn propagated_sigma(
    t: &TransferMatrix,
    lights: &[Plane<f32>],
    p: usize,
    i: usize,
    read: f64,
    gain: f64,
) -> f64 {
    let n = t.normalized();
    (0..3)
        .map(|k| {
            let s: f64 = (0..3).map(|j| n[k][j] * f64::from(lights[j].data[p])).sum();
            // + 1/12: the rounding of the recorded count
            t.correction()[i][k].powi(2) * (read * read + s / gain + 1.0 / 12.0)
        })
        .sum::<f64>()
        .sqrt()
}

#[test]
fn asc_recovery_with_noise_is_unbiased_within_the_propagated_noise() {
    let t = asc_matrix();
    let lights = droplet_lights(W, H, 1.0, 3, 1.0);
    let (read, gain) = (4.0, 2.0);
    let frame = mix_frame(
        &lights,
        &t,
        &MixOptions {
            dark: DARK,
            read_noise: read,
            gain_e_per_count: Some(gain),
            seed: 7,
            ..MixOptions::default()
        },
    )
    .unwrap();
    let c = corrector(&t, DARK);
    let out = c.correct_float(&frame).unwrap();
    assert_eq!(out.stats.saturated_pixels, 0);
    for i in 0..3 {
        let (mut sum_z, mut sum_z2, mut max_z) = (0.0, 0.0, 0.0f64);
        let n = (W * H) as usize;
        for p in 0..n {
            let s = propagated_sigma(&t, &lights, p, i, read, gain);
            let z = (f64::from(out.lights[i].data[p]) - f64::from(lights[i].data[p])) / s;
            sum_z += z;
            sum_z2 += z * z;
            max_z = max_z.max(z.abs());
        }
        let (mean, rms) = (sum_z / n as f64, (sum_z2 / n as f64).sqrt());
        assert!(mean.abs() < 0.05, "light {i}: mean z {mean}");
        assert!((rms - 1.0).abs() < 0.1, "light {i}: rms z {rms}");
        assert!(max_z < 6.0, "light {i}: max z {max_z}");
    }
    // the 16-bit output is the float output rounded and clamped (same kernel, two stores)
    let out16 = c.correct(&frame).unwrap();
    for i in 0..3 {
        for (a, b) in out16.lights[i].data.iter().zip(&out.lights[i].data) {
            let want = (f64::from(*b) + 0.5).floor().clamp(0.0, 65535.0);
            assert!((f64::from(*a) - want).abs() <= 1.0, "{a} vs {b}");
        }
        let negative = out.lights[i].data.iter().filter(|&&v| v < -0.5).count() as u64;
        assert_eq!(out16.stats.below_zero[i], negative);
    }
}

fn isc_frames(dir: &std::path::Path, t: &TransferMatrix) -> Vec<(String, Recording)> {
    let names = ["blue", "green", "red"];
    let mut sets = Vec::new();
    for (i, name) in names.iter().enumerate() {
        let d = dir.join(name);
        for j in 0..6 {
            // the green calibration frames have a clipped glare point
            let hot = if i == 1 { 8.0 } else { 1.0 };
            let l = only(droplet_lights(W, H, 1.0, j, hot), i);
            let f = mix_frame(
                &l,
                t,
                &MixOptions {
                    dark: DARK,
                    read_noise: 4.0,
                    gain_e_per_count: Some(2.0),
                    seed: 100 + j as u64 + 10 * i as u64,
                    ..MixOptions::default()
                },
            )
            .unwrap();
            write_frame(&d.join(format!("cal{j:03}.png")), &f).unwrap();
        }
        sets.push((name.to_string(), Recording::open(&d).unwrap()));
    }
    sets
}

#[test]
fn isc_from_calibration_frames_recovers_the_matrix_and_the_images() {
    let t = asc_matrix();
    let dir = tempfile::tempdir().unwrap();
    let sets = isc_frames(dir.path(), &t);
    let lights = droplet_lights(W, H, 1.0, 9, 1.0);
    let (read, gain) = (4.0, 2.0);
    let frame = mix_frame(
        &lights,
        &t,
        &MixOptions {
            dark: DARK,
            read_noise: read,
            gain_e_per_count: Some(gain),
            seed: 99,
            ..MixOptions::default()
        },
    )
    .unwrap();
    for (statistic, tol) in [
        (Statistic::Mean, 0.001),
        (Statistic::Percentile(99.9), 0.015),
        (Statistic::Max, 0.02),
    ] {
        let cal = calibrate(
            &sets,
            &CalibrationOptions {
                statistic,
                dark: vec![DARK],
                ..CalibrationOptions::default()
            },
        )
        .unwrap();
        let m = &cal.matrix;
        let mut worst = 0.0f64;
        for k in 0..3 {
            for i in 0..3 {
                worst = worst.max((m.normalized()[k][i] - t.normalized()[k][i]).abs());
            }
        }
        assert!(worst <= tol, "{statistic:?}: |T̂_ISC − T̂| = {worst} > {tol}");
        // frames and excluded pixels are reported; only the green set has clipped pixels
        for (l, c) in cal.lights.iter().enumerate() {
            assert_eq!(c.frames_used, 6);
            assert!(c.frames_failed.is_empty());
            assert_eq!(
                c.pixels_excluded > 0,
                l == 1,
                "{}: {}",
                c.light,
                c.pixels_excluded
            );
            assert_eq!(c.pixels_used + c.pixels_excluded, 6 * u64::from(W * H));
        }
        assert_eq!(m.source()["method"], Value::from("ISC"));
        // recovery with the ISC matrix
        let out = corrector(m, DARK).correct_float(&frame).unwrap();
        for i in 0..3 {
            for p in 0..(W * H) as usize {
                let s = propagated_sigma(&t, &lights, p, i, read, gain);
                let total: f64 = (0..3).map(|j| f64::from(lights[j].data[p])).sum();
                let err = (f64::from(out.lights[i].data[p]) - f64::from(lights[i].data[p])).abs();
                assert!(
                    err <= 6.0 * s + 1.5 * tol * total,
                    "{statistic:?} light {i} px {p}: {err}"
                );
            }
        }
    }
}

#[test]
fn frame_statistic_excludes_saturated_pixels_in_every_channel() {
    // pixel 0 is clipped in R only; its G and B must not count either
    let data = vec![65535, 900, 800, 1000, 100, 50, 2000, 200, 100, 500, 50, 25];
    let f = Frame::new(4, 1, 3, 16, data).unwrap();
    let s = frame_statistic(&f, Statistic::Max, 65535).unwrap().unwrap();
    assert_eq!(s.values, vec![2000.0, 200.0, 100.0]);
    assert_eq!((s.pixels_used, s.pixels_excluded), (3, 1));
    let s = frame_statistic(&f, Statistic::Mean, 65535)
        .unwrap()
        .unwrap();
    assert!((s.values[0] - 3500.0 / 3.0).abs() < 1e-9);
    let s = frame_statistic(&f, Statistic::Percentile(50.0), 65535)
        .unwrap()
        .unwrap();
    assert_eq!(s.values, vec![1000.0, 100.0, 50.0]);
    // a lower saturation level excludes more; everything saturated gives None
    let s = frame_statistic(&f, Statistic::Max, 1500).unwrap().unwrap();
    assert_eq!(s.pixels_excluded, 2);
    assert!(frame_statistic(&f, Statistic::Max, 10).unwrap().is_none());
    assert!(frame_statistic(&f, Statistic::Percentile(0.0), 100).is_err());
    assert!(frame_statistic(&f, Statistic::Percentile(101.0), 100).is_err());
}

/// Scalar f64 reference of the kernel: round-half-up of C·(I − d), clamped.
fn reference(c: &[Vec<f64>], px: &[u16], dark: f64) -> Vec<f64> {
    c.iter()
        .map(|row| {
            let v: f64 = row
                .iter()
                .zip(px)
                .map(|(ci, &x)| ci * (f64::from(x) - dark))
                .sum();
            (v + 0.5).floor().clamp(0.0, 65535.0)
        })
        .collect()
}

#[test]
fn kernel_matches_a_scalar_reference_on_odd_sizes_and_extreme_matrices() {
    // widths that are not multiples of the chunk, 1×1, and a matrix with large and negative
    // coefficients that drives values far below 0 and above 65535
    let raw = vec![
        vec![1.0, 0.9, 0.1],
        vec![0.9, 1.0, 0.2],
        vec![0.05, 0.3, 1.0],
    ];
    let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let t = TransferMatrix::from_raw(
        names(&["a", "b", "c"]),
        names(&["R", "G", "B"]),
        raw,
        Value::Null,
    )
    .unwrap();
    assert!(t.correction().iter().flatten().any(|&c| c.abs() > 3.0));
    for &(w, h) in &[(1u32, 1u32), (257, 3), (1000, 2), (3, 300)] {
        let data: Vec<u16> = (0..w * h * 3)
            .map(|i| ((i as u64 * 2654435761) % 65536) as u16)
            .collect();
        let f = Frame::new(w, h, 3, 16, data.clone()).unwrap();
        let c = corrector(&t, 37.0);
        let out = c.correct(&f).unwrap();
        let (mut low, mut high) = (vec![0u64; 3], vec![0u64; 3]);
        for p in 0..(w * h) as usize {
            let px = &data[3 * p..3 * p + 3];
            let want = reference(t.correction(), px, 37.0);
            for i in 0..3 {
                let v: f64 = t.correction()[i]
                    .iter()
                    .zip(px)
                    .map(|(ci, &x)| ci * (f64::from(x) - 37.0))
                    .sum();
                low[i] += u64::from(v < -0.5);
                high[i] += u64::from(v >= 65535.5);
                // f32 against f64: at most one count apart (a value at a .5 boundary)
                assert!(
                    (f64::from(out.lights[i].data[p]) - want[i]).abs() <= 1.0,
                    "{w}×{h} px {p}"
                );
            }
            assert_eq!(out.mask.data[p] == 255, px.contains(&65535));
        }
        // counts agree up to values within f32 rounding of the thresholds
        for i in 0..3 {
            assert!(
                out.stats.below_zero[i].abs_diff(low[i]) <= 2
                    && out.stats.above_max[i].abs_diff(high[i]) <= 2
            );
        }
    }
}

#[test]
fn identity_dark_and_saturation_edge_cases() {
    let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let eye = TransferMatrix::from_raw(
        names(&["r", "g", "b"]),
        names(&["R", "G", "B"]),
        vec![
            vec![1.0, 0.0, 0.0],
            vec![0.0, 1.0, 0.0],
            vec![0.0, 0.0, 1.0],
        ],
        Value::Null,
    )
    .unwrap();
    let data: Vec<u16> = (0..300u32).map(|i| (i * 217 % 65536) as u16).collect();
    let f = Frame::new(10, 10, 3, 16, data.clone()).unwrap();
    let out = corrector(&eye, 0.0).correct(&f).unwrap();
    for i in 0..3 {
        let want: Vec<u16> = data.iter().skip(i).step_by(3).copied().collect();
        assert_eq!(out.lights[i].data, want);
    }
    // a dark level above every value: all clamped to 0 and counted
    let dim = Frame::new(4, 4, 3, 16, vec![50; 48]).unwrap();
    let out = corrector(&eye, 80.0).correct(&dim).unwrap();
    assert!(out.lights.iter().all(|p| p.data.iter().all(|&v| v == 0)));
    assert_eq!(out.stats.below_zero, vec![16, 16, 16]);
    assert!((out.stats.light_means[0] + 30.0).abs() < 1e-9);
    // a custom saturation level; 8-bit frames saturate at 255 by default
    let c = Corrector::new(
        &eye,
        &CorrectionOptions {
            dark: vec![],
            saturation: Some(4000),
        },
    )
    .unwrap();
    let masked = c
        .correct(&f)
        .unwrap()
        .mask
        .data
        .iter()
        .filter(|&&m| m == 255)
        .count();
    let want = data
        .chunks(3)
        .filter(|px| px.iter().any(|&v| v >= 4000))
        .count();
    assert_eq!(masked, want);
    let f8 = Frame::new(2, 1, 3, 8, vec![255, 0, 0, 254, 254, 254]).unwrap();
    assert_eq!(
        corrector(&eye, 0.0).correct(&f8).unwrap().mask.data,
        vec![255, 0]
    );
    // bad options
    for opts in [
        CorrectionOptions {
            dark: vec![1.0, 2.0],
            saturation: None,
        },
        CorrectionOptions {
            dark: vec![-1.0],
            saturation: None,
        },
        CorrectionOptions {
            dark: vec![f64::NAN],
            saturation: None,
        },
        CorrectionOptions {
            dark: vec![],
            saturation: Some(0),
        },
    ] {
        assert!(Corrector::new(&eye, &opts).is_err(), "{opts:?}");
    }
    let four = TransferMatrix::from_raw(
        names(&["r", "g", "b"]),
        names(&["R", "G", "B", "W"]),
        vec![
            vec![1.0, 0.0, 0.0],
            vec![0.0, 1.0, 0.0],
            vec![0.0, 0.0, 1.0],
            vec![0.5; 3],
        ],
        Value::Null,
    )
    .unwrap();
    let e = Corrector::new(&four, &CorrectionOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("3 channels"), "{e}");
}

#[test]
fn eight_bit_recordings_mask_and_recover_in_their_own_counts() {
    let t = asc_matrix();
    let lights: Vec<Plane<f32>> = droplet_lights(W, H, 1.0, 1, 8.0)
        .into_iter()
        .map(|mut p| {
            p.data.iter_mut().for_each(|v| *v /= 80.0);
            p
        })
        .collect();
    let frame = mix_frame(
        &lights,
        &t,
        &MixOptions {
            bit_depth: 8,
            dark: 2.0,
            ..MixOptions::default()
        },
    )
    .unwrap();
    assert_eq!(frame.bit_depth(), 8);
    let out = corrector(&t, 2.0).correct(&frame).unwrap();
    assert!(out.stats.saturated_pixels > 0);
    for p in 0..(W * H) as usize {
        if out.mask.data[p] == 0 {
            for i in 0..3 {
                let err = (f64::from(out.lights[i].data[p]) - f64::from(lights[i].data[p])).abs();
                assert!(err <= 1.2, "{err}");
            }
        }
    }
}
