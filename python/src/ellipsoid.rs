//! `glare.ellipsoid_forward`, `glare.ellipsoid_delta`, `glare.ellipsoid_inverse`: the
//! ellipsoidal drop of the paper's section 4.2 and Appendix A (`glare::ellipsoid`).

use crate::convert::{
    broadcast_shape, broadcast_to, invalid, real_out, reals, to_py, OrPy, Values,
};
use crate::scene::load_scene;
use glare::ellipsoid::{self as el, EllipsoidRig, EllipsoidShape, Measurement};
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

fn rig(py: Python<'_>, scene: Option<&Bound<'_, PyAny>>) -> PyResult<EllipsoidRig> {
    let scene = load_scene(scene, el::paper_encoding_scene)?;
    py.detach(|| EllipsoidRig::from_scene(&scene)).or_py()
}

fn shape(aspect: f64, rotation_deg: f64, f3: Option<f64>) -> glare::Result<EllipsoidShape> {
    let s = EllipsoidShape {
        aspect,
        rotation_deg,
        vertical_half_axis_mm: f3,
    };
    s.validate()?;
    Ok(s)
}

/// ellipsoid_forward(aspect, rotation_deg=0.0, *, scene=None, vertical_half_axis_mm=None, contour_points=360)
/// --
///
/// The forward model of paper Appendix A (Eqs. 14–22) for one drop shape: an ellipsoid of aspect
/// ratio A = |f1|/|f2| (Eq. 16) whose f1 is rotated by φ = `rotation_deg` about the vertical
/// (0: at the camera, 90°: toward the right of the picture), truncated by the substrate for a
/// sessile scene. Per lateral light the p = 0 glare point reflecting it into the pinhole (Newton,
/// the reflection law to 1e-11 rad, uniqueness checked), the backlight's p = 1 point by GO ray
/// tracing, their sensor positions, Δ from the contour's symmetry axis (Fig. 14b) and heights,
/// curvature and dσ/dΩ; the lights without a glare point and why; the shadowgraph contour.
/// `scene`: a path or TOML text, or None for the paper's section 4.2 rig (red right and green
/// left at θ = 95°, Φ = 45°, free ellipsoid). Returns the dict `glare ellipsoid forward --json`
/// prints, with `contour_px` as an (N, 2) numpy array of sensor pixels.
#[pyfunction]
#[pyo3(signature = (aspect, rotation_deg=0.0, *, scene=None, vertical_half_axis_mm=None, contour_points=360))]
pub fn ellipsoid_forward(
    py: Python<'_>,
    aspect: f64,
    rotation_deg: f64,
    scene: Option<&Bound<'_, PyAny>>,
    vertical_half_axis_mm: Option<f64>,
    contour_points: usize,
) -> PyResult<Py<PyAny>> {
    if !(8..=100_000).contains(&contour_points) {
        return Err(invalid(
            "contour_points",
            contour_points,
            "8..=100000 points of the contour polyline",
        ));
    }
    let rig = rig(py, scene)?;
    let options = el::ForwardOptions {
        contour_points,
        ..Default::default()
    };
    let result = py
        .detach(|| {
            rig.forward(
                shape(aspect, rotation_deg, vertical_half_axis_mm)?,
                &options,
            )
        })
        .or_py()?;
    let contour: Vec<f64> = result.contour_px.iter().flatten().copied().collect();
    let contour = Array2::from_shape_vec((result.contour_px.len(), 2), contour)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    let dict = to_py(py, &result, "ellipsoid forward")?;
    dict.bind(py)
        .set_item("contour_px", contour.into_pyarray(py))?;
    Ok(dict)
}

