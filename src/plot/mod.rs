//! Figures with plotters, rendered to PNG or SVG bytes (the caller writes them atomically).
//!
//! Text goes through DejaVu Sans, embedded in the binary and registered with plotters' ab_glyph
//! backend, so no system font library (fontconfig, freetype) is needed.
//!
//! Log axes are drawn by plotting log10 of the values on a linear axis with `10^k` tick labels:
//! one code path for linear and log figures, and non-positive values are simply left out.

use crate::error::{GlareError, Result};
use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER_FONT: Once = Once::new();
const FONT: &str = "sans-serif";

fn ensure_font() {
    REGISTER_FONT.call_once(|| {
        // The embedded file is a valid TrueType font; a failure here would be a build defect.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    fn to_plotters(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A polyline through the points in order (a gap where a point is not drawable).
    Line,
    /// Filled circles, radius from `point_radii` or 3 px.
    Points,
    /// A dashed polyline (e.g. raw values against corrected ones, paper Fig. 6).
    Dashed,
    /// Markers of one shape, filled or open, radius from `point_radii` or 5 px.
    Marker { shape: MarkerShape, filled: bool },
}

/// Marker shapes (to tell series apart beyond colour, e.g. Debye orders).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerShape {
    Circle,
    Square,
    Triangle,
    Diamond,
    Cross,
    Plus,
}

impl MarkerShape {
    /// The i-th shape, cycled.
    pub fn nth(i: usize) -> MarkerShape {
        const SHAPES: [MarkerShape; 6] = [
            MarkerShape::Circle,
            MarkerShape::Triangle,
            MarkerShape::Square,
            MarkerShape::Diamond,
            MarkerShape::Cross,
            MarkerShape::Plus,
        ];
        SHAPES[i % SHAPES.len()]
    }
}

/// An approximate sRGB colour of a spectral line of vacuum wavelength `nm` (a piecewise-linear
/// fit of the visible spectrum, Bruton 1996), dimmed toward the ends; grey outside 380–780 nm.
pub fn wavelength_rgb(nm: f64) -> Rgb {
    let (r, g, b) = match nm {
        x if (380.0..440.0).contains(&x) => ((440.0 - x) / 60.0, 0.0, 1.0),
        x if (440.0..490.0).contains(&x) => (0.0, (x - 440.0) / 50.0, 1.0),
        x if (490.0..510.0).contains(&x) => (0.0, 1.0, (510.0 - x) / 20.0),
        x if (510.0..580.0).contains(&x) => ((x - 510.0) / 70.0, 1.0, 0.0),
        x if (580.0..645.0).contains(&x) => (1.0, (645.0 - x) / 65.0, 0.0),
        x if (645.0..=780.0).contains(&x) => (1.0, 0.0, 0.0),
        _ => return Rgb(128, 128, 128),
    };
    // Darker than the pure hue so that lines and markers read on white.
    let scale = 200.0;
    Rgb(
        (r * scale).round() as u8,
        (g * scale * 0.8).round() as u8,
        (b * scale).round() as u8,
    )
}

/// One data series.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: Rgb,
    pub style: SeriesStyle,
    /// Per-point marker radius in pixels (Points only); must match `points` in length.
    pub point_radii: Option<Vec<f64>>,
}

impl Series {
    /// A line series.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, color: Rgb) -> Self {
        Series {
            label: label.into(),
            points,
            color,
            style: SeriesStyle::Line,
            point_radii: None,
        }
    }
    /// A dashed line series.
    pub fn dashed(label: impl Into<String>, points: Vec<(f64, f64)>, color: Rgb) -> Self {
        Series {
            style: SeriesStyle::Dashed,
            ..Series::line(label, points, color)
        }
    }
    /// A scatter series with 3 px markers.
    pub fn points(label: impl Into<String>, points: Vec<(f64, f64)>, color: Rgb) -> Self {
        Series {
            label: label.into(),
            points,
            color,
            style: SeriesStyle::Points,
            point_radii: None,
        }
    }
}

/// A labelled vertical line (rainbow angle, Wiscombe's N, …).
#[derive(Debug, Clone)]
pub struct VLine {
    pub x: f64,
    pub label: String,
    pub color: Rgb,
}

