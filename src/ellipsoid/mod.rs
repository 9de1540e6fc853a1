//! Shape from glare points: the ellipsoidal drop of the paper's section 4.2 and Appendix A
//! (Eqs. 14–22, Figs. 13–17), forward and inverse.
//!
//! # The drop
//! An ellipsoid with centre `f0` (the rig frame's origin) and orthogonal half-axes `f1, f2, f3`
//! (paper Eq. 14), outward normal Eq. 15, aspect ratio `A = |f1|/|f2|` (Eq. 16). The drop of a
//! scene has `|f2|` = the drop radius, `f1 = A·|f2|` horizontal and `f3` vertical (default
//! length: the radius). φ rotates `f1` about the vertical: φ = 0 points the major axis at the
//! camera (paper Fig. 13a), φ = 90° along +y, the right of the picture (counter-clockwise seen
//! from above; the paper's figures rotate "clockwise" in a view we cannot see, so its φ may be
//! our 180° − φ). A sessile drop is the ellipsoid truncated by the horizontal substrate plane,
//! placed so that the contact angle in the vertical plane of `f2` is the scene's γ
//! ([`EllipsoidDrop`], [`Substrate`]: contact line and the contact angle along `f1`).
//!
//! # Forward ([`EllipsoidRig::forward`])
//! The camera is the scene's pinhole (paper Eq. 17, [`crate::geometry::PinholeCamera`]); each
//! lateral light is a plane wave along its propagation direction `d_c1`
//! ([`crate::geometry::LightPosition::propagation`]). For each light the surface point reflecting
//! it into the pinhole (Eqs. 18–20) comes from Newton's method with an analytic Jacobian started
//! at the sphere's answer (the point whose normal bisects camera and light,
//! [`crate::geometry::LightPosition::reflection_normal`]); it is checked for convergence (the
//! reflection law to 1e-11 rad, Eqs. 19 and 20 evaluated), for uniqueness (a contraction bound,
//! else a multistart search) and rejected when it faces away from light or camera, lies below the
//! substrate, or its rays pass through the drop. It is projected onto the sensor (Eqs. 21–22).
//! The backlight's p = 1 glare point is traced by GO through the ellipsoid (two refractions).
//! The shadowgraph contour is the silhouette seen from the pinhole; its symmetry axis is the
//! centre of its exact horizontal extent; Δ = u − u_axis (paper Fig. 14b).
//! For a renderer each glare point carries the angle of incidence, the principal radii and
//! Gaussian curvature at the point and the Fresnel-free GO cross-section dσ/dΩ;
//! [`EllipsoidDrop::contour_polyline_px`] gives the contour as a polyline in sensor pixels.
//!
//! # Stable entry points (used by the renderer for synthetic frames)
//! [`EllipsoidRig::from_scene`] (a scene; sessile when `droplet.contact_angle_deg` is set),
//! [`EllipsoidRig::drop`] → [`EllipsoidDrop`] (`body()` for points, normals, curvature and
//! [`Ellipsoid::ray_intersections`]; `on_drop`, `ray_blocked`, `contour_polyline_px`),
//! [`EllipsoidRig::forward`] → [`ForwardResult`] (its JSON keys are the CLI's contract),
//! [`InverseSolver::new`] once per rig then [`InverseSolver::solve`] per frame, [`sweep`],
//! [`run_study`]. Lengths in mm in the rig frame of `crate::geometry` (drop centre at the origin,
//! camera on +x, z up); sensor positions in pixels from the principal point (u right, v up).
//!
//! # Inverse ([`InverseSolver`], [`inverse`])
//! From measured Δ of two (or more) p = 0 glare points, optionally with their heights, the
//! least-squares (A, φ) over A ∈ [1, A_max] (f1 the longer horizontal axis, |f2| the scene's
//! radius: a drop narrower than that radius along f1 needs a scene with the smaller radius), φ modulo 180°; every distinct solution that fits,
//! the residual (the test of the ellipsoid assumption when there are more values than unknowns),
//! and the uncertainty from a pixel error through the Jacobian.
//!
//! # Sweeps ([`sweep`]) and figures ([`run_study`], [`study_plots`])
//! Δ against φ, one curve per A, for each light: paper Figs. 15 and 17. A study file
//! ([`EllipsoidStudy`], `studies/ellipsoid.toml`) gives Figs. 13–17: camera views
//! ([`fig13_views`]), geometry and Δ ([`fig14_geometry`]), top view with the beams
//! ([`fig16_top_view`]), the sweeps.

