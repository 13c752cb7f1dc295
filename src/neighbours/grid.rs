//! The cell grid: points sorted by cell, and the query of one particle's neighbours.
//!
//! Cells are at least half the search radius R = κ h_max wide, and a query visits the 5^D block
//! of cells around the particle's cell: the searched volume is (5/2)^D R^D instead of 3^D R^D
//! with cells of width R (2-D: 6.25 against 9 R², for a disc of 3.14 R²). Where the particle's
//! own reach κ h_i is below 1.75 cells, a cell of the block is skipped when its box lies beyond
//! that reach: κ h_i for a gather list, κ max(h_i, h_max of the cell) for a symmetric one. Where
//! h varies (h_max/h_i = 3.2 in the dense layer of the 1 : 10 KHI, 2 in a 3-D Sod tube) this
//! skips most of the block; the lists are the same, in the same order, as without the test.

use std::cmp::Ordering;

use nalgebra::SVector;

use super::{Reach, pack};
use crate::real::Real;

/// Cells searched per axis around a particle's cell (cells are at least half the reach wide).
pub(super) const BLOCK: usize = 5;

/// Cells by which the gap to a cell is shortened before it is compared with the reach: far
/// more than the rounding of (x − origin)/width at any grid size.
const SLACK: f64 = 1.0 / 16.0;

/// Reach (κ h_i in cells) below which a query tests the gap to each cell of its block. A cell
/// at block offset ±2 along an axis lies more than one cell away, so it can be skipped only
/// when the reach is below 2 cells; at the largest h (a reach of 2 cells, as where h is
/// uniform) only some corner cells can be, and where a cell holds one or two points (M4) the
/// test costs more than the points it saves.
const TEST_BELOW: f64 = 1.75;

/// Whether a query of reach `kappa · h` tests the gap to each cell (a reach below
/// [`TEST_BELOW`] cells of width `1/inv_cell`).
#[inline(always)]
pub(super) fn tests_gaps<T: Real>(kappa: T, h: T, inv_cell: T) -> bool {
    kappa * h * inv_cell < T::c(TEST_BELOW)
}

/// A grid point: packed entry (real index, image code), position, smoothing length.
pub(super) type Point<T, const D: usize> = (u32, SVector<T, D>, T);

/// A read-only view of the built grid.
pub(super) struct GridView<'a, T: Real, const D: usize> {
    pub sorted: &'a [Point<T, D>],
    pub cell_start: &'a [u32],
    /// The largest h of the points in each cell (0 for an empty cell).
    pub cell_h_max: &'a [T],
    pub dims: [usize; D],
    pub origin: SVector<T, D>,
    pub inv_cell: T,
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

/// Flat index of the cell holding `p` (axis 0 fastest).
#[inline(always)]
pub(super) fn cell_index<T: Real, const D: usize>(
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
    /// Appends to `out` the entries within reach of particle i (itself excluded), cell by cell
    /// in increasing cell index, and, when `SLOTS`, their grid slots to `slots`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn query<const SLOTS: bool>(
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
        let test = tests_gaps(kappa, hi, self.inv_cell);
        // Per axis and block offset o (the cell c + o − BLOCK/2 along the axis): whether the
        // cell exists, and (when testing) the squared gap from the particle to the cell's slab,
        // in cell units and shortened by SLACK cells (so that rounding near a cell face cannot
        // skip a cell in reach); 0 for the particle's own slab. The points of cell k have
        // k ≤ t < k + 1 as computed by cell_coord (or t ≥ k at the top cell).
        let mut cell_k = [[0usize; BLOCK]; D];
        let mut exists = [[false; BLOCK]; D];
        let mut gap2_axis = [[T::zero(); BLOCK]; D];
        for axis in 0..D {
            let t = (xi[axis] - self.origin[axis]) * self.inv_cell;
            for o in 0..BLOCK {
                let off = o as isize - (BLOCK / 2) as isize;
                let k = c[axis] as isize + off;
                exists[axis][o] = k >= 0 && k < self.dims[axis] as isize;
                cell_k[axis][o] = k.max(0) as usize;
                if !test {
                    continue;
                }
                let gap = match off.cmp(&0) {
                    Ordering::Less => t - T::c((k + 1) as f64),
                    Ordering::Greater => T::c(k as f64) - t,
                    Ordering::Equal => T::zero(),
                } - T::c(SLACK);
                gap2_axis[axis][o] = if gap > T::zero() {
                    gap * gap
                } else {
                    T::zero()
                };
            }
        }
        // A cell is skipped when its squared gap is at least the squared reach (cell units).
        let inv2 = self.inv_cell * self.inv_cell;
        let gather_lim = gather_r2 * inv2;
        // Iterate over the 5^D block of cells around c (axis 0 fastest).
        let blocks = BLOCK.pow(D as u32);
        for b in 0..blocks {
            let mut bb = b;
            let mut idx = 0usize;
            let mut ok = true;
            let mut gap2 = T::zero();
            let mut o = [0usize; D];
            for oa in o.iter_mut() {
                *oa = bb % BLOCK;
                bb /= BLOCK;
            }
            for axis in 0..D {
                ok &= exists[axis][o[axis]];
                gap2 += gap2_axis[axis][o[axis]];
            }
            if !ok {
                continue;
            }
            for axis in (0..D).rev() {
                idx = idx * self.dims[axis] + cell_k[axis][o[axis]];
            }
            if test {
                let lim = match reach {
                    Reach::Gather => gather_lim,
                    Reach::Symmetric => {
                        let hm = hi.max(self.cell_h_max[idx]);
                        k2 * hm * hm * inv2
                    }
                };
                if gap2 >= lim {
                    continue;
                }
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
