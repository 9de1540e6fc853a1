//! `glare crosstalk`: the transfer matrix T from LED spectra, camera channel sensitivities and
//! the lens transmittance (ASC, paper Eqs. 11–13), its correction C and condition number.

use crate::cli::common::{self, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::spectrum::{MatrixReport, TransferMatrix};
use glare::GlareError;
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

/// `name=path` or `path` (name = file stem).
pub fn named_path(field: &str, text: &str) -> Result<(String, PathBuf)> {
    let (name, path) = match text.split_once('=') {
        Some((n, p)) => (n.trim().to_string(), PathBuf::from(p.trim())),
        None => {
            let p = PathBuf::from(text.trim());
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            (stem, p)
        }
    };
    if name.is_empty() || path.as_os_str().is_empty() {
        bail!(GlareError::invalid(field, text, "name=path or a file path"));
    }
    Ok((name, path))
}

pub fn run(args: CrosstalkArgs) -> Result<()> {
    let timer = Timer::start();
    let lights = args
        .lights
        .iter()
        .map(|t| named_path("--lights", t))
        .collect::<Result<Vec<_>>>()?;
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

/// Writes the matrix file (if asked) and prints the matrix as JSON or tables.
pub fn report_matrix<C: serde::Serialize>(
    matrix: &TransferMatrix,
    out: Option<&Path>,
    json: bool,
    timer: &Timer,
    model: String,
    calibration: Option<C>,
) -> Result<()> {
    let record = matrix.record();
    if let Some(path) = out {
        common::write_atomic(path, serde_json::to_string_pretty(&record)?.as_bytes())?;
    }
    if json {
        return common::print_json(&MatrixReport {
            matrix: record,
            matrix_file: out.map(|p| p.display().to_string()),
            calibration,
            model,
            elapsed_s: timer.elapsed_s(),
        });
    }
    let lights = matrix.lights();
    let table = |title: &str, cols: &[String], names: &[String], m: &[Vec<f64>]| {
        print!("\n{title}\n{:>10}", "");
        for c in cols {
            print!(" {c:>12}");
        }
        println!();
        for (n, row) in names.iter().zip(m) {
            print!("{n:>10}");
            for v in row {
                print!(" {v:>12.5e}");
            }
            println!();
        }
    };
    let channels = matrix.channels();
    let t_title = "transfer T (rows: channels, columns: lights), raw:";
    table(t_title, lights, channels, matrix.raw());
    let n_title = "transfer_normalized (each column's largest entry = 1):";
    table(n_title, lights, channels, matrix.normalized());
    let c_title = format!(
        "correction C ({:?}; rows: lights, columns: channels):",
        matrix.method()
    );
    table(&c_title, channels, lights, matrix.correction());
    let o = matrix.overlap();
    println!(
        "\ncondition number {:.4} (raw T: {:.4e}); worst-separated lights: {} and {}",
        matrix.condition_number(),
        matrix.condition_number_raw(),
        o.lights[0],
        o.lights[1]
    );
    if let Some(path) = out {
        println!("matrix file: {}", path.display());
    }
    println!("model: {model}  ({:.3} s)", timer.elapsed_s());
    Ok(())
}
