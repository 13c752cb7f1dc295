//! Per-phase cost of a step on the smooth shear scene (McNally et al. 2012, as in
//! `examples/shear.rs`), 2-D, N = 10^4 (nx = 100) and 10^5 (nx = 316), f32 and f64.
//!
//! Groups (throughput = particles, so criterion reports particles per second):
//! - `phases/neighbours/n{N}`: `Neighbours::build`, the density's gather build (Gaussian: reach
//!   3·1.1 h, the 1.1 search margin `gsph::density::MARGIN`; M4: 2·1.1 h) and the force loop's
//!   symmetric build (I02: 3√2 h; CW03: 3 h; M4: 2 h), and the reverse index of the I02 lists
//!   (`i02-reverse`, `Neighbours::compute_reverse`);
//! - `phases/density/n{N}`: `compute_density` with the scheme's adaptive h (its gather build
//!   included), from converged h as in a running simulation; `fixed-h` is one build + one sum;
//! - `phases/gradients/n{N}`: `Gradients::compute` over the density's gather lists, ∇ρ only (the
//!   cubic interpolant) and ∇ρ, ∇P, ∇v (second order);
//! - `phases/force/n{N}`: `ForceScheme::forces` (over the force lists with their reverse index,
//!   as in the driver) with a `Ctx` of the scheme's Courant step, every
//!   scheme × Riemann solver × interpolant at N = 10^4, the exact/linear variants at 10^5
//!   (all of them with `GSPH_BENCH_FULL=1`);
//! - `phases/step/n{N}`: `Simulation::advance` on 1 and 2 threads (a 1- or 2-thread rayon pool),
//!   and on one thread with force lists kept across steps (`RunConfig::skin` = 0.1, `…/skin0.1`);
//! - `phases/riemann_shear`: the solvers alone on the first-order pair states of the shear
//!   scene (throughput = solves), to split the force loop into Riemann solves and the rest;
//!   `…/lanes8/…` the same states in batches of 8 (`RiemannSolver::solve_lanes`, as the force
//!   loop calls them).
//!
//! The phase groups run on a 1-thread pool (`t1`); at N = 10^5 in f64 the phases of the
//! reference scheme (gsph2/exact/linear) also run on 2 threads (`t2`).
//!
//! Every group exists twice: `phases/...` timed by the wall clock (criterion's default) and
//! `phases-cpu/...` timed by the CPU time of the process ([`ProcessCpuTime`]), which does not
//! count time spent waiting for a core and so measures the work on a shared machine. The CPU
//! groups run only with `GSPH_BENCH_CPU=1`:
//! `GSPH_BENCH_CPU=1 cargo bench --bench gsph -- 'phases-cpu/.*/f64/'`.
//!
//! Scenes are built lazily, once per (precision, kernel, N), inside the first benchmark that
//! needs them, so a filtered run builds only what it measures. Under `cargo test --benches`
//! (criterion's test mode: one iteration each) the scenes are shrunk to nx = 32 and 40 so that
//! the smoke test stays quick. Group settings (sample size 10, warm-up 1 s, measurement 3 s
//! at N = 10^4 and 5 s at 10^5, flat sampling) give way to `--sample-size`, `--warm-up-time` and
//! `--measurement-time` on the command line.

use std::cell::OnceCell;
use std::time::Duration;

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{BenchmarkGroup, Criterion, SamplingMode, Throughput};
use gsph::density::{HMode, compute_density};
use gsph::interpolant::Linear;
use gsph::kernel::{CubicSpline, Gaussian, Kernel};
use gsph::neighbours::{Neighbours, Reach};
use gsph::riemann::{
    Acoustic, Adaptive, Exact, Hllc, RiemannSolver, StarLanes, State, StateLanes, VanLeer,
};
use gsph::scheme::Ctx;
use gsph::scheme::gradients::{Gradients, Wanted};
use gsph::select::{Family, SchemeSpec, SchemeVisitor, SolverKind};
use gsph::{
    Derivatives, Domain, ForceScheme, Gsph, IdealGas, Order, Particles, Real, RunConfig,
    Simulation, StandardSph,
};
use std::hint::black_box;

