//! `glare orders` for a light of the 3D rig: the library call (`study::orders::orders_at_light`)
//! against the 2D cross-section, the closed form of Θ and ê, left/right symmetry, the cap, and the
//! CLI contract (`scattering_angle_deg`, `uv` on every glare point, `--plot-uv`, bad input).

use glare::geometry::{LightPosition, Side, SphericalCap};
use glare::go::{self, GoOptions};
use glare::study::orders::orders_at_light;
use serde_json::Value;
use std::process::Command;

const M: f64 = 1.331_765_821_509_403;

fn options() -> GoOptions {
    GoOptions {
        pmax: 10,
        threshold: 1e-3,
        divergence_tolerance_deg: 0.1,
    }
}

#[test]
fn elevation_zero_on_the_right_is_the_cross_section_exactly() {
    for theta in [0.0, 0.5, 30.0, 95.0, 137.9, 179.5, 180.0] {
        let light = LightPosition::new(theta, 0.0, Side::Right).unwrap();
        let r = orders_at_light(M, &light, None, &options(), String::new(), None).unwrap();
        let flat = go::glare_points(M, theta, &options()).unwrap();
        assert_eq!(r.placed.scattering_angle_deg, theta);
        assert_eq!(r.placed.glare_points.len(), flat.len());
        for (placed, g) in r.placed.glare_points.iter().zip(&flat) {
            assert_eq!(&placed.go, g, "θ = {theta}");
            // ê = (+1, 0): u = w, v = 0.
            assert_eq!(placed.uv, [g.w, 0.0], "θ = {theta}, p = {}", g.p);
        }
    }
}

#[test]
fn raised_light_scatters_at_the_closed_form_angle_along_its_trace() {
    for (theta, phi) in [
        (95.0, 45.0),
        (60.0, 10.0),
        (120.0, 50.0),
        (95.0, 89.9),
        (5.0, -30.0),
    ] {
        let light = LightPosition::new(theta, phi, Side::Right).unwrap();
        let r = orders_at_light(M, &light, None, &options(), String::new(), None).unwrap();
        // PHYSICS.md: cos Θ = cos θ cos Φ.
        let expect = (f64::cos(theta.to_radians()) * f64::cos(phi.to_radians()))
            .acos()
            .to_degrees();
        assert!((r.placed.scattering_angle_deg - expect).abs() < 1e-9);
        let e = r.placed.trace;
        assert!(((e[0] * e[0] + e[1] * e[1]).sqrt() - 1.0).abs() < 1e-12);
        let flat = go::glare_points(M, expect, &options()).unwrap();
        for (placed, g) in r.placed.glare_points.iter().zip(&flat) {
            assert!((placed.go.w - g.w).abs() < 1e-9);
            // (u, v) = w·ê.
            assert!((placed.uv[0] - g.w * e[0]).abs() < 1e-12);
            assert!((placed.uv[1] - g.w * e[1]).abs() < 1e-12);
        }
    }
}

#[test]
fn left_is_the_mirror_image_of_right() {
    for (theta, phi) in [(95.0, 45.0), (30.0, 20.0), (150.0, 0.0)] {
        let right = LightPosition::new(theta, phi, Side::Right).unwrap();
        let left = LightPosition::new(theta, phi, Side::Left).unwrap();
        let cap = SphericalCap::new(80.0).unwrap();
        let r = orders_at_light(M, &right, Some(&cap), &options(), String::new(), None).unwrap();
        let l = orders_at_light(M, &left, Some(&cap), &options(), String::new(), None).unwrap();
        assert_eq!(r.placed.scattering_angle_deg, l.placed.scattering_angle_deg);
        for (a, b) in r.placed.glare_points.iter().zip(&l.placed.glare_points) {
            assert!((a.uv[0] + b.uv[0]).abs() < 1e-12 && (a.uv[1] - b.uv[1]).abs() < 1e-12);
            assert_eq!(a.status, b.status);
        }
    }
}

#[test]
fn p0_point_of_the_paper_light_is_on_the_cap_down_to_the_receding_angle() {
    // Paper section 4.1: at θ = 95°, Φ = 45° the p = 0 point stays on the drop for γ down to
    // γ_r = 66° (sin Φ ≥ 2 sin(Θ/2) cos γ), and a flat Φ = 0 light loses it there.
    let light = LightPosition::new(95.0, 45.0, Side::Right).unwrap();
    let cap = SphericalCap::new(66.0).unwrap();
    let r = orders_at_light(M, &light, Some(&cap), &options(), String::new(), None).unwrap();
    assert!(r.placed.reflection().unwrap().go.visible);
    let flat = LightPosition::new(95.0, 0.0, Side::Right).unwrap();
    let r = orders_at_light(M, &flat, Some(&cap), &options(), String::new(), None).unwrap();
    assert!(!r.placed.reflection().unwrap().go.visible);
}

fn glare(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_glare"))
        .args(args)
        .output()
        .expect("run glare")
}

#[test]
fn cli_contract_scattering_angle_and_uv() {
    let out = glare(&[
        "orders",
        "--theta",
        "95",
        "--elevation",
        "45",
        "--side",
        "right",
        "--wavelength",
        "632",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let theta_s = v["scattering_angle_deg"].as_f64().unwrap();
    assert!((theta_s - 93.533_287).abs() < 1e-5, "{theta_s}");
    assert_eq!(v["theta_deg"].as_f64(), Some(95.0));
    let points = v["glare_points"].as_array().unwrap();
    assert!(!points.is_empty());
    for g in points {
        let uv = g["uv"].as_array().unwrap();
        assert_eq!(uv.len(), 2);
        let w = g["w"].as_f64().unwrap();
        let (u, vv) = (uv[0].as_f64().unwrap(), uv[1].as_f64().unwrap());
        assert!(((u * u + vv * vv).sqrt() - w.abs()).abs() < 1e-12);
    }
    // The right light's p = 0 point is up and to the right.
    let p0 = points.iter().find(|g| g["p"] == 0).unwrap();
    assert!(p0["uv"][0].as_f64().unwrap() > 0.0 && p0["uv"][1].as_f64().unwrap() > 0.0);
}

#[test]
fn cli_plot_uv_and_bad_input() {
    let dir = std::env::temp_dir().join(format!("glare-orders-uv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("uv.png");
    let out = glare(&[
        "orders",
        "--theta",
        "95",
        "--elevation",
        "45",
        "--side",
        "left",
        "--contact-angle",
        "66",
        "--wavelength",
        "532",
        "--plot-uv",
        png.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    for (flag, value, field) in [
        ("--elevation", "90.5", "elevation"),
        ("--side", "up", "side"),
        ("--contact-angle", "0", "contact-angle"),
        ("--contact-angle", "180", "contact-angle"),
    ] {
        let out = glare(&[
            "orders",
            "--theta",
            "95",
            "--wavelength",
            "632",
            flag,
            value,
        ]);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(field) && err.contains(value), "{err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
