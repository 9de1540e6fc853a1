//! Spectral curves: LED spectral power distributions, camera channel sensitivities, lens
//! transmittances (paper section 2.3, Eqs. 5–11).
//!
//! A [`SpectralCurve`] is a piecewise-linear function of the vacuum wavelength in nm, given by
//! non-negative values on a strictly increasing grid and **zero outside its grid**. Everything
//! here is exact for that representation:
//! - [`SpectralCurve::integral`] is the exact integral of the piecewise-linear curve;
//! - [`integrate_product`] integrates a product of piecewise-linear curves exactly (on the union
//!   grid the product of k curves is a polynomial of degree k per segment; Gauss–Legendre with
//!   ⌈(k+1)/2⌉ points is exact for it). For two curves this is the transfer coefficient
//!   `t_ki = ∫ L_i S_k dλ` of paper Eq. 11.
//! - [`SpectralWeight`] (a product of curves, e.g. LED SPD × camera sensitivity) builds rules
//!   `Σ_j W_j f(λ_j) ≈ ∫ weight(λ) f(λ) dλ` for an expensive, smooth f (a glare image per
//!   wavelength): f is interpolated by piecewise quadratics on a uniform grid and the weight is
//!   integrated exactly against each basis function, so a rough or narrow weight costs nothing
//!   extra. [`SpectralWeight::integrate_adaptive`] doubles the grid until two successive rules
//!   agree to a tolerance and reports nodes, weights and the error estimate.
//!
//! - [`CameraResponse`]: named camera channel sensitivities S_k(λ) from a `wavelength_nm,R,G,B`
//!   table (any number of channels); [`transmittance_from_csv_file`] for a lens.
//! - [`TransferMatrix`]: T from spectra (ASC, paper Eqs. 11–13) or from measured coefficients
//!   (ISC), normalised, its (pseudo-)inverse C, condition number and overlap diagnostics, and
//!   the matrix file `glare correct` reads.
//! - [`band_dispersion`]: how n, the rainbows, the p = 1 edge and θ_opt move across an LED band.
//!
//! File readers: [`SpectralCurve::from_csv_file`], [`CameraResponse::from_csv_file`],
//! [`transmittance_from_csv_file`], [`TransferMatrix::from_json_file`].

mod camera;
mod csv;
mod dispersion;
mod matrix_report;
mod parametric;
mod quadrature;
mod transfer;

pub use camera::{transmittance_from_csv_file, transmittance_from_csv_str, CameraResponse};
pub use dispersion::{
    band_dispersion, peak_band, spectrum_band, BandDispersion, DispersionReport, RainbowSpread,
    Spread, DEFAULT_PMAX, DEFAULT_SAMPLES, PAPER_P1_BOUND_DEG,
};
pub use quadrature::gauss_legendre;
pub use transfer::{
    AscSource, CorrectionMethod, MatrixRecord, MatrixReport, Overlap, TransferMatrix,
    ILL_CONDITIONED, MATRIX_FORMAT, SINGULAR,
};

use crate::error::{GlareError, Result};

/// A non-negative piecewise-linear curve on a strictly increasing wavelength grid (nm), zero
/// outside the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralCurve {
    wavelengths_nm: Vec<f64>,
    values: Vec<f64>,
}

impl SpectralCurve {
    /// Builds a curve from samples. Errors name the offending index: at least two points, all
    /// finite, wavelengths > 0 and strictly increasing, values ≥ 0.
    pub fn new(wavelengths_nm: Vec<f64>, values: Vec<f64>) -> Result<Self> {
        if wavelengths_nm.len() != values.len() {
            return Err(GlareError::invalid(
                "spectrum length",
                format!(
                    "{} wavelengths, {} values",
                    wavelengths_nm.len(),
                    values.len()
                ),
                "as many values as wavelengths",
            ));
        }
        if wavelengths_nm.len() < 2 {
            return Err(GlareError::invalid(
                "spectrum length",
                wavelengths_nm.len(),
                "at least 2 samples",
            ));
        }
        for (i, (&l, &v)) in wavelengths_nm.iter().zip(&values).enumerate() {
            if !(l.is_finite() && l > 0.0) {
                return Err(GlareError::invalid(
                    format!("wavelength_nm[{i}]"),
                    l,
                    "a finite wavelength > 0 nm",
                ));
            }
            if !v.is_finite() || v < 0.0 {
                return Err(GlareError::invalid(
                    format!("spectral value[{i}] (at {l} nm)"),
                    v,
                    "a finite value >= 0 (spectra cannot be negative)",
                ));
            }
            if i > 0 && l <= wavelengths_nm[i - 1] {
                return Err(GlareError::invalid(
                    format!("wavelength_nm[{i}]"),
                    l,
                    format!(
                        "strictly greater than wavelength_nm[{}] = {}",
                        i - 1,
                        wavelengths_nm[i - 1]
                    ),
                ));
            }
        }
        Ok(SpectralCurve {
            wavelengths_nm,
            values,
        })
    }

