//! The 3D rig (`glare::rig`): glare points on the image plane, ray paths and cap status against
//! independent ray tracing and brute-force searches, symmetry, Φ = 0 unchanged, the closed forms
//! of the rig geometry, placement and alignment sensitivity, and bad input.

use glare::geometry::{LightPosition, Side, SphericalCap, Vec3};
use glare::go::{self, GoOptions};
use glare::rig::{self, DropStatus, PlacementOptions};
use glare::scene::Scene;

const WATER_RED: f64 = 1.3317;

fn light(theta: f64, phi: f64, side: Side) -> LightPosition {
    LightPosition::new(theta, phi, side).unwrap()
}

fn options(pmax: u32) -> GoOptions {
    GoOptions {
        pmax,
        ..GoOptions::default()
    }
}

fn v3(p: [f64; 3]) -> Vec3 {
    Vec3::new(p[0], p[1], p[2])
}

// ---------------------------------------------------------------------------------------------
// An independent 3D ray tracer: vector Snell's law and reflection on the unit sphere, with an
// optional substrate plane z = z0 that truncates it.

/// Refraction of unit direction `d` at unit normal `n` (pointing against `d`), index ratio
/// `eta` = n_from / n_to; `None` for total internal reflection.
fn refract(d: Vec3, n: Vec3, eta: f64) -> Option<Vec3> {
    let cos_i = -d.dot(&n);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    (k >= 0.0).then(|| d * eta + n * (eta * cos_i - k.sqrt()))
}

fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    d - n * (2.0 * d.dot(&n))
}

/// First intersection t > eps of the line x + t d with the unit sphere.
fn hit_sphere(x: Vec3, d: Vec3) -> Option<f64> {
    let b = x.dot(&d);
    let c = x.norm_squared() - 1.0;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    [-b - s, -b + s].into_iter().find(|&t| t > 1e-9)
}

#[derive(Debug, PartialEq)]
enum Traced {
    /// Reached the camera side; the surface points and the outgoing direction.
    Out(Vec<Vec3>, Vec3),
    /// Met the substrate plane before the drop (outside it).
    SubstrateOutside,
    /// Entered the drop but a chord inside met the substrate plane.
    SubstrateInside,
    Missed,
}

/// Traces a ray from `start` along `d` through p chords of a sphere of index m (p = 0: the
/// external reflection), truncated at z = z0 when given.
fn trace(start: Vec3, d: Vec3, m: f64, p: u32, z0: Option<f64>) -> Traced {
    let Some(t) = hit_sphere(start, d) else {
        return Traced::Missed;
    };
    if let Some(z0) = z0 {
        if d.z < 0.0 {
            let t_plane = (z0 - start.z) / d.z;
            if t_plane > 0.0 && t_plane < t {
                return Traced::SubstrateOutside;
            }
        }
        if (start + d * t).z < z0 {
            // The sphere is not there: the line reaches the plane (from above) outside the drop.
            return Traced::SubstrateOutside;
        }
    }
    let mut x = start + d * t;
    let mut points = vec![x];
    if p == 0 {
        return Traced::Out(points, reflect(d, x));
    }
    let Some(mut dir) = refract(d, x, 1.0 / m) else {
        return Traced::Missed;
    };
    for j in 1..=p {
        let t = -2.0 * x.dot(&dir);
        if let Some(z0) = z0 {
            if dir.z < 0.0 && (z0 - x.z) / dir.z < t - 1e-12 {
                return Traced::SubstrateInside;
            }
        }
        // Back onto the sphere: an unnormalised normal would feed rounding back exponentially.
        x = (x + dir * t).normalize();
        points.push(x);
        if j < p {
            dir = reflect(dir, x).normalize();
        } else {
            match refract(dir, -x, m) {
                Some(out) => dir = out,
                None => return Traced::Missed,
            }
        }
    }
    Traced::Out(points, dir)
}

// ---------------------------------------------------------------------------------------------

