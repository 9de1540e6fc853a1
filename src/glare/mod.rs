//! The van de Hulst–Wang glare-point image (van de Hulst & Wang 1991; paper Eq. 4):
//!
//! `A_{∥,⊥}(w) = ∫_{θ0−b/l}^{θ0+b/l} S_{∥,⊥}(θ) exp[+i x w (θ − θ0)] dθ`
//!
//! with Bohren & Huffman amplitudes, `S_∥ = S2`, `S_⊥ = S1`. The kernel sign is `+` (PHYSICS.md
//! "Sign"): Eq. 4 as printed assumes van de Hulst's e^{+iωt}; with BH's e^{−iωt} the `+` puts the
//! p = 0 glare point at w = +cos(θ0/2), as in the paper's figures. Intensity `|A|²` per
//! polarization, unpolarized = their mean (LEDs).
//!
//! - The amplitudes come from any [`AmplitudeSource`] (full Mie: [`MieAmplitudes`]; a Debye
//!   component: [`DebyeAmplitudes`]; any model), evaluated only inside the window the lens sees.
//! - Quadrature: Gauss–Legendre panels with the kernel integrated exactly against the panel
//!   interpolant (Filon-type, see `quadrature.rs`), so the window's hard edges cost nothing and
//!   the sampling follows the bandwidth of S (≈ x per radian), not of the integrand. The panel
//!   count starts from x and the window width and grows by 1.5× until the error estimate is within
//!   the tolerance (default 1e-6 of the peak intensity on the w grid).
//! - **Window near 0° and 180°.** The window is clipped to θ ∈ [0, π]: at θ0 within b/l of the
//!   ends the lens also collects light scattered into the opposite half of the scattering plane,
//!   which this one-plane formula does not describe (van de Hulst & Wang exclude θ = 0, 180°).
//!   The clipped window is reported in [`GlareImage::window_deg`].
//! - [`find_peaks`] / [`attribute_peaks`]: local maxima of an image and the order that
//!   dominates each. [`spectral_image`]: the incoherent sum over an LED spectrum.

mod bessel;
mod peaks;
mod quadrature;
mod sources;

pub use peaks::{
    attribute_peaks, find_peaks, OrderPeak, Peak, PeakCriteria, ATTRIBUTION_FRACTION,
    DEFAULT_PEAK_FLOOR, IMAGE_PEAK_SEPARATION, REPORTED_PEAK_FLOOR, STUDY_PEAK_SEPARATION,
};
pub use sources::{DebyeAmplitudes, DebyeComponentView, DebyeComponents, MieAmplitudes};

use crate::error::{require_positive, GlareError, Result};
use crate::progress::{Progress, Silent};
use crate::spectrum::SpectralWeight;
use crate::units::{deg_to_rad, rad_to_deg, scattering_angle_rad};
use num_complex::Complex64;
use quadrature::{image_amplitudes, resolvable_omega, PanelGeometry, PanelRule, MAX_ORDER};
use std::f64::consts::PI;

/// Scattering amplitudes at given angles: anything that can play S(θ) in Eq. 4.
pub trait AmplitudeSource {
    /// `(S1, S2)` (Bohren & Huffman, e^{−iωt}) at the scattering angles `theta_rad` (radians,
    /// all within [0, π]); both vectors as long as `theta_rad`.
    fn amplitudes(&self, theta_rad: &[f64]) -> Result<(Vec<Complex64>, Vec<Complex64>)>;

    /// As [`AmplitudeSource::amplitudes`], reporting one unit of work per angle to `progress`
    /// as it finishes. The default reports all at the end; sources whose cost grows with x
    /// evaluate in chunks ([`chunked_amplitudes`]) so a long pass shows progress.
    fn amplitudes_tracked(
        &self,
        theta_rad: &[f64],
        progress: &dyn Progress,
    ) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        let out = self.amplitudes(theta_rad)?;
        progress.work_done(theta_rad.len() as u64);
        Ok(out)
    }
}

