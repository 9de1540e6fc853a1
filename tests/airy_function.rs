//! The Airy function of `glare::airy` against mpmath (references/airy_mpmath.py, 40 digits) and
//! the tabulated values of Abramowitz & Stegun Tables 10.11 and 10.13.

use glare::airy::{ai0, ai_prime_zero, ai_zero, airy_ai, X_BESSEL, X_SERIES};
use serde_json::Value;

fn reference() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/references/airy/airy_mpmath.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("reference file")).expect("json")
}

/// Error measure: relative where |f| is above its local envelope, absolute in units of the
/// envelope below it. The envelope of Ai on the oscillatory side is |x|^{-1/4}/√π, of Ai'
/// |x|^{1/4}/√π (near a zero only absolute accuracy is meaningful); on the decaying side the
/// error is relative.
fn error(value: f64, reference: f64, envelope: f64) -> f64 {
    (value - reference).abs() / reference.abs().max(envelope)
}

#[test]
fn ai_and_derivative_match_mpmath_on_the_whole_grid() {
    let r = reference();
    let points = r["points"].as_array().unwrap();
    assert!(points.len() > 2000);
    let (mut worst_ai, mut worst_aip) = ((0.0f64, 0.0), (0.0f64, 0.0));
    for p in points {
        let x = p[0].as_f64().unwrap();
        let (ai_ref, aip_ref) = (p[1].as_f64().unwrap(), p[2].as_f64().unwrap());
        let (ai, aip) = airy_ai(x).unwrap();
        let pi_root = std::f64::consts::PI.sqrt();
        // On the decaying side the envelope is the function itself (pure relative error).
        let (env_ai, env_aip) = if x < 0.0 {
            (
                x.abs().powf(-0.25).min(1.0) / pi_root,
                x.abs().powf(0.25).max(0.5) / pi_root,
            )
        } else {
            (0.0, 0.0)
        };
        // Far out on the oscillatory side the phase ζ = (2/3)|x|^{3/2} is only known to
        // rounding (ε ζ, the conditioning of Ai at a double x): allowed on top of 5e-14.
        let conditioning = if x < 0.0 {
            4.0 * f64::EPSILON * 2.0 / 3.0 * x.abs().powf(1.5)
        } else {
            0.0
        };
        let e_ai = error(ai, ai_ref, env_ai.max(f64::MIN_POSITIVE)) - conditioning;
        let e_aip = error(aip, aip_ref, env_aip.max(f64::MIN_POSITIVE)) - conditioning;
        if e_ai > worst_ai.0 {
            worst_ai = (e_ai, x);
        }
        if e_aip > worst_aip.0 {
            worst_aip = (e_aip, x);
        }
    }
    assert!(
        worst_ai.0 < 5e-14,
        "Ai worst error {:.2e} at x = {}",
        worst_ai.0,
        worst_ai.1
    );
    assert!(
        worst_aip.0 < 5e-14,
        "Ai' worst error {:.2e} at x = {}",
        worst_aip.0,
        worst_aip.1
    );
}

#[test]
fn zeros_and_extrema_match_mpmath() {
    let r = reference();
    for z in r["zeros"].as_array().unwrap() {
        let k = z["k"].as_u64().unwrap() as usize;
        let a = ai_zero(k).unwrap();
        let ap = ai_prime_zero(k).unwrap();
        let a_ref = z["a"].as_f64().unwrap();
        let ap_ref = z["a_prime"].as_f64().unwrap();
        assert!(
            (a - a_ref).abs() < 1e-13 * a_ref.abs(),
            "a_{k} = {a} vs {a_ref}"
        );
        assert!(
            (ap - ap_ref).abs() < 1e-13 * ap_ref.abs(),
            "a'_{k} = {ap} vs {ap_ref}"
        );
        let (_, aip_at_a) = airy_ai(a).unwrap();
        let (ai_at_ap, _) = airy_ai(ap).unwrap();
        let (r1, r2) = (
            z["ai_prime_at_a"].as_f64().unwrap(),
            z["ai_at_a_prime"].as_f64().unwrap(),
        );
        assert!((aip_at_a - r1).abs() < 1e-12 * r1.abs(), "Ai'(a_{k})");
        assert!((ai_at_ap - r2).abs() < 1e-12 * r2.abs(), "Ai(a'_{k})");
    }
}

