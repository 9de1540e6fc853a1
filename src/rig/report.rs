//! The placement recommendation in words and as a Markdown section (used by `glare recommend`
//! and by the `glare run` report).

use super::placement::{LightPlacement, Recommendation, PAPER_EXPERIMENT_ELEVATION_DEG};
use std::fmt::Write as _;

fn opt(v: Option<f64>, digits: usize, unit: &str) -> String {
    v.map(|v| format!("{v:.digits$}{unit}"))
        .unwrap_or_else(|| "—".into())
}

/// The reasoning behind a recommendation, one paragraph per item, numbers from `rec`.
pub fn reasoning(rec: &Recommendation) -> Vec<String> {
    let mut out = Vec::new();
    let tol = rec.alignment_tolerance_deg;
    let Some(gr) = rec.receding_contact_angle_deg else {
        out.push(
            "A free sphere (no contact angle): every p = 0 point is on the drop at any \
             elevation, so nothing pushes the lights up, and the horizontal rig (Φ = 0) keeps \
             the two lateral p = 0 points farthest apart. Give droplet.contact_angle_deg and \
             droplet.receding_contact_angle_deg for a sessile drop."
                .to_string(),
        );
        return out;
    };
    for l in &rec.lights {
        out.push(light_reasoning(rec, l, gr, tol));
    }
    let Some(first) = rec.lights.iter().find(|l| l.elevation_min_deg.is_some()) else {
        return out;
    };
    let theta = first.scattering_angle_deg;
    let factor = 2.0 * (0.5 * theta.to_radians()).sin();
    let rule = 90.0 - gr;
    let phi_min = first.elevation_min_deg.unwrap_or(f64::NAN);
    let (direction, gap) = if phi_min > rule {
        ("underestimates", phi_min - rule)
    } else {
        ("overestimates", rule - phi_min)
    };
    out.push(format!(
        "The paper's rule Φ = 90° − γ_r = {rule:.0}° (section 4.1) takes the surface at the glare \
         point to face the light's elevation, i.e. the reflecting normal to rise as high as the \
         light (n_z = sin Φ). That holds only for a normal in the image plane, at a scattering \
         angle of 60°. The p = 0 normal bisects light and camera, so it leans toward the camera \
         and rises only to n_z = sin Φ / (2 sin(Θ/2)): at Θ = {theta:.2}° its sine is {factor:.3} \
         times smaller than the light's. At Φ = {rule:.0}° the {} p = 0 point leaves the drop once \
         the contact angle falls below {}, {} γ_r = {gr}°: the rule {direction} the elevation by \
         {gap:.1}°.",
        first.name,
        opt(first.paper_rule_min_contact_angle_deg, 1, "°"),
        if first
            .paper_rule_min_contact_angle_deg
            .is_some_and(|g| g > gr)
        {
            "above"
        } else {
            "below"
        },
    ));
    let checks: Vec<String> = rec
        .paper_checks
        .iter()
        .map(|c| {
            format!(
                "{:.0}° → {:.1}°{}",
                c.elevation_deg,
                c.min_contact_angle_deg,
                if c.p0_on_drop_receding == Some(true) {
                    " ✓"
                } else {
                    " ✗"
                }
            )
        })
        .collect();
    let first_pass = rec
        .paper_checks
        .iter()
        .find(|c| c.p0_on_drop_receding == Some(true));
    let at45 = rec
        .paper_checks
        .iter()
        .find(|c| c.elevation_deg == PAPER_EXPERIMENT_ELEVATION_DEG);
    let mut text = format!(
        "The paper's experiment kept θ = 95° and tried Φ = 0, 15, 30, 45 and 50° (section 3.3). \
         There the p = 0 point stays on the drop for contact angles down to (✓: down to γ_r = \
         {gr}°): {}.",
        checks.join(", ")
    );
    if let (Some(pass), Some(c45)) = (first_pass, at45) {
        let _ = write!(
            text,
            " {} is the first tested elevation that keeps the glare point on the drop through \
             the whole receding phase, which is why the experiment found {:.0}° best and saw no \
             further improvement above it: the exact bound Φ_min = {phi_min:.1}° (Θ = {theta:.2}°) \
             lies between the tested values.",
            if pass.elevation_deg == c45.elevation_deg {
                format!("{:.0}°", c45.elevation_deg)
            } else {
                format!("{:.0}° (not 45°)", pass.elevation_deg)
            },
            pass.elevation_deg
        );
        if let (Some(phi), Some(sep), Some(s45)) = (
            first.elevation_deg,
            first.separation_px,
            first
                .elevation_curve
                .iter()
                .find(|s| s.elevation_deg == PAPER_EXPERIMENT_ELEVATION_DEG)
                .and_then(|s| s.separation_px),
        ) {
            let _ = write!(
                text,
                " With the ±{tol}° alignment tolerance the recommendation is Φ = {phi:.1}°, and \
                 lowering the lights from 45° to it widens the separation of the lateral p = 0 \
                 points from {s45:.0} px to {sep:.0} px — the paper's trade-off: the lowest \
                 elevation at which the glare points are still there in every frame."
            );
        }
    }
    out.push(text);
    out
}

