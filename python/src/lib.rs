//! Python bindings of `glare` (PyO3 + numpy): the native module `glare._glare`, re-exported by
//! the `glare` package. Every function takes scalars or numpy arrays where that makes sense,
//! returns numpy arrays of the inputs' shape, raises `glare.GlareError` (a `ValueError`) with
//! the library's message, and releases the GIL while it computes.
//!
//! This crate is its own workspace and the only one that depends on PyO3: the main crate builds
//! and tests without Python.

mod airy;
mod colour;
mod convert;
mod debye;
mod ellipsoid;
mod go;
mod image;
mod medium;
mod mie;
mod rig;
mod scene;

use pyo3::prelude::*;

#[pymodule]
fn _glare(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    module.add("GlareError", py.get_type::<convert::GlareError>())?;
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    module.add_function(wrap_pyfunction!(medium::index, module)?)?;
    module.add_function(wrap_pyfunction!(medium::sphere, module)?)?;
    module.add_function(wrap_pyfunction!(medium::size_parameter, module)?)?;
    module.add_function(wrap_pyfunction!(medium::media, module)?)?;
    module.add_function(wrap_pyfunction!(go::orders, module)?)?;
    module.add_function(wrap_pyfunction!(go::orders_wave, module)?)?;
    module.add_function(wrap_pyfunction!(go::rainbow, module)?)?;
    module.add_function(wrap_pyfunction!(go::rainbows, module)?)?;
    module.add_function(wrap_pyfunction!(mie::mie, module)?)?;
    module.add_function(wrap_pyfunction!(mie::efficiencies, module)?)?;
    module.add_function(wrap_pyfunction!(debye::debye, module)?)?;
    module.add_function(wrap_pyfunction!(image::image, module)?)?;
    module.add_function(wrap_pyfunction!(airy::airy, module)?)?;
    module.add_function(wrap_pyfunction!(airy::airy_ai, module)?)?;
    module.add_function(wrap_pyfunction!(rig::recommend, module)?)?;
    module.add_function(wrap_pyfunction!(colour::transfer_matrix, module)?)?;
    module.add_function(wrap_pyfunction!(colour::correct_frame, module)?)?;
    module.add_function(wrap_pyfunction!(ellipsoid::ellipsoid_forward, module)?)?;
    module.add_function(wrap_pyfunction!(ellipsoid::ellipsoid_delta, module)?)?;
    module.add_function(wrap_pyfunction!(ellipsoid::ellipsoid_inverse, module)?)?;
    module.add_function(wrap_pyfunction!(scene::run_scene, module)?)?;
    module.add_function(wrap_pyfunction!(scene::default_scene, module)?)?;
    module.add_function(wrap_pyfunction!(scene::study, module)?)?;
    module.add_class::<medium::RelativeIndex>()?;
    module.add_class::<medium::Sphere>()?;
    module.add_class::<go::GlarePoint>()?;
    module.add_class::<go::Rainbow>()?;
    module.add_class::<go::RainbowTable>()?;
    module.add_class::<mie::MieResult>()?;
    module.add_class::<mie::Efficiencies>()?;
    module.add_class::<debye::DebyeResult>()?;
    module.add_class::<image::Image>()?;
    module.add_class::<image::ImagePeak>()?;
    module.add_class::<airy::AiryResult>()?;
    Ok(())
}
