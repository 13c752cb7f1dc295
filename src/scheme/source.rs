//! A scheme plus source terms: [`WithSource`] runs a [`ForceScheme`] unchanged and adds a
//! [`SourceTerm`] to the derivatives it returns.
//!
//! Physics that acts per particle on top of the hydrodynamics (optically thin cooling
//! du/dt = −Λ(ρ, u)/ρ, heating, an external acceleration) needs no pair loop of its own; with
//! this adapter a downstream crate writes only the term:
//!
//! ```
//! use gsph::scheme::{Ctx, Derivatives, SourceTerm, WithSource};
//! use gsph::{Gsph, Particles, Result, kernel::Gaussian, riemann::Exact};
//!
//! /// du/dt = −u/τ.
//! struct Cooling {
//!     tau: f64,
//! }
//!
//! impl<const D: usize> SourceTerm<f64, D> for Cooling {
//!     fn name(&self) -> String {
//!         format!("cooling={}", self.tau)
//!     }
//!     fn add(&self, _: &Ctx<'_, f64, D>, p: &Particles<f64, D>, out: &mut Derivatives<f64, D>)
//!         -> Result<()> {
//!         for (du, u) in out.du.iter_mut().zip(&p.u) {
//!             *du -= u / self.tau;
//!         }
//!         Ok(())
//!     }
//! }
//!
//! let scheme = WithSource::new(Gsph::cw03(Gaussian, Exact::default(), 1.5), Cooling { tau: 2.0 });
//! ```
//!
//! The term is evaluated where the scheme's forces are, so it is integrated exactly as they are
//! (I02's single evaluation per step or KDK's two kicks, [`ForceScheme::integrator`]).

use super::{Ctx, Derivatives, ForceScheme, Integrator};
use crate::error::Result;
use crate::neighbours::Neighbours;
use crate::particles::Particles;
use crate::real::Real;

/// A per-particle contribution to dv/dt and du/dt, added after the scheme's forces.
pub trait SourceTerm<T: Real, const D: usize>: Send + Sync {
    /// Appended to the scheme's name after a `+`.
    fn name(&self) -> String;

    /// Checks the term's parameters (called with the scheme's own checks at
    /// [`crate::Simulation::new`]).
    fn validate(&self) -> Result<()> {
        Ok(())
    }

    /// Adds the term to `out`, which holds the scheme's a and du/dt for `particles`.
    fn add(
        &self,
        ctx: &Ctx<'_, T, D>,
        particles: &Particles<T, D>,
        out: &mut Derivatives<T, D>,
    ) -> Result<()>;

    /// A bound on the step the term allows (default: none); the driver takes the smaller of
    /// this and the scheme's own step.
    fn time_step(&self, _ctx: &Ctx<'_, T, D>, _particles: &Particles<T, D>) -> Option<(T, usize)> {
        None
    }
}

/// `scheme` with `source` added to its derivatives; every phase but the forces is the scheme's.
#[derive(Clone, Debug)]
pub struct WithSource<S, Q> {
    pub scheme: S,
    pub source: Q,
}

impl<S, Q> WithSource<S, Q> {
    pub fn new(scheme: S, source: Q) -> Self {
        Self { scheme, source }
    }
}

impl<T: Real, const D: usize, S: ForceScheme<T, D>, Q: SourceTerm<T, D>> ForceScheme<T, D>
    for WithSource<S, Q>
{
    type Workspace = S::Workspace;

    fn name(&self) -> String {
        format!("{}+{}", self.scheme.name(), self.source.name())
    }

    fn eta(&self) -> f64 {
        self.scheme.eta()
    }

    fn validate(&self) -> Result<()> {
        self.scheme.validate()?;
        self.source.validate()
    }

    fn force_reach(&self) -> T {
        self.scheme.force_reach()
    }

    fn density(
        &self,
        ctx: &Ctx<'_, T, D>,
        particles: &mut Particles<T, D>,
        nb: &mut Neighbours<T, D>,
        ws: &mut S::Workspace,
    ) -> Result<()> {
        self.scheme.density(ctx, particles, nb, ws)
    }

    fn needs_gradients(&self) -> bool {
        self.scheme.needs_gradients()
    }

    fn uses_reverse(&self) -> bool {
        self.scheme.uses_reverse()
    }

    fn gradients(
        &self,
        ctx: &Ctx<'_, T, D>,
        particles: &Particles<T, D>,
        nb: &Neighbours<T, D>,
        ws: &mut S::Workspace,
    ) -> Result<()> {
        self.scheme.gradients(ctx, particles, nb, ws)
    }

    fn time_step(
        &self,
        ctx: &Ctx<'_, T, D>,
        particles: &Particles<T, D>,
        nb: &Neighbours<T, D>,
        ws: &S::Workspace,
    ) -> (T, usize) {
        let own = self.scheme.time_step(ctx, particles, nb, ws);
        match self.source.time_step(ctx, particles) {
            Some(bound) if bound.0 < own.0 => bound,
            _ => own,
        }
    }

    fn integrator(&self) -> Integrator {
        self.scheme.integrator()
    }

    fn forces(
        &self,
        ctx: &Ctx<'_, T, D>,
        particles: &Particles<T, D>,
        nb: &Neighbours<T, D>,
        ws: &mut S::Workspace,
        out: &mut Derivatives<T, D>,
    ) -> Result<()> {
        self.scheme.forces(ctx, particles, nb, ws, out)?;
        self.source.add(ctx, particles, out)
    }
}
