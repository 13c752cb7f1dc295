//! The Kelvin-Helmholtz tests of Cha, Inutsuka & Nayakshin (2010, §4.1-4.3): two layers in
//! pressure equilibrium sliding past each other, with a seeded mode.
//!
//! Box [0, W] × [−H, H] (W = 1/3, H = 1/6), periodic in x, mirror walls at y = ±H. Upper layer
//! (y > 0) density ρ_u moving +x at Mach M_u of its own sound speed, lower layer density χ ρ_u
//! moving −x at Mach M_l; uniform pressure P₀; γ = 5/3. The seed is their Eq. 24,
//! v_y = A₀ sin(2πx/λ) for |y| < 0.05, with λ = 1/6 and A₀ = v_shear/40. The particles are the
//! equal-mass lattices of [`TwoLayer`] (aligned for §4.1-4.2, staggered, i.e. rotated by 45°,
//! for §4.3), u = P₀/((γ−1)ρ_layer), h = η (m/ρ_layer)^{1/2}; tag 0 marks the upper layer, 1
//! the lower. The KHI time is their Eq. 25, τ_KH = λ(ρ_u + ρ_l)/(v_shear √(ρ_u ρ_l)).

use nalgebra::SVector;

use super::Scene;
use super::two_layer::{Rows, TwoLayer};
use crate::domain::{Boundary, Domain};
use crate::eos::IdealGas;
use crate::error::Result;
use crate::particles::{ParticleInit, Particles};
use crate::real::Real;

/// Parameters of a two-layer KHI set-up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Khi {
    /// Upper-layer density ρ_u.
    pub rho_u: f64,
    /// Density ratio χ = ρ_l/ρ_u (an integer, so that both lattices fill their halves).
    pub chi: usize,
    /// Mach numbers of the two layers, each of its own sound speed (both positive: the upper
    /// layer moves +x, the lower −x).
    pub mach_u: f64,
    pub mach_l: f64,
    /// Uniform pressure P₀.
    pub p0: f64,
    pub gamma: f64,
    /// Wavelength λ of the seed.
    pub lambda: f64,
    /// A₀/v_shear.
    pub seed_fraction: f64,
    /// The seed acts for |y| < this.
    pub seed_halfwidth: f64,
    /// Periodic width W and layer height H.
    pub width: f64,
    pub height: f64,
    pub rows: Rows,
}

impl Khi {
    /// §4.1: ρ 1 : 2, Mach 0.22 (upper) and 0.3 (lower), P₀ = 2.5.
    pub fn cin10_1to2() -> Self {
        Self {
            rho_u: 1.0,
            chi: 2,
            mach_u: 0.22,
            mach_l: 0.3,
            p0: 2.5,
            gamma: 5.0 / 3.0,
            lambda: 1.0 / 6.0,
            seed_fraction: 1.0 / 40.0,
            seed_halfwidth: 0.05,
            width: 1.0 / 3.0,
            height: 1.0 / 6.0,
            rows: Rows::Aligned,
        }
    }

    /// §4.2: ρ 1 : 10, Mach 0.2 (upper) and 0.63 (lower).
    pub fn cin10_1to10() -> Self {
        Self {
            chi: 10,
            mach_u: 0.2,
            mach_l: 0.63,
            ..Self::cin10_1to2()
        }
    }

    /// §4.3: the 1 : 2 set-up on a lattice rotated by 45° with respect to the flow.
    pub fn cin10_diagonal() -> Self {
        Self {
            rows: Rows::Staggered,
            ..Self::cin10_1to2()
        }
    }

    /// Lower-layer density ρ_l = χ ρ_u.
    pub fn rho_l(&self) -> f64 {
        self.chi as f64 * self.rho_u
    }

    /// Velocities of the upper and lower layers, ±M √(γP₀/ρ).
    pub fn velocities(&self) -> (f64, f64) {
        let c = |rho: f64| (self.gamma * self.p0 / rho).sqrt();
        (self.mach_u * c(self.rho_u), -self.mach_l * c(self.rho_l()))
    }

    /// v_shear = v_u − v_l.
    pub fn v_shear(&self) -> f64 {
        let (u, l) = self.velocities();
        u - l
    }

