//! `glare orders`: the GO glare points of every order at one angle or over a range, and the
//! wave-optics answer beside them — the glare-point image of each Debye order through the lens
//! (paper Eq. 4), ranked by its peak — with where and why the two disagree.

use super::{AngleGlarePoints, OrderResult, PanelPeak, StudyFile};
use crate::error::Result;
use crate::go::{self, GlarePoint, GoOptions, Rainbow};
use crate::scene::{limits, Media};
use crate::GlareError;
use rayon::prelude::*;
use serde::Serialize;

/// Highest order the wave answer images (one quadrature per order).
pub const WAVE_PMAX: u32 = super::MAX_STUDY_ORDER as u32;

/// The model line of a GO answer.
pub fn go_model(options: &GoOptions, index_model: &str) -> String {
    format!(
        "geometrical optics by Debye order (paper Eqs. 1-3; intensity = Fresnel factors × \
         divergence factor, van de Hulst 1981 §12.3, |S_p|² ≈ x²·intensity); pmax = {}, \
         divergent within {}° of a rainbow or 0°/180°; m from {index_model}",
        options.pmax, options.divergence_tolerance_deg
    )
}

/// The real relative index GO uses, and where it came from: `index` given directly, or m at
/// the vacuum wavelength for the named media (Im m is ignored by GO and the model says so).
pub fn go_index(
    index: Option<f64>,
    wavelength_nm: Option<f64>,
    medium: &str,
    surrounding: &str,
    temperature_c: f64,
) -> Result<(f64, String)> {
    if let Some(m) = index {
        crate::error::require_positive("index", m)?;
        if m == 1.0 {
            return Err(GlareError::invalid(
                "index",
                m,
                "a relative index ≠ 1 (a sphere of m = 1 does not scatter)",
            ));
        }
        return Ok((m, "given relative index".to_string()));
    }
    let Some(wl) = wavelength_nm else {
        return Err(GlareError::invalid(
            "wavelength",
            "(missing)",
            "--wavelength NM (vacuum, nm) or --index M",
        ));
    };
    crate::error::require_positive("wavelength", wl)?;
    let rel =
        Media::resolve(medium, surrounding, &[temperature_c])?.relative_index(temperature_c, wl)?;
    let m = rel.m_relative.re;
    if m == 1.0 {
        return Err(GlareError::invalid(
            "m_relative",
            m,
            "a relative index ≠ 1: particle and surrounding have the same index",
        ));
    }
    let mut model = format!("{} at {wl} nm (vacuum)", rel.model);
    if rel.m_relative.im != 0.0 {
        model.push_str(&format!(
            "; GO uses Re(m), Im(m) = {:e} ignored",
            rel.m_relative.im
        ));
    }
    Ok((m, model))
}

/// The GO glare points at every angle of `thetas` (rayon over angles).
pub fn go_over_angles(
    m: f64,
    thetas: &[f64],
    options: &GoOptions,
) -> Result<Vec<AngleGlarePoints>> {
    go_over_angles_tracked(m, thetas, options, &crate::progress::Silent)
}

/// [`go_over_angles`] reporting each finished angle (one unit) to `progress`.
pub fn go_over_angles_tracked(
    m: f64,
    thetas: &[f64],
    options: &GoOptions,
    progress: &dyn crate::progress::Progress,
) -> Result<Vec<AngleGlarePoints>> {
    progress.add_work(thetas.len() as u64);
    thetas
        .par_iter()
        .map(|&t| {
            let points = AngleGlarePoints::new(t, go::glare_points(m, t, options)?);
            progress.work_done(1);
            Ok(points)
        })
        .collect()
}

/// Default step of `glare orders --theta-range START:STOP`, degrees.
pub const RANGE_STEP_DEG: f64 = 0.25;

/// Seconds per angle of writing the `--theta-range --json` answer (~10 glare points per angle,
/// streamed): `glare orders --theta-range 0:180:0.001` took 12.8 s with `--json` and 6.0 s
/// for the table on an Intel Xeon @ 2.00 GHz, 2 cores (180 001 angles).
pub const RANGE_JSON_S_PER_ANGLE: f64 = 4e-5;

