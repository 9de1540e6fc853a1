//! `glare`: optical design and scattering theory for colour-coded glare points.
//!
//! The physics follows `shared/seed/color-coded-glare-points.txt` ("the paper"); equation numbers
//! in comments (`// paper Eq. 2`) are that paper's. Conventions (angles, w, m, time dependence)
//! live in [`units`] and are shared by every module; the rig's 3D frame (camera on +x, z up,
//! lights at azimuth θ, elevation Φ and side, image plane (u, v) = (y, z), scattering angle
//! cos Θ = cos θ cos Φ, the sessile cap n_z ≥ cos γ, the pinhole camera) lives in [`geometry`].
//!
//! Data flows one way: scene → plan → compute → results → report/plot. No physics module reads
//! files, prints, or knows about the command line.

pub mod error;
pub mod units;

pub mod airy;
pub mod debye;
pub mod geometry;
pub mod glare;
pub mod go;
pub mod medium;
pub mod mie;
pub mod plot;
pub mod report;
pub mod scene;
pub mod spectrum;
pub mod study;

pub use error::{GlareError, Result};
