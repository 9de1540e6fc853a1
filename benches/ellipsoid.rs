//! The ellipsoidal drop on the paper's section 4.2 rig: one forward solution (three glare points,
//! contour), the inverse's table (once per rig), one inverse solve (per frame), the Fig. 15 sweep.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use glare::ellipsoid::{
    paper_encoding_scene, sweep, EllipsoidRig, EllipsoidShape, ForwardOptions, InverseOptions,
    InverseSolver, Measurement,
};

fn rig() -> EllipsoidRig {
    EllipsoidRig::from_scene(&paper_encoding_scene()).unwrap()
}

fn bench(c: &mut Criterion) {
    let rig = rig();
    let shape = EllipsoidShape::new(1.25, 30.0);
    let mut g = c.benchmark_group("ellipsoid");
    g.sample_size(20);
    g.bench_function("forward (uniqueness checked, 360-point contour)", |b| {
        b.iter(|| {
            rig.forward(black_box(shape), &ForwardOptions::default())
                .unwrap()
        })
    });
    let lean = ForwardOptions {
        contour_points: 8,
        check_uniqueness: false,
    };
    g.bench_function("forward (no uniqueness check, 8-point contour)", |b| {
        b.iter(|| rig.forward(black_box(shape), &lean).unwrap())
    });
    g.bench_function("inverse table (InverseSolver::new)", |b| {
        b.iter(|| InverseSolver::new(&rig, &["red", "green"], InverseOptions::default()).unwrap())
    });
    let solver = InverseSolver::new(&rig, &["red", "green"], InverseOptions::default()).unwrap();
    let f = rig.forward(shape, &ForwardOptions::default()).unwrap();
    let m: Vec<Measurement> = ["red", "green"]
        .iter()
        .map(|n| Measurement {
            light: n.to_string(),
            delta_px: f.point(n).unwrap().delta_px + 0.3,
            height_px: None,
        })
        .collect();
    g.bench_function("inverse solve (one frame)", |b| {
        b.iter(|| solver.solve(black_box(&m)).unwrap())
    });
    let aspects: Vec<f64> = (0..9).map(|i| 1.0 + 0.05 * i as f64).collect();
    let rotations: Vec<f64> = (0..=180).map(f64::from).collect();
    g.bench_function("sweep 9 A × 181 φ (paper Fig. 15)", |b| {
        b.iter(|| sweep(&rig, &aspects, &rotations, None).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
