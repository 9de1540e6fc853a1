//! The van de Hulst–Wang image engine against integrands with closed-form answers.

mod common;

use glare::glare::PeakCriteria;
use glare::glare::{
    attribute_peaks, find_peaks, glare_image, spectral_image, AmplitudeSource, FnAmplitudes,
    GlareImage, ImageSetup, Lens,
};
use glare::spectrum::{SpectralCurve, SpectralWeight};
use glare::{GlareError, Result};
use num_complex::Complex64;
use std::cell::Cell;

fn crit(relative_floor: f64) -> PeakCriteria {
    PeakCriteria {
        relative_floor,
        min_separation: 0.0,
    }
}
use std::f64::consts::PI;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// ∫_{lo}^{hi} e^{iκu} du (u = θ − θ0), with the κ → 0 limit.
fn exact_window(kappa: f64, lo: f64, hi: f64) -> Complex64 {
    if (kappa * (hi - lo)).abs() < 1e-8 {
        return c(hi - lo, 0.5 * kappa * (hi * hi - lo * lo));
    }
    (Complex64::from_polar(1.0, kappa * hi) - Complex64::from_polar(1.0, kappa * lo))
        / c(0.0, kappa)
}

fn setup(x: f64, theta0_deg: f64, half_deg: f64, w: Vec<f64>) -> ImageSetup {
    let mut s = ImageSetup::new(x, theta0_deg, Lens::HalfAngleDeg(half_deg));
    s.w = w;
    s
}

fn max_rel_error(image: &[Complex64], exact: &[Complex64]) -> f64 {
    let peak = exact.iter().fold(0.0f64, |m, v| m.max(v.norm()));
    image
        .iter()
        .zip(exact)
        .fold(0.0f64, |m, (a, e)| m.max((a - e).norm()))
        / peak
}

#[test]
fn constant_amplitude_gives_the_aperture_sinc() {
    // S ≡ s: A(w) = s · 2 sin(x w β)/(x w); peak 2β|s| at w = 0, zeros at x w β = kπ
    let (x, theta0, half_deg) = (9942.0, 95.0, 3.6_f64);
    let beta = half_deg.to_radians();
    let s = c(0.3, -0.7);
    let src = FnAmplitudes(move |_| (s, 2.0 * s));
    let img = glare_image(
        &setup(x, theta0, half_deg, glare::glare::default_w_grid()),
        &src,
    )
    .unwrap();
    let exact: Vec<Complex64> = img
        .w()
        .iter()
        .map(|&w| s * exact_window(x * w, -beta, beta))
        .collect();
    assert!(max_rel_error(img.amplitude_perp(), &exact) < 1e-12);
    let i0 = img.w().iter().position(|w| w.abs() < 1e-12).unwrap();
    let peak = 2.0 * beta * s.norm();
    assert!((img.intensity_perp()[i0].sqrt() - peak).abs() < 1e-12 * peak);
    assert!((img.intensity_par()[i0] - 4.0 * peak * peak).abs() < 1e-11 * peak * peak);
    // zeros: w_k = kπ/(xβ)
    let zeros: Vec<f64> = (1..4).map(|k| k as f64 * PI / (x * beta)).collect();
    let at_zero = glare_image(&setup(x, theta0, half_deg, zeros), &src).unwrap();
    for v in at_zero.intensity_perp() {
        assert!(*v < 1e-20 * peak * peak, "{v}");
    }
}

#[test]
fn linear_phase_moves_the_peak_to_w_equal_c() {
    // S = exp(−i x c (θ − θ0)) → A(w) = A_sinc(w − c)
    let (x, theta0, half_deg, shift) = (9942.0_f64, 120.0_f64, 3.6_f64, 0.4321_f64);
    let (t0, beta) = (theta0.to_radians(), half_deg.to_radians());
    let src = FnAmplitudes(move |t: f64| {
        let s = Complex64::from_polar(1.0, -x * shift * (t - t0));
        (s, s)
    });
    let img = glare_image(
        &setup(x, theta0, half_deg, glare::glare::default_w_grid()),
        &src,
    )
    .unwrap();
    let exact: Vec<Complex64> = img
        .w()
        .iter()
        .map(|&w| exact_window(x * (w - shift), -beta, beta))
        .collect();
    let err = max_rel_error(img.amplitude_par(), &exact);
    assert!(err < 1e-7, "{err}");
    let peaks = find_peaks(img.w(), img.intensity(), &crit(0.5)).unwrap();
    assert_eq!(peaks.len(), 1);
    assert!((peaks[0].w - shift).abs() < 1e-4, "{:?}", peaks[0]);
    assert!(img.converged() && img.relative_error_estimate() <= 1e-6);
}

