//! gsph benchmarks, one binary with a group per phase: `cargo bench --bench gsph`.

use criterion::{Criterion, criterion_group, criterion_main};

mod interpolant;
mod kernel;
mod phases;
mod riemann;

criterion_group!(
    benches,
    kernel::benches,
    riemann::benches,
    interpolant::benches,
    phases::benches
);
// The phase benchmarks again, timed by process CPU time (only with GSPH_BENCH_CPU=1).
criterion_group! {
    name = phases_cpu;
    config = Criterion::default().with_measurement(phases::ProcessCpuTime);
    targets = phases::benches_cpu
}
criterion_main!(benches, phases_cpu);
