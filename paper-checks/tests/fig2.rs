//! Fig. 2 of CIN10: the perturbation damping test (§3.2). The same rows (metrics and
//! thresholds) as `cargo run --release -p paper-checks -- --check fig2`.
//!
//! Default resolution nx = 40 (N = 2520). The larger run (nx = 80, N = 10080) is ignored by
//! default: `cargo test --release -p paper-checks --test fig2 -- --ignored fig2_large`.
//! Set `PAPER_CHECKS_OUT=<dir>` to also write the CSV and PNG files.

use paper_checks::fig2::{self, DampingRun, Equilibrium, NX_DEFAULT, NX_LARGE, contrast};
use paper_checks::report::{assert_all, table};
use paper_checks::variants::SPH_EQ10;

/// Every asserted scheme of the figure (the diagnostic `cw03/exact/kernel=gaussian/eta=1.5`,
/// an info row only, is run by the main job: `cargo run --release -p paper-checks -- --check
/// fig2`).
const TESTED: [&str; 5] = [
    "sph",
    SPH_EQ10,
    "cw03/exact",
    "gsph1/exact/linear",
    "gsph2/exact/linear/minmod",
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

/// "The simplest GSPH shows also the absence of the KHI in a density gradient" (CIN10 §3.3): it
/// damps the interface like SPH. The library's `cw03` family (standard SPH's M4 kernel,
/// η = 1.2) is asserted at N = 2520 in `fig2_claims_hold`; this checks it at
/// the larger resolution, nx = 80 (N = 10080), and is expected to pass (measured: ratio < 0.2
/// from 2.41 t_sc, 0.086 at 2.7 t_sc, −0.26 at 4 t_sc; with the Gaussian at η = 1.5, the
/// variant `cw03/exact/kernel=gaussian/eta=1.5`, CW03 does not damp: ratio ≈ 0.96 at 2.7 t_sc
/// at N = 10080).
/// About 25 s in release (991 steps), which would lengthen the default run by half, so ignored:
/// `cargo test --release -p paper-checks --test fig2 -- --ignored cw03`.
#[test]
#[ignore = "large: cargo test --release -p paper-checks --test fig2 -- --ignored cw03"]
fn fig2_cw03_library_damps_large() {
    run(&["cw03/exact"], NX_LARGE);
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
    // The row drifts start at zero and stay below a row spacing over this short run.
    assert_eq!(
        (d.drift_upper[0], d.drift_lower[0], d.gap[0]),
        (0.0, 0.0, 0.0)
    );
    assert!(d.gap.iter().all(|g| g.abs() < 1.0), "{:?}", d.gap);
    let synthetic = DampingRun {
        n: 1,
        steps: 2,
        wall_s: 0.0,
        times: vec![0.0, 1.0, 2.0],
        ratio: vec![1.0, 0.5, -0.5],
        kinetic: vec![0.0, 1.0, 2.0],
        drift_upper: vec![0.0, 0.1, 0.2],
        drift_lower: vec![0.0, -0.1, -0.2],
        gap: vec![0.0, 0.2, 0.4],
    };
    assert!((synthetic.ratio_at(0.5) - 0.75).abs() < 1e-12);
    assert!((synthetic.first_zero() - 1.5).abs() < 1e-12);
    assert!((synthetic.first_below(0.2) - 1.3).abs() < 1e-12);
    assert!(synthetic.min_ratio() < 0.0);
    assert!(synthetic.ratio_at(3.0).is_nan());
    assert!((synthetic.gap_at(1.5) - 0.3).abs() < 1e-12);
    assert!((synthetic.drift_lower_at(0.5) + 0.05).abs() < 1e-12);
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
    let lay = gsph::scene::Damping::cin10().layout(40);
    assert_eq!(lay.c * lay.d, 2 * lay.a * lay.b);
    assert_eq!(lay.len(), 2520);
}

/// The asserted 1:10 rows of `--check fig2-contrast` for first-order I02 GSPH at the default
/// resolution (N = 8800, about a minute in release): the perturbation kept at 2.7 and 4 t_sc
/// with the thresholds of 1:2, never inverted.
#[test]
fn fig2_contrast_1to10_gsph1_keeps_the_interface() {
    let c = contrast::run(10, NX_DEFAULT, &["gsph1/exact/linear"]).expect("fig2 1:10 runs");
    let rows = contrast::rows(&[c]);
    eprintln!("{}", table(&rows));
    assert!(rows.iter().any(|r| r.asserted()));
    assert_all(&rows);
}

/// Every run of `--check fig2-contrast --full` (1:2, 1:10, 1:100; about half an hour in
/// release).
#[test]
#[ignore = "large: cargo test --release -p paper-checks --test fig2 -- --ignored contrast_all"]
fn fig2_contrast_all() {
    let runs = contrast::run_all(true).expect("fig2 contrast runs");
    if let Some(dir) = std::env::var_os("PAPER_CHECKS_OUT") {
        contrast::write_outputs(&runs, std::path::Path::new(&dir)).unwrap();
    }
    let rows = contrast::rows(&runs);
    eprintln!("{}", table(&rows));
    assert_all(&rows);
}
