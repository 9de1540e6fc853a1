//! `glare sweep FILE --out DIR`: a sweep over θ, Φ, side, λ, diameter, temperature and contact
//! angle, streamed point by point to DIR/points.jsonl (resumable, shardable; run and written by
//! `glare::report::sweep`), with a progress bar on a terminal. `glare merge` joins shards.

use crate::cli::common::{print_json, CostArgs};
use anyhow::Result;
use clap::Args;
use glare::report::sweep::{merge, points_to_run, run_sweep, RunOptions, Shard};
use glare::study::sweep::Sweep;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Sweep file (TOML: name, scene, [sweep] axes, [outputs]).
    pub file: PathBuf,
    /// Output directory (sweep.json, points.jsonl, plots/).
    #[arg(long)]
    pub out: PathBuf,
    /// Run only the points with index % n == i: shard i of n, counted from 0 (0/4, 1/4, 2/4,
    /// 3/4; SLURM's $SLURM_ARRAY_TASK_ID for --array=0-3 fits as is).
    #[arg(long)]
    pub shard: Option<String>,
    /// Continue an interrupted run in --out: finished points are skipped.
    #[arg(long)]
    pub resume: bool,
    #[command(flatten)]
    pub cost: CostArgs,
    /// Print the run summary as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Shard directories of one sweep.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Directory for the merged points.jsonl (and plots).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: SweepArgs) -> Result<()> {
    let sweep = Sweep::load(&args.file)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let options = RunOptions {
        shard,
        resume: args.resume,
    };
    // the estimate of what this run still computes (its shard, less the points already done)
    let todo = points_to_run(&sweep, &args.out, options)?;
    let plan = glare::study::plan::plan_sweep_run(&sweep, &todo)?;
    if let Some(budget) = args.cost.max_seconds {
        plan.check_budget(budget)?;
    }
    let (bar, tracker) = super::progress::start(args.cost.quiet, plan.estimated_total_s, "points");
    let summary = run_sweep(&sweep, &args.out, options, &tracker)?;
    bar.finish_and_clear();
    if args.json {
        return print_json(&summary);
    }
    print!("{}", summary.text(&sweep.file.name, &args.out));
    Ok(())
}

pub fn run_merge(args: MergeArgs) -> Result<()> {
    let n = merge(&args.dirs, &args.out)?;
    println!("{n} points → {}", args.out.join("points.jsonl").display());
    Ok(())
}
