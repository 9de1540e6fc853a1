//! Synthetic recordings with a known answer for the colour tests: single-light images of a
//! droplet (blue backlight shadowgraph, green and red glare points) and the ASC matrix of the
//! shipped example curves.
#![allow(dead_code)]

use glare::imaging::Plane;
use glare::spectrum::{CameraResponse, SpectralCurve, TransferMatrix};
use std::path::PathBuf;

pub fn spectra_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("references/spectra")
}

/// The ASC matrix of the shipped LEDs (blue, green, red) and parametric camera (+ lens).
pub fn asc_matrix() -> TransferMatrix {
    let dir = spectra_dir();
    let lights: Vec<(String, SpectralCurve)> = [
        ("blue", "blue_455.csv"),
        ("green", "green_521.csv"),
        ("red", "red_632.csv"),
    ]
    .iter()
    .map(|(n, f)| {
        (
            n.to_string(),
            SpectralCurve::from_csv_file(&dir.join(f)).unwrap(),
        )
    })
    .collect();
    let camera = CameraResponse::from_csv_file(&dir.join("camera_rgb.csv")).unwrap();
    let lens = glare::spectrum::transmittance_from_csv_file(&dir.join("lens_apo.csv")).unwrap();
    TransferMatrix::from_spectra(
        &lights,
        &camera,
        Some(&lens),
        serde_json::json!({"method": "ASC"}),
    )
    .unwrap()
}

fn blob(x: f64, y: f64, cx: f64, cy: f64, sigma: f64, peak: f64) -> f64 {
    peak * (-((x - cx).powi(2) + (y - cy).powi(2)) / (2.0 * sigma * sigma)).exp()
}

/// Single-light images of a droplet of radius `w/4` in the middle of a `w`×`h` frame, in the
/// order blue (backlight: bright background, dark disc, central p = 1 spot), green (glare
/// points left), red (glare points right). `gain` scales the glare points; `frame` moves them
/// a little (a sequence). The green light's upper glare point is `hot` × brighter (clipping).
pub fn droplet_lights(w: u32, h: u32, gain: f64, frame: usize, hot: f64) -> Vec<Plane<f32>> {
    let (cx, cy, r) = (w as f64 / 2.0, h as f64 / 2.0, w as f64 / 4.0);
    let shift = 1.5 * (frame as f64 * 0.7).sin();
    let mut planes = vec![vec![0f32; (w * h) as usize]; 3];
    for y in 0..h {
        for x in 0..w {
            let (xf, yf) = (x as f64, y as f64);
            let d = ((xf - cx).powi(2) + (yf - cy).powi(2)).sqrt();
            let i = (y * w + x) as usize;
            // backlight: 3000 counts outside, a soft-edged shadow, a central p = 1 spot
            let edge = 1.0 / (1.0 + ((r - d) / 1.5).exp());
            planes[0][i] = (3000.0 * edge + blob(xf, yf, cx, cy, 4.0, 1800.0)) as f32;
            planes[1][i] = (gain
                * (blob(
                    xf,
                    yf,
                    cx - 0.7 * r + shift,
                    cy - 0.3 * r,
                    3.0,
                    12000.0 * hot,
                ) + blob(xf, yf, cx - 0.8 * r, cy + 0.4 * r + shift, 2.5, 9000.0)))
                as f32;
            planes[2][i] = (gain
                * (blob(xf, yf, cx + 0.75 * r - shift, cy - 0.2 * r, 3.0, 14000.0)
                    + blob(xf, yf, cx + 0.6 * r, cy + 0.5 * r, 2.0, 7000.0)))
                as f32;
        }
    }
    planes
        .into_iter()
        .map(|data| Plane {
            width: w,
            height: h,
            data,
        })
        .collect()
}

/// Only light `i` of [`droplet_lights`] on (the others zero).
pub fn only(mut lights: Vec<Plane<f32>>, i: usize) -> Vec<Plane<f32>> {
    for (j, p) in lights.iter_mut().enumerate() {
        if j != i {
            p.data.iter_mut().for_each(|v| *v = 0.0);
        }
    }
    lights
}