/// One chart.
#[derive(Debug, Clone)]
pub struct Figure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    pub series: Vec<Series>,
    pub vlines: Vec<VLine>,
    /// Pixel size (width, height) of the whole image when rendered alone.
    pub size: (u32, u32),
    /// One data unit is as long on x as on y (pictures of the drop); the ranges are widened to fit.
    pub equal_aspect: bool,
}

impl Figure {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Figure {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            x_range: None,
            y_range: None,
            series: Vec::new(),
            vlines: Vec::new(),
            size: (1000, 650),
            equal_aspect: false,
        }
    }
}

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageFormat {
    Png,
    Svg,
}

/// The format from a file name's extension (`.png` or `.svg`).
pub fn format_from_path(path: &Path) -> Result<ImageFormat> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("png") => Ok(ImageFormat::Png),
        Some("svg") => Ok(ImageFormat::Svg),
        _ => Err(GlareError::invalid(
            "plot file",
            path.display(),
            "a file name ending in .png or .svg",
        )),
    }
}

/// A qualitative palette (Tableau 10), cycled.
pub fn palette(i: usize) -> Rgb {
    const COLORS: [Rgb; 10] = [
        Rgb(31, 119, 180),
        Rgb(255, 127, 14),
        Rgb(44, 160, 44),
        Rgb(214, 39, 40),
        Rgb(148, 103, 189),
        Rgb(140, 86, 75),
        Rgb(227, 119, 194),
        Rgb(127, 127, 127),
        Rgb(188, 189, 34),
        Rgb(23, 190, 207),
    ];
    COLORS[i % COLORS.len()]
}

/// Renders one figure.
pub fn render(fig: &Figure, format: ImageFormat) -> Result<Vec<u8>> {
    render_grid(std::slice::from_ref(fig), 1, fig.size, format)
}

/// Renders several figures as panels, `columns` per row, into one image of `size` pixels.
pub fn render_grid(
    figures: &[Figure],
    columns: usize,
    size: (u32, u32),
    format: ImageFormat,
) -> Result<Vec<u8>> {
    if figures.is_empty() {
        return Err(GlareError::invalid("figures", 0, "at least one figure"));
    }
    let columns = columns.clamp(1, figures.len());
    let rows = figures.len().div_ceil(columns);
    if size.0 < 100 || size.1 < 100 || size.0 > 20_000 || size.1 > 20_000 {
        return Err(GlareError::invalid(
            "plot size",
            format!("{}x{}", size.0, size.1),
            "100..20000 pixels each way",
        ));
    }
    ensure_font();
    match format {
        ImageFormat::Png => {
            let mut buffer = vec![0u8; size.0 as usize * size.1 as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut buffer, size).into_drawing_area();
                draw_panels(&root, figures, rows, columns)?;
                root.present().map_err(plot_error)?;
            }
            encode_png(&buffer, size)
        }
        ImageFormat::Svg => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
                draw_panels(&root, figures, rows, columns)?;
                root.present().map_err(plot_error)?;
            }
            Ok(text.into_bytes())
        }
    }
}

fn encode_png(rgb: &[u8], size: (u32, u32)) -> Result<Vec<u8>> {
    use image::ImageEncoder;
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(rgb, size.0, size.1, image::ColorType::Rgb8)
        .map_err(plot_error)?;
    Ok(out)
}

fn plot_error<E: std::fmt::Display>(e: E) -> GlareError {
    GlareError::Plot {
        what: "rendering".into(),
        message: e.to_string(),
    }
}

fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figures: &[Figure],
    rows: usize,
    columns: usize,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(plot_error)?;
    let areas = root.split_evenly((rows, columns));
    for (area, fig) in areas.iter().zip(figures) {
        draw_figure(area, fig)?;
    }
    Ok(())
}

/// Maps a data value to plot space (log10 on log axes); None if not drawable.
fn axis_value(v: f64, log: bool) -> Option<f64> {
    if !v.is_finite() {
        return None;
    }
    if log {
        (v > 0.0).then(|| v.log10())
    } else {
        Some(v)
    }
}

