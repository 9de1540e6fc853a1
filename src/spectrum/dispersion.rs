//! Dispersion across an LED band: how much n, m, the rainbow angles, the p = 1 edge ray and the
//! optimal azimuth move between the ends of a light's wavelength band (paper section 4.3: the
//! angular dispersion of the p = 1 glare point over the LED spectra is below 0.25°).

use crate::error::{require_positive, GlareError, Result};
use crate::go;
use crate::medium::{relative_index, RefractiveIndex};
use serde::Serialize;

/// Default number of wavelengths sampled across a band.
pub const DEFAULT_SAMPLES: usize = 33;

/// Default highest rainbow order of `glare dispersion` (the rainbows up to p = 7).
pub const DEFAULT_PMAX: u32 = 7;

/// The paper's bound on the p = 1 angular dispersion over its LED spectra (section 4.3), degrees.
pub const PAPER_P1_BOUND_DEG: f64 = 0.25;

/// The band of an LED spectrum by `spec`: `half-max` (between the half-maximum crossings) or
/// `power=F` (the central fraction F of the power); returns the band (nm) and its definition.
pub fn spectrum_band(curve: &super::SpectralCurve, spec: &str) -> Result<((f64, f64), String)> {
    match spec {
        "half-max" => Ok((curve.half_maximum_band(), "half-maximum crossings".into())),
        other => match other.strip_prefix("power=").map(str::parse::<f64>) {
            Some(Ok(f)) => Ok((
                curve.power_band(f)?,
                format!("central {}% of the power", 100.0 * f),
            )),
            _ => Err(GlareError::invalid(
                "--band",
                other,
                "half-max or power=F with 0 < F < 1, e.g. power=0.95",
            )),
        },
    }
}

/// The band peak ± FWHM/2 of an LED given by its peak and full width at half maximum (nm).
pub fn peak_band(peak_nm: f64, fwhm_nm: f64) -> Result<((f64, f64), String)> {
    require_positive("--peak", peak_nm)?;
    require_positive("--fwhm", fwhm_nm)?;
    Ok((
        (peak_nm - 0.5 * fwhm_nm, peak_nm + 0.5 * fwhm_nm),
        "peak ± FWHM/2".into(),
    ))
}

/// What `glare dispersion --json` prints: the dispersion, how the band was chosen, the paper's
/// bound and whether it holds, the model and the elapsed time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DispersionReport {
    #[serde(flatten)]
    pub dispersion: BandDispersion,
    pub band_definition: String,
    /// The spectrum file, if the band came from one.
    pub spectrum: Option<String>,
    pub paper_bound_p1_deg: f64,
    /// p = 1 maximum angular dispersion below [`PAPER_P1_BOUND_DEG`].
    pub within_paper_bound: bool,
    pub model: String,
    pub elapsed_s: f64,
}

impl DispersionReport {
    pub fn new(
        dispersion: BandDispersion,
        band_definition: String,
        spectrum: Option<String>,
        elapsed_s: f64,
    ) -> Self {
        let model = format!(
            "{}; geometrical optics (paper Eqs. 1–2) at {} wavelengths across the band",
            dispersion.model, dispersion.samples
        );
        DispersionReport {
            within_paper_bound: dispersion.p1_max_angular_dispersion_deg < PAPER_P1_BOUND_DEG,
            dispersion,
            band_definition,
            spectrum,
            paper_bound_p1_deg: PAPER_P1_BOUND_DEG,
            model,
            elapsed_s,
        }
    }
}

/// A quantity over a band: its values at the two band ends and its range over all samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// Value at the short-wavelength end λ_lo.
    pub at_lo: f64,
    /// Value at the long-wavelength end λ_hi.
    pub at_hi: f64,
    /// Smallest value over the samples.
    pub min: f64,
    /// Largest value over the samples.
    pub max: f64,
    /// max − min.
    pub spread: f64,
}

impl Spread {
    fn of(values: &[f64]) -> Spread {
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Spread {
            at_lo: values[0],
            at_hi: values[values.len() - 1],
            min,
            max,
            spread: max - min,
        }
    }
}

/// The rainbow of order p over the band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RainbowSpread {
    pub p: u32,
    /// Rainbow scattering angle, degrees.
    pub theta_deg: Spread,
}

/// What dispersion does across one band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandDispersion {
    /// The band (λ_lo, λ_hi), vacuum nm.
    pub band_nm: (f64, f64),
    /// Wavelengths sampled uniformly across the band (ends included).
    pub samples: usize,
    /// Real part of the particle's index.
    pub n_particle: Spread,
    /// Real part of the surrounding medium's index.
    pub n_surrounding: Spread,
    /// Relative index m.
    pub m: Spread,
    /// Rainbow angles of p = 2..=pmax (orders with a rainbow at every sample).
    pub rainbows_deg: Vec<RainbowSpread>,
    /// The largest p = 1 scattering angle (edge ray 2 arccos(1/m); critical ray for m < 1).
    pub edge_ray_p1_deg: Spread,
    /// Largest change of the p = 1 deviation at a fixed angle of incidence across the band,
    /// degrees (the paper's "maximum angular dispersion in the first order glare point").
    /// For m > 1 it is reached at grazing incidence and equals `edge_ray_p1_deg.spread`.
    pub p1_max_angular_dispersion_deg: f64,
    /// Grazing angle of incidence at which that maximum is reached, degrees.
    pub p1_max_dispersion_tau_deg: f64,
    /// Optimal azimuth 2 arccos(m/2) (paper §4.1), when m < 2 at every sample.
    pub optimal_azimuth_deg: Option<Spread>,
    /// Index models used.
    pub model: String,
}

