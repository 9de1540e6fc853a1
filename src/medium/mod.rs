//! Refractive-index models n(λ) + i·k(λ) behind one trait, and the relative index of a particle
//! in its surrounding medium (a drop in air, a bubble in water).
//!
//! Wavelengths passed to [`RefractiveIndex::index`] are **vacuum** wavelengths in nm. Models whose
//! source data are tabulated against the in-air wavelength convert internally and say so.
//!
//! Models (see [`list_models`] and [`model_by_name`]): water by IAPWS R9-97 with the 1-atm
//! density ([`WaterIapws`], the default), by Hale & Querry (1973) ([`TabulatedIndex::hale_querry`])
//! and by Daimon & Masumura (2007) ([`water_daimon`]); air by Ciddor (1996) ([`AirCiddor`]) and
//! Edlén/Birch & Downs ([`AirEdlen`]); [`Sellmeier`], [`Cauchy`], [`ConstantIndex`] and user CSV
//! tables ([`TabulatedIndex::from_csv_file`], the module's only file read).
//! Errors: wavelength ≤ 0 or not finite → `InvalidInput`; outside a model's wavelength or
//! temperature range → `OutOfRange` naming model, field, value and range.

use crate::error::Result;
use num_complex::Complex64;

/// A refractive-index model: complex index n + i k (k ≥ 0 absorbing) against vacuum wavelength.
pub trait RefractiveIndex: Send + Sync {
    /// Short identifier including its parameters, e.g. `water-iapws(T=20°C)`.
    fn name(&self) -> String;
    /// The publication the model comes from.
    fn citation(&self) -> String;
    /// Vacuum-wavelength range (nm) inside which the model is valid.
    fn wavelength_range_nm(&self) -> (f64, f64);
    /// n + i k at the vacuum wavelength `wavelength_nm`; an error outside the model's range.
    fn index(&self, wavelength_nm: f64) -> Result<Complex64>;
}

/// A constant index, the same at every wavelength.
#[derive(Debug, Clone, Copy)]
pub struct ConstantIndex {
    pub n: f64,
    pub k: f64,
}

impl RefractiveIndex for ConstantIndex {
    fn name(&self) -> String {
        if self.k == 0.0 {
            format!("constant(n={})", self.n)
        } else {
            format!("constant(n={}, k={})", self.n, self.k)
        }
    }
    fn citation(&self) -> String {
        "user-given constant".into()
    }
    fn wavelength_range_nm(&self) -> (f64, f64) {
        (f64::MIN_POSITIVE, f64::INFINITY)
    }
    fn index(&self, wavelength_nm: f64) -> Result<Complex64> {
        crate::error::require_positive("wavelength_nm", wavelength_nm)?;
        Ok(Complex64::new(self.n, self.k))
    }
}

mod air;
mod dispersion;
mod iapws;
mod tables;

pub use air::{AirCiddor, AirConditions, AirEdlen};
pub use dispersion::{daimon_temperatures_c, water_daimon, Cauchy, Sellmeier};
pub use iapws::{iapws_r9_97, water_density_1atm, WaterIapws};
pub use tables::TabulatedIndex;

/// Checks a vacuum wavelength: `InvalidInput` unless finite and > 0, `OutOfRange` outside the
/// model's `range` (inclusive).
pub(crate) fn check_wavelength(model: &str, wavelength_nm: f64, range: (f64, f64)) -> Result<()> {
    crate::error::require_positive("wavelength_nm", wavelength_nm)?;
    if wavelength_nm < range.0 || wavelength_nm > range.1 {
        return Err(crate::GlareError::OutOfRange {
            model: model.to_string(),
            field: "wavelength_nm".into(),
            value: wavelength_nm.to_string(),
            range: format!("[{}, {}] nm (vacuum)", range.0, range.1),
        });
    }
    Ok(())
}

