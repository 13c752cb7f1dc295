//! Adaptive Riemann solver: the linearised answer for weak waves, the exact one otherwise
//! (Toro 2009, §9.5.1, the adaptive iterative Riemann solver).

use super::exact::{check_input_fast, input_ok};
use super::{Exact, RiemannFailure, RiemannSolver, Star, StarLanes, State, StateLanes};
use crate::Real;

/// Adaptive iterative Riemann solver (Toro 2009, §9.5.1): the primitive-variable (PVRS) answer
/// where the waves are weak, [`Exact`] everywhere else.
///
/// With the acoustic impedances `C_K = ρ_K c_K = sqrt(γ P_K ρ_K)`, the PVRS star state is the
/// intersection of the tangents of the two wave curves at `P_L` and `P_R` (Toro §9.3's
/// linearisation with the impedance weights in place of arithmetic means, exact to first order
/// for any density ratio; the formulas of [`super::Acoustic`]):
///
/// ```text
/// P_pv = (C_R P_L + C_L P_R + C_L C_R (u_L − u_R)) / (C_L + C_R)
/// u_pv = (C_L u_L + C_R u_R + P_L − P_R)           / (C_L + C_R)
/// ```
///
/// **Switching rule** (`w = weak`, default 0.1):
/// * `|P_pv − P_L| ≤ w P_L`, `|P_pv − P_R| ≤ w P_R` and `P_pv > 0` (both waves weak by their
///   linearised strength): the answer is `(P_pv, u_pv)`.
/// * otherwise the answer is that of [`Exact`] (bit for bit): where `P* ≤ P_min` (two
///   rarefactions, decided exactly by the sign of `f(P_min)`) that is the two-rarefaction
///   formula TRRS (Toro Eq. 4.46, exact there), otherwise Newton's iteration on the pressure
///   function (at least one shock), and vacuum generation as described there.
///
/// This is Toro's adaptive scheme with the weak-wave test on the linearised wave strength in
/// place of Toro's `P_max/P_min < Q_user` and `P_min ≤ P_pv ≤ P_max`: that test accepts only
/// the shock–rarefaction pattern, and rejects the weak two-shock and two-rarefaction pairs of a
/// nearly uniform pressure field (compressions and expansions), where the linearisation is just
/// as accurate. `w ≤ 0` (or NaN) leaves only pairs with `P_pv = P_L = P_R` to PVRS, which is
/// exact for them.
///
/// **Accuracy of the PVRS branch.** Each wave curve `f_K` is concave with `f_K'(P_K) = I_K =
/// 1/C_K`, so its tangent `T_K(P) = I_K (P − P_K)` lies above it, `R_K = T_K − f_K ≥ 0`, and
/// `P_pv`, the root of `Σ_K T_K + Δu`, is at most the exact `P*` (Toro §4.2 for `f_K`).
/// From `Σ_K T_K(P*) + Δu = Σ_K R_K(P*)`:
///
/// ```text
/// 0 ≤ P* − P_pv = Σ_K R_K(P*) / (I_L + I_R) ≤ B,   B = ½ τ (1 − w)^(z−2) Σ_K I_K (P* − P_K)²/P_K / (I_L + I_R)
/// |u* − u_pv| = ½ |(I_R − I_L)(P* − P_pv) − R_R(P*) + R_L(P*)| ≤ max(I_L, I_R) (P* − P_pv)
/// ```
///
/// with `τ = (γ+1)/(2γ)`, `z = (γ−1)/(2γ)` and `w < 1`: `|f_K''|` is at most `τ I_K/P_K` on a
/// shock branch (where it decreases with `P`) and `τ I_K x^(z−2)/P_K`, `x = P/P_K ≥ P_pv/P_K ≥
/// 1 − w`, on a rarefaction branch. The error is second order in the wave strength
/// `ε = max_K |P* − P_K|/P_K`: `B ≤ ½ τ (1 − w)^(z−2) ε² P_max`. With the default `w = 0.1`,
/// over random pairs at the edge of the branch (pressure ratios up to 1.25, density ratios up
/// to 10⁶, γ ∈ [1.05, 3]), the relative error of `P*` reaches 5e-3 and `|P_pv − P*|/(ε² P*)`
/// reaches 0.57 (test `riemann::adaptive_pvrs_error_within_its_bound`).
///
/// Input checks and failures are those of [`Exact`]: non-physical input is rejected with
/// [`RiemannFailure::NonPhysicalInput`] before either branch. Mirror symmetry holds bit for
/// bit in both branches (the switching test and `P_pv` are symmetric, `u_pv` is negated exactly).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Adaptive {
    /// `w`: the PVRS branch is taken where `|P_pv − P_K| ≤ w P_K` on both sides (default 0.1).
    pub weak: f64,
    /// The solver of every other state.
    pub exact: Exact,
}

