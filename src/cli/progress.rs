//! Progress on a terminal for one long library computation: the plan's estimate first (above
//! [`super::common::ANNOUNCE_ABOVE_S`]), then an indicatif bar fed by a [`Tracker`]. Silent when
//! stderr is not a terminal or with `--quiet`.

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

/// Prints the estimate (when long, unless `quiet`) and returns a tracker driving a bar.
pub fn start(
    quiet: bool,
    estimated_s: f64,
    unit: &str,
) -> (ProgressBar, Tracker<impl Fn(u64, u64) + Sync>) {
    if !quiet && estimated_s > super::common::ANNOUNCE_ABOVE_S {
        eprintln!(
            "estimated {estimated_s:.0} s ({unit} below; --max-seconds refuses, --quiet hides)"
        );
    }
    let bar = bar(quiet, unit);
    let shown = bar.clone();
    let tracker = Tracker::new(move |done, total| {
        shown.set_length(total);
        shown.set_position(done);
    });
    (bar, tracker)
}
