//! Truncated Gaussian kernel (Inutsuka 2002).

use super::{Kernel, pow_d};
use crate::Real;
use crate::real::{lanes, poly9};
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
///
/// **One `exp` per pair.** [`Kernel::dw_dr_pair_inv_h`] takes the second exponential from the
/// first, `exp(−q_j²) = exp(−q_i²) exp(d)`, `d = q_i² − q_j²`, by the Taylor polynomial of
/// degree 8 of `exp(d)` when `|d| ≤ 1/16` (truncation below `(1/16)⁹/9! · e^(1/16) < 4.3e-17`,
/// under half an f64 ulp), and by a second `exp` otherwise. With `h_i = h_j` (`d = 0`) both values
/// are those of [`Kernel::dw_dr_inv_h`] bit for bit; otherwise they differ from it by round-off
/// (a few ulp: the rounding of the product and the polynomial, against that of `exp`).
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
    fn dw_dr_pair_inv_h<const D: usize>(&self, r: T, hinv_i: T, hinv_j: T) -> (T, T) {
        const { assert!(D >= 1 && D <= 3, "kernels are defined for D = 1, 2, 3") };
        let three = T::c(3.0);
        let (qi, qj) = (r * hinv_i, r * hinv_j);
        let (qi2, qj2) = (qi * qi, qj * qj);
        let ei = if qi < three { (-qi2).exp() } else { T::zero() };
        let d = qi2 - qj2;
        let ej = if qj < three {
            if qi < three && d.abs() <= T::c(1.0 / 16.0) {
                ei * poly9(d, &lanes(&EXP_TAYLOR, T::c))
            } else {
                (-qj2).exp()
            }
        } else {
            T::zero()
        };
        // The expressions of `dw_dr_inv_h` with `df` = −2 q exp(−q²).
        let s: T = self.sigma(D);
        (
            s * pow_d::<T, D>(hinv_i) * hinv_i * (T::c(-2.0) * qi * ei),
            s * pow_d::<T, D>(hinv_j) * hinv_j * (T::c(-2.0) * qj * ej),
        )
    }
    /// [`Kernel::dw_dr_inv_h`] lane by lane with `exp` from [`Real::exp_lanes`] (within 2 ulp).
    #[inline(always)]
    fn dw_dr_inv_h_batch<const D: usize, const N: usize>(&self, r: &[T; N], hinv: T) -> [T; N] {
        const { assert!(D >= 1 && D <= 3, "kernels are defined for D = 1, 2, 3") };
        let (_, df) = self.f_df_batch(&lanes(r, |r| r * hinv), D);
        let s: T = self.sigma(D);
        let s = s * pow_d::<T, D>(hinv) * hinv;
        lanes(&df, |d| s * d)
    }
    /// Both derivatives of [`Kernel::dw_dr_pair_inv_h`] lane by lane, each with `exp` from
    /// [`Real::exp_lanes`] (within 2 ulp; no series for the second one).
    #[inline(always)]
    fn dw_dr_pair_inv_h_batch<const D: usize, const N: usize>(
        &self,
        r: &[T; N],
        hinv_i: T,
        hinv_j: &[T; N],
    ) -> ([T; N], [T; N]) {
        const { assert!(D >= 1 && D <= 3, "kernels are defined for D = 1, 2, 3") };
        crate::real::avx2_or_portable!(
            // SAFETY: the CPU has AVX2, the only feature `pair_batch_avx2` enables.
            unsafe { pair_batch_avx2::<T, D, N>(r, hinv_i, hinv_j) },
            pair_batch::<T, D, N>(r, hinv_i, hinv_j),
        )
    }
    /// `(f, f')` lane by lane with `exp` from [`Real::exp_lanes`] (within 2 ulp).
    #[inline(always)]
    fn f_df_batch<const N: usize>(&self, q: &[T; N], _dim: usize) -> ([T; N], [T; N]) {
        let (three, zero) = (T::c(3.0), T::zero());
        let e = T::exp_lanes(&lanes(q, |q| -(q * q)));
        let (mut f, mut df) = ([zero; N], [zero; N]);
        for k in 0..N {
            let inside = q[k] < three;
            f[k] = if inside { e[k] } else { zero };
            df[k] = if inside {
                T::c(-2.0) * q[k] * e[k]
            } else {
                zero
            };
        }
        (f, df)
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

/// [`Gaussian`]'s [`Kernel::dw_dr_pair_inv_h_batch`]: both derivatives by
/// [`Kernel::dw_dr_inv_h_batch`]'s expressions.
#[inline(always)]
fn pair_batch<T: Real, const D: usize, const N: usize>(
    r: &[T; N],
    hinv_i: T,
    hinv_j: &[T; N],
) -> ([T; N], [T; N]) {
    let k = Gaussian;
    let dwi = k.dw_dr_inv_h_batch::<D, N>(r, hinv_i);
    let mut q_j = [T::zero(); N];
    for l in 0..N {
        q_j[l] = r[l] * hinv_j[l];
    }
    let (_, df_j) = k.f_df_batch(&q_j, D);
    let s: T = Kernel::<T>::sigma(&k, D);
    let mut dwj = [T::zero(); N];
    for l in 0..N {
        dwj[l] = s * pow_d::<T, D>(hinv_j[l]) * hinv_j[l] * df_j[l];
    }
    (dwi, dwj)
}

/// [`pair_batch`] compiled for AVX2, chosen at run time: the same operations in the same
/// order (Rust contracts no multiply and add into an FMA), so the same bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn pair_batch_avx2<T: Real, const D: usize, const N: usize>(
    r: &[T; N],
    hinv_i: T,
    hinv_j: &[T; N],
) -> ([T; N], [T; N]) {
    pair_batch::<T, D, N>(r, hinv_i, hinv_j)
}

/// `1/k!`, `k = 0..=8`: the Taylor polynomial of `exp` of degree 8.
const EXP_TAYLOR: [f64; 9] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The AVX2 copy of [`pair_batch`] gives the portable one's bits, on a grid of q_i over the
    /// support and beyond and h_j/h_i ∈ [0.5, 2], in f64 and f32, D = 1, 2, 3.
    #[test]
    fn avx2_pair_batch_is_the_portable_one() {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            fn check<T: Real, const D: usize>() {
                for a in 0..200 {
                    let hinv_i = T::c(1.0 / 0.7);
                    let r: [T; 8] = std::array::from_fn(|l| T::c(0.0025 * (8 * a + l) as f64));
                    let hinv_j: [T; 8] =
                        std::array::from_fn(|l| hinv_i * T::c(0.5 + 0.2 * ((a + l) % 8) as f64));
                    let x = pair_batch::<T, D, 8>(&r, hinv_i, &hinv_j);
                    // SAFETY: the CPU has AVX2, checked above.
                    let y = unsafe { pair_batch_avx2::<T, D, 8>(&r, hinv_i, &hinv_j) };
                    assert_eq!(x, y, "r {:?}", r);
                }
            }
            check::<f64, 1>();
            check::<f64, 2>();
            check::<f64, 3>();
            check::<f32, 2>();
            check::<f32, 3>();
        }
    }
}
