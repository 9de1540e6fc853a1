//! `glare bench mie`: the Lorenz–Mie speed workloads (`glare::mie::bench`), the kernel's share of
//! the FMA peak measured in the same run, and peer ratios only from peer times measured beside
//! it (`references/bench_peers.py` writes them; `--peers FILE` or `--miepython-*-s` passes them).

use super::common::print_json;
use anyhow::Result;
use clap::{Args, Subcommand};
use glare::mie::bench::{self, BenchOptions, PeerTimes, Workloads};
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
    let options = BenchOptions {
        workloads: Workloads::parse("--workload", &args.workload)?,
        repeat: args.repeat,
        peak_seconds: args.peak_seconds,
        peers: PeerTimes::choose(
            args.peers.as_deref(),
            args.miepython_angles_s,
            args.miepython_sizes_s,
        )?,
    };
    options.validate()?;
    let report = bench::run(options)?;
    if args.json {
        return print_json(&report);
    }
    print!("{}", report.table());
    Ok(())
}
