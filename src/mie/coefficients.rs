//! The external-field coefficients a_n, b_n (Bohren & Huffman (4.88)) and the number of terms.

use super::efficiencies::{finish, Efficiencies};
use super::riccati::{pair_sweep, psi0_consistent, Recip, Scalar, CHI_LIMIT};
use crate::error::{GlareError, Result};
use num_complex::Complex64;

/// How many terms of the partial-wave series to keep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TermRule {
    /// Add terms until the bound on the remaining tail of S1, S2 (any angle) is below
    /// `tolerance` × the rms amplitude; never fewer than Wiscombe's N. The default is 1e-17
    /// ("full double precision").
    Tolerance(f64),
    /// Wiscombe's (1980) N = x + 4.05 x^{1/3} + 2, as most codes use (≈1e-7 at dim angles).
    Wiscombe,
    /// Exactly this many terms (≥ 1).
    Fixed(usize),
}

impl Default for TermRule {
    fn default() -> Self {
        TermRule::Tolerance(DEFAULT_TOLERANCE)
    }
}

/// Default tail tolerance: the series is summed to full double precision.
pub const DEFAULT_TOLERANCE: f64 = 1e-17;

/// Wiscombe (1980) N = x + 4.05 x^{1/3} + 2 (truncated to an integer, at least 1).
pub fn wiscombe_terms(x: f64) -> usize {
    ((x + 4.05 * x.cbrt() + 2.0) as usize).max(1)
}

/// How far the coefficient loop runs for a rule (shared by [`coefficients`] and
/// [`sphere_efficiencies`] through [`run_and_cut`]).
struct TermPlan {
    n_w: usize,
    /// Terms computed (grown if the tail is not negligible there).
    n_hi: usize,
    /// Never stop or cut below this.
    min_terms: usize,
    /// The loop stops at a term bound below `negligible` × rms.
    negligible: f64,
}

impl TermPlan {
    fn new(x: f64, rule: TermRule) -> Result<TermPlan> {
        let n_w = wiscombe_terms(x);
        let tolerance = match rule {
            TermRule::Tolerance(t) => {
                if !(t.is_finite() && t > 0.0) {
                    return Err(GlareError::invalid("tolerance", t, "a finite number > 0"));
                }
                Some(t)
            }
            TermRule::Fixed(n) if n == 0 => {
                return Err(GlareError::invalid("terms", n, "at least 1"));
            }
            _ => None,
        };
        // Beyond n − x ≈ 10 x^{1/3} the terms are < 1e-25 of the largest (Airy decay of ψ_n/χ_n,
        // see `riccati::downward_start`); compute that far so the cut and its tail bound are known.
        let n_hi = match rule {
            TermRule::Fixed(n) => n.max(n_w) + (4.0 * x.cbrt()) as usize + 10,
            _ => n_w + (6.0 * x.cbrt()) as usize + 20,
        };
        let min_terms = match rule {
            TermRule::Fixed(n) => n.max(n_w),
            _ => n_w,
        };
        // Terms below 1e-6 × tolerance × rms no longer matter even for the tail bound.
        let negligible = 1e-6 * tolerance.unwrap_or(DEFAULT_TOLERANCE);
        Ok(TermPlan {
            n_w,
            n_hi,
            min_terms,
            negligible,
        })
    }
}

/// The running sums of [`super::efficiencies::efficiencies`], term by term in the same order, with
/// a history [2(|a_n|² + |b_n|²), sums…] from index `record_from` on, so the sums at any cut
/// ≥ record_from + 1 are known after the loop without storing a_n, b_n.
// The history is borrowed, not owned: owned, its `push` (which may reallocate) takes a pointer
// into the sums and they no longer stay in registers across the loop (measured 30 % slower on
// 1,000 small spheres).
struct EfficiencySums<'h> {
    sca: f64,
    abs: f64,
    back: Complex64,
    g_sum: f64,
    sign: f64,
    inv_n: f64,
    prev: (Complex64, Complex64),
    record_from: usize,
    history: &'h mut Vec<[f64; 6]>,
}

impl<'h> EfficiencySums<'h> {
    fn new(record_from: usize, history: &'h mut Vec<[f64; 6]>) -> Self {
        EfficiencySums {
            sca: 0.0,
            abs: 0.0,
            back: Complex64::new(0.0, 0.0),
            g_sum: 0.0,
            sign: -1.0,
            inv_n: 1.0,
            prev: (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0)),
            record_from,
            history,
        }
    }

    /// History row of the term at index i (n = i + 1), if recorded.
    fn recorded(&self, i: usize) -> Option<&[f64; 6]> {
        i.checked_sub(self.record_from)
            .and_then(|k| self.history.get(k))
    }
}

