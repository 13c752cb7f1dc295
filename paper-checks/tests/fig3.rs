//! Figs. 3-4 of CIN10: the KHI between layers 1 : 2 (§4.1), at the smallest resolution that
//! decides the claims tested here: 64 upper-layer columns (N = 6 336) to 1 τ_KH.
//!
//! At 64 columns I02 GSPH grows the seeded mode (fitted rate 0.1 of linear theory; at 48
//! columns it does not grow, see the resolution study `cargo run --release -p paper-checks --
//! --study`) and standard SPH damps it. The main job's rows at 64 columns to 2 τ_KH (growth,
//! roll-up, pressure noise at 1 and 2 τ_KH): `cargo test --release -p paper-checks --test fig3
//! -- --ignored` or `cargo run --release -p paper-checks -- --check fig3`.

use gsph::scene::khi::Khi;
use paper_checks::fig3::{self, SCHEMES};
use paper_checks::khi::analysis::{frame_at, growth, pressure_noise, theory_rate};
use paper_checks::khi::{Request, run};
use paper_checks::report::{assert_all, table};

#[test]
fn gsph_grows_the_seeded_mode_and_sph_does_not() {
    let setup = Khi::cin10_1to2();
    let theory = theory_rate(&setup);
    let runs: Vec<_> = SCHEMES[..2]
        .iter()
        .map(|s| {
            run(&Request {
                setup,
                spec: s.parse().unwrap(),
                columns: 64,
                t_end: 1.0,
                snaps: vec![1.0],
            })
            .unwrap()
        })
        .collect();
    let rate = |k: usize| growth(&runs[k]).rate() / theory;
    let (g, s) = (rate(0), rate(1));
    eprintln!(
        "rate / theory: {} {g:.3}, {} {s:.3}",
        runs[0].scheme, runs[1].scheme
    );
    assert!(g > fig3::thresholds::GROWTH, "I02 GSPH rate / theory {g}");
    assert!(s < g, "standard SPH rate / theory {s} not below I02's {g}");
    let noise = |k: usize| pressure_noise(&setup, frame_at(&runs[k], 1.0).unwrap());
    let (ng, ns) = (noise(0), noise(1));
    eprintln!("pressure noise at 1 tau_KH: {ng:.4e} {ns:.4e}");
    assert!(
        ng < ns,
        "I02 GSPH pressure noise {ng} not below standard SPH's {ns}"
    );
}

/// Every row of Figs. 3 and 4 at the main job's resolution.
#[test]
#[ignore = "large: cargo test --release -p paper-checks --test fig3 -- --ignored"]
fn fig3_and_fig4_rows_hold() {
    let mut rows = fig3::check(fig3::COLUMNS, None).unwrap();
    rows.extend(fig3::check_pressure(fig3::COLUMNS, None).unwrap());
    eprintln!("{}", table(&rows));
    assert_all(&rows);
}
