//! The complete self-similar exact solution, for shock-tube reference profiles and error norms.

use super::{Exact, RiemannFailure, Star, State};
use crate::Real;

/// The exact solution `W(ξ)`, `ξ = (x − x₀)/t`, of a Riemann problem (Toro 2009 §4.5, and §4.6
/// for generated vacuum).
///
/// Construction solves for the star state with [`Exact::default`] and precomputes the star
/// densities and wave speeds; [`sample`](Self::sample) is then branch-only plus, inside a fan, two
/// `powf`. Star densities: behind a shock `ρ*_K = ρ_K (P*/P_K + G)/(G P*/P_K + 1)`,
/// `G = (γ−1)/(γ+1)`; behind a rarefaction `ρ*_K = ρ_K (P*/P_K)^(1/γ)`. Shock speeds
/// `S_L = u_L − c_L Q`, `S_R = u_R + c_R Q`, `Q = sqrt((γ+1)/(2γ) P*/P_K + (γ−1)/(2γ))`.
/// Rarefaction head/tail `u_L − c_L`, `u* − c*_L` (left) and `u_R + c_R`, `u* + c*_R` (right);
/// inside the left fan `u = 2/(γ+1)(c_L + (γ−1)/2 u_L + ξ)`, `c = 2/(γ+1)(c_L + (γ−1)/2 (u_L − ξ))`,
/// `ρ = ρ_L (c/c_L)^(2/(γ−1))`, `P = P_L (c/c_L)^(2γ/(γ−1))` (mirror for the right fan).
///
/// Generated vacuum (`P* = 0`): the left fan ends at `u_L + 2c_L/(γ−1)`, the right fan starts at
/// `u_R − 2c_R/(γ−1)`, and in between [`sample`](Self::sample) returns `ρ = 0`, `P = 0`, `u = ξ`
/// (the velocity is undefined in vacuum; `ξ` is the limit of both fronts).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactSolution<T> {
    left: State<T>,
    right: State<T>,
    gamma: T,
    star: Star<T>,
    cl: T,
    cr: T,
    /// Star densities left and right of the contact (0 for vacuum).
    rho_sl: T,
    rho_sr: T,
    /// Outer edge of the left wave (shock speed or rarefaction head), inner edge (tail; equal to
    /// the outer one for a shock); same for the right wave.
    sl_head: T,
    sl_tail: T,
    sr_head: T,
    sr_tail: T,
    vacuum: bool,
}

impl<T: Real> ExactSolution<T> {
    /// Solves the Riemann problem exactly; fails as [`Exact`] does. The failure converts into
    /// [`crate::Error::RiemannProblem`] (`?` in a function returning [`crate::Result`]).
    pub fn new(left: State<T>, right: State<T>, gamma: T) -> Result<Self, RiemannFailure> {
        let star = Exact::default().solve_counted(&left, &right, gamma)?.0;
        let one = T::one();
        let cl = (gamma * left.p / left.rho).sqrt();
        let cr = (gamma * right.p / right.rho).sqrt();
        let g = (gamma - one) / (gamma + one);
        let qa = (gamma + one) / (gamma + gamma);
        let qb = (gamma - one) / (gamma + gamma);
        let two_gm1 = (one + one) / (gamma - one);
        let vacuum = star.p <= T::zero();
        // One side's wave: (ρ*, outer edge, inner edge) with `sign` = −1 left, +1 right.
        let wave = |s: &State<T>, c: T, sign: T| {
            if vacuum {
                (T::zero(), s.u + sign * c, s.u - sign * two_gm1 * c)
            } else if star.p > s.p {
                let x = star.p / s.p;
                let speed = s.u + sign * c * (qa * x + qb).sqrt();
                (s.rho * (x + g) / (g * x + one), speed, speed)
            } else {
                let x = star.p / s.p;
                let c_star = c * x.powf(qb);
                (
                    s.rho * x.powf(one / gamma),
                    s.u + sign * c,
                    star.u + sign * c_star,
                )
            }
        };
        let (rho_sl, sl_head, sl_tail) = wave(&left, cl, -one);
        let (rho_sr, sr_head, sr_tail) = wave(&right, cr, one);
        Ok(ExactSolution {
            left,
            right,
            gamma,
            star,
            cl,
            cr,
            rho_sl,
            rho_sr,
            sl_head,
            sl_tail,
            sr_head,
            sr_tail,
            vacuum,
        })
    }

    /// The star state `(P*, u*)`; `P* = 0` and the mean front speed for generated vacuum.
    pub fn star(&self) -> Star<T> {
        self.star
    }

    /// The left and right wave edges `[(outer, inner); 2]` in units of `ξ`: shock speed twice, or
    /// rarefaction head then tail (for vacuum the tail is the vacuum front).
    pub fn wave_speeds(&self) -> [(T, T); 2] {
        [(self.sl_head, self.sl_tail), (self.sr_head, self.sr_tail)]
    }

    /// `(ρ, P, u)` at `ξ = (x − x₀)/t`, for every wave configuration including generated vacuum.
    pub fn sample(&self, xi: T) -> State<T> {
        let zero = T::zero();
        let one = T::one();
        let gamma = self.gamma;
        let k = (one + one) / (gamma + one);
        let hm = T::c(0.5) * (gamma - one);
        let contact = if self.vacuum {
            xi < self.sl_tail
        } else {
            xi <= self.star.u
        };
        if contact {
            let (s, c) = (&self.left, self.cl);
            if xi <= self.sl_head {
                *s
            } else if xi >= self.sl_tail {
                if self.vacuum {
                    State {
                        rho: zero,
                        p: zero,
                        u: xi,
                    }
                } else {
                    State {
                        rho: self.rho_sl,
                        p: self.star.p,
                        u: self.star.u,
                    }
                }
            } else {
                let cf = (k * (c + hm * (s.u - xi))).max(zero) / c;
                fan(s, cf, k * (c + hm * s.u + xi), gamma)
            }
        } else {
            let (s, c) = (&self.right, self.cr);
            if xi >= self.sr_head {
                *s
            } else if xi <= self.sr_tail {
                if self.vacuum {
                    State {
                        rho: zero,
                        p: zero,
                        u: xi,
                    }
                } else {
                    State {
                        rho: self.rho_sr,
                        p: self.star.p,
                        u: self.star.u,
                    }
                }
            } else {
                let cf = (k * (c - hm * (s.u - xi))).max(zero) / c;
                fan(s, cf, k * (-c + hm * s.u + xi), gamma)
            }
        }
    }
}

/// State inside a rarefaction fan with `c/c_K = cf` and velocity `u`.
#[inline]
fn fan<T: Real>(s: &State<T>, cf: T, u: T, gamma: T) -> State<T> {
    let e = (T::one() + T::one()) / (gamma - T::one());
    let rho = s.rho * cf.powf(e);
    State {
        rho,
        p: s.p * cf.powf(e * gamma),
        u,
    }
}
