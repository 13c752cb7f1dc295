//! Every validation error is raised, and names the right quantity and particle.

use gsph::nalgebra::SVector;
use gsph::{Boundary, Domain, Error, IdealGas, Particles, Quantity};

type V2 = SVector<f64, 2>;

fn good(n: usize) -> (Vec<V2>, Vec<V2>, Vec<f64>, Vec<f64>, Vec<f64>) {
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
    let err = Particles::<f64, 2>::new(gsph::ParticleInit {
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
    let e = Particles::new(gsph::ParticleInit {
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
    let e = Particles::new(gsph::ParticleInit { x, v, m, u, h }).unwrap_err();
    assert_eq!(invalid(e), (3, Quantity::Velocity));
}

#[test]
fn non_positive_mass_energy_h() {
    let (x, v, mut m, u, h) = good(4);
    m[1] = 0.0;
    let e = Particles::new(gsph::ParticleInit {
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
    let e = Particles::new(gsph::ParticleInit {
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
    let e = Particles::new(gsph::ParticleInit { x, v, m, u, h }).unwrap_err();
    assert_eq!(invalid(e), (3, Quantity::SmoothingLength));
}

#[test]
fn length_mismatch() {
    let (x, v, m, u, mut h) = good(4);
    h.pop();
    let e = Particles::new(gsph::ParticleInit { x, v, m, u, h }).unwrap_err();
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
    let p = Particles::new(gsph::ParticleInit { x, v, m, u, h }).unwrap();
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
