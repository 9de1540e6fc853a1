//! The shadowgraph contour with subpixel edges: marching squares on the backlight's corrected
//! image at half the clear background, vertices by linear interpolation between pixel centres.

use crate::render::Raster;

/// The silhouette found in a backlight image.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Silhouette {
    /// Closed polyline in sensor pixels (u, v), first point not repeated.
    pub contour_px: Vec<[f64; 2]>,
    /// Symmetry axis: u at the centre of the horizontal extent (paper Fig. 14b), px.
    pub axis_u_px: f64,
    /// v at the centre of the vertical extent, px.
    pub centre_v_px: f64,
    pub width_px: f64,
    pub height_px: f64,
    /// Enclosed area, px².
    pub area_px2: f64,
    /// The level the contour was traced at (half the clear background).
    pub level: f64,
    /// The contour touches the frame's border (the drop is cut off).
    pub touches_border: bool,
    /// v of the substrate's edge under a sessile drop (the contour's lower bound), px.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub substrate_v_px: Option<f64>,
}

/// Traces the iso-`level` contours of `plane` (values below the level are "inside") and returns
/// the closed one enclosing the largest dark area, with its axis and extents.
pub fn silhouette(plane: &[f32], raster: &Raster, level: f64) -> Option<Silhouette> {
    let (w0, h0) = (raster.width as usize, raster.height as usize);
    if w0 < 2 || h0 < 2 || plane.len() != w0 * h0 {
        return None;
    }
    // pad by one bright pixel on every side so that a drop cut by the border still closes
    let (w, h) = (w0 + 2, h0 + 2);
    let bright = (2.0 * level.abs()).max(1.0) as f32;
    let mut padded = vec![bright; w * h];
    for r in 0..h0 {
        padded[(r + 1) * w + 1..(r + 1) * w + 1 + w0].copy_from_slice(&plane[r * w0..(r + 1) * w0]);
    }
    let plane = &padded[..];
    let inside = |c: usize, r: usize| (plane[r * w + c] as f64) < level;
    // edges of the cell grid (between pixel centres): a segment per cell crossing
    // vertex on the horizontal edge (c,r)-(c+1,r): id 2*(r*w+c); vertical (c,r)-(c,r+1): +1
    let point_on = |id: usize| -> [f64; 2] {
        let cell = id / 2;
        let (c, r) = (cell % w, cell / w);
        let (c2, r2) = if id.is_multiple_of(2) {
            (c + 1, r)
        } else {
            (c, r + 1)
        };
        let (a, b) = (plane[r * w + c] as f64, plane[r2 * w + c2] as f64);
        let t = if (b - a).abs() > 0.0 {
            ((level - a) / (b - a)).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let x = c as f64 - 0.5 + t * (c2 as f64 - c as f64);
        let y = r as f64 - 0.5 + t * (r2 as f64 - r as f64);
        let [x, y] = refine_by_coverage(plane, w, h, level, c, r, id.is_multiple_of(2), [x, y]);
        raster.uv_of_xy([x, y])
    };
    // next-edge map: each crossing edge links to another within its cell (consistent
    // orientation: inside on the left)
    let mut next: std::collections::HashMap<usize, usize> = std::collections::HashMap::new();
    for r in 0..h - 1 {
        for c in 0..w - 1 {
            let (tl, tr, br, bl) = (
                inside(c, r),
                inside(c + 1, r),
                inside(c + 1, r + 1),
                inside(c, r + 1),
            );
            let idx = (tl as u8) | (tr as u8) << 1 | (br as u8) << 2 | (bl as u8) << 3;
            if idx == 0 || idx == 15 {
                continue;
            }
            let top = 2 * (r * w + c);
            let bottom = 2 * ((r + 1) * w + c);
            let left = 2 * (r * w + c) + 1;
            let right = 2 * (r * w + c + 1) + 1;
            // segments (from, to) with inside on the left when walking from → to (image y down)
            let segs: &[(usize, usize)] = match idx {
                1 => &[(left, top)],
                2 => &[(top, right)],
                3 => &[(left, right)],
                4 => &[(right, bottom)],
                5 => &[(left, top), (right, bottom)],
                6 => &[(top, bottom)],
                7 => &[(left, bottom)],
                8 => &[(bottom, left)],
                9 => &[(bottom, top)],
                10 => &[(top, right), (bottom, left)],
                11 => &[(bottom, right)],
                12 => &[(right, left)],
                13 => &[(right, top)],
                14 => &[(top, left)],
                _ => &[],
            };
            for &(a, b) in segs {
                next.insert(a, b);
            }
        }
    }
    // follow loops
    let mut best: Option<(f64, Vec<[f64; 2]>)> = None;
    let mut visited = std::collections::HashSet::new();
    let keys: Vec<usize> = next.keys().copied().collect();
    for start in keys {
        if visited.contains(&start) {
            continue;
        }
        let mut loop_ids = vec![start];
        visited.insert(start);
        let mut cur = start;
        let mut closed = false;
        while let Some(&n) = next.get(&cur) {
            if n == start {
                closed = true;
                break;
            }
            if !visited.insert(n) {
                break;
            }
            loop_ids.push(n);
            cur = n;
        }
        if !closed || loop_ids.len() < 8 {
            continue;
        }
        let pts: Vec<[f64; 2]> = loop_ids.iter().map(|&id| point_on(id)).collect();
        let area = signed_area(&pts).abs();
        if best.as_ref().is_none_or(|(a, _)| area > *a) {
            best = Some((area, pts));
        }
    }
    let (area, pts) = best?;
    let (umin, umax) = extreme(&pts, 0);
    let (vmin, vmax) = extreme(&pts, 1);
    let [half_w, half_h] = [
        0.5 * raster.width as f64 - 1.5,
        0.5 * raster.height as f64 - 1.5,
    ];
    let touches_border = pts
        .iter()
        .any(|p| p[0].abs() >= half_w || p[1].abs() >= half_h);
    Some(Silhouette {
        axis_u_px: 0.5 * (umin + umax),
        centre_v_px: 0.5 * (vmin + vmax),
        width_px: umax - umin,
        height_px: vmax - vmin,
        area_px2: area,
        contour_px: pts,
        level,
        touches_border,
        substrate_v_px: None,
    })
}

/// Rows of the cut kept clear of the substrate's blurred edge, px.
const SUBSTRATE_MARGIN_PX: f64 = 3.0;

/// The edge of a substrate's shadow at the bottom of a backlight image, v in px: the dark length
/// of the columns beside the drop (the outer eighths of the frame), median over them. `None`
/// when the bottom of those columns is not dark (no substrate) or the frame is too small.
pub fn substrate_edge(plane: &[f32], raster: &Raster, background: f64) -> Option<f64> {
    let (w, h) = (raster.width as usize, raster.height as usize);
    if w < 32 || h < 8 || plane.len() != w * h || background <= 0.0 {
        return None;
    }
    let band = w / 8;
    let mut edges: Vec<f64> = (2..band)
        .chain(w - band..w - 2)
        .filter(|&c| (plane[(h - 1) * w + c] as f64) < 0.25 * background)
        .map(|c| {
            let dark: f64 = (0..h)
                .map(|r| 1.0 - plane[r * w + c] as f64 / background)
                .sum();
            h as f64 - dark // image y of the edge
        })
        .collect();
    if edges.len() < band {
        return None;
    }
    let mid = edges.len() / 2;
    edges.select_nth_unstable_by(mid, f64::total_cmp);
    let y = edges[mid];
    (y > 1.0 && y < h as f64 - 1.0).then_some(0.5 * h as f64 - y)
}

/// The silhouette of a sessile drop standing on the substrate edge at `substrate_v`: the image
/// below the edge (and [`SUBSTRATE_MARGIN_PX`] above it, its blur) is set clear, the cap's contour
/// traced, and its lower bound put at the edge. Where the widest point is at the cut (contact
/// angle below 90°: a corner, not a smooth extreme) the u-extent is the contour's last vertices
/// above the cut.
pub fn silhouette_on_substrate(
    plane: &[f32],
    raster: &Raster,
    level: f64,
    substrate_v: f64,
) -> Option<Silhouette> {
    let (w, h) = (raster.width as usize, raster.height as usize);
    let cut_v = substrate_v + SUBSTRATE_MARGIN_PX;
    let clear = (2.0 * level) as f32;
    let mut cut = plane.to_vec();
    for (r, row) in cut.chunks_mut(w).enumerate().take(h) {
        if raster.centre_uv(0, r).1 < cut_v {
            row.fill(clear);
        }
    }
    let mut s = silhouette(&cut, raster, level)?;
    let near_cut = |p: &[f64; 2]| p[1] < cut_v + 2.0;
    let lo = s.contour_px.iter().min_by(|a, b| a[0].total_cmp(&b[0]))?;
    let hi = s.contour_px.iter().max_by(|a, b| a[0].total_cmp(&b[0]))?;
    let (mut umin, mut umax) = (
        s.axis_u_px - 0.5 * s.width_px,
        s.axis_u_px + 0.5 * s.width_px,
    );
    if near_cut(lo) || near_cut(hi) {
        (umin, umax) = (lo[0], hi[0]);
    }
    let vmax = s.centre_v_px + 0.5 * s.height_px;
    s.axis_u_px = 0.5 * (umin + umax);
    s.width_px = umax - umin;
    s.centre_v_px = 0.5 * (vmax + substrate_v);
    s.height_px = vmax - substrate_v;
    s.substrate_v_px = Some(substrate_v);
    Some(s)
}

/// Edge position from the dark length in a 6-pixel window across the edge (along the row for a
/// crossing between columns, along the column otherwise): an area-sampled or energy-preserving
/// blurred edge holds exactly its dark length there, where linear interpolation between pixel
/// centres is biased by up to 0.1 px. Kept only if the window runs from clear (> ¾ of the
/// background, 2·level) to dark (< ¼) and moves the vertex by < 1 px.
#[allow(clippy::too_many_arguments)]
fn refine_by_coverage(
    plane: &[f32],
    w: usize,
    h: usize,
    level: f64,
    c: usize,
    r: usize,
    along_row: bool,
    xy: [f64; 2],
) -> [f64; 2] {
    let bg = 2.0 * level;
    let (i0, n) = if along_row { (c, w) } else { (r, h) };
    if i0 < 2 || i0 + 3 >= n || bg <= 0.0 {
        return xy;
    }
    let at = |i: usize| -> f64 {
        let idx = if along_row { r * w + i } else { i * w + c };
        plane[idx] as f64 / bg
    };
    let (first, last) = (at(i0 - 2), at(i0 + 3));
    let dark: f64 = (i0 - 2..=i0 + 3).map(|i| 1.0 - at(i)).sum();
    // padded pixel i spans image coordinate [i − 1, i]
    let (lo, hi) = (i0 as f64 - 3.0, i0 as f64 + 3.0);
    let edge = if first > 0.75 && last < 0.25 {
        hi - dark
    } else if first < 0.25 && last > 0.75 {
        lo + dark
    } else {
        return xy;
    };
    let k = if along_row { 0 } else { 1 };
    if (edge - xy[k]).abs() >= 1.0 {
        return xy;
    }
    let mut out = xy;
    out[k] = edge;
    out
}

fn signed_area(pts: &[[f64; 2]]) -> f64 {
    let n = pts.len();
    0.5 * (0..n)
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
}

/// Subpixel extremes of coordinate `k` of a closed contour: a parabola k(other) fitted by least
/// squares to the vertices within ±10 % of the extent around the extreme, re-centred on the
/// fitted vertex.
fn extreme(pts: &[[f64; 2]], k: usize) -> (f64, f64) {
    let o = 1 - k;
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    let (mut ilo, mut ihi) = (0, 0);
    for (i, p) in pts.iter().enumerate() {
        if p[k] < lo {
            lo = p[k];
            ilo = i;
        }
        if p[k] > hi {
            hi = p[k];
            ihi = i;
        }
    }
    let span = (pts.iter().map(|p| p[o]).fold(f64::MIN, f64::max)
        - pts.iter().map(|p| p[o]).fold(f64::MAX, f64::min))
    .max(1.0);
    // the window is re-centred on the fitted vertex so that it is symmetric about it
    // (an off-centre window biases the vertex of a parabola fitted to a circle)
    let fit = |i0: usize, sign: f64| -> f64 {
        let mut c = pts[i0][o];
        let mut best = pts[i0][k];
        for _ in 0..4 {
            let near: Vec<(f64, f64)> = pts
                .iter()
                .filter(|p| {
                    (p[o] - c).abs() <= 0.1 * span && sign * (p[k] - pts[i0][k]) > -0.1 * span
                })
                .map(|p| (p[o] - c, p[k]))
                .collect();
            match fit_parabola(&near) {
                Some((a, b, cc)) if a * sign < 0.0 && (b / (2.0 * a)).abs() < 0.1 * span => {
                    best = cc - b * b / (4.0 * a);
                    c -= b / (2.0 * a);
                }
                _ => break,
            }
        }
        best
    };
    (fit(ilo, -1.0), fit(ihi, 1.0))
}

/// Least-squares y = a x² + b x + c.
fn fit_parabola(points: &[(f64, f64)]) -> Option<(f64, f64, f64)> {
    if points.len() < 5 {
        return None;
    }
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for &(x, y) in points {
        let v = nalgebra::Vector3::new(x * x, x, 1.0);
        m += v * v.transpose();
        r += v * y;
    }
    let s = m.lu().solve(&r)?;
    Some((s[0], s[1], s[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disc of radius R at (u0, v0), antialiased by 16×16 samples per pixel.
    fn disc(raster: &Raster, u0: f64, v0: f64, r: f64) -> Vec<f32> {
        let (w, h) = (raster.width as usize, raster.height as usize);
        let mut plane = vec![1.0f32; w * h];
        for row in 0..h {
            for col in 0..w {
                let (u, v) = raster.centre_uv(col, row);
                let d = (u - u0).hypot(v - v0) - r;
                if d.abs() > 1.0 {
                    plane[row * w + col] = if d < 0.0 { 0.0 } else { 1.0 };
                    continue;
                }
                let mut inside = 0;
                for i in 0..16 {
                    for j in 0..16 {
                        let du = (i as f64 + 0.5) / 16.0 - 0.5;
                        let dv = (j as f64 + 0.5) / 16.0 - 0.5;
                        if (u + du - u0).hypot(v + dv - v0) < r {
                            inside += 1;
                        }
                    }
                }
                plane[row * w + col] = 1.0 - inside as f32 / 256.0;
            }
        }
        plane
    }

    #[test]
    fn disc_centre_and_width_are_subpixel() {
        let raster = Raster {
            width: 160,
            height: 120,
            px_per_mm: 1.0,
        };
        for &(u0, v0, r) in &[(3.3, -2.7, 40.2), (-10.45, 5.1, 25.0)] {
            let plane = disc(&raster, u0, v0, r);
            let s = silhouette(&plane, &raster, 0.5).unwrap();
            assert!((s.axis_u_px - u0).abs() < 0.03, "{} vs {u0}", s.axis_u_px);
            assert!(
                (s.centre_v_px - v0).abs() < 0.03,
                "{} vs {v0}",
                s.centre_v_px
            );
            assert!((s.width_px - 2.0 * r).abs() < 0.06, "{}", s.width_px);
            assert!((s.area_px2 / (std::f64::consts::PI * r * r) - 1.0).abs() < 2e-3);
            assert!(!s.touches_border);
        }
        // nothing dark: no silhouette
        assert!(silhouette(&vec![1.0; 160 * 120], &raster, 0.5).is_none());
        // a drop cut by the border is flagged
        let plane = disc(&raster, 70.0, 0.0, 30.0);
        assert!(silhouette(&plane, &raster, 0.5).unwrap().touches_border);
    }
}
