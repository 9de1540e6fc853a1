//! The answer of `glare rainbow`: the rainbows of orders p ≥ 2, the p = 1 edge ray, the optimal
//! azimuth and (m < 1) the critical angles from geometrical optics (paper Eqs. 1–2), optionally
//! with Airy theory per bow ([`crate::airy::airy_bows`]); the JSON and the tables.

use crate::airy::AiryBows;
use crate::error::Result;
use crate::go::{self, Rainbow};
use serde::Serialize;
use serde_json::{json, Value};
use std::fmt::Write as _;

/// The GO rainbow answer for one relative index, and the Airy bows when asked for.
#[derive(Debug, Clone, Serialize)]
pub struct RainbowReport {
    pub m_relative: f64,
    pub pmax: u32,
    pub rainbows: Vec<Rainbow>,
    pub edge_ray_p1_deg: f64,
    /// 2 arccos(m/2), only for m < 2.
    pub optimal_azimuth_deg: Option<f64>,
    /// Only for m < 1.
    pub critical_angle_deg: Option<f64>,
    pub critical_scattering_angle_deg: Option<f64>,
    pub model: String,
    pub airy: Option<AiryBows>,
    pub elapsed_s: f64,
}

impl RainbowReport {
    /// GO at the real relative index `m` (from `index_model`) for orders up to `pmax`, with
    /// `airy` beside it; `elapsed_s` starts at 0, the caller sets it.
    pub fn compute(m: f64, index_model: &str, pmax: u32, airy: Option<AiryBows>) -> Result<Self> {
        Ok(RainbowReport {
            m_relative: m,
            pmax,
            rainbows: go::rainbows(m, pmax)?,
            edge_ray_p1_deg: go::edge_ray_p1_deg(m)?,
            // the optimal azimuth exists only for m < 2
            optimal_azimuth_deg: go::optimal_azimuth_deg(m).ok(),
            critical_angle_deg: go::critical_angle_deg(m)?,
            critical_scattering_angle_deg: go::critical_scattering_angle_deg(m)?,
            model: format!(
                "geometrical optics: rainbow cos²τ = (p² − m²)/(p² − 1), edge ray 2 arccos(1/m), \
                 optimal azimuth 2 arccos(m/2); m from {index_model}"
            ),
            airy,
            elapsed_s: 0.0,
        })
    }

    /// The JSON: each rainbow {p, theta_deg, w, tau_deg, q, k}, with its Airy keys (or
    /// `airy_unavailable`, why not) when Airy was asked for, and `airy` {x, model} at the top.
    pub fn json(&self) -> Result<Value> {
        super::require_finite(self, "rainbow")?;
        let rainbows: Vec<Value> = self
            .rainbows
            .iter()
            .map(|r| {
                json!({"p": r.p, "theta_deg": r.theta_deg, "w": r.w, "tau_deg": r.tau_deg,
                       "q": r.q, "k": r.k})
            })
            .collect();
        let mut v = json!({
            "m_relative": self.m_relative,
            "rainbows": rainbows,
            "edge_ray_p1_deg": self.edge_ray_p1_deg,
            "optimal_azimuth_deg": self.optimal_azimuth_deg,
            "critical_angle_deg": self.critical_angle_deg,
            "critical_scattering_angle_deg": self.critical_scattering_angle_deg,
            "model": self.model,
        });
        if let Some(a) = &self.airy {
            add_airy(&mut v, a)?;
        }
        v["elapsed_s"] = json!(self.elapsed_s);
        Ok(v)
    }

    /// The GO table, then the Airy table when there is one.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "m = {}", self.m_relative);
        let _ = writeln!(out, "{:>3} {:>10} {:>9} {:>9}", "p", "θ [°]", "w", "τ [°]");
        for r in &self.rainbows {
            let _ = writeln!(
                out,
                "{:>3} {:>10.4} {:>9.5} {:>9.4}",
                r.p, r.theta_deg, r.w, r.tau_deg
            );
        }
        if self.rainbows.is_empty() {
            let _ = writeln!(
                out,
                "(no rainbows for p = 2..={}: they need 1 < m < p)",
                self.pmax
            );
        }
        let _ = writeln!(out, "p = 1 limit (edge ray): {:.4}°", self.edge_ray_p1_deg);
        let _ = match self.optimal_azimuth_deg {
            Some(o) => writeln!(
                out,
                "optimal azimuth (orders 3k coalesce with p = 0): {o:.4}°"
            ),
            None => writeln!(out, "optimal azimuth: none (needs m < 2)"),
        };
        if let (Some(c), Some(cs)) = (self.critical_angle_deg, self.critical_scattering_angle_deg) {
            let _ = writeln!(
                out,
                "critical angle of incidence: {c:.4}°, critical scattering angle: {cs:.4}°"
            );
        }
        let _ = writeln!(out, "model: {}", self.model);
        if let Some(a) = &self.airy {
            out.push_str(&airy_table(a));
        }
        out
    }
}

