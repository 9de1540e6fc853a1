//! Convergence studies: error against the number of terms (Lorenz–Mie) and against quadrature
//! points, Debye orders and wavelength samples (the glare-point image), each with its run
//! time, so a user can pick speed or accuracy knowingly.
//!
//! Errors are taken against a converged reference computed here: more Mie terms; a quadrature
//! refined to 1e-10 and then doubled; the Mie image for the orders; the finest spectral rule.

use super::cost::CostEstimate;
use crate::debye::Component;
use crate::error::Result;
use crate::glare::{glare_image, DebyeAmplitudes, GlareImage, ImageSetup, Lens, MieAmplitudes};
use crate::hierarchy::{Model, COSTS};
use crate::mie::{self, TermRule};
use crate::progress::{Progress, Silent};
use crate::scene::Media;
use crate::spectrum::{SpectralCurve, SpectralWeight};
use crate::GlareError;
use num_complex::Complex64;
use serde::Serialize;
use std::time::Instant;

/// One truncation of the Mie series.
#[derive(Debug, Clone, Serialize)]
pub struct MiePoint {
    pub terms: usize,
    /// max_θ |S − S_ref| / max_θ |S_ref| for S1 and S2.
    pub error_s1: f64,
    pub error_s2: f64,
    /// max over angles and S1, S2 of |S − S_ref| / |S_ref| (dim angles dominate).
    pub error_pointwise: f64,
    /// Coefficients + amplitudes at the angles, best of 3 runs.
    pub time_s: f64,
}

/// Error of S1, S2 against the number of terms.
#[derive(Debug, Clone, Serialize)]
pub struct MieConvergence {
    pub x: f64,
    pub m: [f64; 2],
    pub angles: usize,
    pub wiscombe_terms: usize,
    pub default_terms: usize,
    pub reference_terms: usize,
    pub points: Vec<MiePoint>,
}

fn pointwise_error(s: &[Complex64], s_ref: &[Complex64]) -> f64 {
    s.iter()
        .zip(s_ref)
        .filter(|(_, b)| b.norm() > 0.0)
        .map(|(a, b)| (a - b).norm() / b.norm())
        .fold(0.0, f64::max)
}

fn relative_max_error(s: &[Complex64], s_ref: &[Complex64]) -> f64 {
    let peak = s_ref.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let worst = s
        .iter()
        .zip(s_ref)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    if peak > 0.0 {
        worst / peak
    } else {
        worst
    }
}

/// Extra terms of the reference beyond the default (full-precision) cut: 10 x^{1/3} + 30.
fn reference_extra_terms(x: f64) -> usize {
    (10.0 * x.cbrt()) as usize + 30
}

/// Runs of the timing (best of this many: the machine may be shared, single runs are noisy).
const TIMING_RUNS: usize = 3;

/// The term counts tried: a quarter of the `points` (3…400) where the series has not started to
/// converge (0.8x … x), the rest from x to the reference `n_ref`, where the error falls by 20
/// orders within ~10 x^{1/3} terms; plus Wiscombe's and the default count.
fn term_counts(
    x: f64,
    points: usize,
    n_wiscombe: usize,
    n_default: usize,
    n_ref: usize,
) -> Vec<usize> {
    let points_wanted = points.clamp(3, 400);
    let n_lo = ((0.8 * x) as usize).clamp(1, n_ref);
    let n_mid = (x as usize).clamp(n_lo, n_ref);
    let coarse = points_wanted / 4;
    let fine = points_wanted - coarse;
    let mut counts: Vec<usize> = (0..coarse)
        .map(|i| n_lo + (n_mid - n_lo) * i / coarse.max(1))
        .chain((0..fine).map(|i| n_mid + (n_ref - n_mid) * i / (fine - 1).max(1)))
        .map(|n| n.clamp(1, n_ref))
        .collect();
    counts.extend([n_wiscombe.min(n_ref), n_default.min(n_ref)]);
    counts.sort_unstable();
    counts.dedup();
    counts
}

