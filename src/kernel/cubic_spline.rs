//! M4 cubic B-spline kernel (Monaghan & Lattanzio 1985).

use super::Kernel;
use crate::Real;
use std::f64::consts::FRAC_1_PI;

/// Cubic spline (M4) kernel, support 2h:
///
/// ```text
///          ⎧ 1 − (3/2) q² + (3/4) q³     0 <= q < 1        f'(q) = −3q + (9/4) q²
/// f(q) =   ⎨ (1/4) (2 − q)³              1 <= q < 2        f'(q) = −(3/4) (2 − q)²
///          ⎩ 0                           q >= 2
/// σ_D = 2/3, 10/(7π), 1/π   (D = 1, 2, 3)
/// ```
///
/// f is C²: f'' = −3 + (9/2) q and (3/2)(2 − q) agree (= 3/2) at q = 1 and f'' = 0 at q = 2;
/// f''' jumps at q = 1 and q = 2. The shape does not depend on the dimension (`dim` is ignored).
#[derive(Clone, Copy, Debug, Default)]
pub struct CubicSpline;

impl<T: Real> Kernel<T> for CubicSpline {
    #[inline]
    fn name(&self) -> &'static str {
        "cubic_spline"
    }
    #[inline]
    fn support(&self) -> T {
        T::c(2.0)
    }
    #[inline]
    fn sigma(&self, dim: usize) -> T {
        match dim {
            1 => T::c(2.0 / 3.0),
            2 => T::c(10.0 / 7.0 * FRAC_1_PI),
            3 => T::c(FRAC_1_PI),
            _ => panic!("CubicSpline::sigma: dimension {dim} not in 1..=3"),
        }
    }
    // Both pieces are evaluated and one is selected: in a neighbour loop q is data, and
    // branches on it are mispredicted (the outer piece vanishes beyond q = 2 through u = 0).
    #[inline]
    fn f(&self, q: T, _dim: usize) -> T {
        let inner = T::one() + q * q * (T::c(-1.5) + T::c(0.75) * q);
        let u = (T::c(2.0) - q).max(T::zero());
        let outer = T::c(0.25) * u * u * u;
        if q < T::one() { inner } else { outer }
    }
    #[inline]
    fn df(&self, q: T, _dim: usize) -> T {
        let inner = q * (T::c(-3.0) + T::c(2.25) * q);
        let u = (T::c(2.0) - q).max(T::zero());
        let outer = T::c(-0.75) * u * u;
        if q < T::one() { inner } else { outer }
    }
    #[inline]
    fn f_df(&self, q: T, _dim: usize) -> (T, T) {
        let q2 = q * q;
        let inner = (
            T::one() + q2 * (T::c(-1.5) + T::c(0.75) * q),
            q * (T::c(-3.0) + T::c(2.25) * q),
        );
        let u = (T::c(2.0) - q).max(T::zero());
        let u2 = u * u;
        let outer = (T::c(0.25) * u2 * u, T::c(-0.75) * u2);
        if q < T::one() { inner } else { outer }
    }
}
