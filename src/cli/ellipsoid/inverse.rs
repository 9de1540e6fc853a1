//! `glare ellipsoid inverse`: (A, φ) from measured Δ of the red and green p = 0 glare points.

use super::{emit, rig_of, RigArgs};
use anyhow::Result;
use clap::Args;
use glare::ellipsoid::{self as el, Measurement, Timed};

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
    #[arg(
        long,
        default_value_t = el::InverseOptions::default().pixel_error_px,
        allow_negative_numbers = true,
    )]
    pub pixel_error: f64,
    /// Largest aspect ratio searched.
    #[arg(
        long,
        default_value_t = el::InverseOptions::default().aspect_max,
        allow_negative_numbers = true,
    )]
    pub aspect_max: f64,
    #[command(flatten)]
    pub rig: RigArgs,
}

pub fn inverse(args: InverseArgs) -> Result<()> {
    let rig = rig_of(&args.rig)?;
    let measurements = Measurement::from_lights(&[
        ("red", args.delta_red, args.height_red),
        ("green", args.delta_green, args.height_green),
    ])?;
    let options = el::InverseOptions {
        pixel_error_px: args.pixel_error,
        aspect_max: args.aspect_max,
        vertical_half_axis_mm: args.rig.vertical_half_axis_mm,
        fit_tolerance_px: None,
    };
    let timed = Timed::run(|| el::inverse(&rig, &measurements, options))?;
    if args.rig.json {
        return emit(&timed);
    }
    print!("{}", timed.result.table());
    Ok(())
}
