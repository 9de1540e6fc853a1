//! `glare plan [FILE]`: what a scene (or sweep) will compute, why, at what estimated cost and
//! accuracy, and what it skips (planned in `glare::study::plan`).

use crate::cli::common::print_json;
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
    let plan = glare::study::plan::plan_file(args.file.as_deref())?;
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