/// The GO answer over a range of angles, as `glare orders --theta-range` reports it.
#[derive(Debug, Clone, Serialize)]
pub struct OrdersOverRange {
    pub m_relative: f64,
    pub threshold: f64,
    pub rainbows: Vec<Rainbow>,
    pub results: Vec<GlarePointsAt>,
}

/// The glare points at one angle, with the index they were computed for.
#[derive(Debug, Clone, Serialize)]
pub struct GlarePointsAt {
    pub theta_deg: f64,
    pub m_relative: f64,
    pub glare_points: Vec<GlarePoint>,
}

impl OrdersOverRange {
    /// GO at every angle of `thetas` plus the rainbows of orders up to `options.pmax`.
    pub fn compute(m: f64, thetas: &[f64], options: &GoOptions) -> Result<OrdersOverRange> {
        Self::compute_tracked(m, thetas, options, &crate::progress::Silent)
    }

    /// What the answer at `angles` angles costs: the GO search at each (all orders up to pmax =
    /// 10, [`super::plan::GO_CALL_S`], on the worker threads) and, with `json`, writing it.
    pub fn estimate(angles: usize, json: bool) -> super::cost::CostEstimate {
        let output = if json { RANGE_JSON_S_PER_ANGLE } else { 0.0 };
        let threads = rayon::current_num_threads().max(1) as f64;
        super::cost::CostEstimate {
            // the angles run in parallel; the output is written by one thread
            estimated_s: angles as f64 * (super::plan::GO_CALL_S / threads + output),
            basis: format!(
                "GO glare points at {angles} angles{}",
                if json { ", as JSON" } else { "" }
            ),
            cheaper: vec![
                "a coarser --theta-range step".into(),
                "a narrower range".into(),
                "the table or --plot instead of --json".into(),
            ],
        }
    }

    /// [`OrdersOverRange::compute`] reporting each finished angle to `progress`.
    pub fn compute_tracked(
        m: f64,
        thetas: &[f64],
        options: &GoOptions,
        progress: &dyn crate::progress::Progress,
    ) -> Result<OrdersOverRange> {
        let results = go_over_angles_tracked(m, thetas, options, progress)?
            .into_iter()
            .map(|a| GlarePointsAt {
                theta_deg: a.theta_deg,
                m_relative: m,
                glare_points: a.glare_points,
            })
            .collect();
        Ok(OrdersOverRange {
            m_relative: m,
            threshold: options.threshold,
            rainbows: go::rainbows(m, options.pmax)?,
            results,
        })
    }

    /// The angles with their points, as the orders map takes them.
    pub fn angle_points(&self) -> Vec<AngleGlarePoints> {
        self.results
            .iter()
            .map(|r| AngleGlarePoints::new(r.theta_deg, r.glare_points.clone()))
            .collect()
    }
}

/// What the wave answer needs besides the angle: the drop, its media and the lens.
#[derive(Debug, Clone)]
pub struct WaveQuery {
    pub wavelength_nm: f64,
    pub diameter_mm: f64,
    pub half_aperture_deg: f64,
    pub medium: String,
    pub surrounding: String,
    pub temperature_c: f64,
    /// Orders 0..=pmax are imaged.
    pub pmax: u32,
    /// An order is visible when its image peak is ≥ this × the brightest order's.
    pub threshold: f64,
}

/// A local maximum of one order's image.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ImagePeak {
    pub w: f64,
    pub intensity: f64,
}

/// One order in the wave answer, GO beside it.
#[derive(Debug, Clone, Serialize)]
pub struct OrderComparison {
    pub p: usize,
    /// 1 = brightest image peak.
    pub rank: usize,
    pub peak_w: f64,
    pub peak_intensity: f64,
    pub relative_peak: f64,
    pub visible: bool,
    pub peaks: Vec<ImagePeak>,
    pub go_visible: bool,
    pub go_divergent: bool,
    /// GO positions of this order at θ.
    pub go_w: Vec<f64>,
    /// w intervals its GO points sweep while θ runs over the lens window.
    pub go_sweep_ranges: Vec<(f64, f64)>,
    pub rainbow_in_window_deg: Option<f64>,
    pub quadrature_points: usize,
    /// Why GO and the image disagree about this order; None when they agree.
    pub difference: Option<String>,
}

