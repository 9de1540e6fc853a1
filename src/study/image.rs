//! `glare image`: the van de Hulst–Wang glare-point image (paper Eq. 4) of one drop through a
//! lens, monochromatic or summed over an LED spectrum, optionally split into Debye orders with
//! the order that dominates each peak.
//!
//! Over a spectrum, when the drop is much larger than the LED's coherence length λ²/Δλ, the
//! Debye orders (whose optical paths differ by ~ the drop size) do not interfere once averaged
//! over the band: orders 0…7 and the rest are summed over λ separately and added incoherently,
//! which needs ~9 wavelengths per order instead of thousands for the full Mie image.

use crate::debye::Component;
use crate::error::Result;
use crate::glare::{
    attribute_peaks, find_peaks, glare_image, spectral_image, AmplitudeSource, DebyeAmplitudes,
    DebyeComponents, ImageSetup, Lens, MieAmplitudes, PeakCriteria,
};
use crate::mie::TermRule;
use crate::scene::Media;
use crate::spectrum::{SpectralCurve, SpectralWeight};
use crate::GlareError;
use num_complex::Complex64;
use serde::Serialize;

/// The orders imaged by default over a spectrum (and by `orders = all`).
pub const DEFAULT_ORDERS: [usize; 8] = [0, 1, 2, 3, 4, 5, 6, 7];

/// Which sphere: x and m given, or a drop of a diameter in named media.
#[derive(Debug, Clone)]
pub enum ImageSphere {
    Given {
        x: f64,
        m: Complex64,
        /// Where x and m came from, for the model string.
        description: String,
    },
    Drop {
        diameter_mm: f64,
        /// Vacuum wavelength; over a spectrum the nominal one (x is reported there).
        wavelength_nm: Option<f64>,
        medium: String,
        surrounding: String,
        temperature_c: f64,
    },
}

/// An LED spectrum (and camera channel) to sum the image over.
#[derive(Debug, Clone)]
pub struct SpectrumRequest {
    pub spd: SpectralCurve,
    /// Where the spectrum came from (a file name), for the model string.
    pub spd_source: String,
    pub sensitivity: Option<(SpectralCurve, String)>,
    /// Sum the full Mie image coherently at every wavelength instead of the orders incoherently.
    pub coherent: bool,
    /// Tolerance of the spectral sum relative to its peak.
    pub spectral_tolerance: f64,
    /// At most this many wavelength samples.
    pub max_wavelengths: usize,
}

/// What to image.
#[derive(Debug, Clone)]
pub struct ImageRequest {
    pub theta_deg: f64,
    pub sphere: ImageSphere,
    pub lens: Lens,
    pub w: Vec<f64>,
    /// Quadrature tolerance (intensity error relative to the image's peak).
    pub tolerance: f64,
    /// Debye orders imaged separately (None: only the total, or the default over a spectrum).
    pub orders: Option<Vec<usize>>,
    pub spectrum: Option<SpectrumRequest>,
    pub peaks: PeakCriteria,
}

/// A peak of the total image and, with per-order images, the order that dominates it.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ImagePeak {
    pub w: f64,
    pub intensity: f64,
    pub p: Option<usize>,
}

/// The image of one Debye order alone.
#[derive(Debug, Clone, Serialize)]
pub struct OrderImage {
    pub p: usize,
    pub intensity: Vec<f64>,
}

/// The spectral sum's bookkeeping.
#[derive(Debug, Clone, Serialize)]
pub struct SpectralSummary {
    pub wavelengths_nm: Vec<f64>,
    pub weights: Vec<f64>,
    pub x_samples: Vec<f64>,
    pub centroid_nm: f64,
    pub spectral_error_estimate: f64,
    pub converged: bool,
    pub incoherent_orders: bool,
    pub nominal_wavelength_nm: Option<f64>,
    pub coherence_length_um: f64,
}

