//! Python ⇄ Rust conversions shared by every binding: scalar-or-array arguments, numpy
//! broadcasting, outputs that keep the shape of the inputs, the term rule, errors.

use num_complex::Complex64;
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLikeDyn};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyComplex, PyDict, PyFloat, PyInt, PyList, PyString};

pyo3::create_exception!(
    glare,
    GlareError,
    PyValueError,
    "Bad input or a computation that could not reach its tolerance. A ValueError whose message \
     is the library's: it names the field, the value and what is allowed."
);

/// A library error as the Python exception (the library's message unchanged).
pub fn py_err(e: glare::GlareError) -> PyErr {
    GlareError::new_err(e.to_string())
}

/// `Result` of the library → `PyResult`.
pub trait OrPy<T> {
    fn or_py(self) -> PyResult<T>;
}

impl<T> OrPy<T> for glare::Result<T> {
    fn or_py(self) -> PyResult<T> {
        self.map_err(py_err)
    }
}

/// The library's "invalid field = value: allowed" error, raised from the bindings' own checks.
pub fn invalid(field: &str, value: impl std::fmt::Display, allowed: &str) -> PyErr {
    py_err(glare::GlareError::invalid(field, value, allowed))
}

/// A numeric argument: a Python scalar, or an array (anything numpy turns into one).
pub enum Values<T> {
    Scalar(T),
    Array(ArrayD<T>),
}

impl<T: Clone> Values<T> {
    pub fn shape(&self) -> Option<Vec<usize>> {
        match self {
            Values::Scalar(_) => None,
            Values::Array(a) => Some(a.shape().to_vec()),
        }
    }
    /// Elements in C order.
    pub fn to_vec(&self) -> Vec<T> {
        match self {
            Values::Scalar(v) => vec![v.clone()],
            Values::Array(a) => a.iter().cloned().collect(),
        }
    }
}

fn is_python_number(obj: &Bound<'_, PyAny>) -> bool {
    obj.is_instance_of::<PyFloat>()
        || (obj.is_instance_of::<PyInt>() && !obj.is_instance_of::<PyBool>())
}

fn type_error(field: &str, obj: &Bound<'_, PyAny>, what: &str) -> PyErr {
    let ty = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    PyTypeError::new_err(format!("{field}: expected {what}, got {ty}"))
}

/// A real argument: Python float/int, or an array-like of reals (0-d arrays count as scalars).
pub fn reals(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<Values<f64>> {
    if is_python_number(obj) {
        return Ok(Values::Scalar(obj.extract::<f64>()?));
    }
    if obj.is_none() || obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyComplex>() {
        return Err(type_error(
            field,
            obj,
            "a real number or an array of real numbers",
        ));
    }
    let array: PyArrayLikeDyn<'_, f64, AllowTypeChange> = obj
        .extract()
        .map_err(|_| type_error(field, obj, "a real number or an array of real numbers"))?;
    let owned = array.as_array().to_owned();
    if owned.ndim() == 0 {
        let v = owned.iter().next().copied().unwrap_or(f64::NAN);
        return Ok(Values::Scalar(v));
    }
    Ok(Values::Array(owned))
}

/// A complex argument (m = n + ik): Python complex/float/int, or an array-like of them.
pub fn complexes(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<Values<Complex64>> {
    if is_python_number(obj) {
        return Ok(Values::Scalar(Complex64::new(obj.extract::<f64>()?, 0.0)));
    }
    if obj.is_instance_of::<PyComplex>() {
        return Ok(Values::Scalar(obj.extract::<Complex64>()?));
    }
    if obj.is_none() || obj.is_instance_of::<PyString>() {
        return Err(type_error(
            field,
            obj,
            "a complex number like 1.3317+1e-8j or an array of them",
        ));
    }
    let array: PyArrayLikeDyn<'_, Complex64, AllowTypeChange> = obj.extract().map_err(|_| {
        type_error(
            field,
            obj,
            "a complex number or an array of complex numbers",
        )
    })?;
    let owned = array.as_array().to_owned();
    if owned.ndim() == 0 {
        let v = owned
            .iter()
            .next()
            .copied()
            .unwrap_or(Complex64::new(f64::NAN, 0.0));
        return Ok(Values::Scalar(v));
    }
    Ok(Values::Array(owned))
}

