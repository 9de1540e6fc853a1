//! Lorenz–Mie theory: coefficients a_n, b_n, amplitudes S1(θ), S2(θ), efficiencies, Mueller
//! elements, for a homogeneous sphere of size parameter x = 2πa/λ and relative index m.
//!
//! # Conventions
//! - Time dependence e^{−iωt} and the notation of Bohren & Huffman (1983, "Absorption and
//!   Scattering of Light by Small Particles", ch. 4): m = n + ik with k ≥ 0 absorbing,
//!   ξ_n = ψ_n − iχ_n = x h_n^{(1)}(x), a_n, b_n from BH (4.88), S1, S2 from BH (4.74).
//!   Scattering angle θ in degrees at this API, 0 = forward.
//! - Conversions to other codes:
//!   * Wiscombe's MIEV0 uses e^{+iωt} and m = n − ik (k > 0 absorbing): give it conj(m); its
//!     S1, S2 and a_n, b_n are the complex conjugates of ours; Q's and g are identical.
//!   * miepython takes m = n − ik (pass conj(m)). Its `S1_S2(..., norm='wiscombe')` is the complex
//!     conjugate of our S1, S2, and `norm='bohren'` is twice that (PHYSICS.md). Its `coefficients()`
//!     a_n, b_n equal ours (as found by references/mie_peers.py, `conversion_to_bh`).
//!   * scattnlay takes m = n + ik and θ in radians; its S1, S2, Qbk, a_n, b_n equal ours.
//!
//! # Numerics
//! - D_n(mx) by downward recurrence from a start index justified in [`downward_start`].
//! - ψ_n(x) from downward ratios chained upward from sin x (exact at tiny x), χ_n upward; the
//!   BH ratio is written A/(A − iB) so Re a_n keeps its digits when Re a_n ≪ |a_n| (tiny x).
//! - a_n − b_n from its own closed form (Wronskian), so Q_back and S(180°) keep their digits
//!   when m → 1 (a_n ≈ b_n); S(180°) is summed from it exactly.
//! - Terms: by default until the tail bound is below 1e-17 of the rms amplitude, never fewer
//!   than Wiscombe's N ([`TermRule`]); the result reports the count and an error estimate
//!   (tail bound + rounding bound 3ε√N Σ(n+½)(|a_n|+|b_n|), checked against mpmath).
//! - One numerical core for real and complex m: the downward ratio sweeps and the double-double
//!   1/z (also Debye's) are generic over f64 and Complex64 (`riccati::Scalar`, `Recip<T>`), and
//!   so is the Bohren & Huffman algebra. Real m (Im m = 0) runs it with real divisions, one per
//!   term for a_n, b_n, a_n − b_n, the per-term algebra vectorised block by block; it agrees
//!   with the complex form to rounding (tests/mie_fast_path.rs). The hot loops are compiled
//!   with FMA where the CPU has it (`simd::fma_dispatch!`, same results either way).
//! - [`sphere_efficiencies`]: the Q's of one sphere with the sums fused into the coefficient loop
//!   and nothing stored, bit for bit `efficiencies(&coefficients(..))` (for many sizes).
//! - Accuracy against the 40-digit mpmath reference (tests/mie_reference.rs): max over angles
//!   |S − S_ref|/max|S_ref| ≤ 2e-13 and every Q ≤ 1e-13 relative (Q_back 7.1e-12) for x ≤ 2e4;
//!   at x = 1e5, 2.2e-14 and 2.6e-14 (Q_back 4.6e-12), ψ_0 being taken from the Wronskian
//!   ([`psi_chi`]; sin x itself gave 6.2e-13 there, where sin x = 0.036).
//! - Building blocks for the Debye series: [`psi_ratios`] (ψ_{n+1}/ψ_n), [`log_derivative`],
//!   [`psi_chi`], [`psi_ratio_difference`], [`angular_functions`], [`amplitude_sums`] (any
//!   coefficient arrays at any cosines).
//! - Domain: 1e-8 ≤ x ≤ 1e6, Re m ≥ 0, Im m ≥ 0, 1e-3 ≤ |m| ≤ 1e3, |m|x ≤ 1e8; outside it a
//!   [`GlareError`] names the field.

