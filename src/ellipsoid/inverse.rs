//! The inverse problem (paper Appendix A, last paragraph): measured offsets Δ of the p = 0 glare
//! points → aspect ratio A and rotation φ, by least squares over all glare points given.
//!
//! Parameters `(X, Y) = (A − 1)(cos 2φ, sin 2φ)`: φ is defined modulo 180° and undefined at
//! A = 1, and in these coordinates both facts are built in (A ≥ 1: `f1` is the major axis). A
//! table of the forward model over A ∈ [1, A_max] × φ ∈ [0°, 180°) gives every basin of the cost;
//! Levenberg–Marquardt (central-difference Jacobian of the exact forward model) polishes each
//! basin's minimum; the distinct minima that fit are the solutions. The uncertainty is the pixel
//! error σ propagated through the Jacobian J in (A, φ): Cov = σ² (JᵀJ)⁻¹.

use super::drop::EllipsoidShape;
use super::rig::EllipsoidRig;
use crate::error::{require_finite, require_positive, GlareError, Result};
use crate::units::rad_to_deg;
use serde::{Deserialize, Serialize};

/// Table resolution over A and φ.
const TABLE_ASPECTS: usize = 40;
const TABLE_ROTATIONS: usize = 60;
/// At most this many basins are polished.
const MAX_STARTS: usize = 16;
/// Two minima closer than this in (X, Y) are one solution.
const SAME_SOLUTION: f64 = 1e-7;

/// One measured glare point: its light, Δ (and optionally its height) in pixels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// A lateral light of the rig (e.g. `red`).
    pub light: String,
    /// Δ: u of the glare point minus u of the contour's symmetry axis, pixels (paper Fig. 14b).
    pub delta_px: f64,
    /// Optional: v of the glare point minus v of the contour's horizontal centre line, pixels.
    /// With it each glare point gives two equations and the residual tests the ellipsoid model
    /// even with a single light.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_px: Option<f64>,
}

impl Measurement {
    /// The measurements of the lights given as (light, Δ, height): a light without Δ is left
    /// out, and a height without its Δ is refused (field `height-LIGHT`).
    pub fn from_lights(lights: &[(&str, Option<f64>, Option<f64>)]) -> Result<Vec<Measurement>> {
        let mut out = Vec::new();
        for &(light, delta, height) in lights {
            match (delta, height) {
                (Some(delta_px), height_px) => out.push(Measurement {
                    light: light.into(),
                    delta_px,
                    height_px,
                }),
                (None, Some(_)) => {
                    return Err(GlareError::invalid(
                        format!("height-{light}"),
                        "given",
                        format!("--delta-{light} with it"),
                    ))
                }
                (None, None) => {}
            }
        }
        Ok(out)
    }
}

/// Options of the inverse.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InverseOptions {
    /// 1σ error of each measured position, pixels: sets the uncertainty and the fit test.
    pub pixel_error_px: f64,
    /// Largest aspect ratio searched (A ≥ 1 always).
    pub aspect_max: f64,
    /// Vertical half-axis f3 of the candidate drops, mm (`None`: the drop radius).
    pub vertical_half_axis_mm: Option<f64>,
    /// A solution fits when its RMS residual is at most this (default: the pixel error).
    pub fit_tolerance_px: Option<f64>,
}

impl Default for InverseOptions {
    fn default() -> Self {
        InverseOptions {
            pixel_error_px: 0.5,
            aspect_max: 2.0,
            vertical_half_axis_mm: None,
            fit_tolerance_px: None,
        }
    }
}

/// 1σ uncertainties.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Uncertainty {
    pub aspect: f64,
    /// Degrees; capped at 90° (φ undetermined modulo 180°).
    pub rotation_deg: f64,
    /// Correlation of A and φ.
    pub correlation: f64,
}

/// One (A, φ) that minimises the misfit locally.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    pub aspect: f64,
    /// φ in [0°, 180°).
    pub rotation_deg: f64,
    /// RMS of (predicted − measured) over all measured values, pixels.
    pub residual_px: f64,
    pub fits: bool,
    /// False at A = 1 (a sphere) or when the data cannot fix φ (σ_φ ≥ 90°).
    pub rotation_defined: bool,
    pub uncertainty: Uncertainty,
    /// The predicted values, in the order of the measurements (Δ, then height when measured).
    pub predicted_px: Vec<f64>,
    pub iterations: usize,
}

