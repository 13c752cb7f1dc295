//! Shared helpers for the integration tests.
#![allow(dead_code)]

use gsph::nalgebra::SVector;

/// SplitMix64: a small deterministic generator for test configurations.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    pub fn vector<const D: usize>(&mut self, lo: f64, hi: f64) -> SVector<f64, D> {
        SVector::from_fn(|_, _| self.range(lo, hi))
    }
}

use gsph::scene::lattice;
use gsph::{Boundary, Domain, IdealGas, Particles};

/// A periodic box [0, L]^D with a jittered lattice of `n` points per axis, uniform density 1 and
/// pressure `p0`, random velocities of amplitude `vamp` (seeded), h = η Δx.
pub fn random_box<const D: usize>(
    seed: u64,
    n: usize,
    vamp: f64,
    eta: f64,
) -> (Domain<f64, D>, IdealGas<f64>, Particles<f64, D>) {
    let mut rng = Rng(seed);
    let len = 1.0;
    let dx = len / n as f64;
    let domain =
        Domain::uniform(SVector::zeros(), SVector::repeat(len), Boundary::Periodic).unwrap();
    let mut x = lattice(SVector::zeros(), SVector::repeat(len), [n; D]);
    for p in &mut x {
        for a in 0..D {
            p[a] += rng.range(-0.1, 0.1) * dx;
        }
    }
    let np = x.len();
    let eos = IdealGas::new(5.0 / 3.0).unwrap();
    let v = (0..np).map(|_| rng.vector::<D>(-vamp, vamp)).collect();
    let m = vec![dx.powi(D as i32); np];
    let u = (0..np)
        .map(|_| eos.energy(1.0, 1.0) * rng.range(0.9, 1.1))
        .collect();
    let p = Particles::new(gsph::ParticleInit {
        x,
        v,
        m,
        u,
        h: vec![eta * dx; np],
    })
    .unwrap();
    (domain, eos, p)
}
