//! Scenes: the rig a job computes for — droplet, surrounding medium, lateral lights, backlight,
//! camera — read from TOML or taken from the built-in default (the paper's rig, section 2.2).
//!
//! A scene says what it wants; validation happens here, once, with errors that name the field
//! (the limits of each quantity live in [`limits`], shared with study and sweep files and the
//! CLI). [`Media`] resolves the index models of a scene once for every temperature it needs.

pub mod limits;
mod media;

pub use media::{check_model_name, Media};

use crate::error::{GlareError, Result};
use serde::{Deserialize, Serialize};

/// The particle: a drop (or a bubble, with `medium = "air"` and a liquid surrounding).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Droplet {
    /// Diameter in mm.
    pub diameter_mm: f64,
    /// Refractive-index model name (see `glare index --list`).
    pub medium: String,
}

/// A light source. `azimuth_deg` is the paper's azimuth: the scattering angle between the light's
/// direction and the camera's line of sight (θ > 90°: back-scatter). `elevation_deg` is Φ.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Light {
    pub name: String,
    /// Peak (vacuum) wavelength of the LED, nm.
    pub peak_nm: f64,
    /// Full width at half maximum of the LED spectrum, nm (used by spectral studies).
    #[serde(default = "default_fwhm")]
    pub fwhm_nm: f64,
    #[serde(default)]
    pub azimuth_deg: f64,
    #[serde(default)]
    pub elevation_deg: f64,
}

fn default_fwhm() -> f64 {
    20.0
}

/// The camera lens as seen from the droplet.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    /// Half-aperture angle b/l of the lens seen from the droplet, degrees.
    pub half_aperture_deg: f64,
}

/// What the report sweeps.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StudySettings {
    /// Azimuths at which the report lists the glare points of every light (paper Figs. 8–10).
    pub theta_sweep_deg: Vec<f64>,
    /// θ range of the "which orders appear where" map: [start, stop, step].
    pub map_theta_deg: [f64; 3],
    /// Highest Debye order p considered.
    pub pmax: usize,
    /// Relative intensity from which a glare point counts as visible.
    pub visibility_threshold: f64,
}

/// What a scene asks to be computed. GO glare points are cheap and always computed; the
/// wave-optics images (Mie + Debye orders through the lens) and the plots only when asked.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// Glare points per order (GO) in the report.
    #[serde(default = "yes")]
    pub glare_points: bool,
    /// Wave-optics glare-point images (Lorenz–Mie and Debye orders, paper Eq. 4).
    #[serde(default = "yes")]
    pub images: bool,
    /// PNG plots beside the report.
    #[serde(default = "yes")]
    pub plots: bool,
}

fn yes() -> bool {
    true
}

impl Default for Outputs {
    fn default() -> Self {
        Outputs {
            glare_points: true,
            images: true,
            plots: true,
        }
    }
}

/// A whole scene.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub name: String,
    /// Temperature of droplet and surrounding, °C.
    pub temperature_c: f64,
    pub droplet: Droplet,
    /// Refractive-index model of the surrounding medium.
    pub surrounding: String,
    /// The lateral lights that make glare points.
    pub lights: Vec<Light>,
    /// The shadowgraphy backlight (θ = 0 by construction).
    pub backlight: Light,
    pub camera: Camera,
    pub study: StudySettings,
    /// What to compute (default: everything).
    #[serde(default)]
    pub outputs: Outputs,
}

