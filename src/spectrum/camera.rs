//! Camera channel sensitivities S_k(λ) and lens transmittance (paper section 2.3, Fig. 3).

use super::{csv, SpectralCurve};
use crate::error::{GlareError, Result};
use std::path::Path;

/// The spectral sensitivities S_k(λ) of a camera's channels (paper Eq. 5: colour filter ×
/// sensor responsivity), any number of channels, each with a name. Each curve is
/// piecewise-linear and zero outside its grid, like every [`SpectralCurve`].
#[derive(Debug, Clone, PartialEq)]
pub struct CameraResponse {
    channels: Vec<String>,
    curves: Vec<SpectralCurve>,
}

impl CameraResponse {
    /// A camera from named channel curves (names non-empty and unique, at least one channel).
    pub fn new(channels: Vec<(String, SpectralCurve)>) -> Result<Self> {
        if channels.is_empty() {
            return Err(GlareError::invalid(
                "camera channels",
                0,
                "at least one channel",
            ));
        }
        for (i, (name, _)) in channels.iter().enumerate() {
            if name.trim().is_empty() {
                return Err(GlareError::invalid(
                    format!("camera channel name [{i}]"),
                    format!("{name:?}"),
                    "a non-empty name",
                ));
            }
            if channels[..i].iter().any(|(n, _)| n == name) {
                return Err(GlareError::invalid(
                    "camera channel name",
                    name,
                    "unique channel names",
                ));
            }
        }
        let (channels, curves) = channels.into_iter().unzip();
        Ok(CameraResponse { channels, curves })
    }

    /// Parses a table `wavelength_nm,R,G,B` (any number of channels; the header names are the
    /// channel names, in the order of the frames' channels). Separators `,` `;` tab or spaces;
    /// `#` starts a comment. Zero sensitivity is allowed; negative values, non-increasing
    /// wavelengths and a missing header are errors with the 1-based line number. A channel that
    /// is zero everywhere is an error (it could never be used to separate lights).
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self> {
        let table = csv::parse_table(text, source, "camera sensitivity")?;
        let mut channels = Vec::with_capacity(table.names.len());
        for (name, values) in table.names.into_iter().zip(table.columns) {
            if values.iter().all(|&v| v == 0.0) {
                return Err(GlareError::invalid(
                    format!("camera channel {name} in {source}"),
                    "all zeros",
                    "a sensitivity that is > 0 somewhere",
                ));
            }
            let curve = SpectralCurve::new(table.wavelengths_nm.clone(), values)?;
            channels.push((name, curve));
        }
        CameraResponse::new(channels)
    }

    /// Reads a camera table from a file (see [`CameraResponse::from_csv_str`]).
    pub fn from_csv_file(path: &Path) -> Result<Self> {
        let text = read_text(path)?;
        Self::from_csv_str(&text, &path.display().to_string())
    }

    /// Channel names, in order.
    pub fn channels(&self) -> &[String] {
        &self.channels
    }

    /// The sensitivity curve of channel `k`.
    pub fn curve(&self, k: usize) -> &SpectralCurve {
        &self.curves[k]
    }

    /// Number of channels.
    pub fn len(&self) -> usize {
        self.channels.len()
    }

    /// Always false (a camera has at least one channel); for clippy's `len` convention.
    pub fn is_empty(&self) -> bool {
        self.channels.is_empty()
    }
}

/// Parses a lens (or filter) transmittance table `wavelength_nm,transmittance` with values in
/// [0, 1] (paper Fig. 3: the objective lens multiplies every channel). Percent tables (0–100)
/// are rejected with a hint to divide by 100. Zero outside its wavelength range, like every
/// curve: a lens table must cover the LED bands.
pub fn transmittance_from_csv_str(text: &str, source: &str) -> Result<SpectralCurve> {
    let curve = SpectralCurve::from_csv_str(text, source)?;
    check_transmittance(&curve, source)?;
    Ok(curve)
}

/// Reads a transmittance table from a file (see [`transmittance_from_csv_str`]).
pub fn transmittance_from_csv_file(path: &Path) -> Result<SpectralCurve> {
    let text = read_text(path)?;
    transmittance_from_csv_str(&text, &path.display().to_string())
}

fn check_transmittance(curve: &SpectralCurve, source: &str) -> Result<()> {
    for (l, v) in curve.wavelengths_nm().iter().zip(curve.values()) {
        if *v > 1.0 {
            let hint = if *v <= 100.0 {
                " (a percent table? divide by 100)"
            } else {
                ""
            };
            return Err(GlareError::invalid(
                format!("transmittance at {l} nm in {source}"),
                v,
                format!("a fraction in [0, 1]{hint}"),
            ));
        }
    }
    Ok(())
}

fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| GlareError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}
