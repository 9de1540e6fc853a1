//! The rig in three dimensions: frame, lights at (θ, Φ, side), the image plane, the scattering
//! plane of each light, a pinhole camera and the sessile cap. Pure geometry: no optics here.
//!
//! # Conventions (the whole crate uses these)
//! - **Frame.** The drop's centre of curvature is the origin, `z` points up (the substrate is
//!   horizontal), and the camera looks at the drop from far away on `+x`: the unit vector from the
//!   drop to the camera is `c = x̂` ([`to_camera`]).
//! - **Image plane.** Coordinates `(u, v) = (y, z)` in drop radii, as the camera sees the picture:
//!   `u` to the right, `v` up ([`image_plane_uv`]).
//! - **Lights.** A lateral light of azimuth θ (the paper's angle: θ = 0 is the backlight behind
//!   the drop, θ = 180° sits at the camera), elevation Φ (tilt above the horizontal plane of camera
//!   and backlight) and side σ = ±1 (right = +1, on the camera's +u side) stands in the direction
//!   `s = (−cos θ cos Φ, σ sin θ cos Φ, sin Φ)` ([`LightPosition::toward_light`]); its light
//!   propagates along `d = −s`.
//! - **Scattering angle.** `cos Θ = −s·c = cos θ cos Φ`; with Φ = 0, Θ = θ exactly.
//! - **Scattering plane.** It holds `c` and `s`. Its trace in the image plane is the unit vector
//!   `ê = (σ sin θ cos Φ, sin Φ) / sin Θ`, pointing to the light's side. A glare point with
//!   geometrical-optics position `w` at Θ (positive `w` on the light's side, p = 0 at
//!   `w = +cos(Θ/2)`) is seen at `(u, v) = w·ê`.
//! - **p = 0 normal.** The reflecting normal bisects camera and light: `n = (c + s)/|c + s|`,
//!   `|c + s| = 2 sin(Θ/2)`; its image position `(n_y, n_z)` has length `cos(Θ/2)`.
//! - **Sessile cap.** A drop of contact angle γ on a horizontal substrate is the part of the
//!   sphere whose outward normal makes an angle ≤ γ with `z`: `n_z ≥ cos γ`. The substrate is the
//!   plane `z = cos γ` (in radii).
//! - **Pinhole camera** (paper Eq. 17): the pinhole on `+x` at the lens–drop distance, the sensor
//!   behind it at the image distance with normal `x̂`. Sensor coordinates are reported as the
//!   picture is displayed (not inverted): `u` right, `v` up, in pixels from the principal point.
//!
//! Angles are degrees at this API, radians inside.

use crate::error::{require_in_range, require_positive, GlareError, Result};
use crate::units::{deg_to_rad, rad_to_deg};
use serde::{Deserialize, Serialize};

/// A 3-vector of the rig frame.
pub type Vec3 = nalgebra::Vector3<f64>;

/// The unit vector from the drop to the (distant) camera: `c = x̂`.
pub fn to_camera() -> Vec3 {
    Vec3::x()
}

/// Image-plane coordinates `(u, v) = (y, z)` of a point or direction of the rig frame.
pub fn image_plane_uv(point: &Vec3) -> [f64; 2] {
    [point.y, point.z]
}

/// The side of the picture a lateral light stands on, as the camera sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// `+u` (σ = +1).
    #[default]
    Right,
    /// `−u` (σ = −1).
    Left,
}

impl Side {
    /// σ = +1 for right, −1 for left.
    pub fn sign(self) -> f64 {
        match self {
            Side::Right => 1.0,
            Side::Left => -1.0,
        }
    }

    /// The other side (mirroring the rig in the `x–z` plane).
    pub fn mirrored(self) -> Side {
        match self {
            Side::Right => Side::Left,
            Side::Left => Side::Right,
        }
    }

