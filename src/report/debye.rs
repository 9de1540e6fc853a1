//! The answer of `glare debye` for one sphere: the amplitudes S1, S2 of the listed Debye
//! orders p, of the remainder (every other order, so orders + remainder = Mie) and optionally of
//! p = 0 split into diffraction and external reflection, as a typed result ([`DebyeReport`],
//! the JSON) and its intensity table.

use crate::debye::{self, Component, DebyeCoefficients, MAX_ORDER};
use crate::error::Result;
use crate::scene::input::Sphere;
use num_complex::Complex64;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// S1 and S2 per angle, each as [re, im].
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AmplitudePair {
    pub s1: Vec<[f64; 2]>,
    pub s2: Vec<[f64; 2]>,
}

impl AmplitudePair {
    fn new(s1: &[Complex64], s2: &[Complex64]) -> Self {
        let list = |v: &[Complex64]| v.iter().map(|z| [z.re, z.im]).collect();
        AmplitudePair {
            s1: list(s1),
            s2: list(s2),
        }
    }

    /// Unpolarized intensity (|S1|² + |S2|²)/2 at angle `j`.
    pub fn intensity(&self, j: usize) -> f64 {
        let sq = |p: [f64; 2]| Complex64::new(p[0], p[1]).norm_sqr();
        0.5 * (sq(self.s1[j]) + sq(self.s2[j]))
    }
}

/// p = 0 split by the localization principle.
#[derive(Debug, Clone, Serialize)]
pub struct P0Split {
    pub diffraction: AmplitudePair,
    pub reflection: AmplitudePair,
    pub note: String,
}

/// Which series, terms and index produced a [`DebyeReport`].
#[derive(Debug, Clone, Serialize)]
pub struct DebyeModel {
    pub index: String,
    pub series: String,
    pub terms: usize,
    pub terms_rule: String,
    pub remainder: String,
    pub max_order: usize,
    pub kernel: String,
}

/// Debye-series amplitudes of one sphere at the given angles.
#[derive(Debug, Clone, Serialize)]
pub struct DebyeReport {
    pub x: f64,
    pub m: [f64; 2],
    pub terms: usize,
    pub angles_deg: Vec<f64>,
    /// Per listed order p (keyed by p as text).
    pub orders: BTreeMap<String, AmplitudePair>,
    pub remainder: AmplitudePair,
    pub model: DebyeModel,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p0_split: Option<P0Split>,
    pub elapsed_s: f64,
    /// The listed orders in ascending p (the table's columns).
    #[serde(skip)]
    pub order_list: Vec<usize>,
}

impl DebyeReport {
    /// Orders `orders` (sorted, distinct, ≤ [`MAX_ORDER`]) and the remainder at `angles_deg`,
    /// plus the p = 0 split when `split_p0`. `elapsed_s` starts at 0; the caller sets it.
    pub fn compute(
        sphere: &Sphere,
        orders: &[usize],
        angles_deg: &[f64],
        split_p0: bool,
    ) -> Result<Self> {
        Self::compute_tracked(
            sphere,
            orders,
            angles_deg,
            split_p0,
            &crate::progress::Silent,
        )
    }

    /// [`DebyeReport::compute`] reporting the amplitude evaluations (one unit per angle).
    pub fn compute_tracked(
        sphere: &Sphere,
        orders: &[usize],
        angles_deg: &[f64],
        split_p0: bool,
        progress: &dyn crate::progress::Progress,
    ) -> Result<Self> {
        let coefficients = DebyeCoefficients::new(sphere.x, sphere.m)?;
        let mut components: Vec<Component> = orders.iter().map(|&p| Component::Order(p)).collect();
        components.push(Component::AllExcept(orders.to_vec()));
        if split_p0 {
            components.push(Component::Diffraction);
            components.push(Component::ExternalReflection);
        }
        let amp = debye::amplitudes_tracked(&coefficients, &components, angles_deg, progress)?;
        let pair = |k: usize| AmplitudePair::new(&amp.s1()[k], &amp.s2()[k]);
        let k_rem = orders.len();
        let terms = coefficients.terms();
        Ok(DebyeReport {
            x: sphere.x,
            m: [sphere.m.re, sphere.m.im],
            terms,
            angles_deg: angles_deg.to_vec(),
            orders: orders
                .iter()
                .enumerate()
                .map(|(k, p)| (p.to_string(), pair(k)))
                .collect(),
            remainder: pair(k_rem),
            model: DebyeModel {
                index: sphere.model.clone(),
                series: "Debye (Hovenac & Lock 1992), Bohren & Huffman S1, S2, e^{-iωt}".into(),
                terms,
                terms_rule: "the mie module's full-double-precision rule".into(),
                remainder: "all orders not listed: p > max(orders) in closed form plus any gaps \
                            below it"
                    .into(),
                max_order: MAX_ORDER,
                kernel: format!(
                    "shared multi-component angular sum ({})",
                    debye::simd_kernel_name()
                ),
            },
            p0_split: split_p0.then(|| P0Split {
                diffraction: pair(k_rem + 1),
                reflection: pair(k_rem + 2),
                note: "split by the localization principle: n + 1/2 <= x gives diffraction 1/2 \
                       and reflection -R22/2, larger n only reflection (1 - R22)/2; the two sum \
                       to p = 0"
                    .into(),
            }),
            elapsed_s: 0.0,
            order_list: orders.to_vec(),
        })
    }

