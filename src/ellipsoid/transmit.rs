//! The p = 1 glare point of a parallel light through an ellipsoid (two refractions, Snell's law
//! in vector form), found as the sensor pixel whose back-traced ray leaves the drop toward the
//! light. Used for the backlight's glare point Δ_B (paper Fig. 14b).

use super::body::{tangent_basis, Ellipsoid};
use crate::geometry::{PinholeCamera, Vec3};

/// Newton stops when the residual direction error is below this (radians).
const DIRECTION_TOLERANCE: f64 = 1e-13;
const MAX_ITERATIONS: usize = 60;
/// Central-difference step of the Newton Jacobian, pixels.
const FD_STEP_PX: f64 = 1e-3;

/// A traced p = 1 ray: in at `entry`, out at `exit` toward the pinhole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transmission {
    /// Sensor position, pixels (u right, v up).
    pub sensor_px: [f64; 2],
    /// Where the light leaves the drop toward the pinhole, mm.
    pub exit: Vec3,
    /// Where it enters, mm.
    pub entry: Vec3,
    /// Outward unit normals at exit and entry.
    pub exit_normal: Vec3,
    pub entry_normal: Vec3,
    /// Angle of incidence at entry (outside), and of the internal ray at the exit surface, radians.
    pub entry_incidence_rad: f64,
    pub exit_internal_incidence_rad: f64,
    /// Angle between the back-traced exit direction and the reversed light direction, radians.
    pub direction_error_rad: f64,
    pub iterations: usize,
}

/// Snell's law in vector form: unit `dir` hitting a surface with unit normal `n` facing it
/// (n·dir < 0), index ratio `eta` = n_incident / n_transmitted. `None` on total internal reflection.
pub fn refract(dir: &Vec3, n: &Vec3, eta: f64) -> Option<Vec3> {
    let cos_i = -dir.dot(n);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    (k >= 0.0).then(|| (dir * eta + n * (eta * cos_i - k.sqrt())).normalize())
}

/// Back-traces the pixel `sensor_px` through the pinhole into the ellipsoid of relative index
/// `m`: returns (exit point, entry point, direction leaving the drop on the light's side).
fn back_trace(
    body: &Ellipsoid,
    camera: &PinholeCamera,
    m: f64,
    sensor_px: [f64; 2],
) -> Option<(Vec3, Vec3, Vec3, Vec3)> {
    let k = camera.pixel_pitch_mm / camera.image_distance_mm;
    let pinhole = camera.pinhole_mm();
    // The object-side ray of pixel (u, v): y/(l − x) = k u, z/(l − x) = k v (PinholeCamera::project_px).
    let b = Vec3::new(-1.0, k * sensor_px[0], k * sensor_px[1]).normalize();
    let (t1, _) = body.ray_intersections(&pinhole, &b)?;
    if t1 <= 0.0 {
        return None;
    }
    let exit = pinhole + b * t1;
    let n_exit = body.outward_normal_at(&exit);
    let inside = refract(&b, &n_exit, 1.0 / m)?;
    let entry = body.chord_end(&exit, &inside)?;
    let n_entry = body.outward_normal_at(&entry);
    let out = refract(&inside, &(-n_entry), m)?;
    Some((exit, entry, inside, out))
}

/// Solves for the p = 1 ray of light propagating along `d1` that reaches the pinhole, by Newton
/// on the sensor position (central-difference Jacobian) from `start_px`.
pub fn solve_transmission(
    body: &Ellipsoid,
    camera: &PinholeCamera,
    m: f64,
    d1: &Vec3,
    start_px: [f64; 2],
) -> Option<Transmission> {
    let (w1, w2) = tangent_basis(d1);
    // Back-traced, the ray must leave along −d1: residual = its components across d1.
    let residual = |s: [f64; 2]| -> Option<[f64; 2]> {
        let (_, _, _, out) = back_trace(body, camera, m, s)?;
        (out.dot(d1) < 0.0).then(|| [out.dot(&w1), out.dot(&w2)])
    };
    let mut s = start_px;
    let mut r = residual(s)?;
    let mut iterations = 0;
    // Iterate past the tolerance while the residual still falls (the Jacobian is approximate,
    // so convergence is fast-linear), down to the rounding floor of the trace.
    'newton: while r[0].hypot(r[1]) > 1e-17 && iterations < MAX_ITERATIONS {
        iterations += 1;
        let h = FD_STEP_PX;
        let col = |i: usize| -> Option<[f64; 2]> {
            let (mut a, mut b) = (s, s);
            a[i] += h;
            b[i] -= h;
            let (ra, rb) = (residual(a)?, residual(b)?);
            Some([(ra[0] - rb[0]) / (2.0 * h), (ra[1] - rb[1]) / (2.0 * h)])
        };
        let (Some(c0), Some(c1)) = (col(0), col(1)) else {
            break;
        };
        let det = c0[0] * c1[1] - c1[0] * c0[1];
        if !(det.is_finite() && det != 0.0) {
            break;
        }
        let step = [
            (c1[1] * r[0] - c1[0] * r[1]) / det,
            (c0[0] * r[1] - c0[1] * r[0]) / det,
        ];
        let norm0 = r[0].hypot(r[1]);
        let mut factor = 1.0;
        loop {
            let trial = [s[0] - factor * step[0], s[1] - factor * step[1]];
            if let Some(rt) = residual(trial) {
                if rt[0].hypot(rt[1]) < norm0 {
                    s = trial;
                    r = rt;
                    break;
                }
            }
            factor *= 0.5;
            if factor < 1e-12 {
                break 'newton;
            }
        }
    }
    if r[0].hypot(r[1]) > DIRECTION_TOLERANCE {
        return None;
    }
    let (exit, entry, inside, out) = back_trace(body, camera, m, s)?;
    let n_exit = body.outward_normal_at(&exit);
    let n_entry = body.outward_normal_at(&entry);
    let angle = |a: &Vec3, b: &Vec3| a.cross(b).norm().atan2(a.dot(b));
    Some(Transmission {
        sensor_px: s,
        exit,
        entry,
        exit_normal: n_exit,
        entry_normal: n_entry,
        entry_incidence_rad: angle(&(-d1), &n_entry),
        exit_internal_incidence_rad: angle(&(-inside), &n_exit),
        direction_error_rad: angle(&out, &(-d1)),
        iterations,
    })
}

