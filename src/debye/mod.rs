//! Debye-series split of the Mie coefficients into orders p (Debye 1908; van de Hulst 1981;
//! Hovenac & Lock 1992, J. Opt. Soc. Am. A 9, 781; Lock 1988; PHYSICS.md "Debye series").
//!
//! `c_n = ½[1 − R²²_n − Σ_{p≥1} T²¹_n (R¹¹_n)^{p−1} T¹²_n]`, c = a_n (TM) or b_n (TE), in the
//! Bohren & Huffman conventions of the `mie` module (m = n + ik, k ≥ 0 absorbing, e^{-iωt}).
//! p = 0 is ½(1 − R²²): diffraction (½) plus external reflection (−½R²²); p ≥ 1 is the wave that
//! crossed the sphere p times (p − 1 internal reflections).
//!
//! Diffraction (½) and external reflection (−½R²²) taken separately do not decay with n (R²² → 1
//! for n ≫ x); only their sum does. The split is therefore made by van de Hulst's localization
//! principle (impact parameter (n + ½)/x): partial waves that hit the sphere, n + ½ ≤ x, give
//! diffraction ½ and reflection −½R²²; those that miss it give no diffraction and the whole
//! p = 0 coefficient ½(1 − R²²) (which decays) counts as reflection. The two sum to p = 0 exactly
//! and neither depends on the number of terms; diffraction alone is then ≈ x²/2 forward.
//!
//! Amplitudes: [`amplitudes`] (degrees) and [`amplitudes_rad`] (radians, for quadrature grids)
//! give S1, S2 of any list of components in one pass over n: π_n, τ_n are computed once and
//! shared by all components (kernel.rs), so p = 0…7 plus the remainder cost ≈ 2.7× the full Mie
//! S at the same angles rather than 9× (CPU time at x = 9942, 2,000 angles, AVX-512;
//! benches/debye.rs).
//!
//! ```
//! use glare::debye::{amplitudes, Component, DebyeCoefficients};
//! use glare::mie::{self, TermRule};
//! use num_complex::Complex64;
//!
//! let (x, m) = (1000.0, Complex64::new(1.3317, 1e-8));
//! let mie = mie::coefficients(x, m, TermRule::default()).unwrap();
//! let debye = DebyeCoefficients::for_mie(&mie).unwrap();
//! // p = 0, p = 2 and everything else (p = 1 and p ≥ 3) at the primary rainbow:
//! let parts = [Component::Order(0), Component::Order(2), Component::AllExcept(vec![0, 2])];
//! let s = amplitudes(&debye, &parts, &[137.7]).unwrap();
//! let total: Complex64 = s.s1().iter().map(|v| v[0]).sum();
//! let exact = mie::amplitudes(&mie, &[137.7]).unwrap().s1[0];
//! assert!((total - exact).norm() < 1e-12 * exact.norm().max(1.0));
//! ```

mod interface;
mod riccati;
mod scaled;

pub use interface::InterfaceCoefficients;

use crate::mie::kernel::{self, Form, Weight, WeightTable};

use crate::error::{GlareError, Result};
use crate::mie;
use crate::units::cosine_deg;
use num_complex::Complex64;

/// Highest Debye order accepted by the per-order functions.
pub const MAX_ORDER: usize = 1000;

/// Which part of the Debye series.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Component {
    /// Order p (p = 0: diffraction + external reflection; p ≥ 1: p chords inside).
    Order(usize),
    /// The diffraction part of p = 0: ½ for n + ½ ≤ x, 0 beyond (see the module doc).
    Diffraction,
    /// The external-reflection part of p = 0: −½ R²² for n + ½ ≤ x, ½(1 − R²²) beyond.
    ExternalReflection,
    /// Everything except the listed orders: Σ over the missing p ≤ max(list) plus the closed
    /// form −½ T²¹T¹² (R¹¹)^P/(1 − R¹¹) of all p > P = max(list). Orders + this = Mie.
    AllExcept(Vec<usize>),
    /// All orders: the Mie coefficients from the closed-form sum ½(1 − R²² − T²¹T¹²/(1 − R¹¹)).
    All,
}

