//! The conventions of PHYSICS.md, written once.
//!
//! - Angles at the public API are degrees; inside the physics, radians.
//! - Wavelengths at the API are nm (vacuum unless a function says otherwise); lengths inside are SI.
//! - Size parameter `x = 2π a / λ_medium`, with `λ_medium = λ_vacuum / n_surrounding`.
//! - Relative index `m = n + i k`, `k ≥ 0` absorbing; time dependence `e^{-iωt}` (Bohren & Huffman).
//! - Scattering angle θ: 0 = forward. Image coordinate `w = α l / a` (paper Eq. 3); the p = 0
//!   glare point of a light at θ lies at `w = +cos(θ/2)`.

use crate::error::{require_in_range, require_positive, Result};
use std::f64::consts::PI;

/// Degrees → radians.
#[inline]
pub fn deg_to_rad(deg: f64) -> f64 {
    deg * PI / 180.0
}

/// μ = cos θ for θ in degrees, reduced to |argument| ≤ 45° first (90 − θ and 180 − θ are exact in
/// floating point there), so the rounding of θ·π/180 moves the angle by at most ε·45°. The Mie
/// and Debye amplitudes both form μ here, so Σ Debye components = Mie S to rounding.
#[inline]
pub fn cosine_deg(theta_deg: f64) -> f64 {
    if theta_deg <= 45.0 {
        deg_to_rad(theta_deg).cos()
    } else if theta_deg <= 135.0 {
        deg_to_rad(90.0 - theta_deg).sin()
    } else {
        -deg_to_rad(180.0 - theta_deg).cos()
    }
}

/// Radians → degrees.
#[inline]
pub fn rad_to_deg(rad: f64) -> f64 {
    rad * 180.0 / PI
}

/// Size parameter x = 2π a n_surrounding / λ_vacuum, with the radius from a diameter in mm and
/// the vacuum wavelength in nm.
pub fn size_parameter(
    diameter_mm: f64,
    wavelength_vacuum_nm: f64,
    n_surrounding: f64,
) -> Result<f64> {
    require_positive("diameter_mm", diameter_mm)?;
    require_positive("wavelength_nm", wavelength_vacuum_nm)?;
    require_positive("n_surrounding", n_surrounding)?;
    let radius_m = 0.5 * diameter_mm * 1e-3;
    let lambda_medium_m = wavelength_vacuum_nm * 1e-9 / n_surrounding;
    Ok(2.0 * PI * radius_m / lambda_medium_m)
}

/// Checks a scattering angle in degrees (0…180 inclusive) and returns it in radians.
pub fn scattering_angle_rad(field: &str, theta_deg: f64) -> Result<f64> {
    require_in_range(field, theta_deg, 0.0, 180.0).map(deg_to_rad)
}

/// Position of the p = 0 glare point of a light at scattering angle θ (paper Eq. 3 with τ = θ/2
/// … the reflected ray's grazing angle): w = cos(θ/2).
pub fn w_reflection(theta_rad: f64) -> f64 {
    (0.5 * theta_rad).cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_parameter_of_the_paper_drop() {
        // 2 mm drop, 632 nm in air with n_air = 1.00027: x = π·2e-3·1.00027/632e-9 ≈ 9944
        let x = size_parameter(2.0, 632.0, 1.00027).unwrap();
        assert!((x - 9944.0).abs() < 1.0, "x = {x}");
        assert!(size_parameter(-1.0, 632.0, 1.0).is_err());
        assert!(size_parameter(2.0, 0.0, 1.0).is_err());
    }

    #[test]
    fn angle_checks() {
        assert!(scattering_angle_rad("theta", 181.0).is_err());
        assert!(scattering_angle_rad("theta", -0.1).is_err());
        assert!((scattering_angle_rad("theta", 180.0).unwrap() - PI).abs() < 1e-15);
    }
}
