//! How glare points move and brighten when a light is misaligned by a degree, and which orders
//! appear anywhere inside the rig's alignment box.
//!
//! Position: `(u, v) = w(Θ)·ê(θ, Φ)`, so by the chain rule
//! `∂(u, v)/∂x = (dw/dΘ)(∂Θ/∂x)·ê + w·∂ê/∂x` for x = θ, Φ, with `dw/dΘ = −sin τ / (dθ'/dτ)`
//! (from `w = q cos τ` and `dθ'/dΘ = q`, paper Eqs. 2–3), `ê = (σA, B)/S`, `A = sin θ cos Φ`,
//! `B = sin Φ`, `S = sin Θ = √(A² + B²)`. Intensity: central differences of the GO intensity
//! over ±0.01° in θ and Φ (GO intensity is smooth away from rainbows; divergent points get none).

use super::{glare_points, DropStatus, RigGlarePoint, RigGlarePoints};
use crate::error::Result;
use crate::geometry::{LightPosition, SphericalCap};
use crate::go::GoOptions;
use crate::units::deg_to_rad;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

/// Step of the intensity differences, degrees.
const INTENSITY_STEP_DEG: f64 = 0.01;

/// Alignment sensitivity of one glare point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderSensitivity {
    pub p: u32,
    pub q: i32,
    pub k: i64,
    pub w: f64,
    pub uv: [f64; 2],
    pub status: DropStatus,
    pub relative_intensity: Option<f64>,
    pub divergent: bool,
    /// ∂(u, v)/∂θ, drop radii per degree of azimuth.
    pub duv_dazimuth_per_deg: [f64; 2],
    /// ∂(u, v)/∂Φ, drop radii per degree of elevation.
    pub duv_delevation_per_deg: [f64; 2],
    /// The same in sensor pixels per degree (when the camera scale is known).
    pub duv_dazimuth_px_per_deg: Option<[f64; 2]>,
    pub duv_delevation_px_per_deg: Option<[f64; 2]>,
    /// Change of the relative intensity per degree of azimuth / elevation.
    pub drelative_intensity_dazimuth_per_deg: Option<f64>,
    pub drelative_intensity_delevation_per_deg: Option<f64>,
    /// Fractional change of the point's own GO intensity per degree, d ln I / dθ and d ln I / dΦ.
    pub dln_intensity_dazimuth_per_deg: Option<f64>,
    pub dln_intensity_delevation_per_deg: Option<f64>,
}

/// ∂(u, v)/∂θ and ∂(u, v)/∂Φ of a glare point, per radian (see the module doc).
pub(super) fn position_derivatives(
    light: &LightPosition,
    w: f64,
    tau_rad: f64,
    slope: Option<f64>,
) -> ([f64; 2], [f64; 2]) {
    let sigma = light.side.sign();
    let (st, ct) = deg_to_rad(light.azimuth_deg).sin_cos();
    let (sp, cp) = deg_to_rad(light.elevation_deg).sin_cos();
    let (a, b) = (st * cp, sp);
    let s = a.hypot(b);
    if s < 1e-12 {
        return ([0.0; 2], [0.0; 2]);
    }
    // Infinite slope (bubble critical ray): τ does not move with Θ.
    let dw_dtheta_s = slope.map_or(0.0, |d| -tau_rad.sin() / d);
    // ∂ê = (σ∂A, ∂B)/S − (σA, B)∂S/S², ∂S = (A∂A + B∂B)/S.
    let partial = |da: f64, db: f64| {
        let ds = (a * da + b * db) / s;
        (
            sigma * (da / s - a * ds / (s * s)),
            db / s - b * ds / (s * s),
        )
    };
    let trace = [sigma * a / s, b / s];
    // x = θ: ∂A = cos θ cos Φ, ∂B = 0, ∂Θ = sin θ cos Φ / sin Θ.
    let (eu, ev) = partial(ct * cp, 0.0);
    let dts = st * cp / s;
    let d_theta = [
        dw_dtheta_s * dts * trace[0] + w * eu,
        dw_dtheta_s * dts * trace[1] + w * ev,
    ];
    // x = Φ: ∂A = −sin θ sin Φ, ∂B = cos Φ, ∂Θ = cos θ sin Φ / sin Θ.
    let (eu, ev) = partial(-st * sp, cp);
    let dts = ct * sp / s;
    let d_phi = [
        dw_dtheta_s * dts * trace[0] + w * eu,
        dw_dtheta_s * dts * trace[1] + w * ev,
    ];
    (d_theta, d_phi)
}

/// The point of `set` that continues `g` (same p, q, k; nearest τ).
fn matching<'a>(set: &'a RigGlarePoints, g: &RigGlarePoint) -> Option<&'a RigGlarePoint> {
    set.glare_points
        .iter()
        .filter(|h| h.go.p == g.go.p && h.go.q == g.go.q && h.go.k == g.go.k)
        .min_by(|a, b| {
            (a.go.tau_deg - g.go.tau_deg)
                .abs()
                .total_cmp(&(b.go.tau_deg - g.go.tau_deg).abs())
        })
}

