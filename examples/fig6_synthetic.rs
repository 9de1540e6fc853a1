//! The paper's Fig. 6 on synthetic recordings: 50 frames each with only the red, only the
//! green light or only the blue backlight on (a droplet whose glare points move and brighten),
//! mixed by the ASC matrix of the shipped example curves with noise, a few frames overexposed
//! (the paper's green frame 38, Fig. 7). They are corrected with an ASC matrix whose LED
//! spectra are 3 nm off (Ohno-model LEDs at the nominal peaks + 3 nm: a data-sheet peak
//! tolerance), as a real correction would be; the JSON also gives the residual with the exact
//! matrix (noise only). Writes the three-panel plot of the metric and a JSON summary.
//!
//! Run: cargo run --release --example fig6_synthetic -- plots
//! (writes plots/fig6_synthetic.png and plots/fig6_synthetic.json; the frames go to a temporary
//! directory).

#[path = "../tests/colour_common/mod.rs"]
mod colour_common;

use colour_common::{asc_matrix, droplet_lights, only};
use glare::imaging::{
    crosstalk_figure, crosstalk_metric, crosstalk_ratio_figure, mix_frame, write_atomic,
    write_frame, CorrectionOptions, Corrector, MixOptions, Recording,
};
use glare::plot::{self, ImageFormat};
use glare::spectrum::{CameraResponse, SpectralCurve, TransferMatrix};
use serde_json::json;
use std::path::PathBuf;

const FRAMES: usize = 50;
const DARK: f64 = 100.0;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "plots".into()));
    let t = asc_matrix();
    let dir = colour_common::spectra_dir();
    let shifted: Vec<(String, SpectralCurve)> = [
        ("blue", 455.0, 25.0),
        ("green", 521.0, 35.0),
        ("red", 632.0, 18.0),
    ]
    .iter()
    .map(|&(n, p, w)| Ok((n.to_string(), SpectralCurve::led_ohno(p + 3.0, w)?)))
    .collect::<glare::Result<_>>()?;
    let camera = CameraResponse::from_csv_file(&dir.join("camera_rgb.csv"))?;
    let lens = glare::spectrum::transmittance_from_csv_file(&dir.join("lens_apo.csv"))?;
    let t_used = TransferMatrix::from_spectra(
        &shifted,
        &camera,
        Some(&lens),
        json!({"method": "ASC", "note": "LED peaks + 3 nm"}),
    )?;
    let tmp = tempfile::tempdir()?;
    let options = CorrectionOptions {
        dark: vec![DARK],
        saturation: None,
    };
    let corrector = Corrector::new(&t_used, &options)?;
    let exact = Corrector::new(&t, &options)?;
    let mut figures = Vec::new();
    let mut summary = Vec::new();
    // panel order of the paper: (a) red, (b) green, (c) blue backlight
    for (panel, (light, index, overexposed)) in [
        ("red", 2usize, vec![21usize, 22, 23]),
        ("green", 1, vec![38]),
        ("blue", 0, vec![]),
    ]
    .into_iter()
    .enumerate()
    {
        let dir = tmp.path().join(light);
        for j in 0..FRAMES {
            // the glare points brighten and fade as the drop deforms; overexposed frames ×8
            let gain = 0.6 + 0.5 * (j as f64 / 7.0).sin().abs();
            let hot = if overexposed.contains(&(j + 1)) {
                8.0
            } else {
                1.0
            };
            let mut lights = only(droplet_lights(256, 192, gain, j, 1.0), index);
            if hot > 1.0 {
                lights[index].data.iter_mut().for_each(|v| *v *= hot as f32);
            }
            let frame = mix_frame(
                &lights,
                &t,
                &MixOptions {
                    dark: DARK,
                    read_noise: 4.0,
                    gain_e_per_count: Some(2.0),
                    seed: 1000 * panel as u64 + j as u64,
                    ..MixOptions::default()
                },
            )?;
            write_frame(&dir.join(format!("{light}_{j:03}.png")), &frame)?;
        }
        let recording = Recording::open(&dir)?;
        let metric = crosstalk_metric(&recording, &t_used, &corrector, light)?;
        let with_exact = crosstalk_metric(&recording, &t, &exact, light)?;
        let mut fig = crosstalk_figure(&metric);
        fig.title = format!(
            "({}) only the {light} light on: mean of raw channels (dashed), corrected lights (solid)",
            ["a", "b", "c"][panel]
        );
        figures.push(fig);
        let mut ratio = crosstalk_ratio_figure(&metric);
        ratio.title = format!(
            "({}) crosstalk ratio, {light} light",
            ["a", "b", "c"][panel]
        );
        figures.push(ratio);
        summary.push(json!({
            "light": light,
            "frames": metric.frames.len(),
            "clipped_frames": metric.clipped_frames,
            "median_raw_crosstalk": metric.median_raw_crosstalk,
            "median_residual_crosstalk": metric.median_residual_crosstalk,
            "max_residual_crosstalk": metric.max_residual_crosstalk,
            "median_residual_crosstalk_clipped": metric.median_residual_crosstalk_clipped,
            "median_residual_crosstalk_exact_matrix": with_exact.median_residual_crosstalk,
        }));
    }
    std::fs::create_dir_all(&out)?;
    let png = plot::render_grid(&figures, 2, (2000, 1500), ImageFormat::Png)?;
    write_atomic(&out.join("fig6_synthetic.png"), &png)?;
    let report = json!({
        "what": "paper Fig. 6 on synthetic recordings (examples/fig6_synthetic.rs): 50 frames per light, 256×192, \
                 16-bit, dark 100, read noise 4 counts, shot noise 2 e-/count; mixed with the ASC matrix of the \
                 shipped example curves with the lens, corrected with the ASC matrix of Ohno LEDs at the nominal \
                 peaks + 3 nm (the _exact_matrix residual: corrected with the mixing matrix, noise only)",
        "condition_number": t_used.condition_number(),
        "max_entry_difference_of_normalized_T": t.normalized().iter().flatten().zip(t_used.normalized().iter().flatten()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max),
        "lights": summary,
    });
    write_atomic(
        &out.join("fig6_synthetic.json"),
        serde_json::to_string_pretty(&report)?.as_bytes(),
    )?;
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}
