//! `glare.orders`, `glare.rainbow`, `glare.rainbows`: geometrical optics by Debye order
//! (`glare::go`), with m from a wavelength and media or given directly.

use crate::convert::{
    array1, broadcast_shape, broadcast_to, integers, invalid, real_out, reals, OrPy, Values,
};
use crate::medium::Media;
use glare::geometry::{LightPosition, Side, SphericalCap};
use glare::go::{self, GoOptions};
use glare::rig::RigGlarePoint;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

/// The real relative index for GO: `index=` directly, or from `wavelength_nm` and the media.
/// Returns the values (scalar or array) and where they came from.
pub fn resolve_index(
    py: Python<'_>,
    wavelength_nm: Option<&Bound<'_, PyAny>>,
    index: Option<&Bound<'_, PyAny>>,
    medium: &str,
    surrounding: &str,
    temperature_c: f64,
) -> PyResult<(Values<f64>, String)> {
    match (wavelength_nm, index) {
        (Some(_), Some(_)) => Err(invalid(
            "index",
            "given with wavelength_nm",
            "either wavelength_nm (with medium/surrounding) or index, not both",
        )),
        (None, None) => Err(invalid(
            "wavelength_nm",
            "(missing)",
            "wavelength_nm=NM (vacuum) or index=M",
        )),
        (None, Some(obj)) => {
            let m = reals("index", obj)?;
            for v in m.to_vec() {
                if !(v.is_finite() && v > 0.0) || v == 1.0 {
                    return Err(invalid(
                        "index",
                        v,
                        "a real relative index > 0, ≠ 1 (a sphere of m = 1 does not scatter)",
                    ));
                }
            }
            Ok((m, "given relative index".to_string()))
        }
        (Some(obj), None) => {
            let wl = reals("wavelength_nm", obj)?;
            let media = Media::new(medium, surrounding, &[temperature_c])?;
            let values = py
                .detach(|| {
                    wl.to_vec()
                        .iter()
                        .map(|&l| media.relative(l, temperature_c))
                        .collect::<glare::Result<Vec<_>>>()
                })
                .or_py()?;
            let model = values.first().map(|v| v.model.clone()).unwrap_or_default();
            let mut ms = Vec::with_capacity(values.len());
            for v in &values {
                if v.m_relative.re == 1.0 {
                    return Err(invalid(
                        "m_relative",
                        1.0,
                        "a relative index ≠ 1: particle and surrounding have the same index",
                    ));
                }
                ms.push(v.m_relative.re);
            }
            let m = match wl {
                Values::Scalar(_) => Values::Scalar(ms[0]),
                Values::Array(a) => Values::Array(
                    numpy::ndarray::ArrayD::from_shape_vec(a.raw_dim(), ms)
                        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?,
                ),
            };
            let mut text = format!("{model} (vacuum wavelength)");
            if values.iter().any(|v| v.m_relative.im != 0.0) {
                text.push_str("; GO uses Re(m), Im(m) ignored");
            }
            Ok((m, text))
        }
    }
}

fn options(pmax: u32, threshold: f64, divergence_tolerance_deg: f64) -> PyResult<GoOptions> {
    let o = GoOptions {
        pmax,
        threshold,
        divergence_tolerance_deg,
    };
    o.validate().or_py()?;
    Ok(o)
}

