//! Progress of long computations. The numerics only count work ([`Progress`]); what is shown
//! (a terminal bar, a log line, nothing) is the caller's, so no terminal code lives here.
//!
//! Units are the caller-visible work items of one computation: for glare images, amplitude
//! evaluations (one angle of one image). Adaptive work announces each pass as it starts, so the
//! total can grow (a refined quadrature, another level of wavelengths) but `done` never passes
//! it, and a successful computation ends with `done == total`.

use std::sync::Mutex;

/// Seconds above which a command prints its estimate before it starts (issue 8: "any command
/// whose plan estimates more than about 10 s prints the estimate first").
pub const ANNOUNCE_ABOVE_S: f64 = 10.0;

/// The line to print before a computation estimated at `estimated_s`, or None when it is short.
pub fn announcement(estimated_s: f64) -> Option<String> {
    (estimated_s > ANNOUNCE_ABOVE_S).then(|| {
        format!(
            "estimated {estimated_s:.0} s (--max-seconds refuses a longer run, --quiet hides this)"
        )
    })
}

/// The expected cost of one computation, before it runs (every long command's estimate: the
/// budget check of `--max-seconds` and the line printed above [`ANNOUNCE_ABOVE_S`]).
#[derive(Debug, Clone, serde::Serialize, PartialEq)]
pub struct CostEstimate {
    pub estimated_s: f64,
    /// What the number assumes (work counted, cost model, threads).
    pub basis: String,
    /// Cheaper choices that still answer the question, named when a budget refuses the run.
    pub cheaper: Vec<String>,
}

impl CostEstimate {
    /// Refuses an estimate above `max_seconds` (field `max-seconds`), naming the cheaper choices.
    pub fn check_budget(&self, max_seconds: f64) -> crate::error::Result<()> {
        crate::error::require_positive("max-seconds", max_seconds)?;
        if self.estimated_s <= max_seconds {
            return Ok(());
        }
        Err(crate::error::GlareError::invalid(
            "max-seconds",
            max_seconds,
            format!(
                "a budget ≥ the estimate {:.1} s ({}); cheaper: {}",
                self.estimated_s,
                self.basis,
                self.cheaper.join("; ")
            ),
        ))
    }

    /// The estimate in seconds after [`CostEstimate::check_budget`] against `max_seconds` (when
    /// given).
    pub fn checked(&self, max_seconds: Option<f64>) -> crate::error::Result<f64> {
        if let Some(budget) = max_seconds {
            self.check_budget(budget)?;
        }
        Ok(self.estimated_s)
    }
}

/// Receives the work a computation expects and finishes.
pub trait Progress: Sync {
    /// `units` more work is expected (one pass of an adaptive rule, one more image …).
    fn add_work(&self, units: u64);
    /// `units` of the expected work are finished.
    fn work_done(&self, units: u64);
}

/// Reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {
    fn add_work(&self, _units: u64) {}
    fn work_done(&self, _units: u64) {}
}

/// Adds up the work and calls `report(done, total)` after every change, in order: `done` is
/// non-decreasing, never above `total`, and `total` is non-decreasing.
pub struct Tracker<F: Fn(u64, u64) + Sync> {
    /// (done, total); the report runs under the lock so calls from threads stay ordered.
    state: Mutex<(u64, u64)>,
    report: F,
}

impl<F: Fn(u64, u64) + Sync> Tracker<F> {
    pub fn new(report: F) -> Self {
        Tracker {
            state: Mutex::new((0, 0)),
            report,
        }
    }

    /// (done, total) so far.
    pub fn counts(&self) -> (u64, u64) {
        *self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn update(&self, change: impl FnOnce(&mut (u64, u64))) {
        // a poisoned lock only means a reporter panicked: the counts are still whole numbers
        let mut state = self.state.lock().unwrap_or_else(|p| p.into_inner());
        change(&mut state);
        (self.report)(state.0, state.1);
    }
}

impl<F: Fn(u64, u64) + Sync> Progress for Tracker<F> {
    fn add_work(&self, units: u64) {
        self.update(|s| s.1 = s.1.saturating_add(units));
    }
    fn work_done(&self, units: u64) {
        self.update(|s| s.0 = s.0.saturating_add(units).min(s.1));
    }
}

/// Angles below which an amplitude sum is evaluated in one call (chunks would only add
/// overhead), and about how many chunks a longer sum is split into for progress reports.
pub const ANGLE_CHUNK_MIN: usize = 4096;
pub const ANGLE_CHUNKS: usize = 64;

/// Runs `eval` over consecutive chunks of `0..len` angles ([`ANGLE_CHUNKS`] chunks of at least
/// [`ANGLE_CHUNK_MIN`]), reporting each finished chunk done to `progress` (the caller has
/// announced the work). Amplitude sums take every angle on its own, so chunking changes
/// nothing in the result.
pub fn for_each_angle_chunk(
    len: usize,
    progress: &dyn Progress,
    mut eval: impl FnMut(std::ops::Range<usize>) -> crate::error::Result<()>,
) -> crate::error::Result<()> {
    let chunk = chunk_len(len, ANGLE_CHUNKS, ANGLE_CHUNK_MIN);
    let mut start = 0;
    while start < len {
        let end = (start + chunk).min(len);
        eval(start..end)?;
        progress.work_done((end - start) as u64);
        start = end;
    }
    Ok(())
}

/// Splits `len` items into consecutive chunks for progress reports: one chunk below
/// `min_chunk` items, else about `parts` chunks of at least `min_chunk` (a multiple of 64, so
/// SIMD batches stay full). Returns the chunk length.
pub fn chunk_len(len: usize, parts: usize, min_chunk: usize) -> usize {
    if len <= min_chunk {
        return len.max(1);
    }
    len.div_ceil(parts.max(1))
        .max(min_chunk)
        .next_multiple_of(64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracker_orders_and_clamps() {
        let calls = Mutex::new(Vec::new());
        let t = Tracker::new(|d, n| calls.lock().unwrap().push((d, n)));
        t.add_work(10);
        t.work_done(4);
        t.add_work(5);
        t.work_done(20); // more than expected: clamped to the total
        assert_eq!(
            *calls.lock().unwrap(),
            vec![(0, 10), (4, 10), (4, 15), (15, 15)]
        );
        assert_eq!(t.counts(), (15, 15));
    }

    #[test]
    fn chunks() {
        assert_eq!(chunk_len(100, 64, 4096), 100);
        assert_eq!(chunk_len(0, 64, 4096), 1);
        // 97 440 angles (x = 1e6 at 3.6°) in ~24 chunks of 4096
        assert_eq!(chunk_len(97_440, 64, 4096), 4096);
        assert_eq!(chunk_len(1_000_000, 64, 4096), 15_680);
    }
}