/// S(θ) = exp(−((θ−θ0−d)/σ)²) · exp(i x φ(θ)) with φ(θ) = −c (θ−θ0): the Fourier transform of a
/// Gaussian, A(w) = √π σ exp(−(κσ/2)²) e^{iκd}, κ = x(w − c); σ = β/7 makes the truncation at
/// the window edges < 1e-20.
fn gaussian_case(x: f64, half_deg: f64, theta0_deg: f64) -> (Box<dyn AmplitudeSource>, Exact) {
    let (t0, beta) = (theta0_deg.to_radians(), half_deg.to_radians());
    let (sigma, d, shift) = (beta / 7.0, 0.1 * beta, -0.61);
    let src = Box::new(FnAmplitudes(move |t: f64| {
        let env = (-((t - t0 - d) / sigma).powi(2)).exp();
        let s = Complex64::from_polar(env, -x * shift * (t - t0));
        (s, s * c(0.0, 1.0))
    }));
    let exact = move |w: f64| {
        let k = x * (w - shift);
        Complex64::from_polar(
            PI.sqrt() * sigma * (-(k * sigma / 2.0).powi(2)).exp(),
            k * d,
        )
    };
    (src, Box::new(exact))
}

type Exact = Box<dyn Fn(f64) -> Complex64>;

#[test]
fn gaussian_modulated_amplitude_matches_its_fourier_transform() {
    for (x, half) in [(9942.0, 3.6), (500.0, 10.0), (1e-3, 30.0)] {
        let (src, exact) = gaussian_case(x, half, 130.0);
        let img =
            glare_image(&setup(x, 130.0, half, glare::glare::default_w_grid()), &src).unwrap();
        let ex: Vec<Complex64> = img.w().iter().map(|&w| exact(w)).collect();
        let err = max_rel_error(img.amplitude_perp(), &ex);
        assert!(err < 1e-7, "x={x}: {err}");
        // the reported estimate bounds the true intensity error
        let peak = ex.iter().fold(0.0f64, |m, v| m.max(v.norm_sqr()));
        let true_err = img
            .intensity_perp()
            .iter()
            .zip(&ex)
            .fold(0.0f64, |m, (i, e)| m.max((i - e.norm_sqr()).abs()));
        assert!(
            true_err <= img.error_estimate().max(1e-15 * peak),
            "x={x}: {true_err} > {}",
            img.error_estimate()
        );
        assert!(img.relative_error_estimate() <= 1e-6);
    }
}

/// A glare-point-like amplitude: two stationary-phase contributions with phases x·(2 sin(θ/2))
/// and x·(−0.8 θ), smooth envelopes. Reference: the same engine on 8× finer panels.
fn glare_like(x: f64) -> FnAmplitudes<impl Fn(f64) -> (Complex64, Complex64)> {
    FnAmplitudes(move |t: f64| {
        let p0 = Complex64::from_polar(1.0 + 0.3 * t.cos(), -x * 2.0 * (0.5 * t).sin());
        let p3 = Complex64::from_polar(0.2 * (1.0 + t * t), x * 0.8 * t);
        (p0 + p3, p0 - 0.5 * p3)
    })
}

fn fixed(x: f64, order: usize, panels: usize, src: &dyn AmplitudeSource) -> GlareImage {
    let mut s = setup(
        x,
        100.0,
        3.6,
        (0..=240).map(|k| -1.2 + 0.01 * k as f64).collect(),
    );
    s.panel_order = order;
    s.fixed_panels = Some(panels);
    glare_image(&s, src).unwrap()
}

fn image_diff(a: &GlareImage, b: &GlareImage) -> f64 {
    a.amplitude_perp()
        .iter()
        .zip(b.amplitude_perp())
        .fold(0.0f64, |m, (p, q)| m.max((p - q).norm()))
}

#[test]
fn convergence_order_matches_the_panel_order() {
    // error ~ h^q or faster (the brief asks for at least h^4)
    let x = 2000.0;
    let src = glare_like(x);
    // in the asymptotic range (≥ ~1 panel per radian of phase); reference at 16-point panels
    let reference = fixed(x, 16, 400, &src);
    // Measured: h^{2q} (Gauss-type superconvergence: the interpolant at Gauss nodes integrated
    // against a smooth kernel), h^8 for q = 4; q = 6 reaches rounding after one halving.
    let cases: [(usize, f64, &[usize]); 2] = [(4, 7.5, &[150, 300, 600]), (6, 9.0, &[60, 120])];
    for (order, min_rate, panels) in cases {
        let errs: Vec<f64> = panels
            .iter()
            .map(|&p| image_diff(&fixed(x, order, p, &src), &reference))
            .collect();
        for pair in errs.windows(2) {
            let rate = (pair[0] / pair[1]).log2();
            eprintln!(
                "panel order {order}: errors {errs:?} at {panels:?} panels, rate h^{rate:.2}"
            );
            assert!(rate > min_rate, "q={order}: errors {errs:?}, rate {rate}");
        }
    }
}

