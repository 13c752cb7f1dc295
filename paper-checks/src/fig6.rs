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
//! The tolerance is the discretisation error of each metric on the aligned lattice, estimated
//! by the change of the metric between the aligned run at `columns` and one at
//! [`coarse_columns`] (3/4 as many columns). With e(N) = m(N) − m(∞) ∝ N^−p, the change is
//! |m(N) − m(3N/4)| = ((4/3)^p − 1) e(N), a third of e(N) at p = 1 and below e(N) for
//! p < 2.4: the threshold is at most the error of the aligned run itself. The diagonal run
//! agrees with the aligned one when |diagonal − aligned| is below it, i.e. when the lattice's
//! direction changes the result by less than the aligned run's own resolution error.
//!
//! Two aligned runs whose lower lattices differ by a shift of half a column differ by 2.5e-5 of
//! the theory's rate at 64 columns and 1e-4 at 96 (README): a sub-lattice shift is no measure
//! of the error of the aligned lattice, so the tolerance is not taken from it.

use std::path::Path;

use gsph::scene::khi::Khi;

use crate::error::Result;
use crate::fig3;
use crate::khi::analysis::{frame_at, growth, rollup, theory_rate};
use crate::khi::{KhiRun, Request, output, run_cached};
use crate::report::{Cmp, Row};
use crate::variants::parse;

/// Upper columns of the coarser aligned run that estimates the error of the aligned run at
/// `columns`: 3/4 as many (48 for 64).
pub fn coarse_columns(columns: usize) -> usize {
    columns * 3 / 4
}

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
    let coarse = fig3::run_scheme(spec, coarse_columns(columns))?;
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
    let rate = |r: &KhiRun| growth(r).rate() / theory;
    let roll = |r: &KhiRun| frame_at(r, 2.0).map_or(f64::NAN, |f| rollup(&setup, r, f));
    let mut rows = Vec::new();
    for (what, r) in [
        ("diagonal", &diag),
        ("aligned", &aligned),
        ("aligned, coarser", &coarse),
    ] {
        let tag = format!("{what} lattice, columns={}, N={}", r.columns, r.n);
        rows.push(Row::new(
            "fig6",
            r.scheme.as_str(),
            "growth on the rotated lattice against the aligned one (reported)",
            format!("fitted rate / theory ({tag})"),
            rate(r),
            Cmp::Info,
        ));
        rows.push(Row::new(
            "fig6",
            r.scheme.as_str(),
            "roll-up on the rotated lattice against the aligned one (reported)",
            format!("overturned column fraction at 2 tau_KH ({tag})"),
            roll(r),
            Cmp::Info,
        ));
    }
    for (what, m) in [
        ("fitted rate / theory", &rate as &dyn Fn(&KhiRun) -> f64),
        ("overturned column fraction at 2 tau_KH", &roll),
    ] {
        let error = (m(&aligned) - m(&coarse)).abs();
        rows.push(Row::new(
            "fig6",
            diag.scheme.as_str(),
            "the KHI does not depend on the lattice's direction (within the aligned run's resolution error)",
            format!(
                "|diagonal - aligned| of the {what} (threshold |aligned - aligned at {} columns| = {error:.3})",
                coarse.columns
            ),
            (m(&diag) - m(&aligned)).abs(),
            Cmp::Below(error),
        ));
    }
    Ok(rows)
}