/// The models `model_by_name` knows, as (name, description) for `glare index --list`.
pub fn list_models() -> Vec<(String, String)> {
    let rows = [
        ("water-iapws", "water, IAPWS R9-97 (Harvey et al. 1998) with the 1-atm density (Tanaka 2001 / Kell 1975); 200-1100 nm, 0-100 °C; the default"),
        ("water", "alias of water-iapws"),
        ("water-hale-querry", "water, Hale & Querry (1973) table at 25 °C, complex n + ik, linear interpolation; 200 nm - 200 µm; temperature not corrected"),
        ("water-daimon", "water, Daimon & Masumura (2007) Sellmeier fit; 182-1129 nm; only at their fitted 19.0, 20.0, 21.5, 24.0 °C"),
        ("air", "alias of air-ciddor"),
        ("air-ciddor[:p=PA,rh=FRACTION,co2=PPM]", "air, Ciddor (1996); 300-1700 nm, -40-100 °C; defaults p=101325 Pa, rh=0, co2=450 ppm"),
        ("air-edlen[:p=PA,rh=FRACTION]", "air, Edlén (1966) as updated by Birch & Downs (1993/94); 300-1700 nm, -40-100 °C; 450 ppm CO2"),
        ("vacuum", "n = 1 exactly"),
        ("constant:N[+Ki]", "a constant complex index, e.g. constant:1.3317 or constant:1.5+0.01i"),
        ("sellmeier:B1,C1[,B2,C2,...]", "n² = 1 + Σ B λ²/(λ² - C), λ in µm, C in µm²"),
        ("cauchy:A,B[,C]", "n = A + B/λ² + C/λ⁴, λ in µm"),
        ("csv:PATH", "a table wavelength_nm,n[,k] (header optional, # comments, increasing wavelengths), linear interpolation"),
    ];
    rows.iter()
        .map(|(n, d)| (n.to_string(), d.to_string()))
        .collect()
}

fn unknown_model(name: &str) -> crate::GlareError {
    let names: Vec<String> = list_models().into_iter().map(|(n, _)| n).collect();
    crate::GlareError::invalid("medium", name, format!("one of: {}", names.join(", ")))
}

/// Comma-separated finite numbers after a `prefix:`.
fn parse_numbers(name: &str, list: &str, what: &str) -> Result<Vec<f64>> {
    list.split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| crate::GlareError::invalid("medium", name, what.to_string()))
        })
        .collect()
}

/// `N`, `N+Ki` or `N-0i` (also `j`), n > 0 and k ≥ 0.
fn parse_constant(name: &str, text: &str) -> Result<ConstantIndex> {
    let bad = || {
        crate::GlareError::invalid(
            "medium",
            name,
            "constant:N or constant:N+Ki with N > 0, K ≥ 0",
        )
    };
    let t = text.trim().replace('j', "i");
    let (n, k) = match t.strip_suffix('i') {
        None => (t.parse::<f64>().map_err(|_| bad())?, 0.0),
        Some(body) => {
            let b = body.as_bytes();
            let split = (1..b.len())
                .rev()
                .find(|&i| (b[i] == b'+' || b[i] == b'-') && !matches!(b[i - 1], b'e' | b'E'))
                .ok_or_else(bad)?;
            let n = body[..split].parse::<f64>().map_err(|_| bad())?;
            let k = match &body[split..] {
                "+" => 1.0,
                "-" => -1.0,
                s => s.parse::<f64>().map_err(|_| bad())?,
            };
            (n, k)
        }
    };
    if !(n.is_finite() && n > 0.0 && k.is_finite() && k >= 0.0) {
        return Err(bad());
    }
    Ok(ConstantIndex { n, k: k.abs() })
}

/// `p=..,rh=..,co2=..` options of the air models.
fn parse_air_options(
    name: &str,
    options: Option<&str>,
    temperature_c: f64,
) -> Result<AirConditions> {
    let mut c = AirConditions::dry(temperature_c);
    let Some(options) = options else {
        return Ok(c);
    };
    for item in options.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (key, value) = item.split_once('=').ok_or_else(|| {
            crate::GlareError::invalid(
                "medium",
                name,
                "air options like air:p=101325,rh=0.5,co2=450",
            )
        })?;
        let v: f64 = value.trim().parse().map_err(|_| {
            crate::GlareError::invalid("medium", name, format!("a number for {key}"))
        })?;
        match key.trim() {
            "p" => c.pressure_pa = v,
            "rh" => c.relative_humidity = v,
            "co2" => c.co2_ppm = v,
            other => {
                return Err(crate::GlareError::invalid(
                    "medium",
                    name,
                    format!("air options p, rh, co2 (not {other})"),
                ))
            }
        }
    }
    Ok(c)
}

