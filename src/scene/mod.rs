//! Scenes: the rig a job computes for — droplet, surrounding medium, lateral lights, backlight,
//! camera — read from TOML or taken from the built-in default (the paper's rig, section 2.2).
//!
//! A scene says what it wants; validation happens here, once, with errors that name the field
//! (the limits of each quantity live in [`limits`], shared with study and sweep files and the
//! CLI). [`Media`] resolves the index models of a scene once for every temperature it needs.

pub mod input;
pub mod limits;
mod media;
pub mod paper;
pub mod text;

pub use media::{check_model_name, Media};

use crate::error::{GlareError, Result};
use crate::geometry::{LightPosition, PinholeCamera, Side, SphericalCap};
use serde::{Deserialize, Serialize};

/// The particle: a drop (or a bubble, with `medium = "air"` and a liquid surrounding).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Droplet {
    /// Diameter in mm.
    pub diameter_mm: f64,
    /// Refractive-index model name (see `glare index --list`).
    pub medium: String,
    /// Contact angle γ of a sessile drop on a horizontal substrate, degrees in (0, 180): the drop
    /// is the spherical cap whose outward normals make ≤ γ with the vertical. Absent: a free
    /// sphere.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_angle_deg: Option<f64>,
    /// Minimum receding contact angle γ_r (≤ γ) the drop reaches during the experiment: the
    /// placement keeps the p = 0 glare points on the drop down to it (paper section 4.1).
    /// Absent: γ_r = γ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub receding_contact_angle_deg: Option<f64>,
}

impl Droplet {
    /// The sessile cap of contact angle γ, or `None` for a free sphere.
    pub fn cap(&self) -> Result<Option<SphericalCap>> {
        self.contact_angle_deg.map(SphericalCap::new).transpose()
    }

    /// The receding contact angle the placement must allow for: γ_r, else γ; `None` for a free
    /// sphere.
    pub fn design_contact_angle_deg(&self) -> Option<f64> {
        self.receding_contact_angle_deg.or(self.contact_angle_deg)
    }

    /// Checks γ in (0°, 180°), γ_r in (0°, γ], and that γ_r comes with γ.
    pub fn validate_contact_angles(&self) -> Result<()> {
        let open = |field: &str, v: f64| limits::contact_angle_deg(field, v).map(|_| ());
        if let Some(g) = self.contact_angle_deg {
            open("droplet.contact_angle_deg", g)?;
        }
        if let Some(r) = self.receding_contact_angle_deg {
            open("droplet.receding_contact_angle_deg", r)?;
            match self.contact_angle_deg {
                None => {
                    return Err(GlareError::invalid(
                        "droplet.receding_contact_angle_deg",
                        r,
                        "a receding contact angle together with droplet.contact_angle_deg \
                         (a free sphere has no contact line)",
                    ))
                }
                Some(g) if r > g => {
                    return Err(GlareError::invalid(
                        "droplet.receding_contact_angle_deg",
                        r,
                        format!(
                            "an angle ≤ the contact angle droplet.contact_angle_deg = {g}° \
                             (the contact angle recedes from γ down to γ_r)"
                        ),
                    ))
                }
                Some(_) => {}
            }
        }
        Ok(())
    }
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
    /// Side of the picture the light stands on, as the camera sees it: `right` (+u) or `left`.
    #[serde(default)]
    pub side: Side,
}

impl Light {
    /// Where the light stands, as the rig geometry takes it.
    pub fn position(&self) -> LightPosition {
        LightPosition {
            azimuth_deg: self.azimuth_deg,
            elevation_deg: self.elevation_deg,
            side: self.side,
        }
    }
}

fn default_fwhm() -> f64 {
    20.0
}

