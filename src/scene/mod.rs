//! Initial conditions: lattices and the scenes built from them.
//!
//! Every scene constructor returns a [`Scene`]: the box, the gas and the particles, ready for
//! [`Scene::simulation`]. Constructors take the scheme's η ([`crate::ForceScheme::eta`]) and set
//! the initial smoothing lengths h = η (m/ρ)^{1/D}, the spacing the scheme's density estimate
//! expects.

pub mod blob;
pub mod damping;
pub mod density_step;
pub mod glass;
pub mod khi;
pub mod lattice;
pub mod shear;
pub mod shock_tube;
pub mod two_layer;

pub use damping::Damping;
pub use density_step::{DensityStep, StepLattice};
pub use lattice::lattice;
pub use shear::shear_layer;
pub use shock_tube::{L1, ShockTube, l1_errors, l1_errors_within};

use crate::domain::Domain;
use crate::eos::IdealGas;
use crate::error::Result;
use crate::integrate::{RunConfig, Simulation};
use crate::particles::Particles;
use crate::real::Real;
use crate::scheme::ForceScheme;

/// Initial conditions of a run: box, equation of state and particles.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene<T: Real, const D: usize> {
    pub domain: Domain<T, D>,
    pub eos: IdealGas<T>,
    pub particles: Particles<T, D>,
}

impl<T: Real, const D: usize> Scene<T, D> {
    /// A simulation of this scene with `scheme` and `config`; the particles are copied, so the
    /// scene stays at hand (e.g. as the initial state).
    pub fn simulation<S: ForceScheme<T, D>>(
        &self,
        scheme: S,
        config: RunConfig,
    ) -> Result<Simulation<T, D, S>> {
        Simulation::new(
            scheme,
            self.domain,
            self.eos,
            self.particles.clone(),
            config,
        )
    }

    /// A simulation of this scene, consuming it.
    pub fn into_simulation<S: ForceScheme<T, D>>(
        self,
        scheme: S,
        config: RunConfig,
    ) -> Result<Simulation<T, D, S>> {
        Simulation::new(scheme, self.domain, self.eos, self.particles, config)
    }
}
