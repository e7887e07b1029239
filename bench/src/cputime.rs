//! Thread CPU time as a criterion measurement: the time the benchmark thread actually ran.
//!
//! The benchmark machine is shared (two cores, other builds running): wall-clock samples then
//! include the time the thread waited for a core. Thread CPU time (`CLOCK_THREAD_CPUTIME_ID`)
//! counts only the time it ran, so time-slicing by other jobs drops out; contention for caches and
//! memory bandwidth still shows. Use it for one-thread cases only — another thread's work is not
//! counted (the two-core cases are timed on the wall clock).

use std::time::Duration;

use cpu_time::ThreadTime;
use criterion::measurement::{Measurement, ValueFormatter, WallTime};

/// Criterion measurement of the calling thread's CPU time, in nanoseconds.
#[derive(Clone, Copy, Debug, Default)]
pub struct ThreadCpuTime;

static WALL: WallTime = WallTime;

impl Measurement for ThreadCpuTime {
    type Intermediate = ThreadTime;
    type Value = Duration;

    fn start(&self) -> ThreadTime {
        ThreadTime::now()
    }

    fn end(&self, start: ThreadTime) -> Duration {
        start.elapsed()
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
        WALL.formatter()
    }
}

/// The calling thread's CPU time since `start` (for the timing harnesses).
pub fn thread_seconds_since(start: ThreadTime) -> f64 {
    start.elapsed().as_secs_f64()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpu_time_advances_with_work_not_with_sleep() {
        let m = ThreadCpuTime;
        let t = m.start();
        std::thread::sleep(Duration::from_millis(30));
        let slept = m.end(t);
        let t = m.start();
        let mut x = 0u64;
        while m.to_f64(&m.end(t)) < 5e6 {
            x = std::hint::black_box(x.wrapping_add(1));
        }
        assert!(slept < Duration::from_millis(20), "sleeping counted {slept:?}");
        assert!(x > 0);
    }
}