impl TermSink for EfficiencySums<'_> {
    fn reset(&mut self, _n_hi: usize) {
        self.history.clear();
        self.sca = 0.0;
        self.abs = 0.0;
        self.back = Complex64::new(0.0, 0.0);
        self.g_sum = 0.0;
        self.sign = -1.0;
        self.inv_n = 1.0;
        self.prev = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
    }

    fn bound(&self, i: usize) -> f64 {
        (i as f64 + 1.5) * self.recorded(i).map_or(0.0, |h| h[0]).sqrt()
    }

    #[inline(always)]
    fn push(
        &mut self,
        n: usize,
        a: Complex64,
        b: Complex64,
        abs_a: f64,
        abs_b: f64,
        a_minus_b: Complex64,
        s: f64,
    ) {
        let nf = n as f64;
        let inv_n1 = 1.0 / (nf + 1.0);
        if n > 1 {
            // The cross term of n − 1 and n (see `efficiencies`).
            let (a0, b0) = self.prev;
            self.g_sum += ((nf - 1.0) + 1.0 - self.inv_n)
                * ((a0.re * a.re + a0.im * a.im) + (b0.re * b.re + b0.im * b.im));
        }
        let w = 2.0 * nf + 1.0;
        self.sca += w * (a.norm_sqr() + b.norm_sqr());
        self.abs += w * (abs_a + abs_b);
        self.back += a_minus_b * (w * self.sign);
        self.sign = -self.sign;
        self.g_sum += (self.inv_n + inv_n1) * (a.re * b.re + a.im * b.im);
        self.inv_n = inv_n1;
        self.prev = (a, b);
        if n > self.record_from {
            self.history.push([
                s,
                self.sca,
                self.abs,
                self.back.re,
                self.back.im,
                self.g_sum,
            ]);
        }
    }
}

/// Q_ext, Q_sca, Q_abs, Q_back, Q_pr and g of one sphere without keeping its coefficients: the
/// same numbers as `efficiencies(&coefficients(x, m, rule)?)` (same loop, same term count, same
/// sums in the same order; tested bit for bit), for workloads over many sizes.
pub fn sphere_efficiencies(x: f64, m: Complex64, rule: TermRule) -> Result<Efficiencies> {
    check_domain(x, m)?;
    let plan = TermPlan::new(x, rule)?;
    // The smallest cut any rule can make below the computed count.
    let lowest_cut = match rule {
        TermRule::Fixed(n) => n.min(plan.min_terms),
        _ => plan.min_terms,
    }
    .max(1);
    let mut history = BUFFERS.with(|cell| std::mem::take(&mut cell.borrow_mut().history));
    let mut sums = EfficiencySums::new(lowest_cut - 1, &mut history);
    let cut = run_and_cut(x, m, rule, plan, &mut sums);
    let result = cut.map(|cut| {
        let running = [
            0.0,
            sums.sca,
            sums.abs,
            sums.back.re,
            sums.back.im,
            sums.g_sum,
        ];
        let at_cut = if cut.terms >= cut.available {
            running
        } else {
            *sums.recorded(cut.terms - 1).unwrap_or(&running)
        };
        let back = Complex64::new(at_cut[3], at_cut[4]);
        finish(x * x, at_cut[1], at_cut[2], back, at_cut[5])
    });
    if history.capacity() > RETAINED_TERMS {
        history = Vec::new();
    }
    BUFFERS.with(|cell| cell.borrow_mut().history = history);
    result
}

/// Where the shared retry-and-cut of [`run_and_cut`] left the series.
struct Cut {
    /// Terms kept (≥ 1).
    terms: usize,
    /// Terms computed.
    available: usize,
    /// Σ of the per-term bounds beyond `terms`: the tail bound on |S1|, |S2|.
    tail: f64,
}

/// The coefficient loop with its retries (a tolerance rule grows the computed count by half
/// until the last terms are negligible) and the cut for the rule (the tolerance cut sums the
/// tail from the end). [`coefficients`] and [`sphere_efficiencies`] both come through here, so
/// they agree term for term whatever their sinks keep.
#[inline(always)]
fn run_and_cut<S: TermSink>(
    x: f64,
    m: Complex64,
    rule: TermRule,
    plan: TermPlan,
    sink: &mut S,
) -> Result<Cut> {
    let TermPlan {
        n_w,
        mut n_hi,
        min_terms,
        negligible,
    } = plan;
    for _attempt in 0..6 {
        sink.reset(n_hi);
        let end = coefficient_loop(x, m, n_hi, min_terms, negligible, sink);
        let available = end.count;
        let rms = end.rms_sq.sqrt();
        if let TermRule::Tolerance(_) = rule {
            // The last computed terms must be negligible, or we have not gone far enough.
            if !end.converged && rms > 0.0 {
                n_hi = n_hi + n_hi / 2 + 50;
                continue;
            }
        }
        // Any NaN or ∞ among the outputs propagates into these sums.
        if !(end.rms_sq.is_finite() && end.finite_check.is_finite()) {
            return Err(non_finite_coefficients(x, m));
        }
        // Keep `terms`; the tail Σ_{i ≥ terms} bound(i) is summed from the end.
        let floor = min_terms.min(available).max(1);
        let (terms, tail) = match rule {
            TermRule::Tolerance(t) => {
                let limit = t * rms;
                let (mut acc, mut cut) = (0.0, floor);
                for i in (floor..available).rev() {
                    let bound = sink.bound(i);
                    if acc + bound > limit {
                        cut = i + 1;
                        break;
                    }
                    acc += bound;
                }
                (cut, acc)
            }
            TermRule::Wiscombe | TermRule::Fixed(_) => {
                let keep = match rule {
                    TermRule::Fixed(n) => n,
                    _ => n_w,
                }
                .clamp(1, available.max(1));
                (keep, (keep..available).map(|i| sink.bound(i)).sum::<f64>())
            }
        };
        return Ok(Cut {
            terms,
            available,
            tail,
        });
    }
    Err(GlareError::NoConvergence {
        what: "Mie series".into(),
        detail: format!("tail not below tolerance by n = {n_hi} at x = {x}, m = {m}"),
    })
}