#[test]
fn p0_position_matches_brute_force_search_over_the_sphere() {
    for &(theta, phi, side) in &[
        (95.0, 45.0, Side::Right),
        (96.5, 39.9, Side::Left),
        (130.0, 20.0, Side::Right),
        (60.0, 70.0, Side::Left),
        (170.0, 5.0, Side::Right),
        (10.0, 3.0, Side::Right),
    ] {
        let l = light(theta, phi, side);
        let d = l.propagation();
        let c = Vec3::x();
        // Misfit of the reflection at normal n(polar, azimuth) into the camera direction.
        let misfit = |a: f64, b: f64| {
            let n = Vec3::new(a.sin() * b.cos(), a.sin() * b.sin(), a.cos());
            if n.dot(&d) >= 0.0 {
                return f64::INFINITY;
            }
            (reflect(d, n) - c).norm()
        };
        let (mut best_a, mut best_b, mut best) = (0.0, 0.0, f64::INFINITY);
        let steps = 360;
        for i in 0..=steps {
            for j in 0..(2 * steps) {
                let a = std::f64::consts::PI * i as f64 / steps as f64;
                let b = std::f64::consts::PI * j as f64 / steps as f64;
                let f = misfit(a, b);
                if f < best {
                    (best_a, best_b, best) = (a, b, f);
                }
            }
        }
        // Refine by shrinking local grids.
        let mut h = std::f64::consts::PI / steps as f64;
        for _ in 0..60 {
            let (ca, cb) = (best_a, best_b);
            for i in -4..=4 {
                for j in -4..=4 {
                    let (a, b) = (ca + h * i as f64 / 4.0, cb + h * j as f64 / 4.0);
                    let f = misfit(a, b);
                    if f < best {
                        (best_a, best_b, best) = (a, b, f);
                    }
                }
            }
            h *= 0.6;
        }
        assert!(best < 1e-10, "search did not converge: {best}");
        let n = Vec3::new(
            best_a.sin() * best_b.cos(),
            best_a.sin() * best_b.sin(),
            best_a.cos(),
        );
        let points = rig::glare_points(WATER_RED, &l, None, &options(0)).unwrap();
        let p0 = points.reflection().unwrap();
        assert!(
            (p0.uv[0] - n.y).abs() < 1e-8 && (p0.uv[1] - n.z).abs() < 1e-8,
            "θ = {theta}, Φ = {phi}: rig {:?}, search ({}, {})",
            p0.uv,
            n.y,
            n.z
        );
        assert!((v3(p0.path[0]) - n).norm() < 1e-8);
        // |uv| = cos(Θ/2), n_z = sin Φ / (2 sin(Θ/2)) (PHYSICS, "Rig geometry").
        let half = 0.5 * l.scattering_angle_rad();
        assert!((p0.uv[0].hypot(p0.uv[1]) - half.cos()).abs() < 1e-12);
        assert!((p0.uv[1] - phi.to_radians().sin() / (2.0 * half.sin())).abs() < 1e-12);
    }
}

#[test]
fn ray_paths_match_an_independent_3d_trace() {
    let mut checked = 0;
    for &m in &[WATER_RED, 1.3358, 1.5, 0.75] {
        for &(theta, phi, side) in &[
            (95.0, 45.0, Side::Right),
            (135.0, 30.0, Side::Left),
            (40.0, 10.0, Side::Right),
            (150.0, 0.0, Side::Left),
            (120.0, 60.0, Side::Right),
        ] {
            let l = light(theta, phi, side);
            let d = l.propagation();
            let points = rig::glare_points(m, &l, None, &options(7)).unwrap();
            for g in &points.glare_points {
                // Grazing rays are ill-conditioned for any tracer; skip the last 0.5°.
                if g.go.tau_deg < 0.5 {
                    continue;
                }
                let entry = v3(g.path[0]);
                let start = entry - d * 5.0;
                let Traced::Out(traced, out) = trace(start, d, m, g.go.p, None) else {
                    panic!("m = {m}, θ = {theta}: p = {} ray lost", g.go.p);
                };
                assert_eq!(traced.len(), g.path.len());
                for (a, b) in traced.iter().zip(&g.path) {
                    assert!(
                        (a - v3(*b)).norm() < 1e-8,
                        "m = {m}, θ = {theta}, Φ = {phi}, p = {}: traced {a:?} vs {b:?}",
                        g.go.p
                    );
                }
                assert!(
                    (out - Vec3::x()).norm() < 1e-8,
                    "p = {} leaves along {out:?}",
                    g.go.p
                );
                // The exit point is what the camera sees at (u, v).
                let exit = traced.last().unwrap();
                assert!((exit.y - g.uv[0]).abs() < 1e-8 && (exit.z - g.uv[1]).abs() < 1e-8);
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "only {checked} rays checked");
}

/// Forward trace of a dense bundle of parallel rays through a truncated sphere: for every order
/// p, the rays that leave within `tol` of the camera direction, with where they leave and whether
/// the substrate took them.
fn bundle(light: &LightPosition, m: f64, pmax: u32, z0: f64) -> Vec<(u32, Vec3, Traced)> {
    let d = light.propagation();
    let e1 = d.cross(&Vec3::z()).try_normalize(1e-9).unwrap_or(Vec3::y());
    let e2 = d.cross(&e1);
    let n = 700;
    let tol = 1.2f64.to_radians();
    let mut out = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let a = -1.0 + 2.0 * (i as f64 + 0.5) / n as f64;
            let b = -1.0 + 2.0 * (j as f64 + 0.5) / n as f64;
            if a * a + b * b >= 1.0 {
                continue;
            }
            let start = e1 * a + e2 * b - d * 5.0;
            for p in 0..=pmax {
                // Where the ray would go without the substrate, and what the substrate does.
                let Traced::Out(points, dir) = trace(start, d, m, p, None) else {
                    continue;
                };
                if (dir - Vec3::x()).norm() > tol {
                    continue;
                }
                let exit = *points.last().unwrap();
                out.push((p, exit, trace(start, d, m, p, Some(z0))));
            }
        }
    }
    out
}

