//! Running a sweep into a directory: `DIR/sweep.json` (what is swept), `DIR/points.jsonl` (one
//! finished point per line, streamed), `DIR/plots/` (summary plots once every point is in).
//!
//! Robustness: a line is written with one `write` of the whole line and its newline, so a killed
//! run leaves at most a torn last line; `resume` keeps the complete lines (rewritten through a
//! temporary file and a rename), drops the torn tail and computes only the missing points. A
//! finished run rewrites `points.jsonl` sorted by index, so a resumed run, an uninterrupted run
//! and a merge of shards give the same file (only `elapsed_s` differs).

use super::write_atomic;
use crate::error::{GlareError, Result};
use crate::plot::{self, Figure, Series};
use crate::study::sweep::{PointRecord, Sweep};
use crate::study::CoefficientCache;
use rayon::prelude::*;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A deterministic slice of a sweep: the points with `index % count == shard`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Parses `i/n` with 0 ≤ i < n.
    pub fn parse(text: &str) -> Result<Shard> {
        let bad = || {
            GlareError::invalid(
                "shard",
                text,
                "i/n with 0 ≤ i < n, e.g. 0/4 (SLURM: $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)",
            )
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if count == 0 {
            return Err(bad());
        }
        if index >= count {
            return Err(GlareError::invalid(
                "shard",
                text,
                format!(
                    "i/n with 0 ≤ i < n: shards are counted from 0, so the last of {count} is {}/{count}",
                    count - 1
                ),
            ));
        }
        Ok(Shard { index, count })
    }

    pub fn contains(&self, point: usize) -> bool {
        point % self.count == self.index
    }
}

/// How a run goes.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    pub shard: Option<Shard>,
    pub resume: bool,
}

/// What a run did.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunSummary {
    pub total_points: usize,
    /// Points of this shard (all points without one).
    pub shard_points: usize,
    /// Found finished in `points.jsonl` and skipped.
    pub already_done: usize,
    pub computed: usize,
    /// Mie coefficient sets computed (shared across points of equal λ, size, temperature).
    pub coefficient_sets: usize,
    pub plots: Vec<String>,
    pub elapsed_s: f64,
}

impl RunSummary {
    /// The text of `glare sweep`: points computed and skipped, coefficient sets, time and the
    /// points file, then one line per plot (paths under `out_dir`).
    pub fn text(&self, name: &str, out_dir: &Path) -> String {
        let mut out = format!(
            "{name}: {} of {} points computed ({} already done), {} coefficient sets, {:.2} s → {}\n",
            self.computed,
            self.shard_points,
            self.already_done,
            self.coefficient_sets,
            self.elapsed_s,
            out_dir.join("points.jsonl").display()
        );
        for p in &self.plots {
            out.push_str(&format!("plot: {}\n", out_dir.join(p).display()));
        }
        out
    }
}

fn io_err(path: &Path, e: std::io::Error) -> GlareError {
    GlareError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// The description written to `DIR/sweep.json`: the file, the scene, the point count.
pub fn sweep_description(sweep: &Sweep) -> Value {
    json!({
        "sweep": sweep.file,
        "scene": sweep.scene,
        "points": sweep.points.len(),
    })
}

/// The complete lines of `path` that parse as point records, by index (a torn or foreign last
/// line is dropped). A missing file gives none.
pub fn read_points(path: &Path) -> Result<BTreeMap<usize, String>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(BTreeMap::new()),
        Err(e) => return Err(io_err(path, e)),
    };
    let mut out = BTreeMap::new();
    for line in text.split_inclusive('\n') {
        let Some(body) = line.strip_suffix('\n') else {
            break; // torn tail of a killed run
        };
        let v: Value = match serde_json::from_str(body) {
            Ok(v) => v,
            Err(_) => continue,
        };
        if let Some(i) = v.get("index").and_then(Value::as_u64) {
            out.entry(i as usize).or_insert_with(|| body.to_string());
        }
    }
    Ok(out)
}

fn write_sorted(path: &Path, lines: &BTreeMap<usize, String>) -> Result<()> {
    let mut text = String::with_capacity(lines.values().map(|l| l.len() + 1).sum());
    for l in lines.values() {
        text.push_str(l);
        text.push('\n');
    }
    write_atomic(path, text.as_bytes())
}

/// The points a run of `sweep` into `dir` with `options` will compute: the shard's points,
/// without those already in `dir/points.jsonl` when resuming (reads only; for the estimate a
/// run prints first).
pub fn points_to_run(sweep: &Sweep, dir: &Path, options: RunOptions) -> Result<Vec<usize>> {
    let done = if options.resume {
        read_points(&dir.join("points.jsonl"))?
    } else {
        BTreeMap::new()
    };
    Ok(not_done(&shard_points(sweep, options.shard), &done))
}

