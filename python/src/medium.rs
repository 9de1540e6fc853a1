//! `glare.index`, `glare.sphere`, `glare.size_parameter`, `glare.media`: refractive indices and
//! the sphere (x, m) of a drop, from `glare::medium` and `glare::units`.

use crate::convert::{broadcast_shape, broadcast_to, complex_out, real_out, reals, OrPy, Values};
use glare::medium::{self, RefractiveIndex};
use num_complex::Complex64;
use pyo3::prelude::*;
use std::collections::HashMap;

/// Refractive indices at one or more wavelengths (returned by `glare.index`).
#[pyclass(module = "glare", frozen, get_all)]
pub struct RelativeIndex {
    /// Vacuum wavelength(s), nm.
    pub wavelength_nm: Py<PyAny>,
    /// Temperature(s), °C.
    pub temperature_c: Py<PyAny>,
    /// Particle index n + ik (complex).
    pub n_particle: Py<PyAny>,
    /// Surrounding index n + ik (complex).
    pub n_surrounding: Py<PyAny>,
    /// Relative index m = n_particle / Re(n_surrounding) (complex).
    pub m: Py<PyAny>,
    /// Which models produced the numbers.
    pub model: String,
}

#[pymethods]
impl RelativeIndex {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "RelativeIndex(m={}, model={:?})",
            self.m
                .bind(py)
                .repr()
                .map(|r| r.to_string())
                .unwrap_or_default(),
            self.model
        )
    }
}

/// The particle's and the surrounding medium's index models at one temperature.
type ModelPair = (Box<dyn RefractiveIndex>, Box<dyn RefractiveIndex>);

/// The particle and surrounding models per distinct temperature (a CSV table is read once).
pub struct Media {
    models: HashMap<u64, ModelPair>,
}

impl Media {
    pub fn new(medium: &str, surrounding: &str, temperatures: &[f64]) -> PyResult<Media> {
        let mut models = HashMap::new();
        for &t in temperatures {
            if let std::collections::hash_map::Entry::Vacant(e) = models.entry(t.to_bits()) {
                let particle = medium::model_by_name(medium, t).or_py()?;
                let host = medium::model_by_name(surrounding, t).or_py()?;
                e.insert((particle, host));
            }
        }
        Ok(Media { models })
    }

    /// m and the models at (λ, T); `T` must be one of the temperatures given to `new`.
    pub fn relative(
        &self,
        wavelength_nm: f64,
        t: f64,
    ) -> glare::Result<medium::RelativeIndexValue> {
        glare::error::require_positive("wavelength_nm", wavelength_nm)?;
        let (particle, host) = self.models.get(&t.to_bits()).ok_or_else(|| {
            glare::GlareError::invalid("temperature_c", t, "a temperature given to the media")
        })?;
        medium::relative_index(particle.as_ref(), host.as_ref(), wavelength_nm)
    }
}

/// Distinct model strings, in order of first appearance, joined.
fn models_text(models: impl Iterator<Item = String>) -> String {
    let mut seen: Vec<String> = Vec::new();
    for m in models {
        if !seen.contains(&m) {
            seen.push(m);
        }
    }
    seen.join("; ")
}

/// index(medium, wavelength_nm, temperature_c=20.0, surrounding="air")
/// --
///
/// Refractive index of `medium` and of `surrounding` at the vacuum wavelength(s) `wavelength_nm`
/// and temperature(s) `temperature_c` (scalars or arrays, broadcast together), and the relative
/// index m = n_particle / Re(n_surrounding). Model names as in `glare.media()`, e.g.
/// "water-iapws" (IAPWS R9-97, the default water), "water-hale-querry", "air" (Ciddor 1996),
/// "vacuum", "constant:1.5+0.01i", "sellmeier:B1,C1,...", "csv:PATH".
///
/// Returns a RelativeIndex with complex n_particle, n_surrounding and m (Python complex for
/// scalar inputs, complex128 arrays of the broadcast shape otherwise) and the `model` string.
/// Raises GlareError (a ValueError) outside a model's wavelength or temperature range.
#[pyfunction]
#[pyo3(signature = (medium, wavelength_nm, temperature_c=None, surrounding="air"))]
pub fn index(
    py: Python<'_>,
    medium: &str,
    wavelength_nm: &Bound<'_, PyAny>,
    temperature_c: Option<&Bound<'_, PyAny>>,
    surrounding: &str,
) -> PyResult<RelativeIndex> {
    let wl = reals("wavelength_nm", wavelength_nm)?;
    let t = match temperature_c {
        Some(obj) => reals("temperature_c", obj)?,
        None => Values::Scalar(20.0),
    };
    let shape = broadcast_shape("wavelength_nm, temperature_c", &[wl.shape(), t.shape()])?;
    let wls = broadcast_to(&wl, &shape);
    let ts = broadcast_to(&t, &shape);
    let media = Media::new(medium, surrounding, &ts)?;
    let values = py.detach(|| {
        wls.iter()
            .zip(&ts)
            .map(|(&l, &t)| media.relative(l, t))
            .collect::<glare::Result<Vec<_>>>()
    });
    let values = values.or_py()?;
    let model = models_text(values.iter().map(|v| v.model.clone()));
    let pick = |f: fn(&medium::RelativeIndexValue) -> Complex64| -> Vec<Complex64> {
        values.iter().map(f).collect()
    };
    Ok(RelativeIndex {
        wavelength_nm: real_out(py, &shape, wls.clone())?,
        temperature_c: real_out(py, &shape, ts.clone())?,
        n_particle: complex_out(py, &shape, pick(|v| v.n_particle))?,
        n_surrounding: complex_out(py, &shape, pick(|v| v.n_surrounding))?,
        m: complex_out(py, &shape, pick(|v| v.m_relative))?,
        model,
    })
}