/// One glare point of geometrical optics (returned by `glare.orders`).
#[pyclass(module = "glare", frozen, get_all)]
#[derive(Clone)]
pub struct GlarePoint {
    /// Azimuth θ of the light, degrees (the scattering angle when elevation_deg = 0).
    pub theta_deg: f64,
    /// Elevation Φ of the light, degrees.
    pub elevation_deg: f64,
    /// Scattering angle Θ between the light and the camera: cos Θ = cos θ cos Φ, degrees.
    pub scattering_angle_deg: f64,
    /// Image-plane position (u, v) = w·ê in drop radii, as the camera sees the picture (u to the
    /// right, v up; ê the trace of the scattering plane, toward the light's side). On the camera
    /// axis (Θ = 0° or 180°) the glare points are rings; (u, v) is then the ring's point on the
    /// light's side of the horizontal plane (glare::rig::scattering_plane).
    pub u: f64,
    pub v: f64,
    /// "on_drop", "off_cap" (the ray's reflection or entry point lies below the contact line of
    /// the sessile cap) or "substrate" (a chord meets the substrate, or the light stands below
    /// it); always "on_drop" on a free sphere (contact_angle_deg=None).
    pub status: String,
    /// GO's own visibility as on a free sphere; `visible` is this and being on the drop.
    pub go_visible: bool,
    /// Entry, internal-reflection and exit points (the p = 0 reflection point) in the rig frame,
    /// drop radii: a list of (x, y, z).
    pub path: Vec<[f64; 3]>,
    /// Real relative index used.
    pub m: f64,
    /// Debye order: chords travelled inside (0 = external reflection).
    pub p: u32,
    /// Side of the droplet (+1 or −1) on which the ray leaves.
    pub q: i32,
    /// Number of full turns in the deviation θ' = qθ + 360° k − …
    pub k: i64,
    /// Position in the image, w = q cos τ (paper Eq. 3).
    pub w: f64,
    /// Grazing angle of incidence τ, degrees.
    pub tau_deg: f64,
    /// Grazing angle of refraction τ', degrees (None when the ray cannot refract in: m < 1, cos τ > m).
    pub tau_prime_deg: Option<f64>,
    /// Total deviation, degrees.
    pub deviation_deg: f64,
    /// GO intensity, parallel polarization (None where GO diverges).
    pub intensity_par: Option<f64>,
    /// GO intensity, perpendicular polarization (None where GO diverges).
    pub intensity_perp: Option<f64>,
    /// Unpolarized intensity over the brightest point at this θ (None where GO diverges).
    pub relative_intensity: Option<f64>,
    /// Relative intensity ≥ threshold (or divergent).
    pub visible: bool,
    /// Within divergence_tolerance_deg of a rainbow or of 0°/180°.
    pub divergent: bool,
}

#[pymethods]
impl GlarePoint {
    /// (u, v), drop radii.
    #[getter]
    fn uv(&self) -> (f64, f64) {
        (self.u, self.v)
    }

    fn __repr__(&self) -> String {
        format!(
            "GlarePoint(theta_deg={}, p={}, q={}, k={}, w={:.6}, relative_intensity={}, visible={}, status={}, divergent={})",
            self.theta_deg,
            self.p,
            self.q,
            self.k,
            self.w,
            self.relative_intensity
                .map(|v| format!("{v:.4e}"))
                .unwrap_or_else(|| "None".into()),
            if self.visible { "True" } else { "False" },
            self.status,
            if self.divergent { "True" } else { "False" },
        )
    }
}

fn point(
    light: &LightPosition,
    placed: &glare::rig::RigGlarePoints,
    r: &RigGlarePoint,
) -> GlarePoint {
    let g = &r.go;
    GlarePoint {
        theta_deg: light.azimuth_deg,
        elevation_deg: light.elevation_deg,
        scattering_angle_deg: placed.scattering_angle_deg,
        u: r.uv[0],
        v: r.uv[1],
        status: r.status.as_str().to_string(),
        go_visible: r.go_visible,
        path: r.path.clone(),
        m: placed.m_relative,
        p: g.p,
        q: g.q,
        k: g.k,
        w: g.w,
        tau_deg: g.tau_deg,
        tau_prime_deg: g.tau_prime_deg,
        deviation_deg: g.deviation_deg,
        intensity_par: g.intensity_par,
        intensity_perp: g.intensity_perp,
        relative_intensity: g.relative_intensity,
        visible: g.visible,
        divergent: g.divergent,
    }
}

