//! `glare orders --model go|airy|debye|auto`: which orders appear at θ and how bright, by a
//! chosen model or the cheapest meeting a tolerance (glare::hierarchy::answer).

use super::common::{print_json, Timer};
use super::orders::OrdersArgs;
use anyhow::{bail, Result};
use glare::hierarchy::{answer_for_drop, DropQuery, Selection};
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
    let Some(wavelength) = args.go.wavelength else {
        bail!(GlareError::invalid(
            "wavelength",
            "(missing)",
            "--model with --wavelength NM (the size parameter needs λ)"
        ));
    };
    let drop = DropQuery {
        diameter_mm: args.drop.diameter_mm,
        wavelength_nm: wavelength,
        index: args.go.index,
        media: args.go.medium.media(),
    };
    let result = answer_for_drop(&drop, theta, args.go.pmax, selection, args.threshold)?;
    if args.json {
        return print_json(&orders::model_answer_json(
            &result,
            &result.model,
            timer.elapsed_s(),
        )?);
    }
    print!(
        "{}",
        orders::model_answer_table(&result, text, &result.model)
    );
    Ok(())
}
