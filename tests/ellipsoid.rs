//! The ellipsoidal drop (paper section 4.2, Appendix A): the sphere limit against an independent
//! solver and the rig geometry, symmetries, forward → inverse over the grid of paper Fig. 15,
//! the uncertainty against Monte Carlo, brute-force reflection points for random rigs, extremes
//! and bad input.

use glare::ellipsoid::{
    paper_encoding_scene, solve_reflection, EllipsoidDrop, EllipsoidRig, EllipsoidShape,
    ForwardOptions, InverseOptions, InverseSolver, Measurement, RejectReason,
};
use glare::geometry::{LightPosition, PinholeCamera, Side, Vec3};
use rayon::prelude::*;

fn paper_rig() -> EllipsoidRig {
    EllipsoidRig::from_scene(&paper_encoding_scene()).unwrap()
}

fn shape(a: f64, phi: f64) -> EllipsoidShape {
    EllipsoidShape::new(a, phi)
}

fn deltas(rig: &EllipsoidRig, a: f64, phi: f64) -> (f64, f64, f64) {
    let f = rig
        .forward(shape(a, phi), &ForwardOptions::default())
        .unwrap();
    let d = |n: &str| {
        f.point(n)
            .unwrap_or_else(|| panic!("A = {a}, φ = {phi}: no {n} point: {:?}", f.rejected))
            .delta_px
    };
    (d("red"), d("green"), d("blue"))
}

/// A small deterministic generator (xorshift64*), so the random rigs are the same every run.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    fn gauss(&mut self) -> f64 {
        let (u, v) = (self.next().max(1e-300), self.next());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// Independent sphere answer: the reflection point lies in the plane through the centre that
