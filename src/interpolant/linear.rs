//! The linear interpolant of I02.

use super::{DensityInterpolant, PairLine, PairVolumes, degenerate};
use crate::Real;

/// `V(s) = C s + D` through both particles:
///
/// ```text
/// C = (V_i − V_j)/Δs,   D = (V_i + V_j)/2,
/// V²(h) = ⟨(C s + D)²⟩ = D² + C² h²/4,
/// s*(h) = ⟨s (C s + D)²⟩ / V²(h) = (h²/2) C D / V²(h).
/// ```
///
/// `v2_i = V²(h_i)`, `v2_j = V²(h_j)`, `s_star = s*(h̄)` with `h̄ = (h_i + h_j)/2`. Since
/// `D > 0`, `|s*| ≤ h̄/2` (maximised when `|C| h̄/2 = D`), and `s*` has the sign of `C`, i.e. it
/// lies towards the lower-density particle. For `Δs ≤ √ε h̄`, `C = 0` (see the module docs).
/// Exact for any linear `1/ρ` profile; slopes are not used.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Linear;

impl<T: Real> DensityInterpolant<T> for Linear {
    #[inline]
    fn name(&self) -> &'static str {
        "linear"
    }

    const NEEDS_SLOPES: bool = false;

    #[inline]
    fn volumes(&self, line: &PairLine<T>, h_i: T, h_j: T) -> PairVolumes<T> {
        let quarter = T::c(0.25);
        let h_bar = (h_i + h_j) * T::c(0.5);
        let d = (line.v_i + line.v_j) * T::c(0.5);
        // 1/Δs, or 0 (so C = 0) for an unresolved pair: a select, not a branch.
        let inv = if degenerate(line.r, h_bar) {
            T::zero()
        } else {
            T::one() / line.r
        };
        let c = (line.v_i - line.v_j) * inv;
        let (d2, c2) = (d * d, c * c);
        // V²(h) = D² + w C², w = h²/4; s*(h̄) = 2w̄ C D / V²(h̄). The operation order matches
        // `Cubic` with A = B = 0, so that its fallback is bitwise identical to this.
        let w = h_bar * h_bar * quarter;
        let s_star = T::c(2.0) * w * (d * c) / (d2 + w * c2);
        PairVolumes {
            v2_i: d2 + h_i * h_i * quarter * c2,
            v2_j: d2 + h_j * h_j * quarter * c2,
            s_star,
        }
    }
}
