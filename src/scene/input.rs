//! Inputs given one value at a time (the command line, bindings), resolved into what the
//! library computes with: the media and the relative index, a sphere (x, m) from either x and m
//! or a diameter and a wavelength, a light's position, Mie's term rule, an LED band. Errors name
//! the option the user typed.

use super::{limits, text};
use crate::error::{require_positive, GlareError, Result};
use crate::geometry::{LightPosition, Side, SphericalCap};
use crate::medium::{self, RelativeIndexValue};
use crate::mie::TermRule;
use crate::spectrum::SpectralCurve;
use num_complex::Complex64;
use std::path::Path;

/// The particle's and the surrounding medium's index models (names as `glare index --list`)
/// and the temperature for temperature-dependent ones.
#[derive(Debug, Clone, PartialEq)]
pub struct MediaChoice {
    pub medium: String,
    pub surrounding: String,
    pub temperature_c: f64,
}

impl MediaChoice {
    /// The relative index at the vacuum wavelength `wavelength_nm`.
    pub fn relative_index(&self, wavelength_nm: f64) -> Result<RelativeIndexValue> {
        require_positive("wavelength", wavelength_nm)?;
        let particle = medium::model_by_name(&self.medium, self.temperature_c)?;
        let surrounding = medium::model_by_name(&self.surrounding, self.temperature_c)?;
        medium::relative_index(particle.as_ref(), surrounding.as_ref(), wavelength_nm)
    }

    /// The real relative index for GO and where it came from: `index` given directly, or the
    /// media at `wavelength_nm` ([`crate::study::orders::go_index`]).
    pub fn go_index(
        &self,
        index: Option<f64>,
        wavelength_nm: Option<f64>,
    ) -> Result<(f64, String)> {
        crate::study::orders::go_index(
            index,
            wavelength_nm,
            &self.medium,
            &self.surrounding,
            self.temperature_c,
        )
    }
}

/// A sphere given as `x` and `m` (text such as `1.3317+1e-8i`), or as a diameter and a vacuum
/// wavelength with the media; exactly one of the two.
#[derive(Debug, Clone, PartialEq)]
pub struct SphereSpec {
    pub x: Option<f64>,
    pub m: Option<String>,
    pub diameter_mm: Option<f64>,
    pub wavelength_nm: Option<f64>,
    pub media: MediaChoice,
}

/// A resolved sphere and where its x and m came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Sphere {
    pub x: f64,
    pub m: Complex64,
    /// e.g. `given x and m = 1.3317+0.00000001i` or `2 mm drop, 632 nm, water-iapws(…) in air…`.
    pub model: String,
}

impl SphereSpec {
    /// x and m from `x` and `m`, or from the diameter, the wavelength and the media.
    pub fn resolve(&self) -> Result<Sphere> {
        match (self.x, self.m.as_deref(), self.diameter_mm, self.wavelength_nm) {
            (Some(x), Some(m), None, None) => {
                let m = text::complex("m", m)?;
                Ok(Sphere {
                    x,
                    m,
                    model: format!("given x and m = {}{:+}i", m.re, m.im),
                })
            }
            (None, None, Some(d), Some(lambda)) => {
                let rel = self.media.relative_index(lambda)?;
                let x = crate::units::size_parameter(d, lambda, rel.n_surrounding.re)?;
                Ok(Sphere {
                    x,
                    m: rel.m_relative,
                    model: format!("{} mm drop, {} nm, {}", d, lambda, rel.model),
                })
            }
            _ => Err(GlareError::invalid(
                "sphere",
                "the given options",
                "either --x and --m, or --diameter-mm and --wavelength (with --medium/--surrounding)",
            )),
        }
    }
}

/// The size parameter for Airy theory (`--airy`): `x` given, or from `diameter_mm` and the
/// vacuum `wavelength_nm` in `media`.
pub fn airy_size_parameter(
    x: Option<f64>,
    diameter_mm: Option<f64>,
    wavelength_nm: Option<f64>,
    media: &MediaChoice,
) -> Result<f64> {
    match (x, diameter_mm, wavelength_nm) {
        (Some(x), _, _) => Ok(x),
        (None, Some(d), Some(wl)) => {
            let rel = media.relative_index(wl)?;
            crate::units::size_parameter(d, wl, rel.n_surrounding.re)
        }
        _ => Err(GlareError::invalid(
            "airy",
            "(no size)",
            "--airy with --diameter-mm MM and --wavelength NM, or with --x X",
        )),
    }
}

