//! Properties every scheme must have: conservation, antisymmetry, uniform states, Galilean
//! invariance, and the behaviour of a run that goes wrong.

use gsph::diagnostics::totals;
use gsph::interpolant::{Cubic, Linear};
use gsph::kernel::{CubicSpline, Gaussian};
use gsph::nalgebra::SVector;
use gsph::riemann::{Acoustic, Exact, Hllc, VanLeer};
use gsph::scene::lattice;
use gsph::{
    Boundary, Domain, Error, ForceScheme, Gsph, IdealGas, Order, Particles, Quantity, RunConfig,
    Simulation, StandardSph,
};
use quickcheck::{QuickCheck, TestResult};

use crate::common::random_box;

/// Calls `f` with every scheme family (and a spread of solvers and interpolants).
macro_rules! for_each_scheme {
    (|$s:ident, $eta:ident| $body:expr) => {{
        {
            let $s = StandardSph::new(CubicSpline, 1.2);
            let $eta = 1.2;
            $body
        }
        {
            let $s = Gsph::cw03(Gaussian, Exact::default(), 1.5);
            let $eta = 1.5;
            $body
        }
        {
            let $s = Gsph::i02(Gaussian, Linear, Exact::default(), Order::First, 1.5);
            let $eta = 1.5;
            $body
        }
        {
            let $s = Gsph::i02(Gaussian, Linear, Hllc, Order::Second, 1.5);
            let $eta = 1.5;
            $body
        }
        {
            let $s = Gsph::i02(
                Gaussian,
                Cubic::default(),
                VanLeer::default(),
                Order::Second,
                1.5,
            );
            let $eta = 1.5;
            $body
        }
        {
            let $s = Gsph::i02(Gaussian, Linear, Acoustic, Order::Second, 1.5);
            let $eta = 1.5;
            $body
        }
    }};
}

fn no_sort() -> RunConfig {
    RunConfig {
        sort_every: 0,
        skin: 0.0,
        ..RunConfig::default()
    }
}

/// Relative momentum drift and relative energy drift over `steps` steps of a random periodic box.
fn drifts<S: ForceScheme<f64, D>, const D: usize>(
    s: S,
    eta: f64,
    seed: u64,
    n: usize,
    steps: usize,
) -> (f64, f64) {
    let (domain, eos, p) = random_box::<D>(seed, n, 0.3, eta);
    let mut sim = Simulation::new(s, domain, eos, p, RunConfig::default()).unwrap();
    let t0 = totals(sim.particles());
    let scale: f64 = (0..sim.particles().len())
        .map(|i| sim.particles().m[i] * sim.particles().v[i].norm())
        .sum();
    for _ in 0..steps {
        sim.advance(f64::INFINITY).unwrap();
    }
    let t1 = totals(sim.particles());
    (
        (t1.momentum - t0.momentum).norm() / scale,
        (t1.energy() - t0.energy()).abs() / t0.energy(),
    )
}

/// Momentum is conserved to round-off for every scheme (periodic box, random velocities);
/// energy to round-off for GSPH and CW03 with the I02 step. Bound: 1e-13 relative, ~500 ε for
/// ~10^4 pair terms summed in f64 over 15 steps.
#[test]
fn conservation_in_periodic_box() {
    fn check(seed: u64) -> TestResult {
        let mut out = TestResult::passed();
        for_each_scheme!(|s, eta| {
            let name = ForceScheme::<f64, 1>::name(&s);
            let gsph = !name.starts_with("sph");
            let (dp1, de1) = drifts::<_, 1>(s, eta, seed, 64, 15);
            let (dp2, de2) = drifts::<_, 2>(s, eta, seed, 16, 15);
            if dp1 > 1e-13 || dp2 > 1e-13 {
                out = TestResult::error(format!(
                    "{name}: momentum drift {dp1:e} (1-D), {dp2:e} (2-D)"
                ));
            }
            if gsph && (de1 > 1e-13 || de2 > 1e-13) {
                out =
                    TestResult::error(format!("{name}: energy drift {de1:e} (1-D), {de2:e} (2-D)"));
            }
        });
        out
    }
    QuickCheck::new()
        .tests(3)
        .quickcheck(check as fn(u64) -> TestResult);
}

