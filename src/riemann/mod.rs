//! One-dimensional Riemann solvers for the GSPH pair interaction.
//!
//! # Convention
//!
//! For a pair (i, j) the Riemann problem lies on the line from j to i (`e_ij = (x_i − x_j)/r`):
//! the **left** state is particle j, the **right** state particle i, and `u` are the normal
//! velocities `v·e_ij`. The approach speed is `u_L − u_R`. Swapping the particles swaps and
//! negates the states, leaves `P*` unchanged and negates `u*`; every solver here does this
//! **bit for bit** (the expressions are grouped so that IEEE rounding is symmetric), which keeps
//! GSPH pair forces exactly antisymmetric. Ideal gas, `c = sqrt(γP/ρ)`.
//!
//! # Solvers
//!
//! | solver | method | cost (see bench) |
//! |---|---|---|
//! | [`Exact`] | Newton on `f_L(P) + f_R(P) + Δu = 0`, Toro ch. 4, tol 1e-10 | weak waves: closed form or a fourth-order start, 0–2 Newton steps, series instead of `powf` for `|P/P_K − 1| ≤ 1/64`; strong waves: `powf` per rarefaction evaluation |
//! | [`Adaptive`] | Toro §9.5.1 with a wave-strength test: the linearised (PVRS) answer where `|P_pv − P_K| ≤ 0.1 P_K` on both sides, [`Exact`] otherwise | weak waves: 2 `sqrt`, 1 division; otherwise that of [`Exact`] |
//! | [`VanLeer`] | two-shock, Lagrangian Newton (van Leer 1979; I02), ≤ 6 steps, tol 1e-6 | `sqrt` only |
//! | [`Hllc`] | HLLC contact speed and star pressure, PVRS wave speeds (Toro §10.5.2) | `sqrt` only |
//! | [`Acoustic`] | linearised, impedance-weighted PVRS | 2 `sqrt`, 1 division |
//!
//! Equations, tolerances and floors are on each type. Shared rules:
//! * Input with non-finite or non-positive `ρ` or `P`, non-finite `u`, or `γ ≤ 1` (or NaN) is
//!   rejected with [`RiemannFailure::NonPhysicalInput`]. A side that is already vacuum (`ρ = 0`)
//!   is such an input: SPH particles always carry mass.
//! * Approximate solvers floor `P* ≥ 0` and never divide by `P*`; they cannot fail otherwise.
//! * [`Exact`] answers vacuum generation, `2(c_L + c_R)/(γ−1) ≤ u_R − u_L`, with `P* = 0` and
//!   `u* = ½[(u_L + 2c_L/(γ−1)) + (u_R − 2c_R/(γ−1))]`, the mean of the two vacuum-front speeds,
//!   and reports non-convergence as [`RiemannFailure::NoConvergence`]. Results are always finite.
//!
//! # Accuracy of the approximate solvers (measured)
//!
//! Relative errors `|P* − P*_exact|/P*_exact` and `|u* − u*_exact|/s`, with the velocity scale
//! `s = |u*_exact|` or, for the symmetric 123 problem where `u*_exact = 0`, `s = c_L`; γ = 1.4,
//! states `(ρ, u, P)`. Produced (and guarded) by the test `riemann::error_table`.
//!
//! | problem: `(ρ, u, P)_L`, `(ρ, u, P)_R` | exact `P*`, `u*` | van Leer `P*` | `u*` | HLLC `P*` | `u*` | acoustic `P*` | `u*` |
//! |---|---|---|---|---|---|---|---|
//! | Sod: (1, 0, 1), (0.125, 0, 0.1) | 0.30313, 0.92745 | 4.08e-4 | 4.15e-4 | 0.187 | 0.313 | 0.372 | 0.262 |
//! | Toro 2, "123": (1, −2, 0.4), (1, 2, 0.4) | 0.00189, 0 | 1 (P* = 0) | 0 | 1 (P* = 0) | 0 | 1 (P* = 0) | 0 |
//! | Toro 3, blast left: (1, 0, 1000), (1, 0, 0.01) | 460.894, 19.5975 | 1.41e-3 | 7.06e-4 | 0.142 | 0.176 | 0.993 | 0.359 |
//! | Toro 4, blast right: (1, 0, 0.01), (1, 0, 100) | 46.0950, −6.19633 | 1.41e-3 | 7.06e-4 | 0.142 | 0.176 | 0.978 | 0.350 |
//! | Toro 5, colliding: (5.99924, 19.5975, 460.894), (5.99242, −6.19633, 46.0950) | 1691.64, 8.68975 | < 1e-15 | < 1e-15 | 0.243 | 0.0985 | 0.686 | 1.13 |
//! | strong rarefaction: (1, 0, 1), (1, 3, 1) | 0.129, 1.5 | 0.0700 | 0 | 1 (P* = 0) | 0 | 1 (P* = 0) | 0 |
//!
//! Van Leer is exact for two shocks and its errors come from rarefactions only (its two-shock
//! curve is too steep: the 123 problem collapses to `P* = 0`). HLLC and acoustic are one-step
//! linearisations; both underestimate `P*` in all these problems (acoustic is a strict lower
//! bound: the tangents of the concave wave curves lie above them). The velocity errors vanish
//! where symmetry fixes `u*`.
//!
//! For weak waves (wave strength `ε = max_K |P* − P_K|/P_K < 0.1`) all three agree with
//! [`Exact`] to `O(ε²)`: the shock and rarefaction curves share value, slope and curvature at
//! `P_K`, and the linearised solvers are exact to first order. Measured worst coefficients
//! `|ΔP*|/(ε² P*)`, `|Δu*|/(ε² (P_L/C_L + P_R/C_R))` over random weak pairs with density ratios
//! up to 10⁶ and γ ∈ [1.05, 3]: acoustic 0.52, 0.13; HLLC 0.52, 0.13; van Leer 0.0018, 0.0008
//! (tests `riemann::approximate_solvers_agree_on_weak_waves`, `riemann::weak_wave_error_coefficients`).
//!
//! [`ExactSolution`] samples the complete self-similar solution (all wave patterns, including
//! generated vacuum) for shock-tube reference profiles.

