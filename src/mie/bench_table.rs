//! What `glare bench mie` presents: its options validated and parsed, and the report's table.

use super::bench::{BenchOptions, BenchReport, PeerTimes, Timing, Workloads};
use crate::error::{GlareError, Result};
use std::fmt::Write as _;
use std::path::Path;

impl Workloads {
    /// `all`, `angles` or `sizes`.
    pub fn parse(field: &str, text: &str) -> Result<Self> {
        match text {
            "all" => Ok(Workloads::All),
            "angles" => Ok(Workloads::Angles),
            "sizes" => Ok(Workloads::Sizes),
            _ => Err(GlareError::invalid(field, text, "all, angles or sizes")),
        }
    }
}

impl PeerTimes {
    /// The peer times of a file written by references/bench_peers.py, or the two given
    /// times, or none.
    pub fn choose(
        file: Option<&Path>,
        angles_s: Option<f64>,
        sizes_s: Option<f64>,
    ) -> Result<Option<Self>> {
        match (file, angles_s, sizes_s) {
            (Some(path), _, _) => Ok(Some(Self::read(path)?)),
            (None, None, None) => Ok(None),
            (None, a, s) => Ok(Some(Self::given(a, s)?)),
        }
    }
}

impl BenchOptions {
    /// Refuses a negative or non-finite FMA-peak time (`--peak-seconds`).
    pub fn validate(&self) -> Result<()> {
        if !(self.peak_seconds.is_finite() && self.peak_seconds >= 0.0) {
            return Err(GlareError::invalid(
                "peak-seconds",
                self.peak_seconds,
                "seconds ≥ 0 (0 skips the FMA peak)",
            ));
        }
        Ok(())
    }
}

fn timing(t: &Timing) -> String {
    format!("{:.4} s (CPU {:.4} s/run)", t.best_wall_s, t.cpu_s_per_run)
}

impl BenchReport {
    /// The report as text: CPU, threads and kernel; per workload the best wall and mean CPU
    /// time, the kernel's GFLOP/s and share of the FMA peak; the peer ratios (only from peer
    /// times measured beside this run).
    pub fn table(&self) -> String {
        let r = self;
        let mut out = String::new();
        let cpu = r.cpu.as_deref().unwrap_or("unknown CPU");
        let _ = writeln!(
            out,
            "Lorenz–Mie benchmark: {cpu}, {} threads, kernel {}",
            r.model.threads, r.model.kernel
        );
        let ratio = |workload: &str| {
            r.ratios
                .iter()
                .find(|q| q.workload == workload)
                .map_or(String::new(), |q| {
                    format!("  → {:.1}× {} ({:.3} s)", q.ratio, q.peer, q.peer_s)
                })
        };
        if let Some(a) = &r.angles {
            let _ = writeln!(
                out,
                "  S1, S2 at {} angles, x = {} ({} terms)",
                a.angles, a.x, a.terms
            );
            let total = timing(&a.total);
            let _ = writeln!(out, "    total        {total}{}", ratio("angles20000"));
            let _ = writeln!(out, "    coefficients {}", timing(&a.coefficients));
            let _ = writeln!(
                out,
                "    kernel       {}: {:.1} GFLOP/s, {:.1} GFLOP/s per busy core",
                timing(&a.kernel),
                a.kernel_gflops_wall,
                a.kernel_gflops_per_core
            );
        }
        if let Some(e) = &r.efficiency {
            let _ = writeln!(
                out,
                "    FMA peak ({}, 1 thread, measured now): {:.1} GFLOP/s at {:.2} GHz \
                 ({:.2} FMA/cycle × {} lanes × 2) → kernel at {:.0} % of peak",
                e.isa,
                e.peak.gflops,
                e.peak.clock_ghz,
                e.peak.fma_per_cycle,
                e.peak.lanes,
                100.0 * e.fraction_of_peak
            );
        }
        if let Some(s) = &r.sizes {
            let _ = writeln!(
                out,
                "  Q's for {} sizes x ∈ [1, 1000]: {}{}",
                s.sizes,
                timing(&s.timing),
                ratio("sizes1000")
            );
        }
        let _ = match &r.peers {
            Some(p) => writeln!(
                out,
                "  peer times from {}{}",
                p.source,
                p.measured_utc
                    .as_deref()
                    .map_or(String::new(), |t| format!(", measured {t}"))
            ),
            None => writeln!(
                out,
                "  (no peer ratios: give --peers FILE written by references/bench_peers.py beside this run)"
            ),
        };
        out
    }
}