/// Standard SPH with KDK conserves energy to the leapfrog's truncation error, O(Δt²) over a
/// fixed time span: on a random box (15 steps at Courant number C = 0.3, 30 at 0.15, 60 at
/// 0.075) the relative energy drift falls with C at an observed order
/// log₂(ΔE(C)/ΔE(C/2)) above 1.5 between 0.15 and 0.075, which a second-order integrator
/// reaches and a first-order one does not (measured 1.71 in 1-D, 1.85 in 2-D; 1.0-1.6 between
/// 0.3 and 0.15, before the asymptotic range). The h iteration does not contribute: its
/// tolerance from 1e-6 to 1e-12 leaves the drift unchanged to four digits.
#[test]
fn standard_sph_energy_error_is_second_order_in_the_step() {
    let drift = |courant: f64, seed: u64, two_d: bool| {
        let mut s = StandardSph::new(CubicSpline, 1.2);
        s.courant = courant;
        let steps = (4.5 / courant).round() as usize;
        if two_d {
            drifts::<_, 2>(s, 1.2, seed, 16, steps).1
        } else {
            drifts::<_, 1>(s, 1.2, seed, 64, steps).1
        }
    };
    for seed in [1, 2] {
        for two_d in [false, true] {
            let (coarse, fine) = (drift(0.15, seed, two_d), drift(0.075, seed, two_d));
            let order = (coarse / fine).log2();
            assert!(
                order > 1.5,
                "seed {seed}, 2-D {two_d}: drift {coarse:e} at C = 0.15, {fine:e} at 0.075, order {order}"
            );
        }
    }
}

/// Two or three particles in an open box, each with its own h, mass and state: Σ m_i a_i = 0 to
/// round-off, for every scheme, in 1-D, 2-D and 3-D.
#[test]
fn pair_forces_are_antisymmetric() {
    fn check<const D: usize>(seed: u64) -> TestResult {
        let mut rng = crate::common::Rng(seed);
        let k = 2 + (seed % 2) as usize;
        let x: Vec<SVector<f64, D>> = (0..k).map(|_| rng.vector::<D>(0.45, 0.55)).collect();
        let v = (0..k).map(|_| rng.vector::<D>(-0.2, 0.2)).collect();
        let m = (0..k).map(|_| rng.range(0.5, 2.0)).collect();
        let u = (0..k).map(|_| rng.range(0.5, 2.0)).collect();
        let h = (0..k).map(|_| rng.range(0.1, 0.2)).collect();
        let domain =
            Domain::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Open).unwrap();
        let base = Particles::new(gsph::ParticleInit { x, v, m, u, h }).unwrap();
        let mut out = TestResult::passed();
        for_each_scheme!(|s, _eta| {
            let mut s = s;
            s.h_mode = gsph::density::HMode::Fixed {
                eta: s.h_mode.eta(),
            };
            let name = ForceScheme::<f64, D>::name(&s);
            let mut sim = Simulation::new(
                s,
                domain,
                IdealGas::new(1.4).unwrap(),
                base.clone(),
                no_sort(),
            )
            .unwrap();
            sim.evaluate().unwrap();
            let p = sim.particles();
            let a = &sim.derivatives().a;
            let net: SVector<f64, D> = (0..k).map(|i| a[i] * p.m[i]).sum();
            let scale: f64 = (0..k).map(|i| (a[i] * p.m[i]).norm()).sum();
            if scale == 0.0 || net.norm() > 1e-14 * scale {
                out = TestResult::error(format!(
                    "{name} D={D}: net force {:e} of {scale:e}",
                    net.norm()
                ));
            }
        });
        out
    }
    QuickCheck::new()
        .tests(30)
        .quickcheck(check::<1> as fn(u64) -> TestResult);
    QuickCheck::new()
        .tests(30)
        .quickcheck(check::<2> as fn(u64) -> TestResult);
    QuickCheck::new()
        .tests(30)
        .quickcheck(check::<3> as fn(u64) -> TestResult);
}

