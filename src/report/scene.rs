//! The report of a computed scene (`glare run`): Markdown, JSON, plots and the terminal summary.

use super::{figures, file_stem, require_finite, Artifact};
use crate::error::Result;
use crate::go::GlarePoint;
use crate::plot::{self, ImageFormat};
use crate::rig::{self, DropStatus};
use crate::study::{self, SceneResult};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// The placement plots (separation/visibility against Φ; what the camera sees).
const PLACEMENT_PLOT: &str = "placement_elevation.png";
const CAMERA_VIEW_PLOT: &str = "camera_view.png";

/// Within this distance in w a glare point is inside the p = 0 spot (its width across a 3.6°
/// aperture is ≈ ±0.02, "a glare spot is not a point").
const MERGE_W: f64 = 0.02;

/// The visible glare points as `p3 w=+0.656` items; points inside the p = 0 spot or at a
/// rainbow say so.
pub fn visible_list(points: &[GlarePoint]) -> String {
    let p0: Vec<f64> = points.iter().filter(|g| g.p == 0).map(|g| g.w).collect();
    let list: Vec<String> = points
        .iter()
        .filter(|g| g.visible)
        .map(|g| {
            if g.p != 0 && p0.iter().any(|w0| (w0 - g.w).abs() < MERGE_W) {
                format!("p{} w={:+.3} (merged with p0)", g.p, g.w)
            } else if g.divergent {
                format!("p{} w={:+.3} (at rainbow)", g.p, g.w)
            } else {
                format!("p{} w={:+.3}", g.p, g.w)
            }
        })
        .collect();
    if list.is_empty() {
        "none".into()
    } else {
        list.join(", ")
    }
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map(|v| format!("{v:.digits$}"))
        .unwrap_or_else(|| "—".into())
}

/// The scene's plots (PNG): the orders map per light, the image panels per light (when images
/// were computed) and the rainbow dispersion.
pub fn scene_plots(result: &SceneResult) -> Result<Vec<Artifact>> {
    let mut out = Vec::new();
    let [start, stop, _] = result.scene.study.map_theta_deg;
    for r in &result.lights {
        let mut fig = figures::orders_map(r.m_relative, (start, stop), &r.map, &r.rainbows)?;
        fig.title = format!(
            "{} light, {} nm: glare points by order p (GO), m = {:.6}",
            r.light.name, r.light.peak_nm, r.m_relative
        );
        out.push(Artifact {
            name: format!("orders_map_{}.png", file_stem(&r.light.name)),
            bytes: plot::render(&fig, ImageFormat::Png)?,
        });
    }
    for r in &result.lights {
        let (Some(wave), Some(spec)) = (&r.wave, &r.wave_spec) else {
            continue;
        };
        let figures = study::figures(wave, spec);
        out.push(Artifact {
            name: format!("image_{}.png", file_stem(&r.light.name)),
            bytes: plot::render_grid(&figures, spec.columns, spec.plot_size, ImageFormat::Png)?,
        });
    }
    out.push(Artifact {
        name: PLACEMENT_PLOT.into(),
        bytes: rig::figures::render_elevation_figures(&result.placement, ImageFormat::Png)?,
    });
    out.push(Artifact {
        name: CAMERA_VIEW_PLOT.into(),
        bytes: rig::figures::render_recommendation_views(&result.placement, ImageFormat::Png)?,
    });
    let leds: Vec<(f64, String)> = result
        .lights
        .iter()
        .map(|r| {
            (
                r.light.peak_nm,
                format!("{} {} nm", r.light.name, r.light.peak_nm),
            )
        })
        .collect();
    let dispersion = figures::rainbow_dispersion(
        &result.rainbow_dispersion,
        &result.scene.droplet.medium,
        &result.scene.surrounding,
        &leds,
    );
    out.push(Artifact {
        name: "rainbow_dispersion.png".into(),
        bytes: plot::render_grid(&dispersion, 2, (1400, 600), ImageFormat::Png)?,
    });
    Ok(out)
}