/// Interface coefficients for n = 1..=terms and both polarizations.
#[derive(Clone, Debug)]
pub struct DebyeCoefficients {
    x: f64,
    m: Complex64,
    tm: Vec<InterfaceCoefficients>,
    te: Vec<InterfaceCoefficients>,
}

/// The documented domain is the Mie module's ([`mie::check_domain`]).
fn check_inputs(x: f64, m: Complex64) -> Result<()> {
    mie::check_domain(x, m)
}

impl DebyeCoefficients {
    /// Interface coefficients with the number of partial waves the Mie module chooses for full
    /// double precision ([`mie::TermRule::default`]), so that orders + remainder = Mie term by term.
    pub fn new(x: f64, m: Complex64) -> Result<Self> {
        let mie_coefficients = mie::coefficients(x, m, mie::TermRule::default())?;
        Self::with_terms(x, m, mie_coefficients.terms())
    }

    /// Interface coefficients with the same x, m and number of terms as a Mie coefficient set.
    pub fn for_mie(c: &mie::Coefficients) -> Result<Self> {
        Self::with_terms(c.x(), c.m(), c.terms())
    }

    /// Interface coefficients for n = 1..=terms.
    pub fn with_terms(x: f64, m: Complex64, terms: usize) -> Result<Self> {
        check_inputs(x, m)?;
        let max_terms = 2 * mie::wiscombe_terms(mie::X_MAX);
        if terms == 0 || terms > max_terms {
            return Err(GlareError::invalid(
                "terms",
                terms,
                format!("1 ≤ terms ≤ {max_terms}"),
            ));
        }
        let (tm, te) = interface::interface_coefficients(x, m, terms);
        Ok(DebyeCoefficients { x, m, tm, te })
    }

    pub fn x(&self) -> f64 {
        self.x
    }
    pub fn m(&self) -> Complex64 {
        self.m
    }
    /// Number of partial waves N (n = 1..=N).
    pub fn terms(&self) -> usize {
        self.tm.len()
    }

    /// Interface coefficients of partial wave n (1-based): (TM ↔ a_n, TE ↔ b_n). Errors unless
    /// 1 ≤ n ≤ [`terms`](Self::terms).
    pub fn interface(&self, n: usize) -> Result<(InterfaceCoefficients, InterfaceCoefficients)> {
        let i = self.index(n)?;
        Ok((self.tm[i], self.te[i]))
    }

    /// The contribution of `component` to (a_n, b_n) for 1 ≤ n ≤ [`terms`](Self::terms) (an
    /// error otherwise, or for an order above [`MAX_ORDER`]).
    pub fn coefficient(&self, component: &Component, n: usize) -> Result<(Complex64, Complex64)> {
        validate_component(component)?;
        let i = self.index(n)?;
        let hits = n as f64 + 0.5 <= self.x;
        Ok((
            component_value(component, &self.tm[i], hits),
            component_value(component, &self.te[i], hits),
        ))
    }

    /// Mie a_n, b_n from the closed-form sum over all orders (1 ≤ n ≤ terms, else an error).
    pub fn mie(&self, n: usize) -> Result<(Complex64, Complex64)> {
        self.coefficient(&Component::All, n)
    }

    /// Index n − 1 of partial wave n, or the error naming n and the allowed range.
    fn index(&self, n: usize) -> Result<usize> {
        if (1..=self.terms()).contains(&n) {
            Ok(n - 1)
        } else {
            Err(GlareError::invalid(
                "n",
                n,
                format!(
                    "a partial wave 1 ≤ n ≤ {} (the terms of this set)",
                    self.terms()
                ),
            ))
        }
    }
}

/// Checks a component against [`MAX_ORDER`].
pub fn validate_component(component: &Component) -> Result<()> {
    let check = |p: usize| {
        if p > MAX_ORDER {
            Err(GlareError::invalid(
                "order",
                p,
                format!("0 ≤ p ≤ {MAX_ORDER}"),
            ))
        } else {
            Ok(())
        }
    };
    match component {
        Component::Order(p) => check(*p),
        Component::AllExcept(list) => list.iter().try_for_each(|&p| check(p)),
        _ => Ok(()),
    }
}

fn order_value(p: usize, c: &InterfaceCoefficients) -> Complex64 {
    if p == 0 {
        0.5 * c.one_minus_r22
    } else {
        -0.5 * c.t21t12 * c.r11.powi((p - 1) as i32)
    }
}

