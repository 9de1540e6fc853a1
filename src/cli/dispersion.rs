//! `glare dispersion`: how n, the rainbows, the p = 1 edge and the optimal azimuth spread over
//! an LED's band (paper section 4.3).

use crate::cli::common::{self, MediumArgs, Timer};
use anyhow::Result;
use clap::Args;
use glare::medium;
use glare::report::dispersion::DispersionReport;
use glare::scene::input;
use glare::spectrum;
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
    let peak_fwhm = args.peak.zip(args.fwhm);
    let (band, band_definition) = input::led_band(peak_fwhm, args.spectrum.as_deref(), &args.band)?;
    let media = args.medium.media();
    let particle = medium::model_by_name(&media.medium, media.temperature_c)?;
    let surrounding = medium::model_by_name(&media.surrounding, media.temperature_c)?;
    let dispersion = spectrum::band_dispersion(
        particle.as_ref(),
        surrounding.as_ref(),
        band,
        args.pmax,
        args.samples,
    )?;
    let report = DispersionReport {
        dispersion,
        band_definition,
        spectrum: args.spectrum.as_ref().map(|p| p.display().to_string()),
        medium: media.medium,
        surrounding: media.surrounding,
        elapsed_s: timer.elapsed_s(),
    };
    if args.json {
        return common::print_json(&report.json()?);
    }
    print!("{}", report.table());
    Ok(())
}
