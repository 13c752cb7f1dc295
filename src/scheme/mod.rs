//! Force schemes: the phases every SPH scheme goes through, and the three families of gsph.
//!
//! | scheme | momentum equation | dissipation | type |
//! |---|---|---|---|
//! | standard SPH | Eq. 10: −Σ m_j (P_i/ρ_i² + P_j/ρ_j² + Π_ij) ∇_i W̄_ij | Monaghan (1997) viscosity, optional Balsara switch | [`StandardSph`] |
//! | simplest GSPH (CW03) | −Σ m_j P*_ij [∇_i W(h_i)/ρ_i² + ∇_i W(h_j)/ρ_j²] | Riemann solver | [`Gsph`] with [`crate::interpolant::Point`] and kernel scale 1 ([`Gsph::cw03`]) |
//! | I02 GSPH | Eq. 17: −Σ m_j P*_ij [V²_ij(h_i) ∇_i W(√2 h_i) + V²_ij(h_j) ∇_i W(√2 h_j)] | Riemann solver | [`Gsph`] with [`crate::interpolant::Linear`] or [`crate::interpolant::Cubic`] ([`Gsph::i02`]) |
//!
//! A scheme implements [`ForceScheme`]; the [`crate::Simulation`] driver calls its phases in the
//! order density → gradients (if needed) → time step → forces, once per step. Every loop is in
//! gather form over flat neighbour lists (each particle sums its own terms), parallel with
//! rayon and deterministic for any thread count. Downstream crates implement the trait for their
//! own schemes, or add per-particle physics to a built-in one with [`WithSource`] (see
//! `tests/all/custom_scheme.rs`).

pub mod gradients;
pub mod gsph;
pub mod source;
pub mod standard;

use nalgebra::SVector;
use rayon::prelude::*;

use crate::domain::Domain;
use crate::eos::IdealGas;
use crate::error::Result;
use crate::neighbours::Neighbours;
use crate::particles::Particles;
use crate::real::Real;

pub use gsph::{Gsph, Order};
pub use source::{SourceTerm, WithSource};
pub use standard::{StandardSph, Viscosity};

/// Time integrator a scheme is written for (the driver, [`crate::Simulation`], implements both).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// I02's single-evaluation step, energy equations with v^{n+½} (GSPH, CW03).
    I02,
    /// Kick–drift–kick leapfrog (standard SPH).
    Kdk,
}

/// What the phases of a step see besides the particles.
#[derive(Clone, Copy, Debug)]
pub struct Ctx<'a, T: Real, const D: usize> {
    pub domain: &'a Domain<T, D>,
    pub eos: &'a IdealGas<T>,
    /// The step the forces will be used for (0 for a single force evaluation). Second-order
    /// GSPH traces characteristics over it; the energy equations use v^{n+½} = v^n + ½ dt a^n.
    pub dt: T,
}

/// dv/dt and du/dt of every particle, written by the force phase.
#[derive(Clone, Debug, PartialEq)]
pub struct Derivatives<T: Real, const D: usize> {
    pub a: Vec<SVector<T, D>>,
    pub du: Vec<T>,
}

impl<T: Real, const D: usize> Derivatives<T, D> {
    pub fn zeros(n: usize) -> Self {
        Self {
            a: vec![SVector::zeros(); n],
            du: vec![T::zero(); n],
        }
    }
}

/// A hydrodynamic scheme, as a set of phases (after SWIFT's split of hydro schemes).
///
/// The neighbour lists are built by the driver: `density` receives a reusable buffer and builds
/// its own gather lists (it changes h); `gradients` sees those gather lists; `time_step` and
/// `forces` see symmetric lists of reach [`ForceScheme::force_reach`] · max(h_i, h_j).
pub trait ForceScheme<T: Real, const D: usize>: Send + Sync {
    /// Per-particle storage of the scheme (gradients, switches); reused between steps.
    type Workspace: Default + Send + Sync;

    /// A short description for output, e.g. `"gsph2/exact/linear"`.
    fn name(&self) -> String;

