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
use crate::error::{Error, Result, positive};
use crate::interpolant::{DensityInterpolant, PairLine, Point};
use crate::kernel::Kernel;
use crate::limiter::{Limiter, Minmod};
use crate::neighbours::{EntrySlots, Neighbours, Pair, PairOnce, Positioned};
use crate::particles::Particles;
use crate::real::Real;
use crate::riemann::{RiemannSolver, StarLanes, StateLanes};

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
        packed.par_extend((0..pt.len()).into_par_iter().map(|k| {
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

        // Pass 1: the pairs each particle owns, gathered and evaluated in batches of `LANES`
        // (entries without a term keep the fill, zero).
        let zero = (T::zero(), T::zero());
        nb.try_for_each_entries(pairs, zero, |i, mut slots| -> Result<()> {
            let (a, mut batch) = (&pk[i], Batch::default());
            for pair in nb.pairs(i, pk) {
                if once.owns(i, &pair) && self.gather(&mut batch, a, &pk[pair.j], &pair) {
                    self.finish(&step, i, a, &mut batch, &mut slots)?;
                }
            }
            self.finish(&step, i, a, &mut batch, &mut slots)
        })?;
        // Pass 2: sum every entry, owned or read from the reverse entry (P* B is symmetric,
        // u* changes sign with e). It reads only positions and masses of the neighbours, from
        // the particle arrays rather than the records.
        let pairs = &*pairs;
        out.a
            .par_iter_mut()
            .zip(out.du.par_iter_mut())
            .enumerate()
            .for_each(|(i, (ai, dui))| {
                let mut acc = SVector::<T, D>::zeros();
                let mut work = T::zero();
                for pair in nb.pairs(i, &pt.x) {
                    let ((f_r, fu), mirrored) = once.result(i, &pair, pairs);
                    let fu = if mirrored { -fu } else { fu };
                    if f_r == T::zero() {
                        continue;
                    }
                    let m_j = pt.m[pair.j];
                    acc -= pair.xij * (m_j * f_r);
                    work -= m_j * fu;
                }
                *ai = acc;
                let v_half = pt.v[i] + acc * (half * dt);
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

/// Lanes of the batched pair evaluations of the force loop.
const LANES: usize = 8;

/// Owned pairs of one particle i, one lane each (structure of arrays), gathered from the two
/// records up to what the pair term needs: j's values, the normal velocities and the slopes
/// along e = x_ij / r. The interpolant, the reconstruction, the Riemann solve and the kernel
/// bracket then run lane by lane ([`Gsph::finish`]).
#[derive(Clone, Copy, Debug)]
struct Batch<T: Real> {
    len: usize,
    /// Neighbour j's ρ, P, c, 1/ρ, h and 1/(σ h).
    rho_j: [T; LANES],
    p_j: [T; LANES],
    c_j: [T; LANES],
    vol_j: [T; LANES],
    h_j: [T; LANES],
    inv_h_j: [T; LANES],
    /// v_j·e (left) and v_i·e (right).
    u_l: [T; LANES],
    u_r: [T; LANES],
    r: [T; LANES],
    inv_r: [T; LANES],
    /// Slopes along e at i and at j: ∇ρ·e, ∇P·e and e·(∇v)·e (zero where not needed).
    rho_i_s: [T; LANES],
    rho_j_s: [T; LANES],
    p_i_s: [T; LANES],
    p_j_s: [T; LANES],
    u_i_s: [T; LANES],
    u_j_s: [T; LANES],
    entry: [usize; LANES],
    j: [usize; LANES],
}

impl<T: Real> Default for Batch<T> {
    fn default() -> Self {
        let z = [T::zero(); LANES];
        Batch {
            len: 0,
            rho_j: z,
            p_j: z,
            c_j: z,
            vol_j: z,
            h_j: z,
            inv_h_j: z,
            u_l: z,
            u_r: z,
            r: z,
            inv_r: z,
            rho_i_s: z,
            rho_j_s: z,
            p_i_s: z,
            p_j_s: z,
            u_i_s: z,
            u_j_s: z,
            entry: [0; LANES],
            j: [0; LANES],
        }
    }
}

/// A batch's Riemann states (left = j, right = i) and volumes V²_ij(h_i), V²_ij(h_j).
#[derive(Clone, Copy, Debug, Default)]
struct LaneStates<T: Real> {
    left: StateLanes<T, LANES>,
    right: StateLanes<T, LANES>,
    v2_i: [T; LANES],
    v2_j: [T; LANES],
}

impl<K, I, S, L> Gsph<K, I, S, L> {
    /// Adds particle i's entry `pair` (neighbour b = pk[j] seen through the pair's image) to
    /// the batch; true when the batch is full. Skipped for r = 0 and when r lies outside both
    /// kernels' supports (no term).
    #[inline(always)]
    fn gather<T: Real, const D: usize>(
        &self,
        batch: &mut Batch<T>,
        a: &Packed<T, D>,
        b: &Packed<T, D>,
        pair: &Pair<'_, T, D>,
    ) -> bool
    where
        K: Kernel<T>,
        I: DensityInterpolant<T>,
    {
        let (im, r) = (pair.image, pair.r);
        if r <= T::zero() || r * a.inv_h.min(b.inv_h) >= self.kernel.support() {
            return false;
        }
        let second = self.order == Order::Second;
        let inv_r = T::one() / r;
        let e = pair.xij * inv_r;
        // j's fields enter through the image, image(q)·e = q·e_j with e_j = sign ∘ e (the
        // image's signs are ±1, so both forms round alike).
        let e_j = im.vector(&e);
        let k = batch.len;
        let zero = T::zero();
        (batch.rho_i_s[k], batch.rho_j_s[k]) = if I::NEEDS_SLOPES || second {
            (a.grad_rho.dot(&e), b.grad_rho.dot(&e_j))
        } else {
            (zero, zero)
        };
        if second {
            batch.p_i_s[k] = a.grad_p.dot(&e);
            batch.p_j_s[k] = b.grad_p.dot(&e_j);
            batch.u_i_s[k] = e.dot(&(a.grad_v * e));
            batch.u_j_s[k] = e_j.dot(&(b.grad_v * e_j));
        }
        batch.rho_j[k] = b.rho;
        batch.p_j[k] = b.p;
        batch.c_j[k] = b.c;
        batch.vol_j[k] = b.inv_rho;
        batch.h_j[k] = b.h;
        batch.inv_h_j[k] = b.inv_h;
        batch.u_l[k] = b.v.dot(&e_j);
        batch.u_r[k] = a.v.dot(&e);
        batch.r[k] = r;
        batch.inv_r[k] = inv_r;
        batch.entry[k] = pair.entry;
        batch.j[k] = pair.j;
        batch.len += 1;
        batch.len == LANES
    }

    /// Evaluates the batch of particle i (`a` its record) and writes each entry's term
    /// (P* B / r, P* B u*), then empties the batch. The pair term: the Riemann problem along e
    /// between j (left) and i (right), first order or reconstructed ([`reconstruct`]), whose
    /// P*, u* give −m_j (P* B / r) x_ij in dv_i/dt and −m_j P* B u* in the work, with
    /// B_ij = V²_ij(h_i) W'(r, σh_i) + V²_ij(h_j) W'(r, σh_j). The states of empty lanes repeat
    /// the first problem's; a failed solve names the first failing pair in list order.
    #[inline(always)]
    fn finish<T: Real, const D: usize>(
        &self,
        step: &PairStep<T>,
        i: usize,
        a: &Packed<T, D>,
        batch: &mut Batch<T>,
        slots: &mut EntrySlots<'_, (T, T)>,
    ) -> Result<()>
    where
        K: Kernel<T>,
        I: DensityInterpolant<T>,
        S: RiemannSolver<T>,
        L: Limiter<T>,
    {
        let n = batch.len;
        if n == 0 {
            return Ok(());
        }
        let mut st = LaneStates::default();
        crate::real::avx2_or_portable!(
            // SAFETY: the CPU has AVX2, the only feature `lane_states_avx2` enables.
            unsafe { self.lane_states_avx2(step, a, batch, &mut st) },
            self.lane_states(step, a, batch, &mut st),
        );
        for k in n..LANES {
            st.left.set(k, &st.left.lane(0));
            st.right.set(k, &st.right.lane(0));
        }
        let mut star = StarLanes::default();
        self.solver
            .solve_lanes(&st.left, &st.right, step.gamma, &mut star)
            .map_err(|(k, failure)| Error::Riemann {
                i,
                j: batch.j[k.min(n - 1)],
                failure,
                when: None,
            })?;
        let (dwi, dwj) =
            self.kernel
                .dw_dr_pair_inv_h_batch::<D, LANES>(&batch.r, a.inv_h, &batch.inv_h_j);
        for k in 0..n {
            let f = star.p[k] * (st.v2_i[k] * dwi[k] + st.v2_j[k] * dwj[k]);
            slots[batch.entry[k]] = (f * batch.inv_r[k], f * star.u[k]);
        }
        batch.len = 0;
        Ok(())
    }

    /// The batch's volumes ([`DensityInterpolant::volumes`]) and Riemann states (empty lanes
    /// hold what their inputs give). Each stage is one loop over the lanes with selects in
    /// place of branches, so that each compiles to vector instructions.
    #[inline(always)]
    fn lane_states<T: Real, const D: usize>(
        &self,
        step: &PairStep<T>,
        a: &Packed<T, D>,
        b: &Batch<T>,
        out: &mut LaneStates<T>,
    ) where
        I: DensityInterpolant<T>,
        L: Limiter<T>,
    {
        let mut s_star = [T::zero(); LANES];
        for (k, s_k) in s_star.iter_mut().enumerate() {
            let (v_i, v_j) = (a.inv_rho, b.vol_j[k]);
            let line = PairLine {
                v_i,
                v_j,
                dv_i: -b.rho_i_s[k] * v_i * v_i,
                dv_j: -b.rho_j_s[k] * v_j * v_j,
                r: b.r[k],
            };
            let vols = self.interpolant.volumes(&line, a.h, b.h_j[k]);
            (out.v2_i[k], out.v2_j[k], *s_k) = (vols.v2_i, vols.v2_j, vols.s_star);
        }
        out.left = StateLanes {
            rho: b.rho_j,
            p: b.p_j,
            u: b.u_l,
        };
        out.right = StateLanes {
            rho: [a.rho; LANES],
            p: [a.p; LANES],
            u: b.u_r,
        };
        if self.order == Order::Second {
            let first = (out.left, out.right);
            reconstruct(
                &self.limiter,
                step,
                a.c,
                b,
                &s_star,
                &mut out.left,
                &mut out.right,
            );
            if let Some(f) = step.shock {
                // I02's constraint: first order where the pair converges faster than f c.
                for k in 0..LANES {
                    let first_only = first.0.u[k] - first.1.u[k] > f * a.c.min(b.c_j[k]);
                    if first_only {
                        out.left.set(k, &first.0.lane(k));
                        out.right.set(k, &first.1.lane(k));
                    }
                }
            }
        }
    }

    /// [`Gsph::lane_states`] compiled for AVX2, chosen at run time: the same operations in the
    /// same order (Rust contracts no multiply and add into an FMA), so the same bits.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn lane_states_avx2<T: Real, const D: usize>(
        &self,
        step: &PairStep<T>,
        a: &Packed<T, D>,
        b: &Batch<T>,
        out: &mut LaneStates<T>,
    ) where
        I: DensityInterpolant<T>,
        L: Limiter<T>,
    {
        self.lane_states(step, a, b, out)
    }
}

/// I02's second-order, limited, time-centred Riemann states (left = j, right = i), lane by
/// lane, from the first-order ones in `left`, `right`: for q = ρ, P and the normal velocity u,
/// q_R = q_i + q'_i (s* − Δs/2 + τ_i/2), q_L = q_j + q'_j (s* + Δs/2 − τ_j/2),
/// τ_k = min(c_k Δt, Δs), Δs = r, with the slopes along e, q'_k (the batch's ∇q·e, e·(∇v)·e),
/// limited by `limiter` acting on q'_k Δs against Δq = q_i − q_j. A traced ρ or P that is
/// not positive falls back to the particle value. With the I02 constraints (`step.shock`)
/// velocity slopes of opposite sign are zeroed. `c_i` is i's sound speed, `s_star` the
/// interface from the pair midpoint towards i.
#[inline(always)]
fn reconstruct<T: Real, L: Limiter<T>>(
    limiter: &L,
    step: &PairStep<T>,
    c_i: T,
    b: &Batch<T>,
    s_star: &[T; LANES],
    left: &mut StateLanes<T, LANES>,
    right: &mut StateLanes<T, LANES>,
) {
    let (half, dt) = (T::c(0.5), step.dt);
    let (mut off_r, mut off_l) = ([T::zero(); LANES], [T::zero(); LANES]);
    for k in 0..LANES {
        let r = b.r[k];
        let tau_i = (c_i * dt).min(r);
        let tau_j = (b.c_j[k] * dt).min(r);
        off_r[k] = s_star[k] - half * r + half * tau_i;
        off_l[k] = s_star[k] + half * r - half * tau_j;
    }
    let s = limited_slopes(limiter, b, &left.rho, &right.rho, &b.rho_i_s, &b.rho_j_s);
    trace(&mut left.rho, &mut right.rho, s, (&off_l, &off_r), true);
    let s = limited_slopes(limiter, b, &left.p, &right.p, &b.p_i_s, &b.p_j_s);
    trace(&mut left.p, &mut right.p, s, (&off_l, &off_r), true);
    let (mut si, mut sj) = limited_slopes(limiter, b, &left.u, &right.u, &b.u_i_s, &b.u_j_s);
    if step.shock.is_some() {
        for k in 0..LANES {
            let opposite = si[k] * sj[k] < T::zero();
            if opposite {
                si[k] = T::zero();
                sj[k] = T::zero();
            }
        }
    }
    trace(&mut left.u, &mut right.u, (si, sj), (&off_l, &off_r), false);
}

/// The limited slopes of q at i and at j along e, lane by lane (see [`reconstruct`]), from
/// the first-order values `q_l` (j), `q_r` (i) and the slopes `g_i`, `g_j`.
#[inline(always)]
fn limited_slopes<T: Real, L: Limiter<T>>(
    limiter: &L,
    b: &Batch<T>,
    q_l: &[T; LANES],
    q_r: &[T; LANES],
    g_i: &[T; LANES],
    g_j: &[T; LANES],
) -> ([T; LANES], [T; LANES]) {
    let (mut si, mut sj) = ([T::zero(); LANES], [T::zero(); LANES]);
    for k in 0..LANES {
        let (dq, r, inv_r) = (q_r[k] - q_l[k], b.r[k], b.inv_r[k]);
        si[k] = limiter.limit(dq, g_i[k] * r) * inv_r;
        sj[k] = limiter.limit(dq, g_j[k] * r) * inv_r;
    }
    (si, sj)
}

/// The traced values q_R = q_i + s_i off_R and q_L = q_j + s_j off_L in place, lane by lane
/// ([`traced`]).
#[inline(always)]
fn trace<T: Real>(
    q_l: &mut [T; LANES],
    q_r: &mut [T; LANES],
    (s_i, s_j): ([T; LANES], [T; LANES]),
    (off_l, off_r): (&[T; LANES], &[T; LANES]),
    positive: bool,
) {
    for k in 0..LANES {
        q_r[k] = traced(q_r[k], s_i[k], off_r[k], positive);
        q_l[k] = traced(q_l[k], s_j[k], off_l[k], positive);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interpolant::{Cubic, Linear};
    use crate::kernel::Gaussian;
    use crate::limiter::{Mc, VanLeerLimiter};
    use crate::riemann::Exact;

    /// Pseudo-random batches (states and slopes over orders of magnitude, slopes of both signs,
    /// near-zero separations, traced values that turn negative): the AVX2 copy of
    /// [`Gsph::lane_states`] gives the portable one's states and volumes bit for bit, for the
    /// linear and cubic interpolants, three limiters, first and second order, with and without
    /// the I02 constraints (`PairStep::shock`), in f64 and f32.
    #[test]
    fn avx2_lane_states_are_the_portable_ones() {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            fn check<T: Real, I: DensityInterpolant<T>, L: Limiter<T>>(
                s: &Gsph<Gaussian, I, Exact, L>,
            ) {
                let mut unit = crate::real::uniform_draws(0x9e37_79b9_7f4a_7c15_u64);
                // A value of magnitude 10^(±spread), positive or of either sign.
                let mut draw = |spread: f64, signed: bool| {
                    let m = T::c(10f64.powf(spread * (2.0 * unit() - 1.0)));
                    if signed { m * T::c(unit() - 0.5) } else { m }
                };
                for batch in 0..500 {
                    let spread = [1e-3, 0.3, 2.0][batch % 3];
                    let a = Packed::<T, 2> {
                        x: SVector::zeros(),
                        v: SVector::zeros(),
                        grad_rho: SVector::zeros(),
                        grad_p: SVector::zeros(),
                        grad_v: SMatrix::zeros(),
                        m: T::one(),
                        h: draw(spread, false),
                        inv_h: draw(spread, false),
                        rho: draw(spread, false),
                        inv_rho: draw(spread, false),
                        p: draw(spread, false),
                        c: draw(spread, false),
                    };
                    let mut b = Batch::<T>::default();
                    for k in 0..LANES {
                        for lane in [
                            &mut b.rho_j,
                            &mut b.p_j,
                            &mut b.c_j,
                            &mut b.vol_j,
                            &mut b.h_j,
                            &mut b.inv_h_j,
                            &mut b.inv_r,
                        ] {
                            lane[k] = draw(spread, false);
                        }
                        b.r[k] = if k == 3 {
                            T::c(1e-12)
                        } else {
                            draw(spread, false)
                        };
                        for lane in [
                            &mut b.u_l,
                            &mut b.u_r,
                            &mut b.rho_i_s,
                            &mut b.rho_j_s,
                            &mut b.p_i_s,
                            &mut b.p_j_s,
                            &mut b.u_i_s,
                            &mut b.u_j_s,
                        ] {
                            lane[k] = draw(spread, true);
                        }
                    }
                    let step = PairStep {
                        gamma: T::c(5.0 / 3.0),
                        dt: draw(spread, false),
                        shock: (batch % 2 == 0).then(|| T::c(0.5)),
                    };
                    let (mut x, mut y) = (LaneStates::default(), LaneStates::default());
                    s.lane_states(&step, &a, &b, &mut x);
                    // SAFETY: the CPU has AVX2, checked above.
                    unsafe { s.lane_states_avx2(&step, &a, &b, &mut y) };
                    let bits = |z: &LaneStates<T>| {
                        let lanes = [
                            z.left.rho,
                            z.left.p,
                            z.left.u,
                            z.right.rho,
                            z.right.p,
                            z.right.u,
                            z.v2_i,
                            z.v2_j,
                        ];
                        lanes.map(|l| l.map(|v| v.to_f64().to_bits()))
                    };
                    assert_eq!(bits(&x), bits(&y), "batch {batch}");
                }
            }
            fn all<T: Real>() {
                for order in [Order::First, Order::Second] {
                    let s = Gsph::i02(Gaussian, Linear, Exact::default(), order, 1.2);
                    check::<T, _, _>(&s);
                    check::<T, _, _>(&s.with_limiter(Mc));
                    let c = Gsph::i02(Gaussian, Cubic::new(), Exact::default(), order, 1.2)
                        .with_limiter(VanLeerLimiter);
                    check::<T, _, _>(&c);
                }
            }
            all::<f64>();
            all::<f32>();
        }
    }
}
