//! `glare convergence models` output: the JSON, the table and the error-against-time plot of
//! the model hierarchy's convergence study ([`crate::hierarchy::model_convergence_with`]).

use crate::error::Result;
use crate::hierarchy::{convergence_figures, ModelConvergence};
use crate::plot::{self, ImageFormat};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// What the study's errors and times mean.
pub const MODELS_MODEL: &str = "reference: the Debye term of order p; error = max over the \
     window of |I − I_Debye| / max I_Debye (unpolarized; ∥, ⊥ alongside); run time = wall time \
     of that model for the window's angles, coefficients included; Mie's \"error\" is what the \
     other orders add (it answers the total, not one order); estimated_* are the hierarchy's \
     estimates (hierarchy::estimates, COSTS)";

/// The JSON: the study plus `plot` (the file written, if any), `model` and `elapsed_s`.
pub fn models_json(study: &ModelConvergence, plot: Option<&str>, elapsed_s: f64) -> Result<Value> {
    let mut v = super::json_value(study, "convergence models")?;
    v["plot"] = json!(plot);
    v["model"] = json!(MODELS_MODEL);
    v["elapsed_s"] = json!(elapsed_s);
    Ok(v)
}

/// The plot: one panel per order, two columns at most, 900 × 650 pixels a panel.
pub fn models_plot(study: &ModelConvergence, format: ImageFormat) -> Result<Vec<u8>> {
    let figures = convergence_figures(study);
    let columns = figures.len().clamp(1, 2);
    let rows = figures.len().div_ceil(columns).max(1);
    let size = (900 * columns as u32, 650 * rows as u32);
    plot::render_grid(&figures, columns, size, format)
}

/// One row per (p, x, model): measured and estimated error and time; `points` angles a bow.
pub fn models_table(study: &ModelConvergence, points: usize) -> String {
    let mut out = String::new();
    let (lo, hi) = study.z_window;
    let _ = writeln!(
        out,
        "m = {}, z ∈ [{lo}, {hi}], {points} angles per bow; {}",
        study.m, study.cpu
    );
    let _ = writeln!(
        out,
        "{:>3} {:>8} {:>15} {:>10} {:>10} {:>10} {:>11} {:>10} {:>11}",
        "p", "x", "model", "error", "err ∥", "err ⊥", "time [s]", "est. error", "est. time"
    );
    for c in &study.cases {
        for mp in &c.models {
            let est = mp
                .estimated_error
                .map_or("-".to_string(), |e| format!("{e:.2e}"));
            let est_s = mp
                .estimated_seconds
                .map_or("-".to_string(), |t| format!("{t:.3e}"));
            let _ = writeln!(
                out,
                "{:>3} {:>8.0e} {:>15} {:>10.2e} {:>10.2e} {:>10.2e} {:>11.3e} {:>10} {:>11}",
                c.p, c.x, mp.model, mp.error, mp.error_par, mp.error_perp, mp.seconds, est, est_s
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hierarchy::model_convergence_with;

    #[test]
    fn json_table_and_plot_of_a_small_study() {
        let study = model_convergence_with(
            1.3317,
            &[1e3],
            &[2],
            (-4.0, 3.0),
            41,
            &crate::progress::Silent,
        )
        .unwrap();
        let v = models_json(&study, Some("cm.svg"), 0.5).unwrap();
        assert_eq!(
            (v["plot"].as_str(), v["elapsed_s"].as_f64()),
            (Some("cm.svg"), Some(0.5))
        );
        assert_eq!(v["model"], MODELS_MODEL);
        assert!(models_json(&study, None, 0.0).unwrap()["plot"].is_null());
        let t = models_table(&study, 41);
        assert!(
            t.starts_with("m = 1.3317, z ∈ [-4, 3], 41 angles per bow; "),
            "{t}"
        );
        let rows = t.lines().skip(2).count();
        assert_eq!(rows, study.cases[0].models.len());
        // the Debye row is the reference: error 0
        let debye = t
            .lines()
            .find(|l| l.split_whitespace().nth(2) == Some("debye"))
            .unwrap();
        assert_eq!(debye.split_whitespace().nth(3), Some("0.00e0"), "{debye}");
        let svg = models_plot(&study, ImageFormat::Svg).unwrap();
        assert!(String::from_utf8(svg).unwrap().contains("<svg"));
    }
}