fn data_extent(fig: &Figure, pick: impl Fn(&(f64, f64)) -> f64, log: bool) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in &fig.series {
        for p in &s.points {
            if let Some(v) = axis_value(pick(p), log) {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    (lo <= hi).then_some((lo, hi))
}

fn padded(range: (f64, f64)) -> (f64, f64) {
    let (lo, hi) = range;
    let span = hi - lo;
    if span <= 0.0 || !span.is_finite() {
        let half = if lo == 0.0 { 1.0 } else { lo.abs() * 0.05 };
        (lo - half, hi + half)
    } else {
        (lo - 0.03 * span, hi + 0.03 * span)
    }
}

fn resolve_range(
    given: Option<(f64, f64)>,
    extent: Option<(f64, f64)>,
    log: bool,
    field: &str,
) -> Result<(f64, f64)> {
    match given {
        Some((a, b)) => {
            let (a2, b2) = (axis_value(a, log), axis_value(b, log));
            match (a2, b2) {
                (Some(a2), Some(b2)) if a2 < b2 => Ok((a2, b2)),
                _ => Err(GlareError::invalid(
                    field,
                    format!("{a}..{b}"),
                    "lo < hi (and > 0 on a log axis)",
                )),
            }
        }
        None => Ok(padded(extent.unwrap_or((0.0, 1.0)))),
    }
}

/// Axis ticks in plot space: (labelled, light grid lines). Log axes (plot space = log10) get
/// ticks at whole decades (every n-th decade when there are many), with 2…9 × 10^k as light
/// lines; an axis spanning less than two decades gets 1-2-5 ticks. Linear axes get 1-2-5 steps.
fn axis_ticks(lo: f64, hi: f64, log: bool) -> (Vec<f64>, Vec<f64>) {
    let inside = |v: &f64| *v >= lo - 1e-9 * (hi - lo).abs() && *v <= hi + 1e-9 * (hi - lo).abs();
    if log {
        let (k0, k1) = (lo.ceil() as i64, hi.floor() as i64);
        let decades = k1 - k0 + 1;
        if decades >= 2 {
            let stride = ((decades as f64) / 8.0).ceil().max(1.0) as i64;
            let major: Vec<f64> = (k0..=k1)
                .filter(|k| k.rem_euclid(stride) == 0)
                .map(|k| k as f64)
                .collect();
            let minor: Vec<f64> = if stride == 1 && decades <= 7 {
                (k0 - 1..=k1)
                    .flat_map(|k| (2..=9).map(move |m| k as f64 + (m as f64).log10()))
                    .filter(inside)
                    .collect()
            } else {
                (k0..=k1).map(|k| k as f64).collect()
            };
            return (major, minor);
        }
        // 1-2-5 ticks, or every mantissa 1…9 when that leaves fewer than three
        let with = |mantissas: &'static [f64]| -> Vec<f64> {
            (lo.floor() as i64..=hi.ceil() as i64)
                .flat_map(|k| mantissas.iter().map(move |m| k as f64 + m.log10()))
                .filter(inside)
                .collect()
        };
        let mut major = with(&[1.0, 2.0, 5.0]);
        if major.len() < 3 {
            major = with(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        }
        let minor: Vec<f64> = (lo.floor() as i64..=hi.ceil() as i64)
            .flat_map(|k| (1..=9).map(move |m| k as f64 + (m as f64).log10()))
            .filter(inside)
            .collect();
        return (major, minor);
    }
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return (vec![lo], Vec::new());
    }
    // the 1-2-5 step giving 4…9 ticks
    let raw = span / 8.0;
    let decade = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * decade)
        .find(|s| span / s <= 8.0)
        .unwrap_or(10.0 * decade);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let major: Vec<f64> = (first..=last).map(|i| i as f64 * step).collect();
    let minor: Vec<f64> = ((lo / (step / 5.0)).ceil() as i64..=(hi / (step / 5.0)).floor() as i64)
        .map(|i| i as f64 * step / 5.0)
        .collect();
    (major, minor)
}

