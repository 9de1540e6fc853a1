//! A recording on disk (a directory of frames, one image file, or multi-page TIFFs) and the
//! streaming, parallel walk over its frames that `correct`, `calibrate` and the metric share.

use super::frame::Frame;
use super::io::{image_kind, read_frame, ImageKind, TiffPages};
use crate::error::{GlareError, Result};
use rayon::iter::{ParallelBridge, ParallelIterator};
use std::path::{Path, PathBuf};

/// One frame of a recording.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct FrameRef {
    /// The frame's name: the file stem, or `<stem>.<page>` (5 digits, from 00000) for a page of
    /// a multi-page TIFF. Output files are named after it.
    pub name: String,
    /// The file it is in.
    pub path: PathBuf,
    /// Page in the file (0 for single-image files).
    pub page: usize,
    /// Position of the file in the recording (frames sort by (file, page)).
    pub file_index: usize,
}

/// What the walk hands to the visitor for one frame.
#[derive(Debug)]
pub enum FrameInput {
    /// The decoded frame, or why it could not be read.
    Read(Result<Frame>),
    /// Left out by the caller's `skip` test (e.g. already done when resuming); not decoded.
    Skipped,
}

/// The image files of a recording, in natural name order (`f2` before `f10`).
#[derive(Debug, Clone)]
pub struct Recording {
    /// The path given (a directory or a file).
    pub input: PathBuf,
    /// The frame files (.png, .tif, .tiff).
    pub files: Vec<PathBuf>,
    /// Other files in the directory, not read.
    pub ignored: Vec<PathBuf>,
}

impl Recording {
    /// Lists a recording: a directory's PNG/TIFF files (not recursing), or a single file.
    /// Errors: a missing path, a directory without frames, two files with the same stem (their
    /// outputs would collide).
    pub fn open(input: &Path) -> Result<Self> {
        let meta = std::fs::metadata(input).map_err(|e| GlareError::Io {
            path: input.display().to_string(),
            message: e.to_string(),
        })?;
        let (mut files, mut ignored) = (Vec::new(), Vec::new());
        if meta.is_dir() {
            let entries = std::fs::read_dir(input).map_err(|e| GlareError::Io {
                path: input.display().to_string(),
                message: e.to_string(),
            })?;
            for entry in entries {
                let entry = entry.map_err(|e| GlareError::Io {
                    path: input.display().to_string(),
                    message: e.to_string(),
                })?;
                let path = entry.path();
                let is_file = entry.file_type().map(|t| t.is_file()).unwrap_or(false);
                let hidden = path
                    .file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with('.'));
                if is_file && !hidden && image_kind(&path).is_some() {
                    files.push(path);
                } else if is_file {
                    ignored.push(path);
                }
            }
            files.sort_by(|a, b| natural_cmp(&file_name(a), &file_name(b)));
            ignored.sort();
            if files.is_empty() {
                return Err(GlareError::invalid(
                    "recording",
                    input.display(),
                    "a directory with .png, .tif or .tiff frames (none found)",
                ));
            }
        } else {
            if image_kind(input).is_none() {
                return Err(GlareError::invalid(
                    "recording",
                    input.display(),
                    "a directory of frames or a .png, .tif or .tiff file",
                ));
            }
            files.push(input.to_path_buf());
        }
        for (i, f) in files.iter().enumerate() {
            if let Some(prev) = files[..i].iter().find(|p| stem(p) == stem(f)) {
                return Err(GlareError::invalid(
                    "recording",
                    format!("{} and {}", prev.display(), f.display()),
                    "frame files with distinct names before the extension (their outputs would collide)",
                ));
            }
        }
        Ok(Recording {
            input: input.to_path_buf(),
            files,
            ignored,
        })
    }

    /// The number of frames: files, with every page of a multi-page TIFF (its directory chain
    /// is walked, no image data is read; an unreadable file counts as one frame).
    pub fn frame_count(&self) -> usize {
        self.files
            .iter()
            .map(|f| {
                if image_kind(f) != Some(ImageKind::Tiff) {
                    return 1;
                }
                let Ok(mut pages) = TiffPages::open(f) else {
                    return 1;
                };
                let mut n = 1;
                while pages.more() && pages.advance().is_ok() {
                    n += 1;
                }
                n
            })
            .sum()
    }

    /// The frame size of the sequence: that of the first file whose header can be read, with
    /// that file. `None` when no file is readable.
    pub fn reference_size(&self) -> Option<((u32, u32), PathBuf)> {
        self.files
            .iter()
            .find_map(|f| super::io::probe(f).ok().map(|s| (s, f.clone())))
    }

    /// Visits every frame, in parallel and streaming: files are opened in order and at most
    /// about one decoded frame per worker thread is in memory, so a recording larger than
    /// memory works. Single-image files are decoded by the workers; the pages of a multi-page
    /// TIFF are decoded in sequence as workers ask for them. `skip(name)` is asked before a
    /// frame is decoded. Frames reach `visit` in no particular order (sort by
    /// `(file_index, page)`).
    pub fn for_each_frame<F>(&self, skip: &(dyn Fn(&str) -> bool + Sync), visit: F)
    where
        F: Fn(FrameRef, FrameInput) + Sync + Send,
    {
        let jobs = Jobs {
            files: self.files.iter().enumerate(),
            pages: None,
            skip,
        };
        jobs.par_bridge().for_each(|job| match job {
            Job::Decode(r) => {
                let frame = read_frame(&r.path);
                visit(r, FrameInput::Read(frame));
            }
            Job::Ready(r, input) => visit(r, input),
        });
    }
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The name of page `page` of a multi-page file.
pub fn page_name(stem: &str, page: usize) -> String {
    format!("{stem}.{page:05}")
}

