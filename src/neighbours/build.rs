//! Building the CSR lists: real points and their images, the cell grid over them, and the
//! per-particle queries in parallel chunks.

use nalgebra::SVector;
use rayon::prelude::*;

use super::grid::{GridView, cell_index, tests_gaps};
use super::{Neighbours, Reach, pack};
use crate::domain::Domain;
use crate::error::Result;
use crate::real::Real;

impl<T: Real, const D: usize> Neighbours<T, D> {
    /// Builds the lists for positions `x` and smoothing lengths `h`, for a loop whose kernel
    /// reaches `kappa · h` (κ, the kernel support in units of h, times the force kernel's
    /// scale for a force loop). Positions must lie inside the box along periodic and mirror
    /// axes (the integrator keeps them there). Fails with [`crate::Error::DomainTooSmall`]
    /// when an axis is too short for the reach κ h_max (see [`Domain::check_support`]).
    pub fn build(
        &mut self,
        domain: &Domain<T, D>,
        x: &[SVector<T, D>],
        h: &[T],
        kappa: T,
        reach: Reach,
    ) -> Result<()> {
        self.build_with_margin(domain, x, h, kappa, T::one(), reach)
    }

    /// [`Neighbours::build`] with the lists searched to `support · margin · h` (a density
    /// loop whose h may grow by `margin` within one build) and the domain checked against the
    /// kernel support `support · h_max` alone: entries beyond the support carry zero weight.
    pub fn build_with_margin(
        &mut self,
        domain: &Domain<T, D>,
        x: &[SVector<T, D>],
        h: &[T],
        support: T,
        margin: T,
        reach: Reach,
    ) -> Result<()> {
        let (h_min, h_max) = h
            .iter()
            .fold((T::c(f64::INFINITY), T::zero()), |(lo, hi), &b| {
                (lo.min(b), hi.max(b))
            });
        domain.check_support(support * h_max)?;
        // A list kept by `build_kept` does not survive a new build of its arrays.
        self.kept.clear();
        let kappa = support * margin;
        let radius = kappa * h_max;
        let n = x.len();
        self.generation += 1;
        self.images = domain.images();

        // 1. Real points and their images.
        self.points.clear();
        self.points
            .par_extend((0..n).into_par_iter().map(|i| (pack(i, 0), x[i], h[i])));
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
        // Cells of half the reach, searched in blocks of 5^D (see the grid module).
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
            cell *= T::c(1.5);
        }
        self.origin = lo;
        self.inv_cell = T::one() / cell;
        let ncells: usize = self.dims.iter().product();
        self.cell_of.clear();
        let (origin, inv, dims) = (self.origin, self.inv_cell, self.dims);
        self.cell_of.par_extend(
            self.points
                .par_iter()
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
        // The largest h per cell, read only by queries that test the gaps to cells.
        self.cell_h_max.clear();
        if tests_gaps(kappa, h_min, self.inv_cell) {
            self.cell_h_max.resize(ncells, T::zero());
            for (&c, &(_, _, hk)) in self.cell_of.iter().zip(&self.points) {
                let m = &mut self.cell_h_max[c as usize];
                *m = m.max(hk);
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
            cell_h_max: &self.cell_h_max,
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
        concat_parallel(&mut self.entries, &self.chunks[..nchunks], acc);
        if symmetric {
            concat_parallel(&mut self.entry_slot, &self.chunk_slots[..nchunks], acc);
        } else {
            self.entry_slot.clear();
        }
        Ok(())
    }
}

/// `parts` concatenated into `flat`, whose length becomes `total` (the sum of the parts'
/// lengths): each part is copied to its range by its own task, and only a growth of `flat` is
/// filled beforehand.
fn concat_parallel(flat: &mut Vec<u32>, parts: &[Vec<u32>], total: usize) {
    flat.resize(total, 0);
    let mut ranges = Vec::with_capacity(parts.len());
    let mut rest = flat.as_mut_slice();
    for part in parts {
        let (range, tail) = std::mem::take(&mut rest).split_at_mut(part.len());
        ranges.push(range);
        rest = tail;
    }
    ranges
        .into_par_iter()
        .zip(parts.par_iter())
        .for_each(|(range, part)| range.copy_from_slice(part));
}
