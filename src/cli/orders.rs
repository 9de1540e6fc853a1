//! `glare orders`: glare points of every Debye order at one scattering angle or over a range,
//! from geometrical optics (`glare::go`), as a table, JSON, or the "which orders appear where" map.

use crate::cli::common::{self, MediumArgs, Timer};
use anyhow::{bail, Result};
use clap::Args;
use glare::go::{self, GlarePoint, GoOptions};
use glare::plot;
use glare::GlareError;
use rayon::prelude::*;
use serde_json::{json, Value};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct OrdersArgs {
    /// Scattering angle in degrees (0…180).
    #[arg(long, conflicts_with = "theta_range")]
    pub theta: Option<f64>,
    /// Scattering-angle range START:STOP[:STEP] in degrees (default step 0.25).
    #[arg(long)]
    pub theta_range: Option<String>,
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
    /// Relative intensity (unpolarized, over the brightest point) from which a point is visible.
    #[arg(long, default_value_t = 1e-3)]
    pub threshold: f64,
    /// Degrees from a rainbow or from 0°/180° inside which GO intensity is flagged divergent.
    #[arg(long, default_value_t = 0.1)]
    pub divergence_tolerance: f64,
    /// Write the orders map (w against θ) to this .png or .svg file (with --theta-range).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also answer in wave optics (with --theta and --wavelength): the glare-point image of each
    /// Debye order p ≤ pmax through the lens (paper Eq. 4), orders ranked by their image peak.
    #[arg(long)]
    pub wave: bool,
    /// Droplet diameter in mm for --wave.
    #[arg(long, default_value_t = 2.0)]
    pub diameter_mm: f64,
    /// Lens half-aperture angle b/l in degrees for --wave.
    #[arg(long, default_value_t = 3.6)]
    pub half_aperture_deg: f64,
}

/// The real relative index for GO and a description of where it came from.
pub(crate) fn resolve_index(
    index: Option<f64>,
    wavelength: Option<f64>,
    medium: &MediumArgs,
) -> Result<(f64, String)> {
    if let Some(m) = index {
        glare::error::require_positive("index", m)?;
        if m == 1.0 {
            bail!(GlareError::invalid(
                "index",
                m,
                "a relative index ≠ 1 (a sphere of m = 1 does not scatter)"
            ));
        }
        return Ok((m, "given relative index".to_string()));
    }
    let Some(wl) = wavelength else {
        bail!(GlareError::invalid(
            "wavelength",
            "(missing)",
            "--wavelength NM (vacuum, nm) or --index M"
        ));
    };
    let rel = medium.relative_index(wl)?;
    let m = rel.m_relative.re;
    if m == 1.0 {
        bail!(GlareError::invalid(
            "m_relative",
            m,
            "a relative index ≠ 1: particle and surrounding have the same index"
        ));
    }
    let mut model = format!("{} at {wl} nm (vacuum)", rel.model);
    if rel.m_relative.im != 0.0 {
        model.push_str(&format!(
            "; GO uses Re(m), Im(m) = {:e} ignored",
            rel.m_relative.im
        ));
    }
    Ok((m, model))
}

fn opt_num(v: Option<f64>) -> Value {
    match v {
        Some(x) if x.is_finite() => Value::from(x),
        _ => Value::Null,
    }
}

fn point_json(g: &GlarePoint) -> Result<Value> {
    Ok(json!({
        "p": g.p,
        "q": g.q,
        "k": g.k,
        "w": common::finite("w", g.w)?,
        "tau_deg": common::finite("tau_deg", g.tau_deg)?,
        "tau_prime_deg": opt_num(g.tau_prime_deg),
        "deviation_deg": common::finite("deviation_deg", g.deviation_deg)?,
        "intensity_par": opt_num(g.intensity_par),
        "intensity_perp": opt_num(g.intensity_perp),
        "relative_intensity": opt_num(g.relative_intensity),
        "visible": g.visible,
        "divergent": g.divergent,
    }))
}

fn at_theta_json(theta: f64, m: f64, pts: &[GlarePoint]) -> Result<Value> {
    Ok(json!({
        "theta_deg": theta,
        "m_relative": m,
        "glare_points": pts.iter().map(point_json).collect::<Result<Vec<_>>>()?,
    }))
}

