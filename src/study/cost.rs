//! What a computation will cost before it runs: estimates in seconds from the hierarchy's cost
//! model ([`crate::hierarchy::COSTS`]) as a [`CostEstimate`] (what it assumes, and the cheaper
//! choices a refused budget names). Commands print the estimate first when it is above
//! [`crate::progress::ANNOUNCE_ABOVE_S`], then show progress.

use super::StudyFile;
use crate::error::Result;
use crate::glare::{initial_quadrature, ImageSetup, Lens};
use crate::hierarchy::{Model, COSTS};
use crate::scene::Media;
use crate::units::size_parameter;

pub use crate::progress::CostEstimate;

/// The cost of [`super::run_study`]: the Mie and Debye coefficients once, then per panel the
/// total image and one image per imaged order at the first quadrature rule (panels run in
/// parallel).
pub fn estimate_study(study: &StudyFile) -> Result<CostEstimate> {
    study.validate()?;
    let media = Media::resolve(&study.medium, &study.surrounding, &[study.temperature_c])?;
    let rel = media.relative_index(study.temperature_c, study.wavelength_nm)?;
    let x = size_parameter(study.diameter_mm, study.wavelength_nm, rel.n_surrounding.re)?;
    let w = study.w.grid()?;
    let threads = rayon::current_num_threads().max(1) as f64;
    let mut images = 0usize;
    let mut work = 0.0;
    let mut points_max = 0usize;
    for panel in &study.panel {
        let mut setup = ImageSetup::new(
            x,
            panel.theta0_deg,
            Lens::HalfAngleDeg(study.half_aperture_deg),
        );
        setup.w = w.clone();
        setup.tolerance = study.tolerance;
        let (_, points, _) = initial_quadrature(&setup)?;
        let shown = panel.orders.clone().unwrap_or_else(|| study.orders.clone());
        let orders = study.imaged_orders(&shown).len();
        let (mie_s, debye_s) = super::plan::image_seconds(x, points, orders);
        work += mie_s + debye_s;
        images += 1 + orders;
        points_max = points_max.max(points);
    }
    let coefficients = COSTS.seconds(Model::Mie, x, 0) + COSTS.seconds(Model::DebyeOrder, x, 0);
    Ok(CostEstimate {
        estimated_s: coefficients + work / threads,
        basis: format!(
            "{images} images of ≤ {points_max} angles × {} terms at x = {x:.0}; hierarchy::COSTS \
             on {threads} threads",
            crate::mie::wiscombe_terms(x)
        ),
        cheaper: vec![
            "fewer panels".into(),
            "fewer Debye orders (orders, attribution_orders)".into(),
            "a smaller lens (half_aperture_deg: cost ∝ aperture × x) or a looser tolerance".into(),
            "GO only (glare orders --theta θ) for where the glare points are".into(),
        ],
    })
}

/// What `glare mie` costs: the coefficients (`rule`'s terms, Wiscombe's N unless fixed) and the
/// amplitude sums at `angles` angles, spread over the kernel's threads.
pub fn estimate_mie(x: f64, angles: usize, rule: crate::mie::TermRule) -> Result<CostEstimate> {
    crate::error::require_positive("x", x)?;
    let terms = match rule {
        crate::mie::TermRule::Fixed(n) => n,
        _ => crate::mie::wiscombe_terms(x),
    };
    let threads = rayon::current_num_threads().max(1) as f64;
    Ok(CostEstimate {
        estimated_s: COSTS.series_seconds(Model::Mie, terms, angles, threads),
        basis: format!("{terms} terms at {angles} angles; hierarchy::COSTS on {threads} threads"),
        cheaper: vec![
            "fewer --angles (a coarser step or a narrower range)".into(),
            "a smaller x".into(),
        ],
    })
}

/// What `glare debye` costs: the Mie and Debye coefficients and one component sum per listed
/// order, the remainder and (with `split_p0`) the two halves of p = 0, at `angles` angles.
pub fn estimate_debye(
    x: f64,
    orders: &[usize],
    split_p0: bool,
    angles: usize,
) -> Result<CostEstimate> {
    crate::error::require_positive("x", x)?;
    let components = orders.len() + 1 + if split_p0 { 2 } else { 0 };
    let terms = crate::mie::wiscombe_terms(x);
    let threads = rayon::current_num_threads().max(1) as f64;
    let per_component = COSTS.series_seconds(Model::DebyeOrder, terms, angles, threads)
        - COSTS.series_seconds(Model::DebyeOrder, terms, 0, threads);
    Ok(CostEstimate {
        estimated_s: COSTS.series_seconds(Model::Mie, terms, 0, threads)
            + COSTS.series_seconds(Model::DebyeOrder, terms, 0, threads)
            + components as f64 * per_component,
        basis: format!(
            "{components} components × {angles} angles × {terms} terms; hierarchy::COSTS on \
             {threads} threads"
        ),
        cheaper: vec![
            "fewer --orders (the remainder holds the rest)".into(),
            "fewer --angles".into(),
            "a smaller x".into(),
        ],
    })
}
