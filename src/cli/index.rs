//! `glare index`: the refractive index of a medium, of its surrounding, and the relative index.

use super::common::{print_json, MediumArgs, Timer};
use anyhow::Result;
use clap::Args;
use glare::report::{self, index::IndexReport, index::ModelList};

#[derive(Args, Debug)]
pub struct IndexArgs {
    /// Vacuum wavelength in nm.
    #[arg(long, allow_negative_numbers = true, required_unless_present = "list")]
    pub wavelength: Option<f64>,
    #[command(flatten)]
    pub medium: MediumArgs,
    /// List the known models instead.
    #[arg(long)]
    pub list: bool,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: IndexArgs) -> Result<()> {
    let timer = Timer::start();
    // clap requires --wavelength unless --list is given
    let Some(wavelength_nm) = args.wavelength.filter(|_| !args.list) else {
        let list = ModelList::new(timer.elapsed_s());
        if args.json {
            return print_json(&report::json_value(&list, "models")?);
        }
        print!("{}", list.table());
        return Ok(());
    };
    let mut r = IndexReport::compute(&args.medium.media(), wavelength_nm)?;
    r.elapsed_s = timer.elapsed_s();
    if args.json {
        return print_json(&report::json_value(&r, "index")?);
    }
    print!("{}", r.table());
    Ok(())
}
