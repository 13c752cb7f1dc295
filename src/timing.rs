//! Timing of runs: the driver's per-phase wall-clock [`Timings`] and the process's CPU time.
//!
//! Wall-clock time counts the time a runnable thread waits for a core, so on a machine shared
//! with other jobs it measures load as well as work. CPU time does not: [`task_times`] and
//! [`process_cpu_time`] read it (with the run-queue wait) from Linux's per-thread scheduler
//! statistics, `/proc/self/task/*/schedstat` (fields 1 and 2, nanoseconds; see the kernel's
//! `Documentation/scheduler/sched-stats.rst`). std has no CPU clock; elsewhere both return `None`.

use std::time::{Duration, Instant};

/// Wall-clock seconds spent in each phase of the steps so far (all threads together count once:
/// these are elapsed times of the driver's phases, not CPU time). [`crate::Simulation::timings`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// [`crate::ForceScheme::density`]: the density's neighbour build and the h iteration.
    pub density: f64,
    /// [`crate::ForceScheme::gradients`].
    pub gradients: f64,
    /// The force loop's symmetric neighbour build and its reverse index.
    pub force_build: f64,
    /// [`crate::ForceScheme::time_step`] and the force criterion.
    pub time_step: f64,
    /// [`crate::ForceScheme::forces`].
    pub forces: f64,
    /// Updates of x, v, u, the saved state and the periodic reordering by cell: the time in
    /// [`crate::Simulation::advance`] outside the other phases.
    pub update: f64,
}

impl Timings {
    /// The sum of all phases.
    pub fn total(&self) -> f64 {
        self.phases().iter().map(|(_, v)| v).sum()
    }

    /// Every phase with its field name, in the order of a step.
    pub fn phases(&self) -> [(&'static str, f64); 6] {
        [
            ("density", self.density),
            ("gradients", self.gradients),
            ("force_build", self.force_build),
            ("time_step", self.time_step),
            ("forces", self.forces),
            ("update", self.update),
        ]
    }
}

/// (CPU time, run-queue wait) in seconds, summed over the live threads of this process, from
/// `/proc/self/task/*/schedstat` (ns resolution); `None` where that is not available. The wait is
/// time a runnable thread spent waiting for a core: the contention on a shared machine.
pub fn task_times() -> Option<(f64, f64)> {
    let (cpu, wait) = task_times_ns()?;
    Some((cpu as f64 * 1e-9, wait as f64 * 1e-9))
}

/// CPU time of the process: the sum over its live threads of the time they ran, from
/// `/proc/self/task/*/schedstat` (ns resolution); `None` where that is not available. On one
/// thread it equals the wall time of an idle machine; on k threads it is the total work.
pub fn process_cpu_time() -> Option<Duration> {
    task_times_ns().map(|(cpu, _)| Duration::from_nanos(cpu))
}

/// (run time, run-queue wait) in ns summed over `/proc/self/task/*/schedstat`.
fn task_times_ns() -> Option<(u64, u64)> {
    let mut cpu = 0u64;
    let mut wait = 0u64;
    for entry in std::fs::read_dir("/proc/self/task").ok()? {
        let path = entry.ok()?.path().join("schedstat");
        let text = std::fs::read_to_string(path).ok()?;
        let mut f = text.split_whitespace();
        cpu += f.next()?.parse::<u64>().ok()?;
        wait += f.next()?.parse::<u64>().ok()?;
    }
    Some((cpu, wait))
}

/// Adds the elapsed wall-clock time of `f` to `slot`.
#[inline]
pub(crate) fn timed<R>(slot: &mut f64, f: impl FnOnce() -> R) -> R {
    let t = Instant::now();
    let r = f();
    *slot += t.elapsed().as_secs_f64();
    r
}