/// A uniform state (lattice, uniform ρ, P, v) stays uniform: after 10 steps every density is
/// unchanged and every particle has moved by v t, to round-off (1e-12).
#[test]
fn uniform_state_stays_uniform() {
    fn run<S: ForceScheme<f64, D>, const D: usize>(s: S, eta: f64) {
        let n = if D == 1 { 64 } else { 16 };
        let dx = 1.0 / n as f64;
        let domain =
            Domain::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Periodic).unwrap();
        let x = lattice(SVector::zeros(), SVector::repeat(1.0), [n; D]);
        let np = x.len();
        let v0 = SVector::<f64, D>::from_fn(|a, _| 0.3 - 0.1 * a as f64);
        let p = Particles::new(gsph::ParticleInit {
            x: x.clone(),
            v: vec![v0; np],
            m: vec![dx.powi(D as i32); np],
            u: vec![1.5; np],
            h: vec![eta * dx; np],
        })
        .unwrap();
        let name = s.name();
        let mut sim =
            Simulation::new(s, domain, IdealGas::new(5.0 / 3.0).unwrap(), p, no_sort()).unwrap();
        let rho0 = {
            sim.refresh().unwrap();
            sim.particles().rho[0]
        };
        for _ in 0..10 {
            sim.advance(f64::INFINITY).unwrap();
        }
        sim.refresh().unwrap();
        let t = sim.time();
        for (i, x0) in x.iter().enumerate() {
            let moved = domain.separation(&sim.particles().x[i], x0) - v0 * t;
            assert!(
                moved.norm() < 1e-12,
                "{name} D={D}: particle {i} drifted by {:e}",
                moved.norm()
            );
            assert!(
                (sim.particles().rho[i] / rho0 - 1.0).abs() < 1e-12,
                "{name} D={D}: density changed"
            );
            assert!(
                (sim.particles().v[i] - v0).norm() < 1e-12,
                "{name} D={D}: velocity changed"
            );
        }
    }
    for_each_scheme!(|s, eta| {
        run::<_, 1>(s, eta);
        run::<_, 2>(s, eta);
    });
}

/// The same random run in a frame boosted by V gives the same relative motion: positions
/// differ by V t (modulo the box) and velocities by V, to 1e-9 relative after 10 steps (the
/// time steps differ through the signal velocity only by round-off).
#[test]
fn galilean_invariance() {
    fn run<S: ForceScheme<f64, D> + Copy, const D: usize>(s: S, eta: f64) {
        let n = if D == 1 { 64 } else { 16 };
        let (domain, eos, p) = random_box::<D>(7, n, 0.2, eta);
        let boost = SVector::<f64, D>::from_fn(|a, _| 0.7 + 0.2 * a as f64);
        let mut q = p.clone();
        for v in &mut q.v {
            *v += boost;
        }
        let name = s.name();
        let mut a = Simulation::new(s, domain, eos, p, no_sort()).unwrap();
        let mut b = Simulation::new(s, domain, eos, q, no_sort()).unwrap();
        for _ in 0..10 {
            let da = a.advance(f64::INFINITY).unwrap().dt;
            let db = b.advance(f64::INFINITY).unwrap().dt;
            assert!(
                (da - db).abs() <= 1e-12 * da,
                "{name}: steps differ {da} {db}"
            );
        }
        let t = a.time();
        let vmax = a.particles().v.iter().map(|v| v.norm()).fold(0.0, f64::max);
        for i in 0..a.particles().len() {
            let dx = domain.separation(&b.particles().x[i], &a.particles().x[i]) - boost * t;
            let dv = b.particles().v[i] - a.particles().v[i] - boost;
            assert!(
                dx.norm() < 1e-9,
                "{name} D={D}: particle {i} offset {:e}",
                dx.norm()
            );
            assert!(
                dv.norm() < 1e-9 * (1.0 + vmax),
                "{name} D={D}: particle {i} velocity {:e}",
                dv.norm()
            );
        }
    }
    for_each_scheme!(|s, eta| {
        run::<_, 1>(s, eta);
        run::<_, 2>(s, eta);
    });
}

