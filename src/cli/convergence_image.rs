//! `glare convergence image`: error of the glare-point image (paper Eq. 4) against a converged
//! run, versus quadrature points, Debye orders and wavelength samples of an LED spectrum, each
//! with its run time (computed in `glare::study::convergence`).

use super::common::{print_json, write_atomic, MediumArgs, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::glare::w_grid;
use glare::spectrum::SpectralCurve;
use glare::study::convergence::{image_convergence, ImageConvergenceRequest};
use glare::{plot, report, GlareError};
use serde_json::json;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ConvergenceImageArgs {
    /// Scattering angle θ0 of the light, degrees.
    #[arg(long, default_value_t = 95.0)]
    pub theta: f64,
    /// Droplet diameter in mm.
    #[arg(long, default_value_t = 2.0)]
    pub diameter_mm: f64,
    /// Vacuum wavelength in nm (the LED peak for the spectral sweep).
    #[arg(long, default_value_t = 632.0)]
    pub wavelength: f64,
    #[command(flatten)]
    pub medium: MediumArgs,
    /// Lens half-aperture angle b/l in degrees.
    #[arg(long, default_value_t = 3.6)]
    pub half_aperture_deg: f64,
    /// Image coordinates w as start:stop:step.
    #[arg(long, default_value = "-1.2:1.2:0.0024", allow_hyphen_values = true)]
    pub w_range: String,
    /// Highest Debye order P of the partial sums p = 0…P compared with Mie.
    #[arg(long, default_value_t = 20)]
    pub max_order: usize,
    /// FWHM (nm) of the LED (Ohno 2005 model) centred on --wavelength for the spectral sweep.
    #[arg(long, default_value_t = 20.0)]
    pub fwhm: f64,
    /// An LED spectrum (CSV wavelength_nm,value) instead of the Ohno model.
    #[arg(long)]
    pub spectrum: Option<PathBuf>,
    /// Finest spectral rule: this many wavelength samples (2^k + 1, ≥ 5); it is the reference.
    #[arg(long, default_value_t = 257)]
    pub max_wavelengths: usize,
    /// Plot the three error curves and error against run time (.png or .svg).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

fn parse_w(text: &str) -> Result<Vec<f64>> {
    let nums: Option<Vec<f64>> = text.split(':').map(|p| p.trim().parse().ok()).collect();
    match nums.as_deref() {
        Some([a, b, c]) => Ok(w_grid(*a, *b, *c)?),
        _ => bail!(GlareError::invalid(
            "w-range",
            text,
            "start:stop:step, e.g. -1.2:1.2:0.0024"
        )),
    }
}

pub fn run(args: ConvergenceImageArgs) -> Result<()> {
    let timer = Timer::start();
    let request = ImageConvergenceRequest {
        theta_deg: args.theta,
        diameter_mm: args.diameter_mm,
        wavelength_nm: args.wavelength,
        medium: args.medium.medium.clone(),
        surrounding: args.medium.surrounding.clone(),
        temperature_c: args.medium.temperature,
        half_aperture_deg: args.half_aperture_deg,
        w: parse_w(&args.w_range)?,
        max_order: args.max_order,
        spectrum: match &args.spectrum {
            Some(path) => SpectralCurve::from_csv_file(path)?,
            None => SpectralCurve::led_ohno(args.wavelength, args.fwhm)?,
        },
        max_wavelengths: args.max_wavelengths,
    };
    let result = image_convergence(&request)?;
    let spectrum = args
        .spectrum
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| {
            format!(
                "LED (Ohno 2005) {} nm, FWHM {} nm",
                args.wavelength, args.fwhm
            )
        });
    let model = report::convergence::image_model(
        &result,
        request.w.len(),
        &args.w_range,
        args.diameter_mm,
        &spectrum,
    );
    if let Some(path) = &args.plot {
        let figs = report::convergence::image_figures(&result, args.diameter_mm, args.wavelength);
        let bytes = plot::render_grid(&figs, 2, (1500, 1100), plot::format_from_path(path)?)?;
        write_atomic(path, &bytes)?;
    }
    if args.json {
        let mut v = report::convergence::image_json(&result)?;
        v["plot"] = json!(args.plot.as_ref().map(|p| p.display().to_string()));
        v["model"] = json!(model);
        v["elapsed_s"] = json!(timer.elapsed_s());
        print_json(&v)?;
    } else {
        print!("{}", report::convergence::image_table(&result, &model));
        if let Some(path) = &args.plot {
            println!("plot written to {}", path.display());
        }
    }
    Ok(())
}
