//! Fig. 6 of CIN10: the 1 : 2 KHI of Fig. 3 on a lattice rotated by 45° (§4.3), I02 GSPH. The
//! diagonal run (45 upper columns, N = 3 240) and the aligned runs at 64 and 48 columns to
//! 2 τ_KH cost about 10 minutes of CPU time, so the test is ignored:
//! `cargo test --release -p paper-checks --test fig6 -- --ignored`.

use paper_checks::report::{assert_all, table};
use paper_checks::{fig3, fig6};

/// Every row of Fig. 6 at the main job's resolution: the diagonal run's growth rate and
/// roll-up within the aligned run's resolution error of the aligned run's.
#[test]
#[ignore = "large: cargo test --release -p paper-checks --test fig6 -- --ignored"]
fn fig6_rows_hold() {
    let rows = fig6::check(fig3::COLUMNS, None).unwrap();
    eprintln!("{}", table(&rows));
    assert_all(&rows);
}
