//! Progress on a terminal for one long library computation: the estimate first (when the
//! library's [`glare::progress::announcement`] says it is long), then an indicatif bar fed by a
//! [`Tracker`]. Silent when stderr is not a terminal or with `--quiet`.

use glare::progress::Tracker;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// A bar on stderr counting `unit`, hidden when `quiet` or stderr is not a terminal.
pub fn bar(quiet: bool, unit: &str) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
    let template = format!("{{bar:40}} {{pos}}/{{len}} {unit}  {{elapsed}} (eta {{eta}})");
    bar.set_style(
        ProgressStyle::with_template(&template).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// Prints the library's announcement of a long estimate on stderr, unless `quiet`.
pub fn announce(quiet: bool, estimated_s: f64) {
    if let (false, Some(line)) = (quiet, glare::progress::announcement(estimated_s)) {
        eprintln!("{line}");
    }
}

/// Prints the estimate (when long, unless `quiet`) and returns a tracker driving a bar.
pub fn start(
    quiet: bool,
    estimated_s: f64,
    unit: &str,
) -> (ProgressBar, Tracker<impl Fn(u64, u64) + Sync>) {
    announce(quiet, estimated_s);
    let bar = bar(quiet, unit);
    let tracker = tracker(&bar);
    (bar, tracker)
}

/// A tracker moving `bar` (its length follows the growing total).
pub fn tracker(bar: &ProgressBar) -> Tracker<impl Fn(u64, u64) + Sync> {
    let shown = bar.clone();
    Tracker::new(move |done, total| {
        shown.set_length(total);
        shown.set_position(done);
    })
}