#[test]
fn cap_status_matches_ray_tracing_through_a_truncated_sphere() {
    let mut decided = [0usize; 3];
    for &(theta, phi, gamma, m) in &[
        (96.5, 40.0, 80.0, WATER_RED),
        (96.5, 20.0, 66.0, WATER_RED),
        (135.0, 30.0, 80.0, WATER_RED),
        (125.0, 45.0, 100.0, WATER_RED),
        (150.0, 15.0, 120.0, 1.5),
    ] {
        let l = light(theta, phi, Side::Right);
        let cap = SphericalCap::new(gamma).unwrap();
        let z0 = cap.substrate_z();
        let points = rig::glare_points(m, &l, Some(&cap), &options(4)).unwrap();
        let rays = bundle(&l, m, 4, z0);
        for g in &points.glare_points {
            let path: Vec<Vec3> = g.path.iter().map(|p| v3(*p)).collect();
            // Only points clear of the contact line by a margin the bundle resolves.
            if path.iter().any(|x| (x.z - z0).abs() < 0.08) || g.go.tau_deg < 2.0 {
                continue;
            }
            let exit = *path.last().unwrap();
            let near: Vec<&Traced> = rays
                .iter()
                .filter(|(p, x, _)| *p == g.go.p && (x - exit).norm() < 0.05)
                .map(|(_, _, t)| t)
                .collect();
            assert!(
                !near.is_empty(),
                "θ = {theta}, γ = {gamma}: no traced p = {} ray near {exit:?}",
                g.go.p
            );
            let expect = |t: &Traced| match g.status {
                DropStatus::OnDrop => matches!(t, Traced::Out(..)),
                DropStatus::OffCap => matches!(t, Traced::SubstrateOutside),
                DropStatus::Substrate => matches!(t, Traced::SubstrateInside),
            };
            assert!(
                near.iter().all(|t| expect(t)),
                "θ = {theta}, Φ = {phi}, γ = {gamma}: p = {} is {:?} in the rig, traced {:?}",
                g.go.p,
                g.status,
                near.iter().find(|t| !expect(t))
            );
            decided[g.status as usize] += 1;
        }
    }
    // Every status was exercised.
    assert!(decided.iter().all(|&n| n > 0), "{decided:?}");
}

#[test]
fn left_and_right_are_mirror_images() {
    for &(theta, phi) in &[(95.0, 45.0), (137.0, 20.0), (60.0, 75.0), (150.0, 0.0)] {
        let cap = SphericalCap::new(80.0).unwrap();
        let right = rig::glare_points(
            WATER_RED,
            &light(theta, phi, Side::Right),
            Some(&cap),
            &options(8),
        )
        .unwrap();
        let left = rig::glare_points(
            WATER_RED,
            &light(theta, phi, Side::Left),
            Some(&cap),
            &options(8),
        )
        .unwrap();
        assert_eq!(right.scattering_angle_deg, left.scattering_angle_deg);
        assert_eq!(right.trace[0], -left.trace[0]);
        assert_eq!(right.trace[1], left.trace[1]);
        assert_eq!(right.glare_points.len(), left.glare_points.len());
        for (r, l) in right.glare_points.iter().zip(&left.glare_points) {
            assert_eq!(r.go, l.go);
            assert_eq!(r.status, l.status);
            assert!((r.uv[0] + l.uv[0]).abs() < 1e-15 && (r.uv[1] - l.uv[1]).abs() < 1e-15);
            for (a, b) in r.path.iter().zip(&l.path) {
                assert!((a[0] - b[0]).abs() < 1e-14);
                assert!((a[1] + b[1]).abs() < 1e-14);
                assert!((a[2] - b[2]).abs() < 1e-14);
            }
        }
    }
}

