//! The p = 0 glare point on an ellipsoid: the surface point that reflects a parallel light into
//! a pinhole (paper Eqs. 18–20), by Newton's method with an analytic Jacobian.
//!
//! Eqs. 19 (n·(d1 + d0) = 0) and 20 (d0·(d1 × n) = 0) together say that the normal bisects the
//! reversed incoming direction and the outgoing one, n ∥ d0 − d1, up to the spurious root
//! d0 = −d1. Newton solves that bisector form in the paper's angular coordinates (α, β) of Eq. 14:
//! `r = (∂p/∂α · h, ∂p/∂β · h) = 0` with `h = d0(p) − d1` and `d0 = (p_a − p)/|p_a − p|`
//! (Eq. 18). `−h` is the gradient of the optical path `−d1·p + |p_a − p|`, so `r` is its gradient
//! along the surface (Fermat) and the Jacobian is the path's symmetric Hessian in (α, β):
//! `J_ij = p_ij · h + p_iᵀ (∂d0/∂p) p_j` with `∂d0/∂p = −(I − d0 d0ᵀ)/|p_a − p|`. This form stays
//! well conditioned as the light approaches the camera (where Eq. 20 degenerates). The printed
//! Eqs. 19 and 20 are evaluated at the solution as the check.

use super::body::Ellipsoid;
use crate::geometry::Vec3;
use serde::{Deserialize, Serialize};

/// Newton stops when the step in (α, β) falls below this (radians) …
const STEP_TOLERANCE: f64 = 1e-15;
/// … and accepts the answer when the reflection law holds to this angle (radians).
pub const REFLECTION_TOLERANCE_RAD: f64 = 1e-11;
const MAX_ITERATIONS: usize = 60;

/// How uniqueness of the reflection point was established.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Uniqueness {
    /// True when only one reflection point facing light and camera exists.
    pub unique: bool,
    /// `contraction`: the map p ↦ (point of the body with normal ∥ d0(p) − d1) is a contraction
    /// on the whole body (bound < 1), so it has exactly one fixed point (Banach).
    /// `multistart`: the bound does not hold; Newton was started from a grid of normals and the
    /// distinct roots facing light and camera were counted.
    pub method: UniquenessMethod,
    /// The Lipschitz bound `2π R_max / (|h|_min ρ_min)` (R_max the largest principal radius of
    /// curvature, ρ_min the least pinhole distance, |h|_min the least |d0 − d1| over the body).
    pub contraction_bound: f64,
    /// Distinct roots found (1 when certified by contraction).
    pub roots_found: usize,
}

/// See [`Uniqueness::method`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UniquenessMethod {
    Contraction,
    Multistart,
}

/// A converged reflection point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reflection {
    /// Surface point p, mm.
    pub point: Vec3,
    /// Outward unit normal at p.
    pub normal: Vec3,
    /// Unit direction d0 from p to the pinhole (Eq. 18).
    pub to_pinhole: Vec3,
    /// Angle of incidence (= reflection) from the normal, radians: cos i = n·d0.
    pub incidence_rad: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Angle between the reflected ray `d1 − 2(d1·n)n` and d0, radians.
    pub reflection_error_rad: f64,
    /// Eq. 19, n·(d1 + d0), and Eq. 20, d0·(d1 × n), at the solution.
    pub eq19_residual: f64,
    pub eq20_residual: f64,
}

/// Why no reflection point was found.
#[derive(Debug, Clone, PartialEq)]
pub enum ReflectionFailure {
    /// Newton did not reach the reflection law to [`REFLECTION_TOLERANCE_RAD`].
    NoConvergence { iterations: usize, error_rad: f64 },
    /// The root found does not face both the light and the pinhole (a far-side root).
    FarSide,
}

