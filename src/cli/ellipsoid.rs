//! `glare ellipsoid forward|inverse|sweep`: glare points of an ellipsoidal drop (paper Appendix A)
//! and its shape (A, φ) from measured glare-point offsets. Parses, calls `glare::ellipsoid`, presents.

use super::common::{print_json, range_inclusive, write_atomic, Timer};
use super::run::load_scene;
use anyhow::{bail, Result};
use clap::{Args, Subcommand};
use glare::ellipsoid::{self as el, EllipsoidRig, EllipsoidShape, Measurement};
use glare::plot::{self, format_from_path};
use glare::GlareError;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct EllipsoidArgs {
    #[command(subcommand)]
    pub command: EllipsoidCommand,
}

#[derive(Subcommand, Debug)]
pub enum EllipsoidCommand {
    /// Glare points, contour and Δ of one drop shape.
    Forward(ForwardArgs),
    /// (A, φ) from measured Δ of the red and green p = 0 glare points.
    Inverse(InverseArgs),
    /// Δ against φ, one curve per A, for each light (paper Figs. 15 and 17).
    Sweep(SweepArgs),
}

#[derive(Args, Debug)]
pub struct RigArgs {
    /// Scene file (TOML); default: the paper's section 4.2 rig (red right, green left, θ = 95°, Φ = 45°).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Vertical half-axis f3 in mm (default: the drop radius).
    #[arg(long)]
    pub vertical_half_axis_mm: Option<f64>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct ForwardArgs {
    /// Aspect ratio A = |f1|/|f2| (> 0).
    #[arg(long)]
    pub aspect: f64,
    /// Rotation φ of f1 about the vertical, degrees (0: major axis at the camera).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub rotation_deg: f64,
    /// Points of the contour polyline.
    #[arg(long, default_value_t = 360)]
    pub contour_points: usize,
    #[command(flatten)]
    pub rig: RigArgs,
}

#[derive(Args, Debug)]
pub struct InverseArgs {
    /// Δ of the red p = 0 glare point from the contour's symmetry axis, pixels.
    #[arg(long, allow_negative_numbers = true)]
    pub delta_red: Option<f64>,
    /// Δ of the green p = 0 glare point, pixels.
    #[arg(long, allow_negative_numbers = true)]
    pub delta_green: Option<f64>,
    /// Optional heights (v from the contour's horizontal centre line), pixels.
    #[arg(long, allow_negative_numbers = true)]
    pub height_red: Option<f64>,
    #[arg(long, allow_negative_numbers = true)]
    pub height_green: Option<f64>,
    /// 1σ error of each measured position, pixels.
    #[arg(long, default_value_t = 0.5)]
    pub pixel_error: f64,
    /// Largest aspect ratio searched.
    #[arg(long, default_value_t = 2.0)]
    pub aspect_max: f64,
    #[command(flatten)]
    pub rig: RigArgs,
}

#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Aspect ratios: start:stop:step or a single value.
    #[arg(long, default_value = "1.0:1.4:0.05")]
    pub aspect: String,
    /// Rotations φ in degrees: start:stop:step or a single value.
    #[arg(long, default_value = "0:180:1")]
    pub rotation: String,
    /// Write the plot (PNG or SVG): one panel per light.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the sweep's JSON to this file.
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Divide each light's Δ by its max |Δ| (paper Fig. 15).
    #[arg(long)]
    pub normalised: bool,
    /// Only these lights in the plot, comma-separated (e.g. `red` for paper Fig. 17).
    #[arg(long, value_delimiter = ',')]
    pub lights: Vec<String>,
    #[command(flatten)]
    pub rig: RigArgs,
}

pub fn run(args: EllipsoidArgs) -> Result<()> {
    let timer = Timer::start();
    match args.command {
        EllipsoidCommand::Forward(a) => forward(a, timer),
        EllipsoidCommand::Inverse(a) => inverse(a, timer),
        EllipsoidCommand::Sweep(a) => sweep(a, timer),
    }
}

fn rig_of(args: &RigArgs) -> Result<EllipsoidRig> {
    let scene = match &args.scene {
        Some(_) => load_scene(args.scene.as_ref())?,
        None => el::paper_encoding_scene(),
    };
    Ok(EllipsoidRig::from_scene(&scene)?)
}

fn emit(value: impl serde::Serialize, timer: &Timer) -> Result<()> {
    let mut v = serde_json::to_value(value)?;
    v["elapsed_s"] = serde_json::json!(timer.elapsed_s());
    print_json(&v)
}

