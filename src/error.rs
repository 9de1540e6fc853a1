//! Typed errors: every message names the field, the value and what is allowed.

use thiserror::Error;

/// The error type of the whole library. The CLI prints it as one line and exits with status 2.
#[derive(Debug, Error)]
pub enum GlareError {
    /// A numeric or named input outside its documented domain.
    #[error("invalid {field} = {value}: {allowed}")]
    InvalidInput {
        field: String,
        value: String,
        allowed: String,
    },
    /// A model asked for outside the range its publication covers.
    #[error("{model}: {field} = {value} is outside the model's range {range}")]
    OutOfRange {
        model: String,
        field: String,
        value: String,
        range: String,
    },
    /// A file that could not be parsed; `line` is 1-based.
    #[error("{path}, line {line}: {message}")]
    Parse {
        path: String,
        line: usize,
        message: String,
    },
    /// I/O with the path that failed.
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    /// A typed result that could not be turned into JSON (not a file error: nothing was written).
    #[error("{what}: cannot serialise to JSON: {message}")]
    Serialize { what: String, message: String },
    /// A computation that could not reach its tolerance.
    #[error("{what} did not converge: {detail}")]
    NoConvergence { what: String, detail: String },
    /// A result that came out NaN or ±∞ (refused rather than written as a number or as null).
    #[error("non-finite {field} = {value}: {detail}")]
    NonFinite {
        field: String,
        value: String,
        detail: String,
    },
    /// A plot that could not be drawn or encoded (not a file error: nothing was written).
    #[error("plot {what}: {message}")]
    Plot { what: String, message: String },
}

pub type Result<T> = std::result::Result<T, GlareError>;

impl GlareError {
    /// Shorthand for [`GlareError::Serialize`] of `what`.
    pub fn serialize(what: impl Into<String>, error: impl std::fmt::Display) -> Self {
        GlareError::Serialize {
            what: what.into(),
            message: error.to_string(),
        }
    }

    /// Shorthand for [`GlareError::InvalidInput`].
    pub fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        GlareError::InvalidInput {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

impl GlareError {
    /// Shorthand for [`GlareError::NonFinite`].
    pub fn non_finite(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        detail: impl Into<String>,
    ) -> Self {
        GlareError::NonFinite {
            field: field.into(),
            value: value.to_string(),
            detail: detail.into(),
        }
    }
}

/// Returns an error unless `value` is finite.
pub fn require_finite(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(GlareError::invalid(field, value, "a finite number"))
    }
}

/// Returns an error unless `value` is finite and > 0.
pub fn require_positive(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(GlareError::invalid(field, value, "a finite number > 0"))
    }
}

/// Returns an error unless `lo <= value <= hi`.
pub fn require_in_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(GlareError::invalid(
            field,
            value,
            format!("a number in [{lo}, {hi}]"),
        ))
    }
}