/// The wave-optics answer of `glare orders --wave`.
#[derive(Debug, Clone, Serialize)]
pub struct WaveComparison {
    pub theta_deg: f64,
    pub diameter_mm: f64,
    pub wavelength_nm: f64,
    pub half_aperture_deg: f64,
    pub x: f64,
    pub m_relative: [f64; 2],
    pub window_deg: (f64, f64),
    pub threshold: f64,
    /// Ranked by image peak, brightest first.
    pub orders: Vec<OrderComparison>,
    pub visible_orders: Vec<usize>,
    /// Peaks of the total (Mie) image, each with the order that dominates it.
    pub peaks: Vec<PanelPeak>,
    pub differences: Vec<String>,
    pub quadrature_points: usize,
    pub error_estimate: f64,
    pub relative_error_estimate: f64,
    pub model: String,
    pub elapsed_s: f64,
}

/// The one-panel study the wave answer at `theta_deg` runs (orders 0..=pmax attributed).
fn wave_spec(query: &WaveQuery, theta_deg: f64) -> Result<StudyFile> {
    if query.pmax > WAVE_PMAX {
        return Err(GlareError::invalid(
            "pmax",
            query.pmax,
            format!("0..={WAVE_PMAX} with --wave (one image per order)"),
        ));
    }
    limits::half_aperture_deg("half_aperture_deg", query.half_aperture_deg)?;
    let mut spec = StudyFile::with_defaults("orders", query.wavelength_nm, &[theta_deg]);
    spec.diameter_mm = query.diameter_mm;
    spec.half_aperture_deg = query.half_aperture_deg;
    spec.medium = query.medium.clone();
    spec.surrounding = query.surrounding.clone();
    spec.temperature_c = query.temperature_c;
    spec.orders = Vec::new();
    spec.attribution_orders = (0..=query.pmax as usize).collect();
    spec.visibility_threshold = query.threshold;
    spec.validate()?;
    Ok(spec)
}

/// What [`wave_comparison`] at `theta_deg` will cost (the study's estimate).
pub fn wave_estimate(query: &WaveQuery, theta_deg: f64) -> Result<super::cost::CostEstimate> {
    super::cost::estimate_study(&wave_spec(query, theta_deg)?)
}

/// Per-order glare images at θ (the study machinery, one panel), ranked by their peak, and
/// where they disagree with the GO points `go_points` at θ.
pub fn wave_comparison(
    query: &WaveQuery,
    theta_deg: f64,
    go_points: &[GlarePoint],
) -> Result<WaveComparison> {
    wave_comparison_tracked(query, theta_deg, go_points, &crate::progress::Silent)
}

