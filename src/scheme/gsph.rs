//! Godunov SPH (Inutsuka 2002) and, as its special case, the simplest GSPH of Cha & Whitworth
//! (2003).
//!
//! Pair (i, j), e = (x_i − x_j)/r, s the coordinate along e from the pair midpoint:
//!
//! dv_i/dt = −Σ_j m_j P*_ij [V²_ij(h_i) ∇_i W(r, σh_i) + V²_ij(h_j) ∇_i W(r, σh_j)]  (Eq. 17)
//! du_i/dt = −Σ_j m_j P*_ij (v*_ij − v_i^{n+½}) · [same bracket]
//!
//! with V²_ij from a [`DensityInterpolant`], P*_ij and v*_ij = u*_ij e from a [`RiemannSolver`]
//! (left state j, right state i) and σ the force-kernel scale: **σ = √2 by default**, I02's
//! derivation (the product of two Gaussians of width h is a Gaussian of width √2 h in x_ij).
//! With the [`Point`] interpolant (V² = 1/ρ², s* = 0) and σ = 1 this is CW03's simplest GSPH.
//!
//! Energy: writing B_ij for the bracket, du_i/dt = −Σ_j m_j P* u* (B_ij·e) − a_i·v_i^{n+½}; with
//! the step of [`crate::Simulation`] (v^{n+1} = v^n + Δt a^n, kinetic change Δt a·v^{n+½}) the
//! total energy changes by −Δt Σ_ij m_i m_j P* u* B_ij·e = 0, since B_ij·e is antisymmetric and
//! P*, u* e symmetric under i ↔ j: energy is conserved to round-off.
//!
//! Second order (I02's time-centred MUSCL-type reconstruction): ρ, P and the normal velocity are
//! reconstructed at the interface s* with limited slopes and traced back over half a step,
//! q_R = q_i + q'_i (s* − Δs/2 + τ_i/2), q_L = q_j + q'_j (s* + Δs/2 − τ_j/2), τ_k = min(c_k Δt, Δs)
//! (the clamp c Δt ≤ Δs). Slopes along e: q'_k = ∇q_k·e, and e·(∇v)_k·e for the velocity; each
//! is limited with a [`Limiter`] acting on δq_k = q'_k Δs against Δq = q_i − q_j. A reconstructed
//! ρ or P that is not positive falls back to the particle value. The optional I02-style
//! constraints zero the velocity slopes when their signs differ and drop the pair to first order
//! when its approach speed exceeds a fraction of min(c_i, c_j).

use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use super::gradients::{Gradients, Wanted};
use super::{Ctx, Derivatives, ForceScheme, courant_step};
use crate::density::{HMode, compute_density};
use crate::domain::Image;
use crate::error::{Error, Result, positive};
use crate::interpolant::{DensityInterpolant, PairLine, Point};
use crate::kernel::Kernel;
use crate::limiter::{Limiter, Minmod};
use crate::neighbours::{EntrySlots, Neighbours, Pair, PairOnce, Positioned};
use crate::particles::Particles;
use crate::real::Real;
use crate::riemann::{RiemannSolver, StarLanes, State, StateLanes};

/// Order of the Riemann states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// The particle values.
    First,
    /// Time-centred, limited linear reconstruction at s*.
    Second,
}

/// Godunov SPH, generic over kernel, density interpolant, Riemann solver and limiter.
#[derive(Clone, Copy, Debug)]
pub struct Gsph<K, I, S, L = Minmod> {
    pub kernel: K,
    pub interpolant: I,
    pub solver: S,
    pub limiter: L,
    pub order: Order,
    /// Force-kernel scale σ: √2 (I02, default) or 1 (CW03).
    pub kernel_scale: f64,
    pub h_mode: HMode,
    /// Courant number on h / v_sig.
    pub courant: f64,
    /// I02-style constraints: `Some(f)` zeroes velocity slopes of opposite sign and uses first
    /// order for pairs approaching faster than f · min(c_i, c_j).
    pub i02_constraints: Option<f64>,
}

