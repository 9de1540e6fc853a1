//! The answer of `glare dispersion`: how n, the rainbows, the p = 1 edge and the optimal azimuth
//! spread over an LED's band (paper section 4.3), against the paper's p = 1 bound; JSON and table.

use crate::error::Result;
use crate::spectrum::{BandDispersion, Spread};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// The paper's bound on the p = 1 angular dispersion over its LED spectra (section 4.3).
pub const PAPER_P1_BOUND_DEG: f64 = 0.25;

/// A band's dispersion with how the band was chosen and the media it was computed for.
#[derive(Debug, Clone)]
pub struct DispersionReport {
    pub dispersion: BandDispersion,
    /// e.g. `half-maximum crossings`, `peak ± FWHM/2`.
    pub band_definition: String,
    /// The spectrum file the band came from, if any.
    pub spectrum: Option<String>,
    pub medium: String,
    pub surrounding: String,
    pub elapsed_s: f64,
}

impl DispersionReport {
    /// The model in words: the index models and how many wavelengths GO was run at.
    pub fn model(&self) -> String {
        format!(
            "{}; geometrical optics (paper Eqs. 1–2) at {} wavelengths across the band",
            self.dispersion.model, self.dispersion.samples
        )
    }

    /// Whether the p = 1 angular dispersion stays below [`PAPER_P1_BOUND_DEG`].
    pub fn within_paper_bound(&self) -> bool {
        self.dispersion.p1_max_angular_dispersion_deg < PAPER_P1_BOUND_DEG
    }

    /// The JSON: the dispersion's keys plus `band_definition`, `spectrum`, `paper_bound_p1_deg`,
    /// `within_paper_bound`, `model` and `elapsed_s`.
    pub fn json(&self) -> Result<Value> {
        let mut v = super::json_value(&self.dispersion, "dispersion")?;
        if let Value::Object(map) = &mut v {
            map.insert("band_definition".into(), json!(self.band_definition));
            map.insert("spectrum".into(), json!(self.spectrum));
            map.insert("paper_bound_p1_deg".into(), json!(PAPER_P1_BOUND_DEG));
            map.insert(
                "within_paper_bound".into(),
                json!(self.within_paper_bound()),
            );
            map.insert("model".into(), json!(self.model()));
            map.insert("elapsed_s".into(), json!(self.elapsed_s));
        }
        Ok(v)
    }

    /// Each quantity at the two band ends and its spread.
    pub fn table(&self) -> String {
        let d = &self.dispersion;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "band {:.2}–{:.2} nm ({}), {} in {}",
            d.band_nm.0, d.band_nm.1, self.band_definition, self.medium, self.surrounding
        );
        let _ = writeln!(
            out,
            "{:<26} {:>12} {:>12} {:>12}",
            "quantity", "at λ_lo", "at λ_hi", "spread"
        );
        let mut row = |name: &str, s: &Spread, digits: usize| {
            let _ = writeln!(
                out,
                "{:<26} {:>12.digits$} {:>12.digits$} {:>12.digits$}",
                name, s.at_lo, s.at_hi, s.spread
            );
        };
        row("n (particle)", &d.n_particle, 7);
        row("n (surrounding)", &d.n_surrounding, 8);
        row("m", &d.m, 7);
        for r in &d.rainbows_deg {
            row(&format!("p = {} rainbow [°]", r.p), &r.theta_deg, 4);
        }
        row("p = 1 edge ray [°]", &d.edge_ray_p1_deg, 4);
        if let Some(o) = &d.optimal_azimuth_deg {
            row("optimal azimuth [°]", o, 4);
        }
        let _ = writeln!(
            out,
            "p = 1 maximum angular dispersion: {:.4}° (at grazing angle τ = {:.2}°); paper bound < \
             {PAPER_P1_BOUND_DEG}°: {}",
            d.p1_max_angular_dispersion_deg,
            d.p1_max_dispersion_tau_deg,
            if self.within_paper_bound() { "yes" } else { "NO" }
        );
        let _ = writeln!(out, "model: {}  ({:.3} s)", self.model(), self.elapsed_s);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::medium::model_by_name;

    fn report(band: (f64, f64)) -> DispersionReport {
        let water = model_by_name("water-iapws", 20.0).unwrap();
        let air = model_by_name("air", 20.0).unwrap();
        let d =
            crate::spectrum::band_dispersion(water.as_ref(), air.as_ref(), band, 7, 21).unwrap();
        DispersionReport {
            dispersion: d,
            band_definition: "peak ± FWHM/2".into(),
            spectrum: None,
            medium: "water-iapws".into(),
            surrounding: "air".into(),
            elapsed_s: 0.125,
        }
    }

    #[test]
    fn a_red_led_band_stays_within_the_paper_bound() {
        // paper section 4.3: below 0.25° for its LEDs (red 632 nm, FWHM ≈ 17 nm)
        let r = report((623.5, 640.5));
        assert!(
            r.within_paper_bound(),
            "{}",
            r.dispersion.p1_max_angular_dispersion_deg
        );
        let v = r.json().unwrap();
        assert_eq!(v["paper_bound_p1_deg"], 0.25);
        assert_eq!(v["within_paper_bound"], true);
        assert!(v["spectrum"].is_null() && v["elapsed_s"] == 0.125);
        assert!(v["model"]
            .as_str()
            .unwrap()
            .ends_with("at 21 wavelengths across the band"));
        assert!(v["rainbows_deg"].is_array() && v["band_nm"].is_array());
        let t = r.table();
        assert!(t.starts_with("band 623.50–640.50 nm (peak ± FWHM/2), water-iapws in air\n"));
        assert!(t.contains("paper bound < 0.25°: yes") && t.contains("p = 2 rainbow [°]"));
    }

    #[test]
    fn a_band_from_blue_to_red_exceeds_it() {
        let r = report((450.0, 650.0));
        assert!(!r.within_paper_bound());
        assert!(r.table().contains("paper bound < 0.25°: NO"));
    }
}
