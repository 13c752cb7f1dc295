//! A density step in pressure equilibrium: the scene of Fig. 1 of Cha, Inutsuka & Nayakshin
//! (2010), on which standard SPH's momentum equation (their Eq. 10) gives a spurious repulsion.
//!
//! Particles at rest on lattices of equal mass m, a dense slab ρ_d = R ρ_l at 0 ≤ x < T_d and a
//! light slab ρ_l = 1 at T_d ≤ x < T_d + T_l, in a box periodic on every axis, so the step has
//! two interfaces, x = T_d and x = 0 ≡ T_d + T_l (mirror images). Every particle has the
//! pressure P₀ of the layer densities: u = P₀/((γ − 1) ρ).
//!
//! The resolution is the light spacing Δ_l = 1/a (`columns` = a); the light slab has `slab_rows`
//! rows, T_l = `slab_rows` Δ_l, and the dense slab the whole number of rows nearest to that
//! thickness, T_d ≈ T_l.
//! - 1-D: light spacing Δ_l, dense spacing Δ_l/R; m = Δ_l.
//! - 2-D: y is periodic with width 1. The light lattice is square (Δ_l in x and y); the dense
//!   lattice has c = round(√R a) columns along y (Δ_y = 1/c, commensurate with the width) and
//!   the x spacing Δ_x = Δ_l²/(R Δ_y) that gives exactly R times the light number density;
//!   m = Δ_l².

use nalgebra::SVector;

use super::Scene;
use crate::domain::{Boundary, Domain};
use crate::eos::IdealGas;
use crate::error::{Error, Result};
use crate::particles::{ParticleInit, Particles};
use crate::real::Real;

/// The density step: density ratio, resolution, slab thickness, gas and pressure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DensityStep {
    /// R = ρ_d/ρ_l, finite and at least 1.
    pub ratio: f64,
    /// a = 1/Δ_l, the light-side columns per unit length (at least 1).
    pub columns: usize,
    /// Rows of the light slab (at least 1), T_l = `slab_rows`/a.
    pub slab_rows: usize,
    /// γ of the ideal gas.
    pub gamma: f64,
    /// The uniform pressure P₀, finite and positive.
    pub pressure: f64,
}

/// The lattice of a [`DensityStep`] in f64, with the row structure the force profile of
/// Fig. 1 is measured on.
#[derive(Clone, Debug, PartialEq)]
pub struct StepLattice<const D: usize> {
    /// Positions: dense rows first (outward from x = 0), then light rows; within a row, y
    /// upwards.
    pub x: Vec<SVector<f64, D>>,
    /// The layer density of each particle (R or 1).
    pub rho: Vec<f64>,
    /// The lattice row (a plane of equal x) of each particle, indexing `row_x`.
    pub row: Vec<u32>,
    /// The x coordinate of each row.
    pub row_x: Vec<f64>,
    /// The particle mass, ρ_l Δ_l^D.
    pub m: f64,
    /// The box.
    pub lo: SVector<f64, D>,
    pub hi: SVector<f64, D>,
    /// The interface with the light side at larger x, x = T_d (the other is at x = 0).
    pub x_a: f64,
    /// The light spacing Δ_l = 1/a.
    pub dx_l: f64,
}

impl DensityStep {
    /// The step of their Fig. 1: ratio R (2 and 10 in the figure) at `columns` light columns,
    /// 32 light rows, γ = 5/3, P₀ = 1.
    pub fn cin10(ratio: f64, columns: usize) -> Self {
        Self {
            ratio,
            columns,
            slab_rows: 32,
            gamma: 5.0 / 3.0,
            pressure: 1.0,
        }
    }

    /// The light density ρ_l (1).
    pub fn rho_light(&self) -> f64 {
        1.0
    }

