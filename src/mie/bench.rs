//! The speed workloads of the Mie core, timed in wall and CPU time, with the FMA peak of the CPU
//! measured in the same run (`glare bench mie`, benches/mie.rs).
//!
//! - angles: S1, S2 at 20,000 angles evenly in 80°…150° for x = 9942, m = 1.3317
//!   (coefficients included), and its two parts (coefficients; the amplitude kernel alone);
//! - sizes: Q_ext … g for 1,000 sizes x evenly in [1, 1000], m = 1.3317.
//!
//! CPU time (all threads of the process, `getrusage`) is reported beside the best wall time: on
//! a shared machine it is hardly disturbed by other load, and kernel GFLOP/s per CPU-second set
//! against the per-core FMA peak ([`crate::simd::fma_peak`], one thread) is the kernel's
//! efficiency whatever else runs.

use super::{amplitudes, coefficients, sphere_efficiencies, TermRule, FLOPS_PER_TERM_ANGLE};
use crate::error::Result;
use crate::simd::{self, FmaPeak};
use num_complex::Complex64;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// Size parameter of the angles workload (the paper's 2 mm drop at 632 nm is 9942–9944).
pub const ANGLES_X: f64 = 9942.0;
/// Relative index of both workloads (water, real).
pub const WORKLOAD_M: f64 = 1.3317;
/// Angles of the angles workload.
pub const ANGLES: usize = 20_000;
/// Sizes of the sizes workload.
pub const SIZES: usize = 1000;

/// Times of `runs` repetitions of one piece of work.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Timing {
    /// Best wall time of one run, s.
    pub best_wall_s: f64,
    /// Mean CPU time of one run over all threads of the process (user + system), s.
    pub cpu_s_per_run: f64,
    pub runs: usize,
}

/// The angles workload and its parts.
#[derive(Debug, Clone, Serialize)]
pub struct AnglesBench {
    pub x: f64,
    pub m: f64,
    pub angles: usize,
    pub terms: usize,
    /// Coefficients and S1, S2 (what a user's call costs).
    pub total: Timing,
    /// The coefficients a_n, b_n alone.
    pub coefficients: Timing,
    /// S1, S2 from given coefficients (the amplitude kernel).
    pub kernel: Timing,
    /// Flops of the kernel: `flops_per_term_angle` × terms × angles.
    pub kernel_flops: f64,
    pub flops_per_term_angle: f64,
    /// Kernel flops / best wall time, GFLOP/s (all threads).
    pub kernel_gflops_wall: f64,
    /// Kernel flops / CPU time, GFLOP/s per busy core.
    pub kernel_gflops_per_core: f64,
    /// Kernel flops / best wall time of the total (the figure older versions printed).
    pub total_gflops_wall: f64,
}

/// The sizes workload.
#[derive(Debug, Clone, Serialize)]
pub struct SizesBench {
    pub sizes: usize,
    pub m: f64,
    pub timing: Timing,
}

/// User + system CPU seconds of this process, all threads (None where `getrusage` is missing).
pub fn process_cpu_seconds() -> Option<f64> {
    #[cfg(unix)]
    {
        // SAFETY: getrusage fills the struct it is given.
        let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
        if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut usage) } == 0 {
            let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
            return Some(t(usage.ru_utime) + t(usage.ru_stime));
        }
    }
    None
}

/// Runs `work` `runs` times (at least once, after one untimed warm-up run).
pub fn time_runs<T>(runs: usize, mut work: impl FnMut() -> Result<T>) -> Result<(Timing, T)> {
    let runs = runs.max(1);
    let mut last = work()?;
    let mut best = f64::INFINITY;
    let cpu0 = process_cpu_seconds();
    for _ in 0..runs {
        let t = Instant::now();
        last = std::hint::black_box(work()?);
        best = best.min(t.elapsed().as_secs_f64());
    }
    let cpu = match (cpu0, process_cpu_seconds()) {
        (Some(a), Some(b)) => (b - a) / runs as f64,
        _ => f64::NAN,
    };
    Ok((
        Timing {
            best_wall_s: best,
            cpu_s_per_run: cpu,
            runs,
        },
        last,
    ))
}

/// The 20,000 angles, evenly in 80°…150°.
pub fn workload_angles() -> Vec<f64> {
    (0..ANGLES)
        .map(|i| 80.0 + 70.0 * i as f64 / (ANGLES - 1) as f64)
        .collect()
}

