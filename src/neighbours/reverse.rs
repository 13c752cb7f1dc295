//! The reverse index of symmetric lists: for every entry i → (j, identity) the position of
//! j → (i, identity), so that a pair loop can solve each pair once (see [`super::PairOnce`]).

use super::{Neighbours, unpack};
use crate::real::Real;

/// Marks an entry without a reverse (a ghost image, or a pair not listed from the other side).
pub const NO_REVERSE: u32 = u32::MAX;

impl<T: Real, const D: usize> Neighbours<T, D> {
    /// Computes, for every flat entry i → (j, identity), the flat index of the entry
    /// j → (i, identity) ([`NO_REVERSE`] for image entries or when j does not list i). Call after
    /// a symmetric build (otherwise every entry gets [`NO_REVERSE`]).
    ///
    /// One sequential merge, O(total), no search: each list is ascending in grid slot (the
    /// position of the neighbour's point in the cell-sorted grid array), because the query
    /// visits the cells in increasing cell index. Visiting the real particles in slot order,
    /// the entries i → j with slot(i) < slot(j) meet j's list in its own order, and a cursor per
    /// particle finds each reverse.
    pub fn compute_reverse(&mut self) {
        self.reverse_generation = self.generation;
        let total = self.entries.len();
        self.reverse.clear();
        self.reverse.resize(total, NO_REVERSE);
        if self.entry_slot.len() != total {
            return;
        }
        let (offsets, entries, slot, rev) = (
            &self.offsets,
            &self.entries,
            &self.entry_slot,
            &mut self.reverse,
        );
        let n = offsets.len() - 1;
        // cursor[j]: the next entry of j's list not yet matched or passed.
        let cursor = &mut self.cursor;
        cursor.clear();
        cursor.extend_from_slice(&offsets[..n]);
        for (s, &(point, _, _)) in self.sorted.iter().enumerate() {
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
                let (end, c) = (offsets[j + 1], &mut cursor[j]);
                // Skip j's entries of points before i that do not list j.
                while *c < end && slot[*c] < s {
                    *c += 1;
                }
                if *c < end && slot[*c] == s {
                    rev[k] = *c as u32;
                    rev[*c] = k as u32;
                    *c += 1;
                }
            }
        }
    }

    /// The reverse entries indexed by flat entry position ([`super::Pair::entry`]), or an empty
    /// slice when [`Neighbours::compute_reverse`] was not called since the last build.
    #[inline(always)]
    pub fn reverse(&self) -> &[u32] {
        if self.reverse_generation == self.generation {
            &self.reverse
        } else {
            &[]
        }
    }
}
