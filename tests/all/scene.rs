//! Scenes: shock tubes with arbitrary states in 1-, 2- and 3-D, and their exact solutions.

use gsph::interpolant::Linear;
use gsph::kernel::{CubicSpline, Gaussian};
use gsph::riemann::{Exact, State};
use gsph::scene::{ShockTube, shear_layer};
use gsph::{Boundary, ForceScheme, Gsph, Order, RunConfig, StandardSph};

/// `ShockTube::toro(k)` holds Toro's (2009) Table 4.1 states: its exact star state rounds to the
/// digits of Table 4.2 (|value − published| ≤ half a unit of the last digit plus 5e-6 relative,
/// for Toro's own iteration tolerance), and test 1 is Sod's tube.
#[test]
fn toro_tubes_have_the_published_star_states() {
    // (P*, unit of its last digit, u*, unit)
    let table = [
        (0.30313, 1e-5, 0.92745, 1e-5),
        (0.00189, 1e-5, 0.0, 1e-5),
        (460.894, 1e-3, 19.5975, 1e-4),
        (46.0950, 1e-4, -6.19633, 1e-5),
        (1691.64, 1e-2, 8.68975, 1e-5),
    ];
    for (k, (p, pu, u, uu)) in (1..=5).zip(table) {
        let tube = ShockTube::toro(k).unwrap();
        let star = tube.exact().star();
        assert!(
            (star.p - p).abs() <= 0.5 * pu + 5e-6 * p.abs(),
            "test {k}: P* {}",
            star.p
        );
        assert!(
            (star.u - u).abs() <= 0.5 * uu + 5e-6 * u.abs(),
            "test {k}: u* {}",
            star.u
        );
        assert_eq!(tube.gamma(), 1.4);
    }
    assert_eq!(ShockTube::sod(), ShockTube::toro(1).unwrap());
    assert_eq!(
        ShockTube::sod().right(),
        State {
            rho: 0.125,
            p: 0.1,
            u: 0.0
        }
    );
}