fn light_reasoning(rec: &Recommendation, l: &LightPlacement, gr: f64, tol: f64) -> String {
    let theta = l.scattering_angle_deg;
    let factor = 2.0 * (0.5 * theta.to_radians()).sin();
    let mut s = format!(
        "**{}** ({} nm, m = {:.5}): {}Θ = {theta:.2}°. Its p = 0 point sits at height \
         n_z = sin Φ / (2 sin(Θ/2)) = sin Φ / {factor:.4} on the sphere and is on the drop while \
         the contact angle is ≥ arccos n_z (never below Θ/2 = {:.2}°).",
        l.name,
        l.peak_nm,
        l.m_relative,
        if l.optimal {
            "optimal scattering angle (orders 3k coalesce with p = 0) "
        } else {
            ""
        },
        l.contact_angle_limit_deg
    );
    match (l.elevation_min_deg, l.elevation_deg, l.azimuth_deg) {
        (Some(min), Some(phi), Some(az)) => {
            let _ = write!(
                s,
                " Down to γ_r = {gr}° that needs Φ ≥ Φ_min = {min:.2}°; keeping the whole ±{tol}° \
                 box on the drop needs Φ = {phi:.2}°, where θ = {az:.2}° keeps Θ = {theta:.2}° \
                 (cos θ = cos Θ / cos Φ)."
            );
            if let Some(t) = &l.tolerance {
                let _ = write!(
                    s,
                    " In the box Θ spans {:.2}…{:.2}° and the point stays on the drop down to \
                     {:.2}°.",
                    t.scattering_angle_range_deg[0],
                    t.scattering_angle_range_deg[1],
                    t.worst_min_contact_angle_deg
                );
            }
            if let (Some(r), Some(px)) = (l.separation_radii, l.separation_px) {
                let zero = l
                    .elevation_curve
                    .first()
                    .and_then(|c| c.separation_px)
                    .map(|p| format!(" ({p:.0} px at Φ = 0)"))
                    .unwrap_or_default();
                let _ = write!(
                    s,
                    " The lateral p = 0 points are then {r:.3} radii = {px:.0} px apart{zero}."
                );
            }
        }
        _ => {
            for note in &l.notes {
                let _ = write!(s, " {note}.");
            }
        }
    }
    let _ = write!(
        s,
        " As the scene has it (θ = {}°, Φ = {}°, Θ = {:.2}°) the point is on the drop down to \
         {:.1}°{}.",
        l.current.azimuth_deg,
        l.current.elevation_deg,
        l.current.scattering_angle_deg,
        l.current.min_contact_angle_deg,
        if l.current.p0_on_drop_receding {
            format!(" (≤ γ_r = {gr}°: no frame without it)")
        } else {
            format!(" (> γ_r = {gr}°: frames with a receding contact line lose it)")
        }
    );
    let _ = rec;
    s
}