    /// `right` or `left`.
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Right => "right",
            Side::Left => "left",
        }
    }

    /// Parses `right` / `left` (case-insensitive); the error names `field`.
    pub fn parse(field: &str, text: &str) -> Result<Side> {
        match text.trim().to_ascii_lowercase().as_str() {
            "right" | "r" | "+" | "+1" => Ok(Side::Right),
            "left" | "l" | "-" | "-1" => Ok(Side::Left),
            _ => Err(GlareError::invalid(field, text, "right or left")),
        }
    }
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Side {
    type Err = GlareError;
    fn from_str(s: &str) -> Result<Side> {
        Side::parse("side", s)
    }
}

/// Where a light stands: azimuth θ, elevation Φ (degrees) and side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LightPosition {
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    pub side: Side,
}

impl LightPosition {
    /// A checked light position: θ in [0°, 180°], Φ in [−90°, 90°].
    pub fn new(azimuth_deg: f64, elevation_deg: f64, side: Side) -> Result<LightPosition> {
        let light = LightPosition {
            azimuth_deg,
            elevation_deg,
            side,
        };
        light.validate("light")?;
        Ok(light)
    }

    /// Checks θ and Φ; `prefix` names the light in errors (`lights[0]` → `lights[0].azimuth_deg`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        crate::scene::limits::azimuth_deg(&format!("{prefix}.azimuth_deg"), self.azimuth_deg)?;
        crate::scene::limits::elevation_deg(
            &format!("{prefix}.elevation_deg"),
            self.elevation_deg,
        )?;
        Ok(())
    }

    /// The same light mirrored to the other side of the picture.
    pub fn mirrored(&self) -> LightPosition {
        LightPosition {
            side: self.side.mirrored(),
            ..*self
        }
    }

    /// Unit vector from the drop toward the light:
    /// `s = (−cos θ cos Φ, σ sin θ cos Φ, sin Φ)` (PHYSICS, "Rig geometry").
    pub fn toward_light(&self) -> Vec3 {
        let (st, ct) = deg_to_rad(self.azimuth_deg).sin_cos();
        let (sp, cp) = deg_to_rad(self.elevation_deg).sin_cos();
        Vec3::new(-ct * cp, self.side.sign() * st * cp, sp)
    }

    /// Unit propagation direction of the light, `d = −s` (the paper's `d_c,1`).
    pub fn propagation(&self) -> Vec3 {
        -self.toward_light()
    }

    /// Scattering angle Θ between the light's propagation and the direction to the camera,
    /// `cos Θ = cos θ cos Φ`, in degrees. Computed as `atan2(sin Θ, cos Θ)` so that it stays
    /// accurate near 0° and 180°; at Φ = 0 it returns θ exactly.
    pub fn scattering_angle_deg(&self) -> f64 {
        if self.elevation_deg == 0.0 {
            return self.azimuth_deg;
        }
        rad_to_deg(self.scattering_angle_rad())
    }

    /// Θ in radians (see [`LightPosition::scattering_angle_deg`]).
    pub fn scattering_angle_rad(&self) -> f64 {
        if self.elevation_deg == 0.0 {
            return deg_to_rad(self.azimuth_deg);
        }
        let (st, ct) = deg_to_rad(self.azimuth_deg).sin_cos();
        let (sp, cp) = deg_to_rad(self.elevation_deg).sin_cos();
        (st * cp).hypot(sp).atan2(ct * cp)
    }

    /// The scattering plane (camera direction and light direction). Undefined when the light is
    /// on the camera axis (Θ = 0° or 180°): then an error names the light's angles.
    pub fn scattering_plane(&self) -> Result<ScatteringPlane> {
        let s = self.toward_light();
        // Component of s across c; its length is sin Θ.
        let across = Vec3::new(0.0, s.y, s.z);
        let sin_theta = across.norm();
        if sin_theta < 1e-12 {
            return Err(GlareError::invalid(
                "light",
                format!(
                    "azimuth {}°, elevation {}°",
                    self.azimuth_deg, self.elevation_deg
                ),
                "a light off the camera axis (scattering angle strictly between 0° and 180°): \
                 on the axis the scattering plane is undefined",
            ));
        }
        let b = across / sin_theta;
        Ok(ScatteringPlane {
            scattering_angle_rad: self.scattering_angle_rad(),
            across: b,
            trace: [b.y, b.z],
        })
    }

    /// The outward normal of the p = 0 (external reflection) glare point: it bisects the
    /// directions to camera and light, `n = (c + s)/|c + s|`. Undefined for Θ = 0° (a light
    /// directly behind the drop: its grazing reflection covers the whole rim).
    pub fn reflection_normal(&self) -> Result<Vec3> {
        let sum = to_camera() + self.toward_light();
        let norm = sum.norm();
        if norm < 1e-12 {
            return Err(GlareError::invalid(
                "light",
                format!(
                    "azimuth {}°, elevation {}°",
                    self.azimuth_deg, self.elevation_deg
                ),
                "a light not directly behind the drop (scattering angle > 0°)",
            ));
        }
        Ok(sum / norm)
    }
}