/// Solves for the p = 0 reflection point of light propagating along the unit vector `d1` into
/// the pinhole `pinhole`, starting from the surface point whose normal is `start_normal`
/// (the sphere's answer, the bisector of camera and light directions).
pub fn solve_reflection(
    body: &Ellipsoid,
    d1: &Vec3,
    pinhole: &Vec3,
    start_normal: &Vec3,
) -> Result<Reflection, ReflectionFailure> {
    let start = body.point_with_normal(start_normal);
    let chart = Chart::for_point(body, &start);
    let (alpha, beta, iterations) = chart.newton(d1, pinhole, chart.angles_of(&start));
    finish(body, &chart, d1, pinhole, alpha, beta, iterations)
}

/// Counts the distinct reflection points facing light and pinhole, certifying uniqueness by the
/// contraction bound when it holds and by a multistart search otherwise.
pub fn check_uniqueness(body: &Ellipsoid, d1: &Vec3, pinhole: &Vec3, found: &Vec3) -> Uniqueness {
    let bound = contraction_bound(body, d1, pinhole);
    if bound < 1.0 {
        return Uniqueness {
            unique: true,
            method: UniquenessMethod::Contraction,
            contraction_bound: bound,
            roots_found: 1,
        };
    }
    let (a_max, _) = body.axis_extremes();
    let mut roots: Vec<Vec3> = vec![*found];
    const RINGS: usize = 12;
    const SECTORS: usize = 24;
    for i in 0..RINGS {
        let polar = std::f64::consts::PI * (i as f64 + 0.5) / RINGS as f64;
        for j in 0..SECTORS {
            let az = std::f64::consts::TAU * j as f64 / SECTORS as f64;
            let n = Vec3::new(polar.sin() * az.cos(), polar.sin() * az.sin(), polar.cos());
            let start = body.point_with_normal(&n);
            // Only starts that face the light and the pinhole can lead to a valid root.
            if n.dot(d1) >= 0.0 || n.dot(&(pinhole - start)) <= 0.0 {
                continue;
            }
            let chart = Chart::for_point(body, &start);
            let (alpha, beta, iterations) = chart.newton(d1, pinhole, chart.angles_of(&start));
            if let Ok(r) = finish(body, &chart, d1, pinhole, alpha, beta, iterations) {
                if roots.iter().all(|q| (q - r.point).norm() > 1e-7 * a_max) {
                    roots.push(r.point);
                }
            }
        }
    }
    Uniqueness {
        unique: roots.len() == 1,
        method: UniquenessMethod::Multistart,
        contraction_bound: bound,
        roots_found: roots.len(),
    }
}

/// `2π R_max / (|h|_min ρ_min)`: |T(p) − T(q)| ≤ R_max·(π/2)|n(p) − n(q)| for the inverse Gauss
/// map, |n(p) − n(q)| ≤ 2|h(p) − h(q)|/|h|_min, |h(p) − h(q)| ≤ 2|p − q|/ρ_min.
fn contraction_bound(body: &Ellipsoid, d1: &Vec3, pinhole: &Vec3) -> f64 {
    let (a_max, a_min) = body.axis_extremes();
    let r_max = a_max * a_max / a_min;
    let centre_distance = (pinhole - body.center()).norm();
    let rho_min = centre_distance - a_max;
    if rho_min <= 0.0 {
        return f64::INFINITY;
    }
    let d0_centre = (pinhole - body.center()) / centre_distance;
    let h_min = (d0_centre - d1).norm() - 2.0 * a_max / rho_min;
    if h_min <= 0.0 {
        return f64::INFINITY;
    }
    std::f64::consts::TAU * r_max / (h_min * rho_min)
}

