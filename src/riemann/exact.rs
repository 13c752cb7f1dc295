//! Exact (iterative) Riemann solver, Toro (2009) ch. 4.

use super::{RiemannFailure, RiemannSolver, Star, State, check_input};
use crate::Real;

/// Exact Riemann solver: Newton–Raphson on the pressure function (Toro 2009, §4.3).
///
/// ```text
/// f(P) = f_L(P) + f_R(P) + (u_R − u_L) = 0
/// f_K(P) = (P − P_K) sqrt(A_K / (P + B_K)),          P > P_K (shock),
///          A_K = 2/((γ+1)ρ_K),  B_K = (γ−1)/(γ+1) P_K
/// f_K(P) = 2c_K/(γ−1) ((P/P_K)^((γ−1)/(2γ)) − 1),    P ≤ P_K (rarefaction)
/// u* = ½(u_L + u_R) + ½(f_R(P*) − f_L(P*))
/// ```
///
/// * **Two rarefactions in closed form**: `f(P_min) ≥ 0` (one `powf`, `(P_min/P_max)^z`, reused) means
///   `P* ≤ P_min`, both waves are rarefactions and Toro's two-rarefaction formula (Eq. 4.46)
///   `P* = [(c_L + c_R − (γ−1)/2 Δu) / (c_L/P_L^z + c_R/P_R^z)]^(1/z)`, `z = (γ−1)/(2γ)`
///   (evaluated as `P_max w^(1/z)`, `w = (c_L + c_R − (γ−1)/2 Δu)/(c_max + c_min (P_max/P_min)^z)`), is exact:
///   returned with 0 Newton steps. This is Toro §9.5.1's two-rarefaction guess, used as the answer
///   whenever it is one; it also makes near-vacuum states cheap and exact.
/// * **Otherwise** `P* > P_min`. Initial guess (Toro §9.5.1, `Q_user = 2`): PVRS
///   `P_pv = max(P_min, ½(P_L+P_R) − ⅛(u_R−u_L)(ρ_L+ρ_R)(c_L+c_R))` if `P_max/P_min ≤ 2` and
///   `P_pv ≤ P_max`, else the two-shock value `(g_L P_L + g_R P_R − Δu)/(g_L + g_R)`,
///   `g_K = sqrt(A_K/(P_pv + B_K))`. **Pressure floor**: every iterate is kept `≥ P_min`, which
///   is safe because the root lies above it (so Newton can never reach `P ≤ 0`).
/// * **Stopping**: after step `k`, converged when `2|P_k − P_{k−1}|/(P_k + P_{k−1}) ≤ tol_T`
///   (Toro's CHA test) with `tol_T = max(tol, 4ε_T)`, or when the residual is at round-off,
///   `|f| ≤ 8 ε_T (|f_L| + |f_R| + |Δu| + 2c_L/(γ−1) + 2c_R/(γ−1))` (this is what makes `f32`
///   converge to ~`f32` precision). `u*` uses `f_K` extrapolated with `f_K'` to the final `P*`
///   (second order in the last step, no extra `powf`). Measured Newton steps (test
///   `exact_iteration_counts`): weak waves mean 2.8 (max 4); random mixed states over 8 decades
///   in `ρ` and `P`, `|u| ≤ 3c`, mean ≈ 4.7 including the 0-step closed forms (max ≈ 15, at
///   pressure ratios ~10⁵ with Mach ~100 collisions).
/// * **Vacuum generation**, `2(c_L + c_R)/(γ−1) ≤ u_R − u_L`: returns `P* = 0` and `u*` the mean
///   of the two vacuum-front speeds, `½[(u_L + 2c_L/(γ−1)) + (u_R − 2c_R/(γ−1))]`, with 0
///   iterations. (Between the fronts there is no gas; [`super::ExactSolution`] samples it.)
/// * **Errors**: non-finite or non-positive `ρ`, `P` (including an initial vacuum side `ρ = 0`),
///   non-finite `u`, or `γ ≤ 1` give `NonPhysicalInput`; no convergence within `max_iter` steps
///   (or a non-finite result, e.g. overflow) gives `NoConvergence`. Never NaN.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exact {
    /// Relative pressure change at which Newton stops (default 1e-10; the effective value is `max(tol, 4ε_T)`).
    pub tol: f64,
    /// Maximum number of Newton steps (default 40; typical use 2–6). Closed-form answers (vacuum,
    /// two rarefactions) need none and succeed even with `max_iter = 0`.
    pub max_iter: u32,
}

impl Default for Exact {
    fn default() -> Self {
        Exact {
            tol: 1e-10,
            max_iter: 40,
        }
    }
}

/// Per-side constants of the pressure function.
#[derive(Clone, Copy)]
struct Side<T> {
    p: T,
    /// `A_K = 2/((γ+1)ρ_K)`.
    a: T,
    /// `B_K = (γ−1)/(γ+1) P_K`.
    b: T,
    /// `2 c_K/(γ−1)`.
    f_rare: T,
    /// `1/(ρ_K c_K)`.
    inv_imp: T,
}

impl<T: Real> Side<T> {
    /// `(f_K(P), f_K'(P))`; one `powf` on the rarefaction branch, one `sqrt` on the shock branch.
    #[inline(always)]
    fn f(&self, p: T, z: T) -> (T, T) {
        let one = T::one();
        if p > self.p {
            let inv = one / (p + self.b);
            let q = (self.a * inv).sqrt();
            let dp = p - self.p;
            (dp * q, q * (one - T::c(0.5) * dp * inv))
        } else {
            let x = p / self.p;
            let rz = x.powf(z);
            (self.f_rare * (rz - one), self.inv_imp * rz / x)
        }
    }
}