/// A collapsing time step stops the run with a typed error naming the particle, the step and
/// the time, and leaves the state before that step in place.
#[test]
fn time_step_collapse_is_reported() {
    let (domain, eos, p) = random_box::<2>(3, 16, 0.3, 1.5);
    let config = RunConfig {
        dt_min: 1.0,
        ..no_sort()
    };
    let before = p.clone();
    let mut sim = Simulation::new(
        Gsph::cw03(Gaussian, Exact::default(), 1.5),
        domain,
        eos,
        p,
        config,
    )
    .unwrap();
    let err = sim.advance(10.0).unwrap_err();
    match err {
        Error::TimeStepCollapse {
            dt,
            dt_min,
            when: Some(w),
            ..
        } => {
            assert!(dt < dt_min);
            assert_eq!((w.step, w.time), (0, 0.0));
        }
        e => panic!("unexpected {e}"),
    }
    assert_eq!(sim.particles().x, before.x);
    assert_eq!(sim.particles().v, before.v);
    assert_eq!(sim.particles().u, before.u);
    assert_eq!(sim.step(), 0);
}

/// A step collapse names the particle that limits the step, for both criteria. Courant: one
/// particle with 1000 times the others' sound speed has signal speed 2c against at most c + c_j
/// for its neighbours, so its step is the smallest by a factor near 2. Force criterion
/// (Courant disabled by a huge number): the particle of largest |a_i|/h_i among the evaluated
/// accelerations.
#[test]
fn time_step_collapse_names_the_limiting_particle() {
    let limiter = |sim: &mut Simulation<f64, 2, StandardSph<CubicSpline>>| match sim
        .advance(10.0)
        .unwrap_err()
    {
        Error::TimeStepCollapse { index, .. } => index,
        e => panic!("unexpected {e}"),
    };
    let (domain, eos, mut p) = random_box::<2>(5, 16, 0.0, 1.2);
    p.u[37] *= 1e6;
    let config = RunConfig {
        dt_min: 1.0,
        force_factor: 1e9,
        ..no_sort()
    };
    let sph = StandardSph::new(CubicSpline, 1.2);
    let mut sim = Simulation::new(sph, domain, eos, p, config).unwrap();
    assert_eq!(limiter(&mut sim), 37);

    let (domain, eos, p) = random_box::<2>(5, 16, 0.0, 1.2);
    let mut sph = StandardSph::new(CubicSpline, 1.2);
    sph.courant = 1e9;
    let config = RunConfig {
        dt_min: 1.0,
        ..no_sort()
    };
    let mut sim = Simulation::new(sph, domain, eos, p, config).unwrap();
    sim.evaluate().unwrap();
    let (a, h) = (&sim.derivatives().a, &sim.particles().h);
    let expected = (0..a.len())
        .max_by(|&i, &j| (a[i].norm() / h[i]).total_cmp(&(a[j].norm() / h[j])))
        .unwrap();
    assert_ne!(expected, 0);
    assert_eq!(limiter(&mut sim), expected);
}

/// A Riemann solver that fails (here: the exact solver allowed a single Newton step on the Sod
/// tube) stops the run with an error naming the pair, the step and the time.
#[test]
fn riemann_failure_is_reported() {
    let sod = gsph::scene::ShockTube::sod();
    let tube = sod.scene::<f64, 1>(90, 1.5).unwrap();
    let solver = Exact {
        max_iter: 1,
        ..Exact::default()
    };
    let s = Gsph::i02(Gaussian, Linear, solver, Order::First, 1.5);
    let mut sim = tube.simulation(s, no_sort()).unwrap();
    let err = sim.run_until(0.2, |_| true).unwrap_err();
    match &err {
        Error::Riemann {
            i,
            j,
            when: Some(_),
            ..
        } => {
            // The failing pair straddles the interface (the only place with a pressure jump).
            let x = &sim.particles().x;
            assert!(x[*i][0] * x[*j][0] < 0.0, "{err}");
        }
        e => panic!("unexpected {e}"),
    }
    assert!(
        err.to_string().contains("Riemann solver failed for pair"),
        "{err}"
    );
    assert_eq!(err.quantity(), Some(Quantity::Pressure));
}

