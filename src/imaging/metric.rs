//! The crosstalk metric of paper Fig. 6: on a recording made with one light on, the mean of
//! every channel before correction and of every light's image after it, per frame. A perfect
//! correction leaves zero in every light but the one that was on; what remains is the residual
//! crosstalk. Frames with clipped pixels are flagged: there the linear model breaks (Fig. 7).

use super::correct::Corrector;
use super::recording::{FrameInput, Recording};
use crate::error::{GlareError, Result};
use crate::plot::{Figure, Rgb, Series, VLine};
use crate::progress::Progress;
use crate::spectrum::TransferMatrix;
use std::sync::Mutex;

/// One frame of the metric.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MetricFrame {
    /// 1-based position in the recording.
    pub index: usize,
    pub name: String,
    /// Mean of each input channel minus the dark level, counts.
    pub channel_means: Vec<f64>,
    /// Mean of each light's corrected image, not clamped (= C·channel means), counts.
    pub light_means: Vec<f64>,
    /// Mean of each light's corrected image as written in 16-bit output (clamped at 0).
    pub light_means_clamped: Vec<f64>,
    /// Pixels with a channel at the saturation level.
    pub saturated_pixels: u64,
    pub clipped: bool,
    /// Largest |mean| of the other channels over the mean of the light's brightest channel
    /// (the crosstalk before correction); `None` when that mean is ≤ 0 (the light was off).
    pub raw_crosstalk: Option<f64>,
    /// Largest |mean| of the other lights over the mean of the active light after correction
    /// (the residual crosstalk); `None` when that mean is ≤ 0.
    pub residual_crosstalk: Option<f64>,
}

/// The metric over a recording.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CrosstalkMetric {
    /// The light that was on.
    pub light: String,
    /// Its brightest channel in the normalised T.
    pub brightest_channel: String,
    pub channels: Vec<String>,
    pub lights: Vec<String>,
    pub frames: Vec<MetricFrame>,
    /// Frames that could not be used: (name, error).
    pub failed: Vec<(String, String)>,
    pub clipped_frames: usize,
    /// Medians over the frames without clipping (`None` if there are none).
    pub median_raw_crosstalk: Option<f64>,
    pub median_residual_crosstalk: Option<f64>,
    /// Largest residual over the frames without clipping.
    pub max_residual_crosstalk: Option<f64>,
    /// Median residual over the clipped frames.
    pub median_residual_crosstalk_clipped: Option<f64>,
}

impl CrosstalkMetric {
    /// Writes the Fig. 6-style plot (.png or .svg: the mean intensities and the crosstalk
    /// ratio) and the per-frame CSV table, each when asked (temporary file + rename).
    pub fn write_files(
        &self,
        plot: Option<&std::path::Path>,
        csv: Option<&std::path::Path>,
    ) -> Result<()> {
        if let Some(path) = plot {
            let format = crate::plot::format_from_path(path)?;
            let figures = [crosstalk_figure(self), crosstalk_ratio_figure(self)];
            let bytes = crate::plot::render_grid(&figures, 2, (2000, 650), format)?;
            crate::report::write_atomic(path, &bytes)?;
        }
        if let Some(path) = csv {
            crate::report::write_atomic(path, self.to_csv().as_bytes())?;
        }
        Ok(())
    }

    /// The per-frame table as CSV: frame, name, raw channel means, corrected light means,
    /// saturated pixels, raw and residual crosstalk.
    pub fn to_csv(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::from("frame,name");
        for c in &self.channels {
            let _ = write!(s, ",raw_{c}");
        }
        for l in &self.lights {
            let _ = write!(s, ",corrected_{l}");
        }
        s.push_str(",saturated_pixels,raw_crosstalk,residual_crosstalk\n");
        for f in &self.frames {
            let _ = write!(s, "{},{}", f.index, f.name);
            for v in f.channel_means.iter().chain(&f.light_means) {
                let _ = write!(s, ",{v:.4}");
            }
            // an undefined ratio (the light was off) is an empty field
            let ratio = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
            let _ = writeln!(
                s,
                ",{},{},{}",
                f.saturated_pixels,
                ratio(f.raw_crosstalk),
                ratio(f.residual_crosstalk)
            );
        }
        s
    }
}

/// What `glare crosstalk-metric --json` prints: the metric, the files written, the model and
/// the elapsed time.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MetricReport {
    pub metric: CrosstalkMetric,
    /// The Fig. 6-style plot written, if any.
    pub plot: Option<String>,
    /// The CSV table written, if any.
    pub csv: Option<String>,
    pub model: String,
    pub elapsed_s: f64,
}

impl MetricReport {
    pub fn new(
        metric: CrosstalkMetric,
        corrector: &Corrector,
        plot: Option<String>,
        csv: Option<String>,
        elapsed_s: f64,
    ) -> Self {
        let model = format!(
            "means over each frame: raw channels minus dark; corrected lights = C·(means) (linear, not clamped), \
             C from {}; residual = max |other light| / active light",
            corrector
                .matrix_file()
                .map_or("the given matrix".into(), |p| p.display().to_string())
        );
        MetricReport {
            metric,
            plot,
            csv,
            model,
            elapsed_s,
        }
    }

