//! `glare`: optical design and scattering theory for colour-coded glare points.
//!
//! The physics follows "Three-dimensional encoding of a gas–liquid interface by means of
//! color-coded glare points" (Experiments in Fluids; "the paper", see `docs/PHYSICS.md`); equation numbers
//! in comments (`// paper Eq. 2`) are that paper's. Conventions (angles, w, m, time dependence)
//! live in [`units`] and are shared by every module; the rig's 3D frame (camera on +x, z up,
//! lights at azimuth θ, elevation Φ and side, image plane (u, v) = (y, z), scattering angle
//! cos Θ = cos θ cos Φ, the sessile cap n_z ≥ cos γ, the pinhole camera) lives in [`geometry`].
//! [`rig`] carries the optics into that frame: every GO glare point of a light at (θ, Φ, side)
//! at its image-plane position (u, v) = w·ê, its ray path on the sphere and its status on a
//! sessile cap (on the drop, off the cap, lost to the substrate); the placement of the lights in
//! (θ, Φ) from the receding contact angle; and the alignment sensitivity inside the ±2° box.
//!
//! Data flows one way: scene → plan → compute → results → report/plot. No physics module reads
//! files, prints, or knows about the command line.

pub mod error;
#[doc(hidden)]
pub mod fuzz_check;
pub mod simd;
pub mod units;

pub mod airy;
pub mod debye;
pub mod ellipsoid;
pub mod geometry;
pub mod glare;
pub mod go;
pub mod hierarchy;
pub mod imaging;
pub mod measure;
pub mod medium;
pub mod mie;
pub mod plot;
pub mod progress;
pub mod render;
pub mod report;
pub mod rig;
pub mod scene;
pub mod spectrum;
pub mod study;

pub use error::{GlareError, Result};
