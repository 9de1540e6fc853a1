//! The model hierarchy for "how bright is order p at θ": GO → Airy → one Debye order → Mie, each
//! with an error estimate and a cost estimate, and the choice of the cheapest model that meets
//! a tolerance ([`choose`]). `glare orders --model auto` and the convergence study
//! (`glare convergence models`, [`model_convergence`]) use it.
//!
//! The question is the far-field |S_p(θ)|² of one Debye order (what a glare point of order p
//! sends towards θ). Its error is measured relative to the order's reference intensity: the
//! primary maximum of its bow when θ is within [`BOW_REACH_Z`] Airy units of a rainbow of order
//! p, else the order's GO intensity at θ.
//!
//! | model | answers | error estimate | cost |
//! |---|---|---|---|
//! | GO (coherent ray sum, `airy::ray_sum`) | any order away from caustics | near a bow: its distance from the corrected Airy form / the asymptotic 2(5/72)/ζ (airy error.rs); elsewhere [`go_error_away_from_bows`] (measured), plus a grazing-edge term; none near 0°/180°, at grazing edges, in an order's shadow, for bubbles' transmitted orders | ~µs per angle |
//! | Airy (`airy::AiryRainbow`) | orders with a rainbow within reach | `AiryRainbow::error_estimate` (fitted to Debye) | ~µs per angle |
//! | one Debye order (`debye`) | any order, any θ | ~1e-10 (numerical; Debye orders + remainder = Mie to ~1e-12 of max\|S\|) | O(x) coefficients + O(x) per angle |
//! | Mie (`mie`) | the total \|S\|² only | not an answer for one order (all orders interfere) | as Debye, ~0.4× |
//!
//! Cost constants were measured with `glare convergence models` on an Intel Xeon @ 2.00 GHz with
//! AVX-512, under load (see [`COSTS`]); they are estimates for ranking models, not promises.

mod convergence;
mod orders;

pub use convergence::{
    convergence_figures, model_convergence, model_convergence_estimate, model_convergence_with,
    ConvergenceCase, ModelConvergence, ModelPoint, MODEL_STUDY_ORDERS, MODEL_STUDY_POINTS,
    MODEL_STUDY_XS, MODEL_STUDY_Z_WINDOW,
};
pub use orders::{answer, orders_at, OrderIntensity, OrdersAnswer, Selection};

use crate::airy::AiryRainbow;
use crate::error::{require_in_range, GlareError, Result};
use crate::go;
use crate::mie;

/// A model of the hierarchy, cheapest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Model {
    /// Geometrical optics: the coherent sum of the order's rays (airy::ray_sum).
    Go,
    /// Airy theory at the order's rainbow (plus its other rays, airy::AiryRainbow).
    Airy,
    /// The Debye term of order p (debye::amplitudes).
    DebyeOrder,
    /// Lorenz–Mie: the total amplitude, all orders together.
    Mie,
}

impl Model {
    pub const ALL: [Model; 4] = [Model::Go, Model::Airy, Model::DebyeOrder, Model::Mie];

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Model::Go => "go",
            Model::Airy => "airy",
            Model::DebyeOrder => "debye",
            Model::Mie => "mie",
        }
    }

    /// Parses `go`, `airy`, `debye`, `mie`.
    pub fn parse(text: &str) -> Result<Model> {
        Model::ALL
            .into_iter()
            .find(|m| m.name() == text)
            .ok_or_else(|| GlareError::invalid("model", text, "one of go, airy, debye, mie"))
    }
}

/// Cost model: seconds = `per_angle` × angles (GO, Airy) or `per_term` × N + `per_term_angle`
/// × N × angles (Debye order, Mie), N = Wiscombe's terms.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CostModel {
    pub go_per_angle: f64,
    pub airy_per_angle: f64,
    pub debye_per_term: f64,
    pub debye_per_term_angle: f64,
    pub mie_per_term: f64,
    pub mie_per_term_angle: f64,
}

