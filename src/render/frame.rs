//! Rendering one frame: light transport per light, colour mixing, sensor.

use super::backlight::{render_backlight, BacklightSetup};
use super::body::DropBody;
use super::colour::scene_transfer_matrix;
use super::lateral::{
    ellipsoid_spot, reflection_image, sphere_line, sphere_point_px, LateralLight, LensGeometry,
    IMAGE_TOLERANCE,
};
use super::noise::{Rng, SensorModel};
use super::optics::{CrossProfile, LineSpread};
use super::schedule::{FrameParams, ScheduleValue};
use super::truth::{FrameTruth, TruthContour, TruthGlarePoint};
use super::Raster;
use crate::ellipsoid::{EllipsoidRig, EllipsoidShape, ForwardOptions};
use crate::error::{require_in_range, GlareError, Result};
use crate::geometry::PinholeCamera;
use crate::geometry::SphericalCap;
use crate::glare::GlareImage;
use crate::go::GoOptions;
use crate::imaging::Frame;
use crate::rig;
use crate::scene::{Media, Scene};
use crate::spectrum::TransferMatrix;
use crate::units::{deg_to_rad, rad_to_deg, size_parameter};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// How the camera is set and how finely the optics are sampled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RenderSettings {
    pub sensor: SensorModel,
    /// Clear background in the backlight's brightest channel, as a fraction of full well.
    pub backlight_level: f64,
    /// Irradiance of every lateral light on the drop relative to the backlight's.
    pub lateral_irradiance: f64,
    /// Per-light overrides of `lateral_irradiance` (light name, relative irradiance).
    pub irradiance: Vec<(String, f64)>,
    /// Noise seed; frame k draws from streams keyed by (seed, k, row, channel).
    pub seed: u64,
    /// Samples per pixel and direction for the glare lines.
    pub supersampling: usize,
    /// Angular radius of the collimated backlight, degrees (paper: 4 mm pinhole at f = 300 mm).
    pub backlight_divergence_deg: f64,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            sensor: SensorModel::default(),
            backlight_level: 0.45,
            lateral_irradiance: 4.0,
            irradiance: Vec::new(),
            seed: 1,
            supersampling: 6,
            backlight_divergence_deg: rad_to_deg((2.0f64 / 300.0).atan()),
        }
    }
}

impl RenderSettings {
    /// Sets the lateral lights' irradiance from `V` (every light) or `NAME=V,…` (`--irradiance`).
    pub fn set_irradiance(&mut self, text: &str) -> Result<()> {
        for (name, v) in ScheduleValue::parse_per_light("--irradiance", text)? {
            let v = v.at(0, 1);
            if name == "*" {
                self.lateral_irradiance = v;
            } else {
                self.irradiance.push((name, v));
            }
        }
        Ok(())
    }

    pub fn validate(&self) -> Result<()> {
        self.sensor.validate()?;
        require_in_range("backlight_level", self.backlight_level, 1e-6, 100.0)?;
        require_in_range("lateral_irradiance", self.lateral_irradiance, 0.0, 1e9)?;
        for (name, v) in &self.irradiance {
            require_in_range(&format!("irradiance of {name}"), *v, 0.0, 1e9)?;
        }
        require_in_range("supersampling", self.supersampling as f64, 1.0, 32.0)?;
        require_in_range(
            "backlight_divergence_deg",
            self.backlight_divergence_deg,
            0.0,
            10.0,
        )?;
        Ok(())
    }
}

/// The renderer's mixing: the scene's transfer matrix (column-normalised T̂) and each light's
/// channel efficiency relative to the backlight's, `g_i = max_k t_ki / max_k t_kb`.
#[derive(Debug, Clone)]
struct Mixing {
    matrix: TransferMatrix,
    gain: Vec<f64>,
}

impl Mixing {
    fn of_scene(scene: &Scene) -> Result<Self> {
        let matrix = scene_transfer_matrix(scene)?;
        let max = matrix.column_max();
        let back = max[max.len() - 1];
        let gain = max.iter().map(|m| m / back).collect();
        Ok(Mixing { matrix, gain })
    }
}

/// Forward-model options of the truth: a dense contour, reflection points checked for uniqueness.
const FORWARD: ForwardOptions = ForwardOptions {
    contour_points: 720,
    check_uniqueness: true,
};

