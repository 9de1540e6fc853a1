//! `glare study` output: the JSON summary of a computed study (images left out) with its model,
//! files and timing, and the table of peaks and visible orders per panel.

use crate::error::Result;
use crate::study::{StudyFile, StudyResult};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// The model of a study in words: image theory, terms, index, quadrature tolerance, GO sweep,
/// peak and visibility criteria.
pub fn study_model(spec: &StudyFile, result: &StudyResult) -> String {
    format!(
        "glare-point image (van de Hulst & Wang 1991, paper Eq. 4, kernel exp(+ixw(θ−θ0)) with \
         Bohren & Huffman amplitudes), unpolarized; total from Lorenz–Mie ({} terms), orders from \
         the Debye series; m = {}{:+}i ({}); Gauss–Legendre panels sized to tolerance {:e} of the \
         total image's peak; GO (paper Eqs. 1–3) positions at θ0 and swept over θ0 ± {}°; peaks \
         ≥ {:e} of the largest, one per {} in w; orders visible at ≥ {:e} of the brightest order peak",
        result.mie_terms,
        result.m_relative[0],
        result.m_relative[1],
        result.index_model,
        spec.tolerance,
        result.half_aperture_deg,
        spec.peak_floor,
        spec.peak_separation,
        spec.visibility_threshold
    )
}

/// The summary `NAME.json`: the result plus `model`, `study_file`, `plot` (the PNG written),
/// `quadrature_points` (summed over panels) and `elapsed_s`. Refuses a NaN.
pub fn study_json(
    spec: &StudyFile,
    result: &StudyResult,
    study_file: &str,
    plot: &str,
    elapsed_s: f64,
) -> Result<Value> {
    let mut v = super::json_value(result, "study")?;
    let quadrature: usize = result.panels.iter().map(|p| p.quadrature_points).sum();
    v["model"] = json!(study_model(spec, result));
    v["study_file"] = json!(study_file);
    v["plot"] = json!(plot);
    v["quadrature_points"] = json!(quadrature);
    v["elapsed_s"] = json!(elapsed_s);
    Ok(v)
}

/// Per panel: θ0, quadrature, error and time; the peaks with their orders; the visible orders.
pub fn study_table(result: &StudyResult) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} mm drop, {} nm, x = {:.1}, m = {:.6}{:+.2e}i, b/l = {}°",
        result.title,
        result.diameter_mm,
        result.wavelength_nm,
        result.x,
        result.m_relative[0],
        result.m_relative[1],
        result.half_aperture_deg
    );
    for panel in &result.panels {
        let _ = writeln!(
            out,
            "({}) θ0 = {}°  [{} quadrature points, error {:.1e} of the peak, {:.2} s]",
            panel.label,
            panel.theta0_deg,
            panel.quadrature_points,
            panel.relative_error_estimate,
            panel.elapsed_s
        );
        let peaks: Vec<String> = panel
            .peaks
            .iter()
            .map(|pk| {
                format!(
                    "{:+.3}({}, {:.1e})",
                    pk.w,
                    pk.p.map(|p| format!("p{p}")).unwrap_or_else(|| "?".into()),
                    pk.relative
                )
            })
            .collect();
        let _ = writeln!(out, "    peaks w(p, rel): {}", peaks.join(" "));
        let visible: Vec<String> = panel
            .orders
            .iter()
            .filter(|o| o.visible)
            .map(|o| format!("p{} at {:+.3} ({:.1e})", o.p, o.peak_w, o.relative_peak))
            .collect();
        let _ = writeln!(out, "    visible orders: {}", visible.join(", "));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "name = \"small\"\nwavelength_nm = 632.0\ndiameter_mm = 0.05\n\
        orders = [0]\n[w]\nstart = -1.1\nstop = 1.1\nstep = 0.01\n[[panel]]\ntheta0_deg = 120.0\n";

    #[test]
    fn the_summary_adds_model_files_and_the_summed_quadrature() {
        let spec = StudyFile::from_toml_str(SMALL, "small.toml").unwrap();
        let result = crate::study::run_study(&spec).unwrap();
        let v = study_json(&spec, &result, "small.toml", "plots/small.png", 1.5).unwrap();
        let summed: usize = result.panels.iter().map(|p| p.quadrature_points).sum();
        assert_eq!(v["quadrature_points"], summed);
        assert_eq!(
            (v["study_file"].as_str(), v["plot"].as_str()),
            (Some("small.toml"), Some("plots/small.png"))
        );
        assert_eq!(v["elapsed_s"], 1.5);
        let model = v["model"].as_str().unwrap();
        assert!(
            model.contains(&format!("({} terms)", result.mie_terms)),
            "{model}"
        );
        assert!(model.contains(&result.index_model));
        let t = study_table(&result);
        assert!(
            t.starts_with(&format!("{}: 0.05 mm drop, 632 nm", result.title)),
            "{t}"
        );
        assert!(
            t.contains("θ0 = 120°") && t.contains("visible orders: p0 at +"),
            "{t}"
        );
        // the p = 0 glare point of a light at 120° lies at w = cos 60° = 0.5 (paper Eq. 3)
        let w: f64 = t.split("p0 at ").nth(1).unwrap()[..6].parse().unwrap();
        assert!((w - 0.5).abs() < 0.02, "{t}");
    }
}
