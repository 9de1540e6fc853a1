//! `glare.transfer_matrix`, `glare.correct_frame`: the colour correction that separates an RGB
//! frame into one image per light (paper section 2.3, Eqs. 11–13; `glare::imaging`).

use crate::convert::{invalid, json_to_py, OrPy};
use glare::imaging::{CorrectionOptions, Corrector, Frame};
use glare::spectrum::TransferMatrix;
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// The matrix: a file path or JSON text (`glare crosstalk --out` / `glare calibrate --out`), a
/// dict of that file, or a raw T (channels × lights) with `lights` names.
fn matrix(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    lights: Option<Vec<String>>,
    channels: Option<Vec<String>>,
) -> PyResult<TransferMatrix> {
    if obj.is_instance_of::<PyString>() {
        let text: String = obj.extract()?;
        if text.trim_start().starts_with('{') {
            return TransferMatrix::from_json_str(&text, "<matrix json>").or_py();
        }
        return TransferMatrix::from_json_file(std::path::Path::new(&text)).or_py();
    }
    if obj.is_instance_of::<PyDict>() {
        let text: String = py
            .import("json")?
            .call_method1("dumps", (obj,))?
            .extract()?;
        return TransferMatrix::from_json_str(&text, "<matrix dict>").or_py();
    }
    if let Ok(path) = obj.extract::<std::path::PathBuf>() {
        return TransferMatrix::from_json_file(&path).or_py();
    }
    let raw: Vec<Vec<f64>> = obj.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(
            "matrix: expected a matrix file path, its JSON text or dict, or a raw transfer \
             matrix T (channels × lights, array-like of floats)",
        )
    })?;
    let n = raw.first().map(Vec::len).unwrap_or(0);
    let lights = lights.unwrap_or_else(|| (0..n).map(|i| format!("light{i}")).collect());
    let channels = channels.unwrap_or_else(|| {
        let rgb = ["R", "G", "B"];
        (0..raw.len())
            .map(|k| rgb.get(k).map(|s| s.to_string()).unwrap_or(format!("c{k}")))
            .collect()
    });
    TransferMatrix::from_raw(
        lights,
        channels,
        raw,
        serde_json::json!({"method": "raw transfer matrix given to glare.transfer_matrix/correct_frame"}),
    )
    .or_py()
}

/// transfer_matrix(matrix, *, lights=None, channels=None)
/// --
///
/// The transfer matrix T (channel k × light i: the count of channel k per unit of light i) and
/// its correction C (paper Eqs. 11–13): `matrix` is a matrix file (path, its JSON text or a dict)
/// as `glare crosstalk --out` (ASC, from spectra) or `glare calibrate --out` (ISC, from frames)
/// write, or a raw T as an array-like (channels × lights; `lights` names them, `channels`
/// defaults to R, G, B). Returns the matrix file's dict: lights, channels, transfer,
/// transfer_normalized, correction, correction_method, condition_number, singular_values,
/// overlap, warnings, source. Pass it (or T) to `glare.correct_frame`.
#[pyfunction]
#[pyo3(signature = (matrix, *, lights=None, channels=None))]
pub fn transfer_matrix(
    py: Python<'_>,
    matrix: &Bound<'_, PyAny>,
    lights: Option<Vec<String>>,
    channels: Option<Vec<String>>,
) -> PyResult<Py<PyAny>> {
    let m = self::matrix(py, matrix, lights, channels)?;
    json_to_py(py, &m.to_json())
}

