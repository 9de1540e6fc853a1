//! The backlight channel: the shadowgraph of a collimated backlight (paper section 2.2) with
//! the drop's p = 1 transmitted spot.
//!
//! - **Silhouette.** The contour is the drop's silhouette seen from the pinhole
//!   ([`DropBody::silhouette`], the conic of the tangent cone), the camera model of the ellipsoid
//!   module's forward contour and inverse, so the truth contour, its axis and the rendered edge
//!   agree. Its edge is the coherent image of an opaque edge ([`coherent_edge`], the
//!   backlight's partial coherence σ ≈ 0.1 neglected), evaluated at the signed distance to the
//!   conic on 6 × 6 samples per pixel near the edge.
//! - **Substrate** (sessile drops): an opaque plate below the plane z = z_s blocks the
//!   collimated backlight, so the focus plane is dark below z = z_s with the same coherent edge
//!   (multiplied with the drop's). The plate's own faces and the drop's mirror image in it are
//!   not rendered; the part of the ellipsoid below z_s that perspective lifts above the line
//!   (≤ |z_s|·a/l, 0.2 px for the paper's rig) is left dark.
//! - **p = 1 spot.** Rays of the backlight (propagation +x, spread uniformly over the source's
//!   angular radius) are traced through the drop: refraction in, one chord, refraction out (Snell,
//!   unpolarised Fresnel transmittances in and out, total internal reflection dropped; on a
//!   sessile cap entry and exit must lie above the substrate). A ray
//!   that passes through the lens pupil reaches the pixel where its line crosses the focus
//!   plane. Entry points on a regular 8 × 8-per-pixel grid carry equal flux, splatted bilinearly:
//!   the spot's irradiance relative to the background, its position and its aperture-cut edge.

use super::body::DropBody;
use super::optics::coherent_edge;
use super::Raster;
use crate::geometry::{PinholeCamera, Vec3};
use crate::go;
use crate::units::rad_to_deg;
use rayon::prelude::*;

/// What the backlight image needs.
#[derive(Debug, Clone, Copy)]
pub struct BacklightSetup {
    /// Relative index of the drop at the backlight's wavelength.
    pub m: f64,
    /// Vacuum wavelength, mm (for the edge's diffraction).
    pub lambda_mm: f64,
    /// Numerical aperture of the lens seen from the drop, sin(half-aperture).
    pub na: f64,
    /// Lens (pupil) distance from the drop centre, mm.
    pub pupil_distance_mm: f64,
    /// Pupil radius, mm.
    pub pupil_radius_mm: f64,
    /// Angular radius of the collimated source, radians.
    pub divergence_rad: f64,
}

/// The p = 1 spot: the splatted irradiance and its flux-weighted centre.
#[derive(Debug, Clone)]
pub struct TransmittedSpot {
    /// Flux-weighted centre in sensor pixels (u, v), `None` if no ray reaches the lens.
    pub centre_px: Option<[f64; 2]>,
    /// Flux through the lens relative to the background flux per pixel (in pixels of background).
    pub flux_px: f64,
}

