//! Colour correction speed (issue: ≥ 500 Mpixel/s for the correction step on the 2-core
//! machine; frames/s for a 1024×1024 16-bit RGB sequence read + correct + write, TIFF and PNG).
//!
//! - `correct_frame/*`: `Corrector::correct_into` on an in-memory 1024×1024 16-bit frame
//!   (3 lights × 3 channels, dark level, mask, statistics), all threads and one thread.
//! - `sequence/*`: `correct_recording` over a recording on disk, fresh output directory per run:
//!   uncompressed TIFF in → 16-bit PNG out (the default), TIFF in → 16-bit TIFF out, PNG in →
//!   PNG out; and, as the disk-speed peer measured in the same run, `copy_tiff`: reading every
//!   input file and writing the same number of bytes as the TIFF → TIFF run writes.
//!
//! Frames: GLARE_BENCH_FRAMES (default 100) TIFF frames, a third as many PNG frames. The
//! recording is written once to a temporary directory (on the same disk as /tmp).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use glare::imaging::{
    correct_recording, mix_frame, write_atomic, write_frame, CorrectionOptions, Corrector, Frame,
    MixOptions, OutputFormat, Plane, Recording, SequenceOptions,
};
use glare::spectrum::{CameraResponse, SpectralCurve, TransferMatrix};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const SIDE: u32 = 1024;

fn matrix() -> TransferMatrix {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("references/spectra");
    let lights: Vec<(String, SpectralCurve)> = [
        ("blue", "blue_455.csv"),
        ("green", "green_521.csv"),
        ("red", "red_632.csv"),
    ]
    .iter()
    .map(|(n, f)| {
        (
            n.to_string(),
            SpectralCurve::from_csv_file(&dir.join(f)).unwrap(),
        )
    })
    .collect();
    let camera = CameraResponse::from_csv_file(&dir.join("camera_rgb.csv")).unwrap();
    TransferMatrix::from_spectra(&lights, &camera, None, serde_json::Value::Null).unwrap()
}

/// A droplet-like frame: backlit background with a shadow, glare points, noise.
fn frame(t: &TransferMatrix, seed: u64) -> Frame {
    let (w, h) = (SIDE, SIDE);
    let (cx, cy, r) = (w as f32 / 2.0, h as f32 / 2.0, w as f32 / 4.0);
    let mut planes = vec![vec![0f32; (w * h) as usize]; 3];
    for y in 0..h {
        for x in 0..w {
            let (dx, dy) = (x as f32 - cx, y as f32 - cy);
            let d = (dx * dx + dy * dy).sqrt();
            let i = (y * w + x) as usize;
            planes[0][i] = 3000.0 / (1.0 + ((r - d) / 2.0).exp());
            let g = |ox: f32, oy: f32, a: f32| {
                a * (-((dx - ox).powi(2) + (dy - oy).powi(2)) / 50.0).exp()
            };
            planes[1][i] = g(-0.7 * r, -0.3 * r, 20000.0);
            planes[2][i] = g(0.75 * r, -0.2 * r, 18000.0);
        }
    }
    let lights: Vec<Plane<f32>> = planes
        .into_iter()
        .map(|data| Plane {
            width: w,
            height: h,
            data,
        })
        .collect();
    mix_frame(
        &lights,
        t,
        &MixOptions {
            dark: 100.0,
            read_noise: 4.0,
            seed,
            ..MixOptions::default()
        },
    )
    .unwrap()
}

fn bench_frame(c: &mut Criterion) {
    let t = matrix();
    let f = frame(&t, 1);
    let corr = Corrector::new(
        &t,
        &CorrectionOptions {
            dark: vec![100.0],
            saturation: None,
        },
    )
    .unwrap();
    let n = f.pixels();
    let mut planes = vec![vec![0u16; n]; 3];
    let mut mask = vec![0u8; n];
    let mut g = c.benchmark_group("correct_frame");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("1024x1024_all_threads", |b| {
        b.iter(|| corr.correct_into(&f, &mut planes, &mut mask).unwrap())
    });
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    g.bench_function("1024x1024_one_thread", |b| {
        one.install(|| b.iter(|| corr.correct_into(&f, &mut planes, &mut mask).unwrap()))
    });
    g.finish();
    // The machine is shared: the fastest of many runs is the least disturbed by other
    // processes (criterion's mean above includes their load). Printed with the load average.
    let best = |label: &str, run: &mut dyn FnMut()| {
        let mut t = f64::INFINITY;
        for _ in 0..300 {
            let s = Instant::now();
            run();
            t = t.min(s.elapsed().as_secs_f64());
        }
        let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
        println!(
            "correct_frame/{label}: best of 300 {:.3} ms = {:.0} Mpixel/s (load average {})",
            1e3 * t,
            n as f64 / t / 1e6,
            load.split_whitespace()
                .take(3)
                .collect::<Vec<_>>()
                .join(" ")
        );
    };
    best("all_threads", &mut || {
        corr.correct_into(&f, &mut planes, &mut mask).unwrap();
    });
    one.install(|| {
        best("one_thread", &mut || {
            corr.correct_into(&f, &mut planes, &mut mask).unwrap();
        })
    });
}

