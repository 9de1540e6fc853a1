//! Shared CLI pieces: JSON output, atomic writes, the timer; the shared clap argument groups
//! are in `args.rs` (re-exported here).

use anyhow::Result;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

pub use super::args::{CostArgs, DropLensArgs, GoIndexArgs, LightArgs, MediumArgs, SphereArgs};
pub use glare::scene::text::angles as parse_angles;

/// Prints one JSON object on stdout. Refuses NaN/∞ anywhere in a typed value
/// ([`glare::report::require_finite`]); a `Value` has already turned them into null, so it
/// is made from a typed result by [`glare::report::json_value`], which refuses them first.
pub fn print_json<T: serde::Serialize + ?Sized>(value: &T) -> Result<()> {
    glare::report::require_finite(value, "JSON output")?;
    // streamed: a large result is not held twice (as a string) in memory
    let mut stdout = std::io::BufWriter::new(std::io::stdout().lock());
    serde_json::to_writer_pretty(&mut stdout, value)?;
    writeln!(stdout)?;
    stdout.flush()?;
    Ok(())
}

/// Writes a file through a temporary sibling and a rename, so no half-written file is left.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    Ok(glare::report::write_atomic(path, bytes)?)
}

/// Wall-clock timer for `elapsed_s`.
pub struct Timer(Instant);

impl Timer {
    pub fn start() -> Self {
        Timer(Instant::now())
    }
    pub fn elapsed_s(&self) -> f64 {
        self.0.elapsed().as_secs_f64()
    }
}
