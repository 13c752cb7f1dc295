//! Exact (iterative) Riemann solver, Toro (2009) ch. 4.

use super::{RiemannFailure, RiemannSolver, Star, State};
use crate::Real;
use crate::real::poly9;

/// Exact Riemann solver: the root `P*` of the pressure function (Toro 2009, §4.3).
///
/// ```text
/// f(P) = f_L(P) + f_R(P) + (u_R − u_L) = 0
/// f_K(P) = (P − P_K) sqrt(A_K / (P + B_K)),          P > P_K (shock),
///          A_K = 2/((γ+1)ρ_K),  B_K = (γ−1)/(γ+1) P_K
/// f_K(P) = 2c_K/(γ−1) ((P/P_K)^z − 1),               P ≤ P_K (rarefaction), z = (γ−1)/(2γ)
/// u* = ½(u_L + u_R) + ½(f_R(P*) − f_L(P*))
/// ```
///
/// The answer is within `tol_T/2` of the root, relative, with `tol_T = max(tol, 4ε_T)`, up to
/// round-off. Two rarefactions are answered in closed form (Toro's Eq. 4.46, exact there), weak
/// waves by a fourth-order start when its error bound meets the tolerance, everything else by
/// Newton from a third-order start with the iterates floored at `min(P_L, P_R)` (the root lies
/// above it when a shock is present); weak waves are evaluated by binomial series instead of
/// `powf`. The derivation of each path and its error bound: `doc/exact-riemann.md`.
///
/// * **Vacuum generation**, `2(c_L + c_R)/(γ−1) ≤ u_R − u_L`: returns `P* = 0` and `u*` the mean
///   of the two vacuum-front speeds, `½[(u_L + 2c_L/(γ−1)) + (u_R − 2c_R/(γ−1))]`, with 0
///   iterations. (Between the fronts there is no gas; [`super::ExactSolution`] samples it.)
/// * **Errors**: non-finite or non-positive `ρ`, `P` (including an initial vacuum side `ρ = 0`),
///   non-finite `u`, or `γ ≤ 1` give `NonPhysicalInput`; no convergence within `max_iter` steps
///   (or a non-finite result, e.g. overflow) gives `NoConvergence` (its `residual` is never NaN).
///   Never NaN.
/// * **Symmetry**: every formula is per side or a sum/difference of the two sides' terms, so
///   mirrored input gives bit-identical `P*` and exactly negated `u*`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exact {
    /// Relative tolerance on `P*` (default 1e-10; the effective value is `max(tol, 4ε_T)`).
    /// Answers are within half of it of the root, up to round-off.
    pub tol: f64,
    /// Maximum number of Newton steps (default 40; typical use 0–6). Closed-form answers (vacuum,
    /// two rarefactions) and fourth-order starts that meet the tolerance need none and succeed
    /// even with `max_iter = 0`.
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

/// Largest `|P/P_K − 1|` at which the wave curves are evaluated by their 9-term series: the
/// truncation of `(1+d)^z − 1` is below `d⁹/(10(1−d)) ≤ 0.03 ε` relative, that of `(1+t)^(−1/2)`
/// (`t ≤ d`) below `0.19 t⁹ ≤ 0.05 ε`.
const WEAK: f64 = 1.0 / 64.0;
/// Largest `|ν|` (relative pressure change along the rarefaction curves) for the series of
/// `(1+e)^(1/z) − 1` (9 terms, `|e/z| ≤ 1/32`: truncation below 1e-4 ε for every `z ∈ (0, ½)`)
/// and for the fourth-order start (whose error bound holds for `ν ≤ 1/32`).
const SERIES_NU: f64 = 1.0 / 32.0;

/// Binomial coefficients `C(a, k+1)`, `k = 0..9`, so that `(1+e)^a − 1 = e Σ_k c[k] e^k`. The
/// prefix products `C(a, k+1) = a Π_{j=1..k} (a − j)/(j + 1)` are formed as a tree (depth 4).
#[inline(always)]
fn binom9<T: Real>(a: T) -> [T; 9] {
    let r = |j: u32| (a - T::c(j as f64)) * T::c(1.0 / (j + 1) as f64);
    let (r1, r2, r3, r4, r5, r6, r7, r8) = (r(1), r(2), r(3), r(4), r(5), r(6), r(7), r(8));
    let p12 = r1 * r2;
    let p14 = p12 * (r3 * r4);
    let p56 = r5 * r6;
    let a2 = a * p12;
    let a4 = a * p14;
    let a6 = a4 * p56;
    [
        a,
        a * r1,
        a2,
        a2 * r3,
        a4,
        a4 * r5,
        a6,
        a6 * r7,
        a6 * (r7 * r8),
    ]
}

