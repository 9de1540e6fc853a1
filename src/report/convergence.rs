//! `glare convergence` output: JSON, tables and the error plots of the convergence studies.

use super::require_finite;
use crate::error::Result;
use crate::plot::{self, Figure, Rgb, Series, VLine};
use crate::study::convergence::{ConvergencePoint, ImageConvergence, MieConvergence};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// The JSON of `glare convergence mie --json`.
pub fn mie_json(c: &MieConvergence, sphere_model: &str, elapsed_s: f64) -> Result<Value> {
    require_finite(c, "convergence")?;
    let mut v =
        serde_json::to_value(c).map_err(|e| crate::GlareError::serialize("convergence", e))?;
    v["model"] = json!({
        "sphere": sphere_model,
        "error": "error_s1/s2: max over angles |S - S_ref| / max over angles |S_ref|; error_pointwise: max over angles of |S - S_ref| / |S_ref|; S_ref with reference_terms terms",
        "time": "coefficients + amplitudes at the given angles, best of 3 runs",
    });
    v["elapsed_s"] = json!(elapsed_s);
    Ok(v)
}

/// The table of `glare convergence mie`.
pub fn mie_table(c: &MieConvergence, sphere_model: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "Mie convergence: {sphere_model}");
    let _ = writeln!(
        out,
        "  x = {}, m = {}{:+}i, {} angles; reference {} terms; Wiscombe N = {}; default N = {}",
        c.x, c.m[0], c.m[1], c.angles, c.reference_terms, c.wiscombe_terms, c.default_terms
    );
    let _ = writeln!(
        out,
        "  errors: max |ΔS| / max |S| for S1, S2; pointwise max |ΔS|/|S| over angles"
    );
    let _ = writeln!(
        out,
        "  {:>8}  {:>12}  {:>12}  {:>12}  {:>10}",
        "terms", "err S1", "err S2", "pointwise", "time [s]"
    );
    for p in &c.points {
        let mark = if p.terms == c.wiscombe_terms {
            "  ← Wiscombe"
        } else if p.terms == c.default_terms {
            "  ← default"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "  {:>8}  {:>12.3e}  {:>12.3e}  {:>12.3e}  {:>10.5}{mark}",
            p.terms, p.error_s1, p.error_s2, p.error_pointwise, p.time_s
        );
    }
    out
}

/// Error against N − x (from x − 4x^{1/3} on, where the series converges) and against run time.
pub fn mie_figures(c: &MieConvergence) -> Vec<Figure> {
    // Exact zeros (error below double resolution) are drawn at 1e-18.
    let floor = |v: f64| v.max(1e-18);
    let x = c.x;
    let title = format!("Mie convergence, x = {x}, m = {}{:+}i", c.m[0], c.m[1]);
    let shown: Vec<_> = c
        .points
        .iter()
        .filter(|p| p.terms as f64 >= x - 4.0 * x.cbrt())
        .collect();
    let mut by_terms = Figure::new(
        &title,
        format!("number of terms N − x (x = {x})"),
        "max |ΔS| / max |S|",
    );
    by_terms.log_y = true;
    let series = |label: &str, f: &dyn Fn(&crate::study::convergence::MiePoint) -> f64, i| {
        Series::points(
            label,
            shown
                .iter()
                .map(|p| (p.terms as f64 - x, floor(f(p))))
                .collect(),
            plot::palette(i),
        )
    };
    by_terms.series.push(series("S1", &|p| p.error_s1, 0));
    by_terms.series.push(series("S2", &|p| p.error_s2, 1));
    by_terms
        .series
        .push(series("pointwise (worst angle)", &|p| p.error_pointwise, 4));
    by_terms.vlines.push(VLine {
        x: c.wiscombe_terms as f64 - x,
        label: format!("Wiscombe N = {}", c.wiscombe_terms),
        color: plot::palette(3),
    });
    by_terms.vlines.push(VLine {
        x: c.default_terms as f64 - x,
        label: format!("default N = {}", c.default_terms),
        color: plot::palette(2),
    });
    let mut by_time = Figure::new(&title, "run time [s]", "max |ΔS| / max |S|");
    by_time.log_y = true;
    by_time.log_x = true;
    for (label, i, f) in [
        (
            "S1",
            0,
            (|p: &crate::study::convergence::MiePoint| p.error_s1) as fn(&_) -> f64,
        ),
        ("S2", 1, |p: &crate::study::convergence::MiePoint| {
            p.error_s2
        }),
    ] {
        by_time.series.push(Series::points(
            label,
            c.points.iter().map(|p| (p.time_s, floor(f(p)))).collect(),
            plot::palette(i),
        ));
    }
    vec![by_terms, by_time]
}

