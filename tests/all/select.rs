//! Scheme names (`gsph::select`): the grammar round-trips, every built scheme is named by the
//! spec that builds it, the defaults are the constructors', and bad names are typed errors that
//! say what is wrong.

use gsph::interpolant::{Cubic, Linear, Point};
use gsph::kernel::{CubicSpline, Gaussian, WendlandC4};
use gsph::limiter::Mc;
use gsph::riemann::{Exact, Hllc};
use gsph::select::{
    Cw03Spec, Family, GsphOrder, GsphSpec, InterpKind, KernelKind, KernelScale, LimiterKind,
    SchemeSpec, SchemeVisitor, SolverKind, SpecError, SphSpec,
};
use gsph::{ForceScheme, Gsph, Order, StandardSph};
use quickcheck::{Arbitrary, Gen, QuickCheck};

/// η values of the tests: `None` and numbers whose shortest decimal form is short, long, tiny
/// or large.
const ETAS: [Option<f64>; 6] = [
    None,
    Some(1.2),
    Some(2.0),
    Some(1.2345678901234567),
    Some(1e-3),
    Some(3.0e5),
];

/// Courant numbers of the tests, one beside each of [`ETAS`]: `None`, the default written out,
/// and numbers whose shortest decimal form is short or long.
const COURANTS: [Option<f64>; 6] = [
    None,
    Some(0.3),
    Some(0.15),
    None,
    Some(0.123456789),
    Some(1.0),
];

/// Every spec that parses (every combination of family, kernel, solver, interpolant, limiter,
/// σ, grad-h and Balsara, with the η values of [`ETAS`], each with its Courant number of
/// [`COURANTS`]).
fn all_specs() -> Vec<SchemeSpec> {
    let mut out = Vec::new();
    for (eta, courant) in ETAS.into_iter().zip(COURANTS) {
        for &kernel in KernelKind::ALL {
            for grad_h in [true, false] {
                for balsara in [true, false] {
                    out.push(SchemeSpec::Sph(SphSpec {
                        kernel,
                        eta,
                        courant,
                        grad_h,
                        balsara,
                    }));
                }
            }
            for &solver in SolverKind::ALL {
                out.push(SchemeSpec::Cw03(Cw03Spec {
                    solver,
                    kernel,
                    eta,
                    courant,
                }));
            }
        }
        let orders = std::iter::once(GsphOrder::First)
            .chain(LimiterKind::ALL.iter().map(|&l| GsphOrder::Second(l)));
        for order in orders {
            for &solver in SolverKind::ALL {
                for &interp in InterpKind::ALL {
                    for &sigma in KernelScale::ALL {
                        let spec = SchemeSpec::Gsph(GsphSpec {
                            order,
                            solver,
                            interp,
                            eta,
                            courant,
                            sigma,
                        });
                        if spec.validate().is_ok() {
                            out.push(spec);
                        }
                    }
                }
            }
        }
    }
    out
}

/// A spec drawn from [`all_specs`] with an arbitrary positive η.
#[derive(Clone, Debug)]
struct AnySpec(SchemeSpec);

impl Arbitrary for AnySpec {
    fn arbitrary(g: &mut Gen) -> Self {
        let specs = all_specs();
        let spec = *g.choose(&specs).unwrap();
        let eta = match u8::arbitrary(g) % 3 {
            0 => None,
            1 => Some(*g.choose(&[0.5, 1.0, 1.2, 1.5, 2.0, 2.5]).unwrap()),
            _ => {
                // Any finite positive double.
                let x = f64::arbitrary(g).abs();
                Some(if x.is_finite() && x > 0.0 { x } else { 1.3 })
            }
        };
        let courant = match u8::arbitrary(g) % 3 {
            0 => None,
            1 => Some(*g.choose(&[0.1, 0.2, 0.3, 0.5, 1.0]).unwrap()),
            _ => {
                let x = f64::arbitrary(g).abs();
                Some(if x.is_finite() && x > 0.0 { x } else { 0.25 })
            }
        };
        AnySpec(spec.with_eta(eta).with_courant(courant))
    }
}

