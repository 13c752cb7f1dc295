//! Figure 6: the KHI of Fig. 3 on a particle lattice rotated by 45° (CIN10 §4.3), I02 GSPH.
//!
//! The sentence checked: *"GSPH can describe a multi-dimensional problem with a
//! one-dimensional riemann problem solver"*: the instability does not depend on the lattice's
//! direction. [`Khi::cin10_diagonal`]: the 1 : 2 set-up with every other row shifted by half a
//! column at Δx/Δy = 2, a square lattice at 45° of spacing Δx/√2 whose rows tile the periodic
//! length without a seam ([`gsph::scene::two_layer::Rows::Staggered`]). It runs at
//! columns/√2 upper columns, so that its spacing equals that of the aligned Fig. 3 run it is
//! compared with.
//!
//! The comparison is reported, not asserted: a tolerance needs the run-to-run variation of the
//! metrics (a second seed or a shifted lattice), which is not measured yet.

use std::path::Path;

use gsph::scene::khi::Khi;

use crate::error::Result;
use crate::fig3;
use crate::khi::analysis::{frame_at, growth, rollup, theory_rate};
use crate::khi::{Request, output, run_cached};
use crate::report::{Cmp, Row};
use crate::variants::parse;

/// Upper columns of the diagonal run compared with an aligned run at `columns`: the same
/// particle spacing.
pub fn diagonal_columns(columns: usize) -> usize {
    (columns as f64 / std::f64::consts::SQRT_2).round() as usize
}

/// Runs Fig. 6 at `columns` (of the aligned run), writes its outputs into `out` (if given),
/// returns the rows.
pub fn check(columns: usize, out: Option<&Path>) -> Result<Vec<Row>> {
    let setup = Khi::cin10_diagonal();
    let spec = fig3::SCHEMES[0];
    let diag = run_cached(&Request {
        setup,
        spec: parse(spec)?,
        columns: diagonal_columns(columns),
        t_end: 2.0,
        snaps: fig3::SNAPSHOTS.to_vec(),
    })?;
    let aligned = fig3::run_scheme(spec, columns)?;
    if let Some(dir) = out {
        let runs = [diag.clone(), aligned.clone()];
        output::write_mode(&setup, &runs, dir, "fig6")?;
        output::write_maps(
            &setup,
            &runs[..1],
            &fig3::SNAPSHOTS,
            output::Field::Density,
            dir,
            "fig6",
        )?;
    }
    let theory = theory_rate(&setup);
    let mut rows = Vec::new();
    for (what, r) in [("diagonal", &diag), ("aligned", &aligned)] {
        let tag = format!("{what} lattice, columns={}, N={}", r.columns, r.n);
        rows.push(Row::new(
            "fig6",
            r.scheme.as_str(),
            "growth on the rotated lattice against the aligned one (reported)",
            format!("fitted rate / theory ({tag})"),
            growth(r).rate() / theory,
            Cmp::Info,
        ));
        rows.push(Row::new(
            "fig6",
            r.scheme.as_str(),
            "roll-up on the rotated lattice against the aligned one (reported)",
            format!("overturned column fraction at 2 tau_KH ({tag})"),
            frame_at(r, 2.0).map_or(f64::NAN, |f| rollup(&setup, r, f)),
            Cmp::Info,
        ));
    }
    Ok(rows)
}