    /// Parses CSV text `wavelength_nm,value` (separators `,` `;` tab or spaces; `#` starts a
    /// comment; one header line before the first data line is allowed). `source` names the text
    /// in errors, which carry 1-based line numbers.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self> {
        csv::parse(text, source)
    }

    /// Reads a CSV file (see [`SpectralCurve::from_csv_str`]). The module's only file reader.
    pub fn from_csv_file(path: &std::path::Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| GlareError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        csv::parse(&text, &path.display().to_string())
    }

    /// A Gaussian peak of height 1 at `peak_nm` with full width at half maximum `fwhm_nm`,
    /// sampled every FWHM/100 over peak ± 4 FWHM (beyond that it is < 6e-20 and taken as zero).
    pub fn gaussian(peak_nm: f64, fwhm_nm: f64) -> Result<Self> {
        parametric::gaussian(peak_nm, fwhm_nm)
    }

    /// Ohno's single-LED model (Y. Ohno, Opt. Eng. 44, 111302 (2005), eq. 1):
    /// `S = [g + 2 g⁵]/3` with `g` a Gaussian, its width set so that the FWHM of S is `fwhm_nm`.
    /// Flatter top and wider foot than a Gaussian, closer to measured LED spectra.
    /// Sampled every FWHM/100 over peak ± 6 FWHM (the tail beyond is < 1e-13).
    pub fn led_ohno(peak_nm: f64, fwhm_nm: f64) -> Result<Self> {
        parametric::led_ohno(peak_nm, fwhm_nm)
    }

    /// The wavelength grid, nm.
    pub fn wavelengths_nm(&self) -> &[f64] {
        &self.wavelengths_nm
    }

    /// The values on the grid.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// First and last grid wavelength (the support), nm.
    pub fn range_nm(&self) -> (f64, f64) {
        (
            self.wavelengths_nm[0],
            self.wavelengths_nm[self.wavelengths_nm.len() - 1],
        )
    }

    /// Value at `wavelength_nm` by linear interpolation; 0 outside the grid.
    pub fn value_at(&self, wavelength_nm: f64) -> f64 {
        let l = &self.wavelengths_nm;
        let n = l.len();
        if !(wavelength_nm >= l[0] && wavelength_nm <= l[n - 1]) {
            return 0.0;
        }
        // index of the segment [l[i], l[i+1]] containing the wavelength
        let i = match l.partition_point(|&v| v <= wavelength_nm) {
            0 => 0,
            k if k >= n => n - 2,
            k => k - 1,
        };
        let t = (wavelength_nm - l[i]) / (l[i + 1] - l[i]);
        self.values[i] + t * (self.values[i + 1] - self.values[i])
    }

    /// Exact integral of the piecewise-linear curve (trapezoids), value × nm.
    pub fn integral(&self) -> f64 {
        self.wavelengths_nm
            .windows(2)
            .zip(self.values.windows(2))
            .map(|(l, v)| 0.5 * (l[1] - l[0]) * (v[0] + v[1]))
            .sum()
    }

    /// The same curve resampled by linear interpolation on `grid_nm` (strictly increasing; zero
    /// where the grid lies outside this curve's support).
    pub fn resample(&self, grid_nm: &[f64]) -> Result<Self> {
        let values = grid_nm.iter().map(|&l| self.value_at(l)).collect();
        SpectralCurve::new(grid_nm.to_vec(), values)
    }

    /// The curve scaled by a factor ≥ 0.
    pub fn scaled(&self, factor: f64) -> Result<Self> {
        if !(factor.is_finite() && factor >= 0.0) {
            return Err(GlareError::invalid(
                "scale factor",
                factor,
                "a finite number >= 0",
            ));
        }
        Ok(SpectralCurve {
            wavelengths_nm: self.wavelengths_nm.clone(),
            values: self.values.iter().map(|v| v * factor).collect(),
        })
    }

    /// Wavelength of the largest value and the full width at half maximum of the curve around
    /// it (half-maximum crossings by linear interpolation), nm.
    pub fn peak_and_fwhm(&self) -> (f64, f64) {
        let (lo, hi) = self.half_maximum_band();
        (self.wavelengths_nm[self.peak_index()], hi - lo)
    }

    fn peak_index(&self) -> usize {
        self.values.iter().enumerate().fold(
            0,
            |best, (i, v)| if *v > self.values[best] { i } else { best },
        )
    }

    /// The half-maximum crossings (λ_lo, λ_hi) around the peak, by linear interpolation, nm;
    /// the grid ends where the curve does not fall below half its maximum.
    pub fn half_maximum_band(&self) -> (f64, f64) {
        let imax = self.peak_index();
        let half = 0.5 * self.values[imax];
        let l = &self.wavelengths_nm;
        let v = &self.values;
        let mut left = l[0];
        for i in (0..imax).rev() {
            if v[i] < half {
                left = l[i] + (half - v[i]) / (v[i + 1] - v[i]) * (l[i + 1] - l[i]);
                break;
            }
        }
        let mut right = l[l.len() - 1];
        for i in imax + 1..l.len() {
            if v[i] < half {
                right = l[i - 1] + (v[i - 1] - half) / (v[i - 1] - v[i]) * (l[i] - l[i - 1]);
                break;
            }
        }
        (left, right)
    }

    /// The central band holding `fraction` of the curve's integral, (λ_lo, λ_hi) nm: each tail
    /// outside holds (1 − fraction)/2 (exact for the piecewise-linear curve).
    pub fn power_band(&self, fraction: f64) -> Result<(f64, f64)> {
        if !(fraction.is_finite() && fraction > 0.0 && fraction < 1.0) {
            return Err(GlareError::invalid(
                "power fraction",
                fraction,
                "a number in (0, 1), e.g. 0.95",
            ));
        }
        let weight = SpectralWeight::product(&[self])?;
        let (band, _) = weight.trimmed(1.0 - fraction)?;
        Ok(band.range_nm())
    }

    /// The pointwise product sampled on the union of both grids, restricted to the overlap of
    /// the supports. Between grid points the true product is quadratic, so this piecewise-linear
    /// curve is an approximation; integrate products with [`integrate_product`] (exact).
    pub fn product(&self, other: &SpectralCurve) -> Result<Self> {
        let grid = union_grid(&[self, other]);
        if grid.len() < 2 {
            return Err(GlareError::invalid(
                "spectrum product",
                format!("{:?} nm and {:?} nm", self.range_nm(), other.range_nm()),
                "curves whose wavelength ranges overlap",
            ));
        }
        let values = grid
            .iter()
            .map(|&l| self.value_at(l) * other.value_at(l))
            .collect();
        SpectralCurve::new(grid, values)
    }
}