fn model_string(result: &SceneResult) -> String {
    let o = &result.go_options;
    let index = result
        .lights
        .first()
        .map(|l| l.model.as_str())
        .unwrap_or("");
    let mut model = format!(
        "geometrical optics by Debye order, pmax = {}, threshold = {}, divergence tolerance = {}°; index: {}",
        o.pmax, o.threshold, o.divergence_tolerance_deg, index
    );
    if let Some(wave) = result.lights.iter().find_map(|l| l.wave.as_ref()) {
        let _ = write!(
            model,
            "; images: van de Hulst–Wang glare image (paper Eq. 4) of Lorenz–Mie ({} terms at {} nm) \
             and Debye orders, half-aperture {}°",
            wave.mie_terms, wave.wavelength_nm, wave.half_aperture_deg
        );
    }
    model
}

/// report.json: the typed result with the plots' names and the model string. Refuses a NaN.
pub fn scene_json(result: &SceneResult, plots: &[String]) -> Result<Value> {
    require_finite(result, "scene result")?;
    let mut v =
        serde_json::to_value(result).map_err(|e| crate::GlareError::serialize("report.json", e))?;
    v["plots"] = json!(plots);
    v["model"] = json!(model_string(result));
    Ok(v)
}

/// report.md.
pub fn scene_markdown(result: &SceneResult, plots: &[String]) -> String {
    let scene = &result.scene;
    let results = &result.lights;
    let options = &result.go_options;
    let tolerance = result.alignment_tolerance_deg;
    let mut md = String::new();
    let _ = writeln!(md, "# glare report: {}\n", scene.name);
    let _ = writeln!(
        md,
        "glare {} · geometrical optics by Debye order p ≤ {} (paper Eqs. 1–3; intensity = Fresnel \
         factors × divergence factor, van de Hulst 1981 §12.3) · visible: relative intensity ≥ {} · \
         divergent within {}° of a rainbow or 0°/180° · computed in {:.2} s\n",
        env!("CARGO_PKG_VERSION"),
        options.pmax,
        options.threshold,
        options.divergence_tolerance_deg,
        result.elapsed_s
    );
    let _ = writeln!(md, "## Scene\n");
    let _ = writeln!(
        md,
        "{} mm {} drop in {} at {} °C; camera half-aperture {}°; backlight {} {} nm.\n",
        scene.droplet.diameter_mm,
        scene.droplet.medium,
        scene.surrounding,
        scene.temperature_c,
        scene.camera.half_aperture_deg,
        scene.backlight.name,
        scene.backlight.peak_nm
    );
    let _ = writeln!(
        md,
        "| light | λ peak (vacuum) | FWHM | azimuth θ | elevation Φ | side | scattering angle Θ | n drop | n surrounding | m | x |\n|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in results {
        let _ = writeln!(
            md,
            "| {} | {} nm | {} nm | {}° | {}° | {} | {:.2}° | {:.7} | {:.8} | {:.7} | {:.1} |",
            r.light.name,
            r.light.peak_nm,
            r.light.fwhm_nm,
            r.light.azimuth_deg,
            r.light.elevation_deg,
            r.light.side,
            r.scattering_angle_deg,
            r.n_particle,
            r.n_surrounding,
            r.m_relative,
            r.x
        );
    }
    if let Some(first) = results.first() {
        let _ = writeln!(md, "\nIndex models: {}\n", first.model);
    }

    match (
        scene.droplet.contact_angle_deg,
        scene.droplet.receding_contact_angle_deg,
    ) {
        (Some(g), r) => {
            let _ = writeln!(
                md,
                "Sessile drop on a horizontal substrate: contact angle γ = {g}°, receding to γ_r = {}°.\n",
                r.unwrap_or(g)
            );
        }
        (None, _) => {
            let _ = writeln!(md, "Free sphere (no contact angle).\n");
        }
    }
    let placement_plots: Vec<String> = plots
        .iter()
        .filter(|p| [PLACEMENT_PLOT, CAMERA_VIEW_PLOT].contains(&p.as_str()))
        .cloned()
        .collect();
    md.push_str(&rig::report::markdown(
        &result.placement,
        "##",
        &placement_plots,
    ));
    let _ = writeln!(
        md,
        "\n### Orders around the optimal scattering angle (Θ_opt ± {tolerance}°, free sphere)\n"
    );
    for r in results {
        match r.optimal_azimuth_deg {
            Some(opt) => {
                let _ = writeln!(
                    md,
                    "- **{}** ({} nm): Θ_opt = {:.2}°, where the p = 3 ray runs an equilateral \
                     triangle and orders 3k coalesce with p = 0: one clean glare point per side.",
                    r.light.name, r.light.peak_nm, opt
                );
                for at in &r.placement {
                    let _ = writeln!(
                        md,
                        "  - at Θ = {:.2}°: visible {}",
                        at.theta_deg,
                        visible_list(&at.glare_points)
                    );
                }
            }
            None => {
                let _ = writeln!(
                    md,
                    "- **{}**: no optimal scattering angle (m = {:.5} outside 0 < m < 2).",
                    r.light.name, r.m_relative
                );
            }
        }
    }
    if results.len() >= 2 {
        if let (Some(a), Some(b)) = (
            results[0].optimal_azimuth_deg,
            results[1].optimal_azimuth_deg,
        ) {
            let _ = writeln!(
                md,
                "\nThe colour difference of the optimal scattering angle ({} − {}) is {:.2}°, small \
                 against the rig's ±{} alignment tolerance (paper section 4.1).",
                results[0].light.name, results[1].light.name, a - b, tolerance
            );
        }
    }

    let _ = writeln!(md, "\n## Rainbows, edge ray and limits\n");
    let mut header = "| p |".to_string();
    let mut rule = "|---|".to_string();
    for r in results {
        let _ = write!(header, " {0} θ | {0} w |", r.light.name);
        rule.push_str("---|---|");
    }
    let _ = writeln!(md, "{header}\n{rule}");
    for p in 2..=options.pmax {
        let mut row = format!("| {p} |");
        for r in results {
            match r.rainbows.iter().find(|rb| rb.p == p) {
                Some(rb) => {
                    let _ = write!(row, " {:.2}° | {:+.4} |", rb.theta_deg, rb.w);
                }
                None => row.push_str(" — | — |"),
            }
        }
        let _ = writeln!(md, "{row}");
    }
    let _ = writeln!(md);
    for r in results {
        let _ = writeln!(
            md,
            "- {}: p = 1 edge ray θ < {}°, optimal azimuth {}°{}",
            r.light.name,
            fmt_opt(r.edge_ray_p1_deg, 2),
            fmt_opt(r.optimal_azimuth_deg, 2),
            r.critical_scattering_angle_deg
                .map(|c| format!(", critical scattering angle {c:.2}°"))
                .unwrap_or_default()
        );
    }

    let _ = writeln!(md, "\n## Dispersion across each LED band (peak ± FWHM/2)\n");
    let _ = writeln!(
        md,
        "| light | band | p=2 rainbow | p=3 rainbow | p=1 edge | optimal azimuth |\n|---|---|---|---|---|---|"
    );
    let span = |v: Option<[f64; 2]>| {
        v.map(|[a, b]| format!("{a:.2}…{b:.2}° (Δ {:.2}°)", (a - b).abs()))
            .unwrap_or_else(|| "—".into())
    };
    for r in results {
        let rb = |p: u32| {
            span(
                r.band
                    .rainbows
                    .iter()
                    .find(|b| b.p == p)
                    .map(|b| b.theta_deg),
            )
        };
        let _ = writeln!(
            md,
            "| {} | {:.0}–{:.0} nm | {} | {} | {} | {} |",
            r.light.name,
            r.band.wavelengths_nm[0],
            r.band.wavelengths_nm[1],
            rb(2),
            rb(3),
            span(r.band.edge_ray_p1_deg),
            span(r.band.optimal_azimuth_deg)
        );
    }

    if scene.outputs.glare_points {
        let _ = writeln!(md, "\n## Glare points of each light as set\n");
        for r in results {
            let _ = writeln!(
                md,
                "### {} at θ = {}°, Φ = {}°, {} (Θ = {:.2}°)\n\n| p | q | k | w | (u, v) | τ [°] | τ' [°] | rel. intensity | on the drop | visible |\n|---|---|---|---|---|---|---|---|---|---|",
                r.light.name,
                r.light.azimuth_deg,
                r.light.elevation_deg,
                r.light.side,
                r.scattering_angle_deg
            );
            for placed in &r.image_plane.glare_points {
                let g = &placed.go;
                let rel = if g.divergent {
                    "divergent (rainbow)".to_string()
                } else {
                    g.relative_intensity
                        .map(|v| format!("{v:.3e}"))
                        .unwrap_or_else(|| "—".into())
                };
                let _ = writeln!(
                    md,
                    "| {} | {:+} | {} | {:+.4} | ({:+.4}, {:+.4}) | {:.3} | {} | {} | {} | {} |",
                    g.p,
                    g.q,
                    g.k,
                    g.w,
                    placed.uv[0],
                    placed.uv[1],
                    g.tau_deg,
                    fmt_opt(g.tau_prime_deg, 3),
                    rel,
                    match placed.status {
                        DropStatus::OnDrop => "yes",
                        DropStatus::OffCap => "no: below the contact line",
                        DropStatus::Substrate => "no: meets the substrate",
                    },
                    if g.visible { "yes" } else { "no" }
                );
            }
            let _ = writeln!(md);
        }
    }

    let _ = writeln!(
        md,
        "## Which orders appear where (the paper's azimuth sweep, Figs. 8–10: Φ = 0, a free sphere)\n"
    );
    let mut header = "| θ |".to_string();
    let mut rule = "|---|".to_string();
    for r in results {
        let _ = write!(header, " {} |", r.light.name);
        rule.push_str("---|");
    }
    let _ = writeln!(md, "{header}\n{rule}");
    for (i, &theta) in scene.study.theta_sweep_deg.iter().enumerate() {
        let mut row = format!("| {theta}° |");
        for r in results {
            let _ = write!(row, " {} |", visible_list(&r.sweep[i].glare_points));
        }
        let _ = writeln!(md, "{row}");
    }
    if results.iter().any(|r| r.wave.is_some()) {
        wave_section(&mut md, result);
    } else {
        let _ = writeln!(
            md,
            "\nNo wave-optics images: the scene's `[outputs]` has `images = false` (no Mie, \
             Debye or image step was run)."
        );
    }
    let _ = writeln!(md, "\n## Plots\n");
    for p in plots.iter().filter(|p| !placement_plots.contains(p)) {
        let _ = writeln!(md, "![{p}]({p})\n");
    }
    md
}

