//! Plot panels of a study: log intensity against w, total and per order (paper Fig. 10 style).

use super::{PanelResult, StudyFile, StudyResult};
use crate::error::{GlareError, Result};
use crate::plot::{palette, Figure, ImageFormat, Rgb, Series, VLine};
use std::path::{Path, PathBuf};

/// The files [`write_study`] wrote and the JSON summary in the second.
#[derive(Debug, Clone)]
pub struct WrittenStudy {
    pub png: PathBuf,
    pub json: PathBuf,
    pub summary: serde_json::Value,
}

/// Writes `DIR/NAME.png` (the panels of [`figures`]) and `DIR/NAME.json` (the summary of
/// [`crate::report::study::study_json`], `elapsed_s` counted from `started`), each through a
/// temporary and a rename. `study_file` names the study's source in the JSON.
pub fn write_study(
    study: &StudyFile,
    result: &StudyResult,
    study_file: &str,
    dir: &Path,
    started: std::time::Instant,
) -> Result<WrittenStudy> {
    let png = crate::plot::render_grid(
        &figures(result, study),
        study.columns,
        study.plot_size,
        ImageFormat::Png,
    )?;
    let png_path = dir.join(format!("{}.png", study.name));
    let json_path = dir.join(format!("{}.json", study.name));
    crate::report::write_atomic(&png_path, &png)?;
    let summary = crate::report::study::study_json(
        study,
        result,
        study_file,
        &png_path.display().to_string(),
        started.elapsed().as_secs_f64(),
    )?;
    let mut bytes =
        serde_json::to_vec_pretty(&summary).map_err(|e| GlareError::serialize("study JSON", e))?;
    bytes.push(b'\n');
    crate::report::write_atomic(&json_path, &bytes)?;
    Ok(WrittenStudy {
        png: png_path,
        json: json_path,
        summary,
    })
}

/// One figure per panel of `result` (computed from `study`), ready for
/// [`crate::plot::render_grid`]: the log axis spans `study.decades` below the largest value (of
/// the panel, or of the whole study when `shared_y`); the curves are drawn as their envelope, the
/// running maximum over ± `envelope_w` (default: one aperture-sidelobe period π/(x·b/l)), so the
/// aperture zeros between sidelobes do not hide the level; the peaks are marked at their true w.
/// Vertical lines: GO glare points at θ0 and rainbows inside the lens window.
pub fn figures(result: &StudyResult, study: &StudyFile) -> Vec<Figure> {
    let (decades, shared_y) = (study.decades, study.shared_y);
    let envelope_w = study.envelope_w.unwrap_or_else(|| {
        std::f64::consts::PI / (result.x * result.half_aperture_deg.to_radians())
    });
    let study_max = result
        .panels
        .iter()
        .flat_map(|p| p.intensity.iter())
        .fold(0.0f64, |a, v| a.max(*v));
    result
        .panels
        .iter()
        .map(|panel| {
            let own_max = panel.intensity.iter().fold(0.0f64, |a, v| a.max(*v));
            let max = if shared_y { study_max } else { own_max };
            let style = Style {
                max: max.max(f64::MIN_POSITIVE),
                decades,
                envelope_w,
                legend: true,
            };
            panel_figure(result, panel, &style)
        })
        .collect()
}

struct Style {
    max: f64,
    decades: f64,
    envelope_w: f64,
    legend: bool,
}

/// Running maximum of `v` over ± `half_width` in w (w uniform or not).
fn envelope(w: &[f64], v: &[f64], half_width: f64) -> Vec<f64> {
    if half_width <= 0.0 {
        return v.to_vec();
    }
    let mut lo = 0;
    let mut hi = 0;
    (0..w.len())
        .map(|i| {
            while w[lo] < w[i] - half_width {
                lo += 1;
            }
            while hi + 1 < w.len() && w[hi + 1] <= w[i] + half_width {
                hi += 1;
            }
            v[lo..=hi].iter().fold(0.0f64, |a, x| a.max(*x))
        })
        .collect()
}