/// `hits`: the partial wave's impact parameter (n + ½)/x is ≤ 1 (localization principle).
fn component_value(component: &Component, c: &InterfaceCoefficients, hits: bool) -> Complex64 {
    match component {
        Component::Order(p) => order_value(*p, c),
        Component::Diffraction if hits => Complex64::new(0.5, 0.0),
        Component::Diffraction => Complex64::new(0.0, 0.0),
        Component::ExternalReflection if hits => -0.5 * c.r22,
        Component::ExternalReflection => 0.5 * c.one_minus_r22,
        Component::All => 0.5 * (c.one_minus_r22 - c.transmitted_all),
        Component::AllExcept(listed) => {
            let Some(&top) = listed.iter().max() else {
                return 0.5 * (c.one_minus_r22 - c.transmitted_all);
            };
            // All p > top in closed form: −½ T (R¹¹)^top/(1 − R¹¹) = −½ transmitted_all (R¹¹)^top.
            let mut sum = -0.5 * c.transmitted_all * c.r11.powi(top as i32);
            for p in 0..top {
                if !listed.contains(&p) {
                    sum += order_value(p, c);
                }
            }
            sum
        }
    }
}

/// S1, S2 of each component at each angle: `s1[k][j]` for component k at angle j.
#[derive(Clone, Debug)]
pub struct ComponentAmplitudes {
    angles_deg: Vec<f64>,
    components: Vec<Component>,
    s1: Vec<Vec<Complex64>>,
    s2: Vec<Vec<Complex64>>,
}

/// Read access only: one row per component, each row one value per angle (kept consistent by
/// [`amplitudes`], the only constructor).
impl ComponentAmplitudes {
    /// The scattering angles, degrees.
    pub fn angles_deg(&self) -> &[f64] {
        &self.angles_deg
    }
    /// The components, in the order asked for.
    pub fn components(&self) -> &[Component] {
        &self.components
    }
    /// S1: `s1()[k][j]` of component k at angle j.
    pub fn s1(&self) -> &[Vec<Complex64>] {
        &self.s1
    }
    /// S2: `s2()[k][j]` of component k at angle j.
    pub fn s2(&self) -> &[Vec<Complex64>] {
        &self.s2
    }
    /// (S1 rows, S2 rows) by value, without copying.
    pub fn into_rows(self) -> (Vec<Vec<Complex64>>, Vec<Vec<Complex64>>) {
        (self.s1, self.s2)
    }
}

/// Per-n weights of every component for the shared kernel. The remainder is filled with its
/// missing orders summed by running powers of R¹¹ (O(P) per n, not O(P²)).
fn weight_table(coefficients: &DebyeCoefficients, components: &[Component]) -> WeightTable {
    let terms = coefficients.terms();
    let mut weights = Vec::with_capacity(terms * components.len());
    for component in components {
        let listed_mask = match component {
            Component::AllExcept(listed) if !listed.is_empty() => {
                let top = *listed.iter().max().unwrap_or(&0);
                let mut mask = vec![false; top + 1];
                listed.iter().for_each(|&p| mask[p] = true);
                Some(mask)
            }
            _ => None,
        };
        for n in 1..=terms {
            let hits = n as f64 + 0.5 <= coefficients.x;
            let (tm, te) = (&coefficients.tm[n - 1], &coefficients.te[n - 1]);
            let (a, b) = match &listed_mask {
                Some(mask) => (remainder_value(mask, tm), remainder_value(mask, te)),
                None => (
                    component_value(component, tm, hits),
                    component_value(component, te, hits),
                ),
            };
            weights.push(Weight::new(n, a, b));
        }
    }
    WeightTable {
        terms,
        components: components.len(),
        weights,
        form: Form::SumDifference,
    }
}

/// [`Component::AllExcept`] with `listed[p]` true for the listed orders (p ≤ top = len − 1):
/// −½ T (R¹¹)^top/(1 − R¹¹) for p > top plus the unlisted p < top.
fn remainder_value(listed: &[bool], c: &InterfaceCoefficients) -> Complex64 {
    let top = listed.len() - 1;
    let mut sum = -0.5 * c.transmitted_all * c.r11.powi(top as i32);
    if !listed[0] {
        sum += order_value(0, c);
    }
    let mut power = Complex64::new(1.0, 0.0); // (R¹¹)^{p−1}
    let mut transmitted = Complex64::new(0.0, 0.0);
    for &is_listed in &listed[1..top.max(1)] {
        if !is_listed {
            transmitted += power;
        }
        power *= c.r11;
    }
    sum - 0.5 * c.t21t12 * transmitted
}