/// One complex scalar (the sphere's m).
pub fn complex_scalar(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<Complex64> {
    match complexes(field, obj)? {
        Values::Scalar(v) => Ok(v),
        Values::Array(a) => Err(invalid(
            field,
            format!("an array of shape {:?}", a.shape()),
            "one complex number here",
        )),
    }
}

/// One real scalar.
pub fn real_scalar(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    match reals(field, obj)? {
        Values::Scalar(v) => Ok(v),
        Values::Array(a) => Err(invalid(
            field,
            format!("an array of shape {:?}", a.shape()),
            "one number here",
        )),
    }
}

/// Non-negative integers: an int or a sequence/array of ints; the shape is `None` for an int.
pub fn integers(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<(Option<Vec<usize>>, Vec<usize>)> {
    if obj.is_instance_of::<PyInt>() && !obj.is_instance_of::<PyBool>() {
        let v: i64 = obj.extract()?;
        return Ok((None, vec![to_index(field, v)?]));
    }
    if obj.is_none() || obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyString>() {
        return Err(type_error(
            field,
            obj,
            "an integer or a sequence of integers",
        ));
    }
    let array: PyArrayLikeDyn<'_, i64, AllowTypeChange> = obj
        .extract()
        .map_err(|_| type_error(field, obj, "an integer or a sequence of integers"))?;
    let view = array.as_array();
    let shape = (view.ndim() > 0).then(|| view.shape().to_vec());
    let out = view
        .iter()
        .map(|&v| to_index(field, v))
        .collect::<PyResult<Vec<usize>>>()?;
    Ok((shape, out))
}

fn to_index(field: &str, v: i64) -> PyResult<usize> {
    usize::try_from(v).map_err(|_| invalid(field, v, "an integer ≥ 0"))
}

/// The numpy broadcast shape of several shapes (`None` = scalar).
pub fn broadcast_shape(field: &str, shapes: &[Option<Vec<usize>>]) -> PyResult<Option<Vec<usize>>> {
    let arrays: Vec<&Vec<usize>> = shapes.iter().flatten().collect();
    if arrays.is_empty() {
        return Ok(None);
    }
    let ndim = arrays.iter().map(|s| s.len()).max().unwrap_or(0);
    let mut out = vec![1usize; ndim];
    for s in &arrays {
        let offset = ndim - s.len();
        for (i, &d) in s.iter().enumerate() {
            let o = &mut out[offset + i];
            if *o == 1 {
                *o = d;
            } else if d != 1 && d != *o {
                let list: Vec<String> = arrays.iter().map(|s| format!("{s:?}")).collect();
                return Err(invalid(
                    field,
                    format!("shapes {}", list.join(", ")),
                    "shapes that broadcast together (numpy rules)",
                ));
            }
        }
    }
    Ok(Some(out))
}

/// The elements of `values` broadcast to `shape`, in C order.
pub fn broadcast_to<T: Clone>(values: &Values<T>, shape: &Option<Vec<usize>>) -> Vec<T> {
    let n: usize = shape.as_ref().map(|s| s.iter().product()).unwrap_or(1);
    match (values, shape) {
        (Values::Scalar(v), _) => vec![v.clone(); n],
        (Values::Array(a), Some(s)) => match a.broadcast(IxDyn(s)) {
            Some(view) => view.iter().cloned().collect(),
            None => a.iter().cloned().collect(),
        },
        (Values::Array(a), None) => a.iter().cloned().collect(),
    }
}

/// A real output with the inputs' shape: a Python float for scalar inputs, else an ndarray.
pub fn real_out(py: Python<'_>, shape: &Option<Vec<usize>>, data: Vec<f64>) -> PyResult<Py<PyAny>> {
    match shape {
        None => Ok(PyFloat::new(py, data.first().copied().unwrap_or(f64::NAN))
            .into_any()
            .unbind()),
        Some(s) => Ok(ArrayD::from_shape_vec(IxDyn(s), data)
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .into_pyarray(py)
            .into_any()
            .unbind()),
    }
}

/// A complex output with the inputs' shape: a Python complex for scalar inputs, else an ndarray.
pub fn complex_out(
    py: Python<'_>,
    shape: &Option<Vec<usize>>,
    data: Vec<Complex64>,
) -> PyResult<Py<PyAny>> {
    match shape {
        None => {
            let z = data
                .first()
                .copied()
                .unwrap_or(Complex64::new(f64::NAN, 0.0));
            Ok(PyComplex::from_doubles(py, z.re, z.im).into_any().unbind())
        }
        Some(s) => Ok(ArrayD::from_shape_vec(IxDyn(s), data)
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .into_pyarray(py)
            .into_any()
            .unbind()),
    }
}

/// A 1-D float64 array.
pub fn array1(py: Python<'_>, data: Vec<f64>) -> Py<PyAny> {
    data.into_pyarray(py).into_any().unbind()
}

/// A 1-D complex128 array.
pub fn carray1(py: Python<'_>, data: Vec<Complex64>) -> Py<PyAny> {
    data.into_pyarray(py).into_any().unbind()
}

/// A 2-D array from rows of equal length, then reshaped to `(rows, *shape)`.
pub fn stacked_complex(
    py: Python<'_>,
    rows: Vec<Vec<Complex64>>,
    shape: &Option<Vec<usize>>,
) -> PyResult<Py<PyAny>> {
    let mut dims = vec![rows.len()];
    dims.extend(shape.clone().unwrap_or_default());
    let flat: Vec<Complex64> = rows.into_iter().flatten().collect();
    Ok(ArrayD::from_shape_vec(IxDyn(&dims), flat)
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .into_pyarray(py)
        .into_any()
        .unbind())
}

/// The number-of-terms rule from the keyword arguments `terms`, `tolerance`, `wiscombe`.
pub fn term_rule(
    terms: Option<usize>,
    tolerance: Option<f64>,
    wiscombe: bool,
) -> PyResult<glare::mie::TermRule> {
    use glare::mie::TermRule;
    match (terms, tolerance, wiscombe) {
        (None, None, false) => Ok(TermRule::default()),
        (Some(n), None, false) => Ok(TermRule::Fixed(n)),
        (None, Some(t), false) => Ok(TermRule::Tolerance(t)),
        (None, None, true) => Ok(TermRule::Wiscombe),
        _ => Err(invalid(
            "terms",
            "several of terms/tolerance/wiscombe",
            "at most one of terms=N, tolerance=T, wiscombe=True",
        )),
    }
}

/// How a term rule reads in a `model` string.
pub fn rule_text(rule: glare::mie::TermRule) -> String {
    use glare::mie::TermRule;
    match rule {
        TermRule::Tolerance(t) => format!("tail < {t:e} of rms |S| (at least Wiscombe's N)"),
        TermRule::Wiscombe => "Wiscombe N = x + 4.05 x^(1/3) + 2".into(),
        TermRule::Fixed(n) => format!("fixed {n} terms"),
    }
}

/// A serde_json value as plain Python objects (dict, list, str, float, int, bool, None).
pub fn json_to_py(py: Python<'_>, value: &serde_json::Value) -> PyResult<Py<PyAny>> {
    use serde_json::Value;
    Ok(match value {
        Value::Null => py.None(),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any().unbind(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any().unbind()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any().unbind()
            } else {
                PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN))
                    .into_any()
                    .unbind()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any().unbind(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any().unbind()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, json_to_py(py, v)?)?;
            }
            dict.into_any().unbind()
        }
    })
}

/// A serialisable library result as plain Python objects (through its JSON form).
pub fn to_py<T: serde::Serialize>(py: Python<'_>, value: &T, what: &str) -> PyResult<Py<PyAny>> {
    let json = serde_json::to_value(value)
        .map_err(|e| invalid(what, "the result", &format!("a serialisable result ({e})")))?;
    json_to_py(py, &json)
}