impl<T: AmplitudeSource + ?Sized> AmplitudeSource for Box<T> {
    fn amplitudes(&self, theta_rad: &[f64]) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        (**self).amplitudes(theta_rad)
    }
    fn amplitudes_tracked(
        &self,
        theta_rad: &[f64],
        progress: &dyn Progress,
    ) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        (**self).amplitudes_tracked(theta_rad, progress)
    }
}

impl<T: AmplitudeSource + ?Sized> AmplitudeSource for &T {
    fn amplitudes(&self, theta_rad: &[f64]) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        (**self).amplitudes(theta_rad)
    }
    fn amplitudes_tracked(
        &self,
        theta_rad: &[f64],
        progress: &dyn Progress,
    ) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        (**self).amplitudes_tracked(theta_rad, progress)
    }
}

/// `eval` over `theta_rad` in consecutive chunks, reporting each chunk to `progress`
/// ([`crate::progress::for_each_angle_chunk`]); the result equals one call.
pub fn chunked_amplitudes(
    theta_rad: &[f64],
    progress: &dyn Progress,
    eval: impl Fn(&[f64]) -> Result<(Vec<Complex64>, Vec<Complex64>)>,
) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
    let (mut s1, mut s2) = (
        Vec::with_capacity(theta_rad.len()),
        Vec::with_capacity(theta_rad.len()),
    );
    crate::progress::for_each_angle_chunk(theta_rad.len(), progress, |range| {
        let (a, b) = eval(&theta_rad[range])?;
        s1.extend(a);
        s2.extend(b);
        Ok(())
    })?;
    Ok((s1, s2))
}

/// An [`AmplitudeSource`] from a closure θ (rad) → (S1, S2).
pub struct FnAmplitudes<F>(pub F);

impl<F> AmplitudeSource for FnAmplitudes<F>
where
    F: Fn(f64) -> (Complex64, Complex64),
{
    fn amplitudes(&self, theta_rad: &[f64]) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        Ok(theta_rad.iter().map(|&t| (self.0)(t)).unzip())
    }
}

/// The receiving lens, seen from the droplet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lens {
    /// Half-aperture angle b/l in degrees, in (0, 90).
    HalfAngleDeg(f64),
    /// Aperture (entrance pupil) diameter 2b and droplet–lens distance l.
    Aperture { diameter_mm: f64, distance_mm: f64 },
    /// Focal length f and f-number N (aperture diameter f/N) at droplet–lens distance l > f.
    FocalRatio {
        focal_length_mm: f64,
        f_number: f64,
        distance_mm: f64,
    },
}

impl Lens {
    /// Half-aperture angle in radians: the given angle, or atan(b/l) for a physical aperture
    /// (b/l itself differs from it by < 0.4 % for b/l < 0.1).
    pub fn half_angle_rad(&self) -> Result<f64> {
        let angle = match *self {
            Lens::HalfAngleDeg(deg) => deg_to_rad(crate::scene::limits::half_aperture_deg(
                "half_aperture_deg",
                deg,
            )?),
            Lens::Aperture {
                diameter_mm,
                distance_mm,
            } => {
                require_positive("aperture_diameter_mm", diameter_mm)?;
                require_positive("lens_distance_mm", distance_mm)?;
                (0.5 * diameter_mm / distance_mm).atan()
            }
            Lens::FocalRatio {
                focal_length_mm,
                f_number,
                distance_mm,
            } => {
                require_positive("focal_length_mm", focal_length_mm)?;
                require_positive("f_number", f_number)?;
                require_positive("lens_distance_mm", distance_mm)?;
                if distance_mm <= focal_length_mm {
                    return Err(GlareError::invalid(
                        "lens_distance_mm",
                        distance_mm,
                        format!(
                            "greater than the focal length {focal_length_mm} mm (a real image of the droplet)"
                        ),
                    ));
                }
                (0.5 * focal_length_mm / f_number / distance_mm).atan()
            }
        };
        if !(angle > 0.0 && angle < 0.5 * PI) {
            return Err(GlareError::invalid(
                "half-aperture angle",
                rad_to_deg(angle),
                "an angle in (0, 90) degrees",
            ));
        }
        Ok(angle)
    }

