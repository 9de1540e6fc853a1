//! Figures of the rig: what the camera sees (silhouette, contact line, glare points of every
//! light by order), and the separation/visibility trade-off against elevation.

use super::placement::{LightPlacement, Recommendation, PAPER_EXPERIMENT_ELEVATION_DEG};
use super::{DropStatus, RigGlarePoints};
use crate::error::Result;
use crate::geometry::SphericalCap;
use crate::plot::{
    render_grid, wavelength_rgb, Figure, ImageFormat, MarkerShape, Rgb, Series, SeriesStyle, VLine,
};
use std::f64::consts::PI;

/// One light's glare points for [`camera_view`].
#[derive(Debug, Clone, Copy)]
pub struct CameraView<'a> {
    pub label: &'a str,
    pub color: Rgb,
    pub points: &'a RigGlarePoints,
}

impl<'a> CameraView<'a> {
    /// A view coloured by the light's peak wavelength.
    pub fn new(label: &'a str, peak_nm: f64, points: &'a RigGlarePoints) -> Self {
        CameraView {
            label,
            color: wavelength_rgb(peak_nm),
            points,
        }
    }
}

const SUBSTRATE: Rgb = Rgb(120, 90, 60);
const OUTLINE: Rgb = Rgb(0, 0, 0);
const GUIDE: Rgb = Rgb(150, 150, 150);

/// The image plane (u, v) in drop radii as the camera sees it: the drop's silhouette, the
/// contact line and substrate of a sessile cap, the line v = cos γ_r above which a p = 0 point
/// survives the receding phase, each light's scattering-plane trace, and every glare point GO
/// calls bright enough — filled when on the drop, open when the cap or the substrate hides it —
/// coloured by light and shaped by order p.
pub fn camera_view(
    title: &str,
    views: &[CameraView],
    cap: Option<&SphericalCap>,
    receding_contact_angle_deg: Option<f64>,
) -> Figure {
    let mut fig = Figure::new(
        title,
        "u [drop radii] (camera's right →)",
        "v [drop radii] (up)",
    );
    // Room on the right for the legend.
    fig.size = (1300, 820);
    fig.equal_aspect = true;
    fig.x_range = Some((-1.3, 2.75));
    let z0 = cap.map_or(-1.0, SphericalCap::substrate_z);
    let lowest = views
        .iter()
        .flat_map(|v| v.points.glare_points.iter())
        .filter(|g| g.go_visible)
        .map(|g| g.uv[1])
        .fold(z0, f64::min);
    fig.y_range = Some((lowest.max(-1.0) - 0.2, 1.3));
    // Silhouette: the unit circle above the substrate plane, closed by the contact line.
    let start = z0.clamp(-1.0, 1.0).asin();
    // ≤ 200 vertices: the plot draws such lines 2 px wide.
    let n = 180;
    let mut outline: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let a = if cap.is_some() {
                start + (PI - 2.0 * start) * i as f64 / n as f64
            } else {
                2.0 * PI * i as f64 / n as f64
            };
            (a.cos(), a.sin())
        })
        .collect();
    if cap.is_some() {
        outline.push(outline[0]);
    }
    fig.series
        .push(Series::line("silhouette", outline, OUTLINE));
    if let Some(cap) = cap {
        let r = cap.contact_line_radius();
        fig.series.push(Series::line(
            "",
            vec![(-1.3, z0), (1.3, z0)],
            Rgb(200, 180, 160),
        ));
        fig.series.push(Series::line(
            format!("contact line, γ = {:.0}°", cap.contact_angle_deg()),
            vec![(-r, z0), (r, z0)],
            SUBSTRATE,
        ));
    }
    if let Some(gr) = receding_contact_angle_deg {
        let g = gr.to_radians();
        fig.series.push(Series::line(
            format!("v = cos γ_r ({gr:.0}°): p = 0 above it survives"),
            vec![(-g.sin(), g.cos()), (g.sin(), g.cos())],
            GUIDE,
        ));
    }
    for view in views {
        let e = view.points.trace;
        fig.series.push(Series::line(
            "",
            vec![(0.0, 0.0), (1.2 * e[0], 1.2 * e[1])],
            faded(view.color),
        ));
        let mut orders: Vec<u32> = view
            .points
            .glare_points
            .iter()
            .filter(|g| g.go_visible)
            .map(|g| g.go.p)
            .collect();
        orders.sort_unstable();
        orders.dedup();
        for p in orders {
            // Hidden ones first, so a visible point on top of a hidden one stays visible.
            for on_drop in [false, true] {
                let pts: Vec<(f64, f64)> = view
                    .points
                    .glare_points
                    .iter()
                    .filter(|g| g.go_visible && g.go.p == p)
                    .filter(|g| (g.status == DropStatus::OnDrop) == on_drop)
                    .map(|g| (g.uv[0], g.uv[1]))
                    .collect();
                if pts.is_empty() {
                    continue;
                }
                let label = if on_drop {
                    format!("{} p = {p}", view.label)
                } else {
                    format!("{} p = {p}, hidden (cap/substrate)", view.label)
                };
                let radius = if p == 0 { 7.0 } else { 6.0 };
                let count = pts.len();
                fig.series.push(Series {
                    label,
                    points: pts,
                    color: view.color,
                    style: SeriesStyle::Marker {
                        shape: MarkerShape::nth(p as usize),
                        filled: on_drop,
                    },
                    point_radii: Some(vec![radius; count]),
                });
            }
        }
    }
    fig
}