/// Single-thread costs, fitted by `references/fit_costs.py` (least squares on the relative error
/// of `study::image::estimate`'s formula over `glare image --theta 95 --m 1.3317 --x X
/// [--orders all]`, x = 1e4 … 3e5, and single-angle `glare mie` / `glare debye` runs) on an
/// Intel Xeon @ 2.00 GHz with AVX-512, 2 cores: the quiet fit (load ≈ 1) gave
/// b, d = 5.0e-10, 2.6e-10 and the fit at load ≈ 6 (references/bench/costs-2026-12-16-load6.json)
/// 6.3e-10, 3.7e-10; these are between the two. Re-fit after a kernel change.
pub const COSTS: CostModel = CostModel {
    go_per_angle: 2.7e-6,
    airy_per_angle: 3.5e-6,
    debye_per_term: 4.5e-7,
    debye_per_term_angle: 3.0e-10,
    mie_per_term: 1.5e-7,
    mie_per_term_angle: 5.5e-10,
};

impl CostModel {
    /// Estimated seconds for `angles` angles of one order with `model` at size parameter x.
    pub fn seconds(&self, model: Model, x: f64, angles: usize) -> f64 {
        self.series_seconds(model, mie::wiscombe_terms(x), angles, 1.0)
    }

    /// Seconds for `terms` terms at `angles` angles of one order with `model`, the angle part
    /// spread over `threads` threads (the amplitude kernels split the angles).
    pub fn series_seconds(&self, model: Model, terms: usize, angles: usize, threads: f64) -> f64 {
        let n = terms as f64;
        let a = angles as f64 / threads.max(1.0);
        match model {
            Model::Go => self.go_per_angle * a,
            Model::Airy => self.airy_per_angle * a,
            Model::DebyeOrder => self.debye_per_term * n + self.debye_per_term_angle * n * a,
            Model::Mie => self.mie_per_term * n + self.mie_per_term_angle * n * a,
        }
    }
}

/// GO error beyond a bow's reach, relative to the GO intensity: BOW_TAIL |z|^{−3/2} (the
/// 1/ζ of DLMF 9.7.9 and the quartic phase Airy leaves out; measured 2.3e-3 at z ≈ −40,
/// x = 1e5, water p = 2).
const BOW_TAIL: f64 = 1.5;

/// θ within this many Airy units |z| of a rainbow of order p counts as "near its bow".
pub const BOW_REACH_Z: f64 = 40.0;

/// Least error claimed for GO or Airy within reach of a bow, relative to its peak: deep on the
/// dark side both fall off as exp(−4/3 z^{3/2}) while the Debye term keeps a floor (measured
/// ≤ 1.2e-7 at x = 1e3, ≤ 2e-8 at 1e4, m = 1.33 and 1.5, p = 2…4; tests/hierarchy.rs).
pub const NEAR_BOW_FLOOR: f64 = 1e-6;

/// Numerical error of one Debye order (double precision; tests/debye.rs holds orders +
/// remainder = Mie to ≤ 1e-12 of max|S|).
pub const DEBYE_ERROR: f64 = 1e-10;

/// A sphere for the hierarchy: size parameter and real relative index.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Sphere {
    pub x: f64,
    pub m: f64,
}

impl Sphere {
    pub fn new(x: f64, m: f64) -> Result<Sphere> {
        require_in_range("x", x, 1.0, mie::X_MAX)?;
        if !(m.is_finite() && m > 0.0 && m != 1.0) {
            return Err(GlareError::invalid(
                "m_relative",
                m,
                "a real relative index > 0, ≠ 1",
            ));
        }
        Ok(Sphere { x, m })
    }
}

/// One model's estimates for one question.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModelEstimate {
    pub model: Model,
    /// Estimated error of |S_p|² relative to the order's reference intensity (max of ∥, ⊥);
    /// `None`: this model cannot answer here.
    pub error: Option<f64>,
    /// Estimated run time for the question's angles, seconds.
    pub cost_seconds: f64,
    /// Why (what limits the model here).
    pub note: String,
}

