//! The study file (TOML): what a figure shows, with the paper rig as defaults.

use crate::error::{GlareError, Result};
use crate::scene::limits;
use serde::Deserialize;

/// Highest Debye order a study may image (the per-order images cost one quadrature each).
pub const MAX_STUDY_ORDER: usize = 50;

/// At most this many panels in one study.
pub const MAX_PANELS: usize = 48;

/// A study of glare-point images, one panel per θ0.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Base name of the outputs (`NAME.png`, `NAME.json`).
    pub name: String,
    /// Figure title (default: the name).
    #[serde(default)]
    pub title: Option<String>,
    #[serde(default = "default_diameter")]
    pub diameter_mm: f64,
    /// Vacuum wavelength (nm).
    pub wavelength_nm: f64,
    /// Index models (see `glare index --list`); the paper rig: water (IAPWS) in air at 20 °C.
    #[serde(default = "default_medium")]
    pub medium: String,
    #[serde(default = "default_surrounding")]
    pub surrounding: String,
    #[serde(default = "default_temperature")]
    pub temperature_c: f64,
    /// Lens half-aperture angle b/l (degrees).
    #[serde(default = "default_half_aperture")]
    pub half_aperture_deg: f64,
    /// Debye orders drawn in every panel (beside the total Mie image), unless a panel overrides.
    #[serde(default = "default_orders")]
    pub orders: Vec<usize>,
    /// Orders imaged for attribution and ranking in addition to the drawn ones.
    #[serde(default = "default_attribution_orders")]
    pub attribution_orders: Vec<usize>,
    #[serde(default)]
    pub w: WGridSpec,
    /// Quadrature tolerance (intensity error relative to the total image's peak).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Peaks of the total image below this fraction of its largest value are not reported.
    #[serde(default = "default_peak_floor")]
    pub peak_floor: f64,
    /// Only the highest maximum within this distance in w is a peak (merges aperture sidelobes).
    #[serde(default = "default_peak_separation")]
    pub peak_separation: f64,
    /// An order is visible when its image peak is ≥ this fraction of the panel's brightest order peak.
    #[serde(default = "default_visibility")]
    pub visibility_threshold: f64,
    /// Plot layout: panels per row, pixel size, decades of the log axis below the largest value.
    #[serde(default = "default_columns")]
    pub columns: usize,
    #[serde(default = "default_plot_size")]
    pub plot_size: (u32, u32),
    #[serde(default = "default_decades")]
    pub decades: f64,
    /// Curves are drawn as their running maximum over ± this in w (default π/(x·b/l), one
    /// aperture-sidelobe period; 0 draws the raw image).
    #[serde(default)]
    pub envelope_w: Option<f64>,
    /// One y axis for all panels (compare intensities between panels, as in paper Fig. 18).
    #[serde(default)]
    pub shared_y: bool,
    pub panel: Vec<PanelSpec>,
}

/// One panel.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelSpec {
    /// Scattering angle of the light (degrees, 0…180).
    pub theta0_deg: f64,
    /// Panel label (default a, b, c …).
    #[serde(default)]
    pub label: Option<String>,
    /// Orders drawn in this panel (default: the study's `orders`).
    #[serde(default)]
    pub orders: Option<Vec<usize>>,
}

/// The w grid start…stop by step.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WGridSpec {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
}

impl Default for WGridSpec {
    fn default() -> Self {
        WGridSpec {
            start: -1.2,
            stop: 1.2,
            step: 0.0024,
        }
    }
}

impl WGridSpec {
    /// The grid points (validated by [`crate::glare::w_grid`]).
    pub fn grid(&self) -> Result<Vec<f64>> {
        let w =
            crate::glare::w_grid(self.start, self.stop, self.step).map_err(|e| rename(e, "w"))?;
        if w.len() < 3 || w.len() > 100_000 {
            return Err(GlareError::invalid(
                "w",
                format!("{} points", w.len()),
                "3 … 100000 points (start:stop:step)",
            ));
        }
        Ok(w)
    }
}

fn rename(e: GlareError, prefix: &str) -> GlareError {
    match e {
        GlareError::InvalidInput {
            field,
            value,
            allowed,
        } => GlareError::InvalidInput {
            field: format!("{prefix}.{}", field.trim_start_matches("w ")),
            value,
            allowed,
        },
        other => other,
    }
}

fn default_diameter() -> f64 {
    crate::scene::paper::DIAMETER_MM
}
fn default_medium() -> String {
    "water-iapws".into()
}
fn default_surrounding() -> String {
    "air".into()
}
fn default_temperature() -> f64 {
    crate::scene::paper::TEMPERATURE_C
}
fn default_half_aperture() -> f64 {
    crate::scene::paper::HALF_APERTURE_DEG
}
fn default_orders() -> Vec<usize> {
    vec![0, 1, 2, 3]
}
fn default_attribution_orders() -> Vec<usize> {
    (0..=7).collect()
}
fn default_tolerance() -> f64 {
    crate::glare::DEFAULT_IMAGE_TOLERANCE
}
fn default_peak_floor() -> f64 {
    crate::glare::REPORTED_PEAK_FLOOR
}
fn default_peak_separation() -> f64 {
    crate::glare::STUDY_PEAK_SEPARATION
}
fn default_visibility() -> f64 {
    1e-3
}
fn default_columns() -> usize {
    2
}
fn default_plot_size() -> (u32, u32) {
    (1600, 1500)
}
fn default_decades() -> f64 {
    6.0
}

