//! Which instruction set the SIMD kernels run on, and the FMA peak of this CPU.
//!
//! The amplitude kernel of `mie`/`debye` is compiled three times, for AVX-512F+FMA, AVX2+FMA and
//! portably, and the best one the CPU has is picked at run time (shapes and measured GFLOP/s in
//! `mie::kernel`); the scalar hot loops (Riccati–Bessel sweeps, coefficient loops, the Debye
//! interface) twice, with FMA and portably (`fma_dispatch!`). The environment variable
//! `GLARE_SIMD=avx512|avx2|portable` picks one by hand (so the AVX2 kernel can be measured on an
//! AVX-512 machine); naming one the CPU lacks, or anything else, is an error from the first
//! kernel call (`GlareError::InvalidInput` naming `GLARE_SIMD`).
//!
//! [`fma_peak`] measures what the CPU's FMA units deliver: independent `vfmadd231pd` chains, enough
//! to cover the latency, timed in thread CPU time (so other load on a shared machine does not
//! count), together with the core clock from a chain of dependent integer multiplies (3 cycles each).

use crate::error::{GlareError, Result};
use std::sync::OnceLock;

/// An instruction set a kernel is compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Isa {
    /// AVX-512F with FMA: 8 doubles per register, 32 registers.
    Avx512,
    /// AVX2 with FMA: 4 doubles per register, 16 registers.
    Avx2,
    /// Whatever the compiler's baseline target gives (SSE2 on x86-64): no FMA instructions.
    Portable,
}

impl Isa {
    /// The name used by `GLARE_SIMD` and in the model strings ("avx512", "avx2", "portable").
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Portable => "portable",
        }
    }

    /// Doubles per vector register (2 for the SSE2 baseline).
    pub fn lanes(self) -> usize {
        match self {
            Isa::Avx512 => 8,
            Isa::Avx2 => 4,
            Isa::Portable => 2,
        }
    }

    /// Whether this CPU can run it.
    pub fn is_available(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => {
                std::is_x86_feature_detected!("avx512f") && std::is_x86_feature_detected!("fma")
            }
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => {
                std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
            }
            #[cfg(not(target_arch = "x86_64"))]
            Isa::Avx512 | Isa::Avx2 => false,
            Isa::Portable => true,
        }
    }

    fn parse(text: &str) -> Option<Isa> {
        match text.trim().to_ascii_lowercase().as_str() {
            "avx512" | "avx-512" | "avx512f" => Some(Isa::Avx512),
            "avx2" | "avx2+fma" => Some(Isa::Avx2),
            "portable" | "generic" | "scalar" => Some(Isa::Portable),
            _ => None,
        }
    }
}

/// The instruction sets this CPU can run, best first.
pub fn available() -> Vec<Isa> {
    [Isa::Avx512, Isa::Avx2, Isa::Portable]
        .into_iter()
        .filter(|i| i.is_available())
        .collect()
}

/// The best instruction set of this CPU (ignoring `GLARE_SIMD`).
pub fn detected() -> Isa {
    available()[0]
}

/// The instruction set the kernels use: `GLARE_SIMD` if set (and valid, and available), else
/// [`detected`]. Read once per process.
pub fn selection() -> Result<Isa> {
    static SELECTED: OnceLock<std::result::Result<Isa, (String, String)>> = OnceLock::new();
    SELECTED
        .get_or_init(|| from_env(std::env::var("GLARE_SIMD").ok().as_deref()))
        .clone()
        .map_err(|(value, allowed)| GlareError::invalid("GLARE_SIMD", value, allowed))
}

fn from_env(value: Option<&str>) -> std::result::Result<Isa, (String, String)> {
    let names: Vec<&str> = available().iter().map(|i| i.name()).collect();
    let allowed = || {
        format!(
            "one of avx512, avx2, portable that this CPU has ({})",
            names.join(", ")
        )
    };
    match value {
        None => Ok(detected()),
        Some(v) if v.trim().is_empty() => Ok(detected()),
        Some(v) => match Isa::parse(v) {
            Some(isa) if isa.is_available() => Ok(isa),
            _ => Err((v.to_string(), allowed())),
        },
    }
}

/// The kernels' instruction set where no error can be returned: the selection, or the detected
/// best if `GLARE_SIMD` is invalid (the Result-returning entry points report that first).
pub fn active() -> Isa {
    selection().unwrap_or_else(|_| detected())
}