mod acoustic;
mod adaptive;
mod exact;
mod hllc;
mod sample;
mod van_leer;

pub use acoustic::Acoustic;
pub use adaptive::Adaptive;
pub use exact::Exact;
pub use hllc::Hllc;
pub use sample::ExactSolution;
pub use van_leer::VanLeer;

use crate::Real;

/// One side of a 1-D Riemann problem along the pair line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State<T> {
    /// Density.
    pub rho: T,
    /// Pressure.
    pub p: T,
    /// Velocity along the pair line (`v·e_ij`).
    pub u: T,
}

/// Star region values `P*`, `u*` (the contact pressure and speed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Star<T> {
    /// Star pressure `P*` (≥ 0).
    pub p: T,
    /// Contact speed `u*`.
    pub u: T,
}

/// Why a solve failed (the crate's error type adds particle, step and time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RiemannFailure {
    /// `ρ` or `P` non-finite or ≤ 0, `u` non-finite, or `γ ≤ 1`.
    NonPhysicalInput,
    /// The exact solver did not meet its tolerance; `residual` is the last relative pressure
    /// change `2|ΔP|/(P_new + P_old)` (infinite if no step was taken).
    NoConvergence {
        /// Newton steps taken.
        iterations: u32,
        /// Last relative pressure change.
        residual: f64,
    },
}

impl std::fmt::Display for RiemannFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RiemannFailure::NonPhysicalInput => {
                write!(
                    f,
                    "non-physical Riemann input (density or pressure not finite and positive)"
                )
            }
            RiemannFailure::NoConvergence {
                iterations,
                residual,
            } => write!(
                f,
                "Riemann solver did not converge in {iterations} iterations \
                 (last relative pressure change {residual:e})"
            ),
        }
    }
}

impl std::error::Error for RiemannFailure {}

