//! A measurement checked by eye: the recorded frame and each light's corrected image around the
//! drop, side by side, with the traced contour and the measured glare points marked.

use super::frame::{corrected_planes, FrameMeasurement, MeasureSetup};
use crate::error::Result;
use crate::imaging::Frame;
use crate::render::preview::{gray8, png_bytes, rgb8};
use image::{Rgb, RgbImage};

/// Pixels between panels.
const GAP: u32 = 6;

/// PNG of [frame | corrected image of each light (matrix order)] around the drop, magnified
/// `zoom`×; contour in yellow, each light's measured glare points as crosses (white on the
/// corrected images, magenta on the frame).
pub fn overlay_png(
    setup: &MeasureSetup,
    image: &Frame,
    m: &FrameMeasurement,
    zoom: u32,
) -> Result<Vec<u8>> {
    let zoom = zoom.clamp(1, 8);
    let (width, height) = (image.width(), image.height());
    let (planes, _) = corrected_planes(setup, image)?;
    // crop: the contour's box grown by 30 %, or the whole frame
    let (cx, cy, half) = match &m.silhouette {
        Some(s) => (
            s.axis_u_px + 0.5 * width as f64,
            0.5 * height as f64 - s.centre_v_px,
            0.65 * s.width_px.max(s.height_px) + 8.0,
        ),
        None => (
            0.5 * width as f64,
            0.5 * height as f64,
            0.5 * width.max(height) as f64,
        ),
    };
    let x0 = (cx - half).floor().max(0.0) as u32;
    let y0 = (cy - half).floor().max(0.0) as u32;
    let cw = ((2.0 * half).ceil() as u32).min(width - x0.min(width));
    let ch = ((2.0 * half).ceil() as u32).min(height - y0.min(height));
    let crop = |img: &RgbImage| -> RgbImage {
        let mut out = RgbImage::new(cw * zoom, ch * zoom);
        for y in 0..ch * zoom {
            for x in 0..cw * zoom {
                out.put_pixel(x, y, *img.get_pixel(x0 + x / zoom, y0 + y / zoom));
            }
        }
        out
    };
    let to_panel = |uv: [f64; 2]| -> (i64, i64) {
        let x = (uv[0] + 0.5 * width as f64 - x0 as f64) * zoom as f64;
        let y = (0.5 * height as f64 - uv[1] - y0 as f64) * zoom as f64;
        (x.floor() as i64, y.floor() as i64)
    };
    let mark = |img: &mut RgbImage, uv: [f64; 2], color: Rgb<u8>, arm: i64| {
        let (x, y) = to_panel(uv);
        for d in -arm..=arm {
            for (px, py) in [(x + d, y), (x, y + d)] {
                if d.abs() > 1
                    && px >= 0
                    && py >= 0
                    && (px as u32) < img.width()
                    && (py as u32) < img.height()
                {
                    img.put_pixel(px as u32, py as u32, color);
                }
            }
        }
    };
    let contour = |img: &mut RgbImage| {
        if let Some(s) = &m.silhouette {
            for p in &s.contour_px {
                let (x, y) = to_panel(*p);
                if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
                    img.put_pixel(x as u32, y as u32, Rgb([230, 200, 0]));
                }
            }
        }
    };
    let arm = 4 * zoom as i64;
    let mut panels = Vec::new();
    let gain = 65535.0 / f64::from(image.max_count());
    let mut frame = crop(&rgb8(width, height, image.data(), gain)?);
    contour(&mut frame);
    for p in &m.glare_points {
        mark(&mut frame, p.sensor_px, Rgb([255, 0, 255]), arm);
    }
    panels.push(frame);
    for (name, plane) in setup.matrix.lights().iter().zip(&planes) {
        let mut hi = 0.0f64;
        for y in y0..y0 + ch {
            for x in x0..x0 + cw {
                hi = hi.max(plane[(y * width + x) as usize] as f64);
            }
        }
        let mut panel = crop(&gray8(width, height, plane, 0.0, hi.max(1.0))?);
        contour(&mut panel);
        for p in m.glare_points.iter().filter(|p| &p.light == name) {
            mark(&mut panel, p.sensor_px, Rgb([255, 60, 60]), arm);
        }
        panels.push(panel);
    }
    let (pw, ph) = (cw * zoom, ch * zoom);
    let n = panels.len() as u32;
    let mut out = RgbImage::from_pixel(n * pw + (n - 1) * GAP, ph, Rgb([255, 255, 255]));
    for (k, panel) in panels.iter().enumerate() {
        image::imageops::replace(&mut out, panel, (k as u32 * (pw + GAP)) as i64, 0);
    }
    png_bytes(&out)
}