/// Times the angles workload, its coefficients and its kernel, `runs` times each.
pub fn bench_angles(runs: usize) -> Result<AnglesBench> {
    let angles = workload_angles();
    let m = Complex64::new(WORKLOAD_M, 0.0);
    let rule = TermRule::default();
    let (total, terms) = time_runs(runs, || {
        let c = coefficients(ANGLES_X, m, rule)?;
        std::hint::black_box(amplitudes(&c, &angles)?);
        Ok(c.terms())
    })?;
    let (coefficients_timing, c) = time_runs(runs, || coefficients(ANGLES_X, m, rule))?;
    let (kernel, _) = time_runs(runs, || amplitudes(&c, &angles))?;
    let kernel_flops = FLOPS_PER_TERM_ANGLE * terms as f64 * ANGLES as f64;
    Ok(AnglesBench {
        x: ANGLES_X,
        m: WORKLOAD_M,
        angles: ANGLES,
        terms,
        total,
        coefficients: coefficients_timing,
        kernel,
        kernel_flops,
        flops_per_term_angle: FLOPS_PER_TERM_ANGLE,
        kernel_gflops_wall: kernel_flops / kernel.best_wall_s / 1e9,
        kernel_gflops_per_core: kernel_flops / kernel.cpu_s_per_run / 1e9,
        total_gflops_wall: kernel_flops / total.best_wall_s / 1e9,
    })
}

/// Times the sizes workload `runs` times.
pub fn bench_sizes(runs: usize) -> Result<SizesBench> {
    let m = Complex64::new(WORKLOAD_M, 0.0);
    let (timing, _) = time_runs(runs, || {
        (0..SIZES)
            .into_par_iter()
            .map(|i| {
                let x = 1.0 + 999.0 * i as f64 / (SIZES - 1) as f64;
                Ok(sphere_efficiencies(x, m, TermRule::default())?.qext)
            })
            .collect::<Result<Vec<f64>>>()
    })?;
    Ok(SizesBench {
        sizes: SIZES,
        m: WORKLOAD_M,
        timing,
    })
}

/// The kernel's efficiency: its GFLOP/s per core against the one-thread FMA peak of the same
/// instruction set, both measured in this run.
#[derive(Debug, Clone, Serialize)]
pub struct Efficiency {
    pub isa: &'static str,
    pub peak: FmaPeak,
    /// kernel_gflops_per_core / peak.gflops.
    pub fraction_of_peak: f64,
}

/// Measures the per-core FMA peak of the selected instruction set (`seconds` of one thread) and
/// sets the kernel's GFLOP/s per core against it. None for the portable kernel (no FMA).
pub fn efficiency(angles: &AnglesBench, seconds: f64) -> Result<Option<Efficiency>> {
    let isa = simd::selection()?;
    if isa == simd::Isa::Portable {
        return Ok(None);
    }
    let peak = simd::fma_peak(isa, 1, seconds)?;
    Ok(Some(Efficiency {
        isa: isa.name(),
        fraction_of_peak: angles.kernel_gflops_per_core / peak.gflops,
        peak,
    }))
}

/// Oldest peers file accepted: the peers are to be measured beside this run.
pub const PEERS_MAX_AGE_S: f64 = 3600.0;

/// Peer times measured beside this run on this CPU (by `references/bench_peers.py`, or given
/// on the command line by whoever measured them).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PeerTimes {
    /// Where they came from (file path or "command line").
    pub source: String,
    /// When they were measured (UTC, as the file says), if known.
    pub measured_utc: Option<String>,
    /// Age of the peers file when read, s (None from the command line).
    pub age_s: Option<f64>,
    /// The CPU they were measured on (`model name` of /proc/cpuinfo), if known.
    pub cpu: Option<String>,
    /// Peer and version, as the file says.
    pub version: Option<String>,
    /// miepython-JIT S1_S2 at the 20,000 angles (coefficients included), s.
    pub miepython_angles_s: Option<f64>,
    /// miepython-JIT efficiencies for the 1,000 sizes, s.
    pub miepython_sizes_s: Option<f64>,
}

impl PeerTimes {
    /// Peer times given by hand (each must be > 0 and finite).
    pub fn given(angles_s: Option<f64>, sizes_s: Option<f64>) -> Result<PeerTimes> {
        for (field, v) in [
            ("miepython-angles-s", angles_s),
            ("miepython-sizes-s", sizes_s),
        ] {
            if let Some(v) = v {
                crate::error::require_positive(field, v)?;
            }
        }
        Ok(PeerTimes {
            source: "command line".into(),
            measured_utc: None,
            age_s: None,
            cpu: None,
            version: None,
            miepython_angles_s: angles_s,
            miepython_sizes_s: sizes_s,
        })
    }

