//! Density summation and the smoothing-length iteration.

use gsph::density::{HMode, compute_density};
use gsph::kernel::{CubicSpline, Gaussian, Kernel};
use gsph::nalgebra::SVector;
use gsph::neighbours::Neighbours;
use gsph::scene::lattice;
use gsph::{Boundary, Domain, IdealGas, ParticleInit, Particles};

use crate::common::Rng;

/// A periodic unit-density lattice of `n` points per axis in [0, 1]^D.
fn uniform<const D: usize>(n: usize, h: f64) -> (Domain<f64, D>, Particles<f64, D>) {
    let domain =
        Domain::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Periodic).unwrap();
    let x = lattice(SVector::zeros(), SVector::repeat(1.0), [n; D]);
    let np = x.len();
    let m = 1.0 / np as f64;
    let p = Particles::new(gsph::ParticleInit {
        x,
        v: vec![SVector::zeros(); np],
        m: vec![m; np],
        u: vec![1.0; np],
        h: vec![h; np],
    })
    .unwrap();
    (domain, p)
}

/// Relative density error of a uniform lattice after the adaptive-h solve, and the worst
/// relative violation of h = η (m/ρ)^{1/D}.
fn lattice_error<K: Kernel<f64>, const D: usize>(kernel: K, eta: f64, n: usize) -> (f64, f64) {
    let dx = 1.0 / n as f64;
    // Start 10 % off the answer so the iteration has work to do.
    let (domain, mut p) = uniform::<D>(n, 1.1 * eta * dx);
    let eos = IdealGas::new(5.0 / 3.0).unwrap();
    let mut nb = Neighbours::new();
    let mode = HMode::Adaptive {
        eta,
        tol: 1e-10,
        max_iter: 50,
    };
    compute_density(&kernel, &eos, &domain, &mut p, &mut nb, mode).unwrap();
    let err = p.rho.iter().map(|r| (r - 1.0).abs()).fold(0.0, f64::max);
    let h_err = (0..p.len())
        .map(|i| (p.h[i] / (eta * (p.m[i] / p.rho[i]).powf(1.0 / D as f64)) - 1.0).abs())
        .fold(0.0, f64::max);
    (err, h_err)
}

/// The Gaussian is truncated at 3h and not renormalised: its deficit is erfc(3) = 2.2e-5 in 1-D,
/// e^-9 = 1.23e-4 in 2-D and 4.4e-4 in 3-D, and the lattice samples the jump at q = 3, which adds
/// an error of the same order (σ_D e^-9 per shell of lattice points). The aliasing error of the
/// smooth part at h = 1.5 Δx is ~exp(-π² h²/Δx²) ≈ 2e-10. Tolerance: twice the deficit.
#[test]
fn gaussian_lattice_density_1d_2d_3d() {
    let deficits = [2.209_049_7e-5, 1.234_098e-4, 4.400_1e-4];
    let (e1, h1) = lattice_error::<_, 1>(Gaussian, 1.5, 64);
    let (e2, h2) = lattice_error::<_, 2>(Gaussian, 1.5, 32);
    let (e3, h3) = lattice_error::<_, 3>(Gaussian, 1.5, 16);
    for (d, (e, he)) in [(e1, h1), (e2, h2), (e3, h3)].into_iter().enumerate() {
        assert!(
            e < 2.0 * deficits[d],
            "D={}: density error {e:e}, deficit {:e}",
            d + 1,
            deficits[d]
        );
        assert!(he < 1e-9, "D={}: h relation violated by {he:e}", d + 1);
    }
}

/// M4 with η = 1.2 on a lattice: the sum's aliasing error (measured 1-D 2e-4... see assertion)
/// is bounded by 5e-3 in every dimension, the level quoted for M4 lattices in the literature.
#[test]
fn cubic_spline_lattice_density_1d_2d_3d() {
    let (e1, h1) = lattice_error::<_, 1>(CubicSpline, 1.2, 64);
    let (e2, h2) = lattice_error::<_, 2>(CubicSpline, 1.2, 32);
    let (e3, h3) = lattice_error::<_, 3>(CubicSpline, 1.2, 16);
    for (d, (e, he)) in [(e1, h1), (e2, h2), (e3, h3)].into_iter().enumerate() {
        assert!(e < 5e-3, "D={}: density error {e:e}", d + 1);
        assert!(he < 1e-9, "D={}: h relation violated by {he:e}", d + 1);
    }
}