/// The model line of an image study.
pub fn image_model(
    c: &ImageConvergence,
    w_points: usize,
    w_range: &str,
    diameter_mm: f64,
    spectrum: &str,
) -> String {
    format!(
        "glare image (van de Hulst & Wang, paper Eq. 4), unpolarized, θ0 = {}°, b/l = {}°, {} w in {}; \
         {} mm drop, x = {:.2}, m = {}{:+}i ({}), {} Mie terms; quadrature: Gauss–Legendre panels × {} \
         points against {} panels (2× the 1e-10 run); orders: Σ_(p≤P) Debye images against Mie; \
         spectrum: {} trimmed to all but {:.1e} of its weight, nested uniform rules \
         (piecewise-quadratic product integration) against {} samples, each sample's image to 1e-8",
        c.theta_deg,
        c.half_aperture_deg,
        w_points,
        w_range,
        diameter_mm,
        c.x,
        c.m[0],
        c.m[1],
        c.index_model,
        c.mie_terms,
        c.panel_order,
        c.reference_panels,
        spectrum,
        c.spectral_trimmed_fraction,
        c.reference_wavelengths
    )
}

/// The JSON of `glare convergence image --json`: the study with its `model` line
/// ([`image_model`]), the `plot` written (or null) and `elapsed_s`.
pub fn image_json(
    c: &ImageConvergence,
    model: &str,
    plot: Option<&str>,
    elapsed_s: f64,
) -> Result<Value> {
    require_finite(c, "convergence")?;
    let sweep = |name: &str, points: &[ConvergencePoint]| -> Value {
        Value::Array(
            points
                .iter()
                .map(|p| json!({name: p.n, "error": p.error, "time_s": p.time_s}))
                .collect(),
        )
    };
    Ok(json!({
        "theta_deg": c.theta_deg,
        "x": c.x,
        "half_aperture_deg": c.half_aperture_deg,
        "quadrature": sweep("quadrature_points", &c.quadrature),
        "orders": sweep("max_order", &c.orders),
        "wavelengths": sweep("wavelength_samples", &c.wavelengths),
        "default_run": c.default_run,
        "reference_quadrature_points": c.reference_quadrature_points,
        "spectral_trimmed_fraction": c.spectral_trimmed_fraction,
        "plot": plot,
        "model": model,
        "elapsed_s": elapsed_s,
    }))
}

/// The table of `glare convergence image`.
pub fn image_table(c: &ImageConvergence, model: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{model}");
    let d = &c.default_run;
    let _ = writeln!(
        out,
        "default run (tolerance 1e-6): {} quadrature points, error {:.2e} (estimate {:.2e}), {:.3} s",
        d.quadrature_points, d.error, d.error_estimate, d.time_s
    );
    for (title, label, points) in [
        ("quadrature", "points", &c.quadrature),
        ("Debye orders p ≤ P", "P", &c.orders),
        ("wavelength samples", "samples", &c.wavelengths),
    ] {
        let _ = writeln!(out, "{title}:");
        let _ = writeln!(out, "  {label:>8}  {:>10}  {:>9}", "error", "time [s]");
        for p in points.iter() {
            let _ = writeln!(out, "  {:>8}  {:>10.3e}  {:>9.4}", p.n, p.error, p.time_s);
        }
    }
    out
}

/// Four panels: error against quadrature points, orders, wavelength samples, and run time.
pub fn image_figures(c: &ImageConvergence, diameter_mm: f64, wavelength_nm: f64) -> Vec<Figure> {
    // errors of 0 (exact to rounding) sit at 1e-17 so the log axis keeps them
    let floor = |e: f64| e.max(1e-17);
    let curve = |label: &str, pts: &[ConvergencePoint], color: Rgb, by_time: bool| -> Series {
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
        Series::line(label, points, color)
    };
    let blue = Rgb(31, 119, 180);
    let red = Rgb(214, 39, 40);
    let green = Rgb(44, 160, 44);
    let mut q = Figure::new(
        format!(
            "Quadrature, θ0 = {}°, {} mm, b/l = {}°",
            c.theta_deg, diameter_mm, c.half_aperture_deg
        ),
        "quadrature points (angles where S is evaluated)",
        "max |I − I_ref| / max I_ref",
    );
    q.log_x = true;
    q.log_y = true;
    q.series
        .push(curve("fixed panels", &c.quadrature, blue, false));
    let mut o = Figure::new(
        "Debye orders: Σ_(p ≤ P) against Mie",
        "highest order P",
        "max |I − I_Mie| / max I_Mie",
    );
    o.log_y = true;
    o.series.push(curve("orders 0…P", &c.orders, red, false));
    let mut s = Figure::new(
        format!("Wavelength samples, LED at {wavelength_nm} nm"),
        "wavelength samples",
        "max |I − I_ref| / max I_ref",
    );
    s.log_x = true;
    s.log_y = true;
    s.series
        .push(curve("uniform rule", &c.wavelengths, green, false));
    let mut t = Figure::new("Error against run time", "run time [s]", "relative error");
    t.log_x = true;
    t.log_y = true;
    t.series
        .push(curve("quadrature", &c.quadrature, blue, true));
    t.series
        .push(curve("orders (cumulative)", &c.orders, red, true));
    t.series
        .push(curve("wavelengths (Σ images)", &c.wavelengths, green, true));
    vec![q, o, s, t]
}
