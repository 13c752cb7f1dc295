//! Van Leer (1979) two-shock solver, Newton iteration in Lagrangian form.

use super::{RiemannFailure, RiemannSolver, Star, State, check_input};
use crate::Real;

/// Van Leer (1979, J. Comp. Phys. 32, 101, §4) two-shock approximation, the solver of I02.
///
/// Both waves are treated as shocks. With the Lagrangian sound speed `C_K = sqrt(γ P_K ρ_K)`, the
/// Lagrangian shock speed (mass flux) and its derivative weight are
///
/// ```text
/// W_K(P) = sqrt(ρ_K ((γ+1)/2 P + (γ−1)/2 P_K))      (= C_K sqrt(1 + (γ+1)/(2γ)(P/P_K − 1)))
/// Z_K(P) = 2 W_K³ / (W_K² + C_K²)                    (= |dP/du*_K|, the shock-curve slope)
/// u*_L(P) = u_L − (P − P_L)/W_L,    u*_R(P) = u_R + (P − P_R)/W_R
/// ```
///
/// Newton on `u*_R(P) − u*_L(P) = 0`, started from the acoustic value (`W = C`):
///
/// ```text
/// P ← max(0, P − Z_L Z_R (u*_R − u*_L) / (Z_L + Z_R))
/// ```
///
/// for at most `max_iter` steps, stopping early once the step is below `tol · P` (relative).
/// The returned velocity is the Newton-consistent `u* = (Z_L u*_L + Z_R u*_R)/(Z_L + Z_R)` of the
/// last step (equal to `u*_L` and `u*_R` linearly extrapolated to the new `P`).
/// `W_K(0) = sqrt(ρ_K P_K (γ−1)/2) > 0`, so the floor `P* ≥ 0` is safe and nothing ever divides by
/// `P*`. The two-shock curve lies below the exact rarefaction curve, so strong rarefactions are
/// too deep (the 123 problem gives `P* = 0`); shocks are exact once converged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VanLeer {
    /// Maximum number of Newton steps after the acoustic start (default 6, enough to converge
    /// Toro tests 1–5 to 1e-6; weak waves exit after 1–2).
    pub max_iter: u32,
    /// Early-exit relative pressure step (default 1e-6).
    pub tol: f64,
}

impl Default for VanLeer {
    fn default() -> Self {
        VanLeer {
            max_iter: 6,
            tol: 1e-6,
        }
    }
}

impl<T: Real> RiemannSolver<T> for VanLeer {
    #[inline]
    fn name(&self) -> &'static str {
        "van_leer"
    }

    #[inline]
    fn solve(&self, l: &State<T>, r: &State<T>, gamma: T) -> Result<Star<T>, RiemannFailure> {
        check_input(l, r, gamma)?;
        let (zero, one, half) = (T::zero(), T::one(), T::c(0.5));
        let gp = half * (gamma + one);
        let gm = half * (gamma - one);
        let (cl2, cr2) = (gamma * l.p * l.rho, gamma * r.p * r.rho);
        let (cl, cr) = (cl2.sqrt(), cr2.sqrt());
        // Acoustic start (W = C).
        let mut p = (((cr * l.p + cl * r.p) + cl * cr * (l.u - r.u)) / (cl + cr)).max(zero);
        let mut u = ((cl * l.u + cr * r.u) + (l.p - r.p)) / (cl + cr);
        let tol = T::c(self.tol);
        for _ in 0..self.max_iter {
            let wl2 = l.rho * (gp * p + gm * l.p);
            let wr2 = r.rho * (gp * p + gm * r.p);
            let (wl, wr) = (wl2.sqrt(), wr2.sqrt());
            let zl = (wl + wl) * wl2 / (wl2 + cl2);
            let zr = (wr + wr) * wr2 / (wr2 + cr2);
            let usl = l.u - (p - l.p) / wl;
            let usr = r.u + (p - r.p) / wr;
            let inv = one / (zl + zr);
            let p_new = (p - zl * zr * (usr - usl) * inv).max(zero);
            u = (zl * usl + zr * usr) * inv;
            let dp = (p_new - p).abs();
            p = p_new;
            if dp <= tol * p {
                break;
            }
        }
        Ok(Star { p, u })
    }
}
