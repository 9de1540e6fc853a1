//! `glare run`: the main job. Plans a scene (default: the paper's rig), computes the plan and
//! writes a report (Markdown + JSON) with the glare points each light produces, the rainbow
//! table, the dispersion across each LED band, a placement recommendation, the images and plots.

use crate::cli::common;
use anyhow::Result;
use clap::Args;
use glare::scene::Scene;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct RunArgs {
    /// Scene file (TOML). Without it, the built-in paper rig is used (see --print-scene).
    pub scene: Option<PathBuf>,
    /// Output directory for report.md, report.json and the plots.
    #[arg(long, default_value = "glare-report")]
    pub out: PathBuf,
    /// Print the scene as TOML (a template to edit) and exit.
    #[arg(long)]
    pub print_scene: bool,
    /// Print report.json on stdout instead of the summary.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub cost: common::CostArgs,
}

pub fn run(args: RunArgs) -> Result<()> {
    let started = std::time::Instant::now();
    let scene = Scene::load(args.scene.as_deref())?;
    if args.print_scene {
        print!("{}", scene.to_toml());
        return Ok(());
    }
    let plan = glare::study::plan::plan_scene(&scene)?;
    if let Some(budget) = args.cost.max_seconds {
        plan.check_budget(budget)?;
    }
    super::progress::announce(args.cost.quiet, plan.estimated_total_s);
    // the bar counts the wave images' amplitude evaluations (GO and placement are not counted)
    let bar = super::progress::bar(args.cost.quiet, "image angles");
    let tracker = super::progress::tracker(&bar);
    let mut result = plan.compute_tracked(&tracker)?;
    bar.finish_and_clear();
    let written = glare::report::write_scene_report(&args.out, &mut result, started)?;
    if args.json {
        common::print_json(&written.json)?;
    } else {
        print!("{}", glare::report::scene_summary(&result));
        println!(
            "\nreport: {}  ({} plots)  in {:.2} s (plan estimated {:.2} s)",
            written.markdown_path.display(),
            written.plots.len(),
            result.elapsed_s,
            plan.estimated_total_s
        );
    }
    Ok(())
}