/// The choice for one order at one angle.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModelChoice {
    pub p: u32,
    pub theta_deg: f64,
    pub tolerance: f64,
    /// The cheapest model whose error estimate meets the tolerance; if none does, the most
    /// accurate one (`meets_tolerance` false).
    pub chosen: Model,
    pub meets_tolerance: bool,
    pub estimates: Vec<ModelEstimate>,
}

/// Measured error of the GO ray sum of one order against its Debye term, away from rainbows,
/// the axis and grazing edges, as max(|ΔI∥|, |ΔI⊥|) over the order's unpolarized GO intensity
/// at θ: the model 0.2/x^{1/2} + 0.5/(x sin θ), plus for p = 0 the forward diffraction that the
/// Debye p = 0 term carries, x^{−1/2} θ^{−3/2} (Fraunhofer amplitude x² J₁(xθ)/(xθ) against
/// the reflected x√R/2). Bounds the measured error at m = 1.3317, 1.5, x = 1e3…1e5,
/// θ = 5…175° (tests/hierarchy.rs).
pub fn go_error_away_from_bows(x: f64, theta_deg: f64, p: u32) -> f64 {
    let t = theta_deg.to_radians();
    let far = GO_FAR_A / x.sqrt() + GO_FAR_B / (x * t.sin().max(1e-12));
    let forward = if p == 0 {
        x.powf(-0.5) * t.max(1e-12).powf(-1.5)
    } else {
        0.0
    };
    far + forward
}
const GO_FAR_A: f64 = 0.2;
const GO_FAR_B: f64 = 0.5;

/// The grazing edge of order p ≥ 1 (degrees): the scattering angle of its ray at τ → 0 (m > 1)
/// or at the critical angle cos τ = m (m < 1), where the order's rays end (paper Eq. 2).
pub fn grazing_edge_deg(p: u32, m: f64) -> Result<Option<f64>> {
    if p == 0 {
        return Ok(None);
    }
    let tau = if m > 1.0 { 0.0 } else { m.acos().to_degrees() };
    Ok(go::deviation_deg(p, m, tau)?
        .map(|d| d.to_radians().cos().clamp(-1.0, 1.0).acos().to_degrees()))
}

/// GO error next to a grazing edge (surface waves and the Fock transition, Nussenzveig 1992
/// ch. 4), in s = |θ − θ_edge| x^{1/3} (radians): none for s < [`EDGE_S_MIN`], else
/// 4 e^{−0.6 s} (fitted as an upper envelope at m = 1.3317, 1.5, x = 1e3…1e5; measured e.g.
/// 0.44 at s = 2, 0.12 at s = 3, 1.5e-2 at s = 6, 1.5e-3 at s = 12).
fn edge_error(s: f64) -> Option<f64> {
    (s >= EDGE_S_MIN).then(|| 4.0 * (-0.6 * s).exp())
}
/// Inside s = |θ − θ_edge| x^{1/3} < 2 GO has no error estimate.
pub const EDGE_S_MIN: f64 = 2.0;

/// Degrees around 0°/180° inside which GO has no error estimate (axial focus, glory):
/// 3 x^{−1/3} radians; beyond it the GO estimate adds the edge term of the distance to the axis.
fn go_exclusion_deg(x: f64) -> f64 {
    (3.0 * x.powf(-1.0 / 3.0)).to_degrees()
}

/// The order's bow, when θ lies within [`BOW_REACH_Z`] of it and Airy theory applies.
fn bow_near(sphere: Sphere, p: u32, theta_deg: f64) -> Option<AiryRainbow> {
    let airy = AiryRainbow::new(p, sphere.m, sphere.x).ok()?;
    (airy.z(theta_deg).abs() <= BOW_REACH_Z).then_some(airy)
}

