//! Shared CLI pieces: medium arguments, angle lists, complex numbers, JSON output, atomic writes.

use anyhow::{bail, Result};
use clap::Args;
use glare::medium::{self, RelativeIndexValue};
use glare::GlareError;
use num_complex::Complex64;
use serde_json::Value;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// Where a lateral light stands besides its azimuth: elevation Φ and side (PHYSICS.md "Rig
/// geometry"); the scattering angle is then `cos Θ = cos θ cos Φ`.
#[derive(Args, Debug, Clone)]
pub struct LightArgs {
    /// Elevation Φ of the light above the horizontal plane, degrees (−90…90).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub elevation: f64,
    /// Side of the camera axis the light stands on: right (+u) or left.
    #[arg(long, default_value = "right")]
    pub side: String,
}

impl LightArgs {
    /// The light at azimuth `azimuth_deg` (`--theta`), validated with the CLI's field names.
    pub fn position(&self, azimuth_deg: f64) -> Result<glare::geometry::LightPosition> {
        glare::scene::limits::azimuth_deg("theta", azimuth_deg)?;
        glare::scene::limits::elevation_deg("elevation", self.elevation)?;
        let side = glare::geometry::Side::parse("side", &self.side)?;
        Ok(glare::rig::light_position(
            "light",
            azimuth_deg,
            self.elevation,
            side,
        )?)
    }
}

/// Which particle and surrounding medium, or a relative index given directly.
#[derive(Args, Debug, Clone)]
pub struct MediumArgs {
    /// Refractive-index model of the particle (see `glare index --list`).
    #[arg(long, default_value = "water-iapws")]
    pub medium: String,
    /// Refractive-index model of the surrounding medium.
    #[arg(long, default_value = "air")]
    pub surrounding: String,
    /// Temperature in °C for temperature-dependent models.
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    pub temperature: f64,
}

impl MediumArgs {
    /// The real relative index for GO and where it came from (`--index`, or λ and the media).
    pub fn go_index(&self, index: Option<f64>, wavelength: Option<f64>) -> Result<(f64, String)> {
        Ok(glare::study::orders::go_index(
            index,
            wavelength,
            &self.medium,
            &self.surrounding,
            self.temperature,
        )?)
    }

    /// The relative index at the vacuum wavelength `wavelength_nm`.
    pub fn relative_index(&self, wavelength_nm: f64) -> Result<RelativeIndexValue> {
        glare::error::require_positive("wavelength", wavelength_nm)?;
        let particle = medium::model_by_name(&self.medium, self.temperature)?;
        let surrounding = medium::model_by_name(&self.surrounding, self.temperature)?;
        Ok(medium::relative_index(
            particle.as_ref(),
            surrounding.as_ref(),
            wavelength_nm,
        )?)
    }
}

/// The sphere: `--x/--m`, or `--diameter-mm/--wavelength` with the medium options (shared by
/// `glare mie`, `debye`, `image`, `convergence mie`).
#[derive(Args, Debug, Clone)]
pub struct SphereArgs {
    /// Size parameter x = 2πa/λ (instead of --diameter-mm/--wavelength).
    #[arg(long, allow_negative_numbers = true)]
    pub x: Option<f64>,
    /// Relative refractive index m = n+ki (k ≥ 0 absorbing), e.g. 1.3317+1e-8i (with --x).
    #[arg(long, allow_hyphen_values = true)]
    pub m: Option<String>,
    /// Droplet diameter in mm (with --wavelength and the medium options).
    #[arg(long, allow_negative_numbers = true)]
    pub diameter_mm: Option<f64>,
    /// Vacuum wavelength in nm (with --diameter-mm). With `glare image --spectrum` it is the
    /// nominal wavelength at which `x` is reported; the spectrum sets the wavelengths summed.
    #[arg(long, allow_negative_numbers = true)]
    pub wavelength: Option<f64>,
    #[command(flatten)]
    pub medium: MediumArgs,
}

/// A resolved sphere and where its x and m came from.
pub struct Sphere {
    pub x: f64,
    pub m: Complex64,
    pub model: String,
}

impl SphereArgs {
    /// x and m from `--x/--m` or from `--diameter-mm/--wavelength` and the medium options.
    pub fn resolve(&self) -> Result<Sphere> {
        match (self.x, self.m.as_deref(), self.diameter_mm, self.wavelength) {
            (Some(x), Some(m), None, None) => {
                let m = parse_complex("m", m)?;
                Ok(Sphere {
                    x,
                    m,
                    model: format!("given x and m = {}{:+}i", m.re, m.im),
                })
            }
            (None, None, Some(d), Some(lambda)) => {
                let rel = self.medium.relative_index(lambda)?;
                let x = glare::units::size_parameter(d, lambda, rel.n_surrounding.re)?;
                Ok(Sphere {
                    x,
                    m: rel.m_relative,
                    model: format!("{} mm drop, {} nm, {}", d, lambda, rel.model),
                })
            }
            _ => bail!(GlareError::invalid(
                "sphere",
                "the given options",
                "either --x and --m, or --diameter-mm and --wavelength (with --medium/--surrounding)",
            )),
        }
    }
}

