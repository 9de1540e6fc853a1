//! One validator per quantity, shared by the CLI, scene, study and sweep files, so a limit is
//! written once and every error names the field, the value and what is allowed.
//!
//! These are the domains of the inputs as quantities; a model may be narrower (IAPWS water
//! covers 0–100 °C) and then says so itself when it is built.

use crate::error::{require_in_range, GlareError, Result};

/// Temperatures a scene may ask for, °C (the media models check their own, narrower ranges).
pub const TEMPERATURE_C: (f64, f64) = (-50.0, 500.0);
/// Droplet diameters, mm (1 nm … 1 m).
pub const DIAMETER_MM: (f64, f64) = (1e-6, 1e3);
/// Vacuum wavelengths, nm (10 nm … 1 mm).
pub const WAVELENGTH_NM: (f64, f64) = (10.0, 1e6);
/// Points of one grid (angles, w, wavelengths) built from start:stop:step.
pub const MAX_GRID_POINTS: usize = 10_000_000;

/// Temperature of droplet and surrounding, °C.
pub fn temperature_c(field: &str, v: f64) -> Result<f64> {
    require_in_range(field, v, TEMPERATURE_C.0, TEMPERATURE_C.1)
}

/// Droplet diameter, mm.
pub fn diameter_mm(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= DIAMETER_MM.0 && v <= DIAMETER_MM.1 {
        Ok(v)
    } else {
        Err(GlareError::invalid(
            field,
            v,
            format!("a diameter in [{:e}, {}] mm", DIAMETER_MM.0, DIAMETER_MM.1),
        ))
    }
}

/// Vacuum wavelength, nm.
pub fn wavelength_nm(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= WAVELENGTH_NM.0 && v <= WAVELENGTH_NM.1 {
        Ok(v)
    } else {
        Err(GlareError::invalid(
            field,
            v,
            format!(
                "a vacuum wavelength in [{}, {:e}] nm",
                WAVELENGTH_NM.0, WAVELENGTH_NM.1
            ),
        ))
    }
}

/// Spectral width (FWHM) of an LED, nm.
pub fn fwhm_nm(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 && v <= 1000.0 {
        Ok(v)
    } else {
        Err(GlareError::invalid(field, v, "a width in (0, 1000] nm"))
    }
}

/// Half-aperture angle b/l of the lens seen from the drop, degrees.
pub fn half_aperture_deg(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 && v < 90.0 {
        Ok(v)
    } else {
        Err(GlareError::invalid(field, v, "an angle in (0, 90) degrees"))
    }
}

/// A scattering angle or the paper's azimuth θ, degrees.
pub fn azimuth_deg(field: &str, v: f64) -> Result<f64> {
    require_in_range(field, v, 0.0, 180.0)
}

/// Elevation Φ of a light above the horizontal plane, degrees.
pub fn elevation_deg(field: &str, v: f64) -> Result<f64> {
    require_in_range(field, v, -90.0, 90.0)
}

/// Contact angle of a sessile drop (γ or γ_r), degrees in the open interval (0, 180): at 0° the
/// cap is a flat film, at 180° a sphere touching the substrate at one point (omit the contact
/// angle for a free sphere).
pub fn contact_angle_deg(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 && v < 180.0 {
        Ok(v)
    } else {
        Err(GlareError::invalid(
            field,
            v,
            "an angle in (0, 180) degrees (omit it for a free sphere)",
        ))
    }
}

/// The side σ of a light: +1 right of the camera axis, −1 left.
pub fn side(field: &str, v: i32) -> Result<i32> {
    if v == 1 || v == -1 {
        Ok(v)
    } else {
        Err(GlareError::invalid(field, v, "+1 (right) or -1 (left)"))
    }
}

/// Highest Debye order of the geometrical-optics enumeration.
pub fn go_pmax(field: &str, p: usize) -> Result<u32> {
    let limit = crate::go::PMAX_LIMIT as usize;
    if p <= limit {
        Ok(p as u32)
    } else {
        Err(GlareError::invalid(field, p, format!("0..={limit}")))
    }
}

/// Debye orders imaged one by one (each costs a quadrature).
pub fn image_orders(field: &str, orders: &[usize], allow_empty: bool) -> Result<()> {
    let limit = crate::study::MAX_STUDY_ORDER;
    if orders.is_empty() && !allow_empty {
        return Err(GlareError::invalid(
            field,
            "[]",
            "at least one Debye order, e.g. [0, 1, 2, 3]",
        ));
    }
    if let Some(p) = orders.iter().find(|&&p| p > limit) {
        return Err(GlareError::invalid(
            field,
            p,
            format!("Debye orders 0 ≤ p ≤ {limit}"),
        ));
    }
    Ok(())
}

/// A relative intensity from which a glare point or order counts as visible.
pub fn visibility_threshold(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 && v <= 1.0 {
        Ok(v)
    } else {
        Err(GlareError::invalid(
            field,
            v,
            "a relative intensity in (0, 1]",
        ))
    }
}

