//! A scheme defined outside the crate: proves that a downstream crate can implement
//! `ForceScheme` (here by composing an existing scheme with a cooling term), and exercises the
//! driver's handling of an unphysical state.

use gsph::density::{HMode, compute_density};
use gsph::kernel::{Gaussian, Kernel};
use gsph::nalgebra::SVector;
use gsph::neighbours::{Neighbours, Reach};
use gsph::riemann::Exact;
use gsph::scene::lattice;
use gsph::scheme::{Ctx, Derivatives};
use gsph::{
    Boundary, Domain, Error, ForceScheme, Gsph, IdealGas, Particles, Quantity, Result, RunConfig,
    Simulation,
};

/// Any scheme plus optically thin cooling du/dt = −u/τ.
struct Cooling<S> {
    inner: S,
    tau: f64,
}

impl<const D: usize, S: ForceScheme<f64, D>> ForceScheme<f64, D> for Cooling<S> {
    type Workspace = S::Workspace;
    fn name(&self) -> String {
        format!("{}+cooling", self.inner.name())
    }
    fn eta(&self) -> f64 {
        self.inner.eta()
    }
    fn force_reach(&self) -> f64 {
        self.inner.force_reach()
    }
    fn density(
        &self,
        ctx: &Ctx<'_, f64, D>,
        p: &mut Particles<f64, D>,
        nb: &mut Neighbours<f64, D>,
        ws: &mut S::Workspace,
    ) -> Result<()> {
        self.inner.density(ctx, p, nb, ws)
    }
    fn needs_gradients(&self) -> bool {
        self.inner.needs_gradients()
    }
    fn gradients(
        &self,
        ctx: &Ctx<'_, f64, D>,
        p: &Particles<f64, D>,
        nb: &Neighbours<f64, D>,
        ws: &mut S::Workspace,
    ) -> Result<()> {
        self.inner.gradients(ctx, p, nb, ws)
    }
    fn time_step(
        &self,
        ctx: &Ctx<'_, f64, D>,
        p: &Particles<f64, D>,
        nb: &Neighbours<f64, D>,
        ws: &S::Workspace,
    ) -> (f64, usize) {
        self.inner.time_step(ctx, p, nb, ws)
    }
    fn integrator(&self) -> gsph::Integrator {
        self.inner.integrator()
    }
    fn forces(
        &self,
        ctx: &Ctx<'_, f64, D>,
        p: &Particles<f64, D>,
        nb: &Neighbours<f64, D>,
        ws: &mut S::Workspace,
        out: &mut Derivatives<f64, D>,
    ) -> Result<()> {
        self.inner.forces(ctx, p, nb, ws, out)?;
        for (du, u) in out.du.iter_mut().zip(&p.u) {
            *du -= u / self.tau;
        }
        Ok(())
    }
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

/// In a uniform box at rest only the cooling acts: u_{n+1} = u_n (1 − Δt_n/τ) exactly.
#[test]
fn downstream_scheme_runs_with_the_driver() {
    let (domain, p) = uniform_box();
    let scheme = Cooling {
        inner: Gsph::cw03(Gaussian, Exact::default(), 1.5),
        tau: 2.0,
    };
    let mut sim = Simulation::new(
        scheme,
        domain,
        IdealGas::new(5.0 / 3.0).unwrap(),
        p,
        RunConfig::default(),
    )
    .unwrap();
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
    let (domain, p) = uniform_box();
    let scheme = Cooling {
        inner: Gsph::cw03(Gaussian, Exact::default(), 1.5),
        tau: 1e-4,
    };
    let mut sim = Simulation::new(
        scheme,
        domain,
        IdealGas::new(5.0 / 3.0).unwrap(),
        p,
        RunConfig::default(),
    )
    .unwrap();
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
