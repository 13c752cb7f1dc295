//! Cell-grid neighbour search with boundary images, and the pair view of the lists.
//!
//! Boundaries are handled with **ghost images** (see [`crate::domain`]): every particle within
//! the search radius of a periodic or mirror face gets one image per face combination (up to
//! 3^D − 1, [`crate::Domain::images`]), and the grid holds real particles and images alike. A
//! neighbour entry is a packed `u32` (private to this module): the real particle's index in the
//! low 27 bits and the image code (0 = the particle itself) in the high 5 bits. Pair loops read
//! the lists through [`Neighbours::pairs`], which applies the image map on the fly, so no field
//! is ever copied to ghosts. With the domain check of [`crate::Domain::check_support`] every pair within
//! the kernel support interacts through exactly one image.
//!
//! Two reaches are offered, for a loop with kernel support `κ` (in units of h):
//! - [`Reach::Gather`]: j is a neighbour of i when `r_ij < κ h_i` (density sums);
//! - [`Reach::Symmetric`]: when `r_ij < κ max(h_i, h_j)` (force loops: the relation is symmetric,
//!   so both members of a pair see each other).
//!
//! The lists are flat (CSR: `offsets`, `entries`), reused between builds, built in parallel and
//! in an order that does not depend on the number of threads: each particle's entries are
//! ascending in grid slot (cell by cell; the grid searches 5^D cells of half the reach). For
//! symmetric lists, [`Neighbours::reverse`] gives for each real-neighbour entry i → j the
//! position of j → i, so that a pair loop can solve each pair once ([`PairOnce`]).
//!
//! Layout: `grid` (the cell grid and its query), `build` (the CSR lists), `reverse` (the reverse
//! index), `pairs` (the pair view and the solve-once rule).

mod build;
mod grid;
mod kept;
mod pairs;
mod reverse;

use nalgebra::SVector;
use rayon::prelude::*;

#[cfg(feature = "testing")]
use crate::domain::Domain;
use crate::domain::Image;
use crate::error::Result;
use crate::real::Real;

pub use pairs::{Apart, EntrySlots, Pair, PairOnce, Pairs, Positioned};
pub use reverse::{NO_REVERSE, Reverse};

/// Which pairs a neighbour list holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reach {
    /// `r < κ h_i`.
    Gather,
    /// `r < κ max(h_i, h_j)`.
    Symmetric,
}

const INDEX_BITS: u32 = 27;
const INDEX_MASK: u32 = (1 << INDEX_BITS) - 1;

/// Splits a packed neighbour entry into (real particle index, image code).
#[inline(always)]
fn unpack(entry: u32) -> (usize, usize) {
    (
        (entry & INDEX_MASK) as usize,
        (entry >> INDEX_BITS) as usize,
    )
}

#[inline(always)]
fn pack(index: usize, image: usize) -> u32 {
    (index as u32) | ((image as u32) << INDEX_BITS)
}

/// Flat neighbour lists plus the grid and image buffers they are built from (all reused).
#[derive(Clone, Debug)]
pub struct Neighbours<T: Real, const D: usize> {
    images: Vec<Image<T, D>>,
    offsets: Vec<usize>,
    entries: Vec<u32>,
    // grid buffers
    points: Vec<grid::Point<T, D>>,
    cell_of: Vec<u32>,
    cell_start: Vec<u32>,
    cell_h_max: Vec<T>,
    sorted: Vec<grid::Point<T, D>>,
    chunks: Vec<Vec<u32>>,
    chunk_slots: Vec<Vec<u32>>,
    chunk_counts: Vec<Vec<u32>>,
    /// Symmetric builds: the grid slot (position in `sorted`) of every entry's point.
    entry_slot: Vec<u32>,
    dims: [usize; D],
    origin: SVector<T, D>,
    inv_cell: T,
    reverse: reverse::ReverseIndex,
    /// The reverse merge's cursors, one array per block of slots.
    cursors: Vec<Vec<u32>>,
    generation: u64,
    reverse_generation: u64,
    /// The master list of [`Neighbours::build_kept`].
    kept: kept::Kept<T, D>,
}