/// orders(theta_deg, wavelength_nm=None, *, elevation_deg=0.0, side="right", contact_angle_deg=None, index=None, medium="water-iapws", surrounding="air", temperature_c=20.0, pmax=10, threshold=1e-3, divergence_tolerance_deg=0.1, as_arrays=False)
/// --
///
/// Every glare point of orders p = 0..pmax that a light at azimuth `theta_deg`, elevation
/// `elevation_deg` (Φ, tilt above the horizontal plane of camera and backlight) and `side`
/// ("right"/"left" of the picture) makes, by geometrical optics (paper Eqs. 1–3; intensity =
/// Fresnel × divergence factor) at the scattering angle cos Θ = cos θ cos Φ; each point carries
/// its image-plane position (u, v), its ray path and its status on a sessile drop (a spherical
/// cap of contact angle `contact_angle_deg` on a horizontal substrate, paper section 4.1; None:
/// a free sphere), as `glare orders --elevation --side --contact-angle` does. m is the real relative index `index`, or comes from the
/// vacuum wavelength(s) `wavelength_nm` and the media. `theta_deg`, `elevation_deg` and the
/// wavelength/index may be arrays; they are broadcast and the points of every element are
/// returned in C order, each carrying its theta_deg, elevation_deg and m.
///
/// Returns a list of GlarePoint records, or with as_arrays=True a dict of 1-D numpy arrays (one
/// entry per point; NaN marks what the record gives as None: tau_prime_deg of a ray that cannot
/// refract in, the intensities of a divergent point; `status` is an array of str; no `path`).
#[pyfunction]
#[pyo3(signature = (theta_deg, wavelength_nm=None, *, elevation_deg=None, side="right", contact_angle_deg=None, index=None, medium="water-iapws", surrounding="air", temperature_c=20.0, pmax=10, threshold=1e-3, divergence_tolerance_deg=0.1, as_arrays=false))]
#[allow(clippy::too_many_arguments)]
pub fn orders(
    py: Python<'_>,
    theta_deg: &Bound<'_, PyAny>,
    wavelength_nm: Option<&Bound<'_, PyAny>>,
    elevation_deg: Option<&Bound<'_, PyAny>>,
    side: &str,
    contact_angle_deg: Option<f64>,
    index: Option<&Bound<'_, PyAny>>,
    medium: &str,
    surrounding: &str,
    temperature_c: f64,
    pmax: u32,
    threshold: f64,
    divergence_tolerance_deg: f64,
    as_arrays: bool,
) -> PyResult<Py<PyAny>> {
    let theta = reals("theta_deg", theta_deg)?;
    let elevation = match elevation_deg {
        Some(obj) => reals("elevation_deg", obj)?,
        None => Values::Scalar(0.0),
    };
    let side = Side::parse("side", side).or_py()?;
    let cap = contact_angle_deg
        .map(|g| {
            glare::scene::limits::contact_angle_deg("contact_angle_deg", g)
                .and_then(SphericalCap::new)
        })
        .transpose()
        .or_py()?;
    let (m, _) = resolve_index(py, wavelength_nm, index, medium, surrounding, temperature_c)?;
    let opts = options(pmax, threshold, divergence_tolerance_deg)?;
    let shape = broadcast_shape(
        "theta_deg, elevation_deg, wavelength_nm/index",
        &[theta.shape(), elevation.shape(), m.shape()],
    )?;
    let thetas = broadcast_to(&theta, &shape);
    let elevations = broadcast_to(&elevation, &shape);
    let ms = broadcast_to(&m, &shape);
    let lights = thetas
        .iter()
        .zip(&elevations)
        .map(|(&t, &e)| {
            // checked under this function's argument names first
            glare::error::require_in_range("theta_deg", t, 0.0, 180.0)?;
            glare::error::require_in_range("elevation_deg", e, -90.0, 90.0)?;
            LightPosition::new(t, e, side)
        })
        .collect::<glare::Result<Vec<_>>>()
        .or_py()?;
    let points = py
        .detach(|| {
            lights
                .par_iter()
                .zip(ms.par_iter())
                .map(|(light, &m)| {
                    glare::rig::glare_points(m, light, cap.as_ref(), &opts).map(|placed| {
                        placed
                            .glare_points
                            .iter()
                            .map(|r| point(light, &placed, r))
                            .collect::<Vec<_>>()
                    })
                })
                .collect::<glare::Result<Vec<Vec<GlarePoint>>>>()
        })
        .or_py()?;
    let points: Vec<GlarePoint> = points.into_iter().flatten().collect();
    if !as_arrays {
        return Ok(pyo3::types::PyList::new(py, points)?.into_any().unbind());
    }
    let dict = PyDict::new(py);
    let col = |f: &dyn Fn(&GlarePoint) -> f64| -> Py<PyAny> {
        array1(py, points.iter().map(f).collect())
    };
    let nan = f64::NAN;
    dict.set_item("theta_deg", col(&|g| g.theta_deg))?;
    dict.set_item("elevation_deg", col(&|g| g.elevation_deg))?;
    dict.set_item("scattering_angle_deg", col(&|g| g.scattering_angle_deg))?;
    dict.set_item("u", col(&|g| g.u))?;
    dict.set_item("v", col(&|g| g.v))?;
    dict.set_item("m", col(&|g| g.m))?;
    dict.set_item("w", col(&|g| g.w))?;
    dict.set_item("tau_deg", col(&|g| g.tau_deg))?;
    dict.set_item("tau_prime_deg", col(&|g| g.tau_prime_deg.unwrap_or(nan)))?;
    dict.set_item("deviation_deg", col(&|g| g.deviation_deg))?;
    dict.set_item("intensity_par", col(&|g| g.intensity_par.unwrap_or(nan)))?;
    dict.set_item("intensity_perp", col(&|g| g.intensity_perp.unwrap_or(nan)))?;
    dict.set_item(
        "relative_intensity",
        col(&|g| g.relative_intensity.unwrap_or(nan)),
    )?;
    let ints = |f: &dyn Fn(&GlarePoint) -> i64| -> Py<PyAny> {
        use numpy::IntoPyArray;
        points
            .iter()
            .map(f)
            .collect::<Vec<i64>>()
            .into_pyarray(py)
            .into_any()
            .unbind()
    };
    dict.set_item("p", ints(&|g| i64::from(g.p)))?;
    dict.set_item("q", ints(&|g| i64::from(g.q)))?;
    dict.set_item("k", ints(&|g| g.k))?;
    let bools = |f: &dyn Fn(&GlarePoint) -> bool| -> Py<PyAny> {
        use numpy::IntoPyArray;
        points
            .iter()
            .map(f)
            .collect::<Vec<bool>>()
            .into_pyarray(py)
            .into_any()
            .unbind()
    };
    dict.set_item("visible", bools(&|g| g.visible))?;
    dict.set_item("go_visible", bools(&|g| g.go_visible))?;
    let status: Vec<&str> = points.iter().map(|g| g.status.as_str()).collect();
    let numpy_mod = py.import("numpy")?;
    dict.set_item("status", numpy_mod.call_method1("array", (status,))?)?;
    dict.set_item("divergent", bools(&|g| g.divergent))?;
    Ok(dict.into_any().unbind())
}

