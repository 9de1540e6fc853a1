//! `glare image`: the van de Hulst–Wang glare-point image (paper Eq. 4) of a droplet from its
//! Lorenz–Mie amplitudes, monochromatic or summed over an LED spectrum.

use super::common::SphereArgs;
use super::common::{finite, print_json, write_atomic, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::debye::Component;
use glare::glare::{
    attribute_peaks, glare_image, spectral_image, w_grid, AmplitudeSource, DebyeAmplitudes,
    DebyeComponents, ImageSetup, Lens, MieAmplitudes, OrderPeak, PeakCriteria,
};
use glare::mie::TermRule;
use glare::plot::{self, Figure, Rgb, Series, VLine};
use glare::spectrum::{SpectralCurve, SpectralWeight};
use glare::GlareError;
use serde_json::{json, Value};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ImageArgs {
    /// Scattering angle θ0 of the light in degrees (0…180; > 90 is back-scatter).
    #[arg(long)]
    pub theta: f64,
    #[command(flatten)]
    pub sphere: SphereArgs,
    /// Half-aperture angle b/l of the lens in degrees, in (0, 90). Default 3.6 when no other
    /// lens option is given.
    #[arg(long, conflicts_with_all = ["aperture_mm", "focal_length_mm"])]
    pub half_aperture_deg: Option<f64>,
    /// Lens aperture (entrance pupil) diameter in mm (with --distance-mm).
    #[arg(long, requires = "distance_mm", conflicts_with = "focal_length_mm")]
    pub aperture_mm: Option<f64>,
    /// Lens focal length in mm (with --f-number and --distance-mm).
    #[arg(long, requires_all = ["f_number", "distance_mm"])]
    pub focal_length_mm: Option<f64>,
    /// Lens f-number N (aperture diameter = focal length / N).
    #[arg(long, requires = "focal_length_mm")]
    pub f_number: Option<f64>,
    /// Droplet–lens distance in mm.
    #[arg(long)]
    pub distance_mm: Option<f64>,
    /// Image coordinates w as start:stop:step.
    #[arg(long, default_value = "-1.2:1.2:0.0024", allow_hyphen_values = true)]
    pub w_range: String,
    /// Quadrature tolerance: intensity error relative to the image's peak.
    #[arg(long, default_value_t = 1e-6)]
    pub tolerance: f64,
    /// LED spectral power distribution (CSV wavelength_nm,value): the image is summed
    /// incoherently over wavelength with n(λ) and x(λ) at each sample (needs --diameter-mm).
    #[arg(long, conflicts_with = "x")]
    pub spectrum: Option<PathBuf>,
    /// With --spectrum: sum the full Mie image coherently at every wavelength instead of
    /// summing the Debye orders incoherently (the default; see --orders). Needs thousands of
    /// wavelengths at x ~ 1e4 to resolve the fringes between orders.
    #[arg(long, requires = "spectrum")]
    pub coherent_spectrum: bool,
    /// Camera channel sensitivity (CSV) multiplying the spectrum (default: flat).
    #[arg(long, requires = "spectrum")]
    pub sensitivity: Option<PathBuf>,
    /// Tolerance of the spectral sum relative to its peak (chooses the number of wavelengths).
    /// At x ~ 1e4 fringes between glare orders have a period ~0.05 nm in λ: the LED band
    /// averages them out, but resolving the average takes thousands of wavelengths.
    #[arg(long, default_value_t = 1e-2)]
    pub spectral_tolerance: f64,
    /// At most this many wavelength samples (2^k + 1 are used).
    #[arg(long, default_value_t = 257)]
    pub max_wavelengths: usize,
    /// Debye orders to image separately, e.g. `0,2,3` or `all` (= 0…7): per-order images and
    /// the order that dominates each peak. With --spectrum the orders (and the rest) are summed
    /// over λ separately and added incoherently.
    #[arg(long)]
    pub orders: Option<String>,
    /// Ignore image maxima below this fraction of the largest.
    #[arg(long, default_value_t = 1e-3)]
    pub peak_floor: f64,
    /// Report only the highest maximum within this distance in w (merges the aperture's
    /// sidelobes, spaced π/(x·b/l), and the ripple of a spot into one peak; 0 = every local
    /// maximum).
    #[arg(long, default_value_t = 0.05)]
    pub peak_separation: f64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Plot log intensity against w (paper Fig. 10 style), .png or .svg.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

fn lens_from_args(args: &ImageArgs) -> Result<Lens> {
    Ok(match (args.half_aperture_deg, args.aperture_mm, args.focal_length_mm) {
        (Some(h), None, None) => Lens::HalfAngleDeg(h),
        (None, Some(d), None) => Lens::Aperture {
            diameter_mm: d,
            distance_mm: args.distance_mm.unwrap_or(f64::NAN),
        },
        (None, None, Some(f)) => Lens::FocalRatio {
            focal_length_mm: f,
            f_number: args.f_number.unwrap_or(f64::NAN),
            distance_mm: args.distance_mm.unwrap_or(f64::NAN),
        },
        (None, None, None) => Lens::HalfAngleDeg(3.6),
        _ => bail!(GlareError::invalid(
            "lens",
            "several lens options",
            "one of --half-aperture-deg, --aperture-mm with --distance-mm, or --focal-length-mm with --f-number and --distance-mm",
        )),
    })
}

fn parse_orders(text: &str) -> Result<Vec<usize>> {
    if text.trim() == "all" {
        return Ok((0..=7).collect());
    }
    let mut orders = Vec::new();
    for part in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let p: usize = part.parse().map_err(|_| {
            GlareError::invalid("orders", text, "a list of orders p ≥ 0 like 0,2,3, or all")
        })?;
        if p > glare::debye::MAX_ORDER {
            bail!(GlareError::invalid(
                "orders",
                p,
                format!("0 ≤ p ≤ {}", glare::debye::MAX_ORDER)
            ));
        }
        if !orders.contains(&p) {
            orders.push(p);
        }
    }
    if orders.is_empty() {
        bail!(GlareError::invalid(
            "orders",
            text,
            "at least one order, e.g. 0,2,3, or all"
        ));
    }
    Ok(orders)
}

fn parse_w_range(text: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let nums: Option<Vec<f64>> = parts.iter().map(|p| p.parse().ok()).collect();
    match nums.as_deref() {
        Some([a, b, c]) => Ok(w_grid(*a, *b, *c)?),
        _ => bail!(GlareError::invalid(
            "w-range",
            text,
            "start:stop:step, e.g. -1.2:1.2:0.0024"
        )),
    }
}

/// What the command computed, monochromatic or spectral, in one shape.
struct Outcome {
    x: f64,
    intensity: Vec<f64>,
    intensity_par: Vec<f64>,
    intensity_perp: Vec<f64>,
    quadrature_points: usize,
    amplitude_evaluations: usize,
    error_estimate: f64,
    relative_error_estimate: f64,
    window_deg: (f64, f64),
    model: String,
    spectral: Option<Value>,
    /// (p, unpolarized image of order p alone)
    orders: Vec<(usize, Vec<f64>)>,
}

fn json_array(field: &str, v: &[f64]) -> Result<Value> {
    Ok(Value::Array(
        v.iter().map(|&x| finite(field, x)).collect::<Result<_>>()?,
    ))
}

pub fn run(args: ImageArgs) -> Result<()> {
    let timer = Timer::start();
    let lens = lens_from_args(&args)?;
    let half_deg = lens.half_angle_deg()?;
    let w = parse_w_range(&args.w_range)?;
    let mut setup = ImageSetup::new(1.0, args.theta, lens);
    setup.w = w.clone();
    setup.tolerance = args.tolerance;
    let outcome = match &args.spectrum {
        None => monochromatic(&args, setup)?,
        Some(path) => spectral(&args, setup, path)?,
    };
    let criteria = PeakCriteria {
        relative_floor: args.peak_floor,
        min_separation: args.peak_separation,
    };
    let peaks = peaks_of(&w, &outcome, &criteria)?;
    let elapsed = timer.elapsed_s();
    if let Some(path) = &args.plot {
        let bytes = plot::render(
            &figure(&args, half_deg, &w, &outcome, &peaks),
            plot::format_from_path(path)?,
        )?;
        write_atomic(path, &bytes)?;
    }
    if args.json {
        let peaks_json: Vec<Value> = peaks
            .iter()
            .map(|p| {
                let mut v = json!({
                    "w": finite("peak w", p.w)?,
                    "intensity": finite("peak intensity", p.intensity)?,
                });
                if !outcome.orders.is_empty() {
                    // null: none of the imaged orders explains this peak
                    v["p"] = json!(p.p);
                }
                Ok(v)
            })
            .collect::<Result<_>>()?;
        let mut out = json!({
            "theta_deg": finite("theta", args.theta)?,
            "x": finite("x", outcome.x)?,
            "half_aperture_deg": finite("half aperture", half_deg)?,
            "window_deg": [finite("window", outcome.window_deg.0)?, finite("window", outcome.window_deg.1)?],
            "w": json_array("w", &w)?,
            "intensity": json_array("intensity", &outcome.intensity)?,
            "intensity_par": json_array("intensity_par", &outcome.intensity_par)?,
            "intensity_perp": json_array("intensity_perp", &outcome.intensity_perp)?,
            "peaks": peaks_json,
            "quadrature_points": outcome.quadrature_points,
            "amplitude_evaluations": outcome.amplitude_evaluations,
            "error_estimate": finite("error_estimate", outcome.error_estimate)?,
            "relative_error_estimate": finite("relative_error_estimate", outcome.relative_error_estimate)?,
            "model": outcome.model,
            "elapsed_s": elapsed,
        });
        if let Some(s) = outcome.spectral {
            out["spectral"] = s;
        }
        if !outcome.orders.is_empty() {
            let mut map = serde_json::Map::new();
            for (p, v) in &outcome.orders {
                map.insert(p.to_string(), json_array("order image", v)?);
            }
            out["orders"] = Value::Object(map);
        }
        print_json(&out)?;
    } else {
        println!("glare image at θ0 = {}°: {}", args.theta, outcome.model);
        println!(
            "  x = {:.6}, half-aperture {:.4}°, window {:.4}…{:.4}°, {} w points",
            outcome.x,
            half_deg,
            outcome.window_deg.0,
            outcome.window_deg.1,
            w.len()
        );
        println!(
            "  {} quadrature points ({} amplitude evaluations), error estimate {:.2e} ({:.2e} of the peak), {:.3} s",
            outcome.quadrature_points, outcome.amplitude_evaluations, outcome.error_estimate, outcome.relative_error_estimate, elapsed
        );
        println!(
            "  peaks (≥ {:.0e} of the largest, one per {} in w):",
            args.peak_floor, args.peak_separation
        );
        println!(
            "  {:>10}  {:>14}  {:>12}  {:>5}",
            "w", "intensity", "relative", "p"
        );
        let max = outcome.intensity.iter().fold(0.0f64, |m, v| m.max(*v));
        for p in &peaks {
            let order = match p.p {
                Some(p) => p.to_string(),
                None if outcome.orders.is_empty() => "-".into(),
                None => "other".into(),
            };
            println!(
                "  {:>10.5}  {:>14.6e}  {:>12.4e}  {:>5}",
                p.w,
                p.intensity,
                p.intensity / max,
                order
            );
        }
        println!("  (--json for the full image, --plot FILE.png for a figure)");
    }
    Ok(())
}

/// Peaks of the total image; with per-order images, each with the order largest there.
fn peaks_of(w: &[f64], out: &Outcome, criteria: &PeakCriteria) -> Result<Vec<OrderPeak>> {
    if out.orders.is_empty() {
        let peaks = glare::glare::find_peaks(w, &out.intensity, criteria)?;
        return Ok(peaks
            .into_iter()
            .map(|p| OrderPeak {
                w: p.w,
                intensity: p.intensity,
                p: None,
            })
            .collect());
    }
    let labelled: Vec<(usize, &[f64])> =
        out.orders.iter().map(|(p, v)| (*p, v.as_slice())).collect();
    Ok(attribute_peaks(w, &out.intensity, &labelled, criteria)?)
}

fn monochromatic(args: &ImageArgs, mut setup: ImageSetup) -> Result<Outcome> {
    let sphere = args.sphere.resolve()?;
    let source = MieAmplitudes::new(sphere.x, sphere.m, TermRule::default())?;
    setup.x = sphere.x;
    let img = glare_image(&setup, &source)?;
    let c = source.coefficients();
    let mut orders = Vec::new();
    if let Some(text) = &args.orders {
        let list = parse_orders(text)?;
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
            orders.push((p, order_image.intensity().to_vec()));
        }
    }
    Ok(Outcome {
        x: sphere.x,
        model: format!(
            "Lorenz–Mie (Bohren & Huffman, kernel exp(+ixw(θ−θ0))), m = {}{:+}i, {}; {} Mie terms; \
             quadrature {} Gauss–Legendre panels × {} points, tolerance {:e} of the peak",
            sphere.m.re, sphere.m.im, sphere.model, c.a().len(), img.panels(), img.panel_order(), setup.tolerance
        ),
        intensity: img.intensity().to_vec(),
        intensity_par: img.intensity_par().to_vec(),
        intensity_perp: img.intensity_perp().to_vec(),
        quadrature_points: img.quadrature_points(),
        amplitude_evaluations: img.amplitude_evaluations(),
        error_estimate: img.error_estimate(),
        relative_error_estimate: img.relative_error_estimate(),
        window_deg: img.window_deg(),
        spectral: None,
        orders,
    })
}