/// A computed glare-point image.
#[derive(Debug, Clone, Serialize)]
pub struct ImageResult {
    pub theta_deg: f64,
    pub x: f64,
    pub half_aperture_deg: f64,
    pub window_deg: (f64, f64),
    pub w: Vec<f64>,
    pub intensity: Vec<f64>,
    pub intensity_par: Vec<f64>,
    pub intensity_perp: Vec<f64>,
    pub peaks: Vec<ImagePeak>,
    /// Quadrature points (over a spectrum: the largest rule used at one wavelength).
    pub quadrature_points: usize,
    pub amplitude_evaluations: usize,
    pub error_estimate: f64,
    pub relative_error_estimate: f64,
    pub model: String,
    pub spectral: Option<SpectralSummary>,
    /// Per-order images, in the order asked for.
    pub orders: Vec<OrderImage>,
}

impl ImageResult {
    /// The largest value of the total image.
    pub fn peak_intensity(&self) -> f64 {
        self.intensity.iter().fold(0.0f64, |m, v| m.max(*v))
    }
}

/// Computes the image of `request`.
pub fn compute_image(request: &ImageRequest) -> Result<ImageResult> {
    let half_deg = request.lens.half_angle_deg()?;
    let mut setup = ImageSetup::new(1.0, request.theta_deg, request.lens);
    setup.w = request.w.clone();
    setup.tolerance = request.tolerance;
    if let Some(orders) = &request.orders {
        check_orders(orders)?;
    }
    let mut result = match &request.spectrum {
        None => monochromatic(request, setup)?,
        Some(spectrum) => spectral(request, setup, spectrum)?,
    };
    result.half_aperture_deg = half_deg;
    result.peaks = peaks_of(&request.w, &result, &request.peaks)?;
    Ok(result)
}

fn check_orders(orders: &[usize]) -> Result<()> {
    if orders.is_empty() {
        return Err(GlareError::invalid(
            "orders",
            "[]",
            "at least one order, e.g. 0,2,3, or all",
        ));
    }
    if let Some(p) = orders.iter().find(|&&p| p > crate::debye::MAX_ORDER) {
        return Err(GlareError::invalid(
            "orders",
            p,
            format!("0 ≤ p ≤ {}", crate::debye::MAX_ORDER),
        ));
    }
    Ok(())
}

/// Peaks of the total image; with per-order images, each with the order largest there.
fn peaks_of(w: &[f64], out: &ImageResult, criteria: &PeakCriteria) -> Result<Vec<ImagePeak>> {
    if out.orders.is_empty() {
        return Ok(find_peaks(w, &out.intensity, criteria)?
            .into_iter()
            .map(|p| ImagePeak {
                w: p.w,
                intensity: p.intensity,
                p: None,
            })
            .collect());
    }
    let labelled: Vec<(usize, &[f64])> = out
        .orders
        .iter()
        .map(|o| (o.p, o.intensity.as_slice()))
        .collect();
    Ok(attribute_peaks(w, &out.intensity, &labelled, criteria)?
        .into_iter()
        .map(|p| ImagePeak {
            w: p.w,
            intensity: p.intensity,
            p: p.p,
        })
        .collect())
}

/// x, m and the model string of a monochromatic sphere.
fn resolve_sphere(sphere: &ImageSphere) -> Result<(f64, Complex64, String)> {
    match sphere {
        ImageSphere::Given { x, m, description } => Ok((*x, *m, description.clone())),
        ImageSphere::Drop {
            diameter_mm,
            wavelength_nm: Some(lambda),
            medium,
            surrounding,
            temperature_c,
        } => {
            let rel = Media::resolve(medium, surrounding, &[*temperature_c])?
                .relative_index(*temperature_c, *lambda)?;
            let x = crate::units::size_parameter(*diameter_mm, *lambda, rel.n_surrounding.re)?;
            Ok((
                x,
                rel.m_relative,
                format!("{} mm drop, {} nm, {}", diameter_mm, lambda, rel.model),
            ))
        }
        ImageSphere::Drop { .. } => Err(GlareError::invalid(
            "wavelength",
            "(missing)",
            "a vacuum wavelength for a monochromatic image",
        )),
    }
}