/// holds the pinhole and the light direction; bisection on the reflection law along that circle.
fn sphere_reflection(radius: f64, d1: &Vec3, pinhole: &Vec3) -> Vec3 {
    let e1 = pinhole.normalize();
    let s = -d1;
    let e2 = (s - e1 * s.dot(&e1)).normalize();
    let t_light = s.dot(&e2).atan2(s.dot(&e1));
    let f = |t: f64| {
        let x = (e1 * t.cos() + e2 * t.sin()) * radius;
        let tangent = e2 * t.cos() - e1 * t.sin();
        tangent.dot(&((pinhole - x).normalize() - d1))
    };
    let (mut lo, mut hi) = (0.0, t_light);
    assert!(f(lo) > 0.0 && f(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let t = 0.5 * (lo + hi);
    (e1 * t.cos() + e2 * t.sin()) * radius
}

#[test]
fn aspect_one_is_the_sphere_of_the_rig_geometry() {
    let rig = paper_rig();
    for phi in [0.0, 37.0, 90.0, 163.0] {
        let f = rig
            .forward(shape(1.0, phi), &ForwardOptions::default())
            .unwrap();
        for light in &rig.lights {
            let g = f.point(&light.name).unwrap();
            let p = Vec3::from(g.surface_point);
            // Exactly the independent sphere solution at the paper's camera distance …
            let want =
                sphere_reflection(1.0, &light.position.propagation(), &rig.camera.pinhole_mm());
            assert!(
                (p - want).norm() < 1e-12,
                "{}: {p:?} vs {want:?}",
                light.name
            );
            // … within O(radius/distance) of the distant-camera p = 0 normal of the geometry module.
            let n = light.position.reflection_normal().unwrap();
            assert!((p - n).norm() < 2.0 / 119.2, "{}", (p - n).norm());
        }
        // Contour: a circle about the principal point, so the axis is u = 0 and Δ_B = 0.
        let r0 = f.contour_px[0][0].hypot(f.contour_px[0][1]);
        for q in &f.contour_px {
            assert!((q[0].hypot(q[1]) - r0).abs() < 1e-9);
        }
        assert!(f.contour.axis_u_px.abs() < 1e-12);
        assert!(f.point("blue").unwrap().delta_px.abs() < 1e-9);
    }
    // With the camera very far away the reflection point is the geometry module's p = 0 normal.
    let mut far = rig.clone();
    far.camera = PinholeCamera::focused(1e8, 60.0, 0.01).unwrap();
    let f = far
        .forward(shape(1.0, 0.0), &ForwardOptions::default())
        .unwrap();
    for light in &far.lights {
        let p = Vec3::from(f.point(&light.name).unwrap().surface_point);
        let n = light.position.reflection_normal().unwrap();
        assert!((p - n).norm() < 1e-7, "{}", (p - n).norm());
        let normal = Vec3::from(f.point(&light.name).unwrap().normal);
        assert!((normal - n).norm() < 1e-7);
        // … and sits where the rig module (GO on the image plane, u, v in drop radii) puts it.
        let go =
            glare::rig::glare_points(1.33, &light.position, None, &Default::default()).unwrap();
        let uv = go.reflection().unwrap().uv;
        let r0 = f.contour.width_px / 2.0;
        let g = f.point(&light.name).unwrap();
        for k in 0..2 {
            assert!((g.sensor_px[k] / r0 - uv[k]).abs() < 1e-7, "{uv:?} {g:?}");
        }
    }
    // The paper's sessile rig (γ = 80°): truncation leaves A = 1 glare points where they were,
    // and the rig module also finds them on the cap.
    let sessile = EllipsoidRig::from_scene(&glare::scene::Scene::paper_rig()).unwrap();
    assert_eq!(sessile.contact_angle_deg, Some(80.0));
    let (fs, ff) = (
        sessile
            .forward(shape(1.0, 0.0), &ForwardOptions::default())
            .unwrap(),
        rig.forward(shape(1.0, 0.0), &ForwardOptions::default())
            .unwrap(),
    );
    for light in &sessile.lights {
        let (a, b) = (
            fs.point(&light.name).unwrap(),
            ff.point(&light.name).unwrap(),
        );
        let cap = glare::geometry::SphericalCap::new(80.0).unwrap();
        let go = glare::rig::glare_points(1.33, &light.position, Some(&cap), &Default::default())
            .unwrap();
        assert_eq!(
            go.reflection().unwrap().status,
            glare::rig::DropStatus::OnDrop
        );
        // The cap is the same ellipsoid cut by the plane: the point does not move.
        let dz = fs.ellipsoid.center_mm[2] - ff.ellipsoid.center_mm[2];
        assert!((a.surface_point[2] - b.surface_point[2] - dz).abs() < 1e-9);
        assert!(
            (a.delta_px - b.delta_px).abs() < 1e-6,
            "{} vs {}",
            a.delta_px,
            b.delta_px
        );
    }
}

#[test]
fn rotation_by_180_degrees_changes_nothing() {
    let rig = paper_rig();
    for &(a, phi) in &[(1.25, 0.0), (1.4, 33.0), (1.1, 121.5), (0.8, 70.0)] {
        let f1 = rig
            .forward(shape(a, phi), &ForwardOptions::default())
            .unwrap();
        let f2 = rig
            .forward(shape(a, phi + 180.0), &ForwardOptions::default())
            .unwrap();
        let f3 = rig
            .forward(shape(a, phi - 180.0), &ForwardOptions::default())
            .unwrap();
        for (g1, (g2, g3)) in f1
            .glare_points
            .iter()
            .zip(f2.glare_points.iter().zip(&f3.glare_points))
        {
            for k in 0..3 {
                assert!(
                    (g1.surface_point[k] - g2.surface_point[k]).abs() < 1e-12,
                    "{} {:?} {:?} {} {}",
                    g1.light,
                    g1.surface_point,
                    g2.surface_point,
                    g1.law_error_rad,
                    g2.law_error_rad
                );
                assert!((g1.surface_point[k] - g3.surface_point[k]).abs() < 1e-12);
            }
            assert!(
                (g1.delta_px - g2.delta_px).abs() < 1e-9
                    && (g1.delta_px - g3.delta_px).abs() < 1e-9
            );
        }
    }
}

#[test]
fn mirroring_the_rig_swaps_red_and_green() {
    let rig = paper_rig();
    let mirrored = rig.mirrored();
    for &(a, phi) in &[(1.25, 0.0), (1.25, 30.0), (1.4, 77.0), (1.05, 150.0)] {
        let (r, g, b) = deltas(&rig, a, phi);
        let (rm, gm, bm) = deltas(&mirrored, a, phi);
        // Red and green stand at the same θ, Φ on opposite sides: mirroring swaps their roles.
        assert!(
            (rm - g).abs() < 1e-9 && (gm - r).abs() < 1e-9,
            "{rm} {g} {gm} {r}"
        );
        // And the mirrored rig at φ is the mirror image of the rig at −φ.
        let (r2, g2, b2) = deltas(&rig, a, -phi);
        assert!((rm + r2).abs() < 1e-9 && (gm + g2).abs() < 1e-9 && (bm + b2).abs() < 1e-9);
        // The backlight lies in the mirror plane: Δ_B is odd in φ, so it is unchanged.
        assert!((bm - b).abs() < 1e-9);
    }
}

#[test]
fn red_and_green_are_phase_shifted_mirrored_curves() {
    let rig = paper_rig();
    for a in [1.1, 1.25, 1.4] {
        let phis: Vec<f64> = (0..180).map(f64::from).collect();
        let curves: Vec<(f64, f64, f64)> = phis.iter().map(|&p| deltas(&rig, a, p)).collect();
        for (i, &(r, _, b)) in curves.iter().enumerate() {
            let (_, g_mirror, b_mirror) = curves[(180 - i) % 180];
            // Δ_G(φ) = −Δ_R(180° − φ): the same curve, mirrored (sign) and shifted in phase.
            assert!((g_mirror + r).abs() < 1e-9, "A = {a}, φ = {i}");
            // Δ_B is odd about φ = 90° (the backlight is on the camera axis).
            assert!((b + b_mirror).abs() < 1e-9);
        }
        let argmax = |f: &dyn Fn(&(f64, f64, f64)) -> f64| {
            (0..180)
                .max_by(|&i, &j| f(&curves[i]).total_cmp(&f(&curves[j])))
                .unwrap()
        };
        let red_max = argmax(&|c| c.0);
        let green_min = argmax(&|c| -c.1);
        // Equal amplitudes, extremes at φ* and 180° − φ*, a genuine shift (φ* ≠ 90°).
        assert_eq!((red_max + green_min) % 180, 0, "{red_max} {green_min}");
        assert!(red_max.abs_diff(90) >= 5, "{red_max}");
        assert!((curves[red_max].0 + curves[green_min].1).abs() < 1e-9);
    }
}

#[test]
fn forward_then_inverse_over_the_fig15_grid() {
    let rig = paper_rig();
    let solver = InverseSolver::new(&rig, &["red", "green"], InverseOptions::default()).unwrap();
    let cases: Vec<(f64, f64)> = (1..=8)
        .flat_map(|i| (0..180).map(move |p| (1.0 + 0.05 * i as f64, p as f64)))
        .collect();
    let worst = cases
        .par_iter()
        .map(|&(a, phi)| {
            let (r, g, _) = deltas(&rig, a, phi);
            let m = [
                Measurement {
                    light: "red".into(),
                    delta_px: r,
                    height_px: None,
                },
                Measurement {
                    light: "green".into(),
                    delta_px: g,
                    height_px: None,
                },
            ];
            let res = solver.solve(&m).unwrap();
            assert!(
                res.fits && res.rotation_defined,
                "A = {a}, φ = {phi}: {}",
                res.statement
            );
            let hit = res
                .solutions
                .iter()
                .map(|s| {
                    let dphi = (s.rotation_deg - phi + 90.0).rem_euclid(180.0) - 90.0;
                    (s.aspect - a).abs().max(dphi.abs())
                })
                .fold(f64::INFINITY, f64::min);
            assert!(hit < 1e-6, "A = {a}, φ = {phi}: {} ({hit})", res.statement);
            // Noise-free data from one shape: the primary answer is that shape unless ambiguous.
            if !res.ambiguous {
                assert!((res.aspect - a).abs() < 1e-6, "{}", res.statement);
            }
            (hit, res.ambiguous as usize)
        })
        .reduce(|| (0.0, 0), |x, y| (x.0.max(y.0), x.1 + y.1));
    assert!(worst.0 < 1e-6, "worst {}", worst.0);
    eprintln!(
        "forward → inverse over {} grid points: worst error {:.2e}, {} ambiguous",
        cases.len(),
        worst.0,
        worst.1
    );
    // A = 1: φ is undefined, flagged.
    let (r, g, _) = deltas(&rig, 1.0, 0.0);
    let res = solver
        .solve(&[
            Measurement {
                light: "red".into(),
                delta_px: r,
                height_px: None,
            },
            Measurement {
                light: "green".into(),
                delta_px: g,
                height_px: None,
            },
        ])
        .unwrap();
    assert!(
        res.fits && res.ambiguous && !res.rotation_defined,
        "{}",
        res.statement
    );
    assert!((res.aspect - 1.0).abs() < 1e-6);
    assert!(res.statement.contains("undefined"));
}

#[test]
fn uncertainty_matches_monte_carlo() {
    let rig = paper_rig();
    let solver = InverseSolver::new(&rig, &["red", "green"], InverseOptions::default()).unwrap();
    let (a, phi) = (1.25, 30.0);
    let (r, g, _) = deltas(&rig, a, phi);
    let exact = [
        Measurement {
            light: "red".into(),
            delta_px: r,
            height_px: None,
        },
        Measurement {
            light: "green".into(),
            delta_px: g,
            height_px: None,
        },
    ];
    let predicted = solver.solve(&exact).unwrap().uncertainty;
    let mut rng = Rng(0x9E3779B97F4A7C15);
    let noise: Vec<(f64, f64)> = (0..400)
        .map(|_| (0.5 * rng.gauss(), 0.5 * rng.gauss()))
        .collect();
    let results: Vec<(f64, f64)> = noise
        .par_iter()
        .map(|&(nr, ng)| {
            let m = [
                Measurement {
                    light: "red".into(),
                    delta_px: r + nr,
                    height_px: None,
                },
                Measurement {
                    light: "green".into(),
                    delta_px: g + ng,
                    height_px: None,
                },
            ];
            let res = solver.solve(&m).unwrap();
            (
                res.aspect,
                (res.rotation_deg - phi + 90.0).rem_euclid(180.0) - 90.0,
            )
        })
        .collect();
    let std = |v: Vec<f64>| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
    };
    let sa = std(results.iter().map(|x| x.0).collect());
    let sp = std(results.iter().map(|x| x.1).collect());
    eprintln!(
        "σ at A = 1.25, φ = 30°, 0.5 px: predicted A {:.2e}, φ {:.3}°; Monte Carlo A {sa:.2e}, φ {sp:.3}°",
        predicted.aspect, predicted.rotation_deg
    );
    // 400 samples: the sample standard deviation is good to ~±7% (1σ); allow 20%.
    assert!(
        (sa / predicted.aspect - 1.0).abs() < 0.2,
        "{sa} vs {}",
        predicted.aspect
    );
    assert!(
        (sp / predicted.rotation_deg - 1.0).abs() < 0.2,
        "{sp} vs {}",
        predicted.rotation_deg
    );
}

/// The reflection-law misfit at a surface point: angle between the normal and d0 − d1; None on
/// points that do not face both the light and the pinhole.
fn misfit(drop: &EllipsoidDrop, p: &Vec3, d1: &Vec3, pinhole: &Vec3) -> Option<f64> {
    let n = drop.body().outward_normal_at(p);
    let d0 = (pinhole - p).normalize();
    if n.dot(&d0) <= 0.0 || n.dot(d1) >= 0.0 {
        return None;
    }
    let h = (d0 - d1).normalize();
    Some(n.cross(&h).norm().atan2(n.dot(&h)))
}

#[test]
fn brute_force_reflection_points_for_random_rigs() {
    let mut rng = Rng(0xD1B54A32D192ED03);
    let mut checked = 0;
    for _ in 0..24 {
        let s = EllipsoidShape {
            aspect: rng.uniform(0.5, 2.0),
            rotation_deg: rng.uniform(0.0, 360.0),
            vertical_half_axis_mm: Some(rng.uniform(0.6, 1.5)),
        };
        let drop = EllipsoidDrop::new(1.0, s, None).unwrap();
        let side = if rng.next() < 0.5 {
            Side::Left
        } else {
            Side::Right
        };
        let light =
            LightPosition::new(rng.uniform(15.0, 178.0), rng.uniform(-70.0, 70.0), side).unwrap();
        let pinhole = Vec3::new(rng.uniform(6.0, 400.0), 0.0, 0.0);
        let d1 = light.propagation();
        let start = light.reflection_normal().unwrap();
        let r = solve_reflection(drop.body(), &d1, &pinhole, &start).unwrap();
        // Dense sampling of the whole surface in (α, β), then zooming in around the best sample.
        let (na, nb) = (400usize, 800usize);
        let mut samples = Vec::with_capacity(na * nb);
        for i in 0..na {
            let alpha =
                -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * (i as f64 + 0.5) / na as f64;
            for j in 0..nb {
                let beta = std::f64::consts::TAU * j as f64 / nb as f64;
                let p = drop.body().point(alpha, beta);
                samples.push((
                    misfit(&drop, &p, &d1, &pinhole).unwrap_or(f64::INFINITY),
                    alpha,
                    beta,
                ));
            }
        }
        // Every sample that nearly satisfies the law lies near the Newton point (uniqueness):
        // within misfit × (largest radius of curvature), doubled, plus the grid spacing.
        let (a_max, a_min) = drop.body().axis_extremes();
        let near = 2.0 * 0.01 * a_max * a_max / a_min + 0.02 * a_max;
        for &(m, alpha, beta) in &samples {
            if m < 0.01 {
                let p = drop.body().point(alpha, beta);
                assert!(
                    (p - r.point).norm() < near,
                    "second candidate {p:?} vs {:?}",
                    r.point
                );
            }
        }
        let &(_, mut alpha, mut beta) = samples.iter().min_by(|x, y| x.0.total_cmp(&y.0)).unwrap();
        let mut step = (
            std::f64::consts::PI / na as f64,
            std::f64::consts::TAU / nb as f64,
        );
        for _ in 0..7 {
            let mut best = (f64::INFINITY, alpha, beta);
            for i in -20..=20 {
                for j in -20..=20 {
                    let (a, b) = (
                        alpha + i as f64 * step.0 / 10.0,
                        beta + j as f64 * step.1 / 10.0,
                    );
                    let p = drop.body().point(a, b);
                    if let Some(m) = misfit(&drop, &p, &d1, &pinhole) {
                        if m < best.0 {
                            best = (m, a, b);
                        }
                    }
                }
            }
            (alpha, beta) = (best.1, best.2);
            step = (step.0 / 10.0, step.1 / 10.0);
        }
        let p = drop.body().point(alpha, beta);
        assert!(
            (p - r.point).norm() < 1e-8,
            "brute force {p:?} vs Newton {:?}",
            r.point
        );
        checked += 1;
    }
    assert_eq!(checked, 24);
}

#[test]
fn extremes_stay_finite_and_converged() {
    let rig = paper_rig();
    // Aspect ratios near 1, tiny and large, and every rotation.
    for a in [1.0 + 1e-12, 1.0 + 1e-7, 0.2, 5.0] {
        for phi in [0.0, 45.0, 90.0, 179.999] {
            let f = rig
                .forward(shape(a, phi), &ForwardOptions::default())
                .unwrap();
            assert_eq!(
                f.glare_points.len(),
                3,
                "A = {a}, φ = {phi}: {:?}",
                f.rejected
            );
            for g in &f.glare_points {
                assert!(g.delta_px.is_finite() && g.cross_section_mm2_per_sr.is_finite());
                assert!(g.law_error_rad < 1e-11);
            }
        }
    }
    // Grazing and near-backlight lights, lights near the zenith and at the camera.
    for (theta, elev) in [
        (1.0, 0.0),
        (3.0, 1.0),
        (179.9, 0.0),
        (180.0, 0.0),
        (95.0, 89.9),
        (95.0, -89.9),
        (20.0, 80.0),
    ] {
        let mut r = rig.clone();
        r.lights[0].position = LightPosition::new(theta, elev, Side::Right).unwrap();
        let f = r
            .forward(shape(1.3, 40.0), &ForwardOptions::default())
            .unwrap();
        match f.point("red") {
            Some(g) => {
                assert!(g.law_error_rad < 1e-11 && g.sensor_px.iter().all(|v| v.is_finite()));
                assert!(g.uniqueness.unwrap().unique, "θ = {theta}, Φ = {elev}");
            }
            None => {
                let why = f.rejected.iter().find(|x| x.light == "red").unwrap();
                assert!(theta < 5.0, "θ = {theta}, Φ = {elev}: {why:?}");
            }
        }
    }
    // Sessile caps from nearly flat to nearly whole.
    for gamma in [1.0, 30.0, 90.0, 150.0, 179.0] {
        let mut r = rig.clone();
        r.contact_angle_deg = Some(gamma);
        let f = r
            .forward(shape(1.2, 60.0), &ForwardOptions::default())
            .unwrap();
        assert!(f.contour_px.len() >= 3 && f.contour.width_px > 0.0);
        for g in &f.glare_points {
            assert!(g.surface_point[2] >= f.ellipsoid.substrate.unwrap().z_mm - 1e-12);
        }
        assert_eq!(f.glare_points.len() + f.rejected.len(), 3);
    }
}

#[test]
fn lights_that_cannot_reach_the_camera_are_flagged() {
    let mut rig = paper_rig();
    // A light directly behind the drop (Θ = 0): its reflection grazes the rim.
    rig.lights[0].position = LightPosition::new(0.0, 0.0, Side::Right).unwrap();
    let f = rig
        .forward(shape(1.2, 20.0), &ForwardOptions::default())
        .unwrap();
    let why = f.rejected.iter().find(|r| r.light == "red").unwrap();
    assert_eq!(why.reason, RejectReason::LightBehindDrop);
    let err = InverseSolver::new(&rig, &["red", "green"], InverseOptions::default())
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("red") && err.contains("reaches the camera"),
        "{err}"
    );
    // A light from below on a sessile drop: its glare point would be under the substrate.
    let mut rig = paper_rig();
    rig.contact_angle_deg = Some(80.0);
    rig.lights[1].position = LightPosition::new(95.0, -45.0, Side::Left).unwrap();
    let f = rig
        .forward(shape(1.2, 20.0), &ForwardOptions::default())
        .unwrap();
    let why = f.rejected.iter().find(|r| r.light == "green").unwrap();
    assert_eq!(why.reason, RejectReason::BelowSubstrate, "{why:?}");
    assert!(why.detail.contains("below the substrate"));
}

