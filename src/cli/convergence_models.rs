//! `glare convergence models`: error of |S_p|² against run time for GO, Airy (plain and
//! corrected), one Debye order and Mie around the bows of orders p, at several x
//! (glare::hierarchy::model_convergence), as a table, JSON and a plot.

use super::common::{print_json, write_atomic, Timer};
use anyhow::Result;
use clap::Args;
use glare::hierarchy::{convergence_figures, model_convergence_with};
use glare::{plot, GlareError};
use serde_json::json;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ConvergenceModelsArgs {
    /// Real relative index m (default: water in air at 632 nm).
    #[arg(long, default_value_t = 1.3317)]
    pub m: f64,
    /// Size parameters, comma-separated.
    #[arg(long, default_value = "1e3,1e4,1e5")]
    pub x: String,
    /// Orders p (each needs a rainbow), comma-separated.
    #[arg(long, default_value = "2,3")]
    pub orders: String,
    /// Window in Airy units z around each bow, LO:HI (primary peak at z = −1.02, first supernumerary at −3.25).
    #[arg(long, default_value = "-4:3", allow_hyphen_values = true)]
    pub z_window: String,
    /// Angles in the window.
    #[arg(long, default_value_t = 561)]
    pub points: usize,
    /// Write the error-against-time plot (.png or .svg), one panel per order.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

fn list<T: std::str::FromStr>(field: &str, text: &str, allowed: &str) -> Result<Vec<T>> {
    text.split(',')
        .map(|s| {
            s.trim()
                .parse::<T>()
                .map_err(|_| GlareError::invalid(field, text, allowed).into())
        })
        .collect()
}

pub fn run(args: ConvergenceModelsArgs) -> Result<()> {
    let timer = Timer::start();
    let xs: Vec<f64> = list(
        "x",
        &args.x,
        "comma-separated size parameters, e.g. 1e3,1e4,1e5",
    )?;
    let orders: Vec<u32> = list(
        "orders",
        &args.orders,
        "comma-separated orders p ≥ 2, e.g. 2,3",
    )?;
    let z: Vec<f64> = list(
        "z-window",
        &args.z_window.replace(':', ","),
        "LO:HI, e.g. -8:6",
    )?;
    let [lo, hi] = z[..] else {
        return Err(GlareError::invalid("z-window", &args.z_window, "LO:HI, e.g. -8:6").into());
    };
    let format = args
        .plot
        .as_deref()
        .map(plot::format_from_path)
        .transpose()?;
    let study =
        model_convergence_with(args.m, &xs, &orders, (lo, hi), args.points, &mut |d, n| {
            eprintln!(
                "convergence models: case {d}/{n} done ({:.1} s)",
                timer.elapsed_s()
            )
        })?;
    if let (Some(path), Some(format)) = (&args.plot, format) {
        let figures = convergence_figures(&study);
        let columns = figures.len().min(2);
        let size = (
            900 * columns as u32,
            650 * figures.len().div_ceil(columns) as u32,
        );
        write_atomic(path, &plot::render_grid(&figures, columns, size, format)?)?;
    }
    let model = "reference: the Debye term of order p; error = max over the window of \
                 |I − I_Debye| / max I_Debye (unpolarized; ∥, ⊥ alongside); run time = wall \
                 time of that model for the window's angles, coefficients included; Mie's \
                 \"error\" is what the other orders add (it answers the total, not one order); \
                 estimated_* are the hierarchy's estimates (hierarchy::estimates, COSTS)";
    if args.json {
        let mut v = serde_json::to_value(&study)?;
        v["plot"] = json!(args.plot.as_ref().map(|p| p.display().to_string()));
        v["model"] = json!(model);
        v["elapsed_s"] = json!(timer.elapsed_s());
        return print_json(&v);
    }
    println!(
        "m = {}, z ∈ [{lo}, {hi}], {} angles per bow; {}",
        study.m, args.points, study.cpu
    );
    println!(
        "{:>3} {:>8} {:>15} {:>10} {:>10} {:>10} {:>11} {:>10} {:>11}",
        "p", "x", "model", "error", "err ∥", "err ⊥", "time [s]", "est. error", "est. time"
    );
    for c in &study.cases {
        for mp in &c.models {
            let est = mp
                .estimated_error
                .map_or("-".to_string(), |e| format!("{e:.2e}"));
            let est_s = mp
                .estimated_seconds
                .map_or("-".to_string(), |t| format!("{t:.3e}"));
            println!(
                "{:>3} {:>8.0e} {:>15} {:>10.2e} {:>10.2e} {:>10.2e} {:>11.3e} {:>10} {:>11}",
                c.p, c.x, mp.model, mp.error, mp.error_par, mp.error_perp, mp.seconds, est, est_s
            );
        }
    }
    if let Some(path) = &args.plot {
        println!("plot written to {}", path.display());
    }
    println!("model: {model}");
    Ok(())
}
