//! Fig. 7 of CIN10: the blob test (§4.4), at the smallest resolution that decides the claim
//! tested here: a glass of 128 particles per tile (N ≈ 3 300, 250 in the blob) to 8 τ_cc.
//!
//! The main job's rows at its default resolution: `cargo test --release -p paper-checks --test
//! fig7 -- --ignored` or `cargo run --release -p paper-checks -- --check fig7`.

use paper_checks::fig7::{self, SCHEMES};
use paper_checks::report::{assert_all, table};

/// I02 GSPH strips the blob: less of it is dense and cold at 8 τ_cc than with standard SPH.
#[test]
fn gsph_destroys_the_blob_faster_than_sph() {
    let runs: Vec<_> = SCHEMES.iter().map(|s| fig7::run(s, 128).unwrap()).collect();
    let end = |k: usize| *runs[k].record.metric.last().unwrap();
    let (g, s) = (end(0), end(1));
    eprintln!(
        "cloud fraction at {} tau_cc: {} {g:.3}, {} {s:.3}",
        fig7::T_END,
        runs[0].record.scheme,
        runs[1].record.scheme
    );
    assert!(
        g < s,
        "I02 GSPH cloud fraction {g} not below standard SPH's {s}"
    );
}

/// Every row of Fig. 7 at the main job's resolution.
#[test]
#[ignore = "large: cargo test --release -p paper-checks --test fig7 -- --ignored"]
fn fig7_rows_hold() {
    let rows = fig7::check(fig7::GLASS_N, None).unwrap();
    eprintln!("{}", table(&rows));
    assert_all(&rows);
}
