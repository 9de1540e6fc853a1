//! `glare debye`: Debye-series orders p of the Mie amplitudes S1, S2 of one sphere.

use super::common::{complex_json, parse_angles, print_json, SphereArgs, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::debye::{self, Component, DebyeCoefficients, MAX_ORDER};
use glare::GlareError;
use num_complex::Complex64;
use serde_json::{json, Map, Value};

#[derive(Args, Debug)]
pub struct DebyeArgs {
    #[command(flatten)]
    pub sphere: SphereArgs,
    /// Debye orders p: `0,1,2,3` and/or inclusive ranges `0:7`. The remainder is every other
    /// order (p above the highest listed AND any gap below it), so orders + remainder = Mie.
    #[arg(long, default_value = "0,1,2,3")]
    pub orders: String,
    /// Scattering angles in degrees: `a,b,c` and/or `start:stop:step`.
    #[arg(long, default_value = "0:180:10")]
    pub angles: String,
    /// Also give p = 0 split into diffraction and external reflection (localization principle:
    /// n + ½ ≤ x gives ½ and −½R²², larger n only reflection).
    #[arg(long)]
    pub split_p0: bool,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// `0,1,2,3`, `0:7`, `0,2:4` → sorted distinct orders, each ≤ MAX_ORDER, at least one.
fn parse_orders(text: &str) -> Result<Vec<usize>> {
    let allowed = format!("orders p as a,b,c list or lo:hi range, 0 ≤ p ≤ {MAX_ORDER}");
    let bad = || GlareError::invalid("orders", text, allowed.clone());
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (lo, hi) = match part.split_once(':') {
            Some((a, b)) => (a.trim(), b.trim()),
            None => (part, part),
        };
        let lo: usize = lo.parse().map_err(|_| bad())?;
        let hi: usize = hi.parse().map_err(|_| bad())?;
        if lo > hi || hi > MAX_ORDER {
            bail!(bad());
        }
        out.extend(lo..=hi);
    }
    if out.is_empty() {
        bail!(GlareError::invalid("orders", text, "at least one order p"));
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

/// x, m and where they came from (the resolver `glare mie` uses).
fn sphere(args: &DebyeArgs) -> Result<(f64, Complex64, String)> {
    let sphere = args.sphere.resolve()?;
    Ok((sphere.x, sphere.m, sphere.model))
}

fn amplitudes_json(field: &str, s1: &[Complex64], s2: &[Complex64]) -> Result<Value> {
    let list = |v: &[Complex64]| -> Result<Value> {
        Ok(Value::Array(
            v.iter()
                .map(|&z| complex_json(field, z))
                .collect::<Result<_>>()?,
        ))
    };
    Ok(json!({"s1": list(s1)?, "s2": list(s2)?}))
}

pub fn run(args: DebyeArgs) -> Result<()> {
    let timer = Timer::start();
    let orders = parse_orders(&args.orders)?;
    let angles = parse_angles("angles", &args.angles)?;
    let (x, m, model) = sphere(&args)?;
    let coefficients = DebyeCoefficients::new(x, m)?;

    let mut components: Vec<Component> = orders.iter().map(|&p| Component::Order(p)).collect();
    components.push(Component::AllExcept(orders.clone()));
    if args.split_p0 {
        components.push(Component::Diffraction);
        components.push(Component::ExternalReflection);
    }
    let amp = debye::amplitudes(&coefficients, &components, &angles)?;
    let k_rem = orders.len();

    if args.json {
        let mut per_order = Map::new();
        for (k, p) in orders.iter().enumerate() {
            per_order.insert(
                p.to_string(),
                amplitudes_json(&format!("S of p = {p}"), &amp.s1()[k], &amp.s2()[k])?,
            );
        }
        let mut out = json!({
            "x": x,
            "m": [m.re, m.im],
            "terms": coefficients.terms(),
            "angles_deg": angles,
            "orders": per_order,
            "remainder": amplitudes_json("remainder", &amp.s1()[k_rem], &amp.s2()[k_rem])?,
            "model": {
                "index": model,
                "series": "Debye (Hovenac & Lock 1992), Bohren & Huffman S1, S2, e^{-iωt}",
                "terms": coefficients.terms(),
                "terms_rule": "the mie module's full-double-precision rule",
                "remainder": "all orders not listed: p > max(orders) in closed form plus any gaps below it",
                "max_order": MAX_ORDER,
                "kernel": format!("shared multi-component angular sum ({})", debye::simd_kernel_name()),
            },
        });
        if args.split_p0 {
            out["p0_split"] = json!({
                "diffraction": amplitudes_json("diffraction", &amp.s1()[k_rem + 1], &amp.s2()[k_rem + 1])?,
                "reflection": amplitudes_json("reflection", &amp.s1()[k_rem + 2], &amp.s2()[k_rem + 2])?,
                "note": "split by the localization principle: n + 1/2 <= x gives diffraction 1/2 and reflection -R22/2, larger n only reflection (1 - R22)/2; the two sum to p = 0",
            });
        }
        out["elapsed_s"] = json!(timer.elapsed_s());
        return print_json(&out);
    }

    println!(
        "Debye orders for x = {x}, m = {}{:+}i ({model}), {} terms",
        m.re,
        m.im,
        coefficients.terms()
    );
    println!("intensity (|S1|² + |S2|²)/2 per order; \"rest\" = all other orders");
    let mut header = format!("{:>10}", "theta_deg");
    for p in &orders {
        header.push_str(&format!(" {:>12}", format!("p={p}")));
    }
    header.push_str(&format!(" {:>12}", "rest"));
    if args.split_p0 {
        header.push_str(&format!(" {:>12} {:>12}", "diffraction", "reflection"));
    }
    println!("{header}");
    for (j, theta) in angles.iter().enumerate() {
        let mut row = format!("{theta:>10.4}");
        for k in 0..amp.components().len() {
            let i = 0.5 * (amp.s1()[k][j].norm_sqr() + amp.s2()[k][j].norm_sqr());
            row.push_str(&format!(" {i:>12.5e}"));
        }
        println!("{row}");
    }
    println!("elapsed {:.3} s", timer.elapsed_s());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_lists() {
        assert_eq!(parse_orders("0,1,2,3").unwrap(), vec![0, 1, 2, 3]);
        assert_eq!(parse_orders("3, 0:2,2").unwrap(), vec![0, 1, 2, 3]);
        assert!(parse_orders("").is_err());
        assert!(parse_orders(" , ").is_err());
        assert!(parse_orders("5:2").is_err());
        assert!(parse_orders("-1").is_err());
        assert!(parse_orders(&format!("{}", MAX_ORDER + 1)).is_err());
        assert!(parse_orders("a").is_err());
    }
}
