//! `glare image`: the van de Hulst–Wang glare-point image (paper Eq. 4) of a droplet from its
//! Lorenz–Mie amplitudes, monochromatic or summed over an LED spectrum (computed in
//! `glare::study::image`).

use super::common::{print_json, CostArgs, LightArgs, SphereArgs, Timer};
use super::image_args::{LensArgs, SpectrumArgs};
use anyhow::{bail, Result};
use clap::Args;
use glare::glare::PeakCriteria;
use glare::report::image as out;
use glare::study::image::{self as lib, ImageRequest, ImageSphere};
use glare::GlareError;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ImageArgs {
    /// Azimuth θ of the light in degrees (0…180; > 90 is back-scatter); the scattering angle
    /// when --elevation is 0.
    #[arg(long)]
    pub theta: f64,
    /// Elevation and side of the light: the image is taken at Θ (cos Θ = cos θ cos Φ) along
    /// the trace of the scattering plane.
    #[command(flatten)]
    pub light: LightArgs,
    #[command(flatten)]
    pub sphere: SphereArgs,
    #[command(flatten)]
    pub lens: LensArgs,
    /// Image coordinates w as start:stop:step.
    #[arg(long, default_value = glare::glare::DEFAULT_W_RANGE, allow_hyphen_values = true)]
    pub w_range: String,
    /// Quadrature tolerance: intensity error relative to the image's peak.
    #[arg(long, default_value_t = glare::glare::DEFAULT_IMAGE_TOLERANCE)]
    pub tolerance: f64,
    #[command(flatten)]
    pub spectral: SpectrumArgs,
    /// Debye orders to image separately, e.g. `0,2,3`, `0:4` or `all` (= 0…7): per-order images and
    /// the order that dominates each peak. With --spectrum the orders (and the rest) are summed
    /// over λ separately and added incoherently.
    #[arg(long)]
    pub orders: Option<String>,
    /// Ignore image maxima below this fraction of the largest.
    #[arg(long, default_value_t = glare::glare::REPORTED_PEAK_FLOOR)]
    pub peak_floor: f64,
    /// Report only the highest maximum within this distance in w (merges the aperture's
    /// sidelobes, spaced π/(x·b/l), and the ripple of a spot into one peak; 0 = every local
    /// maximum).
    #[arg(long, default_value_t = glare::glare::IMAGE_PEAK_SEPARATION)]
    pub peak_separation: f64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Plot log intensity against w (paper Fig. 10 style), .png or .svg.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub cost: CostArgs,
}

fn sphere(args: &ImageArgs) -> Result<ImageSphere> {
    let s = &args.sphere;
    Ok(match (args.spectral.spectrum.is_some(), s.diameter_mm) {
        (true, None) => bail!(GlareError::invalid(
            "diameter-mm",
            "missing",
            "a droplet diameter with --spectrum"
        )),
        (true, Some(diameter_mm)) => ImageSphere::Drop {
            diameter_mm,
            wavelength_nm: s.wavelength,
            medium: s.medium.medium.clone(),
            surrounding: s.medium.surrounding.clone(),
            temperature_c: s.medium.temperature,
        },
        (false, _) => {
            let r = s.resolve()?;
            ImageSphere::Given {
                x: r.x,
                m: r.m,
                description: r.model,
            }
        }
    })
}

fn request(args: &ImageArgs) -> Result<ImageRequest> {
    Ok(ImageRequest {
        theta_deg: args.theta,
        sphere: sphere(args)?,
        lens: args.lens.lens()?,
        w: lib::parse_w_range(&args.w_range)?,
        tolerance: args.tolerance,
        orders: args.orders.as_deref().map(lib::parse_orders).transpose()?,
        spectrum: args.spectral.request()?,
        peaks: PeakCriteria {
            relative_floor: args.peak_floor,
            min_separation: args.peak_separation,
        },
    })
}

pub fn run(args: ImageArgs) -> Result<()> {
    let timer = Timer::start();
    let request = request(&args)?;
    let light = args.light.position(args.theta)?;
    let estimate = lib::estimate_light(&light, &request)?;
    if let Some(budget) = args.cost.max_seconds {
        estimate.check_budget(budget)?;
    }
    let (bar, tracker) = super::progress::start(args.cost.quiet, estimate.estimated_s, "angles");
    let (result, placement) = lib::compute_light_image_tracked(&light, &request, &tracker)?;
    bar.finish_and_clear();
    let elapsed = timer.elapsed_s();
    if let Some(path) = &args.plot {
        out::write_image_plot(&result, path)?;
    }
    if args.json {
        print_json(&out::light_image_json(
            &result,
            &placement,
            estimate.estimated_s,
            elapsed,
        )?)
    } else {
        let text = out::light_image_text(&result, &placement, &request.peaks, elapsed);
        print!("{text}");
        Ok(())
    }
}
