//! The drop as a quadric for the renderer's ray optics: a sphere or an ellipsoid about the rig
//! origin, `xᵀQx = 1` (x in mm). The ellipsoid follows the ellipsoid module's convention
//! (paper Eq. 14–16): half-axes f2 = radius (horizontal), f3 = radius (vertical), f1 = A·radius
//! horizontal, rotated by φ about the vertical so that φ = 0 points f1 at the camera (+x) and
//! φ = 90° along +y.

use crate::geometry::Vec3;
use crate::units::deg_to_rad;
use nalgebra::{Matrix2, Matrix3};

/// The drop's surface.
#[derive(Debug, Clone, PartialEq)]
pub struct DropBody {
    q: Matrix3<f64>,
    q_inv: Matrix3<f64>,
    /// Drop radius |f2|, mm.
    pub radius_mm: f64,
    pub aspect: f64,
    pub rotation_deg: f64,
}

impl DropBody {
    /// An ellipsoid of aspect A ≥ 1 (A = 1: the sphere) and rotation φ.
    pub fn new(radius_mm: f64, aspect: f64, rotation_deg: f64) -> Self {
        let (s, c) = deg_to_rad(rotation_deg).sin_cos();
        let f1 = Vec3::new(c, s, 0.0);
        let f2 = Vec3::new(-s, c, 0.0);
        let f3 = Vec3::z();
        let r = radius_mm;
        let a1 = aspect * r;
        let q =
            f1 * f1.transpose() / (a1 * a1) + (f2 * f2.transpose() + f3 * f3.transpose()) / (r * r);
        let q_inv =
            f1 * f1.transpose() * (a1 * a1) + (f2 * f2.transpose() + f3 * f3.transpose()) * (r * r);
        DropBody {
            q,
            q_inv,
            radius_mm,
            aspect,
            rotation_deg,
        }
    }

    /// Outward unit normal at a surface point.
    pub fn normal(&self, x: &Vec3) -> Vec3 {
        (self.q * x).normalize()
    }

    /// The surface point whose outward normal is `n` (unit).
    pub fn point_with_normal(&self, n: &Vec3) -> Vec3 {
        let v = self.q_inv * n;
        v / n.dot(&v).sqrt()
    }

    /// Ray parameters (t_near, t_far) where `origin + t·dir` meets the surface, if it does.
    pub fn intersect(&self, origin: &Vec3, dir: &Vec3) -> Option<(f64, f64)> {
        let qd = self.q * dir;
        let a = dir.dot(&qd);
        let b = 2.0 * origin.dot(&qd);
        let c = origin.dot(&(self.q * origin)) - 1.0;
        let disc = b * b - 4.0 * a * c;
        if disc <= 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        // numerically stable roots
        let qq = -0.5 * (b + sq.copysign(b));
        let (t1, t2) = (qq / a, c / qq);
        Some((t1.min(t2), t1.max(t2)))
    }

    /// Gaussian curvature at a surface point: K = det Q / (xᵀQ²x)², 1/mm².
    pub fn gaussian_curvature(&self, x: &Vec3) -> f64 {
        let qx = self.q * x;
        self.q.determinant() / qx.norm_squared().powi(2)
    }

    /// Normal curvature along the unit tangent `t` at surface point `x`: tᵀQt / |Qx|, 1/mm.
    pub fn normal_curvature(&self, x: &Vec3, t: &Vec3) -> f64 {
        t.dot(&(self.q * t)) / (self.q * x).norm()
    }

    /// The orthographic silhouette along x (what a collimated backlight along +x casts onto the
    /// focus plane x = 0): the ellipse `(y, z)ᵀ S (y, z) = 1`, S the Schur complement of Q.
    pub fn silhouette(&self) -> Matrix2<f64> {
        let q = &self.q;
        let qxx = q[(0, 0)];
        let r = nalgebra::Vector2::new(q[(1, 0)], q[(2, 0)]);
        Matrix2::new(q[(1, 1)], q[(1, 2)], q[(2, 1)], q[(2, 2)]) - r * r.transpose() / qxx
    }