mod amplitudes;
pub mod bench;
mod bench_table;
mod coefficients;
mod efficiencies;
pub(crate) mod kernel;
pub(crate) mod riccati;

pub use amplitudes::{amplitude_sums, angular_functions, simd_kernel_name, FLOPS_PER_TERM_ANGLE};
pub use coefficients::{
    check_domain, coefficients, sphere_efficiencies, wiscombe_terms, Coefficients, TermRule,
    DEFAULT_TOLERANCE, X_MAX, X_MIN,
};
pub use efficiencies::{efficiencies, Efficiencies};
pub use riccati::{
    downward_start, log_derivative, log_derivative_from, psi_chi, psi_ratio_difference, psi_ratios,
    psi_ratios_from, psi_ratios_real, xi,
};

use crate::error::{GlareError, Result};
use crate::units::cosine_deg;
use num_complex::Complex64;

/// Amplitudes at a list of scattering angles.
#[derive(Debug, Clone)]
pub struct Amplitudes {
    /// Scattering angles, degrees.
    pub angles_deg: Vec<f64>,
    /// S1(θ) (perpendicular), Bohren & Huffman convention.
    pub s1: Vec<Complex64>,
    /// S2(θ) (parallel).
    pub s2: Vec<Complex64>,
}

/// Checks a list of scattering angles: non-empty, each finite in 0…180°.
pub fn check_angles(angles_deg: &[f64]) -> Result<()> {
    if angles_deg.is_empty() {
        return Err(GlareError::invalid(
            "angles",
            "[]",
            "at least one scattering angle",
        ));
    }
    for &a in angles_deg {
        if !(a.is_finite() && (0.0..=180.0).contains(&a)) {
            return Err(GlareError::invalid(
                "angle",
                a,
                "a scattering angle in [0, 180] degrees",
            ));
        }
    }
    Ok(())
}

/// S1, S2 of a coefficient set at any list of angles (degrees, 0…180).
pub fn amplitudes(c: &Coefficients, angles_deg: &[f64]) -> Result<Amplitudes> {
    check_angles(angles_deg)?;
    let mu: Vec<f64> = angles_deg.iter().copied().map(cosine_deg).collect();
    let sums = amplitudes::amplitude_sums_with_difference(c.a(), c.b(), c.a_minus_b(), &mu);
    let (mut s1, mut s2): (Vec<Complex64>, Vec<Complex64>) = sums.into_iter().unzip();
    // Exact backscatter from a_n − b_n: S1(π) = −S2(π) = Σ (2n+1)/2 (−1)^{n+1} (a_n − b_n)
    // (π_n(−1) = (−1)^{n+1} n(n+1)/2, τ_n(−1) = −π_n(−1)); the general sum would lose the
    // digits of a_n ≈ b_n when m → 1.
    if angles_deg.contains(&180.0) {
        let back = backscatter_amplitude(c);
        for (i, _) in angles_deg.iter().enumerate().filter(|(_, &t)| t == 180.0) {
            s1[i] = back;
            s2[i] = -back;
        }
    }
    Ok(Amplitudes {
        angles_deg: angles_deg.to_vec(),
        s1,
        s2,
    })
}

/// S1(180°) = Σ (2n+1)/2 (−1)^{n+1} (a_n − b_n) from the difference carried in `c`.
pub fn backscatter_amplitude(c: &Coefficients) -> Complex64 {
    let mut sum = Complex64::new(0.0, 0.0);
    let mut sign = 1.0;
    for (i, d) in c.a_minus_b().iter().enumerate() {
        sum += d * (sign * (i as f64 + 1.5));
        sign = -sign;
    }
    sum
}

/// Mueller-matrix elements of a sphere (Bohren & Huffman (4.77)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mueller {
    /// S11 = (|S2|² + |S1|²)/2
    pub s11: f64,
    /// S12 = (|S2|² − |S1|²)/2
    pub s12: f64,
    /// S33 = Re(S2 S1*)
    pub s33: f64,
    /// S34 = Im(S2 S1*)
    pub s34: f64,
}

