//! SPH gradient estimates used by second-order GSPH, the cubic interpolant and the Balsara switch.
//!
//! ∇ρ_i = Σ_j m_j ∇_i W(r_ij, h_i) (the gradient of the density sum), and for q = P and v the
//! difference form ∇q_i = Σ_j (m_j/ρ_j)(q_j − q_i) ∇_i W(r_ij, h_i), which vanishes for a
//! uniform field on any particle distribution. The velocity gradient is the matrix
//! G_ab = ∂v_a/∂x_b.

use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use crate::kernel::Kernel;
use crate::neighbours::{Neighbours, unpack};
use crate::particles::Particles;
use crate::real::Real;

/// Per-particle gradients.
#[derive(Clone, Debug, Default)]
pub struct Gradients<T: Real, const D: usize> {
    pub rho: Vec<SVector<T, D>>,
    pub p: Vec<SVector<T, D>>,
    pub v: Vec<SMatrix<T, D, D>>,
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
        let (x, v, m, rho, p, h) = (
            &particles.x,
            &particles.v,
            &particles.m,
            &particles.rho,
            &particles.p,
            &particles.h,
        );
        let images = nb.images();
        self.rho
            .par_iter_mut()
            .zip(self.p.par_iter_mut())
            .zip(self.v.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((gr, gp), gv))| {
                let mut sr = SVector::<T, D>::zeros();
                let mut sp = SVector::<T, D>::zeros();
                let mut sv = SMatrix::<T, D, D>::zeros();
                for &e in nb.of(i) {
                    let (j, img) = unpack(e);
                    let im = &images[img];
                    let xij = x[i] - im.point(&x[j]);
                    let r = xij.norm();
                    if r <= T::zero() {
                        continue;
                    }
                    let dw = kernel.dw_dr::<D>(r, h[i]);
                    if dw == T::zero() {
                        continue;
                    }
                    let g = xij * (dw / r);
                    if wanted.rho {
                        sr += g * m[j];
                    }
                    let vol = m[j] / rho[j];
                    if wanted.p {
                        sp += g * (vol * (p[j] - p[i]));
                    }
                    if wanted.v {
                        let dv = (im.vector(&v[j]) - v[i]) * vol;
                        sv += dv * g.transpose();
                    }
                }
                *gr = sr;
                *gp = sp;
                *gv = sv;
            });
    }
}
