//! The drop of a scene as an ellipsoid (paper Fig. 14a): `f2` the drop radius, `f1 = A·f2`
//! horizontal and rotated by φ about the vertical, `f3` vertical; optionally truncated by the
//! substrate plane (a sessile ellipsoidal cap). Its shadowgraph contour on the sensor.

use super::body::Ellipsoid;
use crate::error::{require_finite, require_positive, GlareError, Result};
use crate::geometry::{PinholeCamera, Vec3};
use crate::units::{deg_to_rad, rad_to_deg};
use serde::{Deserialize, Serialize};

/// The shape parameters of an ellipsoidal drop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EllipsoidShape {
    /// Aspect ratio `A = |f1|/|f2|` (paper Eq. 16); 1 is a sphere (with the default `f3`).
    pub aspect: f64,
    /// Rotation φ of `f1` about the vertical, degrees: φ = 0 points `f1` at the camera (paper
    /// Fig. 13a), φ = 90° along `+y` (the right of the picture), i.e. counter-clockwise seen from above.
    pub rotation_deg: f64,
    /// Length of the vertical half-axis `f3`, mm; `None`: the drop radius.
    pub vertical_half_axis_mm: Option<f64>,
}

impl EllipsoidShape {
    /// A shape with the default vertical half-axis.
    pub fn new(aspect: f64, rotation_deg: f64) -> EllipsoidShape {
        EllipsoidShape {
            aspect,
            rotation_deg,
            vertical_half_axis_mm: None,
        }
    }

    /// Checks the fields; errors name them.
    pub fn validate(&self) -> Result<()> {
        require_positive("aspect", self.aspect)?;
        require_finite("rotation_deg", self.rotation_deg)?;
        if let Some(c) = self.vertical_half_axis_mm {
            require_positive("vertical_half_axis_mm", c)?;
        }
        Ok(())
    }
}

/// The substrate plane that truncates a sessile drop, with its contact line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Substrate {
    /// The contact angle γ given (degrees), measured in the vertical plane of `f2`.
    pub contact_angle_deg: f64,
    /// The contact angle in the vertical plane of `f1` (differs from γ when A ≠ 1 or `f3` ≠ `f2`).
    pub contact_angle_f1_deg: f64,
    /// Height of the substrate plane above the ellipsoid's centre, mm.
    pub z_mm: f64,
    /// Half-axes of the contact line (an ellipse in the substrate plane) along `f1` and `f2`, mm.
    pub contact_line_half_axes_mm: [f64; 2],
}

/// An ellipsoidal drop in the rig frame: centre at the origin (the frame's drop centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipsoidDrop {
    shape: EllipsoidShape,
    radius_mm: f64,
    body: Ellipsoid,
    substrate: Option<Substrate>,
}

impl EllipsoidDrop {
    /// The drop of radius `radius_mm` (= |f2|) with `shape`; `contact_angle_deg` makes it a
    /// sessile cap on a horizontal substrate below (γ in (0°, 180°), in the vertical plane of f2).
    pub fn new(
        radius_mm: f64,
        shape: EllipsoidShape,
        contact_angle_deg: Option<f64>,
    ) -> Result<EllipsoidDrop> {
        require_positive("droplet radius (mm)", radius_mm)?;
        shape.validate()?;
        let phi = deg_to_rad(shape.rotation_deg);
        let (s, c) = phi.sin_cos();
        let a = shape.aspect * radius_mm;
        let h = shape.vertical_half_axis_mm.unwrap_or(radius_mm);
        let f1 = Vec3::new(c, s, 0.0) * a;
        let f2 = Vec3::new(-s, c, 0.0) * radius_mm;
        let f3 = Vec3::z() * h;
        let body = Ellipsoid::new(Vec3::zeros(), f1, f2, f3)?;
        let substrate = match contact_angle_deg {
            None => None,
            Some(gamma) => {
                if !(gamma.is_finite() && gamma > 0.0 && gamma < 180.0) {
                    return Err(GlareError::invalid(
                        "droplet.contact_angle_deg",
                        gamma,
                        "an angle in (0, 180) degrees",
                    ));
                }
                // In the (f2, f3) plane the ellipse y²/b² + z²/c² = 1 at parameter t has its
                // outward normal at angle γ from z where tan γ = (c/b) tan t.
                let g = deg_to_rad(gamma);
                let t = (radius_mm * g.sin()).atan2(h * g.cos());
                let k = t.sin();
                let gamma_f1 = rad_to_deg((h * k).atan2(a * t.cos()));
                Some(Substrate {
                    contact_angle_deg: gamma,
                    contact_angle_f1_deg: gamma_f1,
                    z_mm: h * t.cos(),
                    contact_line_half_axes_mm: [a * k, radius_mm * k],
                })
            }
        };
        Ok(EllipsoidDrop {
            shape,
            radius_mm,
            body,
            substrate,
        })
    }