#[test]
fn bad_input_gets_a_clear_error_or_a_flag() {
    let rig = paper_rig();
    for bad in [0.0, -1.25, f64::NAN] {
        let msg = rig
            .forward(shape(bad, 0.0), &ForwardOptions::default())
            .unwrap_err()
            .to_string();
        assert!(msg.contains("aspect"), "{msg}");
    }
    let solver = InverseSolver::new(&rig, &["red", "green"], InverseOptions::default()).unwrap();
    // Δ beyond what any ellipsoid of the rig gives: flagged, with the closest shape.
    let res = solver
        .solve(&[
            Measurement {
                light: "red".into(),
                delta_px: 300.0,
                height_px: None,
            },
            Measurement {
                light: "green".into(),
                delta_px: -10.0,
                height_px: None,
            },
        ])
        .unwrap();
    assert!(!res.fits && res.residual_px > 10.0);
    assert!(
        res.statement.starts_with("No ellipsoid"),
        "{}",
        res.statement
    );
    // Both glare points on the same side of the axis: no ellipsoid of this rig does that.
    let res = solver
        .solve(&[
            Measurement {
                light: "red".into(),
                delta_px: 40.0,
                height_px: None,
            },
            Measurement {
                light: "green".into(),
                delta_px: 40.0,
                height_px: None,
            },
        ])
        .unwrap();
    assert!(!res.fits, "{}", res.statement);
    let err = solver
        .solve(&[Measurement {
            light: "blue".into(),
            delta_px: 1.0,
            height_px: None,
        }])
        .unwrap_err()
        .to_string();
    assert!(err.contains("blue"), "{err}");
    let err = solver
        .solve(&[Measurement {
            light: "red".into(),
            delta_px: 1.0,
            height_px: None,
        }])
        .unwrap_err()
        .to_string();
    assert!(err.contains("two measured values"), "{err}");
    let err = solver
        .solve(&[
            Measurement {
                light: "red".into(),
                delta_px: f64::NAN,
                height_px: None,
            },
            Measurement {
                light: "green".into(),
                delta_px: 1.0,
                height_px: None,
            },
        ])
        .unwrap_err()
        .to_string();
    assert!(err.contains("delta_px"), "{err}");
    let options = InverseOptions {
        pixel_error_px: 0.0,
        ..Default::default()
    };
    assert!(InverseSolver::new(&rig, &["red"], options).is_err());
}

