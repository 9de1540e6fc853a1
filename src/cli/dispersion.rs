//! `glare dispersion`: how n, the rainbows, the p = 1 edge and the optimal azimuth spread over
//! an LED's band (paper section 4.3).

use crate::cli::common::{self, MediumArgs, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::medium;
use glare::spectrum::{self, DispersionReport, SpectralCurve};
use glare::GlareError;
use std::path::PathBuf;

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
    let spectrum = args.spectrum.as_ref().map(|p| p.display().to_string());
    let r = DispersionReport::new(d, definition, spectrum, timer.elapsed_s());
    if args.json {
        return common::print_json(&r);
    }
    let d = &r.dispersion;
    println!(
        "band {:.2}–{:.2} nm ({}), {} in {}",
        d.band_nm.0, d.band_nm.1, r.band_definition, args.medium.medium, args.medium.surrounding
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
    for rb in &d.rainbows_deg {
        row(&format!("p = {} rainbow [°]", rb.p), &rb.theta_deg, 4);
    }
    row("p = 1 edge ray [°]", &d.edge_ray_p1_deg, 4);
    if let Some(o) = &d.optimal_azimuth_deg {
        row("optimal azimuth [°]", o, 4);
    }
    println!(
        "p = 1 maximum angular dispersion: {:.4}° (at grazing angle τ = {:.2}°); paper bound < {}°: {}",
        d.p1_max_angular_dispersion_deg,
        d.p1_max_dispersion_tau_deg,
        r.paper_bound_p1_deg,
        if r.within_paper_bound { "yes" } else { "NO" }
    );
    println!("model: {}  ({:.3} s)", r.model, r.elapsed_s);
    Ok(())
}

fn band(args: &DispersionArgs) -> Result<((f64, f64), String)> {
    if let (Some(peak), Some(fwhm)) = (args.peak, args.fwhm) {
        return Ok(spectrum::peak_band(peak, fwhm)?);
    }
    let Some(path) = &args.spectrum else {
        bail!(GlareError::invalid(
            "--spectrum",
            "(missing)",
            "an LED spectrum CSV, or --peak with --fwhm"
        ));
    };
    let curve = SpectralCurve::from_csv_file(path)?;
    Ok(spectrum::spectrum_band(&curve, &args.band)?)
}
