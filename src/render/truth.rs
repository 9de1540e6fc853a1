//! What a rendered frame was made from: `<stem>.truth.json`.

use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;

/// A glare point as rendered.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TruthGlarePoint {
    /// Name of the light that makes it (the backlight for p = 1 of the shadowgraph).
    pub light: String,
    /// Debye order p.
    pub p: u32,
    /// Sensor position, pixels from the principal point (u right, v up).
    pub sensor_px: [f64; 2],
    /// The same in image coordinates (x from the left edge, y down from the top; pixel centres
    /// at i + ½).
    pub image_px: [f64; 2],
    /// u − u of the contour's symmetry axis, px (paper Fig. 14b).
    pub delta_px: f64,
    /// GO intensity relative to the brightest point of that light (sphere), if finite.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub relative_intensity: Option<f64>,
    /// How the position was computed.
    pub source: String,
}

/// The shadowgraph contour's summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TruthContour {
    pub axis_u_px: f64,
    pub centre_v_px: f64,
    pub width_px: f64,
    pub height_px: f64,
    /// v of the substrate's shadow edge (sessile drops), px.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub substrate_v_px: Option<f64>,
}

/// Everything a frame was rendered from (the `<stem>.truth.json` file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameTruth {
    /// File stem of the frame.
    pub frame: String,
    pub index: usize,
    pub aspect: f64,
    pub rotation_deg: f64,
    pub diameter_mm: f64,
    pub glare_points: Vec<TruthGlarePoint>,
    /// The silhouette contour seen from the pinhole (the ellipsoid module's forward model),
    /// closed polyline in sensor pixels (u, v), first point not repeated.
    pub contour_px: Vec<[f64; 2]>,
    pub contour: TruthContour,
    /// Δ of the p = 0 point of every lateral light and of the backlight's p = 1 point, px.
    pub delta_px: BTreeMap<String, f64>,
    /// The lights as rendered (positions, wavelengths, irradiances, scattering angles).
    pub lights: Value,
    /// The transfer matrix used to mix the lights into the channels.
    pub transfer_matrix: Value,
    /// Noise seed of this frame's sensor noise.
    pub noise_seed: u64,
    /// Sensor, exposure and raster settings.
    pub camera: Value,
    /// Saturated pixels per channel (R, G, B order of the frame).
    pub clipped_pixels: Vec<usize>,
    /// Models and tolerances that made the frame.
    pub model: Value,
    pub elapsed_s: f64,
}
