//! Density summation with the smoothing length set from the density.
//!
//! ρ_i = Σ_j m_j W(r_ij, h_i) (self term included) and, in [`HMode::Adaptive`],
//! h_i = η (m_i / ρ_i)^{1/D} solved together with the sum by a safeguarded Newton iteration on
//! F(h) = ρ(h) − m_i (η/h)^D, to |Δh| ≤ tol · h. [`compute_density_dh`] also returns ∂ρ_i/∂h_i,
//! from which standard SPH forms its grad-h factor Ω_i (on by default,
//! [`crate::StandardSph::grad_h`]).
//! Each particle is solved independently (gather form), in parallel with rayon; the result does
//! not depend on the number of threads.

use nalgebra::SVector;
use rayon::prelude::*;

use crate::domain::Domain;
use crate::eos::IdealGas;
use crate::error::{Error, Quantity, Result, positive};
use crate::kernel::Kernel;
use crate::neighbours::{Neighbours, Reach};
use crate::particles::Particles;
use crate::real::{Real, with_batch_lanes};

/// How smoothing lengths are set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HMode {
    /// Keep the particles' h; η records the h/Δx they were made with.
    Fixed { eta: f64 },
    /// h_i = η (m_i/ρ_i)^{1/D}, iterated to |Δh|/h ≤ `tol` within `max_iter` Newton steps.
    Adaptive { eta: f64, tol: f64, max_iter: u32 },
}

impl HMode {
    /// η in h = η (m/ρ)^{1/D}.
    pub fn eta(&self) -> f64 {
        match *self {
            HMode::Fixed { eta } | HMode::Adaptive { eta, .. } => eta,
        }
    }

    /// η and the tolerance must be finite and positive, and at least one iteration allowed.
    pub fn validate(&self) -> Result<()> {
        positive("eta", self.eta())?;
        if let HMode::Adaptive { tol, max_iter, .. } = *self {
            positive("tol", tol)?;
            if max_iter == 0 {
                return Err(Error::InvalidParameter {
                    name: "max_iter",
                    value: 0.0,
                    reason: "must be at least 1",
                });
            }
        }
        Ok(())
    }

    /// Adaptive h with η and the default tolerance (1e-6 relative in f64, 1e-4 in f32; use
    /// [`HMode::Adaptive`] directly for another value).
    pub fn adaptive<T: Real>(eta: f64) -> Self {
        let tol = if T::eps().to_f64() < 1e-10 {
            1e-6
        } else {
            1e-4
        };
        HMode::Adaptive {
            eta,
            tol,
            max_iter: 50,
        }
    }
}

/// Search margin: the gather list is built with this factor on h so that h can grow inside
/// one build. 1.1 keeps the list short (2-D lattice at 3 h × 1.1: 69 entries, against 107 at
/// 1.3); h changes by far less per step. A particle whose h would leave the list is clamped and
/// the lists are rebuilt with [`RETRY_MARGIN`] around the clamped h, so a run can still start
/// from smoothing lengths far off (up to 1.1 · 1.5⁷ ≈ 19× too small in one call).
pub const MARGIN: f64 = 1.1;

/// Search margin of the rebuilds after a clamp (see [`MARGIN`]).
pub const RETRY_MARGIN: f64 = 1.5;

/// Computes ρ, P and c of every particle (and h in adaptive mode). Reuses `nb` for the gather
/// lists.
pub fn compute_density<T: Real, const D: usize, K: Kernel<T>>(
    kernel: &K,
    eos: &IdealGas<T>,
    domain: &Domain<T, D>,
    particles: &mut Particles<T, D>,
    nb: &mut Neighbours<T, D>,
    mode: HMode,
) -> Result<()> {
    compute_density_dh(kernel, eos, domain, particles, nb, mode, &mut Vec::new())
}

