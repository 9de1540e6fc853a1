//! The ellipsoid of paper Eq. 14 as a geometric body: points, normals (Eq. 15), aspect ratio
//! (Eq. 16), its quadric matrices, curvature, ray intersections and the contour generator seen
//! from a point.

use crate::error::{GlareError, Result};
use crate::geometry::Vec3;
use nalgebra::Matrix3;

/// An ellipsoid by centre `f0` and three orthogonal, right-handed half-axes `f1, f2, f3`
/// (paper Eq. 14): `p(α, β) = f0 + f1 cos α cos β + f2 cos α sin β + f3 sin α`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoid {
    center: Vec3,
    axes: [Vec3; 3],
    /// `P = Σ f_i f_iᵀ`: the support function is `h(m) = m·f0 + √(mᵀ P m)`.
    shape: Matrix3<f64>,
    /// `Q = P⁻¹ = Σ f_i f_iᵀ / |f_i|⁴`: the body is `(x − f0)ᵀ Q (x − f0) ≤ 1`.
    quadric: Matrix3<f64>,
}

impl Ellipsoid {
    /// An ellipsoid from its centre and half-axes (mm). The axes must be finite, non-zero,
    /// mutually orthogonal (to 1e-9 relative) and right-handed, so that Eq. 15 is the outward normal.
    pub fn new(center: Vec3, f1: Vec3, f2: Vec3, f3: Vec3) -> Result<Ellipsoid> {
        let axes = [f1, f2, f3];
        for (i, f) in axes.iter().enumerate() {
            if !(f.iter().all(|v| v.is_finite()) && f.norm() > 0.0) {
                return Err(GlareError::invalid(
                    format!("ellipsoid.f{}", i + 1),
                    format!("[{}, {}, {}]", f.x, f.y, f.z),
                    "a finite, non-zero half-axis",
                ));
            }
        }
        if !center.iter().all(|v| v.is_finite()) {
            return Err(GlareError::invalid(
                "ellipsoid.f0",
                format!("[{}, {}, {}]", center.x, center.y, center.z),
                "a finite centre",
            ));
        }
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            let c = axes[i].dot(&axes[j]) / (axes[i].norm() * axes[j].norm());
            if c.abs() > 1e-9 {
                return Err(GlareError::invalid(
                    format!("ellipsoid.f{}·f{}", i + 1, j + 1),
                    c,
                    "orthogonal half-axes (paper Eq. 14)",
                ));
            }
        }
        if f1.cross(&f2).dot(&f3) <= 0.0 {
            return Err(GlareError::invalid(
                "ellipsoid.f3",
                format!("[{}, {}, {}]", f3.x, f3.y, f3.z),
                "a right-handed set f1, f2, f3 (f1 × f2 along f3), so that paper Eq. 15 points outward",
            ));
        }
        let mut shape = Matrix3::zeros();
        let mut quadric = Matrix3::zeros();
        for f in &axes {
            let outer = f * f.transpose();
            shape += outer;
            quadric += outer / f.norm_squared().powi(2);
        }
        Ok(Ellipsoid {
            center,
            axes,
            shape,
            quadric,
        })
    }

    /// Centre `f0`, mm.
    pub fn center(&self) -> Vec3 {
        self.center
    }

    /// Half-axes `[f1, f2, f3]`, mm.
    pub fn axes(&self) -> [Vec3; 3] {
        self.axes
    }

    /// Aspect ratio `A = |f1| / |f2|` (paper Eq. 16).
    pub fn aspect(&self) -> f64 {
        self.axes[0].norm() / self.axes[1].norm()
    }

    /// The surface point at angular coordinates (α, β) (paper Eq. 14).
    pub fn point(&self, alpha: f64, beta: f64) -> Vec3 {
        let [f1, f2, f3] = self.axes;
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        self.center + f1 * (ca * cb) + f2 * (ca * sb) + f3 * sa
    }

    /// The (unnormalised) outward normal at (α, β) (paper Eq. 15).
    pub fn normal(&self, alpha: f64, beta: f64) -> Vec3 {
        let [f1, f2, f3] = self.axes;
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        f2.cross(&f3) * (ca * cb) + f3.cross(&f1) * (ca * sb) + f1.cross(&f2) * sa
    }

    /// The angular coordinates (α, β) of a surface point (Eq. 14 inverted).
    pub fn angles_of(&self, point: &Vec3) -> (f64, f64) {
        let u = self.unit_coordinates(point);
        (u.z.clamp(-1.0, 1.0).asin(), u.y.atan2(u.x))
    }

    /// Coordinates of a point in the frame where the ellipsoid is the unit sphere:
    /// `u_i = (x − f0)·f_i / |f_i|²`.
    pub fn unit_coordinates(&self, point: &Vec3) -> Vec3 {
        let d = point - self.center;
        Vec3::new(
            d.dot(&self.axes[0]) / self.axes[0].norm_squared(),
            d.dot(&self.axes[1]) / self.axes[1].norm_squared(),
            d.dot(&self.axes[2]) / self.axes[2].norm_squared(),
        )
    }

    /// A direction mapped to the unit-sphere frame (linear part of [`Self::unit_coordinates`]).
    fn unit_direction(&self, d: &Vec3) -> Vec3 {
        Vec3::new(
            d.dot(&self.axes[0]) / self.axes[0].norm_squared(),
            d.dot(&self.axes[1]) / self.axes[1].norm_squared(),
            d.dot(&self.axes[2]) / self.axes[2].norm_squared(),
        )
    }

    /// The point of the unit-sphere frame mapped back: `f0 + Σ u_i f_i`.
    pub fn from_unit_coordinates(&self, u: &Vec3) -> Vec3 {
        self.center + self.axes[0] * u.x + self.axes[1] * u.y + self.axes[2] * u.z
    }

    /// `(x − f0)ᵀ Q (x − f0) − 1`: negative inside, zero on the surface.
    pub fn level(&self, point: &Vec3) -> f64 {
        self.unit_coordinates(point).norm_squared() - 1.0
    }

    /// The outward unit normal at a surface point (gradient of the quadric).
    pub fn outward_normal_at(&self, point: &Vec3) -> Vec3 {
        (self.quadric * (point - self.center)).normalize()
    }

    /// The surface point whose outward normal is the unit vector `n`: `f0 + P n / √(nᵀ P n)`.
    pub fn point_with_normal(&self, n: &Vec3) -> Vec3 {
        let pn = self.shape * n;
        self.center + pn / n.dot(&pn).sqrt()
    }

    /// Support function `max over the body of m·x` for a unit direction `m`.
    pub fn support(&self, m: &Vec3) -> f64 {
        m.dot(&self.center) + m.dot(&(self.shape * m)).sqrt()
    }

    /// The shape matrix `P = Σ f_i f_iᵀ`.
    pub fn shape_matrix(&self) -> Matrix3<f64> {
        self.shape
    }

    /// Largest and smallest half-axis lengths.
    pub fn axis_extremes(&self) -> (f64, f64) {
        let l = self.axes.map(|f| f.norm());
        (l[0].max(l[1]).max(l[2]), l[0].min(l[1]).min(l[2]))
    }

    /// Principal curvatures (κ1 ≥ κ2, 1/mm) at a surface point, from the shape operator of the
    /// quadric: `S = P_T Q P_T / |Q(x − f0)|` on the tangent plane (do Carmo §3-3 for an implicit
    /// surface).
    pub fn principal_curvatures(&self, point: &Vec3) -> [f64; 2] {
        let g = self.quadric * (point - self.center);
        let n = g.normalize();
        let (t1, t2) = tangent_basis(&n);
        let scale = 1.0 / g.norm();
        let a = t1.dot(&(self.quadric * t1)) * scale;
        let b = t1.dot(&(self.quadric * t2)) * scale;
        let d = t2.dot(&(self.quadric * t2)) * scale;
        // Eigenvalues of the symmetric 2×2 [[a, b], [b, d]].
        let mean = 0.5 * (a + d);
        let half_gap = (0.5 * (a - d)).hypot(b);
        [mean + half_gap, mean - half_gap]
    }

    /// Gaussian curvature in closed form: `K = 1 / (a²b²c² (Σ u_i²/a_i²)²)` with `u_i` the point's
    /// coordinates along the axes in mm (e.g. Weisstein, "Ellipsoid").
    pub fn gaussian_curvature(&self, point: &Vec3) -> f64 {
        let d = point - self.center;
        let mut product = 1.0;
        let mut sum = 0.0;
        for f in &self.axes {
            let a2 = f.norm_squared();
            let x = d.dot(f) / f.norm();
            product *= a2;
            sum += x * x / (a2 * a2);
        }
        1.0 / (product * sum * sum)
    }

    /// The ray parameters `t1 ≤ t2` where `origin + t·dir` meets the surface, or `None`.
    pub fn ray_intersections(&self, origin: &Vec3, dir: &Vec3) -> Option<(f64, f64)> {
        let o = self.unit_coordinates(origin);
        let d = self.unit_direction(dir);
        let a = d.norm_squared();
        if a == 0.0 {
            return None;
        }
        // Solve from the ray's point closest to the centre, so that a distant origin loses no
        // digits to the cancellation in b² − ac.
        let t0 = -o.dot(&d) / a;
        let closest = o + d * t0;
        let half2 = (1.0 - closest.norm_squared()) / a;
        if half2 < 0.0 {
            return None;
        }
        let half = half2.sqrt();
        Some((t0 - half, t0 + half))
    }

    /// The second surface point on the chord from the surface point `start` along `dir`
    /// (the other root of the ray–quadric equation), or `None` when `dir` leaves the body.
    pub fn chord_end(&self, start: &Vec3, dir: &Vec3) -> Option<Vec3> {
        let u = self.unit_coordinates(start);
        let d = self.unit_direction(dir);
        let s = -2.0 * u.dot(&d) / d.norm_squared();
        (s > 0.0).then(|| start + dir * s)
    }

    /// Points of the contour generator seen from an outside point `eye`: the surface points whose
    /// tangent plane contains `eye` (a planar conic, the polar plane of `eye`). `None` when `eye`
    /// is not outside the body.
    pub fn contour_generator(&self, eye: &Vec3, count: usize) -> Option<Vec<Vec3>> {
        let e = self.unit_coordinates(eye);
        let r2 = e.norm_squared();
        if r2 <= 1.0 {
            return None;
        }
        // On the unit sphere the generator is the circle y·e = 1: centre e/|e|², radius √(1 − 1/|e|²).
        let centre = e / r2;
        let radius = (1.0 - 1.0 / r2).sqrt();
        let (w1, w2) = tangent_basis(&e.normalize());
        Some(
            (0..count)
                .map(|k| {
                    let t = std::f64::consts::TAU * k as f64 / count as f64;
                    let (s, c) = t.sin_cos();
                    self.from_unit_coordinates(&(centre + (w1 * c + w2 * s) * radius))
                })
                .collect(),
        )
    }
}