/// Parses `1.3317`, `1.3317+1e-8i`, `1.5+1i`, `0.75-0i` (also `j` for i).
pub fn parse_complex(field: &str, text: &str) -> Result<Complex64> {
    let t: String = text.trim().replace('j', "i").replace(' ', "");
    let bad = || GlareError::invalid(field, text, "a complex number like 1.3317 or 1.3317+1e-8i");
    let Some(body) = t.strip_suffix('i') else {
        let re: f64 = t.parse().map_err(|_| bad())?;
        if !re.is_finite() {
            return Err(bad().into());
        }
        return Ok(Complex64::new(re, 0.0));
    };
    // Split at the last sign that is not part of an exponent.
    let bytes = body.as_bytes();
    let mut split = None;
    for idx in (1..bytes.len()).rev() {
        let c = bytes[idx] as char;
        if (c == '+' || c == '-') && !matches!(bytes[idx - 1] as char, 'e' | 'E') {
            split = Some(idx);
            break;
        }
    }
    let (re, im) = match split {
        Some(idx) => {
            let re: f64 = body[..idx].parse().map_err(|_| bad())?;
            let im_text = &body[idx..];
            let im: f64 = match im_text {
                "+" => 1.0,
                "-" => -1.0,
                s => s.parse().map_err(|_| bad())?,
            };
            (re, im)
        }
        None => {
            let im: f64 = if body.is_empty() {
                1.0
            } else {
                body.parse().map_err(|_| bad())?
            };
            (0.0, im)
        }
    };
    if !re.is_finite() || !im.is_finite() {
        return Err(bad().into());
    }
    Ok(Complex64::new(re, im))
}

/// Parses an angle list in degrees: `a,b,c` or `start:stop:step` (inclusive of stop when it falls
/// on the grid) or a mix `0,10:20:5`. Every angle must lie in 0…180.
pub fn parse_angles(field: &str, text: &str) -> Result<Vec<f64>> {
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        if part.contains(':') {
            let fields: Vec<&str> = part.split(':').collect();
            if fields.len() != 3 {
                bail!(GlareError::invalid(
                    field,
                    part,
                    "start:stop:step, e.g. 90:150:0.01"
                ));
            }
            let num = |s: &str| -> Result<f64> {
                let v: f64 = s.trim().parse().map_err(|_| {
                    GlareError::invalid(field, part, "start:stop:step with numbers")
                })?;
                Ok(v)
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
        bail!(GlareError::invalid(field, text, "at least one angle"));
    }
    for &a in &out {
        glare::error::require_in_range(field, a, 0.0, 180.0)?;
    }
    Ok(out)
}

/// start, start+step, … up to stop (stop included when within 1e-9 of a grid point).
pub fn range_inclusive(field: &str, start: f64, stop: f64, step: f64) -> Result<Vec<f64>> {
    Ok(glare::scene::limits::grid(
        field,
        start,
        stop,
        step,
        glare::scene::limits::MAX_GRID_POINTS,
    )?)
}

/// Prints one JSON object on stdout. Refuses NaN/∞ anywhere in a typed value
/// ([`glare::report::require_finite`]); a `Value` from `json!` has already turned them into
/// null, so its numbers go through [`finite`].
pub fn print_json<T: serde::Serialize + ?Sized>(value: &T) -> Result<()> {
    glare::report::require_finite(value, "JSON output")?;
    let text = serde_json::to_string_pretty(value)?;
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "{text}")?;
    Ok(())
}

/// A JSON number from an f64 that must be finite; the error names the field.
pub fn finite(field: &str, v: f64) -> Result<Value> {
    if !v.is_finite() {
        bail!(GlareError::non_finite(field, v, "refused in the output"));
    }
    Ok(Value::from(v))
}

/// `[re, im]` as JSON.
pub fn complex_json(field: &str, z: Complex64) -> Result<Value> {
    Ok(Value::Array(vec![
        finite(field, z.re)?,
        finite(field, z.im)?,
    ]))
}

/// Writes a file through a temporary sibling and a rename, so no half-written file is left.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    Ok(glare::report::write_atomic(path, bytes)?)
}

/// Wall-clock timer for `elapsed_s`.
pub struct Timer(Instant);

impl Timer {
    pub fn start() -> Self {
        Timer(Instant::now())
    }
    pub fn elapsed_s(&self) -> f64 {
        self.0.elapsed().as_secs_f64()
    }
}

/// Seconds above which a command prints its plan's estimate before starting.
pub const ANNOUNCE_ABOVE_S: f64 = 10.0;

/// Prints "estimated … s" on stderr when the estimate is above [`ANNOUNCE_ABOVE_S`].
pub fn announce_estimate(estimated_s: f64) {
    if estimated_s > ANNOUNCE_ABOVE_S {
        eprintln!("plan: estimated {estimated_s:.0} s (glare plan shows the steps; --max-seconds refuses)");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn complex_forms() {
        assert_eq!(
            parse_complex("m", "1.3317").unwrap(),
            Complex64::new(1.3317, 0.0)
        );
        assert_eq!(
            parse_complex("m", "1.3317+1e-8i").unwrap(),
            Complex64::new(1.3317, 1e-8)
        );
        assert_eq!(
            parse_complex("m", "10+10i").unwrap(),
            Complex64::new(10.0, 10.0)
        );
        assert_eq!(
            parse_complex("m", "1.5-1i").unwrap(),
            Complex64::new(1.5, -1.0)
        );
        assert_eq!(
            parse_complex("m", "1e-3+2e-5i").unwrap(),
            Complex64::new(1e-3, 2e-5)
        );
        assert!(parse_complex("m", "abc").is_err());
        assert!(parse_complex("m", "nan").is_err());
    }

    #[test]
    fn angle_forms() {
        assert_eq!(
            parse_angles("a", "0,90,180").unwrap(),
            vec![0.0, 90.0, 180.0]
        );
        assert_eq!(parse_angles("a", "90:150:0.01").unwrap().len(), 6001);
        assert!(parse_angles("a", "").is_err());
        assert!(parse_angles("a", "190").is_err());
        assert!(parse_angles("a", "10:5:1").is_err());
    }
}
