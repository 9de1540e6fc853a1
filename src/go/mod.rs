//! Geometrical optics (GO) by Debye order p: glare points, rainbows, edge rays, GO intensity.
//!
//! A sphere of real relative index `m` (m > 1 a drop, m < 1 a bubble) is lit by a plane wave.
//! A ray entering at grazing angle τ (angle to the surface, 0 = grazing, 90° = central) refracts
//! to τ' with `cos τ = m cos τ'` (paper Eq. 1), travels p chords (p = 0: external reflection,
//! p ≥ 1: two refractions and p − 1 internal reflections) and is deviated by
//! `θ' = 2(τ − pτ') = 2πk + qθ` (paper Eq. 2). It leaves as a glare point at `w = q cos τ`
//! (paper Eq. 3); the p = 0 point of a light at θ sits at `w = +cos(θ/2)`.
//!
//! **Roots.** For each p, θ'(τ) is split into monotonic branches at its rainbow τ_r, known in
//! closed form (`cos²τ_r = (p² − m²)/(p² − 1)`, dθ'/dτ = 0). dθ'/dτ has no other zero: for p = 1
//! and m > 1, sin τ/√(m² − cos²τ) < 1; for m < 1 it exceeds 1/m > 1, so θ' falls monotonically
//! for every p ≥ 1. On each branch every target 2πk ± θ in the branch's range has exactly one
//! root, found by bisection to full precision. So p ≥ 2 gives 0, 1 or 2 roots per target and the
//! enumeration is complete (the tests cross-check it against a dense τ grid).
//!
//! **Intensity.** For each polarization, `intensity = ε_p² · D` with the Fresnel intensity factor
//! `ε_p² = R` for p = 0 and `T² R^{p−1}` for p ≥ 1 (transmission in, p − 1 internal reflections,
//! transmission out; for real angles the internal R and T equal the external ones), and the
//! divergence factor `D = cos τ sin τ / (sin θ |dθ'/dτ|)` (van de Hulst 1981 §12.3). Normalised
//! so that `|S_p(θ)|² ≈ x² · intensity` (x the size parameter): a p = 0 totally reflecting
//! sphere gives intensity 1/4, i.e. dσ/dΩ = a²/4. ∥ is TM (S2), ⊥ is TE (S1).
//!
//! **Divergent points.** D is infinite at a rainbow (dθ'/dτ = 0) and at θ = 0°, 180° (sin θ = 0:
//! the axial focus of forward diffraction and the glory). A point is flagged `divergent`, with
//! its intensities `None`, when (a) θ lies within `divergence_tolerance_deg` of 0° or 180°, or
//! (b) its deviation θ' lies within `divergence_tolerance_deg` of its order's rainbow deviation
//! (so it is on the caustic, not merely at a nearby θ on another branch), or (c) |dθ'/dτ| < 1e-9
//! or D is not finite. The default tolerance, 0.1°, is the Airy scale of a millimetre drop
//! (x ≈ 10⁴: the Airy peak sits 0.1–0.2° from the GO rainbow, Walker 1976). Inside it only wave
//! optics (Mie, Debye, Airy) gives a number.
//!
//! **Bubbles (m < 1).** Rays with cos τ > m cannot enter (paper Eq. 1 has no real τ'): for them
//! only p = 0 exists, and its reflection is total (|r| = 1 with a complex phase, intensity
//! factor 1). Rays that do enter never meet total internal reflection (inside is the lower
//! index), and θ'(τ) is monotonic for every p, so there are no rainbows of the m > 1 kind.
//! What exists instead is critical-angle scattering: the p = 0 reflectance jumps to 1 at the
//! critical scattering angle `θ_c = 2 arccos(m)` (Marston 1979), and every order p ≥ 1 starts
//! at the critical ray τ = arccos(m), so p = 1 is limited to θ ≤ 2 arccos(m).
//!
//! At θ = 0° and 180° the glare points form rings (the problem is axisymmetric); they are
//! reported once, with q = +1.