impl Exact {
    /// Solves and also returns the number of Newton steps used (0 for vacuum generation).
    #[inline]
    pub fn solve_counted<T: Real>(
        &self,
        l: &State<T>,
        r: &State<T>,
        gamma: T,
    ) -> Result<(Star<T>, u32), RiemannFailure> {
        check_input(l, r, gamma)?;
        let (zero, one, half) = (T::zero(), T::one(), T::c(0.5));
        let gm1 = gamma - one;
        let gp1 = gamma + one;
        let z = gm1 / (gamma + gamma);
        let two_gm1 = (one + one) / gm1;
        let cl = (gamma * l.p / l.rho).sqrt();
        let cr = (gamma * r.p / r.rho).sqrt();
        let du = r.u - l.u;

        // Vacuum generation: the two rarefactions cannot meet.
        if two_gm1 * (cl + cr) <= du {
            let u = half * ((l.u + two_gm1 * cl) + (r.u - two_gm1 * cr));
            return Ok((Star { p: zero, u }, 0));
        }

        let a_c = (one + one) / gp1;
        let b_c = gm1 / gp1;
        let side = |s: &State<T>, c: T| Side {
            p: s.p,
            a: a_c / s.rho,
            b: b_c * s.p,
            f_rare: two_gm1 * c,
            inv_imp: one / (s.rho * c),
        };
        let (sl, sr) = (side(l, cl), side(r, cr));
        let pmin = l.p.min(r.p);
        let pmax = l.p.max(r.p);

        // f(P_min): the side with the larger pressure is a rarefaction there, with
        // f = 2c/(γ−1)(x^z − 1), x = P_min/P_max. f(P_min) ≥ 0 means P* ≤ P_min: two rarefactions,
        // solved in closed form (Toro Eq. 4.46) as P* = P_max w^(1/z),
        // w = (c_L + c_R − (γ−1)/2 Δu) / (c_max + c_min/x^z).
        let (lo, hi) = if l.p < r.p { (&sl, &sr) } else { (&sr, &sl) };
        let xz = (pmin / pmax).powf(z);
        let f_hi = hi.f_rare * (xz - one);
        let f_min = f_hi + du;
        // (f_R − f_L) at P_min, as seen from the sides' roles.
        let lr = |f_lo: T, f_hi: T| if l.p < r.p { f_hi - f_lo } else { f_lo - f_hi };
        if f_min == zero {
            let u = half * (l.u + r.u) + half * lr(zero, f_hi);
            return Ok((Star { p: pmin, u }, 0));
        }
        if f_min > zero {
            // The numerator is positive because vacuum was excluded.
            let (c_lo, c_hi) = if l.p < r.p { (cl, cr) } else { (cr, cl) };
            let w = ((cl + cr) - half * gm1 * du) / (c_hi + c_lo / xz);
            let p = pmax * w.powf(one / z);
            let u =
                half * (l.u + r.u) + half * lr(lo.f_rare * (w / xz - one), hi.f_rare * (w - one));
            return if p.is_finite() && u.is_finite() && p > zero {
                Ok((Star { p, u }, 0))
            } else {
                Err(RiemannFailure::NoConvergence {
                    iterations: 0,
                    residual: f64::INFINITY,
                })
            };
        }

        // P* > P_min: Newton from the PVRS or two-shock guess (Toro §9.5.1), iterates kept ≥ P_min.
        let ppv = (half * (l.p + r.p) - T::c(0.125) * du * (l.rho + r.rho) * (cl + cr)).max(pmin);
        let p0 = if pmax <= pmin + pmin && ppv <= pmax {
            ppv
        } else {
            let gl = (sl.a / (ppv + sl.b)).sqrt();
            let gr = (sr.a / (ppv + sr.b)).sqrt();
            (gl * l.p + gr * r.p - du) / (gl + gr)
        };

        let eps = T::eps();
        let tol = T::c(self.tol).max(T::c(4.0) * eps);
        let tiny = T::c(8.0) * eps;
        let mut p = if p0 > pmin { p0 } else { pmin }; // also catches a NaN guess
        // Rarefaction f_K = 2c_K/(γ−1)(x^z − 1) carries round-off relative to 2c_K/(γ−1).
        let rare_scale = sl.f_rare + sr.f_rare;
        let mut residual = f64::INFINITY;
        for it in 1..=self.max_iter {
            let (fl, dfl) = sl.f(p, z);
            let (fr, dfr) = sr.f(p, z);
            let f = fl + fr + du;
            let p_new = (p - f / (dfl + dfr)).max(pmin);
            let dp = p_new - p;
            let change = (dp + dp).abs() / (p + p_new);
            residual = change.to_f64();
            if change <= tol || f.abs() <= tiny * (fl.abs() + fr.abs() + du.abs() + rare_scale) {
                let u = half * (l.u + r.u) + half * ((fr + dfr * dp) - (fl + dfl * dp));
                if !(p_new.is_finite() && u.is_finite()) {
                    break;
                }
                return Ok((Star { p: p_new, u }, it));
            }
            p = p_new;
        }
        Err(RiemannFailure::NoConvergence {
            iterations: self.max_iter,
            residual,
        })
    }
}

impl<T: Real> RiemannSolver<T> for Exact {
    #[inline]
    fn name(&self) -> &'static str {
        "exact"
    }

    #[inline]
    fn solve(&self, l: &State<T>, r: &State<T>, gamma: T) -> Result<Star<T>, RiemannFailure> {
        self.solve_counted(l, r, gamma).map(|(s, _)| s)
    }
}