fn finish(
    body: &Ellipsoid,
    chart: &Chart,
    d1: &Vec3,
    pinhole: &Vec3,
    alpha: f64,
    beta: f64,
    iterations: usize,
) -> Result<Reflection, ReflectionFailure> {
    let point = chart.point(alpha, beta);
    let normal = body.outward_normal_at(&point);
    let d0 = (pinhole - point).normalize();
    let reflected = d1 - normal * (2.0 * d1.dot(&normal));
    let error = reflected.cross(&d0).norm().atan2(reflected.dot(&d0));
    if error.is_nan() || error > REFLECTION_TOLERANCE_RAD {
        return Err(ReflectionFailure::NoConvergence {
            iterations,
            error_rad: error,
        });
    }
    if normal.dot(&d0) <= 0.0 || normal.dot(d1) >= 0.0 {
        return Err(ReflectionFailure::FarSide);
    }
    Ok(Reflection {
        point,
        normal,
        to_pinhole: d0,
        incidence_rad: normal.cross(&d0).norm().atan2(normal.dot(&d0)),
        iterations,
        reflection_error_rad: error,
        eq19_residual: normal.dot(&(d1 + d0)),
        eq20_residual: d0.dot(&d1.cross(&normal)),
    })
}

/// The paper's parametrisation (Eq. 14) with the half-axes cyclically relabelled so that the
/// point of interest is far from the chart's poles (α = ±90°, where ∂p/∂β vanishes).
struct Chart {
    center: Vec3,
    g: [Vec3; 3],
}

