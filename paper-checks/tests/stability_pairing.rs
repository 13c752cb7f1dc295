//! The nonlinear pairing runs at test size: a randomly perturbed hexagonal lattice evolved with
//! standard SPH, its smallest pair distance against the linear pairing chart.

use gsph::Domain;
use paper_checks::report::{assert_all, table};
use paper_checks::stability::pairing::{
    self, AMPLITUDE, INTACT, PAIRED, PairingConfig, SEED, min_pair_distance, perturbed_lattice,
    spacing,
};
use paper_checks::stability::spectrum::{Lattice, LatticeKind};

#[test]
fn the_start_is_the_lattice_within_its_offsets() {
    let lattice = Lattice::new(LatticeKind::Hexagonal, 16).unwrap();
    let domain: Domain<f64, 2> = perturbed_lattice(lattice, 1.35, 0.0, SEED).unwrap().domain;
    let exact = min_pair_distance(&domain, &lattice.positions()) / spacing();
    assert!((exact - 1.0).abs() < 1e-12, "unperturbed: {exact}");
    let scene = perturbed_lattice(lattice, 1.35, AMPLITUDE, SEED).unwrap();
    let start = min_pair_distance(&scene.domain, &scene.particles.x) / spacing();
    // Two particles move towards each other by at most √2 A Δx each.
    let bound = 1.0 - 2.0 * 2f64.sqrt() * AMPLITUDE / spacing();
    assert!(
        start >= bound && start < 1.0,
        "start {start}, bound {bound}"
    );
    assert!(bound > INTACT && PAIRED < INTACT);
}

#[test]
fn nonlinear_pairing_agrees_with_the_linear_chart() {
    let config = PairingConfig::test();
    let runs = pairing::run_cells(&config).unwrap();
    let rows = pairing::rows(&config, &runs);
    println!("{}", table(&rows));
    assert!(rows.iter().all(|r| r.check == "stability"));
    // One intact row per stable cell, one paired row per unstable M4 cell: all six cells.
    assert_eq!(rows.iter().filter(|r| r.asserted()).count(), runs.len());
    assert_all(&rows);
}
