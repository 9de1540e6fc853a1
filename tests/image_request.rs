//! `glare image` as a library call: `study::image::compute_image` for the paper's drop,
//! monochromatic with orders and over the red LED (orders summed incoherently by default).

use glare::glare::{default_w_grid, Lens, PeakCriteria};
use glare::spectrum::SpectralCurve;
use glare::study::image::{compute_image, ImageRequest, ImageSphere, SpectrumRequest};

fn paper_drop(wavelength_nm: Option<f64>) -> ImageSphere {
    ImageSphere::Drop {
        diameter_mm: 2.0,
        wavelength_nm,
        medium: "water-iapws".into(),
        surrounding: "air".into(),
        temperature_c: 20.0,
    }
}

fn request(theta_deg: f64, orders: Option<Vec<usize>>) -> ImageRequest {
    ImageRequest {
        theta_deg,
        sphere: paper_drop(Some(632.0)),
        lens: Lens::HalfAngleDeg(3.6),
        w: default_w_grid(),
        tolerance: 1e-6,
        orders,
        spectrum: None,
        peaks: PeakCriteria {
            relative_floor: 1e-3,
            min_separation: 0.05,
        },
    }
}

#[test]
fn the_p2_side_peak_near_its_rainbow_is_attributed_to_p2() {
    // 135°, just below the p = 2 rainbow (137.7°): p = 2 near w ≈ −0.9, p = 0 at cos(67.5°)
    let r = compute_image(&request(135.0, Some(vec![0, 2, 3]))).unwrap();
    assert_eq!(r.orders.len(), 3);
    assert!((r.x - 9944.45).abs() < 0.1);
    let near = |lo: f64, hi: f64, p: usize| {
        r.peaks
            .iter()
            .any(|pk| (lo..hi).contains(&pk.w) && pk.p == Some(p))
    };
    assert!(near(-0.95, -0.8, 2), "{:?}", r.peaks);
    let c = 67.5f64.to_radians().cos();
    assert!(near(c - 0.03, c + 0.03, 0), "{:?}", r.peaks);
    assert!(r.relative_error_estimate <= 1e-6);
    assert!(glare::report::first_non_finite(&r).is_none());
}

#[test]
fn over_the_red_led_the_orders_are_summed_incoherently() {
    let spd = SpectralCurve::from_csv_file(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/references/spectra/red_632.csv"
    )))
    .unwrap();
    let mut req = request(95.0, None);
    req.spectrum = Some(SpectrumRequest {
        spd,
        spd_source: "red_632.csv".into(),
        sensitivity: None,
        coherent: false,
        spectral_tolerance: 1e-2,
        max_wavelengths: 257,
    });
    let r = compute_image(&req).unwrap();
    let s = r.spectral.as_ref().unwrap();
    // 2 mm ≫ the LED's coherence length λ²/Δλ ≈ 24 µm
    assert!(s.incoherent_orders && s.converged && s.coherence_length_um < 100.0);
    assert_eq!(r.orders.len(), 8);
    let top = r
        .peaks
        .iter()
        .max_by(|a, b| a.intensity.total_cmp(&b.intensity))
        .unwrap();
    let (lo, hi) = (49.3f64.to_radians().cos(), 45.7f64.to_radians().cos());
    assert!(
        top.w > lo - 0.01 && top.w < hi + 0.01 && top.p == Some(0),
        "{top:?}"
    );
    // a spectrum needs a drop, not just x and m
    req.sphere = ImageSphere::Given {
        x: 100.0,
        m: num_complex::Complex64::new(1.33, 0.0),
        description: "given".into(),
    };
    assert!(compute_image(&req)
        .unwrap_err()
        .to_string()
        .contains("diameter"));
}
