//! `glare.mie` and `glare.efficiencies`: Lorenz–Mie theory (`glare::mie`).

use crate::convert::{
    broadcast_shape, broadcast_to, carray1, complex_out, complex_scalar, complexes, real_out,
    real_scalar, reals, rule_text, term_rule, OrPy,
};
use glare::mie::{self as lib, Efficiencies as LibEfficiencies};
use num_complex::Complex64;
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyDict};
use rayon::prelude::*;

/// One sphere at a list of angles (returned by `glare.mie`).
#[pyclass(module = "glare", frozen, get_all)]
pub struct MieResult {
    /// Size parameter x = 2πa/λ.
    pub x: f64,
    /// Relative index m = n + ik (k ≥ 0 absorbing).
    pub m: Py<PyAny>,
    /// Scattering angles, degrees (float for a scalar argument, else an array).
    pub angles_deg: Py<PyAny>,
    /// S1(θ) (perpendicular), Bohren & Huffman (4.74), e^{-iωt}: complex, shape of angles_deg.
    pub s1: Py<PyAny>,
    /// S2(θ) (parallel).
    pub s2: Py<PyAny>,
    pub qext: f64,
    pub qsca: f64,
    pub qabs: f64,
    /// Q_back = |Σ (2n+1)(−1)^n (a_n − b_n)|² / x² (Bohren & Huffman p. 122).
    pub qback: f64,
    /// Radiation-pressure efficiency Q_pr = Q_ext − g Q_sca.
    pub qpr: f64,
    /// Asymmetry parameter ⟨cos θ⟩.
    pub g: f64,
    /// Number of partial waves summed.
    pub terms: usize,
    /// Wiscombe's N = x + 4.05 x^{1/3} + 2, for comparison.
    pub wiscombe_terms: usize,
    /// Estimated max_θ |S − S_exact| / max_θ |S| over the angles (tail + rounding bounds).
    pub error_estimate: f64,
    /// Bound on the truncated tail of S (absolute).
    pub tail_bound: f64,
    /// Bound on the rounding error of S (absolute).
    pub rounding_bound: f64,
    /// Coefficients a_n, b_n, n = 1..terms (complex arrays).
    pub a: Py<PyAny>,
    pub b: Py<PyAny>,
    /// Theory, conventions and the term rule.
    pub model: String,
}

#[pymethods]
impl MieResult {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "MieResult(x={}, m={}, terms={}, qext={:.12e}, qsca={:.12e}, qback={:.6e}, g={:.9}, error_estimate={:.1e})",
            self.x,
            self.m.bind(py).repr().map(|r| r.to_string()).unwrap_or_default(),
            self.terms,
            self.qext,
            self.qsca,
            self.qback,
            self.g,
            self.error_estimate
        )
    }

    /// mueller()
    /// --
    ///
    /// Mueller elements (Bohren & Huffman (4.77)) at the angles, as a dict of float arrays:
    /// s11 = (|S2|² + |S1|²)/2, s12 = (|S2|² − |S1|²)/2, s33 = Re(S2 S1*), s34 = Im(S2 S1*).
    fn mueller<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (s1, s2) = (amplitudes(py, &self.s1)?, amplitudes(py, &self.s2)?);
        let rows: Vec<lib::Mueller> = s1
            .iter()
            .zip(&s2)
            .map(|(&a, &b)| lib::mueller(a, b))
            .collect();
        let shape = shape_of(py, &self.s1)?;
        let dict = PyDict::new(py);
        dict.set_item(
            "s11",
            real_out(py, &shape, rows.iter().map(|r| r.s11).collect())?,
        )?;
        dict.set_item(
            "s12",
            real_out(py, &shape, rows.iter().map(|r| r.s12).collect())?,
        )?;
        dict.set_item(
            "s33",
            real_out(py, &shape, rows.iter().map(|r| r.s33).collect())?,
        )?;
        dict.set_item(
            "s34",
            real_out(py, &shape, rows.iter().map(|r| r.s34).collect())?,
        )?;
        Ok(dict)
    }

    /// phase_function()
    /// --
    ///
    /// The phase function (|S1|² + |S2|²)/(2π x² Q_sca) at the angles, normalised so that its
    /// integral over the sphere is 1. Raises GlareError for Q_sca = 0 (m = 1).
    fn phase_function(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let (s1, s2) = (amplitudes(py, &self.s1)?, amplitudes(py, &self.s2)?);
        let values = s1
            .iter()
            .zip(&s2)
            .map(|(&a, &b)| lib::phase_function(a, b, self.x, self.qsca))
            .collect::<glare::Result<Vec<f64>>>()
            .or_py()?;
        real_out(py, &shape_of(py, &self.s1)?, values)
    }
}

