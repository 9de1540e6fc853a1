//! `glare plan [FILE]`: what a scene (or sweep) will compute, why, at what estimated cost and
//! accuracy, and what it skips (planned in `glare::study::plan`).

use crate::cli::common::print_json;
use crate::cli::run::load_scene;
use crate::cli::sweep::load_sweep;
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct PlanArgs {
    /// Scene or sweep file (TOML). Without it, the built-in paper rig.
    pub file: Option<PathBuf>,
    /// Print the plan as one JSON object (`steps`, `skipped`, `estimated_total_s`, …).
    #[arg(long)]
    pub json: bool,
    /// Refuse (exit 2) when the estimate exceeds this many seconds, naming cheaper choices.
    #[arg(long)]
    pub max_seconds: Option<f64>,
}

pub fn run(args: PlanArgs) -> Result<()> {
    let is_sweep = match &args.file {
        Some(path) => std::fs::read_to_string(path)
            .map(|t| glare::study::sweep::SweepFile::looks_like_sweep(&t))
            .unwrap_or(false),
        None => false,
    };
    let plan = match &args.file {
        Some(path) if is_sweep => glare::study::plan::plan_sweep(&load_sweep(path)?, None)?,
        _ => glare::study::plan::plan_scene(&load_scene(args.file.as_ref())?)?,
    };
    if let Some(budget) = args.max_seconds {
        plan.check_budget(budget)?;
    }
    if args.json {
        print_json(&plan)
    } else {
        print!("{}", glare::report::plan::plan_markdown(&plan));
        Ok(())
    }
}
