//! Standard SPH: summation density, the symmetric momentum equation (Eq. 10 form) and Monaghan
//! (1997) artificial viscosity.
//!
//! dv_i/dt = −Σ_j m_j [P_i/(Ω_i ρ_i²) ∇_i W(h_i) + P_j/(Ω_j ρ_j²) ∇_i W(h_j) + Π_ij ∇_i W̄_ij],
//! du_i/dt =  Σ_j m_j [P_i/(Ω_i ρ_i²) v_ij · ∇_i W(h_i) + ½ Π_ij v_ij · ∇_i W̄_ij],
//! with W̄_ij = ½ [W(r, h_i) + W(r, h_j)] and the grad-h factors
//! Ω_i = 1 + h_i/(D ρ_i) Σ_j m_j ∂W_ij/∂h_i (Springel & Hernquist 2002) when `grad_h` is on
//! (the default). With `grad_h` off, Ω = 1 and the pressure terms use W̄: the literal Eq. 10 of
//! the paper. Without grad-h terms the energy equation's compression rate disagrees with the
//! summation density by the factor Ω, a resolution-independent error (2 % for M4 at η = 1.2 on
//! a 1-D lattice) that stops the Sod tube from converging; hence the default. For approaching pairs
//! (w_ij = v_ij·e_ij < 0), Π_ij = −½ α_ij v_sig w_ij / ρ̄_ij, v_sig = c_i + c_j − β w_ij,
//! ρ̄_ij = ½(ρ_i + ρ_j) (Monaghan 1997; α = 1, β = 3 by default). With the Balsara switch,
//! α_ij = α ½(f_i + f_j), f = |∇·v| / (|∇·v| + |∇×v| + 10⁻⁴ c/h).
//!
//! The energy equation uses the velocities of the evaluation; integrated with kick–drift–kick
//! leapfrog (the default) total energy is conserved to the integrator's truncation error, not
//! to round-off (measured in the tests).

use nalgebra::SVector;
use rayon::prelude::*;

use super::Integrator;
use super::gradients::{Gradients, Wanted};
use super::{Ctx, Derivatives, ForceScheme, courant_step};
use crate::density::{HMode, compute_density_dh};
use crate::error::{Error, Result, positive};
use crate::kernel::Kernel;
use crate::neighbours::{Neighbours, Pair, Positioned};
use crate::particles::Particles;
use crate::real::Real;

/// Monaghan (1997) signal-velocity viscosity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viscosity {
    pub alpha: f64,
    pub beta: f64,
    pub balsara: bool,
}

impl Default for Viscosity {
    fn default() -> Self {
        Self {
            alpha: 1.0,
            beta: 3.0,
            balsara: false,
        }
    }
}

/// Standard SPH with any kernel.
#[derive(Clone, Copy, Debug)]
pub struct StandardSph<K> {
    pub kernel: K,
    pub h_mode: HMode,
    pub viscosity: Viscosity,
    /// Courant number on h / v_sig.
    pub courant: f64,
    /// Kick–drift–kick leapfrog by default.
    pub integrator: Integrator,
    /// Grad-h terms (default on); off gives the literal Eq. 10.
    pub grad_h: bool,
}

impl<K> StandardSph<K> {
    /// Standard SPH with adaptive h (η), default viscosity and Courant number 0.3.
    pub fn new(kernel: K, eta: f64) -> Self {
        Self {
            kernel,
            h_mode: HMode::Adaptive {
                eta,
                tol: 1e-6,
                max_iter: 50,
            },
            viscosity: Viscosity::default(),
            courant: super::COURANT,
            integrator: Integrator::Kdk,
            grad_h: true,
        }
    }

    /// The literal Eq. 10 of the paper: no grad-h terms, pressure terms with W̄.
    pub fn eq10(kernel: K, eta: f64) -> Self {
        Self {
            grad_h: false,
            ..Self::new(kernel, eta)
        }
    }
}