fn parse_theta_range(text: &str) -> Result<(f64, f64, f64, Vec<f64>)> {
    let field = "theta-range";
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    if !(parts.len() == 2 || parts.len() == 3) {
        bail!(GlareError::invalid(
            field,
            text,
            "START:STOP or START:STOP:STEP in degrees, e.g. 80:160:0.25"
        ));
    }
    let num = |s: &str| -> Result<f64> {
        s.parse::<f64>()
            .map_err(|_| GlareError::invalid(field, text, "numbers START:STOP[:STEP]").into())
    };
    let start = num(parts[0])?;
    let stop = num(parts[1])?;
    let step = if parts.len() == 3 {
        num(parts[2])?
    } else {
        0.25
    };
    glare::error::require_in_range("theta-range start", start, 0.0, 180.0)?;
    glare::error::require_in_range("theta-range stop", stop, 0.0, 180.0)?;
    let thetas = common::range_inclusive(field, start, stop, step)?;
    if thetas.len() > 200_000 {
        bail!(GlareError::invalid(field, text, "at most 200,000 angles"));
    }
    Ok((start, stop, step, thetas))
}

pub fn run(args: OrdersArgs) -> Result<()> {
    let timer = Timer::start();
    let (m, index_model) = resolve_index(args.index, args.wavelength, &args.medium)?;
    let options = GoOptions {
        pmax: args.pmax,
        threshold: args.threshold,
        divergence_tolerance_deg: args.divergence_tolerance,
    };
    options.validate()?;
    let model = format!(
        "geometrical optics by Debye order (paper Eqs. 1-3; intensity = Fresnel factors × \
         divergence factor, van de Hulst 1981 §12.3, |S_p|² ≈ x²·intensity); pmax = {}, \
         divergent within {}° of a rainbow or 0°/180°; m from {index_model}",
        options.pmax, options.divergence_tolerance_deg
    );

    match (args.theta, &args.theta_range) {
        (Some(theta), None) => {
            if args.plot.is_some() {
                bail!(GlareError::invalid(
                    "plot",
                    args.plot
                        .as_ref()
                        .map(|p| p.display().to_string())
                        .unwrap_or_default(),
                    "--plot needs --theta-range START:STOP[:STEP]"
                ));
            }
            let pts = go::glare_points(m, theta, &options)?;
            let wave = if args.wave {
                Some(wave_answer(&args, theta, &pts)?)
            } else {
                None
            };
            if args.json {
                let mut v = at_theta_json(theta, m, &pts)?;
                v["threshold"] = json!(options.threshold);
                v["model"] = json!(model);
                if let Some(w) = &wave {
                    v["wave"] = w.json.clone();
                }
                v["elapsed_s"] = json!(timer.elapsed_s());
                common::print_json(&v)?;
            } else {
                print_table(theta, m, &pts, &model);
                if let Some(w) = &wave {
                    for line in &w.table {
                        println!("{line}");
                    }
                }
            }
        }
        (None, Some(range)) => {
            if args.wave {
                bail!(GlareError::invalid(
                    "wave",
                    range,
                    "--wave with a single --theta DEG (one image per order), not --theta-range"
                ));
            }
            let (start, stop, step, thetas) = parse_theta_range(range)?;
            // Independent angles: rayon (ARCHITECTURE.md, hot loops).
            let results: Vec<(f64, Vec<GlarePoint>)> = thetas
                .par_iter()
                .map(|&theta| Ok((theta, go::glare_points(m, theta, &options)?)))
                .collect::<Result<_>>()?;
            let typed: Vec<glare::study::AngleGlarePoints> = results
                .iter()
                .map(|(t, pts)| glare::study::AngleGlarePoints::new(*t, pts.clone()))
                .collect();
            let rainbows = go::rainbows(m, options.pmax)?;
            if let Some(path) = &args.plot {
                let format = plot::format_from_path(path)?;
                let fig = glare::report::figures::orders_map(m, (start, stop), &typed, &rainbows)?;
                let bytes = plot::render(&fig, format)?;
                common::write_atomic(path, &bytes)?;
            }
            if args.json {
                let v = json!({
                    "theta_range": {"start": start, "stop": stop, "step": step},
                    "m_relative": m,
                    "threshold": options.threshold,
                    "rainbows": rainbows.iter().map(|r| json!({"p": r.p, "theta_deg": r.theta_deg, "w": r.w})).collect::<Vec<_>>(),
                    "results": results.iter().map(|(t, pts)| at_theta_json(*t, m, pts)).collect::<Result<Vec<_>>>()?,
                    "plot": args.plot.as_ref().map(|p| p.display().to_string()),
                    "model": model,
                    "elapsed_s": timer.elapsed_s(),
                });
                common::print_json(&v)?;
            } else {
                println!("m = {m}  ({model})");
                println!("{:>8}  visible glare points: p(w)", "θ [°]");
                for (theta, pts) in &results {
                    let list: Vec<String> = pts
                        .iter()
                        .filter(|g| g.visible)
                        .map(|g| {
                            format!(
                                "{}({:+.3}{})",
                                g.p,
                                g.w,
                                if g.divergent { ", divergent" } else { "" }
                            )
                        })
                        .collect();
                    println!("{theta:>8.3}  {}", list.join(" "));
                }
                if let Some(path) = &args.plot {
                    println!("map written to {}", path.display());
                }
            }
        }
        _ => bail!(GlareError::invalid(
            "theta",
            "(missing)",
            "--theta DEG or --theta-range START:STOP[:STEP]"
        )),
    }
    Ok(())
}