    /// Half-aperture angle in degrees.
    pub fn half_angle_deg(&self) -> Result<f64> {
        self.half_angle_rad().map(rad_to_deg)
    }
}

/// Largest |w| accepted (the droplet's projection spans −1 … 1).
pub const MAX_ABS_W: f64 = 1000.0;

/// Default quadrature tolerance of an image: intensity error relative to its peak.
pub const DEFAULT_IMAGE_TOLERANCE: f64 = 1e-6;

/// The default w grid as the CLI's `--w-range` text (start:stop:step of [`default_w_grid`]).
pub const DEFAULT_W_RANGE: &str = "-1.2:1.2:0.0024";

/// The default w grid: −1.2 … 1.2 in steps of 0.0024 (1001 points).
pub fn default_w_grid() -> Vec<f64> {
    (0..=1000).map(|k| -1.2 + 0.0024 * k as f64).collect()
}

/// A uniform w grid `start, start+step, …` up to `stop` (inclusive within rounding).
pub fn w_grid(start: f64, stop: f64, step: f64) -> Result<Vec<f64>> {
    crate::scene::limits::w_grid("w", start, stop, step)
}

/// What to image and how accurately.
#[derive(Debug, Clone)]
pub struct ImageSetup {
    /// Size parameter x = 2πa/λ (λ in the surrounding medium).
    pub x: f64,
    /// Scattering angle θ0 of the light, degrees in [0, 180].
    pub theta0_deg: f64,
    pub lens: Lens,
    /// Image coordinates w (paper Eq. 3), finite, any order.
    pub w: Vec<f64>,
    /// Intensity error allowed, relative to the peak unpolarized intensity on the w grid.
    pub tolerance: f64,
    /// Gauss–Legendre points per panel, 4…64 (error ~ h^(2·order) measured for smooth S).
    pub panel_order: usize,
    /// Give up (NoConvergence) rather than evaluate S at more angles than this in one pass.
    pub max_evaluations: usize,
    /// Use exactly this many panels (no refinement), e.g. for convergence studies.
    pub fixed_panels: Option<usize>,
    /// The intensity the tolerance is relative to (default: this image's own peak). Set it to
    /// the total image's peak when imaging dim parts, e.g. single Debye orders.
    pub reference_intensity: Option<f64>,
}

impl ImageSetup {
    /// Defaults: w in −1.2…1.2 step 0.0024, tolerance 1e-6, 32-point panels, ≤ 10⁶ angles.
    pub fn new(x: f64, theta0_deg: f64, lens: Lens) -> Self {
        ImageSetup {
            x,
            theta0_deg,
            lens,
            w: default_w_grid(),
            tolerance: DEFAULT_IMAGE_TOLERANCE,
            panel_order: 32,
            max_evaluations: 1_000_000,
            fixed_panels: None,
            reference_intensity: None,
        }
    }