/// [`wave_comparison`] reporting its images' amplitude evaluations to `progress`.
pub fn wave_comparison_tracked(
    query: &WaveQuery,
    theta_deg: f64,
    go_points: &[GlarePoint],
    progress: &dyn crate::progress::Progress,
) -> Result<WaveComparison> {
    let spec = wave_spec(query, theta_deg)?;
    let media = Media::resolve(&spec.medium, &spec.surrounding, &[spec.temperature_c])?;
    let result =
        super::run_study_tracked(&spec, &media, &super::CoefficientCache::default(), progress)?;
    let panel = &result.panels[0];
    let mut ranked: Vec<&OrderResult> = panel.orders.iter().collect();
    ranked.sort_by(|a, b| b.peak_intensity.total_cmp(&a.peak_intensity));

    let mut differences = Vec::new();
    let mut orders = Vec::new();
    for (rank, o) in ranked.iter().enumerate() {
        let go_here: Vec<&GlarePoint> = go_points.iter().filter(|g| g.p as usize == o.p).collect();
        let go_visible = go_here.iter().any(|g| g.visible);
        let go_divergent = go_here.iter().any(|g| g.divergent);
        let nearest_go = go_here
            .iter()
            .map(|g| g.w)
            .min_by(|a, b| (a - o.peak_w).abs().total_cmp(&(b - o.peak_w).abs()));
        let note = difference(
            o,
            go_visible,
            go_divergent,
            nearest_go,
            go_here.is_empty(),
            theta_deg,
        );
        if let Some(text) = &note {
            differences.push(text.clone());
        }
        orders.push(OrderComparison {
            p: o.p,
            rank: rank + 1,
            peak_w: o.peak_w,
            peak_intensity: o.peak_intensity,
            relative_peak: o.relative_peak,
            visible: o.visible,
            peaks: o
                .peaks
                .iter()
                .map(|&(w, intensity)| ImagePeak { w, intensity })
                .collect(),
            go_visible,
            go_divergent,
            go_w: go_here.iter().map(|g| g.w).collect(),
            go_sweep_ranges: o.go.sweep_ranges.clone(),
            rainbow_in_window_deg: o.go.rainbow_in_window_deg,
            quadrature_points: o.quadrature_points,
            difference: note,
        });
    }
    Ok(WaveComparison {
        theta_deg,
        diameter_mm: result.diameter_mm,
        wavelength_nm: result.wavelength_nm,
        half_aperture_deg: result.half_aperture_deg,
        x: result.x,
        m_relative: result.m_relative,
        window_deg: panel.window_deg,
        threshold: query.threshold,
        visible_orders: ranked.iter().filter(|o| o.visible).map(|o| o.p).collect(),
        orders,
        peaks: panel.peaks.clone(),
        differences,
        quadrature_points: panel.quadrature_points,
        error_estimate: panel.error_estimate,
        relative_error_estimate: panel.relative_error_estimate,
        model: format!(
            "van de Hulst–Wang glare image (paper Eq. 4) of each Debye order alone and of the total \
             (Lorenz–Mie, {} terms), unpolarized, w −1.2…1.2; an order is visible when its image \
             peak is ≥ threshold × the brightest order's; m = {}{:+}i from {}; quadrature tolerance \
             1e-6 of the total image's peak",
            result.mie_terms, result.m_relative[0], result.m_relative[1], result.index_model
        ),
        elapsed_s: panel.elapsed_s,
    })
}

/// Why GO and the image disagree about order `o`, or None when they agree.
fn difference(
    o: &OrderResult,
    go_visible: bool,
    go_divergent: bool,
    nearest_go: Option<f64>,
    no_go_ray: bool,
    theta: f64,
) -> Option<String> {
    let p = o.p;
    let rainbow = o.go.rainbow_in_window_deg;
    match (o.visible, go_visible) {
        (true, false) if no_go_ray && !o.go.sweep_ranges.is_empty() => Some(format!(
            "p = {p}: GO has no ray at θ = {theta}° itself, but the lens window reaches rays of \
             this order{}: the image shows it at w = {:+.3} ({:.2e} of the brightest)",
            rainbow
                .map(|r| format!(" beyond its rainbow at {r:.2}°"))
                .unwrap_or_default(),
            o.peak_w,
            o.relative_peak
        )),
        (true, false) if o.go.sweep_ranges.is_empty() => Some(format!(
            "p = {p}: no GO ray of this order reaches the lens, yet its image peaks at w = {:+.3} \
             ({:.2e} of the brightest; at the rim |w| ≈ 1: grazing rays and surface waves)",
            o.peak_w, o.relative_peak
        )),
        (true, false) => Some(format!(
            "p = {p}: GO calls it invisible at θ, the image shows it at w = {:+.3} ({:.2e} of the \
             brightest: the window collects brighter rays of this order{})",
            o.peak_w,
            o.relative_peak,
            rainbow
                .map(|r| format!(", near its rainbow at {r:.2}° inside the window"))
                .unwrap_or_default()
        )),
        (false, true) => Some(format!(
            "p = {p}: GO calls it visible{}, but its image peak is only {:.2e} of the brightest",
            if go_divergent {
                " (GO intensity divergent here)"
            } else {
                ""
            },
            o.relative_peak
        )),
        (true, true) => {
            let off = o.distance_to_sweep(o.peak_w);
            if let (Some(r), Some(w_go)) = (rainbow, nearest_go) {
                Some(format!(
                    "p = {p}: its rainbow at {r:.2}° lies in the lens window, where GO intensity \
                     diverges{}; the image is finite and peaks at w = {:+.3}, GO at θ puts the \
                     point at {w_go:+.3} (Δw = {:+.3}: the spot spans what the two branches sweep)",
                    if go_divergent {
                        " (flagged divergent at θ)"
                    } else {
                        ""
                    },
                    o.peak_w,
                    o.peak_w - w_go
                ))
            } else if off > 0.01 {
                Some(format!(
                    "p = {p}: the image peaks at w = {:+.3}, {off:.3} outside the range its GO \
                     points sweep over the window{}",
                    o.peak_w,
                    if o.peak_w.abs() > 0.98 {
                        " (the rim: grazing rays and surface waves)"
                    } else {
                        ""
                    }
                ))
            } else if go_divergent {
                Some(format!(
                    "p = {p}: GO intensity divergent at θ (caustic); the image is finite, peak at w = {:+.3}",
                    o.peak_w
                ))
            } else {
                None
            }
        }
        (false, false) => None,
    }
}

