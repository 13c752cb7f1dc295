//! Every validation error is raised, and names the right quantity and particle.

use gsph::kernel::CubicSpline;
use gsph::nalgebra::SVector;
use gsph::riemann::{ExactSolution, RiemannFailure, State};
use gsph::scene::ShockTube;
use gsph::{
    Boundary, Domain, Error, IdealGas, ParticleInit, Particles, Quantity, RunConfig, Simulation,
    StandardSph,
};

type V2 = SVector<f64, 2>;

/// (x, v, m, u, h) of a valid particle set.
type Fields = (Vec<V2>, Vec<V2>, Vec<f64>, Vec<f64>, Vec<f64>);

fn good(n: usize) -> Fields {
    let x = (0..n).map(|i| V2::new(0.1 + 0.1 * i as f64, 0.5)).collect();
    (
        x,
        vec![V2::zeros(); n],
        vec![1.0; n],
        vec![1.0; n],
        vec![0.1; n],
    )
}

fn invalid(err: Error) -> (usize, Quantity) {
    match err {
        Error::InvalidParticle {
            index, quantity, ..
        } => (index, quantity),
        e => panic!("unexpected error {e}"),
    }
}

#[test]
fn empty_set() {
    let err = Particles::<f64, 2>::new(ParticleInit {
        x: vec![],
        v: vec![],
        m: vec![],
        u: vec![],
        h: vec![],
    })
    .unwrap_err();
    assert_eq!(err, Error::Empty);
}

#[test]
fn non_finite_position_and_velocity() {
    let (mut x, v, m, u, h) = good(4);
    x[2].y = f64::NAN;
    let e = Particles::new(ParticleInit {
        x,
        v: v.clone(),
        m: m.clone(),
        u: u.clone(),
        h: h.clone(),
    })
    .unwrap_err();
    assert_eq!(invalid(e), (2, Quantity::Position));
    let (x, mut v, ..) = good(4);
    v[3].x = f64::INFINITY;
    let e = Particles::new(ParticleInit { x, v, m, u, h }).unwrap_err();
    assert_eq!(invalid(e), (3, Quantity::Velocity));
}

#[test]
fn non_positive_mass_energy_h() {
    let (x, v, mut m, u, h) = good(4);
    m[1] = 0.0;
    let e = Particles::new(ParticleInit {
        x: x.clone(),
        v: v.clone(),
        m,
        u: u.clone(),
        h: h.clone(),
    })
    .unwrap_err();
    assert_eq!(invalid(e), (1, Quantity::Mass));
    let (_, _, m, mut u, _) = good(4);
    u[0] = -1.0;
    let e = Particles::new(ParticleInit {
        x: x.clone(),
        v: v.clone(),
        m: m.clone(),
        u,
        h: h.clone(),
    })
    .unwrap_err();
    assert_eq!(invalid(e), (0, Quantity::InternalEnergy));
    let (_, _, _, u, mut h) = good(4);
    h[3] = f64::NAN;
    let e = Particles::new(ParticleInit { x, v, m, u, h }).unwrap_err();
    assert_eq!(invalid(e), (3, Quantity::SmoothingLength));
}

#[test]
fn length_mismatch() {
    let (x, v, m, u, mut h) = good(4);
    h.pop();
    let e = Particles::new(ParticleInit { x, v, m, u, h }).unwrap_err();
    assert!(matches!(
        e,
        Error::LengthMismatch {
            quantity: Quantity::SmoothingLength,
            expected: 4,
            found: 3
        }
    ));
}