/// A sphere (x, m) of a drop at a wavelength (returned by `glare.sphere`).
#[pyclass(module = "glare", frozen, get_all)]
pub struct Sphere {
    /// Size parameter x = 2π a n_surrounding / λ_vacuum.
    pub x: Py<PyAny>,
    /// Relative index m = n + ik (complex).
    pub m: Py<PyAny>,
    /// Diameter(s), mm.
    pub diameter_mm: Py<PyAny>,
    /// Vacuum wavelength(s), nm.
    pub wavelength_nm: Py<PyAny>,
    /// Real part of the surrounding index, which sets the wavelength in the medium.
    pub n_surrounding: Py<PyAny>,
    pub model: String,
}

#[pymethods]
impl Sphere {
    fn __repr__(&self, py: Python<'_>) -> String {
        let r = |o: &Py<PyAny>| o.bind(py).repr().map(|r| r.to_string()).unwrap_or_default();
        format!(
            "Sphere(x={}, m={}, model={:?})",
            r(&self.x),
            r(&self.m),
            self.model
        )
    }
}

/// sphere(diameter_mm, wavelength_nm, medium="water-iapws", surrounding="air", temperature_c=20.0)
/// --
///
/// The size parameter x and relative index m of a drop (or a bubble: medium="air",
/// surrounding="water") of diameter `diameter_mm` at the vacuum wavelength `wavelength_nm`:
/// x = π d n_surrounding / λ. Every numeric argument is a scalar or an array (broadcast).
/// Pass `s.x` and `s.m` to `glare.mie`, `glare.debye`, `glare.image`.
#[pyfunction]
#[pyo3(signature = (diameter_mm, wavelength_nm, medium="water-iapws", surrounding="air", temperature_c=None))]
pub fn sphere(
    py: Python<'_>,
    diameter_mm: &Bound<'_, PyAny>,
    wavelength_nm: &Bound<'_, PyAny>,
    medium: &str,
    surrounding: &str,
    temperature_c: Option<&Bound<'_, PyAny>>,
) -> PyResult<Sphere> {
    let d = reals("diameter_mm", diameter_mm)?;
    let wl = reals("wavelength_nm", wavelength_nm)?;
    let t = match temperature_c {
        Some(obj) => reals("temperature_c", obj)?,
        None => Values::Scalar(20.0),
    };
    let shape = broadcast_shape(
        "diameter_mm, wavelength_nm, temperature_c",
        &[d.shape(), wl.shape(), t.shape()],
    )?;
    let (ds, wls, ts) = (
        broadcast_to(&d, &shape),
        broadcast_to(&wl, &shape),
        broadcast_to(&t, &shape),
    );
    let media = Media::new(medium, surrounding, &ts)?;
    let computed = py.detach(|| -> glare::Result<Vec<(f64, Complex64, f64, String)>> {
        ds.iter()
            .zip(&wls)
            .zip(&ts)
            .map(|((&d, &l), &t)| {
                let rel = media.relative(l, t)?;
                let x = glare::units::size_parameter(d, l, rel.n_surrounding.re)?;
                Ok((x, rel.m_relative, rel.n_surrounding.re, rel.model))
            })
            .collect()
    });
    let computed = computed.or_py()?;
    let model = models_text(computed.iter().map(|c| c.3.clone()));
    Ok(Sphere {
        x: real_out(py, &shape, computed.iter().map(|c| c.0).collect())?,
        m: complex_out(py, &shape, computed.iter().map(|c| c.1).collect())?,
        diameter_mm: real_out(py, &shape, ds.clone())?,
        wavelength_nm: real_out(py, &shape, wls.clone())?,
        n_surrounding: real_out(py, &shape, computed.iter().map(|c| c.2).collect())?,
        model,
    })
}

/// size_parameter(diameter_mm, wavelength_nm, n_surrounding=1.0)
/// --
///
/// x = 2π a n_surrounding / λ_vacuum for a diameter in mm and a vacuum wavelength in nm
/// (scalars or arrays, broadcast).
#[pyfunction]
#[pyo3(signature = (diameter_mm, wavelength_nm, n_surrounding=None))]
pub fn size_parameter(
    py: Python<'_>,
    diameter_mm: &Bound<'_, PyAny>,
    wavelength_nm: &Bound<'_, PyAny>,
    n_surrounding: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let d = reals("diameter_mm", diameter_mm)?;
    let wl = reals("wavelength_nm", wavelength_nm)?;
    let n = match n_surrounding {
        Some(obj) => reals("n_surrounding", obj)?,
        None => Values::Scalar(1.0),
    };
    let shape = broadcast_shape(
        "diameter_mm, wavelength_nm, n_surrounding",
        &[d.shape(), wl.shape(), n.shape()],
    )?;
    let (ds, wls, ns) = (
        broadcast_to(&d, &shape),
        broadcast_to(&wl, &shape),
        broadcast_to(&n, &shape),
    );
    let x = ds
        .iter()
        .zip(&wls)
        .zip(&ns)
        .map(|((&d, &l), &n)| glare::units::size_parameter(d, l, n))
        .collect::<glare::Result<Vec<f64>>>()
        .or_py()?;
    real_out(py, &shape, x)
}

/// media()
/// --
///
/// The refractive-index models `glare.index` and the other functions accept, as a list of
/// (name, description) pairs (what `glare index --list` prints).
#[pyfunction]
pub fn media() -> Vec<(String, String)> {
    medium::list_models()
}
