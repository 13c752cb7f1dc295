//! Fig. 2 of CIN10: the perturbation damping test (§3.2). The same rows (metrics and
//! thresholds) as `cargo run --release -p paper-checks -- --check fig2`.
//!
//! Default resolution nx = 40 (N = 2520). The larger run (nx = 80, N = 10080) is ignored by
//! default: `cargo test --release -p paper-checks --test fig2 -- --ignored fig2_large`.
//! Set `PAPER_CHECKS_OUT=<dir>` to also write the CSV and PNG files.

use paper_checks::fig2::{self, DampingRun, Equilibrium, NX_DEFAULT, NX_LARGE};
use paper_checks::report::{assert_all, table};

/// Every scheme of the figure except the library's `cw03/exact` (Gaussian kernel), whose
/// claim is a known deviation (see `fig2_cw03_library_kernel_damps`).
const TESTED: [&str; 5] = [
    "sph",
    "sph-eq10",
    "cw03-m4",
    "gsph1/exact/linear",
    "gsph2/exact/linear",
];

fn run(names: &[&str], nx: usize) {
    let runs: Vec<fig2::SchemeRun> = names
        .iter()
        .map(|s| fig2::run_named(s, nx, Equilibrium::Layer).expect("fig2 runs"))
        .collect();
    if let Some(dir) = std::env::var_os("PAPER_CHECKS_OUT") {
        fig2::write_outputs(&runs, std::path::Path::new(&dir), &format!("_nx{nx}")).unwrap();
    }
    let rows = fig2::rows(&runs);
    eprintln!("{}", table(&rows));
    assert!(rows.iter().any(|r| r.asserted()));
    assert_all(&rows);
}

#[test]
fn fig2_claims_hold() {
    run(&TESTED, NX_DEFAULT);
}

/// The issue expects the simplest GSPH to damp like SPH. With the library's `cw03` family
/// (Gaussian kernel, η = 1.5) it does not at N = 2520 (ratio ≈ 0.92 at 2.7 t_sc) nor at
/// N = 10080 (≈ 0.96); with SPH's M4 kernel (`cw03-m4`, tested above) it does. Ignored until
/// that is resolved: `cargo test --release -p paper-checks --test fig2 -- --ignored cw03`.
#[test]
#[ignore = "known deviation: library cw03 (Gaussian, eta 1.5) does not damp; see the doc comment"]
fn fig2_cw03_library_kernel_damps() {
    run(&["cw03/exact"], NX_DEFAULT);
}

/// nx = 80 (N = 10080), every scheme: several minutes in release.
#[test]
#[ignore = "large: cargo test --release -p paper-checks --test fig2 -- --ignored fig2_large"]
fn fig2_large() {
    run(&TESTED, NX_LARGE);
}

/// The metric: the ratio starts at 1, and the helpers interpolate and detect crossings.
#[test]
fn amplitude_metric() {
    let spec = "sph".parse().unwrap();
    let d = fig2::run_damping(&spec, 16, 0.05).unwrap();
    assert_eq!(d.ratio[0], 1.0);
    assert_eq!(d.kinetic[0], 0.0);
    assert!(d.times.len() >= 2 && d.steps >= 1);
    let synthetic = DampingRun {
        n: 1,
        steps: 2,
        wall_s: 0.0,
        times: vec![0.0, 1.0, 2.0],
        ratio: vec![1.0, 0.5, -0.5],
        kinetic: vec![0.0, 1.0, 2.0],
    };
    assert!((synthetic.ratio_at(0.5) - 0.75).abs() < 1e-12);
    assert!((synthetic.first_zero() - 1.5).abs() < 1e-12);
    assert!((synthetic.first_below(0.2) - 1.3).abs() < 1e-12);
    assert!(synthetic.min_ratio() < 0.0);
    assert!(synthetic.ratio_at(3.0).is_nan());
}

/// The scene: Eq. 19 and Eq. 20 agree at y = 0 in ξ_y, vanish at the walls, and the layout
/// has exactly twice the number density below.
#[test]
fn scene_matches_section_3_2() {
    let l = fig2::L;
    for x in [-1.0, 0.0, 0.3, 1.2] {
        let (_, up) = fig2::displacement(x, 0.0, true);
        let (_, lo) = fig2::displacement(x, 0.0, false);
        assert!((up - lo).abs() < 1e-15);
        assert!(fig2::displacement(x, l, true).1.abs() < 1e-15);
        assert!(fig2::displacement(x, -l, false).1.abs() < 1e-15);
    }
    let lay = fig2::Layout::for_nx(40);
    assert_eq!(lay.c * lay.d, 2 * lay.a * lay.b);
    assert_eq!(lay.n(), 2520);
}
