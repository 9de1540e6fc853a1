//! Where to put the lateral lights in (θ, Φ) (paper section 4.1), from the exact reflection
//! geometry.
//!
//! The p = 0 glare point reflects where the outward normal bisects camera and light,
//! `n = (c + s)/(2 sin(Θ/2))`, so its height on the sphere is `n_z = sin Φ / (2 sin(Θ/2))`.
//! On a cap of contact angle γ it is on the drop iff `n_z ≥ cos γ`: it stays there for every
//! contact angle down to γ_r iff `sin Φ ≥ 2 sin(Θ/2) cos γ_r` (PHYSICS, "Rig geometry"). Since
//! `n·c = sin(Θ/2)` and `c` is horizontal, the normal never rises above the polar angle Θ/2: no
//! elevation keeps the point on a drop whose contact angle is below Θ/2.

use super::sensitivity::{alignment_sensitivity, scan_box, OrderSensitivity};
use super::{glare_points, DropStatus, RigGlarePoints};
use crate::error::{require_in_range, GlareError, Result};
use crate::geometry::{azimuth_for_scattering_angle, LightPosition, Side};
use crate::go::{self, GoOptions};
use crate::medium;
use crate::scene::{Light, Scene};
use crate::units::{deg_to_rad, rad_to_deg};
use serde::Serialize;

pub use super::sensitivity::AppearingOrder;

/// The paper's elevation study: lights at θ = 95°, Φ = 0/15/30/45/50° (section 3.3), 45° best.
pub const PAPER_EXPERIMENT_AZIMUTH_DEG: f64 = 95.0;
pub const PAPER_EXPERIMENT_ELEVATION_DEG: f64 = 45.0;
pub const PAPER_TESTED_ELEVATIONS_DEG: [f64; 5] = [0.0, 15.0, 30.0, 45.0, 50.0];

/// Options of [`recommend_with`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlacementOptions {
    /// The rig's alignment tolerance in θ and Φ, degrees (paper section 2.2: "lower than ±2°").
    pub alignment_tolerance_deg: f64,
    /// Elevations of the separation/visibility curves, [start, stop], degrees.
    pub elevation_curve_deg: [f64; 2],
    /// Step of those curves, degrees.
    pub elevation_step_deg: f64,
    /// Grid nodes per axis of the ±tolerance box scan.
    pub box_points: usize,
    /// GO orders, visibility threshold and divergence tolerance.
    pub go: GoOptions,
}

impl Default for PlacementOptions {
    fn default() -> Self {
        PlacementOptions {
            alignment_tolerance_deg: 2.0,
            elevation_curve_deg: [0.0, 60.0],
            elevation_step_deg: 0.5,
            box_points: 21,
            go: GoOptions::default(),
        }
    }
}

impl PlacementOptions {
    /// The options for `scene`: its GO orders (`study.pmax`, validated) and visibility threshold,
    /// the alignment tolerance and the box scan's nodes per axis; the rest as [`Default`].
    pub fn for_scene(
        scene: &Scene,
        alignment_tolerance_deg: f64,
        box_points: usize,
    ) -> Result<PlacementOptions> {
        let mut options = PlacementOptions {
            alignment_tolerance_deg,
            box_points,
            ..PlacementOptions::default()
        };
        options.go.pmax = crate::scene::limits::go_pmax("study.pmax", scene.study.pmax)?;
        options.go.threshold = scene.study.visibility_threshold;
        options.validate()?;
        Ok(options)
    }

    /// Checks every option; errors name the field.
    pub fn validate(&self) -> Result<()> {
        require_in_range(
            "alignment_tolerance_deg",
            self.alignment_tolerance_deg,
            0.0,
            20.0,
        )?;
        let [a, b] = self.elevation_curve_deg;
        require_in_range("elevation_curve_deg[0]", a, -90.0, 90.0)?;
        require_in_range("elevation_curve_deg[1]", b, a, 90.0)?;
        require_in_range("elevation_step_deg", self.elevation_step_deg, 1e-3, 90.0)?;
        if !(2..=201).contains(&self.box_points) {
            return Err(GlareError::invalid(
                "box_points",
                self.box_points,
                "2..=201 grid nodes per axis",
            ));
        }
        self.go.validate()
    }
}

