//! `glare.recommend`: where to put the lateral lights in (θ, Φ) for a scene's drop
//! (`glare::rig::recommend_with`, what `glare recommend --json` prints).

use crate::convert::{to_py, OrPy};
use crate::scene::load_scene;
use glare::rig::{self, PlacementOptions};
use glare::scene::Scene;
use pyo3::prelude::*;

/// recommend(scene=None, *, alignment_tolerance_deg=2.0, box_points=21, elevation_curve_deg=(0.0, 60.0), elevation_step_deg=0.5)
/// --
///
/// The placement of every lateral light of a scene (path, TOML text, or None for the built-in
/// paper rig: a sessile 2 mm water drop, γ = 80°, γ_r = 66°): per light the optimal scattering
/// angle Θ = 2 arccos(m/2) of its colour (paper section 4.1), the lowest elevation keeping its
/// p = 0 glare point on the drop down to the receding contact angle (sin Φ = 2 sin(Θ/2) cos γ_r),
/// the recommended (θ, Φ) with the whole ±alignment_tolerance_deg box on the drop, the separation
/// of the two lateral p = 0 points (radii, mm, pixels), the paper's rule Φ = 90° − γ_r and its
/// tested elevations compared, the alignment sensitivity of every visible order, the glare
/// points as set and as recommended, and the separation/visibility against elevation. Returns
/// the dict `glare recommend --json` prints (lights[i]: name, scattering_angle_deg,
/// elevation_min_deg, elevation_deg, azimuth_deg, separation_radii, tolerance, …; reasoning;
/// model; elapsed_s). GO orders and threshold come from the scene's study section.
#[pyfunction]
#[pyo3(signature = (scene=None, *, alignment_tolerance_deg=2.0, box_points=21, elevation_curve_deg=(0.0, 60.0), elevation_step_deg=0.5))]
pub fn recommend(
    py: Python<'_>,
    scene: Option<&Bound<'_, PyAny>>,
    alignment_tolerance_deg: f64,
    box_points: usize,
    elevation_curve_deg: (f64, f64),
    elevation_step_deg: f64,
) -> PyResult<Py<PyAny>> {
    let scene = load_scene(scene, Scene::paper_rig)?;
    let mut options = PlacementOptions {
        alignment_tolerance_deg,
        box_points,
        elevation_curve_deg: [elevation_curve_deg.0, elevation_curve_deg.1],
        elevation_step_deg,
        ..PlacementOptions::default()
    };
    options.go.pmax = glare::scene::limits::go_pmax("study.pmax", scene.study.pmax).or_py()?;
    options.go.threshold = scene.study.visibility_threshold;
    let rec = py
        .detach(|| -> glare::Result<_> {
            let rec = rig::recommend_with(&scene, &options)?;
            glare::report::require_finite(&rec, "recommendation")?;
            Ok(rec)
        })
        .or_py()?;
    to_py(py, &rec, "recommendation")
}
