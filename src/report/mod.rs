//! Reports: typed results turned into Markdown, JSON and plots.
//!
//! Every number a report shows was computed by the library and carried in a typed result
//! ([`crate::study::SceneResult`], [`crate::study::StudyResult`], sweep records); this module
//! only lays them out. It builds bytes; [`write_atomic`] is the one way the library writes a
//! file (temporary sibling + rename, so an interrupted run never leaves a half-written file).

pub mod convergence;
pub mod debye;
pub mod dispersion;
pub mod figures;
mod finite;
pub mod image;
pub mod index;
pub mod mie;
pub mod models;
pub mod orders;
pub mod plan;
pub mod rainbow;
mod scene;
pub mod study;
pub mod sweep;

pub use finite::first_non_finite;
pub use scene::{
    scene_json, scene_markdown, scene_plots, scene_summary, visible_list, write_scene_report,
    WrittenReport,
};

use crate::error::{GlareError, Result};
use std::path::Path;

/// A named file a report produces (a plot), not yet written.
#[derive(Debug, Clone)]
pub struct Artifact {
    /// File name inside the output directory.
    pub name: String,
    pub bytes: Vec<u8>,
}

/// File-name stem from a light's name: ASCII letters and digits, the rest `_`.
pub fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect()
}

/// Refuses a result holding a NaN or ∞ (serde_json would write it as null and hide the
/// failure); the error names where it is. `what` names the result.
pub fn require_finite<T: serde::Serialize + ?Sized>(value: &T, what: &str) -> Result<()> {
    match first_non_finite(value) {
        None => Ok(()),
        Some(path) => Err(GlareError::non_finite(
            format!("{what} {}", path.trim_start_matches('$')),
            "NaN or ∞",
            "refused (it would be written as null)",
        )),
    }
}

/// A typed result as a JSON value (its object keys sorted, the order the CLI prints), refused
/// if it holds a NaN or ∞; `what` names the result in the error.
pub fn json_value<T: serde::Serialize + ?Sized>(
    value: &T,
    what: &str,
) -> Result<serde_json::Value> {
    require_finite(value, what)?;
    serde_json::to_value(value).map_err(|e| crate::GlareError::serialize(what, e))
}

/// Writes a file through a temporary sibling and a rename, so no half-written file is left.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |p: &Path, e: std::io::Error| GlareError::Io {
        path: p.display().to_string(),
        message: e.to_string(),
    };
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    }
    let file_name = path
        .file_name()
        .ok_or_else(|| GlareError::invalid("output path", path.display(), "a file path"))?;
    let tmp = path.with_file_name(format!(
        ".{}.tmp-{}",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes).map_err(|e| io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(path, e)
    })
}

/// `v` with at most two decimals and no trailing zeros (96.49980881 → "96.5").
pub fn short_number(v: f64) -> String {
    format!("{v:.2}")
        .trim_end_matches('0')
        .trim_end_matches('.')
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_result_with_a_nan_is_refused_naming_where() {
        let err = require_finite(&vec![1.0, f64::NAN], "sweep point").unwrap_err();
        assert!(err.to_string().contains("sweep point [1]"), "{err}");
        assert!(require_finite(&vec![1.0, 2.0], "x").is_ok());
    }

    #[test]
    fn atomic_write_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub").join("f.txt");
        write_atomic(&path, b"hello").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"hello");
        let names: Vec<_> = std::fs::read_dir(path.parent().unwrap())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1);
        assert_eq!(file_stem("Red LED"), "red_led");
        assert_eq!(short_number(96.49980881), "96.5");
    }
}