#[test]
fn adaptive_rule_meets_the_tolerance_against_a_refined_reference() {
    let x = 9942.0;
    let src = glare_like(x);
    let mut s = setup(x, 100.0, 3.6, glare::glare::default_w_grid());
    let img = glare_image(&s, &src).unwrap();
    s.fixed_panels = Some(img.panels() * 4);
    let reference = glare_image(&s, &src).unwrap();
    let peak = reference.intensity().iter().fold(0.0f64, |m, v| m.max(*v));
    let err = img
        .intensity()
        .iter()
        .zip(reference.intensity())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(err <= 1e-6 * peak, "relative error {}", err / peak);
    assert!(
        err <= img.error_estimate(),
        "{err} > estimate {}",
        img.error_estimate()
    );
    // the p = 0-like term peaks at w = cos(θ/2) (+ sign of the kernel with BH phases)
    // (its spot spans cos(θ/2) for θ across the window, 96.4…103.6°)
    let pk = find_peaks(img.w(), img.intensity(), &crit(1e-2)).unwrap();
    let (w_lo, w_hi) = (51.8f64.to_radians().cos(), 48.2f64.to_radians().cos());
    assert!(pk.iter().any(|p| p.w > w_lo && p.w < w_hi), "{pk:?}");
    assert!(pk.iter().any(|p| (p.w + 0.8).abs() < 0.003), "{pk:?}");
    eprintln!(
        "glare-like x=9942: {} points, {} panels, estimate {:.2e}, true {:.2e}",
        img.quadrature_points(),
        img.panels(),
        img.relative_error_estimate(),
        err / peak
    );
    // far fewer angles than the 8,000 of a rectangle rule
    assert!(
        img.quadrature_points() < 3000,
        "{}",
        img.quadrature_points()
    );
}

#[test]
fn window_edges_off_any_grid_are_exact() {
    // arbitrary half-aperture and θ0: constant S gives the exact window integral at every w
    for &(x, half, theta0) in &[
        (1234.567, 2.345678, 77.7777),
        (31.4, 41.0, 60.123),
        (9942.0, 0.0123, 95.0),
    ] {
        let beta = f64::to_radians(half);
        let img = glare_image(
            &setup(x, theta0, half, glare::glare::default_w_grid()),
            &FnAmplitudes(|_| (c(1.0, 0.0), c(0.0, 1.0))),
        )
        .unwrap();
        let ex: Vec<Complex64> = img
            .w()
            .iter()
            .map(|&w| exact_window(x * w, -beta, beta))
            .collect();
        assert!(max_rel_error(img.amplitude_perp(), &ex) < 1e-12, "x={x}");
    }
}

#[test]
fn tiny_and_huge_size_parameters() {
    for &x in &[1e-3, 1e5] {
        let half: f64 = 3.6;
        let beta = half.to_radians();
        let shift = 0.25;
        let t0 = 95f64.to_radians();
        let src = FnAmplitudes(move |t: f64| {
            let s = Complex64::from_polar(2.0, -x * shift * (t - t0));
            (s, s)
        });
        let img = glare_image(&setup(x, 95.0, half, glare::glare::default_w_grid()), &src).unwrap();
        let ex: Vec<Complex64> = img
            .w()
            .iter()
            .map(|&w| 2.0 * exact_window(x * (w - shift), -beta, beta))
            .collect();
        let err = max_rel_error(img.amplitude_perp(), &ex);
        assert!(err < 1e-7, "x={x}: {err}");
        assert!(img.intensity().iter().all(|v| v.is_finite()));
    }
}

#[test]
fn windows_near_0_and_180_degrees_are_clipped() {
    let x = 3000.0;
    let half: f64 = 3.6;
    let beta = half.to_radians();
    let src = FnAmplitudes(|_| (c(1.0, 0.0), c(1.0, 0.0)));
    for (theta0, lo, hi) in [
        (180.0f64, -beta, 0.0),
        (0.0, 0.0, beta),
        (1.0, -1f64.to_radians(), beta),
        (178.5, -beta, 1.5f64.to_radians()),
    ] {
        let img = glare_image(
            &setup(x, theta0, half, glare::glare::default_w_grid()),
            &src,
        )
        .unwrap();
        let ex: Vec<Complex64> = img
            .w()
            .iter()
            .map(|&w| exact_window(x * w, lo, hi))
            .collect();
        assert!(
            max_rel_error(img.amplitude_perp(), &ex) < 1e-12,
            "θ0={theta0}"
        );
        assert!(img.window_deg().0 >= 0.0 && img.window_deg().1 <= 180.0);
    }
}

/// Records every angle asked for; errors outside the window.
struct Watcher {
    lo: f64,
    hi: f64,
    count: Cell<usize>,
}

impl AmplitudeSource for Watcher {
    fn amplitudes(&self, theta: &[f64]) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
        if let Some(t) = theta.iter().find(|&&t| t <= self.lo || t >= self.hi) {
            return Err(GlareError::invalid("theta", t, "inside the lens window"));
        }
        self.count.set(self.count.get() + theta.len());
        let v: Vec<Complex64> = theta
            .iter()
            .map(|t| Complex64::from_polar(1.0, 500.0 * t))
            .collect();
        Ok((v.clone(), v))
    }
}