impl Scene {
    /// The paper's rig (section 2.2): a 2 mm water drop in air at 20 °C, red 632 nm and green
    /// 521 nm lateral LEDs, blue 455 nm backlight; lights at the 95° azimuth of the experiments.
    pub fn paper_rig() -> Scene {
        Scene {
            name: "paper rig: 2 mm water drop in air, red/green lateral LEDs, blue backlight"
                .into(),
            temperature_c: 20.0,
            droplet: Droplet {
                diameter_mm: 2.0,
                medium: "water-iapws".into(),
            },
            surrounding: "air".into(),
            lights: vec![
                Light {
                    name: "red".into(),
                    peak_nm: 632.0,
                    fwhm_nm: 17.0,
                    azimuth_deg: 95.0,
                    elevation_deg: 0.0,
                },
                Light {
                    name: "green".into(),
                    peak_nm: 521.0,
                    fwhm_nm: 32.0,
                    azimuth_deg: 95.0,
                    elevation_deg: 0.0,
                },
            ],
            backlight: Light {
                name: "blue".into(),
                peak_nm: 455.0,
                fwhm_nm: 20.0,
                azimuth_deg: 0.0,
                elevation_deg: 0.0,
            },
            camera: Camera {
                half_aperture_deg: 3.6,
            },
            study: StudySettings {
                theta_sweep_deg: vec![95.0, 105.0, 115.0, 125.0, 135.0, 145.0],
                map_theta_deg: [80.0, 160.0, 0.25],
                pmax: 10,
                visibility_threshold: 1e-3,
            },
            outputs: Outputs::default(),
        }
    }

    /// Parses a scene from TOML text and validates it. `origin` names the source in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Scene> {
        let scene: Scene = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].lines().count().max(1))
                .unwrap_or(0);
            GlareError::Parse {
                path: origin.to_string(),
                line,
                message: e.message().to_string(),
            }
        })?;
        scene.validate()?;
        Ok(scene)
    }

    /// The scene as TOML (what `glare run --print-scene` shows).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks every field against its documented domain.
    pub fn validate(&self) -> Result<()> {
        limits::diameter_mm("droplet.diameter_mm", self.droplet.diameter_mm)?;
        limits::temperature_c("temperature_c", self.temperature_c)?;
        check_model_name(&self.droplet.medium, self.temperature_c)?;
        check_model_name(&self.surrounding, self.temperature_c)?;
        if self.lights.is_empty() {
            return Err(GlareError::invalid(
                "lights",
                "[]",
                "at least one lateral light",
            ));
        }
        for (i, light) in self.lights.iter().chain([&self.backlight]).enumerate() {
            let field = |f: &str| {
                if i < self.lights.len() {
                    format!("lights[{i}].{f}")
                } else {
                    format!("backlight.{f}")
                }
            };
            limits::wavelength_nm(&field("peak_nm"), light.peak_nm)?;
            limits::fwhm_nm(&field("fwhm_nm"), light.fwhm_nm)?;
            limits::azimuth_deg(&field("azimuth_deg"), light.azimuth_deg)?;
            limits::elevation_deg(&field("elevation_deg"), light.elevation_deg)?;
        }
        limits::half_aperture_deg("camera.half_aperture_deg", self.camera.half_aperture_deg)?;
        for (i, &t) in self.study.theta_sweep_deg.iter().enumerate() {
            limits::azimuth_deg(&format!("study.theta_sweep_deg[{i}]"), t)?;
        }
        let [start, stop, step] = self.study.map_theta_deg;
        limits::azimuth_deg("study.map_theta_deg[0]", start)?;
        crate::error::require_in_range("study.map_theta_deg[1]", stop, start, 180.0)?;
        crate::error::require_in_range("study.map_theta_deg[2]", step, 1e-3, 180.0)?;
        limits::go_pmax("study.pmax", self.study.pmax)?;
        limits::visibility_threshold(
            "study.visibility_threshold",
            self.study.visibility_threshold,
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_round_trips_through_toml() {
        let scene = Scene::paper_rig();
        scene.validate().unwrap();
        let back = Scene::from_toml(&scene.to_toml(), "default").unwrap();
        assert_eq!(scene, back);
    }

    #[test]
    fn errors_name_the_field() {
        let mut scene = Scene::paper_rig();
        scene.lights[1].azimuth_deg = 200.0;
        let msg = scene.validate().unwrap_err().to_string();
        assert!(
            msg.contains("lights[1].azimuth_deg") && msg.contains("200"),
            "{msg}"
        );
        let text = Scene::paper_rig()
            .to_toml()
            .replace("diameter_mm = 2.0", "diameter_mm = \"x\"");
        let msg = Scene::from_toml(&text, "s.toml").unwrap_err().to_string();
        assert!(msg.contains("s.toml, line"), "{msg}");
        let text = Scene::paper_rig().to_toml() + "\nbogus = 1\n";
        assert!(Scene::from_toml(&text, "s.toml").is_err());
    }
}