fn faded(c: Rgb) -> Rgb {
    let mix = |v: u8| ((u16::from(v) + 2 * 235) / 3) as u8;
    Rgb(mix(c.0), mix(c.1), mix(c.2))
}

/// Separation of the lateral p = 0 points (panel a) and their visibility — the lowest contact
/// angle that still holds them, nominal and worst over the ±tolerance box (panel b) — against
/// elevation, Θ kept at each light's target; Φ_min, the recommendation, the paper's rule and its
/// 45° marked.
pub fn elevation_figures(rec: &Recommendation) -> Vec<Figure> {
    let px = rec.px_per_radius.is_some();
    let mut sep = Figure::new(
        "a) separation of the two lateral p = 0 glare points (Θ kept at Θ_opt)",
        "elevation Φ [°]",
        if px {
            "separation [px]"
        } else {
            "separation [drop radii]"
        },
    );
    let mut vis = Figure::new(
        "b) visibility: lowest contact angle with the p = 0 point on the drop",
        "elevation Φ [°]",
        "contact angle [°]",
    );
    let [lo, hi] = rec.options.elevation_curve_deg;
    vis.x_range = Some((lo, hi + 0.2 * (hi - lo)));
    sep.x_range = vis.x_range;
    vis.y_range = Some((0.0, 100.0));
    let mut seen_pairs: Vec<(String, String)> = Vec::new();
    for l in &rec.lights {
        let color = wavelength_rgb(l.peak_nm);
        let pair = match &l.partner {
            Some(p) => {
                let key = if *p < l.name {
                    (p.clone(), l.name.clone())
                } else {
                    (l.name.clone(), p.clone())
                };
                if seen_pairs.contains(&key) {
                    None
                } else {
                    seen_pairs.push(key);
                    Some(format!("{}–{p} (Θ of {})", l.name, l.name))
                }
            }
            None => Some(format!("{} and its mirror", l.name)),
        };
        if let Some(label) = pair {
            let points = l
                .elevation_curve
                .iter()
                .filter_map(|s| {
                    let y = if px {
                        s.separation_px?
                    } else {
                        s.separation_radii
                    };
                    Some((s.elevation_deg, y))
                })
                .collect();
            sep.series.push(Series::line(label, points, color));
        }
        vis.series.push(Series::line(
            format!("{} nominal", l.name),
            l.elevation_curve
                .iter()
                .map(|s| (s.elevation_deg, s.min_contact_angle_deg))
                .collect(),
            color,
        ));
        vis.series.push(Series::line(
            format!("{} worst in ±{}°", l.name, rec.alignment_tolerance_deg),
            l.elevation_curve
                .iter()
                .map(|s| (s.elevation_deg, s.worst_min_contact_angle_deg))
                .collect(),
            faded(color),
        ));
        for (x, what) in [
            (l.elevation_min_deg, format!("{} Φ_min", l.name)),
            (l.elevation_deg, format!("{} Φ", l.name)),
        ] {
            // A line within 0.5° of one already drawn would only hide it and its label.
            if let Some(x) = x.filter(|x| sep.vlines.iter().all(|v| (v.x - x).abs() > 0.5)) {
                for fig in [&mut sep, &mut vis] {
                    fig.vlines.push(VLine {
                        x,
                        label: what.clone(),
                        color,
                    });
                }
            }
        }
    }
    for (g, what) in [
        (rec.receding_contact_angle_deg, "γ_r"),
        (rec.contact_angle_deg, "γ"),
    ] {
        if let Some(g) = g {
            vis.series.push(Series::line(
                format!("{what} = {g:.0}°"),
                vec![(lo, g), (hi, g)],
                if what == "γ" { SUBSTRATE } else { GUIDE },
            ));
        }
    }
    if let Some(rule) = rec.paper_rule_elevation_deg {
        for fig in [&mut sep, &mut vis] {
            fig.vlines.push(VLine {
                x: rule,
                label: "90° − γ_r".into(),
                color: GUIDE,
            });
        }
    }
    for fig in [&mut sep, &mut vis] {
        fig.vlines.push(VLine {
            x: PAPER_EXPERIMENT_ELEVATION_DEG,
            label: "paper 45°".into(),
            color: OUTLINE,
        });
    }
    vec![sep, vis]
}

