//! `glare dispersion`: how n, the rainbows, the p = 1 edge and the optimal azimuth spread over
//! an LED's band (paper section 4.3).

use crate::cli::common::{self, MediumArgs, Timer};
use anyhow::Result;
use clap::Args;
use glare::report::dispersion::dispersion_table;
use glare::scene::input;
use glare::spectrum::{self, DispersionReport};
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
    #[arg(long, default_value_t = spectrum::DEFAULT_PMAX)]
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
    let (band, definition) = input::led_band(peak_fwhm, args.spectrum.as_deref(), &args.band)?;
    let spectrum = args.spectrum.as_ref().map(|p| p.display().to_string());
    let media = args.medium.media();
    let mut r =
        DispersionReport::compute(&media, band, definition, spectrum, args.pmax, args.samples)?;
    r.elapsed_s = timer.elapsed_s();
    if args.json {
        // through a Value: `model` of the flattened dispersion is overwritten by the report's
        // (printed directly it would appear twice) and the keys come out sorted
        return common::print_json(&glare::report::json_value(&r, "dispersion")?);
    }
    print!(
        "{}",
        dispersion_table(&r, &media.medium, &media.surrounding)
    );
    Ok(())
}
