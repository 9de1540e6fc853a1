//! The ray path of a GO glare point on the sphere, carried from the 2D cross-section into the
//! scattering plane, and its status on a sessile cap.
//!
//! In the scattering plane take in-plane coordinates `(a, b)`: `a` along the direction to the
//! camera `c`, `b` across it toward the light ([`ScatteringPlane::point`]). The light propagates
//! along `(cos Θ, −sin Θ)`. A ray of order p that enters at grazing angle τ and refracts to τ'
//! meets the unit circle at the polar angles (entry j = 0, internal reflections j = 1 … p − 1,
//! exit j = p)
//!
//! `α_j = q (π/2 + τ − 2jτ') − Θ`.
//!
//! Why: in the frame where the light travels along +X with impact parameter cos τ > 0, the
//! entry point sits at polar angle π/2 + τ, each chord of grazing angle τ' subtends the central
//! angle 2τ' (tangent–chord angle), travelled clockwise, and the ray leaves along the deviation
//! θ' = 2(τ − pτ') (paper Eq. 2). A rotation by −Θ (q = +1, θ' = 2πk + Θ) or a mirror then
//! that rotation (q = −1, θ' = 2πk − Θ) takes +X onto the light's propagation and θ' onto `c`.
//! The exit point so found is `(√(1 − w²), w)` with `w = q cos τ` (paper Eq. 3), the camera-facing
//! point [`ScatteringPlane::exit_point`] gives; a test checks the whole path against an
//! independent 3D ray trace (vector Snell's law on the sphere).

use super::DropStatus;
use crate::geometry::{LightPosition, ScatteringPlane, SphericalCap, Vec3};
use std::f64::consts::FRAC_PI_2;

/// Entry, internal-reflection and exit points (rig frame, drop radii) of a ray of order `p` on
/// side `q` with grazing angles τ, τ' (radians) at scattering angle Θ (radians). For p = 0 the
/// single reflection point.
pub(super) fn ray_path(
    plane: &ScatteringPlane,
    scattering_angle_rad: f64,
    p: u32,
    q: i32,
    tau: f64,
    tau_prime: f64,
) -> Vec<Vec3> {
    let q = f64::from(q);
    (0..=p)
        .map(|j| {
            let alpha =
                q * (FRAC_PI_2 + tau - 2.0 * f64::from(j) * tau_prime) - scattering_angle_rad;
            plane.point(alpha.cos(), alpha.sin())
        })
        .collect()
}

/// Where the path lies relative to the cap (PHYSICS, "Rig geometry"). `None` = a free sphere.
pub(super) fn drop_status(
    path: &[Vec3],
    cap: Option<&SphericalCap>,
    light: &LightPosition,
) -> DropStatus {
    let Some(cap) = cap else {
        return DropStatus::OnDrop;
    };
    // A light below the substrate plane reaches the drop only through the (opaque) substrate.
    if light.elevation_deg < 0.0 {
        return DropStatus::Substrate;
    }
    match path.split_first() {
        None => DropStatus::OffCap,
        Some((entry, _)) if !cap.contains(entry) => DropStatus::OffCap,
        // z is linear along a chord, so a chord reaches the substrate plane iff its far end lies
        // below it: the ray meets the substrate there instead of the drop's surface.
        Some((_, rest)) if rest.iter().any(|x| !cap.contains(x)) => DropStatus::Substrate,
        Some(_) => DropStatus::OnDrop,
    }
}
