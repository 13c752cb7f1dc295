//! Shock tubes: a Riemann problem between two uniform states, in 1-D, 2-D or 3-D, with its
//! exact solution and L1 errors.
//!
//! x ∈ [−0.5, 0.5] with the interface at x = 0; the ends are mirror walls (or open, see
//! [`ShockTube::with_ends`]); in 2-D and 3-D the transverse axes are periodic. Each side is a
//! lattice; the denser side (density ρ_d, the other ρ_t) has spacing Δ on every axis, the other
//! f_a Δ on axis a, where the integers f_a are the balanced factors of F = round(ρ_d/ρ_t),
//! largest along the tube (F = 8 in 2-D: 4Δ × 2Δ). The masses are m_K = ρ_K V_K / N_K
//! (V_K the volume, N_K the particle count of side K): equal on both sides when ρ_d/ρ_t is an
//! integer (in 1-D, up to the rounding of the counts N_d ≈ (ρ_d/ρ_t) N_t). The initial smoothing
//! lengths are h = η (m/ρ)^{1/D}. As long as no wave reaches an end, the exact solution of the
//! Riemann problem (Toro 2009 §4.2–4.6, [`ExactSolution`]) is the exact solution of the tube
//! along x, at ξ = x/t.

use nalgebra::SVector;

use crate::domain::{Boundary, Domain};
use crate::eos::IdealGas;
use crate::error::{Error, Result};
use crate::particles::{ParticleInit, Particles};
use crate::real::Real;
use crate::riemann::{ExactSolution, State};
use crate::scene::Scene;

/// A shock tube: the left and right states (x < 0, x > 0), γ, the boundary at the ends, and the
/// exact solution. [`ShockTube::scene`] lays it out as particles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShockTube {
    left: State<f64>,
    right: State<f64>,
    gamma: f64,
    ends: Boundary,
    exact: ExactSolution<f64>,
}

/// L1 errors of density, velocity (along the tube) and pressure: the mean over particles of
/// |q_i − q_exact(x_i, t)|.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct L1 {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
}

/// `(ρ, u, P)` in Toro's order.
const fn toro_state(rho: f64, u: f64, p: f64) -> State<f64> {
    State { rho, p, u }
}

/// Toro (2009) Table 4.1: the (left, right) states of tests 1–5, γ = 1.4.
const TORO: [(State<f64>, State<f64>); 5] = [
    (toro_state(1.0, 0.0, 1.0), toro_state(0.125, 0.0, 0.1)),
    (toro_state(1.0, -2.0, 0.4), toro_state(1.0, 2.0, 0.4)),
    (toro_state(1.0, 0.0, 1000.0), toro_state(1.0, 0.0, 0.01)),
    (toro_state(1.0, 0.0, 0.01), toro_state(1.0, 0.0, 100.0)),
    (
        toro_state(5.99924, 19.5975, 460.894),
        toro_state(5.99242, -6.19633, 46.0950),
    ),
];

impl ShockTube {
    /// The tube between `left` (x < 0) and `right` (x > 0) with ratio of specific heats `gamma`,
    /// mirror walls at the ends. States the exact solver rejects (ρ or P not finite and positive,
    /// u not finite, γ ≤ 1) are an [`Error::RiemannProblem`].
    pub fn new(left: State<f64>, right: State<f64>, gamma: f64) -> Result<Self> {
        let exact = ExactSolution::new(left, right, gamma)?;
        Ok(Self {
            left,
            right,
            gamma,
            ends: Boundary::Mirror,
            exact,
        })
    }

    /// Sod's tube: (ρ, P, u) = (1, 1, 0) | (0.125, 0.1, 0), γ = 1.4 (Toro's test 1). Until
    /// t ≈ 0.28 no wave reaches a wall.
    pub fn sod() -> Self {
        Self::toro(1).expect("Sod's states are physical")
    }

    /// Toro (2009) Table 4.1, test `k` = 1–5, γ = 1.4: 1 Sod; 2 the 123 problem (two strong
    /// rarefactions, near-vacuum star region); 3 the left half of the blast wave of Woodward and
    /// Colella; 4 its right half; 5 the collision of the shocks of tests 3 and 4. The tests whose
    /// states move (2 and 5) need [`ShockTube::with_ends`]`(Boundary::Open)` to keep walls out of
    /// the solution.
    pub fn toro(k: usize) -> Result<Self> {
        if !(1..=5).contains(&k) {
            return Err(Error::InvalidParameter {
                name: "Toro test",
                value: k as f64,
                reason: "Toro's tests are numbered 1 to 5",
            });
        }
        let (l, r) = TORO[k - 1];
        Self::new(l, r, 1.4)
    }