/// Abramowitz & Stegun Table 10.11 (Ai(0), Ai'(0)) and 10.13 (zeros, Ai(a'_1) = the maximum).
#[test]
fn tabulated_values() {
    let (a0, a0p) = ai0();
    assert!((a0 - 0.355_028_053_887_817).abs() < 1e-15);
    assert!((a0p + 0.258_819_403_792_807).abs() < 1e-15);
    assert_eq!(airy_ai(0.0).unwrap(), (a0, a0p));
    assert!((ai_zero(1).unwrap() + 2.338_107_410_459_767).abs() < 1e-14);
    assert!((ai_zero(2).unwrap() + 4.087_949_444_130_97).abs() < 1e-14);
    assert!((ai_zero(3).unwrap() + 5.520_559_828_095_551).abs() < 1e-14);
    assert!((ai_prime_zero(1).unwrap() + 1.018_792_971_647_471).abs() < 1e-14);
    assert!((ai_prime_zero(2).unwrap() + 3.248_197_582_179_837).abs() < 1e-14);
    assert!((ai_prime_zero(3).unwrap() + 4.820_099_211_178_736).abs() < 1e-14);
    // The maximum of Ai: Ai(a'_1) = 0.5356566560 (A&S 10.13), and no larger value nearby.
    let peak = airy_ai(ai_prime_zero(1).unwrap()).unwrap().0;
    assert!((peak - 0.535_656_656_015_700).abs() < 1e-14);
    for i in -300..=300 {
        let x = -1.0188 + 1e-3 * f64::from(i);
        assert!(airy_ai(x).unwrap().0 <= peak + 1e-15);
    }
}

/// The methods join continuously where they hand over, and the extremes stay finite.
#[test]
fn region_boundaries_and_extremes() {
    // Either side of each hand-over, the step must be what the slope predicts
    // (Ai'' = x Ai for the derivative), to rounding.
    for edge in [X_SERIES, X_BESSEL, -X_SERIES, -X_BESSEL] {
        let h = 1e-9;
        let (lo, hi) = (edge - h, edge + h);
        let (a, b) = (airy_ai(lo).unwrap(), airy_ai(hi).unwrap());
        let mid = airy_ai(edge).unwrap();
        let step_ai = b.0 - a.0 - mid.1 * 2.0 * h;
        let step_aip = b.1 - a.1 - edge * mid.0 * 2.0 * h;
        let scale = mid.0.abs() + mid.1.abs();
        assert!(step_ai.abs() < 2e-14 * scale, "Ai at {edge}: {step_ai:e}");
        assert!(
            step_aip.abs() < 2e-14 * scale,
            "Ai' at {edge}: {step_aip:e}"
        );
    }
    // Far on the decaying side Ai underflows to 0 (not NaN); far on the oscillatory side it is
    // bounded by its envelope.
    for x in [105.0, 1e3, 1e10, f64::MAX] {
        let (a, d) = airy_ai(x).unwrap();
        assert!(
            (0.0..1e-300).contains(&a) && d <= 0.0 && d.is_finite(),
            "x = {x}: {a} {d}"
        );
    }
    for x in [-1e3, -1e6, -1e9] {
        let (a, d) = airy_ai(x).unwrap();
        let env = (-x).powf(-0.25) / std::f64::consts::PI.sqrt();
        assert!(
            a.abs() <= 1.01 * env && d.abs() <= 1.01 / env * (1.0 / std::f64::consts::PI),
            "x = {x}"
        );
    }
    for x in [1e-300, -1e-300, 5e-324] {
        let (a, d) = airy_ai(x).unwrap();
        assert!((a - ai0().0).abs() < 1e-15 && (d - ai0().1).abs() < 1e-15);
    }
    assert!(airy_ai(f64::NAN).is_err());
    assert!(airy_ai(f64::NEG_INFINITY).is_err());
    assert!(ai_zero(0).is_err());
    assert!(ai_prime_zero(0).is_err());
}