/// The azimuth θ that gives scattering angle Θ at elevation Φ: `cos θ = cos Θ / cos Φ`.
/// An error when no azimuth reaches Θ at that elevation (|cos Θ| > cos Φ).
pub fn azimuth_for_scattering_angle(scattering_angle_deg: f64, elevation_deg: f64) -> Result<f64> {
    require_in_range("scattering_angle_deg", scattering_angle_deg, 0.0, 180.0)?;
    require_in_range("elevation_deg", elevation_deg, -90.0, 90.0)?;
    if elevation_deg == 0.0 {
        return Ok(scattering_angle_deg);
    }
    let cos_theta_s = deg_to_rad(scattering_angle_deg).cos();
    let cos_phi = deg_to_rad(elevation_deg).cos();
    let ratio = cos_theta_s / cos_phi;
    if ratio.is_nan() || ratio.abs() > 1.0 + 1e-12 || cos_phi <= 0.0 {
        return Err(GlareError::invalid(
            "elevation_deg",
            elevation_deg,
            format!(
                "an elevation at which some azimuth reaches Θ = {scattering_angle_deg}° \
                 (needs cos Φ ≥ |cos Θ|, i.e. |Φ| ≤ {:.4}°)",
                90.0 - (90.0 - scattering_angle_deg).abs()
            ),
        ));
    }
    Ok(rad_to_deg(ratio.clamp(-1.0, 1.0).acos()))
}

/// The scattering plane of one light: spanned by `c = x̂` and the unit vector `b` across it
/// toward the light. In-plane coordinates `(a, b)` (along `c`, along `b`) carry the 2D
/// geometrical-optics picture of the sphere's cross-section into the rig frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScatteringPlane {
    scattering_angle_rad: f64,
    across: Vec3,
    trace: [f64; 2],
}

impl ScatteringPlane {
    /// Θ in radians.
    pub fn scattering_angle_rad(&self) -> f64 {
        self.scattering_angle_rad
    }

    /// The unit trace `ê` of the plane in the image plane, pointing to the light's side.
    pub fn trace(&self) -> [f64; 2] {
        self.trace
    }

    /// The unit vector `b = (0, ê)` of the rig frame: across the camera axis, toward the light.
    pub fn across(&self) -> Vec3 {
        self.across
    }

    /// The plane's unit normal `c × b`.
    pub fn normal(&self) -> Vec3 {
        to_camera().cross(&self.across)
    }

    /// Image-plane position `(u, v) = w·ê` of a glare point at GO position `w`.
    pub fn image_position(&self, w: f64) -> [f64; 2] {
        [w * self.trace[0], w * self.trace[1]]
    }

