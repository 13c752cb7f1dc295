//! Figure 5: the KHI between layers of density 1 : 10 (CIN10 §4.2), I02 GSPH and standard SPH.
//!
//! The sentence checked: *"we'd like to emphasis that the KHI does happen in this high density
//! contrast case"*, with *"the vortices are not rolled but elongated in the later stage"*
//! (snapshots at 1.0 and 1.25 τ_KH). [`Khi::cin10_1to10`]: as Fig. 3 with ρ = 10 below and Mach
//! 0.2 (upper) and 0.63 (lower); τ_KH = 0.711, the compressible rate 1.018 of the
//! incompressible one. With `columns` upper-layer columns the light layer has columns/2
//! particles per wavelength and the dense one about √10 as many; N ≈ 5.5 columns².

use std::path::Path;
use std::sync::Arc;

use gsph::scene::khi::Khi;

use crate::error::Result;
use crate::khi::analysis::{frame_at, growth, rollup, scale_rows, theory_rate};
use crate::khi::{KhiRun, Request, output, run_cached};
use crate::report::{Cmp, Row};
use crate::variants::parse;

/// The schemes: the paper's first, standard SPH second.
pub const SCHEMES: [&str; 2] = ["gsph2/exact/linear/minmod", "sph"];
/// The paper's snapshot times (τ_KH).
pub const SNAPSHOTS: [f64; 2] = [1.0, 1.25];
/// Upper-layer columns of `--quick` (N = 3 168; 12 light particles per wavelength): a look at
/// the figure in a minute and a half, not a decision of its claim, which needs 64.
pub const QUICK_COLUMNS: usize = 24;

/// Runs Fig. 5 at `columns`, writes its outputs into `out` (if given), returns the rows.
pub fn check(columns: usize, out: Option<&Path>) -> Result<Vec<Row>> {
    let setup = Khi::cin10_1to10();
    let runs = SCHEMES
        .iter()
        .map(|s| {
            run_cached(&Request {
                setup,
                spec: parse(s)?,
                columns,
                t_end: 1.25,
                snaps: SNAPSHOTS.to_vec(),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    if let Some(dir) = out {
        output::write_mode(&setup, &runs, dir, "fig5")?;
        output::write_maps(
            &setup,
            &runs,
            &SNAPSHOTS,
            output::Field::Density,
            dir,
            "fig5",
        )?;
    }
    Ok(rows(&setup, &runs))
}

/// The rows of Fig. 5: the growth of the seeded mode of each scheme and the roll-up at the
/// snapshot times, against the theory.
pub fn rows(setup: &Khi, runs: &[Arc<KhiRun>]) -> Vec<Row> {
    let theory = theory_rate(setup);
    let mut out = scale_rows("fig5", setup, ", 1:10");
    for (k, r) in runs.iter().enumerate() {
        let per_lambda = r.columns as f64 * setup.lambda / setup.width;
        let tag = format!(
            "columns={}, {per_lambda:.0} light particles per wavelength, N={}",
            r.columns, r.n
        );
        let g = growth(r);
        out.push(Row::new(
            "fig5",
            r.scheme.as_str(),
            if k == 0 {
                "the KHI does happen at 1:10 (I02 GSPH grows the seeded mode)"
            } else {
                "growth of the seeded mode (reported)"
            },
            format!(
                "fitted rate / theory over t in [{:.2}, {:.2}] tau_KH ({tag})",
                g.window.0, g.window.1
            ),
            g.rate() / theory,
            if k == 0 { Cmp::Above(0.0) } else { Cmp::Info },
        ));
        for t in SNAPSHOTS {
            out.push(Row::new(
                "fig5",
                r.scheme.as_str(),
                "roll-up (reported; the paper sees elongated, not rolled, vortices)",
                format!("overturned column fraction at {t} tau_KH ({tag})"),
                frame_at(r, t).map_or(f64::NAN, |f| rollup(setup, r, f)),
                Cmp::Info,
            ));
        }
    }
    out
}
