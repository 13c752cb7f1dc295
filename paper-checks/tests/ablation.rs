//! The Fig. 1 ablation's asserted claim at the figure's finest resolution: at the paper's I02
//! configuration (Gaussian, force kernel at √2 h, η = 1.5) the linear and the cubic V² lower the
//! spurious force below the point form's, in 1-D and 2-D at 1:2 and 1:10 (12 force evaluations),
//! and keep more of the Fig. 2 interface (three damping runs).

use paper_checks::ablation::{asserted_rows, cases, measure, paper_variants};
use paper_checks::report::assert_all;

#[test]
fn convolved_v2_lowers_the_spurious_force_at_the_paper_configuration() {
    let cases = cases();
    let entries = measure(&cases, &paper_variants()).unwrap();
    let rows = asserted_rows(&entries, &cases);
    assert_eq!(rows.len(), 2 * cases.len());
    assert_all(&rows);
}

/// The Fig. 2 part's asserted claim: at the paper's I02 configuration (first order) the linear
/// and the cubic V² keep more of the interface at 4 t_sc than the point form (three runs of the
/// damping test at its default N = 2520).
#[test]
fn convolved_v2_keeps_the_fig2_interface_at_the_paper_configuration() {
    let nx = paper_checks::fig2::NX_DEFAULT;
    let entries = paper_checks::ablation::measure_damping(nx, &paper_variants()).unwrap();
    let rows = paper_checks::ablation::damping_rows(&entries, nx);
    let asserted: Vec<_> = rows.into_iter().filter(|r| r.asserted()).collect();
    assert_eq!(asserted.len(), 2);
    assert_all(&asserted);
}
