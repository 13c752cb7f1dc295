//! Exact (iterative) Riemann solver, Toro (2009) ch. 4.

use super::{RiemannFailure, RiemannSolver, Star, StarLanes, State, StateLanes};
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

/// γ-dependent constants of the pressure function, and the tolerance.
struct Gas<T> {
    gamma: T,
    gm1: T,
    z: T,
    /// `τ = 1 − z = (γ+1)/(2γ)`.
    tau: T,
    /// `2/(γ−1)`.
    two_gm1: T,
    /// `1/z = 2γ/(γ−1)`.
    inv_z: T,
    /// `C(z, k+1)`: `(1+d)^z − 1 = d Σ_k m[k] d^k`.
    m: [T; 9],
    /// `C(1/z, k+1)`: `(1+e)^(1/z) − 1 = e Σ_k m_inv[k] e^k`.
    m_inv: [T; 9],
    inv_sqrt: [T; 9],
    weak: T,
    /// `tol_T = max(tol, 4ε_T)`.
    tol: T,
}

impl<T: Real> Gas<T> {
    #[inline(always)]
    fn new(gamma: T, tol: f64) -> Self {
        let one = T::one();
        let gm1 = gamma - one;
        let z = gm1 / (gamma + gamma);
        let two_gm1 = (one + one) / gm1;
        let inv_z = gamma * two_gm1;
        Gas {
            gamma,
            gm1,
            z,
            tau: one - z,
            two_gm1,
            inv_z,
            m: binom9(z),
            m_inv: binom9(inv_z),
            inv_sqrt: INV_SQRT.map(T::c),
            weak: T::c(WEAK),
            tol: T::c(tol).max(T::c(4.0) * T::eps()),
        }
    }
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
    /// The constants of side `s`, and its sound speed.
    #[inline(always)]
    fn new(s: &State<T>, g: &Gas<T>) -> (Self, T) {
        let one = T::one();
        let gp = g.gamma * s.p;
        let c = (gp / s.rho).sqrt();
        let side = Side {
            p: s.p,
            inv_p: one / s.p,
            rho: s.rho,
            f_rare: g.two_gm1 * c,
            inv_imp: c * (one / gp), // 1/(ρc) = c/(γP), without overflow in ρc²
        };
        (side, c)
    }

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

/// The checks of `super::check_input`, with fewer instructions and no branch: positivity by
/// comparisons (false for NaN), finiteness of all seven inputs at once by a scaled sum (each
/// term is at most MAX/8, so the sum is infinite or NaN only if an input is).
#[inline(always)]
pub(super) fn input_ok<T: Real>(l: &State<T>, r: &State<T>, gamma: T) -> bool {
    let (zero, one) = (T::zero(), T::one());
    let q = T::c(0.125);
    let positive = (l.rho > zero) & (l.p > zero) & (r.rho > zero) & (r.p > zero) & (gamma > one);
    let sum = ((q * l.rho + q * l.p) + (q * r.rho + q * r.p))
        + ((q * l.u.abs() + q * r.u.abs()) + q * gamma);
    positive & (sum < T::c(f64::INFINITY))
}

/// [`input_ok`] as a `Result`.
#[inline(always)]
pub(super) fn check_input_fast<T: Real>(
    l: &State<T>,
    r: &State<T>,
    gamma: T,
) -> Result<(), RiemannFailure> {
    if input_ok(l, r, gamma) {
        Ok(())
    } else {
        Err(RiemannFailure::NonPhysicalInput)
    }
}

/// The two sides ordered by pressure ("lo" has `P_min`) and the pressure function at `P_min`,
/// where the `P_max` side is a rarefaction: `f_hi = 2c/(γ−1) (x^z − 1)`, `x = P_min/P_max`,
/// `f(P_min) = f_hi + Δu`. `x^z − 1` is taken from its series; [`Waves::strong_hi`] replaces it
/// by `powf` where the `P_max` side is not weak.
///
/// Every expression on these values is a per-side term of the same form for either side, or a
/// sum or difference of the two sides' terms; with equal pressures the roles swap under
/// mirroring, and the terms coincide exactly (x = 1, x^z − 1 = 0, P_max/P_min − 1 = 0), so the
/// result stays mirror-symmetric bit for bit.
#[derive(Clone, Copy)]
struct Waves<T> {
    sl: Side<T>,
    sr: Side<T>,
    cl: T,
    cr: T,
    du: T,
    /// `P_L < P_R`: the left side is the `P_min` side.
    left_low: bool,
    lo: Side<T>,
    hi: Side<T>,
    /// `x − 1`.
    d_hi: T,
    /// `|x − 1| ≤ 1/64`: the series holds.
    weak_hi: bool,
    /// `x^z − 1` and `x^z`.
    m_hi: T,
    xz: T,
    f_hi: T,
    f_min: T,
}

impl<T: Real> Waves<T> {
    #[inline(always)]
    fn new(l: &State<T>, r: &State<T>, g: &Gas<T>) -> Self {
        let ((sl, cl), (sr, cr)) = (Side::new(l, g), Side::new(r, g));
        let du = r.u - l.u;
        let left_low = l.p < r.p;
        let (lo, hi) = if left_low { (sl, sr) } else { (sr, sl) };
        let d_hi = (lo.p - hi.p) * hi.inv_p;
        let m_hi = d_hi * poly9(d_hi, &g.m);
        let f_hi = hi.f_rare * m_hi;
        Waves {
            sl,
            sr,
            cl,
            cr,
            du,
            left_low,
            lo,
            hi,
            d_hi,
            weak_hi: d_hi >= -g.weak,
            m_hi,
            xz: T::one() + m_hi,
            f_hi,
            f_min: f_hi + du,
        }
    }

