//! `glare image`: the van de Hulst–Wang glare-point image (paper Eq. 4) of a droplet from its
//! Lorenz–Mie amplitudes, monochromatic or summed over an LED spectrum (computed in
//! `glare::study::image`).

use super::common::{print_json, write_atomic, LightArgs, SphereArgs, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::glare::{w_grid, Lens, PeakCriteria};
use glare::spectrum::SpectralCurve;
use glare::study::image::{self as lib, ImageRequest, ImageSphere, SpectrumRequest};
use glare::{plot, report, GlareError};
use serde_json::json;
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
    /// Image coordinates w as start:stop:step.
    #[arg(long, default_value = "-1.2:1.2:0.0024", allow_hyphen_values = true)]
    pub w_range: String,
    /// Quadrature tolerance: intensity error relative to the image's peak.
    #[arg(long, default_value_t = 1e-6)]
    pub tolerance: f64,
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
    /// Debye orders to image separately, e.g. `0,2,3` or `all` (= 0…7): per-order images and
    /// the order that dominates each peak. With --spectrum the orders (and the rest) are summed
    /// over λ separately and added incoherently.
    #[arg(long)]
    pub orders: Option<String>,
    /// Ignore image maxima below this fraction of the largest.
    #[arg(long, default_value_t = 1e-3)]
    pub peak_floor: f64,
    /// Report only the highest maximum within this distance in w (merges the aperture's
    /// sidelobes, spaced π/(x·b/l), and the ripple of a spot into one peak; 0 = every local
    /// maximum).
    #[arg(long, default_value_t = 0.05)]
    pub peak_separation: f64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Plot log intensity against w (paper Fig. 10 style), .png or .svg.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

fn lens_from_args(args: &ImageArgs) -> Result<Lens> {
    let distance_mm = args.distance_mm.unwrap_or(f64::NAN);
    Ok(match (args.half_aperture_deg, args.aperture_mm, args.focal_length_mm) {
        (Some(h), None, None) => Lens::HalfAngleDeg(h),
        (None, Some(diameter_mm), None) => Lens::Aperture { diameter_mm, distance_mm },
        (None, None, Some(focal_length_mm)) => Lens::FocalRatio {
            focal_length_mm,
            f_number: args.f_number.unwrap_or(f64::NAN),
            distance_mm,
        },
        (None, None, None) => Lens::HalfAngleDeg(3.6),
        _ => bail!(GlareError::invalid(
            "lens",
            "several lens options",
            "one of --half-aperture-deg, --aperture-mm with --distance-mm, or --focal-length-mm with --f-number and --distance-mm",
        )),
    })
}

fn parse_orders(text: &str) -> Result<Vec<usize>> {
    if text.trim() == "all" {
        return Ok(lib::DEFAULT_ORDERS.to_vec());
    }
    let mut orders = Vec::new();
    for part in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let p: usize = part.parse().map_err(|_| {
            GlareError::invalid("orders", text, "a list of orders p ≥ 0 like 0,2,3, or all")
        })?;
        if !orders.contains(&p) {
            orders.push(p);
        }
    }
    Ok(orders)
}

fn parse_w_range(text: &str) -> Result<Vec<f64>> {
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

fn sphere(args: &ImageArgs) -> Result<ImageSphere> {
    let s = &args.sphere;
    Ok(match (args.spectrum.is_some(), s.diameter_mm) {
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

pub fn run(args: ImageArgs) -> Result<()> {
    let timer = Timer::start();
    let spectrum = match &args.spectrum {
        None => None,
        Some(path) => Some(SpectrumRequest {
            spd: SpectralCurve::from_csv_file(path)?,
            spd_source: path.display().to_string(),
            sensitivity: match &args.sensitivity {
                Some(p) => Some((SpectralCurve::from_csv_file(p)?, p.display().to_string())),
                None => None,
            },
            coherent: args.coherent_spectrum,
            spectral_tolerance: args.spectral_tolerance,
            max_wavelengths: args.max_wavelengths,
        }),
    };
    let request = ImageRequest {
        theta_deg: args.theta,
        sphere: sphere(&args)?,
        lens: lens_from_args(&args)?,
        w: parse_w_range(&args.w_range)?,
        tolerance: args.tolerance,
        orders: args.orders.as_deref().map(parse_orders).transpose()?,
        spectrum,
        peaks: PeakCriteria {
            relative_floor: args.peak_floor,
            min_separation: args.peak_separation,
        },
    };
    let light = args.light.position(args.theta)?;
    let (result, placement) = lib::compute_light_image(&light, &request)?;
    let elapsed = timer.elapsed_s();
    if let Some(path) = &args.plot {
        let bytes = plot::render(
            &report::image::image_figure(&result),
            plot::format_from_path(path)?,
        )?;
        write_atomic(path, &bytes)?;
    }
    if args.json {
        let mut out = report::image::image_json(&result)?;
        report::image::place_image_json(&mut out, &placement)?;
        out["elapsed_s"] = json!(elapsed);
        print_json(&out)?;
    } else {
        print!("{}", report::image::placement_lines(&placement));
        print!(
            "{}",
            report::image::image_table(&result, args.peak_floor, args.peak_separation, elapsed)
        );
    }
    Ok(())
}