impl<K, I, S> Gsph<K, I, S, Minmod> {
    /// I02 GSPH: force kernel at √2 h, minmod limiter, adaptive h with η, Courant number 0.3.
    ///
    /// The default limiter is minmod, which gives the lowest Sod L1(ρ) of the limiters offered
    /// (minmod < van Leer < MC, test `sod::minmod_gives_the_lowest_sod_error_of_the_limiters`);
    /// choose another with [`Gsph::with_limiter`].
    pub fn i02(kernel: K, interpolant: I, solver: S, order: Order, eta: f64) -> Self {
        Self {
            kernel,
            interpolant,
            solver,
            limiter: Minmod,
            order,
            kernel_scale: std::f64::consts::SQRT_2,
            h_mode: HMode::Adaptive {
                eta,
                tol: 1e-6,
                max_iter: 50,
            },
            courant: super::COURANT,
            i02_constraints: None,
        }
    }
}

impl<K, S> Gsph<K, Point, S, Minmod> {
    /// The simplest GSPH of Cha & Whitworth (2003): the SPH momentum form with P* in place of
    /// pressures and viscosity (point interpolant, force kernel at h), first order.
    pub fn cw03(kernel: K, solver: S, eta: f64) -> Self {
        let mut s = Gsph::i02(kernel, Point, solver, Order::First, eta);
        s.kernel_scale = 1.0;
        s
    }
}

impl<K, I, S, L> Gsph<K, I, S, L> {
    /// The same scheme with another slope limiter.
    pub fn with_limiter<L2>(self, limiter: L2) -> Gsph<K, I, S, L2> {
        Gsph {
            kernel: self.kernel,
            interpolant: self.interpolant,
            solver: self.solver,
            limiter,
            order: self.order,
            kernel_scale: self.kernel_scale,
            h_mode: self.h_mode,
            courant: self.courant,
            i02_constraints: self.i02_constraints,
        }
    }
}

/// Workspace: the gradients second order and the cubic interpolant need.
#[derive(Clone, Debug, Default)]
pub struct GsphWorkspace<T: Real, const D: usize> {
    pub gradients: Gradients<T, D>,
    /// Per-entry pair results (P* B / r, P* B u*) of the force loop, so that a pair listed
    /// from both sides is solved once.
    pub pairs: Vec<(T, T)>,
    /// The per-particle inputs of the force loop, packed.
    pub packed: Vec<Packed<T, D>>,
}

/// What the force loop reads of a particle, in one record: a neighbour costs two or three
/// cache lines instead of one per field (measured: the loop is bound by these loads).
#[derive(Clone, Copy, Debug)]
pub struct Packed<T: Real, const D: usize> {
    pub x: SVector<T, D>,
    pub v: SVector<T, D>,
    pub grad_rho: SVector<T, D>,
    pub grad_p: SVector<T, D>,
    pub grad_v: SMatrix<T, D, D>,
    pub m: T,
    pub h: T,
    /// 1/(σ h), σ the force-kernel scale.
    pub inv_h: T,
    pub rho: T,
    pub inv_rho: T,
    pub p: T,
    pub c: T,
}

impl<T: Real, const D: usize> Positioned<T, D> for Packed<T, D> {
    #[inline(always)]
    fn position(&self) -> &SVector<T, D> {
        &self.x
    }
}

