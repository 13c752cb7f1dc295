//! Cell-grid neighbour search with boundary images, and a brute-force reference.
//!
//! Boundaries are handled with **ghost images** (see [`crate::domain`]): every particle within
//! the search radius of a periodic or mirror face gets one image per face combination (up to
//! 3^D − 1), and the grid holds real particles and images alike. A neighbour entry is a packed
//! `u32`: the real particle's index in the low 27 bits and the image index (0 = the particle
//! itself) in the high 5 bits; pair loops apply the image map on the fly, so no field is ever
//! copied to ghosts. With periodic axes longer than twice the search radius (checked) every pair
//! interacts through at most one image.
//!
//! Two reaches are offered, for a loop with kernel support `κ` (in units of h):
//! - [`Reach::Gather`]: j is a neighbour of i when `r_ij < κ h_i` (density sums);
//! - [`Reach::Symmetric`]: when `r_ij < κ max(h_i, h_j)` (force loops: the relation is symmetric,
//!   so both members of a pair see each other).
//!
//! The lists are flat (CSR: `offsets`, `entries`), reused between builds, built in parallel and
//! in an order that does not depend on the number of threads: each particle's entries are
//! ascending in grid slot (cell by cell). For symmetric lists, [`Neighbours::reverse`] gives for each
//! real-neighbour entry i → j the position of j → i, so that a pair loop can compute each pair
//! once.

use nalgebra::SVector;
use rayon::prelude::*;

use crate::domain::{Boundary, Domain, Image};
use crate::error::Result;
use crate::real::Real;

/// Which pairs a neighbour list holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reach {
    /// `r < κ h_i`.
    Gather,
    /// `r < κ max(h_i, h_j)`.
    Symmetric,
}

/// Cells searched per axis around a particle's cell (cells are at least half the reach wide).
const BLOCK: usize = 5;

const INDEX_BITS: u32 = 27;
const INDEX_MASK: u32 = (1 << INDEX_BITS) - 1;

/// Splits a packed neighbour entry into (real particle index, image index).
#[inline(always)]
pub fn unpack(entry: u32) -> (usize, usize) {
    (
        (entry & INDEX_MASK) as usize,
        (entry >> INDEX_BITS) as usize,
    )
}

#[inline(always)]
fn pack(index: usize, image: usize) -> u32 {
    (index as u32) | ((image as u32) << INDEX_BITS)
}

/// The image maps of a domain, indexed by `Σ_a choice_a 3^a` with choice 0 (none), 1 (the lo
/// face's image) or 2 (the hi face's image) per axis.
fn image_table<T: Real, const D: usize>(domain: &Domain<T, D>) -> Vec<Image<T, D>> {
    let count = 3usize.pow(D as u32);
    let (lo, hi, bc) = (domain.lo(), domain.hi(), domain.boundary());
    (0..count)
        .map(|code| {
            let mut img = Image::identity();
            let mut c = code;
            for axis in 0..D {
                let choice = c % 3;
                c /= 3;
                let len = hi[axis] - lo[axis];
                match (bc[axis], choice) {
                    (_, 0) => {}
                    (Boundary::Periodic, 1) => img.offset[axis] = len,
                    (Boundary::Periodic, _) => img.offset[axis] = -len,
                    (Boundary::Mirror, 1) => {
                        img.sign[axis] = -T::one();
                        img.offset[axis] = lo[axis] + lo[axis];
                    }
                    (Boundary::Mirror, _) => {
                        img.sign[axis] = -T::one();
                        img.offset[axis] = hi[axis] + hi[axis];
                    }
                    // Open axes never use a non-zero choice.
                    (Boundary::Open, _) => {}
                }
            }
            img
        })
        .collect()
}

/// Flat neighbour lists plus the grid and image buffers they are built from (all reused).
#[derive(Clone, Debug)]
pub struct Neighbours<T: Real, const D: usize> {
    images: Vec<Image<T, D>>,
    offsets: Vec<usize>,
    entries: Vec<u32>,
    // grid buffers
    points: Vec<(u32, SVector<T, D>, T)>,
    cell_of: Vec<u32>,
    cell_start: Vec<u32>,
    sorted: Vec<(u32, SVector<T, D>, T)>,
    chunks: Vec<Vec<u32>>,
    chunk_slots: Vec<Vec<u32>>,
    chunk_counts: Vec<Vec<u32>>,
    /// Symmetric builds: the grid slot (position in `sorted`) of every entry's point.
    entry_slot: Vec<u32>,
    dims: [usize; D],
    origin: SVector<T, D>,
    inv_cell: T,
    reverse: Vec<u32>,
    cursor: Vec<usize>,
    generation: u64,
    reverse_generation: u64,
}

