//! Efficiencies and asymmetry parameter from a coefficient set (Bohren & Huffman §4.4, §4.5).

use super::coefficients::Coefficients;
use num_complex::Complex64;
use serde::Serialize;

/// Cross sections divided by the geometric cross section πa², and g = ⟨cos θ⟩.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Efficiencies {
    /// Extinction, Q_ext = (2/x²) Σ (2n+1) Re(a_n + b_n) (BH (4.62)); here Q_sca + Q_abs.
    pub qext: f64,
    /// Scattering, Q_sca = (2/x²) Σ (2n+1)(|a_n|² + |b_n|²) (BH (4.61)).
    pub qsca: f64,
    /// Absorption, (2/x²) Σ (2n+1)(Re a_n − |a_n|² + Re b_n − |b_n|²), each part without
    /// cancellation (see `Coefficients::absorption_a`).
    pub qabs: f64,
    /// Backscattering, Q_back = (1/x²) |Σ (2n+1)(−1)^n (a_n − b_n)|² (BH (4.82)) = 4|S1(π)|²/x².
    pub qback: f64,
    /// Radiation pressure, Q_pr = Q_ext − g Q_sca.
    pub qpr: f64,
    /// Asymmetry parameter g (BH (4.79)).
    pub g: f64,
}

/// Q_ext, Q_sca, Q_abs, Q_back, Q_pr and g of a coefficient set.
pub fn efficiencies(c: &Coefficients) -> Efficiencies {
    let x2 = c.x() * c.x();
    let n_terms = c.a().len();
    let mut sca = 0.0;
    let mut abs = 0.0;
    let mut back = Complex64::new(0.0, 0.0);
    let mut g_sum = 0.0;
    let mut sign = -1.0;
    let mut inv_n = 1.0;
    for i in 0..n_terms {
        let n = (i + 1) as f64;
        let inv_n1 = 1.0 / (n + 1.0);
        let (a, b) = (c.a()[i], c.b()[i]);
        let w = 2.0 * n + 1.0;
        sca += w * (a.norm_sqr() + b.norm_sqr());
        abs += w * (c.absorption_a()[i] + c.absorption_b()[i]);
        back += c.a_minus_b()[i] * (w * sign);
        sign = -sign;
        // BH (4.79): n(n+2)/(n+1) Re(a_n a*_{n+1} + b_n b*_{n+1}) + (2n+1)/(n(n+1)) Re(a_n b*_n),
        // with (2n+1)/(n(n+1)) = 1/n + 1/(n+1) and n(n+2)/(n+1) = (n+1) − 1/(n+1).
        g_sum += (inv_n + inv_n1) * (a.re * b.re + a.im * b.im);
        if i + 1 < n_terms {
            let (a1, b1) = (c.a()[i + 1], c.b()[i + 1]);
            g_sum += (n + 1.0 - inv_n1)
                * ((a.re * a1.re + a.im * a1.im) + (b.re * b1.re + b.im * b1.im));
        }
        inv_n = inv_n1;
    }
    finish(x2, sca, abs, back, g_sum)
}

/// Efficiencies from the sums of [`efficiencies`] (shared with the fused
/// `coefficients::sphere_efficiencies`, which must give the same numbers).
pub(crate) fn finish(x2: f64, sca: f64, abs: f64, back: Complex64, g_sum: f64) -> Efficiencies {
    let qsca = 2.0 / x2 * sca;
    let qabs = 2.0 / x2 * abs;
    let qext = qsca + qabs;
    let g = if sca > 0.0 { 2.0 * g_sum / sca } else { 0.0 };
    Efficiencies {
        qext,
        qsca,
        qabs,
        qback: back.norm_sqr() / x2,
        qpr: qext - g * qsca,
        g,
    }
}