/// The rainbow of order p (returned by `glare.rainbow` and in `RainbowTable.rainbows`).
#[pyclass(module = "glare", frozen, get_all)]
pub struct Rainbow {
    /// Debye order(s) p ≥ 2.
    pub p: Py<PyAny>,
    /// Real relative index(es) m.
    pub m: Py<PyAny>,
    /// Rainbow scattering angle θ, degrees.
    pub theta_deg: Py<PyAny>,
    /// Position of the rainbow ray in the image, w = q cos τ.
    pub w: Py<PyAny>,
    /// Grazing angle of incidence τ of the rainbow ray, degrees (cos²τ = (p² − m²)/(p² − 1)).
    pub tau_deg: Py<PyAny>,
    /// Side (+1/−1) and turns k of the deviation.
    pub q: Py<PyAny>,
    pub k: Py<PyAny>,
    /// Total deviation of the rainbow ray, degrees.
    pub deviation_deg: Py<PyAny>,
}

#[pymethods]
impl Rainbow {
    fn __repr__(&self, py: Python<'_>) -> String {
        let r = |o: &Py<PyAny>| o.bind(py).repr().map(|r| r.to_string()).unwrap_or_default();
        format!(
            "Rainbow(p={}, theta_deg={}, w={}, m={})",
            r(&self.p),
            r(&self.theta_deg),
            r(&self.w),
            r(&self.m)
        )
    }
}

fn int_out(py: Python<'_>, shape: &Option<Vec<usize>>, data: Vec<i64>) -> PyResult<Py<PyAny>> {
    use numpy::ndarray::{ArrayD, IxDyn};
    use numpy::IntoPyArray;
    match shape {
        None => Ok(data[0].into_pyobject(py)?.into_any().unbind()),
        Some(s) => Ok(ArrayD::from_shape_vec(IxDyn(s), data)
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?
            .into_pyarray(py)
            .into_any()
            .unbind()),
    }
}

