//! Glass initial conditions: particle sets with a uniform SPH density and none of a lattice's
//! preferred directions (the initial conditions of the blob test of Agertz et al. 2007 and Cha,
//! Inutsuka & Nayakshin 2010, §4.4).
//!
//! # Making a glass
//!
//! n equal-mass particles start at uniformly random positions in the periodic unit box
//! [0, 1)^D (total mass 1, so the mean density is 1) and are relaxed with the library's own
//! standard SPH (M4 kernel, h = η (m/ρ)^{1/D}, KDK leapfrog at its Courant step) under velocity
//! damping: after each step every velocity is multiplied by 1 − `damping` and every specific
//! energy reset to its initial value, so the gas is isothermal, P ∝ ρ, and the pressure
//! force pushes particles from dense to dilute regions until the density is uniform. The kinetic
//! energy the relaxation releases is removed by the damping, so the particles come to rest in a
//! minimum of the SPH potential energy: a glass.
//!
//! # Stopping criterion
//!
//! The relaxation stops when the density scatter
//!
//! ```text
//! s = [ (1/n) Σ_i (ρ_i/ρ̄ − 1)² ]^{1/2},   ρ̄ = (1/n) Σ_i ρ_i,
//! ```
//!
//! with ρ_i the M4 density sum at the stopping positions (evaluated afresh, with velocities
//! zero), falls below `tolerance` (default 1 %). A relaxation that has not reached it after
//! `max_steps` steps is an [`Error::GlassNotSettled`] with the scatter it reached.
//!
//! The glass is periodic, so copies of it tile a larger box without seams ([`Glass::tile`]).

use nalgebra::SVector;

use crate::domain::{Boundary, Domain};
use crate::eos::IdealGas;
use crate::error::{Error, Result, positive};
use crate::integrate::{RunConfig, Simulation};
use crate::kernel::CubicSpline;
use crate::particles::{ParticleInit, Particles};
use crate::real::Real;
use crate::scheme::StandardSph;

/// Parameters of a glass relaxation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlassConfig {
    /// Number of particles in the unit box.
    pub n: usize,
    /// Seed of the random start.
    pub seed: u64,
    /// Density scatter at which the relaxation stops.
    pub tolerance: f64,
    /// Steps allowed before [`Error::GlassNotSettled`].
    pub max_steps: u64,
    /// Fraction of every velocity removed after each step, in (0, 1].
    pub damping: f64,
    /// η of the relaxing SPH, h = η (m/ρ)^{1/D}.
    pub eta: f64,
}

