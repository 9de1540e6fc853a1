//! (A, φ) from the measured Δ and heights of the lateral lights' p = 0 glare points, by the
//! ellipsoid module's inverse ([`crate::ellipsoid::InverseSolver`], paper Appendix A), its
//! forward table built once per recording.
//!
//! The solver's rig has the scene's drop radius. A frame's drop may differ in size: the whole
//! geometry scales with the radius except the pinhole distance (a relative effect of r/L ≈ 1 %
//! of the size change), so the measured offsets are scaled by the ratio of the scene sphere's
//! contour height to the measured one before the inverse.

use super::contour::Silhouette;
use super::frame::{MeasuredPoint, ShapeEstimate};
use crate::ellipsoid::{
    EllipsoidRig, EllipsoidShape, ForwardOptions, InverseOptions, InverseSolver, Measurement,
};
use crate::error::Result;
use crate::scene::Scene;
use std::collections::BTreeMap;
use std::sync::Arc;

/// 1σ error of a measured glare-point position, px: the centroid error of the rendered round
/// trips (≤ 0.13 px with noise and clipping, tests/render_measure.rs).
pub const PIXEL_ERROR_PX: f64 = 0.15;

/// The inverse of one scene, shared by every frame.
#[derive(Clone)]
pub struct ShapeInverse {
    solver: Option<Arc<InverseSolver>>,
    /// Lateral lights the solver knows (their p = 0 point reaches the camera on the sphere).
    lights: Vec<String>,
    /// Contour height of the scene's sphere, px.
    sphere_height_px: f64,
    /// Why there is no solver.
    unavailable: Option<String>,
    /// The backlight's p = 1 point reaches the camera on the scene's sphere (not on a cap
    /// whose base hides it).
    pub backlight_p1: bool,
}

impl std::fmt::Debug for ShapeInverse {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ShapeInverse")
            .field("lights", &self.lights)
            .field("sphere_height_px", &self.sphere_height_px)
            .field("unavailable", &self.unavailable)
            .finish()
    }
}

impl ShapeInverse {
    pub fn new(scene: &Scene) -> Result<Self> {
        let rig = EllipsoidRig::from_scene(scene)?;
        let sphere = rig.forward(EllipsoidShape::new(1.0, 0.0), &ForwardOptions::default())?;
        let options = InverseOptions {
            pixel_error_px: PIXEL_ERROR_PX,
            ..InverseOptions::default()
        };
        let names: Vec<&str> = scene
            .lights
            .iter()
            .map(|l| l.name.as_str())
            .filter(|n| sphere.point(n).is_some())
            .collect();
        let (solver, unavailable) = if names.is_empty() {
            (
                None,
                Some("no lateral light's p = 0 glare point reaches the camera".to_string()),
            )
        } else {
            match InverseSolver::new(&rig, &names, options) {
                Ok(s) => (Some(Arc::new(s)), None),
                Err(e) => (None, Some(e.to_string())),
            }
        };
        let backlight_p1 = sphere.point(&scene.backlight.name).is_some();
        Ok(ShapeInverse {
            backlight_p1,
            solver,
            lights: names.iter().map(|n| n.to_string()).collect(),
            sphere_height_px: sphere.contour.height_px,
            unavailable,
        })
    }

    pub(super) fn estimate(
        &self,
        sil: &Silhouette,
        points: &[MeasuredPoint],
        delta: &BTreeMap<String, f64>,
    ) -> std::result::Result<ShapeEstimate, String> {
        let solver = self.solver.as_ref().ok_or_else(|| {
            self.unavailable
                .clone()
                .unwrap_or_else(|| "no inverse".to_string())
        })?;
        if sil.height_px.is_nan() || sil.height_px <= 0.0 {
            return Err("the contour has no height".to_string());
        }
        let scale = self.sphere_height_px / sil.height_px;
        let measurements: Vec<Measurement> = self
            .lights
            .iter()
            .filter_map(|name| {
                let d = *delta.get(name)?;
                let p = points.iter().find(|p| &p.light == name && p.p == Some(0))?;
                Some(Measurement {
                    light: name.clone(),
                    delta_px: d * scale,
                    height_px: Some((p.sensor_px[1] - sil.centre_v_px) * scale),
                })
            })
            .collect();
        if measurements.is_empty() {
            return Err("no lateral p = 0 glare point with Δ".to_string());
        }
        let r = solver.solve(&measurements).map_err(|e| e.to_string())?;
        Ok(ShapeEstimate {
            aspect: r.aspect,
            rotation_deg: r.rotation_deg,
            uncertainty_aspect: r.uncertainty.aspect,
            uncertainty_rotation_deg: r.uncertainty.rotation_deg,
            // back in the frame's pixels
            residual_px: r.residual_px / scale,
            fits: r.fits,
            ambiguous: r.ambiguous,
            rotation_defined: r.rotation_defined,
            statement: format!(
                "{} (offsets scaled by {scale:.5} to the scene's drop size). {}",
                r.statement, r.model
            ),
        })
    }
}
