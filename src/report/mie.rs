//! The answer of `glare mie` for one sphere: a typed result ([`MieReport`], the JSON), its
//! table, the CSV of amplitudes and Mueller elements per angle, and the |S|² plot.

use crate::error::Result;
use crate::mie::{self, Efficiencies, MieSolution, TermRule};
use crate::plot::{self, Figure, Series};
use crate::scene::input::Sphere;
use num_complex::Complex64;
use serde::Serialize;
use std::fmt::Write as _;

/// Lorenz–Mie efficiencies and amplitudes S1, S2 of one sphere, with the model that made them.
#[derive(Debug, Clone, Serialize)]
pub struct MieReport {
    pub x: f64,
    /// m = [n, k].
    pub m: [f64; 2],
    pub terms: usize,
    pub wiscombe_terms: usize,
    /// Q_ext, Q_sca, Q_abs, Q_back, Q_pr and g.
    #[serde(flatten)]
    pub efficiencies: Efficiencies,
    pub angles_deg: Vec<f64>,
    /// S1 per angle as [re, im] (Bohren & Huffman (4.74)).
    pub s1: Vec<[f64; 2]>,
    pub s2: Vec<[f64; 2]>,
    /// max over angles |S − S_exact| / max |S|.
    pub error_estimate: f64,
    pub model: MieModel,
    pub elapsed_s: f64,
}

/// Which theory, sphere and term rule produced a [`MieReport`], and its error bounds.
#[derive(Debug, Clone, Serialize)]
pub struct MieModel {
    pub sphere: String,
    pub theory: String,
    pub terms_rule: String,
    pub tail_bound: f64,
    pub rounding_bound: f64,
    pub error_estimate_meaning: String,
}

fn pair(z: Complex64) -> [f64; 2] {
    [z.re, z.im]
}

fn complex(p: [f64; 2]) -> Complex64 {
    Complex64::new(p[0], p[1])
}

/// How `rule` chooses the number of terms, in words.
pub fn rule_text(rule: TermRule) -> String {
    match rule {
        TermRule::Tolerance(t) => format!("tail < {t:e} of rms |S| (at least Wiscombe's N)"),
        TermRule::Wiscombe => "Wiscombe N = x + 4.05 x^(1/3) + 2".into(),
        TermRule::Fixed(n) => format!("fixed {n} terms"),
    }
}

impl MieReport {
    /// The report of `sol`, solved for `sphere` with `rule`, in `elapsed_s` seconds.
    pub fn new(sol: &MieSolution, sphere: &Sphere, rule: TermRule, elapsed_s: f64) -> Self {
        let (e, c, amp) = (&sol.efficiencies, &sol.coefficients, &sol.amplitudes);
        MieReport {
            x: sphere.x,
            m: pair(sphere.m),
            terms: c.terms(),
            wiscombe_terms: c.wiscombe_terms(),
            efficiencies: *e,
            angles_deg: amp.angles_deg.clone(),
            s1: amp.s1.iter().copied().map(pair).collect(),
            s2: amp.s2.iter().copied().map(pair).collect(),
            error_estimate: sol.error_estimate,
            model: MieModel {
                sphere: sphere.model.clone(),
                theory: "Lorenz–Mie, Bohren & Huffman (1983) conventions: m = n + ik, exp(-iωt), \
                         S1/S2 per BH (4.74)"
                    .into(),
                terms_rule: rule_text(rule),
                tail_bound: c.tail_bound(),
                rounding_bound: c.rounding_bound(),
                error_estimate_meaning: "max over angles |S - S_exact| / max |S|, from tail and \
                                         rounding bounds"
                    .into(),
            },
            elapsed_s,
        }
    }