/// Per-light optical constants, resolved once for a scene.
#[derive(Debug, Clone)]
struct LightOptics {
    name: String,
    wavelength_nm: f64,
    m: f64,
    n_surrounding: f64,
    index_model: String,
}

/// Renders frames of one scene with fixed settings; caches the wave-optics images shared by
/// frames (same drop size, light angle and wavelength).
pub struct Renderer {
    scene: Scene,
    settings: RenderSettings,
    camera: PinholeCamera,
    /// The ellipsoid module's rig of the scene (radius and lights set per frame).
    rig: EllipsoidRig,
    raster: Raster,
    mixing: Mixing,
    lateral: Vec<LightOptics>,
    backlight: LightOptics,
    half_aperture_rad: f64,
    cross: Mutex<HashMap<[u64; 2], Arc<CrossProfile>>>,
    images: Mutex<HashMap<[u64; 5], Arc<GlareImage>>>,
}

/// One rendered frame.
#[derive(Debug, Clone)]
pub struct RenderedFrame {
    /// The recorded frame: interleaved R, G, B, 16-bit counts.
    pub frame: Frame,
    /// Light transport per light (the matrix's light order: lateral lights, then the backlight),
    /// irradiance relative to the clear backlight, per pixel.
    pub transport: Vec<Vec<f32>>,
    pub truth: FrameTruth,
}

/// Renders one frame of `scene` (a convenience around [`Renderer`]).
pub fn render_frame(
    scene: &Scene,
    settings: &RenderSettings,
    params: &FrameParams,
    index: usize,
) -> Result<RenderedFrame> {
    Renderer::new(scene, settings)?.render(params, index)
}

impl Renderer {
    pub fn new(scene: &Scene, settings: &RenderSettings) -> Result<Self> {
        scene.validate()?;
        settings.validate()?;
        let camera = scene.camera.pinhole()?;
        let [width, height] = scene.camera.frame_px;
        let raster = Raster {
            width,
            height,
            px_per_mm: camera.pixels_per_mm(),
        };
        let media = Media::resolve(
            &scene.droplet.medium,
            &scene.surrounding,
            &[scene.temperature_c],
        )?;
        let optics = |name: &str, nm: f64| -> Result<LightOptics> {
            let rel = media.relative_index(scene.temperature_c, nm)?;
            Ok(LightOptics {
                name: name.to_string(),
                wavelength_nm: nm,
                m: rel.m_relative.re,
                n_surrounding: rel.n_surrounding.re,
                index_model: rel.model,
            })
        };
        let lateral = scene
            .lights
            .iter()
            .map(|l| optics(&l.name, l.peak_nm))
            .collect::<Result<Vec<_>>>()?;
        let backlight = optics(&scene.backlight.name, scene.backlight.peak_nm)?;
        let half_aperture_rad = deg_to_rad(scene.camera.half_aperture_deg);
        Ok(Renderer {
            scene: scene.clone(),
            settings: settings.clone(),
            camera,
            rig: EllipsoidRig::from_scene(scene)?,
            raster,
            mixing: Mixing::of_scene(scene)?,
            lateral,
            backlight,
            half_aperture_rad,
            cross: Mutex::new(HashMap::new()),
            images: Mutex::new(HashMap::new()),
        })
    }

    /// The raster frames are rendered on.
    pub fn raster(&self) -> Raster {
        self.raster
    }

    /// The transfer matrix the lights are mixed with (the scene's ASC matrix).
    pub fn transfer_matrix(&self) -> &TransferMatrix {
        &self.mixing.matrix
    }

    /// Light names in the matrix's order (lateral lights, then the backlight).
    pub fn light_names(&self) -> &[String] {
        self.mixing.matrix.lights()
    }

    fn irradiance_of(&self, name: &str) -> f64 {
        self.settings
            .irradiance
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map_or(self.settings.lateral_irradiance, |(_, v)| *v)
    }

    /// The across profile for a wavelength, tabulated to at least `h_max` (buckets of 5 µm).
    fn cross_profile(&self, wavelength_nm: f64, h_max: f64) -> Result<Arc<CrossProfile>> {
        let bucket = (h_max / 0.005).ceil().max(1.0);
        let key = [wavelength_nm.to_bits(), bucket.to_bits()];
        let mut map = self.cross.lock().map_err(poisoned)?;
        let na = self.half_aperture_rad.sin();
        Ok(map
            .entry(key)
            .or_insert_with(|| {
                Arc::new(CrossProfile::new(
                    LineSpread::new(na, wavelength_nm * 1e-6),
                    bucket * 0.005,
                ))
            })
            .clone())
    }

