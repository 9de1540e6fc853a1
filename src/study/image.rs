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
    attribute_peaks, find_peaks, glare_image_tracked, spectral_image_tracked, AmplitudeSource,
    DebyeAmplitudes, DebyeComponents, ImageSetup, Lens, MieAmplitudes, PeakCriteria,
};
use crate::hierarchy::{Model, COSTS};
use crate::mie::TermRule;
use crate::progress::{Progress, Silent};
use crate::scene::{limits, Media};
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

/// The lens from the `glare image` options: a half-aperture angle, an aperture diameter with
/// the drop–lens distance, or a focal length and f-number with the distance (default 3.6°).
pub fn lens_from_options(
    half_aperture_deg: Option<f64>,
    aperture_mm: Option<f64>,
    focal_length_mm: Option<f64>,
    f_number: Option<f64>,
    distance_mm: Option<f64>,
) -> Result<Lens> {
    // a missing distance/f-number is NaN, which Lens refuses naming the field
    let distance_mm = distance_mm.unwrap_or(f64::NAN);
    match (half_aperture_deg, aperture_mm, focal_length_mm) {
        (Some(h), None, None) => Ok(Lens::HalfAngleDeg(h)),
        (None, Some(diameter_mm), None) => Ok(Lens::Aperture {
            diameter_mm,
            distance_mm,
        }),
        (None, None, Some(focal_length_mm)) => Ok(Lens::FocalRatio {
            focal_length_mm,
            f_number: f_number.unwrap_or(f64::NAN),
            distance_mm,
        }),
        (None, None, None) => Ok(Lens::HalfAngleDeg(3.6)),
        _ => Err(GlareError::invalid(
            "lens",
            "several lens options",
            "one of --half-aperture-deg, --aperture-mm with --distance-mm, or --focal-length-mm \
             with --f-number and --distance-mm",
        )),
    }
}

/// Debye orders from `0,2,3`, ranges `0:7`, or `all` (= [`DEFAULT_ORDERS`]); sorted, repeats
/// dropped (the syntax of `glare debye --orders`, [`crate::scene::text::order_list`]).
pub fn parse_orders(text: &str) -> Result<Vec<usize>> {
    if text.trim() == "all" {
        return Ok(DEFAULT_ORDERS.to_vec());
    }
    let orders = crate::scene::text::order_list("orders", text)?;
    check_orders(&orders)?;
    Ok(orders)
}

/// The w grid from `start:stop:step`.
pub fn parse_w_range(text: &str) -> Result<Vec<f64>> {
    let nums: Option<Vec<f64>> = text.split(':').map(|p| p.trim().parse().ok()).collect();
    match nums.as_deref() {
        Some([a, b, c]) => crate::glare::w_grid(*a, *b, *c),
        _ => Err(GlareError::invalid(
            "w-range",
            text,
            "start:stop:step, e.g. -1.2:1.2:0.0024",
        )),
    }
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
    compute_image_tracked(request, &Silent)
}

/// [`compute_image`] reporting its amplitude evaluations (every image, order and wavelength)
/// to `progress`.
pub fn compute_image_tracked(
    request: &ImageRequest,
    progress: &dyn Progress,
) -> Result<ImageResult> {
    let half_deg = request.lens.half_angle_deg()?;
    let mut setup = ImageSetup::new(1.0, request.theta_deg, request.lens);
    setup.w = request.w.clone();
    setup.tolerance = request.tolerance;
    if let Some(orders) = &request.orders {
        check_orders(orders)?;
    }
    let mut result = match &request.spectrum {
        None => monochromatic(request, setup, progress)?,
        Some(spectrum) => spectral(request, setup, spectrum, progress)?,
    };
    result.half_aperture_deg = half_deg;
    result.peaks = peaks_of(&request.w, &result, &request.peaks)?;
    Ok(result)
}

