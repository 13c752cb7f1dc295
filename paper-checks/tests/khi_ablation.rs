//! The KHI ablation's width and solver claims at their cheapest resolution: on the 1:2 scene of
//! CIN10 §4.1 at 32 upper-layer columns (N = 1 728) to 1 τ_KH, the paper's I02 GSPH with the
//! force kernel at h grows the seeded mode faster than with the kernel at √2 h, and the
//! adaptive Riemann solver gives the exact solver's amplitude and rate within 1 %. The whole
//! matrix at 32 and 48 columns: `cargo run --release -p paper-checks -- --check khi-ablation`
//! (`--full` adds 64).

use paper_checks::khi_ablation::{ADAPTIVE, VARIANTS, measure, solver_rows, width_rows};
use paper_checks::report::{assert_all, table};

#[test]
fn the_force_kernel_at_h_grows_the_mode_faster() {
    let entries = measure(&VARIANTS[..2], &[32]).unwrap();
    let rows = width_rows(&entries);
    eprintln!("{}", table(&rows));
    assert_eq!(rows.len(), 1);
    assert_all(&rows);
}

#[test]
fn the_adaptive_solver_gives_the_exact_solvers_khi() {
    let adaptive = *VARIANTS.iter().find(|v| v.0 == ADAPTIVE).unwrap();
    let entries = measure(&[VARIANTS[0], adaptive], &[32]).unwrap();
    let rows = solver_rows(&entries);
    eprintln!("{}", table(&rows));
    assert_eq!(rows.len(), 2);
    assert_all(&rows);
}
