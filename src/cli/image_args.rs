//! Option groups of `glare image`: the lens and the LED spectrum.

use anyhow::Result;
use clap::Args;
use glare::glare::Lens;
use glare::spectrum::SpectralCurve;
use glare::study::image::{lens_from_options, SpectrumRequest};
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct LensArgs {
    /// Half-aperture angle b/l of the lens in degrees, in (0, 90). Default 3.6 when no other
    /// lens option is given.
    #[arg(long, conflicts_with_all = ["aperture_mm", "focal_length_mm"])]
    pub half_aperture_deg: Option<f64>,
    /// Lens aperture (entrance pupil) diameter in mm (with --distance-mm).
    #[arg(long, requires = "distance_mm", conflicts_with = "focal_length_mm")]
    pub aperture_mm: Option<f64>,
    /// Lens focal length in mm (with --f-number and --distance-mm).
    #[arg(long, requires_all = ["f_number", "distance_mm"])]
    pub focal_length_mm: Option<f64>,
    /// Lens f-number N (aperture diameter = focal length / N).
    #[arg(long, requires = "focal_length_mm")]
    pub f_number: Option<f64>,
    /// Droplet–lens distance in mm.
    #[arg(long)]
    pub distance_mm: Option<f64>,
}

impl LensArgs {
    pub fn lens(&self) -> Result<Lens> {
        Ok(lens_from_options(
            self.half_aperture_deg,
            self.aperture_mm,
            self.focal_length_mm,
            self.f_number,
            self.distance_mm,
        )?)
    }
}

#[derive(Args, Debug)]
pub struct SpectrumArgs {
    /// LED spectral power distribution (CSV wavelength_nm,value): the image is summed
    /// incoherently over wavelength with n(λ) and x(λ) at each sample (needs --diameter-mm).
    #[arg(long, conflicts_with = "x")]
    pub spectrum: Option<PathBuf>,
    /// With --spectrum: sum the full Mie image coherently at every wavelength instead of
    /// summing the Debye orders incoherently (the default; see --orders). Needs thousands of
    /// wavelengths at x ~ 1e4 to resolve the fringes between orders.
    #[arg(long, requires = "spectrum")]
    pub coherent_spectrum: bool,
    /// Camera channel sensitivity (CSV) multiplying the spectrum (default: flat).
    #[arg(long, requires = "spectrum")]
    pub sensitivity: Option<PathBuf>,
    /// Tolerance of the spectral sum relative to its peak (chooses the number of wavelengths).
    #[arg(long, default_value_t = 1e-2)]
    pub spectral_tolerance: f64,
    /// At most this many wavelength samples (2^k + 1 are used).
    #[arg(long, default_value_t = 257)]
    pub max_wavelengths: usize,
}

fn curve(path: &Path) -> Result<(SpectralCurve, String)> {
    Ok((
        SpectralCurve::from_csv_file(path)?,
        path.display().to_string(),
    ))
}

impl SpectrumArgs {
    /// The spectrum to sum over, if one is given (files read here, once).
    pub fn request(&self) -> Result<Option<SpectrumRequest>> {
        let Some(path) = &self.spectrum else {
            return Ok(None);
        };
        let (spd, spd_source) = curve(path)?;
        Ok(Some(SpectrumRequest {
            spd,
            spd_source,
            sensitivity: self.sensitivity.as_deref().map(curve).transpose()?,
            coherent: self.coherent_spectrum,
            spectral_tolerance: self.spectral_tolerance,
            max_wavelengths: self.max_wavelengths,
        }))
    }
}
