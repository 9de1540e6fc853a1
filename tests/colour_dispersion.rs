//! Dispersion across an LED band (paper section 4.3): closed forms at the band ends, the p = 1
//! maximum by brute force, the paper's < 0.25° bound for its LEDs, bubbles, and bad bands.

mod colour_common;

use colour_common::spectra_dir;
use glare::medium::{model_by_name, relative_index, ConstantIndex};
use glare::spectrum::{band_dispersion, SpectralCurve};

fn water_air() -> (
    Box<dyn glare::medium::RefractiveIndex>,
    Box<dyn glare::medium::RefractiveIndex>,
) {
    (
        model_by_name("water-iapws", 20.0).unwrap(),
        model_by_name("air", 20.0).unwrap(),
    )
}

#[test]
fn band_ends_follow_the_closed_forms() {
    let (w, a) = water_air();
    let d = band_dispersion(w.as_ref(), a.as_ref(), (623.0, 641.0), 3, 9).unwrap();
    for (lambda, got_edge, got_opt) in [
        (
            623.0,
            d.edge_ray_p1_deg.at_lo,
            d.optimal_azimuth_deg.unwrap().at_lo,
        ),
        (
            641.0,
            d.edge_ray_p1_deg.at_hi,
            d.optimal_azimuth_deg.unwrap().at_hi,
        ),
    ] {
        let m = relative_index(w.as_ref(), a.as_ref(), lambda)
            .unwrap()
            .m_relative
            .re;
        // edge ray 2 arccos(1/m); optimal azimuth 2 arccos(m/2) (paper §4.1)
        assert!((got_edge - 2.0 * (1.0 / m).acos().to_degrees()).abs() < 1e-10);
        assert!((got_opt - 2.0 * (m / 2.0).acos().to_degrees()).abs() < 1e-10);
        // p = 2 rainbow: cos²τ = (4 − m²)/3, θ' = 2(τ − 2τ'), θ = 360° − θ' … reduced to 0..180
        let tau = ((4.0 - m * m) / 3.0).sqrt().acos();
        let taup = (tau.cos() / m).acos();
        let dev = 2.0 * (tau - 2.0 * taup);
        let theta = (dev.to_degrees().rem_euclid(360.0) - 360.0)
            .abs()
            .min(dev.to_degrees().rem_euclid(360.0));
        let p2 = d.rainbows_deg.iter().find(|r| r.p == 2).unwrap().theta_deg;
        let got = if lambda == 623.0 { p2.at_lo } else { p2.at_hi };
        assert!((got - theta).abs() < 1e-8, "{got} vs {theta}");
    }
    // water's n falls with λ across the band: spreads are the end differences
    assert!((d.m.spread - (d.m.at_lo - d.m.at_hi)).abs() < 1e-15);
    assert!(d.n_particle.at_lo > d.n_particle.at_hi);
}

#[test]
fn p1_maximum_dispersion_is_the_edge_ray_spread_and_matches_a_brute_force_scan() {
    let (w, a) = water_air();
    let d = band_dispersion(w.as_ref(), a.as_ref(), (442.5, 467.5), 2, 5).unwrap();
    assert!(d.p1_max_dispersion_tau_deg.abs() < 1e-12);
    assert!((d.p1_max_angular_dispersion_deg - d.edge_ray_p1_deg.spread).abs() < 1e-12);
    // brute force with the deviation formula 2(τ − τ'), cos τ = m cos τ' (paper Eqs. 1–2)
    let dev = |m: f64, tau: f64| 2.0 * (tau - (tau.cos() / m).acos());
    let mut best: f64 = 0.0;
    for j in 0..=20000 {
        let tau = (j as f64 / 20000.0) * std::f64::consts::FRAC_PI_2;
        best = best.max((dev(d.m.min, tau) - dev(d.m.max, tau)).abs().to_degrees());
    }
    assert!(
        (best - d.p1_max_angular_dispersion_deg).abs() < 1e-9,
        "{best}"
    );
}

#[test]
fn paper_bound_holds_for_its_led_bands() {
    // paper §4.3: < 0.25° for the p = 1 glare point over the LED spectra (half-maximum bands)
    let (w, a) = water_air();
    for f in ["blue_455.csv", "green_521.csv", "red_632.csv"] {
        let led = SpectralCurve::from_csv_file(&spectra_dir().join(f)).unwrap();
        let band = led.half_maximum_band();
        let (p, fwhm) = led.peak_and_fwhm();
        assert!((band.1 - band.0 - fwhm).abs() < 1e-12 && band.0 < p && p < band.1);
        let d = band_dispersion(w.as_ref(), a.as_ref(), band, 3, 17).unwrap();
        assert!(
            d.p1_max_angular_dispersion_deg < 0.25,
            "{f}: {}",
            d.p1_max_angular_dispersion_deg
        );
        assert!(d.p1_max_angular_dispersion_deg > 0.01);
        // the central 95 % of the power is a wider band than the half-maximum one
        let wide = led.power_band(0.95).unwrap();
        assert!(wide.0 < band.0 && wide.1 > band.1);
    }
}

#[test]
fn bubbles_zero_width_bands_and_bad_bands() {
    // an air bubble in water: m < 1, the p = 1 limit is the critical ray 2 arccos(m)
    let (w, a) = water_air();
    let d = band_dispersion(a.as_ref(), w.as_ref(), (620.0, 640.0), 3, 5).unwrap();
    assert!(d.m.max < 1.0 && d.rainbows_deg.is_empty());
    assert!((d.edge_ray_p1_deg.at_lo - 2.0 * d.m.at_lo.acos().to_degrees()).abs() < 1e-10);
    assert!(d.p1_max_angular_dispersion_deg.is_finite() && d.p1_max_angular_dispersion_deg > 0.0);
    // a monochromatic "band": every spread is exactly 0
    let d = band_dispersion(w.as_ref(), a.as_ref(), (632.0, 632.0), 7, 3).unwrap();
    assert_eq!(d.edge_ray_p1_deg.spread, 0.0);
    assert_eq!(d.p1_max_angular_dispersion_deg, 0.0);
    assert!(d.rainbows_deg.iter().all(|r| r.theta_deg.spread == 0.0));
    // m crossing 1 inside the band, reversed bands, too few samples, a model's range
    let n1 = ConstantIndex { n: 1.0, k: 0.0 };
    assert!(band_dispersion(&n1, &n1, (600.0, 610.0), 2, 3).is_err());
    assert!(band_dispersion(w.as_ref(), a.as_ref(), (640.0, 620.0), 2, 3).is_err());
    assert!(band_dispersion(w.as_ref(), a.as_ref(), (620.0, 640.0), 2, 1).is_err());
    let e = band_dispersion(w.as_ref(), a.as_ref(), (100.0, 120.0), 2, 3)
        .unwrap_err()
        .to_string();
    assert!(e.contains("water"), "{e}");
}
