//! Local maxima of glare-point images and the order that dominates each.

use crate::error::{GlareError, Result};

/// Default relative floor: maxima below 1e-4 of the image's largest value are ignored. It must
/// stay well above the quadrature tolerance (default 1e-6 of the peak), where the numerical
/// noise of the image lives; genuine aperture sidelobes above it are reported unless
/// [`PeakCriteria::min_separation`] merges them into their spot.
pub const DEFAULT_PEAK_FLOOR: f64 = 1e-4;

/// The floor of the peaks `glare image` and study files report: 1e-3 of the largest maximum
/// (the paper's glare spots are the bright ones; the weakest orders stay in the per-order images).
pub const REPORTED_PEAK_FLOOR: f64 = 1e-3;
/// `glare image`'s merge distance in w: one peak per spot, its sidelobes and ripple merged.
pub const IMAGE_PEAK_SEPARATION: f64 = 0.05;
/// The finer merge distance study files (the figure panels) were made with.
pub const STUDY_PEAK_SEPARATION: f64 = 0.02;

/// Which local maxima count as peaks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakCriteria {
    /// Ignore maxima below this fraction of the image's largest value (in [0, 1)).
    pub relative_floor: f64,
    /// Keep only the highest maximum within this distance in w (≥ 0). The hard aperture edge
    /// puts sidelobes every π/(x·b/l) in w around each spot; a separation of a few of those
    /// (or of the spot's own width, ≈ 0.02–0.05 for p = 0 at 3.6°) reports one peak per spot.
    pub min_separation: f64,
}

impl Default for PeakCriteria {
    /// Floor [`DEFAULT_PEAK_FLOOR`], no separation (every local maximum above the floor).
    fn default() -> Self {
        PeakCriteria {
            relative_floor: DEFAULT_PEAK_FLOOR,
            min_separation: 0.0,
        }
    }
}

/// A local maximum of an image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Position, refined by the parabola through the grid maximum and its neighbours.
    pub w: f64,
    /// Intensity at the grid maximum.
    pub intensity: f64,
    /// Index of the grid maximum.
    pub index: usize,
}

/// A peak with the Debye order whose own image is largest there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderPeak {
    pub w: f64,
    pub intensity: f64,
    /// The order with the largest image at the peak, or `None` when no supplied order reaches
    /// [`ATTRIBUTION_FRACTION`] of the total there (the peak comes from orders not supplied).
    pub p: Option<usize>,
}

/// An order is credited with a peak only if its own image there is at least this fraction of
/// the total (amplitude ≥ ½ of the total's: interference with the rest cannot then hide it).
pub const ATTRIBUTION_FRACTION: f64 = 0.25;

fn check_grid(w: &[f64], intensity: &[f64]) -> Result<()> {
    if w.len() != intensity.len() {
        return Err(GlareError::invalid(
            "image length",
            intensity.len(),
            format!("{} values, one per w", w.len()),
        ));
    }
    if let Some(i) = (1..w.len()).find(|&i| w[i] <= w[i - 1] || w[i].is_nan()) {
        return Err(GlareError::invalid(
            format!("w[{i}]"),
            w[i],
            "a strictly increasing w grid",
        ));
    }
    if let Some(v) = intensity.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
        return Err(GlareError::invalid(
            "image intensity",
            v,
            "finite values >= 0",
        ));
    }
    Ok(())
}

fn check_criteria(c: &PeakCriteria) -> Result<()> {
    if !(c.relative_floor.is_finite() && (0.0..1.0).contains(&c.relative_floor)) {
        return Err(GlareError::invalid(
            "relative peak floor",
            c.relative_floor,
            "a number in [0, 1)",
        ));
    }
    if !(c.min_separation.is_finite() && c.min_separation >= 0.0) {
        return Err(GlareError::invalid(
            "peak separation",
            c.min_separation,
            "a finite distance in w >= 0",
        ));
    }
    Ok(())
}