#[test]
fn outside_non_periodic_box() {
    let (mut x, v, m, u, h) = good(4);
    x[1].y = 1.5;
    let p = Particles::new(ParticleInit { x, v, m, u, h }).unwrap();
    let domain = Domain::new(
        V2::zeros(),
        V2::repeat(1.0),
        [Boundary::Periodic, Boundary::Mirror],
    )
    .unwrap();
    let e = domain.check(&p).unwrap_err();
    assert!(
        matches!(
            e,
            Error::OutsideDomain {
                index: 1,
                axis: 1,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.quantity(), Some(Quantity::Position));
    // The same particle outside along a periodic axis is fine (it is wrapped).
    let domain = Domain::new(
        V2::zeros(),
        V2::repeat(1.0),
        [Boundary::Mirror, Boundary::Periodic],
    )
    .unwrap();
    assert!(domain.check(&p).is_ok());
}

#[test]
fn malformed_box_and_too_small_periodic_axis() {
    let e = Domain::<f64, 2>::new(V2::zeros(), V2::new(1.0, 0.0), [Boundary::Open; 2]).unwrap_err();
    assert!(matches!(e, Error::InvalidDomain { axis: 1, .. }));
    let d = Domain::<f64, 2>::new(V2::zeros(), V2::new(1.0, 0.2), [Boundary::Periodic; 2]).unwrap();
    let e = d.check_support(0.15).unwrap_err();
    assert!(matches!(e, Error::DomainTooSmall { axis: 1, .. }), "{e}");
    assert!(d.check_support(0.09).is_ok());
}

#[test]
fn bad_gamma() {
    assert!(matches!(
        IdealGas::new(1.0),
        Err(Error::InvalidParameter { name: "gamma", .. })
    ));
    assert!(matches!(
        IdealGas::new(f64::NAN),
        Err(Error::InvalidParameter { name: "gamma", .. })
    ));
}

/// A valid 2-D set in a periodic unit box with a standard-SPH scheme, for `Simulation::new`.
fn sim_parts() -> (Domain<f64, 2>, IdealGas<f64>, Particles<f64, 2>) {
    let (domain, eos, p) = crate::common::random_box::<2>(1, 12, 0.1, 1.2);
    (domain, eos, p)
}

fn new_sim(p: Particles<f64, 2>, config: RunConfig) -> Result<(), Error> {
    let (domain, eos, _) = sim_parts();
    Simulation::new(StandardSph::new(CubicSpline, 1.2), domain, eos, p, config).map(|_| ())
}

/// State handed to `Simulation::new` directly (fields edited after construction) is validated
/// before the box check, and the error names the quantity and the particle.
#[test]
fn simulation_new_validates_the_particles() {
    type Edit = fn(&mut Particles<f64, 2>);
    let cases: [(Edit, usize, Quantity); 7] = [
        (|p| p.x[5].x = f64::NAN, 5, Quantity::Position),
        (|p| p.x[6].y = f64::INFINITY, 6, Quantity::Position),
        (|p| p.v[7].y = f64::NAN, 7, Quantity::Velocity),
        (|p| p.m[8] = -1.0, 8, Quantity::Mass),
        (|p| p.u[9] = 0.0, 9, Quantity::InternalEnergy),
        (|p| p.h[10] = f64::NAN, 10, Quantity::SmoothingLength),
        (|p| p.h[11] = -0.1, 11, Quantity::SmoothingLength),
    ];
    for (edit, index, quantity) in cases {
        let (.., mut p) = sim_parts();
        edit(&mut p);
        let e = new_sim(p, RunConfig::default()).unwrap_err();
        assert_eq!(invalid(e), (index, quantity));
    }
    let (.., mut p) = sim_parts();
    let n = p.len();
    p.u.pop();
    let e = new_sim(p, RunConfig::default()).unwrap_err();
    assert_eq!(
        e,
        Error::LengthMismatch {
            quantity: Quantity::InternalEnergy,
            expected: n,
            found: n - 1
        }
    );
    let (.., mut p) = sim_parts();
    p.tag.push(3);
    let e = new_sim(p, RunConfig::default()).unwrap_err();
    assert_eq!(
        e,
        Error::LengthMismatch {
            quantity: Quantity::Tag,
            expected: n,
            found: n + 1
        }
    );
}

/// Edits through `particles_mut` are validated by the next step or evaluation, which then
/// fails without touching the state.
#[test]
fn edited_particles_are_validated_before_the_next_step() {
    let (domain, eos, p) = sim_parts();
    let s = StandardSph::new(CubicSpline, 1.2);
    let mut sim = Simulation::new(s, domain, eos, p, RunConfig::default()).unwrap();
    sim.advance(f64::INFINITY).unwrap();
    sim.particles_mut().m[4] = -2.0;
    let before = sim.particles().clone();
    let e = sim.advance(f64::INFINITY).unwrap_err();
    assert_eq!(invalid(e), (4, Quantity::Mass));
    assert_eq!(sim.particles(), &before);
    assert_eq!(sim.step(), 1);
    let e = sim.evaluate().unwrap_err();
    assert_eq!(invalid(e), (4, Quantity::Mass));
    let e = sim.refresh().unwrap_err();
    assert_eq!(invalid(e), (4, Quantity::Mass));
    sim.particles_mut().m[4] = 1.0 / 144.0;
    sim.advance(f64::INFINITY).unwrap();
    assert_eq!(sim.step(), 2);
}

/// Run parameters out of range are named.
#[test]
fn run_config_is_validated() {
    let d = RunConfig::default();
    let cases = [
        (
            RunConfig {
                force_factor: 0.0,
                ..d
            },
            "force_factor",
        ),
        (
            RunConfig {
                force_factor: -0.25,
                ..d
            },
            "force_factor",
        ),
        (
            RunConfig {
                force_factor: f64::NAN,
                ..d
            },
            "force_factor",
        ),
        (
            RunConfig {
                force_factor: f64::INFINITY,
                ..d
            },
            "force_factor",
        ),
        (
            RunConfig {
                dt_min: -1e-12,
                ..d
            },
            "dt_min",
        ),
        (
            RunConfig {
                dt_min: f64::NAN,
                ..d
            },
            "dt_min",
        ),
        (
            RunConfig {
                dt_min: f64::INFINITY,
                ..d
            },
            "dt_min",
        ),
        (RunConfig { dt_max: 1e-12, ..d }, "dt_max"),
        (RunConfig { dt_max: 1e-13, ..d }, "dt_max"),
        (RunConfig { skin: -0.1, ..d }, "skin"),
        (
            RunConfig {
                skin: f64::NAN,
                ..d
            },
            "skin",
        ),
        (
            RunConfig {
                skin: f64::INFINITY,
                ..d
            },
            "skin",
        ),
        (
            RunConfig {
                dt_max: f64::NAN,
                ..d
            },
            "dt_max",
        ),
    ];
    for (config, field) in cases {
        assert!(
            matches!(config.validate(), Err(Error::InvalidParameter { name, .. }) if name == field),
            "{config:?}: expected an error naming {field}"
        );
        let (.., p) = sim_parts();
        let e = new_sim(p, config).unwrap_err();
        assert!(
            matches!(e, Error::InvalidParameter { name, .. } if name == field),
            "{e}"
        );
    }
    assert_eq!(d.validate(), Ok(()));
    let ok = RunConfig {
        dt_min: 0.0,
        dt_max: 1e-3,
        ..d
    };
    assert_eq!(ok.validate(), Ok(()));
}

/// A tag array of the wrong length is a length mismatch of the tags.
#[test]
fn tags_of_the_wrong_length() {
    let (x, v, m, u, h) = good(4);
    let p = Particles::new(ParticleInit { x, v, m, u, h }).unwrap();
    let e = p.with_tags(vec![1, 2, 3]).unwrap_err();
    assert_eq!(
        e,
        Error::LengthMismatch {
            quantity: Quantity::Tag,
            expected: 4,
            found: 3
        }
    );
    assert_eq!(e.quantity(), Some(Quantity::Tag));
    assert!(e.to_string().starts_with("tag:"), "{e}");
}

/// A Riemann problem without a solution converts into `gsph::Error` with `?`.
#[test]
fn riemann_failures_convert() {
    fn solve(l: State<f64>, r: State<f64>) -> gsph::Result<ExactSolution<f64>> {
        Ok(ExactSolution::new(l, r, 1.4)?)
    }
    let good = State {
        rho: 1.0,
        p: 1.0,
        u: 0.0,
    };
    let bad = State { rho: -1.0, ..good };
    assert_eq!(
        solve(good, bad).unwrap_err(),
        Error::RiemannProblem {
            failure: RiemannFailure::NonPhysicalInput
        }
    );
    assert!(solve(good, good).is_ok());
    assert_eq!(
        ShockTube::new(good, good, 1.0).unwrap_err(),
        Error::RiemannProblem {
            failure: RiemannFailure::NonPhysicalInput
        }
    );
    assert!(matches!(
        ShockTube::sod().with_ends(Boundary::Periodic),
        Err(Error::InvalidParameter { .. })
    ));
    for k in [0, 6] {
        assert!(matches!(
            ShockTube::toro(k),
            Err(Error::InvalidParameter {
                name: "Toro test",
                ..
            })
        ));
    }
}

/// Scheme parameters out of range are refused by `Simulation::new` with the parameter's name:
/// a zero or NaN force-kernel scale (which would give zero or NaN forces), a NaN or zero Courant
/// number (which would disable or freeze the step), a negative viscosity.
#[test]
fn scheme_parameters_are_validated() {
    use gsph::interpolant::Linear;
    use gsph::kernel::Gaussian;
    use gsph::riemann::Exact;
    use gsph::{Gsph, Order};
    let i02 = || Gsph::i02(Gaussian, Linear, Exact::default(), Order::Second, 1.5);
    let name = |r: Result<(), Error>| match r {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    let gsph_run = |s: Gsph<Gaussian, Linear, Exact>| {
        let (domain, eos, p) = sim_parts();
        Simulation::new(s, domain, eos, p, RunConfig::default()).map(|_| ())
    };
    let sph_run = |s: StandardSph<CubicSpline>| {
        let (domain, eos, p) = sim_parts();
        Simulation::new(s, domain, eos, p, RunConfig::default()).map(|_| ())
    };
    for (value, field) in [(0.0, "kernel_scale"), (f64::NAN, "kernel_scale")] {
        let mut s = i02();
        s.kernel_scale = value;
        assert_eq!(name(gsph_run(s)), field);
    }
    for value in [f64::NAN, 0.0, -0.3] {
        let mut s = i02();
        s.courant = value;
        assert_eq!(name(gsph_run(s)), "courant");
        let mut s = StandardSph::new(CubicSpline, 1.2);
        s.courant = value;
        assert_eq!(name(sph_run(s)), "courant");
    }
    let mut s = StandardSph::new(CubicSpline, 1.2);
    s.viscosity.alpha = -1.0;
    assert_eq!(name(sph_run(s)), "alpha");
    let mut s = StandardSph::new(CubicSpline, 1.2);
    s.viscosity.beta = f64::NAN;
    assert_eq!(name(sph_run(s)), "beta");
    assert!(gsph_run(i02()).is_ok() && sph_run(StandardSph::new(CubicSpline, 1.2)).is_ok());
}
