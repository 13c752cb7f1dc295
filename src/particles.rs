//! Structure-of-arrays particle storage with validated construction.

use nalgebra::SVector;
use rayon::prelude::*;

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
        // Destructured, so that a new field cannot be left out.
        let Particles {
            x,
            v,
            m,
            u,
            h,
            rho,
            p,
            c,
            tag,
        } = self;
        apply(x, order);
        apply(v, order);
        apply(m, order);
        apply(u, order);
        apply(h, order);
        apply(rho, order);
        apply(p, order);
        apply(c, order);
        apply(tag, order);
    }

    /// Copies `from` into `self`, reusing `self`'s arrays (each copied in parallel chunks of
    /// 4 096 entries), where `clone_from` of the derived `Clone` would allocate a fresh copy.
    pub fn copy_from(&mut self, from: &Self) {
        fn copy<V: Copy + Send + Sync>(to: &mut Vec<V>, from: &[V]) {
            if to.len() != from.len() {
                to.clear();
                to.extend_from_slice(from);
                return;
            }
            const CHUNK: usize = 1 << 12;
            to.par_chunks_mut(CHUNK)
                .zip(from.par_chunks(CHUNK))
                .for_each(|(t, f)| t.copy_from_slice(f));
        }
        // Destructured, so that a new field cannot be left out.
        let Particles {
            x,
            v,
            m,
            u,
            h,
            rho,
            p,
            c,
            tag,
        } = from;
        copy(&mut self.x, x);
        copy(&mut self.v, v);
        copy(&mut self.m, m);
        copy(&mut self.u, u);
        copy(&mut self.h, h);
        copy(&mut self.rho, rho);
        copy(&mut self.p, p);
        copy(&mut self.c, c);
        copy(&mut self.tag, tag);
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// A set of `n` particles in which every quantity of particle k is a distinct function of
    /// `k + offset`, so that a value out of place in any array is seen.
    fn numbered(n: usize, offset: f64) -> Particles<f64, 2> {
        let f = |k: usize, s: f64| (k as f64 + offset) * s + 1.0;
        Particles {
            x: (0..n).map(|k| Vector2::new(f(k, 1.0), f(k, 2.0))).collect(),
            v: (0..n).map(|k| Vector2::new(f(k, 3.0), f(k, 4.0))).collect(),
            m: (0..n).map(|k| f(k, 5.0)).collect(),
            u: (0..n).map(|k| f(k, 6.0)).collect(),
            h: (0..n).map(|k| f(k, 7.0)).collect(),
            rho: (0..n).map(|k| f(k, 8.0)).collect(),
            p: (0..n).map(|k| f(k, 9.0)).collect(),
            c: (0..n).map(|k| f(k, 10.0)).collect(),
            tag: (0..n).map(|k| (k as u32) ^ 0x5a5a).collect(),
        }
    }

    #[test]
    fn copy_from_reproduces_every_array() {
        // 10 000 particles span three chunks, the last one partial.
        let from = numbered(10_000, 0.0);
        for (len, offset) in [(10_000, 0.5), (3, 0.5), (0, 0.0)] {
            let mut to = numbered(len, offset);
            to.copy_from(&from);
            assert_eq!(to, from, "copy into a set of {len} particles");
        }
    }

    #[test]
    fn permute_moves_every_array_together() {
        let n = 1_000;
        let old = numbered(n, 0.0);
        let order: Vec<u32> = (0..n as u32).map(|k| (k * 367) % n as u32).collect();
        let mut new = old.clone();
        new.permute(&order);
        for (k, &o) in order.iter().enumerate() {
            let o = o as usize;
            assert_eq!(
                (new.x[k], new.v[k], new.m[k], new.u[k], new.h[k]),
                (old.x[o], old.v[o], old.m[o], old.u[o], old.h[o])
            );
            assert_eq!(
                (new.rho[k], new.p[k], new.c[k], new.tag[k]),
                (old.rho[o], old.p[o], old.c[o], old.tag[o])
            );
        }
    }
}
