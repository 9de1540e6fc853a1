//! `glare.run_scene`, `glare.default_scene`, `glare.study`: the scene pipeline
//! (`glare::study::run_scene`, `glare::report`) and figure studies, results as Python objects.

use crate::convert::{json_to_py, to_py, OrPy};
use glare::scene::Scene;
use glare::study::StudyFile;
use pyo3::prelude::*;
use pyo3::types::PyString;
use std::path::PathBuf;

/// A TOML text, or the path of a file holding one, and the name errors give it.
enum Source {
    Text(String),
    File(PathBuf),
}

fn source(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<Source> {
    if obj.is_instance_of::<PyString>() {
        let text: String = obj.extract()?;
        // TOML has `=` in every key/value line; a file name does not need one
        if text.contains('=') || text.contains('\n') {
            return Ok(Source::Text(text));
        }
        return Ok(Source::File(PathBuf::from(text)));
    }
    if let Ok(path) = obj.extract::<PathBuf>() {
        return Ok(Source::File(path));
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "{field}: expected a TOML string or a path (str or os.PathLike)"
    )))
}

/// (text, origin) of a source; a missing file is a GlareError naming the path.
fn read(source: Source) -> PyResult<(String, String)> {
    match source {
        Source::Text(text) => Ok((text, "<toml string>".into())),
        Source::File(path) => {
            let origin = path.display().to_string();
            let text = std::fs::read_to_string(&path).map_err(|e| {
                crate::convert::py_err(glare::GlareError::Io {
                    path: origin.clone(),
                    message: format!("reading the file: {e}"),
                })
            })?;
            Ok((text, origin))
        }
    }
}

/// The scene given as a path or TOML text, or `default()` for None.
pub fn load_scene(scene: Option<&Bound<'_, PyAny>>, default: fn() -> Scene) -> PyResult<Scene> {
    match scene {
        None => Ok(default()),
        Some(obj) if obj.is_none() => Ok(default()),
        Some(obj) => {
            let (text, origin) = read(source("scene", obj)?)?;
            Scene::from_toml(&text, &origin).or_py()
        }
    }
}

/// default_scene()
/// --
///
/// The built-in scene (the paper's rig: a 2 mm water drop in air at 20 °C, red 632 nm and green
/// 521 nm lateral LEDs at 95°, blue 455 nm backlight, a 3.6° lens) as TOML text: a template to
/// edit and pass to `glare.run_scene` (what `glare run --print-scene` prints).
#[pyfunction]
pub fn default_scene() -> String {
    Scene::paper_rig().to_toml()
}

/// run_scene(scene=None, *, out=None)
/// --
///
/// Runs a scene as `glare run` does and returns its results as Python objects: the dict that
/// `glare run` writes to report.json (scene, GO options, per light: n, m, x, rainbows, edge ray,
/// optimal azimuth, glare points at its azimuth, the azimuth sweep, the orders map, placement,
/// LED-band dispersion and the wave-optics images; rainbow dispersion; model; elapsed_s).
/// `scene` is a path to a scene TOML file, the TOML text itself, or None for the built-in
/// paper rig (`glare.default_scene()`). With `out=DIR` the report (report.md, report.json and the
/// plots) is also written there, each file atomically, and `plots` lists the files.
#[pyfunction]
#[pyo3(signature = (scene=None, *, out=None))]
pub fn run_scene(
    py: Python<'_>,
    scene: Option<&Bound<'_, PyAny>>,
    out: Option<PathBuf>,
) -> PyResult<Py<PyAny>> {
    let started = std::time::Instant::now();
    let scene = load_scene(scene, Scene::paper_rig)?;
    let json = py
        .detach(|| -> glare::Result<serde_json::Value> {
            let mut result = glare::study::run_scene(&scene)?;
            match &out {
                Some(dir) => Ok(glare::report::write_scene_report(dir, &mut result, started)?.json),
                None => {
                    result.elapsed_s = started.elapsed().as_secs_f64();
                    glare::report::scene_json(&result, &[])
                }
            }
        })
        .or_py()?;
    json_to_py(py, &json)
}

/// study(study)
/// --
///
/// Computes a figure study (a `studies/*.toml` file such as the paper's Figs. 10 and 18: panels
/// of glare-point images with their peaks and the geometrical-optics positions beside them) and
/// returns the typed result (glare::study::StudyResult) as Python objects. `study` is a
/// path or the TOML text.
#[pyfunction]
pub fn study(py: Python<'_>, study: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
    let (text, origin) = read(source("study", study)?)?;
    let spec = StudyFile::from_toml_str(&text, &origin).or_py()?;
    let result = py.detach(|| glare::study::run_study(&spec)).or_py()?;
    to_py(py, &result, "study")
}