/// The coefficient set of one sphere: a_n, b_n for n = 1 … terms (index n − 1).
#[derive(Debug, Clone)]
pub struct Coefficients {
    /// Size parameter x = 2πa/λ.
    x: f64,
    /// Relative refractive index m = n + ik (k ≥ 0 absorbing).
    m: Complex64,
    /// a_n, n = 1 … terms (index n − 1), Bohren & Huffman convention.
    a: Vec<Complex64>,
    /// b_n, n = 1 … terms (index n − 1).
    b: Vec<Complex64>,
    /// Re a_n − |a_n|² ≥ 0, computed without cancellation (absorption per TM partial wave).
    absorption_a: Vec<f64>,
    /// Re b_n − |b_n|² ≥ 0.
    absorption_b: Vec<f64>,
    /// a_n − b_n from its own closed form (a_n ≈ b_n when m → 1; Q_back and S(180°) need the
    /// difference to full relative precision).
    a_minus_b: Vec<Complex64>,
    /// Wiscombe's N for this x (for reference; the default rule never uses fewer).
    wiscombe_terms: usize,
    /// The rule the term count came from.
    rule: TermRule,
    /// Bound on |S1|, |S2| of the dropped tail Σ_{n>terms} (n + ½)√(2(|a_n|² + |b_n|²)), from the
    /// terms computed beyond the cut (|π_n|, |τ_n| ≤ n(n+1)/2).
    tail_bound: f64,
    /// Rounding bound on |S1|, |S2| from summing the kept terms in double precision.
    rounding_bound: f64,
}

/// Checks the documented domain: 1e-8 ≤ x ≤ 1e6, finite m with Re m ≥ 0, Im m ≥ 0,
/// 1e-3 ≤ |m| ≤ 1e3 and |m|x ≤ 1e8 (bounds memory and time of the D_n recurrence).
pub fn check_domain(x: f64, m: Complex64) -> Result<()> {
    if !(x.is_finite() && (X_MIN..=X_MAX).contains(&x)) {
        return Err(GlareError::invalid(
            "x",
            x,
            format!("a finite size parameter in [{X_MIN:e}, {X_MAX:e}]"),
        ));
    }
    let allowed_m = "finite m = n + ik with n ≥ 0, k ≥ 0 (k > 0 absorbing) and 1e-3 ≤ |m| ≤ 1e3";
    if !(m.re.is_finite() && m.im.is_finite()) || m.re < 0.0 || m.im < 0.0 {
        return Err(GlareError::invalid("m", m, allowed_m));
    }
    let m_abs = m.norm();
    if !(1e-3..=1e3).contains(&m_abs) {
        return Err(GlareError::invalid("m", m, allowed_m));
    }
    if m_abs * x > 1e8 {
        return Err(GlareError::invalid("|m|·x", m_abs * x, "at most 1e8"));
    }
    Ok(())
}

/// Smallest size parameter accepted.
pub const X_MIN: f64 = 1e-8;
/// Largest size parameter accepted.
pub const X_MAX: f64 = 1e6;

/// Receives each term of the coefficient loop (stored for [`coefficients`], or summed into the
/// efficiencies for [`sphere_efficiencies`]). `s` = 2(|a_n|² + |b_n|²).
trait TermSink {
    /// Starts over for an attempt computing up to `n_hi` terms.
    fn reset(&mut self, n_hi: usize);
    /// (n + ½)√(2(|a_n|² + |b_n|²)) of the term at index i (n = i + 1), the per-term bound on
    /// |S| (0 where the sink needs no cut).
    fn bound(&self, i: usize) -> f64;
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        n: usize,
        a: Complex64,
        b: Complex64,
        abs_a: f64,
        abs_b: f64,
        a_minus_b: Complex64,
        s: f64,
    );
}

/// All per-term outputs of the coefficient loop.
struct Raw {
    a: Vec<Complex64>,
    b: Vec<Complex64>,
    absorption_a: Vec<f64>,
    absorption_b: Vec<f64>,
    a_minus_b: Vec<Complex64>,
    /// (n + ½)√(2(|a_n|² + |b_n|²)) ≥ (n + ½)(|a_n| + |b_n|), the per-term bound on |S|.
    bounds: Vec<f64>,
    /// Σ bounds over all computed terms.
    bound_sum: f64,
}

