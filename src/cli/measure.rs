//! `glare measure`: the paper's evaluation of real or rendered recordings. Parses, calls
//! `glare::measure`, presents.

use super::common::CostArgs;
use super::correction_args::{self, SaturationArg};
use crate::cli::common;
use anyhow::Result;
use clap::Args;
use glare::imaging::{FrameWork, Recording};
use glare::measure::{measure_recording, MeasureSetup};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct MeasureArgs {
    /// A frame file or a directory of frames (PNG or TIFF, 8- or 16-bit RGB; every page of a
    /// multi-page TIFF is a frame); only read.
    #[arg(long)]
    pub input: PathBuf,
    /// Transfer-matrix file (`glare crosstalk`/`calibrate` format, or a truth file, whose
    /// `transfer_matrix` is used); default: the ASC matrix of the scene's LEDs and the shipped
    /// camera and lens curves.
    #[arg(long)]
    pub matrix: Option<PathBuf>,
    /// Scene file (TOML) of the rig that recorded the frames; default: as `glare render`.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Output directory: measurements.csv, the plots and frames/<name>.json (resume data).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub saturation: SaturationArg,
    /// Measure every frame again instead of reusing frames/<name>.json.
    #[arg(long)]
    pub fresh: bool,
    /// Also write overlays/<name>.png: the frame and each corrected image with contour and points.
    #[arg(long)]
    pub overlay: bool,
    #[command(flatten)]
    pub cost: CostArgs,
    /// Print the measurements as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: MeasureArgs) -> Result<()> {
    let scene = glare::scene::Scene::load(args.scene.as_deref())?;
    let setup =
        MeasureSetup::for_scene(&scene, args.matrix.as_deref(), args.saturation.saturation)?;
    let recording = Recording::open(&args.input)?;
    let (bar, tracker) =
        correction_args::start(&args.cost, &recording.estimate(FrameWork::Measure))?;
    let (resume, overlay) = (!args.fresh, args.overlay);
    let report = measure_recording(&setup, &recording, &args.out, resume, overlay, &tracker)?;
    bar.finish_and_clear();
    if args.json {
        return common::print_json(&report);
    }
    print!("{}", report.table());
    Ok(())
}
