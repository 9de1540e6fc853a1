//! Figures of typed results: the "which orders appear where" map, the rainbow dispersion.
//! (The image panels of a study are [`crate::study::figures`].)

use crate::error::Result;
use crate::go::{self, Rainbow};
use crate::plot::{self, Figure, Rgb, Series, SeriesStyle, VLine};
use crate::study::scene::RainbowDispersion;
use crate::study::AngleGlarePoints;

/// One colour per order: the plot palette for p < 10, then further distinct colours.
pub fn order_color(p: u32) -> Rgb {
    const EXTRA: [Rgb; 6] = [
        Rgb(0, 0, 0),
        Rgb(0, 0, 128),
        Rgb(204, 153, 0),
        Rgb(0, 128, 128),
        Rgb(128, 0, 0),
        Rgb(96, 96, 255),
    ];
    if p < 10 {
        plot::palette(p as usize)
    } else {
        EXTRA[(p as usize - 10) % EXTRA.len()]
    }
}

/// The "which orders appear where" map: w against θ for each visible point, colour by p,
/// marker radius by log10 relative intensity (1e-3 → small, 1 → large; divergent = largest).
/// Vertical lines: rainbows (by p), the p = 1 edge ray, the optimal azimuth.
pub fn orders_map(
    m: f64,
    (start, stop): (f64, f64),
    results: &[AngleGlarePoints],
    rainbows: &[Rainbow],
) -> Result<Figure> {
    let mut fig = Figure::new(
        format!(
            "Glare points by Debye order p (GO), m = {m:.6}; lines: rainbows (by p), p=1 edge, optimal azimuth"
        ),
        "scattering angle θ [°]",
        "position w on the droplet",
    );
    fig.size = (1200, 750);
    // Room on the right for the legend (plot puts it at the upper right).
    let span = if stop > start { stop - start } else { 2.0 };
    let (x_lo, x_hi) = if stop > start {
        (start, stop + 0.16 * span)
    } else {
        (start - 1.0, stop + 1.0 + 0.16 * span)
    };
    fig.x_range = Some((x_lo, x_hi));
    fig.y_range = Some((-1.1, 1.1001));
    let pmax = results
        .iter()
        .flat_map(|r| r.glare_points.iter().map(|g| g.p))
        .max()
        .unwrap_or(0);
    for p in 0..=pmax {
        let mut points = Vec::new();
        let mut radii = Vec::new();
        for r in results {
            for g in r.glare_points.iter().filter(|g| g.p == p && g.visible) {
                points.push((r.theta_deg, g.w));
                let radius = match g.relative_intensity {
                    Some(rel) if !g.divergent => {
                        // log10 rel in [-3, 0] → 1.5 … 6 px
                        let t = (rel.max(1e-3).log10() + 3.0) / 3.0;
                        1.5 + 4.5 * t
                    }
                    _ => 6.5,
                };
                radii.push(radius);
            }
        }
        if points.is_empty() {
            continue;
        }
        fig.series.push(Series {
            label: format!("p = {p}"),
            points,
            color: order_color(p),
            style: SeriesStyle::Points,
            point_radii: Some(radii),
        });
    }
    let in_range = |x: f64| x >= start && x <= stop;
    // Vertical lines: rainbows (labelled by p, in p's colour), the p = 1 edge, the optimal
    // azimuth. plot draws every label at the top, so a label that would overlap the previous
    // one is left off (the line stays; the numbers are in the table/JSON).
    let mut lines: Vec<(f64, String, Rgb)> = Vec::new();
    let edge = go::edge_ray_p1_deg(m)?;
    if in_range(edge) {
        lines.push((edge, "edge".into(), Rgb(90, 90, 90)));
    }
    if let Ok(opt) = go::optimal_azimuth_deg(m) {
        if in_range(opt) {
            lines.push((opt, "opt".into(), Rgb(0, 0, 0)));
        }
    }
    lines.extend(
        rainbows
            .iter()
            .filter(|r| in_range(r.theta_deg))
            .map(|r| (r.theta_deg, format!("{}", r.p), order_color(r.p))),
    );
    // Labels in priority order (edge, optimal azimuth, then rainbows by p); one that would
    // overlap a label already placed is left off (≈ 1.1 % of the axis per character).
    let char_width = 0.011 * (x_hi - x_lo);
    let mut taken: Vec<(f64, f64)> = Vec::new();
    for (x, label, color) in lines {
        let end = x + char_width * (label.chars().count() as f64 + 1.0);
        let free = taken.iter().all(|&(a, b)| end < a || x > b);
        let label = if free {
            taken.push((x, end));
            label
        } else {
            String::new()
        };
        fig.vlines.push(VLine { x, label, color });
    }
    Ok(fig)
}

/// Rainbow angle against wavelength, one panel per order, the LEDs marked as vertical lines
/// `(peak nm, label)`: where the rainbow of order p lies for this liquid and this LED.
pub fn rainbow_dispersion(
    curves: &[RainbowDispersion],
    medium: &str,
    surrounding: &str,
    leds: &[(f64, String)],
) -> Vec<Figure> {
    curves
        .iter()
        .map(|curve| {
            let p = curve.p;
            let mut fig = Figure::new(
                format!("p = {p} rainbow against wavelength: {medium} in {surrounding}"),
                "vacuum wavelength λ [nm]",
                "rainbow angle θ [°]",
            );
            fig.series.push(Series::line(
                format!("p = {p}"),
                curve.points.clone(),
                plot::palette(p.saturating_sub(2) as usize),
            ));
            for (peak, label) in leds {
                fig.vlines.push(VLine {
                    x: *peak,
                    label: label.clone(),
                    color: Rgb(90, 90, 90),
                });
            }
            fig
        })
        .collect()
}