    /// η of the scheme's kernel: the smoothing length a scene gives a particle of spacing Δx is
    /// h = η Δx, i.e. h = η (m/ρ)^{1/D}.
    fn eta(&self) -> f64;

    /// Checks every parameter of the scheme (called by [`crate::Simulation::new`]); a value out
    /// of its range is an [`crate::Error::InvalidParameter`] naming it.
    fn validate(&self) -> Result<()> {
        Ok(())
    }

    /// Reach of the force loop in units of h (kernel support times the force kernel's scale).
    fn force_reach(&self) -> T;

    /// Density phase: sets ρ, P, c (and h when the scheme adapts it).
    fn density(
        &self,
        ctx: &Ctx<'_, T, D>,
        particles: &mut Particles<T, D>,
        nb: &mut Neighbours<T, D>,
        ws: &mut Self::Workspace,
    ) -> Result<()>;

    /// Whether the gradient phase is needed.
    fn needs_gradients(&self) -> bool {
        false
    }

    /// Whether [`ForceScheme::forces`] reads [`Neighbours::reverse`] (the driver then computes
    /// it after each force-list build). Default `true`; a scheme that never reads it saves the
    /// pass.
    fn uses_reverse(&self) -> bool {
        true
    }

    /// Gradient phase (over the gather lists of the density phase).
    fn gradients(
        &self,
        _ctx: &Ctx<'_, T, D>,
        _particles: &Particles<T, D>,
        _nb: &Neighbours<T, D>,
        _ws: &mut Self::Workspace,
    ) -> Result<()> {
        Ok(())
    }

    /// The largest stable step for the current state and the particle that limits it (the
    /// driver adds the force criterion and the end time).
    fn time_step(
        &self,
        ctx: &Ctx<'_, T, D>,
        particles: &Particles<T, D>,
        nb: &Neighbours<T, D>,
        ws: &Self::Workspace,
    ) -> (T, usize);

    /// The time integrator the scheme's equations are written for.
    fn integrator(&self) -> Integrator {
        Integrator::I02
    }

    /// Force phase: dv/dt and du/dt of every particle for a step of `ctx.dt`.
    fn forces(
        &self,
        ctx: &Ctx<'_, T, D>,
        particles: &Particles<T, D>,
        nb: &Neighbours<T, D>,
        ws: &mut Self::Workspace,
        out: &mut Derivatives<T, D>,
    ) -> Result<()>;
}

/// The Courant number C of [`courant_step`] in the schemes' constructors.
pub const COURANT: f64 = 0.3;

/// Courant step `C · min_i h_i / v_sig,i` with the signal velocity
/// v_sig,i = max_j (c_i + c_j − 3 min(0, v_ij·e_ij)) over the force neighbours (and 2 c_i for an
/// isolated particle), and the particle i that attains the minimum (the lowest index on a tie,
/// so the answer does not depend on the number of threads). Shared by the schemes of this crate.
pub fn courant_step<T: Real, const D: usize>(
    courant: T,
    particles: &Particles<T, D>,
    nb: &Neighbours<T, D>,
) -> (T, usize) {
    let (x, v, c, h) = (&particles.x, &particles.v, &particles.c, &particles.h);
    let three = T::c(3.0);
    (0..particles.len())
        .into_par_iter()
        .map(|i| {
            let mut vsig = c[i] + c[i];
            for pair in nb.pairs(i, x).apart() {
                let (j, im, xij, r) = (pair.j, pair.image, pair.xij, pair.r);
                // s = c_i + c_j − 3 min(w, 0), w = v_ij·x_ij / r, without a branch on the sign
                // (a data-dependent branch here is mispredicted half the time).
                let w = (v[i] - im.vector(&v[j])).dot(&xij) / r;
                let s = c[i] + c[j] - three * w.min(T::zero());
                vsig = vsig.max(s);
            }
            (courant * h[i] / vsig, i)
        })
        .reduce(
            || (T::c(1e30), usize::MAX),
            |a, b| {
                if b.0 < a.0 || (b.0 == a.0 && b.1 < a.1) {
                    b
                } else {
                    a
                }
            },
        )
}
