//! The lens's diffraction in the image of the focus plane: the incoherent line-spread function
//! of a circular pupil (glare spots across their trace), the same convolved with the geometric
//! out-of-plane spread of a spot (a semicircle law), and the coherent image of a straight
//! opaque edge (the shadowgraph contour).
//!
//! Lengths here are in the object (focus) plane, mm; NA = sin(half-aperture angle).

use crate::spectrum::gauss_legendre;
use std::f64::consts::PI;

/// Sine integral Si(x) = ∫₀ˣ sin t / t dt: its power series for |x| ≤ 20 (cancellation leaves
/// < 1e-8), the asymptotic expansion in the auxiliary functions f, g beyond (Abramowitz & Stegun
/// 5.2.8, 5.2.34, 5.2.35; truncation < 1e-8).
pub fn sine_integral(x: f64) -> f64 {
    let ax = x.abs();
    let value = if ax <= 20.0 {
        let x2 = ax * ax;
        let mut term = ax; // x^{2n+1}/(2n+1)!
        let mut sum = ax;
        let mut n = 0.0;
        loop {
            n += 1.0;
            term *= -x2 / ((2.0 * n) * (2.0 * n + 1.0));
            let add = term / (2.0 * n + 1.0);
            sum += add;
            if add.abs() < 1e-17 * sum.abs().max(1e-300) {
                break;
            }
        }
        sum
    } else {
        let inv2 = 1.0 / (ax * ax);
        let f = (1.0 - inv2 * (2.0 - inv2 * (24.0 - inv2 * (720.0 - inv2 * 40320.0)))) / ax;
        let g = (1.0 - inv2 * (6.0 - inv2 * (120.0 - inv2 * (5040.0 - inv2 * 362880.0)))) * inv2;
        0.5 * PI - f * ax.cos() - g * ax.sin()
    };
    value.copysign(x)
}

/// Intensity across the coherent image of a straight opaque edge, relative to the clear side, at
/// signed distance `d` (mm, > 0 on the clear side) for a pupil of numerical aperture `na` at
/// wavelength `lambda_mm`: the amplitude step convolved with the pupil's amplitude line-spread
/// function sin(kx)/(πx), k = 2π NA/λ, gives ½ + Si(k d)/π (Goodman, Introduction to Fourier
/// Optics, §6.4); intensity is its square (0.25 at the geometric edge, ringing on the clear side).
pub fn coherent_edge(d: f64, na: f64, lambda_mm: f64) -> f64 {
    let k = 2.0 * PI * na / lambda_mm;
    let a = 0.5 + sine_integral(k * d) / PI;
    a * a
}

/// Incoherent line-spread function of an aberration-free circular pupil: the 1D Fourier
/// transform of its MTF, `LSF(t) = 2∫₀^{ν_c} MTF(ν/ν_c) cos(2πνt) dν`, MTF(s) = (2/π)(acos s −
/// s√(1−s²)), ν_c = 2 NA/λ (Goodman §6.3). Tabulated on |t| ≤ 10/ν_c and renormalised to unit
/// area there: the MTF's kink at ν = 0 (slope −4/π per ν_c) makes LSF ≈ 2/(π³ν_c t²) far out, so
/// the tail beyond holds 4/(10π³) = 1.29 %, which the renormalisation keeps in the core.
#[derive(Debug, Clone)]
pub struct LineSpread {
    step: f64,
    values: Vec<f64>,
    /// ν_c, 1/mm.
    pub cutoff_per_mm: f64,
}