/// A reconstructed pair state: slope-limited and traced value, or the particle value when that
/// is not positive (for ρ and P).
#[inline(always)]
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(a > b)` is true for NaN, which must fail the check"
)]
fn traced<T: Real>(q: T, slope: T, offset: T, positive: bool) -> T {
    let r = q + slope * offset;
    if positive && !(r > T::zero()) { q } else { r }
}

impl<T, const D: usize, K, I, S, L> ForceScheme<T, D> for Gsph<K, I, S, L>
where
    T: Real,
    K: Kernel<T>,
    I: DensityInterpolant<T>,
    S: RiemannSolver<T>,
    L: Limiter<T>,
{
    type Workspace = GsphWorkspace<T, D>;

    /// The canonical [`crate::select::SchemeSpec`] name of the scheme (see
    /// [`crate::select`]): family, solver, interpolant, limiter (second order), then the η, σ
    /// and kernel that differ from the family's defaults in `D` dimensions.
    fn name(&self) -> String {
        let parts = crate::select::GsphParts {
            kernel: self.kernel.name(),
            interp: self.interpolant.name(),
            solver: self.solver.name(),
            limiter: self.limiter.name(),
            order: self.order,
            sigma: self.kernel_scale,
            eta: self.h_mode.eta(),
            courant: self.courant,
        };
        crate::select::gsph_name(&parts, D)
    }

    fn eta(&self) -> f64 {
        self.h_mode.eta()
    }

    /// σ, the Courant number and the I02 constraint fraction finite and positive; h mode valid.
    fn validate(&self) -> Result<()> {
        positive("kernel_scale", self.kernel_scale)?;
        positive("courant", self.courant)?;
        if let Some(f) = self.i02_constraints {
            positive("i02_constraints", f)?;
        }
        self.h_mode.validate()
    }

    fn force_reach(&self) -> T {
        self.kernel.support() * T::c(self.kernel_scale)
    }

    fn density(
        &self,
        ctx: &Ctx<'_, T, D>,
        particles: &mut Particles<T, D>,
        nb: &mut Neighbours<T, D>,
        _ws: &mut Self::Workspace,
    ) -> Result<()> {
        compute_density(
            &self.kernel,
            ctx.eos,
            ctx.domain,
            particles,
            nb,
            self.h_mode,
        )
    }

    fn needs_gradients(&self) -> bool {
        self.order == Order::Second || I::NEEDS_SLOPES
    }

    fn gradients(
        &self,
        _ctx: &Ctx<'_, T, D>,
        particles: &Particles<T, D>,
        nb: &Neighbours<T, D>,
        ws: &mut Self::Workspace,
    ) -> Result<()> {
        let second = self.order == Order::Second;
        let wanted = Wanted {
            rho: true,
            p: second,
            v: second,
        };
        ws.gradients.compute(&self.kernel, particles, nb, wanted);
        Ok(())
    }

    fn time_step(
        &self,
        _ctx: &Ctx<'_, T, D>,
        particles: &Particles<T, D>,
        nb: &Neighbours<T, D>,
        _ws: &Self::Workspace,
    ) -> (T, usize) {
        courant_step(T::c(self.courant), particles, nb)
    }

    fn forces(
        &self,
        ctx: &Ctx<'_, T, D>,
        particles: &Particles<T, D>,
        nb: &Neighbours<T, D>,
        ws: &mut Self::Workspace,
        out: &mut Derivatives<T, D>,
    ) -> Result<()> {
        let dt = ctx.dt;
        let half = T::c(0.5);
        let scale = T::c(self.kernel_scale);
        let GsphWorkspace {
            gradients: g,
            pairs,
            packed,
        } = ws;
        let with_gradients = ForceScheme::<T, D>::needs_gradients(self);
        if with_gradients && g.rho.len() != particles.len() {
            return Err(Error::InvalidParameter {
                name: "workspace",
                value: g.rho.len() as f64,
                reason: "the force phase needs the gradient phase first",
            });
        }
        let pt = particles;
        packed.clear();
        packed.extend((0..pt.len()).map(|k| {
            let (grad_rho, grad_p, grad_v) = if with_gradients {
                (g.rho[k], g.p[k], g.v[k])
            } else {
                (SVector::zeros(), SVector::zeros(), SMatrix::zeros())
            };
            Packed {
                x: pt.x[k],
                v: pt.v[k],
                grad_rho,
                grad_p,
                grad_v,
                m: pt.m[k],
                h: pt.h[k],
                inv_h: T::one() / (pt.h[k] * scale),
                rho: pt.rho[k],
                inv_rho: T::one() / pt.rho[k],
                p: pt.p[k],
                c: pt.c[k],
            }
        }));
        let pk = &*packed;
        let step = PairStep {
            gamma: ctx.eos.gamma(),
            dt,
            shock: self.i02_constraints.map(T::c),
        };
        let once = PairOnce::new(nb);

        // Pass 1: the pairs each particle owns, their Riemann problems solved in batches of
        // `LANES` (entries without a term keep the fill, zero).
        let zero = (T::zero(), T::zero());
        nb.try_for_each_entries(pairs, zero, |i, mut slots| -> Result<()> {
            let mut batch = Batch::default();
            for pair in nb.pairs(i, pk) {
                if once.owns(i, &pair)
                    && let Some(problem) = self.pair_problem(&step, i, pk, &pair)
                    && batch.push(pair.entry, pair.j, &problem)
                {
                    batch.solve(&self.solver, step.gamma, i, &mut slots)?;
                }
            }
            batch.solve(&self.solver, step.gamma, i, &mut slots)
        })?;
        // Pass 2: sum every entry, owned or read from the reverse entry (P* B is symmetric,
        // u* changes sign with e).
        let pairs = &*pairs;
        out.a
            .par_iter_mut()
            .zip(out.du.par_iter_mut())
            .enumerate()
            .for_each(|(i, (ai, dui))| {
                let mut acc = SVector::<T, D>::zeros();
                let mut work = T::zero();
                for pair in nb.pairs(i, pk) {
                    let ((f_r, fu), mirrored) = once.result(i, &pair, pairs);
                    let fu = if mirrored { -fu } else { fu };
                    if f_r == T::zero() {
                        continue;
                    }
                    let m_j = pk[pair.j].m;
                    acc -= pair.xij * (m_j * f_r);
                    work -= m_j * fu;
                }
                *ai = acc;
                let v_half = pk[i].v + acc * (half * dt);
                *dui = work - acc.dot(&v_half);
            });
        Ok(())
    }
}

/// The per-step constants of the pair term.
#[derive(Clone, Copy, Debug)]
struct PairStep<T> {
    gamma: T,
    dt: T,
    /// The I02 constraint fraction f, if on.
    shock: Option<T>,
}

/// A pair up to its Riemann problem: the states along e = x_ij / r (left = j, right = i), the
/// kernel bracket B_ij and 1/r.
#[derive(Clone, Copy, Debug)]
struct PairProblem<T> {
    left: State<T>,
    right: State<T>,
    bracket: T,
    inv_r: T,
}

/// Lanes of the batched Riemann solves of the force loop.
const LANES: usize = 8;

/// Owned pairs of one particle whose Riemann problems are solved together
/// ([`RiemannSolver::solve_lanes`]), with what their terms need after the solve.
#[derive(Clone, Copy, Debug)]
struct Batch<T: Real> {
    len: usize,
    left: StateLanes<T, LANES>,
    right: StateLanes<T, LANES>,
    bracket: [T; LANES],
    inv_r: [T; LANES],
    entry: [usize; LANES],
    j: [usize; LANES],
}

impl<T: Real> Default for Batch<T> {
    fn default() -> Self {
        Batch {
            len: 0,
            left: StateLanes::default(),
            right: StateLanes::default(),
            bracket: [T::zero(); LANES],
            inv_r: [T::zero(); LANES],
            entry: [0; LANES],
            j: [0; LANES],
        }
    }
}

impl<T: Real> Batch<T> {
    /// Adds the problem of entry `entry` (neighbour j); true when the batch is full.
    #[inline(always)]
    fn push(&mut self, entry: usize, j: usize, problem: &PairProblem<T>) -> bool {
        let k = self.len;
        self.left.set(k, &problem.left);
        self.right.set(k, &problem.right);
        self.bracket[k] = problem.bracket;
        self.inv_r[k] = problem.inv_r;
        self.entry[k] = entry;
        self.j[k] = j;
        self.len += 1;
        self.len == LANES
    }

    /// Solves the batch (empty lanes repeat the first problem) and writes each entry's term
    /// (P* B / r, P* B u*), then empties the batch.
    #[inline(always)]
    fn solve<S: RiemannSolver<T>>(
        &mut self,
        solver: &S,
        gamma: T,
        i: usize,
        slots: &mut EntrySlots<'_, (T, T)>,
    ) -> Result<()> {
        let n = self.len;
        if n == 0 {
            return Ok(());
        }
        for k in n..LANES {
            self.left.set(k, &self.left.lane(0));
            self.right.set(k, &self.right.lane(0));
            self.j[k] = self.j[0];
        }
        let mut star = StarLanes::default();
        solver
            .solve_lanes(&self.left, &self.right, gamma, &mut star)
            .map_err(|(k, failure)| Error::Riemann {
                i,
                j: self.j[k],
                failure,
                when: None,
            })?;
        for k in 0..n {
            let f = star.p[k] * self.bracket[k];
            slots[self.entry[k]] = (f * self.inv_r[k], f * star.u[k]);
        }
        self.len = 0;
        Ok(())
    }
}

impl<K, I, S, L> Gsph<K, I, S, L> {
    /// The Riemann problem of particle i's entry `pair` (neighbour b = pk[j] seen through the
    /// pair's image), whose solution P*, u* gives the pair term (P*_ij B_ij / r, P*_ij B_ij u*_ij)
    /// with B_ij = V²_ij(h_i) W'(r, σh_i) + V²_ij(h_j) W'(r, σh_j): the pair adds
    /// −m_j (P* B / r) x_ij to dv_i/dt and −m_j P* B u* to the work. `None` for r = 0 or when
    /// both kernels vanish. The problem lies along e = x_ij / r between j (left) and i (right),
    /// with the states of [`reconstruct`] at second order.
    #[inline(always)]
    fn pair_problem<T: Real, const D: usize>(
        &self,
        step: &PairStep<T>,
        i: usize,
        pk: &[Packed<T, D>],
        pair: &Pair<'_, T, D>,
    ) -> Option<PairProblem<T>>
    where
        K: Kernel<T>,
        I: DensityInterpolant<T>,
        S: RiemannSolver<T>,
        L: Limiter<T>,
    {
        let (j, im, r) = (pair.j, pair.image, pair.r);
        let (a, b) = (&pk[i], &pk[j]);
        if r <= T::zero() {
            return None;
        }
        let (dwi, dwj) = self.kernel.dw_dr_pair_inv_h::<D>(r, a.inv_h, b.inv_h);
        if dwi == T::zero() && dwj == T::zero() {
            return None;
        }
        let second = self.order == Order::Second;
        let inv_r = T::one() / r;
        let e = pair.xij * inv_r;
        let (vol_i, vol_j) = (a.inv_rho, b.inv_rho);
        let grad_rho = if I::NEEDS_SLOPES || second {
            (a.grad_rho.dot(&e), im.vector(&b.grad_rho).dot(&e))
        } else {
            (T::zero(), T::zero())
        };
        let line = PairLine {
            v_i: vol_i,
            v_j: vol_j,
            dv_i: -grad_rho.0 * vol_i * vol_i,
            dv_j: -grad_rho.1 * vol_j * vol_j,
            r,
        };
        let vols = self.interpolant.volumes(&line, a.h, b.h);
        let u_r = a.v.dot(&e);
        let u_l = im.vector(&b.v).dot(&e);
        let mut states = (
            State {
                rho: b.rho,
                p: b.p,
                u: u_l,
            },
            State {
                rho: a.rho,
                p: a.p,
                u: u_r,
            },
        );
        let first_only = match step.shock {
            Some(f) => u_l - u_r > f * a.c.min(b.c),
            None => false,
        };
        if second && !first_only {
            let slopes = PairSlopes {
                e,
                r,
                inv_r,
                s_star: vols.s_star,
                grad_rho,
            };
            states = reconstruct(
                &self.limiter,
                step.dt,
                step.shock.is_some(),
                a,
                b,
                im,
                &slopes,
                states,
            );
        }
        let (left, right) = states;
        Some(PairProblem {
            left,
            right,
            bracket: vols.v2_i * dwi + vols.v2_j * dwj,
            inv_r,
        })
    }
}

/// The pair geometry the reconstruction reads: e = x_ij / r, r, 1/r, the interface s* from
/// the pair midpoint towards i, and the density slopes along e (∇ρ_i·e, ∇ρ_j·e).
#[derive(Clone, Copy, Debug)]
struct PairSlopes<T: Real, const D: usize> {
    e: SVector<T, D>,
    r: T,
    inv_r: T,
    s_star: T,
    grad_rho: (T, T),
}

/// I02's second-order, limited, time-centred Riemann states (left = j, right = i) from the
/// first-order ones: for q = ρ, P and the normal velocity u,
/// q_R = q_i + q'_i (s* − Δs/2 + τ_i/2), q_L = q_j + q'_j (s* + Δs/2 − τ_j/2),
/// τ_k = min(c_k Δt, Δs), Δs = r, with the slopes q'_k (∇q_k·e, and e·(∇v)_k·e for u) limited
/// by `limiter` acting on q'_k Δs against Δq = q_i − q_j. A traced ρ or P that is not positive
/// falls back to the particle value. With `zero_opposite_slopes` (the I02 constraints) velocity
/// slopes of opposite sign are zeroed.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn reconstruct<T: Real, const D: usize, L: Limiter<T>>(
    limiter: &L,
    dt: T,
    zero_opposite_slopes: bool,
    a: &Packed<T, D>,
    b: &Packed<T, D>,
    im: &Image<T, D>,
    g: &PairSlopes<T, D>,
    (mut left, mut right): (State<T>, State<T>),
) -> (State<T>, State<T>) {
    let half = T::c(0.5);
    let (e, r, inv_r) = (&g.e, g.r, g.inv_r);
    let (u_l, u_r) = (left.u, right.u);
    let tau_i = (a.c * dt).min(r);
    let tau_j = (b.c * dt).min(r);
    let off_r = g.s_star - half * r + half * tau_i;
    let off_l = g.s_star + half * r - half * tau_j;
    let lim = |dq: T, gi: T, gj: T| {
        (
            limiter.limit(dq, gi * r) * inv_r,
            limiter.limit(dq, gj * r) * inv_r,
        )
    };
    let (grho_i, grho_j) = g.grad_rho;
    let (si, sj) = lim(a.rho - b.rho, grho_i, grho_j);
    right.rho = traced(a.rho, si, off_r, true);
    left.rho = traced(b.rho, sj, off_l, true);
    let (gpi, gpj) = (a.grad_p.dot(e), im.vector(&b.grad_p).dot(e));
    let (si, sj) = lim(a.p - b.p, gpi, gpj);
    right.p = traced(a.p, si, off_r, true);
    left.p = traced(b.p, sj, off_l, true);
    let gui = e.dot(&(a.grad_v * e));
    let guj = e.dot(&(im.tensor(&b.grad_v) * e));
    let (mut si, mut sj) = lim(u_r - u_l, gui, guj);
    if zero_opposite_slopes && si * sj < T::zero() {
        si = T::zero();
        sj = T::zero();
    }
    right.u = traced(u_r, si, off_r, false);
    left.u = traced(u_l, sj, off_l, false);
    (left, right)
}
