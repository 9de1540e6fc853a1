//! `glare recommend`: where to put the lateral lights in (θ, Φ) for a scene's drop (computed in
//! `glare::rig`): the optimal scattering angle per colour, the lowest elevation keeping the p = 0
//! glare points on a receding drop, the recommendation within the alignment tolerance, the
//! separation, the paper's rule and 45° compared, and the alignment sensitivity.

use crate::cli::common::{self, write_atomic};
use anyhow::Result;
use clap::Args;
use glare::plot;
use glare::rig::{self, PlacementOptions, RecommendReport};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct RecommendArgs {
    /// Scene file (TOML). Without it, the built-in paper rig (see `glare run --print-scene`).
    pub scene: Option<PathBuf>,
    /// Print one JSON object (`lights`: name, scattering_angle_deg, elevation_min_deg,
    /// elevation_deg, azimuth_deg, separation_radii, tolerance, …) instead of the Markdown.
    #[arg(long)]
    pub json: bool,
    /// The rig's alignment tolerance in θ and Φ, degrees.
    #[arg(
        long,
        default_value_t = PlacementOptions::default().alignment_tolerance_deg,
        allow_negative_numbers = true,
    )]
    pub tolerance: f64,
    /// Grid nodes per axis of the ±tolerance box scan.
    #[arg(long, default_value_t = PlacementOptions::default().box_points)]
    pub box_points: usize,
    /// Write separation and visibility against elevation (0…60°) to this .png or .svg file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write what the camera sees (silhouette, contact line, glare points by light and order),
    /// as set and as recommended, to this .png or .svg file.
    #[arg(long)]
    pub plot_uv: Option<PathBuf>,
}

pub fn run(args: RecommendArgs) -> Result<()> {
    let scene = glare::scene::Scene::load(args.scene.as_deref())?;
    let options = PlacementOptions::for_scene(&scene, args.tolerance, args.box_points)?;
    let rec = rig::recommend_with(&scene, &options)?;
    glare::report::require_finite(&rec, "recommendation")?;
    let mut plots = Vec::new();
    if let Some(path) = &args.plot {
        let bytes = rig::figures::render_elevation_figures(&rec, plot::format_from_path(path)?)?;
        write_atomic(path, &bytes)?;
        plots.push(path.display().to_string());
    }
    if let Some(path) = &args.plot_uv {
        let bytes = rig::figures::render_recommendation_views(&rec, plot::format_from_path(path)?)?;
        write_atomic(path, &bytes)?;
        plots.push(path.display().to_string());
    }
    if args.json {
        let report = RecommendReport {
            recommendation: rec,
            plots,
        };
        // through a Value: keys sorted, as before
        common::print_json(&glare::report::json_value(&report, "recommendation")?)?;
    } else {
        print!("{}", rig::report::markdown(&rec, "#", &plots));
        println!("\n(computed in {:.2} s)", rec.elapsed_s);
    }
    Ok(())
}