#[test]
fn horizontal_lights_give_todays_numbers_exactly() {
    for &theta in &[0.0, 30.0, 82.0, 95.0, 96.5, 129.43, 137.74, 145.0, 180.0] {
        for side in [Side::Right, Side::Left] {
            let l = light(theta, 0.0, side);
            let flat = go::glare_points(WATER_RED, theta, &options(10)).unwrap();
            let placed = rig::glare_points(WATER_RED, &l, None, &options(10)).unwrap();
            assert_eq!(placed.scattering_angle_deg, theta);
            assert_eq!(placed.glare_points.len(), flat.len());
            assert_eq!(placed.trace, [side.sign(), 0.0]);
            for (g, f) in placed.glare_points.iter().zip(&flat) {
                assert_eq!(&g.go, f, "θ = {theta}");
                assert_eq!(g.go_visible, f.visible);
                assert_eq!(g.status, DropStatus::OnDrop);
                assert_eq!(g.uv, [side.sign() * f.w, 0.0]);
            }
        }
    }
}

#[test]
fn sessile_cap_statuses_follow_the_closed_forms() {
    // p = 0 on a cap iff n_z = sin Φ / (2 sin(Θ/2)) ≥ cos γ.
    for &(theta, phi) in &[
        (95.0, 45.0),
        (95.0, 30.0),
        (96.5, 37.0),
        (96.5, 38.0),
        (120.0, 10.0),
    ] {
        let l = light(theta, phi, Side::Right);
        let nz = phi.to_radians().sin() / (2.0 * (0.5 * l.scattering_angle_rad()).sin());
        for gamma in [1.0, 30.0, 61.0, 66.0, 70.0, 80.0, 90.0, 130.0, 179.0] {
            let cap = SphericalCap::new(gamma).unwrap();
            let pts = rig::glare_points(WATER_RED, &l, Some(&cap), &options(3)).unwrap();
            let on = pts.reflection().unwrap().status == DropStatus::OnDrop;
            assert_eq!(
                on,
                nz >= gamma.to_radians().cos(),
                "θ {theta} Φ {phi} γ {gamma}"
            );
            assert_eq!(pts.contact_angle_deg, Some(gamma));
        }
    }
    // A light below the substrate plane reaches a sessile drop only through the substrate.
    let cap = SphericalCap::new(80.0).unwrap();
    let below = rig::glare_points(
        WATER_RED,
        &light(95.0, -10.0, Side::Right),
        Some(&cap),
        &options(3),
    )
    .unwrap();
    assert!(below
        .glare_points
        .iter()
        .all(|g| g.status == DropStatus::Substrate && !g.go.visible));
    // The paper (section 4.1): at Φ > 0 on a sessile drop the refracted orders meet the
    // substrate: at θ = 150°, Φ = 20°, γ = 80° both p = 2 points GO sees are lost to it, and at
    // θ = 100°, Φ = 20° so is the p = 3 point beside p = 0.
    for (theta, p) in [(150.0, 2), (100.0, 3)] {
        let pts = rig::glare_points(
            WATER_RED,
            &light(theta, 20.0, Side::Right),
            Some(&cap),
            &options(4),
        )
        .unwrap();
        let lost: Vec<_> = pts
            .glare_points
            .iter()
            .filter(|g| g.go.p == p && g.go_visible)
            .collect();
        assert!(!lost.is_empty());
        assert!(lost
            .iter()
            .all(|g| g.status == DropStatus::Substrate && !g.go.visible));
        assert_eq!(pts.visible_orders(), vec![0]);
    }
}

