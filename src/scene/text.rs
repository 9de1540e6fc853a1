//! The text forms a user types for one value (command line, bindings): complex indices, angle
//! lists and ranges, order lists, comma lists, `LO:HI` pairs. Each parser names the field in
//! its error and says what is allowed.

use super::limits;
use crate::error::{require_in_range, GlareError, Result};
use num_complex::Complex64;

/// Parses `1.3317`, `1.3317+1e-8i`, `1.5+1i`, `0.75-0i` (also `j` for i).
pub fn complex(field: &str, text: &str) -> Result<Complex64> {
    let t: String = text.trim().replace('j', "i").replace(' ', "");
    let bad = || GlareError::invalid(field, text, "a complex number like 1.3317 or 1.3317+1e-8i");
    let number = |s: &str| s.parse::<f64>().map_err(|_| bad());
    let (re, im) = match t.strip_suffix('i') {
        None => (number(&t)?, 0.0),
        Some(body) => {
            // Split at the last sign that is not part of an exponent.
            let bytes = body.as_bytes();
            let split = (1..bytes.len())
                .rev()
                .find(|&i| matches!(bytes[i], b'+' | b'-') && !matches!(bytes[i - 1], b'e' | b'E'));
            let (re, im_text) = match split {
                Some(i) => (number(&body[..i])?, &body[i..]),
                None => (0.0, body),
            };
            let im = match im_text {
                "" | "+" => 1.0,
                "-" => -1.0,
                s => number(s)?,
            };
            (re, im)
        }
    };
    if !re.is_finite() || !im.is_finite() {
        return Err(bad());
    }
    Ok(Complex64::new(re, im))
}

/// Parses an angle list in degrees: `a,b,c` or `start:stop:step` (inclusive of stop when it falls
/// on the grid) or a mix `0,10:20:5`. Every angle must lie in 0…180.
pub fn angles(field: &str, text: &str) -> Result<Vec<f64>> {
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        if part.contains(':') {
            let fields: Vec<&str> = part.split(':').collect();
            if fields.len() != 3 {
                return Err(GlareError::invalid(
                    field,
                    part,
                    "start:stop:step, e.g. 90:150:0.01",
                ));
            }
            let num = |s: &str| -> Result<f64> {
                s.trim()
                    .parse()
                    .map_err(|_| GlareError::invalid(field, part, "start:stop:step with numbers"))
            };
            let (start, stop, step) = (num(fields[0])?, num(fields[1])?, num(fields[2])?);
            out.extend(range_inclusive(field, start, stop, step)?);
        } else {
            let v: f64 = part.parse().map_err(|_| {
                GlareError::invalid(
                    field,
                    part,
                    "a number of degrees, a,b,c list or start:stop:step",
                )
            })?;
            out.push(v);
        }
    }
    if out.is_empty() {
        return Err(GlareError::invalid(field, text, "at least one angle"));
    }
    for &a in &out {
        require_in_range(field, a, 0.0, 180.0)?;
    }
    Ok(out)
}

/// start, start+step, … up to stop (stop included when within 1e-9 of a grid point), at most
/// [`limits::MAX_GRID_POINTS`] values.
pub fn range_inclusive(field: &str, start: f64, stop: f64, step: f64) -> Result<Vec<f64>> {
    limits::grid(field, start, stop, step, limits::MAX_GRID_POINTS)
}

/// One number, or `start:stop:step` ([`range_inclusive`]); e.g. `1.25` or `1.0:1.4:0.05`.
pub fn grid_or_value(field: &str, text: &str) -> Result<Vec<f64>> {
    let allowed = "one number or start:stop:step, e.g. 1.25 or 1.0:1.4:0.05";
    let num = |s: &str| -> Result<f64> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| GlareError::invalid(field, text, allowed))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(GlareError::invalid(field, text, allowed))
        }
    };
    match text.split(':').collect::<Vec<_>>()[..] {
        [one] => Ok(vec![num(one)?]),
        [a, b, c] => range_inclusive(field, num(a)?, num(b)?, num(c)?),
        _ => Err(GlareError::invalid(field, text, allowed)),
    }
}

