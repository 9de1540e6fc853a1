//! `glare mie`: Lorenz–Mie coefficients, efficiencies and amplitudes S1, S2 of one sphere.

use super::common::{parse_angles, print_json, write_atomic, CostArgs, SphereArgs, Timer};
use anyhow::Result;
use clap::Args;
use glare::mie;
use glare::plot;
use glare::report::{self, mie as mie_report, mie::MieReport};
use glare::scene::input::term_rule;
use std::path::PathBuf;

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
    #[command(flatten)]
    pub cost: CostArgs,
}

pub fn run(args: MieArgs) -> Result<()> {
    let timer = Timer::start();
    let sphere = args.sphere.resolve()?;
    let angles = parse_angles("angles", &args.angles)?;
    let rule = term_rule(args.terms, args.tolerance, args.wiscombe);
    let estimate = glare::study::cost::estimate_mie(sphere.x, angles.len(), rule)?;
    let estimated_s = estimate.checked(args.cost.max_seconds)?;
    let (bar, tracker) = super::progress::start(args.cost.quiet, estimated_s, "angles");
    let sol = mie::solve_tracked(sphere.x, sphere.m, &angles, rule, &tracker)?;
    bar.finish_and_clear();
    if let Some(path) = &args.csv {
        write_atomic(path, mie_report::csv(&sol)?.as_bytes())?;
    }
    if let Some(path) = &args.plot {
        let format = plot::format_from_path(path)?;
        write_atomic(path, &plot::render(&mie_report::figure(&sol), format)?)?;
    }
    let report = MieReport::new(&sol, &sphere, rule, timer.elapsed_s());
    if args.json {
        print_json(&report::json_value(&report, "mie")?)
    } else {
        print!("{}", report.table());
        Ok(())
    }
}