/// [`compute_density`] that also returns ∂ρ_i/∂h_i at fixed positions (for grad-h terms:
/// Ω_i = 1 + h_i/(D ρ_i) ∂ρ_i/∂h_i).
pub fn compute_density_dh<T: Real, const D: usize, K: Kernel<T>>(
    kernel: &K,
    eos: &IdealGas<T>,
    domain: &Domain<T, D>,
    particles: &mut Particles<T, D>,
    nb: &mut Neighbours<T, D>,
    mode: HMode,
    drho_dh: &mut Vec<T>,
) -> Result<()> {
    mode.validate()?;
    let support = kernel.support();
    drho_dh.resize(particles.len(), T::zero());
    match mode {
        HMode::Fixed { .. } => {
            nb.build(domain, &particles.x, &particles.h, support, Reach::Gather)?;
            let (x, m, h) = (&particles.x, &particles.m, &particles.h);
            let nbr = &*nb;
            particles
                .rho
                .par_iter_mut()
                .zip(drho_dh.par_iter_mut())
                .enumerate()
                .for_each(|(i, (rho, dh))| {
                    (*rho, *dh) = density_sum(kernel, nbr, x, m, i, h[i]);
                });
        }
        HMode::Adaptive { eta, tol, max_iter } => {
            // A few rounds: a particle whose h wants to leave the searched range is clamped and
            // the lists are rebuilt around the larger h.
            for round in 0..8 {
                let margin = T::c(if round == 0 { MARGIN } else { RETRY_MARGIN });
                nb.build_with_margin(
                    domain,
                    &particles.x,
                    &particles.h,
                    support,
                    margin,
                    Reach::Gather,
                )?;
                let Particles { x, m, h, rho, .. } = &mut *particles;
                let (x, m, nbr) = (&*x, &*m, &*nb);
                // A tolerance below the precision cannot be met: floor it at 64 ε of the type.
                let tol = tol.max(64.0 * T::eps().to_f64());
                // Whether any h was clamped, and the failure of the lowest index (as a serial
                // loop would report it, whatever the number of threads).
                let (grow, failed) = h
                    .par_iter_mut()
                    .zip(rho.par_iter_mut())
                    .zip(drho_dh.par_iter_mut())
                    .enumerate()
                    .map(|(i, ((h, rho), dh))| {
                        let solved = solve_h(
                            kernel,
                            nbr,
                            x,
                            m,
                            i,
                            *h,
                            *h * margin,
                            T::c(eta),
                            T::c(tol),
                            max_iter,
                        );
                        match solved {
                            Ok((hn, rn, dn, clamped)) => {
                                (*h, *rho, *dh) = (hn, rn, dn);
                                (clamped, None)
                            }
                            Err(e) => (false, Some((i, e))),
                        }
                    })
                    .reduce(
                        || (false, None),
                        |a, b| (a.0 | b.0, first_failure(a.1, b.1)),
                    );
                if let Some((_, e)) = failed {
                    return Err(e);
                }
                if !grow {
                    break;
                }
                if round == 7 {
                    let i = particles
                        .h
                        .iter()
                        .enumerate()
                        .max_by(|a, b| a.1.partial_cmp(b.1).unwrap_or(std::cmp::Ordering::Equal))
                        .map(|(i, _)| i)
                        .unwrap_or(0);
                    return Err(Error::SmoothingLengthIteration {
                        index: i,
                        iterations: max_iter,
                        h: particles.h[i].to_f64(),
                        when: None,
                    });
                }
            }
        }
    }
    update_thermo(eos, particles)
}