#[test]
fn heights_give_a_residual_that_tests_the_ellipsoid_model() {
    let rig = paper_rig();
    let solver = InverseSolver::new(&rig, &["red", "green"], InverseOptions::default()).unwrap();
    let f = rig
        .forward(shape(1.3, 55.0), &ForwardOptions::default())
        .unwrap();
    let m = |n: &str, dh: f64| {
        let g = f.point(n).unwrap();
        Measurement {
            light: n.into(),
            delta_px: g.delta_px,
            height_px: Some(g.height_px + dh),
        }
    };
    let res = solver.solve(&[m("red", 0.0), m("green", 0.0)]).unwrap();
    assert_eq!(res.degrees_of_freedom, 2);
    assert!(res.fits && res.residual_px < 1e-9 && (res.aspect - 1.3).abs() < 1e-7);
    // One glare point alone (Δ and height) closes the system, as the paper says.
    let res = solver.solve(&[m("red", 0.0)]).unwrap();
    assert!(
        (res.aspect - 1.3).abs() < 1e-6 || res.ambiguous,
        "{}",
        res.statement
    );
    // A drop that is not such an ellipsoid: heights 5 px off are caught by the residual.
    let res = solver.solve(&[m("red", 5.0), m("green", 5.0)]).unwrap();
    assert!(res.residual_px > 0.5 && !res.fits, "{}", res.statement);
}

