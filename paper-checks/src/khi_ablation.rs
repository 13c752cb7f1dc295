//! What grows the Kelvin-Helmholtz instability, and at what cost: the growth rate of the seeded
//! mode of the 1:2 scene of CIN10 §4.1 ([`Khi::cin10_1to2`]) for I02 GSPH with one ingredient
//! changed at a time (force-kernel width, density interpolant, limiter, η, Riemann solver,
//! order), standard SPH beside it, at three resolutions, with the CPU time of every run.
//!
//! Each run goes to [`FIT_END`] = 1 τ_KH, the end of the growth fit of
//! [`crate::khi::analysis::growth`]; the measured quantities are the fitted rate over the
//! compressible vortex-sheet rate ([`theory_rate`]), the amplitude M(1 τ_KH)/M(0) of the mode
//! and the cost (CPU seconds of all threads, µs per particle-step). The accuracy a user buys is
//! |1 − rate/theory| against the CPU time of the run (`ablation_khi.png`, with the Pareto front).
//!
//! Three claims are asserted:
//! - the force kernel at h (σ = 1) grows the mode faster than the paper's √2 h at equal
//!   resolution, η and interpolant, at every resolution (at 64 columns the wider kernel's support 3√2 h = 6.4 Δx
//!   exceeds the decay length 1/k = 5.1 Δx of the mode's eigenfunction);
//! - the paper's scheme converges toward the theory: its rate/theory rises from each
//!   resolution to the next (no-effect value 0);
//! - the [`gsph::riemann::Adaptive`] solver (linearised answer for weak waves) gives the
//!   exact solver's KHI: the amplitude M(1 τ_KH)/M(0) within [`SOLVER_TOL`] relative, and the
//!   fitted rate within [`SOLVER_TOL`] of the theory's rate, at every resolution.
//!
//! The main job runs [`COLUMNS`]; `--full` adds 64 columns ([`FULL_COLUMNS`]).

use std::path::Path;
use std::sync::Arc;

use gsph::scene::khi::Khi;

use crate::error::{Error, Result};
use crate::khi::analysis::{FIT_END, growth, theory_rate};
use crate::khi::{KhiRun, Request, run_cached};
use crate::plot::{Cell, Figure, Panel, Series, Style, pareto_front};
use crate::report::{Cmp, Row};
use crate::variants::parse;

/// The variants, as (scheme spec, the ingredient changed from the paper's scheme): the paper's
/// I02 GSPH first, then one change at a time, two pairs of changes, first order, standard
/// SPH and the adaptive Riemann solver.
pub const VARIANTS: [(&str, &str); 13] = [
    ("gsph2/exact/linear/minmod", "the paper's scheme"),
    ("gsph2/exact/linear/minmod/sigma=1", "force kernel at h"),
    ("gsph2/exact/cubic/minmod", "cubic V2"),
    ("gsph2/exact/point/minmod", "point V2"),
    ("gsph2/exact/linear/vanleer", "van Leer limiter"),
    ("gsph2/exact/linear/mc", "MC limiter"),
    ("gsph2/exact/linear/minmod/eta=1.2", "eta = 1.2"),
    ("gsph2/hllc/linear/minmod", "HLLC solver"),
    ("gsph2/exact/cubic/minmod/sigma=1", "cubic V2, kernel at h"),
    (
        "gsph2/exact/linear/vanleer/sigma=1",
        "van Leer, kernel at h",
    ),
    ("gsph1/exact/linear", "first order"),
    ("sph", "standard SPH (M4, grad-h)"),
    (ADAPTIVE, "adaptive solver"),
];

/// The spec of the adaptive-solver variant in [`VARIANTS`], compared with the paper's scheme.
pub const ADAPTIVE: &str = "gsph2/adaptive/linear/minmod";

/// Largest relative difference of the adaptive solver's KHI from the exact solver's: 1 %, the
/// tolerance within which a faster solver must reproduce the exact paths' results.
pub const SOLVER_TOL: f64 = 0.01;

/// Upper-layer columns of the main job's two resolutions (16 and 24 particles per wavelength
/// in the light layer): the cheapest pair that decides the asserted claims (the width and
/// solver rows hold at 32 columns, the convergence row needs two resolutions).
pub const COLUMNS: [usize; 2] = [32, 48];