/// The camera: its lens as seen from the droplet (for wave-optics images) and its imaging
/// geometry (for positions on the sensor). The defaults are the paper's Schneider-Kreuznach
/// Apo-Componon 4.0/60 at f/4 and about 1:1 (a 15 mm pupil at 119.2 mm subtends ±3.6°) on a
/// Photron Fastcam Mini WX (10 µm pixels), cropped to 1024 × 1024.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    /// Half-aperture angle b/l of the lens seen from the droplet, degrees.
    pub half_aperture_deg: f64,
    /// Lens (entrance pupil) to drop-centre distance, mm.
    #[serde(default = "default_distance_mm")]
    pub distance_mm: f64,
    /// Focal length of the lens, mm (with the distance it fixes image distance and magnification).
    #[serde(default = "default_focal_length_mm")]
    pub focal_length_mm: f64,
    /// Pixel pitch of the sensor, µm.
    #[serde(default = "default_pixel_pitch_um")]
    pub pixel_pitch_um: f64,
    /// Frame size in pixels, [width, height].
    #[serde(default = "default_frame_px")]
    pub frame_px: [u32; 2],
}

fn default_distance_mm() -> f64 {
    119.2
}
fn default_focal_length_mm() -> f64 {
    60.0
}
fn default_pixel_pitch_um() -> f64 {
    10.0
}
fn default_frame_px() -> [u32; 2] {
    [1024, 1024]
}