    /// The table: efficiencies, then S1, S2 and |S|² at about 20 of the angles (the last always).
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "Lorenz–Mie sphere: {}", self.model.sphere);
        let _ = writeln!(out, "  x = {}   m = {}{:+}i", self.x, self.m[0], self.m[1]);
        let _ = writeln!(
            out,
            "  terms = {}   (rule: {}; Wiscombe's N = {})",
            self.terms, self.model.terms_rule, self.wiscombe_terms
        );
        let e = &self.efficiencies;
        let _ = writeln!(
            out,
            "  Q_ext  = {:<20.12e}  Q_sca = {:<20.12e}  Q_abs = {:.12e}",
            e.qext, e.qsca, e.qabs
        );
        let _ = writeln!(
            out,
            "  Q_back = {:<20.12e}  Q_pr  = {:<20.12e}  g     = {:.12e}",
            e.qback, e.qpr, e.g
        );
        let _ = writeln!(
            out,
            "  error estimate (max|ΔS|/max|S|) = {:.1e}",
            self.error_estimate
        );
        let count = self.angles_deg.len();
        let step = count.div_ceil(20).max(1);
        if step > 1 {
            let _ = writeln!(
                out,
                "  {count} angles; every {step}th shown (use --json or --csv for all)"
            );
        }
        let _ = writeln!(
            out,
            "  {:>10}  {:>24}  {:>24}  {:>12}  {:>12}",
            "θ [deg]", "S1", "S2", "|S1|²", "|S2|²"
        );
        let last = (count > 0 && !(count - 1).is_multiple_of(step)).then(|| count - 1);
        for i in (0..count).step_by(step).chain(last) {
            let (s1, s2) = (complex(self.s1[i]), complex(self.s2[i]));
            let _ = writeln!(
                out,
                "  {:>10.4}  {:>11.4e}{:>+12.4e}i  {:>11.4e}{:>+12.4e}i  {:>12.5e}  {:>12.5e}",
                self.angles_deg[i],
                s1.re,
                s1.im,
                s2.re,
                s2.im,
                s1.norm_sqr(),
                s2.norm_sqr()
            );
        }
        let _ = writeln!(out, "  ({:.3} s)", self.elapsed_s);
        out
    }
}

