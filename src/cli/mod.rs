//! Subcommands of the `glare` binary. Each file parses its arguments, calls the library and
//! presents the result (table or `--json`); none of them computes physics.

pub mod args;
pub mod bench;
pub mod calibrate;
pub mod common;
pub mod convergence;
pub mod convergence_image;
pub mod convergence_models;
pub mod correct;
pub mod correction_args;
pub mod crosstalk;
pub mod crosstalk_metric;
pub mod debye;
pub mod dispersion;
pub mod ellipsoid;
pub mod image;
pub mod image_args;
pub mod index;
pub mod measure;
pub mod mie;
pub mod orders;
pub mod orders_light;
pub mod orders_model;
pub mod plan;
pub mod progress;
pub mod rainbow;
pub mod rainbow_airy;
pub mod recommend;
pub mod render;
pub mod run;
pub mod study;
pub mod sweep;