/// Builds a model from its CLI/scene name. `temperature_c` is used by temperature-dependent models.
pub fn model_by_name(name: &str, temperature_c: f64) -> Result<Box<dyn RefractiveIndex>> {
    let name = name.trim();
    let (head, options) = match name.split_once(':') {
        Some((h, o)) => (h, Some(o)),
        None => (name, None),
    };
    match (head, options) {
        ("vacuum", None) => Ok(Box::new(ConstantIndex { n: 1.0, k: 0.0 })),
        ("constant", Some(v)) => Ok(Box::new(parse_constant(name, v)?)),
        ("water-iapws" | "water", None) => Ok(Box::new(WaterIapws::new(temperature_c)?)),
        ("water-hale-querry", None) => {
            // A fixed 25 °C table; the temperature is only checked to be liquid water.
            if !(temperature_c.is_finite() && (0.0..=100.0).contains(&temperature_c)) {
                return Err(crate::GlareError::OutOfRange {
                    model: "water-hale-querry".into(),
                    field: "temperature_c".into(),
                    value: temperature_c.to_string(),
                    range: "[0, 100] °C (table measured at 25 °C, not corrected)".into(),
                });
            }
            Ok(Box::new(TabulatedIndex::hale_querry().relabelled(format!(
                "water-hale-querry(25°C table; T={temperature_c}°C requested, not corrected)"
            ))))
        }
        ("water-daimon", None) => Ok(Box::new(water_daimon(temperature_c)?)),
        ("air" | "air-ciddor", o) => Ok(Box::new(AirCiddor::new(parse_air_options(
            name,
            o,
            temperature_c,
        )?)?)),
        ("air-edlen", o) => Ok(Box::new(AirEdlen::new(parse_air_options(
            name,
            o,
            temperature_c,
        )?)?)),
        ("sellmeier", Some(list)) => {
            let what = "sellmeier:B1,C1[,B2,C2,...] with numbers in pairs (C in µm²)";
            let v = parse_numbers(name, list, what)?;
            if v.is_empty() || v.len() % 2 != 0 {
                return Err(crate::GlareError::invalid("medium", name, what));
            }
            let terms: Vec<(f64, f64)> = v.chunks(2).map(|c| (c[0], c[1])).collect();
            Ok(Box::new(Sellmeier::new(
                terms,
                format!("sellmeier({list})"),
                "Sellmeier formula with user coefficients",
                (f64::MIN_POSITIVE, f64::INFINITY),
            )?))
        }
        ("cauchy", Some(list)) => {
            let what = "cauchy:A,B[,C] with numbers (λ in µm)";
            let v = parse_numbers(name, list, what)?;
            if !(2..=3).contains(&v.len()) {
                return Err(crate::GlareError::invalid("medium", name, what));
            }
            Ok(Box::new(Cauchy {
                a: v[0],
                b: v[1],
                c: v.get(2).copied().unwrap_or(0.0),
            }))
        }
        ("csv", Some(path)) if !path.trim().is_empty() => Ok(Box::new(
            TabulatedIndex::from_csv_file(std::path::Path::new(path.trim()))?,
        )),
        _ => Err(unknown_model(name)),
    }
}

/// The index of a particle relative to its surrounding medium at one wavelength.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RelativeIndexValue {
    /// Vacuum wavelength, nm.
    pub wavelength_nm: f64,
    /// Particle index n + i k.
    pub n_particle: Complex64,
    /// Surrounding index n + i k (its real part sets the wavelength in the medium).
    pub n_surrounding: Complex64,
    /// m = n_particle / Re(n_surrounding).
    pub m_relative: Complex64,
    /// e.g. `water-iapws(T=20°C) in air-ciddor(T=20°C, p=101325 Pa)`.
    pub model: String,
}

/// m = n_particle(λ) / n_surrounding(λ) at the vacuum wavelength λ.
pub fn relative_index(
    particle: &dyn RefractiveIndex,
    surrounding: &dyn RefractiveIndex,
    wavelength_nm: f64,
) -> Result<RelativeIndexValue> {
    let n_particle = particle.index(wavelength_nm)?;
    let n_surrounding = surrounding.index(wavelength_nm)?;
    // A non-absorbing host is assumed for the relative index (absorbing hosts are ill-defined in Mie).
    let m_relative = n_particle / n_surrounding.re;
    Ok(RelativeIndexValue {
        wavelength_nm,
        n_particle,
        n_surrounding,
        m_relative,
        model: format!("{} in {}", particle.name(), surrounding.name()),
    })
}
