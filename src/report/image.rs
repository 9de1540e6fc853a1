//! `glare image` output: JSON, table and the log-intensity figure of an [`ImageResult`].

use super::require_finite;
use crate::error::Result;
use crate::plot::{self, Figure, Rgb, Series, VLine};
use crate::study::image::{ImageResult, LightImagePlacement};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// The JSON of `glare image --json` (per-order images under `orders` keyed by p; peaks carry
/// `p` only when orders were imaged). Refuses a NaN.
pub fn image_json(r: &ImageResult) -> Result<Value> {
    require_finite(r, "image")?;
    let peaks: Vec<Value> = r
        .peaks
        .iter()
        .map(|p| {
            let mut v = json!({"w": p.w, "intensity": p.intensity});
            if !r.orders.is_empty() {
                // null: none of the imaged orders explains this peak
                v["p"] = json!(p.p);
            }
            v
        })
        .collect();
    let mut out = json!({
        "theta_deg": r.theta_deg,
        "x": r.x,
        "half_aperture_deg": r.half_aperture_deg,
        "window_deg": [r.window_deg.0, r.window_deg.1],
        "w": r.w,
        "intensity": r.intensity,
        "intensity_par": r.intensity_par,
        "intensity_perp": r.intensity_perp,
        "peaks": peaks,
        "quadrature_points": r.quadrature_points,
        "amplitude_evaluations": r.amplitude_evaluations,
        "error_estimate": r.error_estimate,
        "relative_error_estimate": r.relative_error_estimate,
        "model": r.model,
    });
    if let Some(s) = &r.spectral {
        out["spectral"] = json!(s);
    }
    if !r.orders.is_empty() {
        let mut map = serde_json::Map::new();
        for o in &r.orders {
            map.insert(o.p.to_string(), json!(o.intensity));
        }
        out["orders"] = Value::Object(map);
    }
    Ok(out)
}

/// Adds the light of the 3D rig to an image's JSON: `theta_deg` becomes the light's azimuth,
/// `scattering_angle_deg` the angle the image was computed at, with `elevation_deg`, `side`,
/// the trace `trace` and `uv` on every peak.
pub fn place_image_json(out: &mut Value, placement: &LightImagePlacement) -> Result<()> {
    require_finite(placement, "placement")?;
    out["theta_deg"] = json!(placement.theta_deg);
    out["scattering_angle_deg"] = json!(placement.scattering_angle_deg);
    out["elevation_deg"] = json!(placement.elevation_deg);
    out["side"] = json!(placement.side);
    out["trace"] = json!(placement.trace);
    if let Some(peaks) = out["peaks"].as_array_mut() {
        for (peak, uv) in peaks.iter_mut().zip(&placement.peaks_uv) {
            peak["uv"] = json!(uv);
        }
    }
    Ok(())
}

/// The JSON of `glare image --json` for a light of the rig: [`image_json`] with
/// [`place_image_json`], the plan's `estimated_s` and the run's `elapsed_s`.
pub fn light_image_json(
    r: &ImageResult,
    placement: &LightImagePlacement,
    estimated_s: f64,
    elapsed_s: f64,
) -> Result<Value> {
    let mut out = image_json(r)?;
    place_image_json(&mut out, placement)?;
    out["estimated_s"] = json!(estimated_s);
    out["elapsed_s"] = json!(elapsed_s);
    Ok(out)
}

/// The terminal output of `glare image`: where the image lies, then [`image_table`].
pub fn light_image_text(
    r: &ImageResult,
    placement: &LightImagePlacement,
    peaks: &crate::glare::PeakCriteria,
    elapsed_s: f64,
) -> String {
    let mut out = placement_lines(placement);
    out.push_str(&image_table(
        r,
        peaks.relative_floor,
        peaks.min_separation,
        elapsed_s,
    ));
    out
}

/// Writes [`image_figure`] to `path` (.png or .svg by its extension; temp + rename).
pub fn write_image_plot(r: &ImageResult, path: &std::path::Path) -> Result<()> {
    let bytes = plot::render(&image_figure(r), plot::format_from_path(path)?)?;
    super::write_atomic(path, &bytes)
}

