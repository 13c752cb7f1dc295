//! The pair view: one neighbour entry of particle i as a [`Pair`] record, and the rule by which
//! a symmetric pair loop solves each pair once ([`PairOnce`]).

use std::ops::{Index, IndexMut};

use nalgebra::SVector;

use super::{NO_REVERSE, Neighbours, Reverse, unpack};
use crate::domain::Image;
use crate::real::Real;

/// A per-particle record a pair view reads the position from: the position vector itself, or a
/// packed record of everything a loop reads of a neighbour (one cache line per neighbour).
pub trait Positioned<T: Real, const D: usize> {
    fn position(&self) -> &SVector<T, D>;
}

impl<T: Real, const D: usize> Positioned<T, D> for SVector<T, D> {
    #[inline(always)]
    fn position(&self) -> &SVector<T, D> {
        self
    }
}

/// One neighbour entry of particle i: neighbour j seen through `image`, at
/// x_ij = x_i − image(x_j), r = |x_ij|.
///
/// `r` is zero when the image of a particle lying on a mirror wall is the particle itself;
/// density sums keep that term, gradient and force loops skip it ([`Pairs::apart`]).
#[derive(Clone, Copy, Debug)]
pub struct Pair<'a, T: Real, const D: usize> {
    /// The real neighbour.
    pub j: usize,
    /// The map from the real neighbour to the neighbour position: fields of j enter a pair
    /// term as `image.vector(&v[j])`, `image.tensor(&grad_v[j])`; scalars are unchanged.
    pub image: &'a Image<T, D>,
    /// x_i − image(x_j).
    pub xij: SVector<T, D>,
    /// |x_ij|.
    pub r: T,
    /// The entry's position in the flat entry array: the index of a per-entry buffer
    /// ([`Neighbours::try_for_each_entries`]) and of [`Neighbours::reverse`].
    pub entry: usize,
    /// Image code (0: the particle itself).
    code: usize,
}

impl<T: Real, const D: usize> Pair<'_, T, D> {
    /// Whether j enters as itself, not through a boundary image.
    #[inline(always)]
    pub fn is_real(&self) -> bool {
        self.code == 0
    }
}

/// The pairs of one particle, in list order (see [`Neighbours::pairs`]).
#[derive(Clone, Debug)]
pub struct Pairs<'a, T: Real, const D: usize, P> {
    entries: std::slice::Iter<'a, u32>,
    entry: usize,
    images: &'a [Image<T, D>],
    x: &'a [P],
    xi: SVector<T, D>,
    /// Lists kept with a skin: κ², h_i and every h_j, for the reach test
    /// r² < κ² max(h_i, h_j)² (see [`Neighbours::build_kept`]).
    cut: Option<(T, T, &'a [T])>,
}

impl<'a, T: Real, const D: usize, P: Positioned<T, D>> Iterator for Pairs<'a, T, D, P> {
    type Item = Pair<'a, T, D>;

    #[inline(always)]
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "a NaN distance fails the reach test, as in the build"
    )]
    fn next(&mut self) -> Option<Pair<'a, T, D>> {
        loop {
            let &e = self.entries.next()?;
            let (j, code) = unpack(e);
            let image = &self.images[code];
            let xij = self.xi - image.point(self.x[j].position());
            let entry = self.entry;
            self.entry += 1;
            if let Some((k2, hi, h)) = self.cut {
                let hm = hi.max(h[j]);
                if !(xij.norm_squared() < k2 * hm * hm) {
                    continue;
                }
            }
            return Some(Pair {
                j,
                image,
                xij,
                r: xij.norm(),
                entry,
                code,
            });
        }
    }

    #[inline]
    fn size_hint(&self) -> (usize, Option<usize>) {
        let (lo, hi) = self.entries.size_hint();
        (if self.cut.is_some() { 0 } else { lo }, hi)
    }
}

impl<'a, T: Real, const D: usize, P: Positioned<T, D>> Pairs<'a, T, D, P> {
    /// The pairs at a positive distance (r ≤ 0 skipped): the loops whose terms carry x_ij / r.
    #[inline(always)]
    pub fn apart(self) -> Apart<'a, T, D, P> {
        Apart(self)
    }
}

/// The pairs of one particle at a positive distance (see [`Pairs::apart`]); an explicit loop
/// rather than `filter`, whose `try_fold` is not always inlined into the loops over it.
#[derive(Clone, Debug)]
pub struct Apart<'a, T: Real, const D: usize, P>(Pairs<'a, T, D, P>);

impl<'a, T: Real, const D: usize, P: Positioned<T, D>> Iterator for Apart<'a, T, D, P> {
    type Item = Pair<'a, T, D>;