/// The lowest elevation (degrees) at which the p = 0 glare point of a light at scattering angle
/// Θ stays on the drop for every contact angle down to γ_r: `sin Φ = 2 sin(Θ/2) cos γ_r`.
/// `None` when no elevation does (γ_r < Θ/2, or Θ out of reach at that elevation). Negative
/// when γ_r > 90° (every light above the horizon qualifies).
pub fn elevation_min_deg(
    scattering_angle_deg: f64,
    receding_contact_angle_deg: f64,
) -> Result<Option<f64>> {
    require_in_range("scattering_angle_deg", scattering_angle_deg, 0.0, 180.0)?;
    crate::scene::limits::contact_angle_deg(
        "receding_contact_angle_deg",
        receding_contact_angle_deg,
    )?;
    let half = 0.5 * deg_to_rad(scattering_angle_deg);
    let sin_phi = 2.0 * half.sin() * deg_to_rad(receding_contact_angle_deg).cos();
    if sin_phi > 1.0 {
        return Ok(None);
    }
    let phi = rad_to_deg(sin_phi.max(-1.0).asin());
    // Θ is reachable at Φ only when |cos Θ| ≤ cos Φ; below −reach every reachable Φ qualifies.
    let reach = max_elevation_for(scattering_angle_deg);
    Ok((phi <= reach + 1e-9).then_some(phi.max(-reach)))
}

/// Highest elevation at which some azimuth reaches Θ: `90° − |90° − Θ|`.
fn max_elevation_for(scattering_angle_deg: f64) -> f64 {
    90.0 - (90.0 - scattering_angle_deg).abs()
}

/// The smallest contact angle (degrees) for which the p = 0 point of `light` is on the drop:
/// `arccos n_z` of its reflecting normal. 180° for a light straight behind the drop (Θ = 0).
pub fn min_contact_angle_deg(light: &LightPosition) -> f64 {
    match light.reflection_normal() {
        Ok(n) => rad_to_deg(n.z.clamp(-1.0, 1.0).acos()),
        Err(_) => 180.0,
    }
}

/// The ±tolerance box around `centre`, clamped to the domain (and to Φ ≥ 0 on a substrate).
fn box_ranges(centre: &LightPosition, tolerance: f64, sessile: bool) -> ([f64; 2], [f64; 2]) {
    let floor: f64 = if sessile { 0.0 } else { -90.0 };
    (
        [
            (centre.azimuth_deg - tolerance).max(0.0),
            (centre.azimuth_deg + tolerance).min(180.0),
        ],
        [
            (centre.elevation_deg - tolerance).max(floor.min(centre.elevation_deg)),
            (centre.elevation_deg + tolerance).min(90.0),
        ],
    )
}

fn grid(range: [f64; 2], n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| range[0] + (range[1] - range[0]) * i as f64 / (n - 1) as f64)
}

