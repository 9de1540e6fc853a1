//! Tables of `glare orders`: GO glare points at one angle or over a range, and the wave answer.

use crate::error::Result;
use crate::hierarchy::OrdersAnswer;
use crate::study::orders::{OrdersAtLight, OrdersOverRange, WaveComparison};
use serde::Serialize;
use serde_json::{json, Value};
use std::fmt::Write as _;

/// The JSON of one light: the result plus `plot_uv` (the camera view written, if any) and
/// `elapsed_s`. Refuses a NaN.
pub fn orders_json(result: &OrdersAtLight, plot_uv: Option<&str>, elapsed_s: f64) -> Result<Value> {
    let mut v = super::json_value(result, "glare_points")?;
    v["plot_uv"] = json!(plot_uv);
    v["elapsed_s"] = json!(elapsed_s);
    Ok(v)
}

/// The JSON of `glare orders --theta-range`: the result plus `theta_range` {start, stop, step},
/// `plot` (the map written, if any), `model` and `elapsed_s`. Typed, so a dense map (180 001
/// angles) is written straight from the result instead of through a JSON tree ~10× its size.
#[derive(Debug, Serialize)]
pub struct OrdersRangeReport<'a> {
    #[serde(flatten)]
    pub range: &'a OrdersOverRange,
    pub theta_range: ThetaRange,
    pub plot: Option<&'a str>,
    pub model: &'a str,
    pub elapsed_s: f64,
}

/// The angles of a range, degrees.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ThetaRange {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
}

/// [`OrdersRangeReport`] of `range`, refusing a NaN anywhere in it.
pub fn orders_range_json<'a>(
    range: &'a OrdersOverRange,
    (start, stop, step): (f64, f64, f64),
    plot: Option<&'a str>,
    model: &'a str,
    elapsed_s: f64,
) -> Result<OrdersRangeReport<'a>> {
    super::require_finite(range, "results")?;
    Ok(OrdersRangeReport {
        range,
        theta_range: ThetaRange { start, stop, step },
        plot,
        model,
        elapsed_s,
    })
}

/// The GO table of one light: every glare point with its image-plane position (u, v) and its
/// status on the drop.
pub fn orders_table(result: &OrdersAtLight) -> String {
    let placed = &result.placed;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "light θ = {}°, Φ = {}°, {} → scattering angle Θ = {:.6}°, m = {}",
        result.theta_deg,
        result.elevation_deg,
        result.side,
        placed.scattering_angle_deg,
        placed.m_relative
    );
    match placed.contact_angle_deg {
        Some(gamma) => {
            let _ = writeln!(out, "sessile cap, contact angle γ = {gamma}°");
        }
        None => {
            let _ = writeln!(out, "free sphere");
        }
    }
    let _ = writeln!(
        out,
        "{:>3} {:>3} {:>4} {:>9} {:>9} {:>9} {:>12} {:>12} {:>10} {:>8} {:>8} {:>9} {:>7}",
        "p",
        "q",
        "k",
        "w",
        "τ [°]",
        "τ' [°]",
        "I∥",
        "I⊥",
        "relative",
        "u",
        "v",
        "status",
        "visible"
    );
    let fmt_opt = |v: Option<f64>, width: usize| match v {
        Some(x) => format!("{x:>width$.4e}"),
        None => format!("{:>width$}", "—"),
    };
    for point in &placed.glare_points {
        let g = &point.go;
        let tp = g
            .tau_prime_deg
            .map(|t| format!("{t:>9.4}"))
            .unwrap_or_else(|| format!("{:>9}", "—"));
        let rel = if g.divergent {
            format!("{:>10}", "divergent")
        } else {
            fmt_opt(g.relative_intensity, 10)
        };
        let _ = writeln!(
            out,
            "{:>3} {:>3} {:>4} {:>9.5} {:>9.4} {} {} {} {} {:>8.4} {:>8.4} {:>9} {:>7}",
            g.p,
            g.q,
            g.k,
            g.w,
            g.tau_deg,
            tp,
            fmt_opt(g.intensity_par, 12),
            fmt_opt(g.intensity_perp, 12),
            rel,
            point.uv[0],
            point.uv[1],
            point.status.as_str(),
            if g.visible { "yes" } else { "no" }
        );
    }
    let _ = writeln!(out, "model: {}", result.model);
    out
}

