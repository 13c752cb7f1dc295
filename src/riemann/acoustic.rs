//! Linearised (acoustic, PVRS) solver with impedance weighting.

use super::{RiemannFailure, RiemannSolver, Star, State, check_input};
use crate::Real;

/// Acoustic (linearised, primitive-variable) Riemann solver with the exact impedance average.
///
/// With the acoustic impedances `C_K = ρ_K c_K = sqrt(γ P_K ρ_K)` (one `sqrt` per side):
///
/// ```text
/// P* = max(0, (C_R P_L + C_L P_R + C_L C_R (u_L − u_R)) / (C_L + C_R))
/// u* =        (C_L u_L + C_R u_R + P_L − P_R)           / (C_L + C_R)
/// ```
///
/// This is the intersection of the two tangent (acoustic) wave curves at `P_L` and `P_R`, i.e. the
/// weighted form, not the Roe-type arithmetic mean `P̄ − ½ C̄ (u_R − u_L)`. Because the exact wave
/// curves are concave in `P`, the unfloored `P*` never exceeds the exact one. Errors are second
/// order in the wave strength (see the table in [`crate::riemann`]). No iteration, no branch other
/// than the input check and the floor; it never divides by `P*`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Acoustic;

impl<T: Real> RiemannSolver<T> for Acoustic {
    #[inline]
    fn name(&self) -> &'static str {
        "acoustic"
    }

    #[inline]
    fn solve(&self, l: &State<T>, r: &State<T>, gamma: T) -> Result<Star<T>, RiemannFailure> {
        check_input(l, r, gamma)?;
        let cl = (gamma * l.p * l.rho).sqrt();
        let cr = (gamma * r.p * r.rho).sqrt();
        // The grouping below is written so that swapping the sides and negating the velocities
        // reproduces P* and −u* bit for bit (pair forces stay exactly antisymmetric).
        let inv = T::one() / (cl + cr);
        let p = ((cr * l.p + cl * r.p) + cl * cr * (l.u - r.u)) * inv;
        let u = ((cl * l.u + cr * r.u) + (l.p - r.p)) * inv;
        Ok(Star {
            p: p.max(T::zero()),
            u,
        })
    }
}