    /// The shape parameters.
    pub fn shape(&self) -> EllipsoidShape {
        self.shape
    }

    /// The drop radius `|f2|`, mm.
    pub fn radius_mm(&self) -> f64 {
        self.radius_mm
    }

    /// The full ellipsoid (before truncation).
    pub fn body(&self) -> &Ellipsoid {
        &self.body
    }

    /// The substrate of a sessile drop.
    pub fn substrate(&self) -> Option<&Substrate> {
        self.substrate.as_ref()
    }

    /// Height of the lowest point of the drop (the substrate, or the bottom of the ellipsoid).
    pub fn bottom_z_mm(&self) -> f64 {
        self.substrate
            .map(|s| s.z_mm)
            .unwrap_or(-self.body.axes()[2].norm())
    }

    /// Whether a surface point belongs to the drop (on or above the substrate plane).
    pub fn on_drop(&self, point: &Vec3) -> bool {
        self.substrate.is_none_or(|s| point.z >= s.z_mm - 1e-12)
    }

    /// Whether the open ray `origin + t·dir`, `0 < t ≤ t_max`, passes through the drop (the
    /// truncated body: the curved surface above the substrate, or the flat base in its plane).
    pub fn ray_blocked(&self, origin: &Vec3, dir: &Vec3, t_max: f64) -> bool {
        let eps = 1e-9 * self.radius_mm;
        if let Some((t1, t2)) = self.body.ray_intersections(origin, dir) {
            for t in [t1, t2] {
                if t > eps && t <= t_max && self.on_drop(&(origin + dir * t)) {
                    return true;
                }
            }
        }
        if let Some(s) = self.substrate {
            if dir.z.abs() > 0.0 {
                let t = (s.z_mm - origin.z) / dir.z;
                if t > eps && t <= t_max && self.body.level(&(origin + dir * t)) < 0.0 {
                    return true;
                }
            }
        }
        false
    }

