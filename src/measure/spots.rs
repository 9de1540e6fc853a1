//! Glare points in one light's corrected image: connected regions above a noise-based
//! threshold, subpixel centre by the intensity-weighted centroid.

use crate::render::Raster;

/// One detected spot.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Spot {
    /// Sensor position (u, v), px: centroid weighted by the counts above 10 % of its peak.
    pub sensor_px: [f64; 2],
    /// Sum of the corrected counts of the pixels above 10 % of its peak.
    pub intensity: f64,
    /// Highest corrected count.
    pub peak: f64,
    /// Pixels in the spot.
    pub pixels: usize,
    /// Some pixel of the spot is saturated in a raw channel.
    pub clipped: bool,
}

/// Robust noise level of every 7th value: the 84th percentile minus the median. For Gaussian
/// noise that is σ; it stays σ where the sensor clips the noise at black (more than half the
/// samples 0), where the median absolute deviation collapses to 0.
pub fn noise_sigma(plane: &[f32]) -> f64 {
    let mut v: Vec<f64> = plane.iter().step_by(7).map(|&x| x as f64).collect();
    if v.is_empty() {
        return 0.0;
    }
    let med = median(&mut v);
    let k = ((v.len() as f64 * 0.8413) as usize).min(v.len() - 1);
    v.select_nth_unstable_by(k, f64::total_cmp);
    (v[k] - med).max(0.0)
}

fn median(v: &mut [f64]) -> f64 {
    let mid = v.len() / 2;
    v.select_nth_unstable_by(mid, f64::total_cmp);
    v[mid]
}

/// Fewest connected pixels above the threshold that make a spot.
pub const MIN_SPOT_PIXELS: usize = 3;

/// Spots of `plane` inside `region` (None: everywhere): 8-connected groups of ≥ [`MIN_SPOT_PIXELS`] pixels ≥ max(`k_sigma`·σ,
/// `fraction` × the region's maximum); each spot's centre is the centroid of its pixels and their
/// 2-pixel neighbourhood above 10 % of its peak. Spots closer than `merge_px` are one spot.
/// `clipped` marks raw-saturated pixels. Sorted by intensity, brightest first.
pub fn find_spots(
    plane: &[f32],
    raster: &Raster,
    region: Option<&[bool]>,
    clipped: &[bool],
    k_sigma: f64,
    fraction: f64,
    merge_px: f64,
) -> Vec<Spot> {
    let (w, h) = (raster.width as usize, raster.height as usize);
    let sigma = noise_sigma(plane);
    let allowed = |i: usize| region.is_none_or(|r| r[i]);
    let max = (0..w * h)
        .filter(|&i| allowed(i))
        .map(|i| plane[i] as f64)
        .fold(0.0f64, f64::max);
    let min = (0..w * h)
        .filter(|&i| allowed(i))
        .map(|i| plane[i] as f64)
        .fold(f64::INFINITY, f64::min);
    let threshold = (k_sigma * sigma).max(fraction * max);
    // a flat region (no contrast) has no spot, whatever its level
    if max.is_nan() || max <= threshold || max <= min {
        return Vec::new();
    }
    let mut label = vec![u32::MAX; w * h];
    let mut spots: Vec<Spot> = Vec::new();
    let mut stack = Vec::new();
    for start in 0..w * h {
        if label[start] != u32::MAX || !allowed(start) || (plane[start] as f64) < threshold {
            continue;
        }
        let id = spots.len() as u32;
        let mut members = Vec::new();
        label[start] = id;
        stack.push(start);
        while let Some(i) = stack.pop() {
            members.push(i);
            let (c, r) = ((i % w) as i64, (i / w) as i64);
            for dr in -1..=1 {
                for dc in -1..=1 {
                    let (cc, rr) = (c + dc, r + dr);
                    if cc < 0 || rr < 0 || cc >= w as i64 || rr >= h as i64 {
                        continue;
                    }
                    let j = rr as usize * w + cc as usize;
                    if label[j] == u32::MAX && allowed(j) && (plane[j] as f64) >= threshold {
                        label[j] = id;
                        stack.push(j);
                    }
                }
            }
        }
        // noise crosses the threshold in isolated pixels; a glare point covers its PSF
        if members.len() >= MIN_SPOT_PIXELS {
            spots.push(measure_spot(plane, raster, &members, clipped));
        }
    }
    // merge spots whose centres are close (one glare point split by its fringes)
    spots.sort_by(|a, b| b.intensity.total_cmp(&a.intensity));
    let mut merged: Vec<Spot> = Vec::new();
    for s in spots {
        if let Some(m) = merged.iter_mut().find(|m| {
            (m.sensor_px[0] - s.sensor_px[0]).hypot(m.sensor_px[1] - s.sensor_px[1]) < merge_px
        }) {
            let total = m.intensity + s.intensity;
            if total > 0.0 {
                for k in 0..2 {
                    m.sensor_px[k] =
                        (m.sensor_px[k] * m.intensity + s.sensor_px[k] * s.intensity) / total;
                }
            }
            m.intensity = total;
            m.peak = m.peak.max(s.peak);
            m.pixels += s.pixels;
            m.clipped |= s.clipped;
        } else {
            merged.push(s);
        }
    }
    merged
}

