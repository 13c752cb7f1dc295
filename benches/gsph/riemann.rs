//! Per-call cost of the Riemann solvers over a fixed mixed set of pair states.

use criterion::{Criterion, Throughput};
use gsph::riemann::{Acoustic, Adaptive, Exact, Hllc, RiemannSolver, State, VanLeer};
use std::hint::black_box;

const GAMMA: f64 = 1.4;

/// 64 fixed pairs: 32 weak (|ΔP|/P < 0.1 with density contrasts), 24 strong (Toro tests and
/// random Mach-few collisions/expansions), 8 near-vacuum (expansion at 90–99.9% of the vacuum
/// limit). Deterministic (LCG).
fn mixed_set() -> Vec<(State<f64>, State<f64>)> {
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut rnd = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let st = |rho: f64, u: f64, p: f64| State { rho, p, u };
    let c = |s: &State<f64>| (GAMMA * s.p / s.rho).sqrt();
    let mut set = Vec::with_capacity(64);
    for _ in 0..32 {
        let l = st(10f64.powf(2.0 * rnd() - 1.0), 0.1 * (rnd() - 0.5), 1.0);
        let r = st(
            10f64.powf(2.0 * rnd() - 1.0),
            l.u + 0.05 * (rnd() - 0.5),
            1.0 + 0.1 * (rnd() - 0.5),
        );
        set.push((l, r));
    }
    // Toro's tests 1-5, as the library's shock-tube scenes state them.
    set.extend((1..=5).map(|k| {
        let tube = gsph::scene::ShockTube::toro(k).expect("Toro tests 1-5");
        (tube.left(), tube.right())
    }));
    while set.len() < 56 {
        let l = st(
            10f64.powf(4.0 * rnd() - 2.0),
            0.0,
            10f64.powf(4.0 * rnd() - 2.0),
        );
        let r = st(
            10f64.powf(4.0 * rnd() - 2.0),
            0.0,
            10f64.powf(4.0 * rnd() - 2.0),
        );
        let du = (c(&l) + c(&r)) * (6.0 * rnd() - 4.0);
        set.push((l, State { u: du, ..r }));
    }
    while set.len() < 64 {
        let l = st(
            10f64.powf(2.0 * rnd() - 1.0),
            0.0,
            10f64.powf(2.0 * rnd() - 1.0),
        );
        let r = st(
            10f64.powf(2.0 * rnd() - 1.0),
            0.0,
            10f64.powf(2.0 * rnd() - 1.0),
        );
        let crit = 2.0 * (c(&l) + c(&r)) / (GAMMA - 1.0);
        let frac = [0.9, 0.99, 0.999][set.len() % 3];
        set.push((
            l,
            State {
                u: frac * crit,
                ..r
            },
        ));
    }
    set
}

fn to32(s: &State<f64>) -> State<f32> {
    State {
        rho: s.rho as f32,
        p: s.p as f32,
        u: s.u as f32,
    }
}

fn run<T: gsph::Real, S: RiemannSolver<T>>(solver: S, set: &[(State<T>, State<T>)], gamma: T) -> T {
    let mut acc = T::zero();
    for (l, r) in set {
        if let Ok(s) = solver.solve(black_box(l), black_box(r), black_box(gamma)) {
            acc += s.p + s.u;
        }
    }
    acc
}

/// One call of each solver per element of the mixed set.
pub fn benches(c: &mut Criterion) {
    let set = mixed_set();
    let set32: Vec<_> = set.iter().map(|(l, r)| (to32(l), to32(r))).collect();
    let mut g = c.benchmark_group("riemann");
    g.throughput(Throughput::Elements(set.len() as u64));
    g.bench_function("exact_f64", |b| {
        b.iter(|| run(Exact::default(), black_box(&set), GAMMA))
    });
    g.bench_function("exact_f32", |b| {
        b.iter(|| run(Exact::default(), black_box(&set32), GAMMA as f32))
    });
    g.bench_function("van_leer_f64", |b| {
        b.iter(|| run(VanLeer::default(), black_box(&set), GAMMA))
    });
    g.bench_function("hllc_f64", |b| b.iter(|| run(Hllc, black_box(&set), GAMMA)));
    g.bench_function("acoustic_f64", |b| {
        b.iter(|| run(Acoustic, black_box(&set), GAMMA))
    });
    g.bench_function("acoustic_f32", |b| {
        b.iter(|| run(Acoustic, black_box(&set32), GAMMA as f32))
    });
    g.bench_function("adaptive_f64", |b| {
        b.iter(|| run(Adaptive::default(), black_box(&set), GAMMA))
    });
    g.bench_function("adaptive_f32", |b| {
        b.iter(|| run(Adaptive::default(), black_box(&set32), GAMMA as f32))
    });
    g.finish();
    // Mean Newton steps of the exact solver on this set (printed once, for the record).
    let (n, n32): (u32, u32) = set
        .iter()
        .map(|(l, r)| {
            let a = Exact::default()
                .solve_counted(l, r, GAMMA)
                .map_or(0, |x| x.1);
            let b = Exact::default()
                .solve_counted(&to32(l), &to32(r), GAMMA as f32)
                .map_or(0, |x| x.1);
            (a, b)
        })
        .fold((0, 0), |(x, y), (a, b)| (x + a, y + b));
    println!(
        "exact Newton steps on the bench set: mean {:.2} (f64), {:.2} (f32)",
        n as f64 / set.len() as f64,
        n32 as f64 / set.len() as f64
    );
}