    /// The contact line, `count` points in the substrate plane (empty for a free drop).
    pub fn contact_line(&self, count: usize) -> Vec<Vec3> {
        let Some(s) = self.substrate else {
            return Vec::new();
        };
        let [f1, f2, _] = self.body.axes();
        let k = s.contact_line_half_axes_mm[1] / self.radius_mm;
        (0..count)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / count as f64;
                let (sn, cs) = t.sin_cos();
                (f1 * cs + f2 * sn) * k + Vec3::z() * s.z_mm
            })
            .collect()
    }

    /// The extent of the shadowgraph contour on the sensor, in pixels (exact: tangent lines from
    /// the pinhole, see [`ContourBox`]). `None` when the pinhole is inside or behind the drop.
    pub fn contour_box(&self, camera: &PinholeCamera) -> Option<ContourBox> {
        let l = camera.distance_mm;
        let scale = camera.image_distance_mm / camera.pixel_pitch_mm;
        let [f1, f2, f3] = self.body.axes();
        if l <= f1.norm().max(f2.norm()).max(f3.norm()) {
            return None;
        }
        let h = f3.norm();
        // u = scale·y/(l − x) is the same for every height: the u-extent is that of the widest
        // horizontal section (the equator, or the contact line when the substrate is above it).
        let z_wide = self.substrate.map_or(0.0, |s| s.z_mm.max(0.0));
        let k2 = 1.0 - (z_wide / h).powi(2);
        let p = self.body.shape_matrix();
        let horizontal = [p[(0, 0)] * k2, p[(0, 1)] * k2, p[(1, 1)] * k2];
        let (lo, hi) = tangent_slopes(l, horizontal)?;
        let (u_min, u_max) = (scale * lo.0, scale * hi.0);
        // v = scale·z/(l − x): the projection of the drop along y onto the x–z plane is the ellipse
        // of the x–z block of P, cut by the substrate; extremes at tangent points or at the cut.
        let vertical = [p[(0, 0)], p[(0, 2)], p[(2, 2)]];
        let (low, high) = tangent_slopes(l, vertical)?;
        let mut candidates = Vec::new();
        for (slope, point_z) in [low, high] {
            if self.substrate.is_none_or(|s| point_z >= s.z_mm) {
                candidates.push(scale * slope);
            }
        }
        if let Some(s) = self.substrate {
            // The cut z = z_s crosses the x–z ellipse xᵀ S⁻¹ x = 1 at two x values.
            let (a, b, c) = (vertical[0], vertical[1], vertical[2]);
            let det = a * c - b * b;
            // Inverse of [[a, b], [b, c]] is [[c, −b], [−b, a]]/det; solve for x at z = z_s.
            let (qa, qb, qc) = (c / det, -b / det, a / det);
            let z = s.z_mm;
            let disc = (qb * z).powi(2) - qa * (qc * z * z - 1.0);
            if disc >= 0.0 {
                for x in [(-qb * z - disc.sqrt()) / qa, (-qb * z + disc.sqrt()) / qa] {
                    candidates.push(scale * z / (l - x));
                }
            }
        }
        let v_min = candidates.iter().copied().fold(f64::INFINITY, f64::min);
        let v_max = candidates.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !(v_min.is_finite() && v_max.is_finite()) {
            return None;
        }
        Some(ContourBox {
            u_min_px: u_min,
            u_max_px: u_max,
            v_min_px: v_min,
            v_max_px: v_max,
        })
    }

    /// The shadowgraph contour as a closed convex polyline in sensor pixels (counter-clockwise,
    /// first point not repeated): the silhouette of the drop seen from the pinhole, i.e. the
    /// projected contour generator (above the substrate) and, for a sessile drop, the contact
    /// line, wrapped by their convex hull. `count` ≥ 8 samples per curve.
    pub fn contour_polyline_px(&self, camera: &PinholeCamera, count: usize) -> Vec<[f64; 2]> {
        let count = count.max(8);
        let pinhole = camera.pinhole_mm();
        let Some(generator) = self.body.contour_generator(&pinhole, count) else {
            return Vec::new();
        };
        let mut points: Vec<[f64; 2]> = generator
            .iter()
            .filter(|p| self.on_drop(p))
            .chain(self.contact_line(count).iter())
            .filter_map(|p| camera.project_px(p))
            .collect();
        if self.substrate.is_none() {
            // Already ordered along the conic; orient it counter-clockwise.
            if signed_area(&points) < 0.0 {
                points.reverse();
            }
            return points;
        }
        convex_hull(points)
    }
}

/// The bounding box of the shadowgraph contour on the sensor, pixels (u right, v up, from the
/// principal point). Its vertical centre line is the contour's symmetry axis: for a free
/// ellipsoid with a vertical `f3` the projected contour is an ellipse with axes along u and v
/// (mirror symmetry z → −z), so the box centre is its centre; for a sessile cap seen in
/// perspective it is the centre line a measurement of the contour's width gives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContourBox {
    pub u_min_px: f64,
    pub u_max_px: f64,
    pub v_min_px: f64,
    pub v_max_px: f64,
}