/// The three resolutions of `--full` (16, 24 and 32 particles per wavelength).
pub const FULL_COLUMNS: [usize; 3] = [32, 48, 64];

/// One run of the matrix.
#[derive(Clone, Debug)]
pub struct Entry {
    /// The spec as written in [`VARIANTS`] and what it changes.
    pub spec: &'static str,
    pub change: &'static str,
    pub run: Arc<KhiRun>,
    /// Fitted growth rate over the theory's.
    pub rate_ratio: f64,
    /// M(1 τ_KH) / M(0).
    pub amp_gain: f64,
}

impl Entry {
    /// CPU seconds of the run (wall seconds where the platform reports no CPU time).
    pub fn cpu_s(&self) -> f64 {
        self.run.cpu_s.unwrap_or(self.run.wall_s)
    }

    /// CPU time per particle-step in µs.
    pub fn us_per_particle_step(&self) -> f64 {
        crate::record::us_per_particle_step(self.cpu_s(), self.run.n, self.run.steps)
    }

    /// The accuracy measure: |1 − rate/theory|.
    pub fn error(&self) -> f64 {
        (1.0 - self.rate_ratio).abs()
    }
}

/// Runs every variant of `variants` at every resolution of `columns` to 1 τ_KH.
pub fn measure(variants: &[(&'static str, &'static str)], columns: &[usize]) -> Result<Vec<Entry>> {
    let setup = Khi::cin10_1to2();
    let theory = theory_rate(&setup);
    let mut out = Vec::new();
    for &(spec, change) in variants {
        for &c in columns {
            let run = run_cached(&Request {
                setup,
                spec: parse(spec)?,
                columns: c,
                t_end: FIT_END,
                snaps: Vec::new(),
            })?;
            let (a0, a1) = (run.amp[0], *run.amp.last().unwrap_or(&f64::NAN));
            out.push(Entry {
                spec,
                change,
                rate_ratio: growth(&run).rate() / theory,
                amp_gain: a1 / a0,
                run,
            });
        }
    }
    Ok(out)
}

fn find<'a>(entries: &'a [Entry], spec: &str, columns: usize) -> Option<&'a Entry> {
    entries
        .iter()
        .find(|e| e.spec == spec && e.run.columns == columns)
}

/// The rows: every run (reported), and the two asserted claims of the module doc.
pub fn rows(entries: &[Entry]) -> Vec<Row> {
    let mut out = Vec::new();
    for e in entries {
        let tag = format!(
            "{} columns, N={}, {} steps, {:.1} CPU s, {:.2} us per particle-step",
            e.run.columns,
            e.run.n,
            e.run.steps,
            e.cpu_s(),
            e.us_per_particle_step()
        );
        out.push(Row::new(
            "khi-ablation",
            e.run.scheme.as_str(),
            format!("growth of the seeded mode, 1:2 ({}; reported)", e.change),
            format!("fitted rate / theory over 0.1-1 tau_KH ({tag})"),
            e.rate_ratio,
            Cmp::Info,
        ));
        out.push(Row::new(
            "khi-ablation",
            e.run.scheme.as_str(),
            format!("amplitude gain, 1:2 ({}; reported)", e.change),
            format!("M(1 tau_KH) / M(0) ({} columns)", e.run.columns),
            e.amp_gain,
            Cmp::Info,
        ));
    }
    out.extend(width_rows(entries));
    out.extend(solver_rows(entries));
    let paper = VARIANTS[0].0;
    let mut columns: Vec<usize> = entries.iter().map(|e| e.run.columns).collect();
    columns.sort_unstable();
    columns.dedup();
    for w in columns.windows(2) {
        if let (Some(lo), Some(hi)) = (find(entries, paper, w[0]), find(entries, paper, w[1])) {
            out.push(Row::new(
                "khi-ablation",
                hi.run.scheme.as_str(),
                "the paper's scheme converges toward the theory's rate",
                format!("rate/theory at {} minus at {} columns", w[1], w[0]),
                hi.rate_ratio - lo.rate_ratio,
                Cmp::Above(0.0),
            ));
        }
    }
    out
}