// ---------------------------------------------------------------------------------------------
// The scene (same as examples/shear.rs)

/// McNally's smooth shear layer (`gsph::scene::shear_layer`), h = η Δx.
fn shear_scene<T: Real>(nx: usize, eta: f64) -> (Domain<T, 2>, IdealGas<T>, Particles<T, 2>) {
    let gsph::Scene {
        domain,
        eos,
        particles,
    } = gsph::scene::shear_layer(nx, eta).expect("shear scene");
    (domain, eos, particles)
}

// ---------------------------------------------------------------------------------------------
// Prepared states, built lazily

/// The density kernel of a scheme family.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Gaussian, η = 1.5 (I02 first and second order).
    Gauss,
    /// M4 cubic spline, η = 1.2 (standard SPH and CW03).
    M4,
}

impl Kind {
    fn of(family: Family) -> Self {
        // The kernels of `gsph::select`: standard SPH and CW03 share M4.
        match family {
            Family::Sph | Family::Cw03 => Kind::M4,
            Family::Gsph1 | Family::Gsph2 => Kind::Gauss,
        }
    }
    fn label(self) -> &'static str {
        match self {
            Kind::Gauss => "gaussian",
            Kind::M4 => "m4",
        }
    }
    fn support(self) -> f64 {
        match self {
            Kind::Gauss => 3.0,
            Kind::M4 => 2.0,
        }
    }
    /// The h mode of the family's scheme (as its constructor sets it).
    fn h_mode(self) -> HMode {
        match self {
            Kind::Gauss => Gsph::i02(Gaussian, Linear, Exact::default(), Order::Second, 1.5).h_mode,
            Kind::M4 => StandardSph::new(CubicSpline, 1.2).h_mode,
        }
    }
}

/// The scene after a density phase: h, ρ, P, c set and the gather lists of that phase.
struct Prepared<T: Real> {
    domain: Domain<T, 2>,
    eos: IdealGas<T>,
    particles: Particles<T, 2>,
    gather: Neighbours<T, 2>,
}

impl<T: Real> Prepared<T> {
    fn ctx(&self, dt: T) -> Ctx<'_, T, 2> {
        Ctx {
            domain: &self.domain,
            eos: &self.eos,
            dt,
        }
    }
}

fn density_with<T: Real>(kind: Kind, p: &mut Prepared<T>) {
    let h_mode = kind.h_mode();
    let r = match kind {
        Kind::Gauss => compute_density(
            &Gaussian,
            &p.eos,
            &p.domain,
            &mut p.particles,
            &mut p.gather,
            h_mode,
        ),
        Kind::M4 => compute_density(
            &CubicSpline,
            &p.eos,
            &p.domain,
            &mut p.particles,
            &mut p.gather,
            h_mode,
        ),
    };
    r.expect("density of the shear scene");
}

/// Mean number of gather-list entries within `radius · h_i`.
fn mean_within<T: Real>(nb: &Neighbours<T, 2>, p: &Particles<T, 2>, radius: f64) -> f64 {
    let mut count = 0usize;
    for i in 0..p.len() {
        let lim = T::c(radius) * p.h[i];
        count += nb.pairs(i, &p.x).filter(|pair| pair.r < lim).count();
    }
    count as f64 / p.len() as f64
}

fn prepare<T: Real>(kind: Kind, nx: usize) -> Prepared<T> {
    let eta = match kind {
        Kind::Gauss => 1.5,
        Kind::M4 => 1.2,
    };
    let (domain, eos, particles) = shear_scene::<T>(nx, eta);
    let mut p = Prepared {
        domain,
        eos,
        particles,
        gather: Neighbours::new(),
    };
    // Twice: the second pass starts from converged h, as in a running simulation.
    density_with(kind, &mut p);
    density_with(kind, &mut p);
    // Neighbour counts of every loop, printed once per scene.
    let s = kind.support();
    let mut nb = Neighbours::new();
    let mut sym = |reach: f64| {
        nb.build(
            &p.domain,
            &p.particles.x,
            &p.particles.h,
            T::c(reach),
            Reach::Symmetric,
        )
        .expect("force lists");
        nb.mean_count()
    };
    let force = match kind {
        Kind::Gauss => format!(
            "force list I02 (3√2 h) {:.1}, CW03 (3 h) {:.1}",
            sym(3.0 * std::f64::consts::SQRT_2),
            sym(3.0)
        ),
        Kind::M4 => format!("force list (2 h) {:.1}", sym(2.0)),
    };
    println!(
        "phases: shear nx = {nx} (N = {}), {} {}: density gather list ({}·{} h) {:.1} entries, \
         {:.1} within the support {} h; {force}",
        p.particles.len(),
        kind.label(),
        T::NAME,
        s,
        gsph::density::MARGIN,
        p.gather.mean_count(),
        mean_within(&p.gather, &p.particles, s),
        s
    );
    p
}

