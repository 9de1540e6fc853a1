//! Progress inside one long computation, as library calls: the hook of `glare_image_tracked`,
//! `spectral`/orders images through `study::image::compute_image_tracked`, and the estimate
//! `glare image` prints first.

use glare::glare::{
    glare_image, glare_image_tracked, initial_quadrature, ImageSetup, Lens, MieAmplitudes,
    PeakCriteria,
};
use glare::mie::TermRule;
use glare::progress::Tracker;
use glare::spectrum::SpectralCurve;
use glare::study::image::{
    compute_image, compute_image_tracked, estimate, ImageRequest, ImageSphere, SpectrumRequest,
};
use num_complex::Complex64;
use std::sync::Mutex;

/// Every (done, total) the hook saw, checked: monotone, done ≤ total, ending at done == total.
fn check_calls(calls: &[(u64, u64)]) -> u64 {
    assert!(calls.len() > 1, "hook called {} times", calls.len());
    for pair in calls.windows(2) {
        let ((d0, t0), (d1, t1)) = (pair[0], pair[1]);
        assert!(d1 >= d0 && t1 >= t0, "not monotone: {pair:?}");
    }
    assert!(calls.iter().all(|(d, t)| d <= t), "done above total");
    let (done, total) = *calls.last().unwrap();
    assert_eq!(done, total, "ends at the total");
    total
}

#[test]
fn glare_image_reports_every_evaluation_in_chunks_and_gives_the_same_image() {
    // x = 5e4 at 95° through 3.6°: ~4.9k angles, above the 4096-angle chunk, so the pass is
    // reported in at least two chunks
    let setup = ImageSetup::new(5e4, 95.0, Lens::HalfAngleDeg(3.6));
    let source = MieAmplitudes::new(5e4, Complex64::new(1.3317, 0.0), TermRule::default()).unwrap();
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    let tracked = glare_image_tracked(&setup, &source, &tracker).unwrap();
    let calls = calls.into_inner().unwrap();
    let total = check_calls(&calls);
    assert_eq!(total, tracked.amplitude_evaluations() as u64);
    let (_, first_rule, _) = initial_quadrature(&setup).unwrap();
    assert!(first_rule > 4096 && total >= first_rule as u64);
    // a chunk boundary strictly inside the first pass was reported
    assert!(calls.iter().any(|&(d, _)| d > 0 && d < first_rule as u64));
    // chunking changes nothing: every angle is summed on its own
    let plain = glare_image(&setup, &source).unwrap();
    assert_eq!(plain.intensity(), tracked.intensity());
    assert_eq!(
        plain.amplitude_evaluations(),
        tracked.amplitude_evaluations()
    );
}

fn small_drop(wavelength_nm: Option<f64>) -> ImageSphere {
    // 0.1 mm: x ≈ 500 at 632 nm keeps the spectral sum fast
    ImageSphere::Drop {
        diameter_mm: 0.1,
        wavelength_nm,
        medium: "water-iapws".into(),
        surrounding: "air".into(),
        temperature_c: 20.0,
    }
}

fn request(orders: Option<Vec<usize>>) -> ImageRequest {
    ImageRequest {
        theta_deg: 135.0,
        sphere: small_drop(Some(632.0)),
        lens: Lens::HalfAngleDeg(3.6),
        w: glare::glare::default_w_grid(),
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
fn an_image_with_orders_reports_the_mie_and_every_order_image() {
    let req = request(Some(vec![0, 2, 3]));
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    let r = compute_image_tracked(&req, &tracker).unwrap();
    let total = check_calls(&calls.into_inner().unwrap());
    // the Mie image plus three order images, each at least the first quadrature rule
    let q = r.quadrature_points as u64;
    assert!(total >= 4 * q, "total {total} < 4 × {q}");
    assert_eq!(r.intensity, compute_image(&req).unwrap().intensity);
}

#[test]
fn a_spectral_image_reports_every_wavelength() {
    let spd = SpectralCurve::from_csv_file(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/references/spectra/red_632.csv"
    )))
    .unwrap();
    let mut req = request(Some(vec![0, 2]));
    req.spectrum = Some(SpectrumRequest {
        spd,
        spd_source: "red_632.csv".into(),
        sensitivity: None,
        coherent: false,
        spectral_tolerance: 1e-2,
        max_wavelengths: 65,
    });
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    let r = compute_image_tracked(&req, &tracker).unwrap();
    let total = check_calls(&calls.into_inner().unwrap());
    // all parts' evaluations over every wavelength, plus the mid-band reference image
    assert!(total > r.amplitude_evaluations as u64);
    let wavelengths = r.spectral.as_ref().unwrap().wavelengths_nm.len();
    assert!(wavelengths >= 5, "{wavelengths} wavelengths");
}

