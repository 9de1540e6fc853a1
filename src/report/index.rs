//! The answer of `glare index`: the refractive index of a medium and of its surrounding and the
//! relative index at one vacuum wavelength ([`IndexReport`], the JSON, and its table), and the
//! list of known models ([`ModelList`]).

use crate::error::{require_positive, Result};
use crate::medium;
use crate::scene::input::MediaChoice;
use serde::Serialize;
use std::fmt::Write as _;

/// n + ik of the particle and of the surrounding medium and m at one vacuum wavelength.
#[derive(Debug, Clone, Serialize)]
pub struct IndexReport {
    pub wavelength_nm: f64,
    pub wavelength_convention: String,
    pub temperature_c: f64,
    pub medium: String,
    pub surrounding: String,
    pub n: f64,
    pub k: f64,
    pub n_surrounding: f64,
    pub k_surrounding: f64,
    /// m = [re, im] = (n + ik) / n_surrounding.
    pub m_relative: [f64; 2],
    /// λ / n_surrounding.
    pub wavelength_in_surrounding_nm: f64,
    pub model: String,
    pub citation: String,
    pub elapsed_s: f64,
    /// The models' display names (the table's).
    #[serde(skip)]
    pub names: (String, String),
}

impl IndexReport {
    /// The indices of `media` at the vacuum wavelength `wavelength_nm` (`--wavelength`);
    /// `elapsed_s` starts at 0, the caller sets it.
    pub fn compute(media: &MediaChoice, wavelength_nm: f64) -> Result<Self> {
        require_positive("--wavelength", wavelength_nm)?;
        let particle = medium::model_by_name(&media.medium, media.temperature_c)?;
        let surrounding = medium::model_by_name(&media.surrounding, media.temperature_c)?;
        let rel = medium::relative_index(particle.as_ref(), surrounding.as_ref(), wavelength_nm)?;
        Ok(IndexReport {
            wavelength_nm,
            wavelength_convention: "vacuum".into(),
            temperature_c: media.temperature_c,
            medium: media.medium.clone(),
            surrounding: media.surrounding.clone(),
            n: rel.n_particle.re,
            k: rel.n_particle.im,
            n_surrounding: rel.n_surrounding.re,
            k_surrounding: rel.n_surrounding.im,
            m_relative: [rel.m_relative.re, rel.m_relative.im],
            wavelength_in_surrounding_nm: wavelength_nm / rel.n_surrounding.re,
            model: rel.model,
            citation: format!(
                "particle: {}; surrounding: {}",
                particle.citation(),
                surrounding.citation()
            ),
            elapsed_s: 0.0,
            names: (particle.name(), surrounding.name()),
        })
    }

    /// One line a quantity.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "wavelength (vacuum)  {} nm", self.wavelength_nm);
        let _ = writeln!(out, "temperature          {} °C", self.temperature_c);
        let _ = writeln!(
            out,
            "particle             n = {:.8}  k = {:.3e}   {}",
            self.n, self.k, self.names.0
        );
        let _ = writeln!(
            out,
            "surrounding          n = {:.8}  k = {:.3e}   {}",
            self.n_surrounding, self.k_surrounding, self.names.1
        );
        let _ = writeln!(
            out,
            "relative index       m = {:.8} + {:.3e} i",
            self.m_relative[0], self.m_relative[1]
        );
        let _ = writeln!(out, "source               {}", self.citation);
        out
    }
}

/// One known index model.
#[derive(Debug, Clone, Serialize)]
pub struct ModelEntry {
    pub name: String,
    pub description: String,
}

/// The known index models ([`medium::list_models`]).
#[derive(Debug, Clone, Serialize)]
pub struct ModelList {
    pub models: Vec<ModelEntry>,
    pub model: String,
    pub wavelength_convention: String,
    pub elapsed_s: f64,
}

impl ModelList {
    pub fn new(elapsed_s: f64) -> Self {
        let models = medium::list_models()
            .into_iter()
            .map(|(name, description)| ModelEntry { name, description })
            .collect();
        ModelList {
            models,
            model: "glare::medium::list_models".into(),
            wavelength_convention: "vacuum".into(),
            elapsed_s,
        }
    }

    /// Name and description a line, then the wavelength convention.
    pub fn table(&self) -> String {
        let width = self.models.iter().map(|m| m.name.len()).max().unwrap_or(0);
        let mut out = String::new();
        for m in &self.models {
            let _ = writeln!(out, "{:<width$}  {}", m.name, m.description);
        }
        let _ = writeln!(
            out,
            "\nAll wavelengths are vacuum wavelengths in nm; --temperature feeds \
             temperature-dependent models."
        );
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn water_in_air_at_589_nm() {
        let media = MediaChoice {
            medium: "water-iapws".into(),
            surrounding: "air".into(),
            temperature_c: 20.0,
        };
        let r = IndexReport::compute(&media, 589.0).unwrap();
        // water at 20 °C, sodium D line: n_D = 1.3330 against air (handbook value), so
        // m = 1.3330 and n = m · n_air against vacuum; air ≈ 1.00027
        assert!(
            (r.m_relative[0] - 1.3330).abs() < 1e-4,
            "{:?}",
            r.m_relative
        );
        assert!((r.n - 1.3330 * 1.00027).abs() < 1e-4, "{}", r.n);
        assert!(
            (r.n_surrounding - 1.00027).abs() < 2e-5,
            "{}",
            r.n_surrounding
        );
        assert!((r.m_relative[0] - r.n / r.n_surrounding).abs() < 1e-15);
        assert!((r.wavelength_in_surrounding_nm * r.n_surrounding - 589.0).abs() < 1e-9);
        let t = r.table();
        assert!(t.starts_with("wavelength (vacuum)  589 nm\ntemperature          20 °C\n"));
        assert!(t.contains(&format!("n = {:.8}", r.n)));
        let v = serde_json::to_value(&r).unwrap();
        assert!(v.get("names").is_none() && v["citation"].as_str().unwrap().contains("particle: "));
        assert!(IndexReport::compute(&media, -1.0)
            .unwrap_err()
            .to_string()
            .contains("--wavelength"));
    }

    #[test]
    fn the_model_list_names_every_model() {
        let l = ModelList::new(0.0);
        assert_eq!(l.models.len(), medium::list_models().len());
        assert!(l.models.iter().any(|m| m.name.starts_with("water-iapws")));
        let t = l.table();
        assert_eq!(t.lines().count(), l.models.len() + 2);
    }
}
