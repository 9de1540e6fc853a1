//! Airy theory near the rainbow of any order p ≥ 2 (van de Hulst 1957 §13.2; Wang & van de
//! Hulst 1991, Appl. Opt. 30, 106; Nussenzveig 1969, 1992 for where it fails), the Airy function
//! itself, and the GO rays of one order as complex amplitudes.
//!
//! - [`airy_ai`], [`ai_zero`], [`ai_prime_zero`]: Ai, Ai' (from puruspe's K_{1/3}, K_{2/3},
//!   J_{1/3}, Y_{1/3}, J_{2/3}, Y_{2/3} for 0.25 ≤ |x| ≤ 12, Maclaurin series below, asymptotic
//!   expansions above; ≤ 5e-14 of the local envelope against mpmath) and their zeros.
//! - [`AiryRainbow`]: S1, S2 of the Debye term p near its rainbow, with the Debye term's phase
//!   (rainbow.rs has the derivation), its maxima (primary bow and supernumeraries at the zeros of
//!   Ai'), the Airy shift ∝ x^{−2/3}, a corrected form to relative order x^{−2/3}, and an
//!   error estimate per polarization ([`AiryRainbow::error_estimate`], error.rs). The order's
//!   other GO rays at θ (other q, k; e.g. p = 4 of water near its bow) are added coherently.
//! - [`ray_amplitudes`], [`ray_sum`]: the GO rays of order p with the same phase origin; far on
//!   the lit side Airy joins them, and |S|² of each ray is the `go` module's x² ε² D.
//! - [`compare_with_debye`]: the measurement of Airy against the Debye term (validation.rs).
//!
//! **Measured accuracy** (m = 1.3317, |I_airy − I_debye| relative to the Debye term's primary
//! maximum; z is the Airy variable, the primary maximum at z = −1.02, the first minimum at
//! z = −2.34; bow width (a'_1 − a_1)/K = 0.277° at x = 1e4 for p = 2):
//!
//! | p, pol | x = 1e3 | 1e4 | 1e5 | |
//! |---|---|---|---|---|
//! | 2 ⊥, peak | 4.0e-2 | 8.3e-3 | 1.8e-3 | ∝ x^{−2/3} |
//! | 2 ⊥, \|z\| ≤ 2 / ≤ 8 | 5.2e-2 / 0.26 | 1.1e-2 / 5.4e-2 | 2.3e-3 / 1.2e-2 | |
//! | 2 ∥, \|z\| ≤ 2 / ≤ 8 | 0.79 / 1.5 | 0.35 / 0.79 | 7.7e-2 / 0.18 | Brewster: minima fill in |
//! | 3 ⊥, peak | 0.11 | 2.5e-2 | 5.3e-3 | |
//! | 3 ∥, \|z\| ≤ 2 | 0.57 | 0.18 | 4.3e-2 | |
//!
//! The primary maximum's position is within 0.004 (p = 2) and 0.023 (p = 3, ∥) of a bow width
//! of the Debye term's at x = 1e4; the Debye peak's offset from the GO rainbow follows
//! x^{−2/3} (+0.6208° at x = 2000, +0.2135° at 1e4, +0.0732° at 5e4 for p = 2 ⊥; Airy 0.6261°,
//! 0.2141°, 0.0732°). Airy's error grows away from the bow (the cubic phase misses the
//! quartic term, ∝ x Δθ²) and is poor for ∥ near the Brewster-angle rainbow (water p = 2: the
//! internal reflection at τ'_r ≈ 49.7° is near Brewster's 53.1°, r'∥ ≈ 0, so the amplitude's
//! slope, which Airy leaves out, dominates). The corrected form cuts the error within |z| ≤ 2
//! to 1.7e-4 (⊥) and 1.1e-2 (∥) at x = 1e4. The error estimate bounds the measured error in
//! every window |z| ≤ 1, 2, 4, 8, 16 for p = 2, 3, 4, m = 1.1, 1.3317, 1.5, x = 1e3…1e5, by a
//! factor 1.2–3.
//!
//! **Where there is no rainbow**: p < 2, m ≥ p, and every bubble (m < 1: θ'(τ) is monotonic,
//! dθ'/dτ < 2 − 2p; its caustic-like feature is critical-angle scattering, Marston 1979) get a
//! clear error, as does a bow so close to 0° or 180° that the Legendre asymptotics fail.

mod bows;
mod error;
mod function;
mod rainbow;
mod rays;
mod validation;

pub use bows::{airy_bows, AiryBow, AiryBows, AIRY_MODEL, DEFAULT_SUPERNUMERARIES};
pub use error::{AiryErrorEstimate, SAFETY};
pub use function::{ai0, ai_prime_zero, ai_zero, airy_ai, MAX_ZERO_INDEX, X_BESSEL, X_SERIES};
pub use rainbow::{AiryAmplitude, AiryMaximum, AiryRainbow, Polarization, X_MAX, X_MIN};
pub use rays::{ray_amplitudes, ray_sum, RayAmplitude};
pub use validation::{compare_with_debye, DebyeComparison, PolarizationErrors, Z_WINDOWS};
