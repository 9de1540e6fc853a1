//! Lorenz–Mie amplitudes and Debye-series components as [`AmplitudeSource`]s.

use super::{chunked_amplitudes, AmplitudeSource};
use crate::debye::{self, Component, DebyeCoefficients};
use crate::error::Result;
use crate::mie::{self, Coefficients, TermRule};
use crate::progress::Progress;
use crate::units::rad_to_deg;
use num_complex::Complex64;

/// S1, S2 of one sphere from its Mie coefficients (computed once, reused for every angle).
#[derive(Debug, Clone)]
pub struct MieAmplitudes {
    coefficients: Coefficients,
}

impl MieAmplitudes {
    /// Coefficients of the sphere (x, m) by `rule` (see [`crate::mie::coefficients`]).
    pub fn new(x: f64, m: Complex64, rule: TermRule) -> Result<Self> {
        Ok(MieAmplitudes {
            coefficients: mie::coefficients(x, m, rule)?,
        })
    }

    /// The coefficients in use (term count, tail bound …).
    pub fn coefficients(&self) -> &Coefficients {
        &self.coefficients
    }
}

impl AmplitudeSource for MieAmplitudes {
    fn amplitudes(&self, theta_rad: &[f64]) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        // rounding of rad → deg must not push an angle a hair beyond 180°
        let deg: Vec<f64> = theta_rad
            .iter()
            .map(|&t| rad_to_deg(t).clamp(0.0, 180.0))
            .collect();
        let amp = mie::amplitudes(&self.coefficients, &deg)?;
        Ok((amp.s1, amp.s2))
    }
    fn amplitudes_tracked(
        &self,
        theta_rad: &[f64],
        progress: &dyn Progress,
    ) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        chunked_amplitudes(theta_rad, progress, |t| self.amplitudes(t))
    }
}

/// S1, S2 of one Debye-series component (an order p, diffraction, reflection, "all except …").
#[derive(Debug, Clone)]
pub struct DebyeAmplitudes {
    coefficients: DebyeCoefficients,
    component: Component,
}

impl DebyeAmplitudes {
    /// The component of the sphere whose Mie coefficients are `mie` (same term count).
    pub fn new(mie: &Coefficients, component: Component) -> Result<Self> {
        debye::validate_component(&component)?;
        Ok(DebyeAmplitudes {
            coefficients: DebyeCoefficients::for_mie(mie)?,
            component,
        })
    }

    /// The same sphere, another component (the interface coefficients are reused).
    pub fn with_component(&self, component: Component) -> Result<Self> {
        debye::validate_component(&component)?;
        Ok(DebyeAmplitudes {
            coefficients: self.coefficients.clone(),
            component,
        })
    }

    pub fn component(&self) -> &Component {
        &self.component
    }
}

impl AmplitudeSource for DebyeAmplitudes {
    fn amplitudes(&self, theta_rad: &[f64]) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        let deg: Vec<f64> = theta_rad
            .iter()
            .map(|&t| rad_to_deg(t).clamp(0.0, 180.0))
            .collect();
        let amp = debye::amplitudes(
            &self.coefficients,
            std::slice::from_ref(&self.component),
            &deg,
        )?;
        let (mut s1, mut s2) = amp.into_rows();
        Ok((s1.swap_remove(0), s2.swap_remove(0)))
    }
    fn amplitudes_tracked(
        &self,
        theta_rad: &[f64],
        progress: &dyn Progress,
    ) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        chunked_amplitudes(theta_rad, progress, |t| self.amplitudes(t))
    }
}

/// Several Debye components of one sphere evaluated together: one pass of the shared
/// multi-component kernel ([`debye::amplitudes`]) per set of angles serves every component, so
/// the per-order images of p = 0..P cost a few Mie images, not P + 1 (issue 4, item 8).
///
/// [`DebyeComponents::view`] gives one component as an [`AmplitudeSource`]. The last angle set
/// and all components' amplitudes on it are cached: images of the components on the same
/// quadrature nodes (the same setup) hit the cache; another node set recomputes all of them.
#[derive(Debug)]
pub struct DebyeComponents {
    coefficients: DebyeCoefficients,
    components: Vec<Component>,
    cache: std::sync::Mutex<Option<ComponentCache>>,
}

#[derive(Debug)]
struct ComponentCache {
    theta_rad: Vec<f64>,
    s1: Vec<Vec<Complex64>>,
    s2: Vec<Vec<Complex64>>,
}

impl DebyeComponents {
    /// The components of the sphere whose Mie coefficients are `mie`.
    pub fn new(mie: &Coefficients, components: Vec<Component>) -> Result<Self> {
        if components.is_empty() {
            return Err(crate::GlareError::invalid(
                "components",
                "[]",
                "at least one Debye component",
            ));
        }
        for c in &components {
            debye::validate_component(c)?;
        }
        Ok(DebyeComponents {
            coefficients: DebyeCoefficients::for_mie(mie)?,
            components,
            cache: std::sync::Mutex::new(None),
        })
    }

    /// Component `index` (in the order given to [`DebyeComponents::new`]) as a source.
    pub fn view(&self, index: usize) -> Result<DebyeComponentView<'_>> {
        if index >= self.components.len() {
            return Err(crate::GlareError::invalid(
                "component index",
                index,
                format!("0..{}", self.components.len()),
            ));
        }
        Ok(DebyeComponentView {
            shared: self,
            index,
        })
    }

    pub fn components(&self) -> &[Component] {
        &self.components
    }
}

/// One component of a [`DebyeComponents`] set.
#[derive(Debug, Clone, Copy)]
pub struct DebyeComponentView<'a> {
    shared: &'a DebyeComponents,
    index: usize,
}

impl AmplitudeSource for DebyeComponentView<'_> {
    fn amplitudes(&self, theta_rad: &[f64]) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        self.amplitudes_tracked(theta_rad, &crate::progress::Silent)
    }
    /// A cache miss evaluates every component in chunks (reported as they finish); a hit is
    /// reported done at once.
    fn amplitudes_tracked(
        &self,
        theta_rad: &[f64],
        progress: &dyn Progress,
    ) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        // A poisoned lock only means another thread panicked mid-update: recompute.
        let mut cache = self
            .shared
            .cache
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let hit = cache
            .as_ref()
            .is_some_and(|c| c.theta_rad.as_slice() == theta_rad);
        if hit {
            progress.work_done(theta_rad.len() as u64);
        } else {
            let deg: Vec<f64> = theta_rad
                .iter()
                .map(|&t| rad_to_deg(t).clamp(0.0, 180.0))
                .collect();
            let (s1, s2) = debye::amplitudes_chunked(
                &self.shared.coefficients,
                &self.shared.components,
                &deg,
                progress,
            )?
            .into_rows();
            *cache = Some(ComponentCache {
                theta_rad: theta_rad.to_vec(),
                s1,
                s2,
            });
        }
        let c = cache.as_ref().expect("filled above");
        Ok((c.s1[self.index].clone(), c.s2[self.index].clone()))
    }
}