/// `spec.to_string().parse() == spec` for every spec, and parsing then writing is stable.
#[test]
fn display_parse_round_trip_quickcheck() {
    fn prop(s: AnySpec) -> bool {
        let text = s.0.to_string();
        let back: SchemeSpec = text.parse().unwrap();
        back == s.0 && back.to_string() == text
    }
    QuickCheck::new()
        .tests(2000)
        .quickcheck(prop as fn(AnySpec) -> bool);
}

/// The same, exhaustively over every combination.
#[test]
fn display_parse_round_trip_every_combination() {
    let specs = all_specs();
    assert_eq!(specs.len(), 6 * (4 * (4 + 5) + 5 * 5 * 3 * 2 - 5));
    for spec in specs {
        let text = spec.to_string();
        assert_eq!(text.parse::<SchemeSpec>(), Ok(spec), "{text}");
    }
}

/// Accepted spellings and their canonical forms: positional values left out take their
/// defaults, options come in any order, defaults are not written.
#[test]
fn canonical_forms() {
    for (input, canonical) in [
        ("sph", "sph"),
        ("sph/kernel=m4/gradh=on/balsara=off", "sph"),
        ("sph/gradh=off/eta=1.2", "sph/eta=1.2/gradh=off"),
        (
            "sph/balsara=on/kernel=wendland-c4",
            "sph/kernel=wendland-c4/balsara=on",
        ),
        ("cw03", "cw03/exact"),
        (
            "cw03/hllc/eta=1.50/kernel=gaussian",
            "cw03/hllc/kernel=gaussian/eta=1.5",
        ),
        ("gsph1", "gsph1/exact/linear"),
        ("gsph1/acoustic/point", "gsph1/acoustic/point"),
        ("gsph2", "gsph2/exact/linear/minmod"),
        ("gsph2/hllc", "gsph2/hllc/linear/minmod"),
        ("gsph2/vanleer/cubic/vanleer", "gsph2/vanleer/cubic/vanleer"),
        ("gsph2/exact/linear/mc/sigma=sqrt2", "gsph2/exact/linear/mc"),
        (
            "gsph2/exact/point/minmod/sigma=1",
            "gsph2/exact/point/minmod/sigma=1",
        ),
        ("gsph2/eta=2e0", "gsph2/exact/linear/minmod/eta=2"),
        (
            "gsph2/sigma=1/courant=0.20/eta=1.2",
            "gsph2/exact/linear/minmod/eta=1.2/courant=0.2/sigma=1",
        ),
        ("sph/courant=0.3", "sph/courant=0.3"),
    ] {
        let spec: SchemeSpec = input.parse().unwrap_or_else(|e| panic!("{input}: {e}"));
        assert_eq!(spec.to_string(), canonical, "{input}");
    }
    assert_eq!(
        SchemeSpec::default().to_string(),
        "gsph2/exact/linear/minmod"
    );
    for &f in Family::ALL {
        assert_eq!(
            f.as_str().parse::<SchemeSpec>().unwrap(),
            SchemeSpec::of(f),
            "{f}"
        );
    }
}

