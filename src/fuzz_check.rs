//! What the fuzz targets (`fuzz/`, docs/FUZZING.md) do with arbitrary text: parse, validate and
//! plan a scene, study or sweep file. The regression tests (`tests/fuzz_regressions.rs`) call
//! the same functions on every input the fuzzer ever crashed, so `cargo test` replays them on
//! stable. Each returns Ok or an error; a panic, a hang or a non-finite plan is a bug.

use crate::error::{GlareError, Result};
use crate::scene::Scene;
use crate::study::sweep::{Sweep, SweepFile};
use crate::study::{plan, StudyFile};

/// Sweeps up to this many points are also planned (planning visits every point).
pub const PLAN_SWEEP_POINTS: usize = 512;

fn finite_plan(plan: &plan::Plan) -> Result<()> {
    match crate::report::first_non_finite(plan) {
        None if plan.estimated_total_s.is_finite() => Ok(()),
        path => Err(GlareError::invalid(
            "plan",
            path.unwrap_or_else(|| "estimated_total_s".into()),
            "finite numbers (a fuzz check)",
        )),
    }
}

/// A scene file: parse + validate, then plan.
pub fn scene(text: &str) -> Result<()> {
    let scene = Scene::from_toml(text, "fuzz")?;
    finite_plan(&plan::plan_scene(&scene)?)
}

/// A study file: parse + validate, and its w grid.
pub fn study(text: &str) -> Result<()> {
    let study = StudyFile::from_toml_str(text, "fuzz")?;
    study.w.grid()?;
    Ok(())
}

/// A sweep file over the built-in rig: parse, validate every value, expand the points, and
/// plan when there are at most [`PLAN_SWEEP_POINTS`].
pub fn sweep(text: &str) -> Result<()> {
    let file = SweepFile::from_toml_str(text, "fuzz")?;
    let sweep = Sweep::new(file, Scene::paper_rig())?;
    if sweep.points.len() <= PLAN_SWEEP_POINTS {
        finite_plan(&plan::plan_sweep(&sweep, None)?)?;
    }
    Ok(())
}