/// `glare orders --theta θ [--elevation Φ] [--side s] [--contact-angle γ]`: the GO glare points
/// of one light of the 3D rig, each with its image-plane position `uv` (paper section 4.1,
/// PHYSICS.md "Rig geometry"), and optionally the wave answer at the light's scattering angle Θ
/// (`cos Θ = cos θ cos Φ`). At Φ = 0 on the right and without a cap, every GO number is that of
/// the 2D cross-section at θ.
#[derive(Debug, Clone, Serialize)]
pub struct OrdersAtLight {
    /// Azimuth θ of the light, degrees (the scattering angle when Φ = 0).
    pub theta_deg: f64,
    pub elevation_deg: f64,
    pub side: crate::geometry::Side,
    /// Θ, `scattering_angle_deg`; the light, trace ê, m, γ and the placed glare points.
    #[serde(flatten)]
    pub placed: crate::rig::RigGlarePoints,
    pub threshold: f64,
    pub model: String,
    /// Per-order glare images at Θ, when asked for.
    pub wave: Option<WaveComparison>,
}

/// The GO glare points of a light at `light` (and the wave answer when `wave` is given), on a
/// free sphere (`cap` = None) or a sessile cap.
pub fn orders_at_light(
    m: f64,
    light: &crate::geometry::LightPosition,
    cap: Option<&crate::geometry::SphericalCap>,
    options: &GoOptions,
    model: String,
    wave: Option<&WaveQuery>,
) -> Result<OrdersAtLight> {
    orders_at_light_tracked(
        m,
        light,
        cap,
        options,
        model,
        wave,
        &crate::progress::Silent,
    )
}

/// [`orders_at_light`] reporting the wave answer's amplitude evaluations to `progress`.
pub fn orders_at_light_tracked(
    m: f64,
    light: &crate::geometry::LightPosition,
    cap: Option<&crate::geometry::SphericalCap>,
    options: &GoOptions,
    model: String,
    wave: Option<&WaveQuery>,
    progress: &dyn crate::progress::Progress,
) -> Result<OrdersAtLight> {
    let placed = crate::rig::glare_points(m, light, cap, options)?;
    let wave = match wave {
        None => None,
        Some(query) => {
            let go_points: Vec<GlarePoint> =
                placed.glare_points.iter().map(|g| g.go.clone()).collect();
            Some(wave_comparison_tracked(
                query,
                placed.scattering_angle_deg,
                &go_points,
                progress,
            )?)
        }
    };
    Ok(OrdersAtLight {
        theta_deg: light.azimuth_deg,
        elevation_deg: light.elevation_deg,
        side: light.side,
        placed,
        threshold: options.threshold,
        model,
        wave,
    })
}