/// The complex values of an S1/S2 attribute (scalar or array).
fn amplitudes(py: Python<'_>, obj: &Py<PyAny>) -> PyResult<Vec<Complex64>> {
    Ok(complexes("s", obj.bind(py))?.to_vec())
}

fn shape_of(py: Python<'_>, obj: &Py<PyAny>) -> PyResult<Option<Vec<usize>>> {
    Ok(complexes("s", obj.bind(py))?.shape())
}

fn complex_py(py: Python<'_>, z: Complex64) -> Py<PyAny> {
    PyComplex::from_doubles(py, z.re, z.im).into_any().unbind()
}

/// mie(x, m, angles_deg, *, terms=None, tolerance=None, wiscombe=False)
/// --
///
/// Lorenz–Mie solution of one homogeneous sphere of size parameter `x` and relative index `m`
/// (complex, Im m ≥ 0 absorbing; Bohren & Huffman conventions) at the scattering angles
/// `angles_deg` (a number or an array of any shape, 0…180°).
///
/// By default the series is summed to full double precision (tail < 1e-17 of the rms
/// amplitude, never fewer than Wiscombe's N); `terms=N` keeps exactly N terms, `tolerance=T`
/// another tail tolerance, `wiscombe=True` Wiscombe's N as most codes do.
///
/// Returns a MieResult: s1, s2 (complex, the shape of angles_deg), qext, qsca, qabs, qback, qpr,
/// g, terms, error_estimate, a, b and the model. The GIL is released while it computes.
#[pyfunction]
#[pyo3(signature = (x, m, angles_deg, *, terms=None, tolerance=None, wiscombe=false))]
pub fn mie(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    m: &Bound<'_, PyAny>,
    angles_deg: &Bound<'_, PyAny>,
    terms: Option<usize>,
    tolerance: Option<f64>,
    wiscombe: bool,
) -> PyResult<MieResult> {
    let x = real_scalar("x", x)?;
    let m = complex_scalar("m", m)?;
    let angles = reals("angles_deg", angles_deg)?;
    let shape = angles.shape();
    let list = angles.to_vec();
    let rule = term_rule(terms, tolerance, wiscombe)?;
    let sol = py.detach(|| lib::solve(x, m, &list, rule)).or_py()?;
    let c = &sol.coefficients;
    let e = &sol.efficiencies;
    Ok(MieResult {
        x,
        m: complex_py(py, m),
        angles_deg: real_out(py, &shape, list.clone())?,
        s1: complex_out(py, &shape, sol.amplitudes.s1.clone())?,
        s2: complex_out(py, &shape, sol.amplitudes.s2.clone())?,
        qext: e.qext,
        qsca: e.qsca,
        qabs: e.qabs,
        qback: e.qback,
        qpr: e.qpr,
        g: e.g,
        terms: c.terms(),
        wiscombe_terms: c.wiscombe_terms(),
        error_estimate: sol.error_estimate,
        tail_bound: c.tail_bound(),
        rounding_bound: c.rounding_bound(),
        a: carray1(py, c.a().to_vec()),
        b: carray1(py, c.b().to_vec()),
        model: format!(
            "Lorenz–Mie, Bohren & Huffman (1983) conventions: m = n + ik, exp(-iωt), S1/S2 per BH \
             (4.74); terms: {}; error_estimate = max over angles |S - S_exact| / max |S| from tail \
             and rounding bounds",
            rule_text(rule)
        ),
    })
}

