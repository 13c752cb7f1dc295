//! gsph benchmarks, one binary with a group per phase: `cargo bench --bench gsph`.

use criterion::{criterion_group, criterion_main};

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
criterion_main!(benches);
