//! `glare ellipsoid sweep`: Δ against φ, one curve per A, per light (paper Figs. 15 and 17).

use super::{emit, rig_of, RigArgs, UNIT};
use crate::cli::common::CostArgs;
use crate::cli::progress;
use anyhow::Result;
use clap::Args;
use glare::ellipsoid::{self as el, SweepEstimate, Timed};
use glare::scene::text::grid_or_value;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Aspect ratios: start:stop:step or a single value.
    #[arg(long, default_value_t = el::grid_text(el::PAPER_ASPECTS))]
    pub aspect: String,
    /// Rotations φ in degrees: start:stop:step or a single value.
    #[arg(long, default_value_t = el::grid_text(el::PAPER_ROTATIONS_DEG))]
    pub rotation: String,
    /// Write the plot (PNG or SVG): one panel per light.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the sweep's JSON to this file.
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Divide each light's Δ by its max |Δ| (paper Fig. 15).
    #[arg(long)]
    pub normalised: bool,
    /// Only these lights in the plot, comma-separated (e.g. `red` for paper Fig. 17).
    #[arg(long, value_delimiter = ',')]
    pub lights: Vec<String>,
    #[command(flatten)]
    pub cost: CostArgs,
    #[command(flatten)]
    pub rig: RigArgs,
}

pub fn sweep(args: SweepArgs) -> Result<()> {
    let rig = rig_of(&args.rig)?;
    let aspects = grid_or_value("--aspect", &args.aspect)?;
    let rotations = grid_or_value("--rotation", &args.rotation)?;
    let estimate = SweepEstimate::new(&rig, aspects.len(), rotations.len(), 0);
    let estimated_s = estimate.cost().checked(args.cost.max_seconds)?;
    let (bar, tracker) = progress::start(args.cost.quiet, estimated_s, UNIT);
    let f3 = args.rig.vertical_half_axis_mm;
    let timed = Timed::run(|| el::sweep_tracked(&rig, &aspects, &rotations, f3, &tracker))?;
    bar.finish_and_clear();
    let result = &timed.result;
    if let Some(path) = &args.plot {
        el::write_sweep_plot(path, result, args.normalised, &args.lights)?;
    }
    if let Some(path) = &args.data {
        el::write_sweep_data(path, result)?;
    }
    if args.rig.json {
        return emit(&timed);
    }
    print!("{}", result.table());
    for path in args.plot.iter().chain(&args.data) {
        println!("wrote {}", path.display());
    }
    Ok(())
}
