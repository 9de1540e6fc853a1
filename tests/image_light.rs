//! `glare image` for a light of the 3D rig: the image is the one at the light's scattering angle
//! Θ (cos Θ = cos θ cos Φ), laid along the trace ê of its scattering plane; Φ = 0 on the right is
//! today's image exactly; left mirrors right; the CLI contract.

use glare::geometry::{LightPosition, Side};
use glare::glare::{w_grid, Lens, PeakCriteria};
use glare::study::image::{compute_image, compute_light_image, ImageRequest, ImageSphere};
use num_complex::Complex64;
use serde_json::Value;
use std::process::Command;

fn request(theta_deg: f64) -> ImageRequest {
    ImageRequest {
        theta_deg,
        sphere: ImageSphere::Given {
            x: 300.0,
            m: Complex64::new(1.3317, 0.0),
            description: "test sphere".into(),
        },
        lens: Lens::HalfAngleDeg(3.6),
        w: w_grid(-1.2, 1.2, 0.01).unwrap(),
        tolerance: 1e-6,
        orders: None,
        spectrum: None,
        peaks: PeakCriteria {
            relative_floor: 1e-3,
            min_separation: 0.05,
        },
    }
}

#[test]
fn horizontal_right_light_gives_todays_image() {
    for theta in [30.0, 95.0, 150.0] {
        let light = LightPosition::new(theta, 0.0, Side::Right).unwrap();
        let (image, placement) = compute_light_image(&light, &request(0.0)).unwrap();
        let flat = compute_image(&request(theta)).unwrap();
        assert_eq!(image.intensity, flat.intensity);
        assert_eq!(placement.scattering_angle_deg, theta);
        for (peak, uv) in image.peaks.iter().zip(&placement.peaks_uv) {
            assert_eq!(*uv, [peak.w, 0.0]);
        }
    }
}

#[test]
fn raised_light_images_at_its_scattering_angle_along_the_trace() {
    for (theta, phi, side) in [
        (95.0, 45.0, Side::Right),
        (95.0, 45.0, Side::Left),
        (60.0, -20.0, Side::Right),
    ] {
        let light = LightPosition::new(theta, phi, side).unwrap();
        let (image, placement) = compute_light_image(&light, &request(0.0)).unwrap();
        let expect = (f64::cos(theta.to_radians()) * f64::cos(phi.to_radians()))
            .acos()
            .to_degrees();
        assert!((placement.scattering_angle_deg - expect).abs() < 1e-9);
        let flat = compute_image(&request(placement.scattering_angle_deg)).unwrap();
        assert_eq!(image.intensity, flat.intensity);
        let e = placement.trace;
        assert!(!image.peaks.is_empty());
        for (peak, uv) in image.peaks.iter().zip(&placement.peaks_uv) {
            assert!((uv[0] - peak.w * e[0]).abs() < 1e-12 && (uv[1] - peak.w * e[1]).abs() < 1e-12);
        }
    }
    // Left mirrors right in u.
    let r = LightPosition::new(95.0, 45.0, Side::Right).unwrap();
    let l = LightPosition::new(95.0, 45.0, Side::Left).unwrap();
    let (_, pr) = compute_light_image(&r, &request(0.0)).unwrap();
    let (_, pl) = compute_light_image(&l, &request(0.0)).unwrap();
    for (a, b) in pr.peaks_uv.iter().zip(&pl.peaks_uv) {
        assert!((a[0] + b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
    }
}

#[test]
fn cli_image_elevation_and_side() {
    let out = Command::new(env!("CARGO_BIN_EXE_glare"))
        .args([
            "image",
            "--theta",
            "95",
            "--elevation",
            "45",
            "--side",
            "left",
            "--x",
            "300",
            "--m",
            "1.3317",
            "--w-range",
            "-1.2:1.2:0.01",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["theta_deg"].as_f64(), Some(95.0));
    assert!((v["scattering_angle_deg"].as_f64().unwrap() - 93.533_287).abs() < 1e-5);
    assert_eq!(v["side"], "left");
    for peak in v["peaks"].as_array().unwrap() {
        let w = peak["w"].as_f64().unwrap();
        let u = peak["uv"][0].as_f64().unwrap();
        // The left light's trace points left and up: u = w·ê_u with ê_u < 0.
        assert!(w == 0.0 || u.signum() == -w.signum());
    }
    let out = Command::new(env!("CARGO_BIN_EXE_glare"))
        .args([
            "image",
            "--theta",
            "95",
            "--elevation",
            "91",
            "--x",
            "300",
            "--m",
            "1.3317",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("elevation"));
}