    fn validate(&self) -> Result<(f64, f64, f64)> {
        require_positive("x", self.x)?;
        let theta0 = scattering_angle_rad("theta0_deg", self.theta0_deg)?;
        let half = self.lens.half_angle_rad()?;
        if self.w.is_empty() {
            return Err(GlareError::invalid("w grid", "empty", "at least one w"));
        }
        if let Some((i, v)) = self
            .w
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && v.abs() <= MAX_ABS_W))
        {
            return Err(GlareError::invalid(
                format!("w[{i}]"),
                v,
                format!("a finite number in [-{MAX_ABS_W}, {MAX_ABS_W}] (the droplet spans -1…1)"),
            ));
        }
        crate::scene::limits::relative_tolerance("tolerance", self.tolerance)?;
        if !(4..=MAX_ORDER).contains(&self.panel_order) {
            return Err(GlareError::invalid(
                "panel_order",
                self.panel_order,
                format!("an integer in 4..={MAX_ORDER}"),
            ));
        }
        if self.max_evaluations < self.panel_order {
            return Err(GlareError::invalid(
                "max_evaluations",
                self.max_evaluations,
                format!(">= panel_order {}", self.panel_order),
            ));
        }
        if let Some(r) = self.reference_intensity {
            if !(r.is_finite() && r > 0.0) {
                return Err(GlareError::invalid(
                    "reference_intensity",
                    r,
                    "a finite intensity > 0",
                ));
            }
        }
        if self.fixed_panels == Some(0) {
            return Err(GlareError::invalid("fixed_panels", 0, "at least 1 panel"));
        }
        Ok((theta0, (theta0 - half).max(0.0), (theta0 + half).min(PI)))
    }
}

/// A computed glare-point image.
#[derive(Debug, Clone)]
pub struct GlareImage {
    w: Vec<f64>,
    /// A_∥ (from S2) and A_⊥ (from S1), Eq. 4.
    amplitude_par: Vec<Complex64>,
    amplitude_perp: Vec<Complex64>,
    /// |A_∥|², |A_⊥|² and their mean (unpolarized light).
    intensity_par: Vec<f64>,
    intensity_perp: Vec<f64>,
    intensity: Vec<f64>,
    /// Angles at which S entered the final rule (= panels × panel_order).
    quadrature_points: usize,
    /// All S evaluations, refinement passes included.
    amplitude_evaluations: usize,
    panels: usize,
    panel_order: usize,
    /// Estimated bound on the absolute intensity error (max over polarizations and w).
    error_estimate: f64,
    /// `error_estimate` / peak of `intensity` (or / `reference_intensity` when given).
    relative_error_estimate: f64,
    /// The integration window after clipping to [0°, 180°].
    window_deg: (f64, f64),
    half_aperture_deg: f64,
    /// True unless `fixed_panels` was set and the estimate exceeds the tolerance.
    converged: bool,
}

/// Read access only: `w`, the amplitudes and the intensities have one entry per w point, which
/// [`glare_image`] guarantees and the private fields keep true.
impl GlareImage {
    /// The image coordinates w (paper Eq. 3), as given in the setup.
    pub fn w(&self) -> &[f64] {
        &self.w
    }
    /// A_∥(w) (from S2), Eq. 4.
    pub fn amplitude_par(&self) -> &[Complex64] {
        &self.amplitude_par
    }
    /// A_⊥(w) (from S1), Eq. 4.
    pub fn amplitude_perp(&self) -> &[Complex64] {
        &self.amplitude_perp
    }
    /// |A_∥|².
    pub fn intensity_par(&self) -> &[f64] {
        &self.intensity_par
    }
    /// |A_⊥|².
    pub fn intensity_perp(&self) -> &[f64] {
        &self.intensity_perp
    }
    /// (|A_∥|² + |A_⊥|²)/2, unpolarized light.
    pub fn intensity(&self) -> &[f64] {
        &self.intensity
    }
    /// Angles at which S entered the final rule (= panels × panel_order).
    pub fn quadrature_points(&self) -> usize {
        self.quadrature_points
    }
    /// All S evaluations, refinement passes included.
    pub fn amplitude_evaluations(&self) -> usize {
        self.amplitude_evaluations
    }
    /// Gauss–Legendre panels of the final rule.
    pub fn panels(&self) -> usize {
        self.panels
    }
    /// Points per panel.
    pub fn panel_order(&self) -> usize {
        self.panel_order
    }
    /// Estimated bound on the absolute intensity error (max over polarizations and w).
    pub fn error_estimate(&self) -> f64 {
        self.error_estimate
    }
    /// `error_estimate` / peak of `intensity` (or / `reference_intensity` when given).
    pub fn relative_error_estimate(&self) -> f64 {
        self.relative_error_estimate
    }
    /// The integration window (degrees) after clipping to [0°, 180°].
    pub fn window_deg(&self) -> (f64, f64) {
        self.window_deg
    }
    /// The lens half-aperture angle, degrees.
    pub fn half_aperture_deg(&self) -> f64 {
        self.half_aperture_deg
    }
    /// True unless `fixed_panels` was set and the estimate exceeds the tolerance.
    pub fn converged(&self) -> bool {
        self.converged
    }
    /// The intensities (unpolarized, ∥, ⊥) by value, without copying.
    pub fn into_intensities(self) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        (self.intensity, self.intensity_par, self.intensity_perp)
    }
}

