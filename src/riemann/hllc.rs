//! HLLC star state with pressure-based (PVRS) wave-speed estimates.

use super::{RiemannFailure, RiemannSolver, Star, State, check_input};
use crate::Real;

/// HLLC (Toro, Spruce & Speares 1994; Toro 2009 §10.4–10.5) star values, not fluxes.
///
/// Wave speeds are Toro's pressure-based estimates (§10.5.2, Eqs. 10.68–10.69) from a linearised
/// pressure estimate with Roe-type `√ρ`-weighted impedances `C̃_K = √ρ_K · sqrt(γ P̄)`,
/// `P̄ = ½(P_L + P_R)`:
///
/// ```text
/// P_e = max(0, (C̃_R P_L + C̃_L P_R + C̃_L C̃_R (u_L − u_R)) / (C̃_L + C̃_R))
/// q_K = 1                                       if P_e ≤ P_K
///     = sqrt(1 + (γ+1)/(2γ) (P_e/P_K − 1))      otherwise
/// S_L = u_L − c_L q_L,   S_R = u_R + c_R q_R
/// ```
///
/// This is a choice. Toro's Eq. 10.67 uses arithmetic means, `½(P_L+P_R) − ⅛ Δu (ρ_L+ρ_R)(c_L+c_R)`:
/// at a density jump it weights the pressures wrongly, and the weak-wave error coefficient
/// `|ΔP*|/(ε² P*)` grows with the density ratio (measured 0.53, 5, 255, 4055 at ratios 10, 10²,
/// 10⁴, 10⁶), which would spoil GSPH at contact discontinuities. The exact impedances
/// `C_K = ρ_K c_K` fix that but make strong waves much worse (Sod 29 %, blast 89 % error in
/// `P*`), because the high-pressure side's impedance then dominates. `C̃_K` equals `C_K` to first
/// order for weak waves (coefficient 0.50 at every density ratio) and reduces to Toro's form for
/// equal densities (blast waves identical to Toro's).
///
/// and the star values are the HLLC contact speed and the common star pressure (Eqs. 10.37, 10.36)
///
/// ```text
/// S* = (P_R − P_L + ρ_L u_L (S_L − u_L) − ρ_R u_R (S_R − u_R)) / (ρ_L (S_L − u_L) − ρ_R (S_R − u_R))
/// P* = P_L + ρ_L (S_L − u_L)(S* − u_L) = P_R + ρ_R (S_R − u_R)(S* − u_R),    u* = S*.
/// ```
///
/// With the mass fluxes `m_K = ρ_K c_K q_K` (> 0) these reduce exactly to the impedance-weighted
/// form that is evaluated here (symmetric in L/R and free of cancellation):
///
/// ```text
/// P* = max(0, (m_R P_L + m_L P_R + m_L m_R (u_L − u_R)) / (m_L + m_R))
/// u* =        (m_L u_L + m_R u_R + P_L − P_R)           / (m_L + m_R)
/// ```
///
/// i.e. one fixed-point two-shock (van Leer) update started from `P_e`. Cost: 5–7 `sqrt`, 2–4
/// divisions; never divides by `P*`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Hllc;

impl<T: Real> RiemannSolver<T> for Hllc {
    #[inline]
    fn name(&self) -> &'static str {
        "hllc"
    }

    #[inline]
    fn solve(&self, l: &State<T>, r: &State<T>, gamma: T) -> Result<Star<T>, RiemannFailure> {
        check_input(l, r, gamma)?;
        let one = T::one();
        let zl = (gamma * l.p * l.rho).sqrt();
        let zr = (gamma * r.p * r.rho).sqrt();
        // Wave-speed pressure estimate with √ρ-weighted impedances.
        let cb = (T::c(0.5) * gamma * (l.p + r.p)).sqrt();
        let (el, er) = (l.rho.sqrt() * cb, r.rho.sqrt() * cb);
        let pe = (((er * l.p + el * r.p) + el * er * (l.u - r.u)) / (el + er)).max(T::zero());
        let k = (gamma + one) / (gamma + gamma);
        let q = |pk: T| {
            if pe <= pk {
                one
            } else {
                (one + k * (pe / pk - one)).sqrt()
            }
        };
        let ml = zl * q(l.p);
        let mr = zr * q(r.p);
        let inv = one / (ml + mr);
        let p = ((mr * l.p + ml * r.p) + ml * mr * (l.u - r.u)) * inv;
        let u = ((ml * l.u + mr * r.u) + (l.p - r.p)) * inv;
        Ok(Star {
            p: p.max(T::zero()),
            u,
        })
    }
}