/// The visible points at each angle of a range.
pub fn orders_range_table(range: &OrdersOverRange, model: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "m = {}  ({model})", range.m_relative);
    let _ = writeln!(out, "{:>8}  visible glare points: p(w)", "θ [°]");
    for r in &range.results {
        let list: Vec<String> = r
            .glare_points
            .iter()
            .filter(|g| g.visible)
            .map(|g| {
                format!(
                    "{}({:+.3}{})",
                    g.p,
                    g.w,
                    if g.divergent { ", divergent" } else { "" }
                )
            })
            .collect();
        let _ = writeln!(out, "{:>8.3}  {}", r.theta_deg, list.join(" "));
    }
    out
}

/// The wave answer: orders ranked by image peak, GO beside them, and the differences.
pub fn wave_table(wave: &WaveComparison) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\nwave optics: glare image (paper Eq. 4) per Debye order, {} mm drop, x = {:.1}, b/l = {}°, window {:.2}…{:.2}°",
        wave.diameter_mm, wave.x, wave.half_aperture_deg, wave.window_deg.0, wave.window_deg.1
    );
    let _ = writeln!(
        out,
        "{:>4} {:>3} {:>9} {:>12} {:>10} {:>7} {:>7}  {:<22} GO sweep of w over the window",
        "rank", "p", "peak w", "peak |A|²", "relative", "visible", "GO vis", "GO w at θ"
    );
    for o in &wave.orders {
        let go_w: Vec<String> = o.go_w.iter().map(|w| format!("{w:+.3}")).collect();
        let sweep: Vec<String> = o
            .go_sweep_ranges
            .iter()
            .map(|(a, b)| format!("{a:+.3}…{b:+.3}"))
            .collect();
        let _ = writeln!(
            out,
            "{:>4} {:>3} {:>+9.4} {:>12.4e} {:>10.3e} {:>7} {:>7}  {:<22} {}",
            o.rank,
            o.p,
            o.peak_w,
            o.peak_intensity,
            o.relative_peak,
            if o.visible { "yes" } else { "no" },
            if o.go_visible { "yes" } else { "no" },
            if go_w.is_empty() {
                "—".to_string()
            } else {
                go_w.join(" ")
            },
            if sweep.is_empty() {
                "none".to_string()
            } else {
                sweep.join(", ")
            }
        );
    }
    if wave.differences.is_empty() {
        let _ = writeln!(
            out,
            "GO and wave optics agree on the visible orders and their positions."
        );
    } else {
        let _ = writeln!(out, "where GO and wave optics differ:");
        for d in &wave.differences {
            let _ = writeln!(out, "  - {d}");
        }
    }
    out
}

/// The JSON of `glare orders --model`: the answer with `model` (the answer's model line and
/// where m came from) and `elapsed_s`. Refuses a NaN.
pub fn model_answer_json(answer: &OrdersAnswer, model: &str, elapsed_s: f64) -> Result<Value> {
    let mut v = super::json_value(answer, "orders")?;
    v["model"] = json!(model);
    v["elapsed_s"] = json!(elapsed_s);
    Ok(v)
}

/// The table of `glare orders --model TEXT`: per order the model that answered, I∥ and I⊥ over
/// x², the relative intensity, visibility, error estimate and the GO positions w.
pub fn model_answer_table(answer: &OrdersAnswer, selection_text: &str, model: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "θ = {}°, x = {:.1}, m = {:.6}, --model {selection_text}",
        answer.theta_deg, answer.x, answer.m_relative
    );
    let _ = writeln!(
        out,
        "{:>3} {:>6} {:>11} {:>11} {:>9} {:>8} {:>9}  GO w",
        "p", "model", "I∥ /x²", "I⊥ /x²", "relative", "visible", "error"
    );
    for o in &answer.orders {
        let error = o
            .error_estimate
            .map_or("-".to_string(), |e| format!("{e:.1e}"));
        let w: Vec<String> = o.go_w.iter().map(|w| format!("{w:+.4}")).collect();
        let bow = o
            .rainbow_deg
            .map_or(String::new(), |r| format!("  (bow at {r:.3}°)"));
        let _ = writeln!(
            out,
            "{:>3} {:>6} {:>11.4e} {:>11.4e} {:>9.2e} {:>8} {:>9}  {}{}",
            o.p,
            o.model.name(),
            o.intensity_par,
            o.intensity_perp,
            o.relative_intensity,
            if o.visible { "yes" } else { "no" },
            error,
            w.join(" "),
            bow
        );
    }
    let _ = writeln!(out, "model: {model}");
    out
}
