//! The lateral lights' channels: glare points painted along the trace of each light's
//! scattering plane.
//!
//! **Along the trace** the spot's profile is the van de Hulst–Wang image I(w) of paper Eq. 4
//! ([`crate::glare::glare_image`]): for a sphere the full Mie image (every order, diffraction and
//! the edge peaks) on the whole trace −1.15 ≤ w ≤ 1.15; for an ellipsoid the image of the
//! external reflection (Debye p = 0 without diffraction) of the sphere of the drop's radius, put
//! at the ellipsoid's reflection point and stretched along the trace by R_n/a (R_n the normal
//! radius of curvature of the surface in the scattering plane: over the aperture the reflection
//! point moves by R_n·δθ/2 instead of a·δθ/2).
//!
//! **Position.** A point of the far-field image at w leaves the sphere at the exit point
//! E(w) = w·b̂ + √(1−w²)·ĉ (radius a); the lens maps the focus plane, so its sensor position is
//! the pinhole projection of a·E(w) (the chief ray; to first order in a/l the rest of the pupil
//! spreads symmetrically about it). Sensor position along the trace: s(w) = w·a·l/(l − a·E_x).
//!
//! **Across the trace** (the issue asks for "the lens aperture's point-spread function"): the
//! diffraction line-spread function of the circular pupil, *convolved with the geometric spread*
//! of the out-of-plane pupil coordinate δψ. Rotating the scattering plane by δψ/sin Θ about the
//! incident direction moves the exit point out of the plane, and where its ray crosses the fixed
//! focus plane is t = −δψ·a·w·cot Θ (derived in the module's tests' comment and checked there
//! against a ray trace): the spot is ±a·β·|w cot Θ| wide across, a semicircle law over the
//! circular pupil (β the half-aperture). At Θ = 95° that is ±0.5 px for the paper's rig, at 145°
//! ±9 px; the PSF alone would be wrong there.
//!
//! **Brightness** (absolute, relative to the backlight's irradiance E_b): the power the pupil
//! collects is E_i/k² ∫|S|² dΩ; with the in-plane mean of |S|² from Parseval,
//! ∫|A|²dw = (2π/x)∫|S|²dθ, the irradiance density along the trace is
//! `E_i · a²β/(4x) · |A(w)|² · dw/ds`. For the ellipsoid the GO power of the reflection,
//! E_i·πβ²·R_F(i)·R1R2/4 (R1, R2 the principal radii at the reflection point, R_F the
//! unpolarised Fresnel reflectance at its incidence i), spread with the normalised p = 0 profile.

use super::body::DropBody;
use super::optics::CrossProfile;
use super::Raster;
use crate::debye::Component;
use crate::error::Result;
use crate::geometry::{LightPosition, PinholeCamera, ScatteringPlane, Vec3};
use crate::glare::{glare_image, DebyeAmplitudes, GlareImage, ImageSetup, Lens, MieAmplitudes};
use crate::go;
use crate::mie::TermRule;
use crate::units::rad_to_deg;
use num_complex::Complex64;
use rayon::prelude::*;

/// Mie term rule of the images (tail below 1e-10 of the rms amplitude).
pub const TERM_RULE: TermRule = TermRule::Tolerance(1e-10);
/// Quadrature tolerance of the images, relative to their peak.
pub const IMAGE_TOLERANCE: f64 = 1e-6;

/// Irradiance along a straight segment of the trace with its across half-width.
#[derive(Debug, Clone)]
pub struct LineProfile {
    /// Object-plane point (y, z), mm, where s = 0.
    pub origin_mm: [f64; 2],
    /// Unit trace direction ê in (u, v).
    pub trace: [f64; 2],
    /// Increasing positions along the trace from `origin_mm`, mm.
    pub s_mm: Vec<f64>,
    /// Irradiance × length (relative to the backlight's irradiance), mm.
    pub density_mm: Vec<f64>,
    /// Across half-width of the geometric spread, mm.
    pub half_width_mm: Vec<f64>,
}