/// What [`mie_convergence`] will cost: the reference and [`TIMING_RUNS`] runs of every term
/// count at `angles` angles (the default cut taken as Wiscombe's N + 10 x^{1/3}, not computed).
pub fn mie_convergence_estimate(x: f64, angles: usize, points: usize) -> Result<CostEstimate> {
    crate::error::require_positive("x", x)?;
    let n_wiscombe = mie::wiscombe_terms(x);
    let n_default = n_wiscombe + (10.0 * x.cbrt()) as usize;
    let n_ref = n_default + reference_extra_terms(x);
    let counts = term_counts(x, points, n_wiscombe, n_default, n_ref);
    let threads = rayon::current_num_threads().max(1) as f64;
    let run = |n: usize| COSTS.series_seconds(Model::Mie, n, angles, threads);
    let seconds =
        2.0 * run(n_ref) + TIMING_RUNS as f64 * counts.iter().map(|&n| run(n)).sum::<f64>();
    Ok(CostEstimate {
        estimated_s: seconds,
        basis: format!(
            "{} term counts × {TIMING_RUNS} runs of ≤ {n_ref} terms at {angles} angles; \
             hierarchy::COSTS on {threads} threads",
            counts.len()
        ),
        cheaper: vec![
            "fewer --points".into(),
            "fewer --angles".into(),
            "a smaller x".into(),
        ],
    })
}

/// The Mie study at `angles_deg` with about `points` term counts (clamped to 3…400).
pub fn mie_convergence(
    x: f64,
    m: Complex64,
    angles_deg: &[f64],
    points: usize,
) -> Result<MieConvergence> {
    mie_convergence_tracked(x, m, angles_deg, points, &Silent)
}

/// [`mie_convergence`] reporting the terms it sums (every run of every count) to `progress`.
pub fn mie_convergence_tracked(
    x: f64,
    m: Complex64,
    angles_deg: &[f64],
    points: usize,
    progress: &dyn Progress,
) -> Result<MieConvergence> {
    // Reference: the default (full-precision) cut plus 10 x^{1/3} + 30 more terms.
    let default_c = mie::coefficients(x, m, TermRule::default())?;
    let n_default = default_c.terms();
    let n_wiscombe = default_c.wiscombe_terms();
    let n_ref = n_default + reference_extra_terms(x);
    let reference = mie::coefficients(x, m, TermRule::Fixed(n_ref))?;
    let n_ref = reference.terms();
    let ref_amp = mie::amplitudes(&reference, angles_deg)?;
    let counts = term_counts(x, points, n_wiscombe, n_default, n_ref);
    progress.add_work((TIMING_RUNS * counts.iter().sum::<usize>()) as u64);
    let mut out = Vec::with_capacity(counts.len());
    for &n in &counts {
        let mut time_s = f64::INFINITY;
        let mut run = None;
        for _ in 0..TIMING_RUNS {
            let t = Instant::now();
            let c = mie::coefficients(x, m, TermRule::Fixed(n))?;
            let amp = mie::amplitudes(&c, angles_deg)?;
            time_s = time_s.min(t.elapsed().as_secs_f64());
            run = Some((c, amp));
            progress.work_done(n as u64);
        }
        let Some((c, amp)) = run else { continue };
        out.push(MiePoint {
            terms: c.terms(),
            error_s1: relative_max_error(&amp.s1, &ref_amp.s1),
            error_s2: relative_max_error(&amp.s2, &ref_amp.s2),
            error_pointwise: pointwise_error(&amp.s1, &ref_amp.s1)
                .max(pointwise_error(&amp.s2, &ref_amp.s2)),
            time_s,
        });
    }
    Ok(MieConvergence {
        x,
        m: [m.re, m.im],
        angles: angles_deg.len(),
        wiscombe_terms: n_wiscombe,
        default_terms: n_default,
        reference_terms: n_ref,
        points: out,
    })
}

/// FWHM of the default LED of the spectral sweep (Ohno 2005 model), nm.
pub const DEFAULT_LED_FWHM_NM: f64 = 20.0;

/// The LED of the spectral sweep and the line that describes it: a measured curve (CSV
/// `wavelength_nm,value`) or the Ohno (2005) model centred on `peak_nm` with `fwhm_nm`.
pub fn led_spectrum(
    csv: Option<&std::path::Path>,
    peak_nm: f64,
    fwhm_nm: f64,
) -> Result<(SpectralCurve, String)> {
    Ok(match csv {
        Some(path) => (
            SpectralCurve::from_csv_file(path)?,
            path.display().to_string(),
        ),
        None => (
            SpectralCurve::led_ohno(peak_nm, fwhm_nm)?,
            format!("LED (Ohno 2005) {peak_nm} nm, FWHM {fwhm_nm} nm"),
        ),
    })
}

