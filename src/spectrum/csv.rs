//! CSV text → [`SpectralCurve`], with 1-based line numbers in every error.

use super::SpectralCurve;
use crate::error::{GlareError, Result};

fn parse_error(source: &str, line: usize, message: impl Into<String>) -> GlareError {
    GlareError::Parse {
        path: source.to_string(),
        line,
        message: message.into(),
    }
}

/// Splits a data line on `,` `;` tabs or runs of spaces.
fn fields(line: &str) -> Vec<&str> {
    line.split([',', ';', '\t', ' '])
        .map(str::trim)
        .filter(|f| !f.is_empty())
        .collect()
}

pub(super) fn parse(text: &str, source: &str) -> Result<SpectralCurve> {
    let mut wavelengths = Vec::new();
    let mut values = Vec::new();
    let mut header_allowed = true;
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let f = fields(line);
        let parsed: Vec<Option<f64>> = f.iter().map(|s| s.parse::<f64>().ok()).collect();
        if header_allowed && parsed.iter().any(Option::is_none) && wavelengths.is_empty() {
            // one header line (e.g. `wavelength_nm,value`) before the data
            header_allowed = false;
            continue;
        }
        header_allowed = false;
        if f.len() != 2 {
            return Err(parse_error(
                source,
                line_no,
                format!(
                    "expected 2 columns (wavelength_nm, value), found {}: {raw:?}",
                    f.len()
                ),
            ));
        }
        let (Some(l), Some(v)) = (parsed[0], parsed[1]) else {
            return Err(parse_error(
                source,
                line_no,
                format!("not a number pair: {raw:?}"),
            ));
        };
        if !(l.is_finite() && l > 0.0) {
            return Err(parse_error(
                source,
                line_no,
                format!("wavelength {l} nm: must be finite and > 0"),
            ));
        }
        if !v.is_finite() || v < 0.0 {
            return Err(parse_error(
                source,
                line_no,
                format!("value {v} at {l} nm: spectral values must be finite and >= 0"),
            ));
        }
        if let Some(&last) = wavelengths.last() {
            if l <= last {
                return Err(parse_error(
                    source,
                    line_no,
                    format!("wavelength {l} nm not greater than the previous {last} nm (must increase strictly)"),
                ));
            }
        }
        wavelengths.push(l);
        values.push(v);
    }
    if wavelengths.len() < 2 {
        return Err(parse_error(
            source,
            text.lines().count().max(1),
            format!(
                "{} data lines; a spectrum needs at least 2",
                wavelengths.len()
            ),
        ));
    }
    SpectralCurve::new(wavelengths, values)
}

/// A table `wavelength_nm,<name>,<name>…` with a mandatory header naming its columns.
pub(super) struct Table {
    pub names: Vec<String>,
    pub wavelengths_nm: Vec<f64>,
    /// One column of values per name.
    pub columns: Vec<Vec<f64>>,
}

/// Parses a multi-column spectral table (camera channel sensitivities): one header line whose
/// first field is the wavelength column and whose other fields name the value columns, then
/// rows of numbers. The same separators and comments as [`parse`]; wavelengths > 0 and strictly
/// increasing, values finite and ≥ 0; errors carry 1-based line numbers.
pub(super) fn parse_table(text: &str, source: &str, what: &str) -> Result<Table> {
    let mut names: Option<Vec<String>> = None;
    let mut wavelengths = Vec::new();
    let mut columns: Vec<Vec<f64>> = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let f = fields(line);
        let Some(names) = names.as_ref() else {
            if f.iter().all(|s| s.parse::<f64>().is_ok()) {
                return Err(parse_error(
                    source,
                    line_no,
                    format!(
                        "a {what} table needs a header line first, e.g. `wavelength_nm,R,G,B` \
                         (the names become the channel names); found numbers: {raw:?}"
                    ),
                ));
            }
            if f.len() < 2 {
                return Err(parse_error(
                    source,
                    line_no,
                    format!(
                        "header {raw:?}: needs the wavelength column and at least one named column"
                    ),
                ));
            }
            let mut seen: Vec<String> = Vec::new();
            for name in &f[1..] {
                if seen.iter().any(|s| s == name) {
                    return Err(parse_error(
                        source,
                        line_no,
                        format!("header names column {name:?} twice; names must be unique"),
                    ));
                }
                seen.push(name.to_string());
            }
            columns = vec![Vec::new(); seen.len()];
            names = Some(seen);
            continue;
        };
        if f.len() != names.len() + 1 {
            return Err(parse_error(
                source,
                line_no,
                format!(
                    "expected {} columns (wavelength_nm, {}), found {}: {raw:?}",
                    names.len() + 1,
                    names.join(", "),
                    f.len()
                ),
            ));
        }
        let mut row = Vec::with_capacity(f.len());
        for (col, s) in f.iter().enumerate() {
            let Ok(v) = s.parse::<f64>() else {
                return Err(parse_error(
                    source,
                    line_no,
                    format!("field {} ({:?}) is not a number: {raw:?}", col + 1, s),
                ));
            };
            row.push(v);
        }
        let l = row[0];
        if !(l.is_finite() && l > 0.0) {
            return Err(parse_error(
                source,
                line_no,
                format!("wavelength {l} nm: must be finite and > 0"),
            ));
        }
        if let Some(&last) = wavelengths.last() {
            if l <= last {
                return Err(parse_error(
                    source,
                    line_no,
                    format!("wavelength {l} nm not greater than the previous {last} nm (must increase strictly)"),
                ));
            }
        }
        for (name, &v) in names.iter().zip(&row[1..]) {
            if !v.is_finite() || v < 0.0 {
                return Err(parse_error(
                    source,
                    line_no,
                    format!("{name} = {v} at {l} nm: {what} values must be finite and >= 0"),
                ));
            }
        }
        wavelengths.push(l);
        for (column, &v) in columns.iter_mut().zip(&row[1..]) {
            column.push(v);
        }
    }
    let Some(names) = names else {
        return Err(parse_error(
            source,
            text.lines().count().max(1),
            format!("empty {what} table: expected a header `wavelength_nm,R,G,B` and data rows"),
        ));
    };
    if wavelengths.len() < 2 {
        return Err(parse_error(
            source,
            text.lines().count().max(1),
            format!(
                "{} data lines; a {what} table needs at least 2",
                wavelengths.len()
            ),
        ));
    }
    Ok(Table {
        names,
        wavelengths_nm: wavelengths,
        columns,
    })
}
