//! One frame: correction, contour, glare points, orders, Δ, shape, flags.

use super::contour::{silhouette, silhouette_on_substrate, substrate_edge, Silhouette};
use super::spots::{find_spots, Spot};
use crate::error::{GlareError, Result};
use crate::geometry::SphericalCap;
use crate::go::GoOptions;
use crate::imaging::{CorrectionOptions, Corrector, Frame};
use crate::render::lateral::sphere_point_px;
use crate::render::Raster;
use crate::rig;
use crate::scene::{Media, Scene};
use crate::spectrum::TransferMatrix;
use serde::Serialize;
use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_2;

/// What a frame is measured against.
#[derive(Debug, Clone)]
pub struct MeasureSetup {
    pub scene: Scene,
    /// The transfer matrix the frames are corrected with (paper Eq. 13).
    pub matrix: TransferMatrix,
    /// Its correction, with the clipping level.
    pub corrector: Corrector,
    /// Stored value at and above which a raw sample counts as clipped (`None`: the largest
    /// count of each frame's bit depth).
    pub saturation: Option<u16>,
    /// Pixels per mm in the focus plane (from the scene's camera).
    pub px_per_mm: f64,
    /// Relative index of the drop at each lateral light's peak (scene order).
    pub m: Vec<f64>,
    /// The ellipsoid inverse of the scene's rig.
    pub shape: super::shape::ShapeInverse,
    /// Where the matrix came from (a file's name, or the scene's ASC matrix), for the report.
    pub matrix_origin: String,
}

impl MeasureSetup {
    pub fn new(scene: &Scene, matrix: TransferMatrix, saturation: Option<u16>) -> Result<Self> {
        scene.validate()?;
        for name in scene
            .lights
            .iter()
            .map(|l| &l.name)
            .chain([&scene.backlight.name])
        {
            if !matrix.lights().contains(name) {
                return Err(GlareError::invalid(
                    "matrix lights",
                    matrix.lights().join(","),
                    format!("a matrix with the scene's light `{name}`"),
                ));
            }
        }
        let corrector = Corrector::new(
            &matrix,
            &CorrectionOptions {
                dark: Vec::new(),
                saturation,
            },
        )?;
        let media = Media::resolve(
            &scene.droplet.medium,
            &scene.surrounding,
            &[scene.temperature_c],
        )?;
        let m = scene
            .lights
            .iter()
            .map(|l| {
                Ok(media
                    .relative_index(scene.temperature_c, l.peak_nm)?
                    .m_relative
                    .re)
            })
            .collect::<Result<_>>()?;
        Ok(MeasureSetup {
            px_per_mm: scene.camera.pinhole()?.pixels_per_mm(),
            scene: scene.clone(),
            matrix,
            corrector,
            saturation,
            m,
            shape: super::shape::ShapeInverse::new(scene)?,
            matrix_origin: "a matrix given by the caller".into(),
        })
    }

    /// The setup of `glare measure`: the matrix of `matrix_file` (a matrix file, or a truth
    /// file's `transfer_matrix`), else the scene's ASC matrix of its LEDs and the shipped camera
    /// and lens curves.
    pub fn for_scene(
        scene: &Scene,
        matrix_file: Option<&std::path::Path>,
        saturation: Option<u16>,
    ) -> Result<Self> {
        let (matrix, origin) = match matrix_file {
            Some(path) => TransferMatrix::from_matrix_or_truth_file(path)?,
            None => (
                crate::render::scene_transfer_matrix(scene)?,
                "the scene's ASC matrix".to_string(),
            ),
        };
        let mut setup = Self::new(scene, matrix, saturation)?;
        setup.matrix_origin = origin;
        Ok(setup)
    }
}

/// A measured glare point.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct MeasuredPoint {
    pub light: String,
    /// Attributed Debye order (None: no prediction near it).
    pub p: Option<u32>,
    /// Sensor position (u, v), px from the frame centre, u right, v up.
    pub sensor_px: [f64; 2],
    /// Corrected counts summed over the spot.
    pub intensity: f64,
    pub peak: f64,
    pub clipped: bool,
}

/// (A, φ) from the ellipsoid inverse.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct ShapeEstimate {
    pub aspect: f64,
    pub rotation_deg: f64,
    pub uncertainty_aspect: f64,
    pub uncertainty_rotation_deg: f64,
    pub residual_px: f64,
    /// The residual is within the pixel error (the ellipsoid model explains the points).
    pub fits: bool,
    /// More than one (A, φ) fits, or φ is undefined (A = 1).
    pub ambiguous: bool,
    pub rotation_defined: bool,
    pub statement: String,
}