#[test]
fn amplitudes_are_evaluated_only_inside_the_window_and_counted() {
    let (theta0, half) = (110.0f64, 2.0f64);
    let w = Watcher {
        lo: (theta0 - half).to_radians(),
        hi: (theta0 + half).to_radians(),
        count: Cell::new(0),
    };
    let img = glare_image(&setup(800.0, theta0, half, vec![-0.5, 0.0, 0.5]), &w).unwrap();
    assert_eq!(img.amplitude_evaluations(), w.count.get());
    assert_eq!(img.quadrature_points(), img.panels() * img.panel_order());
}

#[test]
fn lens_conversions_and_validation() {
    // 10 mm aperture at 100 mm: atan(0.05); f = 50 mm, N = 2 → 25 mm aperture at 200 mm
    let a = Lens::Aperture {
        diameter_mm: 10.0,
        distance_mm: 100.0,
    };
    assert!((a.half_angle_rad().unwrap() - 0.05f64.atan()).abs() < 1e-15);
    let f = Lens::FocalRatio {
        focal_length_mm: 50.0,
        f_number: 2.0,
        distance_mm: 200.0,
    };
    assert!((f.half_angle_rad().unwrap() - 0.0625f64.atan()).abs() < 1e-15);
    assert!((Lens::HalfAngleDeg(3.6).half_angle_deg().unwrap() - 3.6).abs() < 1e-12);
    for bad in [
        Lens::HalfAngleDeg(0.0),
        Lens::HalfAngleDeg(90.0),
        Lens::HalfAngleDeg(-1.0),
        Lens::HalfAngleDeg(f64::NAN),
        Lens::Aperture {
            diameter_mm: 0.0,
            distance_mm: 100.0,
        },
        Lens::Aperture {
            diameter_mm: 5.0,
            distance_mm: -1.0,
        },
        Lens::FocalRatio {
            focal_length_mm: 50.0,
            f_number: 0.0,
            distance_mm: 200.0,
        },
        Lens::FocalRatio {
            focal_length_mm: 50.0,
            f_number: 2.0,
            distance_mm: 40.0,
        },
    ] {
        let e = bad.half_angle_rad().unwrap_err();
        assert!(matches!(e, GlareError::InvalidInput { .. }), "{bad:?}: {e}");
    }
}

#[test]
fn bad_setups_are_rejected() {
    let src = FnAmplitudes(|_| (c(1.0, 0.0), c(1.0, 0.0)));
    let ok = setup(100.0, 95.0, 3.6, vec![0.0]);
    let cases: Vec<(ImageSetup, &str)> = vec![
        (
            ImageSetup {
                x: 0.0,
                ..ok.clone()
            },
            "x",
        ),
        (
            ImageSetup {
                theta0_deg: 180.5,
                ..ok.clone()
            },
            "theta0_deg",
        ),
        (
            ImageSetup {
                w: vec![],
                ..ok.clone()
            },
            "w grid",
        ),
        (
            ImageSetup {
                w: vec![0.0, f64::INFINITY],
                ..ok.clone()
            },
            "w[1]",
        ),
        (
            ImageSetup {
                w: vec![0.0, 1e4],
                ..ok.clone()
            },
            "w[1]",
        ),
        (
            ImageSetup {
                tolerance: 0.0,
                ..ok.clone()
            },
            "tolerance",
        ),
        (
            ImageSetup {
                panel_order: 2,
                ..ok.clone()
            },
            "panel_order",
        ),
        (
            ImageSetup {
                fixed_panels: Some(0),
                ..ok.clone()
            },
            "fixed_panels",
        ),
    ];
    for (s, field) in cases {
        let e = glare_image(&s, &src).unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }
    let nan = FnAmplitudes(|t: f64| (c(if t > 1.66 { f64::NAN } else { 1.0 }, 0.0), c(1.0, 0.0)));
    assert!(glare_image(&ok, &nan)
        .unwrap_err()
        .to_string()
        .contains("finite"));
    // budget too small → NoConvergence naming the limit
    let tight = ImageSetup {
        max_evaluations: 40,
        ..setup(1e5, 95.0, 3.6, vec![0.0])
    };
    assert!(matches!(
        glare_image(&tight, &src).unwrap_err(),
        GlareError::NoConvergence { .. }
    ));
}