/// Workspace: velocity gradients and Balsara factors (only with the switch on).
#[derive(Clone, Debug, Default)]
pub struct StandardWorkspace<T: Real, const D: usize> {
    pub gradients: Gradients<T, D>,
    pub balsara: Vec<T>,
    /// ∂ρ/∂h of the last density phase, then 1/Ω.
    pub inv_omega: Vec<T>,
    /// The force loop's per-particle inputs, packed in one record.
    pub packed: Vec<SphPacked<T, D>>,
}

/// What the SPH force loop reads of a particle, in one record (one cache line in 2-D f64).
#[derive(Clone, Copy, Debug)]
pub struct SphPacked<T: Real, const D: usize> {
    pub x: SVector<T, D>,
    pub v: SVector<T, D>,
    pub m: T,
    /// 1/h.
    pub inv_h: T,
    pub rho: T,
    pub c: T,
    /// P/(ρ² Ω).
    pub p_term: T,
    /// Balsara factor (1 without the switch).
    pub balsara: T,
}

impl<T: Real, const D: usize> Positioned<T, D> for SphPacked<T, D> {
    #[inline(always)]
    fn position(&self) -> &SVector<T, D> {
        &self.x
    }
}

impl<T: Real, const D: usize, K: Kernel<T>> ForceScheme<T, D> for StandardSph<K> {
    type Workspace = StandardWorkspace<T, D>;

    /// The canonical [`crate::select::SchemeSpec`] name of the scheme (see
    /// [`crate::select`]): `sph`, then the kernel, η, grad-h and Balsara settings that differ
    /// from the defaults in `D` dimensions, and the Courant number if it is not [`super::COURANT`].
    fn name(&self) -> String {
        let parts = crate::select::SphParts {
            kernel: self.kernel.name(),
            eta: self.h_mode.eta(),
            courant: self.courant,
            grad_h: self.grad_h,
            balsara: self.viscosity.balsara,
        };
        crate::select::sph_name(&parts, D)
    }

    fn uses_reverse(&self) -> bool {
        false
    }

    fn integrator(&self) -> Integrator {
        self.integrator
    }

    fn eta(&self) -> f64 {
        self.h_mode.eta()
    }