    /// `x^z` by `powf` (a `P_max` side that is not weak).
    fn strong_hi(&mut self, g: &Gas<T>) {
        self.xz = pow_cold(self.lo.p / self.hi.p, g.z);
        self.m_hi = self.xz - T::one();
        self.f_hi = self.hi.f_rare * self.m_hi;
        self.f_min = self.f_hi + self.du;
    }

    /// `f_R − f_L` from the `P_min` side's and the `P_max` side's values.
    #[inline(always)]
    fn lr(&self, f_lo: T, f_hi: T) -> T {
        if self.left_low {
            f_hi - f_lo
        } else {
            f_lo - f_hi
        }
    }

    /// `½(u_L + u_R) + ½ (f_R − f_L)`.
    #[inline(always)]
    fn u_star(&self, l: &State<T>, r: &State<T>, f_lo: T, f_hi: T) -> T {
        let half = T::c(0.5);
        half * (l.u + r.u) + half * self.lr(f_lo, f_hi)
    }

    /// Two rarefactions (`f(P_min) > 0`, Toro Eq. 4.46): `P* = P_min g^(1/z)` with
    /// `g = n/(c_max x^z + c_min)`, `n = c_L + c_R − ½(γ−1)Δu` (> 0 without vacuum); returns
    /// `(n, c_min, c_max)`.
    #[inline(always)]
    fn rarefaction_terms(&self, g: &Gas<T>) -> (T, T, T) {
        let (c_lo, c_hi) = if self.left_low {
            (self.cl, self.cr)
        } else {
            (self.cr, self.cl)
        };
        let num = (self.cl + self.cr) - T::c(0.5) * g.gm1 * self.du;
        (num, c_lo, c_hi)
    }

