//! The blob test of Agertz et al. (2007) as run by Cha, Inutsuka & Nayakshin (2010, §4.4): a
//! dense, cold blob at rest in pressure equilibrium with a hot ambient wind.
//!
//! Box [−2, 30] × [−6, 6], periodic along both axes (the paper does not state its boundaries;
//! Agertz et al. 2007 used a periodic box, and a periodic box keeps the wind's inflow and
//! outflow exact: in 2.5 τ_KH,blob the wind crosses the box's length less than once). Ambient
//! density ρ_a = 1 and sound speed c_a = 1, moving +x at Mach 5; blob of radius r_b = 1 at the
//! origin, density χ ρ_a with χ = 10, at rest; uniform pressure P₀ = ρ_a c_a²/γ, γ = 5/3, so the
//! blob's temperature is the ambient's over χ.
//!
//! The particles are copies of one periodic [`Glass`]: the ambient tiles the box with glass
//! cubes of side `tile` (the box's sides are whole numbers of tiles), the blob tiles the square
//! around it with cubes of side `tile`/√χ. Every particle then has the mass ρ_a tile²/n of the
//! glass's n particles. Ambient particles inside the blob and blob particles outside it are
//! dropped. The paper's 7688 blob and 93139 ambient particles are a glass of n ≈ 3 910 (62.5²)
//! at the default tile side 4. Tag 0 marks the ambient, 1 the blob.
//!
//! Time scales: the cloud-crushing time of Klein et al. (1994), the paper's Eq. 26,
//! τ_cc = r_b √χ / v_a (0.632 here; the paper states 0.63), and its Eq. 27,
//! τ_KH,blob = 1.6 × 2 τ_cc.

use nalgebra::SVector;

use super::Scene;
use super::glass::Glass;
use crate::domain::{Boundary, Domain};
use crate::eos::IdealGas;
use crate::error::{Error, Result};
use crate::particles::{ParticleInit, Particles};
use crate::real::Real;

/// Parameters of the blob test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blob {
    /// Box corners.
    pub lo: [f64; 2],
    pub hi: [f64; 2],
    /// Blob radius r_b (centred at the origin).
    pub radius: f64,
    /// Density contrast χ = ρ_blob/ρ_a.
    pub chi: f64,
    /// Ambient density ρ_a and sound speed c_a.
    pub rho_ambient: f64,
    pub c_ambient: f64,
    /// Mach number of the ambient wind (+x).
    pub mach: f64,
    pub gamma: f64,
    /// Side of the ambient's glass tiles.
    pub tile: f64,
}

impl Blob {
    /// §4.4 of Cha, Inutsuka & Nayakshin (2010).
    pub fn cin10() -> Self {
        Self {
            lo: [-2.0, -6.0],
            hi: [30.0, 6.0],
            radius: 1.0,
            chi: 10.0,
            rho_ambient: 1.0,
            c_ambient: 1.0,
            mach: 5.0,
            gamma: 5.0 / 3.0,
            tile: 4.0,
        }
    }

    /// Uniform pressure P₀ = ρ_a c_a²/γ.
    pub fn pressure(&self) -> f64 {
        self.rho_ambient * self.c_ambient * self.c_ambient / self.gamma
    }

    /// Wind speed v_a = Mach × c_a.
    pub fn v_ambient(&self) -> f64 {
        self.mach * self.c_ambient
    }

    /// Specific internal energy of the ambient, P₀/((γ − 1) ρ_a); the blob's is this over χ.
    pub fn u_ambient(&self) -> f64 {
        self.pressure() / ((self.gamma - 1.0) * self.rho_ambient)
    }

    /// Cloud-crushing time τ_cc = r_b √χ / v_a (Eq. 26).
    pub fn tau_cc(&self) -> f64 {
        self.radius * self.chi.sqrt() / self.v_ambient()
    }

