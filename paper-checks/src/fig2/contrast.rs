//! Fig. 2 at higher contrast: the damping test of §3.2 between layers 1:10 and 1:100
//! ([`gsph::scene::Damping::with_chi`]; the same box, perturbation, pressure and metric, the
//! lower layer χ times denser on a lattice of χ times the particles, equal masses).
//!
//! The exact solution keeps the interface (ratio 1): the layers are at rest in pressure
//! equilibrium and there is no surface tension or gravity, at every χ. What each scheme does:
//!
//! - at 1:10 and the figure's default resolution ([`super::NX_DEFAULT`] light columns) the
//!   paper's claim for I02 GSPH is asserted with the thresholds of 1:2
//!   ([`super::thresholds`]): ratio above 0.8 at 2.7 t_sc and above 0.65 at 4 t_sc, never
//!   inverted. The premise of §4.2 (the KHI at 1:10) is that I02 GSPH handles that contrast.
//! - the resolution dependence at 1:10: I02 GSPH's departure |1 − ratio(4 t_sc)| falls as the
//!   light layer is resolved by more columns ([`STUDY_NX`], asserted: a consistent scheme
//!   converges to the exact ratio 1);
//! - every scheme at 1:2 and 1:10, and with `--full` at 1:100, at one resolution
//!   ([`COMMON_NX`] light columns; the 1:100 lattice then has N = 12 928 and takes more than
//!   1 000 steps), reported: where each scheme stops keeping the interface.
//!
//! Standard SPH and the simplest GSPH are reported at every contrast: the paper makes no claim
//! for them beyond 1:2.

use std::path::Path;

use super::scene::{SchemeRun, run_named_at};
use super::{DAMPING, Equilibrium, NX_DEFAULT, thresholds};
use crate::error::{Error, Result};
use crate::plot::{Cell, Figure, Panel, Series, Style};
use crate::report::{Cmp, Row};
use crate::variants::SPH_EQ10;

const CHECK: &str = "fig2-contrast";

/// The schemes: both SPH forms, the simplest GSPH and I02 GSPH of both orders.
pub const SCHEMES: [&str; 5] = [
    "sph",
    SPH_EQ10,
    "cw03/exact",
    "gsph1/exact/linear",
    "gsph2/exact/linear/minmod",
];

/// The I02 GSPH schemes of [`SCHEMES`], whose claim is asserted at 1:10.
const I02: [&str; 2] = ["gsph1/exact/linear", "gsph2/exact/linear/minmod"];

/// The density ratios of the comparison at [`COMMON_NX`]: the paper's, 1:10 and (`--full`)
/// 1:100.
pub const CHIS: [usize; 3] = [2, 10, 100];

/// The light-layer columns of the contrast comparison at 1:2, 1:10 and 1:100.
pub const COMMON_NX: usize = 16;

/// The light-layer columns of the 1:10 resolution study of I02 GSPH (with [`NX_DEFAULT`]).
pub const STUDY_NX: [usize; 3] = [COMMON_NX, 24, NX_DEFAULT];

/// The runs of one density ratio and resolution.
#[derive(Clone, Debug)]
pub struct ContrastRun {
    pub chi: usize,
    pub nx: usize,
    pub runs: Vec<SchemeRun>,
}

impl ContrastRun {
    fn get(&self, label: &str) -> Option<&SchemeRun> {
        self.runs.iter().find(|r| r.label == label)
    }
}

/// Runs `schemes` at density ratio `chi` and `nx` light columns to 4 t_sc.
pub fn run(chi: usize, nx: usize, schemes: &[&str]) -> Result<ContrastRun> {
    let scene = DAMPING.with_chi(chi);
    let runs = schemes
        .iter()
        .map(|s| run_named_at(s, &scene, nx, Equilibrium::Layer))
        .collect::<Result<Vec<_>>>()?;
    Ok(ContrastRun { chi, nx, runs })
}

/// Every run of the check, in order of density ratio and resolution: all [`SCHEMES`] at
/// [`COMMON_NX`] for the [`CHIS`] (1:100 only if `full`), all at [`NX_DEFAULT`] for 1:10, and
/// I02 GSPH at the other [`STUDY_NX`] for 1:10.
pub fn run_all(full: bool) -> Result<Vec<ContrastRun>> {
    let mut out = Vec::new();
    for chi in CHIS.into_iter().filter(|&c| full || c <= 10) {
        out.push(run(chi, COMMON_NX, &SCHEMES)?);
    }
    out.push(run(10, NX_DEFAULT, &SCHEMES)?);
    for nx in STUDY_NX {
        if nx != COMMON_NX && nx != NX_DEFAULT {
            out.push(run(10, nx, &I02)?);
        }
    }
    out.sort_by_key(|c| (c.chi, c.nx));
    Ok(out)
}

/// Runs the check ([`run_all`]), writes `fig2_contrast.csv` and `fig2_contrast.png` into
/// `out` (if given) and returns the rows.
pub fn check(full: bool, out: Option<&Path>) -> Result<Vec<Row>> {
    let runs = run_all(full)?;
    if let Some(dir) = out {
        write_outputs(&runs, dir)?;
    }
    Ok(rows(&runs))
}

fn find(runs: &[ContrastRun], chi: usize, nx: usize) -> Option<&ContrastRun> {
    runs.iter().find(|c| c.chi == chi && c.nx == nx)
}