fn check_components(components: &[Component]) -> Result<()> {
    if components.is_empty() {
        return Err(GlareError::invalid(
            "components",
            "[]",
            "at least one Debye component",
        ));
    }
    components.iter().try_for_each(validate_component)
}

/// Amplitudes S1(θ), S2(θ) (Bohren & Huffman 4.74) of each Debye component at each angle
/// (degrees, 0…180). One pass over n serves all components (π_n, τ_n computed once), parallel
/// over angle blocks. The sum over [`Component::All`] is the Mie S.
pub fn amplitudes(
    coefficients: &DebyeCoefficients,
    components: &[Component],
    angles_deg: &[f64],
) -> Result<ComponentAmplitudes> {
    check_components(components)?;
    mie::check_angles(angles_deg)?;
    let mu: Vec<f64> = angles_deg.iter().map(|&t| cosine_deg(t)).collect();
    let (s1, s2) = shared_sums(coefficients, components, &mu)
        .into_iter()
        .unzip();
    Ok(ComponentAmplitudes {
        angles_deg: angles_deg.to_vec(),
        components: components.to_vec(),
        s1,
        s2,
    })
}

/// [`amplitudes`] announcing its angles to `progress` and reporting them chunk by chunk
/// ([`amplitudes_chunked`]); the result equals one call.
pub fn amplitudes_tracked(
    coefficients: &DebyeCoefficients,
    components: &[Component],
    angles_deg: &[f64],
    progress: &dyn crate::progress::Progress,
) -> Result<ComponentAmplitudes> {
    check_components(components)?;
    mie::check_angles(angles_deg)?;
    progress.add_work(angles_deg.len() as u64);
    amplitudes_chunked(coefficients, components, angles_deg, progress)
}

/// [`amplitudes`] in consecutive chunks of angles, each finished chunk reported done to
/// `progress` (the caller has announced the work; [`crate::progress::for_each_angle_chunk`]).
pub fn amplitudes_chunked(
    coefficients: &DebyeCoefficients,
    components: &[Component],
    angles_deg: &[f64],
    progress: &dyn crate::progress::Progress,
) -> Result<ComponentAmplitudes> {
    let k = components.len();
    let (mut s1, mut s2) = (vec![Vec::new(); k], vec![Vec::new(); k]);
    crate::progress::for_each_angle_chunk(angles_deg.len(), progress, |range| {
        let (a, b) = amplitudes(coefficients, components, &angles_deg[range])?.into_rows();
        for (j, (a, b)) in a.into_iter().zip(b).enumerate() {
            s1[j].extend(a);
            s2[j].extend(b);
        }
        Ok(())
    })?;
    Ok(ComponentAmplitudes {
        angles_deg: angles_deg.to_vec(),
        components: components.to_vec(),
        s1,
        s2,
    })
}

/// Which SIMD version of the shared amplitude kernel runs on this CPU
/// ("avx512", "avx2" or "portable"; see [`crate::simd`]).
pub fn simd_kernel_name() -> &'static str {
    crate::simd::active().name()
}

/// As [`amplitudes`], at scattering angles in radians (0…π) for quadrature grids:
/// `result[k] = (s1, s2)` of component k, each over the angles.
pub fn amplitudes_rad(
    coefficients: &DebyeCoefficients,
    components: &[Component],
    angles_rad: &[f64],
) -> Result<Vec<(Vec<Complex64>, Vec<Complex64>)>> {
    check_components(components)?;
    if angles_rad.is_empty() {
        return Err(GlareError::invalid(
            "angles_rad",
            "[]",
            "at least one scattering angle",
        ));
    }
    if let Some(&bad) = angles_rad
        .iter()
        .find(|&&t| !(t.is_finite() && (0.0..=std::f64::consts::PI).contains(&t)))
    {
        return Err(GlareError::invalid(
            "angle_rad",
            bad,
            "a scattering angle in [0, π] radians",
        ));
    }
    let mu: Vec<f64> = angles_rad.iter().map(|t| t.cos()).collect();
    Ok(shared_sums(coefficients, components, &mu))
}

