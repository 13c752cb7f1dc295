//! Smoothing kernels.
//!
//! A kernel is written in terms of a dimensionless shape function `f` of `q = r/h`:
//!
//! ```text
//! W(r, h) = σ_D f(q) / h^D,            q = r / h,          ∫ W dV = 1  (in D dimensions)
//! ∂W/∂r   = σ_D f'(q) / h^(D+1)
//! ∂W/∂h   = −σ_D [D f(q) + q f'(q)] / h^(D+1)              (at fixed r)
//! ∇_i W(x_i − x_j, h) = (∂W/∂r) x_ij / r,                  x_ij = x_i − x_j,  r = |x_ij|
//! ```
//!
//! Kernels provided (all shape functions are non-negative and non-increasing in `q`):
//!
//! | type            | support | shape                                          |
//! |-----------------|---------|------------------------------------------------|
//! | [`Gaussian`]    | 3 h     | exp(−q²), truncated, not renormalised          |
//! | [`CubicSpline`] | 2 h     | Monaghan & Lattanzio (1985) M4 B-spline        |
//! | [`WendlandC2`]  | 2 h     | Wendland C², Dehnen & Aly (2012) with q/2      |
//! | [`WendlandC4`]  | 2 h     | Wendland C⁴, Dehnen & Aly (2012) with q/2      |
//!
//! # Dimension-dependent shapes
//!
//! Wendland functions of a given smoothness are different polynomials in 1-D and in 2/3-D
//! (e.g. C²: (1−q/2)³(1+3q/2) in 1-D, (1−q/2)⁴(1+2q) in 2-D and 3-D). The shape methods
//! [`Kernel::f`], [`Kernel::df`] and [`Kernel::f_df`] therefore take the dimension `dim`
//! alongside `q`, exactly as [`Kernel::sigma`] does; kernels whose shape is the same in all
//! dimensions ignore it. The provided methods ([`Kernel::w`], …) pass their const parameter
//! `D`, so after inlining every `match dim` is resolved at compile time and the hot path has no
//! dimension branch. Calling with `D` outside 1..=3 is a compile-time error.

mod cubic_spline;
mod gaussian;
mod wendland;

pub use cubic_spline::CubicSpline;
pub use gaussian::Gaussian;
pub use wendland::{WendlandC2, WendlandC4};

use crate::Real;
use nalgebra::SVector;

/// `x^D` by multiplications (D = 1, 2, 3; folded at compile time).
#[inline(always)]
fn pow_d<T: Real, const D: usize>(x: T) -> T {
    match D {
        1 => x,
        2 => x * x,
        3 => x * x * x,
        _ => x.powi(D as i32),
    }
}

