//! Frame files for the renderer and the measurement: 16-bit RGB PNG, written atomically.
//!
//! Stand-in for the colour module's frame I/O (`imaging`: PNG/TIFF 8/16-bit) until it lands on
//! main; then this file goes and both sides use that module.

use crate::error::{GlareError, Result};
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |e: std::io::Error| GlareError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

/// A 16-bit RGB PNG of interleaved samples.
pub fn encode_png_rgb16(width: u32, height: u32, rgb: &[u16]) -> Result<Vec<u8>> {
    let buffer: image::ImageBuffer<image::Rgb<u16>, Vec<u16>> =
        image::ImageBuffer::from_raw(width, height, rgb.to_vec()).ok_or_else(|| {
            GlareError::invalid("frame data", rgb.len(), "width × height × 3 samples")
        })?;
    let mut out = std::io::Cursor::new(Vec::new());
    buffer
        .write_to(&mut out, image::ImageOutputFormat::Png)
        .map_err(|e| GlareError::invalid("PNG encoding", e, "an encodable frame"))?;
    Ok(out.into_inner())
}

/// Reads a PNG as interleaved 16-bit RGB (8-bit files are scaled ×257; gray is replicated).
pub fn read_png_rgb16(path: &Path) -> Result<(u32, u32, Vec<u16>)> {
    let img = image::open(path).map_err(|e| GlareError::Io {
        path: path.display().to_string(),
        message: format!("not a readable image: {e}"),
    })?;
    let rgb = img.to_rgb16();
    Ok((rgb.width(), rgb.height(), rgb.into_raw()))
}