/// Taylor coefficients of `(1 + t)^(−1/2)` (exact binary fractions).
const INV_SQRT: [f64; 9] = [
    1.0,
    -0.5,
    0.375,
    -0.3125,
    0.2734375,
    -0.24609375,
    0.2255859375,
    -0.20947265625,
    0.196380615234375,
];

/// `x^y` for strong waves, kept off the fast path (a call clobbers every vector register).
#[cold]
#[inline(never)]
fn pow_cold<T: Real>(x: T, y: T) -> T {
    x.powf(y)
}

/// γ-dependent constants of the pressure function.
struct Gas<T> {
    gm1: T,
    z: T,
    /// `τ = 1 − z = (γ+1)/(2γ)`.
    tau: T,
    /// `C(z, k+1)`: `(1+d)^z − 1 = d Σ_k m[k] d^k`.
    m: [T; 9],
    inv_sqrt: [T; 9],
    weak: T,
}

/// Per-side constants of the pressure function.
#[derive(Clone, Copy)]
struct Side<T> {
    p: T,
    /// `1/P_K`.
    inv_p: T,
    rho: T,
    /// `2 c_K/(γ−1)`.
    f_rare: T,
    /// `I_K = 1/(ρ_K c_K)`, the slope of both wave curves at `P_K`.
    inv_imp: T,
}

impl<T: Real> Side<T> {
    /// `(A_K, B_K) = (2/((γ+1)ρ_K), (γ−1)/(γ+1) P_K)` (strong shocks only).
    #[inline(always)]
    fn ab(&self, g: &Gas<T>) -> (T, T) {
        let gp1 = g.gm1 + T::c(2.0);
        ((T::c(2.0) / gp1) / self.rho, (g.gm1 / gp1) * self.p)
    }

    /// `(f_K(P), f_K'(P), f_K''(P))`. Weak waves by series in `d = P/P_K − 1`: a shock as
    /// `f_K = (P − P_K) I_K (1+t)^(−1/2)`, `f_K' = I_K (1+t)^(−3/2) (1 + t/2)`,
    /// `f_K'' = −(τ/P_K) I_K (1+t)^(−5/2) (1 + t/4)`, `t = τd` (`P + B_K = P_K(1+t)/τ`); a
    /// rarefaction as `f_K = 2c_K/(γ−1) ((1+d)^z − 1)`, `f_K' = I_K (1+d)^z/(1+d)`,
    /// `f_K'' = −τ f_K'/P`. Strong waves by the formulas of [`Exact`], one `sqrt` or `powf`
    /// (shock: `f_K'' = (q/s)(¾(P − P_K)/s − 1)`, `s = P + B_K`, `q = sqrt(A_K/s)`).
    #[inline(always)]
    fn f(&self, p: T, g: &Gas<T>) -> (T, T, T) {
        let one = T::one();
        let dp = p - self.p;
        let d = dp * self.inv_p;
        if p > self.p {
            if d <= g.weak {
                let t = d * g.tau;
                let s1 = poly9(t, &g.inv_sqrt);
                let q = self.inv_imp * s1;
                let q3 = q * (s1 * s1);
                let d2 = -(g.tau * self.inv_p) * (q3 * (s1 * s1)) * (one + T::c(0.25) * t);
                (dp * q, q3 * (one + T::c(0.5) * t), d2)
            } else {
                let (a, b) = self.ab(g);
                let inv = one / (p + b);
                let q = (a * inv).sqrt();
                let d2 = (q * inv) * (T::c(0.75) * dp * inv - one);
                (dp * q, q * (one - T::c(0.5) * dp * inv), d2)
            }
        } else if d >= -g.weak {
            let inv_x = one / (one + d);
            let m = d * poly9(d, &g.m);
            let d1 = (self.inv_imp * inv_x) * (one + m);
            (self.f_rare * m, d1, -(g.tau * self.inv_p) * inv_x * d1)
        } else {
            let x = p / self.p;
            let rz = pow_cold(x, g.z);
            let d1 = self.inv_imp * rz / x;
            (self.f_rare * (rz - one), d1, -g.tau * d1 / p)
        }
    }
}

