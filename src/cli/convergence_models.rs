//! `glare convergence models`: error of |S_p|² against run time for GO, Airy (plain and
//! corrected), one Debye order and Mie around the bows of orders p, at several x
//! (glare::hierarchy::model_convergence), as a table, JSON and a plot.

use super::common::{print_json, write_atomic, CostArgs, Timer};
use anyhow::Result;
use clap::Args;
use glare::hierarchy::{model_convergence_estimate, model_convergence_with};
use glare::plot;
use glare::report::models;
use glare::scene::text;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ConvergenceModelsArgs {
    /// Real relative index m (default: water in air at 632 nm).
    #[arg(long, default_value_t = glare::scene::paper::WATER_IN_AIR_RED)]
    pub m: f64,
    /// Size parameters, comma-separated.
    #[arg(long, default_value = glare::hierarchy::MODEL_STUDY_XS)]
    pub x: String,
    /// Orders p (each needs a rainbow), comma-separated.
    #[arg(long, default_value = glare::hierarchy::MODEL_STUDY_ORDERS)]
    pub orders: String,
    /// Window in Airy units z around each bow, LO:HI (primary peak at z = −1.02, first supernumerary at −3.25).
    #[arg(long, default_value = glare::hierarchy::MODEL_STUDY_Z_WINDOW, allow_hyphen_values = true)]
    pub z_window: String,
    /// Angles in the window.
    #[arg(long, default_value_t = glare::hierarchy::MODEL_STUDY_POINTS)]
    pub points: usize,
    /// Write the error-against-time plot (.png or .svg), one panel per order.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub cost: CostArgs,
}

pub fn run(args: ConvergenceModelsArgs) -> Result<()> {
    let timer = Timer::start();
    let xs: Vec<f64> = text::list(
        "x",
        &args.x,
        "comma-separated size parameters, e.g. 1e3,1e4,1e5",
    )?;
    let orders: Vec<u32> = text::list(
        "orders",
        &args.orders,
        "comma-separated orders p ≥ 2, e.g. 2,3",
    )?;
    let window = text::lo_hi("z-window", &args.z_window)?;
    let format = args
        .plot
        .as_deref()
        .map(plot::format_from_path)
        .transpose()?;
    let estimate = model_convergence_estimate(&xs, &orders, args.points)?;
    let estimated_s = estimate.checked(args.cost.max_seconds)?;
    let (bar, tracker) = super::progress::start(args.cost.quiet, estimated_s, "cases");
    let study = model_convergence_with(args.m, &xs, &orders, window, args.points, &tracker)?;
    bar.finish_and_clear();
    if let (Some(path), Some(format)) = (&args.plot, format) {
        write_atomic(path, &models::models_plot(&study, format)?)?;
    }
    if args.json {
        let plot = args.plot.as_ref().map(|p| p.display().to_string());
        return print_json(&models::models_json(
            &study,
            plot.as_deref(),
            timer.elapsed_s(),
        )?);
    }
    print!("{}", models::models_table(&study, args.points));
    if let Some(path) = &args.plot {
        println!("plot written to {}", path.display());
    }
    println!("model: {}", models::MODELS_MODEL);
    Ok(())
}
