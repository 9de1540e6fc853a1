//! The plan of a scene: which steps it needs, why, with what inputs, at what estimated cost and
//! accuracy, and what it leaves out ([`plan_scene`]). Computing the plan ([`Plan::compute`])
//! gives the [`SceneResult`] that `glare run` reports; the Mie coefficients are computed once per
//! (wavelength, size) and shared ([`CoefficientCache`]).
//!
//! Cost estimates use the hierarchy's cost model ([`crate::hierarchy::COSTS`]) for Mie and Debye
//! work and the constants below for GO; they are for deciding, not promises (a factor ~2 on a
//! loaded machine).

use super::scene::{dispersion_wavelengths_nm, go_options, run_scene_cached, wave_study};
use super::{CoefficientCache, SceneResult};
use crate::error::{GlareError, Result};
use crate::glare::{initial_quadrature, ImageSetup, Lens};
use crate::hierarchy::{self, Model, Sphere, COSTS};
use crate::mie;
use crate::scene::{Media, Scene};
use crate::units::size_parameter;
use serde::Serialize;

/// Seconds per GO glare-point search at one angle (all orders to pmax = 10): a GO-only
/// `glare run` of the paper rig timed by `references/fit_costs.py` (Intel Xeon @ 2.00 GHz,
/// 2 cores, load ≈ 6: 8.6e-5 s).
pub const GO_CALL_S: f64 = 9e-5;
/// Seconds of the placement search per light at the default 21 × 21 alignment box (same run:
/// 0.055 s).
pub const PLACEMENT_S_PER_LIGHT: f64 = 0.06;
/// Tolerance (relative intensity) at which the plan asks the model hierarchy for each glare
/// point's model: 5 %, enough to say which glare points are visible and how bright.
pub const HIERARCHY_TOLERANCE: f64 = 5e-2;

/// What a step works on.
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct StepInputs {
    /// Scattering-angle window, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub window_deg: Option<(f64, f64)>,
    /// Vacuum wavelengths, nm.
    pub wavelengths_nm: Vec<f64>,
    /// Size parameter x.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x: Option<f64>,
    /// Terms of the Mie/Debye series (Wiscombe's count; the run may add a few).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub terms: Option<usize>,
    /// Quadrature points of the image integral (the adaptive start).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quadrature_points: Option<usize>,
    /// Debye orders imaged.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub orders: Vec<usize>,
    /// Angles evaluated (GO steps).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angles: Option<usize>,
}

/// One step of a plan.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PlanStep {
    pub name: String,
    /// `go`, `placement`, `mie`, `debye`, `image`, `spectral`.
    pub model: String,
    pub reason: String,
    pub inputs: StepInputs,
    pub estimated_s: f64,
    pub accuracy: String,
}

/// Something the scene does not need, and why.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Skipped {
    pub name: String,
    pub reason: String,
}

/// The model the hierarchy picks for one glare point of one light.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct GlarePointModel {
    pub light: String,
    pub p: u32,
    pub scattering_angle_deg: f64,
    /// `go`, `airy`, `debye` or `mie` ([`hierarchy::choose`] at [`HIERARCHY_TOLERANCE`]).
    pub chosen: Model,
    pub meets_tolerance: bool,
    /// The chosen model's error estimate.
    pub error: Option<f64>,
}

/// What a scene will compute.
#[derive(Debug, Clone, Serialize)]
pub struct Plan {
    pub name: String,
    pub steps: Vec<PlanStep>,
    pub skipped: Vec<Skipped>,
    pub estimated_total_s: f64,
    /// Per light and visible order: the cheapest model meeting the tolerance.
    pub glare_point_models: Vec<GlarePointModel>,
    /// Worker threads the estimate assumes for parallel panels.
    pub threads: usize,
    #[serde(skip)]
    pub scene: Scene,
}

impl Plan {
    /// Computes the plan: the results `glare run` reports.
    pub fn compute(&self) -> Result<SceneResult> {
        self.compute_with(&CoefficientCache::default())
    }

    /// [`Plan::compute`] sharing Mie coefficients through `cache`.
    pub fn compute_with(&self, cache: &CoefficientCache) -> Result<SceneResult> {
        run_scene_cached(&self.scene, cache)
    }

