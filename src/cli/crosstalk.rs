//! `glare crosstalk`: the transfer matrix T from LED spectra, camera channel sensitivities and
//! the lens transmittance (ASC, paper Eqs. 11–13), its correction C and condition number.

use crate::cli::common::{self, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::spectrum::{self, CameraResponse, SpectralCurve, TransferMatrix};
use glare::GlareError;
use serde_json::{json, Value};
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
    let mut lights = Vec::new();
    let mut files = Vec::new();
    for text in &args.lights {
        let (name, path) = named_path("--lights", text)?;
        lights.push((name, SpectralCurve::from_csv_file(&path)?));
        files.push(path.display().to_string());
    }
    let camera = CameraResponse::from_csv_file(&args.camera)?;
    let lens = args
        .lens
        .as_deref()
        .map(spectrum::transmittance_from_csv_file)
        .transpose()?;
    let source = json!({
        "method": "ASC",
        "light_files": files,
        "camera": args.camera.display().to_string(),
        "lens": args.lens.as_ref().map(|p| p.display().to_string()),
    });
    let matrix = TransferMatrix::from_spectra(&lights, &camera, lens.as_ref(), source)?;
    check_condition(&matrix, args.max_condition)?;
    report_matrix(
        &matrix,
        args.out.as_deref(),
        args.json,
        &timer,
        asc_model(&args),
        Vec::new(),
    )
}

fn asc_model(args: &CrosstalkArgs) -> String {
    format!(
        "ASC (paper Eqs. 11–13): t_ki = ∫ L_i S_k{} dλ, exact for piecewise-linear curves (zero outside each table)",
        if args.lens.is_some() { " T_lens" } else { "" }
    )
}

/// Errors when `max` is given and exceeded; prints the warnings on stderr.
pub fn check_condition(matrix: &TransferMatrix, max: Option<f64>) -> Result<()> {
    if let Some(max) = max {
        glare::error::require_positive("--max-condition", max)?;
        if matrix.condition_number() > max {
            let o = matrix.overlap();
            bail!(GlareError::invalid(
                "transfer matrix",
                format!("condition number {:.3e}", matrix.condition_number()),
                format!(
                    "at most --max-condition {max}: lights {} and {} overlap",
                    o.lights[0], o.lights[1]
                ),
            ));
        }
    }
    for w in matrix.warnings() {
        eprintln!("warning: {w}");
    }
    Ok(())
}

/// Writes the matrix file (if asked) and prints the matrix as JSON or tables.
pub fn report_matrix(
    matrix: &TransferMatrix,
    out: Option<&Path>,
    json: bool,
    timer: &Timer,
    model: String,
    extra: Vec<(&str, Value)>,
) -> Result<()> {
    let file = matrix.to_json();
    if let Some(path) = out {
        common::write_atomic(path, serde_json::to_string_pretty(&file)?.as_bytes())?;
    }
    if json {
        let mut v = file;
        if let Value::Object(map) = &mut v {
            map.insert(
                "matrix_file".into(),
                json!(out.map(|p| p.display().to_string())),
            );
            for (k, x) in extra {
                map.insert(k.into(), x);
            }
            map.insert("model".into(), json!(model));
            map.insert("elapsed_s".into(), json!(timer.elapsed_s()));
        }
        return common::print_json(&v);
    }
    let lights = matrix.lights();
    let header = |title: &str, cols: &[String]| {
        println!("\n{title}");
        print!("{:>10}", "");
        for c in cols {
            print!(" {:>12}", c);
        }
        println!();
    };
    let rows = |names: &[String], m: &[Vec<f64>]| {
        for (n, row) in names.iter().zip(m) {
            print!("{:>10}", n);
            for v in row {
                print!(" {:>12.5e}", v);
            }
            println!();
        }
    };
    header("transfer T (rows: channels, columns: lights), raw:", lights);
    rows(matrix.channels(), matrix.raw());
    header(
        "transfer_normalized (each column's largest entry = 1):",
        lights,
    );
    rows(matrix.channels(), matrix.normalized());
    header(
        &format!(
            "correction C ({:?}; rows: lights, columns: channels):",
            matrix.method()
        ),
        matrix.channels(),
    );
    rows(lights, matrix.correction());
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