/// `0,1,2,3`, `0:7`, `0,2:4` → sorted distinct orders p, each ≤ `max_order`, at least one.
pub fn orders(field: &str, text: &str, max_order: usize) -> Result<Vec<usize>> {
    let allowed = format!("orders p as a,b,c list or lo:hi range, 0 ≤ p ≤ {max_order}");
    let out = order_items(field, text, &allowed)?;
    if out.last().is_some_and(|&p| p > max_order) {
        return Err(GlareError::invalid(field, text, allowed));
    }
    Ok(out)
}

/// Orders as `a,b,c` and/or inclusive `lo:hi` ranges, sorted and distinct, without an upper
/// limit (the caller checks it, e.g. [`super::limits::image_orders`]).
pub fn order_list(field: &str, text: &str) -> Result<Vec<usize>> {
    order_items(
        field,
        text,
        "orders p ≥ 0 as an a,b,c list and/or lo:hi ranges, e.g. 0,2,3 or 0:7",
    )
}

fn order_items(field: &str, text: &str, allowed: &str) -> Result<Vec<usize>> {
    let bad = || GlareError::invalid(field, text, allowed);
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (lo, hi) = part.split_once(':').unwrap_or((part, part));
        let lo: usize = lo.trim().parse().map_err(|_| bad())?;
        let hi: usize = hi.trim().parse().map_err(|_| bad())?;
        // a range is refused before it is expanded, so `0:99999999999` costs nothing
        if lo > hi || hi - lo > 10_000 {
            return Err(bad());
        }
        out.extend(lo..=hi);
    }
    if out.is_empty() {
        return Err(GlareError::invalid(field, text, "at least one order p"));
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

/// A comma-separated list of values, e.g. `1e3,1e4`; `allowed` is what the error says is allowed.
pub fn list<T: std::str::FromStr>(field: &str, text: &str, allowed: &str) -> Result<Vec<T>> {
    text.split(',')
        .map(|s| {
            s.trim()
                .parse::<T>()
                .map_err(|_| GlareError::invalid(field, text, allowed))
        })
        .collect()
}

/// `name=path`, or a bare `path` named by its file stem (`--lights`, `--light`): e.g.
/// `red=spectra/red_632.csv` or `spectra/red_632.csv` (name `red_632`).
pub fn named_path(field: &str, text: &str) -> Result<(String, std::path::PathBuf)> {
    let (name, path) = match text.split_once('=') {
        Some((n, p)) => (n.trim().to_string(), std::path::PathBuf::from(p.trim())),
        None => {
            let p = std::path::PathBuf::from(text.trim());
            let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned());
            (stem.unwrap_or_default(), p)
        }
    };
    if name.is_empty() || path.as_os_str().is_empty() {
        let allowed = "name=path or a file path (a non-empty name and path, e.g. red=red_632.csv)";
        return Err(GlareError::invalid(field, text, allowed));
    }
    Ok((name, path))
}