    /// [`Plan::compute`] reporting the wave images' amplitude evaluations to `progress`.
    pub fn compute_tracked(&self, progress: &dyn crate::progress::Progress) -> Result<SceneResult> {
        super::scene::run_scene_tracked(&self.scene, &CoefficientCache::default(), progress)
    }

    /// Refuses a plan above `max_seconds`, naming the cheaper choices that still answer.
    pub fn check_budget(&self, max_seconds: f64) -> Result<()> {
        crate::error::require_positive("max-seconds", max_seconds)?;
        if self.estimated_total_s <= max_seconds {
            return Ok(());
        }
        let wave: f64 = self
            .steps
            .iter()
            .filter(|s| matches!(s.model.as_str(), "mie" | "debye" | "image"))
            .map(|s| s.estimated_s)
            .sum();
        let mut options = Vec::new();
        if wave > 0.0 {
            options.push(format!(
                "GO only ([outputs] images = false: ≈ {:.1} s)",
                self.estimated_total_s - wave
            ));
            options.push("fewer Debye orders (study orders)".to_string());
            options.push(
                "a smaller window (camera.half_aperture_deg: cost ∝ aperture) or fewer w points"
                    .to_string(),
            );
        } else {
            options.push(
                "a coarser map (study.map_theta_deg step) or fewer lights / sweep points".into(),
            );
        }
        Err(GlareError::invalid(
            "max-seconds",
            max_seconds,
            format!(
                "a budget ≥ the plan's estimate {:.1} s; cheaper: {}",
                self.estimated_total_s,
                options.join("; ")
            ),
        ))
    }
}

/// Estimated seconds of the wave images of one panel: the Mie image and each Debye order's
/// image at `points` angles with `terms` terms, on `threads` threads when panels run in parallel.
pub fn image_seconds(x: f64, points: usize, orders: usize) -> (f64, f64) {
    (
        COSTS.seconds(Model::Mie, x, points),
        orders as f64 * COSTS.seconds(Model::DebyeOrder, x, points),
    )
}