fn monochromatic(request: &ImageRequest, mut setup: ImageSetup) -> Result<ImageResult> {
    let (x, m, sphere_model) = resolve_sphere(&request.sphere)?;
    let source = MieAmplitudes::new(x, m, TermRule::default())?;
    setup.x = x;
    let img = glare_image(&setup, &source)?;
    let c = source.coefficients();
    let mut orders = Vec::new();
    if let Some(list) = &request.orders {
        // every listed order from one pass of the shared Debye kernel per node set
        let debye = DebyeComponents::new(c, list.iter().map(|&p| Component::Order(p)).collect())?;
        // each order to the tolerance of the total image's peak, not of its own
        let mut order_setup = setup.clone();
        order_setup.reference_intensity = Some(
            img.intensity()
                .iter()
                .fold(f64::MIN_POSITIVE, |m, v| m.max(*v)),
        );
        for (k, &p) in list.iter().enumerate() {
            let order_image = glare_image(&order_setup, &debye.view(k)?)?;
            orders.push(OrderImage {
                p,
                intensity: order_image.intensity().to_vec(),
            });
        }
    }
    Ok(ImageResult {
        theta_deg: request.theta_deg,
        x,
        half_aperture_deg: img.half_aperture_deg(),
        model: format!(
            "Lorenz–Mie (Bohren & Huffman, kernel exp(+ixw(θ−θ0))), m = {}{:+}i, {}; {} Mie terms; \
             quadrature {} Gauss–Legendre panels × {} points, tolerance {:e} of the peak",
            m.re, m.im, sphere_model, c.a().len(), img.panels(), img.panel_order(), setup.tolerance
        ),
        w: img.w().to_vec(),
        intensity: img.intensity().to_vec(),
        intensity_par: img.intensity_par().to_vec(),
        intensity_perp: img.intensity_perp().to_vec(),
        peaks: Vec::new(),
        quadrature_points: img.quadrature_points(),
        amplitude_evaluations: img.amplitude_evaluations(),
        error_estimate: img.error_estimate(),
        relative_error_estimate: img.relative_error_estimate(),
        window_deg: img.window_deg(),
        spectral: None,
        orders,
    })
}