/// Whether the scalar hot loops (Riccati–Bessel sweeps, coefficient loops) run compiled with
/// FMA: `f64::mul_add` (the double-double products) is then one instruction instead of a libm
/// call. Follows [`active`], so `GLARE_SIMD=portable` measures the portable form.
#[inline]
pub(crate) fn has_fma() -> bool {
    active() != Isa::Portable
}

/// `fma_dispatch!(fn name<S: Bound>(args…) -> R => body);` defines `name`, which calls
/// `body(args…)` (an `#[inline(always)]` function) through a copy compiled with
/// `#[target_feature(enable = "fma")]` when [`has_fma`], and as is otherwise. One generic
/// parameter at most. The same results either way: Rust never contracts `a * b + c` into an
/// FMA, only `mul_add` becomes one.
macro_rules! fma_dispatch {
    ($(#[$attr:meta])* $vis:vis fn $name:ident $(<$g:ident: $bound:path>)?
        ($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? => $body:path) => {
        $(#[$attr])*
        $vis fn $name$(<$g: $bound>)?($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "fma")]
                unsafe fn fused$(<$g: $bound>)?($($arg: $ty),*) $(-> $ret)? {
                    $body($($arg),*)
                }
                if $crate::simd::has_fma() {
                    // SAFETY: FMA support was detected at run time (`has_fma`).
                    return unsafe { fused($($arg),*) };
                }
            }
            $body($($arg),*)
        }
    };
}
pub(crate) use fma_dispatch;

/// A measured FMA peak of this CPU for one instruction set.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct FmaPeak {
    /// Instruction set measured.
    pub isa: &'static str,
    /// Threads run at once (one per logical CPU asked for).
    pub threads: usize,
    /// Measured double-precision GFLOP/s of all threads (FMA = 2 flops), per second of thread
    /// CPU time on each thread.
    pub gflops: f64,
    /// Core clock measured on one thread during the run, GHz (dependent integer multiplies).
    pub clock_ghz: f64,
    /// FMAs per cycle per thread measured = gflops / (threads × clock × 2 × lanes).
    pub fma_per_cycle: f64,
    /// Lanes of the vectors (doubles).
    pub lanes: usize,
}

/// Measures the FMA peak of `isa` on `threads` threads at once (each busy for about `seconds`).
/// Errors for an instruction set this CPU lacks or that has no FMA (portable).
pub fn fma_peak(isa: Isa, threads: usize, seconds: f64) -> Result<FmaPeak> {
    if !isa.is_available() || isa == Isa::Portable {
        return Err(GlareError::invalid(
            "isa",
            isa.name(),
            "an FMA instruction set this CPU has (avx512 or avx2)",
        ));
    }
    let threads = threads.max(1);
    let seconds = seconds.clamp(0.01, 60.0);
    let results: Vec<(f64, f64)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| scope.spawn(move || peak::run(isa, seconds)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or((0.0, 0.0)))
            .collect()
    });
    let gflops: f64 = results.iter().map(|r| r.0).sum();
    let clock_ghz = results.iter().map(|r| r.1).fold(0.0, f64::max);
    let lanes = isa.lanes();
    Ok(FmaPeak {
        isa: isa.name(),
        threads,
        gflops,
        clock_ghz,
        fma_per_cycle: gflops / (threads as f64 * clock_ghz * 2.0 * lanes as f64),
        lanes,
    })
}

/// The CPU's `model name` from /proc/cpuinfo (Linux), e.g. "Intel(R) Xeon(R) Processor @ 2.00GHz".
pub fn cpu_model() -> Option<String> {
    let text = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    text.lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim().to_string())
}

/// CPU time of the calling thread, seconds (Linux/Unix; wall time elsewhere).
pub fn thread_cpu_seconds() -> f64 {
    #[cfg(unix)]
    {
        let mut ts = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: clock_gettime writes one timespec to the pointer given.
        let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
        if rc == 0 {
            return ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9;
        }
    }
    static START: OnceLock<std::time::Instant> = OnceLock::new();
    START
        .get_or_init(std::time::Instant::now)
        .elapsed()
        .as_secs_f64()
}

#[cfg(target_arch = "x86_64")]
mod peak {
    use super::{thread_cpu_seconds, Isa};
    use std::arch::asm;