/// The largest [`min_contact_angle_deg`] over the box: the p = 0 point stays on the drop
/// everywhere in the box for every contact angle at or above it.
fn worst_min_contact_angle_deg(
    centre: &LightPosition,
    tolerance: f64,
    n: usize,
    sessile: bool,
) -> f64 {
    let (az, el) = box_ranges(centre, tolerance, sessile);
    grid(az, n)
        .flat_map(|a| grid(el, n).map(move |e| (a, e)))
        .map(|(a, e)| {
            min_contact_angle_deg(&LightPosition {
                azimuth_deg: a,
                elevation_deg: e,
                side: centre.side,
            })
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The light at elevation Φ whose azimuth keeps scattering angle Θ (`cos θ = cos Θ / cos Φ`).
fn keeping(scattering_angle_deg: f64, elevation_deg: f64, side: Side) -> Option<LightPosition> {
    let azimuth_deg = azimuth_for_scattering_angle(scattering_angle_deg, elevation_deg).ok()?;
    Some(LightPosition {
        azimuth_deg,
        elevation_deg,
        side,
    })
}

/// The lowest elevation ≥ `start` whose whole ±tolerance box keeps the p = 0 point on the drop
/// down to γ_r, with the azimuth keeping Θ; `None` if none below the reach of Θ.
fn recommended_elevation(
    scattering_angle_deg: f64,
    receding_deg: f64,
    start: f64,
    tolerance: f64,
    n: usize,
    side: Side,
) -> Option<f64> {
    let reach = max_elevation_for(scattering_angle_deg) - 1e-9;
    let ok = |phi: f64| {
        keeping(scattering_angle_deg, phi, side)
            .is_some_and(|l| worst_min_contact_angle_deg(&l, tolerance, n, true) <= receding_deg)
    };
    if start > reach {
        return None;
    }
    if ok(start) {
        return Some(start);
    }
    let step = 0.05;
    let mut lo = start;
    let mut hi = start + step;
    while hi <= reach {
        if ok(hi) {
            for _ in 0..50 {
                let mid = 0.5 * (lo + hi);
                if ok(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(hi);
        }
        lo = hi;
        hi += step;
    }
    ok(reach).then_some(reach)
}

/// The scene's light as it stands.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurrentPosition {
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    pub scattering_angle_deg: f64,
    /// Its p = 0 point is on the drop for every contact angle ≥ this.
    pub min_contact_angle_deg: f64,
    /// The same, worst case over the ±tolerance box.
    pub worst_min_contact_angle_deg: f64,
    /// The p = 0 point is on the drop at the contact angle γ / down to γ_r.
    pub p0_on_drop: bool,
    pub p0_on_drop_receding: bool,
    /// Separation from the partner light's p = 0 point as both stand, drop radii and pixels.
    pub separation_radii: Option<f64>,
    pub separation_px: Option<f64>,
    /// Orders visible (bright and on the drop at γ).
    pub visible_orders: Vec<u32>,
}

/// The ±tolerance box around the recommendation: position and intensity sensitivity of every
/// visible order, and every order that becomes visible anywhere inside.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AlignmentBox {
    pub alignment_deg: f64,
    pub azimuth_range_deg: [f64; 2],
    pub elevation_range_deg: [f64; 2],
    pub scattering_angle_range_deg: [f64; 2],
    /// The p = 0 point is on the drop everywhere in the box for contact angles ≥ this.
    pub worst_min_contact_angle_deg: f64,
    /// …and so down to γ_r throughout the box.
    pub p0_on_drop_throughout: bool,
    /// Grid nodes per axis of the scan.
    pub grid_points: usize,
    /// Per visible order at the centre: ∂(u, v)/∂θ, ∂(u, v)/∂Φ, d(relative intensity)/deg.
    pub sensitivity: Vec<OrderSensitivity>,
    /// Largest image-plane shift of each visible centre point over the box (same order as
    /// `sensitivity`), drop radii.
    pub max_shift_radii: Vec<f64>,
    /// Every order visible anywhere in the box, with where.
    pub appearing: Vec<AppearingOrder>,
}

/// One point of the separation/visibility curves against elevation, at Θ kept at the target.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElevationSample {
    pub elevation_deg: f64,
    pub azimuth_deg: f64,
    /// Separation of the two lateral p = 0 points (this light and its partner at the same Φ),
    /// drop radii and pixels.
    pub separation_radii: f64,
    pub separation_px: Option<f64>,
    /// Smallest contact angle keeping the p = 0 point on the drop, nominal and worst in the box.
    pub min_contact_angle_deg: f64,
    pub worst_min_contact_angle_deg: f64,
    /// p = 0 on the drop down to γ_r, nominal and throughout the box.
    pub p0_on_drop_receding: bool,
    pub p0_on_drop_receding_in_box: bool,
    /// Orders visible on the drop at its contact angle γ.
    pub visible_orders: Vec<u32>,
}

/// The placement of one lateral light (JSON contract: `name`, `scattering_angle_deg`,
/// `elevation_min_deg`, `elevation_deg`, `azimuth_deg`, `separation_radii`, `tolerance`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LightPlacement {
    pub name: String,
    pub peak_nm: f64,
    pub side: Side,
    pub m_relative: f64,
    /// Θ_opt = 2 arccos(m/2) (orders 3k coalesce with p = 0, paper §4.1), or the light's own Θ
    /// when its colour has none (m ≥ 2).
    pub scattering_angle_deg: f64,
    /// Whether `scattering_angle_deg` is the optimum (false: the light's own Θ kept).
    pub optimal: bool,
    /// Lowest elevation keeping the p = 0 point on the drop down to γ_r (exact geometry);
    /// `None` for a free sphere (no constraint) or when no elevation can.
    pub elevation_min_deg: Option<f64>,
    /// Recommended elevation: ≥ `elevation_min_deg`, with the whole ±tolerance box on the drop.
    pub elevation_deg: Option<f64>,
    /// The azimuth that keeps Θ at that elevation.
    pub azimuth_deg: Option<f64>,
    /// Separation of the two lateral p = 0 points at the recommendation, drop radii, mm, pixels.
    pub separation_radii: Option<f64>,
    pub separation_mm: Option<f64>,
    pub separation_px: Option<f64>,
    /// The light on the other side it is paired with (`None`: its own mirror image).
    pub partner: Option<String>,
    /// No contact angle can be lower than this with the p = 0 point still on the drop: Θ/2.
    pub contact_angle_limit_deg: f64,
    /// The paper's rule Φ = 90° − γ_r, and where it would leave the p = 0 point.
    pub paper_rule_elevation_deg: Option<f64>,
    pub paper_rule_min_contact_angle_deg: Option<f64>,
    /// The ±tolerance box around the recommendation.
    pub tolerance: Option<AlignmentBox>,
    /// The light as the scene has it.
    pub current: CurrentPosition,
    /// Glare points at the recommendation (on the cap of contact angle γ).
    pub recommended_glare_points: Option<RigGlarePoints>,
    /// Glare points as the scene has the light.
    pub current_glare_points: RigGlarePoints,
    /// Separation and visibility against elevation.
    pub elevation_curve: Vec<ElevationSample>,
    /// Why, or why not, in words.
    pub notes: Vec<String>,
}

/// The paper's elevation study checked against the exact geometry (θ = 95°).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperCheck {
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    pub scattering_angle_deg: f64,
    pub min_contact_angle_deg: f64,
    pub worst_min_contact_angle_deg: f64,
    /// On the drop down to γ_r (nominal / throughout the ±tolerance box).
    pub p0_on_drop_receding: Option<bool>,
    pub p0_on_drop_receding_in_box: Option<bool>,
}

