//! Optics of the three-dimensional rig: the GO glare points of a light at azimuth θ, elevation Φ
//! and side, placed on the camera's image plane and checked against a sessile cap; where to put
//! the lights in (θ, Φ); how the glare points move inside the rig's alignment tolerance.
//!
//! Builds on [`crate::go`] (the 2D cross-section: every glare point (p, q, k, w) at a scattering
//! angle Θ) and [`crate::geometry`] (the frame, lights, scattering plane, cap and camera; its module
//! doc states the conventions). Nothing here reads files or prints.
//!
//! - **Image plane.** A glare point of GO position `w` at `Θ` (`cos Θ = cos θ cos Φ`) is seen at
//!   `(u, v) = w·ê`, `ê` the unit trace of the scattering plane pointing to the light's side.
//!   At Φ = 0, `ê = (σ, 0)` and `Θ = θ`: the numbers of the horizontal rig, unchanged.
//! - **Ray path.** The entry point, the p − 1 internal reflection points and the exit point lie on
//!   the great circle of the scattering plane, at the polar angles `α_j = q(π/2 + τ − 2jτ') − Θ`
//!   (see `path.rs`); they are reported in the rig frame.
//! - **Sessile drop.** On a cap of contact angle γ (`n_z ≥ cos γ`) a glare point is
//!   [`DropStatus::OnDrop`] when its entry, every internal reflection and its exit point are on the
//!   cap; [`DropStatus::OffCap`] when the reflection (p = 0) or entry point is below the contact
//!   line (there is no drop surface there); [`DropStatus::Substrate`] when a chord inside reaches
//!   the substrate plane (the light meets the substrate, paper section 4.1), or the light stands
//!   below the substrate plane (Φ < 0). A point is `visible` only when GO calls it bright enough
//!   *and* it is on the drop; `go_visible` keeps the free-sphere answer.
//! - **Placement** ([`recommend`]): for each lateral light, the optimal scattering angle Θ_opt of
//!   its colour, the lowest elevation that keeps its p = 0 point on the drop down to the receding
//!   contact angle γ_r (`sin Φ ≥ 2 sin(Θ/2) cos γ_r`, from the p = 0 normal that bisects light
//!   and camera), the elevation that still does so everywhere in the ±tolerance box, the azimuth
//!   that keeps Θ_opt there (`cos θ = cos Θ_opt / cos Φ`), the separation of the two lateral p = 0
//!   points, and the sensitivity of every visible order inside the box.

mod path;
mod placement;
mod sensitivity;

pub mod figures;
pub mod report;

pub use placement::{
    elevation_min_deg, recommend, recommend_with, AlignmentBox, AppearingOrder, CurrentPosition,
    ElevationSample, LightPlacement, PlacementOptions, RecommendReport, Recommendation,
};
pub use sensitivity::{alignment_sensitivity, OrderSensitivity};

use crate::error::Result;
use crate::geometry::{LightPosition, ScatteringPlane, Side, SphericalCap};
use crate::go::{self, GlarePoint, GoOptions};
use crate::units::deg_to_rad;
use serde::{Deserialize, Serialize};

/// Where a glare point's ray lies relative to a sessile drop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DropStatus {
    /// Every surface point of the ray lies on the drop (always, on a free sphere).
    OnDrop,
    /// The reflection point (p = 0) or the entry point lies below the contact line: the sphere
    /// is not there, so neither is the glare point.
    OffCap,
    /// The light meets the substrate: a chord inside the drop reaches the substrate plane, or the
    /// light stands below it (Φ < 0).
    Substrate,
}

impl DropStatus {
    /// `on_drop`, `off_cap` or `substrate`.
    pub fn as_str(self) -> &'static str {
        match self {
            DropStatus::OnDrop => "on_drop",
            DropStatus::OffCap => "off_cap",
            DropStatus::Substrate => "substrate",
        }
    }
}

/// One GO glare point of a light of the 3D rig.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigGlarePoint {
    /// The 2D GO answer at the light's scattering angle (p, q, k, w, τ, τ', intensities). Its
    /// `visible` is GO's visibility *and* being on the drop.
    #[serde(flatten)]
    pub go: GlarePoint,
    /// GO's own visibility (relative intensity ≥ threshold, or divergent), as on a free sphere.
    pub go_visible: bool,
    /// Image-plane position `(u, v) = w·ê`, drop radii (u right, v up, as the camera sees it).
    pub uv: [f64; 2],
    /// On the drop, off the cap, or lost to the substrate.
    pub status: DropStatus,
    /// Entry, internal-reflection and exit points in the rig frame (drop radii; the p = 0 point
    /// is its reflection point, equal to its outward normal).
    pub path: Vec<[f64; 3]>,
}