/// Toro's test 2 (the 123 problem: two rarefactions moving apart at u = ∓2, a near-vacuum star
/// region with ρ* = 0.0219) with open ends and I02 GSPH, t = 0.15, 100 / 200 / 400 / 800
/// particles. The open ends let the gas expand into vacuum, a disturbance that enters the gas at
/// its sound speed 0.748 while the gas leaves at 2: at t = 0.15 it lies at |x| ≥ 0.5 + 0.15 (2 −
/// 0.748) = 0.69, so the errors are taken over |x| ≤ 0.6 (the fans span |x| ≤ 0.41). Measured
/// L1(ρ): 2.31e-2 / 1.02e-2 / 5.42e-3 / 2.98e-3. The solution is continuous; the kinks at the
/// fan edges and the smoothing of the star region limit L1 to first order (ratio 1/2 per
/// doubling). Required: every doubling at an observed order of at least 0.75 (first order less
/// the pre-asymptotic spread of the local orders, 1.18 / 0.91 / 0.86), and L1(800)/L1(200) ≤
/// 0.35.
#[test]
fn toro_123_problem_converges_to_its_exact_solution() {
    let tube = ShockTube::toro(2)
        .unwrap()
        .with_ends(Boundary::Open)
        .unwrap();
    let t_end = 0.15;
    let sizes = [100, 200, 400, 800];
    let l1: Vec<f64> = std::thread::scope(|s| {
        let handles: Vec<_> = sizes
            .iter()
            .map(|&n| {
                s.spawn(move || {
                    let scheme = Gsph::i02(Gaussian, Linear, Exact::default(), Order::Second, 1.5);
                    let scene = tube
                        .scene::<f64, 1>(n, ForceScheme::<f64, 1>::eta(&scheme))
                        .unwrap();
                    assert_eq!(scene.particles.len(), n);
                    let mut sim = scene.simulation(scheme, RunConfig::default()).unwrap();
                    sim.run_until(t_end, |_| true).unwrap();
                    tube.l1_errors_within(sim.particles(), t_end, -0.6, 0.6).rho
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for k in 0..3 {
        let order = (l1[k] / l1[k + 1]).log2();
        assert!(
            order >= 0.75,
            "N = {} to {}: order {order:.2} (L1 {l1:?})",
            sizes[k],
            sizes[k + 1]
        );
    }
    assert!(l1[3] / l1[1] <= 0.35, "L1(rho) {l1:?} does not converge");
}

/// Sod's tube in 3-D: the dense side is a Δ lattice, the thin one 2Δ on every axis (8 = 2·2·2),
/// so all masses are equal and the box holds (ρ_L + ρ_R) V/2. Five standard-SPH steps: the
/// transverse momentum stays zero to round-off (N ε relative to Σ m|v|: the periodic and mirror
/// images cancel pairwise); along the tube the mirror walls push with P_L A and −P_R A, so
/// Σ m v_x = (P_L − P_R) A t. Measured relative deviation 1.3e-7 (the wall's ghost sum is the
/// lattice quadrature of ∮ P n dA); required 1e-5.
#[test]
fn sod_tube_in_3d_conserves_what_it_must() {
    let tube = ShockTube::sod();
    let scheme = StandardSph::new(CubicSpline, 1.2);
    let scene = tube
        .scene::<f64, 3>(6000, ForceScheme::<f64, 3>::eta(&scheme))
        .unwrap();
    let p = &scene.particles;
    let n_right = p.tag.iter().filter(|&&t| t == 1).count();
    assert_eq!(p.len() - n_right, 8 * n_right);
    assert!(p.m.iter().all(|&m| m == p.m[0]), "masses differ");
    let volume = scene.domain.volume();
    let mass: f64 = p.m.iter().sum();
    let expected = (tube.left().rho + tube.right().rho) * 0.5 * volume;
    assert!(
        (mass / expected - 1.0).abs() < 1e-12,
        "mass {mass} against {expected}"
    );
    let size = scene.domain.size();
    let area = size[1] * size[2];
    assert_eq!(size[1], size[2]);
    let mut sim = scene.simulation(scheme, RunConfig::default()).unwrap();
    for _ in 0..5 {
        sim.advance(f64::INFINITY).unwrap();
    }
    let q = sim.particles();
    let (mut mom, mut scale) = ([0.0; 3], 0.0);
    for i in 0..q.len() {
        for (a, m) in mom.iter_mut().enumerate() {
            *m += q.m[i] * q.v[i][a];
        }
        scale += q.m[i] * q.v[i].norm();
        assert!(
            q.x[i][0] >= -0.5 && q.x[i][0] <= 0.5,
            "particle {i} left the tube"
        );
    }
    let round_off = q.len() as f64 * f64::EPSILON * scale;
    assert!(
        mom[1].abs() <= round_off && mom[2].abs() <= round_off,
        "{mom:?}"
    );
    let push = (tube.left().p - tube.right().p) * area * sim.time();
    assert!(
        (mom[0] / push - 1.0).abs() < 1e-5,
        "x momentum {} against (P_L - P_R) A t = {push}",
        mom[0]
    );
}

/// Every scene constructor returns a `Scene`; the shear layer fills the periodic unit box with
/// the density profile's mass: Σ m is the midpoint sum of ∫ρ dA = 1.5, whose error at Δ = 1/64
/// comes from the jumps of ρ'' (2m/L² = 1600) at the four ramp centres, ≲ 4 · 1600 Δ³/24 = 2.5e-4.
#[test]
fn shear_layer_is_a_scene() {
    let scene = shear_layer::<f64>(64, 1.5).unwrap();
    assert_eq!(scene.particles.len(), 64 * 64);
    assert_eq!(scene.domain.boundary(), [Boundary::Periodic; 2]);
    let mass: f64 = scene.particles.m.iter().sum();
    assert!((mass - 1.5).abs() < 1e-3, "mass {mass}");
    let dense = scene.particles.tag.iter().filter(|&&t| t == 1).count();
    assert_eq!(dense, 64 * 32);
}

/// The Fig. 1 density step: the dense slab holds R times the light number density (exactly, by
/// construction: 1-D spacing Δ_l/R, 2-D Δ_x Δ_y = Δ_l²/R), both slabs about 32 Δ_l thick, every
/// particle of the light mass ρ_l Δ_l^D at its layer's P₀; other dimensions and bad parameters
/// are typed errors.
#[test]
fn density_step_has_the_stated_layers() {
    use gsph::scene::DensityStep;
    for ratio in [2.0, 10.0] {
        let step = DensityStep::cin10(ratio, 17);
        let one = step.lattice::<1>().unwrap();
        let two = step.lattice::<2>().unwrap();
        let dx = 1.0 / 17.0;
        assert_eq!(one.dx_l, dx);
        // Per lattice: the light slab 32 Δ_l thick, the dense slab within half a dense row of
        // it, and the mass of the box R T_d + T_l per unit width.
        for (m, n, width, x_a, len, dx_d) in [
            (
                one.m,
                one.x.len(),
                1.0,
                one.x_a,
                one.hi[0],
                one.row_x[1] - one.row_x[0],
            ),
            (
                two.m,
                two.x.len(),
                two.hi[1] - two.lo[1],
                two.x_a,
                two.hi[0],
                two.row_x[1] - two.row_x[0],
            ),
        ] {
            let (t_d, t_l) = (x_a, len - x_a);
            assert!((t_l / (32.0 * dx) - 1.0).abs() < 1e-14);
            assert!((t_d - t_l).abs() <= 0.5 * dx_d * (1.0 + 1e-12));
            let mass = m * n as f64;
            let expected = (ratio * t_d + t_l) * width;
            assert!((mass / expected - 1.0).abs() < 1e-12, "R = {ratio}: {mass}");
        }
        let t_d = two.x_a;
        let scene = step.scene::<f64, 2>(1.5).unwrap();
        let p = &scene.particles;
        for i in 0..p.len() {
            let rho = two.rho[i];
            assert_eq!(rho, if two.x[i][0] < t_d { ratio } else { 1.0 });
            assert!((scene.eos.pressure(rho, p.u[i]) - 1.0).abs() < 1e-15);
            assert_eq!(p.h[i], 1.5 * (two.m / rho).sqrt());
            assert_eq!(p.v[i].norm(), 0.0);
        }
    }
    let bad = |s: DensityStep| s.lattice::<2>().err();
    assert!(matches!(
        DensityStep::cin10(2.0, 17).lattice::<3>().err(),
        Some(gsph::Error::InvalidParameter { name: "dim", .. })
    ));
    assert!(matches!(
        bad(DensityStep::cin10(0.5, 17)),
        Some(gsph::Error::InvalidParameter { name: "ratio", .. })
    ));
    assert!(matches!(
        bad(DensityStep::cin10(f64::NAN, 17)),
        Some(gsph::Error::InvalidParameter { name: "ratio", .. })
    ));
    assert!(matches!(
        bad(DensityStep::cin10(2.0, 0)),
        Some(gsph::Error::InvalidParameter {
            name: "columns",
            ..
        })
    ));
}

/// The Fig. 2 damping scene: Eqs. 19 and 20 agree in ξ_y at the interface and vanish at the
/// walls; twice the number density below with equal masses filling the box; the layers at the
/// uniform pressure 1/γ.
#[test]
fn damping_scene_has_the_stated_layers() {
    use gsph::scene::Damping;
    let d = Damping::cin10();
    let l = Damping::L;
    for x in [-1.0, 0.0, 0.3, 1.2] {
        let (_, up) = d.displacement(x, 0.0, true);
        let (_, lo) = d.displacement(x, 0.0, false);
        assert!((up - lo).abs() < 1e-15);
        assert!(d.displacement(x, l, true).1.abs() < 1e-15);
        assert!(d.displacement(x, -l, false).1.abs() < 1e-15);
    }
    let lay = d.layout(40);
    assert_eq!((lay.a, lay.b, lay.c, lay.d), (40, 21, 56, 30));
    assert_eq!(d.scene::<f64>(40, 1.5).unwrap().particles.len(), 2520);
    // The same layers at higher contrast: the lower lattice holds χ times the upper count.
    for chi in [2, 10, 100] {
        let d = Damping::cin10().with_chi(chi);
        let lay = d.layout(16);
        assert_eq!(lay.c * lay.d, chi * lay.a * lay.b);
        let scene = d.scene::<f64>(16, 1.5).unwrap();
        let p = &scene.particles;
        let box_mass = (Damping::RHO_UPPER + d.rho_lower()) * (2.0 * l) * l;
        let mass: f64 = p.m.iter().sum();
        assert!((mass / box_mass - 1.0).abs() < 1e-12, "chi {chi}");
        let upper = lay.a * lay.b;
        for i in 0..p.len() {
            assert_eq!(p.tag[i] as usize, i);
            let rho = if i < upper {
                Damping::RHO_UPPER
            } else {
                d.rho_lower()
            };
            let pressure = scene.eos.pressure(rho, p.u[i]);
            assert!((pressure * Damping::GAMMA - 1.0).abs() < 1e-14, "chi {chi}");
            // Inside the walls.
            assert!(p.x[i][1].abs() <= l);
        }
    }
    assert!(matches!(
        Damping::cin10().with_chi(0).scene::<f64>(16, 1.5),
        Err(gsph::Error::InvalidParameter { name: "chi", .. })
    ));
    let scene = d.scene::<f64>(40, 1.5).unwrap();
    assert_eq!(
        scene.domain.boundary(),
        [Boundary::Periodic, Boundary::Mirror]
    );
}
