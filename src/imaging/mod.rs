//! Recorded frames: reading and writing them, the colour correction that separates an RGB
//! frame into one image per light (paper section 2.3, Eq. 13), clipping masks (Fig. 7), the
//! in-situ calibration of the transfer matrix (ISC) and the crosstalk metric (Fig. 6).
//!
//! - [`Frame`]: an interleaved RGB frame in the camera's counts (8- or 16-bit); [`Plane`]: one
//!   single-channel image.
//! - Files: [`read_frame`], [`read_frames`] (every page of a multi-page TIFF), [`write_frame`],
//!   [`write_tiff_pages`], the encoders, and [`write_atomic`] (temporary file + rename, used
//!   for every output). PNG and TIFF, 8/16-bit RGB in; 16-bit or float grayscale out.
//! - [`Corrector`]: `l = C·(I − dark)` per pixel with C from a
//!   [`TransferMatrix`](crate::spectrum::TransferMatrix), rounded and clamped to 16 bits
//!   ([`Corrector::correct`]) or as f32 ([`Corrector::correct_float`]), with the clipping mask
//!   and [`FrameStats`] in the same pass.
//! - [`mix_frame`]: the forward model `I = T̂·l + dark + noise`, clipped: synthetic recordings
//!   with a known answer.
//! - [`Recording`]: the frames of a directory or file, walked in parallel and streaming;
//!   [`correct_recording`] writes a corrected recording (resumable, bad frames reported);
//!   [`calibrate`] is ISC; [`crosstalk_metric`] and [`crosstalk_figure`] are Fig. 6.
//!
//! Inputs are only ever opened for reading.

mod calibrate;
mod correct;
mod cost;
mod frame;
mod io;
mod metric;
mod mix;
mod recording;
mod sequence;

pub use calibrate::{
    calibrate, calibrate_with_progress, frame_statistic, Calibration, CalibrationOptions,
    FrameStatistic, LightCalibration, Statistic,
};
pub use correct::{Corrected, CorrectionOptions, Corrector, FrameStats, Output, CHUNK};
pub use cost::{FrameEstimate, FrameWork};
pub use frame::{Frame, Plane};
pub use io::{
    encode_png_gray16, encode_png_gray8, encode_png_rgb, encode_tiff_gray16, encode_tiff_gray32f,
    encode_tiff_rgb, image_kind, probe, read_frame, read_frames, write_atomic, write_frame,
    write_tiff_pages, ImageKind, TiffPages,
};
pub use metric::{
    crosstalk_figure, crosstalk_metric, crosstalk_metric_with_progress, crosstalk_ratio_figure,
    name_color, CrosstalkMetric, MetricFrame, MetricReport,
};
pub use mix::{mix_frame, MixOptions};
pub use recording::{natural_cmp, page_name, FrameInput, FrameRef, Recording};
pub use sequence::{
    correct_recording, file_part, CorrectReport, FrameOutcome, FrameStatus, OutputFormat,
    SequenceOptions, SequenceReport, MANIFEST, REPORT,
};