mod dispersion;
mod fresnel;
mod geometry;

pub use dispersion::{band_spread, rainbow_against_wavelength, BandRainbow, BandSpread};
pub use fresnel::Fresnel;

use crate::error::{require_finite, require_in_range, Result};
use crate::units::{deg_to_rad, rad_to_deg};
use crate::GlareError;
use std::f64::consts::{PI, TAU};

/// Largest Debye order accepted (beyond it, the orders carry < 1e-10 of the light and the
/// number of k-branches grows with p).
pub const PMAX_LIMIT: u32 = 200;

/// Options of [`glare_points`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GoOptions {
    /// Highest Debye order p (0..=`PMAX_LIMIT`). Default 10.
    pub pmax: u32,
    /// A point is `visible` when its relative intensity is ≥ this (or it is divergent). Default 1e-3.
    pub threshold: f64,
    /// Angular distance (degrees) from a rainbow or from 0°/180° inside which GO intensity is
    /// reported as divergent. Default 0.1° (Airy scale for x ≈ 10⁴).
    pub divergence_tolerance_deg: f64,
}

impl Default for GoOptions {
    fn default() -> Self {
        GoOptions {
            pmax: 10,
            threshold: 1e-3,
            divergence_tolerance_deg: 0.1,
        }
    }
}

impl GoOptions {
    /// Checks the options; errors name the field and the allowed range.
    pub fn validate(&self) -> Result<()> {
        if self.pmax > PMAX_LIMIT {
            return Err(GlareError::invalid(
                "pmax",
                self.pmax,
                format!("an integer in 0..={PMAX_LIMIT}"),
            ));
        }
        if !(self.threshold.is_finite() && self.threshold > 0.0 && self.threshold <= 1.0) {
            return Err(GlareError::invalid(
                "threshold",
                self.threshold,
                "a relative intensity in (0, 1]",
            ));
        }
        require_in_range(
            "divergence_tolerance_deg",
            self.divergence_tolerance_deg,
            0.0,
            10.0,
        )?;
        Ok(())
    }
}

/// One glare point: a ray of order p that leaves towards scattering angle θ.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GlarePoint {
    /// Debye order: chords travelled inside (0 = external reflection).
    pub p: u32,
    /// Side of the droplet, ±1 (paper Eq. 2).
    pub q: i32,
    /// The integer k of paper Eq. 2.
    pub k: i64,
    /// Position on the projected droplet, w = q cos τ (paper Eq. 3).
    pub w: f64,
    /// Grazing angle of incidence τ, degrees.
    pub tau_deg: f64,
    /// Grazing angle inside τ', degrees; `None` for p = 0 under total reflection.
    pub tau_prime_deg: Option<f64>,
    /// Deviation θ' = 2(τ − pτ'), degrees.
    pub deviation_deg: f64,
    /// dθ'/dτ (dimensionless); small near a rainbow, `None` where infinite (bubble critical ray).
    pub deviation_slope: Option<f64>,
    /// GO intensity ε∥² D (TM); `None` when divergent. |S2|² ≈ x² · this.
    pub intensity_par: Option<f64>,
    /// GO intensity ε⊥² D (TE); `None` when divergent. |S1|² ≈ x² · this.
    pub intensity_perp: Option<f64>,
    /// Unpolarized intensity (mean of ∥ and ⊥) over the brightest non-divergent point at this θ.
    pub relative_intensity: Option<f64>,
    /// Relative intensity ≥ threshold, or divergent.
    pub visible: bool,
    /// GO intensity not a number to trust here (rainbow caustic or θ = 0°/180°); see module doc.
    pub divergent: bool,
}