/// Sorted union of the grids of `curves` restricted to the intersection of their supports.
fn union_grid(curves: &[&SpectralCurve]) -> Vec<f64> {
    let lo = curves
        .iter()
        .map(|c| c.range_nm().0)
        .fold(f64::NEG_INFINITY, f64::max);
    let hi = curves
        .iter()
        .map(|c| c.range_nm().1)
        .fold(f64::INFINITY, f64::min);
    if lo >= hi || lo.is_nan() || hi.is_nan() {
        return Vec::new();
    }
    let mut grid: Vec<f64> = curves
        .iter()
        .flat_map(|c| c.wavelengths_nm.iter().copied())
        .filter(|&l| l > lo && l < hi)
        .collect();
    grid.push(lo);
    grid.push(hi);
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    grid
}

/// Exact integral of the product of piecewise-linear curves, e.g. the transfer coefficient
/// `t_ki = ∫ L_i(λ) S_k(λ) dλ` (paper Eq. 11). Zero when the supports do not overlap.
pub fn integrate_product(curves: &[&SpectralCurve]) -> Result<f64> {
    Ok(SpectralWeight::product(curves)?.integral())
}

/// A non-negative weight `w(λ) = Π_k c_k(λ)`, the product of piecewise-linear curves (LED SPD ×
/// camera sensitivity × lens transmittance …), for spectral sums `∫ w(λ) f(λ) dλ`.
#[derive(Debug, Clone)]
pub struct SpectralWeight {
    factors: Vec<SpectralCurve>,
    /// Union breakpoints on the part of the overlap where the weight is not identically zero.
    breakpoints: Vec<f64>,
}