impl ContourBox {
    /// u of the symmetry axis (paper Fig. 14b), pixels.
    pub fn axis_u_px(&self) -> f64 {
        0.5 * (self.u_min_px + self.u_max_px)
    }

    /// v of the contour's horizontal centre line, pixels.
    pub fn centre_v_px(&self) -> f64 {
        0.5 * (self.v_min_px + self.v_max_px)
    }

    /// Width and height of the contour, pixels.
    pub fn size_px(&self) -> [f64; 2] {
        [self.u_max_px - self.u_min_px, self.v_max_px - self.v_min_px]
    }
}

/// Tangent lines through the point (l, 0) of a plane to the centred 2D ellipse of shape matrix
/// `[[a, b], [b, c]]` (support √(mᵀ S m)). Each line is `y = σ (l − x)`; returns the two
/// `(σ, y of the tangent point)`, smaller σ first. `None` if (l, 0) is not outside.
fn tangent_slopes(l: f64, s: [f64; 3]) -> Option<((f64, f64), (f64, f64))> {
    let (a, b, c) = (s[0], s[1], s[2]);
    // Line σx + y − σl = 0, normal m ∝ (σ, 1): tangent iff (m·(q − 0))² = mᵀ S m with q = (l, 0):
    // σ²(l² − a) − 2σ b − c = 0.
    let qa = l * l - a;
    if qa <= 0.0 {
        return None;
    }
    let disc = b * b + qa * c;
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let q = b + b.signum() * root;
    let (s1, s2) = if q != 0.0 {
        (q / qa, -c / q)
    } else {
        (root / qa, -root / qa)
    };
    let point = |sigma: f64| {
        // Tangent point: the support point of S in the direction ±m facing (l, 0).
        let m = [sigma, 1.0];
        let sm = [a * m[0] + b * m[1], b * m[0] + c * m[1]];
        let norm = (m[0] * sm[0] + m[1] * sm[1]).sqrt();
        let side = (m[0] * l).signum();
        side * sm[1] / norm
    };
    let (lo, hi) = (s1.min(s2), s1.max(s2));
    Some(((lo, point(lo)), (hi, point(hi))))
}

fn signed_area(points: &[[f64; 2]]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (p, q) = (points[i], points[(i + 1) % n]);
            p[0] * q[1] - q[0] * p[1]
        })
        .sum::<f64>()
        * 0.5
}

