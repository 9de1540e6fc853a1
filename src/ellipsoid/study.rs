//! The figures of the paper's section 4.2 and Appendix A as data: a study file
//! (`studies/ellipsoid.toml`) names the rig and the grids, [`run_study`] computes every number the
//! plots show, [`study_plots`] turns them into figures (Figs. 13–17).

use super::drop::EllipsoidShape;
use super::rig::{EllipsoidRig, ForwardOptions, ForwardResult};
use super::sweep::{sweep_tracked, SweepEstimate, SweepResult};
use crate::error::{require_positive, GlareError, Result};
use crate::plot::{Figure, ImageFormat};
use crate::progress::{Progress, Silent};
use crate::scene::{limits, Scene};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// `[start, stop, step]` of a grid.
pub type GridSpec = [f64; 3];

/// The camera views of paper Fig. 13: one drop shape at several rotations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewsSpec {
    #[serde(default = "default_aspect")]
    pub aspect: f64,
    #[serde(default = "default_view_rotations")]
    pub rotations_deg: Vec<f64>,
}

/// The one shape drawn in paper Figs. 14 and 16.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeSpec {
    #[serde(default = "default_aspect")]
    pub aspect: f64,
    #[serde(default = "default_rotation")]
    pub rotation_deg: f64,
}

/// A study file of the ellipsoidal drop. Every field has the paper's default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EllipsoidStudy {
    /// Output base name: `NAME-fig13.png` … and `NAME.json`.
    pub name: String,
    /// Scene file, relative to the study file (the caller loads it); absent: the built-in rig of
    /// the paper's section 4.2 ([`super::paper_encoding_scene`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene: Option<String>,
    /// Aspect ratios of Figs. 15 and 17 (paper: 1.0 … 1.4 by 0.05).
    #[serde(default = "default_aspects")]
    pub aspects: GridSpec,
    /// Rotations φ of Figs. 15 and 17, degrees.
    #[serde(default = "default_rotations")]
    pub rotations_deg: GridSpec,
    /// Lights of Fig. 17 (paper: the red one).
    #[serde(default = "default_fig17_lights")]
    pub fig17_lights: Vec<String>,
    /// Vertical half-axis f3, mm; absent: the drop radius.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_half_axis_mm: Option<f64>,
    #[serde(default = "default_views")]
    pub fig13: ViewsSpec,
    #[serde(default = "default_shape")]
    pub fig14: ShapeSpec,
}

fn default_aspect() -> f64 {
    1.25 // paper Fig. 13
}
fn default_rotation() -> f64 {
    30.0
}
fn default_view_rotations() -> Vec<f64> {
    vec![0.0, 45.0, 90.0, 135.0, 180.0] // paper Fig. 13a–e, a and e the same drop
}
/// Aspect ratios of paper Figs. 15 and 17 (section 4.2: A = 1.0 … 1.4 by 0.05).
pub const PAPER_ASPECTS: GridSpec = [1.0, 1.4, 0.05];
/// Rotations φ of those figures, degrees.
pub const PAPER_ROTATIONS_DEG: GridSpec = [0.0, 180.0, 1.0];

/// A grid as `start:stop:step`, the text [`crate::scene::text::grid_or_value`] reads.
pub fn grid_text(spec: GridSpec) -> String {
    let [a, b, s] = spec;
    format!("{a:?}:{b:?}:{s:?}")
}

fn default_aspects() -> GridSpec {
    PAPER_ASPECTS
}
fn default_rotations() -> GridSpec {
    PAPER_ROTATIONS_DEG
}
fn default_fig17_lights() -> Vec<String> {
    vec!["red".into()]
}
fn default_views() -> ViewsSpec {
    ViewsSpec {
        aspect: default_aspect(),
        rotations_deg: default_view_rotations(),
    }
}
fn default_shape() -> ShapeSpec {
    ShapeSpec {
        aspect: default_aspect(),
        rotation_deg: default_rotation(),
    }
}

