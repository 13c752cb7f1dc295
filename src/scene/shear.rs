//! The smooth shear layer of McNally et al. (2012), gsph's reference scene for cost.
//!
//! Periodic unit box; density 1 | 2 | 1 (the dense band in 0.25 < y < 0.75) and x-velocity
//! +0.5 | −0.5 | +0.5 joined by McNally's exponential ramps of scale L = 0.025;
//! v_y = 0.01 sin 4πx; P = 2.5; γ = 5/3. Particles sit on a cell-centred nx × nx lattice with
//! masses m_i = ρ(y_i) Δx² and h = η Δx; tag 1 marks particles starting in the dense band.

use nalgebra::SVector;

use crate::domain::{Boundary, Domain};
use crate::eos::IdealGas;
use crate::error::Result;
use crate::particles::{ParticleInit, Particles};
use crate::real::Real;
use crate::scene::Scene;

const RHO1: f64 = 1.0;
const RHO2: f64 = 2.0;
const V1: f64 = 0.5;
const V2: f64 = -0.5;
const L_RAMP: f64 = 0.025;
const P0: f64 = 2.5;
const GAMMA: f64 = 5.0 / 3.0;
const VY_AMP: f64 = 0.01;

/// McNally's smoothed profile of a quantity with value `a` outside and `b` inside the band.
fn ramp(y: f64, a: f64, b: f64) -> f64 {
    let m = 0.5 * (a - b);
    if y < 0.25 {
        a - m * ((y - 0.25) / L_RAMP).exp()
    } else if y < 0.5 {
        b + m * ((0.25 - y) / L_RAMP).exp()
    } else if y < 0.75 {
        b + m * ((y - 0.75) / L_RAMP).exp()
    } else {
        a - m * ((0.75 - y) / L_RAMP).exp()
    }
}

/// The shear layer on an nx × nx lattice, h = η Δx with the scheme's η.
pub fn shear_layer<T: Real>(nx: usize, eta: f64) -> Result<Scene<T, 2>> {
    let domain = Domain::new(
        SVector::<T, 2>::zeros(),
        SVector::<T, 2>::repeat(T::one()),
        [Boundary::Periodic; 2],
    )?;
    let eos = IdealGas::new(T::c(GAMMA))?;
    let dx = 1.0 / nx as f64;
    let n = nx * nx;
    let (mut x, mut v, mut m, mut u, mut h, mut tag) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for ky in 0..nx {
        let y = (ky as f64 + 0.5) * dx;
        let rho = ramp(y, RHO1, RHO2);
        let vx = ramp(y, V1, V2);
        for kx in 0..nx {
            let xx = (kx as f64 + 0.5) * dx;
            let vy = VY_AMP * (4.0 * std::f64::consts::PI * xx).sin();
            x.push(SVector::<T, 2>::new(T::c(xx), T::c(y)));
            v.push(SVector::<T, 2>::new(T::c(vx), T::c(vy)));
            m.push(T::c(rho * dx * dx));
            u.push(T::c(P0 / ((GAMMA - 1.0) * rho)));
            h.push(T::c(eta * dx));
            tag.push(u32::from(y > 0.25 && y < 0.75));
        }
    }
    let particles = Particles::new(ParticleInit { x, v, m, u, h })?.with_tags(tag)?;
    Ok(Scene {
        domain,
        eos,
        particles,
    })
}
