//! `glare dispersion`: how n, the rainbows, the p = 1 edge and the optimal azimuth spread over
//! an LED's band (paper section 4.3).

use crate::cli::common::{self, MediumArgs, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::medium;
use glare::spectrum::{self, SpectralCurve};
use glare::GlareError;
use serde_json::{json, Value};
use std::path::PathBuf;

/// The paper's bound on the p = 1 angular dispersion over its LED spectra (section 4.3).
const PAPER_P1_BOUND_DEG: f64 = 0.25;

#[derive(Args, Debug)]
pub struct DispersionArgs {
    /// LED spectrum (CSV wavelength_nm,value).
    #[arg(long, required_unless_present = "peak")]
    pub spectrum: Option<PathBuf>,
    /// Instead of --spectrum: the LED's peak wavelength, nm (band = peak ± FWHM/2).
    #[arg(long, requires = "fwhm", conflicts_with = "spectrum")]
    pub peak: Option<f64>,
    /// With --peak: full width at half maximum, nm.
    #[arg(long)]
    pub fwhm: Option<f64>,
    /// Band of the spectrum: `half-max` (between the half-maximum crossings) or a power
    /// fraction such as `power=0.95` (the central 95 % of the power).
    #[arg(long, default_value = "half-max")]
    pub band: String,
    #[command(flatten)]
    pub medium: MediumArgs,
    /// Highest rainbow order.
    #[arg(long, default_value_t = 7)]
    pub pmax: u32,
    /// Wavelengths sampled across the band.
    #[arg(long, default_value_t = spectrum::DEFAULT_SAMPLES)]
    pub samples: usize,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: DispersionArgs) -> Result<()> {
    let timer = Timer::start();
    let (band, definition) = band(&args)?;
    let particle = medium::model_by_name(&args.medium.medium, args.medium.temperature)?;
    let surrounding = medium::model_by_name(&args.medium.surrounding, args.medium.temperature)?;
    let d = spectrum::band_dispersion(
        particle.as_ref(),
        surrounding.as_ref(),
        band,
        args.pmax,
        args.samples,
    )?;
    let model = format!(
        "{}; geometrical optics (paper Eqs. 1–2) at {} wavelengths across the band",
        d.model, d.samples
    );
    let within = d.p1_max_angular_dispersion_deg < PAPER_P1_BOUND_DEG;
    if args.json {
        let mut v = serde_json::to_value(&d)?;
        if let Value::Object(map) = &mut v {
            map.insert("band_definition".into(), json!(definition));
            map.insert(
                "spectrum".into(),
                json!(args.spectrum.as_ref().map(|p| p.display().to_string())),
            );
            map.insert("paper_bound_p1_deg".into(), json!(PAPER_P1_BOUND_DEG));
            map.insert("within_paper_bound".into(), json!(within));
            map.insert("model".into(), json!(model));
            map.insert("elapsed_s".into(), json!(timer.elapsed_s()));
        }
        return common::print_json(&v);
    }
    println!(
        "band {:.2}–{:.2} nm ({definition}), {} in {}",
        d.band_nm.0, d.band_nm.1, args.medium.medium, args.medium.surrounding
    );
    println!(
        "{:<26} {:>12} {:>12} {:>12}",
        "quantity", "at λ_lo", "at λ_hi", "spread"
    );
    let row = |name: &str, s: &spectrum::Spread, digits: usize| {
        println!(
            "{:<26} {:>12.digits$} {:>12.digits$} {:>12.digits$}",
            name, s.at_lo, s.at_hi, s.spread
        );
    };
    row("n (particle)", &d.n_particle, 7);
    row("n (surrounding)", &d.n_surrounding, 8);
    row("m", &d.m, 7);
    for r in &d.rainbows_deg {
        row(&format!("p = {} rainbow [°]", r.p), &r.theta_deg, 4);
    }
    row("p = 1 edge ray [°]", &d.edge_ray_p1_deg, 4);
    if let Some(o) = &d.optimal_azimuth_deg {
        row("optimal azimuth [°]", o, 4);
    }
    println!(
        "p = 1 maximum angular dispersion: {:.4}° (at grazing angle τ = {:.2}°); paper bound < {PAPER_P1_BOUND_DEG}°: {}",
        d.p1_max_angular_dispersion_deg,
        d.p1_max_dispersion_tau_deg,
        if within { "yes" } else { "NO" }
    );
    println!("model: {model}  ({:.3} s)", timer.elapsed_s());
    Ok(())
}

fn band(args: &DispersionArgs) -> Result<((f64, f64), String)> {
    if let (Some(peak), Some(fwhm)) = (args.peak, args.fwhm) {
        glare::error::require_positive("--peak", peak)?;
        glare::error::require_positive("--fwhm", fwhm)?;
        return Ok((
            (peak - 0.5 * fwhm, peak + 0.5 * fwhm),
            "peak ± FWHM/2".into(),
        ));
    }
    let Some(path) = &args.spectrum else {
        bail!(GlareError::invalid(
            "--spectrum",
            "(missing)",
            "an LED spectrum CSV, or --peak with --fwhm"
        ));
    };
    let curve = SpectralCurve::from_csv_file(path)?;
    match args.band.as_str() {
        "half-max" => Ok((curve.half_maximum_band(), "half-maximum crossings".into())),
        other => match other.strip_prefix("power=").map(str::parse::<f64>) {
            Some(Ok(f)) => Ok((
                curve.power_band(f)?,
                format!("central {}% of the power", 100.0 * f),
            )),
            _ => bail!(GlareError::invalid(
                "--band",
                other,
                "half-max or power=F with 0 < F < 1, e.g. power=0.95"
            )),
        },
    }
}