    fn cached_image<F>(&self, key: [u64; 5], make: F) -> Result<Arc<GlareImage>>
    where
        F: FnOnce() -> Result<GlareImage>,
    {
        if let Some(img) = self.images.lock().map_err(poisoned)?.get(&key) {
            return Ok(img.clone());
        }
        let img = Arc::new(make()?);
        self.images
            .lock()
            .map_err(poisoned)?
            .insert(key, img.clone());
        Ok(img)
    }

    /// Renders frame `index` with parameters `params`.
    pub fn render(&self, params: &FrameParams, index: usize) -> Result<RenderedFrame> {
        let start = Instant::now();
        params.validate()?;
        if params.lights.len() != self.lateral.len() {
            return Err(GlareError::invalid(
                "frame lights",
                params.lights.len(),
                format!("{} lateral lights, as in the scene", self.lateral.len()),
            ));
        }
        let radius = 0.5 * params.diameter_mm;
        // the geometry of the ellipsoid module: the drop, its p = 0 and p = 1 points, the contour
        let mut rig = self.rig.clone();
        rig.radius_mm = radius;
        for (l, (_, position)) in rig.lights.iter_mut().zip(&params.lights) {
            l.position = *position;
        }
        let shape = EllipsoidShape::new(params.aspect, params.rotation_deg);
        let forward = rig.forward(shape, &FORWARD)?;
        let body = DropBody::new(rig.drop(shape)?)?;
        let cap = self
            .scene
            .droplet
            .contact_angle_deg
            .map(SphericalCap::new)
            .transpose()?;
        let raster = self.raster;
        let npx = raster.width as usize * raster.height as usize;
        let radius_px = radius * raster.px_per_mm;
        let lens = LensGeometry {
            camera: self.camera,
            half_aperture_rad: self.half_aperture_rad,
        };
        // the full Mie image along the trace for a free sphere; the p = 0 spot otherwise
        let sphere = params.aspect == 1.0 && cap.is_none();
        let mut transport: Vec<Vec<f32>> = Vec::with_capacity(self.lateral.len() + 1);
        let mut points: Vec<TruthGlarePoint> = Vec::new();
        let mut lights_json = Vec::new();
        let go_options = GoOptions {
            pmax: self.scene.study.pmax as u32,
            threshold: self.scene.study.visibility_threshold,
            ..GoOptions::default()
        };
        for (optics, (name, position)) in self.lateral.iter().zip(&params.lights) {
            let x = size_parameter(
                params.diameter_mm,
                optics.wavelength_nm,
                optics.n_surrounding,
            )?;
            let light = LateralLight {
                name: name.clone(),
                position: *position,
                wavelength_nm: optics.wavelength_nm,
                m: optics.m,
                x,
                irradiance: self.irradiance_of(name),
            };
            let plane = position.scattering_plane()?;
            let theta = plane.scattering_angle_rad();
            // widest geometric spread across: 1.15·a·β·|cot Θ|, × A² for the ellipsoid's radii
            let h_max = 1.15
                * radius
                * params.aspect.powi(2)
                * self.half_aperture_rad
                * (1.0 / theta.tan()).abs();
            let cross = self.cross_profile(optics.wavelength_nm, h_max)?;
            let cross = cross.as_ref();
            let mut buffer = vec![0.0f32; npx];
            let key = [
                x.to_bits(),
                optics.m.to_bits(),
                theta.to_bits(),
                self.half_aperture_rad.to_bits(),
                u64::from(sphere),
            ];
            let power;
            if sphere {
                let line = sphere_line(radius, &light, &lens, radius_px)?;
                line.profile
                    .render(cross, &raster, self.settings.supersampling, &mut buffer);
                power = line.profile.power_mm2();
                let rig_points = rig::glare_points(optics.m, position, cap.as_ref(), &go_options)?;
                for g in rig_points.glare_points.iter().filter(|g| g.go.visible) {
                    if let Some(px) = sphere_point_px(radius, g, &self.camera) {
                        points.push(TruthGlarePoint {
                            light: name.clone(),
                            p: g.go.p,
                            sensor_px: px,
                            image_px: raster.image_xy(px),
                            delta_px: px[0],
                            relative_intensity: g.go.relative_intensity,
                            source: "rig module: GO glare point (w of paper Eq. 3) at the light's \
                                     scattering angle, exit point projected by the pinhole"
                                .into(),
                        });
                    }
                }
            } else {
                let image =
                    self.cached_image(key, || reflection_image(&light, &lens, radius_px))?;
                let point = forward.glare_points.iter().find(|g| &g.light == name);
                power = match point {
                    Some(point) => {
                        let spot = ellipsoid_spot(&body, point, &light, &lens, &image)?;
                        spot.profile.render(
                            cross,
                            &raster,
                            self.settings.supersampling,
                            &mut buffer,
                        );
                        points.push(TruthGlarePoint {
                            light: name.clone(),
                            p: 0,
                            sensor_px: spot.sensor_px,
                            image_px: raster.image_xy(spot.sensor_px),
                            delta_px: spot.sensor_px[0],
                            relative_intensity: Some(1.0),
                            source: "ellipsoid module's forward model: reflection point \
                                     (paper Eqs. 18–20) projected by the pinhole (Eqs. 21–22)"
                                .into(),
                        });
                        spot.power_mm2
                    }
                    None => 0.0,
                };
            }
            lights_json.push(json!({
                "name": name,
                "role": "lateral",
                "azimuth_deg": position.azimuth_deg,
                "elevation_deg": position.elevation_deg,
                "side": position.side,
                "scattering_angle_deg": rad_to_deg(theta),
                "wavelength_nm": optics.wavelength_nm,
                "relative_index": optics.m,
                "size_parameter": x,
                "irradiance": light.irradiance,
                "power_relative_mm2": power,
            }));
            transport.push(buffer);
        }
        // backlight
        let mut back = vec![0.0f32; npx];
        let setup = BacklightSetup {
            m: self.backlight.m,
            lambda_mm: self.backlight.wavelength_nm * 1e-6,
            na: self.half_aperture_rad.sin(),
            pupil_distance_mm: self.camera.distance_mm,
            pupil_radius_mm: self.camera.distance_mm * self.half_aperture_rad.tan(),
            divergence_rad: deg_to_rad(self.settings.backlight_divergence_deg),
        };
        let spot = render_backlight(&body, &self.camera, &setup, &raster, &mut back);
        if let Some(c) = spot.centre_px {
            points.push(TruthGlarePoint {
                light: self.backlight.name.clone(),
                p: 1,
                sensor_px: c,
                image_px: raster.image_xy(c),
                delta_px: c[0],
                relative_intensity: None,
                source: "flux-weighted centre of the traced p = 1 rays through the pupil".into(),
            });
        }
        lights_json.push(json!({
            "name": self.backlight.name,
            "role": "backlight",
            "wavelength_nm": self.backlight.wavelength_nm,
            "relative_index": self.backlight.m,
            "p1_flux_px": spot.flux_px,
            "divergence_deg": self.settings.backlight_divergence_deg,
        }));
        transport.push(back);

        // colour and sensor
        let (rgb, clipped) = self.expose(&transport, index);

        // truth: the pinhole contour of the ellipsoid module and its axis (Δ = u − u_axis)
        let c = &forward.contour;
        let contour = TruthContour {
            axis_u_px: c.axis_u_px,
            centre_v_px: c.centre_v_px,
            width_px: c.width_px,
            height_px: c.height_px,
            substrate_v_px: body.substrate_z_mm().map(|z| z * raster.px_per_mm),
        };
        let contour_px = forward.contour_px.clone();
        let px = raster.px_per_mm;
        let mut delta_px = BTreeMap::new();
        for p in &points {
            let main = (p.p == 0 && p.light != self.backlight.name)
                || (p.p == 1 && p.light == self.backlight.name);
            if main && !delta_px.contains_key(&p.light) {
                delta_px.insert(p.light.clone(), p.sensor_px[0] - contour.axis_u_px);
            }
        }
        for p in &mut points {
            p.delta_px = p.sensor_px[0] - contour.axis_u_px;
        }
        let frame_seed = self.frame_seed(index);
        let truth = FrameTruth {
            frame: frame_stem(index),
            index,
            aspect: params.aspect,
            rotation_deg: params.rotation_deg,
            diameter_mm: params.diameter_mm,
            glare_points: points,
            contour_px,
            contour,
            delta_px,
            lights: Value::Array(lights_json),
            transfer_matrix: self.mixing.matrix.to_json(),
            noise_seed: frame_seed,
            camera: json!({
                "sensor": self.settings.sensor,
                "backlight_level": self.settings.backlight_level,
                "frame_px": [raster.width, raster.height],
                "pixels_per_mm": px,
                "magnification": self.camera.magnification(),
                "distance_mm": self.camera.distance_mm,
                "half_aperture_deg": self.scene.camera.half_aperture_deg,
                "coordinates": "sensor_px: (u, v) from the frame centre, u right, v up; \
                                image_px: (x, y) from the top-left corner, pixel centres at i + 1/2",
            }),
            clipped_pixels: clipped,
            model: json!({
                "lateral": if sphere {
                    "sphere: Mie glare-point image (paper Eq. 4) along the trace, full orders"
                } else {
                    "ellipsoid: Debye p = 0 reflection image of the drop-radius sphere, \
                     stretched by R_n/a, GO power R_F·R1R2/4 (reflection point: ellipsoid module forward model)"
                },
                "image_tolerance": IMAGE_TOLERANCE,
                "mie_terms": "tail < 1e-10 of the rms amplitude",
                "backlight": "orthographic silhouette, coherent edge image; p = 1 by ray tracing \
                              (8×8 rays per pixel), unpolarised Fresnel",
                "across": "circular-pupil line-spread function ⊛ semicircle of half-width a·β·|w cot Θ|",
                "index_model": self.lateral.first().map(|l| l.index_model.clone()),
                "supersampling": self.settings.supersampling,
            }),
            elapsed_s: start.elapsed().as_secs_f64(),
        };
        Ok(RenderedFrame {
            frame: Frame::new(raster.width, raster.height, 3, 16, rgb)?,
            transport,
            truth,
        })
    }