/// Error and cost estimates of every model for |S_p(θ)|² of order p at θ (degrees), for
/// `angles` angles around θ (the cost scales with them).
pub fn estimates(
    sphere: Sphere,
    p: u32,
    theta_deg: f64,
    angles: usize,
) -> Result<Vec<ModelEstimate>> {
    require_in_range("theta_deg", theta_deg, 0.0, 180.0)?;
    if p > go::PMAX_LIMIT {
        return Err(GlareError::invalid(
            "p",
            p,
            format!("0 ≤ p ≤ {}", go::PMAX_LIMIT),
        ));
    }
    let angles = angles.max(1);
    let cost = |model| COSTS.seconds(model, sphere.x, angles);
    let bow = bow_near(sphere, p, theta_deg);
    let axis = go_exclusion_deg(sphere.x);
    let near_axis = theta_deg < axis || theta_deg > 180.0 - axis;
    let edge = match grazing_edge_deg(p, sphere.m)? {
        Some(e) => edge_error((theta_deg - e).abs().to_radians() * sphere.x.cbrt()).ok_or(e),
        None => Ok(0.0),
    };
    // Glory and forward focus decay away from the axis like the edge's surface waves.
    let axis_s = theta_deg.min(180.0 - theta_deg).to_radians() * sphere.x.cbrt();
    let edge_term = edge.unwrap_or(0.0) + edge_error(axis_s).unwrap_or(0.0);

    let (go_error, go_note) = if near_axis {
        (
            None,
            format!("within {axis:.2}° of 0°/180°: axial focus / glory, GO diverges"),
        )
    } else if sphere.m < 1.0 && p > 0 {
        (
            None,
            "bubble (m < 1): GO of the transmitted orders is not validated here".into(),
        )
    } else if let Err(e) = edge {
        (
            None,
            format!("within {EDGE_S_MIN}·x^(-1/3) rad of the order's grazing edge at {e:.3}°: surface waves, no GO estimate"),
        )
    } else if bow.is_none()
        && crate::airy::ray_amplitudes(p, sphere.m, sphere.x, theta_deg)?.is_empty()
    {
        (
            None,
            format!(
                "no GO ray of order {p} reaches θ (its shadow): GO says 0, with no error estimate"
            ),
        )
    } else if let Some(airy) = &bow {
        let e = airy.go_error_estimate(theta_deg)?;
        (
            Some(e.parallel.max(e.perpendicular).max(NEAR_BOW_FLOOR) + edge_term),
            format!(
                "near the p = {p} rainbow at {:.3}° (z = {:.2}): ray sum against the corrected Airy form",
                airy.rainbow_deg(),
                airy.z(theta_deg)
            ),
        )
    } else {
        // Beyond the bow's reach its tail still shows in the ray sum: 1.5 |z|^{−3/2}.
        let tail = AiryRainbow::new(p, sphere.m, sphere.x)
            .map_or(0.0, |a| BOW_TAIL * a.z(theta_deg).abs().powf(-1.5));
        (
            Some(go_error_away_from_bows(sphere.x, theta_deg, p) + edge_term + tail),
            "away from rainbows: measured GO error model (hierarchy::go_error_away_from_bows)"
                .into(),
        )
    };
    let (airy_error, airy_note) = match &bow {
        Some(airy) if !near_axis && edge.is_ok() => {
            let e = airy.error_estimate(theta_deg)?;
            (
                Some(e.parallel.max(e.perpendicular).max(NEAR_BOW_FLOOR) + edge_term),
                format!(
                    "z = {:.2} from the bow (error model fitted to Debye)",
                    airy.z(theta_deg)
                ),
            )
        }
        _ => (
            None,
            match crate::airy::AiryRainbow::new(p, sphere.m, sphere.x) {
                Err(e) => format!("no Airy form: {e}"),
                Ok(_) if bow.is_some() => "at a grazing edge or the axis: no Airy estimate".into(),
                Ok(_) => format!("θ is more than {BOW_REACH_Z} Airy units from the p = {p} bow"),
            },
        ),
    };
    Ok(vec![
        ModelEstimate {
            model: Model::Go,
            error: go_error,
            cost_seconds: cost(Model::Go),
            note: go_note,
        },
        ModelEstimate {
            model: Model::Airy,
            error: airy_error,
            cost_seconds: cost(Model::Airy),
            note: airy_note,
        },
        ModelEstimate {
            model: Model::DebyeOrder,
            error: Some(DEBYE_ERROR),
            cost_seconds: cost(Model::DebyeOrder),
            note: "exact for the order (numerical error only)".into(),
        },
        ModelEstimate {
            model: Model::Mie,
            error: None,
            cost_seconds: cost(Model::Mie),
            note: "gives the total |S|² of all orders, not one order".into(),
        },
    ])
}

