//! Studies: a figure described as data (a TOML file), computed panel by panel.
//!
//! A study of glare-point images (paper Eq. 4, Figs. 10 and 18) names one droplet, one light
//! colour and lens, and a list of panels, each a scattering angle θ0. For every panel it computes
//! the total (Lorenz–Mie) image and the image of each Debye order alone, finds the peaks of the
//! total and the order dominating each ([`crate::glare::attribute_peaks`]), ranks the orders by
//! their own image peak, and sets beside them the geometrical-optics answer: the glare points of
//! each order at θ0 and the range of w their positions sweep while θ runs over the lens,
//! θ0 ± b/l (PHYSICS.md "A glare spot is not a point").
//!
//! [`StudyFile::from_toml_str`] parses and validates a study; [`run_study`] computes it (rayon
//! over panels, the Mie and Debye coefficients shared by all of them); [`figures`] lays the
//! result out as plot panels. Nothing here reads or writes files.

pub mod convergence;
pub mod cost;
mod figure;
pub mod image;
pub mod orders;
pub mod plan;
pub mod scene;
mod spec;
pub mod sweep;

pub use figure::{figures, write_study, WrittenStudy};
pub use scene::{run_scene, run_scene_cached, AngleGlarePoints, LightResult, SceneResult};
pub use spec::{PanelSpec, StudyFile, WGridSpec, MAX_PANELS, MAX_STUDY_ORDER};

use crate::debye::Component;
use crate::error::Result;
use crate::glare::{
    attribute_peaks, find_peaks, glare_image_tracked, DebyeComponents, ImageSetup, Lens,
    MieAmplitudes, PeakCriteria,
};
use crate::go::{self, GoOptions};
use crate::mie::TermRule;
use crate::scene::Media;
use crate::units::size_parameter;
use num_complex::Complex64;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Peaks of one order's own image are reported down to this fraction of that image's maximum
/// (its aperture sidelobes, ~1e-2 of the spot for p = 0, stay below it).
pub const ORDER_PEAK_FLOOR: f64 = 0.1;

/// θ samples across the lens window for the GO sweep of w_p(θ).
const SWEEP_SAMPLES: usize = 1441;

/// Two swept w values farther apart than this start a new range (the sweep step in w is far
/// smaller for every order except at a rainbow, where the two branches meet anyway).
const SWEEP_GAP: f64 = 0.005;

/// A computed study.
#[derive(Debug, Clone, Serialize)]
pub struct StudyResult {
    pub name: String,
    pub title: String,
    pub diameter_mm: f64,
    pub wavelength_nm: f64,
    /// Size parameter x = 2πa/λ (λ in the surrounding medium).
    pub x: f64,
    /// Relative index m = n + ik.
    pub m_relative: [f64; 2],
    pub index_model: String,
    pub half_aperture_deg: f64,
    /// Terms of the Mie series (and of the Debye split).
    pub mie_terms: usize,
    /// Relative intensity (over the brightest order peak of a panel) from which an order is visible.
    pub visibility_threshold: f64,
    pub panels: Vec<PanelResult>,
}

/// One panel: the images at one θ0.
#[derive(Debug, Clone, Serialize)]
pub struct PanelResult {
    pub label: String,
    pub theta0_deg: f64,
    /// The lens window, clipped to 0…180°.
    pub window_deg: (f64, f64),
    #[serde(skip)]
    pub w: Vec<f64>,
    /// Unpolarized intensity of the total (Mie) image on `w`.
    #[serde(skip)]
    pub intensity: Vec<f64>,
    /// Peaks of the total image, each with the order that dominates it (None: no imaged order).
    pub peaks: Vec<PanelPeak>,
    /// Every imaged order, shown or not (attribution needs them all).
    pub orders: Vec<OrderResult>,
    /// Orders drawn in this panel.
    pub shown_orders: Vec<usize>,
    /// Quadrature points of the total image.
    pub quadrature_points: usize,
    /// Error estimate of the total image (absolute, and relative to its peak).
    pub error_estimate: f64,
    pub relative_error_estimate: f64,
    /// Largest relative error estimate of the order images (relative to the total's peak).
    pub max_order_relative_error_estimate: f64,
    pub elapsed_s: f64,
}

