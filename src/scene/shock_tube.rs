//! The Sod shock tube, in 1-D and as a 2-D strip, with its exact solution and L1 errors.
//!
//! x ∈ [−0.5, 0.5] with the interface at x = 0, mirror walls at both ends, γ = 1.4,
//! (ρ, P, v) = (1, 1, 0) | (0.125, 0.1, 0), equal-mass particles on a lattice on each side (the
//! spacing ratio follows the density ratio; in 2-D the right lattice is 4Δ × 2Δ against Δ × Δ on
//! the left, periodic across a strip of width `width`). Until t ≈ 0.28 no wave reaches a wall,
//! so the exact solution of the Riemann problem is the exact solution of the tube.

use nalgebra::SVector;

use crate::domain::{Boundary, Domain};
use crate::eos::IdealGas;
use crate::error::{Error, Result};
use crate::integrate::{RunConfig, Simulation};
use crate::particles::Particles;
use crate::real::Real;
use crate::riemann::{ExactSolution, State};
use crate::scheme::ForceScheme;

/// A Sod tube: the box, the gas and the particles.
pub struct ShockTube<T: Real, const D: usize> {
    pub domain: Domain<T, D>,
    pub eos: IdealGas<T>,
    pub particles: Particles<T, D>,
    pub exact: ExactSolution<f64>,
}

/// L1 errors of density, velocity (along the tube) and pressure: the mean over particles of
/// |q_i − q_exact(x_i, t)|.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct L1 {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
}

/// The classic Sod states (left, right) and γ.
pub fn sod_states() -> (State<f64>, State<f64>, f64) {
    (
        State {
            rho: 1.0,
            p: 1.0,
            u: 0.0,
        },
        State {
            rho: 0.125,
            p: 0.1,
            u: 0.0,
        },
        1.4,
    )
}

impl<T: Real, const D: usize> ShockTube<T, D> {
    /// A simulation of this tube with `scheme` and `config`; the particles are copied, so the
    /// tube (and its exact solution) stays at hand for the errors.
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

    /// Sod tube with about `n` particles in all (8/9 of them on the left); `eta` sets the initial
    /// h = η (m/ρ)^{1/D}. D must be 1 or 2.
    pub fn sod(n: usize, eta: f64) -> Result<Self> {
        let (l, r, gamma) = sod_states();
        if !(1..=2).contains(&D) {
            return Err(Error::InvalidParameter {
                name: "dimension",
                value: D as f64,
                reason: "the shock tube is built in 1-D or 2-D",
            });
        }
        if n < 18 {
            return Err(Error::InvalidParameter {
                name: "n",
                value: n as f64,
                reason: "need at least 18 particles",
            });
        }
        let eos = IdealGas::new(T::c(gamma))?;
        let mut xs: Vec<SVector<T, D>> = Vec::new();
        let (lo, hi);
        if D == 1 {
            let nr = (n / 9).max(2);
            let nl = 8 * nr;
            let (dl, dr) = (0.5 / nl as f64, 0.5 / nr as f64);
            for k in 0..nl {
                xs.push(SVector::from_element(T::c(-0.5 + (k as f64 + 0.5) * dl)));
            }
            for k in 0..nr {
                xs.push(SVector::from_element(T::c((k as f64 + 0.5) * dr)));
            }
            lo = SVector::from_element(T::c(-0.5));
            hi = SVector::from_element(T::c(0.5));
        } else {
            // Left: Δ × Δ; right: 4Δ × 2Δ; ny rows across the strip (ny even).
            // n = ny (nlx + nlx/4) with nlx = 0.5/Δ, ny = width/Δ; take width = 16Δ·k.
            let total_per_row = 1.25; // particles per row per left column
            let nlx_f = ((n as f64 / total_per_row) / 16.0).sqrt() * 4.0;
            let nlx = ((nlx_f / 4.0).round() as usize).max(2) * 4;
            let dx = 0.5 / nlx as f64;
            let ny = (n as f64 / (1.25 * nlx as f64)).round().max(4.0) as usize / 2 * 2;
            let width = ny as f64 * dx;
            for ky in 0..ny {
                for kx in 0..nlx {
                    let mut p = SVector::<T, D>::zeros();
                    p[0] = T::c(-0.5 + (kx as f64 + 0.5) * dx);
                    p[1] = T::c((ky as f64 + 0.5) * dx);
                    xs.push(p);
                }
            }
            for ky in 0..ny / 2 {
                for kx in 0..nlx / 4 {
                    let mut p = SVector::<T, D>::zeros();
                    p[0] = T::c((kx as f64 + 0.5) * 4.0 * dx);
                    p[1] = T::c((ky as f64 + 0.5) * 2.0 * dx);
                    xs.push(p);
                }
            }
            let mut l = SVector::<T, D>::zeros();
            let mut h = SVector::<T, D>::zeros();
            l[0] = T::c(-0.5);
            h[0] = T::c(0.5);
            h[1] = T::c(width);
            lo = l;
            hi = h;
        }
        let mut bc = [Boundary::Periodic; D];
        bc[0] = Boundary::Mirror;
        let domain = Domain::new(lo, hi, bc)?;
        let np = xs.len();
        let n_left = xs.iter().filter(|x| x[0] < T::zero()).count();
        let area = domain.volume().to_f64();
        // Equal masses: the left half holds ρ_L · area/2.
        let m = l.rho * 0.5 * area / n_left as f64;
        let mut v = Vec::with_capacity(np);
        let mut u = Vec::with_capacity(np);
        let mut h = Vec::with_capacity(np);
        for x in &xs {
            let s = if x[0] < T::zero() { l } else { r };
            v.push(SVector::zeros());
            u.push(eos.energy(T::c(s.rho), T::c(s.p)));
            h.push(T::c(eta * (m / s.rho).powf(1.0 / D as f64)));
        }
        let tags = xs.iter().map(|x| u32::from(x[0] >= T::zero())).collect();
        let particles = Particles::new(xs, v, vec![T::c(m); np], u, h)?.with_tags(tags)?;
        let exact = ExactSolution::new(l, r, gamma).map_err(|f| Error::Riemann {
            i: 0,
            j: 0,
            failure: f,
            when: None,
        })?;
        Ok(Self {
            domain,
            eos,
            particles,
            exact,
        })
    }
}

/// L1 errors of a particle set against the exact solution at time `t` (interface at x = 0).
pub fn l1_errors<T: Real, const D: usize>(
    exact: &ExactSolution<f64>,
    p: &Particles<T, D>,
    t: f64,
) -> L1 {
    let mut e = L1 {
        rho: 0.0,
        u: 0.0,
        p: 0.0,
    };
    for i in 0..p.len() {
        let s = exact.sample(p.x[i][0].to_f64() / t);
        e.rho += (p.rho[i].to_f64() - s.rho).abs();
        e.u += (p.v[i][0].to_f64() - s.u).abs();
        e.p += (p.p[i].to_f64() - s.p).abs();
    }
    let n = p.len() as f64;
    L1 {
        rho: e.rho / n,
        u: e.u / n,
        p: e.p / n,
    }
}
