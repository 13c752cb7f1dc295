//! The KHI ablation's width claim at its cheapest resolution: on the 1:2 scene of CIN10 §4.1 at
//! 32 upper-layer columns (N = 1 728) to 1 τ_KH, the paper's I02 GSPH with the force kernel at
//! h grows the seeded mode faster than with the kernel at √2 h. The whole matrix at 32, 48
//! and 64 columns: `cargo run --release -p paper-checks -- --check khi-ablation`.

use paper_checks::khi_ablation::{VARIANTS, measure, width_rows};
use paper_checks::report::{assert_all, table};

#[test]
fn the_force_kernel_at_h_grows_the_mode_faster() {
    let entries = measure(&VARIANTS[..2], &[32]).unwrap();
    let rows = width_rows(&entries);
    eprintln!("{}", table(&rows));
    assert_eq!(rows.len(), 1);
    assert_all(&rows);
}