    /// The text of the report: the per-frame table (tab-separated), the medians before and
    /// after correction, and the model.
    pub fn text(&self) -> String {
        let m = &self.metric;
        let pct = |v: Option<f64>| v.map_or("—".into(), |v| format!("{:.3}%", 100.0 * v));
        format!(
            "{}\nlight {} (brightest channel {}): {} frames, {} clipped; median crosstalk before {} → after {} \
             (max after {}; clipped frames: median after {})\nmodel: {}\n",
            m.to_csv().replace(',', "\t"),
            m.light,
            m.brightest_channel,
            m.frames.len(),
            m.clipped_frames,
            pct(m.median_raw_crosstalk),
            pct(m.median_residual_crosstalk),
            pct(m.max_residual_crosstalk),
            pct(m.median_residual_crosstalk_clipped),
            self.model
        )
    }
}

/// Computes the metric for a recording made with only `light` on.
pub fn crosstalk_metric(
    recording: &Recording,
    matrix: &TransferMatrix,
    corrector: &Corrector,
    light: &str,
) -> Result<CrosstalkMetric> {
    crosstalk_metric_with_progress(
        recording,
        matrix,
        corrector,
        light,
        &crate::progress::Silent,
    )
}

/// [`crosstalk_metric`], counting the frames visited on `progress` (the total announced first).
pub fn crosstalk_metric_with_progress(
    recording: &Recording,
    matrix: &TransferMatrix,
    corrector: &Corrector,
    light: &str,
    progress: &dyn Progress,
) -> Result<CrosstalkMetric> {
    let li = matrix.light_index(light)?;
    let kb = (0..matrix.channels().len())
        .max_by(|&a, &b| matrix.normalized()[a][li].total_cmp(&matrix.normalized()[b][li]))
        .unwrap_or(0);
    type Row = (
        usize,
        usize,
        String,
        std::result::Result<MetricFrame, String>,
    );
    let rows: Mutex<Vec<Row>> = Mutex::new(Vec::new());
    progress.add_work(recording.frame_count() as u64);
    let reference = recording.reference_size();
    recording.for_each_frame(&|_| false, |frame, input| {
        let result = match input {
            FrameInput::Read(Ok(f)) => match &reference {
                Some(((w, h), from)) if (f.width(), f.height()) != (*w, *h) => Err(format!(
                    "size {}×{} differs from the sequence's {w}×{h} (set by {})",
                    f.width(),
                    f.height(),
                    from.display()
                )),
                _ => corrector.correct(&f).map_err(|e| e.to_string()).map(|c| {
                    let s = &c.stats;
                    let dark = corrector.dark();
                    let channel_means: Vec<f64> = s
                        .channel_means
                        .iter()
                        .zip(dark)
                        .map(|(m, d)| m - d)
                        .collect();
                    let n = f.pixels() as f64;
                    let clamped = c
                        .lights
                        .iter()
                        .map(|p| p.data.iter().map(|&v| f64::from(v)).sum::<f64>() / n)
                        .collect();
                    MetricFrame {
                        index: 0,
                        name: frame.name.clone(),
                        raw_crosstalk: ratio(&channel_means, kb),
                        residual_crosstalk: ratio(&s.light_means, li),
                        channel_means,
                        light_means: s.light_means.clone(),
                        light_means_clamped: clamped,
                        saturated_pixels: s.saturated_pixels,
                        clipped: s.saturated_pixels > 0,
                    }
                }),
            },
            FrameInput::Read(Err(e)) => Err(e.to_string()),
            FrameInput::Skipped => return,
        };
        progress.work_done(1);
        rows.lock().unwrap_or_else(|p| p.into_inner()).push((
            frame.file_index,
            frame.page,
            frame.name,
            result,
        ));
    });
    let mut rows = rows.into_inner().unwrap_or_else(|p| p.into_inner());
    rows.sort_by_key(|r| (r.0, r.1));
    let mut frames = Vec::new();
    let mut failed = Vec::new();
    for (i, (_, _, name, r)) in rows.into_iter().enumerate() {
        match r {
            Ok(mut f) => {
                f.index = i + 1;
                frames.push(f);
            }
            Err(e) => failed.push((name, e)),
        }
    }
    if frames.is_empty() {
        return Err(GlareError::invalid(
            "recording",
            recording.input.display(),
            format!("at least one readable RGB frame ({} failed)", failed.len()),
        ));
    }
    let clean: Vec<&MetricFrame> = frames.iter().filter(|f| !f.clipped).collect();
    let clipped: Vec<&MetricFrame> = frames.iter().filter(|f| f.clipped).collect();
    let median_of = |v: Vec<f64>| median(v);
    Ok(CrosstalkMetric {
        light: light.to_string(),
        brightest_channel: matrix.channels()[kb].clone(),
        channels: matrix.channels().to_vec(),
        lights: matrix.lights().to_vec(),
        clipped_frames: clipped.len(),
        median_raw_crosstalk: median_of(clean.iter().filter_map(|f| f.raw_crosstalk).collect()),
        median_residual_crosstalk: median_of(
            clean.iter().filter_map(|f| f.residual_crosstalk).collect(),
        ),
        max_residual_crosstalk: clean
            .iter()
            .filter_map(|f| f.residual_crosstalk)
            .fold(None, |a: Option<f64>, v| Some(a.map_or(v, |a| a.max(v)))),
        median_residual_crosstalk_clipped: median_of(
            clipped
                .iter()
                .filter_map(|f| f.residual_crosstalk)
                .collect(),
        ),
        frames,
        failed,
    })
}