/// The checks of `super::check_input`, with fewer instructions: positivity by comparisons
/// (false for NaN), finiteness of all seven inputs at once by a scaled sum (each term is at most
/// MAX/8, so the sum is infinite or NaN only if an input is).
#[inline(always)]
pub(super) fn check_input_fast<T: Real>(
    l: &State<T>,
    r: &State<T>,
    gamma: T,
) -> Result<(), RiemannFailure> {
    let (zero, one) = (T::zero(), T::one());
    let q = T::c(0.125);
    let positive = (l.rho > zero) & (l.p > zero) & (r.rho > zero) & (r.p > zero) & (gamma > one);
    let sum = ((q * l.rho + q * l.p) + (q * r.rho + q * r.p))
        + ((q * l.u.abs() + q * r.u.abs()) + q * gamma);
    if positive & (sum < T::c(f64::INFINITY)) {
        Ok(())
    } else {
        Err(RiemannFailure::NonPhysicalInput)
    }
}

impl Exact {
    /// Solves and also returns the number of Newton steps used (0 for vacuum generation, the
    /// closed forms and a fourth-order start that meets the tolerance).
    #[inline]
    pub fn solve_counted<T: Real>(
        &self,
        l: &State<T>,
        r: &State<T>,
        gamma: T,
    ) -> Result<(Star<T>, u32), RiemannFailure> {
        let (zero, one, half) = (T::zero(), T::one(), T::c(0.5));
        check_input_fast(l, r, gamma)?;
        let gm1 = gamma - one;
        let z = gm1 / (gamma + gamma);
        let two_gm1 = (one + one) / gm1;
        let side = |s: &State<T>| {
            let gp = gamma * s.p;
            let c = (gp / s.rho).sqrt();
            let side = Side {
                p: s.p,
                inv_p: one / s.p,
                rho: s.rho,
                f_rare: two_gm1 * c,
                inv_imp: c * (one / gp), // 1/(ρc) = c/(γP), without overflow in ρc²
            };
            (side, c)
        };
        let ((sl, cl), (sr, cr)) = (side(l), side(r));
        let du = r.u - l.u;

        // Vacuum generation: the two rarefactions cannot meet.
        if two_gm1 * (cl + cr) <= du {
            let u = half * ((l.u + two_gm1 * cl) + (r.u - two_gm1 * cr));
            return Ok((Star { p: zero, u }, 0));
        }

        let tau = one - z;
        let gas = Gas {
            gm1,
            z,
            tau,
            m: binom9(z),
            inv_sqrt: INV_SQRT.map(T::c),
            weak: T::c(WEAK),
        };
        // Sides by pressure ("lo" has P_min). Every expression below is a per-side term of the
        // same form for either side, or a sum or difference of the two sides' terms; with equal
        // pressures the roles swap under mirroring, and the terms coincide exactly (x = 1,
        // x^z − 1 = 0, P_max/P_min − 1 = 0), so the result stays mirror-symmetric bit for bit.
        let (lo, hi) = if l.p < r.p { (&sl, &sr) } else { (&sr, &sl) };
        let (pmin, pmax) = (lo.p, hi.p);
        // f(P_min): the P_max side is a rarefaction there; m = x^z − 1, x = P_min/P_max.
        let d_hi = (pmin - pmax) * hi.inv_p; // x − 1
        let weak_hi = d_hi >= -gas.weak;
        let (m_hi, xz) = if weak_hi {
            let m = d_hi * poly9(d_hi, &gas.m);
            (m, one + m)
        } else {
            let xz = pow_cold(pmin / pmax, z);
            (xz - one, xz)
        };
        let f_hi = hi.f_rare * m_hi;
        let f_min = f_hi + du;
        // (f_R − f_L) from the two sides' values.
        let lr = |f_lo: T, f_hi: T| if l.p < r.p { f_hi - f_lo } else { f_lo - f_hi };
        if f_min == zero {
            let u = half * (l.u + r.u) + half * lr(zero, f_hi);
            return Ok((Star { p: pmin, u }, 0));
        }
        let inv_z = gamma * two_gm1;
        if f_min > zero {
            // Two rarefactions, P* ≤ P_min (Toro Eq. 4.46): P* = P_min g^(1/z).
            let (c_lo, c_hi) = if l.p < r.p { (cl, cr) } else { (cr, cl) };
            let num = (cl + cr) - half * gm1 * du; // > 0: vacuum was excluded
            if weak_hi {
                let g = num / (c_hi * xz + c_lo);
                let e = g - one;
                if inv_z * e >= -T::c(SERIES_NU) {
                    let p = pmin + pmin * (e * poly9(e, &binom9(inv_z)));
                    // f_K(P*) = 2c_K/(γ−1) (x_K^z g − 1), x_lo = 1.
                    let u =
                        half * (l.u + r.u) + half * lr(lo.f_rare * e, hi.f_rare * (e + g * m_hi));
                    if u.is_finite() {
                        return Ok((Star { p, u }, 0));
                    }
                }
            }
            // As P_max w^(1/z), w = g x^z.
            let w = num / (c_hi + c_lo / xz);
            let p = pmax * pow_cold(w, inv_z);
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

        // At least one shock, P* > P_min. f'(P_min) = Σ_K I_K x_K^(z−1) (x_lo = 1; for the P_max
        // side x^(z−1) = x^z (1 + Δ), Δ = P_max/P_min − 1) and ν = −f(P_min)/(P_min f'(P_min)).
        let delta = (pmax - pmin) * lo.inv_p;
        let df_hi = hi.inv_imp * xz * (one + delta);
        let inv_f1a = one / ((df_hi + lo.inv_imp) * pmin);
        let nu = -f_min * inv_f1a;
        let eps = T::eps();
        let tol = T::c(self.tol).max(T::c(4.0) * eps);
        // Newton start: the third-order (Chebyshev) step from P_min, where f'' = −τ f'/P_min.
        let mut p0 = pmin + pmin * nu * (one + half * tau * nu);
        if nu > zero && nu <= T::c(SERIES_NU) {
            // Fourth-order start. In η = P/P_min − 1 and units of P_min f'(P_min),
            //   f = −ν + R(η) + Σ_K v_K x_K² (c₃ s_K³ + E_K),  R(η) = ((1+η)^z − 1)/z,
            // v_K = I_K/f'(P_min) (Σ v_K ≤ 1), s_K = (η − Δ_K)₊ (Δ_K = P_K/P_min − 1, 0 for the
            // P_min side), |E_K| ≤ s_K⁴/16. R(η_R) = ν at η_R = (1+zν)^(1/z) − 1 = Σ b_k ν^k,
            // b_k = Π_{j<k}(1 − jz)/k!, to O(ν⁵/120). The corrected η = η_R − c₃ Σ v_K x_K² s_K³
            // leaves |f| ≤ (1/16 + |c₃|)(1+ν)⁴ν⁴ + O(ν⁵) ≤ ν⁴/8 (|c₃| ≤ 1/24, ν ≤ 1/32); the cubes
            // are evaluated at s = ν + b₂ν², an O(ν⁵) change.
            let b2 = half * tau;
            let b3 = b2 * (one - z - z) * T::c(1.0 / 3.0);
            let b4 = b3 * (one - T::c(3.0) * z) * T::c(0.25);
            let eta_r = nu + nu * nu * (b2 + nu * (b3 + nu * b4));
            let c3 = tau * (T::c(5.0) * tau - T::c(4.0)) * T::c(1.0 / 24.0);
            let s = nu + b2 * nu * nu;
            let s_hi = if s > delta { s - delta } else { zero };
            let x = one + d_hi;
            // Per side c₃ I_K x_K² s_K³ (the P_min side has x = 1 and s_K = s).
            let ex_lo = (c3 * lo.inv_imp) * (s * s * s);
            let ex_hi = (c3 * hi.inv_imp * (x * x)) * (s_hi * s_hi * s_hi);
            let dc = pmin * (ex_lo + ex_hi) * inv_f1a;
            let eta = eta_r - dc;
            let nu2 = nu * nu;
            if nu2 * nu2 <= T::c(4.0) * tol {
                // f_K(P*) = [f_K(P_min) + P_min f_K'(P_min) ν] + P_min [c₃ I_K x_K² s_K³ − f_K'(P_min) dc]
                // (error O(ν⁴) in units of P_min f_K'(P_min) ≤ c_K/γ).
                let g = pmin * nu;
                let first = lr(lo.inv_imp * g, f_hi + df_hi * g);
                let second = lr(
                    pmin * (ex_lo - lo.inv_imp * dc),
                    pmin * (ex_hi - df_hi * dc),
                );
                let u = half * (l.u + r.u) + half * (first + second);
                if u.is_finite() {
                    let p = pmin + pmin * eta;
                    return Ok((Star { p, u }, 0));
                }
            }
            p0 = pmin + pmin * eta;
        }
        if !(p0 > pmin && p0.is_finite()) {
            // Toro §9.5.1 (Q_user = 2): PVRS, or the two-shock value.
            let ppv =
                (half * (l.p + r.p) - T::c(0.125) * du * (l.rho + r.rho) * (cl + cr)).max(pmin);
            p0 = if pmax <= pmin + pmin && ppv <= pmax {
                ppv
            } else {
                let ((al, bl), (ar, br)) = (sl.ab(&gas), sr.ab(&gas));
                let gl = (al / (ppv + bl)).sqrt();
                let gr = (ar / (ppv + br)).sqrt();
                (gl * l.p + gr * r.p - du) / (gl + gr)
            };
        }

        let sqrt_tol = tol.sqrt();
        let tiny = T::c(8.0) * eps;
        let mut p = if p0 > pmin { p0 } else { pmin }; // also catches a NaN guess
        // Rarefaction f_K = 2c_K/(γ−1)(x^z − 1) carries round-off relative to 2c_K/(γ−1).
        let rare_scale = sl.f_rare + sr.f_rare;
        let mut residual = f64::INFINITY;
        for it in 1..=self.max_iter {
            let (fl, dfl, ddfl) = sl.f(p, &gas);
            let (fr, dfr, ddfr) = sr.f(p, &gas);
            let f = fl + fr + du;
            let inv_df = one / (dfl + dfr);
            let p_newton = p - f * inv_df;
            let p_new = p_newton.max(pmin);
            let dp = p_new - p;
            // Quadratic test on an unfloored step (error ≤ ½(δ/min)² P*), CHA test, round-off.
            let quadratic = p_newton >= pmin && dp.abs() <= sqrt_tol * p.min(p_new);
            if quadratic
                || (dp + dp).abs() <= tol * (p + p_new)
                || f.abs() <= tiny * (fl.abs() + fr.abs() + du.abs() + rare_scale)
            {
                // After the quadratic test f(P_new) = ½ f''(ξ) δ² ≤ 0: add the next Newton step
                // estimated from f'' at P, −½ f'' δ²/f'. Like the error it corrects it lies between
                // 0 and the bound ½(δ/min)² P* (|f''| ≤ f'/P), and it leaves O(δ³/P²).
                let step = if quadratic {
                    -(half * (ddfl + ddfr) * (dp * dp)) * inv_df
                } else {
                    zero
                };
                let h = dp + step;
                let hh = half * (h * h);
                let u = half * (l.u + r.u)
                    + half * ((fr + dfr * h + ddfr * hh) - (fl + dfl * h + ddfl * hh));
                let p_out = p_new + step;
                if p_out.is_finite() && u.is_finite() {
                    return Ok((Star { p: p_out, u }, it));
                }
                // f'' overflowed (extreme input): first order.
                let u = half * (l.u + r.u) + half * ((fr + dfr * dp) - (fl + dfl * dp));
                if p_new.is_finite() && u.is_finite() {
                    return Ok((Star { p: p_new, u }, it));
                }
                residual = ((dp + dp).abs() / (p + p_new)).to_f64();
                break;
            }
            p = p_new;
            residual = ((dp + dp).abs() / (p + p - dp)).to_f64();
        }
        Err(RiemannFailure::NoConvergence {
            iterations: self.max_iter,
            residual: if residual.is_nan() {
                f64::INFINITY
            } else {
                residual
            },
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
