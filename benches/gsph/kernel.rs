//! Cost of one `w_dw_dr::<2>` evaluation for each kernel (f64), over r spread across the support,
//! and of the pair derivatives of the I02 force loop, pair by pair and in batches of 8.

use criterion::{Criterion, Throughput};
use gsph::Real;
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

/// `e^x` over x in [−9, 0] (the Gaussian's range): `f64::exp` against `Real::exp_lanes` (8 lanes).
fn bench_exp(c: &mut Criterion) {
    const LANES: usize = 8;
    let xs: Vec<f64> = (0..N).map(|i| -9.0 * (i as f64 + 0.5) / N as f64).collect();
    let mut g = c.benchmark_group("kernel/exp/f64");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("std", |b| {
        b.iter(|| black_box(&xs).iter().map(|x| x.exp()).sum::<f64>())
    });
    g.bench_function(format!("lanes{LANES}"), |b| {
        b.iter(|| {
            black_box(&xs)
                .chunks_exact(LANES)
                .map(|x| {
                    let x: &[f64; LANES] = x.try_into().unwrap();
                    f64::exp_lanes(x).iter().sum::<f64>()
                })
                .sum::<f64>()
        })
    });
    g.finish();
}

/// The Gaussian pair derivatives (W'(r, h_i), W'(r, h_j)) of the I02 force loop at √2 h, over
/// r across the support and h_j/h_i ∈ [0.95, 1.05]: pair by pair (`dw_dr_pair_inv_h`) against
/// batches of 8 (`dw_dr_pair_inv_h_batch`).
fn bench_pair(c: &mut Criterion) {
    const LANES: usize = 8;
    let k = Gaussian;
    let hinv_i = 1.0 / std::f64::consts::SQRT_2;
    let rs: Vec<f64> = (0..N).map(|i| 4.2 * (i as f64 + 0.5) / N as f64).collect();
    let hj: Vec<f64> = (0..N)
        .map(|i| hinv_i / (0.95 + 0.1 * ((i * 37) % N) as f64 / N as f64))
        .collect();
    let mut g = c.benchmark_group("kernel/pair_dw_dr/gaussian/2d");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("pair", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for (&r, &hj) in black_box(&rs).iter().zip(black_box(&hj)) {
                let (a, b) = k.dw_dr_pair_inv_h::<2>(r, hinv_i, hj);
                acc += a + b;
            }
            acc
        })
    });
    g.bench_function(format!("lanes{LANES}"), |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for (r, hj) in black_box(&rs)
                .chunks_exact(LANES)
                .zip(black_box(&hj).chunks_exact(LANES))
            {
                let (r, hj): (&[f64; LANES], &[f64; LANES]) =
                    (r.try_into().unwrap(), hj.try_into().unwrap());
                let (a, b) = k.dw_dr_pair_inv_h_batch::<2, LANES>(r, hinv_i, hj);
                acc += a.iter().zip(&b).map(|(a, b)| a + b).sum::<f64>();
            }
            acc
        })
    });
    g.finish();
}

/// Registers the kernel benchmarks.
pub fn benches(c: &mut Criterion) {
    bench_exp(c);
    bench_pair(c);
    bench_one(c, Gaussian);
    bench_one(c, CubicSpline);
    bench_one(c, WendlandC2);
    bench_one(c, WendlandC4);
}