impl Chart {
    fn for_point(body: &Ellipsoid, point: &Vec3) -> Chart {
        let u = body.unit_coordinates(point);
        let f = body.axes();
        // The pole of relabelling k is along f[(k + 2) % 3]: pick the smallest |u| component.
        let k = [u.z.abs(), u.x.abs(), u.y.abs()]
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, _)| k)
            .unwrap_or(0);
        Chart {
            center: body.center(),
            g: [f[k], f[(k + 1) % 3], f[(k + 2) % 3]],
        }
    }

    fn point(&self, alpha: f64, beta: f64) -> Vec3 {
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        self.center + self.g[0] * (ca * cb) + self.g[1] * (ca * sb) + self.g[2] * sa
    }

    fn angles_of(&self, point: &Vec3) -> (f64, f64) {
        let d = point - self.center;
        let u = self.g.map(|f| d.dot(&f) / f.norm_squared());
        (u[2].clamp(-1.0, 1.0).asin(), u[1].atan2(u[0]))
    }

    /// Damped Newton on r(α, β) = (p_α·h, p_β·h); returns (α, β, iterations).
    fn newton(&self, d1: &Vec3, pinhole: &Vec3, start: (f64, f64)) -> (f64, f64, usize) {
        let [g1, g2, g3] = self.g;
        let residual = |alpha: f64, beta: f64| {
            let (sa, ca) = alpha.sin_cos();
            let (sb, cb) = beta.sin_cos();
            let p = self.center + g1 * (ca * cb) + g2 * (ca * sb) + g3 * sa;
            let pa = -g1 * (sa * cb) - g2 * (sa * sb) + g3 * ca;
            let pb = -g1 * (ca * sb) + g2 * (ca * cb);
            let to_pinhole = pinhole - p;
            let rho = to_pinhole.norm();
            let d0 = to_pinhole / rho;
            let h = d0 - d1;
            (
                [pa.dot(&h), pb.dot(&h)],
                (sa, ca, sb, cb, p, pa, pb, d0, rho, h),
            )
        };
        let (mut alpha, mut beta) = start;
        let (mut r, mut parts) = residual(alpha, beta);
        let mut iterations = 0;
        while iterations < MAX_ITERATIONS {
            iterations += 1;
            let (sa, ca, sb, cb, p, pa, pb, d0, rho, h) = parts;
            let paa = self.center - p;
            let pab = g1 * (sa * sb) - g2 * (sa * cb);
            let pbb = -g1 * (ca * cb) - g2 * (ca * sb);
            // ∂d0/∂p applied to v: −(v − d0 (d0·v))/ρ.
            let dd0 = |v: &Vec3| -(v - d0 * d0.dot(v)) / rho;
            let j11 = paa.dot(&h) + pa.dot(&dd0(&pa));
            let j12 = pab.dot(&h) + pa.dot(&dd0(&pb));
            let j22 = pbb.dot(&h) + pb.dot(&dd0(&pb));
            let det = j11 * j22 - j12 * j12;
            if !(det.is_finite() && det != 0.0) {
                break;
            }
            let step = [
                (j22 * r[0] - j12 * r[1]) / det,
                (j11 * r[1] - j12 * r[0]) / det,
            ];
            let norm0 = r[0].hypot(r[1]);
            let mut factor = 1.0;
            let mut accepted = false;
            for _ in 0..40 {
                let (a1, b1) = (alpha - factor * step[0], beta - factor * step[1]);
                let (r1, parts1) = residual(a1, b1);
                let norm1 = r1[0].hypot(r1[1]);
                if norm1 <= norm0 || norm1 < 1e-300 || factor < 1e-9 {
                    alpha = a1;
                    beta = b1;
                    r = r1;
                    parts = parts1;
                    accepted = true;
                    break;
                }
                factor *= 0.5;
            }
            let size = factor * step[0].hypot(step[1]);
            if !accepted || size < STEP_TOLERANCE {
                break;
            }
        }
        (alpha, beta, iterations)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spheroid(a: f64, phi: f64) -> Ellipsoid {
        let (s, c) = phi.sin_cos();
        Ellipsoid::new(
            Vec3::zeros(),
            Vec3::new(c, s, 0.0) * a,
            Vec3::new(-s, c, 0.0),
            Vec3::z(),
        )
        .unwrap()
    }

    #[test]
    fn reflection_law_and_printed_equations_hold() {
        let pinhole = Vec3::new(119.2, 0.0, 0.0);
        for &(a, phi) in &[(1.0, 0.0), (1.25, 0.5), (1.4, 2.0), (0.7, 1.0)] {
            let body = spheroid(a, phi);
            let s = Vec3::new(0.2, 0.7, 0.6).normalize();
            let d1 = -s;
            let n0 = (Vec3::x() + s).normalize();
            let r = solve_reflection(&body, &d1, &pinhole, &n0).unwrap();
            assert!(r.reflection_error_rad < 1e-13, "{}", r.reflection_error_rad);
            assert!(r.eq19_residual.abs() < 1e-13 && r.eq20_residual.abs() < 1e-13);
            assert!(r.iterations <= 8, "{} iterations", r.iterations);
            let u = check_uniqueness(&body, &d1, &pinhole, &r.point);
            assert!(
                u.unique && u.method == UniquenessMethod::Contraction,
                "{u:?}"
            );
        }
    }

    #[test]
    fn close_camera_uses_the_multistart_check() {
        // A pinhole 3 radii away: the contraction bound fails, the multistart still finds one root.
        let body = spheroid(1.3, 0.7);
        let pinhole = Vec3::new(3.0, 0.0, 0.0);
        let s = Vec3::new(-0.3, 0.8, 0.5).normalize();
        let n0 = (Vec3::x() + s).normalize();
        let r = solve_reflection(&body, &-s, &pinhole, &n0).unwrap();
        let u = check_uniqueness(&body, &-s, &pinhole, &r.point);
        assert_eq!(u.method, UniquenessMethod::Multistart);
        assert!(u.contraction_bound >= 1.0);
        assert!(u.unique, "{u:?}");
    }

    #[test]
    fn light_from_behind_has_no_reflection_point() {
        // d1 along +x, the pinhole on +x: nothing on the body faces both.
        let body = spheroid(1.2, 0.3);
        let pinhole = Vec3::new(119.2, 0.0, 0.0);
        let n0 = Vec3::new(0.0, 1.0, 0.0);
        assert!(solve_reflection(&body, &Vec3::x(), &pinhole, &n0).is_err());
    }
}