/// Lazily built states for the sizes of this run, per kind.
struct Scenes<T: Real> {
    nx: Vec<usize>,
    cells: Vec<[OnceCell<Prepared<T>>; 2]>,
}

impl<T: Real> Scenes<T> {
    fn new(nx: &[usize]) -> Self {
        Self {
            nx: nx.to_vec(),
            cells: nx
                .iter()
                .map(|_| [OnceCell::new(), OnceCell::new()])
                .collect(),
        }
    }
    fn get(&self, kind: Kind, k: usize) -> &Prepared<T> {
        let slot = match kind {
            Kind::Gauss => 0,
            Kind::M4 => 1,
        };
        self.cells[k][slot].get_or_init(|| prepare(kind, self.nx[k]))
    }
}

// ---------------------------------------------------------------------------------------------
// Run settings

struct Settings {
    /// Group name prefix: `phases` (wall time) or `phases-cpu` (process CPU time).
    prefix: &'static str,
    /// Criterion's test mode (`cargo test --benches`): one iteration per benchmark.
    test_mode: bool,
    full: bool,
    cli_sample_size: bool,
    cli_warm_up: bool,
    cli_measurement: bool,
    pools: [rayon::ThreadPool; 2],
}

impl Settings {
    fn new(prefix: &'static str) -> Self {
        let args: Vec<String> = std::env::args().collect();
        let has = |s: &str| {
            args.iter()
                .any(|a| a == s || a.starts_with(&format!("{s}=")))
        };
        let pool = |k| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(k)
                .build()
                .expect("rayon pool")
        };
        Self {
            prefix,
            test_mode: !has("--bench") || has("--test"),
            full: std::env::var("GSPH_BENCH_FULL").is_ok_and(|v| v != "0" && !v.is_empty()),
            cli_sample_size: has("--sample-size"),
            cli_warm_up: has("--warm-up-time"),
            cli_measurement: has("--measurement-time"),
            pools: [pool(1), pool(2)],
        }
    }
    fn pool(&self, threads: usize) -> &rayon::ThreadPool {
        &self.pools[threads - 1]
    }
    /// The lattice sides of this run: N = 10^4 and ~10^5 (tiny in test mode).
    fn sizes(&self) -> Vec<usize> {
        if self.test_mode {
            vec![32, 40]
        } else {
            vec![100, 316]
        }
    }
    fn group<'a, M: Measurement>(
        &self,
        c: &'a mut Criterion<M>,
        name: &str,
        n: usize,
        large: bool,
    ) -> BenchmarkGroup<'a, M> {
        let mut g = c.benchmark_group(format!("{}/{name}/n{n}", self.prefix));
        g.throughput(Throughput::Elements(n as u64));
        if !self.cli_sample_size {
            g.sample_size(10);
        }
        if !self.cli_warm_up {
            g.warm_up_time(Duration::from_secs(1));
        }
        if !self.cli_measurement {
            g.measurement_time(Duration::from_secs(if large { 5 } else { 3 }));
        }
        // Iterations take milliseconds to seconds: flat sampling keeps it to ~10 of them.
        g.sampling_mode(SamplingMode::Flat);
        g
    }
}

/// Thread counts of the phase benchmarks: 1, and also 2 for the large f64 scene.
fn phase_threads<T: Real>(large: bool) -> &'static [usize] {
    if large && T::NAME == "f64" {
        &[1, 2]
    } else {
        &[1]
    }
}