/// A peak of the total image.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PanelPeak {
    pub w: f64,
    pub intensity: f64,
    /// Over the largest value of the total image.
    pub relative: f64,
    pub p: Option<usize>,
}

/// The image of one Debye order alone, and GO beside it.
#[derive(Debug, Clone, Serialize)]
pub struct OrderResult {
    pub p: usize,
    #[serde(skip)]
    pub intensity: Vec<f64>,
    /// The maximum of this order's image (grid point).
    pub peak_w: f64,
    pub peak_intensity: f64,
    /// `peak_intensity` over the brightest order peak of the panel.
    pub relative_peak: f64,
    /// `relative_peak` ≥ the study's visibility threshold.
    pub visible: bool,
    /// Local maxima (w, intensity) of this image ≥ [`ORDER_PEAK_FLOOR`] of its maximum, one per
    /// peak separation (JSON: objects `{"w", "intensity"}`).
    #[serde(serialize_with = "peaks_as_objects")]
    pub peaks: Vec<(f64, f64)>,
    pub quadrature_points: usize,
    pub go: GoOrder,
}

/// Geometrical optics for one order at one panel.
#[derive(Debug, Clone, Serialize)]
pub struct GoOrder {
    /// Glare points of this order at θ0 exactly.
    pub at_theta0: Vec<GoPoint>,
    /// Disjoint w intervals swept by the glare points while θ runs over the lens window
    /// (empty: no ray of this order reaches the lens).
    pub sweep_ranges: Vec<(f64, f64)>,
    /// The rainbow angle of this order when it lies inside the window.
    pub rainbow_in_window_deg: Option<f64>,
    /// Its position w (GO) then.
    pub rainbow_w_in_window: Option<f64>,
}

/// One GO glare point.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct GoPoint {
    pub w: f64,
    pub q: i32,
    pub relative_intensity: Option<f64>,
    pub visible: bool,
    pub divergent: bool,
}

fn peaks_as_objects<S: serde::Serializer>(
    peaks: &[(f64, f64)],
    serializer: S,
) -> std::result::Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct PeakObject {
        w: f64,
        intensity: f64,
    }
    serializer.collect_seq(
        peaks
            .iter()
            .map(|&(w, intensity)| PeakObject { w, intensity }),
    )
}

impl OrderResult {
    /// Distance in w from `w` to the nearest GO sweep range (0 inside; ∞ if there is none).
    pub fn distance_to_sweep(&self, w: f64) -> f64 {
        self.go
            .sweep_ranges
            .iter()
            .map(|&(lo, hi)| {
                if w < lo {
                    lo - w
                } else if w > hi {
                    w - hi
                } else {
                    0.0
                }
            })
            .fold(f64::INFINITY, f64::min)
    }
}

impl PanelResult {
    /// The result of order p, if it was imaged.
    pub fn order(&self, p: usize) -> Option<&OrderResult> {
        self.orders.iter().find(|o| o.p == p)
    }
}

/// Computes every panel of `study` (its media resolved here, once).
pub fn run_study(study: &StudyFile) -> Result<StudyResult> {
    study.validate()?;
    let media = Media::resolve(&study.medium, &study.surrounding, &[study.temperature_c])?;
    run_study_with(study, &media)
}

/// [`run_study`] reporting its images' amplitude evaluations to `progress`.
pub fn run_study_reporting(
    study: &StudyFile,
    progress: &dyn crate::progress::Progress,
) -> Result<StudyResult> {
    study.validate()?;
    let media = Media::resolve(&study.medium, &study.surrounding, &[study.temperature_c])?;
    run_study_tracked(study, &media, &CoefficientCache::default(), progress)
}

