//! `glare orders`: glare points of every Debye order at one scattering angle or over a range,
//! from geometrical optics, as a table, JSON, or the "which orders appear where" map; one light
//! with `--theta` is in `orders_light.rs`, `--model` in `orders_model.rs`.

use crate::cli::common::{self, GoIndexArgs, LightArgs, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::go::GoOptions;
use glare::report::{self, orders};
use glare::scene::limits;
use glare::study::orders::{self as lib, OrdersOverRange};
use glare::{plot, GlareError};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct OrdersArgs {
    /// Scattering angle in degrees (0…180).
    #[arg(long, conflicts_with = "theta_range")]
    pub theta: Option<f64>,
    /// Scattering-angle range START:STOP[:STEP] in degrees (default step 0.25).
    #[arg(long)]
    pub theta_range: Option<String>,
    /// --wavelength with the media, or --index; and --pmax.
    #[command(flatten)]
    pub go: GoIndexArgs,
    /// Relative intensity (unpolarized, over the brightest point) from which a point is visible.
    #[arg(long, default_value_t = GoOptions::default().threshold)]
    pub threshold: f64,
    /// Degrees from a rainbow or from 0°/180° inside which GO intensity is flagged divergent.
    #[arg(long, default_value_t = GoOptions::default().divergence_tolerance_deg)]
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
    /// The drop and lens of --wave (and --model's drop).
    #[command(flatten)]
    pub drop: common::DropLensArgs,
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
    /// --max-seconds and --quiet for the wave answer (--wave) and the map (--theta-range).
    #[command(flatten)]
    pub cost: common::CostArgs,
}

pub fn run(args: OrdersArgs) -> Result<()> {
    if let (Some(model), Some(budget)) = (&args.model, args.cost.max_seconds) {
        bail!(GlareError::invalid(
            "max-seconds",
            budget,
            format!(
                "--max-seconds with --wave or --theta-range (--model {model} answers one angle)"
            )
        ));
    }
    if args.model.is_some() {
        return super::orders_model::run(&args);
    }
    let timer = Timer::start();
    let (m, index_model) = args.go.go_index()?;
    let options = GoOptions {
        pmax: args.go.pmax,
        threshold: args.threshold,
        divergence_tolerance_deg: args.divergence_tolerance,
    };
    options.validate()?;
    let model = lib::go_model(&options, &index_model);
    match (args.theta, &args.theta_range) {
        (Some(theta), None) => super::orders_light::run(&args, m, theta, &options, model, &timer),
        (None, Some(range)) => over_range(&args, m, range, &options, model, &timer),
        _ => bail!(GlareError::invalid(
            "theta",
            "(missing)",
            "--theta DEG or --theta-range START:STOP[:STEP]"
        )),
    }
}

/// The 2D map over a range of scattering angles.
fn over_range(
    args: &OrdersArgs,
    m: f64,
    range: &str,
    options: &GoOptions,
    model: String,
    timer: &Timer,
) -> Result<()> {
    if args.wave {
        bail!(GlareError::invalid(
            "wave",
            range,
            "--wave with a single --theta DEG (one image per order), not --theta-range"
        ));
    }
    if args.light.elevation != 0.0 || args.contact_angle.is_some() || args.plot_uv.is_some() {
        bail!(GlareError::invalid(
            "theta-range",
            range,
            "a range of scattering angles Θ for the 2D map, without --elevation, \
             --contact-angle or --plot-uv (give one light with --theta)"
        ));
    }
    let (start, stop, step, thetas) = limits::angle_range(
        "theta-range",
        range,
        lib::RANGE_STEP_DEG,
        limits::MAX_MAP_POINTS,
    )?;
    let estimated_s =
        OrdersOverRange::estimate(thetas.len(), args.json).checked(args.cost.max_seconds)?;
    let (bar, tracker) = super::progress::start(args.cost.quiet, estimated_s, "angles");
    let result = OrdersOverRange::compute_tracked(m, &thetas, options, &tracker)?;
    bar.finish_and_clear();
    let plot = args.plot.as_ref().map(|p| p.display().to_string());
    if let Some(path) = &args.plot {
        let points = result.angle_points();
        let fig = report::figures::orders_map(m, (start, stop), &points, &result.rainbows)?;
        common::write_atomic(path, &plot::render(&fig, plot::format_from_path(path)?)?)?;
    }
    if args.json {
        let range = (start, stop, step);
        let v =
            orders::orders_range_json(&result, range, plot.as_deref(), &model, timer.elapsed_s())?;
        return common::print_json(&v);
    }
    print!("{}", orders::orders_range_table(&result, &model));
    if let Some(path) = plot {
        println!("map written to {path}");
    }
    Ok(())
}