impl Raw {
    fn with_capacity(n: usize) -> Raw {
        Raw {
            a: Vec::with_capacity(n),
            b: Vec::with_capacity(n),
            absorption_a: Vec::with_capacity(n),
            absorption_b: Vec::with_capacity(n),
            a_minus_b: Vec::with_capacity(n),
            bounds: Vec::with_capacity(n),
            bound_sum: 0.0,
        }
    }
}

impl TermSink for Raw {
    fn reset(&mut self, n_hi: usize) {
        *self = Raw::with_capacity(n_hi);
    }

    fn bound(&self, i: usize) -> f64 {
        self.bounds[i]
    }

    #[inline(always)]
    fn push(
        &mut self,
        n: usize,
        a: Complex64,
        b: Complex64,
        abs_a: f64,
        abs_b: f64,
        a_minus_b: Complex64,
        s: f64,
    ) {
        // |a| + |b| ≤ √(2(|a|² + |b|²)): one square root per term.
        let bound = (n as f64 + 0.5) * s.sqrt();
        self.a.push(a);
        self.b.push(b);
        self.absorption_a.push(abs_a);
        self.absorption_b.push(abs_b);
        self.a_minus_b.push(a_minus_b);
        self.bounds.push(bound);
        self.bound_sum += bound;
    }
}

/// What the loop itself accumulates, whatever the sink.
struct LoopEnd {
    /// Terms computed.
    count: usize,
    /// Σ (2n+1)(|a_n|² + |b_n|²) = x² Q_sca / 2.
    rms_sq: f64,
    /// Σ of the other outputs: not finite iff one of them is not.
    finite_check: f64,
    /// True when the loop stopped because the terms became negligible (or χ_n overflowed).
    converged: bool,
}

/// Reused buffers of the downward sweep (one set per thread: no allocation per sphere).
#[derive(Default)]
struct SweepBuffers {
    rho_x: Vec<f64>,
    rho_z: Vec<Complex64>,
    diff: Vec<Complex64>,
    rho_z_real: Vec<f64>,
    diff_real: Vec<f64>,
    psi: Vec<f64>,
    chi: Vec<f64>,
    /// n as f64 at index n.
    order: Vec<f64>,
    /// History of [`EfficiencySums`].
    history: Vec<[f64; 6]>,
}

/// Largest term count whose sweep buffers are kept for the next call on the same thread.
const RETAINED_TERMS: usize = 1 << 16;

thread_local! {
    static BUFFERS: std::cell::RefCell<SweepBuffers> = std::cell::RefCell::new(SweepBuffers::default());
}

fn grow<T: Clone + Default>(v: &mut Vec<T>, len: usize) {
    if v.len() < len {
        v.resize(len, T::default());
    }
}

/// A/(A − iB), the absorption part −Im(A B̄)/|A − iB|² and 1/(A − iB), scaled against overflow.
/// With ξ = ψ − iχ, the BH ratio (Uψ_n − ψ_{n−1})/(Uξ_n − ξ_{n−1}) is A/(A − iB) with
/// A = Uψ_n − ψ_{n−1}, B = Uχ_n − χ_{n−1}. For real m, A and B are real and
/// Re a_n = A²/(A² + B²) keeps every digit even when Re a_n ≪ |Im a_n| (tiny x).
#[inline]
fn ratio_and_absorption(num: Complex64, b_part: Complex64) -> (Complex64, f64, Complex64) {
    let den = Complex64::new(num.re + b_part.im, num.im - b_part.re); // A − iB
    let d2 = den.norm_sqr();
    // Scale only when |A − iB|² would over- or underflow (χ_n up to 1e150 times n/x).
    let (ns, bs, ds, inv_d2) = if d2 > 1e-290 && d2 < 1e290 {
        (num, b_part, den, 1.0 / d2)
    } else {
        let scale = 1.0 / den.re.abs().max(den.im.abs());
        let ds = den * scale;
        (num * scale, b_part * scale, ds, 1.0 / ds.norm_sqr())
    };
    let ratio = Complex64::new(
        (ns.re * ds.re + ns.im * ds.im) * inv_d2,
        (ns.im * ds.re - ns.re * ds.im) * inv_d2,
    );
    // Re a − |a|² = Re[a·conj(1 − a)], 1 − a = −iB/(A − iB) → −Im(A B̄)/|A − iB|².
    let absorption = -(ns.im * bs.re - ns.re * bs.im) * inv_d2;
    // 1/den = conj(ds)/|ds|² · (ds/den)
    let rescale = if d2 > 1e-290 && d2 < 1e290 {
        1.0
    } else {
        1.0 / den.re.abs().max(den.im.abs())
    };
    let inv_den = Complex64::new(ds.re * inv_d2 * rescale, -ds.im * inv_d2 * rescale);
    (ratio, absorption, inv_den)
}