fn print_table(theta: f64, m: f64, pts: &[GlarePoint], model: &str) {
    println!("θ = {theta}°, m = {m}");
    println!(
        "{:>3} {:>3} {:>4} {:>9} {:>9} {:>9} {:>12} {:>12} {:>10} {:>7}",
        "p", "q", "k", "w", "τ [°]", "τ' [°]", "I∥", "I⊥", "relative", "visible"
    );
    let fmt_opt = |v: Option<f64>, width: usize| match v {
        Some(x) => format!("{x:>width$.4e}"),
        None => format!("{:>width$}", "—"),
    };
    for g in pts {
        let tp = g
            .tau_prime_deg
            .map(|t| format!("{t:>9.4}"))
            .unwrap_or_else(|| format!("{:>9}", "—"));
        let rel = if g.divergent {
            format!("{:>10}", "divergent")
        } else {
            fmt_opt(g.relative_intensity, 10)
        };
        println!(
            "{:>3} {:>3} {:>4} {:>9.5} {:>9.4} {} {} {} {} {:>7}",
            g.p,
            g.q,
            g.k,
            g.w,
            g.tau_deg,
            tp,
            fmt_opt(g.intensity_par, 12),
            fmt_opt(g.intensity_perp, 12),
            rel,
            if g.visible { "yes" } else { "no" }
        );
    }
    println!("model: {model}");
}

/// The wave-optics answer of `--wave`: JSON value and table lines.
struct WaveAnswer {
    json: Value,
    table: Vec<String>,
}

/// Highest order `--wave` images (one quadrature per order).
const WAVE_PMAX: u32 = glare::study::MAX_STUDY_ORDER as u32;

