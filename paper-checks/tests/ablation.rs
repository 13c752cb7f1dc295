//! The Fig. 1 ablation's asserted claim at the figure's finest resolution: at the paper's I02
//! configuration (Gaussian, force kernel at √2 h, η = 1.5) the linear and the cubic V² lower the
//! spurious force below the point form's, in 1-D and 2-D at 1:2 and 1:10 (12 force evaluations).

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
