//! `glare rainbow --airy`: Airy theory at every bow (glare::airy::airy_bows): peak, Airy shift,
//! supernumeraries and peak intensity per polarization, each with its error estimate.

use super::common::MediumArgs;
use anyhow::Result;
use clap::Args;
use glare::airy::{airy_bows, AiryBows};
use glare::scene::input;

#[derive(Args, Debug)]
pub struct AiryArgs {
    /// Add Airy theory per bow (needs the size: --diameter-mm with --wavelength, or --x).
    #[arg(long)]
    pub airy: bool,
    /// Droplet diameter in mm, for --airy.
    #[arg(long, requires = "airy", conflicts_with = "x")]
    pub diameter_mm: Option<f64>,
    /// Size parameter x = 2πa/λ directly, for --airy.
    #[arg(long, requires = "airy")]
    pub x: Option<f64>,
    /// Supernumerary maxima listed per bow, for --airy.
    #[arg(long, default_value_t = glare::airy::DEFAULT_SUPERNUMERARIES)]
    pub supernumeraries: usize,
}

/// The Airy bows when `--airy` is given.
pub fn compute(
    args: &AiryArgs,
    m: f64,
    wavelength: Option<f64>,
    medium: &MediumArgs,
    pmax: u32,
) -> Result<Option<AiryBows>> {
    if !args.airy {
        return Ok(None);
    }
    let x = input::airy_size_parameter(args.x, args.diameter_mm, wavelength, &medium.media())?;
    Ok(Some(airy_bows(m, x, pmax, args.supernumeraries)?))
}
