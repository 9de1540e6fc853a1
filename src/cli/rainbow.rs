//! `glare rainbow`: rainbow angles of orders p ≥ 2, the p = 1 edge ray, the optimal azimuth
//! and (for m < 1) the critical angles, from geometrical optics (`glare::go`); `--airy` adds
//! Airy theory per bow (rainbow_airy.rs).

use crate::cli::common::{self, MediumArgs, Timer};
use anyhow::Result;
use clap::Args;
use glare::go;
use serde_json::{json, Value};

#[derive(Args, Debug)]
pub struct RainbowArgs {
    /// Vacuum wavelength in nm (with --medium/--surrounding).
    #[arg(long)]
    pub wavelength: Option<f64>,
    /// Real relative index m given directly (replaces --wavelength and the media).
    #[arg(long, conflicts_with = "wavelength")]
    pub index: Option<f64>,
    #[command(flatten)]
    pub medium: MediumArgs,
    /// Highest Debye order p.
    #[arg(long, default_value_t = 10)]
    pub pmax: u32,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub airy: super::rainbow_airy::AiryArgs,
}

pub fn run(args: RainbowArgs) -> Result<()> {
    let timer = Timer::start();
    let (m, index_model) = args.medium.go_index(args.index, args.wavelength)?;
    let rainbows = go::rainbows(m, args.pmax)?;
    let edge = go::edge_ray_p1_deg(m)?;
    // The optimal azimuth exists only for m < 2; JSON null otherwise.
    let optimal = go::optimal_azimuth_deg(m).ok();
    let critical = go::critical_angle_deg(m)?;
    let critical_scattering = go::critical_scattering_angle_deg(m)?;
    let airy =
        super::rainbow_airy::compute(&args.airy, m, args.wavelength, &args.medium, args.pmax)?;
    let model = format!(
        "geometrical optics: rainbow cos²τ = (p² − m²)/(p² − 1), edge ray 2 arccos(1/m), optimal \
         azimuth 2 arccos(m/2); m from {index_model}"
    );
    if args.json {
        let mut v = json!({
            "m_relative": m,
            "rainbows": rainbows.iter().map(|r| json!({
                "p": r.p, "theta_deg": r.theta_deg, "w": r.w, "tau_deg": r.tau_deg,
                "q": r.q, "k": r.k,
            })).collect::<Vec<_>>(),
            "edge_ray_p1_deg": edge,
            "optimal_azimuth_deg": optimal.map_or(Value::Null, Value::from),
            "critical_angle_deg": critical.map_or(Value::Null, Value::from),
            "critical_scattering_angle_deg": critical_scattering.map_or(Value::Null, Value::from),
            "model": model,
        });
        if let Some(a) = &airy {
            super::rainbow_airy::add_json(&mut v, a)?;
        }
        v["elapsed_s"] = json!(timer.elapsed_s());
        common::print_json(&v)?;
        return Ok(());
    }
    println!("m = {m}");
    println!("{:>3} {:>10} {:>9} {:>9}", "p", "θ [°]", "w", "τ [°]");
    for r in &rainbows {
        println!(
            "{:>3} {:>10.4} {:>9.5} {:>9.4}",
            r.p, r.theta_deg, r.w, r.tau_deg
        );
    }
    if rainbows.is_empty() {
        println!(
            "(no rainbows for p = 2..={}: they need 1 < m < p)",
            args.pmax
        );
    }
    println!("p = 1 limit (edge ray): {edge:.4}°");
    match optimal {
        Some(o) => println!("optimal azimuth (orders 3k coalesce with p = 0): {o:.4}°"),
        None => println!("optimal azimuth: none (needs m < 2)"),
    }
    if let (Some(c), Some(cs)) = (critical, critical_scattering) {
        println!("critical angle of incidence: {c:.4}°, critical scattering angle: {cs:.4}°");
    }
    println!("model: {model}");
    if let Some(a) = &airy {
        super::rainbow_airy::print_table(a);
    }
    Ok(())
}