/// The cheapest model whose error estimate meets `tolerance` for |S_p(θ)|².
pub fn choose(
    sphere: Sphere,
    p: u32,
    theta_deg: f64,
    tolerance: f64,
    angles: usize,
) -> Result<ModelChoice> {
    if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0) {
        return Err(GlareError::invalid(
            "tolerance",
            tolerance,
            "a relative error in (0, 1)",
        ));
    }
    let estimates = estimates(sphere, p, theta_deg, angles)?;
    let meeting = estimates
        .iter()
        .filter(|e| e.error.is_some_and(|v| v <= tolerance))
        .min_by(|a, b| a.cost_seconds.total_cmp(&b.cost_seconds));
    let (chosen, meets) = match meeting {
        Some(e) => (e.model, true),
        None => (
            estimates
                .iter()
                .filter_map(|e| e.error.map(|v| (e.model, v)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map_or(Model::DebyeOrder, |(m, _)| m),
            false,
        ),
    };
    Ok(ModelChoice {
        p,
        theta_deg,
        tolerance,
        chosen,
        meets_tolerance: meets,
        estimates,
    })
}

/// A drop as `glare orders --model` gives it: diameter, vacuum wavelength and media, and
/// optionally the real relative index for GO given directly.
#[derive(Debug, Clone, PartialEq)]
pub struct DropQuery {
    pub diameter_mm: f64,
    pub wavelength_nm: f64,
    /// Re m given directly (`--index`); else the media's at the wavelength.
    pub index: Option<f64>,
    pub media: crate::scene::input::MediaChoice,
}

/// [`answer`] for a drop: x = π d n_surrounding / λ, m given or the media's Re m at λ (as
/// [`crate::study::orders::go_index`]), the media resolved once; the model line ends with where
/// m came from.
pub fn answer_for_drop(
    drop: &DropQuery,
    theta_deg: f64,
    pmax: u32,
    selection: Selection,
    threshold: f64,
) -> Result<OrdersAnswer> {
    let wl = drop.wavelength_nm;
    crate::error::require_positive("wavelength", wl)?;
    let t = drop.media.temperature_c;
    let rel = crate::scene::Media::resolve(&drop.media.medium, &drop.media.surrounding, &[t])?
        .relative_index(t, wl)?;
    let x = crate::units::size_parameter(drop.diameter_mm, wl, rel.n_surrounding.re)?;
    let (m, index_model) = match drop.index {
        // a given index needs no media (go_index returns before reading any)
        Some(_) => drop.media.go_index(drop.index, Some(wl))?,
        None => go_index_of(&rel)?,
    };
    let mut result = answer(Sphere::new(x, m)?, theta_deg, pmax, selection, threshold)?;
    result.model = format!("{}; m from {index_model}", result.model);
    Ok(result)
}

/// Re m of resolved media and its model line, as [`crate::study::orders::go_index`] words it.
fn go_index_of(rel: &crate::medium::RelativeIndexValue) -> Result<(f64, String)> {
    let m = rel.m_relative.re;
    if m == 1.0 {
        return Err(GlareError::invalid(
            "m_relative",
            m,
            "a relative index ≠ 1: particle and surrounding have the same index",
        ));
    }
    let mut model = format!("{} at {} nm (vacuum)", rel.model, rel.wavelength_nm);
    if rel.m_relative.im != 0.0 {
        model.push_str(&format!(
            "; GO uses Re(m), Im(m) = {:e} ignored",
            rel.m_relative.im
        ));
    }
    Ok((m, model))
}
