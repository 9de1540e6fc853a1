//! `glare.image`: the van de Hulst–Wang glare-point image (paper Eq. 4, `glare::glare`), with
//! per-order images and the peaks attributed to orders.

use crate::convert::{array1, carray1, complex_scalar, integers, invalid, reals, OrPy, Values};
use glare::debye::{Component, MAX_ORDER};
use glare::glare::{
    attribute_peaks, default_w_grid, find_peaks, glare_image, DebyeComponents, GlareImage,
    ImageSetup, Lens, MieAmplitudes, OrderPeak, PeakCriteria,
};
use glare::mie::TermRule;
use num_complex::Complex64;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use rayon::prelude::*;

/// A local maximum of a glare-point image.
#[pyclass(module = "glare", frozen, get_all)]
#[derive(Clone)]
pub struct ImagePeak {
    /// Position in the image (parabola through the grid maximum and its neighbours).
    pub w: f64,
    pub intensity: f64,
    /// Intensity over the image's largest.
    pub relative: f64,
    /// The Debye order whose own image dominates here (with `orders=`), else None.
    pub p: Option<usize>,
}

#[pymethods]
impl ImagePeak {
    fn __repr__(&self) -> String {
        format!(
            "ImagePeak(w={:.5}, intensity={:.6e}, relative={:.4e}, p={})",
            self.w,
            self.intensity,
            self.relative,
            self.p
                .map(|p| p.to_string())
                .unwrap_or_else(|| "None".into())
        )
    }
}

/// A glare-point image through a lens (returned by `glare.image`).
#[pyclass(module = "glare", frozen, get_all)]
pub struct Image {
    /// Scattering angle θ0 of the light, degrees.
    pub theta_deg: f64,
    pub x: f64,
    pub m: Py<PyAny>,
    /// Half-aperture angle b/l of the lens, degrees.
    pub half_aperture_deg: f64,
    /// The integration window after clipping to [0°, 180°], degrees.
    pub window_deg: (f64, f64),
    /// Image coordinates w (paper Eq. 3), float array.
    pub w: Py<PyAny>,
    /// Unpolarized intensity (|A∥|² + |A⊥|²)/2 at each w.
    pub intensity: Py<PyAny>,
    /// |A∥|² (from S2) and |A⊥|² (from S1).
    pub intensity_par: Py<PyAny>,
    pub intensity_perp: Py<PyAny>,
    /// The complex amplitudes A∥, A⊥ of Eq. 4.
    pub amplitude_par: Py<PyAny>,
    pub amplitude_perp: Py<PyAny>,
    /// With `orders=`: {p: unpolarized image of order p alone}, else an empty dict.
    pub orders: Py<PyAny>,
    /// Local maxima of `intensity` (≥ peak_floor of the largest, one per peak_separation).
    pub peaks: Vec<ImagePeak>,
    /// Angles at which S entered the final rule; all evaluations incl. refinement.
    pub quadrature_points: usize,
    pub amplitude_evaluations: usize,
    pub mie_terms: usize,
    /// Estimated bound on the absolute intensity error, and that over the peak.
    pub error_estimate: f64,
    pub relative_error_estimate: f64,
    pub converged: bool,
    pub model: String,
}

#[pymethods]
impl Image {
    fn __repr__(&self) -> String {
        format!(
            "Image(theta_deg={}, x={}, half_aperture_deg={:.4}, {} peaks, relative_error_estimate={:.1e})",
            self.theta_deg,
            self.x,
            self.half_aperture_deg,
            self.peaks.len(),
            self.relative_error_estimate
        )
    }
}

/// What one θ0 computed, before it becomes Python objects.
struct Computed {
    theta_deg: f64,
    image: GlareImage,
    orders: Vec<(usize, Vec<f64>)>,
    peaks: Vec<OrderPeak>,
}

