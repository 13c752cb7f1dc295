//! Physics defined outside the crate: a kernel and a Riemann solver plugged into the built-in
//! schemes, a source term added to a scheme with `WithSource` (cooling), a pair loop over the
//! crate's neighbour lists, and the driver's handling of the unphysical state fast cooling
//! reaches.

use gsph::density::{HMode, compute_density};
use gsph::interpolant::{Linear, Point};
use gsph::kernel::{CubicSpline, Gaussian, Kernel};
use gsph::nalgebra::SVector;
use gsph::neighbours::{Neighbours, Reach};
use gsph::riemann::{Acoustic, Exact, RiemannFailure, RiemannSolver, Star, State};
use gsph::scene::{ShockTube, lattice};
use gsph::scheme::{Ctx, Derivatives, SourceTerm, WithSource};
use gsph::{
    Boundary, Domain, Error, ForceScheme, Gsph, IdealGas, Order, Particles, Quantity, Result,
    RunConfig, Simulation, StandardSph,
};

/// Optically thin cooling du/dt = −u/τ, added to any scheme by [`WithSource`]; with `courant`
/// set it also bounds the step by `courant · τ`.
struct Cooling {
    tau: f64,
    courant: Option<f64>,
}

impl<const D: usize> SourceTerm<f64, D> for Cooling {
    fn name(&self) -> String {
        "cooling".into()
    }
    fn add(
        &self,
        _: &Ctx<'_, f64, D>,
        p: &Particles<f64, D>,
        out: &mut Derivatives<f64, D>,
    ) -> Result<()> {
        for (du, u) in out.du.iter_mut().zip(&p.u) {
            *du -= u / self.tau;
        }
        Ok(())
    }
    fn time_step(&self, _: &Ctx<'_, f64, D>, _: &Particles<f64, D>) -> Option<(f64, usize)> {
        // The cooling time u/|du/dt| = τ is every particle's: the lowest index is named.
        self.courant.map(|c| (c * self.tau, 0))
    }
}

fn cooling(tau: f64) -> WithSource<Gsph<Gaussian, Point, Exact>, Cooling> {
    WithSource::new(
        Gsph::cw03(Gaussian, Exact::default(), 1.5),
        Cooling { tau, courant: None },
    )
}

/// The M4 cubic spline written out piece by piece, independently of [`CubicSpline`].
#[derive(Clone, Copy)]
struct M4;

impl Kernel<f64> for M4 {
    fn name(&self) -> &'static str {
        "m4-downstream"
    }
    fn support(&self) -> f64 {
        2.0
    }
    fn sigma(&self, dim: usize) -> f64 {
        [
            2.0 / 3.0,
            10.0 / (7.0 * std::f64::consts::PI),
            1.0 / std::f64::consts::PI,
        ][dim - 1]
    }
    fn f(&self, q: f64, _: usize) -> f64 {
        if q < 1.0 {
            1.0 - 1.5 * q * q + 0.75 * q * q * q
        } else if q < 2.0 {
            0.25 * (2.0 - q).powi(3)
        } else {
            0.0
        }
    }
    fn df(&self, q: f64, _: usize) -> f64 {
        if q < 1.0 {
            -3.0 * q + 2.25 * q * q
        } else if q < 2.0 {
            -0.75 * (2.0 - q).powi(2)
        } else {
            0.0
        }
    }
}

/// The linearised solver with impedance weights (Toro 2009, Eq. 9.28 with C_K = ρ_K c_K),
/// written independently of [`Acoustic`].
#[derive(Clone, Copy)]
struct Linearised;

impl RiemannSolver<f64> for Linearised {
    fn name(&self) -> &'static str {
        "linearised-downstream"
    }
    fn solve(
        &self,
        l: &State<f64>,
        r: &State<f64>,
        gamma: f64,
    ) -> std::result::Result<Star<f64>, RiemannFailure> {
        if !(l.p > 0.0 && r.p > 0.0 && l.rho > 0.0 && r.rho > 0.0) {
            return Err(RiemannFailure::NonPhysicalInput);
        }
        let (zl, zr) = ((gamma * l.p * l.rho).sqrt(), (gamma * r.p * r.rho).sqrt());
        let p = (zr * l.p + zl * r.p + zl * zr * (l.u - r.u)) / (zl + zr);
        let u = (zl * l.u + zr * r.u + l.p - r.p) / (zl + zr);
        Ok(Star { p: p.max(0.0), u })
    }
}

/// Sod at t = 0.1 in 1-D with 300 particles: the density of every particle.
fn sod_density<S: ForceScheme<f64, 1>>(scheme: S) -> Vec<f64> {
    let tube = ShockTube::sod().scene::<f64, 1>(300, scheme.eta()).unwrap();
    let mut sim = tube.into_simulation(scheme, RunConfig::default()).unwrap();
    sim.run_until(0.1, |_| true).unwrap();
    sim.particles().rho.clone()
}

fn max_relative_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x / y - 1.0).abs())
        .fold(0.0, f64::max)
}

/// A kernel and a solver defined outside the crate plug into the built-in schemes: written
/// independently of the built-in M4 and linearised solver, they reproduce the built-ins' Sod
/// run to round-off (the two differ only in the order of floating-point operations; measured
/// 1.3e-14 for sph and 8.9e-15 for gsph2 after the run to t = 0.1).
#[test]
fn downstream_kernel_and_solver_reproduce_the_built_ins() {
    let sph = max_relative_difference(
        &sod_density(StandardSph::new(M4, 2.0)),
        &sod_density(StandardSph::new(CubicSpline, 2.0)),
    );
    let gsph = max_relative_difference(
        &sod_density(Gsph::i02(M4, Linear, Linearised, Order::Second, 2.0)),
        &sod_density(Gsph::i02(CubicSpline, Linear, Acoustic, Order::Second, 2.0)),
    );
    assert!(sph < 1e-12 && gsph < 1e-12, "sph {sph:e}, gsph2 {gsph:e}");
}