/// Whole steps are bit-identical on 1 and 2 threads (gather-form loops, thread-independent
/// list order), for every scheme.
#[test]
fn steps_independent_of_thread_count() {
    fn run<S: ForceScheme<f64, 2> + Copy + Send>(
        s: S,
        eta: f64,
        threads: usize,
    ) -> Particles<f64, 2> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (domain, eos, p) = random_box::<2>(11, 20, 0.3, eta);
            let mut sim = Simulation::new(s, domain, eos, p, RunConfig::default()).unwrap();
            for _ in 0..5 {
                sim.advance(f64::INFINITY).unwrap();
            }
            sim.into_particles()
        })
    }
    for_each_scheme!(|s, eta| {
        let (a, b) = (run(s, eta, 1), run(s, eta, 2));
        let name = ForceScheme::<f64, 2>::name(&s);
        assert!(
            a.x == b.x && a.v == b.v && a.u == b.u && a.rho == b.rho,
            "{name}: 1 and 2 threads differ"
        );
    });
}

/// Each phase slot is filled by the phase it names and by nothing else: a force evaluation
/// runs density, gradients, the force-list build and the forces but neither the time step nor
/// the update, so those two slots stay exactly zero; a scheme without gradients leaves the
/// gradient slot at zero; steps fill the time-step and update slots. The phases are disjoint
/// intervals inside `advance`, so their sum cannot exceed the time measured around the calls
/// (a phase counted twice would).
#[test]
fn phase_timings_add_up_to_the_steps() {
    let (domain, eos, p) = random_box::<2>(5, 30, 0.3, 1.5);
    let s = Gsph::i02(Gaussian, Linear, Exact::default(), Order::Second, 1.5);
    let mut sim = Simulation::new(s, domain, eos, p.clone(), RunConfig::default()).unwrap();
    sim.evaluate().unwrap();
    let t = sim.timings();
    for (name, v) in [
        ("density", t.density),
        ("gradients", t.gradients),
        ("force_build", t.force_build),
        ("forces", t.forces),
    ] {
        assert!(v > 0.0, "evaluate: {name} not timed: {v}");
    }
    assert_eq!(t.time_step, 0.0, "evaluate chose no time step");
    assert_eq!(t.update, 0.0, "evaluate updated nothing");
    sim.reset_timings();
    assert_eq!(sim.timings(), gsph::Timings::default());
    let start = std::time::Instant::now();
    for _ in 0..3 {
        sim.advance(f64::INFINITY).unwrap();
    }
    let wall = start.elapsed().as_secs_f64();
    let t = sim.timings();
    for (name, v) in t.phases() {
        assert!(v > 0.0, "advance: {name} not timed: {v}");
    }
    assert!(
        t.total() <= wall,
        "phases {} s exceed the {wall} s spent in advance",
        t.total()
    );
    // Standard SPH without the Balsara switch computes no gradients.
    let sph = StandardSph::new(CubicSpline, 1.2);
    assert!(!ForceScheme::<f64, 2>::needs_gradients(&sph));
    let mut sim = Simulation::new(sph, domain, eos, p, RunConfig::default()).unwrap();
    sim.advance(f64::INFINITY).unwrap();
    let t = sim.timings();
    assert_eq!(t.gradients, 0.0, "standard SPH timed a gradient phase");
    assert!(t.density > 0.0 && t.forces > 0.0 && t.time_step > 0.0);
}