/// The light's line above the image table: where the image lies on the image plane.
pub fn placement_lines(placement: &LightImagePlacement) -> String {
    let mut out = format!(
        "light θ = {}°, Φ = {}°, {} → scattering angle Θ = {:.6}°; image along ê = ({:.4}, {:.4})\n",
        placement.theta_deg,
        placement.elevation_deg,
        placement.side,
        placement.scattering_angle_deg,
        placement.trace[0],
        placement.trace[1]
    );
    for uv in &placement.peaks_uv {
        let _ = writeln!(
            out,
            "  peak at (u, v) = ({:+.5}, {:+.5}) drop radii",
            uv[0], uv[1]
        );
    }
    out
}

/// The terminal table: the setup, the accuracy reached and the peaks.
pub fn image_table(
    r: &ImageResult,
    peak_floor: f64,
    peak_separation: f64,
    elapsed_s: f64,
) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "glare image at θ0 = {}°: {}", r.theta_deg, r.model);
    let _ = writeln!(
        out,
        "  x = {:.6}, half-aperture {:.4}°, window {:.4}…{:.4}°, {} w points",
        r.x,
        r.half_aperture_deg,
        r.window_deg.0,
        r.window_deg.1,
        r.w.len()
    );
    let _ = writeln!(
        out,
        "  {} quadrature points ({} amplitude evaluations), error estimate {:.2e} ({:.2e} of the peak), {:.3} s",
        r.quadrature_points, r.amplitude_evaluations, r.error_estimate, r.relative_error_estimate, elapsed_s
    );
    let _ = writeln!(
        out,
        "  peaks (≥ {peak_floor:.0e} of the largest, one per {peak_separation} in w):"
    );
    let _ = writeln!(
        out,
        "  {:>10}  {:>14}  {:>12}  {:>5}",
        "w", "intensity", "relative", "p"
    );
    let max = r.peak_intensity();
    for p in &r.peaks {
        let order = match p.p {
            Some(p) => p.to_string(),
            None if r.orders.is_empty() => "-".into(),
            None => "other".into(),
        };
        let _ = writeln!(
            out,
            "  {:>10.5}  {:>14.6e}  {:>12.4e}  {:>5}",
            p.w,
            p.intensity,
            p.intensity / max,
            order
        );
    }
    let _ = writeln!(
        out,
        "  (--json for the full image, --plot FILE.png for a figure)"
    );
    out
}

/// Log intensity against w (paper Fig. 10 style): ∥ and ⊥ or the orders, the total, the peaks,
/// the GO p = 0 position.
pub fn image_figure(r: &ImageResult) -> Figure {
    let max = r.peak_intensity();
    // the log axis spans 7 decades below the peak; deeper minima (aperture zeros) sit on it
    let floor = max * 1e-7;
    let dots = |label: String, v: &[f64], color: Rgb| {
        let points: Vec<(f64, f64)> =
            r.w.iter()
                .zip(v)
                .map(|(&a, &b)| (a, b.max(floor)))
                .collect();
        Series::line(label, points, color)
    };
    let mut fig = Figure::new(
        format!(
            "Glare-point image, θ0 = {}°, x = {:.0}, b/l = {:.2}°",
            r.theta_deg, r.x, r.half_aperture_deg
        ),
        "w",
        "intensity |A|²",
    );
    fig.log_y = true;
    fig.y_range = Some((floor, max * 3.0));
    if r.orders.is_empty() {
        fig.series
            .push(dots("∥ (S2)".into(), &r.intensity_par, Rgb(31, 119, 180)));
        fig.series
            .push(dots("⊥ (S1)".into(), &r.intensity_perp, Rgb(255, 127, 14)));
    } else {
        for (k, o) in r.orders.iter().enumerate() {
            if o.intensity.iter().any(|&x| x > floor) {
                fig.series.push(dots(
                    format!("p = {}", o.p),
                    &o.intensity,
                    plot::palette(k + 1),
                ));
            }
        }
    }
    let total = if r.spectral.is_some() {
        "unpolarized, spectral sum"
    } else {
        "unpolarized (Mie)"
    };
    fig.series
        .push(dots(total.into(), &r.intensity, Rgb(0, 0, 0)));
    if !r.peaks.is_empty() {
        let mut marks = Series::points(
            "peaks",
            r.peaks
                .iter()
                .map(|p| (p.w, p.intensity.max(floor)))
                .collect(),
            Rgb(227, 0, 140),
        );
        marks.point_radii = Some(vec![4.0; r.peaks.len()]);
        fig.series.push(marks);
    }
    fig.vlines.push(VLine {
        x: crate::units::w_reflection(r.theta_deg.to_radians()),
        label: "p = 0 (GO)".into(),
        color: Rgb(127, 127, 127),
    });
    fig
}
