//! The report of a measured recording: `measurements.json` (the document of `glare measure
//! --json`), its text table, and the up-front cost estimate.

use super::frame::FrameMeasurement;
use super::sequence::MeasureReport;
use crate::error::{GlareError, Result};
use serde::{Serialize, Serializer};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Name of the JSON document written beside the CSV.
pub const JSON_FILE: &str = "measurements.json";

/// What a measurement depends on besides the frames.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasureModel {
    /// Where the transfer matrix came from (a file, or "the scene's ASC matrix").
    pub matrix: String,
    /// The saturation level as set (`None`: each frame's bit depth's largest count).
    pub saturation: Option<u16>,
    pub scene: String,
}

#[derive(Serialize)]
struct PointRow<'a> {
    light: &'a str,
    p: Option<u32>,
    sensor_px: [f64; 2],
    intensity: f64,
    peak: f64,
    clipped: bool,
}

#[derive(Serialize)]
struct Uncertainty {
    aspect: Option<f64>,
    rotation_deg: Option<f64>,
}

#[derive(Serialize)]
struct ContourRow {
    axis_u_px: f64,
    centre_v_px: f64,
    width_px: f64,
    height_px: f64,
    /// Number of contour points.
    points: usize,
}

/// One frame of the document (the keys and more).
#[derive(Serialize)]
struct FrameRow<'a> {
    frame: &'a str,
    file: &'a str,
    glare_points: Vec<PointRow<'a>>,
    delta_px: &'a BTreeMap<String, f64>,
    aspect: Option<f64>,
    rotation_deg: Option<f64>,
    uncertainty: Uncertainty,
    residual_px: Option<f64>,
    flags: &'a [String],
    contour: Option<ContourRow>,
    mean_intensity: &'a BTreeMap<String, f64>,
    clipped_pixels: usize,
    shape_model: Option<&'a str>,
    error: Option<&'a str>,
}

impl<'a> FrameRow<'a> {
    fn of(m: &'a FrameMeasurement) -> Self {
        let s = m.shape.as_ref();
        FrameRow {
            frame: &m.frame,
            file: &m.file,
            glare_points: m
                .glare_points
                .iter()
                .map(|p| PointRow {
                    light: &p.light,
                    p: p.p,
                    sensor_px: p.sensor_px,
                    intensity: p.intensity,
                    peak: p.peak,
                    clipped: p.clipped,
                })
                .collect(),
            delta_px: &m.delta_px,
            aspect: s.map(|s| s.aspect),
            rotation_deg: s.map(|s| s.rotation_deg),
            uncertainty: Uncertainty {
                aspect: s.map(|s| s.uncertainty_aspect),
                rotation_deg: s.map(|s| s.uncertainty_rotation_deg),
            },
            residual_px: s.map(|s| s.residual_px),
            flags: &m.flags,
            contour: m.silhouette.as_ref().map(|c| ContourRow {
                axis_u_px: c.axis_u_px,
                centre_v_px: c.centre_v_px,
                width_px: c.width_px,
                height_px: c.height_px,
                points: c.contour_px.len(),
            }),
            mean_intensity: &m.mean_intensity,
            clipped_pixels: m.clipped_pixels,
            shape_model: s.map(|s| s.statement.as_str()),
            error: m.error.as_deref(),
        }
    }
}

#[derive(Serialize)]
struct Document<'a> {
    frames: Vec<FrameRow<'a>>,
    model: &'a MeasureModel,
    /// Frames taken from an earlier run.
    reused_frames: usize,
    /// The files written besides `measurements.json` and the per-frame resume data.
    outputs: &'a [PathBuf],
    out: &'a std::path::Path,
    elapsed_s: f64,
}

/// `measurements.json`: `frames`, `model`, `reused_frames`, `outputs`, `out`, `elapsed_s`.
impl Serialize for MeasureReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        Document {
            frames: self.frames.iter().map(FrameRow::of).collect(),
            model: &self.model,
            reused_frames: self.reused,
            outputs: &self.files,
            out: &self.out_dir,
            elapsed_s: self.elapsed_s,
        }
        .serialize(serializer)
    }
}

impl MeasureReport {
    /// The document as pretty JSON, refusing NaN/∞ (they would turn into null).
    pub fn to_json_string(&self) -> Result<String> {
        crate::report::require_finite(self, JSON_FILE)?;
        serde_json::to_string_pretty(self).map_err(|e| GlareError::serialize(JSON_FILE, e))
    }

    /// One line per frame (axis, (A, φ) with uncertainties, flags) and a closing line.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{:<16} {:>9} {:>9} {:>7} {:>7} {:>8}  flags\n",
            "frame", "axis_u", "A", "±A", "φ", "±φ"
        );
        let f = |v: Option<f64>, d: usize| v.map_or("-".into(), |v| format!("{v:.d$}"));
        for m in &self.frames {
            let s = m.shape.as_ref();
            let _ = writeln!(
                out,
                "{:<16} {:>9} {:>9} {:>7} {:>7} {:>8}  {}",
                m.frame,
                f(m.silhouette.as_ref().map(|s| s.axis_u_px), 2),
                f(s.map(|s| s.aspect), 3),
                f(s.map(|s| s.uncertainty_aspect), 3),
                f(s.map(|s| s.rotation_deg), 1),
                f(s.map(|s| s.uncertainty_rotation_deg), 1),
                m.flags.join(" ")
            );
        }
        let _ = writeln!(
            out,
            "{} frames ({} reused) → {} in {:.2} s",
            self.frames.len(),
            self.reused,
            self.out_dir.display(),
            self.elapsed_s
        );
        out
    }
}