/// Two unit vectors completing the unit vector `n` to a right-handed orthonormal basis.
pub fn tangent_basis(n: &Vec3) -> (Vec3, Vec3) {
    let helper = if n.x.abs() < 0.6 {
        Vec3::x()
    } else if n.y.abs() < 0.6 {
        Vec3::y()
    } else {
        Vec3::z()
    };
    let t1 = (helper - n * helper.dot(n)).normalize();
    let t2 = n.cross(&t1);
    (t1, t2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Ellipsoid {
        let (s, c) = 0.4f64.sin_cos();
        Ellipsoid::new(
            Vec3::new(0.1, -0.2, 0.05),
            Vec3::new(c, s, 0.0) * 1.3,
            Vec3::new(-s, c, 0.0) * 0.9,
            Vec3::new(0.0, 0.0, 0.7),
        )
        .unwrap()
    }

    #[test]
    fn eq15_is_the_outward_gradient_and_eq14_round_trips() {
        let e = sample();
        for &(a, b) in &[(0.3, 1.0), (-1.2, 4.0), (1.5, -2.0), (0.0, 0.0)] {
            let p = e.point(a, b);
            assert!(e.level(&p).abs() < 1e-14);
            let n = e.normal(a, b).normalize();
            assert!((n - e.outward_normal_at(&p)).norm() < 1e-13);
            assert!(n.dot(&(p - e.center())) > 0.0);
            assert!((e.point_with_normal(&n) - p).norm() < 1e-13);
            let (a2, b2) = e.angles_of(&p);
            assert!((e.point(a2, b2) - p).norm() < 1e-13);
        }
        assert!((e.aspect() - 1.3 / 0.9).abs() < 1e-15);
    }

    #[test]
    fn curvature_matches_closed_forms() {
        let e = sample();
        for &(a, b) in &[(0.3, 1.0), (-1.2, 4.0), (0.9, 2.5)] {
            let p = e.point(a, b);
            let [k1, k2] = e.principal_curvatures(&p);
            assert!(k1 >= k2 && k2 > 0.0);
            let k = e.gaussian_curvature(&p);
            assert!((k1 * k2 / k - 1.0).abs() < 1e-12, "{} vs {k}", k1 * k2);
        }
        // At the end of the longest axis the radii are b²/a and c²/a (a = 1.3, b = 0.9, c = 0.7).
        let p = e.point(0.0, 0.0);
        let [k1, k2] = e.principal_curvatures(&p);
        assert!((1.0 / k1 - 0.49 / 1.3).abs() < 1e-12 && (1.0 / k2 - 0.81 / 1.3).abs() < 1e-12);
        // A sphere: both radii equal the radius.
        let s = Ellipsoid::new(
            Vec3::zeros(),
            Vec3::x() * 2.0,
            Vec3::y() * 2.0,
            Vec3::z() * 2.0,
        )
        .unwrap();
        let [k1, k2] = s.principal_curvatures(&s.point(0.4, 2.0));
        assert!((k1 - 0.5).abs() < 1e-14 && (k2 - 0.5).abs() < 1e-14);
    }

    #[test]
    fn rays_and_chords() {
        let e = sample();
        let o = Vec3::new(10.0, 0.0, 0.0);
        let d = (e.center() - o).normalize();
        let (t1, t2) = e.ray_intersections(&o, &d).unwrap();
        let (p1, p2) = (o + d * t1, o + d * t2);
        assert!(e.level(&p1).abs() < 1e-12 && e.level(&p2).abs() < 1e-12);
        assert!((e.chord_end(&p1, &d).unwrap() - p2).norm() < 1e-12);
        assert!(e.chord_end(&p2, &d).is_none());
        assert!(e.ray_intersections(&o, &Vec3::y()).is_none());
        // Contour generator from outside: tangent planes contain the eye.
        let gen = e.contour_generator(&o, 64).unwrap();
        for p in &gen {
            assert!(e.level(p).abs() < 1e-13);
            assert!(e.outward_normal_at(p).dot(&(o - p)).abs() < 1e-12);
        }
        assert!(e.contour_generator(&e.center(), 8).is_none());
    }

    #[test]
    fn bad_axes_are_rejected() {
        let z = Vec3::zeros();
        assert!(Ellipsoid::new(z, Vec3::x(), Vec3::y() * 0.0, Vec3::z()).is_err());
        assert!(Ellipsoid::new(z, Vec3::x(), Vec3::new(1.0, 1.0, 0.0), Vec3::z()).is_err());
        let msg = Ellipsoid::new(z, Vec3::x(), Vec3::y(), -Vec3::z())
            .unwrap_err()
            .to_string();
        assert!(msg.contains("right-handed"), "{msg}");
        assert!(Ellipsoid::new(z, Vec3::x() * f64::NAN, Vec3::y(), Vec3::z()).is_err());
    }
}