/// The indices of `sweep`'s points in `shard` (all of them without one).
fn shard_points(sweep: &Sweep, shard: Option<Shard>) -> Vec<usize> {
    (0..sweep.points.len())
        .filter(|i| shard.is_none_or(|s| s.contains(*i)))
        .collect()
}

/// The points of `mine` not yet in `done`.
fn not_done(mine: &[usize], done: &BTreeMap<usize, String>) -> Vec<usize> {
    mine.iter()
        .copied()
        .filter(|i| !done.contains_key(i))
        .collect()
}

/// Runs `sweep` into `dir`, counting the points still to compute to `progress` (one unit per point).
pub fn run_sweep(
    sweep: &Sweep,
    dir: &Path,
    options: RunOptions,
    progress: &dyn crate::progress::Progress,
) -> Result<RunSummary> {
    let start = std::time::Instant::now();
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let points_path = dir.join("points.jsonl");
    let desc_path = dir.join("sweep.json");
    let description = sweep_description(sweep);
    let mut done = BTreeMap::new();
    if options.resume {
        if let Ok(text) = std::fs::read_to_string(&desc_path) {
            let old: Value = serde_json::from_str(&text).unwrap_or(Value::Null);
            if old.get("sweep") != description.get("sweep")
                || old.get("scene") != description.get("scene")
            {
                return Err(GlareError::invalid(
                    "resume",
                    dir.display(),
                    "a directory of the same sweep (its sweep.json differs from this sweep)",
                ));
            }
        }
        done = read_points(&points_path)?;
        done.retain(|i, _| *i < sweep.points.len());
        write_sorted(&points_path, &done)?; // drops a torn last line
    } else if std::fs::metadata(&points_path).is_ok_and(|m| m.len() > 0) {
        return Err(GlareError::invalid(
            "out",
            dir.display(),
            "a directory without points.jsonl (add --resume to continue it)",
        ));
    }
    let text = serde_json::to_string_pretty(&description).map_err(json_err)?;
    write_atomic(&desc_path, text.as_bytes())?;
    let mine = shard_points(sweep, options.shard);
    let todo = not_done(&mine, &done);
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&points_path)
        .map_err(|e| io_err(&points_path, e))?;
    let file = Mutex::new(file);
    let cache = CoefficientCache::default();
    // the points still to compute: a resumed or sharded run counts only its own
    progress.add_work(todo.len() as u64);
    todo.par_iter().try_for_each(|&i| -> Result<()> {
        let record = sweep.compute_point(i, &cache)?;
        super::require_finite(&record, &format!("sweep point {i}"))?;
        let mut line = serde_json::to_string(&record).map_err(json_err)?;
        line.push('\n');
        {
            let mut f = file.lock().unwrap_or_else(|e| e.into_inner());
            f.write_all(line.as_bytes())
                .and_then(|_| f.flush())
                .map_err(|e| io_err(&points_path, e))?;
        }
        progress.work_done(1);
        Ok(())
    })?;
    drop(file);
    // sorted by index: every way of running the sweep gives the same file
    let all = read_points(&points_path)?;
    write_sorted(&points_path, &all)?;
    let plots = if all.len() == sweep.points.len() {
        write_plots(dir, &all)?
    } else {
        Vec::new()
    };
    Ok(RunSummary {
        total_points: sweep.points.len(),
        shard_points: mine.len(),
        already_done: mine.len() - todo.len(),
        computed: todo.len(),
        coefficient_sets: cache.computed(),
        plots,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// Combines the `points.jsonl` of shard directories into `out` (sorted by index), refusing
/// shards of different sweeps and an incomplete union. Returns the number of points.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<usize> {
    let mut description: Option<Value> = None;
    let mut all = BTreeMap::new();
    for dir in dirs {
        let path = dir.join("sweep.json");
        let text = std::fs::read_to_string(&path).map_err(|e| io_err(&path, e))?;
        let d: Value = serde_json::from_str(&text).map_err(json_err)?;
        match &description {
            None => description = Some(d),
            Some(first) if *first != d => {
                return Err(GlareError::invalid(
                    "merge",
                    dir.display(),
                    "shards of one sweep (this sweep.json differs from the first)",
                ))
            }
            Some(_) => {}
        }
        for (i, line) in read_points(&dir.join("points.jsonl"))? {
            all.entry(i).or_insert(line);
        }
    }
    let description = description.ok_or_else(|| {
        GlareError::invalid("merge", "no directories", "one or more shard directories")
    })?;
    let total = description["points"].as_u64().unwrap_or(0) as usize;
    let missing = (0..total).filter(|i| !all.contains_key(i)).count();
    if missing > 0 || all.len() != total {
        return Err(GlareError::invalid(
            "merge",
            format!("{} of {total} points", all.len()),
            format!("every point of the sweep ({missing} missing: run or resume their shards)"),
        ));
    }
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    write_atomic(
        &out.join("sweep.json"),
        serde_json::to_string_pretty(&description)
            .map_err(json_err)?
            .as_bytes(),
    )?;
    write_sorted(&out.join("points.jsonl"), &all)?;
    write_plots(out, &all)?;
    Ok(total)
}

fn json_err(e: serde_json::Error) -> GlareError {
    GlareError::Io {
        path: "points.jsonl".into(),
        message: format!("JSON: {e}"),
    }
}

fn records(lines: &BTreeMap<usize, String>) -> Result<Vec<PointRecord>> {
    lines
        .values()
        .map(|l| serde_json::from_str::<PointRecord>(l).map_err(json_err))
        .collect()
}

/// The summary figures of a finished sweep: visibility over θ × Φ per order, and the glare
/// points' image-plane u against θ.
pub fn sweep_figures(points: &[PointRecord]) -> Vec<Figure> {
    let mut orders: Vec<u32> = points
        .iter()
        .flat_map(|r| r.glare_points.iter().flatten().map(|g| g.p))
        .collect();
    orders.sort_unstable();
    orders.dedup();
    // a map per order that is visible somewhere (p = 0 always)
    orders.retain(|&p| {
        p == 0
            || points.iter().any(|r| {
                r.glare_points
                    .iter()
                    .flatten()
                    .any(|g| g.p == p && g.visible)
            })
    });
    let mut figs = Vec::new();
    for &p in &orders {
        let mut fig = Figure::new(
            format!("order p = {p}: visible glare point (filled) over θ × Φ"),
            "azimuth θ [°]",
            "elevation Φ [°]",
        );
        let (mut yes, mut no) = (Vec::new(), Vec::new());
        for r in points {
            let here: Vec<_> = r
                .glare_points
                .iter()
                .flatten()
                .filter(|g| g.p == p)
                .collect();
            let at = (r.point.azimuth_deg, r.point.elevation_deg);
            if here.iter().any(|g| g.visible) {
                yes.push(at);
            } else {
                no.push(at);
            }
        }
        fig.series.push(Series::points(
            "visible",
            yes,
            plot::palette(p as usize % 8),
        ));
        fig.series
            .push(Series::points("not visible", no, plot::Rgb(200, 200, 200)));
        figs.push(fig);
    }
    let mut pos = Figure::new(
        "visible glare points: image-plane u against θ",
        "azimuth θ [°]",
        "u [drop radii]",
    );
    for &p in &orders {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .flat_map(|r| {
                r.glare_points
                    .iter()
                    .flatten()
                    .filter(move |g| g.p == p && g.visible)
                    .map(move |g| (r.point.azimuth_deg, g.uv[0]))
            })
            .collect();
        if !pts.is_empty() {
            pos.series.push(Series::points(
                format!("p = {p}"),
                pts,
                plot::palette(p as usize % 8),
            ));
        }
    }
    figs.push(pos);
    figs
}

fn write_plots(dir: &Path, lines: &BTreeMap<usize, String>) -> Result<Vec<String>> {
    let points = records(lines)?;
    if points.iter().all(|r| r.glare_points.is_none()) {
        return Ok(Vec::new());
    }
    let figs = sweep_figures(&points);
    let (maps, positions) = figs.split_at(figs.len() - 1);
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).map_err(|e| io_err(&plots, e))?;
    let mut written = Vec::new();
    let cols = maps.len().clamp(1, 4);
    let rows = maps.len().div_ceil(cols).max(1) as u32;
    let bytes = plot::render_grid(
        maps,
        cols,
        (420 * cols as u32, 360 * rows),
        plot::ImageFormat::Png,
    )?;
    write_atomic(&plots.join("visibility.png"), &bytes)?;
    written.push("plots/visibility.png".to_string());
    let bytes = plot::render(&positions[0], plot::ImageFormat::Png)?;
    write_atomic(&plots.join("positions.png"), &bytes)?;
    written.push("plots/positions.png".to_string());
    Ok(written)
}