/// Coefficients for n = 1 … n_max into `sink`, stopping early once n ≥ `min_terms` and a term's
/// bound is below `negligible` × the running rms (terms decay super-exponentially there), or
/// where χ_n would overflow.
fn coefficient_loop<S: TermSink>(
    x: f64,
    m: Complex64,
    n_max: usize,
    min_terms: usize,
    negligible: f64,
    sink: &mut S,
) -> LoopEnd {
    BUFFERS.with(|cell| {
        let mut guard = cell.borrow_mut();
        let bufs = &mut *guard;
        let end = coefficient_loop_fused(x, m, n_max, min_terms, negligible, bufs, sink);
        // Keep at most ~6 MB per thread between calls (a sphere of x = 1e6 needs ~80 MB once).
        if n_max > RETAINED_TERMS {
            let history = std::mem::take(&mut bufs.history);
            *bufs = SweepBuffers {
                history,
                ..SweepBuffers::default()
            };
        }
        end
    })
}

crate::simd::fma_dispatch! {
    /// [`coefficient_loop_dispatch`] compiled with FMA where the CPU has it.
    fn coefficient_loop_fused<S: TermSink>(
        x: f64,
        m: Complex64,
        n_max: usize,
        min_terms: usize,
        negligible: f64,
        bufs: &mut SweepBuffers,
        sink: &mut S,
    ) -> LoopEnd => coefficient_loop_dispatch
}

#[inline(always)]
fn coefficient_loop_dispatch<S: TermSink>(
    x: f64,
    m: Complex64,
    n_max: usize,
    min_terms: usize,
    negligible: f64,
    bufs: &mut SweepBuffers,
    sink: &mut S,
) -> LoopEnd {
    if m.im == 0.0 {
        real_loop_body(x, m.re, n_max, min_terms, negligible, bufs, sink)
    } else {
        complex_loop_body(x, m, n_max, min_terms, negligible, bufs, sink)
    }
}

/// The coefficient loop for complex m (Bohren & Huffman (4.88)).
#[inline(always)]
fn complex_loop_body<S: TermSink>(
    x: f64,
    m: Complex64,
    n_max: usize,
    min_terms: usize,
    negligible: f64,
    bufs: &mut SweepBuffers,
    sink: &mut S,
) -> LoopEnd {
    grow(&mut bufs.rho_x, n_max + 1);
    grow(&mut bufs.rho_z, n_max + 1);
    grow(&mut bufs.diff, n_max + 1);
    let (rho_x, rho_z, diff) = (
        &mut bufs.rho_x[..=n_max],
        &mut bufs.rho_z[..=n_max],
        &mut bufs.diff[..=n_max],
    );
    pair_sweep(x, m, n_max, rho_x, rho_z, diff);
    let mut end = LoopEnd {
        count: 0,
        rms_sq: 0.0,
        finite_check: 0.0,
        converged: false,
    };
    let c = Index::new(x, m);
    let neg_sq = negligible * negligible;
    // ψ_n by the ratios (see `riccati::psi_chi`), χ_n upward.
    let (sin_x, cos_x) = x.sin_cos();
    let mut chi_prev = cos_x; // χ_0
    let mut chi = cos_x / x + sin_x; // χ_1
    let mut psi = psi0_consistent(rho_x[0], chi_prev, chi);
    for n in 1..=n_max {
        if chi.is_nan() || chi.abs() >= CHI_LIMIT {
            end.converged = true;
            break;
        }
        psi *= rho_x[n - 1];
        let nf = n as f64;
        let [num_a, den_a, num_b, den_b, d_mx] = c.parts(nf, rho_z[n], diff[n], psi, chi, chi_prev);
        let (a, abs_a, inv_den_a) = ratio_and_absorption(num_a, den_a);
        let (b, abs_b, inv_den_b) = ratio_and_absorption(num_b, den_b);
        // a_n − b_n without the cancellation of the difference (a ≈ b when m → 1):
        // A_b B_a − A_a B_b = (m − 1/m) D_n(mx) (ψ_{n−1}χ_n − ψ_nχ_{n−1}) and the Riccati–Bessel
        // Wronskian ψ_{n−1}χ_n − ψ_nχ_{n−1} = 1, so a_n − b_n = i (m − 1/m) D_n(mx)/(den_a den_b).
        let a_minus_b = Complex64::new(0.0, 1.0) * c.m_minus_inv_m * d_mx * inv_den_a * inv_den_b;
        let (a2, b2) = (a.norm_sqr(), b.norm_sqr());
        let s = 2.0 * (a2 + b2);
        sink.push(n, a, b, abs_a, abs_b, a_minus_b, s);
        end.count = n;
        end.rms_sq += (2.0 * nf + 1.0) * (a2 + b2);
        end.finite_check += a_minus_b.re + a_minus_b.im + abs_a + abs_b;
        let bound_sq = (nf + 0.5) * (nf + 0.5) * s;
        if n >= min_terms && bound_sq <= neg_sq * end.rms_sq {
            end.converged = true;
            break;
        }
        let chi_next = c.x_inv.times(2.0 * nf + 1.0) * chi - chi_prev;
        chi_prev = chi;
        chi = chi_next;
    }
    end
}

/// Constants of the Bohren & Huffman algebra of both loops, for real (`T = f64`, the blocked
/// loop) or complex m.
#[derive(Clone, Copy)]
struct Index<T> {
    delta: T,
    inv_m2_minus_1: T,
    m_minus_1: T,
    m_minus_inv_m: T,
    inv_z: T,
    inv_mz: T,
    x_inv: Recip<f64>,
}