impl LineProfile {
    fn sample(&self, s: f64) -> Option<(f64, f64)> {
        let n = self.s_mm.len();
        if n < 2 || !(s >= self.s_mm[0] && s <= self.s_mm[n - 1]) {
            return None;
        }
        let i = self.s_mm.partition_point(|&v| v <= s).clamp(1, n - 1) - 1;
        let f = (s - self.s_mm[i]) / (self.s_mm[i + 1] - self.s_mm[i]);
        Some((
            self.density_mm[i] * (1.0 - f) + self.density_mm[i + 1] * f,
            self.half_width_mm[i] * (1.0 - f) + self.half_width_mm[i + 1] * f,
        ))
    }

    /// ∫ density ds: the power reaching the sensor, in background-pixel units × mm² / px².
    pub fn power_mm2(&self) -> f64 {
        self.s_mm
            .windows(2)
            .zip(self.density_mm.windows(2))
            .map(|(s, d)| 0.5 * (s[1] - s[0]) * (d[0] + d[1]))
            .sum()
    }

    /// Adds the profile's irradiance, integrated over each pixel by `ss`² samples, to `plane`.
    pub fn render(&self, cross: &CrossProfile, raster: &Raster, ss: usize, plane: &mut [f32]) {
        let n = self.s_mm.len();
        if n < 2 {
            return;
        }
        let px = raster.px_per_mm;
        let (s0, s1) = (self.s_mm[0], self.s_mm[n - 1]);
        let h_max = self.half_width_mm.iter().fold(0.0f64, |m, v| m.max(*v));
        let reach = cross.reach(h_max);
        let [eu, ev] = self.trace;
        let (ou, ov) = (self.origin_mm[0] * px, self.origin_mm[1] * px);
        // bounding box of the band in pixels
        let corners = [(s0, -reach), (s0, reach), (s1, -reach), (s1, reach)]
            .map(|(s, t)| (ou + (s * eu - t * ev) * px, ov + (s * ev + t * eu) * px));
        let (umin, umax, vmin, vmax) = corners.iter().fold(
            (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
            |(a, b, c, d), &(u, v)| (a.min(u), b.max(u), c.min(v), d.max(v)),
        );
        let (c0, r0) = raster.pixel_of(umin - 1.0, vmax + 1.0);
        let (c1, r1) = raster.pixel_of(umax + 1.0, vmin - 1.0);
        let (w, h) = (raster.width as i64, raster.height as i64);
        let (c0, c1) = (c0.clamp(0, w - 1), c1.clamp(0, w - 1));
        let (r0, r1) = (r0.clamp(0, h - 1), r1.clamp(0, h - 1));
        if c0 > c1 || r0 > r1 {
            return;
        }
        let width = raster.width as usize;
        let inv = 1.0 / (ss * ss) as f64;
        let rows = &mut plane[r0 as usize * width..(r1 as usize + 1) * width];
        rows.par_chunks_mut(width)
            .enumerate()
            .for_each(|(k, line)| {
                let row = r0 as usize + k;
                for (col, out) in line
                    .iter_mut()
                    .enumerate()
                    .take(c1 as usize + 1)
                    .skip(c0 as usize)
                {
                    let (uc, vc) = raster.centre_uv(col, row);
                    let mut sum = 0.0;
                    for i in 0..ss {
                        for j in 0..ss {
                            let u = uc + (i as f64 + 0.5) / ss as f64 - 0.5;
                            let v = vc + (j as f64 + 0.5) / ss as f64 - 0.5;
                            let (du, dv) = ((u - ou) / px, (v - ov) / px);
                            let s = du * eu + dv * ev;
                            let t = -du * ev + dv * eu;
                            if let Some((density, half)) = self.sample(s) {
                                if t.abs() <= cross.reach(half) {
                                    sum += density * cross.at(t, half);
                                }
                            }
                        }
                    }
                    // irradiance relative to E_b, averaged over the pixel
                    *out += (sum * inv) as f32;
                }
            });
    }
}

/// One lateral light as the renderer sees it.
#[derive(Debug, Clone)]
pub struct LateralLight {
    pub name: String,
    pub position: LightPosition,
    /// Vacuum peak wavelength, nm.
    pub wavelength_nm: f64,
    /// Relative index of the drop there.
    pub m: f64,
    /// Size parameter of the drop there.
    pub x: f64,
    /// Irradiance on the drop relative to the backlight's.
    pub irradiance: f64,
}

/// The optics shared by the lateral lights of a frame.
#[derive(Debug, Clone, Copy)]
pub struct LensGeometry {
    pub camera: PinholeCamera,
    /// Half-aperture angle b/l, radians.
    pub half_aperture_rad: f64,
}

/// A computed line: the profile and the image it came from.
#[derive(Debug, Clone)]
pub struct SphereLine {
    pub profile: LineProfile,
    pub image: GlareImage,
}

/// The w grid of a sphere's line image: −1.15…1.15 at ≥ 6 samples per pixel.
pub fn sphere_w_grid(radius_px: f64) -> Vec<f64> {
    let step = (1.0 / (6.0 * radius_px)).min(0.002);
    let n = (2.3 / step).ceil() as usize;
    (0..=n).map(|k| -1.15 + 2.3 * k as f64 / n as f64).collect()
}

/// The full Mie image of a sphere for one light, as a line profile along its trace.
pub fn sphere_line(
    radius_mm: f64,
    light: &LateralLight,
    lens: &LensGeometry,
    radius_px: f64,
) -> Result<SphereLine> {
    let plane = light.position.scattering_plane()?;
    let theta_deg = rad_to_deg(plane.scattering_angle_rad());
    let mut setup = ImageSetup::new(
        light.x,
        theta_deg,
        Lens::HalfAngleDeg(rad_to_deg(lens.half_aperture_rad)),
    );
    setup.w = sphere_w_grid(radius_px);
    setup.tolerance = IMAGE_TOLERANCE;
    let source = MieAmplitudes::new(light.x, Complex64::new(light.m, 0.0), TERM_RULE)?;
    let image = glare_image(&setup, &source)?;
    let profile = sphere_profile(radius_mm, light, lens, &plane, &image);
    Ok(SphereLine { profile, image })
}

/// Maps a sphere's image I(w) onto the sensor trace (see the module doc).
pub fn sphere_profile(
    radius_mm: f64,
    light: &LateralLight,
    lens: &LensGeometry,
    plane: &ScatteringPlane,
    image: &GlareImage,
) -> LineProfile {
    let a = radius_mm;
    let l = lens.camera.distance_mm;
    let beta = lens.half_aperture_rad;
    let cot = 1.0 / plane.scattering_angle_rad().tan();
    let s: Vec<f64> = image
        .w()
        .iter()
        .map(|&w| {
            let ex = (1.0 - w * w).max(0.0).sqrt();
            w * a * l / (l - a * ex)
        })
        .collect();
    let scale = light.irradiance * a * a * beta / (4.0 * light.x);
    let n = s.len();
    let density = (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let dw_ds = (image.w()[hi] - image.w()[lo]) / (s[hi] - s[lo]);
            scale * image.intensity()[i] * dw_ds
        })
        .collect();
    let half_width = image
        .w()
        .iter()
        .map(|&w| a * beta * (w * cot).abs())
        .collect();
    LineProfile {
        origin_mm: [0.0, 0.0],
        trace: plane.trace(),
        s_mm: s,
        density_mm: density,
        half_width_mm: half_width,
    }
}

