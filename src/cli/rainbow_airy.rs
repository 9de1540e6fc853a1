//! `glare rainbow --airy`: Airy theory at every bow (glare::airy::airy_bows): peak, Airy shift,
//! supernumeraries and peak intensity per polarization, each with its error estimate.

use super::common::MediumArgs;
use anyhow::Result;
use clap::Args;
use glare::airy::{airy_bows, AiryBows};
use glare::GlareError;
use serde_json::{json, Value};

#[derive(Args, Debug)]
pub struct AiryArgs {
    /// Add Airy theory per bow (needs the size: --diameter-mm with --wavelength, or --x).
    #[arg(long)]
    pub airy: bool,
    /// Droplet diameter in mm, for --airy.
    #[arg(long, requires = "airy", conflicts_with = "x")]
    pub diameter_mm: Option<f64>,
    /// Size parameter x = 2πa/λ directly, for --airy.
    #[arg(long, requires = "airy")]
    pub x: Option<f64>,
    /// Supernumerary maxima listed per bow, for --airy.
    #[arg(long, default_value_t = 3)]
    pub supernumeraries: usize,
}

/// The Airy bows when `--airy` is given.
pub fn compute(
    args: &AiryArgs,
    m: f64,
    wavelength: Option<f64>,
    medium: &MediumArgs,
    pmax: u32,
) -> Result<Option<AiryBows>> {
    if !args.airy {
        return Ok(None);
    }
    let x = match (args.x, args.diameter_mm, wavelength) {
        (Some(x), _, _) => x,
        (None, Some(d), Some(wl)) => {
            let rel = medium.relative_index(wl)?;
            glare::units::size_parameter(d, wl, rel.n_surrounding.re)?
        }
        _ => {
            return Err(GlareError::invalid(
                "airy",
                "(no size)",
                "--airy with --diameter-mm MM and --wavelength NM, or with --x X",
            )
            .into())
        }
    };
    Ok(Some(airy_bows(m, x, pmax, args.supernumeraries)?))
}

/// Adds the Airy keys to each entry of `rainbows` (matched by p), plus `airy` at the top.
pub fn add_json(v: &mut Value, a: &AiryBows) -> Result<()> {
    glare::report::require_finite(a, "airy")?;
    if let Some(list) = v["rainbows"].as_array_mut() {
        for entry in list {
            let p = entry["p"].as_u64();
            if let Some(b) = a.bows.iter().find(|b| Some(u64::from(b.p)) == p) {
                if let (Some(e), Value::Object(extra)) =
                    (entry.as_object_mut(), serde_json::to_value(b)?)
                {
                    e.extend(
                        extra
                            .into_iter()
                            .filter(|(k, _)| k != "p" && k != "rainbow_deg"),
                    );
                }
            } else if let Some((_, why)) =
                a.unavailable.iter().find(|(q, _)| Some(u64::from(*q)) == p)
            {
                entry["airy_unavailable"] = json!(why);
            }
        }
    }
    v["airy"] = json!({"x": a.x, "model": a.model});
    Ok(())
}

pub fn print_table(a: &AiryBows) {
    println!(
        "Airy theory at x = {:.1} (|S|² at the peak, error estimate relative to it):",
        a.x
    );
    println!(
        "{:>3} {:>10} {:>10} {:>9} {:>11} {:>11} {:>8} {:>8}  supernumeraries [°]",
        "p", "peak [°]", "shift [°]", "width[°]", "|S2|² ∥", "|S1|² ⊥", "err ∥", "err ⊥"
    );
    for b in &a.bows {
        let sn: Vec<String> = b
            .supernumeraries_deg
            .iter()
            .map(|t| format!("{t:.4}"))
            .collect();
        println!(
            "{:>3} {:>10.4} {:>+10.4} {:>9.4} {:>11.4e} {:>11.4e} {:>8.1e} {:>8.1e}  {}",
            b.p,
            b.airy_peak_deg,
            b.airy_shift_deg,
            b.airy_width_deg,
            b.airy_peak_intensity_par,
            b.airy_peak_intensity_perp,
            b.airy_peak_error_par,
            b.airy_peak_error_perp,
            sn.join(", ")
        );
    }
    for (p, why) in &a.unavailable {
        println!("{p:>3} no Airy answer: {why}");
    }
    println!("model: {}", a.model);
}