#[test]
fn the_estimate_uses_the_first_quadrature_rule_and_scales_with_x_squared() {
    let given = |x: f64| ImageRequest {
        theta_deg: 95.0,
        sphere: ImageSphere::Given {
            x,
            m: Complex64::new(1.3317, 0.0),
            description: "given".into(),
        },
        ..request(None)
    };
    // x = 1e4 converges on its first rule: the estimate's points are the run's points
    let e = estimate(&given(1e4)).unwrap();
    let run = compute_image(&given(1e4)).unwrap();
    assert_eq!(e.quadrature_points, run.quadrature_points);
    assert_eq!(e.images, 1);
    assert_eq!(e.terms, glare::mie::wiscombe_terms(1e4));
    // angles ∝ x and terms ∝ x: 10× the size is ~100× the time once the x·angles term rules
    let big = estimate(&given(1e6)).unwrap();
    let ratio = big.estimated_s / estimate(&given(1e5)).unwrap().estimated_s;
    assert!((80.0..120.0).contains(&ratio), "ratio {ratio}");
    // the case of the issue (x = 1e6 at 95°, 97 440 angles) is announced (> 10 s)
    assert_eq!(big.quadrature_points, 97_440);
    assert!(big.estimated_s > 10.0);
    let refused = big.check_budget(10.0).unwrap_err().to_string();
    assert!(
        refused.contains("max-seconds") && refused.contains("smaller aperture"),
        "{refused}"
    );
    assert!(big.check_budget(1e6).is_ok());
}

#[test]
fn a_scene_reports_its_wave_images_and_a_go_only_scene_none() {
    use glare::study::plan::plan_scene;
    let mut scene = glare::scene::Scene::paper_rig();
    // a 50 µm drop keeps the images small (x ≈ 250)
    scene.droplet.diameter_mm = 0.05;
    scene.outputs.plots = false;
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    let result = plan_scene(&scene)
        .unwrap()
        .compute_tracked(&tracker)
        .unwrap();
    let total = check_calls(&calls.into_inner().unwrap());
    // two lights, two panels each, a Mie image and every imaged order per panel
    let panels: usize = result
        .lights
        .iter()
        .map(|l| l.wave.as_ref().unwrap().panels.len())
        .sum();
    assert_eq!(panels, 4);
    assert!(total >= 4 * 32, "total {total}");
    scene.outputs.images = false;
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    plan_scene(&scene)
        .unwrap()
        .compute_tracked(&tracker)
        .unwrap();
    assert!(
        calls.into_inner().unwrap().is_empty(),
        "GO only: no image work"
    );
}

#[test]
fn orders_wave_answer_reports_progress_and_matches_the_untracked_call() {
    use glare::geometry::{LightPosition, Side};
    use glare::go::GoOptions;
    use glare::study::orders::{orders_at_light, orders_at_light_tracked, WaveQuery};
    let options = GoOptions {
        pmax: 4,
        threshold: 1e-3,
        divergence_tolerance_deg: 0.1,
    };
    let query = WaveQuery {
        wavelength_nm: 632.0,
        diameter_mm: 0.05,
        half_aperture_deg: 3.6,
        medium: "water-iapws".into(),
        surrounding: "air".into(),
        temperature_c: 20.0,
        pmax: 2,
        threshold: 1e-3,
    };
    let m = 1.331_765_821_509_403;
    let light = LightPosition::new(95.0, 45.0, Side::Right).unwrap();
    let calls = Mutex::new(Vec::new());
    let tracker = Tracker::new(|d, t| calls.lock().unwrap().push((d, t)));
    let tracked = orders_at_light_tracked(
        m,
        &light,
        None,
        &options,
        String::new(),
        Some(&query),
        &tracker,
    )
    .unwrap();
    let total = check_calls(&calls.into_inner().unwrap());
    assert!(total > 0);
    let plain = orders_at_light(m, &light, None, &options, String::new(), Some(&query)).unwrap();
    let (a, b) = (tracked.wave.unwrap(), plain.wave.unwrap());
    assert_eq!(a.visible_orders, b.visible_orders);
    assert_eq!(a.orders.len(), b.orders.len());
}

#[test]
fn a_light_off_the_plane_is_estimated_at_its_scattering_angle() {
    use glare::geometry::{LightPosition, Side};
    use glare::study::image::estimate_light;
    let light = LightPosition {
        azimuth_deg: 95.0,
        elevation_deg: 45.0,
        side: Side::Right,
    };
    let theta_s = light.scattering_angle_deg();
    assert!((theta_s - 95.0).abs() > 1.0);
    let at_light = estimate_light(&light, &request(Some(vec![0, 1]))).unwrap();
    let at_theta = estimate(&ImageRequest {
        theta_deg: theta_s,
        ..request(Some(vec![0, 1]))
    })
    .unwrap();
    assert_eq!(at_light.estimated_s, at_theta.estimated_s);
    assert_eq!(at_light.quadrature_points, at_theta.quadrature_points);
}
