//! `glare orders --model go|airy|debye|auto`: which orders appear at θ and how bright, by a
//! chosen model or the cheapest meeting a tolerance (glare::hierarchy::answer).

use super::common::{print_json, Timer};
use super::orders::OrdersArgs;
use anyhow::{bail, Result};
use glare::hierarchy::{answer, Selection, Sphere};
use glare::report::orders;
use glare::GlareError;

pub fn run(args: &OrdersArgs) -> Result<()> {
    let timer = Timer::start();
    let text = args.model.as_deref().unwrap_or("auto");
    let selection = Selection::parse(text, args.tolerance)?;
    let refuse = |flag: &str, why: &str| -> Result<()> {
        bail!(GlareError::invalid(
            "model",
            text,
            format!("--model {why}, not with {flag}")
        ))
    };
    if args.theta_range.is_some() {
        refuse("--theta-range", "answers one --theta DEG")?;
    }
    if args.wave || args.plot.is_some() || args.plot_uv.is_some() {
        refuse("--wave/--plot/--plot-uv", "prints a table or JSON")?;
    }
    let Some(theta) = args.theta else {
        bail!(GlareError::invalid(
            "theta",
            "(missing)",
            "--model with --theta DEG"
        ));
    };
    let Some(wavelength) = args.wavelength else {
        bail!(GlareError::invalid(
            "wavelength",
            "(missing)",
            "--model with --wavelength NM (the size parameter needs λ)"
        ));
    };
    let (m, index_model) = args.medium.go_index(args.index, args.wavelength)?;
    let n_surrounding = args.medium.relative_index(wavelength)?.n_surrounding.re;
    let x = glare::units::size_parameter(args.diameter_mm, wavelength, n_surrounding)?;
    let result = answer(
        Sphere::new(x, m)?,
        theta,
        args.pmax,
        selection,
        args.threshold,
    )?;
    let model = format!("{}; m from {index_model}", result.model);
    if args.json {
        return print_json(&orders::model_answer_json(
            &result,
            &model,
            timer.elapsed_s(),
        )?);
    }
    print!("{}", orders::model_answer_table(&result, text, &model));
    Ok(())
}