mod body;
mod drop;
mod figures;
mod inverse;
mod reflect;
mod rig;
mod study;
mod sweep;
mod transmit;

pub use body::{tangent_basis, Ellipsoid};
pub use drop::{ContourBox, EllipsoidDrop, EllipsoidShape, Substrate};
pub use figures::{fig13_views, fig14_geometry, fig16_top_view, light_colour};
pub use inverse::{
    inverse, InverseOptions, InverseResult, InverseSolver, Measurement, Solution, Uncertainty,
};
pub use reflect::{
    check_uniqueness, solve_reflection, Reflection, ReflectionFailure, Uniqueness,
    UniquenessMethod, REFLECTION_TOLERANCE_RAD,
};
pub use rig::{
    Backlight, ContourSummary, EllipsoidRig, EllipsoidSummary, ForwardOptions, ForwardResult,
    GlarePoint, LightSummary, RejectReason, Rejected, RigLight, RigSummary, CONTOUR_POINTS_RANGE,
};
pub use study::{
    grid_text, run_study, run_study_tracked, study_plots, write_study, CurveExtremes,
    EllipsoidStudy, EllipsoidStudyResult, GridSpec, LoadedStudy, ShapeSpec, StudyPlot, ViewsSpec,
    PAPER_ASPECTS, PAPER_ROTATIONS_DEG,
};
pub use sweep::{
    sweep, sweep_figures, sweep_tracked, write_sweep_data, write_sweep_plot, SweepCurve,
    SweepEstimate, SweepLight, SweepResult, CHECKED_FORWARD_S, MAX_SWEEP_POINTS,
    SWEEP_POINT_BASE_S, SWEEP_POINT_LIGHT_S,
};
pub use transmit::{refract, solve_transmission, transmission_cross_section, Transmission};

use crate::geometry::Side;
use crate::scene::Scene;

/// A result with the wall time of the call that produced it (`elapsed_s` beside the result's
/// own keys in JSON).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Timed<T> {
    #[serde(flatten)]
    pub result: T,
    pub elapsed_s: f64,
}

impl<T> Timed<T> {
    /// Runs `compute`, timing it.
    pub fn run(compute: impl FnOnce() -> crate::error::Result<T>) -> crate::error::Result<Self> {
        let start = std::time::Instant::now();
        let result = compute()?;
        Ok(Timed {
            result,
            elapsed_s: start.elapsed().as_secs_f64(),
        })
    }
}

/// The rig of the paper's section 4.2 (its renderings, Figs. 13–17): the paper's 2 mm water drop
/// and camera, red light on the right and green on the left, both at azimuth θ = 95° and
/// elevation Φ = 45°, the blue backlight behind; a free (untruncated) ellipsoid as in Appendix A
/// (the paper's rig scene is sessile, γ = 80°: set `droplet.contact_angle_deg` for that).
pub fn paper_encoding_scene() -> Scene {
    let mut scene = Scene::paper_rig();
    scene.droplet.contact_angle_deg = None;
    scene.droplet.receding_contact_angle_deg = None;
    scene.name = "paper section 4.2: 2 mm water drop, red right and green left at θ = 95°, \
                  Φ = 45°, blue backlight"
        .into();
    for light in &mut scene.lights {
        light.azimuth_deg = 95.0;
        light.elevation_deg = 45.0;
        light.side = if light.name == "green" {
            Side::Left
        } else {
            Side::Right
        };
    }
    scene
}