/// A spectral rule and what it gave for a vector-valued integrand.
#[derive(Debug, Clone)]
pub struct SpectralSum {
    /// Wavelength samples, nm (uniform over the weight's support).
    pub nodes_nm: Vec<f64>,
    /// Weights: `Σ_j weights[j] f(nodes[j]) ≈ ∫ w f dλ` (units of w × nm).
    pub weights: Vec<f64>,
    /// `∫ w f dλ` for each component of f.
    pub values: Vec<f64>,
    /// Estimated absolute error of `values` (max over components): the difference between this
    /// rule and the one on half the nodes.
    pub error_estimate: f64,
    /// `∫ w dλ` (exact).
    pub weight_integral: f64,
    /// Whether the tolerance was met within the node budget.
    pub converged: bool,
}

impl SpectralWeight {
    /// The product of `curves` (at least one); errors if their supports do not overlap or the
    /// product is identically zero.
    pub fn product(curves: &[&SpectralCurve]) -> Result<Self> {
        if curves.is_empty() {
            return Err(GlareError::invalid(
                "spectral weight",
                "no curves",
                "at least one curve",
            ));
        }
        let mut grid = union_grid(curves);
        if grid.len() < 2 {
            return Err(GlareError::invalid(
                "spectral weight",
                "curves without common wavelength range",
                "curves whose wavelength ranges overlap",
            ));
        }
        let w = |l: f64| curves.iter().map(|c| c.value_at(l)).product::<f64>();
        // Trim leading/trailing segments where the weight vanishes at both ends: since every
        // factor is linear there and ≥ 0, a factor that is 0 at both ends is 0 on the segment.
        let zero_segment = |a: f64, b: f64| {
            curves
                .iter()
                .any(|c| c.value_at(a) == 0.0 && c.value_at(b) == 0.0)
        };
        while grid.len() > 2 && zero_segment(grid[0], grid[1]) {
            grid.remove(0);
        }
        while grid.len() > 2 && zero_segment(grid[grid.len() - 2], grid[grid.len() - 1]) {
            grid.pop();
        }
        let weight = SpectralWeight {
            factors: curves.iter().map(|c| (*c).clone()).collect(),
            breakpoints: grid,
        };
        if weight.integral() <= 0.0 && grid_is_zero(&weight, &w) {
            return Err(GlareError::invalid(
                "spectral weight",
                "identically zero",
                "curves whose product is positive somewhere",
            ));
        }
        Ok(weight)
    }

    /// The weight at a wavelength.
    pub fn value_at(&self, wavelength_nm: f64) -> f64 {
        self.factors
            .iter()
            .map(|c| c.value_at(wavelength_nm))
            .product()
    }

    /// Support of the weight (trimmed of leading/trailing zero segments), nm.
    pub fn range_nm(&self) -> (f64, f64) {
        (
            self.breakpoints[0],
            self.breakpoints[self.breakpoints.len() - 1],
        )
    }