impl GlassConfig {
    /// `n` particles, seed 1, tolerance 1 %, at most 2000 steps, damping 0.1, η = 1.2.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            seed: 1,
            tolerance: 0.01,
            max_steps: 2000,
            damping: 0.1,
            eta: 1.2,
        }
    }

    /// Checks every parameter; a violation is an [`Error::InvalidParameter`] naming it.
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "`!(a <= b)` is true for NaN, which must fail the check"
    )]
    pub fn validate(&self) -> Result<()> {
        if self.n < 2 {
            return Err(Error::InvalidParameter {
                name: "n",
                value: self.n as f64,
                reason: "a glass needs at least 2 particles",
            });
        }
        positive("tolerance", self.tolerance)?;
        positive("eta", self.eta)?;
        positive("damping", self.damping)?;
        if !(self.damping <= 1.0) {
            return Err(Error::InvalidParameter {
                name: "damping",
                value: self.damping,
                reason: "must be at most 1",
            });
        }
        if self.max_steps == 0 {
            return Err(Error::InvalidParameter {
                name: "max_steps",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        Ok(())
    }
}

/// A relaxed periodic glass in the unit box [0, 1)^D.
#[derive(Clone, Debug, PartialEq)]
pub struct Glass<const D: usize> {
    /// Positions in [0, 1)^D.
    pub x: Vec<SVector<f64, D>>,
    /// Density scatter s at these positions.
    pub scatter: f64,
    /// Relaxation steps taken.
    pub steps: u64,
}

/// SplitMix64 (Steele, Lea & Flood 2014): a 64-bit generator whose output passes BigCrush,
/// enough for random initial positions.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), 53 random bits.
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The density scatter s = rms(ρ_i/ρ̄ − 1) of `p`'s densities (module docs).
pub fn density_scatter<T: Real, const D: usize>(p: &Particles<T, D>) -> f64 {
    let n = p.rho.len() as f64;
    let mean = p.rho.iter().map(|r| r.to_f64()).sum::<f64>() / n;
    let var = p
        .rho
        .iter()
        .map(|r| (r.to_f64() / mean - 1.0).powi(2))
        .sum::<f64>()
        / n;
    var.sqrt()
}

/// `n` uniformly random positions in [0, 1)^D, the start of a relaxation.
pub fn random_positions<const D: usize>(n: usize, seed: u64) -> Vec<SVector<f64, D>> {
    let mut rng = SplitMix64(seed);
    (0..n)
        .map(|_| SVector::<f64, D>::from_fn(|_, _| rng.uniform()))
        .collect()
}

/// Isothermal unit-box particles at `x`: mass 1/n, u = 1, at rest, h from the mean spacing.
fn unit_box_particles<const D: usize>(
    x: Vec<SVector<f64, D>>,
    eta: f64,
) -> Result<Particles<f64, D>> {
    let n = x.len();
    let m = 1.0 / n as f64;
    Particles::new(ParticleInit {
        v: vec![SVector::zeros(); n],
        m: vec![m; n],
        u: vec![1.0; n],
        h: vec![eta * m.powf(1.0 / D as f64); n],
        x,
    })
}

impl<const D: usize> Glass<D> {
    /// Relaxes a random start to a glass (module docs).
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "a NaN scatter must count as not settled"
    )]
    pub fn generate(config: &GlassConfig) -> Result<Self> {
        config.validate()?;
        let domain =
            Domain::<f64, D>::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Periodic)?;
        let eos = IdealGas::new(5.0 / 3.0)?;
        let particles = unit_box_particles(random_positions(config.n, config.seed), config.eta)?;
        let scheme = StandardSph::new(CubicSpline, config.eta);
        let run = RunConfig {
            sort_every: 0,
            skin: 0.0,
            ..RunConfig::default()
        };
        let mut sim = Simulation::new(scheme, domain, eos, particles, run)?;
        let keep = 1.0 - config.damping;
        let mut scatter = f64::INFINITY;
        while sim.step() < config.max_steps {
            sim.advance(f64::INFINITY)?;
            let p = sim.particles_mut();
            for v in &mut p.v {
                *v *= keep;
            }
            p.u.fill(1.0);
            if sim.step() % 10 == 0 || sim.step() == config.max_steps {
                scatter = settled_scatter(&sim)?;
                if scatter < config.tolerance {
                    break;
                }
            }
        }
        if !(scatter < config.tolerance) {
            return Err(Error::GlassNotSettled {
                scatter,
                tolerance: config.tolerance,
                steps: sim.step(),
            });
        }
        let steps = sim.step();
        let x = sim
            .into_particles()
            .x
            .into_iter()
            .map(|x| x.map(|c| c.rem_euclid(1.0)))
            .collect();
        Ok(Self { x, scatter, steps })
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether the glass has no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Copies of the glass, scaled to cubes of side `side`, tiling the box [lo, hi]: each axis
    /// length must be a whole number of sides (within 1e-9 relative), else an
    /// [`Error::InvalidParameter`] `side`. Ordered tile by tile.
    pub fn tile<T: Real>(
        &self,
        lo: SVector<f64, D>,
        hi: SVector<f64, D>,
        side: f64,
    ) -> Result<Vec<SVector<T, D>>> {
        positive("side", side)?;
        let mut counts = [0usize; D];
        for a in 0..D {
            let k = (hi[a] - lo[a]) / side;
            let r = k.round();
            if !(r >= 1.0 && (k - r).abs() <= 1e-9 * r) {
                return Err(Error::InvalidParameter {
                    name: "side",
                    value: side,
                    reason: "the box must be a whole number of tiles along every axis",
                });
            }
            counts[a] = r as usize;
        }
        let tiles: usize = counts.iter().product();
        let mut out = Vec::with_capacity(tiles * self.len());
        for t in 0..tiles {
            let mut c = t;
            let mut origin = lo;
            for a in 0..D {
                origin[a] += (c % counts[a]) as f64 * side;
                c /= counts[a];
            }
            out.extend(self.x.iter().map(|x| (origin + x * side).map(|c| T::c(c))));
        }
        Ok(out)
    }
}

/// The density scatter of the simulation's positions with velocities zero: a fresh density
/// evaluation of a copy, so that the criterion reads the positions the glass is made of.
fn settled_scatter<const D: usize>(
    sim: &Simulation<f64, D, StandardSph<CubicSpline>>,
) -> Result<f64> {
    let mut p = sim.particles().clone();
    crate::density::compute_density(
        &CubicSpline,
        sim.eos(),
        sim.domain(),
        &mut p,
        &mut crate::neighbours::Neighbours::new(),
        sim.scheme().h_mode,
    )?;
    Ok(density_scatter(&p))
}