/// A linear f64 axis (plot space) with the ticks of [`axis_ticks`]: bold points are labelled,
/// light points are minor grid lines.
struct TickedAxis {
    range: std::ops::Range<f64>,
    major: Vec<f64>,
    minor: Vec<f64>,
}

impl Ranged for TickedAxis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let span = self.range.end - self.range.start;
        let t = (value - self.range.start) / span;
        limit.0 + (t * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.major.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.range.clone()
    }
}

impl ValueFormatter<f64> for TickedAxis {
    fn format(value: &f64) -> String {
        format!("{value}")
    }
}

fn ticked(lo: f64, hi: f64, log: bool) -> TickedAxis {
    let (major, minor) = axis_ticks(lo, hi, log);
    TickedAxis {
        range: lo..hi,
        major,
        minor,
    }
}

fn tick_label(v: f64, log: bool, span: f64) -> String {
    if log {
        let k = v.floor();
        let mantissa = 10f64.powf(v - k);
        let (mantissa, k) = if mantissa > 9.9999 {
            (1.0, k + 1.0)
        } else {
            (mantissa, k)
        };
        let m = if (mantissa - mantissa.round()).abs() < 1e-3 {
            format!("{}", mantissa.round())
        } else {
            format!("{mantissa:.1}")
        };
        let k = k as i64;
        if (-2..=3).contains(&k) {
            // plain numbers near 1: 0.01 … 5000
            let value = mantissa * 10f64.powi(k as i32);
            let digits = (-k).max(0) as usize + usize::from(m.contains('.'));
            format!("{value:.digits$}")
        } else {
            format!("{m}e{k}")
        }
    } else if v.abs() <= 1e-9 * span {
        // A tick at 0 computed as 2.2e-16 by the axis arithmetic.
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-2 {
        format!("{v:.1e}")
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Widens the x or y range so that one unit has the same length in pixels on both axes (the
/// plotting area is what [`draw_figure`]'s chart builder leaves: margin, title, label areas).
fn equal_aspect<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    xr: (f64, f64),
    yr: (f64, f64),
    title_size: u32,
    (x_area, y_area): (u32, u32),
) -> Result<((f64, f64), (f64, f64))>
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    let (_, text_h) = area
        .estimate_text_size(&fig.title, &(FONT, title_size).into_text_style(area))
        .map_err(plot_error)?;
    let title_h = text_h as f64 + 2.0 * (text_h as f64 / 2.0).min(5.0);
    let plot_w = w as f64 - 24.0 - y_area as f64;
    let plot_h = h as f64 - 24.0 - title_h - x_area as f64;
    if plot_w <= 1.0 || plot_h <= 1.0 {
        return Ok((xr, yr));
    }
    let (sx, sy) = ((xr.1 - xr.0) / plot_w, (yr.1 - yr.0) / plot_h);
    Ok(if sx > sy {
        let half = 0.5 * sx * plot_h;
        let mid = 0.5 * (yr.0 + yr.1);
        (xr, (mid - half, mid + half))
    } else {
        let half = 0.5 * sy * plot_w;
        let mid = 0.5 * (xr.0 + xr.1);
        ((mid - half, mid + half), yr)
    })
}

/// Markers of one shape at (x, y, radius in px), with one legend entry.
fn draw_markers<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<TickedAxis, TickedAxis>>,
    points: &[(f64, f64, i32)],
    shape: MarkerShape,
    filled: bool,
    color: RGBColor,
    label: &str,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    if points.is_empty() {
        return Ok(());
    }
    let style = if filled {
        color.filled()
    } else {
        color.stroke_width(2)
    };
    let line = color.stroke_width(2);
    let closed = |r: i32, corners: &[(i32, i32)]| {
        let mut path: Vec<(i32, i32)> = corners.iter().map(|&(a, b)| (a * r, b * r)).collect();
        path.push(path[0]);
        path
    };
    // The same element built at data coordinates (the markers) and at pixels (the legend).
    macro_rules! series {
        (|$c:ident, $r:ident| $body:expr) => {{
            let ann = chart
                .draw_series(points.iter().map(|&(x, y, $r)| {
                    let $c = (x, y);
                    $body
                }))
                .map_err(plot_error)?;
            if !label.is_empty() {
                ann.label(label.to_string()).legend(move |(x, y)| {
                    let ($c, $r): ((i32, i32), i32) = ((x + 9, y), 5);
                    $body
                });
            }
        }};
    }
    match shape {
        MarkerShape::Circle => series!(|c, r| Circle::new(c, r, style)),
        MarkerShape::Square if filled => {
            series!(|c, r| EmptyElement::at(c) + Rectangle::new([(-r, -r), (r, r)], style))
        }
        MarkerShape::Square => series!(|c, r| EmptyElement::at(c)
            + PathElement::new(closed(r, &[(-1, -1), (1, -1), (1, 1), (-1, 1)]), line)),
        MarkerShape::Triangle if filled => series!(|c, r| TriangleMarker::new(c, r + 1, style)),
        MarkerShape::Triangle => series!(|c, r| EmptyElement::at(c)
            + PathElement::new(closed(r + 1, &[(0, -1), (1, 1), (-1, 1)]), line)),
        MarkerShape::Diamond if filled => series!(|c, r| EmptyElement::at(c)
            + Polygon::new(
                vec![(0, -r - 1), (r + 1, 0), (0, r + 1), (-r - 1, 0)],
                style
            )),
        MarkerShape::Diamond => series!(|c, r| EmptyElement::at(c)
            + PathElement::new(closed(r + 1, &[(0, -1), (1, 0), (0, 1), (-1, 0)]), line)),
        MarkerShape::Cross => series!(|c, r| Cross::new(c, r, line)),
        MarkerShape::Plus => series!(|c, r| EmptyElement::at(c)
            + PathElement::new(vec![(-r, 0), (r, 0)], line)
            + PathElement::new(vec![(0, -r), (0, r)], line)),
    }
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (xr, yr) = (
        resolve_range(
            fig.x_range,
            data_extent(fig, |p| p.0, fig.log_x),
            fig.log_x,
            "x range",
        )?,
        resolve_range(
            fig.y_range,
            data_extent(fig, |p| p.1, fig.log_y),
            fig.log_y,
            "y range",
        )?,
    );
    let (w, _) = area.dim_in_pixel();
    let title_size = (w as f64 / 45.0).clamp(14.0, 26.0) as u32;
    let label_size = (w as f64 / 60.0).clamp(12.0, 20.0) as u32;
    let (log_x, log_y) = (fig.log_x, fig.log_y);
    // The y label area holds the widest tick label plus the rotated axis title beside it, so
    // neither overlaps the other (≈ 0.6 em per character of DejaVu Sans).
    let y_area_for = |axis: &TickedAxis, yr: (f64, f64)| {
        let widest = axis
            .major
            .iter()
            .map(|v| tick_label(*v, log_y, yr.1 - yr.0).chars().count())
            .max()
            .unwrap_or(1) as f64;
        (label_size as f64 * (0.62 * widest + 2.6)).ceil() as u32
    };
    let x_area = (label_size as f64 * 3.2).ceil() as u32;
    let y_area = y_area_for(&ticked(yr.0, yr.1, log_y), yr);
    let (xr, yr) = if fig.equal_aspect {
        equal_aspect(area, fig, xr, yr, title_size, (x_area, y_area))?
    } else {
        (xr, yr)
    };
    let (x_axis, y_axis) = (ticked(xr.0, xr.1, log_x), ticked(yr.0, yr.1, log_y));
    let y_area = y_area_for(&y_axis, yr).max(if fig.equal_aspect { y_area } else { 0 });
    let mut chart = ChartBuilder::on(area)
        .caption(&fig.title, (FONT, title_size))
        .margin(12)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x_axis, y_axis)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .label_style((FONT, label_size))
        .axis_desc_style((FONT, label_size + 2))
        .x_label_formatter(&|v| tick_label(*v, log_x, xr.1 - xr.0))
        .y_label_formatter(&|v| tick_label(*v, log_y, yr.1 - yr.0))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(plot_error)?;

    for (index, vline) in fig.vlines.iter().enumerate() {
        let Some(x) = axis_value(vline.x, log_x) else {
            continue;
        };
        if x < xr.0 || x > xr.1 {
            continue;
        }
        let color = vline.color.to_plotters();
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x, yr.0), (x, yr.1)],
                color.stroke_width(1),
            )))
            .map_err(plot_error)?;
        // Stagger labels over four heights so neighbouring lines do not print on each other.
        let y_text = yr.1 - (0.02 + 0.045 * (index % 4) as f64) * (yr.1 - yr.0);
        chart
            .draw_series(std::iter::once(Text::new(
                vline.label.clone(),
                (x + 0.006 * (xr.1 - xr.0), y_text),
                (FONT, label_size).into_font().color(&color),
            )))
            .map_err(plot_error)?;
    }

    for series in &fig.series {
        let color = series.color.to_plotters();
        let mapped: Vec<Option<(f64, f64)>> = series
            .points
            .iter()
            .map(|&(x, y)| Some((axis_value(x, log_x)?, axis_value(y, log_y)?)))
            .collect();
        let legend_drawn = match series.style {
            SeriesStyle::Line | SeriesStyle::Dashed => {
                // Split the polyline at undrawable points so no false segment joins the gap.
                // Values outside the y range (deep dips on a log axis) are clamped to its edge:
                // plotters does not clip lines to the plotting area.
                let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
                for p in &mapped {
                    match p {
                        Some((x, y)) => runs
                            .last_mut()
                            .expect("runs is never empty")
                            .push((x.clamp(xr.0, xr.1), y.clamp(yr.0, yr.1))),
                        None => runs.push(Vec::new()),
                    }
                }
                // Thick polylines get mitred joins that spike at sharp V-shaped dips (aperture
                // zeros on a log axis): dense series are drawn 1 px wide, which has no joins.
                let width = if series.points.len() > 200 { 1 } else { 2 };
                let mut first = true;
                let dashed = series.style == SeriesStyle::Dashed;
                for run in runs.into_iter().filter(|r| !r.is_empty()) {
                    let ann = if dashed {
                        chart.draw_series(DashedLineSeries::new(
                            run,
                            8,
                            5,
                            color.stroke_width(width),
                        ))
                    } else {
                        chart.draw_series(LineSeries::new(run, color.stroke_width(width)))
                    }
                    .map_err(plot_error)?;
                    if first && !series.label.is_empty() {
                        ann.label(series.label.clone()).legend(move |(x, y)| {
                            // a 24 px sample: dashes of 6 px for a dashed series, solid otherwise
                            let (dash, gap) = if dashed { (6, 4) } else { (100, 1) };
                            plotters::element::DashedPathElement::new(
                                vec![(x, y), (x + 24, y)],
                                dash,
                                gap,
                                color.stroke_width(2),
                            )
                        });
                        first = false;
                    }
                }
                !first
            }
            SeriesStyle::Marker { .. } => false,
            SeriesStyle::Points => {
                let radii = series.point_radii.as_ref();
                let circles: Vec<Circle<(f64, f64), i32>> = mapped
                    .iter()
                    .enumerate()
                    .filter_map(|(i, p)| {
                        let r = radii.and_then(|r| r.get(i)).copied().unwrap_or(3.0);
                        let r = if r.is_finite() {
                            r.clamp(0.5, 40.0)
                        } else {
                            3.0
                        };
                        p.filter(|&(x, y)| x >= xr.0 && x <= xr.1 && y >= yr.0 && y <= yr.1)
                            .map(|p| Circle::new(p, r.round() as i32, color.filled()))
                    })
                    .collect();
                let any = !circles.is_empty();
                let ann = chart.draw_series(circles).map_err(plot_error)?;
                if any && !series.label.is_empty() {
                    ann.label(series.label.clone())
                        .legend(move |(x, y)| Circle::new((x + 9, y), 4, color.filled()));
                }
                any
            }
        };
        if let SeriesStyle::Marker { shape, filled } = series.style {
            let points: Vec<(f64, f64, i32)> = mapped
                .iter()
                .enumerate()
                .filter_map(|(i, p)| {
                    let r = series
                        .point_radii
                        .as_ref()
                        .and_then(|r| r.get(i))
                        .copied()
                        .filter(|r| r.is_finite())
                        .unwrap_or(5.0)
                        .clamp(1.0, 40.0);
                    p.filter(|&(x, y)| x >= xr.0 && x <= xr.1 && y >= yr.0 && y <= yr.1)
                        .map(|(x, y)| (x, y, r.round() as i32))
                })
                .collect();
            draw_markers(&mut chart, &points, shape, filled, color, &series.label)?;
        }
        let _ = legend_drawn;
    }
    if fig.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .label_font((FONT, label_size))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(plot_error)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Figure {
        let mut fig = Figure::new("test", "θ (deg)", "|S|²");
        fig.log_y = true;
        fig.series.push(Series::line(
            "a",
            (0..100)
                .map(|i| (i as f64, 10f64.powf(i as f64 / 20.0)))
                .collect(),
            palette(0),
        ));
        let mut pts = Series::points(
            "b",
            vec![(10.0, 5.0), (20.0, -1.0), (30.0, 50.0)],
            palette(1),
        );
        pts.point_radii = Some(vec![2.0, 3.0, 8.0]);
        fig.series.push(pts);
        fig.vlines.push(VLine {
            x: 50.0,
            label: "rainbow".into(),
            color: palette(3),
        });
        fig
    }

    #[test]
    fn renders_png_and_svg() {
        let png = render(&sample(), ImageFormat::Png).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let svg = String::from_utf8(render(&sample(), ImageFormat::Svg).unwrap()).unwrap();
        assert!(svg.contains("<svg") && svg.contains("rainbow"));
    }

    #[test]
    fn log_axes_tick_at_whole_decades_with_readable_labels() {
        // 1e-14 … 1: a tick every 2 decades, no 1.58e-1-like labels
        let (major, _) = axis_ticks(-14.2, 0.3, true);
        assert!(major.iter().all(|v| v.fract() == 0.0), "{major:?}");
        assert!(major.len() >= 5 && major.len() <= 9, "{major:?}");
        // 1e-3 … 1e1: every decade, 2…9 × 10^k as light lines
        let (major, minor) = axis_ticks(-3.0, 1.0, true);
        assert_eq!(major, vec![-3.0, -2.0, -1.0, 0.0, 1.0]);
        assert!(minor.contains(&2f64.log10()));
        // less than two decades: 1-2-5
        let (major, _) = axis_ticks(-1.2, -0.2, true);
        let labels: Vec<String> = major.iter().map(|v| tick_label(*v, true, 1.0)).collect();
        assert_eq!(labels, vec!["0.1", "0.2", "0.5"]);
        let (major, _) = axis_ticks(0.03f64.log10(), 0.09f64.log10(), true);
        let labels: Vec<String> = major.iter().map(|v| tick_label(*v, true, 0.5)).collect();
        assert_eq!(labels[0], "0.03");
        assert_eq!(labels.len(), 7);
        assert_eq!(tick_label(-6.0, true, 10.0), "1e-6");
        assert_eq!(tick_label(0.0, true, 10.0), "1");
        assert_eq!(tick_label(-2.0, true, 10.0), "0.01");
        assert_eq!(tick_label(3.0, true, 10.0), "1000");
        assert_eq!(tick_label(5f64.log10() + 4.0, true, 10.0), "5e4");
        // linear: 1-2-5 steps
        let (major, _) = axis_ticks(0.0, 5.0, false);
        assert_eq!(major, vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        let (major, _) = axis_ticks(80.0, 172.8, false);
        assert_eq!(major.first(), Some(&80.0));
        assert!(major.len() <= 10);
    }

    #[test]
    fn grid_and_errors() {
        let figs = vec![sample(), sample(), sample()];
        let png = render_grid(&figs, 2, (1200, 800), ImageFormat::Png).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        assert!(render_grid(&[], 1, (100, 100), ImageFormat::Png).is_err());
        assert!(format_from_path(Path::new("a.jpg")).is_err());
        assert_eq!(
            format_from_path(Path::new("a.SVG")).unwrap(),
            ImageFormat::Svg
        );
        let mut bad = sample();
        bad.y_range = Some((-1.0, 10.0));
        assert!(render(&bad, ImageFormat::Png).is_err());
    }
}
