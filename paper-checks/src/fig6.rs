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
//! The tolerance is the run-to-run variation of each metric, measured on a second aligned run
//! of the same physical set-up whose lower lattice is shifted by half a column
//! ([`Khi::lower_shift`]), i.e. another particle arrangement at the interface: with δ the
//! difference between the two aligned runs (about √2 times the spread σ of one run), the
//! diagonal run agrees with the aligned one when |diagonal − aligned| < [`SPREADS`] δ, i.e. within
//! about 3σ (|a − b| of two draws is √2σ).

use std::path::Path;

use gsph::scene::khi::Khi;

use crate::error::Result;
use crate::fig3;
use crate::khi::analysis::{frame_at, growth, rollup, theory_rate};
use crate::khi::{KhiRun, Request, output, run_cached};
use crate::report::{Cmp, Row};
use crate::variants::parse;

/// Multiple of the aligned runs' difference δ that the diagonal run may differ by.
pub const SPREADS: f64 = 3.0;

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
    let shifted = run_cached(&Request {
        setup: Khi {
            lower_shift: 0.5,
            ..Khi::cin10_1to2()
        },
        spec: parse(spec)?,
        columns,
        t_end: 2.0,
        snaps: fig3::SNAPSHOTS.to_vec(),
    })?;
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
        ("aligned, lower lattice shifted by half a column", &shifted),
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
        let delta = (m(&shifted) - m(&aligned)).abs();
        rows.push(Row::new(
            "fig6",
            diag.scheme.as_str(),
            "the KHI does not depend on the lattice's direction (within the run-to-run variation)",
            format!(
                "|diagonal - aligned| of the {what} (threshold {SPREADS} x the shifted-lattice difference {delta:.3})"
            ),
            (m(&diag) - m(&aligned)).abs(),
            Cmp::Below(SPREADS * delta),
        ));
    }
    Ok(rows)
}