fn shifted(light: &LightPosition, d_azimuth: f64, d_elevation: f64) -> Option<LightPosition> {
    let moved = LightPosition {
        azimuth_deg: light.azimuth_deg + d_azimuth,
        elevation_deg: light.elevation_deg + d_elevation,
        side: light.side,
    };
    moved.validate("light").ok().map(|_| moved)
}

fn unpolarized(g: &RigGlarePoint) -> Option<f64> {
    Some(0.5 * (g.go.intensity_par? + g.go.intensity_perp?))
}

/// Sensitivity of every visible glare point of `at` (computed by [`glare_points`] for `m`,
/// `cap`, `options`) to the light's azimuth and elevation. `px_per_radius` converts drop radii
/// to sensor pixels.
pub fn alignment_sensitivity(
    m: f64,
    at: &RigGlarePoints,
    cap: Option<&SphericalCap>,
    options: &GoOptions,
    px_per_radius: Option<f64>,
) -> Result<Vec<OrderSensitivity>> {
    let light = at.light;
    let h = INTENSITY_STEP_DEG;
    // Central differences where both neighbours exist, one-sided at the domain's edge.
    let neighbours =
        |da: f64, de: f64| -> Result<(Option<RigGlarePoints>, Option<RigGlarePoints>, f64)> {
            let plus = shifted(&light, da, de);
            let minus = shifted(&light, -da, -de);
            let span = match (&plus, &minus) {
                (Some(_), Some(_)) => 2.0 * h,
                (Some(_), None) | (None, Some(_)) => h,
                (None, None) => 0.0,
            };
            let plus = plus
                .map(|l| glare_points(m, &l, cap, options))
                .transpose()?;
            let minus = minus
                .map(|l| glare_points(m, &l, cap, options))
                .transpose()?;
            Ok((plus, minus, span))
        };
    let (az_plus, az_minus, az_span) = neighbours(h, 0.0)?;
    let (el_plus, el_minus, el_span) = neighbours(0.0, h)?;
    let rate = |g: &RigGlarePoint,
                plus: &Option<RigGlarePoints>,
                minus: &Option<RigGlarePoints>,
                span: f64,
                value: &dyn Fn(&RigGlarePoint) -> Option<f64>|
     -> Option<f64> {
        if g.go.divergent || span == 0.0 {
            return None;
        }
        let at_plus = match plus {
            Some(set) => value(matching(set, g)?)?,
            None => value(g)?,
        };
        let at_minus = match minus {
            Some(set) => value(matching(set, g)?)?,
            None => value(g)?,
        };
        let d = (at_plus - at_minus) / span;
        d.is_finite().then_some(d)
    };
    let relative = |g: &RigGlarePoint| g.go.relative_intensity;
    let ln_intensity = |g: &RigGlarePoint| unpolarized(g).filter(|i| *i > 0.0).map(f64::ln);
    let per_deg = deg_to_rad(1.0);
    let px = |v: [f64; 2]| px_per_radius.map(|s| [v[0] * s, v[1] * s]);
    let mut out = Vec::new();
    for g in at.glare_points.iter().filter(|g| g.go.visible) {
        let (d_theta, d_phi) = position_derivatives(
            &light,
            g.go.w,
            deg_to_rad(g.go.tau_deg),
            g.go.deviation_slope,
        );
        let d_theta = [d_theta[0] * per_deg, d_theta[1] * per_deg];
        let d_phi = [d_phi[0] * per_deg, d_phi[1] * per_deg];
        out.push(OrderSensitivity {
            p: g.go.p,
            q: g.go.q,
            k: g.go.k,
            w: g.go.w,
            uv: g.uv,
            status: g.status,
            relative_intensity: g.go.relative_intensity,
            divergent: g.go.divergent,
            duv_dazimuth_per_deg: d_theta,
            duv_delevation_per_deg: d_phi,
            duv_dazimuth_px_per_deg: px(d_theta),
            duv_delevation_px_per_deg: px(d_phi),
            drelative_intensity_dazimuth_per_deg: rate(g, &az_plus, &az_minus, az_span, &relative),
            drelative_intensity_delevation_per_deg: rate(
                g, &el_plus, &el_minus, el_span, &relative,
            ),
            dln_intensity_dazimuth_per_deg: rate(g, &az_plus, &az_minus, az_span, &ln_intensity),
            dln_intensity_delevation_per_deg: rate(g, &el_plus, &el_minus, el_span, &ln_intensity),
        });
    }
    Ok(out)
}