impl<T: Scalar> Index<T> {
    fn new(x: f64, m: T) -> Index<T> {
        let one = T::real(1.0);
        let delta = (one - m) / m; // 1/m − 1
        Index {
            delta,
            inv_m2_minus_1: delta * (delta + 2.0), // 1/m² − 1
            m_minus_1: m - one,
            m_minus_inv_m: (m - one) * (m + one) / m, // m − 1/m
            inv_z: Recip::of_product(m, x).value(),   // 1/(mx)
            inv_mz: Recip::of_product(m * m, x).value(), // 1/(m² x)
            x_inv: Recip::<f64>::new(x),
        }
    }

    /// The BH parts A_a, B_a, A_b, B_b (a_n = A_a/(A_a − iB_a), b_n likewise) and D_n(mx), from
    /// ρ_n(mx), Δ_n, ψ_n, χ_n, χ_{n−1}. Bohren & Huffman (4.88) with D_n(z) = (n+1)/z − ρ_n(z),
    /// ρ_n = ψ_{n+1}/ψ_n: U = D_n(mx)/m + n/x, V = m D_n(mx) + n/x, and with
    /// ψ_{n−1} = ψ_n (D_n(x) + n/x)
    ///   Uψ_n − ψ_{n−1} = ψ_n [D_n(mx)/m − D_n(x)] = ψ_n [(n+1)(1/m² − 1)/x + Δ_n − (1/m − 1)ρ_n(mx)]
    ///   Vψ_n − ψ_{n−1} = ψ_n [m D_n(mx) − D_n(x)] = ψ_n [Δ_n − (m − 1)ρ_n(mx)]
    /// (Δ_n = ρ_n(x) − ρ_n(mx)): the (n+1)/x terms that cancel at small x and the O(m − 1)
    /// differences near m = 1 are taken out analytically. ρ/m = ρ + (1/m − 1)ρ and
    /// mρ = ρ + (m − 1)ρ: two products per n.
    #[inline(always)]
    fn parts(&self, nf: f64, rho: T, diff: T, psi: f64, chi: f64, chi_prev: f64) -> [T; 5] {
        let n_x = self.x_inv.times(nf);
        let n1_x = self.x_inv.times(nf + 1.0);
        let t_delta = self.delta * rho;
        let t_m = self.m_minus_1 * rho;
        let u = self.inv_mz * (nf + 1.0) - rho - t_delta + n_x;
        let v = T::real(n_x + n1_x) - rho - t_m;
        let num_a = self.inv_m2_minus_1 * n1_x + diff - t_delta;
        let num_b = diff - t_m;
        let d_mx = self.inv_z * (nf + 1.0) - rho;
        [
            num_a * psi,
            u * chi - chi_prev,
            num_b * psi,
            v * chi - chi_prev,
            d_mx,
        ]
    }
}

/// Whether |A_a − iB_a|², |A_b − iB_b|² and their product are safe from over- and underflow.
#[inline(always)]
fn products_in_range(d2a: f64, d2b: f64) -> bool {
    d2a.min(d2b) > 1e-145 && d2a.max(d2b) < 1e145
}

/// a_n, b_n, a_n − b_n from the parts when `products_in_range`: one division for all three.
/// a = A(A + iB)/(A² + B²); a − b = i(m − 1/m) D_n(mx) (A_a + iB_a)(A_b + iB_b)/(|den_a|²|den_b|²)
/// (as in `complex_loop_body`).
#[inline(always)]
fn real_coefficients_fast(c: &Index<f64>, p: [f64; 5]) -> [f64; 8] {
    let [a_a, b_a, a_b, b_b, d_mx] = p;
    let d2a = a_a * a_a + b_a * b_a;
    let d2b = a_b * a_b + b_b * b_b;
    let r = 1.0 / (d2a * d2b);
    let (inv_a, inv_b) = (d2b * r, d2a * r);
    let k = c.m_minus_inv_m * d_mx * r;
    [
        a_a * a_a * inv_a,
        a_a * b_a * inv_a,
        a_b * a_b * inv_b,
        a_b * b_b * inv_b,
        -k * (a_a * b_b + b_a * a_b),
        k * (a_a * a_b - b_a * b_b),
        d2a,
        d2b,
    ]
}

/// The same, scaled (rare: χ_n near its limit, or ψ_n near a zero).
fn real_coefficients_scaled(c: &Index<f64>, p: [f64; 5]) -> (Complex64, Complex64, Complex64) {
    let [a_a, b_a, a_b, b_b, d_mx] = p;
    let re = |v: f64| Complex64::new(v, 0.0);
    let (a, _, inv_den_a) = ratio_and_absorption(re(a_a), re(b_a));
    let (b, _, inv_den_b) = ratio_and_absorption(re(a_b), re(b_b));
    let amb = Complex64::new(0.0, c.m_minus_inv_m * d_mx) * inv_den_a * inv_den_b;
    (a, b, amb)
}

