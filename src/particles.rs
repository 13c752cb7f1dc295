//! Structure-of-arrays particle storage with validated construction.

use nalgebra::SVector;

use crate::error::{Error, Quantity, Result};
use crate::real::Real;

/// The particles of a run, one array per quantity.
///
/// `x, v, m, u, h` are the state a user gives; `rho, p, c` are set by the density phase of a
/// scheme (the force phase writes into a separate [`crate::scheme::Derivatives`]). `tag` is a
/// free user label (e.g.
/// the layer a particle started in) that follows the particle when the storage is reordered.
/// Scheme-specific per-particle fields (gradients, switches) live in the scheme's own workspace.
#[derive(Clone, Debug, PartialEq)]
pub struct Particles<T: Real, const D: usize> {
    pub x: Vec<SVector<T, D>>,
    pub v: Vec<SVector<T, D>>,
    pub m: Vec<T>,
    pub u: Vec<T>,
    pub h: Vec<T>,
    pub rho: Vec<T>,
    pub p: Vec<T>,
    pub c: Vec<T>,
    pub tag: Vec<u32>,
}

fn check_len(q: Quantity, n: usize, found: usize) -> Result<()> {
    if n != found {
        return Err(Error::LengthMismatch {
            quantity: q,
            expected: n,
            found,
        });
    }
    Ok(())
}

fn check_positive<T: Real>(q: Quantity, values: &[T]) -> Result<()> {
    for (index, &s) in values.iter().enumerate() {
        let value = s.to_f64();
        if !value.is_finite() || value <= 0.0 {
            return Err(Error::InvalidParticle {
                index,
                quantity: q,
                value,
            });
        }
    }
    Ok(())
}

fn check_finite<T: Real, const D: usize>(q: Quantity, values: &[SVector<T, D>]) -> Result<()> {
    for (index, x) in values.iter().enumerate() {
        if let Some(bad) = x.iter().find(|c| !c.to_f64().is_finite()) {
            return Err(Error::InvalidParticle {
                index,
                quantity: q,
                value: bad.to_f64(),
            });
        }
    }
    Ok(())
}

/// The state a user gives for each particle, by name: positions `x`, velocities `v`, masses
/// `m`, specific internal energies `u` and initial smoothing lengths `h` (one entry per
/// particle). Turned into [`Particles`] by [`Particles::new`], which validates it; the named
/// fields keep `m`, `u` and `h`, all `Vec<T>`, from being swapped.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleInit<T: Real, const D: usize> {
    pub x: Vec<SVector<T, D>>,
    pub v: Vec<SVector<T, D>>,
    pub m: Vec<T>,
    pub u: Vec<T>,
    pub h: Vec<T>,
}

impl<T: Real, const D: usize> Particles<T, D> {
    /// Builds a particle set from `init`; ρ, P and c start at zero (a scheme's density phase
    /// sets them) and every tag at 0. The set is checked by [`Particles::validate`]; whether the
    /// positions lie in a box is checked by [`crate::Domain::check`].
    pub fn new(init: ParticleInit<T, D>) -> Result<Self> {
        let ParticleInit { x, v, m, u, h } = init;
        let n = x.len();
        let p = Self {
            x,
            v,
            m,
            u,
            h,
            rho: vec![T::zero(); n],
            p: vec![T::zero(); n],
            c: vec![T::zero(); n],
            tag: vec![0; n],
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks the user state: a non-empty set of at most 2^27 particles, every array as long as
    /// `x` ([`Error::LengthMismatch`] naming the array), finite positions and velocities, and
    /// finite positive masses, energies and smoothing lengths ([`Error::InvalidParticle`] naming
    /// the quantity and the first offending particle). ρ, P and c are outputs of the density
    /// phase and are only checked for length.
    pub fn validate(&self) -> Result<()> {
        let n = self.x.len();
        if n == 0 {
            return Err(Error::Empty);
        }
        if n > (1usize << 27) {
            return Err(Error::InvalidParameter {
                name: "particle count",
                value: n as f64,
                reason: "at most 2^27 particles are supported",
            });
        }
        check_len(Quantity::Velocity, n, self.v.len())?;
        check_len(Quantity::Mass, n, self.m.len())?;
        check_len(Quantity::InternalEnergy, n, self.u.len())?;
        check_len(Quantity::SmoothingLength, n, self.h.len())?;
        check_len(Quantity::Density, n, self.rho.len())?;
        check_len(Quantity::Pressure, n, self.p.len())?;
        check_len(Quantity::SoundSpeed, n, self.c.len())?;
        check_len(Quantity::Tag, n, self.tag.len())?;
        check_finite(Quantity::Position, &self.x)?;
        check_finite(Quantity::Velocity, &self.v)?;
        check_positive(Quantity::Mass, &self.m)?;
        check_positive(Quantity::InternalEnergy, &self.u)?;
        check_positive(Quantity::SmoothingLength, &self.h)?;
        Ok(())
    }

    /// Sets the user tags (one per particle; a different count is an [`Error::LengthMismatch`]
    /// of [`Quantity::Tag`]).
    pub fn with_tags(mut self, tag: Vec<u32>) -> Result<Self> {
        check_len(Quantity::Tag, self.len(), tag.len())?;
        self.tag = tag;
        Ok(self)
    }

    /// Number of particles.
    #[inline]
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Always false: a particle set is never empty.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Reorders every array by `order` (new index k holds old particle `order[k]`).
    pub fn permute(&mut self, order: &[u32]) {
        apply(&mut self.x, order);
        apply(&mut self.v, order);
        apply(&mut self.m, order);
        apply(&mut self.u, order);
        apply(&mut self.h, order);
        apply(&mut self.rho, order);
        apply(&mut self.p, order);
        apply(&mut self.c, order);
        apply(&mut self.tag, order);
    }

    /// Converts to another precision (for f32/f64 comparisons).
    pub fn cast<U: Real>(&self) -> Particles<U, D> {
        let s = |v: &Vec<T>| v.iter().map(|x| U::c(x.to_f64())).collect::<Vec<U>>();
        let vv = |v: &Vec<SVector<T, D>>| {
            v.iter()
                .map(|x| x.map(|c| U::c(c.to_f64())))
                .collect::<Vec<_>>()
        };
        Particles {
            x: vv(&self.x),
            v: vv(&self.v),
            m: s(&self.m),
            u: s(&self.u),
            h: s(&self.h),
            rho: s(&self.rho),
            p: s(&self.p),
            c: s(&self.c),
            tag: self.tag.clone(),
        }
    }
}

/// Reorders `v` by `order` (new index k holds old element `order[k]`).
pub fn apply<V: Copy>(v: &mut Vec<V>, order: &[u32]) {
    let new: Vec<V> = order.iter().map(|&k| v[k as usize]).collect();
    *v = new;
}