/// The dispersion across the band (λ_lo, λ_hi) (vacuum nm) of a particle in a surrounding
/// medium, with rainbows up to order `pmax`, from `samples` ≥ 2 wavelengths. Errors name the
/// wavelength a model cannot give an index at, and reject a band where m crosses 1.
pub fn band_dispersion(
    particle: &dyn RefractiveIndex,
    surrounding: &dyn RefractiveIndex,
    band_nm: (f64, f64),
    pmax: u32,
    samples: usize,
) -> Result<BandDispersion> {
    let (lo, hi) = band_nm;
    require_positive("band start (nm)", lo)?;
    require_positive("band end (nm)", hi)?;
    if hi < lo {
        return Err(GlareError::invalid(
            "band",
            format!("{lo}–{hi} nm"),
            "a band with start ≤ end",
        ));
    }
    if samples < 2 {
        return Err(GlareError::invalid(
            "band samples",
            samples,
            "at least 2 (the band ends)",
        ));
    }
    let wavelengths: Vec<f64> = (0..samples)
        .map(|j| lo + (hi - lo) * j as f64 / (samples - 1) as f64)
        .collect();
    let mut n_p = Vec::with_capacity(samples);
    let mut n_s = Vec::with_capacity(samples);
    let mut m = Vec::with_capacity(samples);
    let mut model = String::new();
    for &wl in &wavelengths {
        let rel = relative_index(particle, surrounding, wl)?;
        n_p.push(rel.n_particle.re);
        n_s.push(rel.n_surrounding.re);
        m.push(rel.m_relative.re);
        model = rel.model;
    }
    let drop_like = m[0] > 1.0;
    if m.iter().any(|&x| (x > 1.0) != drop_like || x == 1.0) {
        return Err(GlareError::invalid(
            "relative index across the band",
            format!("{:.6}…{:.6}", m[0], m[samples - 1]),
            "m on one side of 1 over the whole band",
        ));
    }
    let mut rainbows_deg = Vec::new();
    for p in 2..=pmax {
        let angles: Option<Vec<f64>> = m
            .iter()
            .map(|&x| go::rainbow(p, x).map(|r| r.map(|r| r.theta_deg)))
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .collect();
        if let Some(angles) = angles {
            rainbows_deg.push(RainbowSpread {
                p,
                theta_deg: Spread::of(&angles),
            });
        }
    }
    let edges = m
        .iter()
        .map(|&x| go::edge_ray_p1_deg(x))
        .collect::<Result<Vec<_>>>()?;
    let optimal: Option<Vec<f64>> = m.iter().map(|&x| go::optimal_azimuth_deg(x).ok()).collect();
    let (p1_max, p1_tau) = p1_max_dispersion(&m)?;
    Ok(BandDispersion {
        band_nm,
        samples,
        n_particle: Spread::of(&n_p),
        n_surrounding: Spread::of(&n_s),
        m: Spread::of(&m),
        rainbows_deg,
        edge_ray_p1_deg: Spread::of(&edges),
        p1_max_angular_dispersion_deg: p1_max,
        p1_max_dispersion_tau_deg: p1_tau,
        optimal_azimuth_deg: optimal.map(|o| Spread::of(&o)),
        model,
    })
}

/// max over τ of (max over samples − min over samples) of the p = 1 deviation 2(τ − τ')
/// (paper Eq. 2). At fixed τ the deviation is monotonic in m, so the extreme m give the range.
/// Scanned on a 0.01° grid of grazing angles plus the end where p = 1 exists for every sample.
fn p1_max_dispersion(m: &[f64]) -> Result<(f64, f64)> {
    let m_min = m.iter().copied().fold(f64::INFINITY, f64::min);
    let m_max = m.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // for m < 1 only rays with cos τ ≤ m enter (paper Eq. 1), for every sample: cos τ ≤ m_min
    let tau_start = if m_min < 1.0 {
        m_min.acos().to_degrees()
    } else {
        0.0
    };
    let mut best = (0.0, tau_start);
    let steps = 9000;
    for j in 0..=steps {
        let tau = tau_start + (90.0 - tau_start) * j as f64 / steps as f64;
        let (Some(a), Some(b)) = (
            go::deviation_deg(1, m_min, tau)?,
            go::deviation_deg(1, m_max, tau)?,
        ) else {
            continue;
        };
        let d = (a - b).abs();
        if d > best.0 {
            best = (d, tau);
        }
    }
    Ok(best)
}
