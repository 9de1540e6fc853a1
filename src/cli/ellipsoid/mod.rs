//! `glare ellipsoid forward|inverse|sweep`: glare points of an ellipsoidal drop (paper Appendix A)
//! and its shape (A, φ) from measured glare-point offsets. Parses, calls `glare::ellipsoid`, presents.

mod forward;
mod inverse;
mod study;
mod sweep;

use super::common::print_json;
use anyhow::Result;
use clap::{Args, Subcommand};
use glare::ellipsoid::{self as el, EllipsoidRig};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct EllipsoidArgs {
    #[command(subcommand)]
    pub command: EllipsoidCommand,
}

#[derive(Subcommand, Debug)]
pub enum EllipsoidCommand {
    /// Glare points, contour and Δ of one drop shape.
    Forward(forward::ForwardArgs),
    /// (A, φ) from measured Δ of the red and green p = 0 glare points.
    Inverse(inverse::InverseArgs),
    /// Δ against φ, one curve per A, for each light (paper Figs. 15 and 17).
    Sweep(sweep::SweepArgs),
    /// Paper Figs. 13–17 from a study file (studies/ellipsoid.toml).
    Study(study::StudyArgs),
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

pub fn run(args: EllipsoidArgs) -> Result<()> {
    match args.command {
        EllipsoidCommand::Forward(a) => forward::forward(a),
        EllipsoidCommand::Inverse(a) => inverse::inverse(a),
        EllipsoidCommand::Sweep(a) => sweep::sweep(a),
        EllipsoidCommand::Study(a) => study::study(a),
    }
}

pub(super) fn rig_of(args: &RigArgs) -> Result<EllipsoidRig> {
    let scene = match &args.scene {
        Some(path) => glare::scene::Scene::load(Some(path))?,
        None => el::paper_encoding_scene(),
    };
    Ok(EllipsoidRig::from_scene(&scene)?)
}

/// The unit the progress bar counts.
pub(super) const UNIT: &str = "(A, φ) points";

/// Prints a typed result as JSON (keys sorted, as before).
pub(super) fn emit(value: impl serde::Serialize) -> Result<()> {
    print_json(&glare::report::json_value(&value, "ellipsoid result")?)
}