#[test]
fn backlight_p1_obeys_snell_at_both_surfaces() {
    let rig = paper_rig();
    let m = rig.backlight.as_ref().unwrap().relative_index;
    for &(a, phi) in &[(1.25, 30.0), (1.4, 100.0), (0.7, 10.0)] {
        let f = rig
            .forward(shape(a, phi), &ForwardOptions::default())
            .unwrap();
        let g = f.point("blue").unwrap();
        let exit = Vec3::from(g.surface_point);
        let entry = Vec3::from(g.entry_point_mm.unwrap());
        let n_exit = Vec3::from(g.normal);
        let drop = rig.drop(shape(a, phi)).unwrap();
        let n_entry = drop.body().outward_normal_at(&entry);
        let d1 = Vec3::x();
        let inside = (exit - entry).normalize();
        let out = (rig.camera.pinhole_mm() - exit).normalize();
        // sin(incidence) = m sin(refraction), all in one plane, at entry and exit.
        let sin = |a: &Vec3, n: &Vec3| a.cross(n).norm();
        assert!((sin(&d1, &n_entry) - m * sin(&inside, &n_entry)).abs() < 1e-10);
        assert!((m * sin(&inside, &n_exit) - sin(&out, &n_exit)).abs() < 1e-10);
        assert!(d1.cross(&n_entry).dot(&inside).abs() < 1e-10);
        assert!(inside.cross(&n_exit).dot(&out).abs() < 1e-10);
    }
}

