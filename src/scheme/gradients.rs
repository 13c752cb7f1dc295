//! SPH gradient estimates used by second-order GSPH, the cubic interpolant and the Balsara switch.
//!
//! ∇ρ_i = Σ_j m_j ∇_i W(r_ij, h_i) (the gradient of the density sum), and for q = P and v the
//! difference form ∇q_i = Σ_j (m_j/ρ_j)(q_j − q_i) ∇_i W(r_ij, h_i), which vanishes for a
//! uniform field on any particle distribution. The velocity gradient is the matrix
//! G_ab = ∂v_a/∂x_b.

use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use crate::kernel::Kernel;
use crate::neighbours::{Neighbours, Pair, Positioned};
use crate::particles::Particles;
use crate::real::{Real, with_batch_lanes};

/// Per-particle gradients.
#[derive(Clone, Debug, Default)]
pub struct Gradients<T: Real, const D: usize> {
    pub rho: Vec<SVector<T, D>>,
    pub p: Vec<SVector<T, D>>,
    pub v: Vec<SMatrix<T, D, D>>,
    /// What the loop reads of a neighbour, packed (one cache line instead of five).
    packed: Vec<Neighbour<T, D>>,
}

#[derive(Clone, Copy, Debug)]
struct Neighbour<T: Real, const D: usize> {
    x: SVector<T, D>,
    v: SVector<T, D>,
    m: T,
    /// m/ρ.
    vol: T,
    p: T,
}

impl<T: Real, const D: usize> Positioned<T, D> for Neighbour<T, D> {
    #[inline(always)]
    fn position(&self) -> &SVector<T, D> {
        &self.x
    }
}

/// Which gradients to compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Wanted {
    pub rho: bool,
    pub p: bool,
    pub v: bool,
}

impl<T: Real, const D: usize> Gradients<T, D> {
    /// Computes the wanted gradients over the gather lists `nb` (reach ≥ the kernel support).
    pub fn compute<K: Kernel<T>>(
        &mut self,
        kernel: &K,
        particles: &Particles<T, D>,
        nb: &Neighbours<T, D>,
        wanted: Wanted,
    ) {
        let n = particles.len();
        self.rho.resize(n, SVector::zeros());
        self.p.resize(n, SVector::zeros());
        self.v.resize(n, SMatrix::zeros());
        let pt = particles;
        self.packed.clear();
        self.packed
            .par_extend((0..n).into_par_iter().map(|k| Neighbour {
                x: pt.x[k],
                v: pt.v[k],
                m: pt.m[k],
                vol: pt.m[k] / pt.rho[k],
                p: pt.p[k],
            }));
        let (pk, h) = (&self.packed, &pt.h);
        self.rho
            .par_iter_mut()
            .zip(self.p.par_iter_mut())
            .zip(self.v.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((gr, gp), gv))| {
                let inv_h = T::one() / h[i];
                (*gr, *gp, *gv) = with_batch_lanes!(T, |LANES| sums::<T, D, K, LANES>(
                    kernel, nb, pk, i, inv_h, wanted
                ));
            });
    }
}

/// The gradient sums of particle i (∇ρ, ∇P, ∇v as wanted), the kernel derivatives in batches of
/// `LANES` pairs.
#[inline(always)]
fn sums<T: Real, const D: usize, K: Kernel<T>, const LANES: usize>(
    kernel: &K,
    nb: &Neighbours<T, D>,
    pk: &[Neighbour<T, D>],
    i: usize,
    inv_h: T,
    wanted: Wanted,
) -> (SVector<T, D>, SVector<T, D>, SMatrix<T, D, D>) {
    let mut sr = SVector::<T, D>::zeros();
    let mut sp = SVector::<T, D>::zeros();
    let mut sv = SMatrix::<T, D, D>::zeros();
    let a = &pk[i];
    // The pairs in batches of LANES: the kernel derivatives lane by lane
    // ([`Kernel::dw_dr_inv_h_batch`]), the sums in list order.
    let mut r = [T::one(); LANES];
    let mut batch = [None; LANES];
    let mut n = 0;
    let mut add = |r: &[T; LANES], batch: &[Option<Pair<'_, T, D>>; LANES]| {
        let dw = kernel.dw_dr_inv_h_batch::<D, LANES>(r, inv_h);
        for (pair, &dw) in batch.iter().zip(&dw) {
            let Some(pair) = pair else { break };
            if dw == T::zero() {
                continue;
            }
            let b = &pk[pair.j];
            let g = pair.xij * (dw / pair.r);
            if wanted.rho {
                sr += g * b.m;
            }
            if wanted.p {
                sp += g * (b.vol * (b.p - a.p));
            }
            if wanted.v {
                let dv = (pair.image.vector(&b.v) - a.v) * b.vol;
                sv += dv * g.transpose();
            }
        }
    };
    for pair in nb.pairs(i, pk).apart() {
        (r[n], batch[n]) = (pair.r, Some(pair));
        n += 1;
        if n == LANES {
            add(&r, &batch);
            n = 0;
        }
    }
    batch[n..].fill(None);
    add(&r, &batch);
    (sr, sp, sv)
}