    /// Two rarefactions with a weak `P_max` side: `P* = P_min (1 + e Σ_k m_inv[k] e^k)`,
    /// `e = g − 1`, and `u*` from `f_K(P*) = 2c_K/(γ−1) (x_K^z g − 1)` (`x_lo = 1`); valid where
    /// the flag is set (`e/z ≥ −1/32`, `u*` finite).
    #[inline(always)]
    fn rarefactions_series(&self, l: &State<T>, r: &State<T>, g: &Gas<T>) -> (T, T, bool) {
        let (num, c_lo, c_hi) = self.rarefaction_terms(g);
        let gg = num / (c_hi * self.xz + c_lo);
        let e = gg - T::one();
        let pmin = self.lo.p;
        let p = pmin + pmin * (e * poly9(e, &g.m_inv));
        let u = self.u_star(
            l,
            r,
            self.lo.f_rare * e,
            self.hi.f_rare * (e + gg * self.m_hi),
        );
        let ok = (g.inv_z * e >= -T::c(SERIES_NU)) & u.is_finite();
        (p, u, ok)
    }

    /// At least one shock (`f(P_min) < 0`): ν = −f(P_min)/(P_min f'(P_min)) and the
    /// fourth-order start.
    ///
    /// `f'(P_min) = Σ_K I_K x_K^(z−1)` (`x_lo = 1`; for the `P_max` side `x^(z−1) = x^z (1 + Δ)`,
    /// `Δ = P_max/P_min − 1`). In `η = P/P_min − 1` and units of `P_min f'(P_min)`,
    /// `f = −ν + R(η) + Σ_K v_K x_K² (c₃ s_K³ + E_K)`, `R(η) = ((1+η)^z − 1)/z`,
    /// `v_K = I_K/f'(P_min)` (`Σ v_K ≤ 1`), `s_K = (η − Δ_K)₊` (`Δ_K = P_K/P_min − 1`, 0 for the
    /// `P_min` side), `|E_K| ≤ s_K⁴/16`. `R(η_R) = ν` at `η_R = (1+zν)^(1/z) − 1 = Σ b_k ν^k`,
    /// `b_k = Π_{j<k}(1 − jz)/k!`, to `O(ν⁵/120)`. The corrected `η = η_R − c₃ Σ v_K x_K² s_K³`
    /// leaves `|f| ≤ (1/16 + |c₃|)(1+ν)⁴ν⁴ + O(ν⁵) ≤ ν⁴/8` (`|c₃| ≤ 1/24`, `ν ≤ 1/32`); the
    /// cubes are evaluated at `s = ν + b₂ν²`, an `O(ν⁵)` change. `u*` from
    /// `f_K(P*) = [f_K(P_min) + P_min f_K'(P_min) ν] + P_min [c₃ I_K x_K² s_K³ − f_K'(P_min) dc]`
    /// (error `O(ν⁴)` in units of `P_min f_K'(P_min) ≤ c_K/γ`).
    #[inline(always)]
    fn shock_start(&self, l: &State<T>, r: &State<T>, g: &Gas<T>) -> ShockStart<T> {
        let (zero, one, half) = (T::zero(), T::one(), T::c(0.5));
        let (lo, hi, z, tau) = (&self.lo, &self.hi, g.z, g.tau);
        let (pmin, pmax) = (lo.p, hi.p);
        let delta = (pmax - pmin) * lo.inv_p;
        let df_hi = hi.inv_imp * self.xz * (one + delta);
        let inv_f1a = one / ((df_hi + lo.inv_imp) * pmin);
        let nu = -self.f_min * inv_f1a;
        let b2 = half * tau;
        let b3 = b2 * (one - z - z) * T::c(1.0 / 3.0);
        let b4 = b3 * (one - T::c(3.0) * z) * T::c(0.25);
        let eta_r = nu + nu * nu * (b2 + nu * (b3 + nu * b4));
        let c3 = tau * (T::c(5.0) * tau - T::c(4.0)) * T::c(1.0 / 24.0);
        let s = nu + b2 * nu * nu;
        let s_hi = if s > delta { s - delta } else { zero };
        let x = one + self.d_hi;
        // Per side c₃ I_K x_K² s_K³ (the P_min side has x = 1 and s_K = s).
        let ex_lo = (c3 * lo.inv_imp) * (s * s * s);
        let ex_hi = (c3 * hi.inv_imp * (x * x)) * (s_hi * s_hi * s_hi);
        let dc = pmin * (ex_lo + ex_hi) * inv_f1a;
        let eta = eta_r - dc;
        let gg = pmin * nu;
        let first = self.lr(lo.inv_imp * gg, self.f_hi + df_hi * gg);
        let second = self.lr(
            pmin * (ex_lo - lo.inv_imp * dc),
            pmin * (ex_hi - df_hi * dc),
        );
        let u = half * (l.u + r.u) + half * (first + second);
        let start = (nu > zero) & (nu <= T::c(SERIES_NU));
        let nu2 = nu * nu;
        ShockStart {
            nu,
            eta,
            u,
            start,
            direct: start & (nu2 * nu2 <= T::c(4.0) * g.tol) & u.is_finite(),
        }
    }
}

/// What [`Waves::shock_start`] gives.
struct ShockStart<T> {
    nu: T,
    /// `P/P_min − 1` of the fourth-order start.
    eta: T,
    /// `u*` at the start.
    u: T,
    /// `0 < ν ≤ 1/32`: the fourth-order start holds.
    start: bool,
    /// The start meets the tolerance (`ν⁴ ≤ 4 tol_T`) and `u*` is finite: it is the answer.
    direct: bool,
}

/// The answers that need no Newton step, without a branch, so that a loop over lanes compiles
/// to vector instructions: `f(P_min) = 0`, two rarefactions by the series, at least one shock by
/// the fourth-order start. `(P*, u*, true)` bit for bit as [`Exact::solve_counted`] gives them
/// on those paths; `false` where the input is not physical, where vacuum forms, where the
/// `P_max` side is not weak (`|P_min/P_max − 1| > 1/64`) or where the path does not meet the
/// tolerance.
#[inline(always)]
fn direct<T: Real>(l: &State<T>, r: &State<T>, g: &Gas<T>) -> (T, T, bool) {
    let zero = T::zero();
    let w = Waves::new(l, r, g);
    let vacuum = g.two_gm1 * (w.cl + w.cr) <= w.du;
    let (p_rare, u_rare, ok_rare) = w.rarefactions_series(l, r, g);
    let shock = w.shock_start(l, r, g);
    let pmin = w.lo.p;
    let (p, u) = if w.f_min > zero {
        (p_rare, u_rare)
    } else if w.f_min < zero {
        (pmin + pmin * shock.eta, shock.u)
    } else {
        (pmin, w.u_star(l, r, zero, w.f_hi))
    };
    let path = (w.f_min == zero) | ((w.f_min > zero) & ok_rare) | ((w.f_min < zero) & shock.direct);
    let ok = input_ok(l, r, g.gamma) & !vacuum & w.weak_hi & path;
    (p, u, ok)
}

/// [`direct`] for every lane; `answered` marks the lanes it answers.
#[inline(always)]
fn direct_lanes<T: Real, const N: usize>(
    left: &StateLanes<T, N>,
    right: &StateLanes<T, N>,
    g: &Gas<T>,
    out: &mut StarLanes<T, N>,
    answered: &mut [bool; N],
) {
    for (k, answered) in answered.iter_mut().enumerate() {
        let (p, u, ok) = direct(&left.lane(k), &right.lane(k), g);
        out.p[k] = p;
        out.u[k] = u;
        *answered = ok;
    }
}

/// [`direct_lanes`] compiled for AVX2 (four `f64` or eight `f32` lanes per instruction), chosen
/// at run time. The same operations in the same order as the baseline code (Rust contracts no
/// multiply-add into an FMA), so the same answers bit for bit.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn direct_lanes_avx2<T: Real, const N: usize>(
    left: &StateLanes<T, N>,
    right: &StateLanes<T, N>,
    g: &Gas<T>,
    out: &mut StarLanes<T, N>,
    answered: &mut [bool; N],
) {
    direct_lanes(left, right, g, out, answered)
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
        check_input_fast(l, r, gamma)?;
        self.solve_in(l, r, &Gas::new(gamma, self.tol))
    }

    /// [`Exact::solve_counted`] after the input check, with the constants of γ formed.
    fn solve_in<T: Real>(
        &self,
        l: &State<T>,
        r: &State<T>,
        g: &Gas<T>,
    ) -> Result<(Star<T>, u32), RiemannFailure> {
        let (zero, one, half) = (T::zero(), T::one(), T::c(0.5));
        let mut w = Waves::new(l, r, g);
        let (du, two_gm1) = (w.du, g.two_gm1);

        // Vacuum generation: the two rarefactions cannot meet.
        if two_gm1 * (w.cl + w.cr) <= du {
            let u = half * ((l.u + two_gm1 * w.cl) + (r.u - two_gm1 * w.cr));
            return Ok((Star { p: zero, u }, 0));
        }
        if !w.weak_hi {
            w.strong_hi(g);
        }
        let (pmin, pmax) = (w.lo.p, w.hi.p);
        if w.f_min == zero {
            let u = w.u_star(l, r, zero, w.f_hi);
            return Ok((Star { p: pmin, u }, 0));
        }
        if w.f_min > zero {
            // Two rarefactions, P* ≤ P_min (Toro Eq. 4.46): P* = P_min g^(1/z).
            if w.weak_hi {
                let (p, u, ok) = w.rarefactions_series(l, r, g);
                if ok {
                    return Ok((Star { p, u }, 0));
                }
            }
            // As P_max v^(1/z), v = g x^z.
            let (num, c_lo, c_hi) = w.rarefaction_terms(g);
            let v = num / (c_hi + c_lo / w.xz);
            let p = pmax * pow_cold(v, g.inv_z);
            let u = w.u_star(
                l,
                r,
                w.lo.f_rare * (v / w.xz - one),
                w.hi.f_rare * (v - one),
            );
            return if p.is_finite() && u.is_finite() && p > zero {
                Ok((Star { p, u }, 0))
            } else {
                Err(RiemannFailure::NoConvergence {
                    iterations: 0,
                    residual: f64::INFINITY,
                })
            };
        }

        // At least one shock, P* > P_min: Newton from the fourth-order start where it holds,
        // from the third-order (Chebyshev) step from P_min (f'' = −τ f'/P_min there) otherwise.
        let start = w.shock_start(l, r, g);
        if start.direct {
            return Ok((
                Star {
                    p: pmin + pmin * start.eta,
                    u: start.u,
                },
                0,
            ));
        }
        let nu = start.nu;
        let mut p0 = if start.start {
            pmin + pmin * start.eta
        } else {
            pmin + pmin * nu * (one + half * g.tau * nu)
        };
        let (sl, sr, cl, cr) = (&w.sl, &w.sr, w.cl, w.cr);
        if !(p0 > pmin && p0.is_finite()) {
            // Toro §9.5.1 (Q_user = 2): PVRS, or the two-shock value.
            let ppv =
                (half * (l.p + r.p) - T::c(0.125) * du * (l.rho + r.rho) * (cl + cr)).max(pmin);
            p0 = if pmax <= pmin + pmin && ppv <= pmax {
                ppv
            } else {
                let ((al, bl), (ar, br)) = (sl.ab(g), sr.ab(g));
                let gl = (al / (ppv + bl)).sqrt();
                let gr = (ar / (ppv + br)).sqrt();
                (gl * l.p + gr * r.p - du) / (gl + gr)
            };
        }

        let tol = g.tol;
        let sqrt_tol = tol.sqrt();
        let tiny = T::c(8.0) * T::eps();
        let mut p = if p0 > pmin { p0 } else { pmin }; // also catches a NaN guess
        // Rarefaction f_K = 2c_K/(γ−1)(x^z − 1) carries round-off relative to 2c_K/(γ−1).
        let rare_scale = sl.f_rare + sr.f_rare;
        let mut residual = f64::INFINITY;
        for it in 1..=self.max_iter {
            let (fl, dfl, ddfl) = sl.f(p, g);
            let (fr, dfr, ddfr) = sr.f(p, g);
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

    /// The answers that need no Newton step (closed forms, fourth-order starts) for all lanes
    /// at once and without a branch, then [`Exact::solve_counted`] for the lanes they do not
    /// answer. Bit for bit the answers of `solve`.
    #[inline]
    fn solve_lanes<const N: usize>(
        &self,
        left: &StateLanes<T, N>,
        right: &StateLanes<T, N>,
        gamma: T,
        out: &mut StarLanes<T, N>,
    ) -> Result<(), (usize, RiemannFailure)> {
        let g = Gas::new(gamma, self.tol);
        let mut answered = [false; N];
        crate::real::avx2_or_portable!(
            // SAFETY: the CPU has AVX2, the only feature `direct_lanes_avx2` enables.
            unsafe { direct_lanes_avx2(left, right, &g, out, &mut answered) },
            direct_lanes(left, right, &g, out, &mut answered),
        );
        // The other lanes by the scalar path, with the batch's constants of γ.
        super::solve_unanswered(left, right, &answered, out, |l, r| {
            check_input_fast(l, r, gamma)?;
            self.solve_in(l, r, &g).map(|(s, _)| s)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pseudo-random batches (weak, moderate and strong waves, some vacuum and non-physical
    /// lanes): the AVX2 copy of [`direct_lanes`] gives the portable one's answers bit for bit.
    #[test]
    fn avx2_lanes_answer_as_the_portable_ones() {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            let mut unit = crate::real::uniform_draws(0x2545_f491_4f6c_dd1d_u64);
            let mut answered_total = 0;
            for batch in 0..4000 {
                let g = Gas::<f64>::new(1.05 + 1.95 * unit(), 1e-10);
                let spread = [1e-4, 1e-2, 0.3, 3.0][batch % 4];
                let (mut l, mut r) = (StateLanes::<f64, 8>::default(), StateLanes::default());
                for k in 0..8 {
                    let p = 10f64.powf(4.0 * unit() - 2.0);
                    let side = |x: f64, y: f64, z: f64| State {
                        rho: 10f64.powf(4.0 * x - 2.0),
                        p: p * (1.0 + spread * (y - 0.5)).max(1e-3),
                        u: spread * (z - 0.5),
                    };
                    l.set(k, &side(unit(), unit(), unit()));
                    r.set(k, &side(unit(), unit(), unit()));
                }
                if batch % 16 == 0 {
                    l.p[3] = -1.0;
                }
                let (mut out, mut out2) = (StarLanes::default(), StarLanes::default());
                let (mut a, mut a2) = ([false; 8], [false; 8]);
                direct_lanes(&l, &r, &g, &mut out, &mut a);
                // SAFETY: the CPU has AVX2.
                unsafe { direct_lanes_avx2(&l, &r, &g, &mut out2, &mut a2) };
                assert_eq!(a, a2, "batch {batch}");
                for k in (0..8).filter(|&k| a[k]) {
                    assert_eq!(out.p[k].to_bits(), out2.p[k].to_bits(), "batch {batch}");
                    assert_eq!(out.u[k].to_bits(), out2.u[k].to_bits(), "batch {batch}");
                }
                answered_total += a.iter().filter(|&&x| x).count();
            }
            // The weak batches are answered without a Newton step.
            assert!(answered_total > 4000 * 8 / 5, "{answered_total}");
        }
    }
}
