//! Frames in and out: PNG and TIFF (8/16-bit RGB, multi-page TIFF) read, 16-bit and float
//! grayscale written, every write through a temporary file and a rename.

use super::frame::{Frame, Plane};
use crate::error::{GlareError, Result};
use std::fs::File;
use std::io::{BufReader, Cursor, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Largest decoded frame accepted, bytes (a 16-bit RGB 16k × 16k frame is 1.5 GiB).
const MAX_DECODED_BYTES: usize = 2 << 30;

/// The image formats read and written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageKind {
    Png,
    Tiff,
}

/// The format from a file name's extension (`.png`, `.tif`, `.tiff`, any case).
pub fn image_kind(path: &Path) -> Option<ImageKind> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "png" => Some(ImageKind::Png),
        "tif" | "tiff" => Some(ImageKind::Tiff),
        _ => None,
    }
}

fn io_error(path: &Path, e: impl std::fmt::Display) -> GlareError {
    GlareError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

fn format_error(path: &Path, message: impl Into<String>) -> GlareError {
    GlareError::Io {
        path: path.display().to_string(),
        message: message.into(),
    }
}

/// Reads a single-image file (PNG, or a TIFF with one page) as a frame. A multi-page TIFF is
/// an error here (use [`read_frames`]). Errors name the file and say what was found: not an
/// image, corrupt data, or a frame that is not 8/16-bit RGB.
pub fn read_frame(path: &Path) -> Result<Frame> {
    match image_kind(path) {
        Some(ImageKind::Png) => read_png(path),
        Some(ImageKind::Tiff) => {
            let mut pages = TiffPages::open(path)?;
            let frame = pages.read_current()?;
            if pages.more() {
                return Err(format_error(
                    path,
                    "a multi-page TIFF; read it with read_frames (every page is a frame)",
                ));
            }
            Ok(frame)
        }
        None => Err(unknown_kind(path)),
    }
}

/// Reads every frame of a file: one for PNG, every page for TIFF.
pub fn read_frames(path: &Path) -> Result<Vec<Frame>> {
    match image_kind(path) {
        Some(ImageKind::Png) => Ok(vec![read_png(path)?]),
        Some(ImageKind::Tiff) => {
            let mut pages = TiffPages::open(path)?;
            let mut out = vec![pages.read_current()?];
            while pages.more() {
                pages.advance()?;
                out.push(pages.read_current()?);
            }
            Ok(out)
        }
        None => Err(unknown_kind(path)),
    }
}

fn unknown_kind(path: &Path) -> GlareError {
    GlareError::invalid("frame file", path.display(), "a .png, .tif or .tiff file")
}

/// Width, height and a description of the first image of a file, from its header only.
pub fn probe(path: &Path) -> Result<(u32, u32)> {
    match image_kind(path) {
        Some(ImageKind::Png) => {
            let file = File::open(path).map_err(|e| io_error(path, e))?;
            let decoder = png::Decoder::new(BufReader::new(file));
            let reader = decoder
                .read_info()
                .map_err(|e| format_error(path, format!("not a readable PNG: {e}")))?;
            let info = reader.info();
            check_png_color(path, info.color_type, info.bit_depth)?;
            Ok((info.width, info.height))
        }
        Some(ImageKind::Tiff) => {
            let mut pages = TiffPages::open(path)?;
            pages.check_color()?;
            pages.dimensions()
        }
        None => Err(unknown_kind(path)),
    }
}

fn check_png_color(path: &Path, color: png::ColorType, depth: png::BitDepth) -> Result<()> {
    if color != png::ColorType::Rgb {
        return Err(format_error(
            path,
            format!(
                "PNG colour type {color:?}: a frame must be RGB (3 channels, no alpha, no palette)"
            ),
        ));
    }
    if depth != png::BitDepth::Eight && depth != png::BitDepth::Sixteen {
        return Err(format_error(
            path,
            format!("PNG bit depth {depth:?}: a frame must be 8- or 16-bit RGB"),
        ));
    }
    Ok(())
}

fn read_png(path: &Path) -> Result<Frame> {
    let file = File::open(path).map_err(|e| io_error(path, e))?;
    let mut decoder = png::Decoder::new_with_limits(
        BufReader::new(file),
        png::Limits {
            bytes: MAX_DECODED_BYTES,
        },
    );
    decoder.set_transformations(png::Transformations::IDENTITY);
    let mut reader = decoder
        .read_info()
        .map_err(|e| format_error(path, format!("not a readable PNG: {e}")))?;
    let (color, depth) = reader.output_color_type();
    check_png_color(path, color, depth)?;
    let mut buf = vec![0u8; reader.output_buffer_size()];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| format_error(path, format!("corrupt PNG data: {e}")))?;
    buf.truncate(info.buffer_size());
    let (w, h) = (info.width, info.height);
    let data: Vec<u16> = if depth == png::BitDepth::Sixteen {
        // PNG stores 16-bit samples big-endian
        buf.chunks_exact(2)
            .map(|b| u16::from_be_bytes([b[0], b[1]]))
            .collect()
    } else {
        buf.iter().map(|&b| u16::from(b)).collect()
    };
    let bits = if depth == png::BitDepth::Sixteen {
        16
    } else {
        8
    };
    Frame::new(w, h, 3, bits, data).map_err(|e| format_error(path, e.to_string()))
}