/// Editing the state through `particles_mut` between steps discards the cached evaluation:
/// the next steps are bit for bit those of a new `Simulation` of the edited particles, for the
/// KDK step of standard SPH (which reuses the forces of the last step: stale forces would kick
/// with a^n of the unedited state) and for the I02 step of GSPH (whose force criterion uses
/// a^{n−1}).
#[test]
fn edited_state_steps_like_a_fresh_simulation() {
    fn check<S: ForceScheme<f64, 2> + Copy>(s: S, eta: f64) {
        let (domain, eos, p) = random_box::<2>(3, 20, 0.0, eta);
        let name = s.name();
        let mut sim = Simulation::new(s, domain, eos, p, no_sort()).unwrap();
        for _ in 0..3 {
            sim.advance(f64::INFINITY).unwrap();
        }
        // Heat the left half of the box: a pressure jump the cached forces know nothing about.
        {
            let q = sim.particles_mut();
            for i in 0..q.len() {
                if q.x[i][0] < 0.5 {
                    q.u[i] *= 2.0;
                }
            }
        }
        let edited = sim.particles().clone();
        let mut fresh = Simulation::new(s, domain, eos, edited, no_sort()).unwrap();
        for k in 0..3 {
            let a = sim.advance(f64::INFINITY).unwrap();
            let b = fresh.advance(f64::INFINITY).unwrap();
            assert_eq!(a.dt, b.dt, "{name} step {k}: time steps differ");
            let (pa, pb) = (sim.particles(), fresh.particles());
            assert!(
                pa.x == pb.x && pa.v == pb.v && pa.u == pb.u && pa.rho == pb.rho,
                "{name} step {k}: the edited run differs from a fresh run of the edited state"
            );
            assert_eq!(sim.derivatives(), fresh.derivatives(), "{name} step {k}");
        }
    }
    check(StandardSph::new(CubicSpline, 1.2), 1.2);
    check(
        Gsph::i02(Gaussian, Linear, Exact::default(), Order::Second, 1.5),
        1.5,
    );
}

/// Force lists kept with a skin give the run of lists rebuilt at every step, up to the order of
/// the pair sums: every scheme, 2-D random periodic box (velocities up to 0.3, particles
/// crossing the periodic faces), 30 steps. Bound: positions and velocities within 1e-13 of
/// the box and of the velocity scale (round-off of the same sums taken in another order,
/// ~500 ε as for momentum in `conservation_in_periodic_box`), momentum to round-off,
/// bit-identical on one and two threads, and the lists kept for most steps.
#[test]
fn kept_force_lists_reproduce_the_rebuilt_run() {
    let steps = 30;
    for_each_scheme!(|s, eta| {
        let name = ForceScheme::<f64, 2>::name(&s);
        let run = |skin: f64, threads: usize| {
            let (domain, eos, p) = random_box::<2>(7, 16, 0.3, eta);
            let config = RunConfig { skin, ..no_sort() };
            let mut sim = Simulation::new(s, domain, eos, p, config).unwrap();
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                for _ in 0..steps {
                    sim.advance(f64::INFINITY).unwrap();
                }
            });
            (sim.particles().clone(), sim.force_list_builds())
        };
        let (rebuilt, n0) = run(0.0, 1);
        let (kept, n1) = run(0.15, 1);
        let (kept2, _) = run(0.15, 2);
        // One search per force evaluation (a KDK run evaluates once more at the start).
        assert!(n0 == steps || n0 == steps + 1, "{name}: {n0} searches");
        assert!(n1 * 3 <= n0, "{name}: {n1} builds in {n0} evaluations");
        assert!(
            kept.x == kept2.x && kept.v == kept2.v && kept.u == kept2.u,
            "{name}"
        );
        let vscale = rebuilt.v.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let unit = Domain::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Periodic);
        let unit = unit.unwrap();
        let dx = (0..kept.len())
            .map(|i| unit.separation(&kept.x[i], &rebuilt.x[i]).norm())
            .fold(0.0, f64::max);
        let dv = (0..kept.len())
            .map(|i| (kept.v[i] - rebuilt.v[i]).norm())
            .fold(0.0, f64::max);
        assert!(
            dx < 1e-13 && dv < 1e-13 * vscale,
            "{name}: |dx| {dx:e}, |dv| {dv:e}"
        );
        let (t0, t1) = (totals(&rebuilt), totals(&kept));
        let scale: f64 = (0..kept.len()).map(|i| kept.m[i] * kept.v[i].norm()).sum();
        assert!(
            (t1.momentum - t0.momentum).norm() < 1e-13 * scale,
            "{name}: momentum {:?} against {:?}",
            t1.momentum,
            t0.momentum
        );
    });
}