    /// Stand-in for the ellipsoid module's reflection solver (paper Eqs. 18–20), until it lands
    /// on main: the surface point that reflects light propagating along `propagation` into the
    /// pinhole at `pinhole` (mm). Fixed-point iteration n ← (s + o)/|s + o| with o the unit
    /// vector to the pinhole from the current point: a contraction of ratio ~radius/distance.
    pub fn reflection_point_stand_in(&self, propagation: &Vec3, pinhole: &Vec3) -> Option<Vec3> {
        let s = -propagation;
        let mut n = (s + Vec3::x()).try_normalize(1e-12)?;
        let mut x = self.point_with_normal(&n);
        for _ in 0..100 {
            let o = (pinhole - x).normalize();
            let n_new = (s + o).try_normalize(1e-12)?;
            let x_new = self.point_with_normal(&n_new);
            let moved = (x_new - x).norm();
            n = n_new;
            x = x_new;
            if moved < 1e-13 * self.radius_mm {
                break;
            }
        }
        let o = (pinhole - x).normalize();
        (n.dot(&s) > 0.0 && n.dot(&o) > 0.0).then_some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_identities() {
        let b = DropBody::new(1.0, 1.0, 30.0);
        let x = Vec3::new(0.6, 0.0, 0.8);
        assert!((b.gaussian_curvature(&x) - 1.0).abs() < 1e-12);
        assert!((b.normal_curvature(&x, &Vec3::y()) - 1.0).abs() < 1e-12);
        let s = b.silhouette();
        assert!((s - Matrix2::identity()).norm() < 1e-12);
        let (t0, t1) = b.intersect(&Vec3::new(-5.0, 0.6, 0.0), &Vec3::x()).unwrap();
        assert!((t0 - 4.2).abs() < 1e-12 && (t1 - 5.8).abs() < 1e-12);
        assert!(b
            .intersect(&Vec3::new(-5.0, 1.01, 0.0), &Vec3::x())
            .is_none());
    }

    #[test]
    fn ellipsoid_curvature_and_silhouette() {
        // A = 1.5, φ = 0: f1 along x (toward the camera); silhouette is the circle of radius 1
        let b = DropBody::new(1.0, 1.5, 0.0);
        assert!((b.silhouette() - Matrix2::identity()).norm() < 1e-12);
        // tip of f1: principal radii b²/a = 1/1.5 in both directions: K = 1.5²·… = (a/b²)² = 2.25
        let tip = Vec3::new(1.5, 0.0, 0.0);
        assert!((b.gaussian_curvature(&tip) - 2.25).abs() < 1e-12);
        assert!((b.normal_curvature(&tip, &Vec3::y()) - 1.5).abs() < 1e-12);
        // φ = 90°: f1 along y, silhouette half-widths 1.5 (u) and 1 (v)
        let b = DropBody::new(1.0, 1.5, 90.0);
        let s = b.silhouette();
        assert!((s[(0, 0)] - 1.0 / 2.25).abs() < 1e-12 && (s[(1, 1)] - 1.0).abs() < 1e-12);
        assert!(s[(0, 1)].abs() < 1e-12);
    }

    #[test]
    fn reflection_stand_in_obeys_the_law() {
        let b = DropBody::new(1.0, 1.3, 40.0);
        let light =
            crate::geometry::LightPosition::new(95.0, 45.0, crate::geometry::Side::Left).unwrap();
        let d = light.propagation();
        let pinhole = Vec3::new(119.2, 0.0, 0.0);
        let x = b.reflection_point_stand_in(&d, &pinhole).unwrap();
        let n = b.normal(&x);
        let o = (pinhole - x).normalize();
        let reflected = d - n * (2.0 * d.dot(&n));
        assert!((reflected - o).norm() < 1e-10);
        assert!((x.dot(&(b.q * x)) - 1.0).abs() < 1e-12);
    }
}
