//! Slope limiters for the second-order (MUSCL-like) GSPH reconstruction.
//!
//! # Convention
//!
//! For a pair (i, j) with separation `Δs = r` along `e_ij`, a quantity `q` (ρ, P or the normal
//! velocity) and a particle `k ∈ {i, j}` with gradient estimate `q'_k = ∇q_k·e_ij`:
//!
//! ```text
//! Δq   = q_i − q_j           (the difference across the pair),
//! δq_k = q'_k Δs             (the particle's own estimate of the same difference).
//! ```
//!
//! [`Limiter::limit`]`(Δq, δq_k)` returns the limited `q'_k Δs`; the scheme divides by `Δs` and
//! reconstructs `q_L = q_j + q'_j (s* + Δs/2 − c_j Δt/2)`, `q_R = q_i + q'_i (s* − Δs/2 + c_i Δt/2)`
//! (Inutsuka 2002's time-centred reconstruction, as written out in [`crate::scheme::Gsph`]).
//! The same call, with the same `Δq`, is used for both `k = i` and `k = j`.
//!
//! Every limiter here except [`Unlimited`] is odd (`limit(−a, −b) = −limit(a, b)`, exactly),
//! passes a linear profile unchanged (`limit(Δq, Δq) = Δq`, so the reconstruction stays second
//! order), returns 0 at an extremum (`Δq δq_k ≤ 0`), never reverses the sign of `Δq`, and obeys
//! `|limit| ≤ 2|Δq|`.
//!
//! | limiter | `limit(Δq, δq_k)` when signs agree | reference |
//! |---|---|---|
//! | [`Mc`] | `mc_min(Δq, δq_k, 2δq_k − Δq)` | Iwasaki & Inutsuka (2011) |
//! | [`VanLeerLimiter`] | `2 Δq δq_k / (Δq + δq_k)` | van Leer (1974); Murante et al. (2011) |
//! | [`Minmod`] | `sgn(Δq) · min(abs Δq, abs δq_k)` | Roe (1986) |
//! | [`Unlimited`] | `δq_k` (always) | none: not monotone |

use crate::Real;

/// A slope limiter acting on one particle's slope along a pair line.
pub trait Limiter<T: Real>: Copy + Send + Sync + 'static {
    /// Short name for output and benches.
    fn name(&self) -> &'static str;
    /// Limited slope·Δs for particle k, given Δq = q_i − q_j and δq_k = q'_k Δs.
    fn limit(&self, dq: T, dq_k: T) -> T;
}

/// `MCmin(a, b, c) = sgn(a)·min(2|a|, |b|, 2|c|)` when `a`, `b`, `c` are all strictly of the same
/// sign, else 0.
///
/// `mc_min(1, 0.8, 0.3) = 0.6`, `mc_min(1, 3, 5) = 2`, `mc_min(1, −0.1, 0.2) = 0`.
#[inline]
pub fn mc_min<T: Real>(a: T, b: T, c: T) -> T {
    let zero = T::zero();
    let positive = a > zero && b > zero && c > zero;
    let negative = a < zero && b < zero && c < zero;
    if !(positive || negative) {
        return zero;
    }
    let two = T::c(2.0);
    let m = (two * a.abs()).min(b.abs()).min(two * c.abs());
    if positive { m } else { -m }
}

/// Monotonised-central limiter, GSPH form (Iwasaki & Inutsuka 2011):
///
/// ```text
/// limit(Δq, δq_k) = MCmin(Δq, δq_k, 2δq_k − Δq) = minmod(δq_k, 2Δq, 2(2δq_k − Δq)).
/// ```
///
/// This is the grid MC limiter `minmod(½(Δ₋ + Δ₊), 2Δ₋, 2Δ₊)` with the particle's gradient
/// `δq_k` as the centred difference `½(Δ₋ + Δ₊)`, `Δq` as the one-sided difference across the
/// pair, and `2δq_k − Δq` as the implied difference on the far side of k (the one that averages
/// with `Δq` to `δq_k`). A linear profile (`δq_k = Δq`) passes unchanged; the slope is zeroed
/// when `δq_k` and `Δq` differ in sign (k or the pair straddles an extremum) and also when
/// `|δq_k| ≤ |Δq|/2` (then the implied far-side difference changes sign: k is an extremum of its
/// own neighbourhood). `|limit| ≤ min(|δq_k|, 2|Δq|)`. This is also the argument order of
/// PySPH's `monotonicity_min` (its I02/IwIn option).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Mc;

impl<T: Real> Limiter<T> for Mc {
    #[inline]
    fn name(&self) -> &'static str {
        "mc"
    }
    #[inline]
    fn limit(&self, dq: T, dq_k: T) -> T {
        mc_min(dq, dq_k, dq_k + dq_k - dq)
    }
}

/// Van Leer's harmonic limiter (as used for GSPH by Murante et al. 2011):
///
/// ```text
/// limit(Δq, δq_k) = (δq_k Δq + |δq_k Δq|)/(δq_k + Δq) = 2 δq_k Δq/(δq_k + Δq)  if δq_k Δq > 0, else 0,
/// ```
///
/// evaluated as `Δq · [2δq_k/(δq_k + Δq)]`, whose bracket lies in `(0, 2)`: no overflow of the
/// product, and `|limit| ≤ 2 min(|Δq|, |δq_k|)`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct VanLeerLimiter;

impl<T: Real> Limiter<T> for VanLeerLimiter {
    #[inline]
    fn name(&self) -> &'static str {
        "van Leer"
    }
    #[inline]
    fn limit(&self, dq: T, dq_k: T) -> T {
        let zero = T::zero();
        if (dq > zero && dq_k > zero) || (dq < zero && dq_k < zero) {
            dq * ((dq_k + dq_k) / (dq_k + dq))
        } else {
            zero
        }
    }
}

/// Minmod: `limit(Δq, δq_k) = sgn(Δq)·min(|Δq|, |δq_k|)` when the signs agree, else 0. The most
/// diffusive of the TVD limiters; `|limit| ≤ |Δq|`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Minmod;

impl<T: Real> Limiter<T> for Minmod {
    #[inline]
    fn name(&self) -> &'static str {
        "minmod"
    }
    #[inline]
    fn limit(&self, dq: T, dq_k: T) -> T {
        // Written with selects, not branches: the signs in a pair loop are data, and a
        // mispredicted branch costs more than both sides.
        let zero = T::zero();
        let agree = ((dq > zero) & (dq_k > zero)) | ((dq < zero) & (dq_k < zero));
        let smaller = if dq.abs() < dq_k.abs() { dq } else { dq_k };
        if agree { smaller } else { zero }
    }
}

/// No limiting: `limit(Δq, δq_k) = δq_k`. Second order but not monotone (it keeps slopes at
/// extrema and is unbounded relative to `Δq`); for tests and smooth flows only.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Unlimited;

impl<T: Real> Limiter<T> for Unlimited {
    #[inline]
    fn name(&self) -> &'static str {
        "unlimited"
    }
    #[inline]
    fn limit(&self, _dq: T, dq_k: T) -> T {
        dq_k
    }
}
