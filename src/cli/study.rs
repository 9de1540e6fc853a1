//! `glare study FILE.toml`: compute a figure described as data (glare-point images per panel)
//! and write its multi-panel plot and JSON summary.

use super::common::{print_json, write_atomic, CostArgs, Timer};
use anyhow::{Context, Result};
use clap::Args;
use glare::plot::{self, ImageFormat};
use glare::report::study as study_report;
use glare::study::{self, StudyFile};
use std::path::PathBuf;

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
    let timer = Timer::start();
    let text = std::fs::read_to_string(&args.file)
        .with_context(|| format!("reading study file {}", args.file.display()))?;
    let spec = StudyFile::from_toml_str(&text, &args.file.display().to_string())?;
    let estimate = study::cost::estimate_study(&spec)?;
    if let Some(budget) = args.cost.max_seconds {
        estimate.check_budget(budget)?;
    }
    let (bar, tracker) =
        super::progress::start(args.cost.quiet, estimate.estimated_s, "image angles");
    let result = study::run_study_reporting(&spec, &tracker)?;
    bar.finish_and_clear();
    let figures = study::figures(&result, &spec);
    let png = plot::render_grid(&figures, spec.columns, spec.plot_size, ImageFormat::Png)?;
    let png_path = args.out.join(format!("{}.png", spec.name));
    let json_path = args.out.join(format!("{}.json", spec.name));
    write_atomic(&png_path, &png)?;
    let summary = study_report::study_json(
        &spec,
        &result,
        &args.file.display().to_string(),
        &png_path.display().to_string(),
        timer.elapsed_s(),
    )?;
    let mut bytes = serde_json::to_vec_pretty(&summary)?;
    bytes.push(b'\n');
    write_atomic(&json_path, &bytes)?;
    if args.json {
        print_json(&summary)?;
    } else {
        print!("{}", study_report::study_table(&result));
        println!("wrote {} and {}", png_path.display(), json_path.display());
    }
    Ok(())
}