fn wave_section(md: &mut String, result: &SceneResult) {
    let _ = writeln!(
        md,
        "\n## Wave optics: the glare-point image through the lens (paper Eq. 4)\n\n\
         Lorenz–Mie image |A(w)|² (unpolarized) for the camera's half-aperture of {}°, peaks \
         attributed to the Debye order whose own image dominates there; orders whose image \
         peak reaches ≥ the visibility threshold of the brightest are visible.\n",
        result.scene.camera.half_aperture_deg
    );
    for r in &result.lights {
        let Some(wave) = &r.wave else { continue };
        for panel in &wave.panels {
            let visible: Vec<String> = panel
                .orders
                .iter()
                .filter(|o| o.visible)
                .map(|o| {
                    format!(
                        "p{} (peak w={:+.3}, {:.1e})",
                        o.p, o.peak_w, o.relative_peak
                    )
                })
                .collect();
            let peaks: Vec<String> = panel
                .peaks
                .iter()
                .filter(|pk| pk.relative >= 0.01)
                .map(|pk| match pk.p {
                    Some(p) => format!("w={:+.3} p{p} ({:.1e})", pk.w, pk.relative),
                    None => format!("w={:+.3} other ({:.1e})", pk.w, pk.relative),
                })
                .collect();
            let _ = writeln!(
                md,
                "- **{}** at θ0 = {:.2}° (x = {:.0}, {} Mie terms, {} quadrature points, error estimate {:.1e} of the peak): \
                 visible orders {}; peaks ≥ 1% of the brightest: {}",
                r.light.name,
                panel.theta0_deg,
                wave.x,
                wave.mie_terms,
                panel.quadrature_points,
                panel.relative_error_estimate,
                if visible.is_empty() { "none".into() } else { visible.join(", ") },
                if peaks.is_empty() { "none".into() } else { peaks.join(", ") }
            );
        }
    }
}