    /// The rig-frame point (or direction) with in-plane coordinates `a` along `c` and `b`
    /// across: `a·c + b·b̂`.
    pub fn point(&self, along_camera: f64, across: f64) -> Vec3 {
        to_camera() * along_camera + self.across * across
    }

    /// The exit point on the unit sphere of a ray that leaves toward the camera at GO position
    /// `w`: `w·b̂ + √(1 − w²)·c` (the camera-facing hemisphere).
    pub fn exit_point(&self, w: f64) -> Vec3 {
        let w = w.clamp(-1.0, 1.0);
        self.point((1.0 - w * w).max(0.0).sqrt(), w)
    }
}

/// A sessile spherical cap of contact angle γ: the points of the unit sphere with `z ≥ cos γ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphericalCap {
    contact_angle_deg: f64,
    substrate_z: f64,
}

impl SphericalCap {
    /// A cap with contact angle γ in (0°, 180°).
    pub fn new(contact_angle_deg: f64) -> Result<SphericalCap> {
        if !(contact_angle_deg.is_finite() && contact_angle_deg > 0.0 && contact_angle_deg < 180.0)
        {
            return Err(GlareError::invalid(
                "droplet.contact_angle_deg",
                contact_angle_deg,
                "an angle in (0, 180) degrees",
            ));
        }
        Ok(SphericalCap {
            contact_angle_deg,
            substrate_z: deg_to_rad(contact_angle_deg).cos(),
        })
    }

    /// γ in degrees.
    pub fn contact_angle_deg(&self) -> f64 {
        self.contact_angle_deg
    }

    /// Height of the substrate plane, `z = cos γ`, in drop radii.
    pub fn substrate_z(&self) -> f64 {
        self.substrate_z
    }

    /// Radius of the contact line, `sin γ`, in drop radii.
    pub fn contact_line_radius(&self) -> f64 {
        deg_to_rad(self.contact_angle_deg).sin()
    }

    /// Whether a point of the unit sphere (equivalently its outward normal) lies on the cap.
    pub fn contains(&self, point_on_sphere: &Vec3) -> bool {
        point_on_sphere.z >= self.substrate_z
    }

    /// Whether the straight segment from `a` to `b` goes below the substrate plane. A chord
    /// between two cap points never does (z is linear along it), so inside the drop this is the
    /// test that a ray meets the substrate before it reaches the sphere again.
    pub fn segment_meets_substrate(&self, a: &Vec3, b: &Vec3) -> bool {
        a.z < self.substrate_z || b.z < self.substrate_z
    }
}

/// A pinhole camera on `+x` (paper Eq. 17): pinhole at `(distance, 0, 0)` in mm from the drop
/// centre, sensor at `image_distance` behind it with normal `x̂`, square pixels of `pixel_pitch`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PinholeCamera {
    /// Lens (pinhole) to drop-centre distance, mm.
    pub distance_mm: f64,
    /// Pinhole to sensor distance, mm.
    pub image_distance_mm: f64,
    /// Pixel pitch, mm.
    pub pixel_pitch_mm: f64,
}

impl PinholeCamera {
    /// A camera focused on the drop by the thin-lens equation: `1/f = 1/l + 1/d`.
    pub fn focused(distance_mm: f64, focal_length_mm: f64, pixel_pitch_mm: f64) -> Result<Self> {
        require_positive("camera.distance_mm", distance_mm)?;
        require_positive("camera.focal_length_mm", focal_length_mm)?;
        require_positive("camera.pixel_pitch_um", pixel_pitch_mm)?;
        if distance_mm <= focal_length_mm {
            return Err(GlareError::invalid(
                "camera.distance_mm",
                distance_mm,
                format!(
                    "a lens–drop distance larger than the focal length {focal_length_mm} mm \
                     (otherwise the lens forms no real image)"
                ),
            ));
        }
        Ok(PinholeCamera {
            distance_mm,
            image_distance_mm: focal_length_mm * distance_mm / (distance_mm - focal_length_mm),
            pixel_pitch_mm,
        })
    }

