//! The table of `glare dispersion`: how n, the rainbows, the p = 1 edge and the optimal azimuth
//! spread over an LED's band (paper section 4.3), against the paper's p = 1 bound. The typed
//! result and its JSON are [`crate::spectrum::DispersionReport`].

use crate::error::Result;
use crate::scene::{input::MediaChoice, Media};
use crate::spectrum::{band_dispersion, DispersionReport, Spread};
use std::fmt::Write as _;

impl DispersionReport {
    /// The dispersion of `media` over `band_nm` (chosen by `band_definition`, from the file
    /// `spectrum` if any) up to rainbow order `pmax` at `samples` wavelengths, timed.
    pub fn compute(
        media: &MediaChoice,
        band_nm: (f64, f64),
        band_definition: String,
        spectrum: Option<String>,
        pmax: u32,
        samples: usize,
    ) -> Result<DispersionReport> {
        let start = std::time::Instant::now();
        let t = media.temperature_c;
        let resolved = Media::resolve(&media.medium, &media.surrounding, &[t])?;
        let (particle, surrounding) = resolved.models(t)?;
        let d = band_dispersion(particle, surrounding, band_nm, pmax, samples)?;
        let elapsed_s = start.elapsed().as_secs_f64();
        Ok(DispersionReport::new(
            d,
            band_definition,
            spectrum,
            elapsed_s,
        ))
    }
}

/// Each quantity at the two band ends and its spread, for `medium` in `surrounding`.
pub fn dispersion_table(r: &DispersionReport, medium: &str, surrounding: &str) -> String {
    let d = &r.dispersion;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "band {:.2}–{:.2} nm ({}), {medium} in {surrounding}",
        d.band_nm.0, d.band_nm.1, r.band_definition
    );
    let _ = writeln!(
        out,
        "{:<26} {:>12} {:>12} {:>12}",
        "quantity", "at λ_lo", "at λ_hi", "spread"
    );
    let mut row = |name: &str, s: &Spread, digits: usize| {
        let _ = writeln!(
            out,
            "{:<26} {:>12.digits$} {:>12.digits$} {:>12.digits$}",
            name, s.at_lo, s.at_hi, s.spread
        );
    };
    row("n (particle)", &d.n_particle, 7);
    row("n (surrounding)", &d.n_surrounding, 8);
    row("m", &d.m, 7);
    for rb in &d.rainbows_deg {
        row(&format!("p = {} rainbow [°]", rb.p), &rb.theta_deg, 4);
    }
    row("p = 1 edge ray [°]", &d.edge_ray_p1_deg, 4);
    if let Some(o) = &d.optimal_azimuth_deg {
        row("optimal azimuth [°]", o, 4);
    }
    let _ = writeln!(
        out,
        "p = 1 maximum angular dispersion: {:.4}° (at grazing angle τ = {:.2}°); paper bound < \
         {}°: {}",
        d.p1_max_angular_dispersion_deg,
        d.p1_max_dispersion_tau_deg,
        r.paper_bound_p1_deg,
        if r.within_paper_bound { "yes" } else { "NO" }
    );
    let _ = writeln!(out, "model: {}  ({:.3} s)", r.model, r.elapsed_s);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::medium::model_by_name;

    fn report(band: (f64, f64)) -> DispersionReport {
        let water = model_by_name("water-iapws", 20.0).unwrap();
        let air = model_by_name("air", 20.0).unwrap();
        let d = crate::spectrum::band_dispersion(
            water.as_ref(),
            air.as_ref(),
            band,
            crate::spectrum::DEFAULT_PMAX,
            21,
        )
        .unwrap();
        DispersionReport::new(d, "peak ± FWHM/2".into(), None, 0.125)
    }

    #[test]
    fn a_red_led_band_is_within_the_paper_bound_and_blue_to_red_is_not() {
        // paper section 4.3: below 0.25° for its LEDs (red 632 nm, FWHM ≈ 17 nm)
        let t = dispersion_table(&report((623.5, 640.5)), "water-iapws", "air");
        assert!(t.starts_with("band 623.50–640.50 nm (peak ± FWHM/2), water-iapws in air\n"));
        assert!(
            t.contains("paper bound < 0.25°: yes") && t.contains("p = 2 rainbow [°]"),
            "{t}"
        );
        assert!(
            t.contains("at 21 wavelengths across the band  (0.125 s)"),
            "{t}"
        );
        let t = dispersion_table(&report((450.0, 650.0)), "water-iapws", "air");
        assert!(t.contains("paper bound < 0.25°: NO"), "{t}");
    }
}
