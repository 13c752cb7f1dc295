//! Standard SPH: summation density, the symmetric momentum equation (Eq. 10 form) and Monaghan
//! (1997) artificial viscosity.
//!
//! dv_i/dt = −Σ_j m_j (P_i/ρ_i² + P_j/ρ_j² + Π_ij) ∇_i W̄_ij,
//! du_i/dt =  Σ_j m_j (P_i/ρ_i² + ½ Π_ij) v_ij · ∇_i W̄_ij,
//! with W̄_ij = ½ [W(r, h_i) + W(r, h_j)] (no grad-h terms) and, for approaching pairs
//! (w_ij = v_ij·e_ij < 0), Π_ij = −½ α_ij v_sig w_ij / ρ̄_ij, v_sig = c_i + c_j − β w_ij,
//! ρ̄_ij = ½(ρ_i + ρ_j) (Monaghan 1997; α = 1, β = 3 by default). With the Balsara switch,
//! α_ij = α ½(f_i + f_j), f = |∇·v| / (|∇·v| + |∇×v| + 10⁻⁴ c/h).
//!
//! The energy equation uses v^n: with the I02-style step total energy is conserved to the
//! integrator's truncation error, not to round-off (measured in the tests).

use nalgebra::SVector;
use rayon::prelude::*;

use super::gradients::{Gradients, Wanted};
use super::{Ctx, Derivatives, ForceScheme, courant_step};
use crate::density::{HMode, compute_density};
use crate::error::Result;
use crate::kernel::Kernel;
use crate::neighbours::{Neighbours, unpack};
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
            courant: 0.3,
        }
    }
}

/// Workspace: velocity gradients and Balsara factors (only with the switch on).
#[derive(Clone, Debug, Default)]
pub struct StandardWorkspace<T: Real, const D: usize> {
    pub gradients: Gradients<T, D>,
    pub balsara: Vec<T>,
}

impl<T: Real, const D: usize, K: Kernel<T>> ForceScheme<T, D> for StandardSph<K> {
    type Workspace = StandardWorkspace<T, D>;

    fn name(&self) -> String {
        format!("sph/{}", self.kernel.name())
    }

    fn force_reach(&self) -> T {
        self.kernel.support()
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
    ) -> T {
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
        let (x, v, m, rho, p, c, h) = (
            &particles.x,
            &particles.v,
            &particles.m,
            &particles.rho,
            &particles.p,
            &particles.c,
            &particles.h,
        );
        let images = nb.images();
        let alpha = T::c(self.viscosity.alpha);
        let beta = T::c(self.viscosity.beta);
        let half = T::c(0.5);
        let balsara = if self.viscosity.balsara {
            Some(&ws.balsara)
        } else {
            None
        };
        let kernel = &self.kernel;
        out.a
            .par_iter_mut()
            .zip(out.du.par_iter_mut())
            .enumerate()
            .for_each(|(i, (ai, dui))| {
                let pi = p[i] / (rho[i] * rho[i]);
                let mut acc = SVector::<T, D>::zeros();
                let mut de = T::zero();
                for &e in nb.of(i) {
                    let (j, img) = unpack(e);
                    let im = &images[img];
                    let xij = x[i] - im.point(&x[j]);
                    let r = xij.norm();
                    if r <= T::zero() {
                        continue;
                    }
                    let dw = half * (kernel.dw_dr::<D>(r, h[i]) + kernel.dw_dr::<D>(r, h[j]));
                    if dw == T::zero() {
                        continue;
                    }
                    let g = xij * (dw / r);
                    let vij = v[i] - im.vector(&v[j]);
                    let w = vij.dot(&xij) / r;
                    let visc = if w < T::zero() {
                        let a_ij = match balsara {
                            Some(f) => alpha * half * (f[i] + f[j]),
                            None => alpha,
                        };
                        let vsig = c[i] + c[j] - beta * w;
                        -half * a_ij * vsig * w / (half * (rho[i] + rho[j]))
                    } else {
                        T::zero()
                    };
                    let pj = p[j] / (rho[j] * rho[j]);
                    acc -= g * (m[j] * (pi + pj + visc));
                    de += m[j] * (pi + half * visc) * vij.dot(&g);
                }
                *ai = acc;
                *dui = de;
            });
        Ok(())
    }
}