/// A rainbow (caustic) of order p ≥ 2.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Rainbow {
    /// Debye order.
    pub p: u32,
    /// Rainbow scattering angle in 0…180°.
    pub theta_deg: f64,
    /// Position of the rainbow glare point, w = q cos τ_r.
    pub w: f64,
    /// Grazing angle of the rainbow ray, degrees.
    pub tau_deg: f64,
    /// Side q and integer k of paper Eq. 2 for the rainbow ray.
    pub q: i32,
    pub k: i64,
    /// The rainbow deviation θ'_r, degrees.
    pub deviation_deg: f64,
}

fn check_index(m: f64) -> Result<f64> {
    require_finite("m_relative", m)?;
    if m <= 0.0 || m == 1.0 || m > 1e6 {
        return Err(GlareError::invalid(
            "m_relative",
            m,
            "a real relative index > 0, ≠ 1 (no scattering at m = 1), ≤ 1e6",
        ));
    }
    Ok(m)
}

/// Deviation θ'(τ) = 2(τ − pτ') in degrees for order p (paper Eq. 2), or `None` if the ray
/// does not refract in (m < 1, cos τ > m, p ≥ 1).
pub fn deviation_deg(p: u32, m: f64, tau_deg: f64) -> Result<Option<f64>> {
    check_index(m)?;
    require_in_range("tau_deg", tau_deg, 0.0, 90.0)?;
    Ok(geometry::deviation(p, m, deg_to_rad(tau_deg)).map(rad_to_deg))
}

/// Fresnel coefficients for light from outside at grazing angle τ (degrees) on relative index m.
pub fn fresnel(m: f64, tau_deg: f64) -> Result<Fresnel> {
    check_index(m)?;
    require_in_range("tau_deg", tau_deg, 0.0, 90.0)?;
    Ok(fresnel::fresnel_outside(m, deg_to_rad(tau_deg)))
}

/// The rainbow of order p ≥ 2, or `None` when there is none (p < 2, m < 1, or m ≥ p).
pub fn rainbow(p: u32, m: f64) -> Result<Option<Rainbow>> {
    check_index(m)?;
    let Some(tau) = geometry::rainbow_tau(p, m) else {
        return Ok(None);
    };
    let Some(dev) = geometry::deviation(p, m, tau) else {
        return Ok(None);
    };
    let (theta, q, k) = geometry::reduce_deviation(dev);
    Ok(Some(Rainbow {
        p,
        theta_deg: rad_to_deg(theta),
        w: f64::from(q) * tau.cos(),
        tau_deg: rad_to_deg(tau),
        q,
        k,
        deviation_deg: rad_to_deg(dev),
    }))
}

/// All rainbows for p = 2..=pmax (orders without a rainbow are left out).
pub fn rainbows(m: f64, pmax: u32) -> Result<Vec<Rainbow>> {
    check_index(m)?;
    check_pmax(pmax)?;
    let mut out = Vec::new();
    for p in 2..=pmax {
        if let Some(r) = rainbow(p, m)? {
            out.push(r);
        }
    }
    Ok(out)
}

fn check_pmax(pmax: u32) -> Result<()> {
    if pmax > PMAX_LIMIT {
        return Err(GlareError::invalid(
            "pmax",
            pmax,
            format!("an integer in 0..={PMAX_LIMIT}"),
        ));
    }
    Ok(())
}

/// Largest scattering angle of a p = 1 ray, degrees: the edge ray 2 arccos(1/m) for m > 1
/// (τ → 0, PHYSICS.md); for m < 1 the critical ray, 2 arccos(m).
pub fn edge_ray_p1_deg(m: f64) -> Result<f64> {
    check_index(m)?;
    let c = if m > 1.0 { 1.0 / m } else { m };
    Ok(rad_to_deg(2.0 * c.acos()))
}

/// Critical angle of incidence arcsin(m) (from the normal, degrees) for a bubble, m < 1;
/// `None` for m > 1 (no total reflection of light coming from outside).
pub fn critical_angle_deg(m: f64) -> Result<Option<f64>> {
    check_index(m)?;
    Ok((m < 1.0).then(|| rad_to_deg(m.asin())))
}