/// Compares names with digit runs as numbers (`frame2` < `frame10`).
pub fn natural_cmp(a: &str, b: &str) -> std::cmp::Ordering {
    let (mut x, mut y) = (a.as_bytes(), b.as_bytes());
    loop {
        match (x.first(), y.first()) {
            (None, None) => return a.cmp(b),
            (None, _) => return std::cmp::Ordering::Less,
            (_, None) => return std::cmp::Ordering::Greater,
            (Some(c), Some(d)) if c.is_ascii_digit() && d.is_ascii_digit() => {
                let nx = x.iter().take_while(|c| c.is_ascii_digit()).count();
                let ny = y.iter().take_while(|c| c.is_ascii_digit()).count();
                let (dx, dy) = (&x[..nx], &y[..ny]);
                let tx = dx.iter().skip_while(|&&c| c == b'0').count();
                let ty = dy.iter().skip_while(|&&c| c == b'0').count();
                let ord = tx.cmp(&ty).then_with(|| dx[nx - tx..].cmp(&dy[ny - ty..]));
                if ord != std::cmp::Ordering::Equal {
                    return ord;
                }
                x = &x[nx..];
                y = &y[ny..];
            }
            (Some(c), Some(d)) => {
                if c != d {
                    return c.cmp(d);
                }
                x = &x[1..];
                y = &y[1..];
            }
        }
    }
}

enum Job {
    /// A single-image file for a worker to decode.
    Decode(FrameRef),
    /// A page decoded in sequence (or skipped, or an error).
    Ready(FrameRef, FrameInput),
}

struct Jobs<'a> {
    files: std::iter::Enumerate<std::slice::Iter<'a, PathBuf>>,
    /// The multi-page TIFF being walked: its pages, stem, file index.
    pages: Option<(TiffPages, String, usize)>,
    skip: &'a (dyn Fn(&str) -> bool + Sync),
}

impl Jobs<'_> {
    fn page_ref(pages: &TiffPages, stem: &str, file_index: usize, path: &Path) -> FrameRef {
        FrameRef {
            name: page_name(stem, pages.page()),
            path: path.to_path_buf(),
            page: pages.page(),
            file_index,
        }
    }

    /// The current page of the open multi-page file as a job.
    fn current_page(&mut self) -> Option<Job> {
        let (pages, stem, file_index) = self.pages.as_mut()?;
        let path = pages.path().to_path_buf();
        let r = Self::page_ref(pages, stem, *file_index, &path);
        if (self.skip)(&r.name) {
            return Some(Job::Ready(r, FrameInput::Skipped));
        }
        let frame = pages.read_current();
        Some(Job::Ready(r, FrameInput::Read(frame)))
    }
}

impl Iterator for Jobs<'_> {
    type Item = Job;

    fn next(&mut self) -> Option<Job> {
        if let Some((pages, stem, file_index)) = self.pages.as_mut() {
            if pages.more() {
                let path = pages.path().to_path_buf();
                match pages.advance() {
                    Ok(()) => return self.current_page(),
                    Err(e) => {
                        // a broken directory chain ends the file here
                        let r = FrameRef {
                            name: page_name(stem, pages.page() + 1),
                            path,
                            page: pages.page() + 1,
                            file_index: *file_index,
                        };
                        self.pages = None;
                        return Some(Job::Ready(r, FrameInput::Read(Err(e))));
                    }
                }
            }
            self.pages = None;
        }
        let (file_index, path) = self.files.next()?;
        let stem = stem(path);
        let single = FrameRef {
            name: stem.clone(),
            path: path.clone(),
            page: 0,
            file_index,
        };
        if image_kind(path) == Some(ImageKind::Tiff) {
            match TiffPages::open(path) {
                Err(e) => {
                    if (self.skip)(&single.name) {
                        return Some(Job::Ready(single, FrameInput::Skipped));
                    }
                    return Some(Job::Ready(single, FrameInput::Read(Err(e))));
                }
                Ok(pages) if pages.more() => {
                    self.pages = Some((pages, stem, file_index));
                    return self.current_page();
                }
                Ok(_) => {}
            }
        }
        if (self.skip)(&single.name) {
            return Some(Job::Ready(single, FrameInput::Skipped));
        }
        Some(Job::Decode(single))
    }
}