    /// The same tube with `ends` at x = ±0.5: [`Boundary::Mirror`] (reflecting walls, the
    /// default) or [`Boundary::Open`] (particles may leave; the gas expands into vacuum there, a
    /// disturbance that travels into the gas at the sound speed). A periodic tube would add a second
    /// interface at the ends and is an [`Error::InvalidParameter`].
    pub fn with_ends(mut self, ends: Boundary) -> Result<Self> {
        if ends == Boundary::Periodic {
            return Err(Error::InvalidParameter {
                name: "shock tube ends",
                value: f64::NAN,
                reason: "the ends must be mirror walls or open",
            });
        }
        self.ends = ends;
        Ok(self)
    }

    /// The state for x < 0.
    pub fn left(&self) -> State<f64> {
        self.left
    }

    /// The state for x > 0.
    pub fn right(&self) -> State<f64> {
        self.right
    }

    /// The ratio of specific heats.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// The boundary at the ends.
    pub fn ends(&self) -> Boundary {
        self.ends
    }

    /// The exact solution W(ξ), ξ = x/t.
    pub fn exact(&self) -> &ExactSolution<f64> {
        &self.exact
    }

    /// L1 errors of `particles` against the exact solution at time `t`: [`l1_errors`].
    pub fn l1_errors<T: Real, const D: usize>(&self, particles: &Particles<T, D>, t: f64) -> L1 {
        l1_errors(&self.exact, particles, t)
    }

    /// L1 errors over the particles with `x_lo ≤ x ≤ x_hi`: [`l1_errors_within`].
    pub fn l1_errors_within<T: Real, const D: usize>(
        &self,
        particles: &Particles<T, D>,
        t: f64,
        x_lo: f64,
        x_hi: f64,
    ) -> L1 {
        l1_errors_within(&self.exact, particles, t, x_lo, x_hi)
    }

    /// The tube as particles, about `n` in all, in `D` = 1, 2 or 3 dimensions, with h = η (m/ρ)^{1/D}
    /// for the scheme's `eta`. In 1-D the thinner side has N_t = max(⌊n/(1 + ρ_d/ρ_t)⌋, 2)
    /// particles and the denser N_d = round(N_t ρ_d/ρ_t). In 2-D the dense side has N_x ≈ √(n/1.25)
    /// columns (a multiple of f_0, at least 2 f_0) and N_x⁻¹ n/1.25 rows (a multiple of f_1, at
    /// least 2 f_1); in 3-D N_x ≈ (n/1.25)^{1/3} and N_y = N_z ≈ √(n/(1.25 N_x)) (multiples of
    /// f_0 and of lcm(f_1, f_2)). The strip is N_y Δ wide; `particles.len()` gives the count.
    /// Tag 0 marks the left side, 1 the right.
    pub fn scene<T: Real, const D: usize>(&self, n: usize, eta: f64) -> Result<Scene<T, D>> {
        if !(1..=3).contains(&D) {
            return Err(Error::InvalidParameter {
                name: "dimension",
                value: D as f64,
                reason: "the shock tube is built in 1-D, 2-D or 3-D",
            });
        }
        if n < 18 {
            return Err(Error::InvalidParameter {
                name: "n",
                value: n as f64,
                reason: "need at least 18 particles",
            });
        }
        let (l, r) = (self.left, self.right);
        let left_dense = l.rho >= r.rho;
        let ratio = if left_dense {
            l.rho / r.rho
        } else {
            r.rho / l.rho
        };
        let eos = IdealGas::new(T::c(self.gamma))?;
        // Lattice counts per axis of the dense and the thin side, and the dense spacing Δ.
        let (dense, thin, dx): ([usize; D], [usize; D], f64) = if D == 1 {
            let nt = ((n as f64 / (1.0 + ratio)).floor() as usize).max(2);
            let nd = (ratio * nt as f64).round() as usize;
            ([nd; D], [nt; D], 0.5 / nd as f64)
        } else {
            let f = factors::<D>((ratio.round() as usize).max(1));
            let mut dense = [0; D];
            let nx = if D == 2 {
                ((n as f64 / 1.25) / (f[0] * f[0]) as f64).sqrt().round() as usize
            } else {
                ((n as f64 / 1.25) / (f[0] * f[0] * f[0]) as f64)
                    .cbrt()
                    .round() as usize
            };
            dense[0] = nx.max(2) * f[0];
            let step = if D == 2 { f[1] } else { lcm(f[1], f[2]) };
            let rows = n as f64 / (1.25 * dense[0] as f64);
            let rows = if D == 2 { rows } else { rows.sqrt() };
            let ny = rows.round().max((2 * step) as f64) as usize / step * step;
            for c in dense.iter_mut().skip(1) {
                *c = ny;
            }
            let thin = std::array::from_fn(|a| dense[a] / f[a]);
            (dense, thin, 0.5 / dense[0] as f64)
        };
        let (counts_l, counts_r) = if left_dense {
            (dense, thin)
        } else {
            (thin, dense)
        };
        let mut lo = SVector::<T, D>::zeros();
        let mut hi = SVector::<T, D>::zeros();
        lo[0] = T::c(-0.5);
        hi[0] = T::c(0.5);
        for a in 1..D {
            hi[a] = T::c(dense[a] as f64 * dx);
        }
        let mut bc = [Boundary::Periodic; D];
        bc[0] = self.ends;
        let domain = Domain::new(lo, hi, bc)?;
        let area = domain.volume().to_f64();
        let mut init = ParticleInit {
            x: Vec::new(),
            v: Vec::new(),
            m: Vec::new(),
            u: Vec::new(),
            h: Vec::new(),
        };
        let mut tags = Vec::new();
        for (side, s, counts) in [(0u32, l, counts_l), (1, r, counts_r)] {
            let total: usize = counts.iter().product();
            // Spacing factor of this side on each axis (1 on the dense side).
            let fac: [usize; D] = std::array::from_fn(|a| dense[a] / counts[a]);
            let x0 = if side == 0 { -0.5 } else { 0.0 };
            // Side K holds ρ_K · area/2.
            let m = s.rho * 0.5 * area / total as f64;
            let u = eos.energy(T::c(s.rho), T::c(s.p));
            let h = T::c(eta * (m / s.rho).powf(1.0 / D as f64));
            let mut vel = SVector::<T, D>::zeros();
            vel[0] = T::c(s.u);
            for k in 0..total {
                let mut c = k;
                let mut p = SVector::<T, D>::zeros();
                for a in 0..D {
                    let ka = c % counts[a];
                    c /= counts[a];
                    let along = if D == 1 {
                        // 1-D spacing 0.5/N_K, as in the counts above.
                        (ka as f64 + 0.5) * (0.5 / counts[0] as f64)
                    } else {
                        (ka as f64 + 0.5) * fac[a] as f64 * dx
                    };
                    p[a] = T::c(if a == 0 { x0 + along } else { along });
                }
                init.x.push(p);
                init.v.push(vel);
                init.m.push(T::c(m));
                init.u.push(u);
                init.h.push(h);
                tags.push(side);
            }
        }
        let particles = Particles::new(init)?.with_tags(tags)?;
        Ok(Scene {
            domain,
            eos,
            particles,
        })
    }
}

