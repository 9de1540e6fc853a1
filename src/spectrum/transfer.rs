//! The transfer matrix T from lights to camera channels and its correction C (paper Eqs. 11–13).
//!
//! `t_ki` is the response of channel k to light i (paper Eq. 11): rows are channels, columns are
//! lights. A recorded pixel is `I = T·l` (Eq. 12) and the single-light images are `l = C·I` with
//! `C = T⁻¹` (Eq. 13), or the least-squares pseudo-inverse `C = (TᵀT)⁻¹Tᵀ` when there are more
//! channels than lights.
//!
//! **Scale.** A raw T from spectra (ASC) is in units of SPD × sensitivity × nm, one from
//! calibration frames (ISC) in counts of the calibration recordings; neither scale means anything
//! for a recording made with other LED currents. [`TransferMatrix::normalized`] scales every
//! column so that its largest entry is 1. Correcting with its inverse gives each light's image in
//! the counts of that light's own brightest channel: a pixel lit by light i alone with counts
//! `I_k = t̂_ki·l_i` comes out as `l_i` = its value in the brightest channel. ASC and ISC matrices
//! are on this same scale and so interchangeable; `glare correct` uses it.
//!
//! **Conditioning.** The 2-norm condition number κ = σ_max/σ_min of the normalised matrix bounds
//! how much the correction amplifies noise and errors in T. Above [`ILL_CONDITIONED`] a warning
//! names the two lights whose columns overlap most: the two largest components of the right
//! singular vector of σ_min, i.e. the combination of lights the camera cannot tell apart.
//! A numerically singular T (κ > [`SINGULAR`]) is an error naming them.

use crate::error::{GlareError, Result};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::{integrate_product, CameraResponse, SpectralCurve};

/// Condition number above which the correction is reported as ill-conditioned (a warning).
pub const ILL_CONDITIONED: f64 = 1e3;
/// Condition number above which T is treated as singular (an error).
pub const SINGULAR: f64 = 1e12;

/// The `format` key of a matrix file.
pub const MATRIX_FORMAT: &str = "glare-transfer-matrix";

/// How C was obtained from the normalised T.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CorrectionMethod {
    /// C = T⁻¹ (as many channels as lights; paper Eq. 13).
    Inverse,
    /// C = (TᵀT)⁻¹Tᵀ, the least-squares solution (more channels than lights).
    PseudoInverse,
}

/// The pair of lights the camera separates worst.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Overlap {
    /// The two lights with the largest weights in the weakest combination.
    pub lights: [String; 2],
    /// |components| of the right singular vector of the smallest singular value, per light.
    pub weights: Vec<f64>,
}

/// T (raw and normalised), its correction C and its conditioning, with light and channel names.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferMatrix {
    lights: Vec<String>,
    channels: Vec<String>,
    raw: Vec<Vec<f64>>,
    column_max: Vec<f64>,
    normalized: Vec<Vec<f64>>,
    correction: Vec<Vec<f64>>,
    method: CorrectionMethod,
    singular_values: Vec<f64>,
    condition_number: f64,
    condition_number_raw: f64,
    overlap: Overlap,
    warnings: Vec<String>,
    source: Value,
}