    /// (GFLOP/s, GHz) of this thread: FMA throughput and clock, alternated in short slices so
    /// both see the same frequency (AVX-512 code may run at a lower licence clock).
    pub(super) fn run(isa: Isa, seconds: f64) -> (f64, f64) {
        let mut flops = 0.0;
        let mut fma_time = 0.0;
        let mut cycles = 0.0;
        let mut clock_time = 0.0;
        let begin = thread_cpu_seconds();
        while thread_cpu_seconds() - begin < seconds {
            let t0 = thread_cpu_seconds();
            let f = match isa {
                Isa::Avx512 => unsafe { fma_zmm(200_000) },
                _ => unsafe { fma_ymm(200_000) },
            };
            let t1 = thread_cpu_seconds();
            let c = match isa {
                Isa::Avx512 => unsafe { muls_after_zmm(200_000) },
                _ => unsafe { muls_after_ymm(200_000) },
            };
            let t2 = thread_cpu_seconds();
            flops += f;
            fma_time += t1 - t0;
            cycles += c;
            clock_time += t2 - t1;
        }
        (flops / fma_time / 1e9, cycles / clock_time / 1e9)
    }

    /// 12 independent zmm FMA chains (latency 4 × 2 ports needs ≥ 8) × `iters`; returns flops.
    #[target_feature(enable = "avx512f")]
    unsafe fn fma_zmm(iters: u64) -> f64 {
        asm!(
            "vxorpd zmm0, zmm0, zmm0", "vxorpd zmm1, zmm1, zmm1", "vxorpd zmm2, zmm2, zmm2",
            "vxorpd zmm3, zmm3, zmm3", "vxorpd zmm4, zmm4, zmm4", "vxorpd zmm5, zmm5, zmm5",
            "vxorpd zmm6, zmm6, zmm6", "vxorpd zmm7, zmm7, zmm7", "vxorpd zmm8, zmm8, zmm8",
            "vxorpd zmm9, zmm9, zmm9", "vxorpd zmm10, zmm10, zmm10", "vxorpd zmm11, zmm11, zmm11",
            "vxorpd zmm12, zmm12, zmm12", "vxorpd zmm13, zmm13, zmm13",
            "2:",
            "vfmadd231pd zmm0, zmm12, zmm13", "vfmadd231pd zmm1, zmm12, zmm13",
            "vfmadd231pd zmm2, zmm12, zmm13", "vfmadd231pd zmm3, zmm12, zmm13",
            "vfmadd231pd zmm4, zmm12, zmm13", "vfmadd231pd zmm5, zmm12, zmm13",
            "vfmadd231pd zmm6, zmm12, zmm13", "vfmadd231pd zmm7, zmm12, zmm13",
            "vfmadd231pd zmm8, zmm12, zmm13", "vfmadd231pd zmm9, zmm12, zmm13",
            "vfmadd231pd zmm10, zmm12, zmm13", "vfmadd231pd zmm11, zmm12, zmm13",
            "dec {n}",
            "jnz 2b",
            n = inout(reg) iters => _,
            out("zmm0") _, out("zmm1") _, out("zmm2") _, out("zmm3") _, out("zmm4") _,
            out("zmm5") _, out("zmm6") _, out("zmm7") _, out("zmm8") _, out("zmm9") _,
            out("zmm10") _, out("zmm11") _, out("zmm12") _, out("zmm13") _,
            options(nostack, nomem),
        );
        iters as f64 * 12.0 * 8.0 * 2.0
    }