fn measure_spot(plane: &[f32], raster: &Raster, members: &[usize], clipped: &[bool]) -> Spot {
    let w = raster.width as usize;
    let h = raster.height as usize;
    let peak = members
        .iter()
        .map(|&i| plane[i] as f64)
        .fold(f64::MIN, f64::max);
    let (mut c0, mut c1, mut r0, mut r1) = (usize::MAX, 0, usize::MAX, 0);
    for &i in members {
        let (c, r) = (i % w, i / w);
        c0 = c0.min(c);
        c1 = c1.max(c);
        r0 = r0.min(r);
        r1 = r1.max(r);
    }
    let (c0, c1) = (c0.saturating_sub(2), (c1 + 2).min(w - 1));
    let (r0, r1) = (r0.saturating_sub(2), (r1 + 2).min(h - 1));
    let floor = 0.1 * peak;
    let (mut sx, mut sy, mut sw, mut si, mut clip) = (0.0, 0.0, 0.0, 0.0, false);
    for r in r0..=r1 {
        for c in c0..=c1 {
            let i = r * w + c;
            let v = plane[i] as f64;
            // weights above the floor: no step at the cut that biases the centroid
            if v >= floor {
                let wt = v - floor;
                sx += wt * (c as f64 + 0.5);
                sy += wt * (r as f64 + 0.5);
                sw += wt;
                si += v;
                clip |= clipped[i];
            }
        }
    }
    let xy = if sw > 0.0 {
        [sx / sw, sy / sw]
    } else {
        [0.0, 0.0]
    };
    Spot {
        sensor_px: raster.uv_of_xy(xy),
        intensity: si,
        peak,
        pixels: members.len(),
        clipped: clip,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_spot_centroid_is_subpixel() {
        let raster = Raster {
            width: 64,
            height: 48,
            px_per_mm: 1.0,
        };
        let (u0, v0) = (5.37, -3.81);
        let mut plane = vec![0.0f32; 64 * 48];
        for row in 0..48 {
            for col in 0..64 {
                let (u, v) = raster.centre_uv(col, row);
                let r2 = ((u - u0) / 2.0).powi(2) + ((v - v0) / 1.2).powi(2);
                plane[row * 64 + col] = (1000.0 * (-0.5 * r2).exp()) as f32;
            }
        }
        let clipped = vec![false; 64 * 48];
        let spots = find_spots(&plane, &raster, None, &clipped, 6.0, 0.02, 3.0);
        assert_eq!(spots.len(), 1);
        let s = &spots[0];
        assert!(
            (s.sensor_px[0] - u0).abs() < 0.02 && (s.sensor_px[1] - v0).abs() < 0.02,
            "{s:?}"
        );
        assert!(!s.clipped);
        assert!(
            find_spots(&vec![0.0; 64 * 48], &raster, None, &clipped, 6.0, 0.02, 3.0).is_empty()
        );
    }
}
