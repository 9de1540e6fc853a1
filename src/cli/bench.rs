//! `glare bench mie`: the Lorenz–Mie speed workloads (`glare::mie::bench`), the kernel's share of
//! the FMA peak measured in the same run, and peer ratios only from peer times measured beside
//! it (`references/bench_peers.py` writes them; `--peers FILE` or `--miepython-*-s` passes them).

use super::common::print_json;
use anyhow::Result;
use clap::{Args, Subcommand};
use glare::mie::bench::{self, BenchOptions, BenchReport, PeerTimes, Timing, Workloads};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub command: BenchCommand,
}

#[derive(Subcommand, Debug)]
pub enum BenchCommand {
    /// S1, S2 at 20,000 angles (80°…150°, x = 9942, m = 1.3317) and Q's for 1,000 sizes x ∈ [1, 1000].
    /// The kernel's instruction set follows GLARE_SIMD=avx512|avx2|portable if set.
    Mie(BenchMieArgs),
}

#[derive(Args, Debug)]
pub struct BenchMieArgs {
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Repetitions (after one warm-up run); the best wall time and the mean CPU time are reported.
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
    /// Run only one workload (for profiling): angles or sizes.
    #[arg(long, value_parser = ["all", "angles", "sizes"], default_value = "all")]
    pub workload: String,
    /// Seconds spent measuring the FMA peak (0: skip it).
    #[arg(long, default_value_t = 0.5)]
    pub peak_seconds: f64,
    /// Peer times written by references/bench_peers.py beside this run (same CPU, ≤ 1 h old).
    #[arg(long, conflicts_with_all = ["miepython_angles_s", "miepython_sizes_s"])]
    pub peers: Option<PathBuf>,
    /// miepython-JIT time for the 20,000 angles, measured by you beside this run (s).
    #[arg(long, allow_negative_numbers = true)]
    pub miepython_angles_s: Option<f64>,
    /// miepython-JIT time for the 1,000 sizes, measured by you beside this run (s).
    #[arg(long, allow_negative_numbers = true)]
    pub miepython_sizes_s: Option<f64>,
}

pub fn run(args: BenchArgs) -> Result<()> {
    match args.command {
        BenchCommand::Mie(a) => run_mie(a),
    }
}

fn run_mie(args: BenchMieArgs) -> Result<()> {
    if !(args.peak_seconds.is_finite() && args.peak_seconds >= 0.0) {
        return Err(glare::GlareError::invalid(
            "peak-seconds",
            args.peak_seconds,
            "seconds ≥ 0 (0 skips the FMA peak)",
        )
        .into());
    }
    let peers = match (&args.peers, args.miepython_angles_s, args.miepython_sizes_s) {
        (Some(path), _, _) => Some(PeerTimes::read(path)?),
        (None, None, None) => None,
        (None, a, s) => Some(PeerTimes::given(a, s)?),
    };
    let workloads = match args.workload.as_str() {
        "angles" => Workloads::Angles,
        "sizes" => Workloads::Sizes,
        _ => Workloads::All,
    };
    let report = bench::run(BenchOptions {
        workloads,
        repeat: args.repeat,
        peak_seconds: args.peak_seconds,
        peers,
    })?;
    if args.json {
        return print_json(&report);
    }
    print_table(&report);
    Ok(())
}

fn timing(t: &Timing) -> String {
    format!("{:.4} s (CPU {:.4} s/run)", t.best_wall_s, t.cpu_s_per_run)
}

fn print_table(r: &BenchReport) {
    println!(
        "Lorenz–Mie benchmark: {}, {} threads, kernel {}",
        r.cpu.as_deref().unwrap_or("unknown CPU"),
        r.model.threads,
        r.model.kernel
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
        println!(
            "  S1, S2 at {} angles, x = {} ({} terms)",
            a.angles, a.x, a.terms
        );
        println!(
            "    total        {}{}",
            timing(&a.total),
            ratio("angles20000")
        );
        println!("    coefficients {}", timing(&a.coefficients));
        println!(
            "    kernel       {}: {:.1} GFLOP/s, {:.1} GFLOP/s per busy core",
            timing(&a.kernel),
            a.kernel_gflops_wall,
            a.kernel_gflops_per_core
        );
    }
    if let Some(e) = &r.efficiency {
        println!(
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
        println!(
            "  Q's for {} sizes x ∈ [1, 1000]: {}{}",
            s.sizes,
            timing(&s.timing),
            ratio("sizes1000")
        );
    }
    match &r.peers {
        Some(p) => println!(
            "  peer times from {}{}",
            p.source,
            p.measured_utc
                .as_deref()
                .map_or(String::new(), |t| format!(", measured {t}"))
        ),
        None => println!(
            "  (no peer ratios: give --peers FILE written by references/bench_peers.py beside this run)"
        ),
    }
}
