//! Frame speed (issue 11: "a 1024×1024 frame renders in well under a second"):
//!
//! - `render_frame/sessile_ellipsoid`: one 1024² frame of the default scene (the paper's rig,
//!   γ = 80°) with A = 1.25, φ = 30°: backlight silhouette + substrate, two p = 0 spots, colour
//!   mixing, shot and read noise (the wave-optics images are cached by the renderer after the
//!   first frame, as in a sequence).
//! - `render_frame/free_sphere`: one 1024² frame of a free 2 mm sphere (paper section 4.2 rig):
//!   full Mie images along both traces and the traced p = 1 spot.
//! - `measure_frame/sessile_ellipsoid`: measuring that frame (correction, substrate, contour,
//!   spots, orders, (A, φ) inverse; the inverse's table is built once per setup, outside).

use criterion::{criterion_group, criterion_main, Criterion};
use glare::measure::{measure_frame, MeasureSetup};
use glare::render::{FrameParams, RenderSettings, Renderer};
use glare::scene::Scene;
use std::time::Duration;

fn params(scene: &Scene, aspect: f64, rotation_deg: f64) -> FrameParams {
    FrameParams {
        aspect,
        rotation_deg,
        ..FrameParams::of_scene(scene)
    }
}

fn frames(c: &mut Criterion) {
    let settings = RenderSettings::default();
    let sessile = Scene::paper_rig();
    let free = glare::ellipsoid::paper_encoding_scene();
    let (rs, rf) = (
        Renderer::new(&sessile, &settings).unwrap(),
        Renderer::new(&free, &settings).unwrap(),
    );
    let (ps, pf) = (params(&sessile, 1.25, 30.0), params(&free, 1.0, 0.0));
    let mut g = c.benchmark_group("render_frame");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("sessile_ellipsoid", |b| {
        b.iter(|| rs.render(&ps, 0).unwrap())
    });
    g.bench_function("free_sphere", |b| b.iter(|| rf.render(&pf, 0).unwrap()));
    g.finish();
    let frame = rs.render(&ps, 0).unwrap().frame;
    let setup = MeasureSetup::new(&sessile, rs.transfer_matrix().clone(), None).unwrap();
    let mut g = c.benchmark_group("measure_frame");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("sessile_ellipsoid", |b| {
        b.iter(|| measure_frame(&setup, "f", "f.png", &frame))
    });
    g.finish();
}

criterion_group!(benches, frames);
criterion_main!(benches);