/// One frame's measurement.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct FrameMeasurement {
    pub frame: String,
    pub file: String,
    pub silhouette: Option<Silhouette>,
    pub glare_points: Vec<MeasuredPoint>,
    /// Δ = u − u_axis of each lateral light's p = 0 point and the backlight's p = 1, px.
    pub delta_px: BTreeMap<String, f64>,
    pub shape: Option<ShapeEstimate>,
    /// Mean corrected intensity of each light's image over the frame (paper Figs. 6, 11).
    pub mean_intensity: BTreeMap<String, f64>,
    /// Clipped raw pixels (any channel).
    pub clipped_pixels: usize,
    pub flags: Vec<String>,
    /// Why the frame could not be measured at all.
    pub error: Option<String>,
}

impl FrameMeasurement {
    /// A row for a frame that could not be read.
    pub fn unreadable(frame: &str, file: &str, error: &str) -> Self {
        FrameMeasurement {
            frame: frame.into(),
            file: file.into(),
            silhouette: None,
            glare_points: Vec::new(),
            delta_px: BTreeMap::new(),
            shape: None,
            mean_intensity: BTreeMap::new(),
            clipped_pixels: 0,
            flags: vec!["unreadable".into()],
            error: Some(error.into()),
        }
    }
}

/// Each light's corrected image `l = C·I` (paper Eq. 13, float, not clamped) in the matrix's
/// light order, and the clipping mask (any channel at or above the saturation level).
pub fn corrected_planes(setup: &MeasureSetup, frame: &Frame) -> Result<(Vec<Vec<f32>>, Vec<bool>)> {
    let c = setup.corrector.correct_float(frame)?;
    let mask = c.mask.data.iter().map(|&m| m != 0).collect();
    Ok((c.lights.into_iter().map(|p| p.data).collect(), mask))
}