/// The placement of every lateral light of a scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Recommendation {
    pub scene: String,
    pub diameter_mm: f64,
    pub contact_angle_deg: Option<f64>,
    pub receding_contact_angle_deg: Option<f64>,
    pub alignment_tolerance_deg: f64,
    pub lights: Vec<LightPlacement>,
    /// The paper's rule Φ = 90° − γ_r and its tested elevations at θ = 95° (section 3.3).
    pub paper_rule_elevation_deg: Option<f64>,
    pub paper_checks: Vec<PaperCheck>,
    /// Sensor pixels per drop radius (far-camera magnification / pixel pitch).
    pub px_per_radius: Option<f64>,
    /// The reasoning, in words.
    pub reasoning: Vec<String>,
    pub options: PlacementOptions,
    pub model: String,
    pub elapsed_s: f64,
}

/// [`recommend_with`] with the scene's orders and threshold and the default tolerance (±2°).
pub fn recommend(scene: &Scene) -> Result<Recommendation> {
    let d = PlacementOptions::default();
    let options = PlacementOptions::for_scene(scene, d.alignment_tolerance_deg, d.box_points)?;
    recommend_with(scene, &options)
}

/// A recommendation with the plots drawn of it (the JSON of `glare recommend`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecommendReport {
    #[serde(flatten)]
    pub recommendation: Recommendation,
    /// Paths of the images written.
    pub plots: Vec<String>,
}

