//! Glass initial conditions and the blob scene made from them.

use gsph::density::{HMode, compute_density};
use gsph::kernel::CubicSpline;
use gsph::nalgebra::SVector;
use gsph::neighbours::Neighbours;
use gsph::scene::blob::Blob;
use gsph::scene::glass::{Glass, GlassConfig, density_scatter, random_positions};
use gsph::{Boundary, Domain, Error, IdealGas, ParticleInit, Particles};

/// The M4 density (η = 1.2) of equal-mass particles at `x` in the periodic box [0, side]^2,
/// computed here from the positions alone.
fn densities(x: Vec<SVector<f64, 2>>, side: [f64; 2]) -> Particles<f64, 2> {
    let n = x.len();
    let m = side[0] * side[1] / n as f64;
    let mut p = Particles::new(ParticleInit {
        v: vec![SVector::zeros(); n],
        m: vec![m; n],
        u: vec![1.0; n],
        h: vec![1.2 * m.sqrt(); n],
        x,
    })
    .unwrap();
    let domain =
        Domain::<f64, 2>::uniform(SVector::zeros(), SVector::from(side), Boundary::Periodic)
            .unwrap();
    compute_density(
        &CubicSpline,
        &IdealGas::new(5.0 / 3.0).unwrap(),
        &domain,
        &mut p,
        &mut Neighbours::new(),
        HMode::adaptive::<f64>(1.2),
    )
    .unwrap();
    p
}

/// The relaxation stops on its criterion: the glass's density scatter, recomputed here from its
/// positions, is below the tolerance and equals the one it reports, while the random start it
/// came from is far above it (so the criterion, not the start, decides).
#[test]
fn a_glass_meets_its_density_scatter_criterion() {
    let config = GlassConfig::new(400);
    let glass = Glass::<2>::generate(&config).unwrap();
    assert_eq!(glass.len(), 400);
    assert!(glass.steps < config.max_steps);
    assert!(
        glass
            .x
            .iter()
            .all(|x| x.iter().all(|&c| (0.0..1.0).contains(&c)))
    );
    let s = density_scatter(&densities(glass.x.clone(), [1.0, 1.0]));
    assert!(s < config.tolerance, "scatter {s}");
    assert!(
        (s / glass.scatter - 1.0).abs() < 1e-10,
        "{s} vs {}",
        glass.scatter
    );
    let start = density_scatter(&densities(
        random_positions::<2>(400, config.seed),
        [1.0, 1.0],
    ));
    assert!(
        start > 10.0 * config.tolerance,
        "random start scatter {start}"
    );
}

/// A relaxation cut short reports the scatter it reached, above the tolerance, and its steps.
#[test]
fn an_unsettled_glass_is_an_error() {
    let config = GlassConfig {
        max_steps: 3,
        ..GlassConfig::new(400)
    };
    match Glass::<2>::generate(&config) {
        Err(Error::GlassNotSettled {
            scatter,
            tolerance,
            steps,
        }) => {
            assert!(scatter > tolerance);
            assert_eq!((tolerance, steps), (0.01, 3));
        }
        other => panic!("expected GlassNotSettled, got {other:?}"),
    }
    for (config, name) in [
        (
            GlassConfig {
                damping: 0.0,
                ..GlassConfig::new(400)
            },
            "damping",
        ),
        (
            GlassConfig {
                damping: 1.5,
                ..GlassConfig::new(400)
            },
            "damping",
        ),
        (
            GlassConfig {
                tolerance: f64::NAN,
                ..GlassConfig::new(400)
            },
            "tolerance",
        ),
        (GlassConfig::new(1), "n"),
    ] {
        match Glass::<2>::generate(&config) {
            Err(Error::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("expected InvalidParameter {name}, got {other:?}"),
        }
    }
}

/// Copies of a periodic glass tile a box without seams: the density of a 3 × 2 tiling in its
/// periodic box is the tile's own density at every copy, to round-off.
#[test]
fn tiled_glass_has_the_density_of_its_tile() {
    let glass = Glass::<2>::generate(&GlassConfig::new(256)).unwrap();
    let tile = densities(glass.x.clone(), [1.0, 1.0]);
    let side = 0.5;
    let x = glass
        .tile::<f64>(
            SVector::<f64, 2>::zeros(),
            SVector::<f64, 2>::new(1.5, 1.0),
            side,
        )
        .unwrap();
    assert_eq!(x.len(), 6 * 256);
    // Both boxes have mean density 1 and the copies are the tile scaled by ½ (exact in
    // binary), so each copy's densities are the tile's, up to the order of the sums.
    let tiled = densities(x, [1.5, 1.0]);
    for (k, r) in tiled.rho.iter().enumerate() {
        let want = tile.rho[k % 256];
        assert!(
            (r / want - 1.0).abs() < 1e-12,
            "particle {k}: {r} vs {want}"
        );
    }
    assert!(matches!(
        glass.tile::<f64>(
            SVector::<f64, 2>::zeros(),
            SVector::<f64, 2>::new(1.3, 1.0),
            side
        ),
        Err(Error::InvalidParameter { name: "side", .. })
    ));
}

/// The blob scene: every particle of one mass, the blob's inside r_b and the ambient's outside,
/// pressure equilibrium, the wind at Mach 5, the blob's mass π r_b² χ ρ_a to within the mass of
/// one blob spacing around its rim (2 Δ_b/r_b relative), and τ_cc = 0.63 as the paper states.
#[test]
fn the_blob_scene_is_in_pressure_equilibrium() {
    let setup = Blob::cin10();
    let glass = Glass::<2>::generate(&GlassConfig::new(256)).unwrap();
    let scene = setup.build::<f64>(&glass, 1.2).unwrap();
    let p = &scene.particles;
    let m = 16.0 / 256.0;
    let p0 = 0.6;
    let mut blob_mass = 0.0;
    for i in 0..p.len() {
        assert_eq!(p.m[i], m);
        let r = p.x[i].norm();
        let (rho, v) = if p.tag[i] == 1 {
            blob_mass += p.m[i];
            assert!(r < 1.0);
            (10.0, 0.0)
        } else {
            assert!(r >= 1.0);
            (1.0, 5.0)
        };
        assert!((scene.eos.pressure(rho, p.u[i]) / p0 - 1.0).abs() < 1e-14);
        assert!((p.v[i][0] - v).abs() < 1e-15 && p.v[i][1] == 0.0);
        let c = (scene.eos.gamma() * p0 / rho).sqrt();
        assert!(rho > 1.0 || (v / c - 5.0).abs() < 1e-14);
    }
    let spacing = (m / 10.0).sqrt();
    let want = std::f64::consts::PI * 10.0;
    assert!(
        (blob_mass / want - 1.0).abs() < 2.0 * spacing,
        "blob mass {blob_mass} against {want}"
    );
    let ambient = p.len() - p.tag.iter().filter(|&&t| t == 1).count();
    assert_eq!(ambient as f64 * m + blob_mass, p.m.iter().sum::<f64>());
    assert!((setup.tau_cc() - 0.63).abs() < 0.005);
    assert!((setup.tau_kh() / setup.tau_cc() - 3.2).abs() < 1e-15);
}
