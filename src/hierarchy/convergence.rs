//! Error against run time of the four models (and the corrected Airy form) around the rainbows
//! of orders p, for several x: the data of `glare convergence models` and its plot.
//!
//! For each (p, x) the window is z ∈ [z_lo, z_hi] around the bow (primary maximum and the first
//! supernumeraries). The reference is the Debye term of order p; each model's error is
//! max over the window of |I_model − I_debye| / max I_debye, for the unpolarized intensity
//! (|S1|² + |S2|²)/2 and per polarization; its run time is the wall time of evaluating it at
//! the window's angles (Debye and Mie: coefficients included, one run; GO and Airy: best of 3). The Debye term's own error is
//! its distance from a run with 5 % + 20 more partial waves. Mie answers the total of all
//! orders: its "error" is what the other orders add near this bow, i.e. why Mie does not
//! answer the per-order question.

use super::{estimates, Model, Sphere, COSTS};
use crate::airy::{ray_sum, AiryRainbow};
use crate::debye::{amplitudes, Component, DebyeCoefficients};
use crate::error::{GlareError, Result};
use crate::mie;
use crate::plot::{self, Figure, Rgb, Series, SeriesStyle};
use num_complex::Complex64;
use std::time::Instant;

/// One model at one (p, x).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModelPoint {
    /// "go", "airy", "airy_corrected" (to x^{−2/3} within |z| ≤ z_switch, Airy beyond),
    /// "debye", "mie".
    pub model: String,
    pub error: f64,
    pub error_par: f64,
    pub error_perp: f64,
    pub seconds: f64,
    /// The hierarchy's estimates for the same window (max over its angles; None: no estimate).
    pub estimated_error: Option<f64>,
    pub estimated_seconds: Option<f64>,
}

/// One order p at one x.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ConvergenceCase {
    pub p: u32,
    pub x: f64,
    pub rainbow_deg: f64,
    pub window_deg: (f64, f64),
    pub angles: usize,
    pub debye_terms: usize,
    pub models: Vec<ModelPoint>,
}

/// The whole study.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModelConvergence {
    /// The CPU the run times were measured on (/proc/cpuinfo "model name").
    pub cpu: String,
    pub m: f64,
    pub z_window: (f64, f64),
    pub cases: Vec<ConvergenceCase>,
}

/// The CPU's "model name" and core count from /proc/cpuinfo ("unknown CPU" elsewhere).
pub fn cpu_name() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let name = info
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split(':').nth(1))
        .map(|s| s.trim().to_string());
    let cores = info.lines().filter(|l| l.starts_with("processor")).count();
    name.map_or("unknown CPU".into(), |n| {
        format!("{n}, {cores} logical cores")
    })
}