    /// Reads the JSON file written by `references/bench_peers.py` (see [`Self::from_peers_json`]);
    /// errors if it is older than [`PEERS_MAX_AGE_S`].
    pub fn read(path: &std::path::Path) -> Result<PeerTimes> {
        let source = path.display().to_string();
        let io = |e: std::io::Error| crate::error::GlareError::Io {
            path: source.clone(),
            message: e.to_string(),
        };
        let text = std::fs::read_to_string(path).map_err(io)?;
        let age = std::fs::metadata(path)
            .map_err(io)?
            .modified()
            .ok()
            .and_then(|t| t.elapsed().ok())
            .map(|d| d.as_secs_f64());
        if let Some(age) = age.filter(|a| *a > PEERS_MAX_AGE_S) {
            return Err(crate::error::GlareError::invalid(
                "peers file",
                format!("{source} (written {age:.0} s ago)"),
                format!(
                    "a file written by references/bench_peers.py beside this run \
                     (≤ {PEERS_MAX_AGE_S} s old)"
                ),
            ));
        }
        let mut peers = Self::from_peers_json(&text, &source)?;
        peers.age_s = age;
        Ok(peers)
    }

    /// Parses the peers JSON (keys `machine.cpu_model`, `date_utc`, `miepython.version`,
    /// `miepython.angles20000_s`, `miepython.sizes1000_s`). Errors unless it was measured on
    /// this CPU (`cpu_model` = [`crate::simd::cpu_model`]) and holds a miepython time.
    pub fn from_peers_json(text: &str, source: &str) -> Result<PeerTimes> {
        use crate::error::GlareError;
        let bad = |what: &str| GlareError::Parse {
            path: source.to_string(),
            line: 1,
            message: what.to_string(),
        };
        let v: serde_json::Value = serde_json::from_str(text).map_err(|e| bad(&e.to_string()))?;
        let seconds = |key: &str| {
            v["miepython"][key]
                .as_f64()
                .filter(|t| t.is_finite() && *t > 0.0)
        };
        let cpu = v["machine"]["cpu_model"].as_str().map(str::to_string);
        let here = simd::cpu_model();
        if cpu.is_none() || cpu != here {
            return Err(GlareError::invalid(
                "peers file",
                source,
                format!(
                    "peer times measured on this CPU ({}); the file says {}",
                    here.as_deref().unwrap_or("unknown"),
                    cpu.as_deref().unwrap_or("nothing")
                ),
            ));
        }
        let peers = PeerTimes {
            source: source.to_string(),
            measured_utc: v["date_utc"].as_str().map(str::to_string),
            age_s: None,
            cpu,
            version: v["miepython"]["version"].as_str().map(str::to_string),
            miepython_angles_s: seconds("angles20000_s"),
            miepython_sizes_s: seconds("sizes1000_s"),
        };
        if peers.miepython_angles_s.is_none() && peers.miepython_sizes_s.is_none() {
            return Err(bad(
                "no miepython.angles20000_s or miepython.sizes1000_s > 0",
            ));
        }
        Ok(peers)
    }
}

/// One peer time against glare's on the same workload.
#[derive(Debug, Clone, Serialize)]
pub struct PeerRatio {
    pub peer: &'static str,
    /// "angles20000" or "sizes1000".
    pub workload: &'static str,
    pub peer_s: f64,
    /// glare's best wall time in this run, s.
    pub glare_s: f64,
    /// peer_s / glare_s.
    pub ratio: f64,
}

/// Which workloads `run` times.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Workloads {
    All,
    Angles,
    Sizes,
}

/// What [`run`] does.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    pub workloads: Workloads,
    /// Timed repetitions of each piece (after one warm-up).
    pub repeat: usize,
    /// Seconds spent measuring the FMA peak (0: skip it).
    pub peak_seconds: f64,
    /// Peer times measured beside this run, if any.
    pub peers: Option<PeerTimes>,
}

/// The models behind a [`BenchReport`].
#[derive(Debug, Clone, Serialize)]
pub struct BenchModel {
    pub workloads: &'static str,
    pub terms_rule: &'static str,
    /// Instruction set of the kernels (`GLARE_SIMD` or the best this CPU has).
    pub kernel: &'static str,
    pub threads: usize,
    pub flops_per_term_angle: f64,
    pub repeat: usize,
    pub timing: &'static str,
}

/// Everything `glare bench mie` prints.
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    /// Best wall time of the angles workload (coefficients included), s.
    pub angles20000_s: Option<f64>,
    /// Best wall time of the sizes workload, s.
    pub sizes1000_s: Option<f64>,
    pub terms: Option<usize>,
    /// Kernel flops / total wall time of the angles workload, GFLOP/s.
    pub gflops: Option<f64>,
    pub angles: Option<AnglesBench>,
    pub sizes: Option<SizesBench>,
    /// The kernel against the FMA peak measured in this run (None: portable or skipped).
    pub efficiency: Option<Efficiency>,
    /// Peer times given (measured beside this run), and the ratios to this run's times.
    pub peers: Option<PeerTimes>,
    pub ratios: Vec<PeerRatio>,
    /// `model name` of this CPU.
    pub cpu: Option<String>,
    pub model: BenchModel,
    pub elapsed_s: f64,
}