/// A range of scattering angles `START:STOP[:STEP]` in degrees (each in 0…180; `default_step`
/// when STEP is left out), as (start, stop, step, grid) with at most `max_points` angles.
pub fn angle_range(
    field: &str,
    text: &str,
    default_step: f64,
    max_points: usize,
) -> Result<(f64, f64, f64, Vec<f64>)> {
    let bad = || {
        GlareError::invalid(
            field,
            text,
            "START:STOP[:STEP] in degrees, e.g. 80:160:0.25",
        )
    };
    let nums: Vec<f64> = text
        .split(':')
        .map(|s| s.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<std::result::Result<_, _>>()?;
    let (start, stop, step) = match nums[..] {
        [a, b] => (a, b, default_step),
        [a, b, c] => (a, b, c),
        _ => return Err(bad()),
    };
    let values = angle_grid(field, start, stop, step, max_points)?;
    Ok((start, stop, step, values))
}

/// start, start + step, … up to stop (stop included when within 1e-9 of a grid point), at most
/// `max_points` values. Errors name the part: `{field} start`, `{field} stop`, `{field} step`.
pub fn grid(field: &str, start: f64, stop: f64, step: f64, max_points: usize) -> Result<Vec<f64>> {
    crate::error::require_finite(&format!("{field} start"), start)?;
    crate::error::require_finite(&format!("{field} stop"), stop)?;
    if !(step.is_finite() && step > 0.0) {
        return Err(GlareError::invalid(
            format!("{field} step"),
            step,
            "a finite step > 0",
        ));
    }
    if stop < start {
        return Err(GlareError::invalid(
            format!("{field} stop"),
            stop,
            format!(">= start {start}"),
        ));
    }
    let span = (stop - start) / step;
    if !span.is_finite() || span >= max_points as f64 {
        return Err(GlareError::invalid(
            field,
            format!("{start}:{stop}:{step}"),
            format!("at most {max_points} points"),
        ));
    }
    let count = (span + 1e-9).floor() as usize + 1;
    if count > max_points {
        return Err(GlareError::invalid(
            field,
            count,
            format!("at most {max_points} points"),
        ));
    }
    Ok((0..count).map(|i| start + i as f64 * step).collect())
}

/// A grid of azimuths / scattering angles in degrees: [`grid`] with start and stop each
/// checked by [`azimuth_deg`].
pub fn angle_grid(
    field: &str,
    start: f64,
    stop: f64,
    step: f64,
    max_points: usize,
) -> Result<Vec<f64>> {
    azimuth_deg(&format!("{field} start"), start)?;
    azimuth_deg(&format!("{field} stop"), stop)?;
    grid(field, start, stop, step, max_points)
}

/// Image coordinates w (paper Eq. 3): finite grids, the droplet spans −1…1.
pub fn w_grid(field: &str, start: f64, stop: f64, step: f64) -> Result<Vec<f64>> {
    grid(field, start, stop, step, MAX_GRID_POINTS)
}

/// Points of the scene's order map (`study.map_theta_deg`): 0…180° at 0.001°.
pub const MAX_MAP_POINTS: usize = 180_001;

/// Quadrature or spectral tolerance relative to a peak.
pub fn relative_tolerance(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 && v < 1.0 {
        Ok(v)
    } else {
        Err(GlareError::invalid(field, v, "a number in (0, 1)"))
    }
}

/// A relative floor below which image maxima are ignored.
pub fn peak_floor(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && (0.0..1.0).contains(&v) {
        Ok(v)
    } else {
        Err(GlareError::invalid(field, v, "a number in [0, 1)"))
    }
}

/// The distance in w within which only the highest maximum is kept.
pub fn peak_separation(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(GlareError::invalid(field, v, "a distance in w ≥ 0"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_name_the_field_and_the_range() {
        let e = temperature_c("study.temperature_c", 600.0).unwrap_err();
        assert!(e.to_string().contains("study.temperature_c") && e.to_string().contains("500"));
        assert!(temperature_c("t", 450.0).is_ok());
        assert!(half_aperture_deg("a", 90.0).is_err());
        assert!(half_aperture_deg("a", f64::NAN).is_err());
        assert!(diameter_mm("d", 0.0).is_err());
        assert!(wavelength_nm("l", 5.0).is_err());
        assert!(
            contact_angle_deg("g", 0.0).is_err()
                && contact_angle_deg("g", 180.0).is_err()
                && contact_angle_deg("g", 179.9).is_ok()
        );
        assert!(side("s", 0).is_err());
        assert!(go_pmax("p", 201).is_err());
        assert!(image_orders("o", &[51], true).is_err());
        assert!(image_orders("o", &[], false).is_err());
    }

    #[test]
    fn grids_include_the_stop_and_refuse_huge_counts() {
        assert_eq!(grid("g", 95.0, 145.0, 10.0, 100).unwrap().len(), 6);
        assert_eq!(grid("g", 0.0, 1.0, 0.3, 100).unwrap().len(), 4);
        assert!(grid("g", 0.0, 1.0, 1e-300, 100).is_err());
        assert!(grid("g", 1.0, 0.0, 0.1, 100).is_err());
        assert!(grid("g", 0.0, f64::INFINITY, 1.0, 100).is_err());
    }
}
