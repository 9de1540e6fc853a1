//! `glare orders`: glare points of every Debye order at one scattering angle or over a range,
//! from geometrical optics, as a table, JSON, or the "which orders appear where" map; `--wave`
//! adds the per-order glare images (computed in `glare::study::orders`).

use crate::cli::common::{self, LightArgs, MediumArgs, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::geometry::SphericalCap;
use glare::go::GoOptions;
use glare::rig::figures::light_camera_view;
use glare::study::orders::{self as lib, OrdersOverRange, WaveQuery};
use glare::{plot, report, GlareError};
use serde_json::json;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct OrdersArgs {
    /// Scattering angle in degrees (0…180).
    #[arg(long, conflicts_with = "theta_range")]
    pub theta: Option<f64>,
    /// Scattering-angle range START:STOP[:STEP] in degrees (default step 0.25).
    #[arg(long)]
    pub theta_range: Option<String>,
    /// Vacuum wavelength in nm (with --medium/--surrounding).
    #[arg(long)]
    pub wavelength: Option<f64>,
    /// Real relative index m given directly (replaces --wavelength and the media).
    #[arg(long, conflicts_with = "wavelength")]
    pub index: Option<f64>,
    #[command(flatten)]
    pub medium: MediumArgs,
    /// Highest Debye order p.
    #[arg(long, default_value_t = 10)]
    pub pmax: u32,
    /// Relative intensity (unpolarized, over the brightest point) from which a point is visible.
    #[arg(long, default_value_t = 1e-3)]
    pub threshold: f64,
    /// Degrees from a rainbow or from 0°/180° inside which GO intensity is flagged divergent.
    #[arg(long, default_value_t = 0.1)]
    pub divergence_tolerance: f64,
    /// Write the orders map (w against θ) to this .png or .svg file (with --theta-range).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also answer in wave optics (with --theta and --wavelength): the glare-point image of each
    /// Debye order p ≤ pmax through the lens (paper Eq. 4), orders ranked by their image peak.
    #[arg(long)]
    pub wave: bool,
    /// Droplet diameter in mm for --wave.
    #[arg(long, default_value_t = 2.0)]
    pub diameter_mm: f64,
    /// Lens half-aperture angle b/l in degrees for --wave.
    #[arg(long, default_value_t = 3.6)]
    pub half_aperture_deg: f64,
    /// Elevation and side of the light (with --theta, its azimuth).
    #[command(flatten)]
    pub light: LightArgs,
    /// Contact angle γ of a sessile drop in degrees (omit for a free sphere).
    #[arg(long)]
    pub contact_angle: Option<f64>,
    /// Write what the camera sees (silhouette, contact line, glare points by order) to this
    /// .png or .svg file (with --theta).
    #[arg(long)]
    pub plot_uv: Option<PathBuf>,
    /// Answer in wave optics per order with a model: go, airy (near rainbows), debye, or auto
    /// (cheapest meeting --tolerance); with --theta, --wavelength and --diameter-mm.
    #[arg(long)]
    pub model: Option<String>,
    /// Relative error tolerance for --model auto.
    #[arg(long, default_value_t = 1e-2)]
    pub tolerance: f64,
}

pub fn run(args: OrdersArgs) -> Result<()> {
    if args.model.is_some() {
        return super::orders_model::run(&args);
    }
    let timer = Timer::start();
    let (m, index_model) = args.medium.go_index(args.index, args.wavelength)?;
    let options = GoOptions {
        pmax: args.pmax,
        threshold: args.threshold,
        divergence_tolerance_deg: args.divergence_tolerance,
    };
    options.validate()?;
    let model = lib::go_model(&options, &index_model);
    match (args.theta, &args.theta_range) {
        (Some(theta), None) => {
            if let Some(p) = &args.plot {
                bail!(GlareError::invalid(
                    "plot",
                    p.display(),
                    "--plot needs --theta-range START:STOP[:STEP] (use --plot-uv with --theta)"
                ));
            }
            let light = args.light.position(theta)?;
            let cap = match args.contact_angle {
                Some(gamma) => Some(SphericalCap::new(glare::scene::limits::contact_angle_deg(
                    "contact-angle",
                    gamma,
                )?)?),
                None => None,
            };
            let query = match (args.wave, args.wavelength) {
                (false, _) => None,
                (true, None) => bail!(GlareError::invalid(
                    "wave",
                    "--index",
                    "--wave with --wavelength NM (the image needs the size parameter and m(λ))"
                )),
                (true, Some(wavelength_nm)) => Some(WaveQuery {
                    wavelength_nm,
                    diameter_mm: args.diameter_mm,
                    half_aperture_deg: args.half_aperture_deg,
                    medium: args.medium.medium.clone(),
                    surrounding: args.medium.surrounding.clone(),
                    temperature_c: args.medium.temperature,
                    pmax: args.pmax,
                    threshold: args.threshold,
                }),
            };
            let result =
                lib::orders_at_light(m, &light, cap.as_ref(), &options, model, query.as_ref())?;
            if let Some(path) = &args.plot_uv {
                let peak_nm = args.wavelength.unwrap_or(550.0);
                let fig = light_camera_view(&result.placed, peak_nm, cap.as_ref());
                common::write_atomic(path, &plot::render(&fig, plot::format_from_path(path)?)?)?;
            }
            if args.json {
                report::require_finite(&result, "glare_points")?;
                let mut v = serde_json::to_value(&result)?;
                v["plot_uv"] = json!(args.plot_uv.as_ref().map(|p| p.display().to_string()));
                v["elapsed_s"] = json!(timer.elapsed_s());
                common::print_json(&v)?;
            } else {
                print!("{}", report::orders::orders_table(&result));
                if let Some(w) = &result.wave {
                    print!("{}", report::orders::wave_table(w));
                }
                if let Some(path) = &args.plot_uv {
                    println!("camera view written to {}", path.display());
                }
            }
        }
        (None, Some(range)) => {
            if args.wave {
                bail!(GlareError::invalid(
                    "wave",
                    range,
                    "--wave with a single --theta DEG (one image per order), not --theta-range"
                ));
            }
            if args.light.elevation != 0.0 || args.contact_angle.is_some() || args.plot_uv.is_some()
            {
                bail!(GlareError::invalid(
                    "theta-range",
                    range,
                    "a range of scattering angles Θ for the 2D map, without --elevation, \
                     --contact-angle or --plot-uv (give one light with --theta)"
                ));
            }
            let (start, stop, step, thetas) =
                glare::scene::limits::angle_range("theta-range", range, 0.25, 200_000)?;
            let result = OrdersOverRange::compute(m, &thetas, &options)?;
            if let Some(path) = &args.plot {
                let fig = report::figures::orders_map(
                    m,
                    (start, stop),
                    &result.angle_points(),
                    &result.rainbows,
                )?;
                common::write_atomic(path, &plot::render(&fig, plot::format_from_path(path)?)?)?;
            }
            if args.json {
                report::require_finite(&result, "results")?;
                let mut v = serde_json::to_value(&result)?;
                v["theta_range"] = json!({"start": start, "stop": stop, "step": step});
                v["plot"] = json!(args.plot.as_ref().map(|p| p.display().to_string()));
                v["model"] = json!(model);
                v["elapsed_s"] = json!(timer.elapsed_s());
                common::print_json(&v)?;
            } else {
                print!("{}", report::orders::orders_range_table(&result, &model));
                if let Some(path) = &args.plot {
                    println!("map written to {}", path.display());
                }
            }
        }
        _ => bail!(GlareError::invalid(
            "theta",
            "(missing)",
            "--theta DEG or --theta-range START:STOP[:STEP]"
        )),
    }
    Ok(())
}