/// correct_frame(frame, matrix, *, lights=None, dark=None, saturation=None, float=False)
/// --
///
/// Separates a recorded RGB frame into one image per light, l = C·(I − dark) per pixel (paper
/// Eq. 13), with the clipping mask (paper Fig. 7: 255 where any channel ≥ `saturation`, default
/// the largest count of the dtype) and the frame's statistics. `frame` is a numpy array
/// (height, width, 3) of uint8 or uint16 counts (R, G, B); `matrix` as for
/// `glare.transfer_matrix`; `dark` one count or one per channel. Returns a dict: `lights`
/// (names), `images` (lights × height × width: uint16, rounded and clamped, or float32 with
/// float=True, not clamped), `mask` (height × width, uint8), `stats` (saturated_pixels,
/// channel_means, light_means, below_zero, above_max, …), `condition_number`, `model`.
#[pyfunction]
#[pyo3(signature = (frame, matrix, *, lights=None, dark=None, saturation=None, float=false))]
#[allow(clippy::too_many_arguments)]
pub fn correct_frame(
    py: Python<'_>,
    frame: &Bound<'_, PyAny>,
    matrix: &Bound<'_, PyAny>,
    lights: Option<Vec<String>>,
    dark: Option<&Bound<'_, PyAny>>,
    saturation: Option<u32>,
    float: bool,
) -> PyResult<Py<PyAny>> {
    let (height, width, channels, bit_depth, data) = frame_samples(frame)?;
    let m = self::matrix(py, matrix, lights, None)?;
    let dark = match dark {
        None => Vec::new(),
        Some(d) => crate::convert::reals("dark", d)?.to_vec(),
    };
    let saturation = match saturation {
        None => None,
        Some(s) if (1..=65535).contains(&s) => Some(s as u16),
        Some(s) => return Err(invalid("saturation", s, "a count in 1..=65535")),
    };
    let corrector = Corrector::new(&m, &CorrectionOptions { dark, saturation }).or_py()?;
    let frame = Frame::new(width, height, channels, bit_depth, data).or_py()?;
    let (h, w) = (height as usize, width as usize);
    let shape = (m.lights().len(), h, w);
    let err =
        |e: numpy::ndarray::ShapeError| pyo3::exceptions::PyValueError::new_err(e.to_string());
    let out = PyDict::new(py);
    let (stats, mask) = if float {
        let c = py.detach(|| corrector.correct_float(&frame)).or_py()?;
        let flat: Vec<f32> = c.lights.into_iter().flat_map(|p| p.data).collect();
        out.set_item(
            "images",
            Array3::from_shape_vec(shape, flat)
                .map_err(err)?
                .into_pyarray(py),
        )?;
        (c.stats, c.mask)
    } else {
        let c = py.detach(|| corrector.correct(&frame)).or_py()?;
        let flat: Vec<u16> = c.lights.into_iter().flat_map(|p| p.data).collect();
        out.set_item(
            "images",
            Array3::from_shape_vec(shape, flat)
                .map_err(err)?
                .into_pyarray(py),
        )?;
        (c.stats, c.mask)
    };
    out.set_item("lights", m.lights().to_vec())?;
    out.set_item(
        "mask",
        Array2::from_shape_vec((h, w), mask.data)
            .map_err(err)?
            .into_pyarray(py),
    )?;
    out.set_item(
        "stats",
        crate::convert::to_py(py, &stats, "frame statistics")?,
    )?;
    out.set_item("condition_number", m.condition_number())?;
    out.set_item(
        "model",
        format!(
            "l = C·(I − dark) per pixel (paper Eq. 13), C by {:?} of the normalised T (condition \
             number {:.3}); f32 arithmetic{}",
            m.method(),
            m.condition_number(),
            if float {
                ", float output (not clamped)"
            } else {
                ", rounded and clamped to 0..=65535"
            }
        ),
    )?;
    Ok(out.into_any().unbind())
}

/// (height, width, channels, bit depth, interleaved samples) of a (H, W, C) uint8/uint16 array.
fn frame_samples(obj: &Bound<'_, PyAny>) -> PyResult<(u32, u32, usize, u8, Vec<u16>)> {
    let bad = |what: String| {
        invalid(
            "frame",
            what,
            "a numpy array (height, width, 3) of uint8 or uint16 counts",
        )
    };
    let (bit_depth, shape, data) = if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'_, u8>>() {
        let a = a.as_array();
        (
            8u8,
            a.shape().to_vec(),
            a.iter().map(|&v| u16::from(v)).collect::<Vec<u16>>(),
        )
    } else if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'_, u16>>() {
        let a = a.as_array();
        (
            16u8,
            a.shape().to_vec(),
            a.iter().copied().collect::<Vec<u16>>(),
        )
    } else {
        let ty = obj
            .getattr("dtype")
            .map(|d| d.to_string())
            .unwrap_or_else(|_| obj.get_type().to_string());
        return Err(bad(format!("of type {ty}")));
    };
    if shape.len() != 3 {
        return Err(bad(format!("of shape {shape:?}")));
    }
    let (h, w) = (u32::try_from(shape[0]), u32::try_from(shape[1]));
    match (h, w) {
        (Ok(h), Ok(w)) => Ok((h, w, shape[2], bit_depth, data)),
        _ => Err(bad(format!("of shape {shape:?}"))),
    }
}