/// The quadrature [`glare_image`] starts with for `setup`: (panels, points, window in degrees).
/// Plans use it to estimate cost; the adaptive loop may refine it (it doubles at most a few
/// times for tolerances down to 1e-10).
pub fn initial_quadrature(setup: &ImageSetup) -> Result<(usize, usize, (f64, f64))> {
    let (_, a, b) = setup.validate()?;
    let omega = resolvable_omega(setup.panel_order, 1e3 * setup.tolerance);
    let panels = match setup.fixed_panels {
        Some(p) => p,
        None => ((setup.x * (b - a) / (2.0 * omega)).ceil() as usize).max(1),
    };
    Ok((
        panels,
        panels.saturating_mul(setup.panel_order),
        (rad_to_deg(a), rad_to_deg(b)),
    ))
}

/// The image of paper Eq. 4 for `setup`, from the amplitudes of `source`.
pub fn glare_image(setup: &ImageSetup, source: &dyn AmplitudeSource) -> Result<GlareImage> {
    glare_image_tracked(setup, source, &Silent)
}

/// [`glare_image`] reporting its amplitude evaluations to `progress`: each quadrature pass
/// adds its angles as work before it starts (a refinement adds another pass), and a returned
/// image has reported all of them done.
pub fn glare_image_tracked(
    setup: &ImageSetup,
    source: &dyn AmplitudeSource,
    progress: &dyn Progress,
) -> Result<GlareImage> {
    let (theta0, a, b) = setup.validate()?;
    let x = setup.x;
    let q = setup.panel_order;
    let rule = PanelRule::new(q);
    // S oscillates at up to x rad/rad (its phase slope is x·w_p with |w_p| ≤ 1): choose panels
    // with x·h/2 at the half-width where a q-point panel's Legendre tail of e^{ixθ} is 1000×
    // the tolerance (calibrated on Mie amplitudes: the image error is far smaller than that
    // tail); the error estimate then decides.
    let omega = resolvable_omega(q, 1e3 * setup.tolerance);
    let mut panels = match setup.fixed_panels {
        Some(p) => p,
        None => ((x * (b - a) / (2.0 * omega)).ceil() as usize).max(1),
    };
    let mut evaluations = 0usize;
    loop {
        let m = panels.saturating_mul(q);
        if m > setup.max_evaluations {
            return Err(GlareError::NoConvergence {
                what: "glare image quadrature".into(),
                detail: format!(
                    "{m} amplitude evaluations needed beyond max_evaluations = {} (x = {x}, \
                     tolerance = {}); raise the limit or the tolerance",
                    setup.max_evaluations, setup.tolerance
                ),
            });
        }
        let h = (b - a) / panels as f64;
        let angles = rule.angles(a, b, panels);
        progress.add_work(m as u64);
        let (s1, s2) = source.amplitudes_tracked(&angles, progress)?;
        evaluations += m;
        check_samples(&angles, &s1, "S1")?;
        check_samples(&angles, &s2, "S2")?;
        let (coef_perp, alias_perp) = rule.coefficients(&s1, h);
        let (coef_par, alias_par) = rule.coefficients(&s2, h);
        let geometry = PanelGeometry { q, a, h, theta0, x };
        let points = image_amplitudes(&coef_perp, &coef_par, &geometry, &setup.w);
        let amplitude_perp: Vec<Complex64> = points.iter().map(|p| p.perp).collect();
        let amplitude_par: Vec<Complex64> = points.iter().map(|p| p.par).collect();
        let intensity_perp: Vec<f64> = amplitude_perp.iter().map(|a| a.norm_sqr()).collect();
        let intensity_par: Vec<f64> = amplitude_par.iter().map(|a| a.norm_sqr()).collect();
        let intensity: Vec<f64> = intensity_par
            .iter()
            .zip(&intensity_perp)
            .map(|(p, s)| 0.5 * (p + s))
            .collect();
        // Error of A(w) estimated by what the last two Legendre terms of every panel contribute
        // (rule of degree q−1 against degree q−3), plus aliasing (see `coefficients`) and
        // rounding; |δ|A|²| ≈ 2|A|δA + δA².
        // Rounding adds at most ~ε per operation on terms bounded by ∫|S| (worst-case linear
        // growth over the M samples).
        let (l1_perp, l1_par) = (l1_norm(&s1, &rule, h), l1_norm(&s2, &rule, h));
        let rounding = f64::EPSILON * (m as f64 + 100.0);
        // (total, truncation part) of the intensity error at one w for one polarization
        let intensity_error = |a: Complex64, tail: f64, alias: f64, l1: f64| {
            let trunc = tail + alias;
            let d = trunc + rounding * l1;
            (
                2.0 * a.norm() * d + d * d,
                2.0 * a.norm() * trunc + trunc * trunc,
            )
        };
        let (error, truncation) = points.iter().fold((0.0f64, 0.0f64), |acc, p| {
            let (e1, t1) = intensity_error(p.perp, p.tail_perp, alias_perp, l1_perp);
            let (e2, t2) = intensity_error(p.par, p.tail_par, alias_par, l1_par);
            (acc.0.max(e1).max(e2), acc.1.max(t1).max(t2))
        });
        let own_peak = intensity.iter().fold(0.0f64, |m, v| m.max(*v));
        let peak = setup.reference_intensity.unwrap_or(own_peak);
        let relative = if peak > 0.0 {
            error / peak
        } else if error == 0.0 {
            0.0
        } else {
            f64::INFINITY
        };
        // Refining cannot beat rounding: accept when the truncation part is below the rounding
        // part, or (a grid that sees almost no light) below the rounding level of the largest
        // possible intensity (∫|S| dθ)².
        let rounding_floor = 1e-14 * l1_perp.max(l1_par).powi(2);
        let converged = relative <= setup.tolerance
            || truncation <= rounding_floor
            || truncation <= error - truncation;
        if converged || setup.fixed_panels.is_some() {
            return Ok(GlareImage {
                w: setup.w.clone(),
                amplitude_par,
                amplitude_perp,
                intensity_par,
                intensity_perp,
                intensity,
                quadrature_points: m,
                amplitude_evaluations: evaluations,
                panels,
                panel_order: q,
                error_estimate: error,
                relative_error_estimate: if relative.is_finite() {
                    relative
                } else {
                    f64::MAX
                },
                window_deg: (rad_to_deg(a), rad_to_deg(b)),
                half_aperture_deg: setup.lens.half_angle_deg()?,
                converged,
            });
        }
        // 1.5× rather than 2×: the first guess from the bandwidth is usually close
        panels = (panels * 3).div_ceil(2);
    }
}

