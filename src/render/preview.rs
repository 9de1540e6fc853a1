//! 8-bit previews of 16-bit frames and planes (for galleries and quick looks).

use crate::error::{GlareError, Result};

/// An 8-bit RGB buffer of a 16-bit interleaved RGB frame, each channel scaled by `gain`
/// (65535/gain maps to 255) with a display gamma of 1/2.2.
pub fn rgb8(width: u32, height: u32, rgb16: &[u16], gain: f64) -> Result<image::RgbImage> {
    let data: Vec<u8> = rgb16
        .iter()
        .map(|&v| {
            (((v as f64 / 65535.0 * gain).clamp(0.0, 1.0)).powf(1.0 / 2.2) * 255.0).round() as u8
        })
        .collect();
    image::RgbImage::from_raw(width, height, data)
        .ok_or_else(|| GlareError::invalid("frame data", rgb16.len(), "width × height × 3 samples"))
}

/// A false-colour (gray) 8-bit image of a plane: `lo` → 0, `hi` → 255, gamma 1/2.2.
pub fn gray8(width: u32, height: u32, plane: &[f32], lo: f64, hi: f64) -> Result<image::RgbImage> {
    let span = (hi - lo).max(1e-300);
    let data: Vec<u8> = plane
        .iter()
        .flat_map(|&v| {
            let g =
                (((v as f64 - lo) / span).clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0).round() as u8;
            [g, g, g]
        })
        .collect();
    image::RgbImage::from_raw(width, height, data)
        .ok_or_else(|| GlareError::invalid("plane data", plane.len(), "width × height values"))
}

/// PNG bytes of an 8-bit RGB image.
pub fn png_bytes(img: &image::RgbImage) -> Result<Vec<u8>> {
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageOutputFormat::Png)
        .map_err(|e| GlareError::invalid("PNG encoding", e, "an encodable image"))?;
    Ok(out.into_inner())
}

/// A crop of `img` around image point (x, y), `half` pixels each way, magnified `zoom`× by pixel
/// replication.
pub fn crop_zoom(img: &image::RgbImage, x: f64, y: f64, half: u32, zoom: u32) -> image::RgbImage {
    let (w, h) = img.dimensions();
    let x0 = (x.round() as i64 - half as i64).clamp(0, w.saturating_sub(1) as i64) as u32;
    let y0 = (y.round() as i64 - half as i64).clamp(0, h.saturating_sub(1) as i64) as u32;
    let cw = (2 * half).min(w - x0);
    let ch = (2 * half).min(h - y0);
    let mut out = image::RgbImage::new(cw * zoom, ch * zoom);
    for yy in 0..ch * zoom {
        for xx in 0..cw * zoom {
            out.put_pixel(xx, yy, *img.get_pixel(x0 + xx / zoom, y0 + yy / zoom));
        }
    }
    out
}
