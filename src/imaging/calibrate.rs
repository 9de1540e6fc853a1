//! In-situ colour correction (ISC, paper section 2.3): the transfer matrix from calibration
//! recordings, one per light, each made with only that light on.
//!
//! For each light i and channel k, a per-frame statistic of channel k (the maximum, as in the
//! paper, or a high percentile, or the mean) is taken over the pixels where no channel is
//! saturated, the dark level subtracted, and averaged over the frames: that is t_ki up to the
//! light's (arbitrary) brightness, which the column normalisation of [`TransferMatrix`]
//! removes. The spread over frames gives the standard error of each coefficient.
//!
//! Saturated pixels are excluded in all channels at once: a pixel clipped in its bright channel
//! would otherwise lower that channel's statistic against the others (paper Fig. 7).

use super::frame::Frame;
use super::recording::{FrameInput, Recording};
use crate::error::{GlareError, Result};
use crate::progress::Progress;
use crate::spectrum::TransferMatrix;
use serde_json::json;
use std::sync::Mutex;

/// The per-frame statistic of a channel.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "kind", content = "value", rename_all = "kebab-case")]
pub enum Statistic {
    /// The largest value (paper section 2.3). Biased upward by noise on the weak channels.
    Max,
    /// The P-th percentile (0 < P ≤ 100), nearest rank: robust to hot pixels and noise peaks.
    Percentile(f64),
    /// The mean: unbiased by noise (with the right dark level), but it weights the dark
    /// background; use it on frames filled by the light.
    Mean,
}

impl Statistic {
    fn validate(self) -> Result<Self> {
        if let Statistic::Percentile(p) = self {
            if !(p.is_finite() && p > 0.0 && p <= 100.0) {
                return Err(GlareError::invalid(
                    "percentile",
                    p,
                    "a number in (0, 100], e.g. 99.9",
                ));
            }
        }
        Ok(self)
    }

    /// The model line of an ISC matrix made with this statistic.
    pub fn isc_model(self) -> String {
        format!(
            "ISC (paper section 2.3): per frame the {} of each channel over pixels with no channel ≥ saturation, \
             minus dark, averaged over frames; columns normalised to a largest entry of 1",
            self.describe()
        )
    }

    /// A short description (`max`, `percentile 99.9`, `mean`).
    pub fn describe(self) -> String {
        match self {
            Statistic::Max => "max".into(),
            Statistic::Percentile(p) => format!("percentile {p}"),
            Statistic::Mean => "mean".into(),
        }
    }
}

/// Options of [`calibrate`].
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationOptions {
    pub statistic: Statistic,
    /// Saturation level: pixels with any channel ≥ it are excluded (`None`: the frame's
    /// largest count).
    pub saturation: Option<u16>,
    /// Dark level per channel (empty = 0, one value = all channels), subtracted from the
    /// statistic.
    pub dark: Vec<f64>,
    /// Channel names of the frames (3 for RGB).
    pub channels: Vec<String>,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        CalibrationOptions {
            statistic: Statistic::Max,
            saturation: None,
            dark: Vec::new(),
            channels: vec!["R".into(), "G".into(), "B".into()],
        }
    }
}

/// A channel statistic over the unsaturated pixels of one frame.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrameStatistic {
    /// Per channel, counts (dark not subtracted).
    pub values: Vec<f64>,
    pub pixels_used: u64,
    pub pixels_excluded: u64,
}