// ---------------------------------------------------------------------------------------------
// Visitors registering the force and step benchmarks of one concrete scheme

/// Which benchmark a [`Register`] adds.
#[derive(Clone, Copy, PartialEq)]
enum Phase {
    /// `ForceScheme::forces` on prepared lists and workspace.
    Force,
    /// `Simulation::advance` with force lists of this relative skin (`RunConfig::skin`).
    Step(f64),
}

/// Registers the force or step benchmark of one concrete scheme.
struct Register<'s, 'g, 'c, T: Real, M: Measurement> {
    phase: Phase,
    g: &'g mut BenchmarkGroup<'c, M>,
    id: String,
    scenes: &'s Scenes<T>,
    kind: Kind,
    k: usize,
    pool: &'s rayon::ThreadPool,
}

impl<T: Real, M: Measurement> SchemeVisitor<T, 2> for Register<'_, '_, '_, T, M> {
    type Output = ();
    fn visit<S: ForceScheme<T, 2>>(self, scheme: S) {
        match self.phase {
            Phase::Force => self.force(scheme),
            Phase::Step(skin) => self.step(scheme, skin),
        }
    }
}

impl<T: Real, M: Measurement> Register<'_, '_, '_, T, M> {
    fn force<S: ForceScheme<T, 2>>(self, scheme: S) {
        let (scenes, kind, k, pool) = (self.scenes, self.kind, self.k, self.pool);
        type State<T, W> = (Particles<T, 2>, Neighbours<T, 2>, W, Derivatives<T, 2>, T);
        let mut state: Option<State<T, S::Workspace>> = None;
        self.g.bench_function(&self.id, |b| {
            let p = scenes.get(kind, k);
            let (particles, nb, ws, out, dt) = state.get_or_insert_with(|| {
                // The scheme's own density and gradient phases fill its workspace (e.g. the
                // grad-h factors of standard SPH); then the force lists of its reach.
                let ctx = p.ctx(T::zero());
                let mut particles = p.particles.clone();
                let mut gather = Neighbours::new();
                let mut ws = S::Workspace::default();
                scheme
                    .density(&ctx, &mut particles, &mut gather, &mut ws)
                    .expect("density");
                if scheme.needs_gradients() {
                    scheme
                        .gradients(&ctx, &particles, &gather, &mut ws)
                        .expect("gradients");
                }
                drop(gather);
                let mut nb = Neighbours::new();
                nb.build(
                    &p.domain,
                    &particles.x,
                    &particles.h,
                    scheme.force_reach(),
                    Reach::Symmetric,
                )
                .expect("force lists");
                // As the driver does: the pair-once loop of GSPH reads the reverse index.
                if scheme.uses_reverse() {
                    nb.compute_reverse();
                }
                let (dt, _) = scheme.time_step(&ctx, &particles, &nb, &ws);
                let n = particles.len();
                (particles, nb, ws, Derivatives::zeros(n), dt)
            });
            let ctx = p.ctx(*dt);
            let scheme = &scheme;
            let particles = &*particles;
            b.iter(|| {
                pool.install(|| scheme.forces(&ctx, particles, nb, ws, out).expect("forces"))
            });
        });
    }

    fn step<S: ForceScheme<T, 2>>(self, scheme: S, skin: f64) {
        let (scenes, kind, k, pool) = (self.scenes, self.kind, self.k, self.pool);
        let mut scheme = Some(scheme);
        let mut sim: Option<Simulation<T, 2, S>> = None;
        self.g.bench_function(&self.id, |b| {
            let sim = sim.get_or_insert_with(|| {
                let p = scenes.get(kind, k);
                Simulation::new(
                    scheme.take().expect("scheme used once"),
                    p.domain,
                    p.eos,
                    p.particles.clone(),
                    RunConfig {
                        skin,
                        ..RunConfig::default()
                    },
                )
                .expect("simulation")
            });
            b.iter(|| pool.install(|| sim.advance(f64::INFINITY).expect("step")));
        });
    }
}

// ---------------------------------------------------------------------------------------------
// The groups

/// A scheme of the benches by its name.
fn spec(name: &str) -> SchemeSpec {
    name.parse().expect("the benches name valid schemes")
}