/// Runs the workloads of `options`, the FMA peak, and the ratios to the peer times given.
pub fn run(options: BenchOptions) -> Result<BenchReport> {
    options.validate()?;
    let start = Instant::now();
    let kernel = simd::selection()?.name();
    let angles = match options.workloads {
        Workloads::Sizes => None,
        _ => Some(bench_angles(options.repeat)?),
    };
    let sizes = match options.workloads {
        Workloads::Angles => None,
        _ => Some(bench_sizes(options.repeat)?),
    };
    let efficiency = match (&angles, options.peak_seconds > 0.0) {
        (Some(a), true) => efficiency(a, options.peak_seconds)?,
        _ => None,
    };
    let mut ratios = Vec::new();
    if let Some(p) = &options.peers {
        let pairs = [
            (
                "angles20000",
                p.miepython_angles_s,
                angles.as_ref().map(|a| a.total.best_wall_s),
            ),
            (
                "sizes1000",
                p.miepython_sizes_s,
                sizes.as_ref().map(|s| s.timing.best_wall_s),
            ),
        ];
        for (workload, peer, ours) in pairs {
            if let (Some(peer_s), Some(glare_s)) = (peer, ours) {
                ratios.push(PeerRatio {
                    peer: "miepython-JIT",
                    workload,
                    peer_s,
                    glare_s,
                    ratio: peer_s / glare_s,
                });
            }
        }
    }
    Ok(BenchReport {
        angles20000_s: angles.as_ref().map(|a| a.total.best_wall_s),
        sizes1000_s: sizes.as_ref().map(|s| s.timing.best_wall_s),
        terms: angles.as_ref().map(|a| a.terms),
        gflops: angles.as_ref().map(|a| a.total_gflops_wall),
        angles,
        sizes,
        efficiency,
        peers: options.peers,
        ratios,
        cpu: simd::cpu_model(),
        model: BenchModel {
            workloads: "S1,S2 at 20000 angles 80..150 deg, x=9942, m=1.3317 (coefficients \
                        included; and its parts); Q's for 1000 sizes x in [1,1000], m=1.3317",
            terms_rule: "default: tail < 1e-17 of rms |S|",
            kernel,
            threads: rayon::current_num_threads(),
            flops_per_term_angle: FLOPS_PER_TERM_ANGLE,
            repeat: options.repeat.max(1),
            timing: "best wall time of `repeat` runs after a warm-up; CPU = mean user+system \
                     time per run over all threads (getrusage); FMA peak in thread CPU time",
        },
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn peers_json(cpu: &str) -> String {
        format!(
            r#"{{"machine": {{"cpu_model": "{cpu}"}}, "date_utc": "2026-12-16T13:00:00Z",
               "miepython": {{"version": "miepython 3", "angles20000_s": 2.5, "sizes1000_s": 0.02}}}}"#
        )
    }

    #[test]
    fn peers_file_must_be_from_this_cpu() {
        let here = simd::cpu_model().unwrap_or_default();
        let p = PeerTimes::from_peers_json(&peers_json(&here), "f.json");
        if simd::cpu_model().is_some() {
            let p = p.unwrap();
            assert_eq!(p.miepython_angles_s, Some(2.5));
            assert_eq!(p.version.as_deref(), Some("miepython 3"));
        }
        let err = PeerTimes::from_peers_json(&peers_json("Some Other CPU"), "f.json").unwrap_err();
        assert!(err.to_string().contains("Some Other CPU"), "{err}");
        let none = r#"{"machine": {"cpu_model": "x"}, "miepython": {}}"#;
        assert!(PeerTimes::from_peers_json(none, "f.json").is_err());
        assert!(PeerTimes::from_peers_json("not json", "f.json").is_err());
    }

    #[test]
    fn given_peer_times_are_checked() {
        assert!(PeerTimes::given(Some(-1.0), None).is_err());
        assert!(PeerTimes::given(None, Some(f64::NAN)).is_err());
        assert_eq!(
            PeerTimes::given(Some(2.0), None)
                .unwrap()
                .miepython_angles_s,
            Some(2.0)
        );
    }

    #[test]
    fn report_has_only_measured_ratios() {
        let peers = PeerTimes::given(None, Some(0.5)).unwrap();
        let r = run(BenchOptions {
            workloads: Workloads::Sizes,
            repeat: 1,
            peak_seconds: 0.0,
            peers: Some(peers),
        })
        .unwrap();
        assert!(r.angles.is_none() && r.efficiency.is_none());
        assert_eq!(r.ratios.len(), 1);
        let q = &r.ratios[0];
        assert_eq!(q.workload, "sizes1000");
        assert_eq!(q.glare_s, r.sizes1000_s.unwrap());
        assert!((q.ratio - 0.5 / q.glare_s).abs() < 1e-12 * q.ratio);
    }
}