    /// Pinhole position `p_a`, mm.
    pub fn pinhole_mm(&self) -> Vec3 {
        Vec3::new(self.distance_mm, 0.0, 0.0)
    }

    /// Magnification of the drop's centre plane onto the sensor, `d / l`.
    pub fn magnification(&self) -> f64 {
        self.image_distance_mm / self.distance_mm
    }

    /// Sensor position of a rig-frame point (mm), in pixels from the principal point, displayed
    /// orientation (u right, v up): the ray from the point through the pinhole (paper Eq. 21)
    /// meets the sensor plane (Eq. 22). `None` for points at or behind the pinhole plane.
    pub fn project_px(&self, point_mm: &Vec3) -> Option<[f64; 2]> {
        let depth = self.distance_mm - point_mm.x;
        if depth <= 0.0 {
            return None;
        }
        let scale = self.image_distance_mm / depth / self.pixel_pitch_mm;
        Some([point_mm.y * scale, point_mm.z * scale])
    }

    /// Pixels per mm in the drop's centre plane: magnification / pixel pitch.
    pub fn pixels_per_mm(&self) -> f64 {
        self.magnification() / self.pixel_pitch_mm
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn horizontal_light_keeps_its_azimuth_exactly() {
        for theta in [0.0, 1e-9, 37.25, 95.0, 96.4998, 145.0, 179.9999, 180.0] {
            for side in [Side::Right, Side::Left] {
                let light = LightPosition::new(theta, 0.0, side).unwrap();
                assert_eq!(light.scattering_angle_deg(), theta);
                assert_eq!(azimuth_for_scattering_angle(theta, 0.0).unwrap(), theta);
            }
        }
    }

    #[test]
    fn scattering_angle_closed_form() {
        for &(theta, phi) in &[(95.0, 45.0), (120.0, 30.0), (10.0, 80.0), (170.0, -20.0)] {
            let light = LightPosition::new(theta, phi, Side::Left).unwrap();
            let expect = (deg_to_rad(theta).cos() * deg_to_rad(phi).cos()).acos();
            assert!(close(light.scattering_angle_rad(), expect, 1e-14));
            let s = light.toward_light();
            assert!(close(s.norm(), 1.0, 1e-15));
            assert!(close((-s.dot(&to_camera())).acos(), expect, 1e-14));
            // Inverse: the azimuth that keeps Θ at this elevation.
            let back = azimuth_for_scattering_angle(light.scattering_angle_deg(), phi).unwrap();
            assert!(close(back, theta, 1e-9), "{back} vs {theta}");
        }
        // Φ = ±90°: the light overhead (or below) is always at Θ = 90°, trace straight up/down.
        for phi in [90.0, -90.0] {
            let light = LightPosition::new(33.0, phi, Side::Right).unwrap();
            assert!(close(light.scattering_angle_deg(), 90.0, 1e-12));
            let trace = light.scattering_plane().unwrap().trace();
            assert!(close(trace[0], 0.0, 1e-15) && close(trace[1], phi.signum(), 1e-15));
        }
        assert!(azimuth_for_scattering_angle(96.5, 89.0).is_err());
        assert!(azimuth_for_scattering_angle(96.5, 83.0).is_ok());
    }

    #[test]
    fn trace_points_to_the_light_side_and_is_mirrored() {
        let right = LightPosition::new(95.0, 45.0, Side::Right).unwrap();
        let left = right.mirrored();
        let (tr, tl) = (
            right.scattering_plane().unwrap().trace(),
            left.scattering_plane().unwrap().trace(),
        );
        assert!(tr[0] > 0.0 && tl[0] < 0.0);
        assert_eq!(tr[0], -tl[0]);
        assert_eq!(tr[1], tl[1]);
        assert!(close(tr[0].hypot(tr[1]), 1.0, 1e-15));
        // ê = (σ sin θ cos Φ, sin Φ)/sin Θ
        let sin_t = right.scattering_angle_rad().sin();
        let expect = [
            deg_to_rad(95.0).sin() * deg_to_rad(45.0).cos() / sin_t,
            deg_to_rad(45.0).sin() / sin_t,
        ];
        assert!(close(tr[0], expect[0], 1e-15) && close(tr[1], expect[1], 1e-15));
    }

    #[test]
    fn reflection_normal_is_the_exit_point_of_w_cos_half_theta() {
        for &(theta, phi, side) in &[
            (95.0, 0.0, Side::Right),
            (95.0, 45.0, Side::Left),
            (140.0, 30.0, Side::Right),
            (5.0, 2.0, Side::Right),
        ] {
            let light = LightPosition::new(theta, phi, side).unwrap();
            let n = light.reflection_normal().unwrap();
            let plane = light.scattering_plane().unwrap();
            let w = (0.5 * light.scattering_angle_rad()).cos();
            assert!((plane.exit_point(w) - n).norm() < 1e-14);
            let uv = plane.image_position(w);
            assert!(close(uv[0], n.y, 1e-15) && close(uv[1], n.z, 1e-15));
            // Law of reflection: incoming d reflects about n into c.
            let d = light.propagation();
            let reflected = d - n * (2.0 * d.dot(&n));
            assert!((reflected - to_camera()).norm() < 1e-14);
        }
        assert!(LightPosition::new(0.0, 0.0, Side::Right)
            .unwrap()
            .scattering_plane()
            .is_err());
        assert!(LightPosition::new(0.0, 0.0, Side::Right)
            .unwrap()
            .reflection_normal()
            .is_err());
        // Light at the camera: reflected straight back from the centre of the picture.
        let back = LightPosition::new(180.0, 0.0, Side::Right).unwrap();
        assert!((back.reflection_normal().unwrap() - to_camera()).norm() < 1e-15);
    }

    #[test]
    fn bad_input_names_the_field() {
        let msg = LightPosition::new(95.0, 91.0, Side::Right)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("elevation_deg") && msg.contains("91"), "{msg}");
        let msg = LightPosition::new(-1.0, 0.0, Side::Right)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("azimuth_deg"), "{msg}");
        let msg = Side::parse("--side", "up").unwrap_err().to_string();
        assert!(
            msg.contains("--side") && msg.contains("right or left"),
            "{msg}"
        );
        for bad in [0.0, 180.0, -3.0, f64::NAN] {
            assert!(SphericalCap::new(bad).is_err());
        }
        assert!(PinholeCamera::focused(50.0, 60.0, 0.01).is_err());
    }

    #[test]
    fn cap_and_camera() {
        let cap = SphericalCap::new(80.0).unwrap();
        assert!(close(cap.substrate_z(), deg_to_rad(80.0).cos(), 1e-15));
        assert!(cap.contains(&Vec3::z()));
        assert!(!cap.contains(&Vec3::new(1.0, 0.0, 0.0)));
        let half = SphericalCap::new(90.0).unwrap();
        assert!(half.segment_meets_substrate(&Vec3::z(), &Vec3::new(0.0, 0.0, -1.0)));
        assert!(!half.segment_meets_substrate(&Vec3::z(), &Vec3::new(0.0, 0.6, 0.8)));
        let camera = PinholeCamera::focused(119.2, 60.0, 0.01).unwrap();
        assert!(close(camera.image_distance_mm, 60.0 * 119.2 / 59.2, 1e-12));
        // A point of the centre plane images at magnification d/l.
        let px = camera.project_px(&Vec3::new(0.0, 1.0, -0.5)).unwrap();
        assert!(close(px[0], camera.pixels_per_mm(), 1e-9));
        assert!(close(px[1], -0.5 * camera.pixels_per_mm(), 1e-9));
        assert!(camera.project_px(&Vec3::new(200.0, 0.0, 0.0)).is_none());
    }
}