/// The answer of the inverse.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InverseResult {
    /// The best (least-squares) solution, whether or not it fits.
    pub aspect: f64,
    pub rotation_deg: f64,
    pub residual_px: f64,
    pub uncertainty: Uncertainty,
    /// More than one (A, φ) fits, or φ is undefined.
    pub ambiguous: bool,
    /// True when at least one solution fits within the tolerance.
    pub fits: bool,
    pub rotation_defined: bool,
    /// Every distinct fitting solution, best first; when none fits, the best local minima.
    pub solutions: Vec<Solution>,
    pub measurements: Vec<Measurement>,
    /// Measured values minus the two unknowns: 0 means the data only fix (A, φ), and the residual
    /// then only says whether any ellipsoid reaches the data.
    pub degrees_of_freedom: i64,
    pub pixel_error_px: f64,
    pub fit_tolerance_px: f64,
    pub aspect_range: [f64; 2],
    /// A plain sentence: the answer, the ambiguity, or that nothing fits.
    pub statement: String,
    /// What produced the numbers (inverse and forward model).
    pub model: String,
}

impl InverseResult {
    /// The text of `glare ellipsoid inverse`: the statement, then one line per solution.
    pub fn table(&self) -> String {
        use std::fmt::Write;
        let mut out = format!("{}\n", self.statement);
        for s in &self.solutions {
            let _ = writeln!(
                out,
                "  A = {:.6} ± {:.2e}  φ = {:8.4}° ± {:.2e}°  residual {:.2e} px  fits: {}",
                s.aspect,
                s.uncertainty.aspect,
                s.rotation_deg,
                s.uncertainty.rotation_deg,
                s.residual_px,
                s.fits
            );
        }
        out
    }
}

/// The inverse for one rig, with its forward table computed once (reuse it for many frames).
pub struct InverseSolver {
    rig: EllipsoidRig,
    lights: Vec<usize>,
    names: Vec<String>,
    options: InverseOptions,
    /// `table[i][j]`: offsets of each light at A_i, φ_j (row 0 is the sphere).
    table: Vec<Vec<Vec<Option<[f64; 2]>>>>,
    aspects: Vec<f64>,
    rotations_deg: Vec<f64>,
}

impl InverseSolver {
    /// Prepares the inverse for measurements of the named lateral lights.
    pub fn new(rig: &EllipsoidRig, lights: &[&str], options: InverseOptions) -> Result<Self> {
        require_positive("pixel_error_px", options.pixel_error_px)?;
        if !(options.aspect_max.is_finite()
            && options.aspect_max > 1.0
            && options.aspect_max <= 10.0)
        {
            return Err(GlareError::invalid(
                "aspect_max",
                options.aspect_max,
                "a number in (1, 10]",
            ));
        }
        if let Some(t) = options.fit_tolerance_px {
            require_positive("fit_tolerance_px", t)?;
        }
        if lights.is_empty() {
            return Err(GlareError::invalid(
                "measurements",
                "none",
                "at least one measured glare point",
            ));
        }
        let indices = lights
            .iter()
            .map(|n| rig.light_index(n))
            .collect::<Result<Vec<_>>>()?;
        let aspects: Vec<f64> = (0..=TABLE_ASPECTS)
            .map(|i| 1.0 + (options.aspect_max - 1.0) * i as f64 / TABLE_ASPECTS as f64)
            .collect();
        let rotations_deg: Vec<f64> = (0..TABLE_ROTATIONS)
            .map(|j| 180.0 * j as f64 / TABLE_ROTATIONS as f64)
            .collect();
        let shape = |a: f64, r: f64| EllipsoidShape {
            aspect: a,
            rotation_deg: r,
            vertical_half_axis_mm: options.vertical_half_axis_mm,
        };
        let sphere = rig.offsets(shape(1.0, 0.0), &indices)?;
        // Every light must reach the camera at least for the sphere, else the rig cannot measure it.
        for (k, o) in sphere.iter().enumerate() {
            if o.is_none() {
                let probe = rig.forward(shape(1.0, 0.0), &Default::default())?;
                let why = probe
                    .rejected
                    .iter()
                    .find(|r| r.light == lights[k])
                    .map(|r| r.detail.clone())
                    .unwrap_or_default();
                return Err(GlareError::invalid(
                    "light",
                    lights[k],
                    format!("a light whose p = 0 glare point reaches the camera ({why})"),
                ));
            }
        }
        use rayon::prelude::*;
        let mut table: Vec<Vec<Vec<Option<[f64; 2]>>>> = aspects[1..]
            .par_iter()
            .map(|&a| {
                rotations_deg
                    .iter()
                    .map(|&r| rig.offsets(shape(a, r), &indices))
                    .collect::<Result<Vec<_>>>()
            })
            .collect::<Result<Vec<_>>>()?;
        table.insert(0, vec![sphere; TABLE_ROTATIONS]);
        Ok(InverseSolver {
            rig: rig.clone(),
            lights: indices,
            names: lights.iter().map(|s| s.to_string()).collect(),
            options,
            table,
            aspects,
            rotations_deg,
        })
    }