fn spectral(
    request: &ImageRequest,
    setup: ImageSetup,
    spectrum: &SpectrumRequest,
) -> Result<ImageResult> {
    let ImageSphere::Drop {
        diameter_mm,
        wavelength_nm: nominal_nm,
        medium,
        surrounding,
        temperature_c,
    } = &request.sphere
    else {
        return Err(GlareError::invalid(
            "diameter-mm",
            "missing",
            "a droplet diameter (and media) with a spectrum",
        ));
    };
    let diameter_mm = *diameter_mm;
    let mut curves = vec![&spectrum.spd];
    if let Some((s, _)) = &spectrum.sensitivity {
        curves.push(s);
    }
    let weight = SpectralWeight::product(&curves)?;
    let media = Media::resolve(medium, surrounding, &[*temperature_c])?;
    let index_at = |lambda: f64| -> Result<(f64, Complex64, String)> {
        let rel = media.relative_index(*temperature_c, lambda)?;
        let x = crate::units::size_parameter(diameter_mm, lambda, rel.n_surrounding.re)?;
        Ok((x, rel.m_relative, rel.model))
    };
    let (lo, hi) = weight.range_nm();
    let (_, _, index_model) = index_at(0.5 * (lo + hi))?;
    let (peak_nm, fwhm_nm) = spectrum.spd.peak_and_fwhm();
    let coherence_length_m = (peak_nm * 1e-9).powi(2) / (fwhm_nm.max(1e-3) * 1e-9);
    let large_drop = diameter_mm * 1e-3 > 10.0 * coherence_length_m;
    let order_list: Option<Vec<usize>> = match (&request.orders, spectrum.coherent) {
        (Some(_), true) => return Err(GlareError::invalid(
            "coherent-spectrum",
            "with --orders",
            "either --orders (incoherent sum of orders) or --coherent-spectrum (full Mie per λ)",
        )),
        (Some(list), false) => Some(list.clone()),
        (None, false) if large_drop => Some(DEFAULT_ORDERS.to_vec()),
        (None, _) => None,
    };
    let parts: Vec<Option<Component>> = match &order_list {
        None => vec![None],
        Some(list) => {
            let mut parts: Vec<Option<Component>> =
                list.iter().map(|&p| Some(Component::Order(p))).collect();
            parts.push(Some(Component::AllExcept(list.clone())));
            parts
        }
    };
    let mut part_setup = setup.clone();
    if order_list.is_some() {
        // every part to the tolerance of the total's peak (from a Mie image at mid-band)
        let (x, m, _) = index_at(0.5 * (lo + hi))?;
        let mut s = setup.clone();
        s.x = x;
        let total = glare_image(&s, &MieAmplitudes::new(x, m, TermRule::default())?)?;
        part_setup.reference_intensity = Some(
            total
                .intensity()
                .iter()
                .fold(f64::MIN_POSITIVE, |a, v| a.max(*v)),
        );
    }
    let n = setup.w.len();
    let (mut intensity, mut intensity_par, mut intensity_perp) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut error, mut spectral_error, mut evaluations) = (0.0, 0.0, 0usize);
    let mut points_max = 0usize;
    let mut converged = true;
    let mut orders = Vec::new();
    let mut last = None;
    for part in &parts {
        let image = spectral_image(
            &part_setup,
            &weight,
            spectrum.spectral_tolerance,
            spectrum.max_wavelengths,
            |lambda| {
                let (x, m, _) = index_at(lambda)?;
                let source: Box<dyn AmplitudeSource> = match part {
                    None => Box::new(MieAmplitudes::new(x, m, TermRule::default())?),
                    Some(c) => {
                        let coef = crate::mie::coefficients(x, m, TermRule::default())?;
                        Box::new(DebyeAmplitudes::new(&coef, c.clone())?)
                    }
                };
                Ok((x, source))
            },
        )?;
        for k in 0..n {
            intensity[k] += image.intensity[k];
            intensity_par[k] += image.intensity_par[k];
            intensity_perp[k] += image.intensity_perp[k];
        }
        error += image.error_estimate;
        spectral_error += image.spectral_error_estimate;
        evaluations += image.amplitude_evaluations;
        points_max = points_max.max(image.quadrature_points_max);
        converged &= image.spectral_converged;
        if let Some(Component::Order(p)) = part {
            orders.push(OrderImage {
                p: *p,
                intensity: image.intensity.clone(),
            });
        }
        last = Some(image);
    }
    let Some(image) = last else {
        return Err(GlareError::invalid("orders", "none", "at least one part"));
    };
    let peak = intensity.iter().fold(0.0f64, |a, v| a.max(*v));
    let centroid: f64 = image
        .wavelengths_nm
        .iter()
        .zip(&image.weights)
        .map(|(l, w)| l * w)
        .sum();
    // x at the nominal wavelength if given, else at the weight's centroid wavelength
    let (x, _, _) = index_at(nominal_nm.unwrap_or(centroid))?;
    let how = match &order_list {
        Some(list) => format!(
            "Debye orders {} and the rest, each summed over λ and added incoherently (LED \
             coherence length ≪ path differences between orders)",
            orders_text(list)
        ),
        None => "Lorenz–Mie".to_string(),
    };
    let half = setup.lens.half_angle_deg()?;
    Ok(ImageResult {
        theta_deg: request.theta_deg,
        x,
        half_aperture_deg: half,
        model: format!(
            "{how}, summed over {} wavelengths of {}{} (weight-averaged intensity), {} mm drop, {}; \
             spectral tolerance {:e}, quadrature tolerance {:e} of the peak{}",
            image.wavelengths_nm.len(),
            spectrum.spd_source,
            spectrum
                .sensitivity
                .as_ref()
                .map(|(_, name)| format!(" × {name}"))
                .unwrap_or_default(),
            diameter_mm,
            index_model,
            spectrum.spectral_tolerance,
            setup.tolerance,
            if converged {
                ""
            } else {
                "; SPECTRAL TOLERANCE NOT REACHED (raise --max-wavelengths)"
            }
        ),
        spectral: Some(SpectralSummary {
            wavelengths_nm: image.wavelengths_nm.clone(),
            weights: image.weights.clone(),
            x_samples: image.x.clone(),
            centroid_nm: centroid,
            spectral_error_estimate: spectral_error,
            converged,
            incoherent_orders: order_list.is_some(),
            nominal_wavelength_nm: *nominal_nm,
            coherence_length_um: coherence_length_m * 1e6,
        }),
        w: setup.w.clone(),
        intensity,
        intensity_par,
        intensity_perp,
        peaks: Vec::new(),
        quadrature_points: points_max,
        amplitude_evaluations: evaluations,
        error_estimate: error,
        relative_error_estimate: if peak > 0.0 { error / peak } else { 0.0 },
        window_deg: (
            (request.theta_deg - half).max(0.0),
            (request.theta_deg + half).min(180.0),
        ),
        orders,
    })
}

