//! Conserved totals and the zeroth-order consistency error.

use nalgebra::SVector;
use rayon::prelude::*;

use crate::kernel::Kernel;
use crate::neighbours::Neighbours;
use crate::particles::Particles;
use crate::real::Real;

/// Totals of a particle set, summed in f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Totals<const D: usize> {
    pub mass: f64,
    pub momentum: SVector<f64, D>,
    pub kinetic: f64,
    pub thermal: f64,
}

impl<const D: usize> Totals<D> {
    /// Kinetic plus thermal energy.
    pub fn energy(&self) -> f64 {
        self.kinetic + self.thermal
    }
}

/// Total mass, momentum Σ m v, kinetic Σ ½ m v² and thermal Σ m u energy.
pub fn totals<T: Real, const D: usize>(p: &Particles<T, D>) -> Totals<D> {
    let mut t = Totals {
        mass: 0.0,
        momentum: SVector::zeros(),
        kinetic: 0.0,
        thermal: 0.0,
    };
    for i in 0..p.len() {
        let m = p.m[i].to_f64();
        let v = p.v[i].map(|c| c.to_f64());
        t.mass += m;
        t.momentum += v * m;
        t.kinetic += 0.5 * m * v.norm_squared();
        t.thermal += m * p.u[i].to_f64();
    }
    t
}

/// Zeroth-order consistency error E0_i = Σ_j (m_j/ρ_j) W(r_ij, h_i) − 1 (self term included)
/// over gather lists `nb` (reach ≥ the kernel support). Zero on an even distribution; its
/// failure at a density jump is the root of standard SPH's spurious force (Eq. 9 of the paper).
pub fn consistency_error<T: Real, const D: usize, K: Kernel<T>>(
    kernel: &K,
    p: &Particles<T, D>,
    nb: &Neighbours<T, D>,
) -> Vec<T> {
    (0..p.len())
        .into_par_iter()
        .map(|i| {
            let mut s = p.m[i] / p.rho[i] * kernel.w::<D>(T::zero(), p.h[i]);
            for pair in nb.pairs(i, &p.x) {
                let j = pair.j;
                s += p.m[j] / p.rho[j] * kernel.w::<D>(pair.r, p.h[i]);
            }
            s - T::one()
        })
        .collect()
}