/// The force variants: every scheme × solver × interpolant (`all`) or the exact/linear ones.
fn force_specs(all: bool) -> Vec<SchemeSpec> {
    let solvers: &[SolverKind] = if all {
        SolverKind::ALL
    } else {
        &[SolverKind::Exact]
    };
    let interps: &[&str] = if all {
        &["linear", "cubic"]
    } else {
        &["linear"]
    };
    let mut v = vec![spec("sph")];
    for s in solvers {
        v.push(spec(&format!("cw03/{s}")));
    }
    for family in ["gsph1", "gsph2"] {
        for s in solvers {
            for i in interps {
                v.push(spec(&format!("{family}/{s}/{i}")));
            }
        }
    }
    v
}

fn bench_neighbours<T: Real, M: Measurement>(
    c: &mut Criterion<M>,
    set: &Settings,
    scenes: &Scenes<T>,
    k: usize,
) {
    let large = k > 0;
    let n = scenes.nx[k] * scenes.nx[k];
    let mut g = set.group(c, "neighbours", n, large);
    let builds = [
        (
            Kind::Gauss,
            "gaussian-gather-3x1.1h",
            3.0 * gsph::density::MARGIN,
            Reach::Gather,
        ),
        (
            Kind::Gauss,
            "i02-symmetric-3sqrt2h",
            3.0 * std::f64::consts::SQRT_2,
            Reach::Symmetric,
        ),
        (Kind::Gauss, "cw03-symmetric-3h", 3.0, Reach::Symmetric),
        (
            Kind::M4,
            "m4-gather-2x1.1h",
            2.0 * gsph::density::MARGIN,
            Reach::Gather,
        ),
        (Kind::M4, "m4-symmetric-2h", 2.0, Reach::Symmetric),
    ];
    for (kind, label, kappa, reach) in builds {
        for &t in phase_threads::<T>(large) {
            let pool = set.pool(t);
            let mut nb: Option<Neighbours<T, 2>> = None;
            g.bench_function(format!("{label}/{}/t{t}", T::NAME), |b| {
                let p = scenes.get(kind, k);
                let nb = nb.get_or_insert_with(Neighbours::new);
                b.iter(|| {
                    pool.install(|| {
                        nb.build(
                            &p.domain,
                            &p.particles.x,
                            &p.particles.h,
                            T::c(kappa),
                            reach,
                        )
                        .expect("build")
                    })
                });
            });
        }
    }
    // The reverse index of the I02 lists, as the driver computes it after the build.
    for &t in phase_threads::<T>(large) {
        let pool = set.pool(t);
        let mut nb: Option<Neighbours<T, 2>> = None;
        g.bench_function(format!("i02-reverse/{}/t{t}", T::NAME), |b| {
            let p = scenes.get(Kind::Gauss, k);
            let nb = nb.get_or_insert_with(|| {
                let mut nb = Neighbours::new();
                let kappa = T::c(3.0 * std::f64::consts::SQRT_2);
                let (x, h) = (&p.particles.x, &p.particles.h);
                nb.build(&p.domain, x, h, kappa, Reach::Symmetric)
                    .expect("build");
                nb
            });
            b.iter(|| pool.install(|| nb.compute_reverse()));
        });
    }
    g.finish();
}

fn bench_density_kernel<T: Real, K: Kernel<T>, M: Measurement>(
    g: &mut BenchmarkGroup<'_, M>,
    id: String,
    kernel: K,
    scenes: &Scenes<T>,
    (kind, k): (Kind, usize),
    h_mode: HMode,
    pool: &rayon::ThreadPool,
) {
    let mut state: Option<(Particles<T, 2>, Neighbours<T, 2>)> = None;
    g.bench_function(id, |b| {
        let p = scenes.get(kind, k);
        let (particles, nb) = state.get_or_insert_with(|| (p.particles.clone(), Neighbours::new()));
        b.iter(|| {
            pool.install(|| {
                compute_density(&kernel, &p.eos, &p.domain, particles, nb, h_mode).expect("density")
            })
        });
    });
}