/// A light at azimuth θ (`theta`), elevation Φ (`elevation`) and side `right` or `left`
/// (`side`), validated by the limits every scene and sweep uses.
pub fn light(azimuth_deg: f64, elevation_deg: f64, side: &str) -> Result<LightPosition> {
    limits::azimuth_deg("theta", azimuth_deg)?;
    limits::elevation_deg("elevation", elevation_deg)?;
    let side = Side::parse("side", side)?;
    crate::rig::light_position("light", azimuth_deg, elevation_deg, side)
}

/// The sessile cap of contact angle γ (`contact-angle`, degrees), or `None` for a free sphere.
pub fn cap(contact_angle_deg: Option<f64>) -> Result<Option<SphericalCap>> {
    contact_angle_deg
        .map(|gamma| SphericalCap::new(limits::contact_angle_deg("contact-angle", gamma)?))
        .transpose()
}

/// Mie's term rule: a fixed count wins, then Wiscombe's rule, then a tail tolerance, else the
/// default (full double precision).
pub fn term_rule(terms: Option<usize>, tolerance: Option<f64>, wiscombe: bool) -> TermRule {
    match (terms, tolerance, wiscombe) {
        (Some(n), _, _) => TermRule::Fixed(n),
        (_, _, true) => TermRule::Wiscombe,
        (_, Some(t), _) => TermRule::Tolerance(t),
        _ => TermRule::default(),
    }
}