fn forward(args: ForwardArgs, timer: Timer) -> Result<()> {
    let rig = rig_of(&args.rig)?;
    let shape = EllipsoidShape {
        aspect: args.aspect,
        rotation_deg: args.rotation_deg,
        vertical_half_axis_mm: args.rig.vertical_half_axis_mm,
    };
    let options = el::ForwardOptions {
        contour_points: args.contour_points.clamp(8, 100_000),
        ..Default::default()
    };
    let f = rig.forward(shape, &options)?;
    if args.rig.json {
        return emit(&f, &timer);
    }
    let e = &f.ellipsoid;
    println!(
        "ellipsoid A = {}, φ = {}°, f3 = {:.4} mm; contour axis u = {:.4} px, {:.2} × {:.2} px",
        e.aspect,
        e.rotation_deg,
        e.vertical_half_axis_mm,
        f.contour.axis_u_px,
        f.contour.width_px,
        f.contour.height_px
    );
    println!("light    p   sensor u, v (px)      Δ (px)   height (px)  incidence  dσ/dΩ (mm²/sr)");
    for g in &f.glare_points {
        println!(
            "{:<8} {}  {:>9.3} {:>9.3}  {:>9.3}  {:>9.3}   {:>7.3}°   {:.4}",
            g.light,
            g.order,
            g.sensor_px[0],
            g.sensor_px[1],
            g.delta_px,
            g.height_px,
            g.incidence_deg,
            g.cross_section_mm2_per_sr
        );
    }
    for r in &f.rejected {
        println!(
            "{:<8} {}  no glare point ({:?}): {}",
            r.light, r.order, r.reason, r.detail
        );
    }
    Ok(())
}

fn inverse(args: InverseArgs, timer: Timer) -> Result<()> {
    let rig = rig_of(&args.rig)?;
    let mut measurements = Vec::new();
    for (light, delta, height, flag) in [
        ("red", args.delta_red, args.height_red, "--height-red"),
        (
            "green",
            args.delta_green,
            args.height_green,
            "--height-green",
        ),
    ] {
        match (delta, height) {
            (Some(d), h) => measurements.push(Measurement {
                light: light.into(),
                delta_px: d,
                height_px: h,
            }),
            (None, Some(_)) => bail!(GlareError::invalid(
                flag,
                "given",
                format!("--delta-{light} with it")
            )),
            (None, None) => {}
        }
    }
    let options = el::InverseOptions {
        pixel_error_px: args.pixel_error,
        aspect_max: args.aspect_max,
        vertical_half_axis_mm: args.rig.vertical_half_axis_mm,
        fit_tolerance_px: None,
    };
    let result = el::inverse(&rig, &measurements, options)?;
    if args.rig.json {
        return emit(&result, &timer);
    }
    println!("{}", result.statement);
    for s in &result.solutions {
        println!(
            "  A = {:.6} ± {:.2e}  φ = {:8.4}° ± {:.2e}°  residual {:.2e} px  fits: {}",
            s.aspect,
            s.uncertainty.aspect,
            s.rotation_deg,
            s.uncertainty.rotation_deg,
            s.residual_px,
            s.fits
        );
    }
    Ok(())
}

fn grid(field: &str, text: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let num = |s: &str| -> Result<f64> {
        s.parse::<f64>()
            .map_err(|_| GlareError::invalid(field, text, "start:stop:step or one number").into())
    };
    match parts.as_slice() {
        [one] => Ok(vec![num(one)?]),
        [a, b, c] => range_inclusive(field, num(a)?, num(b)?, num(c)?),
        _ => bail!(GlareError::invalid(
            field,
            text,
            "start:stop:step or one number"
        )),
    }
}

fn sweep(args: SweepArgs, timer: Timer) -> Result<()> {
    let rig = rig_of(&args.rig)?;
    let aspects = grid("--aspect", &args.aspect)?;
    let rotations = grid("--rotation", &args.rotation)?;
    let result = el::sweep(&rig, &aspects, &rotations, args.rig.vertical_half_axis_mm)?;
    if let Some(path) = &args.plot {
        let format = format_from_path(path)?;
        let figures = el::sweep_figures(&result, args.normalised, &args.lights)?;
        let size = (1400, 520 * figures.len() as u32);
        write_atomic(path, &plot::render_grid(&figures, 1, size, format)?)?;
    }
    if let Some(path) = &args.data {
        let mut bytes = serde_json::to_vec_pretty(&result)?;
        bytes.push(b'\n');
        write_atomic(path, &bytes)?;
    }
    if args.rig.json {
        return emit(&result, &timer);
    }
    for light in &result.lights {
        println!(
            "{:<8} p = {}: max |Δ| = {:.3} px over {} A × {} φ ({} without a glare point)",
            light.name,
            light.order,
            light.max_abs_delta_px,
            aspects.len(),
            rotations.len(),
            light.missing
        );
    }
    for path in args.plot.iter().chain(&args.data) {
        println!("wrote {}", path.display());
    }
    Ok(())
}