/// Sets P and c from ρ and u; fails on a non-positive or non-finite density or pressure.
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(a > b)` is true for NaN, which must fail the check"
)]
pub fn update_thermo<T: Real, const D: usize>(
    eos: &IdealGas<T>,
    particles: &mut Particles<T, D>,
) -> Result<()> {
    let Particles { rho, u, p, c, .. } = particles;
    let failed = p
        .par_iter_mut()
        .zip(c.par_iter_mut())
        .zip(rho.par_iter().zip(u.par_iter()))
        .enumerate()
        .map(|(i, ((p, c), (&rho, &u)))| {
            let bad = |quantity, value: T| {
                Some((
                    i,
                    Error::Unphysical {
                        index: i,
                        quantity,
                        value: value.to_f64(),
                        when: None,
                    },
                ))
            };
            if !(rho > T::zero()) || !rho.to_f64().is_finite() {
                return bad(Quantity::Density, rho);
            }
            let pressure = eos.pressure(rho, u);
            if !(pressure > T::zero()) || !pressure.to_f64().is_finite() {
                return bad(Quantity::Pressure, pressure);
            }
            (*p, *c) = (pressure, eos.sound_speed(rho, pressure));
            None
        })
        .reduce(|| None, first_failure);
    match failed {
        Some((_, e)) => Err(e),
        None => Ok(()),
    }
}

/// Of two failures of a parallel pass over the particles, the one of the lower index.
fn first_failure(a: Option<(usize, Error)>, b: Option<(usize, Error)>) -> Option<(usize, Error)> {
    match (a, b) {
        (Some(a), Some(b)) => Some(if b.0 < a.0 { b } else { a }),
        (a, b) => a.or(b),
    }
}

/// ρ_i(h) and ∂ρ_i/∂h over the gather list (self term included): one shape-function call per
/// neighbour, W = σ f(q)/h^D, ∂W/∂h = −σ (D f + q f')/h^{D+1}. The shape function is taken in
/// batches of 8 neighbours in `f64`, 16 in `f32` (`real::with_batch_lanes`).
#[inline(always)]
fn density_sum<T: Real, const D: usize, K: Kernel<T>>(
    kernel: &K,
    nb: &Neighbours<T, D>,
    x: &[SVector<T, D>],
    m: &[T],
    i: usize,
    h: T,
) -> (T, T) {
    with_batch_lanes!(T, |LANES| density_sum_in::<T, D, K, LANES>(
        kernel, nb, x, m, i, h
    ))
}

/// [`density_sum`] in batches of `LANES`.
#[inline(always)]
fn density_sum_in<T: Real, const D: usize, K: Kernel<T>, const LANES: usize>(
    kernel: &K,
    nb: &Neighbours<T, D>,
    x: &[SVector<T, D>],
    m: &[T],
    i: usize,
    h: T,
) -> (T, T) {
    let inv_h = T::one() / h;
    let dim = T::c(D as f64);
    let (f0, _) = kernel.f_df(T::zero(), D);
    let mut sf = m[i] * f0;
    let mut sdf = m[i] * dim * f0;
    let support = kernel.support();
    // The neighbours within the support in batches of LANES: the shape function lane by lane
    // ([`Kernel::f_df_batch`]), the sums in list order.
    let (mut q, mut mj) = ([T::zero(); LANES], [T::zero(); LANES]);
    let mut n = 0;
    let mut add = |q: &[T; LANES], mj: &[T; LANES], n: usize| {
        let (f, df) = kernel.f_df_batch(q, D);
        for k in 0..n {
            sf += mj[k] * f[k];
            sdf += mj[k] * (dim * f[k] + q[k] * df[k]);
        }
    };
    // Coincident mirror images (r = 0) are kept: they are the wall's own contribution.
    for pair in nb.pairs(i, x) {
        let qk = pair.r * inv_h;
        if qk >= support {
            continue;
        }
        (q[n], mj[n]) = (qk, m[pair.j]);
        n += 1;
        if n == LANES {
            add(&q, &mj, n);
            n = 0;
        }
    }
    add(&q, &mj, n);
    let norm = kernel.sigma(D) * inv_h.powi(D as i32);
    (norm * sf, -norm * inv_h * sdf)
}

/// Safeguarded Newton iteration for h_i. Returns (h, ρ, ∂ρ/∂h, clamped): `clamped` when the solution
/// lies beyond `h_cap`, the largest h the current list can serve.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn solve_h<T: Real, const D: usize, K: Kernel<T>>(
    kernel: &K,
    nb: &Neighbours<T, D>,
    x: &[SVector<T, D>],
    m: &[T],
    i: usize,
    h0: T,
    h_cap: T,
    eta: T,
    tol: T,
    max_iter: u32,
) -> Result<(T, T, T, bool)> {
    let dim = T::c(D as f64);
    let target = |h: T| m[i] * (eta / h).powi(D as i32);
    let mut h = h0.min(h_cap);
    // Bracket: F(lo) < 0 <= F(hi) once `hi_known`.
    let mut lo = T::zero();
    let mut hi = h_cap;
    let mut hi_known = false;
    for _ in 0..max_iter {
        let (rho, drho) = density_sum(kernel, nb, x, m, i, h);
        let t = target(h);
        let f = rho - t;
        if f < T::zero() {
            lo = h;
            if h >= h_cap {
                // The solution lies beyond the searched range.
                return Ok((h_cap, rho, drho, true));
            }
        } else {
            hi = h;
            hi_known = true;
        }
        let df = drho + dim * t / h;
        if df > T::zero() {
            let newton = h - f / df;
            if (newton - h).abs() <= tol * h && newton <= h_cap {
                // ρ at the converged h to first order in the last update (the neglected term is
                // O(tol²) relative): saves a pass over the neighbours.
                return Ok((newton, rho + drho * (newton - h), drho, false));
            }
        }
        // Safeguarded step: Newton within a factor 1.5 and inside the bracket, else bisection
        // (or growth towards the cap while no upper bound is known).
        let mut next = if df > T::zero() {
            h - f / df
        } else {
            h * T::c(1.2)
        };
        next = next.min(h * T::c(1.5)).max(h * T::c(0.6));
        if !(next > lo && next < hi) {
            next = if hi_known {
                (lo + hi) * T::c(0.5)
            } else {
                (h * T::c(1.5)).min(h_cap)
            };
        }
        if hi_known && (hi - lo) <= tol * lo {
            let (rho, drho) = density_sum(kernel, nb, x, m, i, next);
            return Ok((next, rho, drho, false));
        }
        h = next.min(h_cap);
    }
    Err(Error::SmoothingLengthIteration {
        index: i,
        iterations: max_iter,
        h: h.to_f64(),
        when: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::ParticleInit;

    /// Of several particles with a bad state (non-positive pressures at 9 000, 1 234 and
    /// 5 000, a NaN density at 7 000), the parallel pass names the lowest index, 1 234, as a
    /// serial loop would, on one, two and four threads; the good particles get P and c.
    #[test]
    fn update_thermo_names_the_lowest_failing_particle() {
        let n = 10_000;
        let mut p = Particles::new(ParticleInit {
            x: vec![SVector::<f64, 1>::zeros(); n],
            v: vec![SVector::zeros(); n],
            m: vec![1.0; n],
            u: vec![1.0; n],
            h: vec![1.0; n],
        })
        .unwrap();
        p.rho.fill(2.0);
        for i in [9_000, 1_234, 5_000] {
            p.u[i] = -1.0;
        }
        p.rho[7_000] = f64::NAN;
        let eos = IdealGas::new(1.4).unwrap();
        for threads in [1, 2, 4] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            match pool.install(|| update_thermo(&eos, &mut p)) {
                Err(Error::Unphysical {
                    index, quantity, ..
                }) => assert_eq!((index, quantity), (1_234, Quantity::Pressure), "{threads}"),
                other => panic!("{threads} threads: {other:?}"),
            }
            // Written where the state is good (they start at zero).
            let good = eos.pressure(2.0, 1.0);
            assert_eq!((p.p[0], p.p[n - 1]), (good, good));
            assert_eq!(p.c[n - 1], eos.sound_speed(2.0, good));
        }
    }
}