/// The plan of `scene` (validated; its media resolved once).
pub fn plan_scene(scene: &Scene) -> Result<Plan> {
    scene.validate()?;
    let media = Media::resolve(
        &scene.droplet.medium,
        &scene.surrounding,
        &[scene.temperature_c],
    )?;
    let options = go_options(scene)?;
    let threads = rayon::current_num_threads().max(1);
    let mut steps = Vec::new();
    let mut skipped = Vec::new();
    let mut models = Vec::new();
    let [start, stop, _] = scene.study.map_theta_deg;
    let map = scene.study.map_thetas()?;
    for light in &scene.lights {
        let rel = media.relative_index(scene.temperature_c, light.peak_nm)?;
        let m = rel.m_relative.re;
        let x = size_parameter(
            scene.droplet.diameter_mm,
            light.peak_nm,
            rel.n_surrounding.re,
        )?;
        let theta_s = light.position().scattering_angle_deg();
        let angles = 1 + scene.study.theta_sweep_deg.len() + map.len() + 3 + 2;
        let half = 0.5 * light.fwhm_nm;
        steps.push(PlanStep {
            name: format!("go_{}", light.name),
            model: "go".into(),
            reason: format!(
                "glare points of the {} light at Θ = {theta_s:.2}° on the image plane, the θ \
                 sweep, the order map and the LED band ends",
                light.name
            ),
            inputs: StepInputs {
                window_deg: Some((start.min(theta_s), stop.max(theta_s))),
                wavelengths_nm: vec![
                    (light.peak_nm - half).max(1.0),
                    light.peak_nm,
                    light.peak_nm + half,
                ],
                x: Some(x),
                angles: Some(angles),
                ..StepInputs::default()
            },
            estimated_s: angles as f64 * GO_CALL_S,
            accuracy: format!(
                "ray optics: relative error ≈ {:.0e} away from rainbows and edges (x = {x:.0})",
                hierarchy::go_error_away_from_bows(x, theta_s.clamp(1.0, 179.0), 1)
            ),
        });
        let sphere = Sphere::new(x.clamp(1.0, mie::X_MAX), m)?;
        for g in crate::go::glare_points(m, theta_s, &options)?
            .iter()
            .filter(|g| g.visible)
        {
            if models
                .iter()
                .any(|c: &GlarePointModel| c.light == light.name && c.p == g.p)
            {
                continue;
            }
            let c = hierarchy::choose(sphere, g.p, theta_s, HIERARCHY_TOLERANCE, 1)?;
            let error = c
                .estimates
                .iter()
                .find(|e| e.model == c.chosen)
                .and_then(|e| e.error);
            models.push(GlarePointModel {
                light: light.name.clone(),
                p: g.p,
                scattering_angle_deg: theta_s,
                chosen: c.chosen,
                meets_tolerance: c.meets_tolerance,
                error,
            });
        }
        if !scene.outputs.images {
            continue;
        }
        let spec = wave_study(scene, light, crate::go::optimal_azimuth_deg(m).ok());
        let terms = mie::wiscombe_terms(x);
        steps.push(PlanStep {
            name: format!("mie_{}", light.name),
            model: "mie".into(),
            reason: format!(
                "Mie coefficients of the {} light's drop, computed once and shared by its {} \
                 panel(s)",
                light.name,
                spec.panel.len()
            ),
            inputs: StepInputs {
                wavelengths_nm: vec![light.peak_nm],
                x: Some(x),
                terms: Some(terms),
                ..StepInputs::default()
            },
            estimated_s: COSTS.seconds(Model::Mie, x, 0) + COSTS.seconds(Model::DebyeOrder, x, 0),
            accuracy: "full double precision (default term rule beyond Wiscombe's)".into(),
        });
        let w = spec.w.grid()?;
        let orders = spec.imaged_orders(&spec.orders);
        let panel_threads = threads.min(spec.panel.len()).max(1) as f64;
        for panel in &spec.panel {
            let mut setup = ImageSetup::new(
                x,
                panel.theta0_deg,
                Lens::HalfAngleDeg(spec.half_aperture_deg),
            );
            setup.w = w.clone();
            setup.tolerance = spec.tolerance;
            let (_, points, window) = initial_quadrature(&setup)?;
            let (mie_s, debye_s) = image_seconds(x, points, orders.len());
            let inputs = StepInputs {
                window_deg: Some(window),
                wavelengths_nm: vec![light.peak_nm],
                x: Some(x),
                terms: Some(terms),
                quadrature_points: Some(points),
                ..StepInputs::default()
            };
            steps.push(PlanStep {
                name: format!("image_{}_{:.2}", light.name, panel.theta0_deg),
                model: "image".into(),
                reason: format!(
                    "wave-optics glare-point image (paper Eq. 4) through the lens at θ0 = \
                     {:.2}° over {} w points",
                    panel.theta0_deg,
                    w.len()
                ),
                inputs: inputs.clone(),
                estimated_s: mie_s / panel_threads,
                accuracy: format!("quadrature to {:.0e} of the image peak", spec.tolerance),
            });
            steps.push(PlanStep {
                name: format!("debye_{}_{:.2}", light.name, panel.theta0_deg),
                model: "debye".into(),
                reason: "one image per Debye order, to attribute each peak to its order".into(),
                inputs: StepInputs {
                    orders: orders.clone(),
                    ..inputs
                },
                estimated_s: debye_s / panel_threads,
                accuracy: format!(
                    "quadrature to {:.0e} of the total image's peak",
                    spec.tolerance
                ),
            });
        }
    }
    let wavelengths = dispersion_wavelengths_nm();
    steps.push(PlanStep {
        name: "rainbow_dispersion".into(),
        model: "go".into(),
        reason: "p = 2, 3 rainbow angles across 420…700 nm for the report's dispersion plot".into(),
        inputs: StepInputs {
            angles: Some(wavelengths.len()),
            wavelengths_nm: vec![wavelengths[0], wavelengths[wavelengths.len() - 1]],
            ..StepInputs::default()
        },
        estimated_s: wavelengths.len() as f64 * 1e-5,
        accuracy: "exact GO rainbow angle (closed form)".into(),
    });
    steps.push(PlanStep {
        name: "placement".into(),
        model: "placement".into(),
        reason: "where to put each light in (θ, Φ), with the ±2° alignment box".into(),
        inputs: StepInputs {
            wavelengths_nm: scene.lights.iter().map(|l| l.peak_nm).collect(),
            ..StepInputs::default()
        },
        estimated_s: PLACEMENT_S_PER_LIGHT * scene.lights.len() as f64,
        accuracy: "GO; box scanned on a 21 × 21 grid".into(),
    });
    if !scene.outputs.images {
        skipped.push(Skipped {
            name: "mie, debye, image".into(),
            reason: "the scene asks for no images ([outputs] images = false): GO answers where \
                     the glare points are"
                .into(),
        });
    }
    skipped.push(Skipped {
        name: "spectral".into(),
        reason: "report images are taken at each LED's peak wavelength; the band is covered by \
                 GO at its half-maximum ends (glare image --spectrum sums over it)"
            .into(),
    });
    if !scene.outputs.plots {
        skipped.push(Skipped {
            name: "plots".into(),
            reason: "[outputs] plots = false".into(),
        });
    }
    let estimated_total_s = steps.iter().map(|s| s.estimated_s).sum();
    Ok(Plan {
        name: scene.name.clone(),
        steps,
        skipped,
        estimated_total_s,
        glare_point_models: models,
        threads,
        scene: scene.clone(),
    })
}