    /// The weight restricted to its central part: the tails holding at most `mass_fraction`
    /// (each side half of it) of `∫ w dλ` are cut off. Returns the restricted weight and the
    /// exact fraction of the integral it drops. Spectral sums then sample only where the weight
    /// matters (a ±6 FWHM LED table has most of its range in tails below 1e-6).
    pub fn trimmed(&self, mass_fraction: f64) -> Result<(SpectralWeight, f64)> {
        if !(mass_fraction.is_finite() && (0.0..1.0).contains(&mass_fraction)) {
            return Err(GlareError::invalid(
                "trimmed mass fraction",
                mass_fraction,
                "a number in [0, 1)",
            ));
        }
        let total = self.integral();
        if mass_fraction == 0.0 || total <= 0.0 {
            return Ok((self.clone(), 0.0));
        }
        // cumulative integral at the breakpoints (exact per segment)
        let mut cumulative = vec![0.0; self.breakpoints.len()];
        for k in 1..self.breakpoints.len() {
            let mut seg = 0.0;
            self.for_each_exact_point(&self.breakpoints[k - 1..=k], 0, |l, wt| {
                seg += wt * self.value_at(l)
            });
            cumulative[k] = cumulative[k - 1] + seg;
        }
        // the cut inside a segment is placed by linear interpolation of the cumulative
        // integral; the dropped mass is then recomputed exactly
        let locate = |target: f64| -> f64 {
            let k = cumulative
                .partition_point(|&c| c < target)
                .clamp(1, cumulative.len() - 1);
            let (c0, c1) = (cumulative[k - 1], cumulative[k]);
            let (l0, l1) = (self.breakpoints[k - 1], self.breakpoints[k]);
            if c1 > c0 {
                l0 + (target - c0) / (c1 - c0) * (l1 - l0)
            } else {
                l0
            }
        };
        let lo = locate(0.5 * mass_fraction * total);
        let hi = locate((1.0 - 0.5 * mass_fraction) * total);
        if hi <= lo {
            return Ok((self.clone(), 0.0));
        }
        let mut breakpoints: Vec<f64> = self
            .breakpoints
            .iter()
            .copied()
            .filter(|&l| l > lo && l < hi)
            .collect();
        breakpoints.insert(0, lo);
        breakpoints.push(hi);
        let trimmed = SpectralWeight {
            factors: self.factors.clone(),
            breakpoints,
        };
        let dropped = ((total - trimmed.integral()) / total).max(0.0);
        Ok((trimmed, dropped))
    }

    /// Exact `∫ w dλ`.
    pub fn integral(&self) -> f64 {
        let mut sum = 0.0;
        self.for_each_exact_point(&self.breakpoints, 0, |l, wt| sum += wt * self.value_at(l));
        sum
    }

    /// The rule on `intervals` (even, ≥ 2) uniform intervals over the support: nodes and weights
    /// of product integration with piecewise-quadratic interpolation of f, the weight integrated
    /// exactly.
    pub fn rule(&self, intervals: usize) -> Result<(Vec<f64>, Vec<f64>)> {
        if intervals < 2 || !intervals.is_multiple_of(2) {
            return Err(GlareError::invalid(
                "spectral intervals",
                intervals,
                "an even number >= 2",
            ));
        }
        let (lo, hi) = self.range_nm();
        let h = (hi - lo) / intervals as f64;
        let nodes: Vec<f64> = (0..=intervals).map(|j| lo + h * j as f64).collect();
        let mut weights = vec![0.0; nodes.len()];
        // Breakpoints of the weight merged with the panel edges: w·(quadratic) is a polynomial of
        // degree (#factors + 2) between consecutive merged points.
        let mut cuts = self.breakpoints.clone();
        cuts.extend(nodes.iter().step_by(2).copied());
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        self.for_each_exact_point(&cuts, 2, |l, wt| {
            let panel = (((l - lo) / (2.0 * h)).floor() as usize).min(intervals / 2 - 1);
            let j0 = 2 * panel;
            let t = (l - nodes[j0]) / h - 1.0; // in [−1, 1] across the panel
            let wl = wt * self.value_at(l);
            // quadratic Lagrange basis on nodes t = −1, 0, 1
            weights[j0] += wl * 0.5 * t * (t - 1.0);
            weights[j0 + 1] += wl * (1.0 - t * t);
            weights[j0 + 2] += wl * 0.5 * t * (t + 1.0);
        });
        Ok((nodes, weights))
    }

    /// `∫ w(λ) f(λ) dλ` for a vector-valued `f` (every call must return the same length), with
    /// the number of wavelength samples chosen from `tolerance`: the grid is doubled (nested, so
    /// no sample is computed twice) from 3 nodes until successive rules (at least 5 against 9
    /// nodes) agree to
    /// `tolerance × max_k |value_k|`, or `max_nodes` is reached (`converged = false`).
    pub fn integrate_adaptive<F>(
        &self,
        tolerance: f64,
        max_nodes: usize,
        f: F,
    ) -> Result<SpectralSum>
    where
        F: FnMut(f64) -> Result<Vec<f64>>,
    {
        self.integrate_adaptive_with_floor(tolerance, 0.0, max_nodes, f)
    }