    /// Solves for (A, φ) from the measurements (each of a light given to [`InverseSolver::new`]).
    pub fn solve(&self, measurements: &[Measurement]) -> Result<InverseResult> {
        let layout = self.layout(measurements)?;
        let data: Vec<f64> = measurements
            .iter()
            .flat_map(|m| std::iter::once(m.delta_px).chain(m.height_px))
            .collect();
        let n = data.len();
        let cost_of = |pred: &[Option<[f64; 2]>]| -> f64 {
            let mut c = 0.0;
            for (k, &(slot, component)) in layout.iter().enumerate() {
                match pred[slot] {
                    Some(v) => c += (v[component] - data[k]).powi(2),
                    None => return f64::INFINITY,
                }
            }
            c
        };
        // Basins from the table: local minima over the (A, φ) grid, φ periodic, row 0 one node.
        let costs: Vec<Vec<f64>> = self
            .table
            .iter()
            .map(|row| row.iter().map(|p| cost_of(p)).collect())
            .collect();
        let (na, nr) = (costs.len(), TABLE_ROTATIONS);
        let mut starts: Vec<(f64, usize, usize)> = Vec::new();
        for i in 1..na {
            for j in 0..nr {
                let c = costs[i][j];
                if !c.is_finite() {
                    continue;
                }
                let mut minimum = true;
                for di in [-1i64, 0, 1] {
                    for dj in [-1i64, 0, 1] {
                        let ii = i as i64 + di;
                        if (di == 0 && dj == 0) || ii < 0 || ii >= na as i64 {
                            continue;
                        }
                        let jj = (j as i64 + dj).rem_euclid(nr as i64) as usize;
                        if costs[ii as usize][jj] < c {
                            minimum = false;
                        }
                    }
                }
                if minimum {
                    starts.push((c, i, j));
                }
            }
        }
        if costs[0][0].is_finite() && costs[1].iter().all(|&c| c >= costs[0][0]) {
            starts.push((costs[0][0], 0, 0));
        }
        starts.sort_by(|a, b| a.0.total_cmp(&b.0));
        starts.truncate(MAX_STARTS);
        let mut minima: Vec<([f64; 2], f64, usize)> = Vec::new();
        for &(_, i, j) in &starts {
            let (a, r) = (self.aspects[i], self.rotations_deg[j]);
            let start = to_xy(a.max(1.0 + 1e-3), r);
            if let Some((p, cost, iterations)) = self.levenberg_marquardt(start, &layout, &data) {
                if minima.iter().all(|(q, _, _)| dist(q, &p) > SAME_SOLUTION) {
                    minima.push((p, cost, iterations));
                }
            }
        }
        if minima.is_empty() {
            return Err(GlareError::NoConvergence {
                what: "ellipsoid inverse".into(),
                detail: "no candidate (A, φ) gives glare points for every measured light".into(),
            });
        }
        minima.sort_by(|a, b| a.1.total_cmp(&b.1));
        let tolerance = self
            .options
            .fit_tolerance_px
            .unwrap_or(self.options.pixel_error_px);
        let mut solutions: Vec<Solution> = minima
            .iter()
            .map(|(p, cost, iterations)| {
                self.solution(*p, *cost, *iterations, &layout, n, tolerance)
            })
            .collect::<Result<Vec<_>>>()?;
        let fitting = solutions.iter().filter(|s| s.fits).count();
        if fitting > 0 {
            solutions.retain(|s| s.fits);
        } else {
            solutions.truncate(3);
        }
        let best = solutions[0].clone();
        let ambiguous = fitting > 1 || (fitting == 1 && !best.rotation_defined);
        let statement = self.statement(measurements, &solutions, fitting, tolerance);
        Ok(InverseResult {
            aspect: best.aspect,
            rotation_deg: best.rotation_deg,
            residual_px: best.residual_px,
            uncertainty: best.uncertainty,
            ambiguous,
            fits: fitting > 0,
            rotation_defined: best.rotation_defined,
            solutions,
            measurements: measurements.to_vec(),
            degrees_of_freedom: n as i64 - 2,
            pixel_error_px: self.options.pixel_error_px,
            fit_tolerance_px: tolerance,
            aspect_range: [1.0, self.options.aspect_max],
            statement,
            model: format!(
                "least squares over (A, φ): Levenberg–Marquardt in (A − 1)(cos 2φ, sin 2φ) from \
                 every basin of a {} × {} table of the forward model, central-difference \
                 Jacobians; uncertainty σ²(JᵀJ)⁻¹ in (A, φ); forward: {}",
                TABLE_ASPECTS + 1,
                TABLE_ROTATIONS,
                self.rig.model()
            ),
        })
    }

