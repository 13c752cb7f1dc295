//! The 2-D Sedov-Taylor blast at test size: the similarity constant against published values,
//! and every scheme's shock radius and growth exponent against the self-similar solution.

use paper_checks::report::{assert_all, table};
use paper_checks::stability::sedov::{self, GAMMA};

#[test]
fn xi0_matches_published_values() {
    // Kamm & Timmes (2007) §4.1, γ = 1.4, ρ0 = 1, t = 1: the energy that puts the shock at r.
    // Their planar energy is that of one half-space, α/2 in the convention here.
    for (nu, e, r, factor) in [
        (1, 0.0673185, 0.5, 0.5),
        (2, 0.311357, 0.75, 1.0),
        (3, 0.851072, 1.0, 1.0),
    ] {
        let alpha = sedov::sedov_alpha(1.4, nu).unwrap() * factor;
        let radius = (e / alpha).powf(1.0 / (f64::from(nu) + 2.0));
        assert!(
            (radius / r - 1.0).abs() < 1e-3,
            "ν = {nu}: R = {radius}, Kamm & Timmes {r}"
        );
    }
    // The spherical γ = 5/3 blast: ξ0 = 1.15167.
    let x = sedov::xi0(GAMMA, 3).unwrap();
    assert!((x - 1.15167).abs() < 1e-5, "ξ0(5/3, 3) = {x}");
    // Converged in the step count.
    for nu in 1..=3 {
        let a = sedov::sedov_alpha_steps(GAMMA, nu, sedov::ODE_STEPS).unwrap();
        let b = sedov::sedov_alpha_steps(GAMMA, nu, 2 * sedov::ODE_STEPS).unwrap();
        assert!((a / b - 1.0).abs() < 1e-8, "ν = {nu}: {a} against {b}");
    }
    let x2 = sedov::xi0(GAMMA, 2).unwrap();
    assert!((x2 - 1.1538).abs() < 1e-3, "ξ0(5/3, 2) = {x2}");
    assert!(sedov::xi0(1.0, 2).is_err() && sedov::xi0(1.4, 4).is_err());
}

#[test]
fn scene_holds_the_blast_energy() {
    let scene = sedov::scene(sedov::TEST_N, 1.2).unwrap();
    let p = &scene.particles;
    let thermal: f64 = (0..p.len()).map(|i| p.m[i] * p.u[i]).sum();
    let ambient = sedov::P_AMBIENT / (GAMMA - 1.0);
    assert!((thermal - ambient - sedov::E_BLAST).abs() < 1e-12);
    assert!(sedov::scene(7, 1.2).is_err());
}

#[test]
fn blast_follows_the_self_similar_radius() {
    let config = sedov::test_config().unwrap();
    let runs = sedov::compute(&config).unwrap();
    let rows = sedov::rows(&runs);
    eprintln!("{}", table(&rows));
    assert_all(&rows);
}