/// Everything a light's placement needs before pairing.
struct Core {
    light: Light,
    m: f64,
    model: String,
    target: f64,
    optimal: bool,
    elevation_min: Option<f64>,
    recommended: Option<LightPosition>,
    notes: Vec<String>,
}

/// The placement of every lateral light of `scene` (see the module doc).
pub fn recommend_with(scene: &Scene, options: &PlacementOptions) -> Result<Recommendation> {
    let start = std::time::Instant::now();
    scene.validate()?;
    options.validate()?;
    let cap = scene.droplet.cap()?;
    let receding = scene.droplet.design_contact_angle_deg();
    let tol = options.alignment_tolerance_deg;
    let n = options.box_points;
    let sessile = cap.is_some();
    let particle = medium::model_by_name(&scene.droplet.medium, scene.temperature_c)?;
    let surrounding = medium::model_by_name(&scene.surrounding, scene.temperature_c)?;
    let px_per_radius = scene
        .camera
        .pinhole()
        .ok()
        .map(|c| 0.5 * scene.droplet.diameter_mm * c.pixels_per_mm());

    let mut cores = Vec::new();
    for (i, light) in scene.lights.iter().enumerate() {
        let rel = medium::relative_index(particle.as_ref(), surrounding.as_ref(), light.peak_nm)
            .map_err(|e| {
                GlareError::invalid(format!("lights[{i}].peak_nm"), light.peak_nm, e.to_string())
            })?;
        let m = rel.m_relative.re;
        let mut notes = Vec::new();
        let (target, optimal) = match go::optimal_azimuth_deg(m) {
            Ok(t) => (t, true),
            Err(_) => {
                notes.push(format!(
                    "m = {m:.5}: no optimal scattering angle 2 arccos(m/2) (needs m < 2); the \
                     light's own Θ = {:.2}° is kept",
                    light.position().scattering_angle_deg()
                ));
                (light.position().scattering_angle_deg(), false)
            }
        };
        let (elevation_min, recommended) = match receding {
            None => {
                notes.push(
                    "free sphere: the p = 0 point is on the drop at every elevation, so the \
                     horizontal rig (Φ = 0, the widest separation) is recommended"
                        .to_string(),
                );
                (None, keeping(target, 0.0, light.side))
            }
            Some(gr) => match elevation_min_deg(target, gr)? {
                None => {
                    notes.push(format!(
                        "no elevation keeps the p = 0 point on the drop down to γ_r = {gr}° at \
                         Θ = {target:.2}°: the reflecting normal never rises above the polar \
                         angle Θ/2 = {:.2}°; only Θ ≤ 2γ_r = {:.1}° could (frames with a contact \
                         angle below Θ/2 will have no p = 0 glare point)",
                        0.5 * target,
                        2.0 * gr
                    ));
                    (None, None)
                }
                Some(phi_min) => {
                    let phi_min = phi_min.max(0.0);
                    let rec = recommended_elevation(target, gr, phi_min, tol, n, light.side);
                    let rec = match rec {
                        Some(phi) => keeping(target, phi, light.side),
                        None => {
                            notes.push(format!(
                                "no elevation keeps the whole ±{tol}° box on the drop down to \
                                 γ_r = {gr}°; the bare minimum Φ_min = {phi_min:.2}° is given"
                            ));
                            keeping(target, phi_min, light.side)
                        }
                    };
                    (Some(phi_min), rec)
                }
            },
        };
        cores.push(Core {
            light: light.clone(),
            m,
            model: rel.model,
            target,
            optimal,
            elevation_min,
            recommended,
            notes,
        });
    }

    // Partner: the first light on the other side (else the light's own mirror image).
    let partner_of = |i: usize| -> Option<usize> {
        let side = cores[i].light.side;
        cores.iter().position(|c| c.light.side != side)
    };
    let p0_uv = |light: &LightPosition| -> Option<[f64; 2]> {
        let n = light.reflection_normal().ok()?;
        Some([n.y, n.z])
    };
    let distance = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let separation = |a: &LightPosition, b: Option<&LightPosition>| -> Option<f64> {
        let ua = p0_uv(a)?;
        let ub = match b {
            Some(b) => p0_uv(b)?,
            None => p0_uv(&a.mirrored())?,
        };
        Some(distance(ua, ub))
    };
    let px = |r: Option<f64>| -> Option<f64> { Some(r? * px_per_radius?) };

    let mut lights = Vec::new();
    for (i, core) in cores.iter().enumerate() {
        let partner = partner_of(i).map(|j| &cores[j]);
        let current_light = core.light.position();
        let current_points = glare_points(core.m, &current_light, cap.as_ref(), &options.go)?;
        let current_sep = separation(&current_light, partner.map(|p| p.light.position()).as_ref());
        let current = CurrentPosition {
            azimuth_deg: current_light.azimuth_deg,
            elevation_deg: current_light.elevation_deg,
            scattering_angle_deg: current_light.scattering_angle_deg(),
            min_contact_angle_deg: min_contact_angle_deg(&current_light),
            worst_min_contact_angle_deg: worst_min_contact_angle_deg(
                &current_light,
                tol,
                n,
                sessile,
            ),
            p0_on_drop: current_points
                .reflection()
                .is_some_and(|g| g.status == DropStatus::OnDrop),
            p0_on_drop_receding: (current_light.elevation_deg >= 0.0 || !sessile)
                && receding.is_none_or(|g| min_contact_angle_deg(&current_light) <= g),
            separation_radii: current_sep,
            separation_px: px(current_sep),
            visible_orders: current_points.visible_orders(),
        };

        let partner_at = |phi: f64| -> Option<LightPosition> {
            partner.and_then(|p| keeping(p.target, phi, p.light.side))
        };
        let (tolerance, recommended_points, sep) = match &core.recommended {
            None => (None, None, None),
            Some(rec) => {
                let points = glare_points(core.m, rec, cap.as_ref(), &options.go)?;
                let (az, el) = box_ranges(rec, tol, sessile);
                let theta_range = scattering_range(az, el, rec.side, n);
                let worst = worst_min_contact_angle_deg(rec, tol, n, sessile);
                let sensitivity = alignment_sensitivity(
                    core.m,
                    &points,
                    cap.as_ref(),
                    &options.go,
                    px_per_radius,
                )?;
                let (appearing, max_shift) =
                    scan_box(core.m, &points, az, el, n, cap.as_ref(), &options.go)?;
                let partner_rec = partner.and_then(|p| p.recommended);
                let sep = separation(rec, partner_rec.as_ref());
                let tolerance = AlignmentBox {
                    alignment_deg: tol,
                    azimuth_range_deg: az,
                    elevation_range_deg: el,
                    scattering_angle_range_deg: theta_range,
                    worst_min_contact_angle_deg: worst,
                    p0_on_drop_throughout: receding.is_none_or(|g| worst <= g),
                    grid_points: n,
                    sensitivity,
                    max_shift_radii: max_shift,
                    appearing,
                };
                (Some(tolerance), Some(points), sep)
            }
        };

        let mut curve = Vec::new();
        let [lo, hi] = options.elevation_curve_deg;
        let steps = ((hi - lo) / options.elevation_step_deg).round() as usize;
        for s in 0..=steps {
            let phi = (lo + s as f64 * options.elevation_step_deg).min(hi);
            let Some(here) = keeping(core.target, phi, core.light.side) else {
                continue;
            };
            let pair = partner_at(phi);
            let Some(sep_phi) = separation(&here, pair.as_ref()) else {
                continue;
            };
            let worst = worst_min_contact_angle_deg(&here, tol, n.min(9), sessile);
            let min_gamma = min_contact_angle_deg(&here);
            let points = glare_points(core.m, &here, cap.as_ref(), &options.go)?;
            curve.push(ElevationSample {
                elevation_deg: phi,
                azimuth_deg: here.azimuth_deg,
                separation_radii: sep_phi,
                separation_px: px(Some(sep_phi)),
                min_contact_angle_deg: min_gamma,
                worst_min_contact_angle_deg: worst,
                p0_on_drop_receding: receding.is_none_or(|g| min_gamma <= g),
                p0_on_drop_receding_in_box: receding.is_none_or(|g| worst <= g),
                visible_orders: points.visible_orders(),
            });
        }

        let rule = receding.map(|g| 90.0 - g);
        let rule_gamma = rule
            .and_then(|phi| keeping(core.target, phi, core.light.side))
            .map(|l| min_contact_angle_deg(&l));
        lights.push(LightPlacement {
            name: core.light.name.clone(),
            peak_nm: core.light.peak_nm,
            side: core.light.side,
            m_relative: core.m,
            scattering_angle_deg: core.target,
            optimal: core.optimal,
            elevation_min_deg: core.elevation_min,
            elevation_deg: core.recommended.map(|l| l.elevation_deg),
            azimuth_deg: core.recommended.map(|l| l.azimuth_deg),
            separation_radii: sep,
            separation_mm: sep.map(|s| s * 0.5 * scene.droplet.diameter_mm),
            separation_px: px(sep),
            partner: partner.map(|p| p.light.name.clone()),
            contact_angle_limit_deg: 0.5 * core.target,
            paper_rule_elevation_deg: rule,
            paper_rule_min_contact_angle_deg: rule_gamma,
            tolerance,
            current,
            recommended_glare_points: recommended_points,
            current_glare_points: current_points,
            elevation_curve: curve,
            notes: core.notes.clone(),
        });
    }

    let paper_checks = PAPER_TESTED_ELEVATIONS_DEG
        .iter()
        .map(|&phi| {
            let light = LightPosition {
                azimuth_deg: PAPER_EXPERIMENT_AZIMUTH_DEG,
                elevation_deg: phi,
                side: Side::Right,
            };
            let gamma = min_contact_angle_deg(&light);
            let worst = worst_min_contact_angle_deg(&light, tol, n, sessile);
            PaperCheck {
                azimuth_deg: light.azimuth_deg,
                elevation_deg: phi,
                scattering_angle_deg: light.scattering_angle_deg(),
                min_contact_angle_deg: gamma,
                worst_min_contact_angle_deg: worst,
                p0_on_drop_receding: receding.map(|g| gamma <= g),
                p0_on_drop_receding_in_box: receding.map(|g| worst <= g),
            }
        })
        .collect();
    let mut rec = Recommendation {
        scene: scene.name.clone(),
        diameter_mm: scene.droplet.diameter_mm,
        contact_angle_deg: scene.droplet.contact_angle_deg,
        receding_contact_angle_deg: receding,
        alignment_tolerance_deg: tol,
        lights,
        paper_rule_elevation_deg: receding.map(|g| 90.0 - g),
        paper_checks,
        px_per_radius,
        reasoning: Vec::new(),
        options: *options,
        model: format!(
            "exact p = 0 reflection geometry (normal bisecting light and camera, n_z = sin Φ / \
             (2 sin(Θ/2))) on a spherical cap; GO glare points by Debye order p ≤ {} (threshold \
             {}, divergent within {}° of a rainbow) placed in 3D; ±{tol}° box on a {n} × {n} grid; \
             separation in pixels for a far camera (magnification × radius / pixel pitch); index: {}",
            options.go.pmax,
            options.go.threshold,
            options.go.divergence_tolerance_deg,
            cores.first().map(|c| c.model.as_str()).unwrap_or("")
        ),
        elapsed_s: 0.0,
    };
    rec.reasoning = super::report::reasoning(&rec);
    rec.elapsed_s = start.elapsed().as_secs_f64();
    Ok(rec)
}

/// The range of Θ over a box of azimuths and elevations.
fn scattering_range(az: [f64; 2], el: [f64; 2], side: Side, n: usize) -> [f64; 2] {
    grid(az, n)
        .flat_map(|a| grid(el, n).map(move |e| (a, e)))
        .map(|(a, e)| {
            LightPosition {
                azimuth_deg: a,
                elevation_deg: e,
                side,
            }
            .scattering_angle_deg()
        })
        .fold([f64::INFINITY, f64::NEG_INFINITY], |r, t| {
            [r[0].min(t), r[1].max(t)]
        })
}
