//! Cost of one `DensityInterpolant::volumes` call, per pair line.

use criterion::{Criterion, Throughput};
use gsph::Real;
use gsph::interpolant::{Cubic, DensityInterpolant, Linear, PairLine, Point};
use std::hint::black_box;

/// Number of pair lines per iteration.
const N: usize = 1024;

/// A fixed, reproducible set of pair lines with their smoothing lengths: densities 0.1..10,
/// separations 0.05..2 h, slopes of both signs (so the cubic takes both branches).
fn lines<T: Real>() -> Vec<(PairLine<T>, T, T)> {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..N)
        .map(|_| {
            let rho_i = 10f64.powf(2.0 * uniform() - 1.0);
            let rho_j = 10f64.powf(2.0 * uniform() - 1.0);
            let h_i = 0.5 + 1.5 * uniform();
            let h_j = 0.5 + 1.5 * uniform();
            let r = (0.05 + 1.95 * uniform()) * 0.5 * (h_i + h_j);
            let dv_i = (2.0 * uniform() - 1.0) / (rho_i * h_i);
            let dv_j = (2.0 * uniform() - 1.0) / (rho_j * h_j);
            let line = PairLine {
                v_i: T::c(1.0 / rho_i),
                v_j: T::c(1.0 / rho_j),
                dv_i: T::c(dv_i),
                dv_j: T::c(dv_j),
                r: T::c(r),
            };
            (line, T::c(h_i), T::c(h_j))
        })
        .collect()
}

fn bench_one<T: Real, I: DensityInterpolant<T>>(c: &mut Criterion, interp: I) {
    let data = lines::<T>();
    let mut group = c.benchmark_group(format!("interpolant/{}", T::NAME));
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function(interp.name(), |b| {
        b.iter(|| {
            let interp = black_box(interp);
            let mut acc = T::zero();
            for (line, h_i, h_j) in black_box(&data) {
                let v = interp.volumes(line, *h_i, *h_j);
                acc += v.v2_i + v.v2_j + v.s_star;
            }
            acc
        })
    });
    group.finish();
}

/// One call of each interpolant, f64 and f32, over [`N`] fixed pair lines.
pub fn benches(c: &mut Criterion) {
    bench_one::<f64, _>(c, Point);
    bench_one::<f64, _>(c, Linear);
    bench_one::<f64, _>(c, Cubic::new());
    bench_one::<f64, _>(c, Cubic::pure());
    bench_one::<f32, _>(c, Point);
    bench_one::<f32, _>(c, Linear);
    bench_one::<f32, _>(c, Cubic::new());
    bench_one::<f32, _>(c, Cubic::pure());
}