/// Bad names: the typed error and its message.
#[test]
fn errors_name_what_is_wrong() {
    use SpecError::*;
    let cases: Vec<(&str, SpecError, &str)> = vec![
        (
            "sph/hllc",
            ExtraPart {
                family: Family::Sph,
                what: "Riemann solver",
                found: "hllc".into(),
            },
            "sph takes no Riemann solver ('hllc'): standard SPH takes only options \
             (kernel, eta, courant, gradh, balsara)",
        ),
        (
            "cw03/exact/linear",
            ExtraPart {
                family: Family::Cw03,
                what: "density interpolant",
                found: "linear".into(),
            },
            "cw03 takes no density interpolant ('linear'): cw03 takes a Riemann solver (its \
             interpolant is point, its order first)",
        ),
        (
            "gsph1/exact/linear/minmod",
            ExtraPart {
                family: Family::Gsph1,
                what: "limiter",
                found: "minmod".into(),
            },
            "gsph1 takes no limiter ('minmod'): gsph1 takes a Riemann solver and a density \
             interpolant (a limiter is gsph2's)",
        ),
        (
            "gsph2/exact/linear/minmod/x",
            ExtraPart {
                family: Family::Gsph2,
                what: "further part",
                found: "x".into(),
            },
            "gsph2 takes no further part ('x'): gsph2 takes a Riemann solver, a density \
             interpolant and a limiter",
        ),
        (
            "gsph3",
            UnknownFamily {
                found: "gsph3".into(),
            },
            "unknown scheme family 'gsph3' (expected sph, cw03, gsph1 or gsph2)",
        ),
        (
            "",
            UnknownFamily { found: "".into() },
            "unknown scheme family '' (expected sph, cw03, gsph1 or gsph2)",
        ),
        (
            "gsph2//cubic",
            EmptyPart {
                spec: "gsph2//cubic".into(),
            },
            "empty part in scheme 'gsph2//cubic'",
        ),
        (
            "gsph2/",
            EmptyPart {
                spec: "gsph2/".into(),
            },
            "empty part in scheme 'gsph2/'",
        ),
        (
            "gsph2/roe",
            UnknownValue {
                what: "Riemann solver",
                found: "roe".into(),
                expected: "exact, vanleer, hllc, acoustic or adaptive",
            },
            "unknown Riemann solver 'roe' (expected exact, vanleer, hllc, acoustic or adaptive)",
        ),
        (
            "gsph2/exact/quintic",
            UnknownValue {
                what: "density interpolant",
                found: "quintic".into(),
                expected: "linear, cubic or point",
            },
            "unknown density interpolant 'quintic' (expected linear, cubic or point)",
        ),
        (
            "gsph2/exact/linear/superbee",
            UnknownValue {
                what: "limiter",
                found: "superbee".into(),
                expected: "minmod, mc, vanleer or unlimited",
            },
            "unknown limiter 'superbee' (expected minmod, mc, vanleer or unlimited)",
        ),
        (
            "sph/kernel=quartic",
            UnknownValue {
                what: "kernel",
                found: "quartic".into(),
                expected: "m4, wendland-c2, wendland-c4 or gaussian",
            },
            "unknown kernel 'quartic' (expected m4, wendland-c2, wendland-c4 or gaussian)",
        ),
        (
            "gsph2/sigma=2",
            UnknownValue {
                what: "value of sigma",
                found: "2".into(),
                expected: "1 or sqrt2",
            },
            "unknown value of sigma '2' (expected 1 or sqrt2)",
        ),
        (
            "sph/gradh=maybe",
            UnknownValue {
                what: "value of gradh",
                found: "maybe".into(),
                expected: "on or off",
            },
            "unknown value of gradh 'maybe' (expected on or off)",
        ),
        (
            "sph/colour=red",
            UnknownOption {
                key: "colour".into(),
            },
            "unknown option 'colour' (expected kernel, eta, courant, sigma, gradh or balsara)",
        ),
        (
            "gsph2/kernel=m4",
            OptionNotForFamily {
                family: Family::Gsph2,
                key: "kernel",
            },
            "gsph2 takes no option kernel (I02's density interpolants and sigma = sqrt2 are \
             derived for the Gaussian kernel); its options: eta, courant, sigma",
        ),
        (
            "sph/sigma=1",
            OptionNotForFamily {
                family: Family::Sph,
                key: "sigma",
            },
            "sph takes no option sigma; its options: kernel, eta, courant, gradh, balsara",
        ),
        (
            "cw03/gradh=off",
            OptionNotForFamily {
                family: Family::Cw03,
                key: "gradh",
            },
            "cw03 takes no option gradh; its options: kernel, eta, courant",
        ),
        (
            "sph/eta=1/eta=2",
            RepeatedOption { key: "eta" },
            "option eta given twice",
        ),
        (
            "gsph2/eta=1.2/hllc",
            ValueAfterOption {
                found: "hllc".into(),
            },
            "'hllc' after a key=value option: solver, interpolant and limiter come first",
        ),
        (
            "gsph2/eta=0",
            BadEta { found: "0".into() },
            "eta must be a finite positive number, got '0'",
        ),
        (
            "sph/eta=-1.2",
            BadEta {
                found: "-1.2".into(),
            },
            "eta must be a finite positive number, got '-1.2'",
        ),
        (
            "sph/eta=inf",
            BadEta {
                found: "inf".into(),
            },
            "eta must be a finite positive number, got 'inf'",
        ),
        (
            "sph/eta=NaN",
            BadEta {
                found: "NaN".into(),
            },
            "eta must be a finite positive number, got 'NaN'",
        ),
        (
            "sph/eta=",
            BadEta { found: "".into() },
            "eta must be a finite positive number, got ''",
        ),
        (
            "gsph2/courant=0",
            BadCourant { found: "0".into() },
            "courant must be a finite positive number, got '0'",
        ),
        (
            "cw03/courant=-0.3",
            BadCourant {
                found: "-0.3".into(),
            },
            "courant must be a finite positive number, got '-0.3'",
        ),
        (
            "sph/courant=NaN",
            BadCourant {
                found: "NaN".into(),
            },
            "courant must be a finite positive number, got 'NaN'",
        ),
        (
            "gsph1/courant=0.2/courant=0.3",
            RepeatedOption { key: "courant" },
            "option courant given twice",
        ),
        (
            "gsph1/hllc/point/sigma=1",
            IsCw03 {
                cw03: "cw03/hllc/kernel=gaussian/eta=1.5".into(),
            },
            "gsph1 with the point interpolant and sigma=1 is the simplest GSPH: write \
             'cw03/hllc/kernel=gaussian/eta=1.5'",
        ),
    ];
    for (input, error, message) in cases {
        let got = input.parse::<SchemeSpec>();
        assert_eq!(got, Err(error.clone()), "{input}");
        assert_eq!(error.to_string(), message, "{input}");
    }
    // A spec built by hand is checked the same way.
    let bad = SchemeSpec::of(Family::Sph).with_eta(Some(-1.0));
    assert_eq!(
        bad.validate(),
        Err(SpecError::BadEta { found: "-1".into() })
    );
    let bad = SchemeSpec::of(Family::Gsph2).with_courant(Some(f64::INFINITY));
    assert_eq!(
        bad.validate(),
        Err(SpecError::BadCourant {
            found: "inf".into()
        })
    );
}