#[allow(clippy::too_many_arguments)]
fn compute(
    theta_deg: f64,
    source: &MieAmplitudes,
    lens: Lens,
    w: &[f64],
    tolerance: f64,
    orders: &[usize],
    criteria: &PeakCriteria,
) -> glare::Result<Computed> {
    let c = source.coefficients();
    let mut setup = ImageSetup::new(c.x(), theta_deg, lens);
    setup.w = w.to_vec();
    setup.tolerance = tolerance;
    let image = glare_image(&setup, source)?;
    let mut order_images = Vec::new();
    if !orders.is_empty() {
        // every order from one pass of the shared Debye kernel per node set, each to the
        // tolerance of the total image's peak (as `glare image --orders`)
        let debye = DebyeComponents::new(c, orders.iter().map(|&p| Component::Order(p)).collect())?;
        let mut order_setup = setup.clone();
        order_setup.reference_intensity = Some(
            image
                .intensity()
                .iter()
                .fold(f64::MIN_POSITIVE, |a, v| a.max(*v)),
        );
        for (k, &p) in orders.iter().enumerate() {
            order_images.push((
                p,
                glare_image(&order_setup, &debye.view(k)?)?
                    .intensity()
                    .to_vec(),
            ));
        }
    }
    let peaks = if order_images.is_empty() {
        find_peaks(w, image.intensity(), criteria)?
            .into_iter()
            .map(|p| OrderPeak {
                w: p.w,
                intensity: p.intensity,
                p: None,
            })
            .collect()
    } else {
        let labelled: Vec<(usize, &[f64])> = order_images
            .iter()
            .map(|(p, v)| (*p, v.as_slice()))
            .collect();
        attribute_peaks(w, image.intensity(), &labelled, criteria)?
    };
    Ok(Computed {
        theta_deg,
        image,
        orders: order_images,
        peaks,
    })
}