    /// The Courant number finite and positive, α and β finite and non-negative, h mode valid.
    fn validate(&self) -> Result<()> {
        positive("courant", self.courant)?;
        for (name, value) in [
            ("alpha", self.viscosity.alpha),
            ("beta", self.viscosity.beta),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::InvalidParameter {
                    name,
                    value,
                    reason: "must be finite and non-negative",
                });
            }
        }
        self.h_mode.validate()
    }

    fn force_reach(&self) -> T {
        self.kernel.support()
    }

    fn density(
        &self,
        ctx: &Ctx<'_, T, D>,
        particles: &mut Particles<T, D>,
        nb: &mut Neighbours<T, D>,
        ws: &mut Self::Workspace,
    ) -> Result<()> {
        compute_density_dh(
            &self.kernel,
            ctx.eos,
            ctx.domain,
            particles,
            nb,
            self.h_mode,
            &mut ws.inv_omega,
        )?;
        let dim = T::c(D as f64);
        let adaptive = matches!(self.h_mode, HMode::Adaptive { .. });
        let (h, rho) = (&particles.h, &particles.rho);
        ws.inv_omega.par_iter_mut().enumerate().for_each(|(i, w)| {
            *w = if self.grad_h && adaptive {
                let omega = T::one() + h[i] / (dim * rho[i]) * *w;
                // Ω is near 1; guard against degenerate neighbourhoods.
                T::one() / omega.max(T::c(0.1))
            } else {
                T::one()
            };
        });
        Ok(())
    }

    fn needs_gradients(&self) -> bool {
        self.viscosity.balsara
    }

    fn gradients(
        &self,
        _ctx: &Ctx<'_, T, D>,
        particles: &Particles<T, D>,
        nb: &Neighbours<T, D>,
        ws: &mut Self::Workspace,
    ) -> Result<()> {
        let wanted = Wanted {
            rho: false,
            p: false,
            v: true,
        };
        ws.gradients.compute(&self.kernel, particles, nb, wanted);
        ws.balsara.clear();
        ws.balsara.extend((0..particles.len()).map(|i| {
            let g = &ws.gradients.v[i];
            let div = g.trace().abs();
            let mut curl2 = T::zero();
            for a in 0..D {
                for b in (a + 1)..D {
                    let w = g[(b, a)] - g[(a, b)];
                    curl2 += w * w;
                }
            }
            let floor = T::c(1e-4) * particles.c[i] / particles.h[i];
            div / (div + curl2.sqrt() + floor)
        }));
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
        _ctx: &Ctx<'_, T, D>,
        particles: &Particles<T, D>,
        nb: &Neighbours<T, D>,
        ws: &mut Self::Workspace,
        out: &mut Derivatives<T, D>,
    ) -> Result<()> {
        let balsara = self.viscosity.balsara;
        if ws.inv_omega.len() != particles.len() || (balsara && ws.balsara.len() != particles.len())
        {
            return Err(Error::InvalidParameter {
                name: "workspace",
                value: ws.inv_omega.len() as f64,
                reason: "the force phase needs the density (and, with Balsara, gradient) phase first",
            });
        }
        let pt = particles;
        ws.packed.clear();
        ws.packed
            .par_extend((0..pt.len()).into_par_iter().map(|k| SphPacked {
                x: pt.x[k],
                v: pt.v[k],
                m: pt.m[k],
                inv_h: T::one() / pt.h[k],
                rho: pt.rho[k],
                c: pt.c[k],
                p_term: pt.p[k] / (pt.rho[k] * pt.rho[k]) * ws.inv_omega[k],
                balsara: if balsara { ws.balsara[k] } else { T::one() },
            }));
        let pk = &ws.packed;
        out.a
            .par_iter_mut()
            .zip(out.du.par_iter_mut())
            .enumerate()
            .for_each(|(i, (ai, dui))| {
                let a = &pk[i];
                let mut sums = (SVector::<T, D>::zeros(), T::zero());
                let mut batch = SphBatch::default();
                for pair in nb.pairs(i, pk).apart() {
                    if batch.push(a, &pk[pair.j], &pair) {
                        self.add_batch(a, &mut batch, &mut sums);
                    }
                }
                self.add_batch(a, &mut batch, &mut sums);
                (*ai, *dui) = sums;
            });
        Ok(())
    }
}

/// Lanes of the batched pair evaluations of the force loop.
const LANES: usize = 8;

/// Entries of one particle i, one lane each (structure of arrays): x_ij, r, v_ij·x_ij and
/// what the pair term reads of the neighbour ([`SphPacked`]). Lanes past `len` hold what an
/// earlier batch (or the default, r = 1) left; their terms are computed and not added.
#[derive(Clone, Copy, Debug)]
struct SphBatch<T: Real, const D: usize> {
    len: usize,
    xij: [[T; LANES]; D],
    r: [T; LANES],
    /// v_ij·x_ij.
    vx: [T; LANES],
    m: [T; LANES],
    inv_h: [T; LANES],
    rho: [T; LANES],
    c: [T; LANES],
    p_term: [T; LANES],
    balsara: [T; LANES],
}

impl<T: Real, const D: usize> Default for SphBatch<T, D> {
    fn default() -> Self {
        let z = [T::zero(); LANES];
        Self {
            len: 0,
            xij: [z; D],
            r: [T::one(); LANES],
            vx: z,
            m: z,
            inv_h: z,
            rho: z,
            c: z,
            p_term: z,
            balsara: z,
        }
    }
}

impl<T: Real, const D: usize> SphBatch<T, D> {
    /// Adds particle i's entry `pair` (`a` is i's record, `b` the neighbour's); true when the
    /// batch is full.
    #[inline(always)]
    fn push(&mut self, a: &SphPacked<T, D>, b: &SphPacked<T, D>, pair: &Pair<'_, T, D>) -> bool {
        let k = self.len;
        let vij = a.v - pair.image.vector(&b.v);
        for (lane, x) in self.xij.iter_mut().zip(pair.xij.iter()) {
            lane[k] = *x;
        }
        self.r[k] = pair.r;
        self.vx[k] = vij.dot(&pair.xij);
        self.m[k] = b.m;
        self.inv_h[k] = b.inv_h;
        self.rho[k] = b.rho;
        self.c[k] = b.c;
        self.p_term[k] = b.p_term;
        self.balsara[k] = b.balsara;
        self.len += 1;
        self.len == LANES
    }
}