    /// For each measured value: (index into the solver's lights, component 0 = Δ / 1 = height).
    fn layout(&self, measurements: &[Measurement]) -> Result<Vec<(usize, usize)>> {
        if measurements.is_empty() {
            return Err(GlareError::invalid(
                "measurements",
                "none",
                "at least one measured glare point",
            ));
        }
        let mut layout = Vec::new();
        for (k, m) in measurements.iter().enumerate() {
            let slot = self
                .names
                .iter()
                .position(|n| *n == m.light)
                .ok_or_else(|| {
                    GlareError::invalid(
                        format!("measurements[{k}].light"),
                        &m.light,
                        format!("one of the solver's lights ({})", self.names.join(", ")),
                    )
                })?;
            require_finite(
                &format!("measurements[{k}].delta_px ({})", m.light),
                m.delta_px,
            )?;
            layout.push((slot, 0));
            if let Some(h) = m.height_px {
                require_finite(&format!("measurements[{k}].height_px ({})", m.light), h)?;
                layout.push((slot, 1));
            }
        }
        if layout.len() < 2 {
            return Err(GlareError::invalid(
                "measurements",
                format!("{} value", layout.len()),
                "at least two measured values for the two unknowns A and φ (Δ of two lights, \
                 or Δ and height of one)",
            ));
        }
        Ok(layout)
    }

    fn shape(&self, aspect: f64, rotation_deg: f64) -> EllipsoidShape {
        EllipsoidShape {
            aspect,
            rotation_deg,
            vertical_half_axis_mm: self.options.vertical_half_axis_mm,
        }
    }

    /// Predicted values at (X, Y), `None` when a measured light has no glare point there.
    fn predict_xy(&self, p: [f64; 2], layout: &[(usize, usize)]) -> Option<Vec<f64>> {
        let (a, r) = from_xy(p);
        self.predict(a, r, layout)
    }

    fn predict(
        &self,
        aspect: f64,
        rotation_deg: f64,
        layout: &[(usize, usize)],
    ) -> Option<Vec<f64>> {
        let offsets = self
            .rig
            .offsets(self.shape(aspect, rotation_deg), &self.lights)
            .ok()?;
        layout
            .iter()
            .map(|&(slot, c)| offsets[slot].map(|v| v[c]))
            .collect()
    }