fn uniform_box() -> (Domain<f64, 2>, Particles<f64, 2>) {
    let n = 16;
    let dx = 1.0 / n as f64;
    let domain =
        Domain::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Periodic).unwrap();
    let x = lattice(SVector::zeros(), SVector::repeat(1.0), [n; 2]);
    let np = x.len();
    let p = Particles::new(gsph::ParticleInit {
        x,
        v: vec![SVector::zeros(); np],
        m: vec![dx * dx; np],
        u: vec![1.0; np],
        h: vec![1.5 * dx; np],
    })
    .unwrap();
    (domain, p)
}

type CoolingBox = Simulation<f64, 2, WithSource<Gsph<Gaussian, Point, Exact>, Cooling>>;

/// The uniform box at rest with a cooling scheme.
fn cooling_box(scheme: WithSource<Gsph<Gaussian, Point, Exact>, Cooling>) -> CoolingBox {
    let (domain, p) = uniform_box();
    Simulation::new(
        scheme,
        domain,
        IdealGas::new(5.0 / 3.0).unwrap(),
        p,
        RunConfig::default(),
    )
    .unwrap()
}

/// In a uniform box at rest only the cooling acts: u_{n+1} = u_n (1 − Δt_n/τ) exactly.
#[test]
fn downstream_scheme_runs_with_the_driver() {
    let mut sim = cooling_box(cooling(2.0));
    assert_eq!(
        ForceScheme::<f64, 2>::name(sim.scheme()),
        "cw03/exact/kernel=gaussian/eta=1.5+cooling"
    );
    let mut expected = 1.0;
    for _ in 0..20 {
        let info = sim.advance(f64::INFINITY).unwrap();
        expected *= 1.0 - info.dt / 2.0;
    }
    for &u in &sim.particles().u {
        assert!(
            (u / expected - 1.0).abs() < 1e-12,
            "u = {u}, expected {expected}"
        );
    }
}

/// Cooling much faster than the step drives u negative (P < 0): the run stops with an error
/// naming the quantity, the particle, the step and the time, and keeps the last good state.
#[test]
fn negative_pressure_stops_the_run_and_keeps_the_last_good_state() {
    let mut sim = cooling_box(cooling(1e-4));
    let before = sim.particles().clone();
    let err = sim.advance(1.0).unwrap_err();
    match err {
        Error::Unphysical {
            index,
            quantity,
            value,
            when: Some(w),
        } => {
            assert_eq!(quantity, Quantity::InternalEnergy);
            assert!(value <= 0.0);
            assert!(index < before.len());
            assert_eq!((w.step, w.time), (0, 0.0));
        }
        e => panic!("unexpected {e}"),
    }
    assert_eq!(sim.particles().u, before.u);
    assert_eq!(sim.particles().x, before.x);
    assert_eq!((sim.step(), sim.time()), (0, 0.0));
    assert!(err.to_string().contains("at step 0"), "{err}");
}

/// The same fast cooling with its step bounded by 0.1 τ: the driver takes the source's bound
/// (dt = 0.1 τ, far below the hydrodynamic step) and u decays by (1 − 0.1) per step, exactly.
#[test]
fn a_source_time_step_bounds_the_step() {
    let tau = 1e-4;
    let mut scheme = cooling(tau);
    scheme.source.courant = Some(0.1);
    let mut sim = cooling_box(scheme);
    for _ in 0..10 {
        let info = sim.advance(1.0).unwrap();
        assert!(
            (info.dt / (0.1 * tau) - 1.0).abs() < 1e-12,
            "dt = {:e}",
            info.dt
        );
    }
    let expected = 0.9f64.powi(10);
    for &u in &sim.particles().u {
        assert!(
            (u / expected - 1.0).abs() < 1e-12,
            "u = {u}, expected {expected}"
        );
    }
}

/// A downstream pair loop over the crate's lists: the pair view yields the neighbour, its image
/// map and x_ij, r, so a gather sum ρ_i = m_i W(0, h_i) + Σ_j m_j W(r_ij, h_i) is one line per
/// term. It reproduces the density phase's sum.
#[test]
fn downstream_pair_loop_reproduces_the_density_sum() {
    let (domain, mut p) = uniform_box();
    let eos = IdealGas::new(5.0 / 3.0).unwrap();
    let mut nb = Neighbours::new();
    compute_density(
        &Gaussian,
        &eos,
        &domain,
        &mut p,
        &mut nb,
        HMode::Fixed { eta: 1.5 },
    )
    .unwrap();
    nb.build(&domain, &p.x, &p.h, Gaussian.support(), Reach::Gather)
        .unwrap();
    for i in 0..p.len() {
        let mut rho = p.m[i] * Gaussian.w::<2>(0.0, p.h[i]);
        for pair in nb.pairs(i, &p.x) {
            rho += p.m[pair.j] * Gaussian.w::<2>(pair.r, p.h[i]);
        }
        assert!(
            (rho / p.rho[i] - 1.0).abs() < 1e-12,
            "particle {i}: {rho} vs {}",
            p.rho[i]
        );
    }
}
