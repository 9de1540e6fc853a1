//! `glare ellipsoid study FILE --out DIR`: paper Figs. 13–17 from a study file.

use super::{emit, UNIT};
use crate::cli::common::CostArgs;
use crate::cli::progress;
use anyhow::Result;
use clap::Args;
use glare::ellipsoid::{self as el, EllipsoidStudy};
use glare::plot::ImageFormat;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct StudyArgs {
    /// Study file (TOML), e.g. studies/ellipsoid.toml.
    pub file: PathBuf,
    /// Output directory for NAME-fig13.png … NAME-fig17.png and NAME.json.
    #[arg(long, default_value = "plots")]
    pub out: PathBuf,
    /// Write SVG instead of PNG.
    #[arg(long)]
    pub svg: bool,
    /// Print the study's JSON on stdout as well.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub cost: CostArgs,
}

pub fn study(args: StudyArgs) -> Result<()> {
    let loaded = EllipsoidStudy::load(&args.file)?;
    let estimate = loaded.estimate()?;
    let estimated_s = estimate.cost().checked(args.cost.max_seconds)?;
    let (bar, tracker) = progress::start(args.cost.quiet, estimated_s, UNIT);
    let result = loaded.run(&tracker)?;
    bar.finish_and_clear();
    let format = if args.svg {
        ImageFormat::Svg
    } else {
        ImageFormat::Png
    };
    let written = el::write_study(&result, &args.out, format)?;
    if args.json {
        return emit(&result);
    }
    for path in &written {
        println!("wrote {}", path.display());
    }
    Ok(())
}