/// A batch's terms: the radial force f/r of dv_i/dt = −Σ (f/r) x_ij, the term of du_i/dt, and
/// whether the entry has a term (one of its kernels non-zero).
#[derive(Clone, Copy, Debug)]
struct SphTerms<T: Real> {
    f_r: [T; LANES],
    du: [T; LANES],
    some: [bool; LANES],
}

impl<T: Real> Default for SphTerms<T> {
    fn default() -> Self {
        Self {
            f_r: [T::zero(); LANES],
            du: [T::zero(); LANES],
            some: [false; LANES],
        }
    }
}

impl<K> StandardSph<K> {
    /// Adds the batch's terms to particle i's sums (dv/dt, du/dt) in list order, then empties
    /// the batch.
    #[inline(always)]
    fn add_batch<T: Real, const D: usize>(
        &self,
        a: &SphPacked<T, D>,
        batch: &mut SphBatch<T, D>,
        sums: &mut (SVector<T, D>, T),
    ) where
        K: Kernel<T>,
    {
        if batch.len == 0 {
            return;
        }
        let mut t = SphTerms::default();
        crate::real::avx2_or_portable!(
            // SAFETY: the CPU has AVX2, the only feature `terms_avx2` enables.
            unsafe { self.terms_avx2(a, batch, &mut t) },
            self.terms(a, batch, &mut t),
        );
        for k in 0..batch.len {
            if t.some[k] {
                for (acc, x) in sums.0.iter_mut().zip(batch.xij.iter()) {
                    *acc -= x[k] * t.f_r[k];
                }
                sums.1 += t.du[k];
            }
        }
        batch.len = 0;
    }

    /// The pair terms of the module's equations, lane by lane: with W'_i = ∂W/∂r(r, h_i),
    /// W̄' = ½(W'_i + W'_j), w = v_ij·x_ij / r and Π_ij of Monaghan (1997),
    /// f/r = m_j (P_i/(Ω_i ρ_i²) W'_i + P_j/(Ω_j ρ_j²) W'_j + Π_ij W̄') / r and the energy
    /// term m_j (P_i/(Ω_i ρ_i²) W'_i + ½ Π_ij W̄') w (W̄' in both pressure terms without
    /// grad-h). Each stage is one loop over the lanes with selects only, so that it compiles
    /// to vector instructions.
    #[inline(always)]
    fn terms<T: Real, const D: usize>(
        &self,
        a: &SphPacked<T, D>,
        b: &SphBatch<T, D>,
        out: &mut SphTerms<T>,
    ) where
        K: Kernel<T>,
    {
        let (alpha, beta, half) = (
            T::c(self.viscosity.alpha),
            T::c(self.viscosity.beta),
            T::c(0.5),
        );
        // A loop, not a closure over the lanes: closures are not inlined into the AVX2 copy.
        let (mut dwi, mut dwj) = ([T::zero(); LANES], [T::zero(); LANES]);
        for (k, (di, dj)) in dwi.iter_mut().zip(dwj.iter_mut()).enumerate() {
            *di = self.kernel.dw_dr_inv_h::<D>(b.r[k], a.inv_h);
            *dj = self.kernel.dw_dr_inv_h::<D>(b.r[k], b.inv_h[k]);
        }
        for (k, some) in out.some.iter_mut().enumerate() {
            let (dwi, dwj) = (dwi[k], dwj[k]);
            *some = dwi != T::zero() || dwj != T::zero();
            let dwbar = half * (dwi + dwj);
            let (dpi, dpj) = if self.grad_h {
                (dwi, dwj)
            } else {
                (dwbar, dwbar)
            };
            let inv_r = T::one() / b.r[k];
            let w = b.vx[k] * inv_r;
            let a_ij = if self.viscosity.balsara {
                alpha * half * (a.balsara + b.balsara[k])
            } else {
                alpha
            };
            // Viscosity for approaching pairs only, as a select: w_neg = min(w, 0).
            let w_neg = w.min(T::zero());
            let vsig = a.c + b.c[k] - beta * w_neg;
            let visc = -half * a_ij * vsig * w_neg / (half * (a.rho + b.rho[k]));
            let f = b.m[k] * (a.p_term * dpi + b.p_term[k] * dpj + visc * dwbar);
            out.f_r[k] = f * inv_r;
            out.du[k] = b.m[k] * (a.p_term * dpi + half * visc * dwbar) * w;
        }
    }