/// Max over the window of |a − ref| / max ref.
fn window_error(values: &[f64], reference: &[f64]) -> f64 {
    let peak = reference.iter().cloned().fold(0.0, f64::max);
    if peak <= 0.0 {
        return f64::INFINITY;
    }
    values
        .iter()
        .zip(reference)
        .map(|(a, r)| {
            if a.is_finite() {
                (a - r).abs() / peak
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max)
}

/// (unpolarized, ∥, ⊥) window errors of amplitudes (s1, s2) against the reference.
fn errors(
    s1: &[Complex64],
    s2: &[Complex64],
    r1: &[Complex64],
    r2: &[Complex64],
) -> (f64, f64, f64) {
    let i = |a: &[Complex64]| a.iter().map(|v| v.norm_sqr()).collect::<Vec<_>>();
    let unpol = |a: &[Complex64], b: &[Complex64]| {
        a.iter()
            .zip(b)
            .map(|(u, v)| 0.5 * (u.norm_sqr() + v.norm_sqr()))
            .collect::<Vec<_>>()
    };
    (
        window_error(&unpol(s1, s2), &unpol(r1, r2)),
        window_error(&i(s2), &i(r2)),
        window_error(&i(s1), &i(r1)),
    )
}

/// Runs the study for real m, every x in `xs` and every order in `orders` (each must have a
/// rainbow), `points` angles over z ∈ `z_window`.
pub fn model_convergence(
    m: f64,
    xs: &[f64],
    orders: &[u32],
    z_window: (f64, f64),
    points: usize,
) -> Result<ModelConvergence> {
    model_convergence_with(m, xs, orders, z_window, points, &crate::progress::Silent)
}

/// Default size parameters of `glare convergence models` (`--x`), comma-separated text.
pub const MODEL_STUDY_XS: &str = "1e3,1e4,1e5";
/// Default orders p of the model study (`--orders`): the primary and secondary bows.
pub const MODEL_STUDY_ORDERS: &str = "2,3";
/// Default window in Airy units z around each bow (`--z-window`, LO:HI): the primary peak
/// (z = −1.02) and the first supernumeraries on the bright side, the fall-off on the dark side.
pub const MODEL_STUDY_Z_WINDOW: &str = "-4:3";
/// Default angles in the window (`--points`).
pub const MODEL_STUDY_POINTS: usize = 561;

/// What [`model_convergence`] will cost: per x the Mie coefficients and two Debye splits, per
/// (p, x) case two Debye-order and one Mie evaluation at `points` angles (GO and Airy take
/// microseconds).
pub fn model_convergence_estimate(
    xs: &[f64],
    orders: &[u32],
    points: usize,
) -> Result<crate::progress::CostEstimate> {
    let mut seconds = 0.0;
    for &x in xs {
        crate::error::require_positive("x", x)?;
        seconds += COSTS.seconds(Model::Mie, x, 0) + 2.0 * COSTS.seconds(Model::DebyeOrder, x, 0);
        seconds += orders.len() as f64
            * (2.0 * COSTS.seconds(Model::DebyeOrder, x, points)
                + COSTS.seconds(Model::Mie, x, points)
                + 3.0
                    * (COSTS.seconds(Model::Go, x, points)
                        + COSTS.seconds(Model::Airy, x, points)));
    }
    let largest = xs.iter().cloned().fold(0.0, f64::max);
    Ok(crate::progress::CostEstimate {
        estimated_s: seconds,
        basis: format!(
            "{} cases of {points} angles, x ≤ {largest:.0}; hierarchy::COSTS on one thread",
            xs.len() * orders.len()
        ),
        cheaper: vec![
            "smaller --x values (the cost grows as x)".into(),
            "fewer --orders".into(),
            "fewer --points".into(),
        ],
    })
}

/// [`model_convergence`], reporting each finished (p, x) case (one unit) to `progress`.
pub fn model_convergence_with(
    m: f64,
    xs: &[f64],
    orders: &[u32],
    z_window: (f64, f64),
    points: usize,
    progress: &dyn crate::progress::Progress,
) -> Result<ModelConvergence> {
    if !(z_window.0.is_finite() && z_window.1.is_finite() && z_window.0 < z_window.1) {
        return Err(GlareError::invalid(
            "z_window",
            format!("{:?}", z_window),
            "LO < HI, finite (Airy units around the bow)",
        ));
    }
    if xs.is_empty() || orders.is_empty() {
        return Err(GlareError::invalid(
            "xs/orders",
            "[]",
            "at least one x and one order",
        ));
    }
    if !(20..=20_000).contains(&points) {
        return Err(GlareError::invalid("points", points, "20 ≤ points ≤ 20000"));
    }
    let mut cases = Vec::new();
    progress.add_work((xs.len() * orders.len()) as u64);
    for &x in xs {
        let sphere = Sphere::new(x, m)?;
        let mc = Complex64::new(m, 0.0);
        // Mie once per x (it serves every order).
        let start = Instant::now();
        let mie_coefficients = mie::coefficients(x, mc, mie::TermRule::default())?;
        let mie_setup = start.elapsed().as_secs_f64();
        let start = Instant::now();
        let debye = DebyeCoefficients::for_mie(&mie_coefficients)?;
        let debye_setup = start.elapsed().as_secs_f64() + mie_setup;
        let finer = DebyeCoefficients::with_terms(x, mc, debye.terms() + debye.terms() / 20 + 20)?;
        for &p in orders {
            let airy = AiryRainbow::new(p, m, x)?;
            let thetas: Vec<f64> = (0..points)
                .map(|i| {
                    let z = z_window.0 + (z_window.1 - z_window.0) * i as f64 / (points - 1) as f64;
                    airy.theta_at_z(z)
                })
                .collect();
            if thetas.iter().any(|t| !(*t > 0.0 && *t < 180.0)) {
                return Err(GlareError::invalid(
                    "z_window",
                    format!("{:?}", z_window),
                    format!("a window inside 0…180° around the p = {p} bow at x = {x}"),
                ));
            }
            let start = Instant::now();
            let reference = amplitudes(&debye, &[Component::Order(p as usize)], &thetas)?;
            let debye_seconds = debye_setup + start.elapsed().as_secs_f64();
            let (r1, r2) = (&reference.s1()[0], &reference.s2()[0]);
            let fine = amplitudes(&finer, &[Component::Order(p as usize)], &thetas)?;

            let start = Instant::now();
            let total = mie::amplitudes(&mie_coefficients, &thetas)?;
            let mie_seconds = mie_setup + start.elapsed().as_secs_f64();

            // GO and Airy take microseconds: best of 3 (the first call also warms the caches).
            let mut go = Vec::new();
            let mut go_seconds = f64::INFINITY;
            let mut airy_values = Vec::new();
            let mut airy_seconds = f64::INFINITY;
            for _ in 0..3 {
                let start = Instant::now();
                go = thetas
                    .iter()
                    .map(|&t| ray_sum(p, m, x, t))
                    .collect::<Result<Vec<_>>>()?;
                go_seconds = go_seconds.min(start.elapsed().as_secs_f64());
                let start = Instant::now();
                airy_values = thetas
                    .iter()
                    .map(|&t| airy.amplitude(t))
                    .collect::<Result<Vec<_>>>()?;
                airy_seconds = airy_seconds.min(start.elapsed().as_secs_f64());
            }

            // The hierarchy's estimates over the window (max over angles).
            let mut estimated = std::collections::BTreeMap::<Model, Option<f64>>::new();
            for &t in thetas.iter().step_by(4) {
                for e in estimates(sphere, p, t, points)? {
                    let slot = estimated.entry(e.model).or_insert(Some(0.0));
                    *slot = match (*slot, e.error) {
                        (Some(a), Some(b)) => Some(a.max(b)),
                        _ => None,
                    };
                }
            }
            let cost = |model| Some(super::COSTS.seconds(model, x, points));

            let split = |v: &[(Complex64, Complex64)]| -> (Vec<Complex64>, Vec<Complex64>) {
                v.iter().cloned().unzip()
            };
            let (go1, go2) = split(&go);
            let (a1, a2): (Vec<_>, Vec<_>) = airy_values.iter().map(|a| (a.s1, a.s2)).unzip();
            // The corrected form where it is the better one (|z| ≤ z_switch, rainbow.rs), else Airy.
            let z_switch = airy.z_switch();
            let (c1, c2): (Vec<_>, Vec<_>) = airy_values
                .iter()
                .map(|a| match a.z.abs() <= z_switch {
                    true => (a.s1_corrected, a.s2_corrected),
                    false => (a.s1, a.s2),
                })
                .unzip();
            let point =
                |model: &str, e: (f64, f64, f64), seconds, est: Option<f64>, est_s| ModelPoint {
                    model: model.to_string(),
                    error: e.0,
                    error_par: e.1,
                    error_perp: e.2,
                    seconds,
                    estimated_error: est,
                    estimated_seconds: est_s,
                };
            let models = vec![
                point(
                    "go",
                    errors(&go1, &go2, r1, r2),
                    go_seconds,
                    estimated[&Model::Go],
                    cost(Model::Go),
                ),
                point(
                    "airy",
                    errors(&a1, &a2, r1, r2),
                    airy_seconds,
                    estimated[&Model::Airy],
                    cost(Model::Airy),
                ),
                point(
                    "airy_corrected",
                    errors(&c1, &c2, r1, r2),
                    airy_seconds,
                    None,
                    cost(Model::Airy),
                ),
                point(
                    "debye",
                    errors(&fine.s1()[0], &fine.s2()[0], r1, r2),
                    debye_seconds,
                    estimated[&Model::DebyeOrder],
                    cost(Model::DebyeOrder),
                ),
                point(
                    "mie",
                    errors(&total.s1, &total.s2, r1, r2),
                    mie_seconds,
                    None,
                    cost(Model::Mie),
                ),
            ];
            cases.push(ConvergenceCase {
                p,
                x,
                rainbow_deg: airy.rainbow_deg(),
                window_deg: (
                    thetas.iter().cloned().fold(f64::INFINITY, f64::min),
                    thetas.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
                ),
                angles: points,
                debye_terms: debye.terms(),
                models,
            });
            progress.work_done(1);
        }
    }
    Ok(ModelConvergence {
        cpu: cpu_name(),
        m,
        z_window,
        cases,
    })
}

/// One panel per order: error (unpolarized, relative to the Debye peak) against run time, one
/// line per model through its x values (marker size grows with x).
pub fn convergence_figures(study: &ModelConvergence) -> Vec<Figure> {
    let mut orders: Vec<u32> = study.cases.iter().map(|c| c.p).collect();
    orders.sort_unstable();
    orders.dedup();
    let names = ["go", "airy", "airy_corrected", "debye", "mie"];
    let labels = [
        "GO (ray sum)",
        "Airy",
        "Airy, corrected",
        "Debye order p",
        "Mie (all orders)",
    ];
    let colors = [
        plot::palette(0),
        plot::palette(1),
        plot::palette(4),
        plot::palette(2),
        plot::palette(3),
    ];
    let xs: Vec<String> = {
        let mut v: Vec<f64> = study.cases.iter().map(|c| c.x).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v.iter().map(|x| format!("{x:.0e}")).collect()
    };
    orders
        .iter()
        .map(|&p| {
            let cases: Vec<&ConvergenceCase> = study.cases.iter().filter(|c| c.p == p).collect();
            let mut fig = Figure::new(
                format!(
                    "p = {p} rainbow, m = {:.4}: error of |S_p|² vs Debye order p, x = {} (markers grow with x)",
                    study.m,
                    xs.join(", ")
                ),
                "run time [s] (GO off the top: it diverges at the bow)",
                "max |I − I_Debye| / peak over the bow",
            );
            fig.log_x = true;
            fig.log_y = true;
            fig.y_range = Some((1e-16, 1e2));
            for (k, name) in names.iter().enumerate() {
                let mut points = Vec::new();
                let mut radii = Vec::new();
                for (j, c) in cases.iter().enumerate() {
                    if let Some(mp) = c.models.iter().find(|mp| mp.model == *name) {
                        // Errors at rounding level are drawn at the axis floor.
                        points.push((mp.seconds.max(1e-7), mp.error.clamp(1e-16, 1e2)));
                        radii.push(3.0 + 2.0 * j as f64);
                    }
                }
                fig.series.push(Series {
                    label: labels[k].to_string(),
                    points: points.clone(),
                    color: colors[k],
                    style: SeriesStyle::Line,
                    point_radii: None,
                });
                fig.series.push(Series {
                    label: String::new(),
                    points,
                    color: colors[k],
                    style: SeriesStyle::Points,
                    point_radii: Some(radii),
                });
            }
            let _ = Rgb(0, 0, 0);
            fig
        })
        .collect()
}
