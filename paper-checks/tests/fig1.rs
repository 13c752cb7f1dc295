//! Fig. 1 of CIN10: the force across a density step in pressure equilibrium. The same rows
//! (metrics and thresholds) as `cargo run --release -p paper-checks -- --check fig1`, at the
//! same resolutions (a = 17, 29, 41; one force evaluation each, so this is cheap).
//! Set `PAPER_CHECKS_OUT=<dir>` to also write the CSV and PNG files.

use paper_checks::fig1::{self, Case, Config};
use paper_checks::report::{Cmp, Row, assert_all, table};
use paper_checks::variants::SPH_EQ10;

#[test]
fn fig1_claims_hold() {
    let out = std::env::var_os("PAPER_CHECKS_OUT").map(std::path::PathBuf::from);
    let rows = fig1::check(&Config::default(), out.as_deref()).expect("fig1 runs");
    eprintln!("{}", table(&rows));
    assert!(rows.iter().filter(|r| r.asserted()).count() >= 30);
    assert_all(&rows);
}

/// The metric can fail: on a uniform lattice (no step) standard SPH shows no repulsion, so the
/// repulsion row fails, and the force is zero to round-off everywhere.
#[test]
fn no_step_no_repulsion() {
    let p = fig1::profile(
        SPH_EQ10,
        Case {
            dim: 2,
            ratio: 1.0,
            a: 17,
        },
    )
    .expect("runs");
    assert!(p.peak < 1e-10, "uniform lattice peak {}", p.peak);
    let r = Row::new(
        "fig1",
        "sph",
        "repulsion",
        "first light row",
        p.first_light,
        Cmp::Above(0.0),
    );
    assert!(!r.pass || p.first_light.abs() < 1e-10);
    let r = Row::new(
        "fig1",
        "sph",
        "peak",
        "peak",
        p.peak,
        Cmp::Within(0.13, 0.26),
    );
    assert!(!r.pass);
}

/// The profile of standard SPH at 1:2 in 1-D, checked against itself at another resolution and
/// for the sign pattern of the paper's Fig. 1 (light side pushed away from the step).
#[test]
fn sph_profile_scales_as_one_over_h() {
    let a = fig1::profile(
        SPH_EQ10,
        Case {
            dim: 1,
            ratio: 2.0,
            a: 20,
        },
    )
    .unwrap();
    let b = fig1::profile(
        SPH_EQ10,
        Case {
            dim: 1,
            ratio: 2.0,
            a: 40,
        },
    )
    .unwrap();
    assert!(a.first_light > 0.0);
    assert!((a.peak_light / b.peak_light - 1.0).abs() < 1e-9);
    assert!(a.net_force < 1e-12 && b.net_force < 1e-12);
}