/// Efficiencies of many spheres (returned by `glare.efficiencies`).
#[pyclass(module = "glare", frozen, get_all)]
pub struct Efficiencies {
    /// Size parameters (the broadcast of x and m).
    pub x: Py<PyAny>,
    /// Relative indices.
    pub m: Py<PyAny>,
    pub qext: Py<PyAny>,
    pub qsca: Py<PyAny>,
    pub qabs: Py<PyAny>,
    pub qback: Py<PyAny>,
    pub qpr: Py<PyAny>,
    pub g: Py<PyAny>,
    pub model: String,
}

#[pymethods]
impl Efficiencies {
    fn __repr__(&self, py: Python<'_>) -> String {
        let r = |o: &Py<PyAny>| o.bind(py).repr().map(|r| r.to_string()).unwrap_or_default();
        format!(
            "Efficiencies(qext={}, qsca={}, qback={}, g={})",
            r(&self.qext),
            r(&self.qsca),
            r(&self.qback),
            r(&self.g)
        )
    }
}

/// Below this many spheres the loop stays on the calling thread (rayon's start-up costs more).
const PARALLEL_FROM: usize = 64;

/// efficiencies(x, m, *, terms=None, tolerance=None, wiscombe=False)
/// --
///
/// Q_ext, Q_sca, Q_abs, Q_back, Q_pr and g of spheres of size parameter(s) `x` and relative
/// index(es) `m` (scalars or arrays, broadcast together; complex m, Im m ≥ 0 absorbing), each
/// summed to full double precision by default (same term rules as `glare.mie`). Vectorised:
/// the spheres are computed in parallel with the GIL released.
///
/// Returns an Efficiencies with float fields (scalar inputs) or arrays of the broadcast shape.
#[pyfunction]
#[pyo3(signature = (x, m, *, terms=None, tolerance=None, wiscombe=false))]
pub fn efficiencies(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    m: &Bound<'_, PyAny>,
    terms: Option<usize>,
    tolerance: Option<f64>,
    wiscombe: bool,
) -> PyResult<Efficiencies> {
    let xs = reals("x", x)?;
    let ms = complexes("m", m)?;
    let rule = term_rule(terms, tolerance, wiscombe)?;
    let shape = broadcast_shape("x, m", &[xs.shape(), ms.shape()])?;
    let xv = broadcast_to(&xs, &shape);
    let mv = broadcast_to(&ms, &shape);
    let solve = |(&x, &m): (&f64, &Complex64)| lib::sphere_efficiencies(x, m, rule);
    let q: Vec<LibEfficiencies> = py
        .detach(|| {
            if xv.len() < PARALLEL_FROM {
                xv.iter()
                    .zip(&mv)
                    .map(solve)
                    .collect::<glare::Result<Vec<_>>>()
            } else {
                xv.par_iter()
                    .zip(mv.par_iter())
                    .with_min_len(16)
                    .map(solve)
                    .collect::<glare::Result<Vec<_>>>()
            }
        })
        .or_py()?;
    let col = |f: fn(&LibEfficiencies) -> f64| -> Vec<f64> { q.iter().map(f).collect() };
    Ok(Efficiencies {
        x: real_out(py, &shape, xv.clone())?,
        m: complex_out(py, &shape, mv.clone())?,
        qext: real_out(py, &shape, col(|e| e.qext))?,
        qsca: real_out(py, &shape, col(|e| e.qsca))?,
        qabs: real_out(py, &shape, col(|e| e.qabs))?,
        qback: real_out(py, &shape, col(|e| e.qback))?,
        qpr: real_out(py, &shape, col(|e| e.qpr))?,
        g: real_out(py, &shape, col(|e| e.g))?,
        model: format!(
            "Lorenz–Mie efficiencies (Bohren & Huffman), fused Q sums; terms: {}",
            rule_text(rule)
        ),
    })
}