    /// As [`fma_zmm`] with ymm registers (AVX2 + FMA).
    #[target_feature(enable = "avx2,fma")]
    unsafe fn fma_ymm(iters: u64) -> f64 {
        asm!(
            "vxorpd ymm0, ymm0, ymm0", "vxorpd ymm1, ymm1, ymm1", "vxorpd ymm2, ymm2, ymm2",
            "vxorpd ymm3, ymm3, ymm3", "vxorpd ymm4, ymm4, ymm4", "vxorpd ymm5, ymm5, ymm5",
            "vxorpd ymm6, ymm6, ymm6", "vxorpd ymm7, ymm7, ymm7", "vxorpd ymm8, ymm8, ymm8",
            "vxorpd ymm9, ymm9, ymm9", "vxorpd ymm10, ymm10, ymm10", "vxorpd ymm11, ymm11, ymm11",
            "vxorpd ymm12, ymm12, ymm12", "vxorpd ymm13, ymm13, ymm13",
            "2:",
            "vfmadd231pd ymm0, ymm12, ymm13", "vfmadd231pd ymm1, ymm12, ymm13",
            "vfmadd231pd ymm2, ymm12, ymm13", "vfmadd231pd ymm3, ymm12, ymm13",
            "vfmadd231pd ymm4, ymm12, ymm13", "vfmadd231pd ymm5, ymm12, ymm13",
            "vfmadd231pd ymm6, ymm12, ymm13", "vfmadd231pd ymm7, ymm12, ymm13",
            "vfmadd231pd ymm8, ymm12, ymm13", "vfmadd231pd ymm9, ymm12, ymm13",
            "vfmadd231pd ymm10, ymm12, ymm13", "vfmadd231pd ymm11, ymm12, ymm13",
            "dec {n}",
            "jnz 2b",
            n = inout(reg) iters => _,
            out("ymm0") _, out("ymm1") _, out("ymm2") _, out("ymm3") _, out("ymm4") _,
            out("ymm5") _, out("ymm6") _, out("ymm7") _, out("ymm8") _, out("ymm9") _,
            out("ymm10") _, out("ymm11") _, out("ymm12") _, out("ymm13") _,
            options(nostack, nomem),
        );
        iters as f64 * 12.0 * 4.0 * 2.0
    }

    /// 16 dependent integer multiplies per iteration (3 cycles each on every x86-64 core since
    /// 2008: the clock in cycles; chains of `add reg, imm` are not used, Golden Cove folds them
    /// at rename), right after a zmm FMA so the core stays at the AVX-512 licence clock.
    /// Returns cycles.
    #[target_feature(enable = "avx512f")]
    unsafe fn muls_after_zmm(iters: u64) -> f64 {
        asm!(
            "2:",
            "vfmadd231pd zmm0, zmm1, zmm2",
            "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}",
            "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}",
            "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}",
            "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}",
            "dec {n}",
            "jnz 2b",
            n = inout(reg) iters => _,
            a = inout(reg) 3u64 => _,
            b = in(reg) 5u64,
            out("zmm0") _, out("zmm1") _, out("zmm2") _,
            options(nostack, nomem),
        );
        iters as f64 * 16.0 * 3.0
    }

    /// As [`muls_after_zmm`] at the AVX2 clock.
    #[target_feature(enable = "avx2,fma")]
    unsafe fn muls_after_ymm(iters: u64) -> f64 {
        asm!(
            "2:",
            "vfmadd231pd ymm0, ymm1, ymm2",
            "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}",
            "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}",
            "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}",
            "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}", "imul {a}, {b}",
            "dec {n}",
            "jnz 2b",
            n = inout(reg) iters => _,
            a = inout(reg) 3u64 => _,
            b = in(reg) 5u64,
            out("ymm0") _, out("ymm1") _, out("ymm2") _,
            options(nostack, nomem),
        );
        iters as f64 * 16.0 * 3.0
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod peak {
    use super::Isa;
    pub(super) fn run(_: Isa, _: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn environment_selection() {
        assert_eq!(from_env(None), Ok(detected()));
        assert_eq!(from_env(Some("")), Ok(detected()));
        assert_eq!(from_env(Some("portable")), Ok(Isa::Portable));
        assert_eq!(from_env(Some(" Portable ")), Ok(Isa::Portable));
        let (value, allowed) = from_env(Some("sse9")).unwrap_err();
        assert_eq!(value, "sse9");
        assert!(allowed.contains("portable"), "{allowed}");
        for isa in [Isa::Avx512, Isa::Avx2] {
            let got = from_env(Some(isa.name()));
            assert_eq!(got.is_ok(), isa.is_available(), "{isa:?}");
        }
        assert!(available().contains(&Isa::Portable));
    }

    #[test]
    fn peak_is_plausible() {
        for isa in available() {
            if isa == Isa::Portable {
                assert!(fma_peak(isa, 1, 0.01).is_err());
                continue;
            }
            let p = fma_peak(isa, 1, 0.02).unwrap();
            println!("{p:?}");
            // 1 or 2 FMA units per core; the clock is some GHz (loose: shared, throttled CI).
            assert!(p.clock_ghz > 0.2 && p.clock_ghz < 7.0, "{p:?}");
            assert!(p.fma_per_cycle > 0.3 && p.fma_per_cycle < 2.6, "{p:?}");
        }
    }
}