    /// [`StandardSph::terms`] compiled for AVX2, chosen at run time: the same operations in the
    /// same order (Rust contracts no multiply and add into an FMA), so the same bits.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn terms_avx2<T: Real, const D: usize>(
        &self,
        a: &SphPacked<T, D>,
        b: &SphBatch<T, D>,
        out: &mut SphTerms<T>,
    ) where
        K: Kernel<T>,
    {
        self.terms(a, b, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{CubicSpline, Gaussian, WendlandC4};

    /// Pseudo-random batches (separations across and beyond the supports, approaching and
    /// receding pairs, values over orders of magnitude): the AVX2 copy of
    /// [`StandardSph::terms`] gives the portable one's terms bit for bit, for three kernels,
    /// with and without grad-h terms and the Balsara switch, in f64 and f32.
    #[test]
    fn avx2_terms_are_the_portable_ones() {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            fn check<T: Real, K: Kernel<T>>(s: &StandardSph<K>) {
                let mut unit = crate::real::uniform_draws(0x2545_f491_4f6c_dd1d_u64);
                let mut draw = |spread: f64| T::c(10f64.powf(spread * (2.0 * unit() - 1.0)));
                for batch in 0..500 {
                    let spread = [1e-3, 0.3, 2.0][batch % 3];
                    let a = SphPacked::<T, 2> {
                        x: SVector::zeros(),
                        v: SVector::zeros(),
                        m: draw(spread),
                        inv_h: draw(spread),
                        rho: draw(spread),
                        c: draw(spread),
                        p_term: draw(spread),
                        balsara: draw(spread),
                    };
                    let mut b = SphBatch::<T, 2>::default();
                    for k in 0..LANES {
                        // r/h_i from 0 to beyond the largest support (3 for the Gaussian).
                        b.r[k] = T::c(3.5 * (k as f64 + 0.5) / LANES as f64) / a.inv_h;
                        b.vx[k] = draw(spread) - draw(spread);
                        for lane in [
                            &mut b.m,
                            &mut b.inv_h,
                            &mut b.rho,
                            &mut b.c,
                            &mut b.p_term,
                            &mut b.balsara,
                        ] {
                            lane[k] = draw(spread);
                        }
                    }
                    let (mut x, mut y) = (SphTerms::default(), SphTerms::default());
                    s.terms(&a, &b, &mut x);
                    // SAFETY: the CPU has AVX2, checked above.
                    unsafe { s.terms_avx2(&a, &b, &mut y) };
                    let bits =
                        |t: &SphTerms<T>| [t.f_r, t.du].map(|l| l.map(|v| v.to_f64().to_bits()));
                    assert_eq!(bits(&x), bits(&y), "batch {batch}");
                    assert_eq!(x.some, y.some, "batch {batch}");
                }
            }
            fn all<T: Real, K: Kernel<T>>(kernel: K) {
                for grad_h in [true, false] {
                    for balsara in [false, true] {
                        let mut s = StandardSph::new(kernel, 1.2);
                        s.grad_h = grad_h;
                        s.viscosity.balsara = balsara;
                        check::<T, K>(&s);
                    }
                }
            }
            all::<f64, _>(CubicSpline);
            all::<f64, _>(WendlandC4);
            all::<f64, _>(Gaussian);
            all::<f32, _>(CubicSpline);
            all::<f32, _>(WendlandC4);
            all::<f32, _>(Gaussian);
        }
    }
}