fn rainbow_record(
    py: Python<'_>,
    shape: &Option<Vec<usize>>,
    rows: &[(f64, go::Rainbow)],
) -> PyResult<Rainbow> {
    let f = |g: &dyn Fn(&go::Rainbow) -> f64| rows.iter().map(|(_, r)| g(r)).collect::<Vec<f64>>();
    let i = |g: &dyn Fn(&go::Rainbow) -> i64| rows.iter().map(|(_, r)| g(r)).collect::<Vec<i64>>();
    Ok(Rainbow {
        p: int_out(py, shape, i(&|r| i64::from(r.p)))?,
        m: real_out(py, shape, rows.iter().map(|(m, _)| *m).collect())?,
        theta_deg: real_out(py, shape, f(&|r| r.theta_deg))?,
        w: real_out(py, shape, f(&|r| r.w))?,
        tau_deg: real_out(py, shape, f(&|r| r.tau_deg))?,
        q: int_out(py, shape, i(&|r| i64::from(r.q)))?,
        k: int_out(py, shape, i(&|r| r.k))?,
        deviation_deg: real_out(py, shape, f(&|r| r.deviation_deg))?,
    })
}

/// rainbow(p, wavelength_nm=None, *, index=None, medium="water-iapws", surrounding="air", temperature_c=20.0)
/// --
///
/// The rainbow of Debye order p ≥ 2 (cos²τ = (p² − m²)/(p² − 1)): its scattering angle, image
/// position w, τ, side q, turns k and deviation. `p` and the wavelength/index may be arrays
/// (broadcast); the fields then are arrays of that shape. Raises GlareError when an order has
/// no rainbow (rainbows need 1 < m < p).
#[pyfunction]
#[pyo3(signature = (p, wavelength_nm=None, *, index=None, medium="water-iapws", surrounding="air", temperature_c=20.0))]
pub fn rainbow(
    py: Python<'_>,
    p: &Bound<'_, PyAny>,
    wavelength_nm: Option<&Bound<'_, PyAny>>,
    index: Option<&Bound<'_, PyAny>>,
    medium: &str,
    surrounding: &str,
    temperature_c: f64,
) -> PyResult<Rainbow> {
    let (p_shape, ps) = integers("p", p)?;
    let p_float: Vec<f64> = ps.iter().map(|&v| v as f64).collect();
    let p_values: Values<f64> = match &p_shape {
        None => Values::Scalar(p_float[0]),
        Some(s) => Values::Array(
            numpy::ndarray::ArrayD::from_shape_vec(numpy::ndarray::IxDyn(s), p_float)
                .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?,
        ),
    };
    let (m, _) = resolve_index(py, wavelength_nm, index, medium, surrounding, temperature_c)?;
    let shape = broadcast_shape("p, wavelength_nm/index", &[p_values.shape(), m.shape()])?;
    let pv = broadcast_to(&p_values, &shape);
    let mv = broadcast_to(&m, &shape);
    let mut rows = Vec::with_capacity(pv.len());
    for (&p, &m) in pv.iter().zip(&mv) {
        let order = p as u32;
        match go::rainbow(order, m).or_py()? {
            Some(r) => rows.push((m, r)),
            None => {
                return Err(invalid(
                    "p",
                    order,
                    &format!(
                        "an order with a rainbow at m = {m}: rainbows need p ≥ 2 and 1 < m < p"
                    ),
                ))
            }
        }
    }
    rainbow_record(py, &shape, &rows)
}

/// Rainbows, edge ray, optimal azimuth and critical angles of one m (from `glare.rainbows`).
#[pyclass(module = "glare", frozen, get_all)]
pub struct RainbowTable {
    /// The real relative index.
    pub m: f64,
    /// One Rainbow (scalar fields) per order p = 2..pmax that has one.
    pub rainbows: Vec<Py<Rainbow>>,
    /// Largest scattering angle of a p = 1 ray: 2 arccos(1/m) for m > 1, 2 arccos(m) for m < 1.
    pub edge_ray_p1_deg: f64,
    /// 2 arccos(m/2), where orders 3k coalesce with p = 0 (None for m ≥ 2).
    pub optimal_azimuth_deg: Option<f64>,
    /// arcsin(m) for a bubble (m < 1), else None.
    pub critical_angle_deg: Option<f64>,
    /// 2 arccos(m) for a bubble (m < 1), else None.
    pub critical_scattering_angle_deg: Option<f64>,
    pub model: String,
}

#[pymethods]
impl RainbowTable {
    fn __repr__(&self) -> String {
        format!(
            "RainbowTable(m={}, {} rainbows, edge_ray_p1_deg={:.4}, optimal_azimuth_deg={})",
            self.m,
            self.rainbows.len(),
            self.edge_ray_p1_deg,
            self.optimal_azimuth_deg
                .map(|v| format!("{v:.4}"))
                .unwrap_or_else(|| "None".into())
        )
    }
}