#[test]
fn elevation_closed_forms() {
    // Φ_min: sin Φ = 2 sin(Θ/2) cos γ_r (PHYSICS, "Rig geometry").
    for &(theta_s, gr) in &[
        (96.5, 66.0),
        (96.22, 66.0),
        (120.0, 70.0),
        (60.0, 40.0),
        (96.5, 100.0),
    ] {
        let expect = (2.0 * (0.5 * f64::to_radians(theta_s)).sin() * f64::to_radians(gr).cos())
            .asin()
            .to_degrees();
        let got = rig::elevation_min_deg(theta_s, gr).unwrap().unwrap();
        assert!((got - expect).abs() < 1e-12, "{got} vs {expect}");
        // At Φ_min with the azimuth keeping Θ, the p = 0 normal sits exactly on the γ_r circle.
        let az = glare::geometry::azimuth_for_scattering_angle(theta_s, got.max(0.0)).unwrap();
        let l = light(az, got.max(0.0), Side::Left);
        assert!((l.scattering_angle_deg() - theta_s).abs() < 1e-9);
        if got >= 0.0 {
            let nz = l.reflection_normal().unwrap().z;
            assert!((nz - gr.to_radians().cos()).abs() < 1e-12);
        }
    }
    // No elevation can hold the p = 0 point on a drop of contact angle below Θ/2.
    assert_eq!(rig::elevation_min_deg(96.5, 48.0).unwrap(), None);
    assert!(rig::elevation_min_deg(96.5, 48.5).unwrap().is_some());
    for theta in [5.0, 60.0, 96.5, 150.0] {
        for phi in [0.0, 30.0, 60.0, 89.0] {
            let l = light(theta, phi, Side::Right);
            let gamma_min = l.reflection_normal().unwrap().z.acos().to_degrees();
            assert!(gamma_min >= 0.5 * l.scattering_angle_deg() - 1e-9);
        }
    }
}

/// The default scene is the paper's sessile drop with the experiment's lights.
fn paper_scene() -> Scene {
    let scene = Scene::paper_rig();
    assert_eq!(scene.droplet.contact_angle_deg, Some(80.0));
    assert_eq!(scene.droplet.receding_contact_angle_deg, Some(66.0));
    for (l, side) in scene.lights.iter().zip([Side::Right, Side::Left]) {
        assert_eq!((l.azimuth_deg, l.elevation_deg, l.side), (95.0, 45.0, side));
    }
    scene
}

#[test]
fn recommendation_for_the_papers_sessile_drop() {
    let scene = paper_scene();
    let rec = rig::recommend(&scene).unwrap();
    assert_eq!(rec.lights.len(), 2);
    assert_eq!(rec.paper_rule_elevation_deg, Some(24.0));
    for l in &rec.lights {
        let theta_s = l.scattering_angle_deg;
        assert!((theta_s - if l.name == "red" { 96.50 } else { 96.22 }).abs() < 0.01);
        let phi_min = l.elevation_min_deg.unwrap();
        let expect = (2.0 * (0.5 * theta_s.to_radians()).sin() * 66f64.to_radians().cos())
            .asin()
            .to_degrees();
        assert!((phi_min - expect).abs() < 1e-9);
        assert!((37.0..38.0).contains(&phi_min), "{phi_min}");
        // Recommended: above Φ_min, and the whole ±2° box keeps p = 0 on the drop down to γ_r,
        // checked on a denser grid than the library's; 0.01° lower it no longer does.
        let phi = l.elevation_deg.unwrap();
        let az = l.azimuth_deg.unwrap();
        assert!(phi > phi_min && phi < phi_min + 4.0);
        let cos_theta = az.to_radians().cos() * phi.to_radians().cos();
        assert!((cos_theta - theta_s.to_radians().cos()).abs() < 1e-12);
        let worst = |phi: f64| {
            let az = glare::geometry::azimuth_for_scattering_angle(theta_s, phi).unwrap();
            let mut worst: f64 = 0.0;
            for i in 0..=80 {
                for j in 0..=80 {
                    let l = light(
                        az - 2.0 + i as f64 / 20.0,
                        phi - 2.0 + j as f64 / 20.0,
                        l.side,
                    );
                    worst = worst.max(l.reflection_normal().unwrap().z.acos().to_degrees());
                }
            }
            worst
        };
        assert!(worst(phi) <= 66.0 + 1e-6, "{}", worst(phi));
        assert!(worst(phi - 0.01) > 66.0);
        let t = l.tolerance.as_ref().unwrap();
        assert!(t.p0_on_drop_throughout);
        assert!(
            t.scattering_angle_range_deg[0] < theta_s && t.scattering_angle_range_deg[1] > theta_s
        );
        // Separation of red (right) and green (left) p = 0 points, drop radii and pixels.
        let sep = l.separation_radii.unwrap();
        assert!((0.9..1.2).contains(&sep), "{sep}");
        let px = l.separation_px.unwrap();
        let camera = scene.camera.pinhole().unwrap();
        assert!((px - sep * camera.pixels_per_mm()).abs() < 1e-9 * px);
        // The separation shrinks with elevation; p = 0 visibility improves with it.
        let curve = &l.elevation_curve;
        assert_eq!(curve.first().unwrap().elevation_deg, 0.0);
        assert_eq!(curve.last().unwrap().elevation_deg, 60.0);
        assert!(curve
            .windows(2)
            .all(|w| w[1].separation_radii < w[0].separation_radii));
        assert!(curve
            .windows(2)
            .all(|w| w[1].min_contact_angle_deg < w[0].min_contact_angle_deg));
        for s in curve {
            assert_eq!(s.p0_on_drop_receding, s.elevation_deg >= phi_min);
        }
        // The p = 0 point is visible at the recommendation; at Θ_opt it is the only order
        // (p = 3 coalesces with it, the paper's optimum), also everywhere in the box.
        let points = l.recommended_glare_points.as_ref().unwrap();
        assert!(points.reflection().unwrap().go.visible);
        assert_eq!(
            l.partner.as_deref(),
            Some(if l.name == "red" { "green" } else { "red" })
        );
        // As the scene has it (θ = 95°, Φ = 45°): on the drop down to about 61°.
        assert!(
            (l.current.min_contact_angle_deg - 60.97).abs() < 0.05,
            "{}",
            l.current.min_contact_angle_deg
        );
        assert!(l.current.p0_on_drop_receding);
    }
    // The paper's tested elevations at θ = 95°: 30° fails, 45° passes.
    let check = |phi: f64| {
        rec.paper_checks
            .iter()
            .find(|c| c.elevation_deg == phi)
            .unwrap()
            .p0_on_drop_receding
    };
    assert_eq!(check(30.0), Some(false));
    assert_eq!(check(45.0), Some(true));
    assert_eq!(check(50.0), Some(true));
    let text = rec.reasoning.join(" ");
    assert!(
        text.contains("90° − γ_r = 24°") && text.contains("45°"),
        "{text}"
    );
    let md = rig::report::markdown(&rec, "##", &[]);
    assert!(md.contains("Placement of the lights") && md.contains("alignment sensitivity"));
    let json = serde_json::to_value(&rec).unwrap();
    for key in [
        "name",
        "scattering_angle_deg",
        "elevation_min_deg",
        "elevation_deg",
        "azimuth_deg",
        "separation_radii",
        "tolerance",
    ] {
        assert!(!json["lights"][0][key].is_null(), "{key}");
    }
}