/// The rows: every run reported, the I02 claim at 1:10 and its convergence asserted (see the
/// module documentation).
pub fn rows(runs: &[ContrastRun]) -> Vec<Row> {
    use thresholds::{GSPH_AT_2_7, GSPH_AT_4, SPH_LOW};
    let mut out = Vec::new();
    for c in runs {
        for r in &c.runs {
            let d = &r.run;
            out.push(Row::new(
                CHECK,
                r.label.as_str(),
                format!(
                    "1:{} at {} light columns (N={}; reported): ratio at 2.7 t_sc {}, first below \
                     {SPH_LOW} at {} t_sc",
                    c.chi,
                    c.nx,
                    d.n,
                    crate::report::fmt_num(d.ratio_at(2.7)),
                    crate::report::fmt_num(d.first_below(SPH_LOW))
                ),
                format!("ratio at 4 t_sc ({} steps)", d.steps),
                d.ratio_at(4.0),
                Cmp::Info,
            ));
        }
    }
    if let Some(c) = find(runs, 10, NX_DEFAULT) {
        for name in I02 {
            let Some(r) = c.get(name) else { continue };
            let (d, n) = (&r.run, r.run.n);
            for (claim, metric, value, cmp) in [
                (
                    "I02 GSPH keeps the perturbation at 1:10 (2.7 t_sc)",
                    format!("ratio at 2.7 t_sc (N={n})"),
                    d.ratio_at(2.7),
                    Cmp::Above(GSPH_AT_2_7),
                ),
                (
                    "I02 GSPH keeps the perturbation at 1:10 (4 t_sc)",
                    format!("ratio at 4.0 t_sc (N={n})"),
                    d.ratio_at(4.0),
                    Cmp::Above(GSPH_AT_4),
                ),
                (
                    "I02 GSPH's interface never inverts at 1:10",
                    "min ratio over 0-4 t_sc".to_string(),
                    d.min_ratio(),
                    Cmp::Above(0.0),
                ),
            ] {
                out.push(Row::new(CHECK, name, claim, metric, value, cmp));
            }
        }
    }
    for name in I02 {
        let departures: Vec<(usize, f64)> = STUDY_NX
            .iter()
            .filter_map(|&nx| {
                let r = find(runs, 10, nx)?.get(name)?;
                Some((nx, (1.0 - r.run.ratio_at(4.0)).abs()))
            })
            .collect();
        for w in departures.windows(2) {
            let ((n0, e0), (n1, e1)) = (w[0], w[1]);
            out.push(Row::new(
                CHECK,
                name,
                format!(
                    "1:10: the departure from the exact ratio 1 falls with resolution \
                     ({} at {n0} columns)",
                    crate::report::fmt_num(e0)
                ),
                format!("|1 - ratio(4 t_sc)| at {n1} columns over at {n0}"),
                e1 / e0,
                Cmp::Below(1.0),
            ));
        }
    }
    out
}

/// Writes the ratio curves of every run (`fig2_contrast.csv`) and one panel per density ratio
/// and resolution (`fig2_contrast.png`).
pub fn write_outputs(runs: &[ContrastRun], dir: &Path) -> Result<Vec<String>> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut csv = String::from("chi,nx,n,scheme,t_over_tsc,ratio,kinetic\n");
    for c in runs {
        for r in &c.runs {
            let d = &r.run;
            for k in 0..d.times.len() {
                csv.push_str(&format!(
                    "{},{},{},{},{:.6e},{:.9e},{:.9e}\n",
                    c.chi, c.nx, d.n, r.label, d.times[k], d.ratio[k], d.kinetic[k]
                ));
            }
        }
    }
    let csv_path = dir.join("fig2_contrast.csv");
    std::fs::write(&csv_path, csv).map_err(|e| Error::io(&csv_path, e))?;
    let cells: Vec<Cell> = runs
        .iter()
        .map(|c| {
            let mut series: Vec<Series> = c
                .runs
                .iter()
                .map(|r| Series {
                    label: r.label.clone(),
                    points: r.run.ratio_curve(),
                    style: Style::Line,
                    colour: SCHEMES.iter().position(|s| *s == r.label).unwrap_or(5),
                })
                .collect();
            series.push(Series {
                label: String::new(),
                points: vec![(0.0, 0.0), (4.0, 0.0)],
                style: Style::Dashed,
                colour: 6,
            });
            Cell::Chart(Panel {
                title: format!(
                    "1:{}, {} light columns (N = {})",
                    c.chi,
                    c.nx,
                    c.runs.first().map_or(0, |r| r.run.n)
                ),
                x_label: "t / t_sc".into(),
                y_label: "interface amplitude / initial".into(),
                log_x: false,
                log_y: false,
                x_range: Some((0.0, 4.0)),
                y_range: Some((-0.6, 1.1)),
                series,
                legend: true,
            })
        })
        .collect();
    let cols = 3;
    let fig = Figure {
        title: "Fig. 2 at higher contrast: the damping test between layers 1:chi".into(),
        rows: cells.len().div_ceil(cols),
        cols,
        cell_px: (620, 460),
        cells,
    };
    let png_path = dir.join("fig2_contrast.png");
    crate::plot::render(&fig, &png_path)?;
    Ok(vec![
        csv_path.display().to_string(),
        png_path.display().to_string(),
    ])
}
