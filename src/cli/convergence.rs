//! `glare convergence`: error against number of terms and against run time, so a user can pick
//! speed or accuracy knowingly.

use super::common::SphereArgs;
use super::common::{finite, parse_angles, print_json, write_atomic, Timer};
use anyhow::Result;
use clap::{Args, Subcommand};
use glare::mie::{self, TermRule};
use glare::plot::{self, Figure, Series, VLine};
use num_complex::Complex64;
use serde_json::{json, Value};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ConvergenceArgs {
    #[command(subcommand)]
    pub what: ConvergenceCommand,
}

#[derive(Subcommand, Debug)]
pub enum ConvergenceCommand {
    /// Lorenz–Mie: error of S1, S2 (against a many-term run) versus terms and run time.
    #[command(
        after_help = "Example:\n  glare convergence mie --x 1000 --m 1.33 --plot conv.png --json"
    )]
    Mie(ConvergenceMieArgs),
    /// Glare-point image: error against quadrature points, Debye orders and wavelength samples.
    #[command(
        after_help = "Example:\n  glare convergence image --theta 95 --diameter-mm 2 --plot conv-image.png --json"
    )]
    Image(super::convergence_image::ConvergenceImageArgs),
}

#[derive(Args, Debug)]
pub struct ConvergenceMieArgs {
    #[command(flatten)]
    pub sphere: SphereArgs,
    /// Angles at which the error is taken (max over them).
    #[arg(long, default_value = "0:180:0.25")]
    pub angles: String,
    /// Number of term counts to try.
    #[arg(long, default_value_t = 40)]
    pub points: usize,
    /// Plot the error against terms and against run time (.png or .svg).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: ConvergenceArgs) -> Result<()> {
    match args.what {
        ConvergenceCommand::Mie(a) => run_mie(a),
        ConvergenceCommand::Image(a) => super::convergence_image::run(a),
    }
}

/// One truncation: terms, errors of S1 and S2 (max_θ |S − S_ref| / max_θ |S_ref|), run time.
struct Point {
    terms: usize,
    error_s1: f64,
    error_s2: f64,
    /// max over angles and S1, S2 of |S − S_ref| / |S_ref| (dim angles dominate).
    error_pointwise: f64,
    time_s: f64,
}

fn pointwise_error(s: &[Complex64], s_ref: &[Complex64]) -> f64 {
    s.iter()
        .zip(s_ref)
        .filter(|(_, b)| b.norm() > 0.0)
        .map(|(a, b)| (a - b).norm() / b.norm())
        .fold(0.0, f64::max)
}

fn relative_max_error(s: &[Complex64], s_ref: &[Complex64]) -> f64 {
    let peak = s_ref.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let worst = s
        .iter()
        .zip(s_ref)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    if peak > 0.0 {
        worst / peak
    } else {
        worst
    }
}