/// Convex hull by Andrew's monotone chain, counter-clockwise.
fn convex_hull(mut points: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    points.sort_by(|p, q| p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1])));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(points.len() * 2);
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> PinholeCamera {
        PinholeCamera::focused(119.2, 60.0, 0.01).unwrap()
    }

    #[test]
    fn sphere_contour_is_a_centred_circle() {
        let drop = EllipsoidDrop::new(1.0, EllipsoidShape::new(1.0, 37.0), None).unwrap();
        let cam = camera();
        let poly = drop.contour_polyline_px(&cam, 360);
        let l: f64 = 119.2;
        let expect = cam.image_distance_mm / cam.pixel_pitch_mm / (l * l - 1.0).sqrt();
        for p in &poly {
            assert!((p[0].hypot(p[1]) - expect).abs() < 1e-9, "{p:?}");
        }
        let b = drop.contour_box(&cam).unwrap();
        assert!(b.axis_u_px().abs() < 1e-12 && b.centre_v_px().abs() < 1e-12);
        assert!((b.u_max_px - expect).abs() < 1e-9 && (b.v_max_px - expect).abs() < 1e-9);
    }

    #[test]
    fn contour_box_bounds_the_polyline() {
        let cam = PinholeCamera::focused(8.0, 5.0, 0.01).unwrap();
        for gamma in [None, Some(60.0), Some(90.0), Some(150.0), Some(2.0)] {
            let shape = EllipsoidShape {
                aspect: 1.4,
                rotation_deg: 30.0,
                vertical_half_axis_mm: Some(0.8),
            };
            let drop = EllipsoidDrop::new(1.0, shape, gamma).unwrap();
            let b = drop.contour_box(&cam).unwrap();
            let poly = drop.contour_polyline_px(&cam, 20_000);
            let fold = |f: fn(f64, f64) -> f64, init: f64, i: usize| {
                poly.iter().map(|p| p[i]).fold(init, f)
            };
            let got = [
                fold(f64::min, f64::INFINITY, 0),
                fold(f64::max, f64::NEG_INFINITY, 0),
                fold(f64::min, f64::INFINITY, 1),
                fold(f64::max, f64::NEG_INFINITY, 1),
            ];
            let want = [b.u_min_px, b.u_max_px, b.v_min_px, b.v_max_px];
            // The polyline lies inside the exact box and reaches it to its sampling error
            // (20,000 points on a contour of a few hundred pixels).
            for i in 0..4 {
                let inside = if i % 2 == 0 {
                    got[i] >= want[i] - 1e-9
                } else {
                    got[i] <= want[i] + 1e-9
                };
                assert!(
                    inside && (got[i] - want[i]).abs() < 2e-3,
                    "{gamma:?}: {got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn sessile_cap_matches_the_spherical_cap() {
        let drop = EllipsoidDrop::new(1.0, EllipsoidShape::new(1.0, 0.0), Some(80.0)).unwrap();
        let s = drop.substrate().unwrap();
        let cap = crate::geometry::SphericalCap::new(80.0).unwrap();
        assert!((s.z_mm - cap.substrate_z()).abs() < 1e-15);
        assert!((s.contact_line_half_axes_mm[0] - cap.contact_line_radius()).abs() < 1e-15);
        assert!((s.contact_angle_f1_deg - 80.0).abs() < 1e-12);
        // Stretched along f1, the contact angle along f1 is smaller (flatter there).
        let drop = EllipsoidDrop::new(1.0, EllipsoidShape::new(1.3, 0.0), Some(80.0)).unwrap();
        assert!(drop.substrate().unwrap().contact_angle_f1_deg < 80.0);
        for bad in [0.0, 180.0, -5.0, f64::NAN] {
            let msg = EllipsoidDrop::new(1.0, EllipsoidShape::new(1.0, 0.0), Some(bad))
                .unwrap_err()
                .to_string();
            assert!(msg.contains("contact_angle_deg"), "{msg}");
        }
        for bad in [0.0, -1.0, f64::NAN] {
            let msg = EllipsoidDrop::new(1.0, EllipsoidShape::new(bad, 0.0), None)
                .unwrap_err()
                .to_string();
            assert!(msg.contains("aspect"), "{msg}");
        }
    }

    #[test]
    fn blocked_rays() {
        let drop = EllipsoidDrop::new(1.0, EllipsoidShape::new(1.2, 20.0), Some(90.0)).unwrap();
        let o = Vec3::new(-5.0, 0.0, 0.5);
        assert!(drop.ray_blocked(&o, &Vec3::x(), 100.0));
        assert!(!drop.ray_blocked(&o, &Vec3::x(), 2.0));
        // Through the flat base from below.
        assert!(drop.ray_blocked(&Vec3::new(0.0, 0.0, -3.0), &Vec3::z(), 10.0));
        // Below the substrate the truncated body is absent.
        assert!(!drop.ray_blocked(&Vec3::new(-5.0, 0.0, -0.5), &Vec3::x(), 100.0));
        // Leaving a surface point outward is never blocked.
        let p = drop.body().point(0.3, 0.2);
        let n = drop.body().outward_normal_at(&p);
        assert!(!drop.ray_blocked(&p, &n, 100.0));
    }
}