/// Fixed h leaves h alone and gives the same density as the adaptive solve at that h.
#[test]
fn fixed_h_keeps_h() {
    let (domain, mut p) = uniform::<2>(20, 0.075);
    let eos = IdealGas::new(1.4).unwrap();
    let mut nb = Neighbours::new();
    compute_density(
        &Gaussian,
        &eos,
        &domain,
        &mut p,
        &mut nb,
        HMode::Fixed { eta: 1.2 },
    )
    .unwrap();
    assert!(p.h.iter().all(|&h| h == 0.075));
    assert!(
        p.rho.iter().all(|&r| (r - 1.0).abs() < 2e-4),
        "{:?}",
        &p.rho[..3]
    );
    // P and c follow the equation of state.
    assert!((p.p[0] - 0.4 * p.rho[0]).abs() < 1e-14);
}

/// Random particles in a mirror box: identical densities and h (bit for bit) on 1 and 2 threads.
#[test]
fn density_independent_of_thread_count() {
    let mut rng = Rng(3);
    let n = 2000;
    let x: Vec<SVector<f64, 2>> = (0..n).map(|_| rng.vector::<2>(0.0, 1.0)).collect();
    let domain = Domain::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Mirror).unwrap();
    let base = Particles::new(gsph::ParticleInit {
        x,
        v: vec![SVector::zeros(); n],
        m: vec![1.0 / n as f64; n],
        u: vec![1.0; n],
        h: vec![0.03; n],
    })
    .unwrap();
    let eos = IdealGas::new(1.4).unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut p = base.clone();
            let mut nb = Neighbours::new();
            compute_density(
                &CubicSpline,
                &eos,
                &domain,
                &mut p,
                &mut nb,
                HMode::adaptive::<f64>(1.2),
            )
            .unwrap();
            p
        })
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.rho, b.rho);
    assert_eq!(a.h, b.h);
    // And the iteration converged: the h relation holds to its tolerance.
    for i in 0..n {
        let target = 1.2 * (a.m[i] / a.rho[i]).sqrt();
        assert!(
            (a.h[i] / target - 1.0).abs() < 1e-5,
            "particle {i}: h {} target {} rho {}",
            a.h[i],
            target,
            a.rho[i]
        );
    }
}

/// A mirror strip two lattice cells wide is narrower than the Gaussian's support 3h: the
/// density phase fails with the axis and the support κ h_max (no search margin) instead of
/// summing without the doubly reflected images.
#[test]
fn mirror_strip_narrower_than_the_support_is_an_error() {
    let (nx, dx) = (16, 1.0 / 16.0);
    let domain = Domain::<f64, 2>::new(
        SVector::zeros(),
        SVector::<f64, 2>::new(1.0, 2.0 * dx),
        [Boundary::Periodic, Boundary::Mirror],
    )
    .unwrap();
    let x = lattice(
        SVector::zeros(),
        SVector::<f64, 2>::new(1.0, 2.0 * dx),
        [nx, 2],
    );
    let np = x.len();
    let h = 1.5 * dx;
    let mut p = Particles::new(ParticleInit {
        x,
        v: vec![SVector::zeros(); np],
        m: vec![dx * dx; np],
        u: vec![1.0; np],
        h: vec![h; np],
    })
    .unwrap();
    let eos = IdealGas::new(5.0 / 3.0).unwrap();
    let err = compute_density(
        &Gaussian,
        &eos,
        &domain,
        &mut p,
        &mut Neighbours::new(),
        HMode::adaptive::<f64>(1.5),
    )
    .unwrap_err();
    match err {
        gsph::Error::DomainTooSmall {
            axis,
            boundary,
            support,
            ..
        } => {
            assert_eq!((axis, boundary), (1, Boundary::Mirror));
            assert!((support - 3.0 * h).abs() < 1e-15, "support {support}");
        }
        e => panic!("unexpected error {e}"),
    }
}
