//! "Which orders appear at θ, how bright": per-order |S_p(θ)|² from a fixed model or from the
//! cheapest model meeting a tolerance ([`super::choose`]). Used by `glare orders --model`.

use super::{choose, estimates, Model, ModelChoice, Sphere, BOW_REACH_Z};
use crate::airy::{ray_amplitudes, AiryRainbow};
use crate::debye::{amplitudes, Component, DebyeCoefficients};
use crate::error::{GlareError, Result};
use num_complex::Complex64;

/// How each order's model is picked.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// The same model for every order (Airy falls back to GO for orders without a bow in reach).
    Fixed(Model),
    /// The cheapest model whose error estimate meets the tolerance, per order.
    Auto { tolerance: f64 },
}

/// One order's far-field intensity at θ.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct OrderIntensity {
    pub p: u32,
    /// The model that produced the numbers.
    pub model: Model,
    /// |S2|²/x² (∥) and |S1|²/x² (⊥): the GO normalization (|S_p|² ≈ x²·intensity).
    pub intensity_par: f64,
    pub intensity_perp: f64,
    /// Unpolarized intensity over the brightest order's.
    pub relative_intensity: f64,
    /// relative_intensity ≥ threshold.
    pub visible: bool,
    /// The model's error estimate (relative to the order's reference intensity).
    pub error_estimate: Option<f64>,
    /// GO positions w of the order's rays at θ (empty on the dark side of a bow).
    pub go_w: Vec<f64>,
    /// The order's rainbow angle when θ is near it.
    pub rainbow_deg: Option<f64>,
    /// The choice with every model's estimates (Auto only).
    pub choice: Option<ModelChoice>,
}

/// (p, model, its error estimate, GO w of the rays, rainbow angle, the choice).
type Row = (
    u32,
    Model,
    Option<f64>,
    Vec<f64>,
    Option<f64>,
    Option<ModelChoice>,
);

/// Per-order intensities at θ (degrees) for orders 0..=pmax that send light towards θ: those
/// with GO rays at θ, those with a rainbow within [`BOW_REACH_Z`] Airy units (their dark side
/// included), and with `Fixed(DebyeOrder)` every order.
pub fn orders_at(
    sphere: Sphere,
    theta_deg: f64,
    pmax: u32,
    selection: Selection,
    threshold: f64,
) -> Result<Vec<OrderIntensity>> {
    crate::error::require_in_range("theta_deg", theta_deg, 0.0, 180.0)?;
    if !(threshold > 0.0 && threshold <= 1.0) {
        return Err(GlareError::invalid(
            "threshold",
            threshold,
            "a relative intensity in (0, 1]",
        ));
    }
    if selection == Selection::Fixed(Model::Mie) {
        return Err(GlareError::invalid(
            "model",
            "mie",
            "go, airy or debye: Mie gives the total |S|² of all orders, not one order's",
        ));
    }
    let interior = theta_deg > 0.0 && theta_deg < 180.0;
    let mut rows: Vec<Row> = Vec::new();
    for p in 0..=pmax {
        let rays = if interior {
            ray_amplitudes(p, sphere.m, sphere.x, theta_deg)?
        } else {
            Vec::new()
        };
        let bow = AiryRainbow::new(p, sphere.m, sphere.x)
            .ok()
            .filter(|a| a.z(theta_deg).abs() <= BOW_REACH_Z);
        let all = selection == Selection::Fixed(Model::DebyeOrder);
        if rays.is_empty() && bow.is_none() && !all {
            continue;
        }
        let est = estimates(sphere, p, theta_deg, 1)?;
        let error_of = |model| est.iter().find(|e| e.model == model).and_then(|e| e.error);
        let (model, choice) = match selection {
            Selection::Fixed(Model::Airy) if bow.is_some() && interior => (Model::Airy, None),
            Selection::Fixed(Model::Airy) => (Model::Go, None),
            Selection::Fixed(m) => (m, None),
            Selection::Auto { tolerance } => {
                let c = choose(sphere, p, theta_deg, tolerance, 1)?;
                (c.chosen, Some(c))
            }
        };
        let model = if model == Model::Go && !interior {
            Model::DebyeOrder
        } else {
            model
        };
        let go_w = rays.iter().map(|r| r.w).collect();
        rows.push((
            p,
            model,
            error_of(model),
            go_w,
            bow.map(|b| b.rainbow_deg()),
            choice,
        ));
    }
    // Debye orders in one pass of the shared kernel.
    let debye_orders: Vec<usize> = rows
        .iter()
        .filter(|r| r.1 == Model::DebyeOrder)
        .map(|r| r.0 as usize)
        .collect();
    let debye = if debye_orders.is_empty() {
        None
    } else {
        let c = DebyeCoefficients::new(sphere.x, Complex64::new(sphere.m, 0.0))?;
        let parts: Vec<Component> = debye_orders.iter().map(|&p| Component::Order(p)).collect();
        Some(amplitudes(&c, &parts, &[theta_deg])?)
    };
    let x2 = sphere.x * sphere.x;
    let mut out = Vec::with_capacity(rows.len());
    for (p, model, error, go_w, rainbow, choice) in rows {
        let (s1, s2) = match model {
            Model::Go => crate::airy::ray_sum(p, sphere.m, sphere.x, theta_deg)?,
            Model::Airy => {
                let a = AiryRainbow::new(p, sphere.m, sphere.x)?.amplitude(theta_deg)?;
                (a.s1, a.s2)
            }
            Model::DebyeOrder => {
                let d = debye
                    .as_ref()
                    .ok_or_else(|| GlareError::invalid("debye", p, "computed"))?;
                let k = debye_orders
                    .iter()
                    .position(|&q| q == p as usize)
                    .unwrap_or(0);
                (d.s1()[k][0], d.s2()[k][0])
            }
            Model::Mie => unreachable_mie()?,
        };
        out.push(OrderIntensity {
            p,
            model,
            intensity_par: s2.norm_sqr() / x2,
            intensity_perp: s1.norm_sqr() / x2,
            relative_intensity: 0.0,
            visible: false,
            error_estimate: error,
            go_w,
            rainbow_deg: rainbow,
            choice,
        });
    }
    let brightest = out
        .iter()
        .map(|o| 0.5 * (o.intensity_par + o.intensity_perp))
        .fold(0.0, f64::max);
    for o in &mut out {
        let mean = 0.5 * (o.intensity_par + o.intensity_perp);
        o.relative_intensity = if brightest > 0.0 {
            mean / brightest
        } else {
            0.0
        };
        o.visible = o.relative_intensity >= threshold;
    }
    Ok(out)
}