/// The terminal summary of `glare run`: rainbows per light and the visible points of the sweep.
pub fn scene_summary(result: &SceneResult) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{}", result.scene.name);
    let _ = writeln!(
        out,
        "{:<8} {:>7} {:>10} {:>9} {:>10} {:>10} {:>10} {:>10}",
        "light", "λ [nm]", "m", "x", "p=2 bow", "p=3 bow", "p=1 edge", "θ_opt"
    );
    for r in &result.lights {
        let bow = |p: u32| {
            r.rainbows
                .iter()
                .find(|rb| rb.p == p)
                .map(|rb| format!("{:.2}°", rb.theta_deg))
                .unwrap_or_else(|| "—".into())
        };
        let _ = writeln!(
            out,
            "{:<8} {:>7} {:>10.6} {:>9.1} {:>10} {:>10} {:>10} {:>10}",
            r.light.name,
            r.light.peak_nm,
            r.m_relative,
            r.x,
            bow(2),
            bow(3),
            fmt_opt(r.edge_ray_p1_deg, 2) + "°",
            fmt_opt(r.optimal_azimuth_deg, 2) + "°"
        );
    }
    let rec = &result.placement;
    let _ = writeln!(
        out,
        "\nplacement ({}, ±{}°):",
        match (rec.contact_angle_deg, rec.receding_contact_angle_deg) {
            (Some(g), Some(r)) => format!("sessile drop γ = {g}°, γ_r = {r}°"),
            _ => "free sphere".to_string(),
        },
        rec.alignment_tolerance_deg
    );
    for l in &rec.lights {
        let _ = writeln!(
            out,
            "  {:<6} Θ_opt {:.2}°  Φ_min {}  recommended θ = {}, Φ = {}  separation {}  (as set: on the drop down to {:.1}°)",
            l.name,
            l.scattering_angle_deg,
            fmt_opt(l.elevation_min_deg, 2) + "°",
            fmt_opt(l.azimuth_deg, 2) + "°",
            fmt_opt(l.elevation_deg, 2) + "°",
            fmt_opt(l.separation_px, 0) + " px",
            l.current.min_contact_angle_deg
        );
    }
    let _ = writeln!(
        out,
        "\nvisible glare points (GO, Φ = 0, free sphere) over the azimuth sweep:"
    );
    for (i, theta) in result.scene.study.theta_sweep_deg.iter().enumerate() {
        for r in &result.lights {
            let _ = writeln!(
                out,
                "  θ = {:>6.1}°  {:<6} {}",
                theta,
                r.light.name,
                visible_list(&r.sweep[i].glare_points)
            );
        }
    }
    out
}