/// What the image study varies around.
#[derive(Debug, Clone)]
pub struct ImageConvergenceRequest {
    pub theta_deg: f64,
    pub diameter_mm: f64,
    pub wavelength_nm: f64,
    pub medium: String,
    pub surrounding: String,
    pub temperature_c: f64,
    pub half_aperture_deg: f64,
    pub w: Vec<f64>,
    /// Partial sums p = 0…P up to this P.
    pub max_order: usize,
    /// The LED of the spectral sweep (an Ohno 2005 model or a measured curve).
    pub spectrum: SpectralCurve,
    /// Finest spectral rule (2^k + 1 samples, 5…1025): the reference.
    pub max_wavelengths: usize,
}

/// One run of a sweep: quadrature points, orders P, or wavelength samples.
#[derive(Debug, Clone, Serialize)]
pub struct ConvergencePoint {
    pub n: usize,
    pub error: f64,
    pub time_s: f64,
}

/// The default run (tolerance 1e-6) against the reference.
#[derive(Debug, Clone, Serialize)]
pub struct DefaultRun {
    pub quadrature_points: usize,
    pub error: f64,
    pub error_estimate: f64,
    pub time_s: f64,
}

/// Error of the glare-point image against quadrature points, orders and wavelength samples.
#[derive(Debug, Clone, Serialize)]
pub struct ImageConvergence {
    pub theta_deg: f64,
    pub x: f64,
    pub m: [f64; 2],
    pub index_model: String,
    pub mie_terms: usize,
    pub half_aperture_deg: f64,
    pub panel_order: usize,
    pub quadrature: Vec<ConvergencePoint>,
    pub orders: Vec<ConvergencePoint>,
    pub wavelengths: Vec<ConvergencePoint>,
    pub default_run: DefaultRun,
    pub reference_quadrature_points: usize,
    pub reference_panels: usize,
    pub reference_wavelengths: usize,
    /// Share of the LED weight trimmed off its tails before sampling.
    pub spectral_trimmed_fraction: f64,
}

/// Spectral weight below this share of ∫ w dλ is trimmed off the tails before sampling.
const SPECTRAL_TRIM: f64 = 1e-4;

/// max_w |I − I_ref| / max_w I_ref.
fn relative_error(i: &[f64], reference: &[f64]) -> f64 {
    let max = reference.iter().fold(0.0f64, |a, v| a.max(*v));
    let diff = i
        .iter()
        .zip(reference)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    if max > 0.0 {
        diff / max
    } else {
        diff
    }
}

fn timed<T>(f: impl FnOnce() -> Result<T>) -> Result<(T, f64)> {
    let start = Instant::now();
    let value = f()?;
    Ok((value, start.elapsed().as_secs_f64()))
}

/// The image study of `request`.
pub fn image_convergence(request: &ImageConvergenceRequest) -> Result<ImageConvergence> {
    image_convergence_tracked(request, &Silent)
}

/// Quadrature panels of the sweep, from `adaptive / 12` up to 1.5 × `adaptive` by steps of 4/3.
fn panel_sweep(adaptive: usize) -> Vec<usize> {
    let mut out = Vec::new();
    let mut panels = (adaptive / 12).max(1);
    while 2 * panels <= 3 * adaptive {
        out.push(panels);
        panels = (panels * 4).div_ceil(3).max(panels + 1);
    }
    out
}

/// Checks the request and returns (levels of the spectral rule, media, x, m, setup).
fn image_study_setup(
    request: &ImageConvergenceRequest,
) -> Result<(
    usize,
    Media,
    f64,
    crate::medium::RelativeIndexValue,
    ImageSetup,
)> {
    let lens = Lens::HalfAngleDeg(request.half_aperture_deg);
    lens.half_angle_rad()?;
    if request.max_order > super::MAX_STUDY_ORDER {
        return Err(GlareError::invalid(
            "max-order",
            request.max_order,
            format!("0..={}", super::MAX_STUDY_ORDER),
        ));
    }
    let levels = match request.max_wavelengths.checked_sub(1) {
        Some(n) if n >= 4 && n.is_power_of_two() && n <= 1024 => n.trailing_zeros() as usize,
        _ => {
            return Err(GlareError::invalid(
                "max-wavelengths",
                request.max_wavelengths,
                "2^k + 1 with 5 ≤ it ≤ 1025 (the finest rule is the reference)",
            ))
        }
    };
    let t = request.temperature_c;
    let media = Media::resolve(&request.medium, &request.surrounding, &[t])?;
    let rel = media.relative_index(t, request.wavelength_nm)?;
    let x = crate::units::size_parameter(
        request.diameter_mm,
        request.wavelength_nm,
        rel.n_surrounding.re,
    )?;
    let mut setup = ImageSetup::new(x, request.theta_deg, lens);
    setup.w = request.w.clone();
    crate::glare::initial_quadrature(&setup)?;
    Ok((levels, media, x, rel, setup))
}