/// ellipsoid_delta(aspect, rotation_deg, *, scene=None, vertical_half_axis_mm=None)
/// --
///
/// Δ (pixels, glare point u minus the contour's symmetry axis, paper Fig. 14b) and height of
/// every light's glare point (p = 0 lateral lights, p = 1 backlight) for drop shapes (A, φ):
/// `aspect` and `rotation_deg` are numbers or arrays, broadcast (a grid: aspect[:, None] and
/// rotation_deg[None, :], as paper Figs. 15 and 17). Returns a dict: `lights` (names), `order`
/// (per light), `delta_px` and `height_px` (dicts light → array of the broadcast shape, NaN where
/// that light has no glare point), `model`.
#[pyfunction]
#[pyo3(signature = (aspect, rotation_deg, *, scene=None, vertical_half_axis_mm=None))]
pub fn ellipsoid_delta(
    py: Python<'_>,
    aspect: &Bound<'_, PyAny>,
    rotation_deg: &Bound<'_, PyAny>,
    scene: Option<&Bound<'_, PyAny>>,
    vertical_half_axis_mm: Option<f64>,
) -> PyResult<Py<PyAny>> {
    let a = reals("aspect", aspect)?;
    let r = reals("rotation_deg", rotation_deg)?;
    let dims = broadcast_shape("aspect, rotation_deg", &[a.shape(), r.shape()])?;
    let (av, rv) = (broadcast_to(&a, &dims), broadcast_to(&r, &dims));
    if av.len() > el::MAX_SWEEP_POINTS {
        return Err(invalid(
            "aspect, rotation_deg",
            av.len(),
            &format!("at most {} (A, φ) points", el::MAX_SWEEP_POINTS),
        ));
    }
    let rig = rig(py, scene)?;
    let mut names: Vec<(String, u32)> = rig.lights.iter().map(|l| (l.name.clone(), 0)).collect();
    if let Some(b) = &rig.backlight {
        names.push((b.name.clone(), 1));
    }
    let options = el::ForwardOptions {
        contour_points: 8,
        check_uniqueness: false,
    };
    // rows[point][light] = (Δ, height)
    let rows = py
        .detach(|| {
            av.par_iter()
                .zip(rv.par_iter())
                .map(|(&a, &r)| {
                    let f = rig.forward(shape(a, r, vertical_half_axis_mm)?, &options)?;
                    Ok(names
                        .iter()
                        .map(|(n, _)| f.point(n).map(|g| (g.delta_px, g.height_px)))
                        .collect::<Vec<_>>())
                })
                .collect::<glare::Result<Vec<_>>>()
        })
        .or_py()?;
    let out = PyDict::new(py);
    let (delta, height) = (PyDict::new(py), PyDict::new(py));
    for (k, (name, _)) in names.iter().enumerate() {
        let column = |f: fn((f64, f64)) -> f64| -> Vec<f64> {
            rows.iter()
                .map(|row| row[k].map(f).unwrap_or(f64::NAN))
                .collect()
        };
        delta.set_item(name, real_out(py, &dims, column(|v| v.0))?)?;
        height.set_item(name, real_out(py, &dims, column(|v| v.1))?)?;
    }
    out.set_item(
        "lights",
        names.iter().map(|n| n.0.clone()).collect::<Vec<_>>(),
    )?;
    out.set_item("order", names.iter().map(|n| n.1).collect::<Vec<_>>())?;
    out.set_item("delta_px", delta)?;
    out.set_item("height_px", height)?;
    out.set_item("model", rig.model())?;
    Ok(out.into_any().unbind())
}