/// One CSV row per angle: θ, S1, S2, the Mueller elements S11, S12, S33, S34 and the phase
/// function (0 when nothing scatters).
pub fn csv(sol: &MieSolution) -> Result<String> {
    let mut out =
        String::from("theta_deg,s1_re,s1_im,s2_re,s2_im,s11,s12,s33,s34,phase_function\n");
    let amp = &sol.amplitudes;
    let (x, qsca) = (sol.coefficients.x(), sol.efficiencies.qsca);
    for (i, &theta) in amp.angles_deg.iter().enumerate() {
        let (s1, s2) = (amp.s1[i], amp.s2[i]);
        let mu = mie::mueller(s1, s2);
        let p = if qsca > 0.0 {
            mie::phase_function(s1, s2, x, qsca)?
        } else {
            0.0
        };
        let row = [
            theta, s1.re, s1.im, s2.re, s2.im, mu.s11, mu.s12, mu.s33, mu.s34, p,
        ];
        let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    Ok(out)
}

/// log |S1|², |S2|² against θ (points where |S|² = 0 left out).
pub fn figure(sol: &MieSolution) -> Figure {
    let amp = &sol.amplitudes;
    let c = &sol.coefficients;
    let mut fig = Figure::new(
        format!(
            "Lorenz–Mie, x = {}, m = {}{:+}i, {} terms",
            c.x(),
            c.m().re,
            c.m().im,
            c.terms()
        ),
        "scattering angle θ [deg]",
        "|S|²",
    );
    fig.log_y = true;
    let points = |s: &[Complex64]| -> Vec<(f64, f64)> {
        amp.angles_deg
            .iter()
            .zip(s)
            .map(|(&t, z)| (t, z.norm_sqr()))
            .filter(|&(_, v)| v > 0.0)
            .collect()
    };
    fig.series
        .push(Series::line("|S1|² (⊥)", points(&amp.s1), plot::palette(0)));
    fig.series
        .push(Series::line("|S2|² (∥)", points(&amp.s2), plot::palette(1)));
    fig
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solved(x: f64, m: Complex64, angles: &[f64]) -> (MieSolution, Sphere) {
        let sol = mie::solve(x, m, angles, TermRule::default()).unwrap();
        let sphere = Sphere {
            x,
            m,
            model: "given".into(),
        };
        (sol, sphere)
    }

    #[test]
    fn the_report_carries_the_solution_and_its_model() {
        let angles: Vec<f64> = (0..=180).map(f64::from).collect();
        let (sol, sphere) = solved(10.0, Complex64::new(1.33, 1e-3), &angles);
        let r = MieReport::new(&sol, &sphere, TermRule::Fixed(20), 0.5);
        assert_eq!(r.s1.len(), 181);
        assert_eq!(
            r.s1[90],
            [sol.amplitudes.s1[90].re, sol.amplitudes.s1[90].im]
        );
        assert_eq!(r.efficiencies, sol.efficiencies);
        assert_eq!(r.model.terms_rule, "fixed 20 terms");
        // optical theorem, BH (4.76): Q_ext = 4/x² Re S(0)
        let qext = r.efficiencies.qext;
        assert!((qext - 4.0 / 100.0 * r.s1[0][0]).abs() < 1e-12 * qext);
        let v = serde_json::to_value(&r).unwrap();
        for key in [
            "x",
            "m",
            "terms",
            "wiscombe_terms",
            "qpr",
            "s2",
            "error_estimate",
        ] {
            assert!(v.get(key).is_some(), "{key}");
        }
        assert!(v["model"]["tail_bound"].is_number());
    }

    #[test]
    fn the_table_shows_about_twenty_angles_and_always_the_last() {
        let angles: Vec<f64> = (0..=180).map(f64::from).collect();
        let (sol, sphere) = solved(10.0, Complex64::new(1.33, 0.0), &angles);
        let t = MieReport::new(&sol, &sphere, TermRule::Wiscombe, 0.25).table();
        assert!(t.contains("181 angles; every 10th shown"), "{t}");
        let shown = |t: &str| -> Vec<f64> {
            t.lines()
                .filter(|l| l.ends_with(|c: char| c.is_ascii_digit()) && l.contains("i  "))
                .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
                .collect()
        };
        let every_tenth: Vec<f64> = (0..=18).map(|i| 10.0 * i as f64).collect();
        assert_eq!(shown(&t), every_tenth);
        assert!(t.ends_with("  (0.250 s)\n"));
        // 185 angles: every 10th, then the last one, 184
        let angles: Vec<f64> = (0..185).map(|i| i as f64 * 0.5).collect();
        let (sol, sphere) = solved(10.0, Complex64::new(1.33, 0.0), &angles);
        let t = MieReport::new(&sol, &sphere, TermRule::Wiscombe, 0.0).table();
        assert_eq!(shown(&t).last(), Some(&92.0));
        assert_eq!(shown(&t).len(), 20);
        // 3 angles: all shown, no "every" line
        let (sol, sphere) = solved(10.0, Complex64::new(1.33, 0.0), &[0.0, 90.0, 180.0]);
        let t = MieReport::new(&sol, &sphere, TermRule::Wiscombe, 0.0).table();
        assert!(!t.contains("every"));
        assert_eq!(shown(&t), vec![0.0, 90.0, 180.0]);
    }

    #[test]
    fn csv_rows_hold_mueller_elements_and_the_normalised_phase_function() {
        let angles: Vec<f64> = (0..=1800).map(|i| i as f64 * 0.1).collect();
        let (sol, _) = solved(5.0, Complex64::new(1.5, 0.0), &angles);
        let text = csv(&sol).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap().split(',').count(), 10);
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), angles.len());
        for r in &rows {
            // s11 = (|S1|² + |S2|²)/2
            let s11 = 0.5 * (r[1] * r[1] + r[2] * r[2] + r[3] * r[3] + r[4] * r[4]);
            assert!((r[5] - s11).abs() <= 1e-12 * s11, "{r:?}");
        }
        // ∫ p dΩ = 2π ∫ p sinθ dθ = 1 (trapezoid on 0.1°)
        let h = 0.1f64.to_radians();
        let integral: f64 = rows
            .windows(2)
            .map(|w| {
                let f = |r: &Vec<f64>| r[9] * r[0].to_radians().sin();
                0.5 * h * (f(&w[0]) + f(&w[1]))
            })
            .sum::<f64>()
            * 2.0
            * std::f64::consts::PI;
        assert!((integral - 1.0).abs() < 1e-4, "∫p dΩ = {integral}");
    }

    #[test]
    fn the_figure_has_both_polarisations_on_a_log_axis() {
        let (sol, _) = solved(3.0, Complex64::new(1.33, 0.0), &[0.0, 45.0, 90.0]);
        let fig = figure(&sol);
        assert!(fig.log_y && fig.series.len() == 2);
        assert!(fig.title.contains("x = 3"), "{}", fig.title);
    }
}