/// rainbows(wavelength_nm=None, *, index=None, pmax=10, medium="water-iapws", surrounding="air", temperature_c=20.0)
/// --
///
/// What `glare rainbow` prints, for one m: the rainbows of p = 2..pmax, the p = 1 edge ray, the
/// optimal azimuth 2 arccos(m/2) and, for a bubble (m < 1), the critical angles.
#[pyfunction]
#[pyo3(signature = (wavelength_nm=None, *, index=None, pmax=10, medium="water-iapws", surrounding="air", temperature_c=20.0))]
pub fn rainbows(
    py: Python<'_>,
    wavelength_nm: Option<&Bound<'_, PyAny>>,
    index: Option<&Bound<'_, PyAny>>,
    pmax: u32,
    medium: &str,
    surrounding: &str,
    temperature_c: f64,
) -> PyResult<RainbowTable> {
    let (m, source) = resolve_index(py, wavelength_nm, index, medium, surrounding, temperature_c)?;
    let Values::Scalar(m) = m else {
        return Err(invalid(
            "wavelength_nm/index",
            "an array",
            "one wavelength or index (use glare.rainbow(p, array) for many)",
        ));
    };
    let list = go::rainbows(m, pmax).or_py()?;
    let rainbows = list
        .into_iter()
        .map(|r| Py::new(py, rainbow_record(py, &None, &[(m, r)])?))
        .collect::<PyResult<Vec<_>>>()?;
    Ok(RainbowTable {
        m,
        rainbows,
        edge_ray_p1_deg: go::edge_ray_p1_deg(m).or_py()?,
        optimal_azimuth_deg: go::optimal_azimuth_deg(m).ok(),
        critical_angle_deg: go::critical_angle_deg(m).or_py()?,
        critical_scattering_angle_deg: go::critical_scattering_angle_deg(m).or_py()?,
        model: format!(
            "geometrical optics: rainbow cos²τ = (p² − m²)/(p² − 1), edge ray 2 arccos(1/m), \
             optimal azimuth 2 arccos(m/2); m from {source}"
        ),
    })
}

/// orders_wave(theta_deg, wavelength_nm, *, diameter_mm=2.0, half_aperture_deg=3.6, medium="water-iapws", surrounding="air", temperature_c=20.0, pmax=10, threshold=1e-3, divergence_tolerance_deg=0.1)
/// --
///
/// The wave-optics answer of `glare orders --wave`: the glare-point image (paper Eq. 4) of each
/// Debye order p ≤ pmax of a `diameter_mm` drop through the lens at scattering angle
/// `theta_deg`, orders ranked by their image peak, the geometrical-optics points beside them
/// and where the two disagree (rainbow in the window, GO-invisible orders that the image shows, …).
/// Returns the typed comparison (glare::study::orders::WaveComparison) as a dict.
#[pyfunction]
#[pyo3(signature = (theta_deg, wavelength_nm, *, diameter_mm=2.0, half_aperture_deg=3.6, medium="water-iapws", surrounding="air", temperature_c=20.0, pmax=10, threshold=1e-3, divergence_tolerance_deg=0.1))]
#[allow(clippy::too_many_arguments)]
pub fn orders_wave(
    py: Python<'_>,
    theta_deg: f64,
    wavelength_nm: f64,
    diameter_mm: f64,
    half_aperture_deg: f64,
    medium: &str,
    surrounding: &str,
    temperature_c: f64,
    pmax: u32,
    threshold: f64,
    divergence_tolerance_deg: f64,
) -> PyResult<Py<PyAny>> {
    use glare::study::orders::{wave_comparison, WaveQuery};
    let opts = options(pmax, threshold, divergence_tolerance_deg)?;
    let media = Media::new(medium, surrounding, &[temperature_c])?;
    let query = WaveQuery {
        wavelength_nm,
        diameter_mm,
        half_aperture_deg,
        medium: medium.to_string(),
        surrounding: surrounding.to_string(),
        temperature_c,
        pmax,
        threshold,
    };
    let result = py
        .detach(|| -> glare::Result<_> {
            let m = media.relative(wavelength_nm, temperature_c)?.m_relative.re;
            let go_points = go::glare_points(m, theta_deg, &opts)?;
            wave_comparison(&query, theta_deg, &go_points)
        })
        .or_py()?;
    crate::convert::to_py(py, &result, "orders_wave")
}