/// Computes every panel of `study` with media already resolved at its temperature.
pub fn run_study_with(study: &StudyFile, media: &Media) -> Result<StudyResult> {
    run_study_cached(study, media, &CoefficientCache::default())
}

/// One cached sphere, filled by the first thread that asks for it.
type CacheSlot = Mutex<Option<Arc<MieAmplitudes>>>;

/// Mie coefficients computed once per (x, m) and shared by the panels, lights and sweep points
/// that need them (thread-safe: two threads asking for the same sphere compute it once).
#[derive(Default)]
pub struct CoefficientCache {
    entries: Mutex<HashMap<[u64; 3], Arc<CacheSlot>>>,
    computed: AtomicUsize,
}

impl CoefficientCache {
    /// The Mie amplitudes of (x, m) with the default term rule, computed on first use.
    pub fn get(&self, x: f64, m: Complex64) -> Result<Arc<MieAmplitudes>> {
        let key = [x.to_bits(), m.re.to_bits(), m.im.to_bits()];
        let entry = {
            let mut map = self.entries.lock().unwrap_or_else(|e| e.into_inner());
            map.entry(key).or_default().clone()
        };
        let mut slot = entry.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(mie) = slot.as_ref() {
            return Ok(mie.clone());
        }
        let mie = Arc::new(MieAmplitudes::new(x, m, TermRule::default())?);
        self.computed.fetch_add(1, Ordering::Relaxed);
        *slot = Some(mie.clone());
        Ok(mie)
    }

    /// How many coefficient sets were computed (not taken from the cache).
    pub fn computed(&self) -> usize {
        self.computed.load(Ordering::Relaxed)
    }
}

/// [`run_study_with`] taking the Mie coefficients from `cache`.
pub fn run_study_cached(
    study: &StudyFile,
    media: &Media,
    cache: &CoefficientCache,
) -> Result<StudyResult> {
    run_study_tracked(study, media, cache, &crate::progress::Silent)
}

/// [`run_study_cached`] reporting every panel's amplitude evaluations (the Mie image and each
/// order's) to `progress` ([`crate::glare::glare_image_tracked`]).
pub fn run_study_tracked(
    study: &StudyFile,
    media: &Media,
    cache: &CoefficientCache,
    progress: &dyn crate::progress::Progress,
) -> Result<StudyResult> {
    study.validate()?;
    let rel = media.relative_index(study.temperature_c, study.wavelength_nm)?;
    let x = size_parameter(study.diameter_mm, study.wavelength_nm, rel.n_surrounding.re)?;
    let m = rel.m_relative;
    let mie = cache.get(x, m)?;
    let mie = mie.as_ref();
    let w = study.w.grid()?;
    let panels: Vec<PanelResult> = study
        .panel
        .par_iter()
        .enumerate()
        .map(|(i, spec)| run_panel(study, spec, i, (x, m, mie), &w, progress))
        .collect::<Result<_>>()?;
    Ok(StudyResult {
        name: study.name.clone(),
        title: study.title.clone().unwrap_or_else(|| study.name.clone()),
        diameter_mm: study.diameter_mm,
        wavelength_nm: study.wavelength_nm,
        x,
        m_relative: [m.re, m.im],
        index_model: rel.model,
        half_aperture_deg: study.half_aperture_deg,
        mie_terms: mie.coefficients().a().len(),
        visibility_threshold: study.visibility_threshold,
        panels,
    })
}

