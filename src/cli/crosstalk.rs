//! `glare crosstalk`: the transfer matrix T from LED spectra, camera channel sensitivities and
//! the lens transmittance (ASC, paper Eqs. 11–13), its correction C and condition number.

use crate::cli::common::{self, Timer};
use anyhow::Result;
use clap::Args;
use glare::scene::text::named_path;
use glare::spectrum::{MatrixReport, TransferMatrix};
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct CrosstalkArgs {
    /// LED spectra (CSV wavelength_nm,value), comma-separated, as `name=file` or `file` (the
    /// name is then the file stem). Their order is the order of the matrix's lights.
    #[arg(long, value_delimiter = ',', required = true)]
    pub lights: Vec<String>,
    /// Camera channel sensitivities: CSV with header `wavelength_nm,R,G,B` (any number of
    /// channels, in the order of the frames' channels).
    #[arg(long)]
    pub camera: PathBuf,
    /// Objective lens transmittance (CSV wavelength_nm,transmittance in [0, 1]).
    #[arg(long)]
    pub lens: Option<PathBuf>,
    /// Write the matrix file that `glare correct` reads.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Make a condition number above this an error (default: a warning above 1e3).
    #[arg(long)]
    pub max_condition: Option<f64>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: CrosstalkArgs) -> Result<()> {
    let timer = Timer::start();
    let lights = args
        .lights
        .iter()
        .map(|t| named_path("--lights", t))
        .collect::<glare::Result<Vec<_>>>()?;
    let matrix = TransferMatrix::from_spectrum_files(&lights, &args.camera, args.lens.as_deref())?;
    check_condition(&matrix, args.max_condition)?;
    let model = TransferMatrix::asc_model(args.lens.is_some());
    report_matrix::<()>(&matrix, args.out.as_deref(), args.json, &timer, model, None)
}

/// Errors when `max` is given and exceeded; prints the warnings on stderr.
pub fn check_condition(matrix: &TransferMatrix, max: Option<f64>) -> Result<()> {
    matrix.check_condition(max)?;
    for w in matrix.warnings() {
        eprintln!("warning: {w}");
    }
    Ok(())
}

/// Writes the matrix file (if asked) and prints the report as JSON or tables.
pub fn report_matrix<C: serde::Serialize>(
    matrix: &TransferMatrix,
    out: Option<&Path>,
    json: bool,
    timer: &Timer,
    model: String,
    calibration: Option<C>,
) -> Result<()> {
    let report = MatrixReport::write(matrix, out, calibration, model, timer.elapsed_s())?;
    if json {
        return common::print_json(&report);
    }
    print!("{}", report.table());
    Ok(())
}