fn two(r: f64, g: f64) -> [Measurement; 2] {
    [
        Measurement {
            light: "red".into(),
            delta_px: r,
            height_px: None,
        },
        Measurement {
            light: "green".into(),
            delta_px: g,
            height_px: None,
        },
    ]
}

#[test]
fn the_papers_reflection_angle_and_orientation() {
    // Paper section 4.2: the p = 0 point is where the interface meets the reflection angle
    // θ_s = (180° − θ)/2 = 42.5° for θ = 95° (in the horizontal rig, Φ = 0).
    let mut rig = paper_rig();
    rig.camera = PinholeCamera::focused(1e8, 60.0, 0.01).unwrap();
    for l in &mut rig.lights {
        l.position = LightPosition::new(95.0, 0.0, l.position.side).unwrap();
    }
    let f = rig
        .forward(shape(1.0, 0.0), &ForwardOptions::default())
        .unwrap();
    for name in ["red", "green"] {
        let g = f.point(name).unwrap();
        assert!((g.incidence_deg - 42.5).abs() < 1e-6, "{}", g.incidence_deg);
        // The normal's azimuth from the camera axis is θ_s too, in the horizontal plane.
        let azimuth = g.normal[1].abs().atan2(g.normal[0]).to_degrees();
        assert!((azimuth - 42.5).abs() < 1e-6 && g.normal[2].abs() < 1e-9);
    }
    // At the paper's Φ = 45° the incidence is (180° − Θ)/2 with cos Θ = cos θ cos Φ (43.23°), and
    // the normal rises to asin(sin Φ / (2 sin(Θ/2))) = 29.0°: the paper's "θ_s = 42.5° in azimuth,
    // Φ = 45° elevation" names the light's angles, not the normal's.
    let mut rig = paper_rig();
    rig.camera = PinholeCamera::focused(1e8, 60.0, 0.01).unwrap();
    let f = rig
        .forward(shape(1.0, 0.0), &ForwardOptions::default())
        .unwrap();
    let big_theta = (95f64.to_radians().cos() * 45f64.to_radians().cos()).acos();
    let g = f.point("red").unwrap();
    assert!((g.incidence_deg - (90.0 - big_theta.to_degrees() / 2.0)).abs() < 1e-6);
    assert!(
        (g.incidence_deg - 43.233).abs() < 1e-3,
        "{}",
        g.incidence_deg
    );
    let elevation = g.normal[2].asin().to_degrees();
    eprintln!(
        "incidence {:.4}°, normal elevation {elevation:.4}°",
        g.incidence_deg
    );
    let want = (45f64.to_radians().sin() / (2.0 * (big_theta / 2.0).sin())).asin();
    assert!((elevation - want.to_degrees()).abs() < 1e-6 && (elevation - 29.03).abs() < 0.01);
}