impl Camera {
    /// The pinhole model of this camera (paper Eq. 17), focused on the drop.
    pub fn pinhole(&self) -> Result<PinholeCamera> {
        PinholeCamera::focused(
            self.distance_mm,
            self.focal_length_mm,
            self.pixel_pitch_um * 1e-3,
        )
    }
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

impl StudySettings {
    /// The azimuths of the order map, validated (`study.map_theta_deg`, at most
    /// [`limits::MAX_MAP_POINTS`] points).
    pub fn map_thetas(&self) -> Result<Vec<f64>> {
        let [start, stop, step] = self.map_theta_deg;
        limits::angle_grid(
            "study.map_theta_deg",
            start,
            stop,
            step,
            limits::MAX_MAP_POINTS,
        )
    }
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
    /// The paper's rig (section 2.2) and sessile drop (section 4.1): a 2 mm water drop in air at
    /// 20 °C on SiOx (γ = 80°, receding to γ_r = 66°), red 632 nm on the right and green 521 nm
    /// on the left, both at the experiment's θ = 95°, Φ = 45° (sections 3.3, 4.2), blue 455 nm
    /// backlight. `glare recommend` / the report's placement section say where they should go.
    pub fn paper_rig() -> Scene {
        Scene {
            name: "paper rig: 2 mm water drop on a SiOx substrate (γ = 80°, γ_r = 66°), red/green \
                   lateral LEDs at θ = 95°, Φ = 45°, blue backlight"
                .into(),
            temperature_c: paper::TEMPERATURE_C,
            droplet: Droplet {
                diameter_mm: paper::DIAMETER_MM,
                medium: "water-iapws".into(),
                // Paper section 4.1: equilibrium and minimum receding contact angle on SiOx.
                contact_angle_deg: Some(80.0),
                receding_contact_angle_deg: Some(66.0),
            },
            surrounding: "air".into(),
            // Paper sections 3.3 and 4.2: θ = 95°, Φ = 45°, red right, green left.
            lights: vec![
                Light {
                    name: "red".into(),
                    peak_nm: paper::RED_PEAK_NM,
                    fwhm_nm: paper::RED_FWHM_NM,
                    azimuth_deg: paper::AZIMUTH_DEG,
                    elevation_deg: paper::ELEVATION_DEG,
                    side: Side::Right,
                },
                Light {
                    name: "green".into(),
                    peak_nm: paper::GREEN_PEAK_NM,
                    fwhm_nm: paper::GREEN_FWHM_NM,
                    azimuth_deg: paper::AZIMUTH_DEG,
                    elevation_deg: paper::ELEVATION_DEG,
                    side: Side::Left,
                },
            ],
            backlight: Light {
                name: "blue".into(),
                peak_nm: paper::BLUE_PEAK_NM,
                fwhm_nm: paper::BLUE_FWHM_NM,
                azimuth_deg: 0.0,
                elevation_deg: 0.0,
                side: Side::Right,
            },
            camera: Camera {
                half_aperture_deg: paper::HALF_APERTURE_DEG,
                distance_mm: default_distance_mm(),
                focal_length_mm: default_focal_length_mm(),
                pixel_pitch_um: default_pixel_pitch_um(),
                frame_px: default_frame_px(),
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

    /// The scene of a TOML file, or the paper's rig ([`Scene::paper_rig`]) without one.
    pub fn load(path: Option<&std::path::Path>) -> Result<Scene> {
        match path {
            None => Ok(Scene::paper_rig()),
            Some(path) => {
                Scene::from_toml(&read_text(path, "scene file")?, &path.display().to_string())
            }
        }
    }

    /// The scene as TOML (what `glare run --print-scene` shows).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks every field against its documented domain.
    pub fn validate(&self) -> Result<()> {
        limits::diameter_mm("droplet.diameter_mm", self.droplet.diameter_mm)?;
        self.droplet.validate_contact_angles()?;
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
            let prefix = if i < self.lights.len() {
                format!("lights[{i}]")
            } else {
                "backlight".to_string()
            };
            limits::wavelength_nm(&format!("{prefix}.peak_nm"), light.peak_nm)?;
            limits::fwhm_nm(&format!("{prefix}.fwhm_nm"), light.fwhm_nm)?;
            light.position().validate(&prefix)?;
        }
        limits::half_aperture_deg("camera.half_aperture_deg", self.camera.half_aperture_deg)?;
        self.camera.pinhole()?;
        let [width, height] = self.camera.frame_px;
        if !(16..=65536).contains(&width) || !(16..=65536).contains(&height) {
            return Err(GlareError::invalid(
                "camera.frame_px",
                format!("[{width}, {height}]"),
                "a frame of 16…65536 pixels in each direction",
            ));
        }
        for (i, &t) in self.study.theta_sweep_deg.iter().enumerate() {
            limits::azimuth_deg(&format!("study.theta_sweep_deg[{i}]"), t)?;
        }
        self.study.map_thetas()?;
        limits::go_pmax("study.pmax", self.study.pmax)?;
        limits::visibility_threshold(
            "study.visibility_threshold",
            self.study.visibility_threshold,
        )?;
        Ok(())
    }
}

/// The text of a file the user gave, or an error naming it and `what` it was for.
pub fn read_text(path: &std::path::Path, what: &str) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| GlareError::Io {
        path: path.display().to_string(),
        message: format!("reading the {what}: {e}"),
    })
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
    fn older_scene_files_without_side_or_camera_geometry_still_parse() {
        let mut value: toml::Value = toml::from_str(&Scene::paper_rig().to_toml()).unwrap();
        let table = value.as_table_mut().unwrap();
        // The red light stands on the default side (right); green keeps its "left".
        table["lights"].as_array_mut().unwrap()[0]
            .as_table_mut()
            .unwrap()
            .remove("side");
        table["backlight"].as_table_mut().unwrap().remove("side");
        let camera = table["camera"].as_table_mut().unwrap();
        for key in [
            "distance_mm",
            "focal_length_mm",
            "pixel_pitch_um",
            "frame_px",
        ] {
            camera.remove(key);
        }
        let text = toml::to_string(&value).unwrap();
        assert_eq!(text.matches("side =").count(), 1);
        let scene = Scene::from_toml(&text, "old.toml").unwrap();
        assert_eq!(scene, Scene::paper_rig());
        let camera = scene.camera.pinhole().unwrap();
        assert!((camera.magnification() - 60.0 / 59.2).abs() < 1e-12);
        let text = Scene::paper_rig()
            .to_toml()
            .replacen("side = \"right\"", "side = \"up\"", 1);
        let msg = Scene::from_toml(&text, "s.toml").unwrap_err().to_string();
        assert!(msg.contains("s.toml") && msg.contains("up"), "{msg}");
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