/// `F` as `D` integer factors, as equal as possible, largest first: the F = f_0 ⋯ f_{D−1} with
/// the smallest f_0/f_{D−1} (8 → [4, 2] in 2-D, [2, 2, 2] in 3-D).
fn factors<const D: usize>(big: usize) -> [usize; D] {
    let mut best = [1; D];
    best[0] = big;
    let mut best_spread = big as f64;
    let mut consider = |f: [usize; D]| {
        let spread = f[0] as f64 / f[D - 1] as f64;
        if spread < best_spread {
            best_spread = spread;
            best = f;
        }
    };
    for a in 1..=big {
        if !big.is_multiple_of(a) {
            continue;
        }
        if D == 2 {
            let b = big / a;
            if a >= b {
                consider(std::array::from_fn(|i| [a, b][i]));
            }
        } else if D == 3 {
            let rest = big / a;
            for b in 1..=rest {
                if rest.is_multiple_of(b) {
                    let c = rest / b;
                    if a >= b && b >= c {
                        consider(std::array::from_fn(|i| [a, b, c][i]));
                    }
                }
            }
        }
    }
    best
}

fn lcm(a: usize, b: usize) -> usize {
    let (mut x, mut y) = (a, b);
    while y != 0 {
        (x, y) = (y, x % y);
    }
    a / x * b
}

/// L1 errors of a particle set against the exact solution at time `t` (interface at x = 0).
pub fn l1_errors<T: Real, const D: usize>(
    exact: &ExactSolution<f64>,
    p: &Particles<T, D>,
    t: f64,
) -> L1 {
    l1_errors_within(exact, p, t, f64::NEG_INFINITY, f64::INFINITY)
}

/// L1 errors over the particles with `x_lo ≤ x ≤ x_hi` (the mean over those particles; NaN if
/// there are none), e.g. to leave out the ends of an open tube, where the gas expands into the
/// vacuum outside and the Riemann problem's solution does not apply.
pub fn l1_errors_within<T: Real, const D: usize>(
    exact: &ExactSolution<f64>,
    p: &Particles<T, D>,
    t: f64,
    x_lo: f64,
    x_hi: f64,
) -> L1 {
    let mut e = L1 {
        rho: 0.0,
        u: 0.0,
        p: 0.0,
    };
    let mut n = 0usize;
    for i in 0..p.len() {
        let x = p.x[i][0].to_f64();
        if !(x >= x_lo && x <= x_hi) {
            continue;
        }
        let s = exact.sample(x / t);
        e.rho += (p.rho[i].to_f64() - s.rho).abs();
        e.u += (p.v[i][0].to_f64() - s.u).abs();
        e.p += (p.p[i].to_f64() - s.p).abs();
        n += 1;
    }
    let n = n as f64;
    L1 {
        rho: e.rho / n,
        u: e.u / n,
        p: e.p / n,
    }
}
