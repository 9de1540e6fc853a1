//! What `glare crosstalk` and `glare calibrate` present: the matrix file written, the report
//! (JSON) and its text tables; and reading a matrix from a matrix file or a truth file.

use super::transfer::{MatrixRecord, MatrixReport, TransferMatrix};
use crate::error::{GlareError, Result};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

impl TransferMatrix {
    /// Writes the matrix file that `glare correct` reads (temporary file + rename).
    pub fn write_file(&self, path: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(&self.record())
            .map_err(|e| GlareError::serialize(path.display().to_string(), e))?;
        crate::report::write_atomic(path, text.as_bytes())
    }

    /// The matrix of a matrix file, or of a truth file of `glare render` (its
    /// `transfer_matrix` key), with the file's name as its origin.
    pub fn from_matrix_or_truth_file(path: &Path) -> Result<(Self, String)> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| GlareError::Io {
            path: name.clone(),
            message: format!("reading matrix file: {e}"),
        })?;
        let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| GlareError::Parse {
            path: name.clone(),
            line: e.line(),
            message: format!("{e} (a matrix file or a truth file of `glare render`)"),
        })?;
        let inner = v.get("transfer_matrix").map(|m| m.to_string());
        let m = Self::from_json_str(inner.as_deref().unwrap_or(&text), &name)?;
        Ok((m, name))
    }
}

impl<C: Serialize> MatrixReport<C> {
    /// The report of `matrix`, after writing its matrix file to `out` when given.
    pub fn write(
        matrix: &TransferMatrix,
        out: Option<&Path>,
        calibration: Option<C>,
        model: String,
        elapsed_s: f64,
    ) -> Result<Self> {
        if let Some(path) = out {
            matrix.write_file(path)?;
        }
        Ok(MatrixReport {
            matrix: matrix.record(),
            matrix_file: out.map(|p| p.display().to_string()),
            calibration,
            model,
            elapsed_s,
        })
    }

    /// The text of the report: T raw and normalised, C, the condition numbers with the two
    /// worst-separated lights, the matrix file and the model.
    pub fn table(&self) -> String {
        let r: &MatrixRecord = &self.matrix;
        let mut out = String::new();
        let mut table = |title: &str, cols: &[String], names: &[String], m: &[Vec<f64>]| {
            let _ = write!(out, "\n{title}\n{:>10}", "");
            for c in cols {
                let _ = write!(out, " {c:>12}");
            }
            out.push('\n');
            for (n, row) in names.iter().zip(m) {
                let _ = write!(out, "{n:>10}");
                for v in row {
                    let _ = write!(out, " {v:>12.5e}");
                }
                out.push('\n');
            }
        };
        let (lights, channels) = (&r.lights, &r.channels);
        let t_title = "transfer T (rows: channels, columns: lights), raw:";
        table(t_title, lights, channels, &r.transfer);
        let n_title = "transfer_normalized (each column's largest entry = 1):";
        table(n_title, lights, channels, &r.transfer_normalized);
        let c_title = format!(
            "correction C ({:?}; rows: lights, columns: channels):",
            r.correction_method
        );
        table(&c_title, channels, lights, &r.correction);
        let _ = writeln!(
            out,
            "\ncondition number {:.4} (raw T: {:.4e}); worst-separated lights: {} and {}",
            r.condition_number, r.condition_number_raw, r.overlap.lights[0], r.overlap.lights[1]
        );
        if let Some(path) = &self.matrix_file {
            let _ = writeln!(out, "matrix file: {path}");
        }
        let _ = writeln!(out, "model: {}  ({:.3} s)", self.model, self.elapsed_s);
        out
    }
}