fn bench_density<T: Real, M: Measurement>(
    c: &mut Criterion<M>,
    set: &Settings,
    scenes: &Scenes<T>,
    k: usize,
) {
    let large = k > 0;
    let n = scenes.nx[k] * scenes.nx[k];
    let mut g = set.group(c, "density", n, large);
    for &t in phase_threads::<T>(large) {
        let pool = set.pool(t);
        let p = T::NAME;
        bench_density_kernel(
            &mut g,
            format!("gaussian-eta1.5/{p}/t{t}"),
            Gaussian,
            scenes,
            (Kind::Gauss, k),
            Kind::Gauss.h_mode(),
            pool,
        );
        bench_density_kernel(
            &mut g,
            format!("gaussian-fixed-h/{p}/t{t}"),
            Gaussian,
            scenes,
            (Kind::Gauss, k),
            HMode::Fixed { eta: 1.5 },
            pool,
        );
        bench_density_kernel(
            &mut g,
            format!("m4-eta1.2/{p}/t{t}"),
            CubicSpline,
            scenes,
            (Kind::M4, k),
            Kind::M4.h_mode(),
            pool,
        );
    }
    g.finish();
}

fn bench_gradients<T: Real, M: Measurement>(
    c: &mut Criterion<M>,
    set: &Settings,
    scenes: &Scenes<T>,
    k: usize,
) {
    let large = k > 0;
    let n = scenes.nx[k] * scenes.nx[k];
    let mut g = set.group(c, "gradients", n, large);
    let cases = [
        (
            "rho",
            Wanted {
                rho: true,
                p: false,
                v: false,
            },
        ),
        (
            "rho_p_v",
            Wanted {
                rho: true,
                p: true,
                v: true,
            },
        ),
    ];
    for (label, wanted) in cases {
        for &t in phase_threads::<T>(large) {
            let pool = set.pool(t);
            let mut grads: Option<Gradients<T, 2>> = None;
            g.bench_function(format!("{label}/{}/t{t}", T::NAME), |b| {
                let p = scenes.get(Kind::Gauss, k);
                let grads = grads.get_or_insert_with(Gradients::default);
                b.iter(|| {
                    pool.install(|| grads.compute(&Gaussian, &p.particles, &p.gather, wanted))
                });
            });
        }
    }
    g.finish();
}

fn bench_force<T: Real, M: Measurement>(
    c: &mut Criterion<M>,
    set: &Settings,
    scenes: &Scenes<T>,
    k: usize,
) {
    let large = k > 0;
    let n = scenes.nx[k] * scenes.nx[k];
    let mut g = set.group(c, "force", n, large);
    for s in force_specs(!large || set.full) {
        let reference = s == SchemeSpec::default();
        let threads: &[usize] = if reference {
            phase_threads::<T>(large)
        } else {
            &[1]
        };
        for &t in threads {
            s.visit::<T, 2, _>(Register {
                phase: Phase::Force,
                g: &mut g,
                id: format!("{s}/{}/t{t}", T::NAME),
                scenes,
                kind: Kind::of(s.family()),
                k,
                pool: set.pool(t),
            });
        }
    }
    g.finish();
}

fn bench_step<T: Real, M: Measurement>(
    c: &mut Criterion<M>,
    set: &Settings,
    scenes: &Scenes<T>,
    k: usize,
) {
    let large = k > 0;
    let n = scenes.nx[k] * scenes.nx[k];
    let mut g = set.group(c, "step", n, large);
    let families: &[Family] = if large && !set.full {
        &[Family::Sph, Family::Gsph2]
    } else {
        &[Family::Sph, Family::Cw03, Family::Gsph1, Family::Gsph2]
    };
    // The default lists on 1 and 2 threads, and lists kept with a skin of 0.1 on one.
    for &family in families {
        let s = SchemeSpec::of(family);
        for (t, skin) in [(1, 0.0), (2, 0.0), (1, 0.1)] {
            let kept = if skin > 0.0 {
                format!("/skin{skin}")
            } else {
                String::new()
            };
            s.visit::<T, 2, _>(Register {
                phase: Phase::Step(skin),
                g: &mut g,
                id: format!("{s}/{}/t{t}{kept}", T::NAME),
                scenes,
                kind: Kind::of(family),
                k,
                pool: set.pool(t),
            });
        }
    }
    g.finish();
}

