//! The rig of a scene around an ellipsoidal drop, and the forward problem: (A, φ) → glare points
//! on the sensor and their offsets Δ from the shadowgraph contour's symmetry axis (paper Fig. 14b).

use super::drop::{ContourBox, EllipsoidDrop, EllipsoidShape, Substrate};
use super::reflect::{
    check_uniqueness, solve_reflection, ReflectionFailure, Uniqueness, REFLECTION_TOLERANCE_RAD,
};
use super::transmit::{solve_transmission, transmission_cross_section};
use crate::error::{GlareError, Result};
use crate::geometry::{LightPosition, PinholeCamera, Vec3};
use crate::medium;
use crate::scene::Scene;
use crate::units::rad_to_deg;
use serde::{Deserialize, Serialize};

/// A lateral light of the rig (its p = 0 glare point is used).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RigLight {
    pub name: String,
    pub position: LightPosition,
}

/// The shadowgraphy backlight (its p = 1 glare point is used) with the drop's relative index at
/// its peak wavelength.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Backlight {
    pub name: String,
    pub position: LightPosition,
    pub wavelength_nm: f64,
    pub relative_index: f64,
    pub index_model: String,
}

/// Everything fixed while the drop's shape varies: drop radius, substrate, camera and lights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EllipsoidRig {
    /// Drop radius |f2|, mm.
    pub radius_mm: f64,
    /// Contact angle of a sessile drop (in the vertical plane of f2), degrees; `None`: a free drop.
    pub contact_angle_deg: Option<f64>,
    pub camera: PinholeCamera,
    pub lights: Vec<RigLight>,
    pub backlight: Option<Backlight>,
}

/// Options of [`EllipsoidRig::forward`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForwardOptions {
    /// Samples of the contour polyline (per curve).
    pub contour_points: usize,
    /// Run the uniqueness check of each reflection point.
    pub check_uniqueness: bool,
}

/// Bounds of [`ForwardOptions::contour_points`].
pub const CONTOUR_POINTS_RANGE: (usize, usize) = (8, 100_000);

impl ForwardOptions {
    /// Checks the fields; errors name them.
    pub fn validate(&self) -> Result<()> {
        let (lo, hi) = CONTOUR_POINTS_RANGE;
        if !(lo..=hi).contains(&self.contour_points) {
            return Err(GlareError::invalid(
                "contour_points",
                self.contour_points,
                format!("{lo} to {hi} points"),
            ));
        }
        Ok(())
    }
}

impl Default for ForwardOptions {
    fn default() -> Self {
        ForwardOptions {
            contour_points: 360,
            check_uniqueness: true,
        }
    }
}

/// Why a light gives no glare point on the sensor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RejectReason {
    /// The light propagates toward the camera (Θ = 0°): its reflection grazes the rim.
    LightBehindDrop,
    /// No surface point faces both the light and the pinhole.
    FarSide,
    /// Newton did not satisfy the reflection (or refraction) law to tolerance.
    NoConvergence,
    /// The point lies on the part of the ellipsoid cut away by the substrate.
    BelowSubstrate,
    /// The incoming or outgoing ray passes through the drop.
    Blocked,
    /// No p = 1 ray through the drop reaches the pinhole (total internal reflection, or none).
    NoTransmission,
}

/// A light without a glare point, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rejected {
    pub light: String,
    /// Debye order p of the glare point looked for (0 lateral lights, 1 the backlight).
    pub order: u32,
    pub reason: RejectReason,
    pub detail: String,
}

/// A glare point on the sensor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GlarePoint {
    pub light: String,
    /// Debye order p: 0 (reflection, lateral lights) or 1 (two refractions, the backlight).
    pub order: u32,
    /// Where the ray leaves the drop toward the pinhole, mm (rig frame).
    pub surface_point: [f64; 3],
    /// Outward unit normal there.
    pub normal: [f64; 3],
    /// Sensor position, pixels from the principal point (u right, v up).
    pub sensor_px: [f64; 2],
    /// u − (u of the contour's symmetry axis), pixels: the paper's Δ (Fig. 14b).
    pub delta_px: f64,
    /// v − (v of the contour's horizontal centre line), pixels.
    pub height_px: f64,
    /// Angle of incidence from the normal (p = 0: of incidence = of reflection; p = 1: at entry), degrees.
    pub incidence_deg: f64,
    /// Principal radii of curvature of the surface at `surface_point`, mm (larger first).
    pub principal_radii_mm: [f64; 2],
    /// Gaussian curvature there, 1/mm².
    pub gaussian_curvature_per_mm2: f64,
    /// Fresnel-free GO differential cross-section dσ/dΩ, mm²/sr: 1/(4K) for p = 0 (any convex
    /// surface, any incidence), numerically from the ray map for p = 1. Multiply by the Fresnel
    /// factor(s) at the incidence angle(s) for the glare point's brightness.
    pub cross_section_mm2_per_sr: f64,
    /// The law's residual angle at the solution, radians.
    pub law_error_rad: f64,
    pub iterations: usize,
    /// p = 0 only: uniqueness of the reflection point.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub uniqueness: Option<Uniqueness>,
    /// p = 1 only: entry point (mm) and the internal ray's incidence at the exit, degrees.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub entry_point_mm: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub exit_internal_incidence_deg: Option<f64>,
    /// How the point was computed.
    pub method: String,
}