/// ∫|S| dθ by the panel rule.
fn l1_norm(samples: &[Complex64], rule: &PanelRule, h: f64) -> f64 {
    samples
        .chunks_exact(rule.q)
        .map(|panel| {
            panel
                .iter()
                .zip(&rule.weights)
                .map(|(s, w)| s.norm() * w)
                .sum::<f64>()
        })
        .sum::<f64>()
        * 0.5
        * h
}

fn check_samples(angles: &[f64], s: &[Complex64], name: &str) -> Result<()> {
    if s.len() != angles.len() {
        return Err(GlareError::invalid(
            format!("amplitude source {name} length"),
            s.len(),
            format!("{} values, one per angle", angles.len()),
        ));
    }
    if let Some((i, v)) = s
        .iter()
        .enumerate()
        .find(|(_, v)| !(v.re.is_finite() && v.im.is_finite()))
    {
        return Err(GlareError::invalid(
            format!("amplitude source {name} at θ = {}°", rad_to_deg(angles[i])),
            v,
            "finite amplitudes",
        ));
    }
    Ok(())
}

/// An image summed incoherently over wavelength.
#[derive(Debug, Clone)]
pub struct SpectralImage {
    pub w: Vec<f64>,
    /// `∫ weight(λ) I(w; λ) dλ / ∫ weight dλ`: the weight-averaged intensities.
    pub intensity: Vec<f64>,
    pub intensity_par: Vec<f64>,
    pub intensity_perp: Vec<f64>,
    /// Wavelength samples chosen (nm) and their normalized weights (sum 1).
    pub wavelengths_nm: Vec<f64>,
    pub weights: Vec<f64>,
    /// Size parameter at each wavelength sample.
    pub x: Vec<f64>,
    /// Estimated absolute intensity error: spectral rule + trimmed tails + worst
    /// per-wavelength quadrature.
    pub error_estimate: f64,
    pub relative_error_estimate: f64,
    pub spectral_error_estimate: f64,
    /// S evaluations over all wavelengths.
    pub amplitude_evaluations: usize,
    /// The largest quadrature rule used at one wavelength (angles).
    pub quadrature_points_max: usize,
    pub spectral_converged: bool,
    /// `∫ weight dλ` (e.g. the camera signal per unit intensity).
    pub weight_integral: f64,
}