fn check_orders(field: &str, orders: &[usize], allow_empty: bool) -> Result<()> {
    crate::scene::limits::image_orders(field, orders, allow_empty)
}

impl StudyFile {
    /// A study with every default (the paper rig) and one panel per angle in `theta0_deg`.
    pub fn with_defaults(name: &str, wavelength_nm: f64, theta0_deg: &[f64]) -> Self {
        StudyFile {
            name: name.to_string(),
            title: None,
            diameter_mm: default_diameter(),
            wavelength_nm,
            medium: default_medium(),
            surrounding: default_surrounding(),
            temperature_c: default_temperature(),
            half_aperture_deg: default_half_aperture(),
            orders: default_orders(),
            attribution_orders: default_attribution_orders(),
            w: WGridSpec::default(),
            tolerance: default_tolerance(),
            peak_floor: default_peak_floor(),
            peak_separation: default_peak_separation(),
            visibility_threshold: default_visibility(),
            columns: default_columns(),
            plot_size: default_plot_size(),
            decades: default_decades(),
            envelope_w: None,
            shared_y: false,
            panel: theta0_deg
                .iter()
                .map(|&t| PanelSpec {
                    theta0_deg: t,
                    label: None,
                    orders: None,
                })
                .collect(),
        }
    }

    /// Reads, parses and validates a study file; errors name the path.
    pub fn load(path: &std::path::Path) -> Result<Self> {
        let text = crate::scene::read_text(path, "study file")?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates a study. `source` names it in errors (e.g. the file path).
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self> {
        let study: StudyFile = toml::from_str(text).map_err(|e| GlareError::InvalidInput {
            field: format!("study file {source}"),
            value: e.message().to_string(),
            allowed: format!(
                "a study TOML file (fields: name, wavelength_nm, [[panel]] theta0_deg …){}",
                e.span()
                    .map(|s| format!("; at byte {}", s.start))
                    .unwrap_or_default()
            ),
        })?;
        study.validate()?;
        Ok(study)
    }

    /// Checks every field; errors name it.
    pub fn validate(&self) -> Result<()> {
        let name_ok = !self.name.is_empty()
            && self.name.len() <= 100
            && self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
            && !self.name.starts_with('.');
        if !name_ok {
            return Err(GlareError::invalid(
                "name",
                &self.name,
                "1–100 characters of A–Z a–z 0–9 _ - . (a file base name), not starting with '.'",
            ));
        }
        // the media are resolved (and a csv: table read) once, by the run, not here
        limits::diameter_mm("diameter_mm", self.diameter_mm)?;
        limits::wavelength_nm("wavelength_nm", self.wavelength_nm)?;
        limits::temperature_c("temperature_c", self.temperature_c)?;
        crate::scene::check_model_name(&self.medium, self.temperature_c)?;
        crate::scene::check_model_name(&self.surrounding, self.temperature_c)?;
        limits::half_aperture_deg("half_aperture_deg", self.half_aperture_deg)?;
        check_orders("orders", &self.orders, true)?;
        check_orders("attribution_orders", &self.attribution_orders, true)?;
        if self.orders.is_empty() && self.attribution_orders.is_empty() {
            return Err(GlareError::invalid(
                "orders",
                "[] (and attribution_orders = [])",
                "at least one Debye order to image, e.g. orders = [0, 1, 2, 3]",
            ));
        }
        self.w.grid()?;
        limits::relative_tolerance("tolerance", self.tolerance)?;
        limits::peak_floor("peak_floor", self.peak_floor)?;
        limits::peak_separation("peak_separation", self.peak_separation)?;
        limits::visibility_threshold("visibility_threshold", self.visibility_threshold)?;
        if !(1..=8).contains(&self.columns) {
            return Err(GlareError::invalid(
                "columns",
                self.columns,
                "1 … 8 panels per row",
            ));
        }
        let (pw, ph) = self.plot_size;
        if !(200..=8000).contains(&pw) || !(200..=8000).contains(&ph) {
            return Err(GlareError::invalid(
                "plot_size",
                format!("[{pw}, {ph}]"),
                "[width, height] in pixels, 200 … 8000 each",
            ));
        }
        if !(self.decades.is_finite() && self.decades >= 1.0 && self.decades <= 16.0) {
            return Err(GlareError::invalid(
                "decades",
                self.decades,
                "1 … 16 decades",
            ));
        }
        if let Some(e) = self.envelope_w {
            if !(e.is_finite() && (0.0..=0.5).contains(&e)) {
                return Err(GlareError::invalid(
                    "envelope_w",
                    e,
                    "a half-width in w in [0, 0.5]",
                ));
            }
        }
        if self.panel.is_empty() || self.panel.len() > MAX_PANELS {
            return Err(GlareError::invalid(
                "panel",
                format!("{} panels", self.panel.len()),
                format!("1 … {MAX_PANELS} [[panel]] tables, each with theta0_deg"),
            ));
        }
        for (i, p) in self.panel.iter().enumerate() {
            limits::azimuth_deg(&format!("panel[{i}].theta0_deg"), p.theta0_deg)?;
            if let Some(orders) = &p.orders {
                check_orders(&format!("panel[{i}].orders"), orders, true)?;
            }
        }
        Ok(())
    }

    /// Drawn orders ∪ attribution orders, sorted, without repeats.
    pub fn imaged_orders(&self, shown: &[usize]) -> Vec<usize> {
        let mut all: Vec<usize> = shown
            .iter()
            .chain(&self.attribution_orders)
            .copied()
            .collect();
        all.sort_unstable();
        all.dedup();
        all
    }
}
