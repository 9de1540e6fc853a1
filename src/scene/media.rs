//! Refractive-index models of a scene resolved once: every temperature the job needs is built
//! before any loop runs, so no CSV table is read twice and no loop touches the file system.

use crate::error::{GlareError, Result};
use crate::medium::{self, RefractiveIndex, RelativeIndexValue};

type Model = Box<dyn RefractiveIndex>;
type ModelBuilder = Box<dyn Fn(f64) -> Result<Model>>;

/// Particle and surrounding models at each temperature of a job.
pub struct Media {
    particle: String,
    surrounding: String,
    /// (temperature °C, particle model, surrounding model), one entry per distinct temperature.
    models: Vec<(f64, Model, Model)>,
}

impl std::fmt::Debug for Media {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Media")
            .field("particle", &self.particle)
            .field("surrounding", &self.surrounding)
            .field(
                "temperatures_c",
                &self.models.iter().map(|m| m.0).collect::<Vec<_>>(),
            )
            .finish()
    }
}

/// A `csv:PATH` table is read once and cloned for every temperature (tables carry no T).
fn builder(name: &str) -> Result<ModelBuilder> {
    let trimmed = name.trim();
    if let Some(path) = trimmed.strip_prefix("csv:") {
        if !path.trim().is_empty() {
            let table = medium::TabulatedIndex::from_csv_file(std::path::Path::new(path.trim()))?;
            return Ok(Box::new(move |_t| Ok(Box::new(table.clone()) as Model)));
        }
    }
    let owned = trimmed.to_string();
    Ok(Box::new(move |t| medium::model_by_name(&owned, t)))
}

/// Checks a model name (and its temperature) without reading any file: every model but a
/// `csv:PATH` table is built (cheap, pure); a table only needs a path here and is read once,
/// by [`Media::resolve`].
pub fn check_model_name(name: &str, temperature_c: f64) -> Result<()> {
    match name.trim().strip_prefix("csv:") {
        Some(path) if !path.trim().is_empty() => Ok(()),
        _ => medium::model_by_name(name, temperature_c).map(|_| ()),
    }
}

impl Media {
    /// Builds both models at every temperature in `temperatures_c` (repeats are built once).
    /// Errors name the medium and the temperature that a model does not cover.
    pub fn resolve(particle: &str, surrounding: &str, temperatures_c: &[f64]) -> Result<Media> {
        let make_particle = builder(particle)?;
        let make_surrounding = builder(surrounding)?;
        let mut models: Vec<(f64, Model, Model)> = Vec::new();
        for &t in temperatures_c {
            super::limits::temperature_c("temperature_c", t)?;
            if models.iter().any(|m| m.0.to_bits() == t.to_bits()) {
                continue;
            }
            models.push((t, make_particle(t)?, make_surrounding(t)?));
        }
        if models.is_empty() {
            return Err(GlareError::invalid(
                "temperature_c",
                "[]",
                "at least one temperature",
            ));
        }
        Ok(Media {
            particle: particle.to_string(),
            surrounding: surrounding.to_string(),
            models,
        })
    }

    /// The particle and surrounding models at `temperature_c` (one of the resolved ones).
    pub fn models(
        &self,
        temperature_c: f64,
    ) -> Result<(&dyn RefractiveIndex, &dyn RefractiveIndex)> {
        self.models
            .iter()
            .find(|m| m.0.to_bits() == temperature_c.to_bits())
            .map(|m| (m.1.as_ref(), m.2.as_ref()))
            .ok_or_else(|| {
                GlareError::invalid(
                    "temperature_c",
                    temperature_c,
                    format!(
                        "one of the resolved temperatures {:?}",
                        self.models.iter().map(|m| m.0).collect::<Vec<_>>()
                    ),
                )
            })
    }

    /// m = n_particle / n_surrounding at `temperature_c` and the vacuum wavelength.
    pub fn relative_index(
        &self,
        temperature_c: f64,
        wavelength_nm: f64,
    ) -> Result<RelativeIndexValue> {
        let (p, s) = self.models(temperature_c)?;
        medium::relative_index(p, s, wavelength_nm)
    }

    /// The particle model's name as given in the scene.
    pub fn particle_name(&self) -> &str {
        &self.particle
    }

    /// The surrounding model's name as given in the scene.
    pub fn surrounding_name(&self) -> &str {
        &self.surrounding
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolves_each_temperature_once_and_refuses_others() {
        let media = Media::resolve("water-iapws", "air", &[20.0, 20.0, 40.0]).unwrap();
        assert_eq!(media.models.len(), 2);
        let a = media.relative_index(20.0, 632.0).unwrap();
        let b = media.relative_index(40.0, 632.0).unwrap();
        assert!(a.m_relative.re > b.m_relative.re, "water thins when warmed");
        assert!(media.relative_index(30.0, 632.0).is_err());
        let err = Media::resolve("water-iapws", "air", &[150.0]).unwrap_err();
        assert!(err.to_string().contains("temperature"), "{err}");
    }
}