/// Per-order glare images at θ (the `study` machinery, one panel), ranked by their peak, and
/// where they disagree with the GO points `pts`.
fn wave_answer(args: &OrdersArgs, theta: f64, pts: &[GlarePoint]) -> Result<WaveAnswer> {
    let Some(wavelength) = args.wavelength else {
        bail!(GlareError::invalid(
            "wave",
            "--index",
            "--wave with --wavelength NM (the image needs the size parameter and m(λ))"
        ));
    };
    if args.pmax > WAVE_PMAX {
        bail!(GlareError::invalid(
            "pmax",
            args.pmax,
            format!("0..={WAVE_PMAX} with --wave (one image per order)")
        ));
    }
    let mut spec = glare::study::StudyFile::with_defaults("orders", wavelength, &[theta]);
    spec.diameter_mm = args.diameter_mm;
    spec.half_aperture_deg = args.half_aperture_deg;
    spec.medium = args.medium.medium.clone();
    spec.surrounding = args.medium.surrounding.clone();
    spec.temperature_c = args.medium.temperature;
    spec.orders = Vec::new();
    spec.attribution_orders = (0..=args.pmax as usize).collect();
    spec.visibility_threshold = args.threshold;
    let result = glare::study::run_study(&spec)?;
    let panel = &result.panels[0];
    let mut ranked: Vec<&glare::study::OrderResult> = panel.orders.iter().collect();
    ranked.sort_by(|a, b| b.peak_intensity.total_cmp(&a.peak_intensity));

    let mut differences = Vec::new();
    let mut orders_json = Vec::new();
    let mut table = vec![
        String::new(),
        format!(
            "wave optics: glare image (paper Eq. 4) per Debye order, {} mm drop, x = {:.1}, b/l = {}°, window {:.2}…{:.2}°",
            result.diameter_mm, result.x, result.half_aperture_deg, panel.window_deg.0, panel.window_deg.1
        ),
        format!(
            "{:>4} {:>3} {:>9} {:>12} {:>10} {:>7} {:>7}  {:<22} GO sweep of w over the window",
            "rank", "p", "peak w", "peak |A|²", "relative", "visible", "GO vis", "GO w at θ"
        ),
    ];
    for (rank, o) in ranked.iter().enumerate() {
        let go_here: Vec<&GlarePoint> = pts.iter().filter(|g| g.p as usize == o.p).collect();
        let go_visible = go_here.iter().any(|g| g.visible);
        let go_divergent = go_here.iter().any(|g| g.divergent);
        let nearest_go = go_here
            .iter()
            .map(|g| g.w)
            .min_by(|a, b| (a - o.peak_w).abs().total_cmp(&(b - o.peak_w).abs()));
        let note = difference(
            o,
            go_visible,
            go_divergent,
            nearest_go,
            go_here.is_empty(),
            theta,
        );
        if let Some(text) = &note {
            differences.push(text.clone());
        }
        let sweep: Vec<Value> =
            o.go.sweep_ranges
                .iter()
                .map(|&(a, b)| json!([a, b]))
                .collect();
        orders_json.push(json!({
            "p": o.p,
            "rank": rank + 1,
            "peak_w": common::finite("peak_w", o.peak_w)?,
            "peak_intensity": common::finite("peak_intensity", o.peak_intensity)?,
            "relative_peak": common::finite("relative_peak", o.relative_peak)?,
            "visible": o.visible,
            "peaks": o.peaks.iter().map(|&(w, i)| json!({"w": w, "intensity": i})).collect::<Vec<_>>(),
            "go_visible": go_visible,
            "go_divergent": go_divergent,
            "go_w": go_here.iter().map(|g| g.w).collect::<Vec<_>>(),
            "go_sweep_ranges": sweep,
            "rainbow_in_window_deg": opt_num(o.go.rainbow_in_window_deg),
            "quadrature_points": o.quadrature_points,
            "difference": note,
        }));
        let go_w: Vec<String> = go_here.iter().map(|g| format!("{:+.3}", g.w)).collect();
        let sweep_text: Vec<String> =
            o.go.sweep_ranges
                .iter()
                .map(|(a, b)| format!("{a:+.3}…{b:+.3}"))
                .collect();
        table.push(format!(
            "{:>4} {:>3} {:>+9.4} {:>12.4e} {:>10.3e} {:>7} {:>7}  {:<22} {}",
            rank + 1,
            o.p,
            o.peak_w,
            o.peak_intensity,
            o.relative_peak,
            if o.visible { "yes" } else { "no" },
            if go_visible { "yes" } else { "no" },
            if go_w.is_empty() {
                "—".to_string()
            } else {
                go_w.join(" ")
            },
            if sweep_text.is_empty() {
                "none".to_string()
            } else {
                sweep_text.join(", ")
            }
        ));
    }
    table.push(if differences.is_empty() {
        "GO and wave optics agree on the visible orders and their positions.".to_string()
    } else {
        "where GO and wave optics differ:".to_string()
    });
    table.extend(differences.iter().map(|d| format!("  - {d}")));
    let peaks: Vec<Value> = panel
        .peaks
        .iter()
        .map(|pk| json!({"w": pk.w, "intensity": pk.intensity, "relative": pk.relative, "p": pk.p}))
        .collect();
    let json = json!({
        "diameter_mm": result.diameter_mm,
        "wavelength_nm": result.wavelength_nm,
        "half_aperture_deg": result.half_aperture_deg,
        "x": result.x,
        "m_relative": result.m_relative,
        "window_deg": [panel.window_deg.0, panel.window_deg.1],
        "threshold": args.threshold,
        "orders": orders_json,
        "visible_orders": ranked.iter().filter(|o| o.visible).map(|o| o.p).collect::<Vec<_>>(),
        "peaks": peaks,
        "differences": differences,
        "quadrature_points": panel.quadrature_points,
        "error_estimate": panel.error_estimate,
        "relative_error_estimate": panel.relative_error_estimate,
        "model": format!(
            "van de Hulst–Wang glare image (paper Eq. 4) of each Debye order alone and of the total \
             (Lorenz–Mie, {} terms), unpolarized, w −1.2…1.2; an order is visible when its image \
             peak is ≥ threshold × the brightest order's; m = {}{:+}i from {}; quadrature tolerance \
             1e-6 of the total image's peak",
            result.mie_terms, result.m_relative[0], result.m_relative[1], result.index_model
        ),
        "elapsed_s": panel.elapsed_s,
    });
    Ok(WaveAnswer { json, table })
}