fn parse_orders(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<usize>> {
    let Some(obj) = obj else {
        return Ok(Vec::new());
    };
    if obj.is_none() {
        return Ok(Vec::new());
    }
    if obj.is_instance_of::<PyString>() {
        let text: String = obj.extract()?;
        if text.trim() == "all" {
            return Ok((0..=7).collect());
        }
        return Err(invalid(
            "orders",
            text,
            "a list of orders p ≥ 0 like [0, 2, 3], or \"all\"",
        ));
    }
    let (_, list) = integers("orders", obj)?;
    if list.is_empty() {
        return Err(invalid(
            "orders",
            "[]",
            "at least one order, e.g. [0, 2, 3], or \"all\"",
        ));
    }
    let mut out = Vec::new();
    for p in list {
        if p > MAX_ORDER {
            return Err(invalid("orders", p, &format!("0 ≤ p ≤ {MAX_ORDER}")));
        }
        if !out.contains(&p) {
            out.push(p);
        }
    }
    Ok(out)
}

fn lens(
    half_aperture_deg: Option<f64>,
    aperture_mm: Option<f64>,
    distance_mm: Option<f64>,
    focal_length_mm: Option<f64>,
    f_number: Option<f64>,
) -> PyResult<Lens> {
    let missing = f64::NAN;
    match (half_aperture_deg, aperture_mm, focal_length_mm) {
        (Some(h), None, None) => Ok(Lens::HalfAngleDeg(h)),
        (None, Some(d), None) => Ok(Lens::Aperture {
            diameter_mm: d,
            distance_mm: distance_mm.unwrap_or(missing),
        }),
        (None, None, Some(f)) => Ok(Lens::FocalRatio {
            focal_length_mm: f,
            f_number: f_number.unwrap_or(missing),
            distance_mm: distance_mm.unwrap_or(missing),
        }),
        (None, None, None) => Ok(Lens::HalfAngleDeg(3.6)),
        _ => Err(invalid(
            "lens",
            "several lens options",
            "one of half_aperture_deg, aperture_mm with distance_mm, or focal_length_mm with f_number and distance_mm",
        )),
    }
}

fn to_python(
    py: Python<'_>,
    c: Computed,
    x: f64,
    m: Complex64,
    mie_terms: usize,
    tolerance: f64,
) -> PyResult<Image> {
    let img = c.image;
    let max = img.intensity().iter().fold(0.0f64, |a, v| a.max(*v));
    let peaks = c
        .peaks
        .iter()
        .map(|p| ImagePeak {
            w: p.w,
            intensity: p.intensity,
            relative: if max > 0.0 { p.intensity / max } else { 0.0 },
            p: p.p,
        })
        .collect();
    let orders = PyDict::new(py);
    for (p, v) in c.orders {
        orders.set_item(p, array1(py, v))?;
    }
    let model = format!(
        "Lorenz–Mie (Bohren & Huffman, kernel exp(+ixw(θ−θ0))), m = {}{:+}i; {} Mie terms; \
         quadrature {} Gauss–Legendre panels × {} points, tolerance {:e} of the peak",
        m.re,
        m.im,
        mie_terms,
        img.panels(),
        img.panel_order(),
        tolerance
    );
    let (half_aperture_deg, window_deg) = (img.half_aperture_deg(), img.window_deg());
    let (quadrature_points, amplitude_evaluations) =
        (img.quadrature_points(), img.amplitude_evaluations());
    let (error_estimate, relative_error_estimate, converged) = (
        img.error_estimate(),
        img.relative_error_estimate(),
        img.converged(),
    );
    let w = array1(py, img.w().to_vec());
    let amplitude_par = carray1(py, img.amplitude_par().to_vec());
    let amplitude_perp = carray1(py, img.amplitude_perp().to_vec());
    let (intensity, intensity_par, intensity_perp) = img.into_intensities();
    Ok(Image {
        theta_deg: c.theta_deg,
        x,
        m: pyo3::types::PyComplex::from_doubles(py, m.re, m.im)
            .into_any()
            .unbind(),
        half_aperture_deg,
        window_deg,
        model,
        w,
        amplitude_par,
        amplitude_perp,
        intensity: array1(py, intensity),
        intensity_par: array1(py, intensity_par),
        intensity_perp: array1(py, intensity_perp),
        orders: orders.into_any().unbind(),
        peaks,
        quadrature_points,
        amplitude_evaluations,
        mie_terms,
        error_estimate,
        relative_error_estimate,
        converged,
    })
}

/// image(theta_deg, x, m, half_aperture_deg=None, w=None, orders=None, *, tolerance=1e-6, peak_floor=1e-3, peak_separation=0.05, aperture_mm=None, distance_mm=None, focal_length_mm=None, f_number=None)
/// --
///
/// The glare-point image (van de Hulst & Wang; paper Eq. 4) of a light at scattering angle
/// `theta_deg` on the sphere (x, m), through a lens of half-aperture `half_aperture_deg`
/// (default 3.6°; or aperture_mm + distance_mm, or focal_length_mm + f_number + distance_mm),
/// at the image coordinates `w` (1-D increasing, default −1.2…1.2 in 1001 points), from the
/// Lorenz–Mie amplitudes. `orders` (list of p, or "all" = 0…7) adds the image of each Debye order
/// alone and attributes every peak to the order that dominates it. The quadrature error is
/// held below `tolerance` of the peak and reported.
///
/// `theta_deg` may be an array: then a list of Image, one per angle, computed in parallel.
#[pyfunction]
#[pyo3(signature = (theta_deg, x, m, half_aperture_deg=None, w=None, orders=None, *, tolerance=1e-6, peak_floor=1e-3, peak_separation=0.05, aperture_mm=None, distance_mm=None, focal_length_mm=None, f_number=None))]
#[allow(clippy::too_many_arguments)]
pub fn image(
    py: Python<'_>,
    theta_deg: &Bound<'_, PyAny>,
    x: f64,
    m: &Bound<'_, PyAny>,
    half_aperture_deg: Option<f64>,
    w: Option<&Bound<'_, PyAny>>,
    orders: Option<&Bound<'_, PyAny>>,
    tolerance: f64,
    peak_floor: f64,
    peak_separation: f64,
    aperture_mm: Option<f64>,
    distance_mm: Option<f64>,
    focal_length_mm: Option<f64>,
    f_number: Option<f64>,
) -> PyResult<Py<PyAny>> {
    let thetas = reals("theta_deg", theta_deg)?;
    let m = complex_scalar("m", m)?;
    let lens = lens(
        half_aperture_deg,
        aperture_mm,
        distance_mm,
        focal_length_mm,
        f_number,
    )?;
    let w: Vec<f64> = match w {
        None => default_w_grid(),
        Some(obj) => {
            let v = reals("w", obj)?;
            if v.shape().is_some_and(|s| s.len() > 1) {
                return Err(invalid(
                    "w",
                    format!("shape {:?}", v.shape().unwrap_or_default()),
                    "a 1-D grid of image coordinates",
                ));
            }
            v.to_vec()
        }
    };
    let order_list = parse_orders(orders)?;
    let criteria = PeakCriteria {
        relative_floor: peak_floor,
        min_separation: peak_separation,
    };
    let theta_list = thetas.to_vec();
    let (source, computed) = py
        .detach(|| -> glare::Result<_> {
            let source = MieAmplitudes::new(x, m, TermRule::default())?;
            let computed = theta_list
                .par_iter()
                .map(|&t| compute(t, &source, lens, &w, tolerance, &order_list, &criteria))
                .collect::<glare::Result<Vec<Computed>>>()?;
            Ok((source, computed))
        })
        .or_py()?;
    let terms = source.coefficients().terms();
    let mut images = Vec::with_capacity(computed.len());
    for c in computed {
        images.push(Py::new(py, to_python(py, c, x, m, terms, tolerance)?)?);
    }
    match thetas {
        Values::Scalar(_) => Ok(images.remove(0).into_any()),
        Values::Array(_) => Ok(pyo3::types::PyList::new(py, images)?.into_any().unbind()),
    }
}
