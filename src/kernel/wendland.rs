//! Wendland C² and C⁴ kernels (Wendland 1995; Dehnen & Aly 2012), support 2h.
//!
//! Dehnen & Aly (2012, Table 1) give the shapes with support radius H, in x = r/H. gsph uses
//! the common convention H = 2h, so x = q/2 and σ_D(here) = σ_D(D&A) / 2^D. The minimal-degree
//! Wendland function positive definite in 1-D differs from the one for 2-D and 3-D; the 1-D
//! polynomial is used when `dim == 1`:
//!
//! ```text
//! C²  1-D:   f = (1−x)³ (1+3x)               σ_1 = 5/8          f' = −3q (1−x)²
//!     2/3-D: f = (1−x)⁴ (1+4x)               σ_2 = 7/(4π)       f' = −5q (1−x)³
//!                                            σ_3 = 21/(16π)
//! C⁴  1-D:   f = (1−x)⁵ (1+5x+8x²)           σ_1 = 3/4          f' = −(7/2) q (1−x)⁴ (1+4x)
//!     2/3-D: f = (1−x)⁶ (1+6x+(35/3)x²)      σ_2 = 9/(4π)       f' = −(14/3) q (1−x)⁵ (1+5x)
//!                                            σ_3 = 495/(256π)
//! x = q/2 < 1;  f = f' = 0 for q >= 2.   (f' = df/dq.)
//! ```
//!
//! With `D` a const parameter (the provided `Kernel::w::<D>` etc.) the `dim == 1` test is
//! resolved at compile time.

use super::Kernel;
use crate::Real;
use std::f64::consts::FRAC_1_PI;

/// `value` for q < 2 and 0 for q ≥ 2 (a NaN q keeps its NaN): a select, not an early return,
/// so that a loop over lanes of these functions is straight-line code.
#[inline(always)]
fn outside_zero<T: Real>(q: T, value: T) -> T {
    if q >= T::c(2.0) { T::zero() } else { value }
}

/// Wendland C² kernel, support 2h; 1-D: (1−q/2)³(1+3q/2), 2/3-D: (1−q/2)⁴(1+2q).
/// See the module documentation for σ_D and derivatives.
#[derive(Clone, Copy, Debug, Default)]
pub struct WendlandC2;

/// Wendland C⁴ kernel, support 2h; 1-D: (1−q/2)⁵(1+5q/2+2q²), 2/3-D: (1−q/2)⁶(1+3q+(35/12)q²).
/// See the module documentation for σ_D and derivatives.
#[derive(Clone, Copy, Debug, Default)]
pub struct WendlandC4;

impl<T: Real> Kernel<T> for WendlandC2 {
    #[inline]
    fn name(&self) -> &'static str {
        "wendland_c2"
    }
    #[inline]
    fn support(&self) -> T {
        T::c(2.0)
    }
    #[inline]
    fn sigma(&self, dim: usize) -> T {
        match dim {
            1 => T::c(5.0 / 8.0),
            2 => T::c(7.0 / 4.0 * FRAC_1_PI),
            3 => T::c(21.0 / 16.0 * FRAC_1_PI),
            _ => panic!("WendlandC2::sigma: dimension {dim} not in 1..=3"),
        }
    }
    #[inline]
    fn f(&self, q: T, dim: usize) -> T {
        let u = T::one() - T::c(0.5) * q; // 1 − x
        let u2 = u * u;
        outside_zero(
            q,
            if dim == 1 {
                u2 * u * (T::one() + T::c(1.5) * q)
            } else {
                u2 * u2 * (T::one() + T::c(2.0) * q)
            },
        )
    }
    #[inline]
    fn df(&self, q: T, dim: usize) -> T {
        let u = T::one() - T::c(0.5) * q;
        outside_zero(
            q,
            if dim == 1 {
                T::c(-3.0) * q * u * u
            } else {
                T::c(-5.0) * q * u * u * u
            },
        )
    }
    #[inline]
    fn f_df(&self, q: T, dim: usize) -> (T, T) {
        let u = T::one() - T::c(0.5) * q;
        let u2 = u * u;
        let (f, df) = if dim == 1 {
            (u2 * u * (T::one() + T::c(1.5) * q), T::c(-3.0) * q * u2)
        } else {
            let u3 = u2 * u;
            (u3 * u * (T::one() + T::c(2.0) * q), T::c(-5.0) * q * u3)
        };
        (outside_zero(q, f), outside_zero(q, df))
    }
}

impl<T: Real> Kernel<T> for WendlandC4 {
    #[inline]
    fn name(&self) -> &'static str {
        "wendland_c4"
    }
    #[inline]
    fn support(&self) -> T {
        T::c(2.0)
    }
    #[inline]
    fn sigma(&self, dim: usize) -> T {
        match dim {
            1 => T::c(3.0 / 4.0),
            2 => T::c(9.0 / 4.0 * FRAC_1_PI),
            3 => T::c(495.0 / 256.0 * FRAC_1_PI),
            _ => panic!("WendlandC4::sigma: dimension {dim} not in 1..=3"),
        }
    }
    #[inline]
    fn f(&self, q: T, dim: usize) -> T {
        self.f_df(q, dim).0
    }
    #[inline]
    fn df(&self, q: T, dim: usize) -> T {
        let u = T::one() - T::c(0.5) * q;
        let u2 = u * u;
        let u4 = u2 * u2;
        outside_zero(
            q,
            if dim == 1 {
                T::c(-3.5) * q * u4 * (T::one() + T::c(2.0) * q)
            } else {
                T::c(-14.0 / 3.0) * q * u4 * u * (T::one() + T::c(2.5) * q)
            },
        )
    }
    #[inline]
    fn f_df(&self, q: T, dim: usize) -> (T, T) {
        let u = T::one() - T::c(0.5) * q;
        let u2 = u * u;
        let u4 = u2 * u2;
        let (f, df) = if dim == 1 {
            let f = u4 * u * (T::one() + q * (T::c(2.5) + T::c(2.0) * q));
            (f, T::c(-3.5) * q * u4 * (T::one() + T::c(2.0) * q))
        } else {
            let u5 = u4 * u;
            let f = u5 * u * (T::one() + q * (T::c(3.0) + T::c(35.0 / 12.0) * q));
            (f, T::c(-14.0 / 3.0) * q * u5 * (T::one() + T::c(2.5) * q))
        };
        (outside_zero(q, f), outside_zero(q, df))
    }
}
