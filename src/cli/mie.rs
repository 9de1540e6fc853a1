//! `glare mie`: Lorenz–Mie coefficients, efficiencies and amplitudes S1, S2 of one sphere.

use super::common::{
    complex_json, finite, parse_angles, print_json, write_atomic, Sphere, SphereArgs, Timer,
};
use anyhow::Result;
use clap::Args;
use glare::mie::{self, MieSolution, TermRule};
use glare::plot::{self, Figure, Series};
use num_complex::Complex64;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct MieArgs {
    #[command(flatten)]
    pub sphere: SphereArgs,
    /// Scattering angles in degrees: `a,b,c` and/or `start:stop:step`.
    #[arg(long, default_value = "0:180:1")]
    pub angles: String,
    /// Keep exactly this many terms (default: as many as full double precision needs).
    #[arg(long, conflicts_with_all = ["tolerance", "wiscombe"])]
    pub terms: Option<usize>,
    /// Tail tolerance relative to the rms amplitude (default 1e-17).
    #[arg(long, conflicts_with = "wiscombe")]
    pub tolerance: Option<f64>,
    /// Use Wiscombe's N = x + 4.05 x^{1/3} + 2 terms, as most codes do.
    #[arg(long)]
    pub wiscombe: bool,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write one CSV row per angle (θ, S1, S2, Mueller elements, phase function).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Plot log |S1|², |S2|² against θ (.png or .svg).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// The term rule from `--terms`, `--tolerance`, `--wiscombe`.
pub fn term_rule(terms: Option<usize>, tolerance: Option<f64>, wiscombe: bool) -> TermRule {
    match (terms, tolerance, wiscombe) {
        (Some(n), _, _) => TermRule::Fixed(n),
        (_, _, true) => TermRule::Wiscombe,
        (_, Some(t), _) => TermRule::Tolerance(t),
        _ => TermRule::default(),
    }
}

fn rule_text(rule: TermRule) -> String {
    match rule {
        TermRule::Tolerance(t) => format!("tail < {t:e} of rms |S| (at least Wiscombe's N)"),
        TermRule::Wiscombe => "Wiscombe N = x + 4.05 x^(1/3) + 2".into(),
        TermRule::Fixed(n) => format!("fixed {n} terms"),
    }
}

pub fn run(args: MieArgs) -> Result<()> {
    let timer = Timer::start();
    let sphere = args.sphere.resolve()?;
    let angles = parse_angles("angles", &args.angles)?;
    let rule = term_rule(args.terms, args.tolerance, args.wiscombe);
    let sol = mie::solve(sphere.x, sphere.m, &angles, rule)?;
    if let Some(path) = &args.csv {
        write_csv(path, &sol)?;
    }
    if let Some(path) = &args.plot {
        write_plot(path, &sol)?;
    }
    let elapsed = timer.elapsed_s();
    if args.json {
        print_json(&solution_json(&sol, &sphere, rule, elapsed)?)
    } else {
        print_table(&sol, &sphere, rule, elapsed);
        Ok(())
    }
}

fn solution_json(
    sol: &MieSolution,
    sphere: &Sphere,
    rule: TermRule,
    elapsed: f64,
) -> Result<Value> {
    let e = &sol.efficiencies;
    let c = &sol.coefficients;
    let amp = &sol.amplitudes;
    let s1: Result<Vec<Value>> = amp.s1.iter().map(|&z| complex_json("s1", z)).collect();
    let s2: Result<Vec<Value>> = amp.s2.iter().map(|&z| complex_json("s2", z)).collect();
    Ok(json!({
        "x": finite("x", sphere.x)?,
        "m": complex_json("m", sphere.m)?,
        "terms": c.terms(),
        "wiscombe_terms": c.wiscombe_terms(),
        "qext": finite("qext", e.qext)?,
        "qsca": finite("qsca", e.qsca)?,
        "qabs": finite("qabs", e.qabs)?,
        "qback": finite("qback", e.qback)?,
        "qpr": finite("qpr", e.qpr)?,
        "g": finite("g", e.g)?,
        "angles_deg": amp.angles_deg,
        "s1": s1?,
        "s2": s2?,
        "error_estimate": finite("error_estimate", sol.error_estimate)?,
        "model": {
            "sphere": sphere.model,
            "theory": "Lorenz–Mie, Bohren & Huffman (1983) conventions: m = n + ik, exp(-iωt), S1/S2 per BH (4.74)",
            "terms_rule": rule_text(rule),
            "tail_bound": finite("tail_bound", c.tail_bound())?,
            "rounding_bound": finite("rounding_bound", c.rounding_bound())?,
            "error_estimate_meaning": "max over angles |S - S_exact| / max |S|, from tail and rounding bounds",
        },
        "elapsed_s": elapsed,
    }))
}

fn print_table(sol: &MieSolution, sphere: &Sphere, rule: TermRule, elapsed: f64) {
    let e = &sol.efficiencies;
    let c = &sol.coefficients;
    println!("Lorenz–Mie sphere: {}", sphere.model);
    println!("  x = {}   m = {}{:+}i", sphere.x, sphere.m.re, sphere.m.im);
    println!(
        "  terms = {}   (rule: {}; Wiscombe's N = {})",
        c.terms(),
        rule_text(rule),
        c.wiscombe_terms()
    );
    println!(
        "  Q_ext  = {:<20.12e}  Q_sca = {:<20.12e}  Q_abs = {:.12e}",
        e.qext, e.qsca, e.qabs
    );
    println!(
        "  Q_back = {:<20.12e}  Q_pr  = {:<20.12e}  g     = {:.12e}",
        e.qback, e.qpr, e.g
    );
    println!(
        "  error estimate (max|ΔS|/max|S|) = {:.1e}",
        sol.error_estimate
    );
    let amp = &sol.amplitudes;
    let count = amp.angles_deg.len();
    let step = count.div_ceil(20).max(1);
    if step > 1 {
        println!("  {count} angles; every {step}th shown (use --json or --csv for all)");
    }
    println!(
        "  {:>10}  {:>24}  {:>24}  {:>12}  {:>12}",
        "θ [deg]", "S1", "S2", "|S1|²", "|S2|²"
    );
    for i in (0..count)
        .step_by(step)
        .chain(if !(count - 1).is_multiple_of(step) {
            Some(count - 1)
        } else {
            None
        })
    {
        let (s1, s2) = (amp.s1[i], amp.s2[i]);
        println!(
            "  {:>10.4}  {:>11.4e}{:>+12.4e}i  {:>11.4e}{:>+12.4e}i  {:>12.5e}  {:>12.5e}",
            amp.angles_deg[i],
            s1.re,
            s1.im,
            s2.re,
            s2.im,
            s1.norm_sqr(),
            s2.norm_sqr()
        );
    }
    println!("  ({elapsed:.3} s)");
}

fn write_csv(path: &Path, sol: &MieSolution) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "theta_deg",
        "s1_re",
        "s1_im",
        "s2_re",
        "s2_im",
        "s11",
        "s12",
        "s33",
        "s34",
        "phase_function",
    ])?;
    let amp = &sol.amplitudes;
    let (x, qsca) = (sol.coefficients.x(), sol.efficiencies.qsca);
    for i in 0..amp.angles_deg.len() {
        let (s1, s2) = (amp.s1[i], amp.s2[i]);
        let mu = mie::mueller(s1, s2);
        let p = if qsca > 0.0 {
            mie::phase_function(s1, s2, x, qsca)?
        } else {
            0.0
        };
        let row = [
            amp.angles_deg[i],
            s1.re,
            s1.im,
            s2.re,
            s2.im,
            mu.s11,
            mu.s12,
            mu.s33,
            mu.s34,
            p,
        ];
        w.write_record(row.iter().map(|v| format!("{v:e}")))?;
    }
    let bytes = w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))?;
    write_atomic(path, &bytes)
}

fn write_plot(path: &Path, sol: &MieSolution) -> Result<()> {
    let format = plot::format_from_path(path)?;
    let amp = &sol.amplitudes;
    let c = &sol.coefficients;
    let mut fig = Figure::new(
        format!(
            "Lorenz–Mie, x = {}, m = {}{:+}i, {} terms",
            c.x(),
            c.m().re,
            c.m().im,
            c.terms()
        ),
        "scattering angle θ [deg]",
        "|S|²",
    );
    fig.log_y = true;
    let points = |s: &[Complex64]| -> Vec<(f64, f64)> {
        amp.angles_deg
            .iter()
            .zip(s)
            .map(|(&t, z)| (t, z.norm_sqr()))
            .filter(|&(_, v)| v > 0.0)
            .collect()
    };
    fig.series
        .push(Series::line("|S1|² (⊥)", points(&amp.s1), plot::palette(0)));
    fig.series
        .push(Series::line("|S2|² (∥)", points(&amp.s2), plot::palette(1)));
    let bytes = plot::render(&fig, format)?;
    write_atomic(path, &bytes)
}