    fn frame_seed(&self, index: usize) -> u64 {
        Rng::from_keys(&[self.settings.seed, index as u64]).next_u64()
    }

    /// Mixes the lights into the channels and runs the sensor; returns the interleaved counts
    /// and the number of saturated pixels per channel.
    fn expose(&self, transport: &[Vec<f32>], index: usize) -> (Vec<u16>, Vec<usize>) {
        let sensor = self.settings.sensor;
        let channels = self.mixing.matrix.channels().len();
        let width = self.raster.width as usize;
        let scale = sensor.full_well_e * self.settings.backlight_level;
        // electrons per unit transport of light i in channel k
        let coeff: Vec<Vec<f64>> = self
            .mixing
            .matrix
            .normalized()
            .iter()
            .map(|row| {
                row.iter()
                    .zip(&self.mixing.gain)
                    .map(|(t, g)| scale * t * g)
                    .collect()
            })
            .collect();
        let seed = self.frame_seed(index);
        let mut rgb = vec![0u16; width * self.raster.height as usize * channels];
        rgb.par_chunks_mut(width * channels)
            .enumerate()
            .for_each(|(row, line)| {
                let mut rngs: Vec<Rng> = (0..channels)
                    .map(|k| Rng::from_keys(&[seed, row as u64, k as u64]))
                    .collect();
                for col in 0..width {
                    let i = row * width + col;
                    for (k, rng) in rngs.iter_mut().enumerate() {
                        let e: f64 = coeff[k]
                            .iter()
                            .zip(transport)
                            .map(|(c, plane)| c * plane[i] as f64)
                            .sum();
                        line[col * channels + k] = sensor.sample(e, rng);
                    }
                }
            });
        let sat = sensor.saturated_value();
        let clipped = (0..channels)
            .map(|k| {
                rgb.iter()
                    .skip(k)
                    .step_by(channels)
                    .filter(|&&v| v >= sat)
                    .count()
            })
            .collect();
        (rgb, clipped)
    }
}

fn poisoned<T>(_: std::sync::PoisonError<T>) -> GlareError {
    GlareError::invalid("render cache", "poisoned", "a cache no thread panicked in")
}

/// File stem of frame `index`: `frame_00000`, …
pub fn frame_stem(index: usize) -> String {
    format!("frame_{index:05}")
}
