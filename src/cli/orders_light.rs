//! `glare orders --theta θ [--elevation Φ] [--side s] [--contact-angle γ] [--wave]`: the GO
//! glare points of one light of the 3D rig with their image-plane positions, optionally the wave
//! answer per order and the camera view (computed in `glare::study::orders`).

use super::orders::OrdersArgs;
use crate::cli::common::{self, Timer};
use anyhow::{bail, Result};
use glare::go::GoOptions;
use glare::report::orders;
use glare::rig::figures::light_camera_view;
use glare::scene::input;
use glare::study::orders::{self as lib, WaveQuery};
use glare::{plot, GlareError};

/// One light at azimuth `theta`: its placed glare points, optionally the wave answer.
pub fn run(
    args: &OrdersArgs,
    m: f64,
    theta: f64,
    options: &GoOptions,
    model: String,
    timer: &Timer,
) -> Result<()> {
    if let Some(p) = &args.plot {
        bail!(GlareError::invalid(
            "plot",
            p.display(),
            "--plot needs --theta-range START:STOP[:STEP] (use --plot-uv with --theta)"
        ));
    }
    let light = args.light.position(theta)?;
    let cap = input::cap(args.contact_angle)?;
    let query = match (args.wave, args.go.wavelength) {
        (false, _) => None,
        (true, None) => bail!(GlareError::invalid(
            "wave",
            "--index",
            "--wave with --wavelength NM (the image needs the size parameter and m(λ))"
        )),
        (true, Some(wavelength_nm)) => Some(WaveQuery {
            wavelength_nm,
            diameter_mm: args.drop.diameter_mm,
            half_aperture_deg: args.drop.half_aperture_deg,
            medium: args.go.medium.medium.clone(),
            surrounding: args.go.medium.surrounding.clone(),
            temperature_c: args.go.medium.temperature,
            pmax: args.go.pmax,
            threshold: args.threshold,
        }),
    };
    // the wave answer at large x takes minutes: its estimate first, then a bar on a terminal
    let estimated_s = match &query {
        Some(q) => {
            lib::wave_estimate(q, light.scattering_angle_deg())?.checked(args.cost.max_seconds)?
        }
        None => 0.0,
    };
    let (bar, tracker) = super::progress::start(args.cost.quiet, estimated_s, "angles");
    let result = lib::orders_at_light_tracked(
        m,
        &light,
        cap.as_ref(),
        options,
        model,
        query.as_ref(),
        &tracker,
    )?;
    bar.finish_and_clear();
    let plot_uv = args.plot_uv.as_ref().map(|p| p.display().to_string());
    if let Some(path) = &args.plot_uv {
        let fig = light_camera_view(&result.placed, args.go.wavelength, cap.as_ref());
        common::write_atomic(path, &plot::render(&fig, plot::format_from_path(path)?)?)?;
    }
    if args.json {
        return common::print_json(&orders::orders_json(
            &result,
            plot_uv.as_deref(),
            timer.elapsed_s(),
        )?);
    }
    print!("{}", orders::orders_table(&result));
    if let Some(w) = &result.wave {
        print!("{}", orders::wave_table(w));
    }
    if let Some(path) = plot_uv {
        println!("camera view written to {path}");
    }
    Ok(())
}