/// What a visitor sees of the built scheme.
struct Seen;

impl<const D: usize> SchemeVisitor<f64, D> for Seen {
    type Output = (String, f64, &'static str);
    fn visit<S: ForceScheme<f64, D>>(self, scheme: S) -> Self::Output {
        assert!(scheme.validate().is_ok());
        (scheme.name(), scheme.eta(), std::any::type_name::<S>())
    }
}

/// One naming: in every dimension the built scheme's `name()` is the canonical form of the spec
/// (without an η equal to the dimension's default), that name parses back to a spec building
/// the same scheme, and the scheme's η is the spec's.
#[test]
fn built_schemes_are_named_by_their_spec() {
    fn check<const D: usize>() {
        for spec in all_specs() {
            let (name, eta, ty) = spec.visit::<f64, D, _>(Seen);
            assert_eq!(name, spec.in_dim(D).to_string(), "{spec} D={D}");
            assert_eq!(eta, spec.eta(D), "{spec} D={D}");
            let again: SchemeSpec = name.parse().unwrap();
            assert_eq!(again.visit::<f64, D, _>(Seen), (name, eta, ty), "{spec}");
        }
    }
    check::<1>();
    check::<2>();
    check::<3>();
}

/// The defaults of each family are exactly the constructors: same type, name and η.
#[test]
fn family_defaults_are_the_constructors() {
    fn seen<S: ForceScheme<f64, 1> + 'static>(s: S) -> (String, f64, &'static str) {
        <Seen as SchemeVisitor<f64, 1>>::visit(Seen, s)
    }
    let spec = |s: &str| s.parse::<SchemeSpec>().unwrap().visit::<f64, 1, _>(Seen);
    assert_eq!(spec("sph"), seen(StandardSph::new(CubicSpline, 2.0)));
    assert_eq!(
        spec("sph/eta=1.2/gradh=off"),
        seen(StandardSph::eq10(CubicSpline, 1.2))
    );
    assert_eq!(
        spec("cw03"),
        seen(Gsph::cw03(CubicSpline, Exact::default(), 2.0))
    );
    assert_eq!(
        spec("cw03/exact/kernel=gaussian/eta=1.5"),
        seen(Gsph::cw03(Gaussian, Exact::default(), 1.5))
    );
    assert_eq!(
        spec("gsph1"),
        seen(Gsph::i02(
            Gaussian,
            Linear,
            Exact::default(),
            Order::First,
            1.5
        ))
    );
    assert_eq!(
        spec("gsph2/exact/cubic"),
        seen(Gsph::i02(
            Gaussian,
            Cubic::new(),
            Exact::default(),
            Order::Second,
            1.5
        ))
    );
    assert_eq!(
        spec("gsph2/hllc/linear/mc"),
        seen(Gsph::i02(Gaussian, Linear, Hllc, Order::Second, 1.5).with_limiter(Mc))
    );
    assert_eq!(spec("sph").1, Family::Sph.eta(1));
    assert_eq!(spec("gsph2").1, Family::Gsph2.eta(1));
}