/// What the camera sees for every light of a recommendation: (a) as the scene has the lights,
/// (b) at the recommended positions (when every light has one).
pub fn recommendation_views(rec: &Recommendation) -> Result<Vec<Figure>> {
    let cap = rec.contact_angle_deg.map(SphericalCap::new).transpose()?;
    let receding = rec.receding_contact_angle_deg;
    let set: Vec<CameraView> = rec
        .lights
        .iter()
        .map(|l| CameraView::new(&l.name, l.peak_nm, &l.current_glare_points))
        .collect();
    let positions = |pick: &dyn Fn(&LightPlacement) -> Option<(f64, f64)>| -> String {
        rec.lights
            .iter()
            .filter_map(|l| pick(l).map(|(t, p)| format!("{} θ = {t:.1}°, Φ = {p:.1}°", l.name)))
            .collect::<Vec<_>>()
            .join("; ")
    };
    let mut figures = vec![camera_view(
        &format!(
            "a) as set: {}",
            positions(&|l| Some((l.current.azimuth_deg, l.current.elevation_deg)))
        ),
        &set,
        cap.as_ref(),
        receding,
    )];
    let recommended: Option<Vec<CameraView>> = rec
        .lights
        .iter()
        .map(|l| {
            l.recommended_glare_points
                .as_ref()
                .map(|p| CameraView::new(&l.name, l.peak_nm, p))
        })
        .collect();
    if let Some(views) = recommended {
        figures.push(camera_view(
            &format!(
                "b) recommended: {}",
                positions(&|l| Some((l.azimuth_deg?, l.elevation_deg?)))
            ),
            &views,
            cap.as_ref(),
            receding,
        ));
    }
    Ok(figures)
}

/// The camera views of [`recommendation_views`], side by side, as PNG or SVG bytes.
pub fn render_recommendation_views(rec: &Recommendation, format: ImageFormat) -> Result<Vec<u8>> {
    let figures = recommendation_views(rec)?;
    let n = figures.len() as u32;
    render_grid(&figures, figures.len(), (1300 * n, 820), format)
}

/// The separation/visibility panels of [`elevation_figures`], side by side.
pub fn render_elevation_figures(rec: &Recommendation, format: ImageFormat) -> Result<Vec<u8>> {
    render_grid(&elevation_figures(rec), 2, (1800, 700), format)
}

/// The colour (as a wavelength) of glare points whose light has no wavelength (m given directly):
/// 550 nm, the middle of the visible band.
pub const NEUTRAL_COLOUR_NM: f64 = 550.0;

/// What the camera sees of one light (`glare orders --plot-uv`): [`camera_view`] titled with the
/// light's θ, Φ, side and scattering angle, coloured by `peak_nm` ([`NEUTRAL_COLOUR_NM`] when
/// None).
pub fn light_camera_view(
    points: &RigGlarePoints,
    peak_nm: Option<f64>,
    cap: Option<&SphericalCap>,
) -> Figure {
    let peak_nm = peak_nm.unwrap_or(NEUTRAL_COLOUR_NM);
    let light = &points.light;
    let title = format!(
        "camera view: θ = {}°, Φ = {}°, {} (Θ = {:.3}°)",
        light.azimuth_deg, light.elevation_deg, light.side, points.scattering_angle_deg
    );
    camera_view(
        &title,
        &[CameraView::new("light", peak_nm, points)],
        cap,
        None,
    )
}