#[test]
fn free_sphere_and_impossible_drops() {
    let mut scene = Scene::paper_rig();
    scene.droplet.contact_angle_deg = None;
    scene.droplet.receding_contact_angle_deg = None;
    for l in &mut scene.lights {
        l.side = Side::Right;
    }
    let rec = rig::recommend(&scene).unwrap();
    for l in &rec.lights {
        assert_eq!(l.elevation_min_deg, None);
        assert_eq!(l.elevation_deg, Some(0.0));
        let sep = l.separation_radii.unwrap();
        // Red and green both on the right: the partner is the mirror image.
        assert!((sep - 2.0 * (0.5 * l.scattering_angle_deg.to_radians()).cos()).abs() < 1e-12);
    }
    // Hydrophilic: γ_r below Θ/2 cannot be held at any elevation; reported, not invented.
    let mut wet = paper_scene();
    wet.droplet.contact_angle_deg = Some(60.0);
    wet.droplet.receding_contact_angle_deg = Some(30.0);
    let rec = rig::recommend(&wet).unwrap();
    for l in &rec.lights {
        assert_eq!(l.elevation_min_deg, None);
        assert_eq!(l.elevation_deg, None);
        assert!(l.notes.iter().any(|n| n.contains("Θ/2")), "{:?}", l.notes);
    }
    // Very high contact angles: any elevation ≥ 0 works.
    let mut beads = paper_scene();
    beads.droplet.contact_angle_deg = Some(179.0);
    beads.droplet.receding_contact_angle_deg = Some(150.0);
    let rec = rig::recommend(&beads).unwrap();
    for l in &rec.lights {
        assert_eq!(l.elevation_min_deg, Some(0.0));
        assert_eq!(l.elevation_deg, Some(0.0));
    }
    // Nearly flat drops, γ → 0.
    let mut flat = paper_scene();
    flat.droplet.contact_angle_deg = Some(1.0);
    flat.droplet.receding_contact_angle_deg = Some(0.5);
    let rec = rig::recommend(&flat).unwrap();
    assert!(rec.lights.iter().all(|l| l.elevation_deg.is_none()));
}

