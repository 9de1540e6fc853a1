//! The paper's rig in numbers: the defaults of the single-light commands (`glare orders --wave`,
//! `glare convergence …`) and of [`super::Scene::paper_rig`], so each value is written once.

/// Droplet diameter of the paper's experiments (section 2.2), mm.
pub const DIAMETER_MM: f64 = 2.0;
/// Half-aperture angle b/l of the paper's lens (section 2.2), degrees.
pub const HALF_APERTURE_DEG: f64 = 3.6;
/// Azimuth θ of the lateral lights in the experiments (sections 3.3, 4.2), degrees.
pub const AZIMUTH_DEG: f64 = 95.0;
/// Elevation Φ of the lateral lights (sections 3.3, 4.2), degrees.
pub const ELEVATION_DEG: f64 = 45.0;
/// Peak and FWHM of the red LED (section 2.2), nm.
pub const RED_PEAK_NM: f64 = 632.0;
pub const RED_FWHM_NM: f64 = 17.0;
/// Peak and FWHM of the green LED, nm.
pub const GREEN_PEAK_NM: f64 = 521.0;
pub const GREEN_FWHM_NM: f64 = 32.0;
/// Peak and FWHM of the blue backlight, nm.
pub const BLUE_PEAK_NM: f64 = 455.0;
pub const BLUE_FWHM_NM: f64 = 20.0;
/// Temperature of the paper's water and air, °C.
pub const TEMPERATURE_C: f64 = 20.0;
/// Relative index of water in air at the red peak (IAPWS water, Ciddor air, 20 °C; `glare index
/// --wavelength 632` gives 1.33177), rounded as the paper's m = 1.3317.
pub const WATER_IN_AIR_RED: f64 = 1.3317;