/// The light as the result records it: its propagation direction d_c1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LightSummary {
    pub name: String,
    /// `lateral` or `backlight`.
    pub role: String,
    /// Unit propagation direction d_c1 (paper Eq. 19).
    pub direction: [f64; 3],
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    pub side: crate::geometry::Side,
    pub scattering_angle_deg: f64,
}

/// The rig as the result records it (what an independent check of the reflection law needs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RigSummary {
    /// Pinhole p_a, mm.
    pub pinhole_mm: [f64; 3],
    pub image_distance_mm: f64,
    pub pixel_pitch_mm: f64,
    pub lights: Vec<LightSummary>,
}

/// The ellipsoid as the result records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EllipsoidSummary {
    /// f0, mm.
    pub center_mm: [f64; 3],
    /// [f1, f2, f3], mm (paper Eq. 14).
    pub axes_mm: [[f64; 3]; 3],
    pub aspect: f64,
    pub rotation_deg: f64,
    pub radius_mm: f64,
    pub vertical_half_axis_mm: f64,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub substrate: Option<Substrate>,
}

/// The shadowgraph contour.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContourSummary {
    /// u of the symmetry axis, pixels.
    pub axis_u_px: f64,
    /// v of the horizontal centre line, pixels.
    pub centre_v_px: f64,
    pub width_px: f64,
    pub height_px: f64,
    #[serde(rename = "box")]
    pub bounding_box: ContourBox,
}

/// The forward answer for one drop shape.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForwardResult {
    pub glare_points: Vec<GlarePoint>,
    pub rejected: Vec<Rejected>,
    /// The shadowgraph contour, a closed polyline in sensor pixels (first point not repeated).
    pub contour_px: Vec<[f64; 2]>,
    pub contour: ContourSummary,
    pub rig: RigSummary,
    pub ellipsoid: EllipsoidSummary,
    pub model: String,
}

impl ForwardResult {
    /// The glare point of the named light, if it has one.
    pub fn point(&self, light: &str) -> Option<&GlarePoint> {
        self.glare_points.iter().find(|g| g.light == light)
    }

    /// The text table of `glare ellipsoid forward`: the shape and contour, one line per glare
    /// point and one per rejected light.
    pub fn table(&self) -> String {
        use std::fmt::Write;
        let (e, c) = (&self.ellipsoid, &self.contour);
        let mut out = String::new();
        let _ = writeln!(
            out,
            "ellipsoid A = {}, φ = {}°, f3 = {:.4} mm; contour axis u = {:.4} px, {:.2} × {:.2} px",
            e.aspect, e.rotation_deg, e.vertical_half_axis_mm, c.axis_u_px, c.width_px, c.height_px
        );
        out.push_str(
            "light    p   sensor u, v (px)      Δ (px)   height (px)  incidence  dσ/dΩ (mm²/sr)\n",
        );
        for g in &self.glare_points {
            let _ = writeln!(
                out,
                "{:<8} {}  {:>9.3} {:>9.3}  {:>9.3}  {:>9.3}   {:>7.3}°   {:.4}",
                g.light,
                g.order,
                g.sensor_px[0],
                g.sensor_px[1],
                g.delta_px,
                g.height_px,
                g.incidence_deg,
                g.cross_section_mm2_per_sr
            );
        }
        for r in &self.rejected {
            let _ = writeln!(
                out,
                "{:<8} {}  no glare point ({:?}): {}",
                r.light, r.order, r.reason, r.detail
            );
        }
        out
    }
}