impl Default for Adaptive {
    fn default() -> Self {
        Adaptive {
            weak: 0.1,
            exact: Exact::default(),
        }
    }
}

impl Adaptive {
    /// The PVRS answer and whether the switching rule takes it (inputs already checked), without
    /// a branch.
    #[inline(always)]
    fn pvrs<T: Real>(&self, l: &State<T>, r: &State<T>, gamma: T) -> (Star<T>, bool) {
        let cl = (gamma * l.p * l.rho).sqrt();
        let cr = (gamma * r.p * r.rho).sqrt();
        let inv = T::one() / (cl + cr);
        let p = ((cr * l.p + cl * r.p) + cl * cr * (l.u - r.u)) * inv;
        let u = ((cl * l.u + cr * r.u) + (l.p - r.p)) * inv;
        let w = T::c(self.weak);
        let taken = ((p - l.p).abs() <= w * l.p) & ((p - r.p).abs() <= w * r.p) & (p > T::zero());
        (Star { p, u }, taken)
    }

    /// Whether the switching rule answers `(l, r)` by PVRS (false for non-physical input).
    pub fn uses_pvrs<T: Real>(&self, l: &State<T>, r: &State<T>, gamma: T) -> bool {
        input_ok(l, r, gamma) && self.pvrs(l, r, gamma).1
    }
}

impl<T: Real> RiemannSolver<T> for Adaptive {
    #[inline]
    fn name(&self) -> &'static str {
        "adaptive"
    }

    #[inline]
    fn solve(&self, l: &State<T>, r: &State<T>, gamma: T) -> Result<Star<T>, RiemannFailure> {
        check_input_fast(l, r, gamma)?;
        match self.pvrs(l, r, gamma) {
            (star, true) => Ok(star),
            _ => self.exact.solve_counted(l, r, gamma).map(|(s, _)| s),
        }
    }

    /// The PVRS branch for all lanes at once and without a branch, then `solve` for the lanes
    /// it does not take. Bit for bit the answers of `solve`.
    #[inline]
    fn solve_lanes<const N: usize>(
        &self,
        left: &StateLanes<T, N>,
        right: &StateLanes<T, N>,
        gamma: T,
        out: &mut StarLanes<T, N>,
    ) -> Result<(), (usize, RiemannFailure)> {
        let mut answered = [false; N];
        for (k, answered) in answered.iter_mut().enumerate() {
            let (l, r) = (left.lane(k), right.lane(k));
            let (star, taken) = self.pvrs(&l, &r, gamma);
            out.p[k] = star.p;
            out.u[k] = star.u;
            *answered = input_ok(&l, &r, gamma) & taken;
        }
        // The other lanes: non-physical input (rejected by `solve_counted`'s own check, as by
        // `solve`'s) or not taken by the rule.
        super::solve_unanswered(left, right, &answered, out, |l, r| {
            self.exact.solve_counted(l, r, gamma).map(|(s, _)| s)
        })
    }
}
