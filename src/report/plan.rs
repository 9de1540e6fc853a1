//! A plan as Markdown: the steps (model, why, inputs, estimated seconds, accuracy), what is
//! skipped and why, the model each glare point needs, and the estimated total.

use crate::study::plan::{Plan, StepInputs};
use std::fmt::Write;

fn inputs_text(i: &StepInputs) -> String {
    let mut parts = Vec::new();
    if let Some((a, b)) = i.window_deg {
        parts.push(format!("θ {a:.2}…{b:.2}°"));
    }
    if !i.wavelengths_nm.is_empty() {
        let list: Vec<String> = i.wavelengths_nm.iter().map(|l| format!("{l:.0}")).collect();
        parts.push(format!("λ {} nm", list.join(", ")));
    }
    if let Some(x) = i.x {
        parts.push(format!("x {x:.0}"));
    }
    if let Some(n) = i.terms {
        parts.push(format!("{n} terms"));
    }
    if let Some(q) = i.quadrature_points {
        parts.push(format!("{q} quadrature points"));
    }
    if !i.orders.is_empty() {
        let list: Vec<String> = i.orders.iter().map(|p| p.to_string()).collect();
        parts.push(format!("p = {}", list.join(",")));
    }
    if let Some(a) = i.angles {
        parts.push(format!("{a} angles"));
    }
    parts.join("; ")
}

/// The plan as Markdown tables.
pub fn plan_markdown(plan: &Plan) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Plan: {}\n", plan.name);
    let _ = writeln!(s, "| step | model | why | inputs | est. s | accuracy |");
    let _ = writeln!(s, "|---|---|---|---|---:|---|");
    for st in &plan.steps {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.3} | {} |",
            st.name,
            st.model,
            st.reason,
            inputs_text(&st.inputs),
            st.estimated_s,
            st.accuracy
        );
    }
    if !plan.skipped.is_empty() {
        let _ = writeln!(s, "\n| skipped | why |\n|---|---|");
        for k in &plan.skipped {
            let _ = writeln!(s, "| {} | {} |", k.name, k.reason);
        }
    }
    if !plan.glare_point_models.is_empty() {
        let _ = writeln!(
            s,
            "\nModel per visible glare point (cheapest meeting {:.0e}, `glare::hierarchy::choose`):\n",
            crate::study::plan::HIERARCHY_TOLERANCE
        );
        let _ = writeln!(
            s,
            "| light | p | Θ [°] | model | error est. |\n|---|---:|---:|---|---:|"
        );
        for g in &plan.glare_point_models {
            let err = g.error.map_or("–".to_string(), |e| format!("{e:.1e}"));
            let flag = if g.meets_tolerance {
                ""
            } else {
                " (best available)"
            };
            let _ = writeln!(
                s,
                "| {} | {} | {:.2} | {}{flag} | {err} |",
                g.light,
                g.p,
                g.scattering_angle_deg,
                g.chosen.name()
            );
        }
    }
    let _ = writeln!(
        s,
        "\nEstimated total: {:.2} s ({} threads; estimates from the cost model measured on an \
         Intel Xeon @ 2.00GHz).",
        plan.estimated_total_s, plan.threads
    );
    s
}
