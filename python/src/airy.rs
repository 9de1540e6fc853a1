//! `glare.airy` and `glare.airy_ai`: Airy theory near the rainbow of order p (`glare::airy`).

use crate::convert::{complex_out, real_out, real_scalar, reals, to_py, OrPy};
use glare::airy::{self as lib, AiryRainbow};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// Airy theory of one rainbow at a list of angles (returned by `glare.airy`).
#[pyclass(module = "glare", frozen, get_all)]
pub struct AiryResult {
    pub p: u32,
    pub m: f64,
    pub x: f64,
    /// The geometrical-optics rainbow angle, degrees.
    pub rainbow_deg: f64,
    /// Airy shift of the primary maximum from the GO rainbow, degrees (∝ x^(−2/3)).
    pub shift_deg: f64,
    /// Bow width (a'_1 − a_1)/K, degrees.
    pub width_deg: f64,
    /// Scattering angles, degrees.
    pub angles_deg: Py<PyAny>,
    /// The Airy variable z at each angle (lit side z < 0).
    pub z: Py<PyAny>,
    /// S1 (⊥), S2 (∥) of order p by Airy theory plus the order's other GO rays (complex).
    pub s1: Py<PyAny>,
    pub s2: Py<PyAny>,
    /// With the x^(−1/3), x^(−2/3) corrections (valid for |z| below the switch point).
    pub s1_corrected: Py<PyAny>,
    pub s2_corrected: Py<PyAny>,
    /// Estimated |I_airy − I_debye| / I_peak per polarization at each angle.
    pub error_par: Py<PyAny>,
    pub error_perp: Py<PyAny>,
    /// The primary bow and supernumeraries: list of dicts k, z, theta_deg, intensity_par/perp.
    pub maxima: Py<PyAny>,
    pub model: String,
}

#[pymethods]
impl AiryResult {
    fn __repr__(&self) -> String {
        format!(
            "AiryResult(p={}, m={}, x={}, rainbow_deg={:.4}, shift_deg={:.4}, width_deg={:.4})",
            self.p, self.m, self.x, self.rainbow_deg, self.shift_deg, self.width_deg
        )
    }
}

/// airy(p, m, x, angles_deg, *, maxima=3)
/// --
///
/// Airy theory (van de Hulst §13.2; Wang & van de Hulst 1991) of the rainbow of Debye order p ≥ 2
/// for the real relative index m and size parameter x, at `angles_deg` (number or array): S1, S2
/// (plain and corrected to relative order x^(−2/3)), the Airy variable z, the error estimate
/// against the Debye term per polarization, the GO rainbow angle, the Airy shift, the bow width and
/// the first `maxima` maxima. Raises GlareError where there is no rainbow (p < 2, m ≥ p, m < 1).
#[pyfunction]
#[pyo3(signature = (p, m, x, angles_deg, *, maxima=3))]
pub fn airy(
    py: Python<'_>,
    p: u32,
    m: &Bound<'_, PyAny>,
    x: f64,
    angles_deg: &Bound<'_, PyAny>,
    maxima: usize,
) -> PyResult<AiryResult> {
    let m = real_scalar("m", m)?;
    let angles = reals("angles_deg", angles_deg)?;
    let shape = angles.shape();
    let list = angles.to_vec();
    for &t in &list {
        if !(t.is_finite() && t > 0.0 && t < 180.0) {
            return Err(crate::convert::invalid(
                "angles_deg",
                t,
                "scattering angles in (0°, 180°) (the Airy form needs sin θ > 0)",
            ));
        }
    }
    let (bow, amplitudes, errors, peaks, shift, width) = py
        .detach(|| -> glare::Result<_> {
            let bow = AiryRainbow::new(p, m, x)?;
            let amplitudes = list
                .iter()
                .map(|&t| bow.amplitude(t))
                .collect::<glare::Result<Vec<_>>>()?;
            let errors = list
                .iter()
                .map(|&t| bow.error_estimate(t))
                .collect::<glare::Result<Vec<_>>>()?;
            let peaks = bow.maxima(maxima)?;
            let (shift, width) = (bow.shift_deg()?, bow.width_deg()?);
            Ok((bow, amplitudes, errors, peaks, shift, width))
        })
        .or_py()?;
    let col = |f: &dyn Fn(&lib::AiryAmplitude) -> num_complex::Complex64| {
        amplitudes.iter().map(f).collect::<Vec<_>>()
    };
    Ok(AiryResult {
        p,
        m,
        x,
        rainbow_deg: bow.rainbow_deg(),
        shift_deg: shift,
        width_deg: width,
        angles_deg: real_out(py, &shape, list.clone())?,
        z: real_out(py, &shape, amplitudes.iter().map(|a| a.z).collect())?,
        s1: complex_out(py, &shape, col(&|a| a.s1))?,
        s2: complex_out(py, &shape, col(&|a| a.s2))?,
        s1_corrected: complex_out(py, &shape, col(&|a| a.s1_corrected))?,
        s2_corrected: complex_out(py, &shape, col(&|a| a.s2_corrected))?,
        error_par: real_out(py, &shape, errors.iter().map(|e| e.parallel).collect())?,
        error_perp: real_out(py, &shape, errors.iter().map(|e| e.perpendicular).collect())?,
        maxima: to_py(py, &peaks, "maxima")?,
        model: format!(
            "Airy theory of the p = {p} rainbow (van de Hulst 1957 §13.2, Wang & van de Hulst 1991), \
             Bohren & Huffman S1, S2, with the order's other GO rays; error estimate against the \
             Debye term relative to the primary maximum"
        ),
    })
}

/// airy_ai(x)
/// --
///
/// The Airy function Ai(x) and its derivative Ai'(x) (scalars or arrays of the shape of x), as
/// a tuple (ai, ai_prime); ≤ 5e-14 of the local envelope against mpmath.
#[pyfunction]
pub fn airy_ai<'py>(py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyTuple>> {
    let xs = reals("x", x)?;
    let shape = xs.shape();
    let list = xs.to_vec();
    if let Some(bad) = list.iter().find(|v| !v.is_finite()) {
        return Err(crate::convert::invalid("x", bad, "finite real numbers"));
    }
    let values = py
        .detach(|| {
            list.iter()
                .map(|&v| lib::airy_ai(v))
                .collect::<glare::Result<Vec<(f64, f64)>>>()
        })
        .or_py()?;
    let ai = real_out(py, &shape, values.iter().map(|v| v.0).collect())?;
    let aip = real_out(py, &shape, values.iter().map(|v| v.1).collect())?;
    PyTuple::new(py, [ai, aip])
}