/// Number of pair states of the Riemann microbenchmark.
const PAIRS: usize = 16384;

/// First-order Riemann states (left = j, right = i, normal velocities) of the I02 force pairs
/// of every 8th particle of the smallest Gaussian scene, `PAIRS` of them (cycled if fewer).
fn shear_pair_states<T: Real>(p: &Prepared<T>) -> Vec<(State<T>, State<T>)> {
    let mut nb = Neighbours::new();
    nb.build(
        &p.domain,
        &p.particles.x,
        &p.particles.h,
        T::c(3.0 * std::f64::consts::SQRT_2),
        Reach::Symmetric,
    )
    .expect("force lists");
    let q = &p.particles;
    let mut out = Vec::with_capacity(PAIRS);
    'outer: for i in (0..q.len()).step_by(8) {
        for pair in nb.pairs(i, &q.x).apart() {
            let (j, im) = (pair.j, pair.image);
            let ev = pair.xij / pair.r;
            out.push((
                State {
                    rho: q.rho[j],
                    p: q.p[j],
                    u: im.vector(&q.v[j]).dot(&ev),
                },
                State {
                    rho: q.rho[i],
                    p: q.p[i],
                    u: q.v[i].dot(&ev),
                },
            ));
            if out.len() == PAIRS {
                break 'outer;
            }
        }
    }
    let have = out.len();
    for k in have..PAIRS {
        out.push(out[k % have]);
    }
    out
}

fn solve_all<T: Real, S: RiemannSolver<T>>(solver: S, set: &[(State<T>, State<T>)], g: T) -> T {
    let mut acc = T::zero();
    for (l, r) in set {
        if let Ok(s) = solver.solve(black_box(l), black_box(r), black_box(g)) {
            acc += s.p + s.u;
        }
    }
    acc
}

/// [`solve_all`] in batches of 8 lanes ([`RiemannSolver::solve_lanes`]).
fn solve_all_lanes<T: Real, S: RiemannSolver<T>>(solver: S, set: &[Lanes8<T>], g: T) -> T {
    let mut acc = T::zero();
    let mut out = StarLanes::default();
    for (l, r) in set {
        if solver
            .solve_lanes(black_box(l), black_box(r), black_box(g), &mut out)
            .is_ok()
        {
            for k in 0..8 {
                acc += out.p[k] + out.u[k];
            }
        }
    }
    acc
}

/// Pair states in batches of 8 lanes.
type Lanes8<T> = (StateLanes<T, 8>, StateLanes<T, 8>);

fn in_lanes<T: Real>(set: &[(State<T>, State<T>)]) -> Vec<Lanes8<T>> {
    set.chunks_exact(8)
        .map(|c| {
            let (mut l, mut r) = (StateLanes::default(), StateLanes::default());
            for (k, (a, b)) in c.iter().enumerate() {
                l.set(k, a);
                r.set(k, b);
            }
            (l, r)
        })
        .collect()
}

/// The shear scene's first-order pair states and γ.
type PairStates<T> = (Vec<(State<T>, State<T>)>, T);