#[test]
fn position_sensitivity_matches_finite_differences() {
    let cap = SphericalCap::new(80.0).unwrap();
    for &(theta, phi, side) in &[
        (98.6, 39.9, Side::Right),
        (135.0, 20.0, Side::Left),
        (120.0, 25.0, Side::Right),
        (150.0, 1.0, Side::Right),
    ] {
        let l = light(theta, phi, side);
        // The last case on a free sphere: p = 2 and its neighbours visible too.
        let cap = (phi > 2.0).then_some(cap);
        let cap = cap.as_ref();
        let at = rig::glare_points(WATER_RED, &l, cap, &options(6)).unwrap();
        let sens = rig::alignment_sensitivity(WATER_RED, &at, cap, &options(6), None).unwrap();
        assert!(!sens.is_empty());
        let h = 1e-4;
        let moved = |da: f64, de: f64| {
            rig::glare_points(
                WATER_RED,
                &light(theta + da, phi + de, side),
                cap,
                &options(6),
            )
            .unwrap()
        };
        let (ap, am, ep, em) = (moved(h, 0.0), moved(-h, 0.0), moved(0.0, h), moved(0.0, -h));
        for s in &sens {
            let find = |set: &rig::RigGlarePoints| {
                set.glare_points
                    .iter()
                    .filter(|g| (g.go.p, g.go.q, g.go.k) == (s.p, s.q, s.k))
                    .min_by(|a, b| (a.go.w - s.w).abs().total_cmp(&(b.go.w - s.w).abs()))
                    .unwrap()
                    .uv
            };
            for c in 0..2 {
                let fd_theta = (find(&ap)[c] - find(&am)[c]) / (2.0 * h);
                let fd_phi = (find(&ep)[c] - find(&em)[c]) / (2.0 * h);
                assert!(
                    (fd_theta - s.duv_dazimuth_per_deg[c]).abs() < 1e-6,
                    "p = {} ∂/∂θ[{c}]: {fd_theta} vs {}",
                    s.p,
                    s.duv_dazimuth_per_deg[c]
                );
                assert!(
                    (fd_phi - s.duv_delevation_per_deg[c]).abs() < 1e-6,
                    "p = {} ∂/∂Φ[{c}]: {fd_phi} vs {}",
                    s.p,
                    s.duv_delevation_per_deg[c]
                );
            }
        }
    }
    // The paper (section 5): at low elevation an elevation error hardly moves the p = 0 point
    // sideways; at high elevation it does.
    let du_dphi = |phi: f64| {
        let l = light(96.5, phi, Side::Right);
        let at = rig::glare_points(WATER_RED, &l, None, &options(0)).unwrap();
        rig::alignment_sensitivity(WATER_RED, &at, None, &options(0), None).unwrap()[0]
            .duv_delevation_per_deg[0]
            .abs()
    };
    assert!(du_dphi(0.0) < 1e-12 && du_dphi(45.0) > 20.0 * du_dphi(1.0));
}

#[test]
fn extreme_lights_and_caps_stay_finite() {
    for &(theta, phi) in &[
        (0.0, 0.0),
        (180.0, 0.0),
        (1e-7, 0.0),
        (179.9999, 0.0),
        (0.0, 89.9999),
        (95.0, 90.0),
        (95.0, -90.0),
        (180.0, 45.0),
        (0.0, 1e-9),
    ] {
        for gamma in [None, Some(1e-6), Some(90.0), Some(179.999)] {
            let cap = gamma.map(|g| SphericalCap::new(g).unwrap());
            let l = light(theta, phi, Side::Left);
            let pts = rig::glare_points(1.3317, &l, cap.as_ref(), &options(10)).unwrap();
            for g in &pts.glare_points {
                assert!(g.uv.iter().all(|v| v.is_finite()), "θ {theta} Φ {phi}");
                assert!(g.path.iter().flatten().all(|v| v.is_finite()));
                assert!(g.uv[0].hypot(g.uv[1]) <= 1.0 + 1e-12);
            }
            let sens =
                rig::alignment_sensitivity(1.3317, &pts, cap.as_ref(), &options(10), Some(100.0))
                    .unwrap();
            for s in sens {
                assert!(s.duv_dazimuth_per_deg.iter().all(|v| v.is_finite()));
                assert!(s.duv_delevation_per_deg.iter().all(|v| v.is_finite()));
            }
        }
    }
    let mut scene = paper_scene();
    for (phi, theta) in [(89.0, 95.0), (0.0, 180.0), (0.0, 0.0)] {
        scene.lights[0].elevation_deg = phi;
        scene.lights[0].azimuth_deg = theta;
        let rec = rig::recommend(&scene).unwrap();
        let json = serde_json::to_string(&rec).unwrap();
        assert!(!json.contains("NaN") && !json.contains("inf"));
    }
}