fn dir_bytes(d: &Path) -> u64 {
    std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap().len())
        .sum()
}

fn bench_sequence(c: &mut Criterion) {
    let frames: usize = std::env::var("GLARE_BENCH_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100);
    let t = matrix();
    let tmp = tempfile::tempdir().unwrap();
    let tiff_dir = tmp.path().join("tiff");
    let png_dir = tmp.path().join("png");
    let base = frame(&t, 1);
    for j in 0..frames {
        write_frame(&tiff_dir.join(format!("f{j:05}.tif")), &base).unwrap();
        if j < frames.div_ceil(3) {
            write_frame(&png_dir.join(format!("f{j:05}.png")), &base).unwrap();
        }
    }
    let corr = Corrector::new(
        &t,
        &CorrectionOptions {
            dark: vec![100.0],
            saturation: None,
        },
    )
    .unwrap();
    let out_root = tmp.path().join("out");
    let run = |input: &Path, format: OutputFormat, run: usize| -> (Duration, PathBuf) {
        let rec = Recording::open(input).unwrap();
        let out = out_root.join(format!("run{run}"));
        let opts = SequenceOptions {
            output: out.clone(),
            format,
            resume: false,
        };
        let start = Instant::now();
        let report = correct_recording(&rec, &corr, &opts, &glare::progress::Silent).unwrap();
        let el = start.elapsed();
        assert_eq!(report.failed, 0);
        (el, out)
    };
    let mut g = c.benchmark_group("sequence");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(20));
    let counter = std::cell::Cell::new(0usize);
    let mut tiff_out_bytes = 0u64;
    for (name, input, format, n) in [
        ("tiff_in_png_out", &tiff_dir, OutputFormat::Png16, frames),
        ("tiff_in_tiff_out", &tiff_dir, OutputFormat::Tiff16, frames),
        (
            "png_in_png_out",
            &png_dir,
            OutputFormat::Png16,
            frames.div_ceil(3),
        ),
    ] {
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(BenchmarkId::new(name, format!("{n}_frames")), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    counter.set(counter.get() + 1);
                    let (el, out) = run(input, format, counter.get());
                    if format == OutputFormat::Tiff16 {
                        tiff_out_bytes = dir_bytes(&out);
                    }
                    std::fs::remove_dir_all(&out).unwrap();
                    total += el;
                }
                total
            })
        });
    }
    // the disk-speed peer: read the TIFF inputs, write as many bytes as the TIFF run wrote
    let inputs: Vec<PathBuf> = Recording::open(&tiff_dir).unwrap().files;
    let per_file = (tiff_out_bytes / frames as u64) as usize;
    g.throughput(Throughput::Elements(frames as u64));
    g.bench_function(
        BenchmarkId::new("copy_tiff", format!("{frames}_frames")),
        |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    counter.set(counter.get() + 1);
                    let out = out_root.join(format!("copy{}", counter.get()));
                    let start = Instant::now();
                    use rayon::prelude::*;
                    inputs.par_iter().enumerate().for_each(|(j, p)| {
                        let mut buf = std::fs::read(p).unwrap();
                        buf.resize(per_file.max(1), 0);
                        write_atomic(&out.join(format!("c{j}.bin")), &buf).unwrap();
                    });
                    total += start.elapsed();
                    std::fs::remove_dir_all(&out).unwrap();
                }
                total
            })
        },
    );
    g.finish();
}

criterion_group!(benches, bench_frame, bench_sequence);
criterion_main!(benches);
