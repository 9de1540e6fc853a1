//! `glare study FILE.toml`: compute a figure described as data (glare-point images per panel)
//! and write its multi-panel plot and JSON summary.

use super::common::{print_json, write_atomic, Timer};
use anyhow::{Context, Result};
use clap::Args;
use glare::plot::{self, ImageFormat};
use glare::study::{self, StudyFile, StudyResult};
use serde_json::{json, Value};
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
    /// No progress bar on stderr.
    #[arg(long)]
    pub quiet: bool,
}

pub fn run(args: StudyArgs) -> Result<()> {
    let timer = Timer::start();
    let text = std::fs::read_to_string(&args.file)
        .with_context(|| format!("reading study file {}", args.file.display()))?;
    let spec = StudyFile::from_toml_str(&text, &args.file.display().to_string())?;
    let bar = super::progress::bar(args.quiet, "image angles");
    let result = study::run_study_reporting(&spec, &super::progress::tracker(&bar))?;
    bar.finish_and_clear();
    let figures = study::figures(&result, &spec);
    let png = plot::render_grid(&figures, spec.columns, spec.plot_size, ImageFormat::Png)?;
    let png_path = args.out.join(format!("{}.png", spec.name));
    let json_path = args.out.join(format!("{}.json", spec.name));
    write_atomic(&png_path, &png)?;
    let summary = summary_json(&spec, &result, &args, timer.elapsed_s())?;
    let mut bytes = serde_json::to_vec_pretty(&summary)?;
    bytes.push(b'\n');
    write_atomic(&json_path, &bytes)?;
    if args.json {
        print_json(&summary)?;
    } else {
        print_table(&result);
        println!("wrote {} and {}", png_path.display(), json_path.display());
    }
    Ok(())
}

/// The summary: the study's result (images left out) plus model, files and timing.
fn summary_json(
    spec: &StudyFile,
    result: &StudyResult,
    args: &StudyArgs,
    elapsed: f64,
) -> Result<Value> {
    glare::report::require_finite(result, "study")?;
    let mut v = serde_json::to_value(result)?;
    let quadrature: usize = result.panels.iter().map(|p| p.quadrature_points).sum();
    v["model"] = json!(format!(
        "glare-point image (van de Hulst & Wang 1991, paper Eq. 4, kernel exp(+ixw(θ−θ0)) with \
         Bohren & Huffman amplitudes), unpolarized; total from Lorenz–Mie ({} terms), orders from \
         the Debye series; m = {}{:+}i ({}); Gauss–Legendre panels sized to tolerance {:e} of the \
         total image's peak; GO (paper Eqs. 1–3) positions at θ0 and swept over θ0 ± {}°; peaks \
         ≥ {:e} of the largest, one per {} in w; orders visible at ≥ {:e} of the brightest order peak",
        result.mie_terms,
        result.m_relative[0],
        result.m_relative[1],
        result.index_model,
        spec.tolerance,
        result.half_aperture_deg,
        spec.peak_floor,
        spec.peak_separation,
        spec.visibility_threshold
    ));
    v["study_file"] = json!(args.file.display().to_string());
    v["plot"] = json!(args
        .out
        .join(format!("{}.png", spec.name))
        .display()
        .to_string());
    v["quadrature_points"] = json!(quadrature);
    v["elapsed_s"] = json!(elapsed);
    Ok(v)
}

fn print_table(result: &StudyResult) {
    println!(
        "{}: {} mm drop, {} nm, x = {:.1}, m = {:.6}{:+.2e}i, b/l = {}°",
        result.title,
        result.diameter_mm,
        result.wavelength_nm,
        result.x,
        result.m_relative[0],
        result.m_relative[1],
        result.half_aperture_deg
    );
    for panel in &result.panels {
        println!(
            "({}) θ0 = {}°  [{} quadrature points, error {:.1e} of the peak, {:.2} s]",
            panel.label,
            panel.theta0_deg,
            panel.quadrature_points,
            panel.relative_error_estimate,
            panel.elapsed_s
        );
        let peaks: Vec<String> = panel
            .peaks
            .iter()
            .map(|pk| {
                format!(
                    "{:+.3}({}, {:.1e})",
                    pk.w,
                    pk.p.map(|p| format!("p{p}")).unwrap_or_else(|| "?".into()),
                    pk.relative
                )
            })
            .collect();
        println!("    peaks w(p, rel): {}", peaks.join(" "));
        let visible: Vec<String> = panel
            .orders
            .iter()
            .filter(|o| o.visible)
            .map(|o| format!("p{} at {:+.3} ({:.1e})", o.p, o.peak_w, o.relative_peak))
            .collect();
        println!("    visible orders: {}", visible.join(", "));
    }
}