/// The image of `template` (its θ0, lens, w grid and quadrature settings; its x is ignored)
/// summed over wavelength with `weight` (LED SPD × channel sensitivity …). `at_wavelength(λ_nm)`
/// gives x and the amplitude source at that vacuum wavelength (so n(λ) and x(λ) are the caller's
/// dispersion model). The weight's tails holding `spectral_tolerance`/10 of its integral are
/// not sampled (their share is added to the error estimate); the number of wavelengths is
/// chosen by doubling until the spectral sum changes by less than `spectral_tolerance` of its
/// peak (or of `template.reference_intensity` when given; at most `max_wavelengths`;
/// `spectral_converged` says whether it got there).
///
/// Cost: at x ~ 1e4 the image at a fixed w carries fringes between glare orders whose period
/// in λ is ~λ/(x·Δpath) (~0.05 nm for p = 0 against p = 3): an LED band washes them out, but
/// resolving that average needs thousands of wavelengths (measured: 1025 samples of a red LED
/// still leave 0.3 % of the peak; a non-absorbing drop adds narrow Mie resonances near
/// w = ±1). Summing Debye orders over λ separately and adding them incoherently (what
/// `glare image --spectrum --orders` does) needs only ~9 wavelengths per order at 1e-2.
pub fn spectral_image<F>(
    template: &ImageSetup,
    weight: &SpectralWeight,
    spectral_tolerance: f64,
    max_wavelengths: usize,
    at_wavelength: F,
) -> Result<SpectralImage>
where
    F: FnMut(f64) -> Result<(f64, Box<dyn AmplitudeSource>)>,
{
    spectral_image_tracked(
        template,
        weight,
        spectral_tolerance,
        max_wavelengths,
        at_wavelength,
        &Silent,
    )
}

