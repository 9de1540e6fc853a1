//! `glare debye`: Debye-series orders p of the Mie amplitudes S1, S2 of one sphere.

use super::common::{parse_angles, print_json, CostArgs, SphereArgs, Timer};
use anyhow::Result;
use clap::Args;
use glare::debye::MAX_ORDER;
use glare::report::{self, debye::DebyeReport};
use glare::scene::text;

#[derive(Args, Debug)]
pub struct DebyeArgs {
    #[command(flatten)]
    pub sphere: SphereArgs,
    /// Debye orders p: `0,1,2,3` and/or inclusive ranges `0:7`. The remainder is every other
    /// order (p above the highest listed AND any gap below it), so orders + remainder = Mie.
    #[arg(long, default_value = "0,1,2,3")]
    pub orders: String,
    /// Scattering angles in degrees: `a,b,c` and/or `start:stop:step`.
    #[arg(long, default_value = "0:180:10")]
    pub angles: String,
    /// Also give p = 0 split into diffraction and external reflection (localization principle:
    /// n + ½ ≤ x gives ½ and −½R²², larger n only reflection).
    #[arg(long)]
    pub split_p0: bool,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub cost: CostArgs,
}

pub fn run(args: DebyeArgs) -> Result<()> {
    let timer = Timer::start();
    let orders = text::orders("orders", &args.orders, MAX_ORDER)?;
    let angles = parse_angles("angles", &args.angles)?;
    let sphere = args.sphere.resolve()?;
    let estimate =
        glare::study::cost::estimate_debye(sphere.x, &orders, args.split_p0, angles.len())?;
    let estimated_s = estimate.checked(args.cost.max_seconds)?;
    let (bar, tracker) = super::progress::start(args.cost.quiet, estimated_s, "angles");
    let mut report =
        DebyeReport::compute_tracked(&sphere, &orders, &angles, args.split_p0, &tracker)?;
    bar.finish_and_clear();
    report.elapsed_s = timer.elapsed_s();
    if args.json {
        return print_json(&report::json_value(&report, "debye")?);
    }
    print!("{}", report.table());
    Ok(())
}