/// Schemes outside the spec vocabulary are named in the same grammar with what they have, and
/// those names do not parse: another kernel for I02 GSPH, the pure cubic, another σ.
#[test]
fn schemes_no_spec_builds_have_names_that_do_not_parse() {
    let named = |name: String| {
        assert!(name.parse::<SchemeSpec>().is_err(), "{name}");
        name
    };
    let m4 = Gsph::i02(CubicSpline, Linear, Exact::default(), Order::First, 1.5);
    assert_eq!(
        named(ForceScheme::<f64, 2>::name(&m4)),
        "gsph1/exact/linear/kernel=m4"
    );
    let pure = Gsph::i02(
        Gaussian,
        Cubic::pure(),
        Exact::default(),
        Order::Second,
        1.5,
    );
    assert_eq!(
        named(ForceScheme::<f64, 2>::name(&pure)),
        "gsph2/exact/cubic (pure)/minmod"
    );
    let mut sigma = Gsph::i02(Gaussian, Point, Exact::default(), Order::First, 1.5);
    sigma.kernel_scale = 1.25;
    assert_eq!(
        named(ForceScheme::<f64, 2>::name(&sigma)),
        "gsph1/exact/point/sigma=1.25"
    );
    // The point interpolant with σ = 1 at first order is CW03 whatever the constructor.
    let mut cw03 = Gsph::i02(WendlandC4, Point, Hllc, Order::First, 1.2);
    cw03.kernel_scale = 1.0;
    assert_eq!(
        ForceScheme::<f64, 2>::name(&cw03),
        "cw03/hllc/kernel=wendland-c4"
    );
}

