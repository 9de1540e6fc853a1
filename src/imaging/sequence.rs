//! Correcting a whole recording: per frame, one image per light and the clipping mask, written
//! atomically; resumable; bad frames reported by name while the rest is processed.

use super::correct::{Corrector, FrameStats};
use super::frame::{Frame, Plane};
use super::io::{
    encode_png_gray16, encode_png_gray8, encode_tiff_gray16, encode_tiff_gray32f, write_atomic,
};
use super::recording::{FrameInput, FrameRef, Recording};
use crate::error::{GlareError, Result};
use crate::progress::Progress;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// The settings file `glare correct` keeps in its output directory; `--resume` checks it.
pub const MANIFEST: &str = "glare-correct.json";

/// Output image format of the single-light images.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum OutputFormat {
    /// 16-bit grayscale PNG, rounded and clamped to 0..=65535 (`<frame>.<light>.png`).
    Png16,
    /// 16-bit grayscale uncompressed TIFF, rounded and clamped (`<frame>.<light>.tiff`).
    Tiff16,
    /// 32-bit float grayscale uncompressed TIFF, not clamped (`<frame>.<light>.tiff`).
    TiffF32,
}

impl OutputFormat {
    fn extension(self) -> &'static str {
        match self {
            OutputFormat::Png16 => "png",
            OutputFormat::Tiff16 | OutputFormat::TiffF32 => "tiff",
        }
    }
}

/// Options of [`correct_recording`].
#[derive(Debug, Clone)]
pub struct SequenceOptions {
    /// Output directory (created; must not be the recording's directory).
    pub output: PathBuf,
    pub format: OutputFormat,
    /// Skip frames whose outputs all exist, after checking that the output directory was made
    /// with the same matrix and options.
    pub resume: bool,
}

/// What happened to one frame.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum FrameStatus {
    Corrected(FrameStats),
    /// Its outputs existed (`resume`).
    Skipped,
    Failed {
        error: String,
    },
}

/// One frame and what happened to it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrameOutcome {
    pub frame: FrameRef,
    #[serde(flatten)]
    pub status: FrameStatus,
}

/// The result of correcting a recording.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SequenceReport {
    /// Every frame in recording order.
    pub frames: Vec<FrameOutcome>,
    pub corrected: usize,
    pub skipped: usize,
    pub failed: usize,
    /// The sequence's frame size and the file that set it.
    pub frame_size: Option<(u32, u32)>,
    pub size_from: Option<PathBuf>,
    /// Output file suffixes of every frame (`.<light>.png`, …, `.mask.png`).
    pub outputs: Vec<String>,
    /// Pixels corrected (all frames).
    pub pixels: u64,
    /// Input pixels set in the clipping masks (all frames).
    pub saturated_pixels: u64,
    /// Per light, over all frames: see [`FrameStats::below_zero`], [`FrameStats::above_max`].
    pub below_zero: Vec<u64>,
    pub above_max: Vec<u64>,
    pub elapsed_s: f64,
    /// Corrected frames per second and Mpixel per second (read + correct + write).
    pub frames_per_s: f64,
    pub megapixels_per_s: f64,
}

impl SequenceReport {
    /// The failed frames: (name, error).
    pub fn failures(&self) -> Vec<(&str, &str)> {
        self.frames
            .iter()
            .filter_map(|f| match &f.status {
                FrameStatus::Failed { error } => Some((f.frame.name.as_str(), error.as_str())),
                _ => None,
            })
            .collect()
    }
}

/// The report `glare correct` keeps in its output directory (the whole [`CorrectReport`]).
pub const REPORT: &str = "glare-correct-report.json";

/// What `glare correct` reports: the correction's settings, the [`SequenceReport`], the files
/// of the input directory that were not frames, the model and the elapsed time.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CorrectReport {
    /// The matrix file.
    pub matrix: Option<String>,
    pub lights: Vec<String>,
    /// The output directory.
    pub output: String,
    pub output_format: OutputFormat,
    /// Dark level per channel, counts.
    pub dark: Vec<f64>,
    /// The saturation level as set (`None`: each frame's largest count).
    pub saturation: Option<u16>,
    pub report: SequenceReport,
    pub ignored_files: Vec<PathBuf>,
    pub model: String,
    pub elapsed_s: f64,
}

impl CorrectReport {
    pub fn new(
        corrector: &Corrector,
        recording: &Recording,
        options: &SequenceOptions,
        report: SequenceReport,
        elapsed_s: f64,
    ) -> Self {
        CorrectReport {
            matrix: corrector.matrix_file().map(|p| p.display().to_string()),
            lights: corrector.lights().to_vec(),
            output: options.output.display().to_string(),
            output_format: options.format,
            dark: corrector.dark().to_vec(),
            saturation: corrector.saturation_setting(),
            report,
            ignored_files: recording.ignored.clone(),
            model: corrector.model(),
            elapsed_s,
        }
    }

