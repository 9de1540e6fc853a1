//! In-memory frames: an RGB recording (interleaved counts) and single-channel planes.

use crate::error::{GlareError, Result};

/// A recorded colour frame: `channels` samples per pixel, interleaved, row-major, in the
/// camera's counts (`0..=max_count()`, 8-bit values kept as they are, not rescaled).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    width: u32,
    height: u32,
    channels: usize,
    bit_depth: u8,
    data: Vec<u16>,
}

impl Frame {
    /// A frame from interleaved samples. Errors: zero size, `channels` = 0, `bit_depth` other
    /// than 8 or 16, a data length ≠ width × height × channels, an 8-bit sample above 255.
    pub fn new(
        width: u32,
        height: u32,
        channels: usize,
        bit_depth: u8,
        data: Vec<u16>,
    ) -> Result<Self> {
        if width == 0 || height == 0 {
            return Err(GlareError::invalid(
                "frame size",
                format!("{width}×{height}"),
                "at least 1×1 pixels",
            ));
        }
        if channels == 0 {
            return Err(GlareError::invalid(
                "frame channels",
                0,
                "at least 1 channel",
            ));
        }
        if bit_depth != 8 && bit_depth != 16 {
            return Err(GlareError::invalid(
                "frame bit depth",
                bit_depth,
                "8 or 16 bits per sample",
            ));
        }
        let expected = width as usize * height as usize * channels;
        if data.len() != expected {
            return Err(GlareError::invalid(
                "frame data length",
                data.len(),
                format!("{width}×{height}×{channels} = {expected} samples"),
            ));
        }
        if bit_depth == 8 {
            if let Some(v) = data.iter().find(|&&v| v > 255) {
                return Err(GlareError::invalid(
                    "8-bit frame sample",
                    v,
                    "a count in 0..=255",
                ));
            }
        }
        Ok(Frame {
            width,
            height,
            channels,
            bit_depth,
            data,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// Samples per pixel (3 for RGB).
    pub fn channels(&self) -> usize {
        self.channels
    }
    /// 8 or 16.
    pub fn bit_depth(&self) -> u8 {
        self.bit_depth
    }
    /// The largest count the format can hold (255 or 65535), the default saturation level.
    pub fn max_count(&self) -> u16 {
        if self.bit_depth == 8 {
            255
        } else {
            u16::MAX
        }
    }
    /// Number of pixels.
    pub fn pixels(&self) -> usize {
        self.width as usize * self.height as usize
    }
    /// The interleaved samples.
    pub fn data(&self) -> &[u16] {
        &self.data
    }
    /// The samples of pixel (x, y).
    pub fn pixel(&self, x: u32, y: u32) -> &[u16] {
        let i = (y as usize * self.width as usize + x as usize) * self.channels;
        &self.data[i..i + self.channels]
    }
    /// Consumes the frame, returning its samples.
    pub fn into_data(self) -> Vec<u16> {
        self.data
    }
}

/// A single-channel image (one light's corrected image, a mask), row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Plane<T> {
    pub width: u32,
    pub height: u32,
    pub data: Vec<T>,
}

impl<T: Copy> Plane<T> {
    /// The value at (x, y).
    pub fn at(&self, x: u32, y: u32) -> T {
        self.data[y as usize * self.width as usize + x as usize]
    }
}