/// An LED's band (λ_lo, λ_hi) in nm and how it was defined: `peak ± FWHM/2` when `peak_fwhm`
/// is given ([`crate::spectrum::peak_band`]), else from the spectrum CSV at `spectrum` by `band`
/// (`half-max`, or `power=F`, the central fraction F of the power; [`crate::spectrum::spectrum_band`]).
pub fn led_band(
    peak_fwhm: Option<(f64, f64)>,
    spectrum: Option<&Path>,
    band: &str,
) -> Result<((f64, f64), String)> {
    if let Some((peak, fwhm)) = peak_fwhm {
        return crate::spectrum::peak_band(peak, fwhm);
    }
    let Some(path) = spectrum else {
        return Err(GlareError::invalid(
            "--spectrum",
            "(missing)",
            "an LED spectrum CSV, or --peak with --fwhm",
        ));
    };
    crate::spectrum::spectrum_band(&SpectralCurve::from_csv_file(path)?, band)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn water_in_air() -> MediaChoice {
        MediaChoice {
            medium: "constant:1.3321256".into(),
            surrounding: "constant:1.00027".into(),
            temperature_c: 20.0,
        }
    }

    fn spec(x: Option<f64>, m: Option<&str>, d: Option<f64>, l: Option<f64>) -> SphereSpec {
        SphereSpec {
            x,
            m: m.map(str::to_string),
            diameter_mm: d,
            wavelength_nm: l,
            media: water_in_air(),
        }
    }

    #[test]
    fn a_sphere_from_x_and_m_or_from_a_drop() {
        let s = spec(Some(1000.0), Some("1.3317+1e-8i"), None, None)
            .resolve()
            .unwrap();
        assert_eq!((s.x, s.m), (1000.0, Complex64::new(1.3317, 1e-8)));
        assert_eq!(s.model, "given x and m = 1.3317+0.00000001i");
        // 2 mm at 632 nm in n = 1.00027: x = π d n / λ, m = 1.3321256 / 1.00027
        let s = spec(None, None, Some(2.0), Some(632.0)).resolve().unwrap();
        let x = std::f64::consts::PI * 2e-3 * 1.00027 / 632e-9;
        assert!((s.x - x).abs() < 1e-9 * x, "{}", s.x);
        assert!((s.m.re - 1.3321256 / 1.00027).abs() < 1e-15);
        assert!(s.model.starts_with("2 mm drop, 632 nm, "), "{}", s.model);
        for bad in [
            spec(Some(10.0), None, None, None),
            spec(Some(10.0), Some("1.33"), Some(2.0), None),
            spec(None, None, Some(2.0), None),
        ] {
            let e = bad.resolve().unwrap_err().to_string();
            assert!(e.contains("sphere") && e.contains("--diameter-mm"), "{e}");
        }
        let e = spec(Some(10.0), Some("abc"), None, None)
            .resolve()
            .unwrap_err();
        assert!(e.to_string().contains("m = abc"), "{e}");
        let e = spec(None, None, Some(2.0), Some(-5.0))
            .resolve()
            .unwrap_err();
        assert!(e.to_string().contains("wavelength"), "{e}");
    }

    #[test]
    fn go_index_given_or_from_the_media() {
        let media = water_in_air();
        assert_eq!(media.go_index(Some(1.5), None).unwrap().0, 1.5);
        let (m, _) = media.go_index(None, Some(632.0)).unwrap();
        assert!((m - 1.3321256 / 1.00027).abs() < 1e-12);
        assert!(media.go_index(None, None).is_err());
        assert!(media.relative_index(0.0).is_err());
    }

    #[test]
    fn airy_sizes() {
        let media = water_in_air();
        assert_eq!(
            airy_size_parameter(Some(5e3), None, None, &media).unwrap(),
            5e3
        );
        let x = airy_size_parameter(None, Some(2.0), Some(632.0), &media).unwrap();
        assert!((x - std::f64::consts::PI * 2e-3 * 1.00027 / 632e-9).abs() < 1e-6);
        let e = airy_size_parameter(None, Some(2.0), None, &media).unwrap_err();
        assert!(
            e.to_string()
                .contains("--diameter-mm MM and --wavelength NM"),
            "{e}"
        );
    }

    #[test]
    fn lights_are_validated_with_the_option_names() {
        let l = light(120.0, 30.0, "left").unwrap();
        assert_eq!(
            (l.azimuth_deg, l.elevation_deg, l.side),
            (120.0, 30.0, Side::Left)
        );
        assert!(light(120.0, 91.0, "right")
            .unwrap_err()
            .to_string()
            .contains("elevation"));
        assert!(light(190.0, 0.0, "right")
            .unwrap_err()
            .to_string()
            .contains("theta"));
        assert!(light(120.0, 0.0, "up")
            .unwrap_err()
            .to_string()
            .contains("side"));
        assert!(cap(None).unwrap().is_none());
        assert!(cap(Some(90.0)).unwrap().is_some());
        assert!(cap(Some(180.0))
            .unwrap_err()
            .to_string()
            .contains("contact-angle"));
    }

    #[test]
    fn term_rules_in_order_of_precedence() {
        assert_eq!(term_rule(Some(7), Some(1e-3), true), TermRule::Fixed(7));
        assert_eq!(term_rule(None, Some(1e-3), true), TermRule::Wiscombe);
        assert_eq!(
            term_rule(None, Some(1e-3), false),
            TermRule::Tolerance(1e-3)
        );
        assert_eq!(term_rule(None, None, false), TermRule::default());
    }

    #[test]
    fn led_bands() {
        let (b, how) = led_band(Some((632.0, 20.0)), None, "half-max").unwrap();
        assert_eq!((b, how.as_str()), ((622.0, 642.0), "peak ± FWHM/2"));
        let e = led_band(Some((-1.0, 20.0)), None, "").unwrap_err();
        assert!(e.to_string().contains("--peak"), "{e}");
        let e = led_band(None, None, "half-max").unwrap_err();
        assert!(e.to_string().contains("--spectrum"), "{e}");
        let red = Path::new(env!("CARGO_MANIFEST_DIR")).join("references/spectra/red_632.csv");
        let (half, _) = led_band(None, Some(&red), "half-max").unwrap();
        let (p95, how) = led_band(None, Some(&red), "power=0.95").unwrap();
        assert!(half.0 < 632.0 && 632.0 < half.1, "{half:?}");
        // the central 95 % of the power is wider than the half-maximum band of an LED
        assert!(p95.0 < half.0 && half.1 < p95.1, "{p95:?} vs {half:?}");
        assert_eq!(how, "central 95% of the power");
        let e = led_band(None, Some(&red), "power").unwrap_err();
        assert!(e.to_string().contains("--band"), "{e}");
        let e = led_band(None, Some(Path::new("/nonexistent.csv")), "half-max").unwrap_err();
        assert!(e.to_string().contains("/nonexistent.csv"), "{e}");
    }
}
