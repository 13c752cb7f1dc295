//! The reverse index of symmetric lists: for every entry i → (j, identity) the position of
//! j → (i, identity), so that a pair loop can solve each pair once (see [`super::PairOnce`]).

use std::sync::atomic::{AtomicU32, Ordering};

use rayon::prelude::*;

use super::{Neighbours, unpack};
use crate::real::Real;

/// Marks an entry without a reverse (a ghost image, or a pair not listed from the other side).
pub const NO_REVERSE: u32 = u32::MAX;

/// The reverse index's storage: written concurrently by [`Neighbours::compute_reverse`] (every
/// element by exactly one thread), read through [`Reverse`].
#[derive(Debug, Default)]
pub(super) struct ReverseIndex(pub(super) Vec<AtomicU32>);

impl Clone for ReverseIndex {
    fn clone(&self) -> Self {
        Self(
            self.0
                .iter()
                .map(|a| AtomicU32::new(a.load(Ordering::Relaxed)))
                .collect(),
        )
    }
}

/// Read-only view of the reverse index, by flat entry position ([`super::Pair::entry`]).
#[derive(Clone, Copy, Debug)]
pub struct Reverse<'a>(&'a [AtomicU32]);

impl Reverse<'_> {
    /// Number of entries (0 when there is no index).
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether there is no index.
    #[inline(always)]
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The flat position of the reverse of entry `k`, or [`NO_REVERSE`].
    #[inline(always)]
    pub fn get(&self, k: usize) -> u32 {
        // Written only under `&mut Neighbours`, so any ordering reads the final value.
        self.0[k].load(Ordering::Relaxed)
    }
}

impl<T: Real, const D: usize> Neighbours<T, D> {
    /// Computes, for every flat entry i → (j, identity), the flat index of the entry
    /// j → (i, identity) ([`NO_REVERSE`] for image entries or when j does not list i). Call after
    /// a symmetric build (otherwise, or with 2^32 − 1 entries or more, every entry gets
    /// [`NO_REVERSE`]).
    ///
    /// A merge, O(total), no search: each list is ascending in grid slot (the position of the
    /// neighbour's point in the cell-sorted grid array), because the query visits the cells in
    /// increasing cell index. Visiting the real particles in slot order, the entries i → j with
    /// slot(i) < slot(j) meet j's list in its own order, and a cursor per particle finds each
    /// reverse. The slot range is split into one block per thread, each with its own cursors;
    /// the block of slot s writes the entries i → j of the particle i at s and the entries
    /// j → i at slot s, so every entry is written once and the index does not depend on the
    /// number of threads.
    pub fn compute_reverse(&mut self) {
        self.reverse_generation = self.generation;
        let total = self.entries.len();
        let rev = &mut self.reverse.0;
        rev.resize_with(total, || AtomicU32::new(NO_REVERSE));
        rev.par_iter_mut().for_each(|r| *r.get_mut() = NO_REVERSE);
        // Positions are stored as u32: beyond that every entry keeps NO_REVERSE (and is solved
        // by its own particle).
        if self.entry_slot.len() != total || self.sorted.is_empty() || total >= NO_REVERSE as usize
        {
            return;
        }
        let (offsets, entries, slot, rev) = (&self.offsets, &self.entries, &self.entry_slot, &*rev);
        let n = offsets.len() - 1;
        let blocks = rayon::current_num_threads().clamp(1, self.sorted.len());
        let block = self.sorted.len().div_ceil(blocks);
        // cursor[j]: the next entry of j's list not yet matched or passed, per block.
        self.cursors.resize_with(blocks, Vec::new);
        self.sorted
            .par_chunks(block)
            .zip(self.cursors.par_iter_mut())
            .enumerate()
            .for_each(|(b, (points, cursor))| {
                cursor.clear();
                cursor.extend(offsets[..n].iter().map(|&o| o as u32));
                for (s, &(point, _, _)) in (b * block..).zip(points) {
                    let (i, img) = unpack(point);
                    if img != 0 {
                        continue;
                    }
                    let s = s as u32;
                    for k in offsets[i]..offsets[i + 1] {
                        let (j, img) = unpack(entries[k]);
                        if img != 0 || slot[k] < s {
                            continue; // an image, or matched (or not) from j's side
                        }
                        let (end, c) = (offsets[j + 1] as u32, &mut cursor[j]);
                        // Skip j's entries of points before i that do not list j.
                        while *c < end && slot[*c as usize] < s {
                            *c += 1;
                        }
                        if *c < end && slot[*c as usize] == s {
                            rev[k].store(*c, Ordering::Relaxed);
                            rev[*c as usize].store(k as u32, Ordering::Relaxed);
                            *c += 1;
                        }
                    }
                }
            });
    }

    /// The reverse entries indexed by flat entry position ([`super::Pair::entry`]); empty when
    /// [`Neighbours::compute_reverse`] was not called since the last build.
    #[inline(always)]
    pub fn reverse(&self) -> Reverse<'_> {
        if self.reverse_generation == self.generation {
            Reverse(&self.reverse.0)
        } else {
            Reverse(&[])
        }
    }
}