/// `statistic` of each channel of `frame` over the pixels where no channel reaches
/// `saturation`. `None` when every pixel is saturated.
pub fn frame_statistic(
    frame: &Frame,
    statistic: Statistic,
    saturation: u16,
) -> Result<Option<FrameStatistic>> {
    let statistic = statistic.validate()?;
    let k = frame.channels();
    let mut used = 0u64;
    let mut max = vec![0u16; k];
    let mut sum = vec![0u64; k];
    let mut hist = match statistic {
        Statistic::Percentile(_) => vec![vec![0u32; 1 << 16]; k],
        _ => Vec::new(),
    };
    for px in frame.data().chunks_exact(k) {
        if px.iter().any(|&v| v >= saturation) {
            continue;
        }
        used += 1;
        for (c, &v) in px.iter().enumerate() {
            max[c] = max[c].max(v);
            sum[c] += u64::from(v);
            if let Some(h) = hist.get_mut(c) {
                h[usize::from(v)] += 1;
            }
        }
    }
    let excluded = frame.pixels() as u64 - used;
    if used == 0 {
        return Ok(None);
    }
    let values = (0..k)
        .map(|c| match statistic {
            Statistic::Max => f64::from(max[c]),
            Statistic::Mean => sum[c] as f64 / used as f64,
            Statistic::Percentile(p) => {
                // nearest rank: the smallest value with at least ⌈p/100·N⌉ pixels at or below
                let rank = ((p / 100.0 * used as f64).ceil() as u64).max(1);
                let mut seen = 0u64;
                let mut value = 0usize;
                for (v, &count) in hist[c].iter().enumerate() {
                    seen += u64::from(count);
                    if seen >= rank {
                        value = v;
                        break;
                    }
                }
                value as f64
            }
        })
        .collect();
    Ok(Some(FrameStatistic {
        values,
        pixels_used: used,
        pixels_excluded: excluded,
    }))
}

/// What the calibration of one light used.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LightCalibration {
    pub light: String,
    pub input: std::path::PathBuf,
    pub frames_used: usize,
    /// Frames in which every pixel was saturated (nothing to measure).
    pub frames_fully_saturated: Vec<String>,
    /// Frames that could not be read: (name, error).
    pub frames_failed: Vec<(String, String)>,
    /// Unsaturated pixels used, over all frames.
    pub pixels_used: u64,
    /// Pixels excluded because a channel was saturated, over all frames.
    pub pixels_excluded: u64,
    /// Mean over frames of the statistic minus dark, per channel: the raw column t_·i.
    pub coefficients: Vec<f64>,
    /// Standard error of each coefficient (standard deviation over frames / √frames; 0 for
    /// one frame).
    pub standard_error: Vec<f64>,
}

impl LightCalibration {
    /// One line: frames used, pixels excluded, fully saturated and unreadable frames.
    pub fn summary(&self) -> String {
        format!(
            "{}: {} frames used from {}, {} pixels excluded (saturated), {} fully saturated frames, {} unreadable",
            self.light,
            self.frames_used,
            self.input.display(),
            self.pixels_excluded,
            self.frames_fully_saturated.len(),
            self.frames_failed.len()
        )
    }
}

/// ISC: the transfer matrix and what each light's calibration used.
#[derive(Debug, Clone)]
pub struct Calibration {
    pub matrix: TransferMatrix,
    pub lights: Vec<LightCalibration>,
}

/// Builds T from one calibration recording per light (`(name, recording)`, in the order of
/// the matrix's columns). Unreadable frames are listed and skipped; a light with no usable
/// frame is an error.
pub fn calibrate(
    lights: &[(String, Recording)],
    options: &CalibrationOptions,
) -> Result<Calibration> {
    calibrate_with_progress(lights, options, &crate::progress::Silent)
}