impl LineSpread {
    pub fn new(na: f64, lambda_mm: f64) -> Self {
        let nu_c = 2.0 * na / lambda_mm;
        let reach = 10.0 / nu_c;
        let n = 400;
        let step = reach / n as f64;
        // ν = ν_c (1 − u²)-free form: substitute s = sin²-like spacing by Gauss–Legendre on [0,1]
        let (nodes, weights) = gauss_legendre(96);
        let mtf = |s: f64| (2.0 / PI) * (s.acos() - s * (1.0 - s * s).max(0.0).sqrt());
        let mut values: Vec<f64> = (0..=n)
            .map(|i| {
                let t = i as f64 * step;
                // split [0,1] into 8 panels: cos(2π ν_c s t) has ≤ 10 periods
                let mut sum = 0.0;
                for panel in 0..8 {
                    let (lo, hi) = (panel as f64 / 8.0, (panel + 1) as f64 / 8.0);
                    for (x, w) in nodes.iter().zip(&weights) {
                        let s = lo + (hi - lo) * 0.5 * (x + 1.0);
                        sum += 0.5 * (hi - lo) * w * mtf(s) * (2.0 * PI * nu_c * s * t).cos();
                    }
                }
                2.0 * nu_c * sum
            })
            .collect();
        // unit area over [−reach, reach] (trapezoid, symmetric)
        let area = step * (2.0 * values.iter().sum::<f64>() - values[0] - values[n]);
        for v in &mut values {
            *v /= area;
        }
        LineSpread {
            step,
            values,
            cutoff_per_mm: nu_c,
        }
    }

    /// Half-width of the tabulated support, mm.
    pub fn reach(&self) -> f64 {
        self.step * (self.values.len() - 1) as f64
    }

    /// LSF(t), 1/mm; 0 beyond the table.
    pub fn at(&self, t: f64) -> f64 {
        let x = t.abs() / self.step;
        let i = x.floor() as usize;
        if i + 1 >= self.values.len() {
            return 0.0;
        }
        let f = x - i as f64;
        self.values[i] * (1.0 - f) + self.values[i + 1] * f
    }
}

/// The across-trace profile of a glare spot: a semicircle law of half-width h (the pupil's
/// out-of-plane coordinate mapped onto the image, see `lateral.rs`) convolved with the
/// [`LineSpread`], tabulated in (h, t) and interpolated bilinearly. Unit area for every h.
#[derive(Debug, Clone)]
pub struct CrossProfile {
    lsf: LineSpread,
    h_step: f64,
    t_step: f64,
    t_count: usize,
    /// rows of h, each `t_count` values of |t|
    table: Vec<f64>,
    h_count: usize,
}

impl CrossProfile {
    /// A table for half-widths 0…`h_max` mm.
    pub fn new(lsf: LineSpread, h_max: f64) -> Self {
        let h_count = 48usize;
        let h_step = (h_max.max(1e-9)) / (h_count - 1) as f64;
        let reach = h_max + lsf.reach();
        let t_step = lsf.step;
        let t_count = (reach / t_step).ceil() as usize + 2;
        let nodes = 32usize;
        let mut table = vec![0.0; h_count * t_count];
        for ih in 0..h_count {
            let h = ih as f64 * h_step;
            for it in 0..t_count {
                let t = it as f64 * t_step;
                table[ih * t_count + it] = if h <= 0.25 * lsf.step {
                    lsf.at(t)
                } else {
                    // Gauss–Chebyshev (2nd kind): ∫ (2/πh²)√(h²−τ²) f(τ) dτ
                    let mut sum = 0.0;
                    let mut wsum = 0.0;
                    for j in 1..=nodes {
                        let phi = j as f64 * PI / (nodes + 1) as f64;
                        let w = phi.sin().powi(2);
                        sum += w * lsf.at(t - h * phi.cos());
                        wsum += w;
                    }
                    sum / wsum
                };
            }
        }
        CrossProfile {
            lsf,
            h_step,
            t_step,
            t_count,
            table,
            h_count,
        }
    }

    /// Largest |t| with a non-zero value for half-width h, mm.
    pub fn reach(&self, h: f64) -> f64 {
        h + self.lsf.reach()
    }