/// Marks an entry without a reverse (a ghost image, or a pair not listed from the other side).
pub const NO_REVERSE: u32 = u32::MAX;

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
            sorted: Vec::new(),
            chunks: Vec::new(),
            chunk_slots: Vec::new(),
            chunk_counts: Vec::new(),
            entry_slot: Vec::new(),
            dims: [0; D],
            origin: SVector::zeros(),
            inv_cell: T::one(),
            reverse: Vec::new(),
            cursor: Vec::new(),
            generation: 1,
            reverse_generation: 0,
        }
    }
}

impl<T: Real, const D: usize> Neighbours<T, D> {
    /// The image maps; `images()[image]` maps a real particle to the neighbour position.
    #[inline(always)]
    pub fn images(&self) -> &[Image<T, D>] {
        &self.images
    }

    /// The packed neighbour entries of particle i (see [`unpack`]).
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.entries[self.offsets[i]..self.offsets[i + 1]]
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

    /// Position of neighbour `entry` as seen from the real particles.
    #[inline(always)]
    pub fn position(&self, x: &[SVector<T, D>], entry: u32) -> SVector<T, D> {
        let (j, img) = unpack(entry);
        self.images[img].point(&x[j])
    }

    /// Builds the lists for positions `x` and smoothing lengths `h`, for a loop whose kernel
    /// reaches `kappa · h`. Positions must lie inside the box along periodic and mirror axes
    /// (the integrator keeps them there). Fails with [`crate::Error::DomainTooSmall`] when a
    /// periodic axis is not longer than twice the largest reach.
    pub fn build(
        &mut self,
        domain: &Domain<T, D>,
        x: &[SVector<T, D>],
        h: &[T],
        kappa: T,
        reach: Reach,
    ) -> Result<()> {
        let n = x.len();
        self.generation += 1;
        let h_max = h.iter().copied().fold(T::zero(), |a, b| a.max(b));
        let radius = kappa * h_max;
        domain.check_support(radius)?;
        self.images = image_table(domain);

        // 1. Real points and their images.
        self.points.clear();
        self.points.extend((0..n).map(|i| (pack(i, 0), x[i], h[i])));
        for i in 0..n {
            let mut opts = [[(0usize, T::one(), T::zero()); 3]; D];
            let mut nopt = [1usize; D];
            let mut any = false;
            for axis in 0..D {
                let cand = domain.axis_images(&x[i], radius, axis);
                for (k, &(s, _)) in cand.iter().enumerate() {
                    if s != T::zero() {
                        opts[axis][nopt[axis]] = (k + 1, s, T::zero());
                        nopt[axis] += 1;
                        any = true;
                    }
                }
            }
            if !any {
                continue;
            }
            // Enumerate the product of per-axis options, skipping the identity.
            let total: usize = nopt.iter().product();
            for combo in 1..total {
                let mut c = combo;
                let mut code = 0usize;
                let mut pow = 1usize;
                for axis in 0..D {
                    let pick = c % nopt[axis];
                    c /= nopt[axis];
                    code += opts[axis][pick].0 * pow;
                    pow *= 3;
                }
                let p = self.images[code].point(&x[i]);
                self.points.push((pack(i, code), p, h[i]));
            }
        }

        // 2. Grid over the bounding box of all points, cells no smaller than the reach.
        let mut lo = self.points[0].1;
        let mut hi = lo;
        for (_, p, _) in &self.points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        // Cells of half the reach, searched in blocks of 5^D: the searched volume is 5^D/2^D
        // reach^D instead of 3^D (2-D: 6.25 against 9 R², for a circle of 3.14 R²).
        let mut cell = (radius * T::c(0.5)).max(T::eps());
        // Cap the number of cells at ~4 per point (sparse open domains).
        let max_cells = 4 * self.points.len() + 64;
        loop {
            let mut cells = 1usize;
            for axis in 0..D {
                let ext = ((hi[axis] - lo[axis]) / cell).floor().to_f64() as usize + 1;
                self.dims[axis] = ext;
                cells = cells.saturating_mul(ext);
            }
            if cells <= max_cells {
                break;
            }
            cell = cell * T::c(1.5);
        }
        self.origin = lo;
        self.inv_cell = T::one() / cell;
        let ncells: usize = self.dims.iter().product();
        self.cell_of.clear();
        let (origin, inv, dims) = (self.origin, self.inv_cell, self.dims);
        self.cell_of.extend(
            self.points
                .iter()
                .map(|(_, p, _)| cell_index(p, &origin, inv, &dims) as u32),
        );
        self.cell_start.clear();
        self.cell_start.resize(ncells + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.clear();
        self.sorted
            .resize(self.points.len(), (0, SVector::zeros(), T::zero()));
        {
            let mut fill: Vec<u32> = self.cell_start[..ncells].to_vec();
            for (k, &c) in self.cell_of.iter().enumerate() {
                let slot = &mut fill[c as usize];
                self.sorted[*slot as usize] = self.points[k];
                *slot += 1;
            }
        }

        // 3. Lists, in parallel chunks of consecutive particles.
        const CHUNK: usize = 256;
        let nchunks = n.div_ceil(CHUNK);
        self.chunks.resize_with(nchunks, Vec::new);
        self.chunk_slots.resize_with(nchunks, Vec::new);
        self.chunk_counts.resize_with(nchunks, Vec::new);
        let symmetric = reach == Reach::Symmetric;
        let grid = GridView {
            sorted: &self.sorted,
            cell_start: &self.cell_start,
            dims: self.dims,
            origin: self.origin,
            inv_cell: self.inv_cell,
        };
        self.chunks
            .par_iter_mut()
            .zip(self.chunk_slots.par_iter_mut())
            .zip(self.chunk_counts.par_iter_mut())
            .enumerate()
            .for_each(|(c, ((buf, slots), counts))| {
                buf.clear();
                slots.clear();
                counts.clear();
                let start = c * CHUNK;
                let end = (start + CHUNK).min(n);
                for i in start..end {
                    let before = buf.len();
                    if symmetric {
                        grid.query::<true>(i, &x[i], h[i], kappa, reach, buf, slots);
                    } else {
                        grid.query::<false>(i, &x[i], h[i], kappa, reach, buf, slots);
                    }
                    counts.push((buf.len() - before) as u32);
                }
            });
        self.offsets.clear();
        self.offsets.reserve(n + 1);
        self.offsets.push(0);
        let mut acc = 0usize;
        for counts in &self.chunk_counts[..nchunks] {
            for &k in counts {
                acc += k as usize;
                self.offsets.push(acc);
            }
        }
        self.entries.clear();
        for buf in &self.chunks[..nchunks] {
            self.entries.extend_from_slice(buf);
        }
        self.entry_slot.clear();
        if symmetric {
            for slots in &self.chunk_slots[..nchunks] {
                self.entry_slot.extend_from_slice(slots);
            }
        }
        Ok(())
    }

    /// Offset of particle i's first entry in the flat entry array (entry k of `of(i)` is flat
    /// entry `offset(i) + k`).
    #[inline(always)]
    pub fn offset(&self, i: usize) -> usize {
        self.offsets[i]
    }

    /// Computes, for every flat entry i → (j, image 0), the flat index of the entry j → (i, 0)
    /// ([`NO_REVERSE`] for image entries or when j does not list i). Call after a symmetric
    /// build (otherwise every entry gets [`NO_REVERSE`]).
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

    /// The reverse entries, or an empty slice when [`Neighbours::compute_reverse`] was not
    /// called since the last build.
    #[inline(always)]
    pub fn reverse(&self) -> &[u32] {
        if self.reverse_generation == self.generation {
            &self.reverse
        } else {
            &[]
        }
    }

    /// Runs `f(i, slots)` for every particle in parallel, `slots` being particle i's part of a
    /// per-entry buffer `buf` (one value per flat entry).
    pub fn try_for_each_entries<V, E, F>(&self, buf: &mut Vec<V>, fill: V, f: F) -> Result<(), E>
    where
        V: Copy + Send + Sync,
        E: Send,
        F: Fn(usize, &mut [V]) -> Result<(), E> + Sync + Send,
    {
        const CHUNK: usize = 256;
        buf.clear();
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
            let end = (start + CHUNK).min(n);
            let base = offsets[start];
            for i in start..end {
                f(i, &mut part[offsets[i] - base..offsets[i + 1] - base])?;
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
}

struct GridView<'a, T: Real, const D: usize> {
    sorted: &'a [(u32, SVector<T, D>, T)],
    cell_start: &'a [u32],
    dims: [usize; D],
    origin: SVector<T, D>,
    inv_cell: T,
}

#[inline(always)]
fn cell_coord<T: Real, const D: usize>(
    p: &SVector<T, D>,
    origin: &SVector<T, D>,
    inv: T,
    dims: &[usize; D],
) -> [usize; D] {
    let mut c = [0usize; D];
    for axis in 0..D {
        let k = ((p[axis] - origin[axis]) * inv).floor().to_f64();
        c[axis] = (k.max(0.0) as usize).min(dims[axis] - 1);
    }
    c
}

#[inline(always)]
fn cell_index<T: Real, const D: usize>(
    p: &SVector<T, D>,
    origin: &SVector<T, D>,
    inv: T,
    dims: &[usize; D],
) -> usize {
    let c = cell_coord(p, origin, inv, dims);
    let mut idx = 0;
    for axis in (0..D).rev() {
        idx = idx * dims[axis] + c[axis];
    }
    idx
}

impl<T: Real, const D: usize> GridView<'_, T, D> {
    #[inline]
    fn query<const SLOTS: bool>(
        &self,
        i: usize,
        xi: &SVector<T, D>,
        hi: T,
        kappa: T,
        reach: Reach,
        out: &mut Vec<u32>,
        slots: &mut Vec<u32>,
    ) {
        let c = cell_coord(xi, &self.origin, self.inv_cell, &self.dims);
        let self_entry = pack(i, 0);
        let gather_r2 = (kappa * hi) * (kappa * hi);
        let k2 = kappa * kappa;
        // Iterate over the 3^D block of cells around c.
        let blocks = BLOCK.pow(D as u32);
        for b in 0..blocks {
            let mut bb = b;
            let mut idx = 0usize;
            let mut ok = true;
            let mut cc = [0usize; D];
            for axis in 0..D {
                let off = (bb % BLOCK) as isize - (BLOCK / 2) as isize;
                bb /= BLOCK;
                let k = c[axis] as isize + off;
                if k < 0 || k >= self.dims[axis] as isize {
                    ok = false;
                    break;
                }
                cc[axis] = k as usize;
            }
            if !ok {
                continue;
            }
            for axis in (0..D).rev() {
                idx = idx * self.dims[axis] + cc[axis];
            }
            let (s, e) = (
                self.cell_start[idx] as usize,
                self.cell_start[idx + 1] as usize,
            );
            for (k, &(entry, ref p, hj)) in self.sorted[s..e].iter().enumerate() {
                if entry == self_entry {
                    continue;
                }
                let r2 = (xi - p).norm_squared();
                let lim = match reach {
                    Reach::Gather => gather_r2,
                    Reach::Symmetric => {
                        let hm = hi.max(hj);
                        k2 * hm * hm
                    }
                };
                if r2 < lim {
                    out.push(entry);
                    if SLOTS {
                        slots.push((s + k) as u32);
                    }
                }
            }
        }
    }
}

/// Brute-force reference: for every real particle, the sorted list of (real index, image index)
/// of its neighbours over all images of the domain, by the same criterion as
/// [`Neighbours::build`]. O(N² 3^D): for tests only.
pub fn brute_force<T: Real, const D: usize>(
    domain: &Domain<T, D>,
    x: &[SVector<T, D>],
    h: &[T],
    kappa: T,
    reach: Reach,
) -> Vec<Vec<(usize, usize)>> {
    let images = image_table(domain);
    let bc = domain.boundary();
    let valid: Vec<usize> = (0..images.len())
        .filter(|&code| {
            let mut c = code;
            (0..D).all(|axis| {
                let ch = c % 3;
                c /= 3;
                ch == 0 || bc[axis] != Boundary::Open
            })
        })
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