/// A smoothing kernel W(r, h) = σ_D f(q) / h^D, q = r/h, normalised ∫W dV = 1 in D dimensions.
///
/// Implementors supply `support`, `sigma`, `f`, `df` (and `f_df` where computing both together
/// saves work); the `w*`, `dw_*` and `grad_w` methods are provided. `q` is always `>= 0`.
pub trait Kernel<T: Real>: Copy + Send + Sync + 'static {
    /// Short human-readable name, e.g. `"cubic_spline"`.
    fn name(&self) -> &'static str;

    /// Support radius in units of h: f(q) = 0 for q >= support().
    fn support(&self) -> T;

    /// Normalisation σ_D for dimension `dim` (1, 2 or 3). Panics for other `dim`.
    fn sigma(&self, dim: usize) -> T;

    /// Shape function f(q) in dimension `dim` (0 for q >= support()).
    fn f(&self, q: T, dim: usize) -> T;

    /// Derivative df/dq in dimension `dim` (0 for q >= support()).
    fn df(&self, q: T, dim: usize) -> T;

    /// (f(q), df/dq) together; override where it saves work (one `exp` for the Gaussian).
    #[inline]
    fn f_df(&self, q: T, dim: usize) -> (T, T) {
        (self.f(q, dim), self.df(q, dim))
    }

    /// W(r, h) = σ_D f(q) / h^D.
    #[inline]
    fn w<const D: usize>(&self, r: T, h: T) -> T {
        const { assert!(D >= 1 && D <= 3, "kernels are defined for D = 1, 2, 3") };
        let hinv = T::one() / h;
        self.sigma(D) * pow_d::<T, D>(hinv) * self.f(r * hinv, D)
    }

    /// ∂W/∂r = σ_D f'(q) / h^(D+1).
    #[inline]
    fn dw_dr<const D: usize>(&self, r: T, h: T) -> T {
        self.dw_dr_inv_h::<D>(r, T::one() / h)
    }

    /// [`Kernel::dw_dr`] from `1/h`, for loops that compute `1/h` once per particle.
    #[inline]
    fn dw_dr_inv_h<const D: usize>(&self, r: T, hinv: T) -> T {
        const { assert!(D >= 1 && D <= 3, "kernels are defined for D = 1, 2, 3") };
        self.sigma(D) * pow_d::<T, D>(hinv) * hinv * self.df(r * hinv, D)
    }

    /// `(∂W/∂r(r, h_i), ∂W/∂r(r, h_j))` from `1/h_i`, `1/h_j` at one separation, what a
    /// symmetrised pair force needs. Default: both by [`Kernel::dw_dr_inv_h`]; kernels that can
    /// derive one value from the other override it.
    #[inline]
    fn dw_dr_pair_inv_h<const D: usize>(&self, r: T, hinv_i: T, hinv_j: T) -> (T, T) {
        (
            self.dw_dr_inv_h::<D>(r, hinv_i),
            self.dw_dr_inv_h::<D>(r, hinv_j),
        )
    }

    /// [`Kernel::dw_dr_pair_inv_h`] for a batch of `N` pairs of one particle i (lane by lane):
    /// separations `r`, `1/h_i` and the neighbours' `1/h_j`. Kernels override it to keep the
    /// lanes in vector registers.
    #[inline(always)]
    fn dw_dr_pair_inv_h_batch<const D: usize, const N: usize>(
        &self,
        r: &[T; N],
        hinv_i: T,
        hinv_j: &[T; N],
    ) -> ([T; N], [T; N]) {
        let (mut dwi, mut dwj) = ([T::zero(); N], [T::zero(); N]);
        for k in 0..N {
            (dwi[k], dwj[k]) = self.dw_dr_pair_inv_h::<D>(r[k], hinv_i, hinv_j[k]);
        }
        (dwi, dwj)
    }

    /// [`Kernel::dw_dr_inv_h`] for a batch of `N` separations at one `1/h` (lane by lane);
    /// kernels override it to keep the lanes in vector registers.
    #[inline(always)]
    fn dw_dr_inv_h_batch<const D: usize, const N: usize>(&self, r: &[T; N], hinv: T) -> [T; N] {
        crate::real::lanes(r, |r| self.dw_dr_inv_h::<D>(r, hinv))
    }

    /// [`Kernel::f_df`] for a batch of `N` values of q (lane by lane); kernels override it to
    /// keep the lanes in vector registers.
    #[inline(always)]
    fn f_df_batch<const N: usize>(&self, q: &[T; N], dim: usize) -> ([T; N], [T; N]) {
        let (mut f, mut df) = ([T::zero(); N], [T::zero(); N]);
        for k in 0..N {
            (f[k], df[k]) = self.f_df(q[k], dim);
        }
        (f, df)
    }

    /// (W, ∂W/∂r) together.
    #[inline]
    fn w_dw_dr<const D: usize>(&self, r: T, h: T) -> (T, T) {
        const { assert!(D >= 1 && D <= 3, "kernels are defined for D = 1, 2, 3") };
        let hinv = T::one() / h;
        let (f, df) = self.f_df(r * hinv, D);
        let s = self.sigma(D) * pow_d::<T, D>(hinv);
        (s * f, s * hinv * df)
    }

    /// ∂W/∂h at fixed r = −σ_D [D f(q) + q f'(q)] / h^(D+1); what a scheme needs to iterate h.
    #[inline]
    fn dw_dh<const D: usize>(&self, r: T, h: T) -> T {
        const { assert!(D >= 1 && D <= 3, "kernels are defined for D = 1, 2, 3") };
        let hinv = T::one() / h;
        let q = r * hinv;
        let (f, df) = self.f_df(q, D);
        -self.sigma(D) * pow_d::<T, D>(hinv) * hinv * (T::c(D as f64) * f + q * df)
    }

    /// ∇_i W(x_i − x_j, h) = (∂W/∂r) x_ij / r with `r = |x_ij|` supplied by the caller;
    /// the zero vector at r = 0 (all kernels here have f'(0) = 0).
    #[inline]
    fn grad_w<const D: usize>(&self, x_ij: &SVector<T, D>, r: T, h: T) -> SVector<T, D> {
        if r > T::zero() {
            x_ij * (self.dw_dr::<D>(r, h) / r)
        } else {
            SVector::zeros()
        }
    }
}