fn bench_riemann_shear<T: Real, M: Measurement>(
    c: &mut Criterion<M>,
    set: &Settings,
    scenes: &Scenes<T>,
) {
    let states: OnceCell<PairStates<T>> = OnceCell::new();
    let get = || {
        states.get_or_init(|| {
            let p = scenes.get(Kind::Gauss, 0);
            (shear_pair_states(p), p.eos.gamma())
        })
    };
    let mut g = c.benchmark_group(format!("{}/riemann_shear", set.prefix));
    g.throughput(Throughput::Elements(PAIRS as u64));
    if !set.cli_sample_size {
        g.sample_size(20);
    }
    if !set.cli_warm_up {
        g.warm_up_time(Duration::from_secs(1));
    }
    if !set.cli_measurement {
        g.measurement_time(Duration::from_secs(2));
    }
    g.bench_function(format!("exact/{}", T::NAME), |b| {
        let (st, gamma) = get();
        b.iter(|| solve_all(Exact::default(), st, *gamma))
    });
    g.bench_function(format!("vanleer/{}", T::NAME), |b| {
        let (st, gamma) = get();
        b.iter(|| solve_all(VanLeer::default(), st, *gamma))
    });
    g.bench_function(format!("hllc/{}", T::NAME), |b| {
        let (st, gamma) = get();
        b.iter(|| solve_all(Hllc, st, *gamma))
    });
    g.bench_function(format!("acoustic/{}", T::NAME), |b| {
        let (st, gamma) = get();
        b.iter(|| solve_all(Acoustic, st, *gamma))
    });
    g.bench_function(format!("adaptive/{}", T::NAME), |b| {
        let (st, gamma) = get();
        b.iter(|| solve_all(Adaptive::default(), st, *gamma))
    });
    let batches: OnceCell<Vec<Lanes8<T>>> = OnceCell::new();
    let get_lanes = || batches.get_or_init(|| in_lanes(&get().0));
    g.bench_function(format!("lanes8/exact/{}", T::NAME), |b| {
        let (st, gamma) = (get_lanes(), get().1);
        b.iter(|| solve_all_lanes(Exact::default(), st, gamma))
    });
    g.bench_function(format!("lanes8/adaptive/{}", T::NAME), |b| {
        let (st, gamma) = (get_lanes(), get().1);
        b.iter(|| solve_all_lanes(Adaptive::default(), st, gamma))
    });
    g.finish();
}

fn bench_precision<T: Real, M: Measurement>(c: &mut Criterion<M>, set: &Settings) {
    let scenes = Scenes::<T>::new(&set.sizes());
    for k in 0..scenes.nx.len() {
        bench_neighbours(c, set, &scenes, k);
        bench_density(c, set, &scenes, k);
        bench_gradients(c, set, &scenes, k);
        bench_force(c, set, &scenes, k);
        bench_step(c, set, &scenes, k);
    }
    bench_riemann_shear(c, set, &scenes);
}

/// Registers the per-phase benchmarks (f64 first, then f32), timed with the wall clock.
pub fn benches(c: &mut Criterion) {
    let set = Settings::new("phases");
    bench_precision::<f64, _>(c, &set);
    bench_precision::<f32, _>(c, &set);
}

// ---------------------------------------------------------------------------------------------
// The same benchmarks timed by process CPU time

/// CPU time of the whole process (all threads), [`gsph::timing::process_cpu_time`]: unlike the
/// wall clock it does not count the time a runnable thread waits for a core, so it measures the
/// work of a phase on a machine shared with other jobs. On 1 thread it equals the wall time of an
/// idle machine; on k threads it is the total work (k × wall at perfect efficiency, plus any
/// spinning of idle rayon workers), so it does not show serial sections — use wall time on an
/// idle machine for parallel efficiency.
pub struct ProcessCpuTime;

fn process_cpu_time() -> Duration {
    gsph::timing::process_cpu_time()
        .expect("process CPU time needs Linux /proc/self/task/*/schedstat")
}

static WALL: WallTime = WallTime;

impl Measurement for ProcessCpuTime {
    type Intermediate = Duration;
    type Value = Duration;
    fn start(&self) -> Duration {
        process_cpu_time()
    }
    fn end(&self, start: Duration) -> Duration {
        process_cpu_time().saturating_sub(start)
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, v: &Duration) -> f64 {
        v.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        // Values are nanoseconds, as for the wall clock.
        WALL.formatter()
    }
}

/// The per-phase benchmarks timed by process CPU time, as groups `phases-cpu/...`; they run
/// when `GSPH_BENCH_CPU=1` is set (and in criterion's test mode), e.g.
/// `GSPH_BENCH_CPU=1 cargo bench --bench gsph -- phases-cpu/`.
pub fn benches_cpu(c: &mut Criterion<ProcessCpuTime>) {
    let set = Settings::new("phases-cpu");
    let wanted = std::env::var("GSPH_BENCH_CPU").is_ok_and(|v| v != "0" && !v.is_empty());
    if !(wanted || set.test_mode) {
        return;
    }
    bench_precision::<f64, _>(c, &set);
    bench_precision::<f32, _>(c, &set);
}