    /// The profile at offset t (mm) for half-width h (mm), 1/mm.
    pub fn at(&self, t: f64, h: f64) -> f64 {
        let y = (h.abs() / self.h_step).min((self.h_count - 1) as f64);
        let iy = (y.floor() as usize).min(self.h_count - 2);
        let fy = y - iy as f64;
        let x = t.abs() / self.t_step;
        let ix = x.floor() as usize;
        if ix + 1 >= self.t_count {
            return 0.0;
        }
        let fx = x - ix as f64;
        let row = |r: usize| {
            let base = r * self.t_count;
            self.table[base + ix] * (1.0 - fx) + self.table[base + ix + 1] * fx
        };
        row(iy) * (1.0 - fy) + row(iy + 1) * fy
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_integral_values() {
        // A&S Table 5.1 and Si(∞) = π/2
        for &(x, si) in &[
            (0.5, 0.493_107_418_043_067),
            (1.0, 0.946_083_070_367_183),
            (5.0, 1.549_931_244_944_674),
            (10.0, 1.658_347_594_218_874),
            (20.0, 1.548_241_701_043_439_8),
            (25.0, 1.531_482_550_999_96), // mpmath.si
        ] {
            assert!(
                (sine_integral(x) - si).abs() < 2e-8,
                "Si({x}) = {}",
                sine_integral(x)
            );
            assert!((sine_integral(-x) + si).abs() < 2e-8);
        }
        assert!((sine_integral(1e6) - 0.5 * PI).abs() < 2e-6);
        assert_eq!(sine_integral(0.0), 0.0);
    }

    #[test]
    fn edge_is_a_quarter_at_the_geometric_edge_and_one_far_out() {
        let (na, lambda) = (0.0628, 455e-6);
        assert!((coherent_edge(0.0, na, lambda) - 0.25).abs() < 1e-12);
        // the ringing decays as 1/(π k d): 2·|cos(kd)|/(π kd) < 4e-4 at d = 2 mm
        assert!((coherent_edge(2.0, na, lambda) - 1.0).abs() < 4e-4);
        assert!(coherent_edge(-0.2, na, lambda) < 1e-5);
        // the first overshoot of the coherent step at k d = π: (½ + Si(π)/π)² = 1.186988 (mpmath)
        let d = lambda / (2.0 * na);
        assert!((coherent_edge(d, na, lambda) - 1.186_988).abs() < 1e-5);
    }

    #[test]
    fn line_spread_has_unit_area_and_the_right_width() {
        let lsf = LineSpread::new(0.0628, 632e-6);
        let n = 4000;
        let r = lsf.reach();
        let area: f64 = (0..n)
            .map(|i| lsf.at(-r + (i as f64 + 0.5) * 2.0 * r / n as f64) * 2.0 * r / n as f64)
            .sum();
        assert!((area - 1.0).abs() < 2e-3, "{area}");
        // LSF(0) = 2ν_c ∫₀¹ MTF(s) ds = 2ν_c · 4/(3π), raised by the renormalisation that keeps
        // the 1/t² tail beyond 10/ν_c (a fraction 4/(10π³)) in the table
        let nu_c = lsf.cutoff_per_mm;
        let direct = 2.0 * nu_c * 4.0 / (3.0 * PI);
        let kept = 1.0 - 4.0 / (10.0 * PI.powi(3));
        assert!(
            (lsf.at(0.0) * kept / direct - 1.0).abs() < 1e-3,
            "{} {direct}",
            lsf.at(0.0)
        );
        let cp = CrossProfile::new(lsf.clone(), 0.05);
        for h in [0.0, 0.003, 0.02, 0.049] {
            let reach = cp.reach(h);
            let area: f64 = (0..n)
                .map(|i| {
                    let t = -reach + (i as f64 + 0.5) * 2.0 * reach / n as f64;
                    cp.at(t, h) * 2.0 * reach / n as f64
                })
                .sum();
            assert!((area - 1.0).abs() < 5e-3, "h {h}: {area}");
        }
        // wide semicircle: the profile at its centre tends to 2/(πh)
        let h = 0.049;
        assert!((cp.at(0.0, h) * PI * h / 2.0 - 1.0).abs() < 0.02);
    }
}