#[test]
fn stiff_inverse_cases() {
    let rig = paper_rig();
    let solver = InverseSolver::new(&rig, &["red", "green"], InverseOptions::default()).unwrap();
    // A near 1: A is still found; φ becomes poorly determined as (A − 1) → 0, and says so.
    let mut last_sigma = 0.0;
    for a in [1.1, 1.01, 1.001] {
        let (r, g, _) = deltas(&rig, a, 40.0);
        let res = solver.solve(&two(r, g)).unwrap();
        assert!(
            res.fits && (res.aspect - a).abs() < 1e-6,
            "{}",
            res.statement
        );
        assert!(res.uncertainty.rotation_deg > last_sigma);
        last_sigma = res.uncertainty.rotation_deg;
    }
    // σ_φ ∝ 1/(A − 1): at A = 1.001 with 0.5 px φ is not known to within tens of degrees.
    assert!(last_sigma > 20.0, "{last_sigma}");
    let (r, g, _) = deltas(&rig, 1.0 + 1e-9, 40.0);
    let res = solver.solve(&two(r, g)).unwrap();
    assert!(res.fits && (res.aspect - 1.0).abs() < 1e-6 && !res.rotation_defined);
    // φ at and near 0°, 90°, 180°: the answer wraps into [0°, 180°) and is exact.
    for phi in [1e-9, 0.001, 89.999999, 90.0, 90.000001, 179.9999999] {
        let (r, g, _) = deltas(&rig, 1.3, phi);
        let res = solver.solve(&two(r, g)).unwrap();
        let dphi = (res.rotation_deg - phi + 90.0).rem_euclid(180.0) - 90.0;
        assert!((0.0..180.0).contains(&res.rotation_deg));
        assert!(
            res.fits && (res.aspect - 1.3).abs() < 1e-6 && dphi.abs() < 1e-6,
            "φ = {phi}: {}",
            res.statement
        );
    }
    // Grazing lights: nearly at the zenith, nearly behind the drop, nearly at the camera.
    for (theta, elev) in [(95.0, 85.0), (20.0, 10.0), (170.0, 5.0)] {
        let mut r = paper_rig();
        for l in &mut r.lights {
            l.position = LightPosition::new(theta, elev, l.position.side).unwrap();
        }
        let solver = InverseSolver::new(&r, &["red", "green"], InverseOptions::default()).unwrap();
        let (dr, dg, _) = deltas(&r, 1.2, 65.0);
        let res = solver.solve(&two(dr, dg)).unwrap();
        let hit = res
            .solutions
            .iter()
            .any(|s| (s.aspect - 1.2).abs() < 1e-5 && (s.rotation_deg - 65.0).abs() < 1e-3);
        assert!(
            res.fits && hit,
            "θ = {theta}, Φ = {elev}: {}",
            res.statement
        );
    }
    // Sessile drops from the paper's receding angle to a nearly whole one (the p = 0 normals
    // rise to n_z ≈ 0.49 here, so the points stay on caps with cos γ below that).
    for gamma in [70.0, 100.0, 175.0] {
        let mut r = paper_rig();
        r.contact_angle_deg = Some(gamma);
        let solver = InverseSolver::new(&r, &["red", "green"], InverseOptions::default()).unwrap();
        let f = r
            .forward(shape(1.25, 30.0), &ForwardOptions::default())
            .unwrap();
        // The horizontal backlight's p = 1 path runs through the equator, under caps with γ < 90°.
        assert_eq!(f.point("blue").is_some(), gamma > 90.0, "γ = {gamma}");
        let d = |n: &str| f.point(n).unwrap().delta_px;
        let res = solver.solve(&two(d("red"), d("green"))).unwrap();
        assert!(
            res.fits && res.solutions.iter().any(|s| (s.aspect - 1.25).abs() < 1e-6),
            "γ = {gamma}: {}",
            res.statement
        );
    }
    // A very flat cap (γ = 5°): the lateral glare points are cut away; the forward says so and
    // the inverse has nothing to fit.
    let mut r = paper_rig();
    r.contact_angle_deg = Some(5.0);
    let f = r
        .forward(shape(1.25, 30.0), &ForwardOptions::default())
        .unwrap();
    for name in ["red", "green"] {
        let why = f.rejected.iter().find(|x| x.light == name).unwrap();
        assert_eq!(why.reason, RejectReason::BelowSubstrate, "{why:?}");
    }
}