/// Sensor position (u, v) px of a glare point of the rig module ([`crate::rig::glare_points`]):
/// the pinhole projection of its exit point (the last point of its ray path, drop radii) on a
/// sphere of `radius_mm` (the chief ray of the spot; see the module doc).
pub fn sphere_point_px(
    radius_mm: f64,
    point: &crate::rig::RigGlarePoint,
    camera: &PinholeCamera,
) -> Option<[f64; 2]> {
    let exit = point.path.last()?;
    camera.project_px(&(Vec3::new(exit[0], exit[1], exit[2]) * radius_mm))
}

/// The p = 0 spot of one light on an ellipsoid.
#[derive(Debug, Clone)]
pub struct EllipsoidSpot {
    pub profile: LineProfile,
    /// Sensor position of the reflection point, px.
    pub sensor_px: [f64; 2],
    /// Reflection point, mm.
    pub surface_mm: Vec3,
    pub incidence_deg: f64,
    /// Principal-radii product R1·R2 = 1/K, mm².
    pub radii_product_mm2: f64,
    /// Power relative to the backlight (mm², E_b·mm² units).
    pub power_mm2: f64,
    pub reflectance: f64,
}

/// The image of the external reflection of the equivalent sphere, reusable across shapes.
pub fn reflection_image(
    light: &LateralLight,
    lens: &LensGeometry,
    radius_px: f64,
) -> Result<GlareImage> {
    let plane = light.position.scattering_plane()?;
    let theta = plane.scattering_angle_rad();
    let w0 = (0.5 * theta).cos();
    let step = (1.0 / (6.0 * radius_px)).min(0.002);
    let half = 0.6 * lens.half_aperture_rad + 0.04;
    let n = (2.0 * half / step).ceil() as usize;
    let mut setup = ImageSetup::new(
        light.x,
        rad_to_deg(theta),
        Lens::HalfAngleDeg(rad_to_deg(lens.half_aperture_rad)),
    );
    setup.w = (0..=n)
        .map(|k| w0 - half + 2.0 * half * k as f64 / n as f64)
        .collect();
    setup.tolerance = IMAGE_TOLERANCE;
    let mie = MieAmplitudes::new(light.x, Complex64::new(light.m, 0.0), TERM_RULE)?;
    let source = DebyeAmplitudes::new(mie.coefficients(), Component::ExternalReflection)?;
    glare_image(&setup, &source)
}