    /// The time sound takes to cross the light slab, T_l / c_l with c_l = √(γ P₀/ρ_l).
    pub fn crossing_time(&self) -> f64 {
        let t_l = self.slab_rows as f64 / self.columns as f64;
        t_l / (self.gamma * self.pressure / self.rho_light()).sqrt()
    }

    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "`!(x > 0)` is true for NaN, which must be refused"
    )]
    fn check(&self, dim: usize) -> Result<()> {
        let bad = |name, value: f64, reason| {
            Err(Error::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        if dim != 1 && dim != 2 {
            return bad(
                "dim",
                dim as f64,
                "the density step is laid out in 1 or 2 dimensions",
            );
        }
        if !(self.ratio.is_finite() && self.ratio >= 1.0) {
            return bad("ratio", self.ratio, "must be finite and at least 1");
        }
        if self.columns == 0 {
            return bad("columns", 0.0, "must be at least 1");
        }
        if self.slab_rows == 0 {
            return bad("slab_rows", 0.0, "must be at least 1");
        }
        if !(self.pressure.is_finite() && self.pressure > 0.0) {
            return bad("pressure", self.pressure, "must be finite and positive");
        }
        Ok(())
    }

    /// The lattices (in f64) in `D` = 1 or 2 dimensions; another `D`, a ratio below 1 or not
    /// finite, zero columns or rows, or a pressure not finite and positive is an
    /// [`Error::InvalidParameter`] naming it.
    pub fn lattice<const D: usize>(&self) -> Result<StepLattice<D>> {
        self.check(D)?;
        let a = self.columns;
        let r = self.ratio;
        let dx_l = 1.0 / a as f64;
        let n_l = self.slab_rows;
        let (dx_d, ny_l, ny_d, width) = if D == 1 {
            (dx_l / r, 1usize, 1usize, 1.0)
        } else {
            let c = ((r.sqrt() * a as f64).round() as usize).max(1);
            let dy_d = 1.0 / c as f64;
            (dx_l * dx_l / (r * dy_d), a, c, 1.0)
        };
        // Dense rows: T_d ≈ T_l.
        let n_d = (n_l as f64 * dx_l / dx_d).round() as usize;
        let t_d = n_d as f64 * dx_d;
        let t_l = n_l as f64 * dx_l;
        let rho_l = self.rho_light();
        let m = rho_l * if D == 1 { dx_l } else { dx_l * dx_l };
        let mut x = Vec::new();
        let mut row = Vec::new();
        let mut row_x = Vec::new();
        let mut rho = Vec::new();
        let mut push_rows = |n_rows: usize, dx: f64, x0: f64, ny: usize, density: f64| {
            for k in 0..n_rows {
                let xr = x0 + (k as f64 + 0.5) * dx;
                let id = row_x.len() as u32;
                row_x.push(xr);
                for jy in 0..ny {
                    let mut p = SVector::<f64, D>::zeros();
                    p[0] = xr;
                    if D == 2 {
                        p[1] = (jy as f64 + 0.5) * width / ny as f64;
                    }
                    x.push(p);
                    row.push(id);
                    rho.push(density);
                }
            }
        };
        push_rows(n_d, dx_d, 0.0, ny_d, r * rho_l);
        push_rows(n_l, dx_l, t_d, ny_l, rho_l);
        let lo = SVector::<f64, D>::zeros();
        let mut hi = SVector::<f64, D>::repeat(width);
        hi[0] = t_d + t_l;
        Ok(StepLattice {
            x,
            rho,
            row,
            row_x,
            m,
            lo,
            hi,
            x_a: t_d,
            dx_l,
        })
    }

    /// The scene in precision `T`: the lattice at rest, u = P₀/((γ − 1) ρ) and
    /// h = η (m/ρ)^{1/D} from the layer densities ρ (computed in f64), periodic on every axis.
    pub fn scene<T: Real, const D: usize>(&self, eta: f64) -> Result<Scene<T, D>> {
        let lat = self.lattice::<D>()?;
        let gas = IdealGas::<f64>::new(self.gamma)?;
        let n = lat.x.len();
        let h = lat
            .rho
            .iter()
            .map(|&rho| T::c(eta * (lat.m / rho).powf(1.0 / D as f64)))
            .collect();
        let u = lat
            .rho
            .iter()
            .map(|&rho| T::c(gas.energy(rho, self.pressure)))
            .collect();
        let particles = Particles::new(ParticleInit {
            x: lat.x.iter().map(|p| p.map(T::c)).collect(),
            v: vec![SVector::zeros(); n],
            m: vec![T::c(lat.m); n],
            u,
            h,
        })?;
        Ok(Scene {
            domain: Domain::new(lat.lo.map(T::c), lat.hi.map(T::c), [Boundary::Periodic; D])?,
            eos: IdealGas::new(T::c(self.gamma))?,
            particles,
        })
    }
}
