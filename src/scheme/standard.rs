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
use crate::neighbours::{Neighbours, Positioned};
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
        for (i, w) in ws.inv_omega.iter_mut().enumerate() {
            *w = if self.grad_h && adaptive {
                let omega = T::one() + particles.h[i] / (dim * particles.rho[i]) * *w;
                // Ω is near 1; guard against degenerate neighbourhoods.
                T::one() / omega.max(T::c(0.1))
            } else {
                T::one()
            };
        }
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
        let alpha = T::c(self.viscosity.alpha);
        let beta = T::c(self.viscosity.beta);
        let half = T::c(0.5);
        let balsara = self.viscosity.balsara;
        let kernel = &self.kernel;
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
        ws.packed.extend((0..pt.len()).map(|k| SphPacked {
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
        let grad_h = self.grad_h;
        out.a
            .par_iter_mut()
            .zip(out.du.par_iter_mut())
            .enumerate()
            .for_each(|(i, (ai, dui))| {
                let a = &pk[i];
                let pi = a.p_term;
                let mut acc = SVector::<T, D>::zeros();
                let mut de = T::zero();
                for pair in nb.pairs(i, pk).apart() {
                    let (im, xij, r) = (pair.image, pair.xij, pair.r);
                    let b = &pk[pair.j];
                    let (dwi, dwj) = (
                        kernel.dw_dr_inv_h::<D>(r, a.inv_h),
                        kernel.dw_dr_inv_h::<D>(r, b.inv_h),
                    );
                    if dwi == T::zero() && dwj == T::zero() {
                        continue;
                    }
                    let dwbar = half * (dwi + dwj);
                    let (dpi, dpj) = if grad_h { (dwi, dwj) } else { (dwbar, dwbar) };
                    let vij = a.v - im.vector(&b.v);
                    let inv_r = T::one() / r;
                    let w = vij.dot(&xij) * inv_r;
                    // Monaghan (1997) viscosity for approaching pairs, as a select (the sign
                    // of w is data: a branch on it is mispredicted).
                    let a_ij = if balsara {
                        alpha * half * (a.balsara + b.balsara)
                    } else {
                        alpha
                    };
                    let w_neg = w.min(T::zero());
                    let vsig = a.c + b.c - beta * w_neg;
                    let visc = -half * a_ij * vsig * w_neg / (half * (a.rho + b.rho));
                    // Radial force per unit (m_j x_ij / r): ∇_i W = (dW/dr) x_ij / r.
                    let f = b.m * (pi * dpi + b.p_term * dpj + visc * dwbar);
                    acc -= xij * (f * inv_r);
                    de += b.m * (pi * dpi + half * visc * dwbar) * w;
                }
                *ai = acc;
                *dui = de;
            });
        Ok(())
    }
}