/// max_{j≠i} |v_j| / v_i (`None` when v_i ≤ 0).
fn ratio(v: &[f64], i: usize) -> Option<f64> {
    let other = v
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != i)
        .map(|(_, x)| x.abs())
        .fold(0.0, f64::max);
    (v[i] > 0.0).then(|| other / v[i])
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

/// A colour for a channel or light name: red, green or blue when the name says so (R, G, B,
/// red_632, …), else a palette colour.
pub fn name_color(name: &str, fallback: usize) -> Rgb {
    let n = name.to_ascii_lowercase();
    if n == "r" || n.starts_with("red") {
        Rgb(214, 39, 40)
    } else if n == "g" || n.starts_with("green") {
        Rgb(44, 160, 44)
    } else if n == "b" || n.starts_with("blue") {
        Rgb(31, 119, 180)
    } else {
        crate::plot::palette(fallback + 4)
    }
}

/// The paper's Fig. 6 for this recording: mean intensity against frame, the raw channels
/// dashed, the corrected lights solid, clipped frames marked by grey vertical lines.
pub fn crosstalk_figure(metric: &CrosstalkMetric) -> Figure {
    let mut fig = Figure::new(
        format!(
            "Crosstalk with only the {} light on: raw channels (dashed) and corrected images (solid)",
            metric.light
        ),
        "frame",
        "mean image intensity [counts]",
    );
    for (k, ch) in metric.channels.iter().enumerate() {
        let pts = metric
            .frames
            .iter()
            .map(|f| (f.index as f64, f.channel_means[k]))
            .collect();
        fig.series.push(Series::dashed(
            format!("channel {ch} (raw)"),
            pts,
            name_color(ch, k),
        ));
    }
    for (i, l) in metric.lights.iter().enumerate() {
        let pts = metric
            .frames
            .iter()
            .map(|f| (f.index as f64, f.light_means[i]))
            .collect();
        fig.series.push(Series::line(
            format!("light {l} (corrected)"),
            pts,
            name_color(l, i),
        ));
    }
    mark_clipped(&mut fig, metric);
    fig
}

fn mark_clipped(fig: &mut Figure, metric: &CrosstalkMetric) {
    for f in metric.frames.iter().filter(|f| f.clipped) {
        fig.vlines.push(VLine {
            x: f.index as f64,
            label: "clipped".into(),
            color: Rgb(120, 120, 120),
        });
    }
}

/// The metric itself against frame, log scale: the largest other channel over the light's
/// brightest channel before correction (dashed) and the largest other light over the light
/// after correction (solid); clipped frames marked.
pub fn crosstalk_ratio_figure(metric: &CrosstalkMetric) -> Figure {
    let mut fig = Figure::new(
        format!("Crosstalk ratio, only the {} light on", metric.light),
        "frame",
        "max |other| / active (log)",
    );
    fig.log_y = true;
    let color = name_color(&metric.light, 0);
    let pts = |f: fn(&MetricFrame) -> Option<f64>| -> Vec<(f64, f64)> {
        metric
            .frames
            .iter()
            .filter_map(|m| f(m).map(|v| (m.index as f64, v)))
            .collect()
    };
    fig.series.push(Series::dashed(
        "before correction (raw channels)",
        pts(|m| m.raw_crosstalk),
        color,
    ));
    fig.series.push(Series::line(
        "after correction (lights)",
        pts(|m| m.residual_crosstalk),
        color,
    ));
    // whole decades, so that the log ticks fall on powers of ten
    let positive = metric
        .frames
        .iter()
        .flat_map(|m| [m.raw_crosstalk, m.residual_crosstalk])
        .flatten()
        .filter(|v| v.is_finite() && *v > 0.0);
    let (lo, hi) = positive.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if lo <= hi {
        fig.y_range = Some((
            10f64.powf(lo.log10().floor()),
            10f64.powf(hi.log10().ceil().max(lo.log10().floor() + 1.0)),
        ));
    }
    mark_clipped(&mut fig, metric);
    fig
}
