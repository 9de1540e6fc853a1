//! A whole scene computed: for every lateral light the GO glare points at its azimuth and over
//! the scene's azimuth sweep, the rainbow table, the dispersion across the LED band, the
//! placement recommendation (optimal azimuth ± the rig's alignment tolerance), and — when the
//! scene asks for images — the wave-optics glare-point image through the lens at the light's
//! azimuth and at the optimal azimuth. [`crate::report`] turns the result into Markdown, JSON
//! and plots.

use super::{run_study_tracked, CoefficientCache, StudyFile, StudyResult};
use crate::error::Result;
use crate::go::{self, BandSpread, GlarePoint, GoOptions, Rainbow};
use crate::rig::{self, PlacementOptions, Recommendation, RigGlarePoints};
use crate::scene::{limits, Light, Media, Scene};
use crate::units::size_parameter;
use rayon::prelude::*;
use serde::Serialize;

/// Alignment tolerance of the paper's rig (section 2.2: "lower than ±2°").
pub const ALIGNMENT_TOLERANCE_DEG: f64 = 2.0;

/// Wavelengths of the rainbow-dispersion curves, nm (420…700 by 2).
pub fn dispersion_wavelengths_nm() -> Vec<f64> {
    (0..=140).map(|i| 420.0 + 2.0 * i as f64).collect()
}

/// GO glare points at one azimuth.
#[derive(Debug, Clone, Serialize)]
pub struct AngleGlarePoints {
    pub theta_deg: f64,
    /// Orders with at least one visible point, ascending.
    pub visible_orders: Vec<u32>,
    pub glare_points: Vec<GlarePoint>,
}

impl AngleGlarePoints {
    /// The points at `theta_deg` with their visible orders.
    pub fn new(theta_deg: f64, glare_points: Vec<GlarePoint>) -> Self {
        let mut visible_orders: Vec<u32> = glare_points
            .iter()
            .filter(|g| g.visible)
            .map(|g| g.p)
            .collect();
        visible_orders.sort_unstable();
        visible_orders.dedup();
        AngleGlarePoints {
            theta_deg,
            visible_orders,
            glare_points,
        }
    }
}

/// Everything computed for one light.
#[derive(Debug, Clone, Serialize)]
pub struct LightResult {
    #[serde(flatten)]
    pub light: Light,
    pub n_particle: f64,
    pub n_surrounding: f64,
    pub m_relative: f64,
    pub x: f64,
    /// Index models that gave n and m.
    pub model: String,
    pub rainbows: Vec<Rainbow>,
    pub edge_ray_p1_deg: Option<f64>,
    pub optimal_azimuth_deg: Option<f64>,
    pub critical_scattering_angle_deg: Option<f64>,
    /// The light's scattering angle Θ (cos Θ = cos θ cos Φ); = θ at Φ = 0.
    pub scattering_angle_deg: f64,
    /// GO glare points at Θ (the light's azimuth at Φ = 0).
    pub glare_points_at_azimuth: Vec<GlarePoint>,
    /// The same points placed in 3D: image-plane (u, v), ray path, status on the scene's cap.
    pub image_plane: RigGlarePoints,
    /// At each of the scene's `study.theta_sweep_deg`.
    pub sweep: Vec<AngleGlarePoints>,
    /// The dense "which orders appear where" map over `study.map_theta_deg` (plots only).
    #[serde(skip)]
    pub map: Vec<AngleGlarePoints>,
    /// At θ_opt − tolerance, θ_opt, θ_opt + tolerance.
    pub placement: Vec<AngleGlarePoints>,
    /// The landmarks at the two half-maximum wavelengths of the LED band.
    pub band: BandSpread,
    /// Wave optics: the Mie/Debye glare-point image through the lens (paper Eq. 4) at the
    /// light's azimuth and at the optimal azimuth; `None` when the scene asks for no images.
    pub wave: Option<StudyResult>,
    /// The study that produced `wave` (its plot layout).
    #[serde(skip)]
    pub wave_spec: Option<StudyFile>,
}

/// The p = 2 or p = 3 rainbow angle against wavelength for the scene's liquid.
#[derive(Debug, Clone, Serialize)]
pub struct RainbowDispersion {
    pub p: u32,
    /// (vacuum wavelength nm, rainbow angle °); wavelengths outside a model's range are left out.
    pub points: Vec<(f64, f64)>,
}