/// Critical scattering angle 2 arccos(m) for m < 1 (degrees): the p = 0 reflection is total for
/// θ below it (Marston 1979). `None` for m > 1.
pub fn critical_scattering_angle_deg(m: f64) -> Result<Option<f64>> {
    check_index(m)?;
    Ok((m < 1.0).then(|| rad_to_deg(2.0 * m.acos())))
}

/// Optimal azimuth θ = 2 arccos(m/2) (degrees): the p = 3 ray runs an equilateral triangle
/// (τ' = 60°) and leaves where p = 0 reflects, so orders 3k coalesce with p = 0 (paper §4.1).
/// Needs 0 < m < 2 (cos τ = m/2 < 1), m ≠ 1.
pub fn optimal_azimuth_deg(m: f64) -> Result<f64> {
    check_index(m)?;
    if m >= 2.0 {
        return Err(GlareError::invalid(
            "m_relative",
            m,
            "m < 2 for the optimal azimuth 2 arccos(m/2) (the equilateral p = 3 ray needs cos τ = m/2 < 1)",
        ));
    }
    Ok(rad_to_deg(2.0 * (0.5 * m).acos()))
}

/// Root of a monotonic f − target on [a, b] by bisection to full precision. `None` when the
/// target is outside the range by more than `slack`.
fn bisect(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64, target: f64, slack: f64) -> Option<f64> {
    let mut ga = f(a) - target;
    let gb = f(b) - target;
    if ga == 0.0 {
        return Some(a);
    }
    if gb == 0.0 {
        return Some(b);
    }
    if ga.signum() == gb.signum() {
        // Target just outside the range through rounding: take the nearer end.
        let (end, g) = if ga.abs() < gb.abs() {
            (a, ga)
        } else {
            (b, gb)
        };
        return (g.abs() <= slack).then_some(end);
    }
    for _ in 0..200 {
        let mid = 0.5 * (a + b);
        if mid <= a || mid >= b {
            break;
        }
        let gm = f(mid) - target;
        if gm == 0.0 {
            return Some(mid);
        }
        if gm.signum() == ga.signum() {
            a = mid;
            ga = gm;
        } else {
            b = mid;
        }
    }
    let gb_final = f(b) - target;
    Some(if ga.abs() <= gb_final.abs() { a } else { b })
}