fn run_panel(
    study: &StudyFile,
    spec: &PanelSpec,
    index: usize,
    (x, m, mie): (f64, Complex64, &MieAmplitudes),
    w: &[f64],
    progress: &dyn crate::progress::Progress,
) -> Result<PanelResult> {
    let start = Instant::now();
    let lens = Lens::HalfAngleDeg(study.half_aperture_deg);
    let mut setup = ImageSetup::new(x, spec.theta0_deg, lens);
    setup.w = w.to_vec();
    setup.tolerance = study.tolerance;
    let total = glare_image_tracked(&setup, mie, progress)?;
    let total_peak = total.intensity().iter().fold(0.0f64, |a, v| a.max(*v));
    // each order to the tolerance of the total image's peak, not of its own
    let mut order_setup = setup.clone();
    order_setup.reference_intensity = Some(total_peak.max(f64::MIN_POSITIVE));
    let shown = spec.orders.clone().unwrap_or_else(|| study.orders.clone());
    let imaged = study.imaged_orders(&shown);
    let criteria = PeakCriteria {
        relative_floor: study.peak_floor,
        min_separation: study.peak_separation,
    };
    let order_criteria = PeakCriteria {
        relative_floor: ORDER_PEAK_FLOOR,
        min_separation: study.peak_separation,
    };
    let pmax = imaged.iter().copied().max().unwrap_or(0);
    let go_options = GoOptions {
        pmax: pmax as u32,
        ..GoOptions::default()
    };
    let sweep = go_sweep(m.re, spec.theta0_deg, total.window_deg(), &go_options)?;
    let at_theta0 = go::glare_points(m.re, spec.theta0_deg, &go_options)?;
    let mut orders = Vec::with_capacity(imaged.len());
    let mut max_order_error = 0.0f64;
    // All imaged orders from one pass of the shared Debye kernel per node set.
    let components = DebyeComponents::new(
        mie.coefficients(),
        imaged.iter().map(|&p| Component::Order(p)).collect(),
    )?;
    for (k, &p) in imaged.iter().enumerate() {
        let image = glare_image_tracked(&order_setup, &components.view(k)?, progress)?;
        max_order_error = max_order_error.max(image.relative_error_estimate());
        let (imax, peak_intensity) =
            image
                .intensity()
                .iter()
                .copied()
                .enumerate()
                .fold(
                    (0, 0.0f64),
                    |acc, (i, v)| if v > acc.1 { (i, v) } else { acc },
                );
        let peaks = find_peaks(w, image.intensity(), &order_criteria)?
            .into_iter()
            .map(|pk| (pk.w, pk.intensity))
            .collect();
        let rainbow = go::rainbow(p as u32, m.re)?
            .filter(|r| r.theta_deg >= total.window_deg().0 && r.theta_deg <= total.window_deg().1);
        orders.push(OrderResult {
            p,
            peak_w: w[imax],
            peak_intensity,
            relative_peak: 0.0,
            visible: false,
            peaks,
            quadrature_points: image.quadrature_points(),
            intensity: image.intensity().to_vec(),
            go: GoOrder {
                at_theta0: at_theta0
                    .iter()
                    .filter(|g| g.p as usize == p)
                    .map(|g| GoPoint {
                        w: g.w,
                        q: g.q,
                        relative_intensity: g.relative_intensity,
                        visible: g.visible,
                        divergent: g.divergent,
                    })
                    .collect(),
                sweep_ranges: sweep.get(p).cloned().unwrap_or_default(),
                rainbow_in_window_deg: rainbow.map(|r| r.theta_deg),
                rainbow_w_in_window: rainbow.map(|r| r.w),
            },
        });
    }
    let brightest = orders.iter().fold(0.0f64, |a, o| a.max(o.peak_intensity));
    for o in &mut orders {
        o.relative_peak = if brightest > 0.0 {
            o.peak_intensity / brightest
        } else {
            0.0
        };
        o.visible = o.relative_peak >= study.visibility_threshold;
    }
    let labelled: Vec<(usize, &[f64])> = orders
        .iter()
        .map(|o| (o.p, o.intensity.as_slice()))
        .collect();
    let peaks = attribute_peaks(w, total.intensity(), &labelled, &criteria)?
        .into_iter()
        .map(|pk| PanelPeak {
            w: pk.w,
            intensity: pk.intensity,
            relative: if total_peak > 0.0 {
                pk.intensity / total_peak
            } else {
                0.0
            },
            p: pk.p,
        })
        .collect();
    Ok(PanelResult {
        label: spec
            .label
            .clone()
            .unwrap_or_else(|| panel_letter(index).to_string()),
        theta0_deg: spec.theta0_deg,
        window_deg: total.window_deg(),
        w: w.to_vec(),
        intensity: total.intensity().to_vec(),
        peaks,
        orders,
        shown_orders: shown,
        quadrature_points: total.quadrature_points(),
        error_estimate: total.error_estimate(),
        relative_error_estimate: total.relative_error_estimate(),
        max_order_relative_error_estimate: max_order_error,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

fn panel_letter(i: usize) -> char {
    (b'a' + (i % 26) as u8) as char
}

/// Per order p (index), the w intervals that the GO glare points of p sweep over the window.
fn go_sweep(
    m: f64,
    theta0_deg: f64,
    window_deg: (f64, f64),
    options: &GoOptions,
) -> Result<Vec<Vec<(f64, f64)>>> {
    let (a, b) = window_deg;
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); options.pmax as usize + 1];
    let mut thetas: Vec<f64> = (0..SWEEP_SAMPLES)
        .map(|k| a + (b - a) * k as f64 / (SWEEP_SAMPLES - 1) as f64)
        .collect();
    thetas.push(theta0_deg);
    for theta in thetas {
        for g in go::glare_points(m, theta, options)? {
            values[g.p as usize].push(g.w);
        }
    }
    // a rainbow inside the window: both branches reach its w (the sampling only approaches it)
    for rainbow in go::rainbows(m, options.pmax)? {
        if rainbow.theta_deg >= a && rainbow.theta_deg <= b {
            values[rainbow.p as usize].push(rainbow.w);
        }
    }
    Ok(values
        .into_iter()
        .map(|mut v| {
            v.retain(|w| w.is_finite());
            v.sort_by(f64::total_cmp);
            let mut ranges: Vec<(f64, f64)> = Vec::new();
            for w in v {
                match ranges.last_mut() {
                    Some(last) if w - last.1 <= SWEEP_GAP => last.1 = w,
                    _ => ranges.push((w, w)),
                }
            }
            ranges
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p0_sweep_is_cos_half_theta_over_the_window() {
        // paper Eq. 3 for p = 0: w = cos(θ/2), monotonic in θ, one range
        let m = 1.3317;
        let options = GoOptions {
            pmax: 3,
            ..GoOptions::default()
        };
        let (a, b) = (101.4, 108.6);
        let sweep = go_sweep(m, 105.0, (a, b), &options).unwrap();
        assert_eq!(sweep[0].len(), 1);
        let (lo, hi) = sweep[0][0];
        assert!((lo - (b.to_radians() / 2.0).cos()).abs() < 1e-12);
        assert!((hi - (a.to_radians() / 2.0).cos()).abs() < 1e-12);
        // p = 1 has no ray beyond its edge ray 2 arccos(1/m) ≈ 82.6°; p = 2 none below 137.7°
        assert!(sweep[1].is_empty() && sweep[2].is_empty());
    }

    #[test]
    fn sweep_reaches_the_rainbow_point() {
        // a window across the p = 2 rainbow: both branches meet at w_r = sqrt((4 − m²)/3)
        let m = 1.3317f64;
        let options = GoOptions {
            pmax: 2,
            ..GoOptions::default()
        };
        let rainbow = go::rainbow(2, m).unwrap().unwrap();
        let window = (rainbow.theta_deg - 1.0, rainbow.theta_deg + 1.0);
        let sweep = go_sweep(m, rainbow.theta_deg, window, &options).unwrap();
        assert_eq!(sweep[2].len(), 1);
        let (lo, hi) = sweep[2][0];
        let w_r = -((4.0 - m * m) / 3.0).sqrt();
        assert!(lo < w_r && w_r < hi, "{lo} {w_r} {hi}");
    }
}