impl TransferMatrix {
    /// From a raw T (`raw[k][i]`: channel k, light i) with its light and channel names and a
    /// free-form `source` (how T was obtained, kept in the matrix file). Errors: shapes that do
    /// not match the names, duplicate or empty names, non-finite entries, a light no channel sees
    /// (column maximum ≤ 0), fewer channels than lights, a singular T. Negative entries (possible
    /// in ISC after dark subtraction) are kept with a warning.
    pub fn from_raw(
        lights: Vec<String>,
        channels: Vec<String>,
        raw: Vec<Vec<f64>>,
        source: Value,
    ) -> Result<Self> {
        check_names("light", &lights)?;
        check_names("channel", &channels)?;
        let (k, n) = (channels.len(), lights.len());
        if k < n {
            return Err(GlareError::invalid(
                "transfer matrix shape",
                format!("{n} lights, {k} channels"),
                "at least as many camera channels as lights (n lights cannot be separated from fewer channels)",
            ));
        }
        if raw.len() != k || raw.iter().any(|row| row.len() != n) {
            return Err(GlareError::invalid(
                "transfer matrix shape",
                format!(
                    "{} rows of lengths {:?}",
                    raw.len(),
                    raw.iter().map(Vec::len).collect::<Vec<_>>()
                ),
                format!(
                    "{k} rows (channels {}) of {n} entries (lights {})",
                    channels.join(","),
                    lights.join(",")
                ),
            ));
        }
        let mut warnings = Vec::new();
        for (ki, row) in raw.iter().enumerate() {
            for (i, &t) in row.iter().enumerate() {
                if !t.is_finite() {
                    return Err(GlareError::invalid(
                        format!("transfer[{}][{}]", channels[ki], lights[i]),
                        t,
                        "a finite number",
                    ));
                }
                if t < 0.0 {
                    warnings.push(format!(
                        "transfer[{}][{}] = {t:.4e} < 0: a channel cannot respond negatively to a light; check the dark level",
                        channels[ki], lights[i]
                    ));
                }
            }
        }
        let column_max: Vec<f64> = (0..n)
            .map(|i| {
                raw.iter()
                    .map(|row| row[i])
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect();
        for (i, &m) in column_max.iter().enumerate() {
            if m <= 0.0 {
                return Err(GlareError::invalid(
                    format!("transfer column of light {}", lights[i]),
                    format!("largest entry {m}"),
                    "a light that at least one channel sees (> 0)",
                ));
            }
        }
        let normalized: Vec<Vec<f64>> = raw
            .iter()
            .map(|row| row.iter().zip(&column_max).map(|(t, m)| t / m).collect())
            .collect();

        let tn = DMatrix::from_fn(k, n, |r, c| normalized[r][c]);
        let svd = tn.clone().svd(true, true);
        let sv: Vec<f64> = svd.singular_values.iter().copied().collect();
        let smax = sv.iter().copied().fold(0.0, f64::max);
        let (imin, smin) = sv
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |a, (i, s)| if s < a.1 { (i, s) } else { a },
            );
        let condition_number = if smin > 0.0 {
            smax / smin
        } else {
            f64::INFINITY
        };
        let v_t = svd.v_t.as_ref().expect("SVD computed with V");
        let weights: Vec<f64> = (0..n).map(|c| v_t[(imin, c)].abs()).collect();
        let overlap = overlap_pair(&lights, &weights);
        let pair = format!("{} and {}", overlap.lights[0], overlap.lights[1]);
        if condition_number.is_nan() || condition_number > SINGULAR {
            return Err(GlareError::invalid(
                "transfer matrix",
                format!("condition number {condition_number:.3e}"),
                format!(
                    "a matrix that can be inverted: lights {pair} overlap (the camera channels \
                     cannot tell them apart; use LEDs further apart in wavelength or another camera)"
                ),
            ));
        }
        if condition_number > ILL_CONDITIONED {
            warnings.push(format!(
                "ill-conditioned transfer matrix (condition number {condition_number:.3e} > {ILL_CONDITIONED:.0e}): \
                 lights {pair} overlap; the correction amplifies noise and errors in T up to {condition_number:.1e}×"
            ));
        }
        let raw_m = DMatrix::from_fn(k, n, |r, c| raw[r][c]);
        let rsv = raw_m.singular_values();
        let rmin = rsv.iter().copied().fold(f64::INFINITY, f64::min);
        let condition_number_raw = rsv.iter().copied().fold(0.0, f64::max) / rmin;
        // C = V Σ⁻¹ Uᵀ: the inverse for square T, the least-squares pseudo-inverse otherwise.
        let c = svd
            .pseudo_inverse(0.0)
            .map_err(|e| GlareError::invalid("transfer matrix", e, "an invertible matrix"))?;
        let correction = (0..n)
            .map(|r| (0..k).map(|col| c[(r, col)]).collect())
            .collect();
        let method = if k == n {
            CorrectionMethod::Inverse
        } else {
            CorrectionMethod::PseudoInverse
        };
        Ok(TransferMatrix {
            lights,
            channels,
            raw,
            column_max,
            normalized,
            correction,
            method,
            singular_values: sv,
            condition_number,
            condition_number_raw,
            overlap,
            warnings,
            source,
        })
    }

    /// ASC (paper Eqs. 11–13): `t_ki = ∫ L_i(λ) S_k(λ) T_lens(λ) dλ`, integrated exactly for the
    /// piecewise-linear curves (zero outside each curve's range). `lights` are (name, SPD).
    pub fn from_spectra(
        lights: &[(String, SpectralCurve)],
        camera: &CameraResponse,
        lens: Option<&SpectralCurve>,
        source: Value,
    ) -> Result<Self> {
        let mut raw = vec![vec![0.0; lights.len()]; camera.len()];
        for (k, row) in raw.iter_mut().enumerate() {
            for (i, (_, spd)) in lights.iter().enumerate() {
                let mut curves = vec![spd, camera.curve(k)];
                curves.extend(lens);
                // disjoint supports: this channel does not see this light at all
                row[i] = integrate_product(&curves).unwrap_or(0.0);
            }
        }
        Self::from_raw(
            lights.iter().map(|(n, _)| n.clone()).collect(),
            camera.channels().to_vec(),
            raw,
            source,
        )
    }

    /// Light names (columns of T, rows of C).
    pub fn lights(&self) -> &[String] {
        &self.lights
    }
    /// Channel names (rows of T, columns of C), in the order of the frames' channels.
    pub fn channels(&self) -> &[String] {
        &self.channels
    }
    /// Raw T, `[channel][light]`.
    pub fn raw(&self) -> &[Vec<f64>] {
        &self.raw
    }
    /// Largest entry of each raw column (the normalisation factors).
    pub fn column_max(&self) -> &[f64] {
        &self.column_max
    }
    /// T with each column scaled to a largest entry of 1, `[channel][light]`.
    pub fn normalized(&self) -> &[Vec<f64>] {
        &self.normalized
    }
    /// C, the (pseudo-)inverse of the normalised T, `[light][channel]`.
    pub fn correction(&self) -> &[Vec<f64>] {
        &self.correction
    }
    /// Inverse or pseudo-inverse.
    pub fn method(&self) -> CorrectionMethod {
        self.method
    }
    /// Singular values of the normalised T, descending.
    pub fn singular_values(&self) -> &[f64] {
        &self.singular_values
    }
    /// 2-norm condition number of the normalised T.
    pub fn condition_number(&self) -> f64 {
        self.condition_number
    }
    /// 2-norm condition number of the raw T (depends on the arbitrary column scales).
    pub fn condition_number_raw(&self) -> f64 {
        self.condition_number_raw
    }
    /// The pair of lights the camera separates worst.
    pub fn overlap(&self) -> &Overlap {
        &self.overlap
    }
    /// Warnings (ill-conditioning, negative entries).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
    /// How T was obtained (free-form JSON kept in the matrix file).
    pub fn source(&self) -> &Value {
        &self.source
    }

    /// Index of light `name`; the error lists the matrix's lights.
    pub fn light_index(&self, name: &str) -> Result<usize> {
        self.lights.iter().position(|l| l == name).ok_or_else(|| {
            GlareError::invalid(
                "light",
                name,
                format!("one of the matrix's lights: {}", self.lights.join(", ")),
            )
        })
    }

    /// The recorded channels of a pixel with single-light intensities `l` (normalised scale):
    /// `I = T̂·l` (paper Eq. 12).
    pub fn mix(&self, l: &[f64]) -> Vec<f64> {
        self.normalized
            .iter()
            .map(|row| row.iter().zip(l).map(|(t, x)| t * x).sum())
            .collect()
    }

    /// The single-light intensities of a pixel with channel values `i`: `l = C·I` (paper Eq. 13).
    pub fn apply(&self, i: &[f64]) -> Vec<f64> {
        self.correction
            .iter()
            .map(|row| row.iter().zip(i).map(|(c, x)| c * x).sum())
            .collect()
    }

    /// The matrix file (JSON): `format`, `lights`, `channels`, `transfer` (raw),
    /// `transfer_normalized`, `correction`, `correction_method`, `condition_number`, and the
    /// diagnostics.
    pub fn to_json(&self) -> Value {
        serde_json::to_value(self.record()).expect("a matrix record serialises")
    }

    /// The matrix file as a typed record (what [`TransferMatrix::to_json`] writes).
    pub fn record(&self) -> MatrixRecord {
        MatrixRecord {
            format: MATRIX_FORMAT.to_string(),
            version: 1,
            lights: self.lights.clone(),
            channels: self.channels.clone(),
            transfer: self.raw.clone(),
            transfer_normalized: self.normalized.clone(),
            column_max: self.column_max.clone(),
            correction: self.correction.clone(),
            correction_method: self.method,
            correction_note: match self.method {
                CorrectionMethod::Inverse => {
                    "C = inverse of transfer_normalized (paper Eq. 13)".to_string()
                }
                CorrectionMethod::PseudoInverse => format!(
                    "C = least-squares pseudo-inverse (TᵀT)⁻¹Tᵀ of transfer_normalized: {} channels > {} lights",
                    self.channels.len(),
                    self.lights.len()
                ),
            },
            condition_number: self.condition_number,
            condition_number_raw: self.condition_number_raw,
            singular_values: self.singular_values.clone(),
            overlap: self.overlap.clone(),
            warnings: self.warnings.clone(),
            source: self.source.clone(),
        }
    }

    /// An error when `max` is given and the condition number exceeds it, naming the two lights
    /// that overlap (the default limits are [`ILL_CONDITIONED`], a warning, and [`SINGULAR`]).
    pub fn check_condition(&self, max: Option<f64>) -> Result<()> {
        let Some(max) = max else { return Ok(()) };
        crate::error::require_positive("--max-condition", max)?;
        if self.condition_number > max {
            let o = &self.overlap;
            return Err(GlareError::invalid(
                "transfer matrix",
                format!("condition number {:.3e}", self.condition_number),
                format!(
                    "at most --max-condition {max}: lights {} and {} overlap",
                    o.lights[0], o.lights[1]
                ),
            ));
        }
        Ok(())
    }

    /// ASC from files: `lights` are (name, LED spectrum CSV), `camera` the channel
    /// sensitivities CSV, `lens` an optional transmittance CSV. The files are named in the
    /// matrix's `source` ([`AscSource`]).
    pub fn from_spectrum_files(
        lights: &[(String, std::path::PathBuf)],
        camera: &std::path::Path,
        lens: Option<&std::path::Path>,
    ) -> Result<Self> {
        let curves = lights
            .iter()
            .map(|(n, p)| Ok((n.clone(), SpectralCurve::from_csv_file(p)?)))
            .collect::<Result<Vec<_>>>()?;
        let response = CameraResponse::from_csv_file(camera)?;
        let lens_curve = lens.map(super::transmittance_from_csv_file).transpose()?;
        let source = AscSource {
            method: "ASC".into(),
            light_files: lights
                .iter()
                .map(|(_, p)| p.display().to_string())
                .collect(),
            camera: camera.display().to_string(),
            lens: lens.map(|p| p.display().to_string()),
        };
        let source = serde_json::to_value(source).expect("an ASC source serialises");
        Self::from_spectra(&curves, &response, lens_curve.as_ref(), source)
    }

    /// The model line of an ASC matrix (with or without a lens curve).
    pub fn asc_model(lens: bool) -> String {
        format!(
            "ASC (paper Eqs. 11–13): t_ki = ∫ L_i S_k{} dλ, exact for piecewise-linear curves (zero outside each table)",
            if lens { " T_lens" } else { "" }
        )
    }

    /// Reads a matrix file written by [`TransferMatrix::to_json`] (or any JSON with `lights`,
    /// `channels` and `transfer`): T is rebuilt from `transfer`, and a stored
    /// `transfer_normalized` or `correction` must agree with it (an edited file is an error
    /// rather than a silent mismatch). `source` names the file in errors.
    pub fn from_json_str(text: &str, source: &str) -> Result<Self> {
        let file: MatrixFile = serde_json::from_str(text).map_err(|e| GlareError::Parse {
            path: source.to_string(),
            line: e.line(),
            message: format!(
                "{e} (a matrix file has `lights`, `channels` and `transfer`, as written by `glare crosstalk --out` or `glare calibrate --out`)"
            ),
        })?;
        if let Some(format) = &file.format {
            if format != MATRIX_FORMAT {
                return Err(GlareError::invalid(
                    format!("format in {source}"),
                    format,
                    format!("\"{MATRIX_FORMAT}\""),
                ));
            }
        }
        let m = Self::from_raw(file.lights, file.channels, file.transfer, file.source)
            .map_err(|e| in_file(e, source))?;
        let check = |name: &str, stored: &Option<Vec<Vec<f64>>>, ours: &[Vec<f64>]| -> Result<()> {
            let Some(stored) = stored else { return Ok(()) };
            let scale = ours.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
            let same = stored.len() == ours.len()
                && stored.iter().zip(ours).all(|(a, b)| {
                    a.len() == b.len()
                        && a.iter()
                            .zip(b)
                            .all(|(x, y)| (x - y).abs() <= 1e-9 * scale.max(1.0))
                });
            if same {
                Ok(())
            } else {
                Err(GlareError::invalid(
                    format!("{name} in {source}"),
                    "values that differ from those computed from `transfer`",
                    format!("the {name} of `transfer` (was the file edited? delete `{name}` to recompute it)"),
                ))
            }
        };
        check(
            "transfer_normalized",
            &file.transfer_normalized,
            &m.normalized,
        )?;
        check("correction", &file.correction, &m.correction)?;
        Ok(m)
    }

    /// Reads a matrix file.
    pub fn from_json_file(path: &std::path::Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| GlareError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_json_str(&text, &path.display().to_string())
    }
}

/// The matrix file `glare crosstalk --out` and `glare calibrate --out` write and `glare
/// correct` reads (see [`TransferMatrix::record`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MatrixRecord {
    /// [`MATRIX_FORMAT`].
    pub format: String,
    pub version: u32,
    /// Light names (columns of T, rows of C).
    pub lights: Vec<String>,
    /// Channel names (rows of T, columns of C).
    pub channels: Vec<String>,
    /// Raw T, `[channel][light]`.
    pub transfer: Vec<Vec<f64>>,
    /// T with each column scaled to a largest entry of 1.
    pub transfer_normalized: Vec<Vec<f64>>,
    /// The normalisation factors (largest raw entry per light).
    pub column_max: Vec<f64>,
    /// C, `[light][channel]`.
    pub correction: Vec<Vec<f64>>,
    pub correction_method: CorrectionMethod,
    /// How C was obtained, in words (states the pseudo-inverse).
    pub correction_note: String,
    /// 2-norm condition number of `transfer_normalized`.
    pub condition_number: f64,
    pub condition_number_raw: f64,
    pub singular_values: Vec<f64>,
    pub overlap: Overlap,
    pub warnings: Vec<String>,
    /// How T was obtained ([`AscSource`] for ASC; the calibration for ISC).
    pub source: Value,
}

