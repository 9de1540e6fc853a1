//! `glare ellipsoid forward`: glare points, contour and Δ of one drop shape.

use super::{emit, rig_of, RigArgs};
use anyhow::Result;
use clap::Args;
use glare::ellipsoid::{self as el, EllipsoidShape, Timed};

#[derive(Args, Debug)]
pub struct ForwardArgs {
    /// Aspect ratio A = |f1|/|f2| (> 0).
    #[arg(long)]
    pub aspect: f64,
    /// Rotation φ of f1 about the vertical, degrees (0: major axis at the camera).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub rotation_deg: f64,
    /// Points of the contour polyline.
    #[arg(long, default_value_t = el::ForwardOptions::default().contour_points)]
    pub contour_points: usize,
    #[command(flatten)]
    pub rig: RigArgs,
}

pub fn forward(args: ForwardArgs) -> Result<()> {
    let rig = rig_of(&args.rig)?;
    let shape = EllipsoidShape {
        aspect: args.aspect,
        rotation_deg: args.rotation_deg,
        vertical_half_axis_mm: args.rig.vertical_half_axis_mm,
    };
    let options = el::ForwardOptions {
        contour_points: args.contour_points,
        ..Default::default()
    };
    let timed = Timed::run(|| rig.forward(shape, &options))?;
    if args.rig.json {
        return emit(&timed);
    }
    print!("{}", timed.result.table());
    Ok(())
}