/// The asserted width rows: at every resolution measured, the paper's scheme with the force
/// kernel at h (σ = 1) against the same scheme at √2 h.
pub fn width_rows(entries: &[Entry]) -> Vec<Row> {
    let (paper, narrow) = (VARIANTS[0].0, VARIANTS[1].0);
    entries
        .iter()
        .filter(|a| a.spec == paper)
        .filter_map(|a| {
            let b = find(entries, narrow, a.run.columns)?;
            Some(Row::new(
                "khi-ablation",
                format!("{}/{}", b.run.scheme, a.run.scheme),
                "the force kernel at h grows the KHI faster than at sqrt2 h (equal \
                 resolution, eta, V2)",
                format!(
                    "rate/theory at sigma = 1 minus at sigma = sqrt2 ({} columns)",
                    a.run.columns
                ),
                b.rate_ratio - a.rate_ratio,
                Cmp::Above(0.0),
            ))
        })
        .collect()
}

/// The asserted solver rows: at every resolution measured, the adaptive solver's amplitude
/// gain and fitted rate against the exact solver's (the paper's scheme otherwise).
pub fn solver_rows(entries: &[Entry]) -> Vec<Row> {
    let paper = VARIANTS[0].0;
    let mut out = Vec::new();
    for e in entries.iter().filter(|e| e.spec == paper) {
        let Some(a) = find(entries, ADAPTIVE, e.run.columns) else {
            continue;
        };
        let scheme = format!("{}/{}", a.run.scheme, e.run.scheme);
        let claim = "the adaptive Riemann solver gives the exact solver's KHI (within 1 %)";
        out.push(Row::new(
            "khi-ablation",
            scheme.clone(),
            claim,
            format!(
                "|gain(adaptive) / gain(exact) - 1|, M(1 tau_KH)/M(0) {:.5} against {:.5} ({} columns)",
                a.amp_gain, e.amp_gain, e.run.columns
            ),
            (a.amp_gain / e.amp_gain - 1.0).abs(),
            Cmp::Below(SOLVER_TOL),
        ));
        out.push(Row::new(
            "khi-ablation",
            scheme,
            claim,
            format!(
                "|rate(adaptive) - rate(exact)| / theory, {:.5} against {:.5} ({} columns)",
                a.rate_ratio, e.rate_ratio, e.run.columns
            ),
            (a.rate_ratio - e.rate_ratio).abs(),
            Cmp::Below(SOLVER_TOL),
        ));
    }
    out
}

/// `ablation_khi.csv`: one line per run.
fn write_csv(entries: &[Entry], dir: &Path) -> Result<()> {
    let mut csv = String::from(
        "spec,change,scheme,columns,n,steps,wall_s,cpu_s,us_per_particle_step,rate_over_theory,\
         amp_gain\n",
    );
    for e in entries {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{:.3},{:.3},{:.4},{:.6e},{:.6e}\n",
            e.spec,
            e.change.replace(',', ";"),
            e.run.scheme,
            e.run.columns,
            e.run.n,
            e.run.steps,
            e.run.wall_s,
            e.cpu_s(),
            e.us_per_particle_step(),
            e.rate_ratio,
            e.amp_gain
        ));
    }
    let path = dir.join("ablation_khi.csv");
    std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))
}

