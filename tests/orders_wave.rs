//! The GO/wave comparison of `glare orders --wave` as library calls: the per-order glare images
//! (paper Eq. 4) next to the GO glare points at θ, for the paper's 2 mm drop at 632 nm.

use glare::go::{self, GoOptions};
use glare::study::orders::{wave_comparison, OrderComparison, WaveComparison, WaveQuery};

fn compare(theta: f64) -> (Vec<go::GlarePoint>, WaveComparison) {
    let rel = glare::scene::Media::resolve("water-iapws", "air", &[20.0])
        .unwrap()
        .relative_index(20.0, 632.0)
        .unwrap();
    let options = GoOptions {
        pmax: 7,
        ..GoOptions::default()
    };
    let points = go::glare_points(rel.m_relative.re, theta, &options).unwrap();
    let query = WaveQuery {
        wavelength_nm: 632.0,
        diameter_mm: 2.0,
        half_aperture_deg: 3.6,
        medium: "water-iapws".into(),
        surrounding: "air".into(),
        temperature_c: 20.0,
        pmax: 7,
        threshold: 1e-3,
    };
    let wave = wave_comparison(&query, theta, &points).unwrap();
    (points, wave)
}

fn order(w: &WaveComparison, p: usize) -> &OrderComparison {
    w.orders.iter().find(|o| o.p == p).unwrap()
}

#[test]
fn orders_are_ranked_by_their_image_peak() {
    let (_, wave) = compare(135.0);
    assert_eq!(wave.orders.len(), 8);
    for (i, o) in wave.orders.iter().enumerate() {
        assert_eq!(o.rank, i + 1);
        if i > 0 {
            assert!(o.peak_intensity <= wave.orders[i - 1].peak_intensity);
        }
    }
    assert_eq!(wave.half_aperture_deg, 3.6);
    assert!(glare::report::first_non_finite(&wave).is_none());
}

#[test]
fn near_the_p2_rainbow_the_image_sees_what_go_at_theta_misses() {
    // 135°: no p = 2 ray at θ (rainbow 137.7°), but the 3.6° window reaches 138.6°
    let (points, wave) = compare(135.0);
    assert!(points.iter().all(|g| g.p != 2));
    let p2 = order(&wave, 2);
    assert!(p2.visible && !p2.go_visible);
    assert_eq!(p2.rank, 1);
    // near the p = 2 rainbow's w = −sqrt((4 − n²)/3) ≈ −0.86 (paper Fig. 9e: −0.92 measured)
    assert!((-0.93..=-0.80).contains(&p2.peak_w), "{}", p2.peak_w);
    assert!(wave.differences.iter().any(|d| d.starts_with("p = 2:")));
    // p = 1 is beyond its edge ray (82.6°) in both
    assert!(!order(&wave, 1).visible);
    // p = 0 agrees: image peak near GO cos(θ/2)
    let p0 = order(&wave, 0);
    assert!(p0.go_visible);
    assert!((p0.peak_w - (67.5f64).to_radians().cos()).abs() < 0.03);
    assert!(p0.difference.is_none());
}

#[test]
fn at_the_rainbows_go_fails_and_the_image_does_not() {
    // 137.7°: 0.04° short of the IAPWS p = 2 rainbow (137.74°), GO has no p = 2 ray at all
    let (_, wave) = compare(137.7);
    let p2 = order(&wave, 2);
    assert!((p2.rainbow_in_window_deg.unwrap() - 137.7).abs() < 0.1);
    assert!(p2.visible);
    assert!(p2
        .difference
        .as_deref()
        .unwrap()
        .contains("rainbow at 137.7"));
    // 129.4°: just inside the p = 3 rainbow (129.43°): GO intensity flagged divergent
    let (_, wave) = compare(129.4);
    let p3 = order(&wave, 3);
    assert!(p3.go_divergent && p3.visible);
    let text = p3.difference.as_deref().unwrap();
    assert!(text.contains("diverges"), "{text}");
    assert!(p3.peak_intensity.is_finite());
}

#[test]
fn at_the_optimal_azimuth_p0_and_p3_coincide() {
    let (_, wave) = compare(96.5);
    assert_eq!(wave.visible_orders, vec![0, 3]);
    let (w0, w3) = (order(&wave, 0).peak_w, order(&wave, 3).peak_w);
    assert!((w0 - w3).abs() < 0.025, "{w0} {w3}");
    assert!(wave.differences.is_empty());
}