fn run_mie(args: ConvergenceMieArgs) -> Result<()> {
    let timer = Timer::start();
    let sphere = args.sphere.resolve()?;
    let angles = parse_angles("angles", &args.angles)?;
    let points_wanted = args.points.clamp(3, 400);
    let (x, m) = (sphere.x, sphere.m);

    // Reference: the default (full-precision) cut plus 10 x^{1/3} + 30 more terms.
    let default_c = mie::coefficients(x, m, TermRule::default())?;
    let n_default = default_c.terms();
    let n_wiscombe = default_c.wiscombe_terms();
    let n_ref = n_default + (10.0 * x.cbrt()) as usize + 30;
    let reference = mie::coefficients(x, m, TermRule::Fixed(n_ref))?;
    let n_ref = reference.terms();
    let ref_amp = mie::amplitudes(&reference, &angles)?;

    // Term counts from where the series starts to converge (≈ 0.8 x) to the reference.
    // A quarter of the points where the series has not started to converge (0.8x … x), the
    // rest from x to the reference, where the error falls by 20 orders within ~10 x^{1/3} terms.
    let n_lo = ((0.8 * x) as usize).clamp(1, n_ref);
    let n_mid = (x as usize).clamp(n_lo, n_ref);
    let coarse = points_wanted / 4;
    let fine = points_wanted - coarse;
    let mut counts: Vec<usize> = (0..coarse)
        .map(|i| n_lo + (n_mid - n_lo) * i / coarse.max(1))
        .chain((0..fine).map(|i| n_mid + (n_ref - n_mid) * i / (fine - 1).max(1)))
        .map(|n| n.clamp(1, n_ref))
        .collect();
    counts.extend([n_wiscombe.min(n_ref), n_default.min(n_ref)]);
    counts.sort_unstable();
    counts.dedup();

    let mut points = Vec::with_capacity(counts.len());
    for &n in &counts {
        // Best of 3: the machine is shared, single runs are noisy.
        let mut time_s = f64::INFINITY;
        let mut run = None;
        for _ in 0..3 {
            let t = Timer::start();
            let c = mie::coefficients(x, m, TermRule::Fixed(n))?;
            let amp = mie::amplitudes(&c, &angles)?;
            time_s = time_s.min(t.elapsed_s());
            run = Some((c, amp));
        }
        let (c, amp) = run.expect("three runs");
        points.push(Point {
            terms: c.terms(),
            error_s1: relative_max_error(&amp.s1, &ref_amp.s1),
            error_s2: relative_max_error(&amp.s2, &ref_amp.s2),
            error_pointwise: pointwise_error(&amp.s1, &ref_amp.s1)
                .max(pointwise_error(&amp.s2, &ref_amp.s2)),
            time_s,
        });
    }

    if let Some(path) = &args.plot {
        let format = plot::format_from_path(path)?;
        // Exact zeros (error below double resolution) are drawn at 1e-18.
        let floor = |v: f64| v.max(1e-18);
        let title = format!("Mie convergence, x = {x}, m = {}{:+}i", m.re, m.im);
        // The error vs N panel shows where the series converges (from x − 4x^{1/3} on).
        let shown: Vec<&Point> = points
            .iter()
            .filter(|p| p.terms as f64 >= x - 4.0 * x.cbrt())
            .collect();
        let mut by_terms = Figure::new(
            &title,
            format!("number of terms N − x (x = {x})"),
            "max |ΔS| / max |S|",
        );
        by_terms.log_y = true;
        by_terms.series.push(Series::points(
            "S1",
            shown
                .iter()
                .map(|p| (p.terms as f64 - x, floor(p.error_s1)))
                .collect(),
            plot::palette(0),
        ));
        by_terms.series.push(Series::points(
            "S2",
            shown
                .iter()
                .map(|p| (p.terms as f64 - x, floor(p.error_s2)))
                .collect(),
            plot::palette(1),
        ));
        by_terms.series.push(Series::points(
            "pointwise (worst angle)",
            shown
                .iter()
                .map(|p| (p.terms as f64 - x, floor(p.error_pointwise)))
                .collect(),
            plot::palette(4),
        ));
        by_terms.vlines.push(VLine {
            x: n_wiscombe as f64 - x,
            label: format!("Wiscombe N = {n_wiscombe}"),
            color: plot::palette(3),
        });
        by_terms.vlines.push(VLine {
            x: n_default as f64 - x,
            label: format!("default N = {n_default}"),
            color: plot::palette(2),
        });
        let mut by_time = Figure::new(&title, "run time [s]", "max |ΔS| / max |S|");
        by_time.log_y = true;
        by_time.log_x = true;
        by_time.series.push(Series::points(
            "S1",
            points
                .iter()
                .map(|p| (p.time_s, floor(p.error_s1)))
                .collect(),
            plot::palette(0),
        ));
        by_time.series.push(Series::points(
            "S2",
            points
                .iter()
                .map(|p| (p.time_s, floor(p.error_s2)))
                .collect(),
            plot::palette(1),
        ));
        let bytes = plot::render_grid(&[by_terms, by_time], 2, (1600, 650), format)?;
        write_atomic(path, &bytes)?;
    }

    let elapsed = timer.elapsed_s();
    if args.json {
        let rows: Result<Vec<Value>> = points
            .iter()
            .map(|p| {
                Ok(json!({
                    "terms": p.terms,
                    "error_s1": finite("error_s1", p.error_s1)?,
                    "error_s2": finite("error_s2", p.error_s2)?,
                    "error_pointwise": finite("error_pointwise", p.error_pointwise)?,
                    "time_s": finite("time_s", p.time_s)?,
                }))
            })
            .collect();
        print_json(&json!({
            "x": finite("x", x)?,
            "m": [finite("m", m.re)?, finite("m", m.im)?],
            "angles": angles.len(),
            "wiscombe_terms": n_wiscombe,
            "default_terms": n_default,
            "reference_terms": n_ref,
            "points": rows?,
            "model": {
                "sphere": sphere.model,
                "error": "error_s1/s2: max over angles |S - S_ref| / max over angles |S_ref|; error_pointwise: max over angles of |S - S_ref| / |S_ref|; S_ref with reference_terms terms",
                "time": "coefficients + amplitudes at the given angles, best of 3 runs",
            },
            "elapsed_s": elapsed,
        }))
    } else {
        println!("Mie convergence: {}", sphere.model);
        println!(
            "  x = {x}, m = {}{:+}i, {} angles; reference {n_ref} terms; Wiscombe N = {n_wiscombe}; default N = {n_default}",
            m.re,
            m.im,
            angles.len()
        );
        println!("  errors: max |ΔS| / max |S| for S1, S2; pointwise max |ΔS|/|S| over angles");
        println!(
            "  {:>8}  {:>12}  {:>12}  {:>12}  {:>10}",
            "terms", "err S1", "err S2", "pointwise", "time [s]"
        );
        for p in &points {
            let mark = if p.terms == n_wiscombe {
                "  ← Wiscombe"
            } else if p.terms == n_default {
                "  ← default"
            } else {
                ""
            };
            println!(
                "  {:>8}  {:>12.3e}  {:>12.3e}  {:>12.3e}  {:>10.5}{mark}",
                p.terms, p.error_s1, p.error_s2, p.error_pointwise, p.time_s
            );
        }
        println!("  ({elapsed:.2} s)");
        Ok(())
    }
}