/// Measures one recorded frame (3 channels in the matrix's channel order).
pub fn measure_frame(
    setup: &MeasureSetup,
    frame: &str,
    file: &str,
    image: &Frame,
) -> FrameMeasurement {
    let (width, height) = (image.width(), image.height());
    let npx = image.pixels();
    let raster = Raster {
        width,
        height,
        px_per_mm: setup.px_per_mm,
    };
    let (planes, clipped) = match corrected_planes(setup, image) {
        Ok(p) => p,
        Err(e) => return FrameMeasurement::unreadable(frame, file, &e.to_string()),
    };
    let index = |name: &str| {
        setup
            .matrix
            .lights()
            .iter()
            .position(|l| l == name)
            .unwrap_or(0)
    };
    let mut flags = Vec::new();
    let mean_intensity = setup
        .matrix
        .lights()
        .iter()
        .zip(&planes)
        .map(|(n, p)| {
            (
                n.clone(),
                p.iter().map(|&v| v as f64).sum::<f64>() / npx as f64,
            )
        })
        .collect();
    // silhouette in the backlight image
    let back = &planes[index(&setup.scene.backlight.name)];
    // a sessile drop stands on a substrate whose shadow fills the bottom: the clear background
    // is then that of the top border, and the contour is the cap above the substrate's edge
    let sessile = setup.scene.droplet.contact_angle_deg.is_some();
    let background = border_median(back, &raster, sessile);
    let substrate = sessile
        .then(|| substrate_edge(back, &raster, background))
        .flatten();
    let sil = match substrate {
        _ if background <= 0.0 => None,
        Some(v) => silhouette_on_substrate(back, &raster, 0.5 * background, v),
        None => silhouette(back, &raster, 0.5 * background),
    };
    let sil = sil.filter(|s| s.area_px2 > 50.0);
    if sil.is_none() {
        flags.push("no_drop".to_string());
    }
    if sil.as_ref().is_some_and(|s| s.touches_border) {
        flags.push("drop_cut_by_border".to_string());
    }
    // region: dark pixels of the backlight grown by 4 px
    let region = sil.as_ref().map(|_| {
        let dark: Vec<bool> = back
            .iter()
            .map(|&v| (v as f64) < 0.5 * background)
            .collect();
        dilate(&dilate(&dark, &raster, 2), &raster, 2)
    });
    let mut points = Vec::new();
    let mut delta = BTreeMap::new();
    let found: Vec<Vec<Spot>> = setup
        .scene
        .lights
        .iter()
        .map(|light| {
            let plane = &planes[index(&light.name)];
            find_spots(plane, &raster, region.as_deref(), &clipped, 8.0, 0.03, 3.0)
        })
        .collect();
    for (li, light) in setup.scene.lights.iter().enumerate() {
        if sil.is_none() {
            break; // no drop, no glare points: the frame is flagged `no_drop`
        }
        let predicted = predict(setup, li, sil.as_ref());
        let mut spots = found[li].clone();
        let mut attributed = attribute(&spots, &predicted, sil.as_ref());
        // a clipped pixel's channels no longer obey the transfer matrix, so the correction
        // leaves a residue of another light's clipped glare point (paper Fig. 7): an
        // unattributed clipped spot on top of another light's spot is that residue
        let residue = |k: usize| {
            attributed[k].is_none()
                && spots[k].clipped
                && found.iter().enumerate().any(|(lj, other)| {
                    lj != li
                        && other.iter().any(|o| {
                            (o.sensor_px[0] - spots[k].sensor_px[0])
                                .hypot(o.sensor_px[1] - spots[k].sensor_px[1])
                                < 3.0
                        })
                })
        };
        let keep: Vec<bool> = (0..spots.len()).map(|k| !residue(k)).collect();
        if keep.iter().any(|k| !k) {
            flags.push(format!("clipping_crosstalk:{}", light.name));
            let mut it = keep.iter();
            spots.retain(|_| *it.next().unwrap_or(&true));
            let mut it = keep.iter();
            attributed.retain(|_| *it.next().unwrap_or(&true));
        }
        if spots.is_empty() {
            flags.push(format!("no_glare_point:{}", light.name));
            continue;
        }
        if spots.len() > predicted.len().max(1) {
            flags.push(format!("more_glare_points_than_predicted:{}", light.name));
        }
        if spots.iter().any(|s| s.clipped) {
            flags.push(format!("clipped_glare_point:{}", light.name));
        }
        if attributed.iter().any(Option::is_none) {
            flags.push(format!("unattributed_glare_point:{}", light.name));
        }
        for (s, p) in spots.iter().zip(&attributed) {
            if *p == Some(0) && !delta.contains_key(&light.name) {
                if let Some(sil) = &sil {
                    delta.insert(light.name.clone(), s.sensor_px[0] - sil.axis_u_px);
                }
            }
            points.push(MeasuredPoint {
                light: light.name.clone(),
                p: *p,
                sensor_px: s.sensor_px,
                intensity: s.intensity,
                peak: s.peak,
                clipped: s.clipped,
            });
        }
    }
    // the backlight's p = 1 spot: bright inside the silhouette
    if let (Some(sil), Some(region)) = (&sil, &region) {
        let inner: Vec<bool> = region
            .iter()
            .zip(back)
            .map(|(&r, &v)| r && (v as f64) > 0.5 * background)
            .collect();
        let interior = erode_to_contour(&inner, sil, &raster);
        let spots = find_spots(back, &raster, Some(&interior), &clipped, 8.0, 0.3, 3.0);
        match spots.first() {
            Some(s) => {
                delta.insert(
                    setup.scene.backlight.name.clone(),
                    s.sensor_px[0] - sil.axis_u_px,
                );
                points.push(MeasuredPoint {
                    light: setup.scene.backlight.name.clone(),
                    p: Some(1),
                    sensor_px: s.sensor_px,
                    intensity: s.intensity,
                    peak: s.peak,
                    clipped: s.clipped,
                });
            }
            None if setup.shape.backlight_p1 => {
                flags.push(format!("no_glare_point:{}", setup.scene.backlight.name))
            }
            None => {}
        }
    }
    let shape = match &sil {
        Some(sil) => setup.shape.estimate(sil, &points, &delta),
        None => Err("no contour".to_string()),
    };
    let shape = match shape {
        Ok(s) => {
            if !s.fits {
                flags.push("shape_does_not_fit".to_string());
            }
            if s.ambiguous {
                flags.push("ambiguous_shape".to_string());
            }
            Some(s)
        }
        Err(why) => {
            flags.push(format!("no_shape: {why}"));
            None
        }
    };
    FrameMeasurement {
        frame: frame.into(),
        file: file.into(),
        silhouette: sil,
        glare_points: points,
        delta_px: delta,
        shape,
        mean_intensity,
        clipped_pixels: clipped.iter().filter(|&&c| c).count(),
        flags,
        error: None,
    }
}

/// Median of the frame's outermost 8 pixels on every side, or of the top 8 rows only (`top`:
/// a substrate fills the bottom): the clear background.
fn border_median(plane: &[f32], raster: &Raster, top: bool) -> f64 {
    let (w, h) = (raster.width as usize, raster.height as usize);
    let b = 8.min(w / 4).min(h / 4).max(1);
    let mut v: Vec<f64> = (0..h)
        .flat_map(|r| (0..w).map(move |c| (r, c)))
        .filter(|&(r, c)| r < b || (!top && (c < b || r >= h - b || c >= w - b)))
        .map(|(r, c)| plane[r * w + c] as f64)
        .collect();
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    v.select_nth_unstable_by(mid, f64::total_cmp);
    v[mid]
}

