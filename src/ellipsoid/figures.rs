//! Pictures of the ellipsoidal drop from forward answers: camera views (paper Fig. 13), the
//! geometry and the definition of Δ (Fig. 14), the top view with the beams (Fig. 16).

use super::rig::ForwardResult;
use crate::plot::{palette, Figure, MarkerShape, Rgb, Series, SeriesStyle};

const OUTLINE: Rgb = Rgb(0, 0, 0);
const REFERENCE: Rgb = Rgb(160, 160, 160);
const AXIS: Rgb = Rgb(110, 110, 110);

/// The drawing colour of a light: its name if it is a colour the plots know, else the palette.
pub fn light_colour(name: &str, index: usize) -> Rgb {
    match name.to_ascii_lowercase().as_str() {
        "red" => Rgb(200, 30, 30),
        "green" => Rgb(20, 150, 40),
        "blue" => Rgb(30, 60, 210),
        _ => palette(index),
    }
}

fn closed(points: &[[f64; 2]]) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = points.iter().map(|p| (p[0], p[1])).collect();
    if let Some(&first) = v.first() {
        v.push(first);
    }
    v
}

fn marker(
    label: String,
    points: Vec<(f64, f64)>,
    color: Rgb,
    shape: MarkerShape,
    filled: bool,
) -> Series {
    let n = points.len();
    Series {
        label,
        points,
        color,
        style: SeriesStyle::Marker { shape, filled },
        point_radii: Some(vec![7.0; n]),
    }
}

/// Camera views (paper Fig. 13): `views[0]` is the reference orientation (its contour in grey
/// and its glare points as grey crosses in every panel), one panel per further view: contour,
/// symmetry axis and glare points in sensor pixels.
pub fn fig13_views(views: &[ForwardResult]) -> Vec<Figure> {
    let Some(reference) = views.first() else {
        return Vec::new();
    };
    let b = &reference.contour.bounding_box;
    let half = views
        .iter()
        .map(|v| {
            let b = &v.contour.bounding_box;
            [b.u_max_px, -b.u_min_px, b.v_max_px, -b.v_min_px]
                .into_iter()
                .fold(0.0f64, f64::max)
        })
        .fold(0.0f64, f64::max)
        * 1.15;
    let cv = 0.5 * (b.v_max_px + b.v_min_px);
    views[1..]
        .iter()
        .enumerate()
        .map(|(i, view)| {
            let e = &view.ellipsoid;
            let label = (b'a' + (i % 26) as u8) as char;
            let mut fig = Figure::new(
                format!("({label}) A = {:.2}, φ = {:.0}°", e.aspect, e.rotation_deg),
                "u (pixels, camera's right →)",
                "v (pixels, up)",
            );
            fig.equal_aspect = true;
            // Room on the right for the legend.
            fig.x_range = Some((-half, 1.9 * half));
            fig.y_range = Some((cv - half, cv + half));
            fig.series.push(Series::line(
                format!("contour, φ = {:.0}°", reference.ellipsoid.rotation_deg),
                closed(&reference.contour_px),
                REFERENCE,
            ));
            fig.series
                .push(Series::line("contour", closed(&view.contour_px), OUTLINE));
            let vb = &view.contour.bounding_box;
            fig.series.push(Series::line(
                "symmetry axis",
                vec![
                    (view.contour.axis_u_px, vb.v_min_px),
                    (view.contour.axis_u_px, vb.v_max_px),
                ],
                AXIS,
            ));
            let reference_points = reference
                .glare_points
                .iter()
                .map(|g| (g.sensor_px[0], g.sensor_px[1]))
                .collect();
            fig.series.push(marker(
                format!("glare points, φ = {:.0}°", reference.ellipsoid.rotation_deg),
                reference_points,
                REFERENCE,
                MarkerShape::Cross,
                false,
            ));
            for (k, g) in view.glare_points.iter().enumerate() {
                fig.series.push(marker(
                    format!("{} p = {}", g.light, g.order),
                    vec![(g.sensor_px[0], g.sensor_px[1])],
                    light_colour(&g.light, k),
                    MarkerShape::nth(g.order as usize),
                    true,
                ));
            }
            fig
        })
        .collect()
}