#[test]
fn peaks_and_order_attribution() {
    let w: Vec<f64> = (0..=200).map(|k| -1.0 + 0.01 * k as f64).collect();
    let bump = |c: f64, h: f64, s: f64| -> Vec<f64> {
        w.iter()
            .map(|x| h * (-((x - c) / s).powi(2)).exp())
            .collect()
    };
    let p0 = bump(0.6403, 1.0, 0.02);
    let p3 = bump(-0.3017, 0.01, 0.03);
    let noise = bump(0.1, 1e-7, 0.01);
    let total: Vec<f64> = (0..w.len()).map(|i| p0[i] + p3[i] + noise[i]).collect();
    let peaks = attribute_peaks(&w, &total, &[(0, &p0), (3, &p3)], &crit(1e-4)).unwrap();
    assert_eq!(peaks.len(), 2, "{peaks:?}");
    assert_eq!(peaks[0].p, Some(3));
    assert_eq!(peaks[1].p, Some(0));
    assert!(
        (peaks[1].w - 0.6403).abs() < 1e-3 && (peaks[0].w + 0.3017).abs() < 1e-3,
        "{peaks:?}"
    );
    // below the floor the noise bump is ignored; with floor 0 it shows
    assert_eq!(find_peaks(&w, &total, &crit(0.0)).unwrap().len(), 3);
    // a peak none of the supplied orders explains gets no order
    let only_p0 = attribute_peaks(&w, &total, &[(0, &p0)], &crit(1e-4)).unwrap();
    assert_eq!(only_p0[0].p, None);
    assert_eq!(only_p0[1].p, Some(0));
    // sidelobe-like ripples: min_separation keeps the highest per spot
    let ripple: Vec<f64> = w
        .iter()
        .zip(&p0)
        .map(|(x, v)| v * (1.0 + 0.5 * (300.0 * x).cos()))
        .collect();
    let all = find_peaks(&w, &ripple, &crit(1e-3)).unwrap();
    let merged = find_peaks(
        &w,
        &ripple,
        &PeakCriteria {
            relative_floor: 1e-3,
            min_separation: 0.1,
        },
    )
    .unwrap();
    assert!(all.len() >= 2 && merged.len() == 1, "{all:?} {merged:?}");
    assert!((merged[0].w - 0.64).abs() < 0.02);
    assert!(attribute_peaks(&w, &total, &[], &crit(1e-4)).is_err());
    assert!(find_peaks(&[0.0, 0.0, 1.0], &[1.0, 2.0, 1.0], &crit(0.0)).is_err());
    assert!(find_peaks(&w, &p0[..10], &crit(0.0)).is_err());
    let bad = PeakCriteria {
        relative_floor: 0.1,
        min_separation: -1.0,
    };
    assert!(find_peaks(&w, &p0, &bad).is_err());
}