/// Mie is refused before any order is evaluated (see `orders_at`).
fn unreachable_mie() -> Result<(Complex64, Complex64)> {
    Err(GlareError::invalid(
        "model",
        "mie",
        "a per-order model (go, airy, debye)",
    ))
}

impl Selection {
    /// `go`, `airy`, `debye` (fixed) or `auto` (cheapest model meeting `tolerance`).
    pub fn parse(text: &str, tolerance: f64) -> Result<Selection> {
        if text == "auto" {
            return Ok(Selection::Auto { tolerance });
        }
        match Model::parse(text) {
            Ok(Model::Mie) | Err(_) => Err(GlareError::invalid(
                "model",
                text,
                "one of go, airy, debye, auto (Mie gives all orders together, not one)",
            )),
            Ok(m) => Ok(Selection::Fixed(m)),
        }
    }
}

/// "Which orders appear at θ, how bright, by which model": the typed answer of
/// `glare orders --model`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct OrdersAnswer {
    pub theta_deg: f64,
    pub x: f64,
    pub m_relative: f64,
    pub selection: Selection,
    pub threshold: f64,
    pub orders: Vec<OrderIntensity>,
    pub model: String,
}

/// [`orders_at`] with its model line.
pub fn answer(
    sphere: Sphere,
    theta_deg: f64,
    pmax: u32,
    selection: Selection,
    threshold: f64,
) -> Result<OrdersAnswer> {
    let orders = orders_at(sphere, theta_deg, pmax, selection, threshold)?;
    let how = match selection {
        Selection::Fixed(Model::Go) => "GO ray sums (airy::ray_sum)".to_string(),
        Selection::Fixed(Model::Airy) => format!(
            "Airy theory for orders with a bow within {BOW_REACH_Z} Airy units, GO ray sums \
             for the others"
        ),
        Selection::Fixed(_) => "the Debye term of each order (debye::amplitudes)".to_string(),
        Selection::Auto { tolerance } => format!(
            "per order the cheapest of GO, Airy, Debye order whose error estimate meets \
             {tolerance:e} (hierarchy::choose)"
        ),
    };
    Ok(OrdersAnswer {
        theta_deg,
        x: sphere.x,
        m_relative: sphere.m,
        selection,
        threshold,
        orders,
        model: format!(
            "{how}; intensity |S_p|²/x² per polarization, error relative to the order's bow \
             peak near a rainbow, else to its GO intensity; orders 0..=pmax reaching θ"
        ),
    })
}