/// Top view (x, y in mm, seen from above) drawn with the camera at the bottom: plot
/// coordinates (y, −x), so the picture's right stays on the right.
fn top(p: [f64; 3]) -> (f64, f64) {
    (p[1], -p[0])
}

/// The horizontal section of the ellipsoid at height `z` (mm above its centre), top view.
fn section(f: &ForwardResult, z: f64, n: usize) -> Vec<(f64, f64)> {
    let [f1, f2, f3] = f.ellipsoid.axes_mm;
    let c = f.ellipsoid.center_mm;
    let h = f3[2].abs();
    let s = if h > 0.0 {
        (1.0 - ((z - c[2]) / h).powi(2)).max(0.0).sqrt()
    } else {
        1.0
    };
    (0..=n)
        .map(|i| {
            let b = std::f64::consts::TAU * i as f64 / n as f64;
            let p = [0, 1, 2].map(|k| c[k] + s * (f1[k] * b.cos() + f2[k] * b.sin()));
            top(p)
        })
        .collect()
}

fn axes_series(f: &ForwardResult) -> Vec<Series> {
    let [f1, f2, _] = f.ellipsoid.axes_mm;
    let c = f.ellipsoid.center_mm;
    let tip = |v: [f64; 3]| [c[0] + v[0], c[1] + v[1], c[2] + v[2]];
    let r = 0.35 * f.ellipsoid.radius_mm;
    let phi = f.ellipsoid.rotation_deg.to_radians();
    // φ from the camera axis (+x) to f1, counter-clockwise seen from above.
    let arc: Vec<(f64, f64)> = (0..=40)
        .map(|i| {
            let t = phi * i as f64 / 40.0;
            top([c[0] + r * t.cos(), c[1] + r * t.sin(), 0.0])
        })
        .collect();
    vec![
        Series::line(
            format!("f1 (|f1| = {:.3} mm)", norm(f1)),
            vec![top(c), top(tip(f1))],
            Rgb(140, 60, 160),
        ),
        Series::line(
            format!("f2 (|f2| = {:.3} mm)", norm(f2)),
            vec![top(c), top(tip(f2))],
            Rgb(200, 120, 20),
        ),
        Series::line(
            "toward the camera (+x)",
            vec![
                top(c),
                top([c[0] + 1.6 * f.ellipsoid.radius_mm, c[1], c[2]]),
            ],
            AXIS,
        ),
        Series::line(
            format!("φ = {:.1}°", f.ellipsoid.rotation_deg),
            arc,
            Rgb(90, 90, 90),
        ),
    ]
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn top_view_frame(title: String, f: &ForwardResult) -> Figure {
    let r = f.ellipsoid.radius_mm * f.ellipsoid.aspect.max(1.0);
    let mut fig = Figure::new(
        title,
        "y (mm, camera's right →)",
        "−x (mm, away from the camera ↑)",
    );
    fig.equal_aspect = true;
    fig.x_range = Some((-2.2 * r, 2.2 * r));
    fig.y_range = Some((-2.0 * r, 1.6 * r));
    fig
}

/// Paper Fig. 14: (a) the drop's geometry seen from above (f1, f2, φ from the camera axis);
/// (b) the sensor view with the contour's symmetry axis and Δ of every glare point.
pub fn fig14_geometry(f: &ForwardResult) -> Vec<Figure> {
    let e = &f.ellipsoid;
    let mut a = top_view_frame(
        format!(
            "(a) ellipsoid A = |f1|/|f2| = {:.2}, rotated by φ = {:.0}° (top view)",
            e.aspect, e.rotation_deg
        ),
        f,
    );
    a.series.push(Series::line(
        "equator",
        section(f, e.center_mm[2], 240),
        OUTLINE,
    ));
    a.series.extend(axes_series(f));
    let mut b = Figure::new(
        "(b) Δ: glare point u minus the contour's symmetry axis",
        "u (pixels, camera's right →)",
        "v (pixels, up)",
    );
    b.equal_aspect = true;
    let bb = &f.contour.bounding_box;
    let half = [bb.u_max_px, -bb.u_min_px, bb.v_max_px, -bb.v_min_px]
        .into_iter()
        .fold(0.0f64, f64::max)
        * 1.2;
    b.x_range = Some((-half, half));
    b.y_range = Some((-half, half));
    b.series
        .push(Series::line("contour", closed(&f.contour_px), OUTLINE));
    let axis = f.contour.axis_u_px;
    b.series.push(Series::line(
        format!("symmetry axis u = {axis:.2} px"),
        vec![(axis, bb.v_min_px), (axis, bb.v_max_px)],
        AXIS,
    ));
    for (k, g) in f.glare_points.iter().enumerate() {
        let colour = light_colour(&g.light, k);
        let (u, v) = (g.sensor_px[0], g.sensor_px[1]);
        b.series.push(Series::line(
            format!("Δ_{} = {:.2} px (p = {})", g.light, g.delta_px, g.order),
            vec![(axis, v), (u, v)],
            colour,
        ));
        b.series.push(marker(
            String::new(),
            vec![(u, v)],
            colour,
            MarkerShape::nth(g.order as usize),
            true,
        ));
    }
    vec![a, b]
}

/// Paper Fig. 16: the drop in its rotation plane (top view) with each lateral light's beam to its
/// p = 0 reflection point and on to the pinhole, the surface normal there, and the section of the
/// drop at that point's height.
pub fn fig16_top_view(f: &ForwardResult) -> Figure {
    let e = &f.ellipsoid;
    let mut fig = top_view_frame(
        format!(
            "Top view: A = {:.2}, φ = {:.0}°, beams reflected into the pinhole (p = 0)",
            e.aspect, e.rotation_deg
        ),
        f,
    );
    fig.series.push(Series::line(
        "equator",
        section(f, e.center_mm[2], 240),
        OUTLINE,
    ));
    fig.series.extend(axes_series(f));
    let length = 2.0 * e.radius_mm * e.aspect.max(1.0);
    let pinhole = f.rig.pinhole_mm;
    for (k, g) in f.glare_points.iter().filter(|g| g.order == 0).enumerate() {
        let Some(light) = f.rig.lights.iter().find(|l| l.name == g.light) else {
            continue;
        };
        let colour = light_colour(&g.light, k);
        let p = g.surface_point;
        let d = light.direction;
        let from = [0, 1, 2].map(|i| p[i] - length * d[i]);
        let to_cam = [0, 1, 2].map(|i| pinhole[i] - p[i]);
        let n = norm(to_cam);
        let out = [0, 1, 2].map(|i| p[i] + length * to_cam[i] / n);
        fig.series.push(Series::line(
            format!("{} beam (d_c1) and reflection (d_c0)", g.light),
            vec![top(from), top(p), top(out)],
            colour,
        ));
        let nn = g.normal;
        let tip = [0, 1, 2].map(|i| p[i] + 0.5 * e.radius_mm * nn[i]);
        fig.series
            .push(Series::line(String::new(), vec![top(p), top(tip)], AXIS));
        fig.series.push(Series::line(
            String::new(),
            section(f, p[2], 240),
            Rgb(200, 200, 200),
        ));
        fig.series.push(marker(
            format!("{} glare point, z = {:.3} mm", g.light, p[2]),
            vec![top(p)],
            colour,
            MarkerShape::Circle,
            true,
        ));
    }
    fig
}