/// An order that is visible (bright enough and on the drop) somewhere inside the alignment box.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AppearingOrder {
    pub p: u32,
    pub q: i32,
    pub k: i64,
    /// Visible at the box's centre (the recommended position itself).
    pub visible_at_centre: bool,
    /// Fraction of the box's grid nodes at which it is visible.
    pub fraction_of_box: f64,
    /// Bounding ranges of the nodes where it is visible, degrees.
    pub azimuth_range_deg: [f64; 2],
    pub elevation_range_deg: [f64; 2],
    /// Image-plane positions it takes there: [u_min, u_max], [v_min, v_max] (drop radii).
    pub u_range: [f64; 2],
    pub v_range: [f64; 2],
    /// Its brightest relative intensity in the box, and where ([θ, Φ]); `None` if only divergent.
    pub max_relative_intensity: Option<f64>,
    pub brightest_at_deg: Option<[f64; 2]>,
    /// Divergent (on its rainbow caustic) somewhere in the box.
    pub divergent_somewhere: bool,
    /// Grid nodes where GO finds it bright enough but the substrate (or the contact line) hides it.
    pub hidden_by_substrate_fraction: f64,
}

/// The box scan: every order visible anywhere on an `n × n` grid over the azimuth and elevation
/// ranges, with where; plus the largest image-plane shift of each centre point in the box.
pub(super) fn scan_box(
    m: f64,
    centre: &RigGlarePoints,
    azimuth_range: [f64; 2],
    elevation_range: [f64; 2],
    n: usize,
    cap: Option<&SphericalCap>,
    options: &GoOptions,
) -> Result<(Vec<AppearingOrder>, Vec<f64>)> {
    let n = n.max(2);
    let node =
        |range: [f64; 2], i: usize| range[0] + (range[1] - range[0]) * i as f64 / (n - 1) as f64;
    let nodes: Vec<(f64, f64)> = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| (node(azimuth_range, i), node(elevation_range, j)))
        .collect();
    let side = centre.light.side;
    let sets: Vec<RigGlarePoints> = nodes
        .par_iter()
        .map(|&(az, el)| {
            let light = LightPosition {
                azimuth_deg: az.clamp(0.0, 180.0),
                elevation_deg: el.clamp(-90.0, 90.0),
                side,
            };
            glare_points(m, &light, cap, options)
        })
        .collect::<Result<_>>()?;
    type Key = (u32, i32, i64);
    struct Acc {
        visible: usize,
        hidden: usize,
        az: [f64; 2],
        el: [f64; 2],
        u: [f64; 2],
        v: [f64; 2],
        best: Option<(f64, [f64; 2])>,
        divergent: bool,
    }
    let mut acc: BTreeMap<Key, Acc> = BTreeMap::new();
    for set in &sets {
        let (az, el) = (set.light.azimuth_deg, set.light.elevation_deg);
        for g in &set.glare_points {
            let key = (g.go.p, g.go.q, g.go.k);
            if !g.go_visible {
                continue;
            }
            let a = acc.entry(key).or_insert(Acc {
                visible: 0,
                hidden: 0,
                az: [f64::INFINITY, f64::NEG_INFINITY],
                el: [f64::INFINITY, f64::NEG_INFINITY],
                u: [f64::INFINITY, f64::NEG_INFINITY],
                v: [f64::INFINITY, f64::NEG_INFINITY],
                best: None,
                divergent: false,
            });
            if !g.go.visible {
                a.hidden += 1;
                continue;
            }
            a.visible += 1;
            a.az = [a.az[0].min(az), a.az[1].max(az)];
            a.el = [a.el[0].min(el), a.el[1].max(el)];
            a.u = [a.u[0].min(g.uv[0]), a.u[1].max(g.uv[0])];
            a.v = [a.v[0].min(g.uv[1]), a.v[1].max(g.uv[1])];
            a.divergent |= g.go.divergent;
            if let Some(rel) = g.go.relative_intensity {
                if a.best.is_none_or(|(b, _)| rel > b) {
                    a.best = Some((rel, [az, el]));
                }
            }
        }
    }
    let total = sets.len() as f64;
    let appearing = acc
        .into_iter()
        .filter(|(_, a)| a.visible > 0)
        .map(|((p, q, k), a)| AppearingOrder {
            p,
            q,
            k,
            visible_at_centre: centre
                .glare_points
                .iter()
                .any(|g| g.go.visible && (g.go.p, g.go.q, g.go.k) == (p, q, k)),
            fraction_of_box: a.visible as f64 / total,
            azimuth_range_deg: a.az,
            elevation_range_deg: a.el,
            u_range: a.u,
            v_range: a.v,
            max_relative_intensity: a.best.map(|b| b.0),
            brightest_at_deg: a.best.map(|b| b.1),
            divergent_somewhere: a.divergent,
            hidden_by_substrate_fraction: a.hidden as f64 / total,
        })
        .collect();
    // Largest shift of each visible centre point over the box (nodes where it still exists).
    let shifts = centre
        .glare_points
        .iter()
        .filter(|g| g.go.visible)
        .map(|g| {
            sets.iter()
                .filter_map(|set| matching(set, g))
                .map(|h| (h.uv[0] - g.uv[0]).hypot(h.uv[1] - g.uv[1]))
                .fold(0.0, f64::max)
        })
        .collect();
    Ok((appearing, shifts))
}