/// `0,2,3`, or `all` for the default orders 0…7.
fn orders_text(list: &[usize]) -> String {
    if list == DEFAULT_ORDERS {
        "all".to_string()
    } else {
        list.iter()
            .map(|p| p.to_string())
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// Where the image of a light of the 3D rig lies on the camera's image plane (PHYSICS.md "Rig
/// geometry"): the image is the one at the light's scattering angle Θ (`cos Θ = cos θ cos Φ`)
/// and runs along the unit trace ê of its scattering plane, so a peak at `w` is seen at
/// `(u, v) = w·ê` drop radii.
#[derive(Debug, Clone, Serialize)]
pub struct LightImagePlacement {
    /// The light's azimuth θ (the `--theta` of `glare image`), degrees.
    pub theta_deg: f64,
    pub elevation_deg: f64,
    pub side: crate::geometry::Side,
    pub scattering_angle_deg: f64,
    /// ê, pointing to the light's side.
    pub trace: [f64; 2],
    /// (u, v) of every peak of the image, in the order of `ImageResult::peaks`.
    pub peaks_uv: Vec<[f64; 2]>,
}

/// The glare-point image of a light at `light`: `request` computed at the light's scattering
/// angle (its own `theta_deg` is replaced), with the image-plane position of every peak. At
/// Φ = 0 on the right this is `compute_image` at θ, with `(u, v) = (w, 0)`.
pub fn compute_light_image(
    light: &crate::geometry::LightPosition,
    request: &ImageRequest,
) -> Result<(ImageResult, LightImagePlacement)> {
    let plane = crate::rig::scattering_plane(light)?;
    let scattering_angle_deg = light.scattering_angle_deg();
    let request = ImageRequest {
        theta_deg: scattering_angle_deg,
        ..request.clone()
    };
    let result = compute_image(&request)?;
    let placement = LightImagePlacement {
        theta_deg: light.azimuth_deg,
        elevation_deg: light.elevation_deg,
        side: light.side,
        scattering_angle_deg,
        trace: plane.trace(),
        peaks_uv: result
            .peaks
            .iter()
            .map(|p| plane.image_position(p.w))
            .collect(),
    };
    Ok((result, placement))
}