/// [`spectral_image`] reporting every wavelength's image to `progress` (as
/// [`glare_image_tracked`]; each new wavelength adds its work when it starts).
pub fn spectral_image_tracked<F>(
    template: &ImageSetup,
    weight: &SpectralWeight,
    spectral_tolerance: f64,
    max_wavelengths: usize,
    mut at_wavelength: F,
    progress: &dyn Progress,
) -> Result<SpectralImage>
where
    F: FnMut(f64) -> Result<(f64, Box<dyn AmplitudeSource>)>,
{
    let n = template.w.len();
    // sample only where the weight matters: drop tails holding 1/10 of the tolerance
    let (weight, dropped) = weight.trimmed(0.1 * spectral_tolerance.clamp(0.0, 0.5))?;
    let weight = &weight;
    let mut per_lambda: Vec<(f64, f64, f64)> = Vec::new(); // (λ, x, absolute error)
    let mut evaluations = 0usize;
    let mut points_max = 0usize;
    // with a reference intensity (a dim part of a larger image) the spectral tolerance is
    // relative to it too
    let floor = template
        .reference_intensity
        .map_or(0.0, |r| spectral_tolerance * r * weight.integral());
    let sum = weight.integrate_adaptive_with_floor(
        spectral_tolerance,
        floor,
        max_wavelengths,
        |lambda| {
            let (x, source) = at_wavelength(lambda)?;
            let mut setup = template.clone();
            setup.x = x;
            let image = glare_image_tracked(&setup, source.as_ref(), progress)?;
            evaluations += image.amplitude_evaluations;
            points_max = points_max.max(image.quadrature_points);
            per_lambda.push((lambda, x, image.error_estimate));
            let mut v = image.intensity_par;
            v.extend_from_slice(&image.intensity_perp);
            Ok(v)
        },
    )?;
    let norm = sum.weight_integral;
    // The quadratic-interpolation weights can be negative, so a sum of intensities ≥ 0 can dip
    // a rounding hair below 0 where the image is dark: clip (the change is within the estimate).
    let intensity_par: Vec<f64> = sum.values[..n]
        .iter()
        .map(|v| (v / norm).max(0.0))
        .collect();
    let intensity_perp: Vec<f64> = sum.values[n..]
        .iter()
        .map(|v| (v / norm).max(0.0))
        .collect();
    let intensity: Vec<f64> = intensity_par
        .iter()
        .zip(&intensity_perp)
        .map(|(p, s)| 0.5 * (p + s))
        .collect();
    let nearest = |l: f64| {
        per_lambda
            .iter()
            .min_by(|a, b| (a.0 - l).abs().total_cmp(&(b.0 - l).abs()))
            .copied()
            .unwrap_or((l, 0.0, 0.0)) // every node was evaluated: never taken
    };
    let x: Vec<f64> = sum.nodes_nm.iter().map(|&l| nearest(l).1).collect();
    let worst_quadrature = per_lambda.iter().fold(0.0f64, |m, p| m.max(p.2));
    let abs_weights: f64 = sum.weights.iter().map(|w| w.abs()).sum::<f64>() / norm;
    let peak = intensity.iter().fold(0.0f64, |m, v| m.max(*v));
    // the trimmed tails: at most their mass fraction times an intensity like the peak
    let spectral_error = sum.error_estimate / norm + dropped * peak;
    let error = spectral_error + worst_quadrature * abs_weights;
    Ok(SpectralImage {
        w: template.w.clone(),
        intensity,
        intensity_par,
        intensity_perp,
        weights: sum.weights.iter().map(|w| w / norm).collect(),
        wavelengths_nm: sum.nodes_nm,
        x,
        error_estimate: error,
        relative_error_estimate: if peak > 0.0 { error / peak } else { 0.0 },
        spectral_error_estimate: spectral_error,
        amplitude_evaluations: evaluations,
        quadrature_points_max: points_max,
        spectral_converged: sum.converged,
        weight_integral: norm,
    })
}