/// The `source` of an ASC matrix: the files it was integrated from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AscSource {
    /// "ASC".
    pub method: String,
    /// The LED spectra, in the order of the lights.
    pub light_files: Vec<String>,
    pub camera: String,
    pub lens: Option<String>,
}

/// What `glare crosstalk` and `glare calibrate` print as JSON: the matrix file's keys, where
/// it was written, per-light details `C` (ISC: the calibration of each light), the model and
/// the elapsed time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MatrixReport<C = ()> {
    #[serde(flatten)]
    pub matrix: MatrixRecord,
    /// The matrix file written (`--out`), if any.
    pub matrix_file: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calibration: Option<C>,
    pub model: String,
    pub elapsed_s: f64,
}

#[derive(Deserialize)]
struct MatrixFile {
    #[serde(default)]
    format: Option<String>,
    lights: Vec<String>,
    channels: Vec<String>,
    transfer: Vec<Vec<f64>>,
    #[serde(default)]
    transfer_normalized: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    correction: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    source: Value,
}

fn in_file(e: GlareError, source: &str) -> GlareError {
    match e {
        GlareError::InvalidInput {
            field,
            value,
            allowed,
        } => GlareError::InvalidInput {
            field: format!("{field} in {source}"),
            value,
            allowed,
        },
        other => other,
    }
}

fn check_names(what: &str, names: &[String]) -> Result<()> {
    if names.is_empty() {
        return Err(GlareError::invalid(
            format!("{what} names"),
            "none",
            format!("at least one {what}"),
        ));
    }
    for (i, name) in names.iter().enumerate() {
        if name.trim().is_empty() {
            return Err(GlareError::invalid(
                format!("{what} name [{i}]"),
                format!("{name:?}"),
                "a non-empty name",
            ));
        }
        if names[..i].contains(name) {
            return Err(GlareError::invalid(
                format!("{what} name"),
                name,
                format!("unique {what} names"),
            ));
        }
    }
    Ok(())
}

fn overlap_pair(lights: &[String], weights: &[f64]) -> Overlap {
    let mut order: Vec<usize> = (0..lights.len()).collect();
    order.sort_by(|&a, &b| weights[b].total_cmp(&weights[a]));
    let first = lights[order[0]].clone();
    let second = order
        .get(1)
        .map(|&i| lights[i].clone())
        .unwrap_or_else(|| first.clone());
    Overlap {
        lights: [first, second],
        weights: weights.to_vec(),
    }
}