    /// Writes the report as [`REPORT`] in the output directory (temporary file + rename).
    pub fn write(&self) -> Result<PathBuf> {
        let path = Path::new(&self.output).join(REPORT);
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| GlareError::serialize(path.display().to_string(), e))?;
        write_atomic(&path, text.as_bytes())?;
        Ok(path)
    }

    /// The text summary: frames corrected/skipped/failed with the speed, the frame size and
    /// outputs, the clipped pixels, and per light the pixels clamped in 16-bit output.
    pub fn summary(&self) -> String {
        let r = &self.report;
        let mut out = format!(
            "{} frames corrected, {} skipped (already done), {} failed, in {:.2} s ({:.1} frames/s, {:.1} Mpixel/s)\n",
            r.corrected, r.skipped, r.failed, self.elapsed_s, r.frames_per_s, r.megapixels_per_s
        );
        if let Some((w, h)) = r.frame_size {
            let outputs = r.outputs.join(" ");
            out += &format!("frame size {w}×{h}; outputs per frame: {outputs}\n");
        }
        out += &format!("clipped (masked) input pixels: {}\n", r.saturated_pixels);
        for (i, l) in self.lights.iter().enumerate() {
            out += &format!(
                "  {l}: {} pixels below 0, {} above 65535 (clamped in 16-bit output)\n",
                r.below_zero[i], r.above_max[i]
            );
        }
        out
    }
}