/// `LO:HI` as two numbers, e.g. `-4:3`.
pub fn lo_hi(field: &str, text: &str) -> Result<(f64, f64)> {
    let bad = || GlareError::invalid(field, text, "LO:HI, e.g. -8:6");
    let nums: Vec<f64> = list(field, &text.replace(':', ","), "").map_err(|_| bad())?;
    match nums[..] {
        [lo, hi] => Ok((lo, hi)),
        _ => Err(bad()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn complex_forms() {
        let c = |t: &str| complex("m", t).unwrap();
        assert_eq!(c("1.3317"), Complex64::new(1.3317, 0.0));
        assert_eq!(c("1.3317+1e-8i"), Complex64::new(1.3317, 1e-8));
        assert_eq!(c("10+10i"), Complex64::new(10.0, 10.0));
        assert_eq!(c("1.5-1i"), Complex64::new(1.5, -1.0));
        assert_eq!(c("1e-3+2e-5i"), Complex64::new(1e-3, 2e-5));
        assert_eq!(c("1.5+i"), Complex64::new(1.5, 1.0));
        assert_eq!(c("0.75-i"), Complex64::new(0.75, -1.0));
        assert_eq!(c("2j"), Complex64::new(0.0, 2.0));
        assert_eq!(c("i"), Complex64::new(0.0, 1.0));
        assert_eq!(c(" 1.33 + 1e-9 i "), Complex64::new(1.33, 1e-9));
        for bad in ["abc", "nan", "inf", "1.3+nani", "", "1.3+xi"] {
            let e = complex("m", bad).unwrap_err().to_string();
            assert!(
                e.contains("m") && e.contains("complex number"),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn angle_forms() {
        assert_eq!(angles("a", "0,90,180").unwrap(), vec![0.0, 90.0, 180.0]);
        assert_eq!(angles("a", "90:150:0.01").unwrap().len(), 6001);
        assert_eq!(
            angles("a", "0, 10:20:5").unwrap(),
            vec![0.0, 10.0, 15.0, 20.0]
        );
        for bad in ["", "190", "10:5:1", "1:2", "x", "-1", "0:180:0"] {
            let e = angles("angles", bad).unwrap_err().to_string();
            assert!(e.contains("angles"), "{bad}: {e}");
        }
    }

    #[test]
    fn one_value_or_a_grid() {
        assert_eq!(grid_or_value("aspect", " 1.25 ").unwrap(), vec![1.25]);
        let g = grid_or_value("aspect", "1.0:1.4:0.05").unwrap();
        assert_eq!(g.len(), 9);
        assert!((g[8] - 1.4).abs() < 1e-12, "{g:?}");
        assert_eq!(grid_or_value("rotation", "0 : 180 : 90").unwrap().len(), 3);
        for bad in ["", "x", "1:2", "1:2:3:4", "nan", "inf", "1:2:x"] {
            let e = grid_or_value("--aspect", bad).unwrap_err().to_string();
            assert!(e.contains(&format!("--aspect = {bad}:")), "{bad}: {e}");
            assert!(e.contains("start:stop:step"), "{bad}: {e}");
        }
        // the grid's own limits name the part that is wrong
        for (bad, part) in [("0:1:0", "--aspect step"), ("2:1:0.1", "--aspect stop")] {
            let e = grid_or_value("--aspect", bad).unwrap_err().to_string();
            assert!(e.contains(part), "{bad}: {e}");
        }
    }

    #[test]
    fn order_lists() {
        let o = |t: &str| orders("orders", t, 1000);
        assert_eq!(o("0,1,2,3").unwrap(), vec![0, 1, 2, 3]);
        assert_eq!(o("3, 0:2,2").unwrap(), vec![0, 1, 2, 3]);
        assert_eq!(o("1000").unwrap(), vec![1000]);
        for bad in ["", " , ", "5:2", "-1", "1001", "a", "1:x"] {
            let e = o(bad).unwrap_err().to_string();
            assert!(e.contains("orders"), "{bad}: {e}");
        }
    }

    #[test]
    fn lists_and_pairs() {
        assert_eq!(list::<f64>("x", "1e3, 1e4", "x").unwrap(), vec![1e3, 1e4]);
        assert_eq!(list::<u32>("p", "2,3", "p").unwrap(), vec![2, 3]);
        assert!(list::<u32>("p", "2,-3", "p").is_err());
        assert_eq!(lo_hi("z", "-4:3").unwrap(), (-4.0, 3.0));
        for bad in ["1", "1:2:3", "a:b", ""] {
            let e = lo_hi("z-window", bad).unwrap_err().to_string();
            assert!(e.contains(&format!("z-window = {bad}:")), "{e}");
        }
    }
}