    #[inline(always)]
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "`!(a > b)` is true for NaN, which must fail the check"
    )]
    fn next(&mut self) -> Option<Pair<'a, T, D>> {
        loop {
            let pair = self.0.next()?;
            if !(pair.r <= T::zero()) {
                return Some(pair);
            }
        }
    }

    #[inline]
    fn size_hint(&self) -> (usize, Option<usize>) {
        (0, self.0.size_hint().1)
    }
}

impl<T: Real, const D: usize> Neighbours<T, D> {
    /// The neighbour pairs of particle i, with positions read from `x[k].position()` (the
    /// positions the lists were built for, or records holding them). Every entry is yielded,
    /// including a coincident mirror image (r = 0; [`Pairs::apart`] skips those), except, in
    /// lists kept with a skin ([`Neighbours::build_kept`]), the entries beyond the current
    /// reach.
    ///
    /// ```
    /// # use gsph::nalgebra::{SVector, Vector2};
    /// # use gsph::neighbours::{Neighbours, Reach};
    /// # use gsph::{Boundary, Domain};
    /// let domain = Domain::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Periodic)?;
    /// let x = vec![Vector2::new(0.1_f64, 0.5), Vector2::new(0.9, 0.5)];
    /// let mut nb = Neighbours::new();
    /// nb.build(&domain, &x, &[0.1; 2], 2.0, Reach::Gather)?;
    /// // Particle 0 sees particle 1 through the periodic image at x = −0.1.
    /// let p = nb.pairs(0, &x).next().unwrap();
    /// assert_eq!((p.j, p.is_real()), (1, false));
    /// assert!((p.r - 0.2).abs() < 1e-12);
    /// # Ok::<(), gsph::Error>(())
    /// ```
    #[inline(always)]
    pub fn pairs<'a, P: Positioned<T, D>>(&'a self, i: usize, x: &'a [P]) -> Pairs<'a, T, D, P> {
        let (start, end) = (self.offsets[i], self.offsets[i + 1]);
        Pairs {
            entries: self.entries[start..end].iter(),
            entry: start,
            images: &self.images,
            x,
            xi: *x[i].position(),
            cut: self
                .kept
                .cut
                .as_ref()
                .map(|(k2, h)| (*k2, h[i], h.as_slice())),
        }
    }
}

/// **Solve each pair once**: in a symmetric pair loop over lists with a reverse index, the pair
/// {i, j} listed from both sides (real neighbours, entries i → j and j → i) is solved by its
/// lower-index member, i.e. by i when j > i; the other member reads the result at the reverse
/// entry. Image entries and entries without a reverse are solved by their own particle.
///
/// A result shared this way must be the same from both sides up to the sign of the terms odd
/// in e_ij = x_ij / r (e.g. P*_ij even, u*_ij odd: v*_ij = u*_ij e_ij).
///
/// Without a reverse index ([`Neighbours::compute_reverse`] not called since the build) every
/// entry is solved by its own particle.
#[derive(Clone, Copy, Debug)]
pub struct PairOnce<'a> {
    reverse: Reverse<'a>,
}

impl<'a> PairOnce<'a> {
    pub fn new<T: Real, const D: usize>(nb: &'a Neighbours<T, D>) -> Self {
        Self {
            reverse: nb.reverse(),
        }
    }

    /// Whether particle i solves its entry `pair`.
    #[inline(always)]
    pub fn owns<T: Real, const D: usize>(&self, i: usize, pair: &Pair<'_, T, D>) -> bool {
        pair.code != 0
            || self.reverse.is_empty()
            || self.reverse.get(pair.entry) == NO_REVERSE
            || pair.j > i
    }

    /// The result of i's entry `pair` in a per-entry buffer filled by the owners: the entry's
    /// own value and `false` when i owns it, else the reverse entry's value and `true` (the
    /// caller flips the odd terms).
    #[inline(always)]
    pub fn result<V: Copy, T: Real, const D: usize>(
        &self,
        i: usize,
        pair: &Pair<'_, T, D>,
        results: &[V],
    ) -> (V, bool) {
        if self.owns(i, pair) {
            (results[pair.entry], false)
        } else {
            (results[self.reverse.get(pair.entry) as usize], true)
        }
    }
}

/// Particle i's part of a per-entry buffer, indexed by flat entry ([`Pair::entry`]).
#[derive(Debug)]
pub struct EntrySlots<'b, V> {
    base: usize,
    values: &'b mut [V],
}

impl<'b, V> EntrySlots<'b, V> {
    #[inline(always)]
    pub(super) fn new(base: usize, values: &'b mut [V]) -> Self {
        Self { base, values }
    }
}

impl<V> Index<usize> for EntrySlots<'_, V> {
    type Output = V;
    #[inline(always)]
    fn index(&self, entry: usize) -> &V {
        &self.values[entry - self.base]
    }
}

impl<V> IndexMut<usize> for EntrySlots<'_, V> {
    #[inline(always)]
    fn index_mut(&mut self, entry: usize) -> &mut V {
        &mut self.values[entry - self.base]
    }
}
