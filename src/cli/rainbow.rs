//! `glare rainbow`: rainbow angles of orders p ≥ 2, the p = 1 edge ray, the optimal azimuth
//! and (for m < 1) the critical angles, from geometrical optics (`glare::go`); `--airy` adds
//! Airy theory per bow (rainbow_airy.rs).

use crate::cli::common::{self, GoIndexArgs, Timer};
use anyhow::Result;
use clap::Args;
use glare::report::rainbow::RainbowReport;

#[derive(Args, Debug)]
pub struct RainbowArgs {
    /// --wavelength with the media, or --index; and --pmax.
    #[command(flatten)]
    pub go: GoIndexArgs,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub airy: super::rainbow_airy::AiryArgs,
}

pub fn run(args: RainbowArgs) -> Result<()> {
    let timer = Timer::start();
    let (m, index_model) = args.go.go_index()?;
    let airy = super::rainbow_airy::compute(
        &args.airy,
        m,
        args.go.wavelength,
        &args.go.medium,
        args.go.pmax,
    )?;
    let mut report = RainbowReport::compute(m, &index_model, args.go.pmax, airy)?;
    report.elapsed_s = timer.elapsed_s();
    if args.json {
        return common::print_json(&report.json()?);
    }
    print!("{}", report.table());
    Ok(())
}