fn arr3(v: &Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

impl EllipsoidRig {
    /// The rig of a scene: drop radius, contact angle (sessile scenes), camera (paper Eq. 17 from `Camera::pinhole`), lateral
    /// lights, and the backlight with the drop's relative index at its peak wavelength.
    pub fn from_scene(scene: &Scene) -> Result<EllipsoidRig> {
        scene.validate()?;
        let particle = medium::model_by_name(&scene.droplet.medium, scene.temperature_c)?;
        let surrounding = medium::model_by_name(&scene.surrounding, scene.temperature_c)?;
        let index = medium::relative_index(
            particle.as_ref(),
            surrounding.as_ref(),
            scene.backlight.peak_nm,
        )?;
        Ok(EllipsoidRig {
            radius_mm: 0.5 * scene.droplet.diameter_mm,
            // A sessile scene (droplet.contact_angle_deg) truncates the ellipsoid.
            contact_angle_deg: scene.droplet.contact_angle_deg,
            camera: scene.camera.pinhole()?,
            lights: scene
                .lights
                .iter()
                .map(|l| RigLight {
                    name: l.name.clone(),
                    position: l.position(),
                })
                .collect(),
            backlight: Some(Backlight {
                name: scene.backlight.name.clone(),
                position: scene.backlight.position(),
                wavelength_nm: scene.backlight.peak_nm,
                relative_index: index.m_relative.re,
                index_model: index.model,
            }),
        })
    }

    /// The rig mirrored in the x–z plane: every light on the other side.
    pub fn mirrored(&self) -> EllipsoidRig {
        let mut rig = self.clone();
        for light in &mut rig.lights {
            light.position = light.position.mirrored();
        }
        if let Some(b) = &mut rig.backlight {
            b.position = b.position.mirrored();
        }
        rig
    }

    /// The index of the lateral light called `name`; the error lists the rig's lights.
    pub fn light_index(&self, name: &str) -> Result<usize> {
        self.lights
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.lights.iter().map(|l| l.name.as_str()).collect();
                GlareError::invalid(
                    "light",
                    name,
                    format!("a lateral light of the scene ({})", names.join(", ")),
                )
            })
    }

    /// The drop of this rig with `shape`.
    pub fn drop(&self, shape: EllipsoidShape) -> Result<EllipsoidDrop> {
        EllipsoidDrop::new(self.radius_mm, shape, self.contact_angle_deg)
    }

    /// Glare points, contour and offsets Δ for one drop shape.
    pub fn forward(
        &self,
        shape: EllipsoidShape,
        options: &ForwardOptions,
    ) -> Result<ForwardResult> {
        options.validate()?;
        let drop = self.drop(shape)?;
        let contour = self.contour(&drop)?;
        let mut glare_points = Vec::new();
        let mut rejected = Vec::new();
        for light in &self.lights {
            match self.reflection_point(&drop, light, options.check_uniqueness) {
                Ok((mut point, _)) => {
                    point.delta_px = point.sensor_px[0] - contour.axis_u_px();
                    point.height_px = point.sensor_px[1] - contour.centre_v_px();
                    glare_points.push(point);
                }
                Err(r) => rejected.push(r),
            }
        }
        if let Some(backlight) = &self.backlight {
            match self.transmission_point(&drop, backlight) {
                Ok(mut point) => {
                    point.delta_px = point.sensor_px[0] - contour.axis_u_px();
                    point.height_px = point.sensor_px[1] - contour.centre_v_px();
                    glare_points.push(point);
                }
                Err(r) => rejected.push(r),
            }
        }
        let axes = drop.body().axes();
        Ok(ForwardResult {
            glare_points,
            rejected,
            contour_px: drop.contour_polyline_px(&self.camera, options.contour_points),
            contour: ContourSummary {
                axis_u_px: contour.axis_u_px(),
                centre_v_px: contour.centre_v_px(),
                width_px: contour.size_px()[0],
                height_px: contour.size_px()[1],
                bounding_box: contour,
            },
            rig: self.summary(),
            ellipsoid: EllipsoidSummary {
                center_mm: arr3(&drop.body().center()),
                axes_mm: axes.map(|f| arr3(&f)),
                aspect: drop.body().aspect(),
                rotation_deg: shape.rotation_deg,
                radius_mm: self.radius_mm,
                vertical_half_axis_mm: axes[2].norm(),
                substrate: drop.substrate().copied(),
            },
            model: self.model(),
        })
    }

    /// `(Δ, height)` in pixels of the p = 0 glare points of the lights `which` (indices into
    /// `lights`), `None` for a light without one: the lean forward model of the inverse.
    pub fn offsets(&self, shape: EllipsoidShape, which: &[usize]) -> Result<Vec<Option<[f64; 2]>>> {
        let drop = self.drop(shape)?;
        let contour = self.contour(&drop)?;
        Ok(which
            .iter()
            .map(|&i| {
                self.reflection_point(&drop, &self.lights[i], false)
                    .ok()
                    .map(|(p, _)| {
                        [
                            p.sensor_px[0] - contour.axis_u_px(),
                            p.sensor_px[1] - contour.centre_v_px(),
                        ]
                    })
            })
            .collect())
    }

    /// What produced the numbers.
    pub fn model(&self) -> String {
        let backlight = match &self.backlight {
            Some(b) => format!(
                "; p = 1 of the backlight by GO ray tracing through the ellipsoid (vector Snell, \
                 m = {:.7} at {} nm, {}), Newton on the sensor position with a central-difference \
                 Jacobian, direction error ≤ 1e-13 rad",
                b.relative_index, b.wavelength_nm, b.index_model
            ),
            None => String::new(),
        };
        format!(
            "ellipsoidal drop (paper Appendix A, Eqs. 14–22): p = 0 reflection points by Newton on \
             the reflection law (Eqs. 18–20 in bisector form) with analytic Jacobian from the \
             sphere's answer, accepted at ≤ {REFLECTION_TOLERANCE_RAD:e} rad, uniqueness by a \
             contraction bound or multistart; pinhole camera (Eq. 17: distance {} mm, image \
             distance {:.4} mm, pixel pitch {} mm), projection Eqs. 21–22; shadowgraph contour = \
             silhouette from the pinhole, symmetry axis = centre of its exact u-extent{backlight}",
            self.camera.distance_mm,
            self.camera.image_distance_mm,
            self.camera.pixel_pitch_mm
        )
    }

    fn summary(&self) -> RigSummary {
        let mut lights: Vec<LightSummary> = self
            .lights
            .iter()
            .map(|l| light_summary(&l.name, "lateral", &l.position))
            .collect();
        if let Some(b) = &self.backlight {
            lights.push(light_summary(&b.name, "backlight", &b.position));
        }
        RigSummary {
            pinhole_mm: arr3(&self.camera.pinhole_mm()),
            image_distance_mm: self.camera.image_distance_mm,
            pixel_pitch_mm: self.camera.pixel_pitch_mm,
            lights,
        }
    }

    fn contour(&self, drop: &EllipsoidDrop) -> Result<ContourBox> {
        drop.contour_box(&self.camera).ok_or_else(|| {
            GlareError::invalid(
                "camera.distance_mm",
                self.camera.distance_mm,
                "a pinhole outside the drop (distance larger than the longest half-axis)",
            )
        })
    }

    fn reflection_point(
        &self,
        drop: &EllipsoidDrop,
        light: &RigLight,
        uniqueness: bool,
    ) -> std::result::Result<(GlarePoint, Vec3), Rejected> {
        let reject = |reason, detail: String| Rejected {
            light: light.name.clone(),
            order: 0,
            reason,
            detail,
        };
        let start = light
            .position
            .reflection_normal()
            .map_err(|e| reject(RejectReason::LightBehindDrop, e.to_string()))?;
        let d1 = light.position.propagation();
        let pinhole = self.camera.pinhole_mm();
        let body = drop.body();
        let r = solve_reflection(body, &d1, &pinhole, &start).map_err(|f| match f {
            ReflectionFailure::FarSide => reject(
                RejectReason::FarSide,
                "no surface point faces both the light and the pinhole".into(),
            ),
            ReflectionFailure::NoConvergence {
                iterations,
                error_rad,
            } => reject(
                RejectReason::NoConvergence,
                format!(
                    "reflection law error {error_rad:.2e} rad after {iterations} Newton \
                     iterations (light at Θ = {:.3}°, nearly behind the drop?)",
                    light.position.scattering_angle_deg()
                ),
            ),
        })?;
        if !drop.on_drop(&r.point) {
            return Err(reject(
                RejectReason::BelowSubstrate,
                format!(
                    "the reflection point z = {:.4} mm lies below the substrate z = {:.4} mm",
                    r.point.z,
                    drop.bottom_z_mm()
                ),
            ));
        }
        let to_pinhole = (pinhole - r.point).norm();
        if drop.ray_blocked(&r.point, &(-d1), f64::INFINITY)
            || drop.ray_blocked(&r.point, &r.to_pinhole, to_pinhole)
        {
            return Err(reject(
                RejectReason::Blocked,
                "the incoming or outgoing ray passes through the drop".into(),
            ));
        }
        let sensor = self.camera.project_px(&r.point).ok_or_else(|| {
            reject(
                RejectReason::Blocked,
                "the point is behind the pinhole".into(),
            )
        })?;
        let [k1, k2] = body.principal_curvatures(&r.point);
        let gauss = body.gaussian_curvature(&r.point);
        let unique = uniqueness.then(|| check_uniqueness(body, &d1, &pinhole, &r.point));
        Ok((
            GlarePoint {
                light: light.name.clone(),
                order: 0,
                surface_point: arr3(&r.point),
                normal: arr3(&r.normal),
                sensor_px: sensor,
                delta_px: 0.0,
                height_px: 0.0,
                incidence_deg: rad_to_deg(r.incidence_rad),
                principal_radii_mm: [1.0 / k2, 1.0 / k1],
                gaussian_curvature_per_mm2: gauss,
                cross_section_mm2_per_sr: 0.25 / gauss,
                law_error_rad: r.reflection_error_rad,
                iterations: r.iterations,
                uniqueness: unique,
                entry_point_mm: None,
                exit_internal_incidence_deg: None,
                method: "p = 0: exact reflection point on the ellipsoid (Newton, Eqs. 18–20)"
                    .into(),
            },
            r.point,
        ))
    }

    fn transmission_point(
        &self,
        drop: &EllipsoidDrop,
        backlight: &Backlight,
    ) -> std::result::Result<GlarePoint, Rejected> {
        let reject = |reason, detail: String| Rejected {
            light: backlight.name.clone(),
            order: 1,
            reason,
            detail,
        };
        let d1 = backlight.position.propagation();
        let body = drop.body();
        let m = backlight.relative_index;
        let start = self.camera.project_px(&body.center()).unwrap_or([0.0, 0.0]);
        let t = solve_transmission(body, &self.camera, m, &d1, start).ok_or_else(|| {
            reject(
                RejectReason::NoTransmission,
                format!("no p = 1 ray of the backlight through the drop (m = {m:.6}) reaches the pinhole"),
            )
        })?;
        if !(drop.on_drop(&t.exit) && drop.on_drop(&t.entry)) {
            return Err(reject(
                RejectReason::BelowSubstrate,
                format!(
                    "the p = 1 ray enters at z = {:.4} mm and leaves at z = {:.4} mm, below the \
                     substrate z = {:.4} mm",
                    t.entry.z,
                    t.exit.z,
                    drop.bottom_z_mm()
                ),
            ));
        }
        let sigma = transmission_cross_section(body, m, &d1, &t.entry).ok_or_else(|| {
            reject(
                RejectReason::NoTransmission,
                "the p = 1 ray map is not differentiable at this ray (an edge or TIR nearby)"
                    .into(),
            )
        })?;
        let [k1, k2] = body.principal_curvatures(&t.exit);
        Ok(GlarePoint {
            light: backlight.name.clone(),
            order: 1,
            surface_point: arr3(&t.exit),
            normal: arr3(&t.exit_normal),
            sensor_px: t.sensor_px,
            delta_px: 0.0,
            height_px: 0.0,
            incidence_deg: rad_to_deg(t.entry_incidence_rad),
            principal_radii_mm: [1.0 / k2, 1.0 / k1],
            gaussian_curvature_per_mm2: body.gaussian_curvature(&t.exit),
            cross_section_mm2_per_sr: sigma,
            law_error_rad: t.direction_error_rad,
            iterations: t.iterations,
            uniqueness: None,
            entry_point_mm: Some(arr3(&t.entry)),
            exit_internal_incidence_deg: Some(rad_to_deg(t.exit_internal_incidence_rad)),
            method: "p = 1: GO ray through the ellipsoid (two refractions), not the sphere \
                     approximation"
                .into(),
        })
    }
}

fn light_summary(name: &str, role: &str, p: &LightPosition) -> LightSummary {
    LightSummary {
        name: name.to_string(),
        role: role.to_string(),
        direction: arr3(&p.propagation()),
        azimuth_deg: p.azimuth_deg,
        elevation_deg: p.elevation_deg,
        side: p.side,
        scattering_angle_deg: p.scattering_angle_deg(),
    }
}