/// Renders the backlight's light transport (1 = clear background) into `plane` (row-major).
pub fn render_backlight(
    body: &DropBody,
    camera: &PinholeCamera,
    setup: &BacklightSetup,
    raster: &Raster,
    plane: &mut [f32],
) -> TransmittedSpot {
    let sil = body.silhouette(camera);
    let substrate = body.substrate_z_mm();
    let mm_per_px = 1.0 / raster.px_per_mm;
    let band = 3.0 * mm_per_px;
    let width = raster.width as usize;
    let edge = |d: f64| coherent_edge(d, setup.na, setup.lambda_mm);
    // the silhouette lies inside the drop's extent across the beam magnified by l/(l − R) (a
    // tangent point at most R nearer the pinhole), grown by the edge band: outside it only the
    // substrate's edge is evaluated
    let [y_lo, y_hi, z_lo, z_hi] = body.cross_extent_mm();
    let reach = y_hi.max(-y_lo).max(z_hi).max(-z_lo);
    let grow = camera.distance_mm / (camera.distance_mm - reach).max(1e-9);
    let pad = band + 2.0 * mm_per_px;
    let (y_lo, y_hi) = (y_lo * grow - pad, y_hi * grow + pad);
    let (z_lo, z_hi) = (z_lo.min(0.0) * grow - pad, z_hi * grow + pad);
    // signed distances (mm, > 0 on the lit side) from the drop's and the substrate's edges
    let dist = |y: f64, z: f64| {
        let s = substrate.map_or(f64::INFINITY, |zs| z - zs);
        let inside_box = y > y_lo && y < y_hi && z > z_lo && z < z_hi;
        let d = if inside_box {
            sil.signed_distance(y, z)
        } else {
            f64::INFINITY
        };
        (d, s)
    };
    plane
        .par_chunks_mut(width)
        .enumerate()
        .for_each(|(row, line)| {
            for (col, value) in line.iter_mut().enumerate() {
                let (u, v) = raster.centre_uv(col, row);
                let (y, z) = (u * mm_per_px, v * mm_per_px);
                let (d, s) = dist(y, z);
                *value = if d < -band || s < -band {
                    0.0
                } else if d > band && s > band {
                    1.0
                } else {
                    let n = 6;
                    let mut sum = 0.0;
                    for i in 0..n {
                        for j in 0..n {
                            let dy = ((i as f64 + 0.5) / n as f64 - 0.5) * mm_per_px;
                            let dz = ((j as f64 + 0.5) / n as f64 - 0.5) * mm_per_px;
                            let (d, s) = dist(y + dy, z + dz);
                            let lit = |d: f64| if d.is_finite() { edge(d) } else { 1.0 };
                            sum += lit(d) * lit(s);
                        }
                    }
                    (sum / (n * n) as f64) as f32
                };
            }
        });
    splat_transmitted(body, setup, raster, plane)
}

/// Refraction of unit `d` at unit normal `n` (pointing against d's side of incidence is not
/// assumed) from index ratio `eta` = n_from/n_to; `None` under total internal reflection.
fn refract(d: &Vec3, n: &Vec3, eta: f64) -> Option<Vec3> {
    let mut n = *n;
    let mut cos_i = -d.dot(&n);
    if cos_i < 0.0 {
        n = -n;
        cos_i = -cos_i;
    }
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    if sin2_t > 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some((d * eta + n * (eta * cos_i - cos_t)).normalize())
}

/// Unpolarised Fresnel transmittance for light from outside at incidence `cos_i` (from the
/// normal) into relative index m (go::fresnel takes the grazing angle τ = 90° − i).
fn transmittance(m: f64, cos_i: f64) -> f64 {
    let tau_deg = 90.0 - rad_to_deg(cos_i.clamp(0.0, 1.0).acos());
    match go::fresnel(m, tau_deg.max(1e-9)) {
        Ok(f) => 0.5 * (f.transmittance_par + f.transmittance_perp),
        Err(_) => 0.0,
    }
}