/// What [`image_convergence`] will cost: the quadrature sweep (a run refined to 1e-10, its
/// doubled reference, the fixed-panel runs and the default run), one Debye image per order and
/// one Mie image per wavelength of the finest spectral rule (the adaptive runs taken at their
/// first rule).
pub fn image_convergence_estimate(request: &ImageConvergenceRequest) -> Result<CostEstimate> {
    let (levels, _, x, _, setup) = image_study_setup(request)?;
    let points_at = |tolerance: f64| -> Result<(usize, usize)> {
        let mut s = setup.clone();
        s.tolerance = tolerance;
        let (panels, points, _) = crate::glare::initial_quadrature(&s)?;
        Ok((panels, points))
    };
    let (adaptive, fine_points) = points_at(1e-10)?;
    let (_, default_points) = points_at(setup.tolerance)?;
    let (_, study_points) = points_at(1e-8)?;
    let sweep = panel_sweep(adaptive);
    let sweep_points: usize = sweep.iter().map(|p| p * setup.panel_order).sum();
    let threads = rayon::current_num_threads().max(1) as f64;
    let terms = mie::wiscombe_terms(x);
    let mie_images = |points: usize| COSTS.series_seconds(Model::Mie, terms, points, threads);
    let wavelengths = (1usize << levels) + 1;
    let orders = request.max_order + 1;
    let seconds = mie_images(3 * fine_points + sweep_points + default_points)
        + COSTS.seconds(Model::DebyeOrder, x, 0)
        + orders as f64 * COSTS.series_seconds(Model::DebyeOrder, terms, study_points, threads)
        + wavelengths as f64 * mie_images(study_points);
    Ok(CostEstimate {
        estimated_s: seconds,
        basis: format!(
            "{} quadrature runs, {orders} Debye orders and {wavelengths} wavelengths, images of \
             {study_points}…{} angles × {terms} terms; hierarchy::COSTS on {threads} threads",
            sweep.len() + 3,
            2 * fine_points
        ),
        cheaper: vec![
            "fewer --max-wavelengths (the finest spectral rule)".into(),
            "a lower --max-order".into(),
            "a narrower --w-range, a smaller lens or drop".into(),
        ],
    })
}