/// [`calibrate`], counting the frames visited on `progress` (the total announced first).
pub fn calibrate_with_progress(
    lights: &[(String, Recording)],
    options: &CalibrationOptions,
    progress: &dyn Progress,
) -> Result<Calibration> {
    let statistic = options.statistic.validate()?;
    let k = options.channels.len();
    let dark = match options.dark.len() {
        0 => vec![0.0; k],
        1 => vec![options.dark[0]; k],
        n if n == k => options.dark.clone(),
        n => {
            return Err(GlareError::invalid(
                "dark level",
                format!("{n} values"),
                format!("one value, or one per channel ({k})"),
            ))
        }
    };
    progress.add_work(lights.iter().map(|(_, r)| r.frame_count() as u64).sum());
    let mut per_light = Vec::with_capacity(lights.len());
    for (name, recording) in lights {
        per_light.push(calibrate_light(
            name,
            recording,
            statistic,
            options.saturation,
            &dark,
            k,
            progress,
        )?);
    }
    let raw: Vec<Vec<f64>> = (0..k)
        .map(|c| per_light.iter().map(|l| l.coefficients[c]).collect())
        .collect();
    let source = json!({
        "method": "ISC",
        "statistic": statistic.describe(),
        "saturation": options.saturation,
        "dark": dark,
        "lights": per_light.iter().map(|l| json!({
            "name": l.light,
            "input": l.input,
            "frames_used": l.frames_used,
            "pixels_excluded": l.pixels_excluded,
            "standard_error": l.standard_error,
        })).collect::<Vec<_>>(),
    });
    let matrix = TransferMatrix::from_raw(
        lights.iter().map(|(n, _)| n.clone()).collect(),
        options.channels.clone(),
        raw,
        source,
    )?;
    Ok(Calibration {
        matrix,
        lights: per_light,
    })
}

fn calibrate_light(
    name: &str,
    recording: &Recording,
    statistic: Statistic,
    saturation: Option<u16>,
    dark: &[f64],
    k: usize,
    progress: &dyn Progress,
) -> Result<LightCalibration> {
    type Row = (
        usize,
        usize,
        String,
        std::result::Result<Option<FrameStatistic>, String>,
    );
    let rows: Mutex<Vec<Row>> = Mutex::new(Vec::new());
    recording.for_each_frame(&|_| false, |frame, input| {
        let result = match input {
            FrameInput::Read(Ok(f)) if f.channels() != k => Err(format!(
                "{} channels; the calibration expects {k}",
                f.channels()
            )),
            FrameInput::Read(Ok(f)) => {
                let sat = saturation.unwrap_or(f.max_count());
                frame_statistic(&f, statistic, sat).map_err(|e| e.to_string())
            }
            FrameInput::Read(Err(e)) => Err(e.to_string()),
            FrameInput::Skipped => return,
        };
        progress.work_done(1);
        rows.lock().unwrap_or_else(|p| p.into_inner()).push((
            frame.file_index,
            frame.page,
            frame.name,
            result,
        ));
    });
    let mut rows = rows.into_inner().unwrap_or_else(|p| p.into_inner());
    rows.sort_by_key(|r| (r.0, r.1));
    let mut cal = LightCalibration {
        light: name.to_string(),
        input: recording.input.clone(),
        frames_used: 0,
        frames_fully_saturated: Vec::new(),
        frames_failed: Vec::new(),
        pixels_used: 0,
        pixels_excluded: 0,
        coefficients: vec![0.0; k],
        standard_error: vec![0.0; k],
    };
    let mut values: Vec<Vec<f64>> = Vec::new();
    for (_, _, frame, result) in rows {
        match result {
            Ok(Some(s)) => {
                cal.pixels_used += s.pixels_used;
                cal.pixels_excluded += s.pixels_excluded;
                values.push(s.values.iter().zip(dark).map(|(v, d)| v - d).collect());
            }
            Ok(None) => cal.frames_fully_saturated.push(frame),
            Err(e) => cal.frames_failed.push((frame, e)),
        }
    }
    cal.frames_used = values.len();
    if values.is_empty() {
        return Err(GlareError::invalid(
            format!("calibration frames of light {name}"),
            recording.input.display(),
            format!(
                "at least one readable frame with unsaturated pixels ({} failed, {} fully saturated)",
                cal.frames_failed.len(),
                cal.frames_fully_saturated.len()
            ),
        ));
    }
    let n = values.len() as f64;
    for c in 0..k {
        let mean = values.iter().map(|v| v[c]).sum::<f64>() / n;
        cal.coefficients[c] = mean;
        if values.len() > 1 {
            let var = values.iter().map(|v| (v[c] - mean).powi(2)).sum::<f64>() / (n - 1.0);
            cal.standard_error[c] = (var / n).sqrt();
        }
    }
    Ok(cal)
}