/// A computed scene.
#[derive(Debug, Clone, Serialize)]
pub struct SceneResult {
    pub scene: Scene,
    #[serde(skip)]
    pub go_options: GoOptions,
    pub lights: Vec<LightResult>,
    pub rainbow_dispersion: Vec<RainbowDispersion>,
    pub alignment_tolerance_deg: f64,
    /// Where to put the lights in (θ, Φ): `glare recommend` for this scene.
    pub placement: Recommendation,
    pub elapsed_s: f64,
}

/// GO options of a scene (highest order, visibility threshold).
pub fn go_options(scene: &Scene) -> Result<GoOptions> {
    let options = GoOptions {
        pmax: limits::go_pmax("study.pmax", scene.study.pmax)?,
        threshold: scene.study.visibility_threshold,
        ..GoOptions::default()
    };
    options.validate()?;
    Ok(options)
}

/// Computes `scene` (validated first; its media resolved once).
pub fn run_scene(scene: &Scene) -> Result<SceneResult> {
    run_scene_cached(scene, &CoefficientCache::default())
}

/// [`run_scene`] with the Mie coefficients of the wave images taken from (and left in) `cache`.
pub fn run_scene_cached(scene: &Scene, cache: &CoefficientCache) -> Result<SceneResult> {
    run_scene_tracked(scene, cache, &crate::progress::Silent)
}