/// `N` one-sided states, lane `k` the `k`-th problem (structure of arrays, so that a loop over
/// lanes reads whole vectors).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateLanes<T, const N: usize> {
    pub rho: [T; N],
    pub p: [T; N],
    pub u: [T; N],
}

impl<T: Real, const N: usize> Default for StateLanes<T, N> {
    fn default() -> Self {
        StateLanes {
            rho: [T::zero(); N],
            p: [T::zero(); N],
            u: [T::zero(); N],
        }
    }
}

impl<T: Real, const N: usize> StateLanes<T, N> {
    /// The state of lane `k`.
    #[inline(always)]
    pub fn lane(&self, k: usize) -> State<T> {
        State {
            rho: self.rho[k],
            p: self.p[k],
            u: self.u[k],
        }
    }

    /// Sets lane `k`.
    #[inline(always)]
    pub fn set(&mut self, k: usize, s: &State<T>) {
        self.rho[k] = s.rho;
        self.p[k] = s.p;
        self.u[k] = s.u;
    }
}

/// `N` star states, lane by lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StarLanes<T, const N: usize> {
    pub p: [T; N],
    pub u: [T; N],
}

impl<T: Real, const N: usize> Default for StarLanes<T, N> {
    fn default() -> Self {
        StarLanes {
            p: [T::zero(); N],
            u: [T::zero(); N],
        }
    }
}

/// A 1-D Riemann solver returning the star state for `(left = j, right = i, γ)`.
///
/// A new solver implements [`RiemannSolver::name`] and [`RiemannSolver::solve`];
/// [`RiemannSolver::solve_lanes`], which the GSPH force loop calls, solves lane by lane unless
/// the solver has a faster way for a batch.
pub trait RiemannSolver<T: Real>: Copy + Send + Sync + 'static {
    /// Short name for logs and output headers.
    fn name(&self) -> &'static str;
    /// The star state; see the module documentation for conventions and failure cases.
    fn solve(&self, left: &State<T>, right: &State<T>, gamma: T)
    -> Result<Star<T>, RiemannFailure>;
    /// `N` problems at once: lane `k` of `out` gets the answer of `solve` for lane `k` of
    /// `left` and `right`, bit for bit. On failure: the first failing lane and why (`out` is
    /// then unspecified).
    #[inline]
    fn solve_lanes<const N: usize>(
        &self,
        left: &StateLanes<T, N>,
        right: &StateLanes<T, N>,
        gamma: T,
        out: &mut StarLanes<T, N>,
    ) -> Result<(), (usize, RiemannFailure)> {
        solve_unanswered(left, right, &[false; N], out, |l, r| {
            self.solve(l, r, gamma)
        })
    }
}

/// `solve` for the lanes not `answered`, in lane order: the first failure ends it.
#[inline(always)]
fn solve_unanswered<T: Real, const N: usize>(
    left: &StateLanes<T, N>,
    right: &StateLanes<T, N>,
    answered: &[bool; N],
    out: &mut StarLanes<T, N>,
    solve: impl Fn(&State<T>, &State<T>) -> Result<Star<T>, RiemannFailure>,
) -> Result<(), (usize, RiemannFailure)> {
    for (k, _) in answered.iter().enumerate().filter(|(_, a)| !**a) {
        let s = solve(&left.lane(k), &right.lane(k));
        let s = s.map_err(|failure| (k, failure))?;
        out.p[k] = s.p;
        out.u[k] = s.u;
    }
    Ok(())
}

/// Rejects anything but finite positive `ρ`, `P`, finite `u` and `γ > 1`.
#[inline(always)]
fn check_input<T: Real>(l: &State<T>, r: &State<T>, gamma: T) -> Result<(), RiemannFailure> {
    let ok = |s: &State<T>| {
        s.rho > T::zero()
            && s.p > T::zero()
            && s.rho.is_finite()
            && s.p.is_finite()
            && s.u.is_finite()
    };
    if ok(l) && ok(r) && gamma > T::one() && gamma.is_finite() {
        Ok(())
    } else {
        Err(RiemannFailure::NonPhysicalInput)
    }
}