/// The placement section of a report: `heading` is the Markdown prefix of its title (`##`).
pub fn markdown(rec: &Recommendation, heading: &str, plots: &[String]) -> String {
    let mut md = String::new();
    let sub = format!("{heading}#");
    let _ = writeln!(md, "{heading} Placement of the lights in (θ, Φ)\n");
    let drop = match (rec.contact_angle_deg, rec.receding_contact_angle_deg) {
        (Some(g), Some(r)) => {
            format!("a sessile drop of contact angle γ = {g}° receding to γ_r = {r}°")
        }
        _ => "a free sphere".to_string(),
    };
    let _ = writeln!(
        md,
        "For {drop}, {} mm, alignment tolerance ±{}°; {}.\n",
        rec.diameter_mm, rec.alignment_tolerance_deg, rec.model
    );
    let _ = writeln!(
        md,
        "| light | side | Θ_opt | Φ_min | Φ recommended | θ recommended | separation | box: on the drop down to | as set: θ, Φ → on the drop down to |\n|---|---|---|---|---|---|---|---|---|"
    );
    for l in &rec.lights {
        let sep = match (l.separation_radii, l.separation_px) {
            (Some(r), Some(p)) => format!("{r:.3} radii = {p:.0} px"),
            (Some(r), None) => format!("{r:.3} radii"),
            _ => "—".into(),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {:.2}° | {} | **{}** | **{}** | {} | {} | {}°, {}° → {:.1}° |",
            l.name,
            l.side,
            l.scattering_angle_deg,
            opt(l.elevation_min_deg, 2, "°"),
            opt(l.elevation_deg, 2, "°"),
            opt(l.azimuth_deg, 2, "°"),
            sep,
            opt(
                l.tolerance.as_ref().map(|t| t.worst_min_contact_angle_deg),
                2,
                "°"
            ),
            l.current.azimuth_deg,
            l.current.elevation_deg,
            l.current.min_contact_angle_deg
        );
    }
    let _ = writeln!(md, "\n{sub} Why\n");
    for r in &rec.reasoning {
        let _ = writeln!(md, "- {r}");
    }
    if rec.paper_rule_elevation_deg.is_some() {
        let _ = writeln!(
            md,
            "\n{sub} The paper's elevations (θ = 95°)\n\n| Φ | Θ | on the drop down to | same, worst in ±{}° | down to γ_r? |\n|---|---|---|---|---|",
            rec.alignment_tolerance_deg
        );
        for c in &rec.paper_checks {
            let _ = writeln!(
                md,
                "| {}° | {:.2}° | {:.2}° | {:.2}° | {} |",
                c.elevation_deg,
                c.scattering_angle_deg,
                c.min_contact_angle_deg,
                c.worst_min_contact_angle_deg,
                match (c.p0_on_drop_receding, c.p0_on_drop_receding_in_box) {
                    (Some(true), Some(true)) => "yes, also in the box",
                    (Some(true), _) => "yes (not throughout the box)",
                    _ => "no",
                }
            );
        }
    }
    for l in &rec.lights {
        let Some(t) = &l.tolerance else {
            continue;
        };
        let _ = writeln!(
            md,
            "\n{sub} {}: alignment sensitivity at θ = {}, Φ = {} (box θ {:.2}…{:.2}°, Φ {:.2}…{:.2}°)\n",
            l.name,
            opt(l.azimuth_deg, 2, "°"),
            opt(l.elevation_deg, 2, "°"),
            t.azimuth_range_deg[0],
            t.azimuth_range_deg[1],
            t.elevation_range_deg[0],
            t.elevation_range_deg[1]
        );
        let _ = writeln!(
            md,
            "| p | q | k | (u, v) | ∂(u,v)/∂θ [px/°] | ∂(u,v)/∂Φ [px/°] | rel. intensity | ∂rel/∂θ [1/°] | ∂rel/∂Φ [1/°] | largest shift in box |\n|---|---|---|---|---|---|---|---|---|---|"
        );
        for (s, shift) in t.sensitivity.iter().zip(&t.max_shift_radii) {
            let pair = |v: Option<[f64; 2]>, r: [f64; 2]| match v {
                Some(v) => format!("({:+.2}, {:+.2})", v[0], v[1]),
                None => format!("({:+.4}, {:+.4}) radii", r[0], r[1]),
            };
            let shift_px = rec
                .px_per_radius
                .map(|k| format!("{:.1} px", shift * k))
                .unwrap_or_else(|| format!("{shift:.4} radii"));
            let _ = writeln!(
                md,
                "| {} | {:+} | {} | ({:+.4}, {:+.4}) | {} | {} | {} | {} | {} | {} |",
                s.p,
                s.q,
                s.k,
                s.uv[0],
                s.uv[1],
                pair(s.duv_dazimuth_px_per_deg, s.duv_dazimuth_per_deg),
                pair(s.duv_delevation_px_per_deg, s.duv_delevation_per_deg),
                if s.divergent {
                    "divergent (rainbow)".to_string()
                } else {
                    opt(s.relative_intensity, 3, "")
                },
                s.drelative_intensity_dazimuth_per_deg
                    .map(|v| format!("{v:+.2e}"))
                    .unwrap_or_else(|| "—".into()),
                s.drelative_intensity_delevation_per_deg
                    .map(|v| format!("{v:+.2e}"))
                    .unwrap_or_else(|| "—".into()),
                shift_px
            );
        }
        let extra: Vec<_> = t
            .appearing
            .iter()
            .filter(|a| !a.visible_at_centre)
            .collect();
        if extra.is_empty() {
            let _ = writeln!(
                md,
                "\nNo other order becomes visible anywhere in the box ({0} × {0} grid).",
                t.grid_points
            );
        } else {
            let _ = writeln!(
                md,
                "\nOrders that become visible inside the box ({0} × {0} grid):\n\n| p | q | k | share of the box | θ range | Φ range | (u, v) range | brightest (rel.) at θ, Φ |\n|---|---|---|---|---|---|---|---|",
                t.grid_points
            );
            for a in extra {
                let _ = writeln!(
                    md,
                    "| {} | {:+} | {} | {:.0}% | {:.2}…{:.2}° | {:.2}…{:.2}° | u {:+.3}…{:+.3}, v {:+.3}…{:+.3} | {} |",
                    a.p,
                    a.q,
                    a.k,
                    100.0 * a.fraction_of_box,
                    a.azimuth_range_deg[0],
                    a.azimuth_range_deg[1],
                    a.elevation_range_deg[0],
                    a.elevation_range_deg[1],
                    a.u_range[0],
                    a.u_range[1],
                    a.v_range[0],
                    a.v_range[1],
                    match (a.max_relative_intensity, a.brightest_at_deg) {
                        (Some(r), Some(at)) => format!("{r:.2e} at {:.2}°, {:.2}°", at[0], at[1]),
                        _ => "divergent (rainbow)".into(),
                    }
                );
            }
        }
    }
    if !plots.is_empty() {
        let _ = writeln!(md);
        for p in plots {
            let _ = writeln!(md, "![{p}]({p})\n");
        }
    }
    md
}
