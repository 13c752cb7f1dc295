//! Truncated Gaussian kernel (Inutsuka 2002).

use super::Kernel;
use crate::Real;
use std::f64::consts::{FRAC_1_PI, FRAC_2_SQRT_PI};

/// Gaussian kernel, the kernel of Inutsuka (2002) Godunov SPH:
///
/// ```text
/// W(r, h) = exp(−q²) / (π^{D/2} h^D),   q = r/h,   for q < 3;   W = 0 for q >= 3,
/// f(q) = exp(−q²),   f'(q) = −2q exp(−q²),   σ_D = π^{−D/2},   ∇_i W = −(2/h²) W x_ij.
/// ```
///
/// **Truncated at q = 3 and not renormalised.** σ_D is that of the untruncated Gaussian, so
/// the product identity on which Godunov SPH is built,
/// `W(x−x_i, h) W(x−x_j, h) = W(x_ij, √2 h) W(x − (x_i+x_j)/2, h/√2)`,
/// holds exactly wherever all four arguments lie inside the support; renormalising would
/// break it. The price is a mass deficit `1 − ∫W dV` equal to the tail beyond q = 3:
///
/// | D | 1 − ∫W dV                         | value        |
/// |---|-----------------------------------|--------------|
/// | 1 | erfc(3)                           | 2.2090e-5    |
/// | 2 | e^{−9}                            | 1.2341e-4    |
/// | 3 | erfc(3) + (6/√π) e^{−9}           | 4.3985e-4    |
///
/// (verified by quadrature in the tests). W also jumps from σ_D e^{−9}/h^D ≈ 1.2e-4 of its
/// peak to 0 at q = 3; the derivative there is not that of the truncated function.
/// The shape does not depend on the dimension (`dim` is ignored by `f`/`df`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Gaussian;

impl<T: Real> Kernel<T> for Gaussian {
    #[inline]
    fn name(&self) -> &'static str {
        "gaussian"
    }
    #[inline]
    fn support(&self) -> T {
        T::c(3.0)
    }
    #[inline]
    fn sigma(&self, dim: usize) -> T {
        // π^{−D/2}; FRAC_2_SQRT_PI/2 = 1/√π.
        match dim {
            1 => T::c(0.5 * FRAC_2_SQRT_PI),
            2 => T::c(FRAC_1_PI),
            3 => T::c(0.5 * FRAC_2_SQRT_PI * FRAC_1_PI),
            _ => panic!("Gaussian::sigma: dimension {dim} not in 1..=3"),
        }
    }
    #[inline]
    fn f(&self, q: T, _dim: usize) -> T {
        if q < T::c(3.0) {
            (-q * q).exp()
        } else {
            T::zero()
        }
    }
    #[inline]
    fn df(&self, q: T, _dim: usize) -> T {
        if q < T::c(3.0) {
            T::c(-2.0) * q * (-q * q).exp()
        } else {
            T::zero()
        }
    }
    #[inline]
    fn f_df(&self, q: T, _dim: usize) -> (T, T) {
        if q < T::c(3.0) {
            let e = (-q * q).exp();
            (e, T::c(-2.0) * q * e)
        } else {
            (T::zero(), T::zero())
        }
    }
}