/// A light name as a file-name part: letters, digits, `-` and `_` kept, anything else `_`.
pub fn file_part(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Output suffixes for the lights of `corrector` (errors when two lights map to one name or a
/// light is called `mask`).
fn output_suffixes(corrector: &Corrector, format: OutputFormat) -> Result<Vec<String>> {
    let mut parts: Vec<String> = corrector.lights().iter().map(|l| file_part(l)).collect();
    for (i, p) in parts.iter().enumerate() {
        if p == "mask" || parts[..i].contains(p) {
            return Err(GlareError::invalid(
                "light names",
                corrector.lights().join(","),
                "names that give distinct file names, none called `mask`",
            ));
        }
    }
    let ext = format.extension();
    let mut out: Vec<String> = parts.drain(..).map(|p| format!(".{p}.{ext}")).collect();
    out.push(".mask.png".into());
    Ok(out)
}

fn same_dir(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

fn manifest(corrector: &Corrector, matrix_json: &Value, format: OutputFormat) -> Value {
    json!({
        "format": "glare-correct-manifest",
        "version": 1,
        "lights": corrector.lights(),
        "correction": matrix_json.get("correction"),
        "transfer_normalized": matrix_json.get("transfer_normalized"),
        "dark": corrector.dark(),
        "saturation": corrector.saturation_setting(),
        "output_format": format,
    })
}

/// Corrects every frame of `recording` into `options.output`. Per frame `<name>` it writes
/// `<name>.<light>.png` (or `.tiff`) per light and `<name>.mask.png` (255 where any input
/// channel is at the saturation level), each through a temporary file and a rename. Inputs are
/// only read. A frame that cannot be read, is not 8/16-bit RGB, or differs in size from the
/// sequence is reported in the result and the others are still processed. The corrector's
/// matrix (as in its matrix file) is kept in the output's `glare-correct.json` so that `resume`
/// can refuse to mix outputs of different corrections. `progress` counts frames (the total announced first).
pub fn correct_recording(
    recording: &Recording,
    corrector: &Corrector,
    options: &SequenceOptions,
    progress: &dyn Progress,
) -> Result<SequenceReport> {
    let start = Instant::now();
    let out = &options.output;
    let input_dir = if recording.input.is_dir() {
        recording.input.clone()
    } else {
        recording
            .input
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."))
    };
    std::fs::create_dir_all(out).map_err(|e| GlareError::Io {
        path: out.display().to_string(),
        message: e.to_string(),
    })?;
    if same_dir(out, &input_dir) {
        return Err(GlareError::invalid(
            "output directory",
            out.display(),
            "a directory other than the recording's (outputs never go next to the input frames)",
        ));
    }
    let suffixes = output_suffixes(corrector, options.format)?;
    let manifest = manifest(corrector, &corrector.matrix().to_json(), options.format);
    let manifest_path = out.join(MANIFEST);
    if options.resume && manifest_path.exists() {
        let text = std::fs::read_to_string(&manifest_path).map_err(|e| GlareError::Io {
            path: manifest_path.display().to_string(),
            message: e.to_string(),
        })?;
        let old: Value = serde_json::from_str(&text).map_err(|e| GlareError::Parse {
            path: manifest_path.display().to_string(),
            line: e.line(),
            message: e.to_string(),
        })?;
        if old != manifest {
            return Err(GlareError::invalid(
                "--resume",
                out.display(),
                format!(
                    "an output directory made with the same matrix, lights, dark level, saturation and format \
                     ({MANIFEST} there differs; use another output directory or run without --resume)"
                ),
            ));
        }
    }
    let text = serde_json::to_string_pretty(&manifest)
        .map_err(|e| GlareError::serialize(manifest_path.display().to_string(), e))?;
    write_atomic(&manifest_path, text.as_bytes())?;

    progress.add_work(recording.frame_count() as u64);
    let reference = recording.reference_size();
    let outputs_of = |name: &str| -> Vec<PathBuf> {
        suffixes
            .iter()
            .map(|s| out.join(format!("{name}{s}")))
            .collect()
    };
    let skip = |name: &str| options.resume && outputs_of(name).iter().all(|p| p.is_file());
    let results: Mutex<Vec<FrameOutcome>> = Mutex::new(Vec::new());
    recording.for_each_frame(&skip, |frame, input| {
        let status = match input {
            FrameInput::Skipped => FrameStatus::Skipped,
            FrameInput::Read(Err(e)) => FrameStatus::Failed {
                error: e.to_string(),
            },
            FrameInput::Read(Ok(f)) => {
                match process(
                    &f,
                    &frame,
                    corrector,
                    reference.as_ref(),
                    options.format,
                    &outputs_of(&frame.name),
                ) {
                    Ok(stats) => FrameStatus::Corrected(stats),
                    Err(e) => FrameStatus::Failed {
                        error: e.to_string(),
                    },
                }
            }
        };
        let outcome = FrameOutcome { frame, status };
        progress.work_done(1);
        results
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push(outcome);
    });
    let mut frames = results.into_inner().unwrap_or_else(|p| p.into_inner());
    frames.sort_by_key(|f| (f.frame.file_index, f.frame.page));
    let count = |pred: fn(&FrameStatus) -> bool| frames.iter().filter(|f| pred(&f.status)).count();
    let corrected = count(|s| matches!(s, FrameStatus::Corrected(_)));
    let skipped = count(|s| matches!(s, FrameStatus::Skipped));
    let failed = count(|s| matches!(s, FrameStatus::Failed { .. }));
    let nl = corrector.lights().len();
    let (mut pixels, mut saturated_pixels) = (0u64, 0u64);
    let (mut below_zero, mut above_max) = (vec![0u64; nl], vec![0u64; nl]);
    for f in &frames {
        if let FrameStatus::Corrected(s) = &f.status {
            pixels += u64::from(s.width) * u64::from(s.height);
            saturated_pixels += s.saturated_pixels;
            for i in 0..nl {
                below_zero[i] += s.below_zero[i];
                above_max[i] += s.above_max[i];
            }
        }
    }
    let elapsed_s = start.elapsed().as_secs_f64();
    Ok(SequenceReport {
        frames,
        corrected,
        skipped,
        failed,
        frame_size: reference.as_ref().map(|r| r.0),
        size_from: reference.map(|r| r.1),
        outputs: suffixes,
        pixels,
        saturated_pixels,
        below_zero,
        above_max,
        elapsed_s,
        frames_per_s: corrected as f64 / elapsed_s,
        megapixels_per_s: pixels as f64 / elapsed_s / 1e6,
    })
}

fn process(
    frame: &Frame,
    frame_ref: &FrameRef,
    corrector: &Corrector,
    reference: Option<&((u32, u32), PathBuf)>,
    format: OutputFormat,
    outputs: &[PathBuf],
) -> Result<FrameStats> {
    if let Some(((w, h), from)) = reference {
        if (frame.width(), frame.height()) != (*w, *h) {
            return Err(GlareError::invalid(
                format!("frame size of {}", frame_ref.path.display()),
                format!("{}×{}", frame.width(), frame.height()),
                format!("{w}×{h}, the sequence's size (set by {})", from.display()),
            ));
        }
    }
    let (mask, stats, images) = match format {
        OutputFormat::Png16 | OutputFormat::Tiff16 => {
            let c = corrector.correct(frame)?;
            let enc: fn(&Plane<u16>) -> Result<Vec<u8>> = if format == OutputFormat::Png16 {
                encode_png_gray16
            } else {
                encode_tiff_gray16
            };
            let images = c.lights.iter().map(enc).collect::<Result<Vec<_>>>()?;
            (c.mask, c.stats, images)
        }
        OutputFormat::TiffF32 => {
            let c = corrector.correct_float(frame)?;
            let images = c
                .lights
                .iter()
                .map(encode_tiff_gray32f)
                .collect::<Result<Vec<_>>>()?;
            (c.mask, c.stats, images)
        }
    };
    for (bytes, path) in images.iter().zip(outputs) {
        write_atomic(path, bytes)?;
    }
    let mask_path = outputs.last().expect("the mask is the last output");
    write_atomic(mask_path, &encode_png_gray8(&mask)?)?;
    Ok(stats)
}