/// The orders imaged one by one: the limits every study shares ([`limits::image_orders`]).
fn check_orders(orders: &[usize]) -> Result<()> {
    limits::image_orders("orders", orders, false)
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

fn monochromatic(
    request: &ImageRequest,
    mut setup: ImageSetup,
    progress: &dyn Progress,
) -> Result<ImageResult> {
    let (x, m, sphere_model) = resolve_sphere(&request.sphere)?;
    let source = MieAmplitudes::new(x, m, TermRule::default())?;
    setup.x = x;
    let img = glare_image_tracked(&setup, &source, progress)?;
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
            let order_image = glare_image_tracked(&order_setup, &debye.view(k)?, progress)?;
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
    progress: &dyn Progress,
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
    let (order_list, coherence_length_m) = spectral_orders(request, spectrum, diameter_mm)?;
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
        let mie = MieAmplitudes::new(x, m, TermRule::default())?;
        let total = glare_image_tracked(&s, &mie, progress)?;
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
        let image = spectral_image_tracked(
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
            progress,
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

/// The orders summed separately over a spectrum (None: the full Mie image per λ) and the LED's
/// coherence length λ²/Δλ in metres that decides the default.
fn spectral_orders(
    request: &ImageRequest,
    spectrum: &SpectrumRequest,
    diameter_mm: f64,
) -> Result<(Option<Vec<usize>>, f64)> {
    let (peak_nm, fwhm_nm) = spectrum.spd.peak_and_fwhm();
    let coherence_length_m = (peak_nm * 1e-9).powi(2) / (fwhm_nm.max(1e-3) * 1e-9);
    let large_drop = diameter_mm * 1e-3 > 10.0 * coherence_length_m;
    let list = match (&request.orders, spectrum.coherent) {
        (Some(_), true) => return Err(GlareError::invalid(
            "coherent-spectrum",
            "with --orders",
            "either --orders (incoherent sum of orders) or --coherent-spectrum (full Mie per λ)",
        )),
        (Some(list), false) => Some(list.clone()),
        (None, false) if large_drop => Some(DEFAULT_ORDERS.to_vec()),
        (None, _) => None,
    };
    Ok((list, coherence_length_m))
}

/// Wavelengths per spectral part the estimate assumes for an incoherent sum of orders (what a
/// 1e-2 spectral tolerance takes, see [`crate::glare::spectral_image`]).
pub const ESTIMATE_WAVELENGTHS_PER_PART: usize = 9;

/// What [`compute_image`] is expected to cost (the plan's cost model,
/// [`super::plan::image_seconds`], on the amplitude kernel's threads).
#[derive(Debug, Clone, Serialize)]
pub struct ImageEstimate {
    /// x of the (nominal) sphere.
    pub x: f64,
    pub terms: usize,
    /// Angles of the adaptive quadrature's first rule, per image.
    pub quadrature_points: usize,
    /// Images computed: 1 + orders, or parts × wavelengths (+ 1 reference) over a spectrum.
    pub images: usize,
    pub estimated_s: f64,
    /// What the number assumes.
    pub basis: String,
}

impl ImageEstimate {
    /// The estimate as every command's budget check takes it, with the cheaper choices.
    pub fn cost(&self) -> crate::progress::CostEstimate {
        crate::progress::CostEstimate {
            estimated_s: self.estimated_s,
            basis: format!(
                "{} images of {} angles × {} terms",
                self.images, self.quadrature_points, self.terms
            ),
            cheaper: vec![
                "a smaller aperture (cost ∝ half-aperture × x), fewer --orders, a looser \
                 --tolerance, fewer --max-wavelengths, or GO (glare orders --model go)"
                    .into(),
            ],
        }
    }

    /// Refuses an estimate above `max_seconds`, naming the cheaper choices.
    pub fn check_budget(&self, max_seconds: f64) -> Result<()> {
        self.cost().check_budget(max_seconds)
    }
}

/// The cost of `request` before computing it (for the estimate a long run prints first).
pub fn estimate(request: &ImageRequest) -> Result<ImageEstimate> {
    let threads = rayon::current_num_threads().max(1) as f64;
    let x = match (&request.sphere, &request.spectrum) {
        (
            ImageSphere::Drop {
                diameter_mm,
                wavelength_nm,
                medium,
                surrounding,
                temperature_c,
            },
            Some(spectrum),
        ) => {
            let lambda = wavelength_nm.unwrap_or(spectrum.spd.peak_and_fwhm().0);
            let rel = Media::resolve(medium, surrounding, &[*temperature_c])?
                .relative_index(*temperature_c, lambda)?;
            crate::units::size_parameter(*diameter_mm, lambda, rel.n_surrounding.re)?
        }
        (sphere, _) => resolve_sphere(sphere)?.0,
    };
    let mut setup = ImageSetup::new(x, request.theta_deg, request.lens);
    setup.w = request.w.clone();
    setup.tolerance = request.tolerance;
    let (_, points, _) = crate::glare::initial_quadrature(&setup)?;
    let coefficients = |debye: bool| {
        COSTS.seconds(Model::Mie, x, 0)
            + if debye {
                COSTS.seconds(Model::DebyeOrder, x, 0)
            } else {
                0.0
            }
    };
    let (images, seconds, basis) = match &request.spectrum {
        None => {
            let orders = request.orders.as_ref().map_or(0, Vec::len);
            let (mie_s, debye_s) = super::plan::image_seconds(x, points, orders);
            (
                1 + orders,
                coefficients(orders > 0) + (mie_s + debye_s) / threads,
                "one Mie image and one per Debye order at the first quadrature rule".to_string(),
            )
        }
        Some(spectrum) => {
            let diameter_mm = match &request.sphere {
                ImageSphere::Drop { diameter_mm, .. } => *diameter_mm,
                ImageSphere::Given { .. } => 0.0,
            };
            match spectral_orders(request, spectrum, diameter_mm)?.0 {
                Some(list) => {
                    let parts = list.len() + 1;
                    let n = parts * ESTIMATE_WAVELENGTHS_PER_PART;
                    let (mie_s, _) = super::plan::image_seconds(x, points, 0);
                    let (_, part_s) = super::plan::image_seconds(x, points, 1);
                    (
                        n + 1,
                        coefficients(false) + mie_s / threads
                            + n as f64 * (coefficients(true) + part_s / threads),
                        format!(
                            "{parts} parts × {ESTIMATE_WAVELENGTHS_PER_PART} wavelengths + one                              reference Mie image"
                        ),
                    )
                }
                None => {
                    let n = spectrum.max_wavelengths;
                    let (mie_s, _) = super::plan::image_seconds(x, points, 0);
                    (
                        n,
                        n as f64 * (coefficients(false) + mie_s / threads),
                        format!("at most {n} wavelengths (--max-wavelengths) of the Mie image"),
                    )
                }
            }
        }
    };
    Ok(ImageEstimate {
        x,
        terms: crate::mie::wiscombe_terms(x),
        quadrature_points: points,
        images,
        estimated_s: seconds,
        basis: format!("{basis}; hierarchy::COSTS on {threads} threads"),
    })
}

/// [`estimate`] of the image of the light at `light` (taken at its scattering angle Θ, where
/// [`compute_light_image`] computes it).
pub fn estimate_light(
    light: &crate::geometry::LightPosition,
    request: &ImageRequest,
) -> Result<ImageEstimate> {
    estimate(&ImageRequest {
        theta_deg: light.scattering_angle_deg(),
        ..request.clone()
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
    compute_light_image_tracked(light, request, &Silent)
}

/// [`compute_light_image`] reporting its work to `progress` (see [`compute_image_tracked`]).
pub fn compute_light_image_tracked(
    light: &crate::geometry::LightPosition,
    request: &ImageRequest,
    progress: &dyn Progress,
) -> Result<(ImageResult, LightImagePlacement)> {
    let plane = crate::rig::scattering_plane(light)?;
    let scattering_angle_deg = light.scattering_angle_deg();
    let request = ImageRequest {
        theta_deg: scattering_angle_deg,
        ..request.clone()
    };
    let result = compute_image_tracked(&request, progress)?;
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