/// Adds the Airy keys to each entry of `rainbows` (matched by p), plus `airy` at the top.
fn add_airy(v: &mut Value, a: &AiryBows) -> Result<()> {
    if let Some(list) = v["rainbows"].as_array_mut() {
        for entry in list {
            let p = entry["p"].as_u64();
            if let Some(b) = a.bows.iter().find(|b| Some(u64::from(b.p)) == p) {
                if let (Some(e), Value::Object(extra)) =
                    (entry.as_object_mut(), super::json_value(b, "airy")?)
                {
                    e.extend(
                        extra
                            .into_iter()
                            .filter(|(k, _)| k != "p" && k != "rainbow_deg"),
                    );
                }
            } else if let Some((_, why)) =
                a.unavailable.iter().find(|(q, _)| Some(u64::from(*q)) == p)
            {
                entry["airy_unavailable"] = json!(why);
            }
        }
    }
    v["airy"] = json!({"x": a.x, "model": a.model});
    Ok(())
}

/// Per bow: Airy peak, shift, width, peak intensities and their errors, supernumeraries.
pub fn airy_table(a: &AiryBows) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Airy theory at x = {:.1} (|S|² at the peak, error estimate relative to it):",
        a.x
    );
    let _ = writeln!(
        out,
        "{:>3} {:>10} {:>10} {:>9} {:>11} {:>11} {:>8} {:>8}  supernumeraries [°]",
        "p", "peak [°]", "shift [°]", "width[°]", "|S2|² ∥", "|S1|² ⊥", "err ∥", "err ⊥"
    );
    for b in &a.bows {
        let sn: Vec<String> = b
            .supernumeraries_deg
            .iter()
            .map(|t| format!("{t:.4}"))
            .collect();
        let _ = writeln!(
            out,
            "{:>3} {:>10.4} {:>+10.4} {:>9.4} {:>11.4e} {:>11.4e} {:>8.1e} {:>8.1e}  {}",
            b.p,
            b.airy_peak_deg,
            b.airy_shift_deg,
            b.airy_width_deg,
            b.airy_peak_intensity_par,
            b.airy_peak_intensity_perp,
            b.airy_peak_error_par,
            b.airy_peak_error_perp,
            sn.join(", ")
        );
    }
    for (p, why) in &a.unavailable {
        let _ = writeln!(out, "{p:>3} no Airy answer: {why}");
    }
    let _ = writeln!(out, "model: {}", a.model);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn water_rainbows_with_airy_keys_merged_by_order() {
        let m = 1.3317;
        let airy = crate::airy::airy_bows(m, 1e4, 3, 2).unwrap();
        let r = RainbowReport::compute(m, "given", 3, Some(airy)).unwrap();
        // primary bow of water near 137.9° (cos²τ = (4 − m²)/3)
        let tau = ((4.0 - m * m) / 3.0f64).sqrt().acos();
        assert!((r.rainbows[0].tau_deg - tau.to_degrees()).abs() < 1e-9);
        let v = r.json().unwrap();
        let bows = v["rainbows"].as_array().unwrap();
        assert_eq!(bows.len(), 2);
        assert!(bows[0]["airy_peak_deg"].is_number() && bows[0].get("rainbow_deg").is_none());
        assert!(bows[0].get("deviation_deg").is_none());
        assert_eq!(v["airy"]["x"], 1e4);
        assert!(v["critical_angle_deg"].is_null() && v["optimal_azimuth_deg"].is_number());
        let t = r.table();
        assert!(t.starts_with("m = 1.3317\n") && t.contains("Airy theory at x = 10000.0"));
    }

    #[test]
    fn a_bubble_has_no_rainbow_but_critical_angles() {
        let r = RainbowReport::compute(0.75, "given", 4, None).unwrap();
        assert!(r.rainbows.is_empty() && r.critical_angle_deg.is_some());
        let t = r.table();
        assert!(
            t.contains("(no rainbows for p = 2..=4: they need 1 < m < p)"),
            "{t}"
        );
        assert!(t.contains("critical angle of incidence: 48.5904°"), "{t}");
        assert!(r.json().unwrap().get("airy").is_none());
    }
}