/// Terms per block of the real loop: the per-term algebra of a block runs without branches
/// (vectorised), then the sums and the stopping test run over the block.
const BLOCK: usize = 64;

/// The loop of [`complex_loop_body`] for real m > 0: ρ_n(mx), Δ_n, U, V and the BH parts A, B
/// are real, a_n = A(A + iB)/(A² + B²) with one division for a_n, b_n and a_n − b_n together,
/// and nothing is absorbed (Re a_n − |a_n|² = 0 exactly). ψ_n, χ_n first (the only recurrences),
/// then the independent per-term algebra block by block.
#[inline(always)]
fn real_loop_body<S: TermSink>(
    x: f64,
    m: f64,
    n_max: usize,
    min_terms: usize,
    negligible: f64,
    bufs: &mut SweepBuffers,
    sink: &mut S,
) -> LoopEnd {
    grow(&mut bufs.rho_x, n_max + 1);
    grow(&mut bufs.rho_z_real, n_max + 1);
    grow(&mut bufs.diff_real, n_max + 1);
    grow(&mut bufs.psi, n_max + 1);
    grow(&mut bufs.chi, n_max + 2);
    if bufs.order.len() < n_max + 1 {
        bufs.order = (0..=n_max).map(|n| n as f64).collect();
    }
    let (rho_x, rho_z, diff) = (
        &mut bufs.rho_x[..=n_max],
        &mut bufs.rho_z_real[..=n_max],
        &mut bufs.diff_real[..=n_max],
    );
    pair_sweep(x, m, n_max, rho_x, rho_z, diff);
    let c = Index::new(x, m);
    let mut end = LoopEnd {
        count: 0,
        rms_sq: 0.0,
        finite_check: 0.0,
        converged: false,
    };
    // ψ_n by the ratios (see `riccati::psi_chi`), χ_n upward, block by block up to the first
    // χ_n ≥ CHI_LIMIT.
    let (psi, chi) = (&mut bufs.psi[..=n_max], &mut bufs.chi[..=n_max + 1]);
    let (sin_x, cos_x) = x.sin_cos();
    chi[0] = cos_x;
    chi[1] = cos_x / x + sin_x;
    psi[0] = psi0_consistent(rho_x[0], cos_x, chi[1]);
    let neg_sq = negligible * negligible;
    let mut out = [[0.0; 8]; BLOCK];
    let mut first = 1;
    // The recurrences carried in registers (a reload of the stored value would put a
    // store-to-load forwarding on the chain).
    let (mut psi_n, mut chi_n, mut chi_prev) = (psi[0], chi[1], cos_x);
    while first <= n_max {
        let mut len = BLOCK.min(n_max + 1 - first);
        for n in first..first + len {
            if chi_n.is_nan() || chi_n.abs() >= CHI_LIMIT {
                len = n - first;
                end.converged = true;
                break;
            }
            psi_n *= rho_x[n - 1];
            psi[n] = psi_n;
            let chi_next = c.x_inv.times(2.0 * n as f64 + 1.0) * chi_n - chi_prev;
            chi[n + 1] = chi_next;
            chi_prev = chi_n;
            chi_n = chi_next;
        }
        let order = &bufs.order[first..first + len];
        let rho = &rho_z[first..first + len];
        let dif = &diff[first..first + len];
        let ps = &psi[first..first + len];
        let ch = &chi[first..first + len];
        let chp = &chi[first - 1..first - 1 + len];
        for i in 0..len {
            out[i] =
                real_coefficients_fast(&c, c.parts(order[i], rho[i], dif[i], ps[i], ch[i], chp[i]));
        }
        for (i, o) in out.iter().enumerate().take(len) {
            let n = first + i;
            let nf = order[i];
            let (a, b, a_minus_b) = if products_in_range(o[6], o[7]) {
                (
                    Complex64::new(o[0], o[1]),
                    Complex64::new(o[2], o[3]),
                    Complex64::new(o[4], o[5]),
                )
            } else {
                real_coefficients_scaled(&c, c.parts(nf, rho[i], dif[i], ps[i], ch[i], chp[i]))
            };
            let (a2, b2) = (a.norm_sqr(), b.norm_sqr());
            let s = 2.0 * (a2 + b2);
            sink.push(n, a, b, 0.0, 0.0, a_minus_b, s);
            end.count = n;
            end.rms_sq += (2.0 * nf + 1.0) * (a2 + b2);
            end.finite_check += a_minus_b.re + a_minus_b.im;
            let bound_sq = (nf + 0.5) * (nf + 0.5) * s;
            if n >= min_terms && bound_sq <= neg_sq * end.rms_sq {
                end.converged = true;
                return end;
            }
        }
        if end.converged {
            break; // χ_n overflowed inside this block
        }
        first += len;
    }
    end
}

/// The error for a coefficient loop that produced NaN or ∞ (never seen inside the domain).
fn non_finite_coefficients(x: f64, m: Complex64) -> GlareError {
    GlareError::non_finite(
        "Mie coefficients a_n/b_n",
        "NaN or ∞",
        format!("at x = {x}, m = {m}"),
    )
}