impl EllipsoidStudy {
    /// Parses a study file; `source` names it in errors.
    pub fn from_toml_str(text: &str, source: &str) -> Result<EllipsoidStudy> {
        let study: EllipsoidStudy = toml::from_str(text)
            .map_err(|e| GlareError::invalid("study file", source, format!("valid TOML: {e}")))?;
        study.validate()?;
        Ok(study)
    }

    /// Checks every field; errors name it.
    pub fn validate(&self) -> Result<()> {
        let safe = |c: char| c.is_ascii_alphanumeric() || "-_.".contains(c);
        if self.name.is_empty() || !self.name.chars().all(safe) || self.name.starts_with('.') {
            return Err(GlareError::invalid(
                "name",
                &self.name,
                "a file base name of letters, digits, '-', '_' and '.'",
            ));
        }
        self.aspect_grid()?;
        self.rotation_grid()?;
        require_positive("fig13.aspect", self.fig13.aspect)?;
        require_positive("fig14.aspect", self.fig14.aspect)?;
        if self.fig13.rotations_deg.is_empty() || self.fig13.rotations_deg.len() > 12 {
            return Err(GlareError::invalid(
                "fig13.rotations_deg",
                self.fig13.rotations_deg.len(),
                "1 to 12 rotations (one panel each)",
            ));
        }
        for &phi in self
            .fig13
            .rotations_deg
            .iter()
            .chain([&self.fig14.rotation_deg])
        {
            if !phi.is_finite() {
                return Err(GlareError::invalid("rotation_deg", phi, "a finite angle"));
            }
        }
        if let Some(c) = self.vertical_half_axis_mm {
            require_positive("vertical_half_axis_mm", c)?;
        }
        Ok(())
    }

    /// Reads and checks the study file at `path` and loads the scene it names (relative to the
    /// file's directory), or the built-in rig of section 4.2 ([`super::paper_encoding_scene`]).
    pub fn load(path: &Path) -> Result<LoadedStudy> {
        let text = crate::scene::read_text(path, "study file")?;
        let study = EllipsoidStudy::from_toml_str(&text, &path.display().to_string())?;
        let scene = match &study.scene {
            Some(name) => Scene::load(Some(&path.parent().unwrap_or(Path::new(".")).join(name)))?,
            None => super::paper_encoding_scene(),
        };
        let rig = EllipsoidRig::from_scene(&scene)?;
        Ok(LoadedStudy { study, scene, rig })
    }

    /// The aspect ratios of the sweep.
    pub fn aspect_grid(&self) -> Result<Vec<f64>> {
        let [a, b, s] = self.aspects;
        let grid = limits::grid("aspects", a, b, s, 1000)?;
        for &v in &grid {
            require_positive("aspects", v)?;
        }
        Ok(grid)
    }

    /// The rotations of the sweep, degrees.
    pub fn rotation_grid(&self) -> Result<Vec<f64>> {
        let [a, b, s] = self.rotations_deg;
        limits::grid("rotations_deg", a, b, s, 100_000)
    }
}

/// A study file with the scene it names and that scene's rig ([`EllipsoidStudy::load`]).
#[derive(Debug, Clone)]
pub struct LoadedStudy {
    pub study: EllipsoidStudy,
    pub scene: Scene,
    pub rig: EllipsoidRig,
}

impl LoadedStudy {
    /// The study's cost before running it: the sweep and the checked views of Figs. 13/14.
    pub fn estimate(&self) -> Result<SweepEstimate> {
        let s = &self.study;
        let views = s.fig13.rotations_deg.len() + 2;
        Ok(SweepEstimate::new(
            &self.rig,
            s.aspect_grid()?.len(),
            s.rotation_grid()?.len(),
            views,
        ))
    }

    /// [`run_study_tracked`] on the loaded rig.
    pub fn run(&self, progress: &dyn Progress) -> Result<EllipsoidStudyResult> {
        run_study_tracked(&self.study, &self.rig, &self.scene.name, progress)
    }
}

/// Where one Δ(φ) curve peaks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveExtremes {
    pub light: String,
    pub aspect: f64,
    pub max_delta_px: f64,
    pub rotation_at_max_deg: f64,
    pub min_delta_px: f64,
    pub rotation_at_min_deg: f64,
}

