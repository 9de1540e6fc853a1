//! `glare study FILE.toml`: compute a figure described as data (glare-point images per panel)
//! and write its multi-panel plot and JSON summary.

use super::common::{print_json, CostArgs};
use anyhow::Result;
use clap::Args;
use glare::report::study as study_report;
use glare::study::{self, StudyFile};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct StudyArgs {
    /// The study file (TOML), e.g. studies/fig10.toml.
    pub file: PathBuf,
    /// Directory for NAME.png and NAME.json.
    #[arg(long, default_value = "plots")]
    pub out: PathBuf,
    /// Print the JSON summary on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub cost: CostArgs,
}

pub fn run(args: StudyArgs) -> Result<()> {
    let started = Instant::now();
    let spec = StudyFile::load(&args.file)?;
    let estimate = study::cost::estimate_study(&spec)?;
    if let Some(budget) = args.cost.max_seconds {
        estimate.check_budget(budget)?;
    }
    let (bar, tracker) =
        super::progress::start(args.cost.quiet, estimate.estimated_s, "image angles");
    let result = study::run_study_reporting(&spec, &tracker)?;
    bar.finish_and_clear();
    let source = args.file.display().to_string();
    let written = study::write_study(&spec, &result, &source, &args.out, started)?;
    if args.json {
        print_json(&written.summary)?;
    } else {
        print!("{}", study_report::study_table(&result));
        println!(
            "wrote {} and {}",
            written.png.display(),
            written.json.display()
        );
    }
    Ok(())
}
