//! The drop as the renderer's ray optics sees it: the ellipsoid module's [`EllipsoidDrop`]
//! (paper Eqs. 14–16; a sessile cap is the ellipsoid cut by the substrate plane) with the
//! quadric `(x − f0)ᵀQ(x − f0) = 1`, Q = P⁻¹ (P = Σ f_i f_iᵀ), for normals, normal curvatures,
//! ray intersections and the silhouette seen from the pinhole.

use crate::ellipsoid::EllipsoidDrop;
use crate::error::{GlareError, Result};
use crate::geometry::{PinholeCamera, Vec3};
use nalgebra::Matrix3;

/// The drop's surface for ray tracing.
#[derive(Debug, Clone)]
pub struct DropBody {
    pub drop: EllipsoidDrop,
    q: Matrix3<f64>,
    centre: Vec3,
}

impl DropBody {
    pub fn new(drop: EllipsoidDrop) -> Result<Self> {
        let q = drop.body().shape_matrix().try_inverse().ok_or_else(|| {
            GlareError::invalid(
                "drop shape",
                "degenerate",
                "an ellipsoid with three axes > 0",
            )
        })?;
        let centre = drop.body().center();
        Ok(DropBody { drop, q, centre })
    }

    /// Drop radius |f2|, mm.
    pub fn radius_mm(&self) -> f64 {
        self.drop.radius_mm()
    }

    /// Height of the substrate plane of a sessile drop, mm.
    pub fn substrate_z_mm(&self) -> Option<f64> {
        self.drop.substrate().map(|s| s.z_mm)
    }

    /// Outward unit normal at a surface point.
    pub fn normal(&self, x: &Vec3) -> Vec3 {
        (self.q * (x - self.centre)).normalize()
    }

    /// Normal curvature along the unit tangent `t` at surface point `x`: tᵀQt / |Q(x − f0)|, 1/mm.
    pub fn normal_curvature(&self, x: &Vec3, t: &Vec3) -> f64 {
        t.dot(&(self.q * t)) / (self.q * (x - self.centre)).norm()
    }

    /// Ray parameters (t_near, t_far) where `origin + t·dir` meets the ellipsoid.
    pub fn intersect(&self, origin: &Vec3, dir: &Vec3) -> Option<(f64, f64)> {
        self.drop.body().ray_intersections(origin, dir)
    }

    /// Whether a surface point belongs to the drop (above the substrate of a sessile cap).
    pub fn on_drop(&self, x: &Vec3) -> bool {
        self.drop.on_drop(x)
    }

    /// Extent of the drop across the backlight (y, z), mm: (y_min, y_max, z_min, z_max).
    pub fn cross_extent_mm(&self) -> [f64; 4] {
        let b = self.drop.body();
        let z_min = self.substrate_z_mm().unwrap_or(-b.support(&-Vec3::z()));
        [
            -b.support(&-Vec3::y()),
            b.support(&Vec3::y()),
            z_min,
            b.support(&Vec3::z()),
        ]
    }

    /// The ellipsoid's silhouette seen from the pinhole, as a conic of the focus plane.
    pub fn silhouette(&self, camera: &PinholeCamera) -> Silhouette {
        // tangent cone from E: (dᵀQE)² = (dᵀQd)(EᵀQE − 1) for ray directions d
        let e = camera.pinhole_mm() - self.centre;
        let qe = self.q * e;
        let m = qe * qe.transpose() - self.q * (e.dot(&qe) - 1.0);
        Silhouette {
            m,
            pinhole: camera.pinhole_mm(),
        }
    }
}

/// The pinhole silhouette of the ellipsoid: a focus-plane point (0, y, z) is in the shadow when
/// the ray from the pinhole through it meets the ellipsoid, `c(y, z) = dᵀMd > 0`, d the ray.
#[derive(Debug, Clone, Copy)]
pub struct Silhouette {
    m: Matrix3<f64>,
    pinhole: Vec3,
}

impl Silhouette {
    /// Signed distance (mm, > 0 outside) of focus-plane point (y, z) from the silhouette, to
    /// first order in c: −c/|∇c| (O(d²/R) off the edge).
    pub fn signed_distance(&self, y: f64, z: f64) -> f64 {
        let d = Vec3::new(-self.pinhole.x, y - self.pinhole.y, z - self.pinhole.z);
        let md = self.m * d;
        let c = d.dot(&md);
        let grad = 2.0 * md.y.hypot(md.z);
        if grad <= 0.0 {
            return if c > 0.0 {
                -f64::INFINITY
            } else {
                f64::INFINITY
            };
        }
        -c / grad
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ellipsoid::{EllipsoidRig, EllipsoidShape, ForwardOptions};

    #[test]
    fn silhouette_edge_is_the_ellipsoid_modules_contour() {
        let scene = crate::ellipsoid::paper_encoding_scene();
        let rig = EllipsoidRig::from_scene(&scene).unwrap();
        for (a, phi) in [(1.0, 0.0), (1.3, 40.0), (1.6, 100.0)] {
            let shape = EllipsoidShape::new(a, phi);
            let body = DropBody::new(rig.drop(shape).unwrap()).unwrap();
            let sil = body.silhouette(&rig.camera);
            let fw = rig
                .forward(
                    shape,
                    &ForwardOptions {
                        contour_points: 64,
                        check_uniqueness: false,
                    },
                )
                .unwrap();
            let ppm = rig.camera.pixels_per_mm();
            for p in &fw.contour_px {
                let d = sil.signed_distance(p[0] / ppm, p[1] / ppm);
                assert!(d.abs() * ppm < 1e-6, "A {a} φ {phi}: {d} mm at {p:?}");
            }
            // inside at the centre, outside far away
            assert!(sil.signed_distance(0.0, 0.0) < 0.0);
            assert!(sil.signed_distance(3.0, 0.0) > 0.0);
        }
    }

    #[test]
    fn curvature_of_the_sphere_and_the_tip() {
        let scene = crate::ellipsoid::paper_encoding_scene();
        let rig = EllipsoidRig::from_scene(&scene).unwrap();
        let body = DropBody::new(rig.drop(EllipsoidShape::new(1.5, 0.0)).unwrap()).unwrap();
        let r = body.radius_mm();
        // tip of f1 (along x): normal radius b²/a = r/1.5 in every direction
        let tip = Vec3::new(1.5 * r, 0.0, 0.0);
        assert!((body.normal_curvature(&tip, &Vec3::y()) * r - 1.5).abs() < 1e-12);
        assert!((body.normal(&tip) - Vec3::x()).norm() < 1e-12);
        let (t0, t1) = body
            .intersect(&Vec3::new(-5.0, 0.0, 0.0), &Vec3::x())
            .unwrap();
        assert!((t0 - (5.0 - 1.5 * r)).abs() < 1e-12 && (t1 - (5.0 + 1.5 * r)).abs() < 1e-12);
    }
}