/// Every GO glare point of one light, placed in 3D.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigGlarePoints {
    pub light: LightPosition,
    /// Θ of the light, `cos Θ = cos θ cos Φ`, degrees.
    pub scattering_angle_deg: f64,
    /// Unit trace `ê` of the scattering plane in the image plane, toward the light's side.
    pub trace: [f64; 2],
    pub m_relative: f64,
    /// The cap's contact angle γ, `None` for a free sphere.
    pub contact_angle_deg: Option<f64>,
    pub glare_points: Vec<RigGlarePoint>,
}

impl RigGlarePoints {
    /// The p = 0 (external reflection) point, if GO found one.
    pub fn reflection(&self) -> Option<&RigGlarePoint> {
        self.glare_points.iter().find(|g| g.go.p == 0)
    }

    /// Orders with at least one visible (bright enough and on-drop) point, ascending.
    pub fn visible_orders(&self) -> Vec<u32> {
        let mut orders: Vec<u32> = self
            .glare_points
            .iter()
            .filter(|g| g.go.visible)
            .map(|g| g.go.p)
            .collect();
        orders.sort_unstable();
        orders.dedup();
        orders
    }
}

/// The scattering plane of a light. On the camera axis (Θ = 0° or 180°, only possible at Φ = 0)
/// the glare points are rings; the plane is then taken as the horizontal one, the limit of the
/// light's own plane (every light at Φ = 0 shares it), so `uv` is the ring's point on the
/// light's side.
pub fn scattering_plane(light: &LightPosition) -> Result<ScatteringPlane> {
    light.validate("light")?;
    match light.scattering_plane() {
        Ok(plane) => Ok(plane),
        Err(_) => LightPosition::new(90.0, 0.0, light.side)?.scattering_plane(),
    }
}

/// Every GO glare point of orders 0..=pmax of a light at `light` on a drop of relative index
/// `m`, with its image-plane position, ray path and status on the cap (`None`: a free sphere).
pub fn glare_points(
    m: f64,
    light: &LightPosition,
    cap: Option<&SphericalCap>,
    options: &GoOptions,
) -> Result<RigGlarePoints> {
    let plane = scattering_plane(light)?;
    let theta_s = light.scattering_angle_deg();
    let points = go::glare_points(m, theta_s, options)?;
    Ok(place(m, light, &plane, cap, points))
}

/// Places GO points computed at the light's scattering angle (shared by the sweeps here).
fn place(
    m: f64,
    light: &LightPosition,
    plane: &ScatteringPlane,
    cap: Option<&SphericalCap>,
    points: Vec<GlarePoint>,
) -> RigGlarePoints {
    let theta_s_rad = light.scattering_angle_rad();
    let glare_points = points
        .into_iter()
        .map(|mut g| {
            let tau = deg_to_rad(g.tau_deg);
            let tau_prime = g.tau_prime_deg.map(deg_to_rad).unwrap_or(0.0);
            let path = path::ray_path(plane, theta_s_rad, g.p, g.q, tau, tau_prime);
            let status = path::drop_status(&path, cap, light);
            let go_visible = g.visible;
            g.visible = go_visible && status == DropStatus::OnDrop;
            RigGlarePoint {
                uv: plane.image_position(g.w),
                go: g,
                go_visible,
                status,
                path: path.iter().map(|x| [x.x, x.y, x.z]).collect(),
            }
        })
        .collect();
    RigGlarePoints {
        light: *light,
        scattering_angle_deg: light.scattering_angle_deg(),
        trace: plane.trace(),
        m_relative: m,
        contact_angle_deg: cap.map(SphericalCap::contact_angle_deg),
        glare_points,
    }
}

/// A light position from its parts, with errors that name `prefix.azimuth_deg` etc.
pub fn light_position(
    prefix: &str,
    azimuth_deg: f64,
    elevation_deg: f64,
    side: Side,
) -> Result<LightPosition> {
    let light = LightPosition {
        azimuth_deg,
        elevation_deg,
        side,
    };
    light.validate(prefix)?;
    Ok(light)
}
