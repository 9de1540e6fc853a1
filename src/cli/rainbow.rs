//! `glare rainbow`: rainbow angles of orders p ≥ 2, the p = 1 edge ray, the optimal azimuth
//! and (for m < 1) the critical angles, from geometrical optics (`glare::go`); `--airy` adds
//! Airy theory per bow (rainbow_airy.rs).

use crate::cli::common::{self, MediumArgs, Timer};
use anyhow::Result;
use clap::Args;
use glare::report::rainbow::RainbowReport;

#[derive(Args, Debug)]
pub struct RainbowArgs {
    /// Vacuum wavelength in nm (with --medium/--surrounding).
    #[arg(long)]
    pub wavelength: Option<f64>,
    /// Real relative index m given directly (replaces --wavelength and the media).
    #[arg(long, conflicts_with = "wavelength")]
    pub index: Option<f64>,
    #[command(flatten)]
    pub medium: MediumArgs,
    /// Highest Debye order p.
    #[arg(long, default_value_t = 10)]
    pub pmax: u32,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub airy: super::rainbow_airy::AiryArgs,
}

pub fn run(args: RainbowArgs) -> Result<()> {
    let timer = Timer::start();
    let (m, index_model) = args.medium.go_index(args.index, args.wavelength)?;
    let airy =
        super::rainbow_airy::compute(&args.airy, m, args.wavelength, &args.medium, args.pmax)?;
    let mut report = RainbowReport::compute(m, &index_model, args.pmax, airy)?;
    report.elapsed_s = timer.elapsed_s();
    if args.json {
        return common::print_json(&report.json()?);
    }
    print!("{}", report.table());
    Ok(())
}