    fn levenberg_marquardt(
        &self,
        start: [f64; 2],
        layout: &[(usize, usize)],
        data: &[f64],
    ) -> Option<([f64; 2], f64, usize)> {
        let radius_max = self.options.aspect_max - 1.0;
        let clamp = |p: [f64; 2]| {
            let r = p[0].hypot(p[1]);
            if r > radius_max {
                [p[0] * radius_max / r, p[1] * radius_max / r]
            } else {
                p
            }
        };
        let residual = |p: [f64; 2]| -> Option<Vec<f64>> {
            let pred = self.predict_xy(p, layout)?;
            Some(pred.iter().zip(data).map(|(a, b)| a - b).collect())
        };
        let sq = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>();
        let mut p = start;
        let mut r = residual(p)?;
        let mut cost = sq(&r);
        let mut lambda = 1e-3;
        let mut iterations = 0;
        while iterations < 200 && cost > 1e-28 {
            iterations += 1;
            let h = 1e-6;
            let mut jac = vec![[0.0; 2]; r.len()];
            for c in 0..2 {
                let (mut a, mut b) = (p, p);
                a[c] += h;
                b[c] -= h;
                let (ra, rb) = (residual(a)?, residual(b)?);
                for k in 0..r.len() {
                    jac[k][c] = (ra[k] - rb[k]) / (2.0 * h);
                }
            }
            let (mut g, mut jtj) = ([0.0; 2], [[0.0; 2]; 2]);
            for k in 0..r.len() {
                for c in 0..2 {
                    g[c] += jac[k][c] * r[k];
                    for d in 0..2 {
                        jtj[c][d] += jac[k][c] * jac[k][d];
                    }
                }
            }
            let mut improved = false;
            for _ in 0..30 {
                let a = [
                    [jtj[0][0] * (1.0 + lambda) + 1e-30, jtj[0][1]],
                    [jtj[1][0], jtj[1][1] * (1.0 + lambda) + 1e-30],
                ];
                let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
                if !(det.is_finite() && det != 0.0) {
                    lambda *= 10.0;
                    continue;
                }
                let step = [
                    -(a[1][1] * g[0] - a[0][1] * g[1]) / det,
                    -(a[0][0] * g[1] - a[1][0] * g[0]) / det,
                ];
                let trial = clamp([p[0] + step[0], p[1] + step[1]]);
                if let Some(rt) = residual(trial) {
                    let ct = sq(&rt);
                    if ct < cost {
                        let moved = dist(&trial, &p);
                        p = trial;
                        r = rt;
                        cost = ct;
                        lambda = (lambda / 3.0).max(1e-12);
                        improved = moved > 1e-15;
                        break;
                    }
                }
                lambda *= 4.0;
            }
            if !improved {
                break;
            }
        }
        Some((p, cost, iterations))
    }

    fn solution(
        &self,
        p: [f64; 2],
        cost: f64,
        iterations: usize,
        layout: &[(usize, usize)],
        n: usize,
        tolerance: f64,
    ) -> Result<Solution> {
        let (aspect, rotation_deg) = from_xy(p);
        let predicted = self.predict(aspect, rotation_deg, layout).ok_or_else(|| {
            GlareError::NoConvergence {
                what: "ellipsoid inverse".into(),
                detail: format!(
                    "no glare points at the solution A = {aspect}, φ = {rotation_deg}°"
                ),
            }
        })?;
        // Jacobian in (A, φ[deg]) by central differences (one-sided at the A = 1 edge).
        let ha = 1e-6;
        let hr = 1e-4;
        let (a_lo, a_hi) = if aspect - ha < 1.0 {
            (aspect, aspect + ha)
        } else {
            (aspect - ha, aspect + ha)
        };
        let col_a =
            self.predict(a_hi, rotation_deg, layout)
                .zip(self.predict(a_lo, rotation_deg, layout));
        let col_r = self
            .predict(aspect, rotation_deg + hr, layout)
            .zip(self.predict(aspect, rotation_deg - hr, layout));
        let sigma = self.options.pixel_error_px;
        let (mut s_aa, mut s_ar, mut s_rr) = (0.0, 0.0, 0.0);
        if let (Some((pa, ma)), Some((pr, mr))) = (col_a, col_r) {
            for k in 0..predicted.len() {
                let ja = (pa[k] - ma[k]) / (a_hi - a_lo);
                let jr = (pr[k] - mr[k]) / (2.0 * hr);
                s_aa += ja * ja;
                s_ar += ja * jr;
                s_rr += jr * jr;
            }
        }
        let det = s_aa * s_rr - s_ar * s_ar;
        let well_conditioned = det > 1e-14 * (s_aa * s_rr).max(f64::MIN_POSITIVE);
        let (var_a, var_r, cov) = if well_conditioned {
            (s_rr / det, s_aa / det, -s_ar / det)
        } else {
            (1.0 / s_aa.max(f64::MIN_POSITIVE), f64::INFINITY, 0.0)
        };
        let sigma_a = sigma * var_a.sqrt();
        let sigma_r = sigma * var_r.sqrt();
        let rotation_defined = aspect - 1.0 > 1e-9 && sigma_r < 90.0;
        let residual_px = (cost / n as f64).sqrt();
        Ok(Solution {
            aspect,
            rotation_deg,
            residual_px,
            fits: residual_px <= tolerance,
            rotation_defined,
            uncertainty: Uncertainty {
                aspect: sigma_a.min(1e6),
                rotation_deg: if sigma_r.is_finite() {
                    sigma_r.min(90.0)
                } else {
                    90.0
                },
                correlation: if well_conditioned {
                    (cov / (var_a * var_r).sqrt()).clamp(-1.0, 1.0)
                } else {
                    0.0
                },
            },
            predicted_px: predicted,
            iterations,
        })
    }