/// Sequential access to the pages of a TIFF file.
pub struct TiffPages {
    path: PathBuf,
    decoder: tiff::decoder::Decoder<BufReader<File>>,
    page: usize,
}

impl TiffPages {
    /// Opens a TIFF file at its first page.
    pub fn open(path: &Path) -> Result<Self> {
        let file = File::open(path).map_err(|e| io_error(path, e))?;
        let mut limits = tiff::decoder::Limits::default();
        limits.decoding_buffer_size = MAX_DECODED_BYTES;
        limits.ifd_value_size = 64 << 20;
        limits.intermediate_buffer_size = MAX_DECODED_BYTES;
        let decoder = tiff::decoder::Decoder::new(BufReader::new(file))
            .map_err(|e| format_error(path, format!("not a readable TIFF: {e}")))?
            .with_limits(limits);
        Ok(TiffPages {
            path: path.to_path_buf(),
            decoder,
            page: 0,
        })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Index of the current page (0-based).
    pub fn page(&self) -> usize {
        self.page
    }

    /// Whether a page follows the current one.
    pub fn more(&self) -> bool {
        self.decoder.more_images()
    }

    /// Moves to the next page (reads its directory only).
    pub fn advance(&mut self) -> Result<()> {
        self.decoder
            .next_image()
            .map_err(|e| self.error(format!("page {}: {e}", self.page + 1)))?;
        self.page += 1;
        Ok(())
    }

    fn error(&self, message: impl Into<String>) -> GlareError {
        format_error(&self.path, message)
    }

    /// Width and height of the current page.
    pub fn dimensions(&mut self) -> Result<(u32, u32)> {
        let page = self.page;
        self.decoder
            .dimensions()
            .map_err(|e| self.error(format!("page {page}: {e}")))
    }

    fn check_color(&mut self) -> Result<u8> {
        let page = self.page;
        let color = self
            .decoder
            .colortype()
            .map_err(|e| self.error(format!("page {page}: {e}")))?;
        match color {
            tiff::ColorType::RGB(8) => Ok(8),
            tiff::ColorType::RGB(16) => Ok(16),
            other => Err(self.error(format!(
                "page {page}: TIFF colour type {other:?}: a frame must be 8- or 16-bit RGB (3 channels, no alpha)"
            ))),
        }
    }

    /// Decodes the current page.
    pub fn read_current(&mut self) -> Result<Frame> {
        let bits = self.check_color()?;
        let (w, h) = self.dimensions()?;
        let page = self.page;
        let planar = self
            .decoder
            .find_tag_unsigned::<u16>(tiff::tags::Tag::PlanarConfiguration)
            .ok()
            .flatten()
            == Some(2);
        let mut result = tiff::decoder::DecodingResult::U8(Vec::new());
        self.decoder
            .read_image_to_buffer(&mut result)
            .map_err(|e| self.error(format!("page {page}: corrupt TIFF data: {e}")))?;
        let mut data: Vec<u16> = match result {
            tiff::decoder::DecodingResult::U8(v) if bits == 8 => {
                v.into_iter().map(u16::from).collect()
            }
            tiff::decoder::DecodingResult::U16(v) if bits == 16 => v,
            _ => {
                return Err(self.error(format!(
                    "page {page}: samples are not unsigned integers (signed or float TIFF); a frame must be 8- or 16-bit unsigned RGB"
                )))
            }
        };
        let n = w as usize * h as usize;
        if data.len() != 3 * n {
            return Err(self.error(format!(
                "page {page}: decoded {} samples for {w}×{h} RGB (expected {})",
                data.len(),
                3 * n
            )));
        }
        if planar {
            // PlanarConfiguration = 2: RRR… GGG… BBB… → interleave
            let mut inter = vec![0u16; 3 * n];
            for (i, px) in inter.chunks_exact_mut(3).enumerate() {
                px[0] = data[i];
                px[1] = data[n + i];
                px[2] = data[2 * n + i];
            }
            data = inter;
        }
        Frame::new(w, h, 3, bits, data).map_err(|e| self.error(e.to_string()))
    }
}

static TMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` through a temporary sibling and a rename, so that `path` is either
/// absent, its old content, or the complete new content; never half-written.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(d) = dir {
        std::fs::create_dir_all(d).map_err(|e| io_error(d, e))?;
    }
    let name = path
        .file_name()
        .ok_or_else(|| GlareError::invalid("output path", path.display(), "a file path"))?;
    let tmp = path.with_file_name(format!(
        ".{}.tmp-{}-{}",
        name.to_string_lossy(),
        std::process::id(),
        TMP_COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let result = (|| {
        let mut f = File::create(&tmp)?;
        f.write_all(bytes)?;
        f.flush()
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io_error(&tmp, e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io_error(path, e)
    })
}

fn encode_error(what: &str, e: impl std::fmt::Display) -> GlareError {
    GlareError::Io {
        path: what.to_string(),
        message: e.to_string(),
    }
}

fn png_bytes(
    width: u32,
    height: u32,
    color: png::ColorType,
    depth: png::BitDepth,
    samples: &[u8],
) -> Result<Vec<u8>> {
    let mut out = Vec::with_capacity(samples.len() / 2 + 1024);
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(color);
        enc.set_depth(depth);
        // fdeflate: fast, and still a plain zlib stream every PNG reader accepts
        enc.set_compression(png::Compression::Fast);
        enc.set_filter(png::FilterType::Up);
        let mut writer = enc
            .write_header()
            .map_err(|e| encode_error("PNG encoder", e))?;
        writer
            .write_image_data(samples)
            .map_err(|e| encode_error("PNG encoder", e))?;
        writer
            .finish()
            .map_err(|e| encode_error("PNG encoder", e))?;
    }
    Ok(out)
}

fn be_bytes(data: &[u16]) -> Vec<u8> {
    let mut bytes = vec![0u8; data.len() * 2];
    for (b, v) in bytes.chunks_exact_mut(2).zip(data) {
        b.copy_from_slice(&v.to_be_bytes());
    }
    bytes
}

/// A 16-bit grayscale PNG of a plane.
pub fn encode_png_gray16(plane: &Plane<u16>) -> Result<Vec<u8>> {
    png_bytes(
        plane.width,
        plane.height,
        png::ColorType::Grayscale,
        png::BitDepth::Sixteen,
        &be_bytes(&plane.data),
    )
}

/// An 8-bit grayscale PNG of a plane (masks: 0 or 255).
pub fn encode_png_gray8(plane: &Plane<u8>) -> Result<Vec<u8>> {
    png_bytes(
        plane.width,
        plane.height,
        png::ColorType::Grayscale,
        png::BitDepth::Eight,
        &plane.data,
    )
}

/// An RGB PNG of a frame at its bit depth.
pub fn encode_png_rgb(frame: &Frame) -> Result<Vec<u8>> {
    if frame.channels() != 3 {
        return Err(GlareError::invalid(
            "frame channels",
            frame.channels(),
            "3 (RGB) to write a PNG",
        ));
    }
    if frame.bit_depth() == 16 {
        png_bytes(
            frame.width(),
            frame.height(),
            png::ColorType::Rgb,
            png::BitDepth::Sixteen,
            &be_bytes(frame.data()),
        )
    } else {
        let bytes: Vec<u8> = frame.data().iter().map(|&v| v as u8).collect();
        png_bytes(
            frame.width(),
            frame.height(),
            png::ColorType::Rgb,
            png::BitDepth::Eight,
            &bytes,
        )
    }
}

/// An uncompressed 16-bit grayscale TIFF of a plane.
pub fn encode_tiff_gray16(plane: &Plane<u16>) -> Result<Vec<u8>> {
    let mut out = Cursor::new(Vec::with_capacity(plane.data.len() * 2 + 4096));
    tiff::encoder::TiffEncoder::new(&mut out)
        .and_then(|mut e| {
            e.write_image::<tiff::encoder::colortype::Gray16>(
                plane.width,
                plane.height,
                &plane.data,
            )
        })
        .map_err(|e| encode_error("TIFF encoder", e))?;
    Ok(out.into_inner())
}

/// An uncompressed 32-bit float grayscale TIFF of a plane.
pub fn encode_tiff_gray32f(plane: &Plane<f32>) -> Result<Vec<u8>> {
    let mut out = Cursor::new(Vec::with_capacity(plane.data.len() * 4 + 4096));
    tiff::encoder::TiffEncoder::new(&mut out)
        .and_then(|mut e| {
            e.write_image::<tiff::encoder::colortype::Gray32Float>(
                plane.width,
                plane.height,
                &plane.data,
            )
        })
        .map_err(|e| encode_error("TIFF encoder", e))?;
    Ok(out.into_inner())
}

/// An uncompressed RGB TIFF with one page per frame (all frames at the bit depth of the first).
pub fn encode_tiff_rgb(frames: &[Frame]) -> Result<Vec<u8>> {
    let Some(first) = frames.first() else {
        return Err(GlareError::invalid("TIFF pages", 0, "at least one frame"));
    };
    let bits = first.bit_depth();
    let mut out = Cursor::new(Vec::new());
    let mut enc =
        tiff::encoder::TiffEncoder::new(&mut out).map_err(|e| encode_error("TIFF encoder", e))?;
    for (i, f) in frames.iter().enumerate() {
        if f.channels() != 3 || f.bit_depth() != bits {
            return Err(GlareError::invalid(
                format!("TIFF page {i}"),
                format!("{} channels, {} bits", f.channels(), f.bit_depth()),
                format!("3 channels at {bits} bits like page 0"),
            ));
        }
        let r = if bits == 16 {
            enc.write_image::<tiff::encoder::colortype::RGB16>(f.width(), f.height(), f.data())
        } else {
            let bytes: Vec<u8> = f.data().iter().map(|&v| v as u8).collect();
            enc.write_image::<tiff::encoder::colortype::RGB8>(f.width(), f.height(), &bytes)
        };
        r.map_err(|e| encode_error("TIFF encoder", e))?;
    }
    Ok(out.into_inner())
}

/// Writes a frame as RGB PNG or (single-page) TIFF, chosen by the extension, atomically.
pub fn write_frame(path: &Path, frame: &Frame) -> Result<()> {
    let bytes = match image_kind(path) {
        Some(ImageKind::Png) => encode_png_rgb(frame)?,
        Some(ImageKind::Tiff) => encode_tiff_rgb(std::slice::from_ref(frame))?,
        None => return Err(unknown_kind(path)),
    };
    write_atomic(path, &bytes)
}

/// Writes frames as the pages of one TIFF file, atomically.
pub fn write_tiff_pages(path: &Path, frames: &[Frame]) -> Result<()> {
    write_atomic(path, &encode_tiff_rgb(frames)?)
}
