//! Paper Fig. 9: the column-averaged glare intensity of a rendered sphere frame is the
//! wave-optics image it was made from. The image is computed here again (Mie amplitudes, the van
//! de Hulst–Wang integral of paper Eq. 4 at a finer w grid), mapped to the sensor by inverting the
//! exit-point projection numerically, and compared with the column sums of the light's corrected
//! image of the recorded (noise-free, 16-bit ADC) frame.

use glare::geometry::{LightPosition, Side};
use glare::glare::{glare_image, ImageSetup, Lens, MieAmplitudes};
use glare::imaging::{CorrectionOptions, Corrector};
use glare::mie::TermRule;
use glare::render::noise::SensorModel;
use glare::render::{FrameParams, RenderSettings, Renderer};
use num_complex::Complex64;

#[test]
fn column_averaged_glare_intensity_is_the_wave_optics_image() {
    let mut scene = glare::ellipsoid::paper_encoding_scene();
    scene.camera.frame_px = [256, 256];
    let settings = RenderSettings {
        sensor: SensorModel {
            read_noise_e: 0.0,
            shot_noise: false,
            adc_bits: 16,
            ..SensorModel::default()
        },
        lateral_irradiance: 2.0,
        ..RenderSettings::default()
    };
    let renderer = Renderer::new(&scene, &settings).unwrap();
    // Φ = 0: each light's trace is the row v = 0 (red to the right, green to the left)
    let mut params = FrameParams::of_scene(&scene);
    for (name, p) in &mut params.lights {
        let side = if name == "red" {
            Side::Right
        } else {
            Side::Left
        };
        *p = LightPosition::new(100.0, 0.0, side).unwrap();
    }
    let frame = renderer.render(&params, 0).unwrap();
    assert_eq!(frame.truth.clipped_pixels, vec![0, 0, 0]);
    // the same frame without lateral light: without noise every background pixel rounds alike,
    // and the backlight's rounding residue in the red image (−0.3 count) is subtracted with it
    let dark = RenderSettings {
        lateral_irradiance: 0.0,
        ..settings.clone()
    };
    let backlight_only = Renderer::new(&scene, &dark)
        .unwrap()
        .render(&params, 0)
        .unwrap();
    let matrix = renderer.transfer_matrix();
    let corrector = Corrector::new(matrix, &CorrectionOptions::default()).unwrap();
    let red = matrix.light_index("red").unwrap();
    let blue = matrix.light_index("blue").unwrap();
    let red_image =
        |f: &glare::imaging::Frame| corrector.correct_float(f).unwrap().lights[red].data.clone();
    let (plane, residue) = (red_image(&frame.frame), red_image(&backlight_only.frame));
    let (w, h) = (256usize, 256usize);
    // column sums over the band |v| < 40 px around the trace
    let columns: Vec<f64> = (0..w)
        .map(|c| {
            (h / 2 - 40..h / 2 + 40)
                .map(|r| (plane[r * w + c] - residue[r * w + c]) as f64)
                .sum()
        })
        .collect();

    // the image again, from the light's numbers in the truth file
    let light = frame.truth.lights.as_array().unwrap()[0].clone();
    assert_eq!(light["name"], "red");
    let (x, m, theta, irradiance) = (
        light["size_parameter"].as_f64().unwrap(),
        light["relative_index"].as_f64().unwrap(),
        light["scattering_angle_deg"].as_f64().unwrap(),
        light["irradiance"].as_f64().unwrap(),
    );
    let beta = scene.camera.half_aperture_deg.to_radians();
    let mut setup = ImageSetup::new(x, theta, Lens::HalfAngleDeg(scene.camera.half_aperture_deg));
    let n = 4001;
    setup.w = (0..n)
        .map(|k| -1.15 + 2.3 * k as f64 / (n - 1) as f64)
        .collect();
    setup.tolerance = 1e-7;
    let amplitudes =
        MieAmplitudes::new(x, Complex64::new(m, 0.0), TermRule::Tolerance(1e-12)).unwrap();
    let image = glare_image(&setup, &amplitudes).unwrap();
    let intensity = |wv: f64| -> f64 {
        let g = image.w();
        let i = g.partition_point(|&v| v <= wv).clamp(1, g.len() - 1) - 1;
        let f = (wv - g[i]) / (g[i + 1] - g[i]);
        image.intensity()[i] * (1.0 - f) + image.intensity()[i + 1] * f
    };
    // sensor position (mm in the focus plane) of the exit point at w: s = w·a·l/(l − a√(1 − w²))
    let a = 0.5 * scene.droplet.diameter_mm;
    let l = scene.camera.distance_mm;
    let s_of = |wv: f64| wv * a * l / (l - a * (1.0 - wv * wv).max(0.0).sqrt());
    let w_of = |s: f64| -> Option<f64> {
        // s(w) increases on [-1.15, 1.15]: bisection
        let (mut lo, mut hi) = (-1.15, 1.15);
        if s < s_of(lo) || s > s_of(hi) {
            return None;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if s_of(mid) < s {
                lo = mid
            } else {
                hi = mid
            }
        }
        Some(0.5 * (lo + hi))
    };
    // irradiance × length along the trace (relative to the backlight's), paper Eq. 4 with
    // Parseval: E·a²β/(4x)·|A(w)|²·dw/ds; counts: 65535·exposure·g_red per unit irradiance
    let ppm = scene.camera.pinhole().unwrap().pixels_per_mm();
    let gain = matrix.column_max()[red] / matrix.column_max()[blue];
    let counts = 65535.0 * settings.backlight_level * gain;
    let density = |s: f64| -> f64 {
        let (Some(w0), Some(w1)) = (w_of(s - 1e-4), w_of(s + 1e-4)) else {
            return 0.0;
        };
        let wm = 0.5 * (w0 + w1);
        irradiance * a * a * beta / (4.0 * x) * intensity(wm) * (w1 - w0) / 2e-4
    };
    let predicted: Vec<f64> = (0..w)
        .map(|c| {
            // the column's mean over its width, × ppm rows per mm across
            let k = 40;
            (0..k)
                .map(|j| {
                    let u = c as f64 - 0.5 * w as f64 + (j as f64 + 0.5) / k as f64;
                    density(u / ppm)
                })
                .sum::<f64>()
                / k as f64
                * ppm
                * counts
        })
        .collect();
    let peak = predicted.iter().cloned().fold(0.0, f64::max);
    let worst = columns
        .iter()
        .zip(&predicted)
        .map(|(c, p)| (c - p).abs())
        .fold(0.0, f64::max);
    let (sum_c, sum_p): (f64, f64) = (columns.iter().sum(), predicted.iter().sum());
    eprintln!(
        "Fig. 9: worst column {:.2e} of the peak, power ratio {:.5}",
        worst / peak,
        sum_c / sum_p
    );
    // tolerance: 1 % of the peak column anywhere, 0.3 % in the total power (measured: 0.19 %
    // and 0.05 %: the renderer's coarser w grid and 6 × 6 pixel samples, 16-bit rounding)
    assert!(worst < 0.01 * peak, "worst column {worst} of peak {peak}");
    assert!((sum_c - sum_p).abs() < 0.003 * sum_p, "{sum_c} vs {sum_p}");
    // the p = 0 peak is where GO puts it: w = cos(Θ/2)
    let c_peak = (0..w)
        .max_by(|&i, &j| columns[i].total_cmp(&columns[j]))
        .unwrap();
    let u_peak = c_peak as f64 + 0.5 - 0.5 * w as f64;
    let w0 = (0.5 * theta.to_radians()).cos();
    assert!(
        (u_peak / ppm - s_of(w0)).abs() * ppm < 3.0,
        "peak at u = {u_peak}"
    );
}