/// Box dilation by `r` pixels.
fn dilate(mask: &[bool], raster: &Raster, r: usize) -> Vec<bool> {
    let (w, h) = (raster.width as usize, raster.height as usize);
    let mut rows = vec![false; w * h];
    for y in 0..h {
        for x in 0..w {
            if mask[y * w + x] {
                for xx in x.saturating_sub(r)..=(x + r).min(w - 1) {
                    rows[y * w + xx] = true;
                }
            }
        }
    }
    let mut out = vec![false; w * h];
    for y in 0..h {
        for x in 0..w {
            if rows[y * w + x] {
                for yy in y.saturating_sub(r)..=(y + r).min(h - 1) {
                    out[yy * w + x] = true;
                }
            }
        }
    }
    out
}

/// Keeps the pixels of `mask` at least 6 px inside the contour's extent around its centre
/// (drops the bright rim of the background at the contour).
fn erode_to_contour(mask: &[bool], sil: &Silhouette, raster: &Raster) -> Vec<bool> {
    let (w, h) = (raster.width as usize, raster.height as usize);
    let (a, b) = (
        (0.5 * sil.width_px - 6.0).max(1.0),
        (0.5 * sil.height_px - 6.0).max(1.0),
    );
    (0..w * h)
        .map(|i| {
            let (u, v) = raster.centre_uv(i % w, i / w);
            let (du, dv) = ((u - sil.axis_u_px) / a, (v - sil.centre_v_px) / b);
            mask[i] && du * du + dv * dv <= 1.0
        })
        .collect()
}

/// Predicted glare points of lateral light `li`: the rig module's visible (bright enough and,
/// on a sessile scene, on the cap) GO orders on the sphere of the contour's size, as
/// (p, relative intensity, sensor position).
fn predict(setup: &MeasureSetup, li: usize, sil: Option<&Silhouette>) -> Vec<(u32, f64, [f64; 2])> {
    let Some(sil) = sil else { return Vec::new() };
    let (Ok(camera), Ok(cap)) = (
        setup.scene.camera.pinhole(),
        setup
            .scene
            .droplet
            .contact_angle_deg
            .map(SphericalCap::new)
            .transpose(),
    ) else {
        return Vec::new();
    };
    // the sphere of the contour: a free drop's centre and mean half-extent, or the cap's sphere
    // (radius from the contact line's width, centre R·cos γ below the substrate edge)
    let (radius_px, centre_v) = match (cap, sil.substrate_v_px) {
        (Some(cap), Some(v_sub)) => {
            let g = crate::units::deg_to_rad(cap.contact_angle_deg());
            let r = 0.5 * sil.width_px / if g < FRAC_PI_2 { g.sin() } else { 1.0 };
            (r, v_sub - r * g.cos())
        }
        _ => (0.25 * (sil.width_px + sil.height_px), sil.centre_v_px),
    };
    let radius_mm = radius_px / setup.px_per_mm;
    let options = GoOptions {
        pmax: setup.scene.study.pmax as u32,
        threshold: setup.scene.study.visibility_threshold,
        ..GoOptions::default()
    };
    let position = setup.scene.lights[li].position();
    let Ok(points) = rig::glare_points(setup.m[li], &position, cap.as_ref(), &options) else {
        return Vec::new();
    };
    points
        .glare_points
        .iter()
        .filter(|g| g.go.visible)
        .filter_map(|g| {
            let px = sphere_point_px(radius_mm, g, &camera)?;
            Some((
                g.go.p,
                g.go.relative_intensity.unwrap_or(1.0),
                [px[0] + sil.axis_u_px, px[1] + centre_v],
            ))
        })
        .collect()
}

/// Orders for `spots` (brightest first): the brightest spot takes the brightest prediction
/// within 35 % of the radius, the others the nearest free prediction within 12 %.
fn attribute(
    spots: &[Spot],
    predicted: &[(u32, f64, [f64; 2])],
    sil: Option<&Silhouette>,
) -> Vec<Option<u32>> {
    let radius = sil.map_or(100.0, |s| 0.25 * (s.width_px + s.height_px));
    let mut taken = vec![false; predicted.len()];
    let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    spots
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let choice = if k == 0 {
                predicted
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| dist(p.2, s.sensor_px) <= 0.35 * radius)
                    .max_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
                    .map(|(i, _)| i)
            } else {
                predicted
                    .iter()
                    .enumerate()
                    .filter(|(i, p)| !taken[*i] && dist(p.2, s.sensor_px) <= 0.12 * radius)
                    .min_by(|a, b| dist(a.1 .2, s.sensor_px).total_cmp(&dist(b.1 .2, s.sensor_px)))
                    .map(|(i, _)| i)
            };
            choice.map(|i| {
                taken[i] = true;
                predicted[i].0
            })
        })
        .collect()
}
