//! `Simulation::state` and `Simulation::resume`: a resumed run continues bit for bit.

use gsph::interpolant::Linear;
use gsph::kernel::{CubicSpline, Gaussian};
use gsph::riemann::Exact;
use gsph::scene::shear_layer;
use gsph::{
    Error, ForceScheme, Gsph, Integrator, Order, Quantity, RunConfig, Scene, Simulation,
    StandardSph, State,
};

/// Every stored bit of two states, field by field; the first difference is named.
fn assert_same_bits(a: &State<f64, 2>, b: &State<f64, 2>) {
    assert_eq!(a.time.to_bits(), b.time.to_bits(), "time");
    assert_eq!(a.step, b.step, "step");
    assert_eq!(a.evaluated, b.evaluated, "evaluated");
    assert_eq!(a.cell_order, b.cell_order, "cell_order");
    let (p, q) = (&a.particles, &b.particles);
    assert_eq!(p.len(), q.len(), "particle count");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let vbits = |v: &[gsph::nalgebra::SVector<f64, 2>]| {
        v.iter()
            .flat_map(|x| x.iter().map(|c| c.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(vbits(&p.x), vbits(&q.x), "x");
    assert_eq!(vbits(&p.v), vbits(&q.v), "v");
    assert_eq!(bits(&p.m), bits(&q.m), "m");
    assert_eq!(bits(&p.u), bits(&q.u), "u");
    assert_eq!(bits(&p.h), bits(&q.h), "h");
    assert_eq!(bits(&p.rho), bits(&q.rho), "rho");
    assert_eq!(bits(&p.p), bits(&q.p), "p");
    assert_eq!(bits(&p.c), bits(&q.c), "c");
    assert_eq!(p.tag, q.tag, "tag");
    assert_eq!(vbits(&a.derivatives.a), vbits(&b.derivatives.a), "a");
    assert_eq!(bits(&a.derivatives.du), bits(&b.derivatives.du), "du");
}

/// Reorders every 4 steps, so that a resume after 8 steps starts with a reorder.
const CONFIG: RunConfig = RunConfig {
    force_factor: 0.25,
    dt_max: f64::INFINITY,
    dt_min: 1e-12,
    sort_every: 4,
    skin: 0.0,
};

fn steps<S: ForceScheme<f64, 2>>(sim: &mut Simulation<f64, 2, S>, k: usize) {
    for _ in 0..k {
        sim.advance(f64::INFINITY).unwrap();
    }
}

/// 2K steps straight (two threads) against k steps, `state`, `resume` on one thread, 2K − k
/// steps, for k = K (a reorder step: `CONFIG` reorders every 4 steps) and k = K + 1.
///
/// Neither the cell order nor the KDK flag is decoration. At k = K the I02 step reorders with
/// the lists built at the previous positions, so a resume without the saved cell order diverges
/// (`order_matters`); a KDK resume rebuilds those lists from the saved state. At k = K + 1 a KDK
/// step kicks with the saved derivatives (evaluated at the predicted velocities), so a resume
/// that re-evaluates them at the corrected velocities diverges.
fn resume_is_bit_identical<S: ForceScheme<f64, 2>>(
    make: impl Fn() -> S + Sync,
    scene: &Scene<f64, 2>,
    order_matters: bool,
) {
    const K: usize = 8;
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let straight = two.install(|| {
        let mut sim = scene.simulation(make(), CONFIG).unwrap();
        steps(&mut sim, 2 * K);
        sim.state()
    });
    let taken = |k: usize| {
        two.install(|| {
            let mut sim = scene.simulation(make(), CONFIG).unwrap();
            steps(&mut sim, k);
            sim.state()
        })
    };
    let continued = |state: State<f64, 2>, k: usize| {
        one.install(|| {
            let mut sim =
                Simulation::resume(make(), scene.domain, scene.eos, state, CONFIG).unwrap();
            steps(&mut sim, 2 * K - k);
            sim.state()
        })
    };
    let kdk = make().integrator() == Integrator::Kdk;
    for k in [K, K + 1] {
        let half = taken(k);
        assert!(half.cell_order.is_some());
        assert_eq!(half.evaluated, kdk);
        let resumed = one.install(|| {
            let sim =
                Simulation::resume(make(), scene.domain, scene.eos, half.clone(), CONFIG).unwrap();
            sim.state()
        });
        assert_same_bits(&resumed, &half);
        assert_same_bits(&continued(half, k), &straight);
    }
    let unordered = State {
        cell_order: None,
        ..taken(K)
    };
    assert_eq!(
        continued(unordered, K).particles.x == straight.particles.x,
        !order_matters,
        "whether the saved cell order changes the continuation"
    );
    if kdk {
        let fresh = State {
            evaluated: false,
            ..taken(K + 1)
        };
        assert!(continued(fresh, K + 1).particles.v != straight.particles.v);
    }
}

#[test]
fn resumed_i02_run_is_bit_identical() {
    let scene = shear_layer::<f64>(16, 1.5).unwrap();
    resume_is_bit_identical(
        || Gsph::i02(Gaussian, Linear, Exact::default(), Order::Second, 1.5),
        &scene,
        true,
    );
}

#[test]
fn resumed_kdk_run_is_bit_identical() {
    let scene = shear_layer::<f64>(16, 1.2).unwrap();
    resume_is_bit_identical(|| StandardSph::new(CubicSpline, 1.2), &scene, false);
}

#[test]
fn resume_refuses_inconsistent_states() {
    let scene = shear_layer::<f64>(16, 1.2).unwrap();
    let scheme = || StandardSph::new(CubicSpline, 1.2);
    let mut sim = scene.simulation(scheme(), CONFIG).unwrap();
    steps(&mut sim, 5);
    let good = sim.state();
    let n = good.particles.len();
    let resume = |state: State<f64, 2>| {
        Simulation::resume(scheme(), scene.domain, scene.eos, state, CONFIG).err()
    };
    assert!(resume(good.clone()).is_none());

    let mut s = good.clone();
    s.derivatives.du.pop();
    assert_eq!(
        resume(s),
        Some(Error::LengthMismatch {
            quantity: Quantity::EnergyRate,
            expected: n,
            found: n - 1
        })
    );
    let mut s = good.clone();
    s.derivatives.a[7].x = f64::NAN;
    assert!(matches!(
        resume(s),
        Some(Error::InvalidParticle {
            index: 7,
            quantity: Quantity::Acceleration,
            ..
        })
    ));
    let mut s = good.clone();
    s.time = -1.0;
    assert!(matches!(
        resume(s),
        Some(Error::InvalidParameter { name: "time", .. })
    ));
    let mut s = good.clone();
    if let Some(order) = &mut s.cell_order {
        order[1] = order[0];
    }
    assert!(matches!(
        resume(s),
        Some(Error::InvalidParameter {
            name: "cell_order",
            ..
        })
    ));
    let mut s = good.clone();
    s.particles.h[3] = 0.0;
    assert!(matches!(
        resume(s),
        Some(Error::InvalidParticle {
            index: 3,
            quantity: Quantity::SmoothingLength,
            ..
        })
    ));
}

/// A spec's boxed simulation, its state taken through `DynSimulation::state` after k steps and
/// resumed with `SchemeSpec::resume` on another thread count, ends 2K steps in the state of the
/// uninterrupted boxed run, bit for bit (k = K, a reorder step, and k = K + 1), and its scheme is
/// the spec's.
#[test]
fn spec_resumed_boxed_run_is_bit_identical() {
    use gsph::select::SchemeSpec;
    const K: usize = 8;
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let (one, two) = (pool(1), pool(2));
    for name in ["gsph2/exact/linear/mc", "sph"] {
        let spec: SchemeSpec = name.parse().unwrap();
        let scene = shear_layer::<f64>(16, spec.eta(2)).unwrap();
        let run = |sim: &mut dyn gsph::DynSimulation<f64, 2>, k: usize| {
            for _ in 0..k {
                sim.advance(f64::INFINITY).unwrap();
            }
        };
        let straight = two.install(|| {
            let mut sim = spec.simulation(scene.clone(), CONFIG).unwrap();
            run(sim.as_mut(), 2 * K);
            sim.state()
        });
        for k in [K, K + 1] {
            let half = two.install(|| {
                let mut sim = spec.simulation(scene.clone(), CONFIG).unwrap();
                run(sim.as_mut(), k);
                sim.state()
            });
            assert_eq!(half.step, k as u64);
            let resumed = one.install(|| {
                let mut sim = spec.resume(scene.domain, scene.eos, half, CONFIG).unwrap();
                assert_eq!(sim.scheme_name(), spec.in_dim(2).to_string());
                assert_eq!(sim.step(), k as u64);
                run(sim.as_mut(), 2 * K - k);
                sim.state()
            });
            assert_same_bits(&resumed, &straight);
        }
    }
}

/// Outside the compiled instances a spec-level resume is a typed error, not a panic.
#[test]
fn spec_resume_refuses_four_dimensions() {
    use gsph::nalgebra::SVector;
    use gsph::select::SchemeSpec;
    use gsph::{Boundary, Derivatives, Domain, IdealGas, ParticleInit, Particles};
    let spec: SchemeSpec = "gsph2".parse().unwrap();
    let domain =
        Domain::<f64, 4>::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Periodic)
            .unwrap();
    let particles = Particles::new(ParticleInit {
        x: vec![SVector::repeat(0.5)],
        v: vec![SVector::zeros()],
        m: vec![1.0],
        u: vec![1.0],
        h: vec![0.5],
    })
    .unwrap();
    let state = State {
        particles,
        derivatives: Derivatives::zeros(1),
        time: 0.0,
        step: 0,
        evaluated: false,
        cell_order: None,
    };
    match spec.resume(domain, IdealGas::new(1.4).unwrap(), state, CONFIG) {
        Err(e) => assert_eq!(
            e,
            Error::UnsupportedInstance {
                precision: "f64",
                dim: 4
            }
        ),
        Ok(_) => panic!("a 4-D spec resume was built"),
    }
}