/// Every glare point of orders p = 0..=pmax at scattering angle θ (degrees) for relative index m.
pub fn glare_points(m: f64, theta_deg: f64, options: &GoOptions) -> Result<Vec<GlarePoint>> {
    check_index(m)?;
    options.validate()?;
    require_in_range("theta_deg", theta_deg, 0.0, 180.0)?;
    let theta = deg_to_rad(theta_deg);
    let tol = deg_to_rad(options.divergence_tolerance_deg);
    let axial = theta <= tol || theta >= PI - tol;
    // At θ = 0 and π the two sides give the same targets: report the ring once (q = +1).
    let sides: &[i32] = if theta == 0.0 || theta == PI {
        &[1]
    } else {
        &[1, -1]
    };
    let slack = 1e-12;

    let mut points = Vec::new();
    for p in 0..=options.pmax {
        let dev = |t: f64| geometry::deviation(p, m, t).unwrap_or(f64::NAN);
        let rainbow_dev = geometry::rainbow_tau(p, m).map(&dev);
        let mut roots: Vec<(i32, i64, f64)> = Vec::new();
        for (a, b) in geometry::monotonic_branches(p, m) {
            let (fa, fb) = (dev(a), dev(b));
            if !(fa.is_finite() && fb.is_finite()) {
                continue;
            }
            let (lo, hi) = (fa.min(fb) - slack, fa.max(fb) + slack);
            for &q in sides {
                let qt = f64::from(q) * theta;
                let k_lo = ((lo - qt) / TAU).ceil() as i64;
                let k_hi = ((hi - qt) / TAU).floor() as i64;
                for k in k_lo..=k_hi {
                    let target = TAU * k as f64 + qt;
                    let Some(tau) = bisect(&dev, a, b, target, slack) else {
                        continue;
                    };
                    // A root at a shared branch end (the rainbow ray) is found twice.
                    let dup = roots
                        .iter()
                        .any(|&(q2, k2, t2)| q2 == q && k2 == k && (t2 - tau).abs() < 1e-12);
                    if !dup {
                        roots.push((q, k, tau));
                    }
                }
            }
        }
        for (q, k, tau) in roots {
            points.push(make_point(p, m, theta, q, k, tau, axial, rainbow_dev, tol));
        }
    }

    // Relative intensity: unpolarized mean over the brightest non-divergent point.
    let brightest = points
        .iter()
        .filter_map(|g| Some(0.5 * (g.intensity_par? + g.intensity_perp?)))
        .fold(0.0_f64, f64::max);
    for g in &mut points {
        if let (Some(a), Some(b)) = (g.intensity_par, g.intensity_perp) {
            let mean = 0.5 * (a + b);
            let rel = if brightest > 0.0 {
                mean / brightest
            } else {
                0.0
            };
            g.relative_intensity = Some(rel);
            g.visible = rel >= options.threshold;
        } else {
            g.relative_intensity = None;
            g.visible = true;
        }
    }
    points.sort_by(|a, b| {
        (a.p, -a.q, a.k)
            .cmp(&(b.p, -b.q, b.k))
            .then(a.tau_deg.total_cmp(&b.tau_deg))
    });
    Ok(points)
}

#[allow(clippy::too_many_arguments)]
fn make_point(
    p: u32,
    m: f64,
    theta: f64,
    q: i32,
    k: i64,
    tau: f64,
    axial: bool,
    rainbow_dev: Option<f64>,
    tol: f64,
) -> GlarePoint {
    let dev = geometry::deviation(p, m, tau).unwrap_or(2.0 * tau);
    let slope = geometry::deviation_slope(p, m, tau);
    let fr = fresnel::fresnel_outside(m, tau);
    // paper Eq. 2 chain of interactions: R (p = 0) or T² R^{p−1}.
    let (eps_par, eps_perp) = if p == 0 {
        (fr.reflectance_par, fr.reflectance_perp)
    } else {
        let e = (p - 1) as i32;
        (
            fr.transmittance_par.powi(2) * fr.reflectance_par.powi(e),
            fr.transmittance_perp.powi(2) * fr.reflectance_perp.powi(e),
        )
    };
    // van de Hulst 1981 §12.3 divergence factor; an infinite slope (bubble critical ray) gives 0.
    let d = if slope.is_finite() {
        tau.cos() * tau.sin() / (theta.sin() * slope.abs())
    } else {
        0.0
    };
    let near_rainbow = rainbow_dev.is_some_and(|rd| (dev - rd).abs() <= tol);
    let divergent = axial || near_rainbow || slope.abs() < 1e-9 || !d.is_finite();
    let (ip, is) = if divergent {
        (None, None)
    } else {
        (Some(eps_par * d), Some(eps_perp * d))
    };
    let tau_prime = geometry::refracted_grazing(m, tau).map(rad_to_deg);
    GlarePoint {
        p,
        q,
        k,
        w: f64::from(q) * tau.cos(),
        tau_deg: rad_to_deg(tau).clamp(0.0, 90.0),
        tau_prime_deg: tau_prime,
        deviation_deg: rad_to_deg(dev),
        deviation_slope: slope.is_finite().then_some(slope),
        intensity_par: ip,
        intensity_perp: is,
        relative_intensity: None,
        visible: false,
        divergent,
    }
}
