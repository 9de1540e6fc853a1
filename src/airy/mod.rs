//! Airy theory near the rainbow of any order p ≥ 2 (van de Hulst 1957 §13.2; Wang & van de
//! Hulst 1991, Appl. Opt. 30, 106), with the Airy function itself and the GO rays it joins.
//!
//! - [`airy_ai`], [`ai_zero`], [`ai_prime_zero`]: Ai, Ai' and their zeros (function.rs).
//! - [`AiryRainbow`]: S1, S2 of the Debye term p near its rainbow, same phase origin as
//!   `debye::amplitudes` (rainbow.rs), maxima and supernumeraries, Airy shift.
//! - [`ray_amplitudes`], [`ray_sum`]: the GO rays of order p as complex amplitudes (rays.rs).

mod error;
mod function;
mod rainbow;
mod rays;
mod validation;

pub use error::AiryErrorEstimate;
pub use function::{ai0, ai_prime_zero, ai_zero, airy_ai, MAX_ZERO_INDEX, X_BESSEL, X_SERIES};
pub use rainbow::{AiryAmplitude, AiryMaximum, AiryRainbow, Polarization, X_MAX, X_MIN};
pub use rays::{ray_amplitudes, ray_sum, RayAmplitude};
pub use validation::{compare_with_debye, DebyeComparison, PolarizationErrors, Z_WINDOWS};
