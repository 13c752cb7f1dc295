//! Cost of one `w_dw_dr::<2>` evaluation for each kernel (f64), over r spread across the support.

use criterion::{Criterion, Throughput};
use gsph::kernel::{CubicSpline, Gaussian, Kernel, WendlandC2, WendlandC4};
use std::hint::black_box;

const N: usize = 1024;

fn bench_one<K: Kernel<f64>>(c: &mut Criterion, k: K) {
    let h = 1.0_f64;
    // r uniformly over [0, support·h) so every branch is exercised.
    let s = k.support() * h;
    let rs: Vec<f64> = (0..N).map(|i| s * (i as f64 + 0.5) / N as f64).collect();
    let mut g = c.benchmark_group("kernel/w_dw_dr/2d");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function(k.name(), |b| {
        b.iter(|| {
            let h = black_box(h);
            let mut acc = (0.0, 0.0);
            for &r in black_box(&rs) {
                let (w, dw) = k.w_dw_dr::<2>(r, h);
                acc.0 += w;
                acc.1 += dw;
            }
            acc
        })
    });
    g.finish();
}

/// Registers the kernel benchmarks.
pub fn benches(c: &mut Criterion) {
    bench_one(c, Gaussian);
    bench_one(c, CubicSpline);
    bench_one(c, WendlandC2);
    bench_one(c, WendlandC4);
}
