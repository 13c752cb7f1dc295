//! The perturbation damping test of Cha, Inutsuka & Nayakshin (2010) §3.2 (their Fig. 2): two
//! layers 1:2 in pressure equilibrium whose interface is displaced by a standing wave, which
//! standard SPH's spurious force at the density step damps and I02 GSPH keeps.
//!
//! Box [−L, L]² with L = π/2, periodic in x, mirror walls at y = ±L. Upper layer y > 0:
//! ρ_u = 1; lower layer y < 0: ρ_l = χ ρ_u (χ = 2 in the paper; any integer χ ≥ 1 here, for
//! the same test at higher contrast); equal masses. Both layers are cell-centred lattices
//! filling their half of the box exactly ([`TwoLayer`]), near-isotropic ([`Damping::layout`]).
//! Uniform pressure with upper sound speed c_u = 1: P = ρ_u c_u²/γ (γ = 5/3); u = P/((γ − 1) ρ)
//! from the layer densities. The lattice positions are displaced by their Eq. 19 (upper layer)
//! and Eq. 20 (lower layer), with amplitude A and wavenumber κ (A = 0.01π, κ = 2):
//!
//! ```text
//! upper: ξ_x = −Aκ sin κx (e^{−κy} + e^{κy−2κL}),   ξ_y = −Aκ cos κx (e^{−κy} − e^{κy−2κL})
//! lower: ξ_x = −Aκ sin κx (−e^{κy} − e^{−κy−2κL}),  ξ_y =  Aκ cos κx (−e^{κy} + e^{−κy−2κL})
//! ```
//!
//! ξ_y vanishes at the walls (y = ±L), so the walls are natural. The sound crossing time is
//! t_sc = L / c_u.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::SVector;

use super::Scene;
use super::two_layer::{Rows, TwoLayer};
use crate::domain::{Boundary, Domain};
use crate::eos::IdealGas;
use crate::error::{Error, Result};
use crate::particles::{ParticleInit, Particles};
use crate::real::Real;

/// The perturbation of the damping test (the box, layers and gas are those of the module).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping {
    /// The amplitude A of Eqs. 19–20.
    pub amplitude: f64,
    /// The wavenumber κ of Eqs. 19–20 (a whole number of waves fits the period π when κ is an
    /// even integer).
    pub kappa: f64,
    /// The density ratio χ = ρ_l/ρ_u of the layers (2 in the paper).
    pub chi: usize,
}

impl Damping {
    /// The half width L = L_x = L_y of the box.
    pub const L: f64 = FRAC_PI_2;
    /// γ of the gas.
    pub const GAMMA: f64 = 5.0 / 3.0;
    /// The density of the upper layer.
    pub const RHO_UPPER: f64 = 1.0;
    /// The sound crossing time L / c_u of the upper layer (c_u = 1).
    pub const T_SC: f64 = FRAC_PI_2;

    /// Their §3.2 set-up: A = 0.01π, κ = 2, χ = 2.
    pub const fn cin10() -> Self {
        Self {
            amplitude: 0.01 * PI,
            kappa: 2.0,
            chi: 2,
        }
    }

    /// The same perturbation between layers of density ratio `chi`.
    pub const fn with_chi(self, chi: usize) -> Self {
        Self { chi, ..self }
    }

    /// The density of the lower layer, χ ρ_u.
    pub fn rho_lower(&self) -> f64 {
        self.chi as f64 * Self::RHO_UPPER
    }

    /// The uniform pressure ρ_u c_u²/γ.
    pub fn pressure() -> f64 {
        1.0 / Self::GAMMA
    }

    /// The lattices for `nx` upper columns (4 if fewer): the most isotropic pair of aligned
    /// lattices of equal particle mass in the 2L × L layers ([`TwoLayer::isotropic`]); at
    /// χ = 2, nx = 40 gives 40 × 21 above and 56 × 30 below, N = 2520.
    pub fn layout(&self, nx: usize) -> TwoLayer {
        TwoLayer::isotropic(nx.max(4), 2.0 * Self::L, Self::L, self.chi, Rows::Aligned)
    }

    /// The displacement (ξ_x, ξ_y) of Eq. 19 (`upper`, y > 0) or Eq. 20 (lower) at the lattice
    /// position (x, y).
    pub fn displacement(&self, x: f64, y: f64, upper: bool) -> (f64, f64) {
        let (a, k, l) = (self.amplitude, self.kappa, Self::L);
        if upper {
            let xi_x = -a * k * (k * x).sin() * ((-k * y).exp() + (k * y - 2.0 * k * l).exp());
            let xi_y = -a * k * (k * x).cos() * ((-k * y).exp() - (k * y - 2.0 * k * l).exp());
            (xi_x, xi_y)
        } else {
            let xi_x = -a * k * (k * x).sin() * (-(k * y).exp() - (-k * y - 2.0 * k * l).exp());
            let xi_y = a * k * (k * x).cos() * (-(k * y).exp() + (-k * y - 2.0 * k * l).exp());
            (xi_x, xi_y)
        }
    }

    /// The scene at `nx` upper columns in precision `T`: the lattices of [`Damping::layout`]
    /// ([`TwoLayer::positions`], upper layer first) displaced by Eqs. 19–20, at rest, with
    /// u = P/((γ − 1) ρ) and h = η √(m/ρ) from the layer densities ρ (computed in f64), and the
    /// tag of each particle its index in that order. A density ratio χ = 0 is an
    /// [`Error::InvalidParameter`].
    pub fn scene<T: Real>(&self, nx: usize, eta: f64) -> Result<Scene<T, 2>> {
        if self.chi == 0 {
            return Err(Error::InvalidParameter {
                name: "chi",
                value: 0.0,
                reason: "the density ratio of the layers must be at least 1",
            });
        }
        let lay = self.layout(nx);
        let l = Self::L;
        let m = lay.mass(Self::RHO_UPPER, PI, l);
        let p0 = Self::pressure();
        let (mut x, mut rho) = (Vec::with_capacity(lay.len()), Vec::with_capacity(lay.len()));
        for ([x0, y0], upper) in lay.positions(-l, PI, l) {
            let (ex, ey) = self.displacement(x0, y0, upper);
            x.push(SVector::<T, 2>::new(T::c(x0 + ex), T::c(y0 + ey)));
            rho.push(if upper {
                Self::RHO_UPPER
            } else {
                self.rho_lower()
            });
        }
        let n = x.len();
        let particles = Particles::new(ParticleInit {
            x,
            v: vec![SVector::zeros(); n],
            m: vec![T::c(m); n],
            u: rho
                .iter()
                .map(|&r| T::c(p0 / ((Self::GAMMA - 1.0) * r)))
                .collect(),
            h: rho.iter().map(|&r| T::c(eta * (m / r).sqrt())).collect(),
        })
        .and_then(|p| p.with_tags((0..n as u32).collect()))?;
        let domain = Domain::new(
            SVector::<T, 2>::new(T::c(-l), T::c(-l)),
            SVector::<T, 2>::new(T::c(l), T::c(l)),
            [Boundary::Periodic, Boundary::Mirror],
        )?;
        Ok(Scene {
            domain,
            eos: IdealGas::new(T::c(Self::GAMMA))?,
            particles,
        })
    }
}
