//! The point ("delta") interpolant of CW03.

use super::{DensityInterpolant, PairLine, PairVolumes};
use crate::Real;

/// Each particle keeps its own volume: `v2_i = V_i²`, `v2_j = V_j²`, `s* = 0`.
///
/// With these volumes the I02 momentum equation becomes the simplest GSPH of Cha & Whitworth
/// (2003), `−Σ_j m_j P*_ij [∇W(√2h_i)/ρ_i² + ∇W(√2h_j)/ρ_j²]` (with the √2 h kernel). It ignores
/// `r`, `h` and the slopes. Under the swap i ↔ j the two volumes swap, so pair forces stay
/// antisymmetric.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Point;

impl<T: Real> DensityInterpolant<T> for Point {
    #[inline]
    fn name(&self) -> &'static str {
        "point"
    }

    const NEEDS_SLOPES: bool = false;

    #[inline]
    fn volumes(&self, line: &PairLine<T>, _h_i: T, _h_j: T) -> PairVolumes<T> {
        PairVolumes {
            v2_i: line.v_i * line.v_i,
            v2_j: line.v_j * line.v_j,
            s_star: T::zero(),
        }
    }
}