/// The plan of a scene or sweep file (a sweep has a `[sweep]` table), or of the paper's rig
/// without one; the file is read once.
pub fn plan_file(path: Option<&std::path::Path>) -> Result<Plan> {
    let Some(path) = path else {
        return plan_scene(&Scene::paper_rig());
    };
    let text = crate::scene::read_text(path, "scene or sweep file")?;
    if super::sweep::SweepFile::looks_like_sweep(&text) {
        plan_sweep(&super::sweep::Sweep::load(path)?, None)
    } else {
        plan_scene(&Scene::from_toml(&text, &path.display().to_string())?)
    }
}

/// The plan of a sweep (run as `shards` shards, each taking its share of the points).
pub fn plan_sweep(sweep: &super::sweep::Sweep, shards: Option<usize>) -> Result<Plan> {
    let all: Vec<usize> = (0..sweep.points.len()).collect();
    plan_sweep_points(sweep, &all, 1.0 / shards.unwrap_or(1).max(1) as f64)
}

/// The plan of the sweep points `indices` alone (what a shard or a resumed run still computes).
pub fn plan_sweep_run(sweep: &super::sweep::Sweep, indices: &[usize]) -> Result<Plan> {
    if let Some(&i) = indices.iter().find(|&&i| i >= sweep.points.len()) {
        return Err(GlareError::invalid(
            "sweep point",
            i,
            format!("an index below the sweep's {} points", sweep.points.len()),
        ));
    }
    plan_sweep_points(sweep, indices, 1.0)
}

