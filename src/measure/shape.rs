//! (A, φ) from the measured Δ (and heights) of the lateral lights' p = 0 glare points.
//!
//! Stand-in for the ellipsoid module's inverse until it lands on main: least squares over
//! (A, φ) with the renderer's forward model (reflection point on the ellipsoid of the contour's
//! vertical radius, pinhole projection), started from a grid, polished by Gauss–Newton; the
//! uncertainty is the 1σ of the linearised fit for a position error of [`PIXEL_ERROR_PX`].

use super::contour::Silhouette;
use super::frame::{MeasureSetup, MeasuredPoint, ShapeEstimate};
use crate::render::body::DropBody;
use crate::render::lateral::reflection_point;
use std::collections::BTreeMap;

/// 1σ error of a measured glare-point position, px (centroid of a noisy spot).
pub const PIXEL_ERROR_PX: f64 = 0.15;

pub(super) fn estimate(
    setup: &MeasureSetup,
    sil: &Silhouette,
    points: &[MeasuredPoint],
    delta: &BTreeMap<String, f64>,
) -> Result<ShapeEstimate, String> {
    let camera = setup.scene.camera.pinhole().map_err(|e| e.to_string())?;
    // (light index, measured Δ, measured height)
    let data: Vec<(usize, f64, f64)> = setup
        .scene
        .lights
        .iter()
        .enumerate()
        .filter_map(|(i, l)| {
            let d = *delta.get(&l.name)?;
            let p = points
                .iter()
                .find(|p| p.light == l.name && p.p == Some(0))?;
            Some((i, d, p.sensor_px[1] - sil.centre_v_px))
        })
        .collect();
    if data.len() < 2 {
        return Err(format!(
            "{} lateral glare point(s) with Δ; the inverse needs two",
            data.len()
        ));
    }
    let radius = 0.5 * sil.height_px / setup.px_per_mm;
    let forward = |a: f64, phi: f64| -> Option<Vec<f64>> {
        let body = DropBody::new(radius, a, phi);
        let mut out = Vec::with_capacity(2 * data.len());
        for &(i, _, _) in &data {
            let x = reflection_point(&body, &setup.scene.lights[i].position(), &camera)?;
            let px = camera.project_px(&x)?;
            out.push(px[0]);
            out.push(px[1]);
        }
        Some(out)
    };
    let measured: Vec<f64> = data.iter().flat_map(|&(_, d, h)| [d, h]).collect();
    let misfit = |pred: &[f64]| {
        pred.iter()
            .zip(&measured)
            .map(|(p, m)| (p - m).powi(2))
            .sum::<f64>()
    };
    let mut best = (f64::MAX, 1.0, 0.0);
    for ia in 0..=20 {
        let a = 1.0 + 0.05 * ia as f64;
        for ip in 0..36 {
            let phi = 5.0 * ip as f64;
            if let Some(p) = forward(a, phi) {
                let f = misfit(&p);
                if f < best.0 {
                    best = (f, a, phi);
                }
            }
        }
    }
    let (_, mut a, mut phi) = best;
    let jacobian = |a: f64, phi: f64| -> Option<(Vec<f64>, Vec<[f64; 2]>)> {
        let p = forward(a, phi)?;
        let (ha, hp) = (1e-5, 1e-4);
        let pa = forward(a + ha, phi)?;
        let pp = forward(a, phi + hp)?;
        let j = (0..p.len())
            .map(|k| [(pa[k] - p[k]) / ha, (pp[k] - p[k]) / hp])
            .collect();
        Some((p, j))
    };
    for _ in 0..30 {
        let Some((p, j)) = jacobian(a, phi) else {
            break;
        };
        let (mut n, mut g) = (
            nalgebra::Matrix2::<f64>::zeros(),
            nalgebra::Vector2::<f64>::zeros(),
        );
        for (row, (pk, mk)) in j.iter().zip(p.iter().zip(&measured)) {
            let v = nalgebra::Vector2::new(row[0], row[1]);
            n += v * v.transpose();
            g += v * (mk - pk);
        }
        let n = n + nalgebra::Matrix2::identity() * 1e-9 * n.trace();
        let Some(step) = n.lu().solve(&g) else { break };
        let f0 = misfit(&p);
        let mut t = 1.0;
        let mut moved = false;
        while t > 1e-4 {
            let (na, np) = ((a + t * step[0]).max(1.0), phi + t * step[1]);
            if let Some(q) = forward(na, np) {
                if misfit(&q) <= f0 {
                    a = na;
                    phi = np;
                    moved = true;
                    break;
                }
            }
            t *= 0.5;
        }
        if !moved || (t * step[0]).abs() < 1e-10 && (t * step[1]).abs() < 1e-8 {
            break;
        }
    }
    let (p, j) = jacobian(a, phi).ok_or("the forward model has no reflection point")?;
    let residual = (misfit(&p) / p.len() as f64).sqrt();
    let mut n = nalgebra::Matrix2::<f64>::zeros();
    for row in &j {
        let v = nalgebra::Vector2::new(row[0], row[1]);
        n += v * v.transpose();
    }
    let cov = n
        .try_inverse()
        .map(|c| c * PIXEL_ERROR_PX.max(residual).powi(2))
        .unwrap_or_else(|| nalgebra::Matrix2::identity() * f64::INFINITY);
    Ok(ShapeEstimate {
        aspect: a,
        rotation_deg: phi.rem_euclid(180.0),
        uncertainty_aspect: cov[(0, 0)].sqrt(),
        uncertainty_rotation_deg: cov[(1, 1)].sqrt().min(90.0),
        residual_px: residual,
        statement: format!(
            "least squares over (A, φ) from {} glare points (Δ and height): renderer's forward \
             model; ellipsoid-module inverse not yet used",
            data.len()
        ),
    })
}