/// Everything the study's figures show.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EllipsoidStudyResult {
    pub study: EllipsoidStudy,
    pub scene_name: String,
    /// Fig. 13: the reference orientation φ = 0 first, then one forward answer per panel.
    pub views: Vec<ForwardResult>,
    /// Figs. 14 and 16.
    pub shape: ForwardResult,
    /// Figs. 15 and 17.
    pub sweep: SweepResult,
    /// Max and min of every curve of the sweep, with their φ.
    pub extremes: Vec<CurveExtremes>,
    pub model: String,
    /// Wall-clock time of [`run_study`], seconds.
    pub elapsed_s: f64,
}

/// Computes the study on `rig` (the scene the study names, loaded by the caller).
pub fn run_study(
    study: &EllipsoidStudy,
    rig: &EllipsoidRig,
    scene_name: &str,
) -> Result<EllipsoidStudyResult> {
    run_study_tracked(study, rig, scene_name, &Silent)
}

/// [`run_study`], counting the sweep's (A, φ) points and the checked views in `progress`.
pub fn run_study_tracked(
    study: &EllipsoidStudy,
    rig: &EllipsoidRig,
    scene_name: &str,
    progress: &dyn Progress,
) -> Result<EllipsoidStudyResult> {
    let start = std::time::Instant::now();
    study.validate()?;
    let f3 = study.vertical_half_axis_mm;
    let options = ForwardOptions {
        contour_points: 120,
        check_uniqueness: true,
    };
    let shape = |aspect: f64, rotation_deg: f64| EllipsoidShape {
        aspect,
        rotation_deg,
        vertical_half_axis_mm: f3,
    };
    let checked = study.fig13.rotations_deg.len() as u64 + 2;
    progress.add_work(checked);
    let views = std::iter::once(0.0)
        .chain(study.fig13.rotations_deg.iter().copied())
        .map(|phi| {
            let f = rig.forward(shape(study.fig13.aspect, phi), &options);
            progress.work_done(1);
            f
        })
        .collect::<Result<Vec<_>>>()?;
    let one = rig.forward(
        shape(study.fig14.aspect, study.fig14.rotation_deg),
        &options,
    )?;
    progress.work_done(1);
    let (aspects, rotations) = (study.aspect_grid()?, study.rotation_grid()?);
    let sweep = sweep_tracked(rig, &aspects, &rotations, f3, progress)?;
    let mut extremes = Vec::new();
    for light in &sweep.lights {
        for curve in &light.curves {
            let pts: Vec<(f64, f64)> = sweep
                .rotations_deg
                .iter()
                .zip(&curve.delta_px)
                .filter_map(|(&phi, d)| d.map(|d| (phi, d)))
                .collect();
            let max = pts
                .iter()
                .copied()
                .reduce(|a, b| if b.1 > a.1 { b } else { a });
            let min = pts
                .iter()
                .copied()
                .reduce(|a, b| if b.1 < a.1 { b } else { a });
            if let (Some(max), Some(min)) = (max, min) {
                extremes.push(CurveExtremes {
                    light: light.name.clone(),
                    aspect: curve.aspect,
                    max_delta_px: max.1,
                    rotation_at_max_deg: max.0,
                    min_delta_px: min.1,
                    rotation_at_min_deg: min.0,
                });
            }
        }
    }
    Ok(EllipsoidStudyResult {
        study: study.clone(),
        scene_name: scene_name.to_string(),
        model: rig.model(),
        views,
        shape: one,
        sweep,
        extremes,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// One image of the study: its file-name suffix, panels and layout.
#[derive(Debug, Clone)]
pub struct StudyPlot {
    /// `fig13` … `fig17`.
    pub key: String,
    pub figures: Vec<Figure>,
    pub columns: usize,
    pub size: (u32, u32),
}

/// The study's images: Fig. 13 (camera views), 14 (geometry and Δ), 15 (Δ/max|Δ| per light),
/// 16 (top view with the beams), 17 (Δ in pixels of `fig17_lights`).
pub fn study_plots(result: &EllipsoidStudyResult) -> Result<Vec<StudyPlot>> {
    use super::figures::{fig13_views, fig14_geometry, fig16_top_view};
    use super::sweep::sweep_figures;
    let views = fig13_views(&result.views);
    let n = views.len();
    let columns = n.min(3);
    let rows = n.div_ceil(columns) as u32;
    let fig15 = sweep_figures(&result.sweep, true, &[])?;
    let fig17 = sweep_figures(&result.sweep, false, &result.study.fig17_lights)?;
    let (n15, n17) = (fig15.len() as u32, fig17.len() as u32);
    Ok(vec![
        StudyPlot {
            key: "fig13".into(),
            figures: views,
            columns,
            size: (820 * columns as u32, 560 * rows),
        },
        StudyPlot {
            key: "fig14".into(),
            figures: fig14_geometry(&result.shape),
            columns: 2,
            size: (1700, 760),
        },
        StudyPlot {
            key: "fig15".into(),
            figures: fig15,
            columns: 1,
            size: (1400, 520 * n15),
        },
        StudyPlot {
            key: "fig16".into(),
            figures: vec![fig16_top_view(&result.shape)],
            columns: 1,
            size: (1100, 900),
        },
        StudyPlot {
            key: "fig17".into(),
            figures: fig17,
            columns: 1,
            size: (1400, 600 * n17),
        },
    ])
}

/// Writes the study's images (`NAME-fig13.png` … or `.svg`) and `NAME.json` into `dir`
/// (created if missing; each file through a temporary and a rename). Returns the paths.
pub fn write_study(
    result: &EllipsoidStudyResult,
    dir: &Path,
    format: ImageFormat,
) -> Result<Vec<PathBuf>> {
    let ext = match format {
        ImageFormat::Svg => "svg",
        ImageFormat::Png => "png",
    };
    crate::report::require_finite(result, "study JSON")?;
    let name = &result.study.name;
    let mut written = Vec::new();
    for p in study_plots(result)? {
        let path = dir.join(format!("{name}-{}.{ext}", p.key));
        let bytes = crate::plot::render_grid(&p.figures, p.columns, p.size, format)?;
        crate::report::write_atomic(&path, &bytes)?;
        written.push(path);
    }
    let json = dir.join(format!("{name}.json"));
    let mut bytes = serde_json::to_vec_pretty(result)
        .map_err(|e| GlareError::serialize(json.display().to_string(), e))?;
    bytes.push(b'\n');
    crate::report::write_atomic(&json, &bytes)?;
    written.push(json);
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_texts_read_back() {
        for spec in [PAPER_ASPECTS, PAPER_ROTATIONS_DEG] {
            let text = grid_text(spec);
            let [a, b, s] = spec;
            let want = limits::grid("g", a, b, s, 100_000).unwrap();
            assert_eq!(
                crate::scene::text::grid_or_value("g", &text).unwrap(),
                want,
                "{text}"
            );
        }
        assert_eq!(grid_text(PAPER_ASPECTS), "1.0:1.4:0.05");
    }

    #[test]
    fn defaults_are_the_papers_grids_and_bad_fields_are_named() {
        let s = EllipsoidStudy::from_toml_str("name = \"x\"", "t.toml").unwrap();
        assert_eq!(s.aspect_grid().unwrap().len(), 9);
        assert_eq!(s.rotation_grid().unwrap().len(), 181);
        assert_eq!(s.fig13.rotations_deg, vec![0.0, 45.0, 90.0, 135.0, 180.0]);
        for (text, field) in [
            ("name = \"../x\"", "name"),
            ("name = \"x\"\naspects = [1.0, 1.4, 0.0]", "aspects"),
            ("name = \"x\"\naspects = [-1.0, 1.4, 0.1]", "aspects"),
            ("name = \"x\"\n[fig13]\naspect = 0.0", "fig13.aspect"),
            (
                "name = \"x\"\n[fig13]\nrotations_deg = []",
                "fig13.rotations_deg",
            ),
            ("name = \"x\"\ncolour = 1", "colour"),
        ] {
            let msg = EllipsoidStudy::from_toml_str(text, "t.toml")
                .unwrap_err()
                .to_string();
            assert!(msg.contains(field), "{text}: {msg}");
        }
    }
}