    fn statement(
        &self,
        measurements: &[Measurement],
        solutions: &[Solution],
        fitting: usize,
        tolerance: f64,
    ) -> String {
        let data: Vec<String> = measurements
            .iter()
            .map(|m| match m.height_px {
                Some(h) => format!("Δ_{} = {} px (height {} px)", m.light, m.delta_px, h),
                None => format!("Δ_{} = {} px", m.light, m.delta_px),
            })
            .collect();
        let describe = |s: &Solution| {
            if s.rotation_defined {
                format!(
                    "A = {:.6} ± {:.2e}, φ = {:.4}° ± {:.2e}° (φ modulo 180°), residual {:.2e} px RMS",
                    s.aspect,
                    s.uncertainty.aspect,
                    s.rotation_deg,
                    s.uncertainty.rotation_deg,
                    s.residual_px
                )
            } else {
                format!(
                    "A = {:.6} ± {:.2e} with φ undefined (a sphere within the pixel error), \
                     residual {:.2e} px RMS",
                    s.aspect, s.uncertainty.aspect, s.residual_px
                )
            }
        };
        let best = &solutions[0];
        match fitting {
            0 => format!(
                "No ellipsoid of this rig (A in [1, {}], φ in [0°, 180°), radius {} mm) produces \
                 {}: the closest, {}, misses by more than the tolerance {} px. The drop is not \
                 such an ellipsoid, or a glare point or the contour was mismeasured.",
                self.options.aspect_max,
                self.rig.radius_mm,
                data.join(", "),
                describe(best),
                tolerance
            ),
            1 if best.rotation_defined => format!("{}: {}.", data.join(", "), describe(best)),
            1 => format!(
                "{}: {}. Ambiguous: every rotation fits.",
                data.join(", "),
                describe(best)
            ),
            k => format!(
                "{}: ambiguous, {k} solutions fit: {}.",
                data.join(", "),
                solutions
                    .iter()
                    .map(describe)
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
        }
    }
}

/// One-shot inverse (builds the table; use [`InverseSolver`] for many measurements).
pub fn inverse(
    rig: &EllipsoidRig,
    measurements: &[Measurement],
    options: InverseOptions,
) -> Result<InverseResult> {
    let mut names: Vec<&str> = Vec::new();
    for m in measurements {
        if !names.contains(&m.light.as_str()) {
            names.push(&m.light);
        }
    }
    InverseSolver::new(rig, &names, options)?.solve(measurements)
}

fn to_xy(aspect: f64, rotation_deg: f64) -> [f64; 2] {
    let t = 2.0 * rotation_deg.to_radians();
    [(aspect - 1.0) * t.cos(), (aspect - 1.0) * t.sin()]
}

fn from_xy(p: [f64; 2]) -> (f64, f64) {
    let r = p[0].hypot(p[1]);
    let phi = rad_to_deg(0.5 * p[1].atan2(p[0])).rem_euclid(180.0);
    (1.0 + r, if phi >= 180.0 { 0.0 } else { phi })
}

fn dist(a: &[f64; 2], b: &[f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xy_round_trip_and_modulo_180() {
        for &(a, r) in &[(1.3, 0.0), (1.1, 45.0), (2.0, 179.5), (1.25, 90.0)] {
            let (a2, r2) = from_xy(to_xy(a, r));
            assert!((a2 - a).abs() < 1e-14 && (r2 - r).abs() < 1e-9, "{a2} {r2}");
        }
        let (_, r) = from_xy(to_xy(1.2, 200.0));
        assert!((r - 20.0).abs() < 1e-9);
    }
}