    /// τ_KH of Eq. 25.
    pub fn tau_kh(&self) -> f64 {
        let (ru, rl) = (self.rho_u, self.rho_l());
        self.lambda * (ru + rl) / (self.v_shear() * (ru * rl).sqrt())
    }

    /// The lattices with `columns` upper-layer columns.
    pub fn layout(&self, columns: usize) -> TwoLayer {
        TwoLayer::isotropic(columns, self.width, self.height, self.chi, self.rows)
    }

    /// The scene with `columns` upper-layer columns and h = η (m/ρ)^{1/2}.
    pub fn build<T: Real>(&self, columns: usize, eta: f64) -> Result<Scene<T, 2>> {
        let domain = Domain::new(
            SVector::<T, 2>::new(T::zero(), T::c(-self.height)),
            SVector::<T, 2>::new(T::c(self.width), T::c(self.height)),
            [Boundary::Periodic, Boundary::Mirror],
        )?;
        let eos = IdealGas::new(T::c(self.gamma))?;
        let lay = self.layout(columns);
        let m = lay.mass(self.rho_u, self.width, self.height);
        let (vu, vl) = self.velocities();
        let a0 = self.seed_fraction * self.v_shear();
        let k = 2.0 * std::f64::consts::PI / self.lambda;
        let pts = lay.positions(0.0, self.width, self.height);
        let n = pts.len();
        let (mut x, mut v, mut u, mut h, mut tag) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        for ([px, py], upper) in pts {
            let rho = if upper { self.rho_u } else { self.rho_l() };
            let vy = if py.abs() < self.seed_halfwidth {
                a0 * (k * px).sin()
            } else {
                0.0
            };
            x.push(SVector::<T, 2>::new(T::c(px), T::c(py)));
            v.push(SVector::<T, 2>::new(
                T::c(if upper { vu } else { vl }),
                T::c(vy),
            ));
            u.push(T::c(self.p0 / ((self.gamma - 1.0) * rho)));
            h.push(T::c(eta * (m / rho).sqrt()));
            tag.push(u32::from(!upper));
        }
        let particles = Particles::new(ParticleInit {
            x,
            v,
            m: vec![T::c(m); n],
            u,
            h,
        })?
        .with_tags(tag)?;
        Ok(Scene {
            domain,
            eos,
            particles,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tau_kh_from_the_stated_parameters() {
        // c_u = √(γ P/ρ_u) = 2.041, c_l = 1.443: v_shear = 0.22 c_u + 0.3 c_l = 0.8821.
        let k = Khi::cin10_1to2();
        let vs = 0.22 * (5.0f64 / 3.0 * 2.5).sqrt() + 0.3 * (5.0f64 / 3.0 * 1.25).sqrt();
        assert!((k.v_shear() / vs - 1.0).abs() < 1e-15);
        let tau = (1.0 / 6.0) * 3.0 / (vs * 2f64.sqrt());
        assert!((k.tau_kh() / tau - 1.0).abs() < 1e-15);
    }

    #[test]
    fn the_scene_is_in_pressure_equilibrium_with_the_seeded_mode() {
        for setup in [Khi::cin10_1to2(), Khi::cin10_1to10(), Khi::cin10_diagonal()] {
            let Scene {
                domain,
                eos,
                particles: p,
            } = setup.build::<f64>(24, 1.5).unwrap();
            domain.check(&p).unwrap();
            let lay = setup.layout(24);
            assert_eq!(p.len(), lay.len());
            let a0 = setup.v_shear() / 40.0;
            for i in 0..p.len() {
                let rho = if p.tag[i] == 0 { 1.0 } else { setup.rho_l() };
                let pressure = eos.pressure(rho, p.u[i]);
                assert!((pressure / 2.5 - 1.0).abs() < 1e-14);
                let (x, y) = (p.x[i][0], p.x[i][1]);
                assert_eq!(p.tag[i] == 0, y > 0.0);
                let want = if y.abs() < 0.05 {
                    a0 * (12.0 * std::f64::consts::PI * x).sin()
                } else {
                    0.0
                };
                assert!((p.v[i][1] - want).abs() < 1e-15);
            }
            // Total mass: ρ_u W H + ρ_l W H.
            let mass: f64 = p.m.iter().sum();
            let want = (1.0 + setup.rho_l()) / 18.0;
            assert!((mass / want - 1.0).abs() < 1e-13);
        }
    }
}