/// Fresnel-free GO differential cross-section dσ/dΩ (mm²/sr) of the p = 1 ray through `entry`:
/// the incident area per solid angle of the exit directions, by central differences of the
/// forward trace over the incident ray's position across `d1`.
pub fn transmission_cross_section(
    body: &Ellipsoid,
    m: f64,
    d1: &Vec3,
    entry: &Vec3,
) -> Option<f64> {
    let (w1, w2) = tangent_basis(d1);
    let (a_max, _) = body.axis_extremes();
    let back = body.center() - d1 * (4.0 * a_max);
    let base = entry - back;
    let (y0, z0) = (base.dot(&w1), base.dot(&w2));
    let trace = |y: f64, z: f64| -> Option<Vec3> {
        let origin = back + w1 * y + w2 * z;
        let (t1, _) = body.ray_intersections(&origin, d1)?;
        let p = origin + d1 * t1;
        let inside = refract(d1, &body.outward_normal_at(&p), 1.0 / m)?;
        let q = body.chord_end(&p, &inside)?;
        refract(&inside, &(-body.outward_normal_at(&q)), m)
    };
    let h = 1e-6 * a_max;
    let diff = |dy: f64, dz: f64| -> Option<Vec3> {
        Some((trace(y0 + dy, z0 + dz)? - trace(y0 - dy, z0 - dz)?) / (2.0 * h))
    };
    let (e, ey, ez) = (trace(y0, z0)?, diff(h, 0.0)?, diff(0.0, h)?);
    let sigma = 1.0 / e.dot(&ey.cross(&ez)).abs();
    sigma.is_finite().then_some(sigma)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_central_ray_and_ball_lens_cross_section() {
        let body = Ellipsoid::new(Vec3::zeros(), Vec3::x(), Vec3::y(), Vec3::z()).unwrap();
        let camera = PinholeCamera::focused(119.2, 60.0, 0.01).unwrap();
        let m = 1.3375;
        let t = solve_transmission(&body, &camera, m, &Vec3::x(), [3.0, -2.0]).unwrap();
        assert!(
            t.sensor_px[0].abs() < 1e-9 && t.sensor_px[1].abs() < 1e-9,
            "{:?}",
            t.sensor_px
        );
        assert!((t.exit - Vec3::x()).norm() < 1e-9 && (t.entry + Vec3::x()).norm() < 1e-9);
        // Paraxial ball lens of radius a: effective focal length f = m a / (2(m − 1)) from its
        // principal plane through the centre, so a ray at height δ leaves at angle δ/f and
        // dσ/dΩ = π δ² / (π (δ/f)²) = f².
        let f = m / (2.0 * (m - 1.0));
        let sigma = transmission_cross_section(&body, m, &Vec3::x(), &t.entry).unwrap();
        assert!((sigma / (f * f) - 1.0).abs() < 1e-4, "{sigma} vs {}", f * f);
    }

    #[test]
    fn snell_vector_form() {
        let n = Vec3::z();
        let d = Vec3::new(0.6, 0.0, -0.8);
        let t = refract(&d, &n, 1.0 / 1.33).unwrap();
        // sin i = 1.33 sin t
        assert!((0.6 - 1.33 * t.x).abs() < 1e-14 && t.z < 0.0);
        assert!(refract(&Vec3::new(0.9, 0.0, -(0.19f64).sqrt()), &n, 1.33).is_none());
    }
}