fn panel_figure(result: &StudyResult, panel: &PanelResult, style: &Style) -> Figure {
    let (max, decades) = (style.max, style.decades);
    let floor = max * 10f64.powf(-decades);
    let label = |text: String| if style.legend { text } else { String::new() };
    let mut fig = Figure::new(
        format!(
            "({}) θ0 = {}°, {} nm, x = {:.0}, b/l = {}°",
            panel.label,
            // at most two decimals: an optimal azimuth 96.49980881° reads 96.5°
            format!("{:.2}", panel.theta0_deg)
                .trim_end_matches('0')
                .trim_end_matches('.'),
            result.wavelength_nm,
            result.x,
            result.half_aperture_deg
        ),
        "w",
        "|A|² (unpolarized), envelope",
    );
    fig.log_y = true;
    // headroom above the peak for the legend and the GO labels
    fig.y_range = Some((floor, max * 100.0));
    let (w0, w1) = (
        panel.w.first().copied().unwrap_or(-1.0),
        panel.w.last().copied().unwrap_or(1.0),
    );
    // room on the right for the legend (plot puts it at the upper right)
    fig.x_range = Some((w0, w1 + 0.24 * (w1 - w0)));
    let line = |v: &[f64]| -> Vec<(f64, f64)> {
        panel
            .w
            .iter()
            .zip(envelope(&panel.w, v, style.envelope_w))
            // below the axis: a gap (NaN is not drawn), not a line along the floor
            .map(|(&a, b)| (a, if b >= floor { b } else { f64::NAN }))
            .collect()
    };
    for &p in &panel.shown_orders {
        if let Some(order) = panel.order(p) {
            fig.series.push(Series::line(
                label(format!("p = {p}")),
                line(&order.intensity),
                order_color(p),
            ));
        }
    }
    // the total last, on top
    fig.series.push(Series::line(
        label("Mie (all orders)".into()),
        line(&panel.intensity),
        Rgb(0, 0, 0),
    ));
    let visible_peaks: Vec<(f64, f64)> = panel
        .peaks
        .iter()
        .map(|pk| (pk.w, pk.intensity.max(floor)))
        .collect();
    if !visible_peaks.is_empty() {
        let mut marks = Series::points(
            label("peaks of the total".into()),
            visible_peaks,
            Rgb(227, 0, 140),
        );
        marks.point_radii = Some(vec![3.5; panel.peaks.len()]);
        fig.series.push(marks);
    }
    // GO glare points at θ0 of the drawn orders
    for &p in &panel.shown_orders {
        if let Some(order) = panel.order(p) {
            for g in &order.go.at_theta0 {
                fig.vlines.push(VLine {
                    x: g.w,
                    label: format!("GO {p}"),
                    color: order_color(p),
                });
            }
            if let Some(rainbow) = order.go.rainbow_w_in_window {
                fig.vlines.push(VLine {
                    x: rainbow,
                    label: format!("rainbow {p}"),
                    color: order_color(p),
                });
            }
        }
    }
    fig
}

/// Colour of order p: the plot palette, skipping grey (kept for GO marks elsewhere).
fn order_color(p: usize) -> Rgb {
    palette(if p >= 7 { p + 1 } else { p })
}

#[cfg(test)]
mod tests {
    use super::envelope;

    #[test]
    fn envelope_is_the_running_maximum() {
        let w: Vec<f64> = (0..7).map(|k| k as f64 * 0.1).collect();
        let v = [1.0, 0.0, 0.0, 5.0, 0.0, 0.0, 2.0];
        assert_eq!(envelope(&w, &v, 0.0), v.to_vec());
        assert_eq!(
            envelope(&w, &v, 0.1001),
            vec![1.0, 1.0, 5.0, 5.0, 5.0, 2.0, 2.0]
        );
        assert_eq!(envelope(&w, &v, 10.0), vec![5.0; 7]);
    }
}
