//! How the GO landmarks move with wavelength: rainbow angles, the p = 1 edge ray and the
//! optimal azimuth at two indices m(λ1), m(λ2) (e.g. the half-maximum wavelengths of an LED).
//! The caller supplies m(λ) from its media, so this stays free of index models.

use super::{edge_ray_p1_deg, optimal_azimuth_deg, rainbow, rainbows};
use crate::error::Result;
use serde::Serialize;

/// A rainbow of order p at the two ends of a band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BandRainbow {
    pub p: u32,
    /// θ at the first and second wavelength, degrees.
    pub theta_deg: [f64; 2],
}

/// GO landmarks at the two ends of a wavelength band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandSpread {
    /// The two vacuum wavelengths, nm.
    pub wavelengths_nm: [f64; 2],
    /// Relative index at each.
    pub m_relative: [f64; 2],
    /// Rainbows p = 2..=pmax present at both ends.
    pub rainbows: Vec<BandRainbow>,
    /// The p = 1 edge ray 2 arccos(1/m) at each end (m > 1 at both), degrees.
    pub edge_ray_p1_deg: Option<[f64; 2]>,
    /// The optimal azimuth 2 arccos(m/2) at each end (0 < m < 2), degrees.
    pub optimal_azimuth_deg: Option<[f64; 2]>,
}

/// The landmarks at (λ1, m1) and (λ2, m2) for orders up to `pmax`.
pub fn band_spread(
    wavelengths_nm: [f64; 2],
    m_relative: [f64; 2],
    pmax: u32,
) -> Result<BandSpread> {
    let [m1, m2] = m_relative;
    let r1 = rainbows(m1, pmax)?;
    let r2 = rainbows(m2, pmax)?;
    let rainbows = r1
        .iter()
        .filter_map(|a| {
            r2.iter().find(|b| b.p == a.p).map(|b| BandRainbow {
                p: a.p,
                theta_deg: [a.theta_deg, b.theta_deg],
            })
        })
        .collect();
    let pair = |f: &dyn Fn(f64) -> Option<f64>| match (f(m1), f(m2)) {
        (Some(a), Some(b)) => Some([a, b]),
        _ => None,
    };
    Ok(BandSpread {
        wavelengths_nm,
        m_relative,
        rainbows,
        edge_ray_p1_deg: pair(&|m| (m > 1.0).then(|| edge_ray_p1_deg(m).ok()).flatten()),
        optimal_azimuth_deg: pair(&|m| optimal_azimuth_deg(m).ok()),
    })
}

/// The rainbow angle of order p at each (λ, m) sample, as (λ, θ) pairs; samples without that
/// rainbow are left out.
pub fn rainbow_against_wavelength(p: u32, samples: &[(f64, f64)]) -> Result<Vec<(f64, f64)>> {
    let mut out = Vec::with_capacity(samples.len());
    for &(wavelength, m) in samples {
        if let Some(r) = rainbow(p, m)? {
            out.push((wavelength, r.theta_deg));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_denser_drop_has_a_wider_band_of_rainbows() {
        // water: m(600 nm) ≈ 1.3320, m(660 nm) ≈ 1.3308; the p = 2 rainbow closes in as m grows
        let band = band_spread([600.0, 660.0], [1.3320, 1.3308], 3).unwrap();
        let p2 = band.rainbows.iter().find(|r| r.p == 2).unwrap();
        assert!(p2.theta_deg[0] > p2.theta_deg[1]);
        let [a, b] = band.optimal_azimuth_deg.unwrap();
        assert!(a < b, "2 arccos(m/2) falls with m");
        // a bubble has no edge ray of the drop kind and no rainbow
        let bubble = band_spread([600.0, 660.0], [0.75, 0.751], 3).unwrap();
        assert!(bubble.edge_ray_p1_deg.is_none() && bubble.rainbows.is_empty());
    }
}
