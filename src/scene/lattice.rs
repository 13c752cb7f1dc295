//! Regular lattices.

use nalgebra::SVector;

use crate::real::Real;

/// Cell-centred lattice of `n[a]` points per axis filling `[lo, hi]`: point k on axis a sits at
/// `lo_a + (k_a + ½) Δ_a`, Δ_a = (hi_a − lo_a)/n_a. Ordered with axis 0 fastest.
pub fn lattice<T: Real, const D: usize>(
    lo: SVector<T, D>,
    hi: SVector<T, D>,
    n: [usize; D],
) -> Vec<SVector<T, D>> {
    let total: usize = n.iter().product();
    let mut out = Vec::with_capacity(total);
    for k in 0..total {
        let mut c = k;
        let mut p = SVector::<T, D>::zeros();
        for a in 0..D {
            let ka = c % n[a];
            c /= n[a];
            let dx = (hi[a] - lo[a]) / T::c(n[a] as f64);
            p[a] = lo[a] + (T::c(ka as f64) + T::c(0.5)) * dx;
        }
        out.push(p);
    }
    out
}
