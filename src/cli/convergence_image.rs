//! `glare convergence image`: error of the glare-point image (paper Eq. 4) against a converged
//! run, versus quadrature points, versus the number of Debye orders summed, and versus the
//! number of wavelength samples of an LED spectrum, each with its run time.
//!
//! Error = max_w |I(w) − I_ref(w)| / max_w I_ref(w), unpolarized intensity.

use super::common::{finite, print_json, write_atomic, MediumArgs, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::debye::Component;
use glare::glare::{
    glare_image, w_grid, DebyeAmplitudes, GlareImage, ImageSetup, Lens, MieAmplitudes,
};
use glare::mie::TermRule;
use glare::plot::{self, Figure, Rgb, Series};
use glare::spectrum::{SpectralCurve, SpectralWeight};
use glare::GlareError;
use num_complex::Complex64;
use serde_json::{json, Value};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct ConvergenceImageArgs {
    /// Scattering angle θ0 of the light, degrees.
    #[arg(long, default_value_t = 95.0)]
    pub theta: f64,
    /// Droplet diameter in mm.
    #[arg(long, default_value_t = 2.0)]
    pub diameter_mm: f64,
    /// Vacuum wavelength in nm (the LED peak for the spectral sweep).
    #[arg(long, default_value_t = 632.0)]
    pub wavelength: f64,
    #[command(flatten)]
    pub medium: MediumArgs,
    /// Lens half-aperture angle b/l in degrees.
    #[arg(long, default_value_t = 3.6)]
    pub half_aperture_deg: f64,
    /// Image coordinates w as start:stop:step.
    #[arg(long, default_value = "-1.2:1.2:0.0024", allow_hyphen_values = true)]
    pub w_range: String,
    /// Highest Debye order P of the partial sums p = 0…P compared with Mie.
    #[arg(long, default_value_t = 20)]
    pub max_order: usize,
    /// FWHM (nm) of the LED (Ohno 2005 model) centred on --wavelength for the spectral sweep.
    #[arg(long, default_value_t = 20.0)]
    pub fwhm: f64,
    /// An LED spectrum (CSV wavelength_nm,value) instead of the Ohno model.
    #[arg(long)]
    pub spectrum: Option<PathBuf>,
    /// Finest spectral rule: this many wavelength samples (2^k + 1, ≥ 5); it is the reference.
    #[arg(long, default_value_t = 257)]
    pub max_wavelengths: usize,
    /// Plot the three error curves and error against run time (.png or .svg).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// One run of a sweep.
struct Point {
    /// Quadrature points, orders P, or wavelength samples.
    n: usize,
    error: f64,
    time_s: f64,
}

/// Spectral weight below this share of ∫ w dλ is trimmed off the tails before sampling.
const SPECTRAL_TRIM: f64 = 1e-4;

fn relative_error(i: &[f64], reference: &[f64]) -> f64 {
    let max = reference.iter().fold(0.0f64, |a, v| a.max(*v));
    let diff = i
        .iter()
        .zip(reference)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    if max > 0.0 {
        diff / max
    } else {
        diff
    }
}

fn parse_w(text: &str) -> Result<Vec<f64>> {
    let nums: Option<Vec<f64>> = text.split(':').map(|p| p.trim().parse().ok()).collect();
    match nums.as_deref() {
        Some([a, b, c]) => Ok(w_grid(*a, *b, *c)?),
        _ => bail!(GlareError::invalid(
            "w-range",
            text,
            "start:stop:step, e.g. -1.2:1.2:0.0024"
        )),
    }
}

fn timed<T>(f: impl FnOnce() -> Result<T>) -> Result<(T, f64)> {
    let start = Instant::now();
    let value = f()?;
    Ok((value, start.elapsed().as_secs_f64()))
}

pub fn run(args: ConvergenceImageArgs) -> Result<()> {
    let timer = Timer::start();
    let lens = Lens::HalfAngleDeg(args.half_aperture_deg);
    lens.half_angle_rad()?;
    let w = parse_w(&args.w_range)?;
    if args.max_order > glare::study::MAX_STUDY_ORDER {
        bail!(GlareError::invalid(
            "max-order",
            args.max_order,
            format!("0..={}", glare::study::MAX_STUDY_ORDER)
        ));
    }
    let levels = match args.max_wavelengths.checked_sub(1) {
        Some(n) if n >= 4 && n.is_power_of_two() && n <= 1024 => n.trailing_zeros() as usize,
        _ => bail!(GlareError::invalid(
            "max-wavelengths",
            args.max_wavelengths,
            "2^k + 1 with 5 ≤ it ≤ 1025 (the finest rule is the reference)"
        )),
    };
    let rel = args.medium.relative_index(args.wavelength)?;
    let x = glare::units::size_parameter(args.diameter_mm, args.wavelength, rel.n_surrounding.re)?;
    let mie = MieAmplitudes::new(x, rel.m_relative, TermRule::default())?;
    let mut setup = ImageSetup::new(x, args.theta, lens);
    setup.w = w.clone();

    // 1. quadrature: fixed panel counts against a run refined to 1e-10 and then doubled
    let mut fine = setup.clone();
    fine.tolerance = 1e-10;
    let adaptive = glare_image(&fine, &mie)?;
    fine.fixed_panels = Some(2 * adaptive.panels());
    let reference = glare_image(&fine, &mie)?;
    let mut quadrature = Vec::new();
    let mut panels = (adaptive.panels() / 12).max(1);
    while 2 * panels <= 3 * adaptive.panels() {
        let mut s = setup.clone();
        s.fixed_panels = Some(panels);
        let (img, t) = timed(|| Ok(glare_image(&s, &mie)?))?;
        quadrature.push(Point {
            n: img.quadrature_points(),
            error: relative_error(img.intensity(), reference.intensity()),
            time_s: t,
        });
        panels = (panels * 4).div_ceil(3).max(panels + 1);
    }
    let (default_img, default_t) = timed(|| Ok(glare_image(&setup, &mie)?))?;

    // 2. Debye orders: images are linear in S, so the partial sum p ≤ P is Σ of per-order amplitudes
    let mut order_setup = setup.clone();
    order_setup.tolerance = 1e-8;
    order_setup.reference_intensity = Some(
        reference
            .intensity()
            .iter()
            .fold(f64::MIN_POSITIVE, |a, v| a.max(*v)),
    );
    let debye = DebyeAmplitudes::new(mie.coefficients(), Component::Order(0))?;
    let mut sum_par = vec![Complex64::new(0.0, 0.0); w.len()];
    let mut sum_perp = sum_par.clone();
    let mut orders = Vec::new();
    let mut elapsed = 0.0;
    for p in 0..=args.max_order {
        let source = debye.with_component(Component::Order(p))?;
        let (img, t): (GlareImage, f64) = timed(|| Ok(glare_image(&order_setup, &source)?))?;
        elapsed += t;
        for k in 0..w.len() {
            sum_par[k] += img.amplitude_par()[k];
            sum_perp[k] += img.amplitude_perp()[k];
        }
        let intensity: Vec<f64> = sum_par
            .iter()
            .zip(&sum_perp)
            .map(|(a, b)| 0.5 * (a.norm_sqr() + b.norm_sqr()))
            .collect();
        orders.push(Point {
            n: p,
            error: relative_error(&intensity, reference.intensity()),
            time_s: elapsed,
        });
    }

    // 3. wavelength samples: nested uniform rules on the LED weight; the finest is the reference
    let spd = match &args.spectrum {
        Some(path) => SpectralCurve::from_csv_file(path)?,
        None => SpectralCurve::led_ohno(args.wavelength, args.fwhm)?,
    };
    let (weight, dropped) = SpectralWeight::product(&[&spd])?.trimmed(SPECTRAL_TRIM)?;
    let finest = 1usize << levels;
    let (nodes, _) = weight.rule(finest)?;
    let particle = glare::medium::model_by_name(&args.medium.medium, args.medium.temperature)?;
    let surrounding =
        glare::medium::model_by_name(&args.medium.surrounding, args.medium.temperature)?;
    let mut spectral_setup = setup.clone();
    spectral_setup.tolerance = 1e-8;
    let mut per_node: Vec<(Vec<f64>, f64)> = Vec::with_capacity(nodes.len());
    for &lambda in &nodes {
        let (intensity, t) = timed(|| {
            let r = glare::medium::relative_index(particle.as_ref(), surrounding.as_ref(), lambda)?;
            let xl = glare::units::size_parameter(args.diameter_mm, lambda, r.n_surrounding.re)?;
            let source = MieAmplitudes::new(xl, r.m_relative, TermRule::default())?;
            let mut s = spectral_setup.clone();
            s.x = xl;
            Ok(glare_image(&s, &source)?.intensity().to_vec())
        })?;
        per_node.push((intensity, t));
    }
    let level_image = |intervals: usize| -> Result<(Vec<f64>, f64)> {
        let (_, weights) = weight.rule(intervals)?;
        let stride = finest / intervals;
        let norm: f64 = weights.iter().sum();
        let mut sum = vec![0.0; w.len()];
        let mut time = 0.0;
        for (j, wt) in weights.iter().enumerate() {
            let (img, t) = &per_node[j * stride];
            time += t;
            for (s, v) in sum.iter_mut().zip(img) {
                *s += wt * v / norm;
            }
        }
        Ok((sum, time))
    };
    let (spectral_reference, _) = level_image(finest)?;
    let mut spectral = Vec::new();
    for k in 1..levels {
        let intervals = 1usize << k;
        let (img, t) = level_image(intervals)?;
        spectral.push(Point {
            n: intervals + 1,
            error: relative_error(&img, &spectral_reference),
            time_s: t,
        });
    }
    let elapsed_total = timer.elapsed_s();

    let model = format!(
        "glare image (van de Hulst & Wang, paper Eq. 4), unpolarized, θ0 = {}°, b/l = {}°, {} w in {}; \
         {} mm drop, x = {x:.2}, m = {}{:+}i ({}), {} Mie terms; quadrature: Gauss–Legendre panels × {} \
         points against {} panels (2× the 1e-10 run); orders: Σ_(p≤P) Debye images against Mie; \
         spectrum: {} trimmed to all but {dropped:.1e} of its weight, nested uniform rules \
         (piecewise-quadratic product integration) against {} samples, each sample's image to 1e-8",
        args.theta,
        args.half_aperture_deg,
        w.len(),
        args.w_range,
        args.diameter_mm,
        rel.m_relative.re,
        rel.m_relative.im,
        rel.model,
        mie.coefficients().a().len(),
        reference.panel_order(),
        2 * adaptive.panels(),
        args.spectrum
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| format!("LED (Ohno 2005) {} nm, FWHM {} nm", args.wavelength, args.fwhm)),
        finest + 1
    );
    if let Some(path) = &args.plot {
        let figs = figures(&quadrature, &orders, &spectral, &args);
        let bytes = plot::render_grid(&figs, 2, (1500, 1100), plot::format_from_path(path)?)?;
        write_atomic(path, &bytes)?;
    }
    let sweep = |name: &str, points: &[Point]| -> Result<Value> {
        Ok(Value::Array(
            points
                .iter()
                .map(|p| {
                    Ok(json!({
                        name: p.n,
                        "error": finite("error", p.error)?,
                        "time_s": p.time_s,
                    }))
                })
                .collect::<Result<_>>()?,
        ))
    };
    if args.json {
        let v = json!({
            "theta_deg": args.theta,
            "x": x,
            "half_aperture_deg": args.half_aperture_deg,
            "quadrature": sweep("quadrature_points", &quadrature)?,
            "orders": sweep("max_order", &orders)?,
            "wavelengths": sweep("wavelength_samples", &spectral)?,
            "default_run": {
                "quadrature_points": default_img.quadrature_points(),
                "error": finite("error", relative_error(default_img.intensity(), reference.intensity()))?,
                "error_estimate": finite("error estimate", default_img.relative_error_estimate())?,
                "time_s": default_t,
            },
            "reference_quadrature_points": reference.quadrature_points(),
            "spectral_trimmed_fraction": dropped,
            "plot": args.plot.as_ref().map(|p| p.display().to_string()),
            "model": model,
            "elapsed_s": elapsed_total,
        });
        print_json(&v)?;
    } else {
        println!("{model}");
        println!(
            "default run (tolerance 1e-6): {} quadrature points, error {:.2e} (estimate {:.2e}), {:.3} s",
            default_img.quadrature_points(),
            relative_error(default_img.intensity(), reference.intensity()),
            default_img.relative_error_estimate(),
            default_t
        );
        for (title, label, points) in [
            ("quadrature", "points", &quadrature),
            ("Debye orders p ≤ P", "P", &orders),
            ("wavelength samples", "samples", &spectral),
        ] {
            println!("{title}:");
            println!("  {label:>8}  {:>10}  {:>9}", "error", "time [s]");
            for p in points.iter() {
                println!("  {:>8}  {:>10.3e}  {:>9.4}", p.n, p.error, p.time_s);
            }
        }
        if let Some(path) = &args.plot {
            println!("plot written to {}", path.display());
        }
    }
    Ok(())
}

fn figures(
    quadrature: &[Point],
    orders: &[Point],
    spectral: &[Point],
    args: &ConvergenceImageArgs,
) -> Vec<Figure> {
    // errors of 0 (exact to rounding) sit at 1e-17 so the log axis keeps them
    let floor = |e: f64| e.max(1e-17);
    let curve = |label: &str, pts: &[Point], color: Rgb, by_time: bool| -> Series {
        let points = pts
            .iter()
            .map(|p| {
                let x = if by_time {
                    p.time_s.max(1e-6)
                } else {
                    p.n as f64
                };
                (x, floor(p.error))
            })
            .collect();
        let mut s = Series::line(label, points, color);
        s.style = plot::SeriesStyle::Line;
        s
    };
    let blue = Rgb(31, 119, 180);
    let red = Rgb(214, 39, 40);
    let green = Rgb(44, 160, 44);
    let mut q = Figure::new(
        format!(
            "Quadrature, θ0 = {}°, {} mm, b/l = {}°",
            args.theta, args.diameter_mm, args.half_aperture_deg
        ),
        "quadrature points (angles where S is evaluated)",
        "max |I − I_ref| / max I_ref",
    );
    q.log_x = true;
    q.log_y = true;
    q.series
        .push(curve("fixed panels", quadrature, blue, false));
    let mut o = Figure::new(
        "Debye orders: Σ_(p ≤ P) against Mie",
        "highest order P",
        "max |I − I_Mie| / max I_Mie",
    );
    o.log_y = true;
    o.series.push(curve("orders 0…P", orders, red, false));
    let mut s = Figure::new(
        format!("Wavelength samples, LED at {} nm", args.wavelength),
        "wavelength samples",
        "max |I − I_ref| / max I_ref",
    );
    s.log_x = true;
    s.log_y = true;
    s.series.push(curve("uniform rule", spectral, green, false));
    let mut t = Figure::new("Error against run time", "run time [s]", "relative error");
    t.log_x = true;
    t.log_y = true;
    t.series.push(curve("quadrature", quadrature, blue, true));
    t.series
        .push(curve("orders (cumulative)", orders, red, true));
    t.series
        .push(curve("wavelengths (Σ images)", spectral, green, true));
    vec![q, o, s, t]
}