/// What [`write_scene_report`] wrote.
#[derive(Debug, Clone)]
pub struct WrittenReport {
    /// Plot file names inside the directory.
    pub plots: Vec<String>,
    /// The content of report.json.
    pub json: Value,
    pub markdown_path: std::path::PathBuf,
}

/// Writes the plots, report.json and report.md of `result` into `dir` (each file atomically).
/// `elapsed_s` of the result is set to the time since `started`, plots included.
pub fn write_scene_report(
    dir: &std::path::Path,
    result: &mut SceneResult,
    started: std::time::Instant,
) -> Result<WrittenReport> {
    std::fs::create_dir_all(dir).map_err(|e| crate::GlareError::Io {
        path: dir.display().to_string(),
        message: format!("creating the output directory: {e}"),
    })?;
    let mut plots = Vec::new();
    if result.scene.outputs.plots {
        for artifact in scene_plots(result)? {
            super::write_atomic(&dir.join(&artifact.name), &artifact.bytes)?;
            plots.push(artifact.name);
        }
    }
    result.elapsed_s = started.elapsed().as_secs_f64();
    let json = scene_json(result, &plots)?;
    let text = serde_json::to_string_pretty(&json)
        .map_err(|e| crate::GlareError::serialize("report.json", e))?;
    super::write_atomic(&dir.join("report.json"), text.as_bytes())?;
    let markdown_path = dir.join("report.md");
    super::write_atomic(&markdown_path, scene_markdown(result, &plots).as_bytes())?;
    Ok(WrittenReport {
        plots,
        json,
        markdown_path,
    })
}