/// Mueller elements from S1, S2.
pub fn mueller(s1: Complex64, s2: Complex64) -> Mueller {
    let p = s2 * s1.conj();
    Mueller {
        s11: 0.5 * (s2.norm_sqr() + s1.norm_sqr()),
        s12: 0.5 * (s2.norm_sqr() - s1.norm_sqr()),
        s33: p.re,
        s34: p.im,
    }
}

/// Phase function p(θ) = (|S1|² + |S2|²)/(2π x² Q_sca), normalised so ∫ p dΩ = 1
/// (from dC_sca/dΩ = (|S1|² + |S2|²)/(2k²), BH (3.17)). Errors if Q_sca = 0 (m = 1).
pub fn phase_function(s1: Complex64, s2: Complex64, x: f64, qsca: f64) -> Result<f64> {
    if !(qsca > 0.0 && qsca.is_finite()) {
        return Err(GlareError::invalid(
            "qsca",
            qsca,
            "a scattering efficiency > 0 (the phase function is undefined for m = 1)",
        ));
    }
    Ok((s1.norm_sqr() + s2.norm_sqr()) / (2.0 * std::f64::consts::PI * x * x * qsca))
}

/// Everything about one sphere at a list of angles.
#[derive(Debug, Clone)]
pub struct MieSolution {
    pub coefficients: Coefficients,
    pub efficiencies: Efficiencies,
    pub amplitudes: Amplitudes,
    /// Estimated max_θ |S − S_exact| / max_θ |S| over the requested angles (tail + rounding).
    pub error_estimate: f64,
}

/// Solves one sphere: coefficients by `rule`, efficiencies, S1, S2 at `angles_deg`.
pub fn solve(x: f64, m: Complex64, angles_deg: &[f64], rule: TermRule) -> Result<MieSolution> {
    solve_tracked(x, m, angles_deg, rule, &crate::progress::Silent)
}

/// [`amplitudes`] in consecutive chunks, each reported to `progress` (one unit per angle,
/// [`crate::progress::for_each_angle_chunk`]); the result equals one call.
pub fn amplitudes_tracked(
    c: &Coefficients,
    angles_deg: &[f64],
    progress: &dyn crate::progress::Progress,
) -> Result<Amplitudes> {
    check_angles(angles_deg)?;
    progress.add_work(angles_deg.len() as u64);
    let mut out = Amplitudes {
        angles_deg: angles_deg.to_vec(),
        s1: Vec::with_capacity(angles_deg.len()),
        s2: Vec::with_capacity(angles_deg.len()),
    };
    crate::progress::for_each_angle_chunk(angles_deg.len(), progress, |range| {
        let a = amplitudes(c, &angles_deg[range])?;
        out.s1.extend(a.s1);
        out.s2.extend(a.s2);
        Ok(())
    })?;
    Ok(out)
}

/// [`solve`] reporting the amplitude evaluations (one unit per angle) to `progress`.
pub fn solve_tracked(
    x: f64,
    m: Complex64,
    angles_deg: &[f64],
    rule: TermRule,
    progress: &dyn crate::progress::Progress,
) -> Result<MieSolution> {
    check_domain(x, m)?;
    check_angles(angles_deg)?;
    let c = coefficients(x, m, rule)?;
    let eff = efficiencies(&c);
    let amp = amplitudes_tracked(&c, angles_deg, progress)?;
    let error_estimate = relative_error_estimate(&c, &amp);
    Ok(MieSolution {
        coefficients: c,
        efficiencies: eff,
        amplitudes: amp,
        error_estimate,
    })
}

/// (tail bound + rounding bound) / max |S| over the angles of `amp`.
pub fn relative_error_estimate(c: &Coefficients, amp: &Amplitudes) -> f64 {
    let peak = amp
        .s1
        .iter()
        .chain(amp.s2.iter())
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    let abs = c.tail_bound() + c.rounding_bound();
    if peak > 0.0 {
        abs / peak
    } else {
        0.0
    }
}