/// A spec's boxed simulation steps exactly as the concrete `Simulation` of the scheme it names:
/// same bits after 20 steps of a 1-D Sod tube (f64 and f32), for a scheme of each family.
#[test]
fn boxed_simulation_steps_as_the_concrete_one() {
    use gsph::scene::ShockTube;
    use gsph::{Real, RunConfig};
    fn compare<T: Real, S: ForceScheme<T, 1>>(spec: &str, scheme: S) {
        let spec: SchemeSpec = spec.parse().unwrap();
        let tube = ShockTube::sod().scene::<T, 1>(400, spec.eta(1)).unwrap();
        let mut boxed = spec.simulation(tube.clone(), RunConfig::default()).unwrap();
        let mut concrete = tube.into_simulation(scheme, RunConfig::default()).unwrap();
        for _ in 0..20 {
            boxed.advance(1.0).unwrap();
            concrete.advance(1.0).unwrap();
        }
        assert_eq!(boxed.scheme_name(), concrete.scheme().name());
        assert_eq!(boxed.time().to_bits(), concrete.time().to_bits());
        let (a, b) = (boxed.particles(), concrete.particles());
        for i in 0..a.len() {
            assert_eq!(a.x[i], b.x[i], "{spec}: x of particle {i}");
            assert_eq!(a.v[i], b.v[i], "{spec}: v of particle {i}");
            assert_eq!(a.u[i], b.u[i], "{spec}: u of particle {i}");
        }
    }
    compare::<f64, _>("sph", StandardSph::new(CubicSpline, 2.0));
    compare::<f32, _>("cw03/hllc", Gsph::cw03(CubicSpline, Hllc, 2.0));
    compare::<f64, _>(
        "gsph2/exact/cubic/mc",
        Gsph::i02(Gaussian, Cubic::new(), Exact::default(), Order::Second, 1.5).with_limiter(Mc),
    );
}

/// Outside f32/f64 in 1-3 D a spec's boxed simulation is a typed error, not a panic.
#[test]
fn boxed_simulation_refuses_four_dimensions() {
    use gsph::nalgebra::SVector;
    use gsph::{Boundary, Domain, IdealGas, ParticleInit, Particles, RunConfig, Scene};
    let particles = Particles::new(ParticleInit {
        x: vec![SVector::<f64, 4>::repeat(0.5)],
        v: vec![SVector::zeros()],
        m: vec![1.0],
        u: vec![1.0],
        h: vec![0.1],
    })
    .unwrap();
    let scene = Scene {
        domain: Domain::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Periodic)
            .unwrap(),
        eos: IdealGas::new(5.0 / 3.0).unwrap(),
        particles,
    };
    let spec: SchemeSpec = "sph".parse().unwrap();
    match spec.simulation(scene, RunConfig::default()) {
        Err(gsph::Error::UnsupportedInstance { precision, dim }) => {
            assert_eq!((precision, dim), ("f64", 4));
        }
        Err(e) => panic!("wrong error: {e}"),
        Ok(_) => panic!("a 4-D spec simulation was built"),
    }
}

/// `courant=` sets the Courant number of the step: on a Sod tube at rest (the force criterion
/// does not bind at the first step, a = 0 away from the diaphragm and the Courant step is
/// C h / (2c) there), the first step at C = 0.15 is half the step at the default C = 0.3, for
/// every family.
#[test]
fn courant_option_sets_the_step() {
    use gsph::scene::ShockTube;
    use gsph::{COURANT, RunConfig};
    for family in ["sph", "cw03", "gsph1", "gsph2"] {
        let first_dt = |spec: &str| {
            let spec: SchemeSpec = spec.parse().unwrap();
            let scene = ShockTube::sod().scene::<f64, 1>(200, spec.eta(1)).unwrap();
            let mut sim = spec.simulation(scene, RunConfig::default()).unwrap();
            sim.advance(1.0).unwrap().dt
        };
        let default = first_dt(family);
        let half = first_dt(&format!("{family}/courant={}", COURANT / 2.0));
        assert!(
            (half / default - 0.5).abs() < 1e-12,
            "{family}: dt {half} at C/2 against {default} at C"
        );
    }
}