/// The p = 0 spot of `light` at the reflection point `point` that the ellipsoid module's forward
/// model found on `body` (paper Eqs. 18–22), from the equivalent sphere's reflection `image`.
pub fn ellipsoid_spot(
    body: &DropBody,
    point: &crate::ellipsoid::GlarePoint,
    light: &LateralLight,
    lens: &LensGeometry,
    image: &GlareImage,
) -> Result<EllipsoidSpot> {
    let plane = light.position.scattering_plane()?;
    let [px, py, pz] = point.surface_point;
    let x = Vec3::new(px, py, pz);
    let sensor_px = point.sensor_px;
    let n = body.normal(&x);
    let incidence_deg = point.incidence_deg;
    let fresnel = go::fresnel(light.m, (90.0 - incidence_deg).max(1e-9))?;
    let reflectance = 0.5 * (fresnel.reflectance_par + fresnel.reflectance_perp);
    let radii_product = point.principal_radii_mm[0] * point.principal_radii_mm[1];
    let beta = lens.half_aperture_rad;
    let power =
        light.irradiance * std::f64::consts::PI * beta * beta * reflectance * radii_product / 4.0;
    // tangent along the scattering plane and across it, at the reflection point
    let b = plane.across();
    let along = (b - n * b.dot(&n)).try_normalize(1e-12).unwrap_or(b);
    let perp = n.cross(&along);
    let r_along = 1.0 / body.normal_curvature(&x, &along);
    let r_perp = 1.0 / body.normal_curvature(&x, &perp);
    let a = body.radius_mm();
    let l = lens.camera.distance_mm;
    let persp = l / (l - x.x);
    let theta = plane.scattering_angle_rad();
    let w0 = (0.5 * theta).cos();
    let s_mm: Vec<f64> = image
        .w()
        .iter()
        .map(|&w| (w - w0) * r_along * persp)
        .collect();
    let total: f64 = image
        .w()
        .windows(2)
        .zip(image.intensity().windows(2))
        .map(|(w, i)| 0.5 * (w[1] - w[0]) * (i[0] + i[1]))
        .sum();
    let density_mm: Vec<f64> = image
        .intensity()
        .iter()
        .map(|&i| {
            if total > 0.0 {
                power * i / total / (r_along * persp)
            } else {
                0.0
            }
        })
        .collect();
    let h = a * beta * (w0 / theta.tan()).abs() * (r_perp / a);
    let px = lens.camera.pixels_per_mm();
    let profile = LineProfile {
        origin_mm: [sensor_px[0] / px, sensor_px[1] / px],
        trace: plane.trace(),
        s_mm,
        density_mm,
        half_width_mm: vec![h; image.w().len()],
    };
    Ok(EllipsoidSpot {
        profile,
        sensor_px,
        surface_mm: x,
        incidence_deg,
        radii_product_mm2: radii_product,
        power_mm2: power,
        reflectance,
    })
}
