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

impl<T: Real, const D: usize> Particles<T, D> {
    /// Builds a particle set from positions, velocities, masses, specific internal energies and
    /// initial smoothing lengths. Rejects an empty set, arrays of different lengths, non-finite
    /// positions or velocities and non-positive (or non-finite) masses, energies and h; the error
    /// names the quantity and the first offending particle. Whether the positions lie in a box is
    /// checked by [`crate::Domain::check`].
    pub fn new(
        x: Vec<SVector<T, D>>,
        v: Vec<SVector<T, D>>,
        m: Vec<T>,
        u: Vec<T>,
        h: Vec<T>,
    ) -> Result<Self> {
        let n = x.len();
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
        check_len(Quantity::Velocity, n, v.len())?;
        check_len(Quantity::Mass, n, m.len())?;
        check_len(Quantity::InternalEnergy, n, u.len())?;
        check_len(Quantity::SmoothingLength, n, h.len())?;
        check_finite(Quantity::Position, &x)?;
        check_finite(Quantity::Velocity, &v)?;
        check_positive(Quantity::Mass, &m)?;
        check_positive(Quantity::InternalEnergy, &u)?;
        check_positive(Quantity::SmoothingLength, &h)?;
        Ok(Self {
            x,
            v,
            m,
            u,
            h,
            rho: vec![T::zero(); n],
            p: vec![T::zero(); n],
            c: vec![T::zero(); n],
            tag: vec![0; n],
        })
    }

    /// Sets the user tags (one per particle).
    pub fn with_tags(mut self, tag: Vec<u32>) -> Result<Self> {
        check_len(Quantity::Position, self.len(), tag.len())?;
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
