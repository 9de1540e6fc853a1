//! The convergence studies as library calls: the error curves fall, the default Mie cut reaches
//! rounding while the Wiscombe cut does not, the default image run meets its tolerance and its
//! error estimate bounds the true error. One CLI check that bad input exits 2 naming the field.

use glare::plot;
use glare::report::convergence::{image_figures, image_json, mie_figures, mie_json};
use glare::spectrum::SpectralCurve;
use glare::study::convergence::{image_convergence, mie_convergence, ImageConvergenceRequest};
use num_complex::Complex64;
use std::process::Command;

fn request() -> ImageConvergenceRequest {
    ImageConvergenceRequest {
        theta_deg: 125.0,
        diameter_mm: 0.2,
        wavelength_nm: 632.0,
        medium: "water".into(),
        surrounding: "air".into(),
        temperature_c: 20.0,
        half_aperture_deg: 3.6,
        w: glare::glare::w_grid(-1.2, 1.2, 0.0024).unwrap(),
        max_order: 10,
        spectrum: SpectralCurve::led_ohno(632.0, 20.0).unwrap(),
        max_wavelengths: 33,
    }
}

#[test]
fn image_errors_fall_and_the_estimate_bounds_the_error() {
    let c = image_convergence(&request()).unwrap();
    let q: Vec<f64> = c.quadrature.iter().map(|p| p.error).collect();
    assert!(q.len() >= 5);
    assert!(*q.last().unwrap() < 1e-8, "{q:?}");
    assert!(q[0] > 1e3 * q.last().unwrap(), "{q:?}");
    let d = &c.default_run;
    assert!(
        d.error <= 1e-6 && d.error <= d.error_estimate,
        "error {}, estimate {}",
        d.error,
        d.error_estimate
    );
    // Σ_(p ≤ P) → Mie: p = 0 alone misses the p = 3 glare points at 125°, p ≤ 3 gets them
    let p: Vec<f64> = c.orders.iter().map(|p| p.error).collect();
    assert_eq!(p.len(), 11);
    assert!(p[0] > 0.1, "{p:?}");
    assert!(p[3] < 0.2 * p[0] && p[10] <= p[3] * 1.000001, "{p:?}");
    // wavelength samples: 3 → 17 (against 33) falls
    let s: Vec<f64> = c.wavelengths.iter().map(|p| p.error).collect();
    assert_eq!(s.len(), 4);
    assert!(s[3] < s[0], "{s:?}");
    assert_eq!(c.reference_wavelengths, 33);
    // report: JSON keys and a figure per sweep
    let v = image_json(&c, "test model", None, 0.5).unwrap();
    for key in [
        "quadrature",
        "orders",
        "wavelengths",
        "default_run",
        "x",
        "model",
        "plot",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let figs = image_figures(&c, 0.2, 632.0);
    let png = plot::render_grid(&figs, 2, (900, 700), plot::ImageFormat::Png).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn image_bad_input_names_the_field() {
    type Change = Box<dyn Fn(&mut ImageConvergenceRequest)>;
    let cases: Vec<(Change, &str)> = vec![
        (Box::new(|r| r.max_wavelengths = 6), "max-wavelengths"),
        (Box::new(|r| r.half_aperture_deg = 0.0), "half_aperture_deg"),
        (Box::new(|r| r.max_order = 99), "max-order"),
        (Box::new(|r| r.theta_deg = 200.0), "theta"),
        (Box::new(|r| r.diameter_mm = -1.0), "diameter"),
    ];
    for (change, field) in cases {
        let mut r = request();
        change(&mut r);
        let err = image_convergence(&r).unwrap_err().to_string();
        assert!(err.contains(field), "{field}: {err}");
    }
}

#[test]
fn mie_default_cut_reaches_rounding_and_wiscombe_does_not() {
    let angles: Vec<f64> = (0..=180).map(f64::from).collect();
    let c = mie_convergence(200.0, Complex64::new(1.33, 0.0), &angles, 12).unwrap();
    assert_eq!(c.wiscombe_terms, glare::mie::wiscombe_terms(200.0));
    let at = |n: usize| c.points.iter().find(|p| p.terms == n).unwrap();
    assert!(at(c.wiscombe_terms).error_pointwise > 1e-10);
    assert!(at(c.default_terms).error_s1 < 1e-15);
    // errors fall once the series converges (N ≥ x)
    let tail: Vec<f64> = c
        .points
        .iter()
        .filter(|p| p.terms as f64 >= 200.0)
        .map(|p| p.error_s1)
        .collect();
    assert!(tail.first().unwrap() > &(1e6 * tail.last().unwrap().max(1e-300)));
    assert!(mie_json(&c, "test", 0.5).unwrap()["points"].is_array());
    assert_eq!(mie_figures(&c).len(), 2);
    assert!(mie_convergence(0.0, Complex64::new(1.33, 0.0), &angles, 12).is_err());
}

#[test]
fn cli_bad_input_exits_2_naming_the_field() {
    let o = Command::new(env!("CARGO_BIN_EXE_glare"))
        .args([
            "convergence",
            "image",
            "--diameter-mm",
            "0.05",
            "--max-order",
            "99",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("max-order"));
}