fn splat_transmitted(
    body: &DropBody,
    setup: &BacklightSetup,
    raster: &Raster,
    plane: &mut [f32],
) -> TransmittedSpot {
    let mm_per_px = 1.0 / raster.px_per_mm;
    let [y_lo, y_hi, z_lo, z_hi] = body.cross_extent_mm();
    let trace = |y: f64, z: f64, k: usize| -> Option<([f64; 2], f64)> {
        // incoming direction spread over the source disc: a 4 × 4 stratified pattern cycled
        // over the entry grid, symmetric in ±y and ±z (no bias of the spot's centre)
        let (i, j) = (k % 4, (k / 4) % 4);
        let (sy, sz) = ((i as f64 - 1.5) / 2.0, (j as f64 - 1.5) / 2.0);
        let r = sy.hypot(sz).max(1e-12);
        // square [-0.75, 0.75]² onto the disc along rays from the centre (radius ∝ max norm)
        let scale = setup.divergence_rad * sy.abs().max(sz.abs()) / 0.75 / r;
        let d = Vec3::new(1.0, sy * scale, sz * scale).normalize();
        let origin = Vec3::new(0.0, y, z) - d * (10.0 * body.radius_mm());
        let (t0, _) = body.intersect(&origin, &d)?;
        let entry = origin + d * t0;
        if !body.on_drop(&entry) {
            return None;
        }
        let n_in = body.normal(&entry);
        let t_in = transmittance(setup.m, -d.dot(&n_in));
        let inside = refract(&d, &n_in, 1.0 / setup.m)?;
        let (_, t1) = body.intersect(&entry, &inside)?;
        let exit = entry + inside * t1;
        if !body.on_drop(&exit) {
            return None;
        }
        let n_out = body.normal(&exit);
        let out = refract(&inside, &n_out, setup.m)?;
        let cos_out = out.dot(&n_out);
        let t_out = transmittance(setup.m, cos_out);
        if out.x <= 0.0 {
            return None;
        }
        // through the pupil?
        let at_pupil = exit + out * ((setup.pupil_distance_mm - exit.x) / out.x);
        if at_pupil.y.hypot(at_pupil.z) > setup.pupil_radius_mm {
            return None;
        }
        // where the ray's line crosses the focus plane x = 0
        let p = exit - out * (exit.x / out.x);
        Some((
            [p.y * raster.px_per_mm, p.z * raster.px_per_mm],
            t_in * t_out,
        ))
    };
    // coarse pass: which entry region sends light into the pupil
    let coarse = 1.0 * mm_per_px;
    let (ny, nz) = (
        ((y_hi - y_lo) / coarse).ceil() as i64,
        ((z_hi - z_lo) / coarse).ceil() as i64,
    );
    let hits: Vec<(f64, f64)> = (0..nz)
        .into_par_iter()
        .flat_map_iter(|j| {
            let z = z_lo + (j as f64 + 0.5) * coarse;
            (0..ny).filter_map(move |i| {
                let y = y_lo + (i as f64 + 0.5) * coarse;
                trace(y, z, (i as usize % 4) + 4 * (j as usize % 4)).map(|_| (y, z))
            })
        })
        .collect();
    if hits.is_empty() {
        return TransmittedSpot {
            centre_px: None,
            flux_px: 0.0,
        };
    }
    let margin = 3.0 * coarse;
    let (y0, y1, z0, z1) = hits.iter().fold(
        (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
        |(a, b, c, d), &(y, z)| (a.min(y), b.max(y), c.min(z), d.max(z)),
    );
    let (y0, y1) = ((y0 - margin).max(y_lo), (y1 + margin).min(y_hi));
    let (z0, z1) = ((z0 - margin).max(z_lo), (z1 + margin).min(z_hi));
    // fine pass: 8 × 8 rays per pixel of entry area, each carrying 1/64 of a background pixel
    let fine = mm_per_px / 8.0;
    let weight = 1.0 / 64.0;
    let (ny, nz) = (
        ((y1 - y0) / fine).ceil() as i64,
        ((z1 - z0) / fine).ceil() as i64,
    );
    let deposits: Vec<([f64; 2], f64)> = (0..nz)
        .into_par_iter()
        .flat_map_iter(|j| {
            let z = z0 + (j as f64 + 0.5) * fine;
            (0..ny).filter_map(move |i| {
                let y = y0 + (i as f64 + 0.5) * fine;
                trace(y, z, (i as usize % 4) + 4 * (j as usize % 4)).map(|(p, t)| (p, t * weight))
            })
        })
        .collect();
    let (mut su, mut sv, mut flux) = (0.0, 0.0, 0.0);
    for &(p, w) in &deposits {
        su += p[0] * w;
        sv += p[1] * w;
        flux += w;
        raster.splat(plane, p, w);
    }
    TransmittedSpot {
        centre_px: (flux > 0.0).then(|| [su / flux, sv / flux]),
        flux_px: flux,
    }
}

/// The p = 1 spot radius of a sphere in GO for a thin pupil cut: rays deviated by less than the
/// half-aperture β leave within w < β / (2(1 − 1/m)) (paraxial; used by tests).
pub fn paraxial_spot_radius(m: f64, half_aperture_rad: f64) -> f64 {
    half_aperture_rad / (2.0 * (1.0 - 1.0 / m))
}