/// The plan of the points `indices`, the costs scaled by `share` (one shard's part of all).
fn plan_sweep_points(sweep: &super::sweep::Sweep, indices: &[usize], share: f64) -> Result<Plan> {
    let threads = rayon::current_num_threads().max(1);
    let n = indices.len();
    let thetas: Vec<f64> = indices
        .iter()
        .map(|&i| &sweep.points[i])
        .map(|p| {
            crate::geometry::LightPosition {
                azimuth_deg: p.azimuth_deg,
                elevation_deg: p.elevation_deg,
                side: p.side,
            }
            .scattering_angle_deg()
        })
        .collect();
    let window = thetas
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, t| {
            (a.0.min(*t), a.1.max(*t))
        });
    let mut wavelengths: Vec<f64> = indices
        .iter()
        .map(|&i| sweep.points[i].wavelength_nm)
        .collect();
    wavelengths.sort_by(f64::total_cmp);
    wavelengths.dedup();
    // no window when nothing is left to compute (a finished shard or resumed run)
    let window = (n > 0).then_some(window);
    let mut steps = vec![PlanStep {
        name: "go_points".into(),
        model: "go".into(),
        reason: format!(
            "GO glare points per order on the image plane (visibility, intensity, cap status) \
             and rainbow distances at each of {n} points"
        ),
        inputs: StepInputs {
            window_deg: window,
            wavelengths_nm: wavelengths.clone(),
            angles: Some(n),
            ..StepInputs::default()
        },
        estimated_s: share * n as f64 * GO_CALL_S / threads as f64,
        accuracy: "ray optics (see the scene plan for its error at each x)".into(),
    }];
    let mut skipped = vec![
        Skipped {
            name: "placement".into(),
            reason: "a sweep places no lights; it evaluates the positions it is given".into(),
        },
        Skipped {
            name: "rainbow_dispersion".into(),
            reason: "not asked by a sweep".into(),
        },
    ];
    if sweep.file.outputs.images {
        let mut spheres: Vec<[u64; 3]> = Vec::new();
        let (mut mie_s, mut image_s, mut debye_s) = (0.0, 0.0, 0.0);
        let (mut q_lo, mut q_hi) = (usize::MAX, 0usize);
        let (mut x_lo, mut x_hi) = (f64::INFINITY, 0.0f64);
        for (&i, &theta) in indices.iter().zip(&thetas) {
            let (x, m) = sweep.size(i)?;
            let scene = sweep.point_scene(i)?;
            let spec = wave_study(&scene, &scene.lights[0], None);
            let key = [x.to_bits(), m.to_bits(), 0];
            if !spheres.contains(&key) {
                spheres.push(key);
                mie_s += COSTS.seconds(Model::Mie, x, 0) + COSTS.seconds(Model::DebyeOrder, x, 0);
            }
            let mut setup = ImageSetup::new(x, theta, Lens::HalfAngleDeg(spec.half_aperture_deg));
            setup.tolerance = spec.tolerance;
            let (_, points, _) = initial_quadrature(&setup)?;
            let (a, b) = image_seconds(x, points, spec.imaged_orders(&spec.orders).len());
            image_s += a;
            debye_s += b;
            q_lo = q_lo.min(points);
            q_hi = q_hi.max(points);
            x_lo = x_lo.min(x);
            x_hi = x_hi.max(x);
        }
        let par = share / threads as f64;
        let inputs = StepInputs {
            window_deg: window,
            wavelengths_nm: wavelengths,
            x: Some(x_hi),
            quadrature_points: Some(q_hi),
            ..StepInputs::default()
        };
        steps.push(PlanStep {
            name: "mie".into(),
            model: "mie".into(),
            reason: format!(
                "Mie coefficients, once per (wavelength, size, temperature): {} set(s) shared by \
                 {n} points",
                spheres.len()
            ),
            inputs: StepInputs {
                terms: Some(mie::wiscombe_terms(x_hi)),
                ..inputs.clone()
            },
            estimated_s: mie_s * share,
            accuracy: "full double precision".into(),
        });
        steps.push(PlanStep {
            name: "image".into(),
            model: "image".into(),
            reason: format!(
                "wave-optics image at each point's Θ (x {x_lo:.0}…{x_hi:.0}, {q_lo}…{q_hi} \
                 quadrature points)"
            ),
            inputs: inputs.clone(),
            estimated_s: image_s * par,
            accuracy: "quadrature to 1e-6 of the image peak".into(),
        });
        steps.push(PlanStep {
            name: "debye".into(),
            model: "debye".into(),
            reason: "one image per Debye order, to give each image peak its order".into(),
            inputs,
            estimated_s: debye_s * par,
            accuracy: "quadrature to 1e-6 of the total image's peak".into(),
        });
    } else {
        skipped.push(Skipped {
            name: "mie, debye, image".into(),
            reason: "the sweep asks for no images ([outputs] images = false)".into(),
        });
    }
    let estimated_total_s = steps.iter().map(|s| s.estimated_s).sum();
    Ok(Plan {
        name: sweep.file.name.clone(),
        steps,
        skipped,
        estimated_total_s,
        glare_point_models: Vec::new(),
        threads,
        scene: sweep.scene.clone(),
    })
}