/// [`image_convergence`] reporting the images it computes (one unit per image) to `progress`.
pub fn image_convergence_tracked(
    request: &ImageConvergenceRequest,
    progress: &dyn Progress,
) -> Result<ImageConvergence> {
    let (levels, media, x, rel, setup) = image_study_setup(request)?;
    let t = request.temperature_c;
    let mie = MieAmplitudes::new(x, rel.m_relative, TermRule::default())?;
    let w_len = setup.w.len();
    // the adaptive run and its doubled reference; the rest is added once their size is known
    progress.add_work(2);

    // 1. quadrature: fixed panel counts against a run refined to 1e-10 and then doubled
    let mut fine = setup.clone();
    fine.tolerance = 1e-10;
    let adaptive = glare_image(&fine, &mie)?;
    progress.work_done(1);
    fine.fixed_panels = Some(2 * adaptive.panels());
    let reference = glare_image(&fine, &mie)?;
    progress.work_done(1);
    let sweep = panel_sweep(adaptive.panels());
    let nodes_total = (1usize << levels) + 1;
    progress.add_work((sweep.len() + 1 + request.max_order + 1 + nodes_total) as u64);
    let mut quadrature = Vec::new();
    for panels in sweep {
        let mut s = setup.clone();
        s.fixed_panels = Some(panels);
        let (img, time_s) = timed(|| glare_image(&s, &mie))?;
        progress.work_done(1);
        quadrature.push(ConvergencePoint {
            n: img.quadrature_points(),
            error: relative_error(img.intensity(), reference.intensity()),
            time_s,
        });
    }
    let (default_img, default_t) = timed(|| glare_image(&setup, &mie))?;
    progress.work_done(1);

    // 2. Debye orders: images are linear in S, so the partial sum p ≤ P is Σ of per-order amplitudes
    let mut order_setup = setup.clone();
    order_setup.tolerance = 1e-8;
    order_setup.reference_intensity = Some(
        reference
            .intensity()
            .iter()
            .fold(f64::MIN_POSITIVE, |a, v| a.max(*v)),
    );
    let debye = DebyeAmplitudes::new(mie.coefficients(), Component::Order(0))?;
    let mut sum_par = vec![Complex64::new(0.0, 0.0); w_len];
    let mut sum_perp = sum_par.clone();
    let mut orders = Vec::new();
    let mut elapsed = 0.0;
    for p in 0..=request.max_order {
        let source = debye.with_component(Component::Order(p))?;
        let (img, t): (GlareImage, f64) = timed(|| glare_image(&order_setup, &source))?;
        progress.work_done(1);
        elapsed += t;
        for k in 0..w_len {
            sum_par[k] += img.amplitude_par()[k];
            sum_perp[k] += img.amplitude_perp()[k];
        }
        let intensity: Vec<f64> = sum_par
            .iter()
            .zip(&sum_perp)
            .map(|(a, b)| 0.5 * (a.norm_sqr() + b.norm_sqr()))
            .collect();
        orders.push(ConvergencePoint {
            n: p,
            error: relative_error(&intensity, reference.intensity()),
            time_s: elapsed,
        });
    }

    // 3. wavelength samples: nested uniform rules on the LED weight; the finest is the reference
    let (weight, dropped) =
        SpectralWeight::product(&[&request.spectrum])?.trimmed(SPECTRAL_TRIM)?;
    let finest = 1usize << levels;
    let (nodes, _) = weight.rule(finest)?;
    let mut spectral_setup = setup.clone();
    spectral_setup.tolerance = 1e-8;
    let mut per_node: Vec<(Vec<f64>, f64)> = Vec::with_capacity(nodes.len());
    for &lambda in &nodes {
        per_node.push(timed(|| {
            let r = media.relative_index(t, lambda)?;
            let xl = crate::units::size_parameter(request.diameter_mm, lambda, r.n_surrounding.re)?;
            let source = MieAmplitudes::new(xl, r.m_relative, TermRule::default())?;
            let mut s = spectral_setup.clone();
            s.x = xl;
            Ok(glare_image(&s, &source)?.intensity().to_vec())
        })?);
        progress.work_done(1);
    }
    let level_image = |intervals: usize| -> Result<(Vec<f64>, f64)> {
        let (_, weights) = weight.rule(intervals)?;
        let stride = finest / intervals;
        let norm: f64 = weights.iter().sum();
        let mut sum = vec![0.0; w_len];
        let mut time = 0.0;
        for (j, wt) in weights.iter().enumerate() {
            let (img, t) = &per_node[j * stride];
            time += t;
            for (s, v) in sum.iter_mut().zip(img) {
                *s += wt * v / norm;
            }
        }
        Ok((sum, time))
    };
    let (spectral_reference, _) = level_image(finest)?;
    let mut wavelengths = Vec::new();
    for k in 1..levels {
        let intervals = 1usize << k;
        let (img, time_s) = level_image(intervals)?;
        wavelengths.push(ConvergencePoint {
            n: intervals + 1,
            error: relative_error(&img, &spectral_reference),
            time_s,
        });
    }
    Ok(ImageConvergence {
        theta_deg: request.theta_deg,
        x,
        m: [rel.m_relative.re, rel.m_relative.im],
        index_model: rel.model,
        mie_terms: mie.coefficients().a().len(),
        half_aperture_deg: request.half_aperture_deg,
        panel_order: reference.panel_order(),
        quadrature,
        orders,
        wavelengths,
        default_run: DefaultRun {
            quadrature_points: default_img.quadrature_points(),
            error: relative_error(default_img.intensity(), reference.intensity()),
            error_estimate: default_img.relative_error_estimate(),
            time_s: default_t,
        },
        reference_quadrature_points: reference.quadrature_points(),
        reference_panels: 2 * adaptive.panels(),
        reference_wavelengths: finest + 1,
        spectral_trimmed_fraction: dropped,
    })
}