    /// KHI time of the blob, τ_KH,blob = 1.6 × 2 τ_cc (Eq. 27).
    pub fn tau_kh(&self) -> f64 {
        1.6 * 2.0 * self.tau_cc()
    }

    /// The periodic box and the gas of the scene, without its particles.
    pub fn frame<T: Real>(&self) -> Result<(Domain<T, 2>, IdealGas<T>)> {
        let domain = Domain::new(
            SVector::from(self.lo).map(|c| T::c(c)),
            SVector::from(self.hi).map(|c| T::c(c)),
            [Boundary::Periodic; 2],
        )?;
        Ok((domain, IdealGas::new(T::c(self.gamma))?))
    }

    /// The scene made of copies of `glass` (module docs), h = η (m/ρ)^{1/2} of each particle's
    /// region. The box sides must be whole numbers of `tile`.
    pub fn build<T: Real>(&self, glass: &Glass<2>, eta: f64) -> Result<Scene<T, 2>> {
        crate::error::positive("chi", self.chi)?;
        crate::error::positive("radius", self.radius)?;
        if glass.is_empty() {
            return Err(Error::Empty);
        }
        let (domain, eos) = self.frame::<T>()?;
        let (lo, hi) = (SVector::from(self.lo), SVector::from(self.hi));
        let m = self.rho_ambient * self.tile * self.tile / glass.len() as f64;
        let r2 = self.radius * self.radius;
        let inside = |x: &SVector<f64, 2>| x.norm_squared() < r2;
        let ambient: Vec<SVector<f64, 2>> = glass
            .tile::<f64>(lo, hi, self.tile)?
            .into_iter()
            .filter(|x| !inside(x))
            .collect();
        let side = self.tile / self.chi.sqrt();
        let k = (self.radius / side).ceil();
        let blob: Vec<SVector<f64, 2>> = glass
            .tile::<f64>(SVector::repeat(-k * side), SVector::repeat(k * side), side)?
            .into_iter()
            .filter(inside)
            .collect();
        let (na, nb) = (ambient.len(), blob.len());
        let rho_b = self.chi * self.rho_ambient;
        let h = |rho: f64| T::c(eta * (m / rho).sqrt());
        let mut v = vec![SVector::<T, 2>::new(T::c(self.v_ambient()), T::zero()); na];
        v.resize(na + nb, SVector::zeros());
        let mut u = vec![T::c(self.u_ambient()); na];
        u.resize(na + nb, T::c(self.u_ambient() / self.chi));
        let mut hs = vec![h(self.rho_ambient); na];
        hs.resize(na + nb, h(rho_b));
        let mut tag = vec![0u32; na];
        tag.resize(na + nb, 1);
        let particles = Particles::new(ParticleInit {
            x: ambient
                .into_iter()
                .chain(blob)
                .map(|x| x.map(|c| T::c(c)))
                .collect(),
            v,
            m: vec![T::c(m); na + nb],
            u,
            h: hs,
        })?
        .with_tags(tag)?;
        Ok(Scene {
            domain,
            eos,
            particles,
        })
    }

    /// The cloud fraction of Agertz et al. (2007): the mass of particles with ρ > 0.64 ρ_blob
    /// and temperature below 0.9 of the ambient's (u < 0.9 u_a for one ideal gas), over the
    /// initial blob mass π r_b² χ ρ_a.
    pub fn cloud_fraction<T: Real, const D: usize>(&self, p: &Particles<T, D>) -> f64 {
        let (rho_min, u_max) = (0.64 * self.chi * self.rho_ambient, 0.9 * self.u_ambient());
        let mass: f64 = (0..p.len())
            .filter(|&i| p.rho[i].to_f64() > rho_min && p.u[i].to_f64() < u_max)
            .map(|i| p.m[i].to_f64())
            .sum();
        mass / (std::f64::consts::PI * self.radius * self.radius * self.chi * self.rho_ambient)
    }
}