/// Components per pass of the shared kernel: bounds the weight table (32 bytes per n and
/// component: 50 MB at x = 1e5) when all of p = 0…1000 are asked for; the angular recurrence
/// is then repeated once per group, a few per cent of the work.
const COMPONENTS_PER_PASS: usize = 16;

fn shared_sums(
    coefficients: &DebyeCoefficients,
    components: &[Component],
    mu: &[f64],
) -> Vec<(Vec<Complex64>, Vec<Complex64>)> {
    components
        .chunks(COMPONENTS_PER_PASS)
        .flat_map(|group| kernel::amplitude_sums(&weight_table(coefficients, group), mu))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// BH (4.88) with the log-derivatives written out: a_n = ψ/ξ · (Dψx − Dψy/m)/(D1x − Dψy/m).
    #[test]
    fn closed_sum_is_bh_formula_small_sphere() {
        let x = 3.0;
        let m = Complex64::new(1.5, 0.1);
        let c = DebyeCoefficients::new(x, m).unwrap();
        // ψ_1, ξ_1 in closed form: ψ_1 = sin x/x − cos x, χ_1 = cos x/x + sin x.
        let psi1 = x.sin() / x - x.cos();
        let chi1 = x.cos() / x + x.sin();
        let psi0 = x.sin();
        let chi0 = x.cos();
        let xi1 = Complex64::new(psi1, -chi1);
        let xi0 = Complex64::new(psi0, -chi0);
        let y = m * x;
        let dy = -1.0 / y + 1.0 / (1.0 / y - y.cos() / y.sin());
        let a1 = ((dy / m + 1.0 / x) * psi1 - psi0) / ((dy / m + 1.0 / x) * xi1 - xi0);
        let b1 = ((dy * m + 1.0 / x) * psi1 - psi0) / ((dy * m + 1.0 / x) * xi1 - xi0);
        let (a, b) = c.mie(1).unwrap();
        assert!((a - a1).norm() < 1e-14, "{a} {a1}");
        assert!((b - b1).norm() < 1e-14, "{b} {b1}");
    }

    /// Water at x = 1e4 has partial waves near n ≈ x with resonance widths ~1e-10: there a_n
    /// amplifies a relative error in D_n(mx) ~1e2-fold (a drifting D_n showed up here as 1e-9).
    /// The closed-form Debye sum is held against BH (4.88) built from the mie module's
    /// ψ_n, χ_n(x) and this module's D_n(mx) at every n.
    #[test]
    fn closed_sum_matches_bh_formula_at_every_n_of_a_large_drop() {
        let x = 1e4;
        let m = Complex64::new(1.3317, 0.0);
        let c = mie::coefficients(x, m, mie::TermRule::default()).unwrap();
        let d = DebyeCoefficients::for_mie(&c).unwrap();
        let n_max = c.terms();
        let (psi, chi) = mie::psi_chi(x, n_max);
        // D_n at y = m x carried beyond double precision (as interface.rs does)
        let y = m * x;
        let y_lo = Complex64::new(m.re.mul_add(x, -y.re), m.im.mul_add(x, -y.im));
        let dn = riccati::log_derivative_psi_dd(y, &riccati::Reciprocal::new_dd(y, y_lo), n_max);
        let xi = |k: usize| Complex64::new(psi[k], -chi[k]);
        let mut worst = 0.0f64;
        for n in 1..=n_max {
            if psi[n] == 0.0 {
                break; // ψ_n underflowed: BH (4.88) in this form has nothing left to compare
            }
            let nx = n as f64 / x;
            let (ua, ub) = (dn[n] / m + nx, dn[n] * m + nx);
            let a = (ua * psi[n] - psi[n - 1]) / (ua * xi(n) - xi(n - 1));
            let b = (ub * psi[n] - psi[n - 1]) / (ub * xi(n) - xi(n - 1));
            let (da, db) = d.mie(n).unwrap();
            worst = worst.max((da - a).norm().max((db - b).norm()));
        }
        assert!(worst < 5e-12, "max |Σ Debye − BH| = {worst:.2e}");
    }
}