/// ellipsoid_inverse(delta_px, height_px=None, *, scene=None, pixel_error_px=0.5, aspect_max=2.0, vertical_half_axis_mm=None)
/// --
///
/// The drop shape (A, φ) from measured Δ of p = 0 glare points (paper section 4.2): least
/// squares over A ∈ [1, aspect_max], φ modulo 180°, every distinct solution that fits, the
/// residual (the test of the ellipsoid assumption when there are more values than unknowns) and
/// the 1σ uncertainty from `pixel_error_px`. `delta_px` maps lateral light names to Δ in pixels,
/// e.g. {"red": 3.1, "green": -2.4}; `height_px` optionally maps them to heights. With numbers,
/// returns the dict `glare ellipsoid inverse --json` prints (aspect, rotation_deg, residual_px,
/// uncertainty, ambiguous, fits, solutions, statement, model). With arrays of one shape (one
/// value per frame of a recording), the forward table is built once and every frame solved:
/// returns a dict of arrays of that shape (aspect, rotation_deg, residual_px, aspect_sigma,
/// rotation_sigma_deg, fits, ambiguous, rotation_defined) and the model.
#[pyfunction]
#[pyo3(signature = (delta_px, height_px=None, *, scene=None, pixel_error_px=0.5, aspect_max=2.0, vertical_half_axis_mm=None))]
pub fn ellipsoid_inverse(
    py: Python<'_>,
    delta_px: &Bound<'_, PyDict>,
    height_px: Option<&Bound<'_, PyDict>>,
    scene: Option<&Bound<'_, PyAny>>,
    pixel_error_px: f64,
    aspect_max: f64,
    vertical_half_axis_mm: Option<f64>,
) -> PyResult<Py<PyAny>> {
    // (light, Δ values, height values)
    let mut columns: Vec<(String, Values<f64>, Option<Values<f64>>)> = Vec::new();
    for (key, value) in delta_px.iter() {
        let light: String = key.extract()?;
        let d = reals(&format!("delta_px[{light:?}]"), &value)?;
        let h = match height_px.map(|h| h.get_item(&light)).transpose()?.flatten() {
            Some(v) => Some(reals(&format!("height_px[{light:?}]"), &v)?),
            None => None,
        };
        columns.push((light, d, h));
    }
    if let Some(h) = height_px {
        for key in h.keys() {
            let light: String = key.extract()?;
            if !columns.iter().any(|c| c.0 == light) {
                return Err(invalid(
                    &format!("height_px[{light:?}]"),
                    "given",
                    "a light that also has its Δ in delta_px",
                ));
            }
        }
    }
    let mut shapes = Vec::new();
    for (_, d, h) in &columns {
        shapes.push(d.shape());
        if let Some(h) = h {
            shapes.push(h.shape());
        }
    }
    let dims = broadcast_shape("delta_px, height_px", &shapes)?;
    let frames = dims.as_ref().map(|d| d.iter().product()).unwrap_or(1usize);
    let values: Vec<(String, Vec<f64>, Option<Vec<f64>>)> = columns
        .iter()
        .map(|(n, d, h)| {
            (
                n.clone(),
                broadcast_to(d, &dims),
                h.as_ref().map(|h| broadcast_to(h, &dims)),
            )
        })
        .collect();
    for (n, d, h) in &values {
        for (field, list) in [("delta_px", Some(d)), ("height_px", h.as_ref())] {
            if let Some(bad) = list.into_iter().flatten().find(|v| !v.is_finite()) {
                return Err(invalid(&format!("{field}[{n:?}]"), bad, "finite pixels"));
            }
        }
    }
    let rig = rig(py, scene)?;
    let options = el::InverseOptions {
        pixel_error_px,
        aspect_max,
        vertical_half_axis_mm,
        fit_tolerance_px: None,
    };
    let names: Vec<&str> = values.iter().map(|v| v.0.as_str()).collect();
    let results = py
        .detach(|| -> glare::Result<Vec<el::InverseResult>> {
            let solver = el::InverseSolver::new(&rig, &names, options)?;
            (0..frames)
                .into_par_iter()
                .map(|i| {
                    let measurements: Vec<Measurement> = values
                        .iter()
                        .map(|(n, d, h)| Measurement {
                            light: n.clone(),
                            delta_px: d[i],
                            height_px: h.as_ref().map(|h| h[i]),
                        })
                        .collect();
                    solver.solve(&measurements)
                })
                .collect()
        })
        .or_py()?;
    if dims.is_none() {
        return to_py(py, &results[0], "ellipsoid inverse");
    }
    let out = PyDict::new(py);
    let col = |f: &dyn Fn(&el::InverseResult) -> f64| {
        real_out(py, &dims, results.iter().map(f).collect())
    };
    out.set_item("aspect", col(&|r| r.aspect)?)?;
    out.set_item("rotation_deg", col(&|r| r.rotation_deg)?)?;
    out.set_item("residual_px", col(&|r| r.residual_px)?)?;
    out.set_item("aspect_sigma", col(&|r| r.uncertainty.aspect)?)?;
    out.set_item("rotation_sigma_deg", col(&|r| r.uncertainty.rotation_deg)?)?;
    let flags = |f: &dyn Fn(&el::InverseResult) -> bool| -> PyResult<Py<PyAny>> {
        let data: Vec<bool> = results.iter().map(f).collect();
        let shape = dims.clone().unwrap_or_default();
        Ok(
            numpy::ndarray::ArrayD::from_shape_vec(numpy::ndarray::IxDyn(&shape), data)
                .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?
                .into_pyarray(py)
                .into_any()
                .unbind(),
        )
    };
    out.set_item("fits", flags(&|r| r.fits)?)?;
    out.set_item("ambiguous", flags(&|r| r.ambiguous)?)?;
    out.set_item("rotation_defined", flags(&|r| r.rotation_defined)?)?;
    out.set_item(
        "model",
        results.first().map(|r| r.model.clone()).unwrap_or_default(),
    )?;
    Ok(out.into_any().unbind())
}