    /// As [`SpectralWeight::integrate_adaptive`], but also accepting a change of at most
    /// `absolute_floor` (in the units of `∫ w f dλ`): for dim parts of a sum whose tolerance is
    /// relative to the whole.
    pub fn integrate_adaptive_with_floor<F>(
        &self,
        tolerance: f64,
        absolute_floor: f64,
        max_nodes: usize,
        mut f: F,
    ) -> Result<SpectralSum>
    where
        F: FnMut(f64) -> Result<Vec<f64>>,
    {
        if !(absolute_floor.is_finite() && absolute_floor >= 0.0) {
            return Err(GlareError::invalid(
                "spectral absolute floor",
                absolute_floor,
                "a finite number >= 0",
            ));
        }
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(GlareError::invalid(
                "spectral tolerance",
                tolerance,
                "a finite number > 0",
            ));
        }
        if max_nodes < 9 {
            return Err(GlareError::invalid(
                "spectral max_nodes",
                max_nodes,
                "at least 9",
            ));
        }
        let weight_integral = self.integral();
        // Nested uniform grids: level with n intervals has node j at index j·(N/n) of the
        // finest grid, so samples are cached by their index on a 2^k refinement of the support.
        let mut samples: Vec<Option<Vec<f64>>> = vec![None; 3];
        let mut intervals = 2usize;
        let mut previous: Option<Vec<f64>> = None;
        loop {
            let (nodes, weights) = self.rule(intervals)?;
            // re-index cached samples onto this grid (old node j is new node 2j)
            if samples.len() != nodes.len() {
                let mut grown = vec![None; nodes.len()];
                for (j, s) in samples.into_iter().enumerate() {
                    grown[2 * j] = s;
                }
                samples = grown;
            }
            let mut acc: Vec<f64> = Vec::new();
            for (j, (&l, &wt)) in nodes.iter().zip(&weights).enumerate() {
                if samples[j].is_none() {
                    let v = f(l)?;
                    if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
                        return Err(GlareError::invalid(
                            format!("spectral integrand at {l} nm"),
                            bad,
                            "finite values",
                        ));
                    }
                    samples[j] = Some(v);
                }
                let v = samples[j].as_deref().unwrap_or(&[]);
                if acc.is_empty() {
                    acc = vec![0.0; v.len()];
                }
                if v.len() != acc.len() {
                    return Err(GlareError::invalid(
                        "spectral integrand length",
                        v.len(),
                        format!("{} (as at the first wavelength)", acc.len()),
                    ));
                }
                for (a, x) in acc.iter_mut().zip(v) {
                    *a += wt * x;
                }
            }
            if let Some(prev) = previous.as_ref() {
                let diff = acc
                    .iter()
                    .zip(prev)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                let scale = acc.iter().map(|a| a.abs()).fold(0.0, f64::max);
                // at least 9 nodes (5 against 9): agreement of the two coarsest rules can be
                // a coincidence
                let converged = intervals >= 8 && diff <= (tolerance * scale).max(absolute_floor);
                if converged || 2 * intervals + 1 > max_nodes {
                    return Ok(SpectralSum {
                        nodes_nm: nodes,
                        weights,
                        values: acc,
                        error_estimate: diff,
                        weight_integral,
                        converged,
                    });
                }
            }
            previous = Some(acc);
            intervals *= 2;
        }
    }

    /// Calls `visit(λ, quadrature weight)` at Gauss–Legendre points between consecutive `cuts`,
    /// with enough points to integrate `w(λ) × (polynomial of degree extra)` exactly.
    fn for_each_exact_point(
        &self,
        cuts: &[f64],
        extra_degree: usize,
        mut visit: impl FnMut(f64, f64),
    ) {
        let (lo, hi) = self.range_nm();
        let degree = self.factors.len() + extra_degree;
        let (t, wt) = gauss_legendre(degree / 2 + 1);
        for seg in cuts.windows(2) {
            let (a, b) = (seg[0].max(lo), seg[1].min(hi));
            if b <= a {
                continue;
            }
            let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
            for (ti, wi) in t.iter().zip(&wt) {
                visit(mid + half * ti, half * wi);
            }
        }
    }
}

fn grid_is_zero(weight: &SpectralWeight, w: &impl Fn(f64) -> f64) -> bool {
    weight.breakpoints.iter().all(|&l| w(l) == 0.0)
}