/// Why GO and the image disagree about order `o`, or None when they agree.
fn difference(
    o: &glare::study::OrderResult,
    go_visible: bool,
    go_divergent: bool,
    nearest_go: Option<f64>,
    no_go_ray: bool,
    theta: f64,
) -> Option<String> {
    let p = o.p;
    let rainbow = o.go.rainbow_in_window_deg;
    match (o.visible, go_visible) {
        (true, false) if no_go_ray && !o.go.sweep_ranges.is_empty() => Some(format!(
            "p = {p}: GO has no ray at θ = {theta}° itself, but the lens window reaches rays of \
             this order{}: the image shows it at w = {:+.3} ({:.2e} of the brightest)",
            rainbow
                .map(|r| format!(" beyond its rainbow at {r:.2}°"))
                .unwrap_or_default(),
            o.peak_w,
            o.relative_peak
        )),
        (true, false) if o.go.sweep_ranges.is_empty() => Some(format!(
            "p = {p}: no GO ray of this order reaches the lens, yet its image peaks at w = {:+.3} \
             ({:.2e} of the brightest; at the rim |w| ≈ 1: grazing rays and surface waves)",
            o.peak_w, o.relative_peak
        )),
        (true, false) => Some(format!(
            "p = {p}: GO calls it invisible at θ, the image shows it at w = {:+.3} ({:.2e} of the \
             brightest: the window collects brighter rays of this order{})",
            o.peak_w,
            o.relative_peak,
            rainbow
                .map(|r| format!(", near its rainbow at {r:.2}° inside the window"))
                .unwrap_or_default()
        )),
        (false, true) => Some(format!(
            "p = {p}: GO calls it visible{}, but its image peak is only {:.2e} of the brightest",
            if go_divergent {
                " (GO intensity divergent here)"
            } else {
                ""
            },
            o.relative_peak
        )),
        (true, true) => {
            let off = o.distance_to_sweep(o.peak_w);
            if let (Some(r), Some(w_go)) = (rainbow, nearest_go) {
                Some(format!(
                    "p = {p}: its rainbow at {r:.2}° lies in the lens window, where GO intensity \
                     diverges{}; the image is finite and peaks at w = {:+.3}, GO at θ puts the \
                     point at {w_go:+.3} (Δw = {:+.3}: the spot spans what the two branches sweep)",
                    if go_divergent {
                        " (flagged divergent at θ)"
                    } else {
                        ""
                    },
                    o.peak_w,
                    o.peak_w - w_go
                ))
            } else if off > 0.01 {
                Some(format!(
                    "p = {p}: the image peaks at w = {:+.3}, {off:.3} outside the range its GO \
                     points sweep over the window{}",
                    o.peak_w,
                    if o.peak_w.abs() > 0.98 {
                        " (the rim: grazing rays and surface waves)"
                    } else {
                        ""
                    }
                ))
            } else if go_divergent {
                Some(format!(
                    "p = {p}: GO intensity divergent at θ (caustic); the image is finite, peak at w = {:+.3}",
                    o.peak_w
                ))
            } else {
                None
            }
        }
        (false, false) => None,
    }
}
