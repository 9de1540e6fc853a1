//! Criterion measured in CPU time (user + system, all threads of the process, `getrusage`): the
//! machine these benches run on is shared, and wall time there swings with the other load.

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use std::time::Duration;

/// CPU time of this process as a criterion measurement (reported in the units of wall time).
pub struct CpuTime;

fn cpu_seconds() -> f64 {
    glare::mie::bench::process_cpu_seconds().expect("getrusage")
}

impl Measurement for CpuTime {
    type Intermediate = f64;
    type Value = Duration;

    fn start(&self) -> f64 {
        cpu_seconds()
    }
    fn end(&self, start: f64) -> Duration {
        Duration::from_secs_f64((cpu_seconds() - start).max(0.0))
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, value: &Duration) -> f64 {
        value.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        let wall: &'static WallTime = &WallTime;
        wall.formatter()
    }
}
