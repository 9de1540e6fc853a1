//! `glare convergence`: error against number of terms and against run time, so a user can pick
//! speed or accuracy knowingly.

use super::common::{parse_angles, print_json, write_atomic, CostArgs, SphereArgs, Timer};
use anyhow::Result;
use clap::{Args, Subcommand};
use glare::study::convergence as lib;
use glare::{plot, report};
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
    /// GO, Airy, one Debye order and Mie around the rainbows: error against run time.
    #[command(
        after_help = "Example:\n  glare convergence models --plot plots/convergence-models.png --json"
    )]
    Models(super::convergence_models::ConvergenceModelsArgs),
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
    #[command(flatten)]
    pub cost: CostArgs,
}

pub fn run(args: ConvergenceArgs) -> Result<()> {
    match args.what {
        ConvergenceCommand::Mie(a) => run_mie(a),
        ConvergenceCommand::Image(a) => super::convergence_image::run(a),
        ConvergenceCommand::Models(a) => super::convergence_models::run(a),
    }
}

fn run_mie(args: ConvergenceMieArgs) -> Result<()> {
    let timer = Timer::start();
    let sphere = args.sphere.resolve()?;
    let angles = parse_angles("angles", &args.angles)?;
    let estimate = lib::mie_convergence_estimate(sphere.x, angles.len(), args.points)?;
    let estimated_s = estimate.checked(args.cost.max_seconds)?;
    let (bar, tracker) = super::progress::start(args.cost.quiet, estimated_s, "terms");
    let result = lib::mie_convergence_tracked(sphere.x, sphere.m, &angles, args.points, &tracker)?;
    bar.finish_and_clear();
    if let Some(path) = &args.plot {
        let figures = report::convergence::mie_figures(&result);
        let bytes = plot::render_grid(&figures, 2, (1600, 650), plot::format_from_path(path)?)?;
        write_atomic(path, &bytes)?;
    }
    let elapsed = timer.elapsed_s();
    if args.json {
        print_json(&report::convergence::mie_json(
            &result,
            &sphere.model,
            elapsed,
        )?)
    } else {
        print!("{}", report::convergence::mie_table(&result, &sphere.model));
        println!("  ({elapsed:.2} s)");
        Ok(())
    }
}