fn spectral(args: &ImageArgs, setup: ImageSetup, path: &std::path::Path) -> Result<Outcome> {
    let Some(diameter_mm) = args.sphere.diameter_mm else {
        bail!(GlareError::invalid(
            "diameter-mm",
            "missing",
            "a droplet diameter with --spectrum"
        ));
    };
    let spd = SpectralCurve::from_csv_file(path)?;
    let sensitivity = match &args.sensitivity {
        Some(p) => Some(SpectralCurve::from_csv_file(p)?),
        None => None,
    };
    let mut curves = vec![&spd];
    if let Some(s) = &sensitivity {
        curves.push(s);
    }
    let weight = SpectralWeight::product(&curves)?;
    let particle =
        glare::medium::model_by_name(&args.sphere.medium.medium, args.sphere.medium.temperature)?;
    let surrounding = glare::medium::model_by_name(
        &args.sphere.medium.surrounding,
        args.sphere.medium.temperature,
    )?;
    let index_at = |lambda: f64| -> glare::Result<(f64, num_complex::Complex64, String)> {
        let rel = glare::medium::relative_index(particle.as_ref(), surrounding.as_ref(), lambda)?;
        let x = glare::units::size_parameter(diameter_mm, lambda, rel.n_surrounding.re)?;
        Ok((x, rel.m_relative, rel.model))
    };
    let (lo, hi) = weight.range_nm();
    let (_, _, index_model) = index_at(0.5 * (lo + hi))?;
    // Without --orders: the Mie image summed over λ. With --orders: each order (and the rest
    // beyond them) summed over λ on its own and the results added — the LED's coherence length
    // λ²/Δλ (~20 µm) is far below the path differences between orders (~ the drop size), so
    // the fringes between orders average out and need not be sampled.
    // Default over a spectrum: when the drop is much larger than the LED's coherence length
    // λ²/Δλ, the orders (whose optical paths differ by ~ the drop size) do not interfere once
    // averaged over the band: orders 0…7 and the rest are summed over λ incoherently. A small
    // drop (or --coherent-spectrum) gets the full Mie image at every wavelength.
    let (peak_nm, fwhm_nm) = spd.peak_and_fwhm();
    let coherence_length_m = (peak_nm * 1e-9).powi(2) / (fwhm_nm.max(1e-3) * 1e-9);
    let large_drop = diameter_mm * 1e-3 > 10.0 * coherence_length_m;
    let orders_text: Option<String> = match (&args.orders, args.coherent_spectrum) {
        (Some(_), true) => bail!(GlareError::invalid(
            "coherent-spectrum",
            "with --orders",
            "either --orders (incoherent sum of orders) or --coherent-spectrum (full Mie per λ)"
        )),
        (Some(t), false) => Some(t.clone()),
        (None, false) if large_drop => Some("all".to_string()),
        (None, _) => None,
    };
    let parts: Vec<Option<Component>> = match &orders_text {
        None => vec![None],
        Some(text) => {
            let list = parse_orders(text)?;
            let mut parts: Vec<Option<Component>> =
                list.iter().map(|&p| Some(Component::Order(p))).collect();
            parts.push(Some(Component::AllExcept(list)));
            parts
        }
    };
    let mut part_setup = setup.clone();
    if orders_text.is_some() {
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
            args.spectral_tolerance,
            args.max_wavelengths,
            |lambda| {
                let (x, m, _) = index_at(lambda)?;
                let source: Box<dyn AmplitudeSource> = match part {
                    None => Box::new(MieAmplitudes::new(x, m, TermRule::default())?),
                    Some(c) => {
                        let coef = glare::mie::coefficients(x, m, TermRule::default())?;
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
            orders.push((*p, image.intensity.clone()));
        }
        last = Some(image);
    }
    let Some(image) = last else {
        bail!(GlareError::invalid("orders", "none", "at least one part"));
    };
    let peak = intensity.iter().fold(0.0f64, |a, v| a.max(*v));
    // x at the weight's centroid wavelength, for the headline
    let centroid: f64 = image
        .wavelengths_nm
        .iter()
        .zip(&image.weights)
        .map(|(l, w)| l * w)
        .sum();
    // x at the nominal --wavelength if given, else at the weight's centroid wavelength
    let (x, _, _) = index_at(args.sphere.wavelength.unwrap_or(centroid))?;
    let spectral = json!({
        "wavelengths_nm": json_array("wavelengths", &image.wavelengths_nm)?,
        "weights": json_array("weights", &image.weights)?,
        "x_samples": json_array("x samples", &image.x)?,
        "centroid_nm": finite("centroid", centroid)?,
        "spectral_error_estimate": finite("spectral error", spectral_error)?,
        "converged": converged,
        "incoherent_orders": orders_text.is_some(),
        "nominal_wavelength_nm": args.sphere.wavelength,
        "coherence_length_um": finite("coherence length", coherence_length_m * 1e6)?,
    });
    let how = if let Some(text) = &orders_text {
        format!(
            "Debye orders {text} and the rest, each summed over λ and added incoherently (LED \
             coherence length ≪ path differences between orders)"
        )
    } else {
        "Lorenz–Mie".to_string()
    };
    Ok(Outcome {
        x,
        model: format!(
            "{how}, summed over {} wavelengths of {}{} (weight-averaged intensity), {} mm drop, {}; \
             spectral tolerance {:e}, quadrature tolerance {:e} of the peak{}",
            image.wavelengths_nm.len(),
            path.display(),
            args.sensitivity.as_ref().map(|p| format!(" × {}", p.display())).unwrap_or_default(),
            diameter_mm,
            index_model,
            args.spectral_tolerance,
            setup.tolerance,
            if converged { "" } else { "; SPECTRAL TOLERANCE NOT REACHED (raise --max-wavelengths)" }
        ),
        intensity,
        intensity_par,
        intensity_perp,
        // per wavelength (the largest rule used)
        quadrature_points: points_max,
        amplitude_evaluations: evaluations,
        error_estimate: error,
        relative_error_estimate: if peak > 0.0 { error / peak } else { 0.0 },
        window_deg: {
            let t0 = args.theta;
            ((t0 - setup.lens.half_angle_deg()?).max(0.0), (t0 + setup.lens.half_angle_deg()?).min(180.0))
        },
        spectral: Some(spectral),
        orders,
    })
}

fn figure(
    args: &ImageArgs,
    half_deg: f64,
    w: &[f64],
    out: &Outcome,
    peaks: &[OrderPeak],
) -> Figure {
    let max = out.intensity.iter().fold(0.0f64, |m, v| m.max(*v));
    // the log axis spans 7 decades below the peak; deeper minima (aperture zeros) sit on it
    let floor = max * 1e-7;
    // 1 px polylines (the plot module draws dense series without mitred joins, so the
    // V-shaped aperture zeros do not overshoot on the log axis)
    let dots = |label: String, v: &[f64], color: Rgb| {
        let points: Vec<(f64, f64)> = w.iter().zip(v).map(|(&a, &b)| (a, b.max(floor))).collect();
        Series::line(label, points, color)
    };
    let mut fig = Figure::new(
        format!(
            "Glare-point image, θ0 = {}°, x = {:.0}, b/l = {:.2}°",
            args.theta, out.x, half_deg
        ),
        "w",
        "intensity |A|²",
    );
    fig.log_y = true;
    fig.y_range = Some((floor, max * 3.0));
    if out.orders.is_empty() {
        fig.series
            .push(dots("∥ (S2)".into(), &out.intensity_par, Rgb(31, 119, 180)));
        fig.series.push(dots(
            "⊥ (S1)".into(),
            &out.intensity_perp,
            Rgb(255, 127, 14),
        ));
    } else {
        for (k, (p, v)) in out.orders.iter().enumerate() {
            if v.iter().any(|&x| x > floor) {
                fig.series
                    .push(dots(format!("p = {p}"), v, plot::palette(k + 1)));
            }
        }
    }
    let total = if out.spectral.is_some() {
        "unpolarized, spectral sum"
    } else {
        "unpolarized (Mie)"
    };
    fig.series
        .push(dots(total.into(), &out.intensity, Rgb(0, 0, 0)));
    if !peaks.is_empty() {
        let mut marks = Series::points(
            "peaks",
            peaks
                .iter()
                .map(|p| (p.w, p.intensity.max(floor)))
                .collect(),
            Rgb(227, 0, 140),
        );
        marks.point_radii = Some(vec![4.0; peaks.len()]);
        fig.series.push(marks);
    }
    fig.vlines.push(VLine {
        x: glare::units::w_reflection(args.theta.to_radians()),
        label: "p = 0 (GO)".into(),
        color: Rgb(127, 127, 127),
    });
    fig
}