/// Per-term bound on |S1|, |S2| contributions: (2n+1)/2 (|a_n| + |b_n|) ≤ (n + ½)√(2(|a_n|² + |b_n|²)).
fn term_bound(n: usize, a: Complex64, b: Complex64) -> f64 {
    (n as f64 + 0.5) * (2.0 * (a.norm_sqr() + b.norm_sqr())).sqrt()
}

/// The coefficients a_n, b_n of a sphere of size parameter `x` and relative index `m`, with the
/// number of terms set by `rule`.
pub fn coefficients(x: f64, m: Complex64, rule: TermRule) -> Result<Coefficients> {
    check_domain(x, m)?;
    let plan = TermPlan::new(x, rule)?;
    let n_w = plan.n_w;
    let mut raw = Raw::with_capacity(0);
    let Cut {
        terms,
        available,
        tail,
    } = run_and_cut(x, m, rule, plan, &mut raw)?;
    let kept_sum = (raw.bound_sum - tail).max(0.0);
    // Rounding: a_n, b_n carry relative errors growing like √n·ε from the recurrences
    // (measured against mpmath), and the angle sum adds ε per term, so the error of S is
    // bounded by ~3ε√N Σ_n (n + ½)(|a_n| + |b_n|) (checked at every reference case).
    let rounding = 3.0 * f64::EPSILON * (terms as f64).sqrt() * kept_sum;
    let mut coeffs = Coefficients {
        x,
        m,
        a: raw.a,
        b: raw.b,
        absorption_a: raw.absorption_a,
        absorption_b: raw.absorption_b,
        a_minus_b: raw.a_minus_b,
        wiscombe_terms: n_w,
        rule,
        tail_bound: tail,
        rounding_bound: rounding,
    };
    if available == 0 {
        // |χ_1| ≥ 1e150 cannot happen for x ≥ X_MIN; keep one zero term for safety.
        coeffs.a = vec![Complex64::new(0.0, 0.0)];
        coeffs.b = vec![Complex64::new(0.0, 0.0)];
        coeffs.absorption_a = vec![0.0];
        coeffs.absorption_b = vec![0.0];
        coeffs.a_minus_b = vec![Complex64::new(0.0, 0.0)];
    }
    coeffs.truncate(terms);
    Ok(coeffs)
}

/// Read access only: every per-term array has `terms()` entries (n = 1 … terms at index n − 1),
/// which the constructors guarantee and which the fields being private keeps true.
impl Coefficients {
    /// Number of terms kept (≥ 1).
    pub fn terms(&self) -> usize {
        self.a.len()
    }

    /// Size parameter x = 2πa/λ.
    pub fn x(&self) -> f64 {
        self.x
    }

    /// Relative refractive index m = n + ik (k ≥ 0 absorbing).
    pub fn m(&self) -> Complex64 {
        self.m
    }

    /// a_n, n = 1 … terms (index n − 1), Bohren & Huffman convention.
    pub fn a(&self) -> &[Complex64] {
        &self.a
    }

    /// b_n, n = 1 … terms (index n − 1).
    pub fn b(&self) -> &[Complex64] {
        &self.b
    }

    /// Re a_n − |a_n|² ≥ 0, computed without cancellation (absorption per TM partial wave).
    pub fn absorption_a(&self) -> &[f64] {
        &self.absorption_a
    }

    /// Re b_n − |b_n|² ≥ 0.
    pub fn absorption_b(&self) -> &[f64] {
        &self.absorption_b
    }

    /// a_n − b_n from its own closed form (full relative precision when m → 1).
    pub fn a_minus_b(&self) -> &[Complex64] {
        &self.a_minus_b
    }

    /// Wiscombe's N for this x (the default rule never uses fewer).
    pub fn wiscombe_terms(&self) -> usize {
        self.wiscombe_terms
    }

    /// The rule the term count came from.
    pub fn rule(&self) -> TermRule {
        self.rule
    }

    /// Bound on |S1|, |S2| of the dropped tail (see the field docs in the source).
    pub fn tail_bound(&self) -> f64 {
        self.tail_bound
    }

    /// Rounding bound on |S1|, |S2| from summing the kept terms in double precision.
    pub fn rounding_bound(&self) -> f64 {
        self.rounding_bound
    }

    fn truncate(&mut self, terms: usize) {
        let n = terms.min(self.a.len()).max(1);
        self.a.truncate(n);
        self.b.truncate(n);
        self.absorption_a.truncate(n);
        self.absorption_b.truncate(n);
        self.a_minus_b.truncate(n);
    }

    /// The same sphere with only the first `terms` terms (≥ 1); the tail bound grows by the dropped
    /// terms. For convergence studies: compute once with many terms, then truncate.
    pub fn truncated(&self, terms: usize) -> Coefficients {
        let n = terms.clamp(1, self.a.len());
        let dropped: f64 = (n..self.a.len())
            .map(|i| term_bound(i + 1, self.a[i], self.b[i]))
            .sum();
        let mut c = self.clone();
        c.truncate(n);
        c.tail_bound += dropped;
        c.rule = TermRule::Fixed(n);
        c
    }
}
