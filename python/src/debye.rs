//! `glare.debye`: the Debye-series orders p of the Mie amplitudes (`glare::debye`).

use crate::convert::{
    complex_out, complex_scalar, integers, invalid, real_out, real_scalar, reals, stacked_complex,
    OrPy,
};
use glare::debye::{self as lib, Component, DebyeCoefficients, MAX_ORDER};
use pyo3::prelude::*;
use pyo3::types::PyComplex;

/// S1, S2 of Debye orders (returned by `glare.debye`).
#[pyclass(module = "glare", frozen, get_all)]
pub struct DebyeResult {
    pub x: f64,
    pub m: Py<PyAny>,
    /// Scattering angles, degrees.
    pub angles_deg: Py<PyAny>,
    /// The orders p, in the order given.
    pub orders: Vec<usize>,
    /// S1 of each order: shape (len(orders), *angles.shape), or angles.shape for one int order.
    pub s1: Py<PyAny>,
    /// S2 of each order, same shape as s1.
    pub s2: Py<PyAny>,
    /// S1, S2 of everything else (orders above the highest listed and any gap below it):
    /// orders + remainder = Mie.
    pub remainder_s1: Py<PyAny>,
    pub remainder_s2: Py<PyAny>,
    /// With split_p0=True: p = 0 split into diffraction and external reflection (localization
    /// principle), else None.
    pub diffraction_s1: Option<Py<PyAny>>,
    pub diffraction_s2: Option<Py<PyAny>>,
    pub reflection_s1: Option<Py<PyAny>>,
    pub reflection_s2: Option<Py<PyAny>>,
    /// Number of partial waves (the Mie module's full-precision rule).
    pub terms: usize,
    pub model: String,
}

#[pymethods]
impl DebyeResult {
    fn __repr__(&self) -> String {
        format!(
            "DebyeResult(x={}, orders={:?}, terms={})",
            self.x, self.orders, self.terms
        )
    }
}

/// debye(x, m, angles_deg, orders=(0, 1, 2, 3), *, split_p0=False)
/// --
///
/// The Debye-series split (Hovenac & Lock 1992) of the Mie amplitudes S1, S2 of the sphere
/// (x, m) at `angles_deg` (number or array, 0…180°) into the orders p listed in `orders` (an int
/// or a sequence, 0 ≤ p ≤ 1000) and the remainder (all other orders, in closed form), so that
/// orders + remainder = Mie. p = 0 is diffraction + external reflection, p ≥ 1 crossed the sphere
/// p times. split_p0=True also returns p = 0 split into diffraction and reflection.
#[pyfunction]
#[pyo3(signature = (x, m, angles_deg, orders=None, *, split_p0=false))]
pub fn debye(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    m: &Bound<'_, PyAny>,
    angles_deg: &Bound<'_, PyAny>,
    orders: Option<&Bound<'_, PyAny>>,
    split_p0: bool,
) -> PyResult<DebyeResult> {
    let x = real_scalar("x", x)?;
    let m = complex_scalar("m", m)?;
    let angles = reals("angles_deg", angles_deg)?;
    let (orders_shape, list) = match orders {
        Some(obj) => integers("orders", obj)?,
        None => (Some(vec![4]), vec![0, 1, 2, 3]),
    };
    if orders_shape.as_ref().is_some_and(|s| s.len() > 1) {
        return Err(invalid(
            "orders",
            format!("shape {orders_shape:?}"),
            "an int or a 1-D sequence of orders",
        ));
    }
    if list.is_empty() {
        return Err(invalid("orders", "[]", "at least one order p"));
    }
    if let Some(&p) = list.iter().find(|&&p| p > MAX_ORDER) {
        return Err(invalid("orders", p, &format!("0 ≤ p ≤ {MAX_ORDER}")));
    }
    let shape = angles.shape();
    let angle_list = angles.to_vec();
    let mut components: Vec<Component> = list.iter().map(|&p| Component::Order(p)).collect();
    components.push(Component::AllExcept(list.clone()));
    if split_p0 {
        components.push(Component::Diffraction);
        components.push(Component::ExternalReflection);
    }
    let (terms, amp) = py
        .detach(|| -> glare::Result<_> {
            let coefficients = DebyeCoefficients::new(x, m)?;
            let amp = lib::amplitudes(&coefficients, &components, &angle_list)?;
            Ok((coefficients.terms(), amp))
        })
        .or_py()?;
    let k = list.len();
    let (mut s1, mut s2) = amp.into_rows();
    let rest1 = s1.split_off(k);
    let rest2 = s2.split_off(k);
    let (s1_out, s2_out) = if orders_shape.is_none() {
        (
            complex_out(py, &shape, s1.remove(0))?,
            complex_out(py, &shape, s2.remove(0))?,
        )
    } else {
        (
            stacked_complex(py, s1, &shape)?,
            stacked_complex(py, s2, &shape)?,
        )
    };
    let part = |v: &Vec<Vec<num_complex::Complex64>>, i: usize| -> PyResult<Option<Py<PyAny>>> {
        v.get(i)
            .map(|s| complex_out(py, &shape, s.clone()))
            .transpose()
    };
    Ok(DebyeResult {
        x,
        m: PyComplex::from_doubles(py, m.re, m.im).into_any().unbind(),
        angles_deg: real_out(py, &shape, angle_list.clone())?,
        orders: list,
        s1: s1_out,
        s2: s2_out,
        remainder_s1: complex_out(py, &shape, rest1[0].clone())?,
        remainder_s2: complex_out(py, &shape, rest2[0].clone())?,
        diffraction_s1: part(&rest1, 1)?,
        diffraction_s2: part(&rest2, 1)?,
        reflection_s1: part(&rest1, 2)?,
        reflection_s2: part(&rest2, 2)?,
        terms,
        model: format!(
            "Debye series (Hovenac & Lock 1992), Bohren & Huffman S1, S2, e^(-iωt); {terms} terms \
             (the mie module's full-double-precision rule); remainder = all orders not listed; \
             kernel {}",
            lib::simd_kernel_name()
        ),
    })
}