/// [`run_scene_cached`] reporting the wave images' amplitude evaluations to `progress`.
pub fn run_scene_tracked(
    scene: &Scene,
    cache: &CoefficientCache,
    progress: &dyn crate::progress::Progress,
) -> Result<SceneResult> {
    let start = std::time::Instant::now();
    scene.validate()?;
    let media = Media::resolve(
        &scene.droplet.medium,
        &scene.surrounding,
        &[scene.temperature_c],
    )?;
    let options = go_options(scene)?;
    let lights = scene
        .lights
        .iter()
        .map(|light| compute_light(scene, &media, light, &options, (cache, progress)))
        .collect::<Result<Vec<_>>>()?;
    let rainbow_dispersion = rainbow_dispersion(&media, scene.temperature_c)?;
    let placement = rig::recommend_with(
        scene,
        &PlacementOptions {
            alignment_tolerance_deg: ALIGNMENT_TOLERANCE_DEG,
            go: options,
            ..PlacementOptions::default()
        },
    )?;
    Ok(SceneResult {
        placement,
        scene: scene.clone(),
        go_options: options,
        lights,
        rainbow_dispersion,
        alignment_tolerance_deg: ALIGNMENT_TOLERANCE_DEG,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// GO landmarks across an LED band: at peak ± FWHM/2 (the lower end kept above 1 nm).
pub fn led_band_dispersion(
    media: &Media,
    temperature_c: f64,
    peak_nm: f64,
    fwhm_nm: f64,
    pmax: u32,
) -> Result<BandSpread> {
    let half = 0.5 * fwhm_nm;
    let (lo, hi) = ((peak_nm - half).max(1.0), peak_nm + half);
    let m_lo = media.relative_index(temperature_c, lo)?.m_relative.re;
    let m_hi = media.relative_index(temperature_c, hi)?.m_relative.re;
    go::band_spread([lo, hi], [m_lo, m_hi], pmax)
}

/// The p = 2 and p = 3 rainbow angles against wavelength (420…700 nm) for the media.
pub fn rainbow_dispersion(media: &Media, temperature_c: f64) -> Result<Vec<RainbowDispersion>> {
    let samples: Vec<(f64, f64)> = dispersion_wavelengths_nm()
        .into_iter()
        // wavelengths outside a model's range are simply not drawn
        .filter_map(|wl| {
            media
                .relative_index(temperature_c, wl)
                .ok()
                .map(|r| (wl, r.m_relative.re))
        })
        .filter(|&(_, m)| m != 1.0 && m > 0.0 && m.is_finite())
        .collect();
    [2u32, 3]
        .into_iter()
        .map(|p| {
            Ok(RainbowDispersion {
                p,
                points: go::rainbow_against_wavelength(p, &samples)?,
            })
        })
        .collect()
}

fn points_at(m: f64, thetas: &[f64], options: &GoOptions) -> Result<Vec<AngleGlarePoints>> {
    thetas
        .par_iter()
        .map(|&t| Ok(AngleGlarePoints::new(t, go::glare_points(m, t, options)?)))
        .collect()
}

/// The image study of one light: panels at its scattering angle Θ (the image is taken along the
/// trace of its scattering plane) and (when it differs) at the optimal one.
pub fn wave_study(scene: &Scene, light: &Light, optimal_azimuth_deg: Option<f64>) -> StudyFile {
    let theta_s = light.position().scattering_angle_deg();
    let mut panels = vec![theta_s];
    if let Some(opt) = optimal_azimuth_deg {
        if (opt - theta_s).abs() > 0.05 {
            panels.push(opt);
        }
    }
    let mut spec =
        StudyFile::with_defaults(&format!("image_{}", light.name), light.peak_nm, &panels);
    spec.title = Some(format!(
        "{} light {} nm: glare-point image through the lens (Mie, Debye orders)",
        light.name, light.peak_nm
    ));
    for (panel, what) in spec.panel.iter_mut().zip([
        "a, the light's scattering angle",
        "b, optimal scattering angle",
    ]) {
        panel.label = Some(what.to_string());
    }
    spec.diameter_mm = scene.droplet.diameter_mm;
    spec.medium = scene.droplet.medium.clone();
    spec.surrounding = scene.surrounding.clone();
    spec.temperature_c = scene.temperature_c;
    spec.half_aperture_deg = scene.camera.half_aperture_deg;
    spec.columns = panels.len();
    spec.plot_size = (800 * panels.len() as u32, 600);
    spec
}

fn compute_light(
    scene: &Scene,
    media: &Media,
    light: &Light,
    options: &GoOptions,
    (cache, progress): (&CoefficientCache, &dyn crate::progress::Progress),
) -> Result<LightResult> {
    let rel = media.relative_index(scene.temperature_c, light.peak_nm)?;
    let (n_particle, n_surrounding, m) =
        (rel.n_particle.re, rel.n_surrounding.re, rel.m_relative.re);
    let x = size_parameter(scene.droplet.diameter_mm, light.peak_nm, n_surrounding)?;
    let rainbows = go::rainbows(m, options.pmax)?;
    let edge_ray_p1_deg = (m > 1.0).then(|| go::edge_ray_p1_deg(m)).transpose()?;
    let optimal_azimuth_deg = go::optimal_azimuth_deg(m).ok();
    let critical_scattering_angle_deg = go::critical_scattering_angle_deg(m)?;
    let cap = scene.droplet.cap()?;
    let image_plane = rig::glare_points(m, &light.position(), cap.as_ref(), options)?;
    let scattering_angle_deg = image_plane.scattering_angle_deg;
    let glare_points_at_azimuth = go::glare_points(m, scattering_angle_deg, options)?;
    let sweep = points_at(m, &scene.study.theta_sweep_deg, options)?;
    let map_thetas = scene.study.map_thetas()?;
    let map = points_at(m, &map_thetas, options)?;
    let band = led_band_dispersion(
        media,
        scene.temperature_c,
        light.peak_nm,
        light.fwhm_nm,
        options.pmax,
    )?;
    let placement = match optimal_azimuth_deg {
        Some(opt) => points_at(
            m,
            &[
                (opt - ALIGNMENT_TOLERANCE_DEG).max(0.0),
                opt,
                (opt + ALIGNMENT_TOLERANCE_DEG).min(180.0),
            ],
            options,
        )?,
        None => Vec::new(),
    };
    let (wave, wave_spec) = if scene.outputs.images {
        let spec = wave_study(scene, light, optimal_azimuth_deg);
        (
            Some(run_study_tracked(&spec, media, cache, progress)?),
            Some(spec),
        )
    } else {
        (None, None)
    };
    Ok(LightResult {
        light: light.clone(),
        n_particle,
        n_surrounding,
        m_relative: m,
        x,
        model: rel.model,
        rainbows,
        edge_ray_p1_deg,
        optimal_azimuth_deg,
        critical_scattering_angle_deg,
        scattering_angle_deg,
        glare_points_at_azimuth,
        image_plane,
        sweep,
        map,
        placement,
        band,
        wave,
        wave_spec,
    })
}