#[test]
fn bad_input_names_the_field() {
    let base = paper_scene().to_toml();
    let msg = |text: String| Scene::from_toml(&text, "s.toml").unwrap_err().to_string();
    let m = msg(base.replacen("elevation_deg = 45.0", "elevation_deg = 91.0", 1));
    assert!(
        m.contains("lights[0].elevation_deg") && m.contains("91"),
        "{m}"
    );
    let m = msg(base.replacen("elevation_deg = 45.0", "elevation_deg = -90.5", 1));
    assert!(m.contains("elevation_deg") && m.contains("-90.5"), "{m}");
    let m = msg(base.replace("contact_angle_deg = 80.0", "contact_angle_deg = 180.0"));
    assert!(
        m.contains("droplet.contact_angle_deg") && m.contains("(0, 180)"),
        "{m}"
    );
    let m = msg(base.replace("contact_angle_deg = 80.0", "contact_angle_deg = 0.0"));
    assert!(m.contains("droplet.contact_angle_deg"), "{m}");
    let m = msg(base.replace(
        "receding_contact_angle_deg = 66.0",
        "receding_contact_angle_deg = 85.0",
    ));
    assert!(
        m.contains("droplet.receding_contact_angle_deg") && m.contains("85") && m.contains("80"),
        "{m}"
    );
    let m = msg(base.replace("contact_angle_deg = 80.0\n", ""));
    assert!(m.contains("receding_contact_angle_deg"), "{m}");
    let m = msg(base.replacen("side = \"right\"", "side = \"up\"", 1));
    assert!(m.contains("up") && m.contains("s.toml"), "{m}");
    let m = Side::parse("--side", "middle").unwrap_err().to_string();
    assert!(m.contains("--side") && m.contains("right or left"), "{m}");
    assert!(rig::elevation_min_deg(96.5, 0.0).is_err());
    assert!(rig::elevation_min_deg(200.0, 60.0).is_err());
    let bad = PlacementOptions {
        alignment_tolerance_deg: -1.0,
        ..PlacementOptions::default()
    };
    let m = rig::recommend_with(&paper_scene(), &bad)
        .unwrap_err()
        .to_string();
    assert!(m.contains("alignment_tolerance_deg"), "{m}");
    let m = rig::glare_points(
        1.33,
        &LightPosition {
            azimuth_deg: 95.0,
            elevation_deg: 100.0,
            side: Side::Right,
        },
        None,
        &options(3),
    )
    .unwrap_err()
    .to_string();
    assert!(m.contains("elevation_deg") && m.contains("100"), "{m}");
}

#[test]
fn placement_options_for_a_scene_and_the_typed_report() {
    let mut scene = paper_scene();
    scene.study.pmax = 7;
    scene.study.visibility_threshold = 2e-3;
    let o = PlacementOptions::for_scene(&scene, 1.5, 11).unwrap();
    assert_eq!((o.go.pmax, o.go.threshold), (7, 2e-3));
    assert_eq!((o.alignment_tolerance_deg, o.box_points), (1.5, 11));
    let d = PlacementOptions::default();
    assert_eq!(o.elevation_curve_deg, d.elevation_curve_deg);
    assert_eq!(o.go.divergence_tolerance_deg, d.go.divergence_tolerance_deg);
    // `recommend` is `recommend_with` on the scene's options at the default tolerance
    let mut a = rig::recommend(&scene).unwrap();
    let d_opts = PlacementOptions::for_scene(&scene, 2.0, 21).unwrap();
    let b = rig::recommend_with(&scene, &d_opts).unwrap();
    a.elapsed_s = b.elapsed_s;
    assert_eq!(a, b);
    // bad values name their field
    for (tol, n, field) in [
        (-1.0, 21, "alignment_tolerance_deg"),
        (2.0, 1, "box_points"),
        (f64::NAN, 21, "alignment_tolerance_deg"),
    ] {
        let m = PlacementOptions::for_scene(&scene, tol, n)
            .unwrap_err()
            .to_string();
        assert!(m.contains(field), "{m}");
    }
    scene.study.pmax = 1_000_000;
    let m = PlacementOptions::for_scene(&scene, 2.0, 21)
        .unwrap_err()
        .to_string();
    assert!(m.contains("study.pmax") && m.contains("1000000"), "{m}");
    // the report is the recommendation's keys plus `plots`
    let report = rig::RecommendReport {
        recommendation: b.clone(),
        plots: vec!["a.png".into()],
    };
    let v = serde_json::to_value(&report).unwrap();
    let r = serde_json::to_value(&b).unwrap();
    assert_eq!(v["plots"], serde_json::json!(["a.png"]));
    for (k, value) in r.as_object().unwrap() {
        assert_eq!(&v[k], value, "{k}");
    }
}