/// The chart: rate/theory against resolution, the error against CPU time with the Pareto front
/// of all runs, and M(t)/M(0) of every variant at the largest resolution with the theory's
/// exponential.
fn figure(entries: &[Entry]) -> Figure {
    let per_variant = |x: &dyn Fn(&Entry) -> f64, y: &dyn Fn(&Entry) -> f64| -> Vec<Series> {
        VARIANTS
            .iter()
            .enumerate()
            .filter_map(|(k, &(spec, change))| {
                let mut pts: Vec<(f64, f64)> = entries
                    .iter()
                    .filter(|e| e.spec == spec)
                    .map(|e| (x(e), y(e)))
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                (!pts.is_empty()).then(|| Series {
                    label: change.to_string(),
                    points: pts,
                    style: Style::LineMarkers,
                    colour: k,
                })
            })
            .collect()
    };
    let by_columns = per_variant(&|e| e.run.columns as f64, &|e| e.rate_ratio);
    let mut by_cost = per_variant(&Entry::cpu_s, &Entry::error);
    let all: Vec<(f64, f64)> = entries.iter().map(|e| (e.cpu_s(), e.error())).collect();
    by_cost.push(Series {
        label: "Pareto front (all runs)".into(),
        points: pareto_front(&all),
        style: Style::Dashed,
        colour: crate::plot::GREY,
    });
    let top = entries.iter().map(|e| e.run.columns).max().unwrap_or(0);
    let setup = Khi::cin10_1to2();
    let sigma = theory_rate(&setup);
    let mut curves: Vec<Series> = VARIANTS
        .iter()
        .enumerate()
        .filter_map(|(k, &(spec, change))| {
            let e = find(entries, spec, top)?;
            let a0 = e.run.amp[0];
            Some(Series {
                label: change.to_string(),
                points: e
                    .run
                    .t
                    .iter()
                    .zip(&e.run.amp)
                    .map(|(&t, &a)| (t, a / a0))
                    .collect(),
                style: Style::Line,
                colour: k,
            })
        })
        .collect();
    // A vortex sheet seeded with v_y and no displacement: v_y ∝ cosh σt.
    curves.push(Series {
        label: format!("linear theory cosh(sigma t), sigma tau_KH = {sigma:.2}"),
        points: (0..=20)
            .map(|i| {
                let t = FIT_END * i as f64 / 20.0;
                (t, (sigma * t).cosh())
            })
            .collect(),
        style: Style::Dashed,
        colour: crate::plot::GREY,
    });
    // Head room above the data for the legend: a factor `room` of the span (linear axes) or
    // of the decades (log axes).
    let panel = |title: String, x: &str, y: &str, log: (bool, bool), series: Vec<Series>| {
        let (mut y0, mut y1) = (f64::MAX, f64::MIN);
        for &(_, y) in series.iter().flat_map(|s| &s.points) {
            if y.is_finite() && (!log.1 || y > 0.0) {
                (y0, y1) = (y0.min(y), y1.max(y));
            }
        }
        let legend = !log.0;
        let y_range = (y0 <= y1).then(|| match (log.1, legend) {
            (true, true) => (y0 / 1.5, y1 * (y1 / y0).max(2.0).powf(1.2)),
            (true, false) => (y0 / 1.5, y1 * 1.5),
            (false, _) => {
                let span = (y1 - y0).max(0.1);
                (y0 - 0.05 * span, y1 + 2.6 * span)
            }
        });
        Cell::Chart(Panel {
            title,
            x_label: x.into(),
            y_label: y.into(),
            log_x: log.0,
            log_y: log.1,
            x_range: None,
            y_range,
            series,
            legend,
        })
    };
    Figure {
        title: "KHI 1:2 (CIN10 4.1): growth of the seeded mode by variant, and its cost".into(),
        rows: 1,
        cols: 3,
        cell_px: (900, 900),
        cells: vec![
            panel(
                "fitted rate / theory against resolution".into(),
                "upper-layer columns (2 per light particle per wavelength)",
                "rate / theory",
                (false, false),
                by_columns,
            ),
            panel(
                "|1 - rate/theory| against CPU time per run (colours as left)".into(),
                "CPU time per run [s] (all threads)",
                "|1 - rate / theory|",
                (true, true),
                by_cost,
            ),
            panel(
                format!("M(t)/M(0) at {top} columns"),
                "t / tau_KH",
                "M / M(0)",
                (false, true),
                curves,
            ),
        ],
    }
}

/// Runs the matrix at `columns`, writes `ablation_khi.csv` and `ablation_khi.png` into `out`
/// (if given) and returns the rows.
pub fn check(columns: &[usize], out: Option<&Path>) -> Result<Vec<Row>> {
    let entries = measure(&VARIANTS, columns)?;
    if let Some(dir) = out {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        write_csv(&entries, dir)?;
        crate::plot::render(&figure(&entries), &dir.join("ablation_khi.png"))?;
    }
    Ok(rows(&entries))
}
