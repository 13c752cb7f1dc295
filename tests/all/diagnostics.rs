//! The zeroth-order consistency error and the Balsara switch.

use gsph::density::{HMode, compute_density};
use gsph::diagnostics::{consistency_error, totals};
use gsph::kernel::CubicSpline;
use gsph::nalgebra::SVector;
use gsph::neighbours::Neighbours;
use gsph::scene::lattice;
use gsph::scheme::{Ctx, ForceScheme};
use gsph::{Boundary, Domain, IdealGas, Particles, StandardSph};

type V2 = SVector<f64, 2>;

/// E0 vanishes on an even lattice (to the lattice-sum error of M4 at η = 1.2, < 5e-3) and does
/// not at a 1:4 density step made of two lattices (equal masses, spacing ratio 2): there the
/// particles next to the step see |E0| above 2e-2, the failure of Eq. 9 the paper describes.
#[test]
fn consistency_error_on_lattice_and_at_a_density_step() {
    let domain =
        Domain::<f64, 2>::uniform(V2::zeros(), V2::new(1.0, 1.0), Boundary::Periodic).unwrap();
    let eos = IdealGas::new(1.4).unwrap();
    // Dense half x < 0.5 with spacing 1/64, light half with 1/32 (density ratio 4).
    let mut x = lattice(V2::zeros(), V2::new(0.5, 1.0), [32, 64]);
    x.extend(lattice(V2::new(0.5, 0.0), V2::new(1.0, 1.0), [16, 32]));
    let n = x.len();
    let m = 1.0 / (64.0 * 64.0);
    let mut p = Particles::new(gsph::ParticleInit {
        x,
        v: vec![V2::zeros(); n],
        m: vec![m; n],
        u: vec![1.0; n],
        h: vec![0.02; n],
    })
    .unwrap();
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
    let e0 = consistency_error(&CubicSpline, &p, &nb);
    let far = (0..n).filter(|&i| (p.x[i].x - 0.25).abs() < 0.1 || (p.x[i].x - 0.75).abs() < 0.1);
    let worst_far = far.map(|i| e0[i].abs()).fold(0.0, f64::max);
    assert!(worst_far < 5e-3, "E0 on the even lattice: {worst_far:e}");
    let near = (0..n).filter(|&i| (p.x[i].x - 0.5).abs() < 0.03);
    let worst_near = near.map(|i| e0[i].abs()).fold(0.0, f64::max);
    assert!(worst_near > 2e-2, "E0 at the step: {worst_near:e}");
    // Totals are plain sums.
    let t = totals(&p);
    assert!((t.mass - n as f64 * m).abs() < 1e-12 && t.kinetic == 0.0);
}

/// Balsara's switch: ~0 in a pure shear flow (no compression), ~1 in a uniform compression.
#[test]
fn balsara_switch_separates_shear_from_compression() {
    let domain =
        Domain::<f64, 2>::uniform(V2::zeros(), V2::new(1.0, 1.0), Boundary::Periodic).unwrap();
    let eos = IdealGas::new(1.4).unwrap();
    let x = lattice(V2::zeros(), V2::new(1.0, 1.0), [32, 32]);
    let n = x.len();
    let mut scheme = StandardSph::new(CubicSpline, 1.2);
    scheme.viscosity.balsara = true;
    let run = |v: Vec<V2>| {
        let mut p = Particles::new(gsph::ParticleInit {
            x: x.clone(),
            v,
            m: vec![1.0 / n as f64; n],
            u: vec![1.0; n],
            h: vec![0.04; n],
        })
        .unwrap();
        let mut nb = Neighbours::new();
        let mut ws = Default::default();
        let ctx = Ctx {
            domain: &domain,
            eos: &eos,
            dt: 0.0,
        };
        scheme.density(&ctx, &mut p, &mut nb, &mut ws).unwrap();
        assert!(ForceScheme::<f64, 2>::needs_gradients(&scheme));
        scheme.gradients(&ctx, &p, &nb, &mut ws).unwrap();
        ws.balsara.clone()
    };
    let tau = std::f64::consts::TAU;
    let shear = run(x.iter().map(|p| V2::new((tau * p.y).sin(), 0.0)).collect());
    // Converging flow along x (periodic, so a sine): compression with no vorticity.
    let comp = run(x.iter().map(|p| V2::new(-(tau * p.x).sin(), 0.0)).collect());
    let mean = |f: &[f64]| f.iter().sum::<f64>() / f.len() as f64;
    assert!(
        mean(&shear) < 0.02,
        "shear: mean Balsara factor {}",
        mean(&shear)
    );
    // Where the compression is strong (near x = 0 and 1/2: |cos| > 0.5) the factor is ~1.
    let strong: Vec<f64> = (0..n)
        .filter(|&i| (tau * x[i].x).cos().abs() > 0.5)
        .map(|i| comp[i])
        .collect();
    assert!(
        mean(&strong) > 0.98,
        "compression: mean Balsara factor {}",
        mean(&strong)
    );
}