#[test]
fn spectral_image_of_a_dispersionless_source_is_the_weighted_mean() {
    // S = const → |A(w)|² = 4 sin²(x w β)/(x w)² with x = 2πa/λ: weight-averaged over λ
    let half: f64 = 2.0;
    let beta = half.to_radians();
    let radius_nm = 1e6 * 0.05; // 0.1 mm drop
    let led = SpectralCurve::gaussian(632.0, 20.0).unwrap();
    let sensor = SpectralCurve::new(vec![550.0, 700.0], vec![0.2, 1.0]).unwrap();
    let weight = SpectralWeight::product(&[&led, &sensor]).unwrap();
    let mut template = setup(
        1.0,
        100.0,
        half,
        (0..=100).map(|k| 0.0005 * k as f64).collect(),
    );
    template.tolerance = 1e-9;
    let sp = spectral_image(&template, &weight, 1e-7, 257, |l| {
        let x = 2.0 * PI * radius_nm / l;
        Ok((
            x,
            Box::new(FnAmplitudes(|_| (c(1.0, 0.0), c(1.0, 0.0)))) as Box<dyn AmplitudeSource>,
        ))
    })
    .unwrap();
    assert!(sp.spectral_converged);
    assert_eq!(sp.wavelengths_nm.len(), sp.x.len());
    assert!((sp.weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    // reference: the weight integrated on a very fine grid of its exact representation
    let (lo, hi) = weight.range_nm();
    let n = 200_000;
    let (mut num, mut den) = (vec![0.0; template.w.len()], 0.0);
    for k in 0..n {
        let l = lo + (hi - lo) * (k as f64 + 0.5) / n as f64;
        let wt = weight.value_at(l);
        let x = 2.0 * PI * radius_nm / l;
        den += wt;
        for (i, &w) in template.w.iter().enumerate() {
            num[i] += wt * exact_window(x * w, -beta, beta).norm_sqr();
        }
    }
    let peak = 4.0 * beta * beta;
    for (i, v) in sp.intensity.iter().enumerate() {
        let r = num[i] / den;
        assert!(
            (v - r).abs() < 1e-6 * peak,
            "w={}: {v} vs {r}",
            template.w[i]
        );
    }
    assert!(sp.error_estimate < 1e-5 * peak);
}

#[test]
#[ignore = "survey: cost and accuracy of the adaptive rule against panel order (prints)"]
fn survey_panel_order_cost() {
    let x = 9942.0;
    let src = glare_like(x);
    for order in [12usize, 16, 20, 24, 32, 40, 48] {
        for tol in [1e-4, 1e-6, 1e-8] {
            let mut s = setup(x, 100.0, 3.6, glare::glare::default_w_grid());
            s.panel_order = order;
            s.tolerance = tol;
            let img = glare_image(&s, &src).unwrap();
            s.fixed_panels = Some(img.panels() * 4);
            let r = glare_image(&s, &src).unwrap();
            let peak = r.intensity().iter().fold(0.0f64, |m, v| m.max(*v));
            let err = img
                .intensity()
                .iter()
                .zip(r.intensity())
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
                / peak;
            eprintln!(
                "q={order:2} tol={tol:.0e}: points {:5} (evals {:5}) est {:.1e} true {:.1e}",
                img.quadrature_points(),
                img.amplitude_evaluations(),
                img.relative_error_estimate(),
                err
            );
        }
    }
}

// ---- the `glare image` command (Lorenz–Mie amplitudes) ----

use common::glare as glare_cmd;

fn image_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["image"];
    all.extend_from_slice(args);
    all.push("--json");
    common::json_of(&all)
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn cli_image_of_the_paper_drop_puts_p0_at_plus_cos_half_theta() {
    let v = image_json(&[
        "--theta",
        "95",
        "--diameter-mm",
        "2",
        "--wavelength",
        "632",
        "--half-aperture-deg",
        "3.6",
    ]);
    for key in [
        "theta_deg",
        "x",
        "w",
        "intensity",
        "intensity_par",
        "intensity_perp",
        "peaks",
        "quadrature_points",
        "error_estimate",
        "model",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let (w, i) = (floats(&v["w"]), floats(&v["intensity"]));
    let (ip, is) = (floats(&v["intensity_par"]), floats(&v["intensity_perp"]));
    assert_eq!(w.len(), 1001);
    for k in 0..w.len() {
        assert!(i[k].is_finite() && i[k] >= 0.0);
        assert!((i[k] - 0.5 * (ip[k] + is[k])).abs() <= 1e-12 * i[k].max(1e-300));
    }
    assert!((v["x"].as_f64().unwrap() - 9944.45).abs() < 0.1);
    // the brightest peak is p = 0 inside the range cos(θ/2) sweeps over θ0 ± 3.6° (± 0.01)
    let peaks = v["peaks"].as_array().unwrap();
    let top = peaks
        .iter()
        .max_by(|a, b| {
            a["intensity"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["intensity"].as_f64().unwrap())
        })
        .unwrap();
    let wp = top["w"].as_f64().unwrap();
    let (lo, hi) = (49.3f64.to_radians().cos(), 45.7f64.to_radians().cos());
    assert!(wp > lo - 0.01 && wp < hi + 0.01, "p = 0 peak at {wp}");
    assert!(v["relative_error_estimate"].as_f64().unwrap() <= 1e-6);
    assert!(v["quadrature_points"].as_u64().unwrap() <= 1200);
    assert!(v["model"].as_str().unwrap().contains("Mie"));
}

#[test]
fn cli_orders_attribute_the_primary_rainbow_side_peak_to_p2() {
    // 135°, just below the p = 2 rainbow (137.7°): p = 2 near w ≈ −0.9, p = 0 at cos(67.5°)
    let v = image_json(&[
        "--theta",
        "135",
        "--diameter-mm",
        "2",
        "--wavelength",
        "632",
        "--orders",
        "0,2,3",
    ]);
    let orders = v["orders"].as_object().unwrap();
    assert_eq!(orders.len(), 3);
    assert_eq!(floats(&orders["2"]).len(), 1001);
    let peaks = v["peaks"].as_array().unwrap();
    let p_of = |lo: f64, hi: f64| -> Vec<i64> {
        peaks
            .iter()
            .filter(|p| (lo..hi).contains(&p["w"].as_f64().unwrap()))
            .filter_map(|p| p["p"].as_i64())
            .collect()
    };
    assert!(p_of(-0.95, -0.8).contains(&2), "{peaks:?}");
    let c = 67.5f64.to_radians().cos();
    assert!(p_of(c - 0.03, c + 0.03).contains(&0), "{peaks:?}");
}

#[test]
fn cli_lens_options_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("img.png");
    let v = image_json(&[
        "--theta",
        "100",
        "--x",
        "2000",
        "--m",
        "1.333",
        "--aperture-mm",
        "12.6",
        "--distance-mm",
        "100",
        "--w-range",
        "-1:1:0.01",
        "--plot",
        png.to_str().unwrap(),
    ]);
    let half = v["half_aperture_deg"].as_f64().unwrap();
    assert!(
        (half - 0.063f64.atan().to_degrees()).abs() < 1e-12,
        "{half}"
    );
    assert_eq!(floats(&v["w"]).len(), 201);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    let v = image_json(&[
        "--theta",
        "100",
        "--x",
        "2000",
        "--m",
        "1.333",
        "--focal-length-mm",
        "50",
        "--f-number",
        "4",
        "--distance-mm",
        "200",
        "--w-range",
        "0:1:0.1",
    ]);
    let half = v["half_aperture_deg"].as_f64().unwrap();
    assert!((half - (6.25f64 / 200.0).atan().to_degrees()).abs() < 1e-12);
}

#[test]
fn cli_rejects_bad_input_with_status_2() {
    let dir = tempfile::tempdir().unwrap();
    let neg = dir.path().join("neg.csv");
    std::fs::write(&neg, "wavelength_nm,value\n600,0.1\n610,-0.2\n620,0.1\n").unwrap();
    let neg = neg.to_str().unwrap().to_string();
    let base = ["image", "--x", "500", "--m", "1.333", "--theta", "100"];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--half-aperture-deg", "0"], "half_aperture_deg"),
        (vec!["--half-aperture-deg", "90"], "half_aperture_deg"),
        (vec!["--orders", ","], "orders"),
        (vec!["--w-range", "1:0:0.1"], "w stop"),
        (vec!["--w-range", "a:b"], "w-range"),
        (
            vec![
                "--focal-length-mm",
                "50",
                "--f-number",
                "2",
                "--distance-mm",
                "40",
            ],
            "lens_distance_mm",
        ),
    ];
    for (extra, needle) in cases {
        let mut args: Vec<&str> = base.to_vec();
        args.extend(extra.iter());
        let out = glare_cmd(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let out = glare_cmd(&["image", "--theta", "181", "--x", "500", "--m", "1.333"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("theta"));
    let out = glare_cmd(&[
        "image",
        "--theta",
        "100",
        "--diameter-mm",
        "0.05",
        "--spectrum",
        &neg,
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("line 3") && err.contains(">= 0"), "{err}");
}

#[test]
fn cli_spectral_image_of_a_small_drop_converges() {
    // x ≈ 5: smooth in λ. (At x ≳ 100 the sum over a red LED converges erratically: narrow
    // Mie resonances of the non-absorbing drop and fringes between orders; see the report.)
    let red = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/references/spectra/red_632.csv"
    );
    let v = image_json(&[
        "--theta",
        "100",
        "--diameter-mm",
        "0.001",
        "--spectrum",
        red,
        "--spectral-tolerance",
        "1e-3",
    ]);
    let s = &v["spectral"];
    assert_eq!(s["converged"], serde_json::Value::Bool(true), "{s}");
    let n = s["wavelengths_nm"].as_array().unwrap().len();
    assert!((5..=257).contains(&n), "{n}");
    assert!((floats(&s["weights"]).iter().sum::<f64>() - 1.0).abs() < 1e-9);
    assert!((s["centroid_nm"].as_f64().unwrap() - 632.0).abs() < 0.5);
    assert!(v["relative_error_estimate"].as_f64().unwrap() < 2e-3);
}

// ---- with Lorenz–Mie and Debye amplitudes ----

use glare::debye::Component;
use glare::glare::{DebyeAmplitudes, MieAmplitudes};
use glare::mie::TermRule;

fn paper_setup(theta0: f64) -> ImageSetup {
    setup(
        9944.45,
        theta0,
        3.6,
        glare::glare::w_grid(-1.2, 1.2, 2.4 / 999.0).unwrap(),
    )
}

#[test]
fn mie_image_meets_its_tolerance_against_a_refined_run() {
    let mie = MieAmplitudes::new(9944.45, c(1.3317, 1.5e-8), TermRule::default()).unwrap();
    for theta0 in [95.0, 129.5, 145.0, 179.0] {
        let s = paper_setup(theta0);
        let img = glare_image(&s, &mie).unwrap();
        let mut r = s.clone();
        r.fixed_panels = Some(2 * img.panels());
        let reference = glare_image(&r, &mie).unwrap();
        let peak = reference.intensity().iter().fold(0.0f64, |m, v| m.max(*v));
        let err = img
            .intensity()
            .iter()
            .zip(reference.intensity())
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(err <= 1e-6 * peak, "θ0={theta0}: {}", err / peak);
        assert!(err <= img.error_estimate().max(1e-13 * peak), "θ0={theta0}");
        assert!(
            img.quadrature_points() <= 1200,
            "{}",
            img.quadrature_points()
        );
    }
}

#[test]
fn debye_order_images_add_up_coherently_to_the_mie_image() {
    // Eq. 4 is linear in S: Σ_p A_p + A_rest = A_Mie on the same panels
    let x = 2000.0;
    let m = c(1.3317, 1e-8);
    let coef = glare::mie::coefficients(x, m, TermRule::default()).unwrap();
    let mie = MieAmplitudes::new(x, m, TermRule::default()).unwrap();
    let mut s = setup(
        x,
        140.0,
        3.6,
        (0..=240).map(|k| -1.2 + 0.01 * k as f64).collect(),
    );
    s.fixed_panels = Some(12);
    let total = glare_image(&s, &mie).unwrap();
    let orders = [0usize, 1, 2, 3];
    let mut components: Vec<Component> = orders.iter().map(|&p| Component::Order(p)).collect();
    components.push(Component::AllExcept(orders.to_vec()));
    let base = DebyeAmplitudes::new(&coef, Component::Order(0)).unwrap();
    let mut sum = vec![Complex64::new(0.0, 0.0); s.w.len()];
    for comp in components {
        let img = glare_image(&s, &base.with_component(comp).unwrap()).unwrap();
        for (acc, a) in sum.iter_mut().zip(img.amplitude_perp()) {
            *acc += a;
        }
    }
    let err = max_rel_error(&sum, total.amplitude_perp());
    assert!(err < 1e-10, "{err}");
    // and the p = 2 image peaks on the dark side (w < 0), p = 0 at +cos(70°)
    let p2 = glare_image(&s, &base.with_component(Component::Order(2)).unwrap()).unwrap();
    let top = find_peaks(p2.w(), p2.intensity(), &crit(0.5)).unwrap();
    assert!(top.iter().all(|p| p.w < 0.0), "{top:?}");
    let p0 = glare_image(&s, &base).unwrap();
    let top = find_peaks(p0.w(), p0.intensity(), &crit(0.5)).unwrap();
    assert!(
        top.iter()
            .any(|p| (p.w - 70f64.to_radians().cos()).abs() < 0.03),
        "{top:?}"
    );
}

#[test]
fn cli_led_image_of_the_paper_drop_with_incoherent_orders() {
    // 2 mm drop under the red LED: orders summed over λ separately (inter-order fringes
    // average out over the band), which converges with a handful of wavelengths
    let red = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/references/spectra/red_632.csv"
    );
    let v = image_json(&[
        "--theta",
        "95",
        "--diameter-mm",
        "2",
        "--spectrum",
        red,
        "--orders",
        "0,3",
        "--spectral-tolerance",
        "1e-2",
    ]);
    let s = &v["spectral"];
    assert_eq!(
        s["converged"],
        serde_json::Value::Bool(true),
        "{}",
        v["model"]
    );
    assert_eq!(s["incoherent_orders"], serde_json::Value::Bool(true));
    assert!(s["wavelengths_nm"].as_array().unwrap().len() <= 65);
    assert!(v["orders"].as_object().unwrap().contains_key("3"));
    let peaks = v["peaks"].as_array().unwrap();
    let top = peaks
        .iter()
        .max_by(|a, b| {
            a["intensity"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["intensity"].as_f64().unwrap())
        })
        .unwrap();
    let wp = top["w"].as_f64().unwrap();
    let (lo, hi) = (49.3f64.to_radians().cos(), 45.7f64.to_radians().cos());
    assert!(wp > lo - 0.01 && wp < hi + 0.01, "{wp}");
    assert_eq!(top["p"].as_i64(), Some(0));
}

#[test]
fn cli_led_image_of_the_paper_drop_sums_orders_incoherently() {
    // 2 mm ≫ the red LED's coherence length (≈ 632²/17 nm ≈ 24 µm): by default the orders are
    // summed over λ separately, which converges with few wavelengths; p = 0 stays at cos(θ0/2).
    let red = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/references/spectra/red_632.csv"
    );
    let v = image_json(&[
        "--theta",
        "95",
        "--diameter-mm",
        "2",
        "--wavelength",
        "632",
        "--spectrum",
        red,
    ]);
    let s = &v["spectral"];
    assert_eq!(s["incoherent_orders"], serde_json::Value::Bool(true), "{s}");
    assert_eq!(s["converged"], serde_json::Value::Bool(true), "{s}");
    assert!(s["coherence_length_um"].as_f64().unwrap() < 100.0);
    assert_eq!(s["nominal_wavelength_nm"].as_f64(), Some(632.0));
    let peaks = v["peaks"].as_array().unwrap();
    let brightest = peaks
        .iter()
        .max_by(|a, b| {
            a["intensity"]
                .as_f64()
                .partial_cmp(&b["intensity"].as_f64())
                .unwrap()
        })
        .unwrap();
    let w0 = (95f64.to_radians() / 2.0).cos();
    assert!(
        (brightest["w"].as_f64().unwrap() - w0).abs() < 0.03,
        "{brightest}"
    );
}

#[test]
fn shared_debye_components_equal_single_component_images() {
    // One kernel pass for all orders (DebyeComponents) must give the same per-order images as
    // one source per order (DebyeAmplitudes), to rounding.
    use glare::glare::DebyeComponents;
    let (x, m) = (2000.0, Complex64::new(1.3317, 0.0));
    let mie = MieAmplitudes::new(x, m, glare::mie::TermRule::default()).unwrap();
    let orders = [0usize, 2, 3, 7];
    let shared = DebyeComponents::new(
        mie.coefficients(),
        orders.iter().map(|&p| Component::Order(p)).collect(),
    )
    .unwrap();
    let s = setup(
        x,
        125.0,
        3.6,
        (0..=240).map(|k| -1.2 + 0.01 * k as f64).collect(),
    );
    let total = glare_image(&s, &mie).unwrap();
    let peak = total.intensity().iter().fold(0.0f64, |a, v| a.max(*v));
    for (k, &p) in orders.iter().enumerate() {
        let single = DebyeAmplitudes::new(mie.coefficients(), Component::Order(p)).unwrap();
        let a = glare_image(&s, &single).unwrap();
        let b = glare_image(&s, &shared.view(k).unwrap()).unwrap();
        let worst = a
            .intensity()
            .iter()
            .zip(b.intensity())
            .fold(0.0f64, |w, (u, v)| w.max((u - v).abs()));
        assert!(worst <= 1e-12 * peak, "p = {p}: {worst:e} of peak {peak:e}");
    }
    assert!(shared.view(4).is_err());
    assert!(DebyeComponents::new(mie.coefficients(), vec![]).is_err());
}
