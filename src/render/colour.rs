//! The scene's own transfer matrix (ASC, paper Eqs. 11–13): each light's LED spectrum (the
//! scene's peak and FWHM, Ohno's model, unit power) through the shipped camera channel curves
//! and lens transmittance (`references/spectra/camera_rgb.csv`, `lens_apo.csv`, parametric
//! stand-ins written by `make_camera_rgb.py`). The renderer mixes with it and `glare measure`
//! corrects with it when no `--matrix` is given, so both ends share one colour chain.

use crate::error::Result;
use crate::scene::Scene;
use crate::spectrum::{self, CameraResponse, SpectralCurve, TransferMatrix};
use serde_json::json;

/// The shipped RGB channel sensitivities (a parametric stand-in, not a measured camera).
pub const CAMERA_CSV: &str = include_str!("../../references/spectra/camera_rgb.csv");
/// The shipped objective transmittance (a parametric stand-in).
pub const LENS_CSV: &str = include_str!("../../references/spectra/lens_apo.csv");

/// The lights of `scene` in matrix order: the lateral lights, then the backlight.
pub fn light_names(scene: &Scene) -> Vec<String> {
    scene
        .lights
        .iter()
        .chain([&scene.backlight])
        .map(|l| l.name.clone())
        .collect()
}

/// The ASC transfer matrix of `scene`'s LEDs through the shipped camera and lens curves.
pub fn scene_transfer_matrix(scene: &Scene) -> Result<TransferMatrix> {
    let camera = CameraResponse::from_csv_str(CAMERA_CSV, "references/spectra/camera_rgb.csv")?;
    let lens = spectrum::transmittance_from_csv_str(LENS_CSV, "references/spectra/lens_apo.csv")?;
    let mut lights = Vec::new();
    for l in scene.lights.iter().chain([&scene.backlight]) {
        let spd = SpectralCurve::led_ohno(l.peak_nm, l.fwhm_nm)?;
        lights.push((l.name.clone(), spd.scaled(1.0 / spd.integral())?));
    }
    let source = json!({
        "method": "ASC of the scene",
        "lights": scene.lights.iter().chain([&scene.backlight]).map(|l| json!({
            "name": l.name, "peak_nm": l.peak_nm, "fwhm_nm": l.fwhm_nm,
            "spectrum": "Ohno LED model, unit power",
        })).collect::<Vec<_>>(),
        "camera": "references/spectra/camera_rgb.csv (parametric stand-in)",
        "lens": "references/spectra/lens_apo.csv (parametric stand-in)",
    });
    TransferMatrix::from_spectra(&lights, &camera, Some(&lens), source)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_matrix_is_the_asc_of_the_shipped_curves() {
        let scene = crate::ellipsoid::paper_encoding_scene();
        let t = scene_transfer_matrix(&scene).unwrap();
        assert_eq!(t.lights(), light_names(&scene).as_slice());
        assert_eq!(t.channels(), ["R", "G", "B"]);
        // brute force: t_ki by the midpoint rule on a 0.05 nm grid
        let camera = CameraResponse::from_csv_str(CAMERA_CSV, "camera").unwrap();
        let lens = spectrum::transmittance_from_csv_str(LENS_CSV, "lens").unwrap();
        for (i, l) in scene.lights.iter().chain([&scene.backlight]).enumerate() {
            let spd = SpectralCurve::led_ohno(l.peak_nm, l.fwhm_nm).unwrap();
            let norm = spd.integral();
            for k in 0..3 {
                let sum: f64 = (0..8000)
                    .map(|j| {
                        let nm = 380.0 + 0.05 * (j as f64 + 0.5);
                        spd.value_at(nm) / norm * camera.curve(k).value_at(nm) * lens.value_at(nm)
                    })
                    .sum::<f64>()
                    * 0.05;
                let rel = (t.raw()[k][i] - sum).abs() / t.column_max()[i];
                assert!(rel < 1e-3, "{} {k}: {} vs {sum}", l.name, t.raw()[k][i]);
            }
        }
        // the crosstalk of Fig. 4: the green LED is seen in blue and red too, below its own G
        let g = t.light_index("green").unwrap();
        let col: Vec<f64> = t.normalized().iter().map(|row| row[g]).collect();
        assert!(col[1] == 1.0 && col[0] > 0.01 && col[2] > 0.01, "{col:?}");
    }
}