/// Interior local maxima (`I[i−1] < I[i] ≥ I[i+1]`; the first point of a plateau) meeting
/// `criteria`, in increasing w. The grid ends are never peaks (a maximum there may continue
/// beyond the grid).
pub fn find_peaks(w: &[f64], intensity: &[f64], criteria: &PeakCriteria) -> Result<Vec<Peak>> {
    check_grid(w, intensity)?;
    check_criteria(criteria)?;
    let max = intensity.iter().fold(0.0f64, |m, v| m.max(*v));
    let floor = criteria.relative_floor * max;
    let mut peaks = Vec::new();
    for i in 1..w.len().saturating_sub(1) {
        let (l, c, r) = (intensity[i - 1], intensity[i], intensity[i + 1]);
        if c > l && c >= r && c > 0.0 && c >= floor {
            peaks.push(Peak {
                w: parabola_vertex(w[i - 1], w[i], w[i + 1], l, c, r),
                intensity: c,
                index: i,
            });
        }
    }
    if criteria.min_separation > 0.0 {
        // highest first; a peak survives if no higher survivor lies within the separation
        let mut order: Vec<usize> = (0..peaks.len()).collect();
        order.sort_by(|&a, &b| peaks[b].intensity.total_cmp(&peaks[a].intensity));
        let mut kept: Vec<Peak> = Vec::new();
        for k in order {
            let p = peaks[k];
            if kept
                .iter()
                .all(|q| (q.w - p.w).abs() >= criteria.min_separation)
            {
                kept.push(p);
            }
        }
        kept.sort_by(|a, b| a.w.total_cmp(&b.w));
        peaks = kept;
    }
    Ok(peaks)
}

/// Abscissa of the parabola's vertex through three points, kept inside [w0, w2].
fn parabola_vertex(w0: f64, w1: f64, w2: f64, i0: f64, i1: f64, i2: f64) -> f64 {
    let d0 = (i1 - i0) / (w1 - w0);
    let d1 = (i2 - i1) / (w2 - w1);
    let curvature = (d1 - d0) / (w2 - w0);
    if curvature >= 0.0 {
        return w1;
    }
    // I(w) ≈ i1 + s (w − w1) + curvature (w − w1)², s = slope at w1
    let s = d0 + curvature * (w1 - w0);
    (w1 - s / (2.0 * curvature)).clamp(w0, w2)
}

/// Peaks of `total` attributed to the order `p` whose image (`orders`: (p, image) on the same w
/// grid) is largest at the peak's grid point, if that image is at least
/// [`ATTRIBUTION_FRACTION`] of the total there.
pub fn attribute_peaks(
    w: &[f64],
    total: &[f64],
    orders: &[(usize, &[f64])],
    criteria: &PeakCriteria,
) -> Result<Vec<OrderPeak>> {
    if orders.is_empty() {
        return Err(GlareError::invalid(
            "orders",
            "empty",
            "at least one per-order image",
        ));
    }
    for (p, image) in orders {
        check_grid(w, image).map_err(|e| match e {
            GlareError::InvalidInput {
                field,
                value,
                allowed,
            } => GlareError::InvalidInput {
                field: format!("order {p}: {field}"),
                value,
                allowed,
            },
            other => other,
        })?;
    }
    let peaks = find_peaks(w, total, criteria)?;
    Ok(peaks
        .into_iter()
        .map(|pk| {
            let (p, value) = orders.iter().map(|(p, image)| (*p, image[pk.index])).fold(
                (orders[0].0, f64::NEG_INFINITY),
                |best, c| {
                    if c.1 > best.1 {
                        c
                    } else {
                        best
                    }
                },
            );
            OrderPeak {
                w: pk.w,
                intensity: pk.intensity,
                p: (value >= ATTRIBUTION_FRACTION * total[pk.index]).then_some(p),
            }
        })
        .collect())
}
