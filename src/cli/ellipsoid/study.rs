//! `glare ellipsoid study FILE --out DIR`: paper Figs. 13–17 from a study file.

use super::emit;
use crate::cli::common::{write_atomic, Timer};
use crate::cli::run::load_scene;
use anyhow::{Context, Result};
use clap::Args;
use glare::ellipsoid::{self as el, EllipsoidRig, EllipsoidStudy};
use glare::plot::{self, ImageFormat};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct StudyArgs {
    /// Study file (TOML), e.g. studies/ellipsoid.toml.
    pub file: PathBuf,
    /// Output directory for NAME-fig13.png … NAME-fig17.png and NAME.json.
    #[arg(long, default_value = "plots")]
    pub out: PathBuf,
    /// Write SVG instead of PNG.
    #[arg(long)]
    pub svg: bool,
    /// Print the study's JSON on stdout as well.
    #[arg(long)]
    pub json: bool,
}

pub fn study(args: StudyArgs, timer: Timer) -> Result<()> {
    let text = std::fs::read_to_string(&args.file)
        .with_context(|| format!("reading the study file {}", args.file.display()))?;
    let study = EllipsoidStudy::from_toml_str(&text, &args.file.display().to_string())?;
    // The scene path is relative to the study file.
    let scene_path = study.scene.as_ref().map(|s| {
        let base = args.file.parent().unwrap_or(std::path::Path::new("."));
        base.join(s)
    });
    let scene = match &scene_path {
        Some(_) => load_scene(scene_path.as_ref())?,
        None => el::paper_encoding_scene(),
    };
    let rig = EllipsoidRig::from_scene(&scene)?;
    let result = el::run_study(&study, &rig, &scene.name)?;
    let (format, ext) = if args.svg {
        (ImageFormat::Svg, "svg")
    } else {
        (ImageFormat::Png, "png")
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let mut written = Vec::new();
    for p in el::study_plots(&result)? {
        let path = args.out.join(format!("{}-{}.{ext}", study.name, p.key));
        write_atomic(
            &path,
            &plot::render_grid(&p.figures, p.columns, p.size, format)?,
        )?;
        written.push(path);
    }
    let json = args.out.join(format!("{}.json", study.name));
    glare::report::require_finite(&result, "study JSON")?;
    let mut bytes = serde_json::to_vec_pretty(&result)?;
    bytes.push(b'\n');
    write_atomic(&json, &bytes)?;
    written.push(json);
    if args.json {
        return emit(&result, &timer);
    }
    for path in &written {
        println!("wrote {}", path.display());
    }
    Ok(())
}