impl<T: Real, const D: usize> Default for Neighbours<T, D> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const D: usize> Neighbours<T, D> {
    pub fn new() -> Self {
        Self {
            images: Vec::new(),
            offsets: Vec::new(),
            entries: Vec::new(),
            points: Vec::new(),
            cell_of: Vec::new(),
            cell_start: Vec::new(),
            cell_h_max: Vec::new(),
            sorted: Vec::new(),
            chunks: Vec::new(),
            chunk_slots: Vec::new(),
            chunk_counts: Vec::new(),
            entry_slot: Vec::new(),
            dims: [0; D],
            origin: SVector::zeros(),
            inv_cell: T::one(),
            reverse: reverse::ReverseIndex::default(),
            cursors: Vec::new(),
            generation: 1,
            reverse_generation: 0,
            kept: kept::Kept::default(),
        }
    }

    /// Number of particles the lists were built for.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Total number of entries (pairs counted from both sides).
    pub fn total(&self) -> usize {
        self.entries.len()
    }

    /// Mean number of neighbours per particle (self excluded).
    pub fn mean_count(&self) -> f64 {
        self.total() as f64 / self.len().max(1) as f64
    }

    /// Runs `f(i, slots)` for every particle in parallel, `slots` being particle i's part of a
    /// per-entry buffer `buf` (one value per flat entry, reset to `fill`), indexed by
    /// [`Pair::entry`].
    pub fn try_for_each_entries<V, E, F>(&self, buf: &mut Vec<V>, fill: V, f: F) -> Result<(), E>
    where
        V: Copy + Send + Sync,
        E: Send,
        F: Fn(usize, EntrySlots<'_, V>) -> Result<(), E> + Sync + Send,
    {
        const CHUNK: usize = 256;
        // Each part is reset in its own task, just before its particles' slots are written
        // (in cache, and in parallel).
        buf.resize(self.entries.len(), fill);
        let n = self.len();
        let offsets = &self.offsets;
        let mut parts: Vec<(usize, &mut [V])> = Vec::with_capacity(n.div_ceil(CHUNK));
        let mut rest: &mut [V] = buf;
        let mut start = 0;
        while start < n {
            let end = (start + CHUNK).min(n);
            let (a, b) = rest.split_at_mut(offsets[end] - offsets[start]);
            parts.push((start, a));
            rest = b;
            start = end;
        }
        parts.into_par_iter().try_for_each(|(start, part)| {
            part.fill(fill);
            let end = (start + CHUNK).min(n);
            let base = offsets[start];
            for i in start..end {
                f(
                    i,
                    EntrySlots::new(
                        offsets[i],
                        &mut part[offsets[i] - base..offsets[i + 1] - base],
                    ),
                )?;
            }
            Ok(())
        })
    }

    /// A permutation of the real particles that sorts them by grid cell (for cache locality);
    /// valid for the last build.
    pub fn cell_order(&self) -> Vec<u32> {
        self.sorted
            .iter()
            .filter(|(e, _, _)| unpack(*e).1 == 0)
            .map(|(e, _, _)| unpack(*e).0 as u32)
            .collect()
    }

    /// The entries of particle i as (real index, image code) in list order, the codes of
    /// [`crate::Domain::images`] (for tests against [`brute_force`]).
    #[cfg(feature = "testing")]
    pub fn listed(&self, i: usize) -> Vec<(usize, usize)> {
        self.entries[self.offsets[i]..self.offsets[i + 1]]
            .iter()
            .map(|&e| unpack(e))
            .collect()
    }
}

/// Brute-force reference: for every real particle, the sorted list of (real index, image code)
/// of its neighbours over all images of the domain, by the same criterion as
/// [`Neighbours::build`]. O(N² 3^D): for tests only.
#[cfg(feature = "testing")]
pub fn brute_force<T: Real, const D: usize>(
    domain: &Domain<T, D>,
    x: &[SVector<T, D>],
    h: &[T],
    kappa: T,
    reach: Reach,
) -> Vec<Vec<(usize, usize)>> {
    let images = domain.images();
    let valid: Vec<usize> = (0..images.len())
        .filter(|&code| domain.image_is_valid(code))
        .collect();
    (0..x.len())
        .map(|i| {
            let mut list = Vec::new();
            for j in 0..x.len() {
                for &img in &valid {
                    if i == j && img == 0 {
                        continue;
                    }
                    let r2 = (x[i] - images[img].point(&x[j])).norm_squared();
                    let hh = match reach {
                        Reach::Gather => h[i],
                        Reach::Symmetric => h[i].max(h[j]),
                    };
                    if r2 < kappa * kappa * hh * hh {
                        list.push((j, img));
                    }
                }
            }
            list.sort();
            list
        })
        .collect()
}
