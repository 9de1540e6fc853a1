//! `glare render`: synthetic frames of a scene as its camera records them, with a truth file
//! per frame. Parses, calls `glare::render`, presents.

use super::common::CostArgs;
use super::correction_args;
use crate::cli::common;
use anyhow::Result;
use clap::Args;
use glare::render::{
    noise::SensorModel, FrameFormat, RenderJob, RenderSettings, Schedule, ScheduleText,
};
use glare::scene::Scene;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Scene file (TOML); default: the paper's rig (2 mm water drop on SiOx, γ = 80°, red right and green left at θ = 95°, Φ = 45°, blue backlight).
    pub scene: Option<PathBuf>,
    /// Output directory: frame_NNNNN.png or .tiff (16-bit RGB) and frame_NNNNN.truth.json.
    #[arg(long)]
    pub out: PathBuf,
    /// Frame file format: png or tiff (uncompressed), both 16-bit RGB.
    #[arg(long, default_value = "png")]
    pub format: String,
    /// Number of frames.
    #[arg(long, default_value_t = 1)]
    pub frames: usize,
    /// Aspect ratio A = |f1|/|f2| ≥ 1 (1 = sphere), or START:STOP over the frames.
    #[arg(long)]
    pub aspect: Option<String>,
    /// Rotation φ of the long axis about the vertical, degrees (0 = toward the camera), or START:STOP.
    #[arg(long, allow_hyphen_values = true)]
    pub rotation_deg: Option<String>,
    /// Drop diameter, mm, or START:STOP.
    #[arg(long)]
    pub diameter_mm: Option<String>,
    /// Azimuth θ of the lateral lights: V, START:STOP, or NAME=V,NAME=START:STOP.
    #[arg(long)]
    pub azimuth_deg: Option<String>,
    /// Elevation Φ of the lateral lights, same forms as --azimuth-deg.
    #[arg(long, allow_hyphen_values = true)]
    pub elevation_deg: Option<String>,
    /// Noise seed (frames are identical for the same seed).
    #[arg(long, default_value_t = RenderSettings::default().seed)]
    pub seed: u64,
    /// Clear background as a fraction of full well in the backlight's brightest channel.
    #[arg(long, default_value_t = RenderSettings::default().backlight_level)]
    pub exposure: f64,
    /// Irradiance of the lateral lights relative to the backlight: V or NAME=V,…
    #[arg(long, default_value_t = RenderSettings::default().lateral_irradiance.to_string())]
    pub irradiance: String,
    /// Full well, electrons.
    #[arg(long, default_value_t = SensorModel::default().full_well_e)]
    pub full_well_e: f64,
    /// Read noise, electrons rms.
    #[arg(long, default_value_t = SensorModel::default().read_noise_e)]
    pub read_noise_e: f64,
    /// ADC bits (stored scaled to 16 bits).
    #[arg(long, default_value_t = SensorModel::default().adc_bits)]
    pub adc_bits: u32,
    /// No shot or read noise (the expected signal, quantised).
    #[arg(long)]
    pub no_noise: bool,
    /// Keep frames already in --out (both files present).
    #[arg(long)]
    pub resume: bool,
    #[command(flatten)]
    pub cost: CostArgs,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: RenderArgs) -> Result<()> {
    let scene = Scene::load(args.scene.as_deref())?;
    let format = FrameFormat::parse("--format", &args.format)?;
    let text = ScheduleText {
        aspect: args.aspect.as_deref(),
        rotation_deg: args.rotation_deg.as_deref(),
        diameter_mm: args.diameter_mm.as_deref(),
        azimuth_deg: args.azimuth_deg.as_deref(),
        elevation_deg: args.elevation_deg.as_deref(),
    };
    let schedule = Schedule::parse(args.frames, &text)?;
    let mut settings = RenderSettings {
        sensor: SensorModel::camera(
            args.full_well_e,
            args.read_noise_e,
            args.adc_bits,
            !args.no_noise,
        ),
        backlight_level: args.exposure,
        seed: args.seed,
        ..RenderSettings::default()
    };
    settings.set_irradiance(&args.irradiance)?;
    let job = RenderJob::new(&scene, &settings, schedule)?;
    let (bar, tracker) = correction_args::start(&args.cost, &job.estimate())?;
    let summary = job.run(&args.out, format, args.resume, &tracker)?;
    bar.finish_and_clear();
    if args.json {
        return common::print_json(&summary);
    }
    print!("{}", summary.text());
    Ok(())
}
