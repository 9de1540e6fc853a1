//! `glare convergence image`: error of the glare-point image (paper Eq. 4) against a converged
//! run, versus quadrature points, Debye orders and wavelength samples of an LED spectrum, each
//! with its run time (computed in `glare::study::convergence`).

use super::common::{print_json, write_atomic, CostArgs, DropLensArgs, MediumArgs, Timer};
use anyhow::Result;
use clap::Args;
use glare::scene::paper;
use glare::study::convergence::{self as lib, ImageConvergenceRequest};
use glare::study::image::parse_w_range;
use glare::{plot, report};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ConvergenceImageArgs {
    /// Scattering angle θ0 of the light, degrees.
    #[arg(long, default_value_t = paper::AZIMUTH_DEG)]
    pub theta: f64,
    /// Vacuum wavelength in nm (the LED peak for the spectral sweep).
    #[arg(long, default_value_t = paper::RED_PEAK_NM)]
    pub wavelength: f64,
    #[command(flatten)]
    pub medium: MediumArgs,
    #[command(flatten)]
    pub drop: DropLensArgs,
    /// Image coordinates w as start:stop:step.
    #[arg(long, default_value = glare::glare::DEFAULT_W_RANGE, allow_hyphen_values = true)]
    pub w_range: String,
    /// Highest Debye order P of the partial sums p = 0…P compared with Mie.
    #[arg(long, default_value_t = 20)]
    pub max_order: usize,
    /// FWHM (nm) of the LED (Ohno 2005 model) centred on --wavelength for the spectral sweep.
    #[arg(long, default_value_t = lib::DEFAULT_LED_FWHM_NM)]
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
    #[command(flatten)]
    pub cost: CostArgs,
}

pub fn run(args: ConvergenceImageArgs) -> Result<()> {
    let timer = Timer::start();
    let (spectrum, spectrum_text) =
        lib::led_spectrum(args.spectrum.as_deref(), args.wavelength, args.fwhm)?;
    let request = ImageConvergenceRequest {
        theta_deg: args.theta,
        diameter_mm: args.drop.diameter_mm,
        wavelength_nm: args.wavelength,
        medium: args.medium.medium.clone(),
        surrounding: args.medium.surrounding.clone(),
        temperature_c: args.medium.temperature,
        half_aperture_deg: args.drop.half_aperture_deg,
        w: parse_w_range(&args.w_range)?,
        max_order: args.max_order,
        spectrum,
        max_wavelengths: args.max_wavelengths,
    };
    let estimated_s = lib::image_convergence_estimate(&request)?.checked(args.cost.max_seconds)?;
    let (bar, tracker) = super::progress::start(args.cost.quiet, estimated_s, "images");
    let result = lib::image_convergence_tracked(&request, &tracker)?;
    bar.finish_and_clear();
    let model = report::convergence::image_model(
        &result,
        request.w.len(),
        &args.w_range,
        args.drop.diameter_mm,
        &spectrum_text,
    );
    if let Some(path) = &args.plot {
        let figs =
            report::convergence::image_figures(&result, args.drop.diameter_mm, args.wavelength);
        let bytes = plot::render_grid(&figs, 2, (1500, 1100), plot::format_from_path(path)?)?;
        write_atomic(path, &bytes)?;
    }
    let plot = args.plot.as_ref().map(|p| p.display().to_string());
    if args.json {
        let v =
            report::convergence::image_json(&result, &model, plot.as_deref(), timer.elapsed_s())?;
        print_json(&v)?;
    } else {
        print!("{}", report::convergence::image_table(&result, &model));
        if let Some(path) = plot {
            println!("plot written to {path}");
        }
    }
    Ok(())
}