    /// The components in table order: the listed orders, the rest, then the p = 0 split.
    fn columns(&self) -> Vec<&AmplitudePair> {
        let mut cols: Vec<&AmplitudePair> = self
            .order_list
            .iter()
            .map(|p| &self.orders[&p.to_string()])
            .collect();
        cols.push(&self.remainder);
        if let Some(split) = &self.p0_split {
            cols.extend([&split.diffraction, &split.reflection]);
        }
        cols
    }

    /// Intensity (|S1|² + |S2|²)/2 per component and angle.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "Debye orders for x = {}, m = {}{:+}i ({}), {} terms",
            self.x, self.m[0], self.m[1], self.model.index, self.terms
        );
        let _ = writeln!(
            out,
            "intensity (|S1|² + |S2|²)/2 per order; \"rest\" = all other orders"
        );
        let mut header = format!("{:>10}", "theta_deg");
        for p in &self.order_list {
            header.push_str(&format!(" {:>12}", format!("p={p}")));
        }
        header.push_str(&format!(" {:>12}", "rest"));
        if self.p0_split.is_some() {
            header.push_str(&format!(" {:>12} {:>12}", "diffraction", "reflection"));
        }
        let _ = writeln!(out, "{header}");
        let columns = self.columns();
        for (j, theta) in self.angles_deg.iter().enumerate() {
            let mut row = format!("{theta:>10.4}");
            for c in &columns {
                row.push_str(&format!(" {:>12.5e}", c.intensity(j)));
            }
            let _ = writeln!(out, "{row}");
        }
        let _ = writeln!(out, "elapsed {:.3} s", self.elapsed_s);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(x: f64, m: Complex64) -> Sphere {
        Sphere {
            x,
            m,
            model: "given".into(),
        }
    }

    #[test]
    fn orders_plus_remainder_are_mie_and_the_split_sums_to_p0() {
        let angles = [0.0, 30.0, 90.0, 137.5, 180.0];
        let m = Complex64::new(1.33, 1e-3);
        let r = DebyeReport::compute(&sphere(50.0, m), &[0, 1, 3], &angles, true).unwrap();
        let mie = crate::mie::solve(50.0, m, &angles, crate::mie::TermRule::default()).unwrap();
        let peak = mie
            .amplitudes
            .s1
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        let z = |p: [f64; 2]| Complex64::new(p[0], p[1]);
        for (j, theta) in angles.iter().enumerate() {
            let sum: Complex64 = r.columns()[..4].iter().map(|c| z(c.s1[j])).sum();
            assert!(
                (sum - mie.amplitudes.s1[j]).norm() < 1e-9 * peak,
                "θ = {theta}"
            );
            let split = r.p0_split.as_ref().unwrap();
            let p0 = z(split.diffraction.s2[j]) + z(split.reflection.s2[j]);
            assert!((p0 - z(r.orders["0"].s2[j])).norm() < 1e-9 * peak);
        }
        assert_eq!(r.order_list, vec![0, 1, 3]);
        let v = serde_json::to_value(&r).unwrap();
        assert!(v.get("order_list").is_none() && v["p0_split"]["note"].is_string());
        assert_eq!(v["orders"].as_object().unwrap().len(), 3);
    }

    #[test]
    fn the_table_has_a_column_per_component_in_p_order() {
        let angles = [10.0, 20.0];
        let r = DebyeReport::compute(
            &sphere(20.0, Complex64::new(1.5, 0.0)),
            &[2, 10],
            &angles,
            false,
        )
        .unwrap();
        assert!(
            DebyeReport::compute(&sphere(20.0, Complex64::new(1.5, 0.0)), &[1], &[0.0], false)
                .unwrap()
                .p0_split
                .is_none()
        );
        let t = r.table();
        let header = t.lines().nth(2).unwrap();
        assert_eq!(
            header.split_whitespace().collect::<Vec<_>>(),
            ["theta_deg", "p=2", "p=10", "rest"]
        );
        let row: Vec<f64> = t
            .lines()
            .nth(3)
            .unwrap()
            .split_whitespace()
            .map(|c| c.parse().unwrap())
            .collect();
        assert_eq!(row[0], 10.0);
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(rel(row[1], r.orders["2"].intensity(0)) < 1e-4);
        assert!(rel(row[2], r.orders["10"].intensity(0)) < 1e-4);
        assert!(rel(row[3], r.remainder.intensity(0)) < 1e-4);
        assert!(r.p0_split.is_none() && !t.contains("diffraction"));
    }
}
