//! The speed–accuracy chart: error against wall time for a matrix of scheme × Riemann solver ×
//! interpolant × order × precision × resolution on (a) the 1-D Sod tube (L1 error of the density
//! at t = 0.2 against the exact solution) and (b) the Fig. 2 damping test of CIN10
//! ([`paper_checks::fig2::run_damping`]; error |1 − A(4 t_sc)/A(0)|, the interface amplitude
//! lost by 4 sound-crossing times) and (c) the KHI between layers 1:2 of CIN10 §4.1 (error
//! |1 − σ/σ_theory| of the seeded mode's growth rate fitted over 0.1-1 τ_KH,
//! [`paper_checks::khi::analysis::growth`]), with the Pareto front of all runs of each test.
//!
//! `cargo run --release -p paper-checks --bin speed-accuracy [-- --out DIR --quick]`
//!
//! Writes `<dir>/speed_accuracy.png` and `<dir>/speed_accuracy.csv` (one row per run, failed
//! runs included with their error message) and prints a summary. Every run is timed with the
//! wall clock around `Simulation::run_until` only (setup and error evaluation excluded), on a
//! rayon pool of `--threads` threads (default 1, so that runs are comparable on a shared
//! machine); the CSV also holds the CPU time and the run-queue wait of the run (Linux), which
//! tell whether a run was slowed by other load.
//!
//! Matrices: `--quick` runs, on the Sod tube, 11 variants (the four families with the exact
//! solver and linear interpolant in f64, the other four solvers and the cubic interpolant for
//! second-order GSPH, the cubic interpolant for first order, and second order in f32) at
//! N ≈ 100, 200, 400, 800, and the damping test for the four families at nx = 16, 24, 32:
//! about 2 minutes on one free core (with the library's costs of this writing). The full
//! matrix runs all 25 scheme variants in f32 and f64 on the Sod tube at N ≈ 100 … 1600
//! (`--max-n` raises the top resolution; each doubling of N costs 4×) and the 11 quick
//! variants on the damping test at nx = 16 … 64 (`--max-nx`, up to 128): about 45 minutes on
//! one free core. The KHI runs the four families at 32 upper-layer columns (`--quick`, about a
//! minute) or the 13 variants of the KHI ablation ([`paper_checks::khi_ablation::VARIANTS`]) at
//! 32 and 48 columns (`--max-columns` adds 64, 96, 128; about 15 minutes on one core at 48).
//! `--no-damping` skips (b), `--no-khi` skips (c).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use gsph::scene::khi::Khi;
use gsph::scene::{ShockTube, l1_errors};
use gsph::select::{Family, Precision, SchemeSpec, SolverKind};
use gsph::timing::task_times;
use gsph::{Real, RunConfig};
use paper_checks::fig2;
use paper_checks::khi::Request;
use paper_checks::khi::analysis::{FIT_END, growth, theory_rate};
use paper_checks::plot::{Cell, Figure, Panel, Series, Style, pareto_front, render};
use paper_checks::{Error, Result};

const HELP: &str = "\
speed-accuracy: error against wall time for scheme x solver x interpolant x order x
precision x resolution, with the Pareto fronts: L1(rho) of the Sod tube at t = 0.2

(a), the Fig. 2 damping test, |1 - A(4 t_sc)/A(0)| against wall time (b), and the KHI 1:2
of CIN10 4.1, |1 - rate/theory| of the seeded mode's growth rate (c)

Options:
  --out <dir>      output directory (default out/speed-accuracy)
  --quick          Sod: 11 variants at N = 100..800; damping: 4 families at nx = 16..32;
                   KHI: 4 families at 32 columns (about 3 minutes); default: the full
                   matrix (about an hour)
  --max-n <n>      largest N of the Sod ladder 100, 200, 400, ... (default 800 with --quick,
                   1600 otherwise)
  --max-nx <nx>    largest nx of the damping ladder 16, 24, 32, 48, 64, 96, 128 (default 32
                   with --quick, 64 otherwise)
  --max-columns <c> largest upper-layer columns of the KHI ladder 32, 48, 64, 96, 128
                   (default 32 with --quick: 4 families; 48 otherwise: 13 variants)
  --no-damping     skip the damping test
  --no-khi         skip the KHI
  --cpu-time       plot CPU time (Linux schedstat) instead of wall time: robust on a shared
                   machine; both are in the CSV
  --threads <k>    rayon threads per run (default 1)
  --help           this text";

const T_END: f64 = 0.2;

#[derive(Clone, Copy, Debug, PartialEq)]
struct Variant {
    spec: SchemeSpec,
    precision: Precision,
}

impl Variant {
    fn label(&self) -> String {
        format!("{} {}", self.spec, self.precision.as_str())
    }
    fn order(&self) -> &'static str {
        match self.spec.family() {
            Family::Gsph2 => "2",
            Family::Sph => "-",
            _ => "1",
        }
    }
}

/// The variant of a scheme name (a [`SchemeSpec`]) in a precision.
fn v(name: &str, precision: Precision) -> Variant {
    Variant {
        spec: name.parse().expect("the variants are valid scheme names"),
        precision,
    }
}

const SOLVERS: [SolverKind; 5] = [
    SolverKind::Exact,
    SolverKind::VanLeer,
    SolverKind::Hllc,
    SolverKind::Acoustic,
    SolverKind::Adaptive,
];

fn variants(quick: bool) -> Vec<Variant> {
    use Precision::*;
    if quick {
        return [
            "sph",
            "cw03/exact",
            "gsph1/exact/linear",
            "gsph2/exact/linear",
            "gsph2/vanleer/linear",
            "gsph2/hllc/linear",
            "gsph2/acoustic/linear",
            "gsph2/adaptive/linear",
            "gsph2/exact/cubic",
            "gsph1/exact/cubic",
        ]
        .iter()
        .map(|name| v(name, F64))
        .chain([v("gsph2/exact/linear", F32)])
        .collect();
    }
    let mut out = Vec::new();
    for precision in [F64, F32] {
        out.push(v("sph", precision));
        for s in SOLVERS {
            out.push(v(&format!("cw03/{s}"), precision));
        }
        for family in ["gsph1", "gsph2"] {
            for interp in ["linear", "cubic"] {
                for s in SOLVERS {
                    out.push(v(&format!("{family}/{s}/{interp}"), precision));
                }
            }
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// One run

/// Which test a run belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Test {
    /// 1-D Sod tube, error L1(ρ) at t = 0.2.
    Sod,
    /// Fig. 2 damping test (2-D), error |1 − A(4 t_sc)/A(0)|.
    Damping,
    /// KHI 1:2 of CIN10 §4.1 (2-D), error |1 − σ/σ_theory| of the seeded mode's growth rate.
    Khi,
}

impl Test {
    fn as_str(self) -> &'static str {
        match self {
            Test::Sod => "sod",
            Test::Damping => "damping",
            Test::Khi => "khi",
        }
    }
}

#[derive(Clone, Debug)]
struct Outcome {
    n: usize,
    steps: u64,
    wall: f64,
    cpu: Option<(f64, f64)>,
    /// The error plotted: L1(ρ) (Sod) or |1 − A(4 t_sc)/A(0)| (damping).
    error: f64,
    /// L1 of ρ, u, P (Sod).
    l1: Option<[f64; 3]>,
    /// A(4 t_sc)/A(0) and the sampled ratio over time (damping).
    ratio: Option<(f64, Vec<(f64, f64)>)>,
    neighbours: Option<(f64, f64)>,
    /// Fitted growth rate over the theory's (KHI).
    khi_rate: Option<f64>,
}

/// End of the damping test, in sound-crossing times.
const DAMPING_T_END: f64 = 4.0;

fn run_damping(variant: &Variant, nx: usize, pool: &rayon::ThreadPool) -> Result<Outcome> {
    let spec = variant.spec;
    let precision = variant.precision;
    guarded(pool, || {
        let before = task_times();
        let run = match precision {
            Precision::F64 => fig2::run_damping(&spec, nx, DAMPING_T_END),
            Precision::F32 => fig2::run_damping_f32(&spec, nx, DAMPING_T_END),
        }?;
        // CPU time of the whole call (setup included; the wall time is the run's own).
        let cpu = cpu_since(before);
        let ratio = run.ratio_at(DAMPING_T_END);
        let series = run.ratio_curve();
        Ok(Outcome {
            n: run.n,
            steps: run.steps,
            wall: run.wall_s,
            cpu,
            error: (1.0 - ratio).abs(),
            l1: None,
            ratio: Some((ratio, series)),
            neighbours: None,
            khi_rate: None,
        })
    })
}

/// The KHI 1:2 scene at `columns` upper-layer columns with `variant` (f64) to 1 τ_KH, the end
/// of the growth fit ([`paper_checks::khi::analysis::growth`]).
fn run_khi(variant: &Variant, columns: usize, pool: &rayon::ThreadPool) -> Result<Outcome> {
    if variant.precision != Precision::F64 {
        return Err(Error::Usage("the KHI runs are f64 only".into()));
    }
    let spec = variant.spec;
    guarded(pool, || {
        let setup = Khi::cin10_1to2();
        let before = task_times();
        let run = paper_checks::khi::run(&Request {
            setup,
            spec,
            columns,
            t_end: FIT_END,
            snaps: Vec::new(),
        })?;
        let cpu = cpu_since(before);
        let ratio = growth(&run).rate() / theory_rate(&setup);
        Ok(Outcome {
            n: run.n,
            steps: run.steps,
            wall: run.wall_s,
            cpu,
            error: (1.0 - ratio).abs(),
            l1: None,
            ratio: None,
            neighbours: None,
            khi_rate: Some(ratio),
        })
    })
}

/// Runs `f` on `pool`; a panic inside the library must not end a long matrix: it becomes a
/// failed run.
fn guarded(
    pool: &rayon::ThreadPool,
    f: impl FnOnce() -> Result<Outcome> + Send,
) -> Result<Outcome> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| pool.install(f)))
        .unwrap_or_else(|e| Err(panic_message(e)))
}

/// (CPU time, run-queue wait) since `before` ([`task_times`]).
fn cpu_since(before: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (before, task_times()) {
        (Some(a), Some(b)) => Some((b.0 - a.0, b.1 - a.1)),
        _ => None,
    }
}

fn panic_message(e: Box<dyn std::any::Any + Send>) -> Error {
    Error::Panic(
        e.downcast_ref::<String>()
            .cloned()
            .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default(),
    )
}

/// Sod at `n` particles with `spec` in precision `T`, to [`T_END`].
fn sod<T: Real>(spec: &SchemeSpec, n: usize) -> Result<Outcome> {
    let sod = ShockTube::sod();
    let tube = sod.scene::<T, 1>(n, spec.eta(1))?;
    let n = tube.particles.len();
    let mut sim = spec.simulation(tube, RunConfig::default())?;
    let before = task_times();
    let start = Instant::now();
    let steps = sim.run_until(T_END, &mut |_| true)?;
    let wall = start.elapsed().as_secs_f64();
    let cpu = cpu_since(before);
    let l1 = l1_errors(sod.exact(), sim.particles(), T_END);
    Ok(Outcome {
        n,
        steps,
        wall,
        cpu,
        error: l1.rho,
        l1: Some([l1.rho, l1.u, l1.p]),
        ratio: None,
        neighbours: Some(sim.neighbour_counts()),
        khi_rate: None,
    })
}

fn run_sod(variant: &Variant, n: usize, pool: &rayon::ThreadPool) -> Result<Outcome> {
    let spec = variant.spec;
    let precision = variant.precision;
    guarded(pool, || match precision {
        Precision::F64 => sod::<f64>(&spec, n),
        Precision::F32 => sod::<f32>(&spec, n),
    })
}

struct Row {
    test: Test,
    variant: Variant,
    n_requested: usize,
    result: Result<Outcome>,
    pareto: bool,
}

/// Plot (and the Pareto front) against CPU time instead of wall time (`--cpu-time`).
static USE_CPU_TIME: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

impl Row {
    /// (time, error) of a successful run: wall time, or CPU time with `--cpu-time`.
    fn point(&self) -> Option<(f64, f64)> {
        let o = self.result.as_ref().ok()?;
        let err = o.error;
        let t = if USE_CPU_TIME.load(std::sync::atomic::Ordering::Relaxed) {
            o.cpu?.0
        } else {
            o.wall
        };
        (err.is_finite() && err > 0.0 && t > 0.0).then_some((t, err))
    }
}

// ---------------------------------------------------------------------------------------------
// Output

fn csv_escape(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn write_csv(path: &Path, rows: &[Row]) -> std::io::Result<()> {
    let mut s = String::from(
        "test,variant,family,solver,interp,order,precision,n_requested,n,steps,wall_s,cpu_s,\
         runqueue_wait_s,particle_steps_per_s,us_per_particle_step,error,l1_rho,l1_u,l1_p,\
         damping_ratio_4tsc,khi_rate_over_theory,neighbours_density,neighbours_force,pareto,\
         failure\n",
    );
    for r in rows {
        let sp = r.variant.spec;
        let _ = write!(
            s,
            "{},{},{},{},{},{},{},{},",
            r.test.as_str(),
            csv_escape(&r.variant.label()),
            sp.family().as_str(),
            sp.solver().map_or("-", |s| s.as_str()),
            match sp.interp() {
                Some(i) if matches!(sp.family(), Family::Gsph1 | Family::Gsph2) => i.as_str(),
                _ => "-",
            },
            r.variant.order(),
            r.variant.precision.as_str(),
            r.n_requested
        );
        match &r.result {
            Ok(o) => {
                let ps = o.n as f64 * o.steps as f64;
                let opt = |v: Option<f64>, f: fn(f64) -> String| v.map(f).unwrap_or_default();
                let (cpu, wait) = match o.cpu {
                    Some((c, w)) => (format!("{c:.6}"), format!("{w:.6}")),
                    None => (String::new(), String::new()),
                };
                let e = |v: f64| format!("{v:e}");
                let f2 = |v: f64| format!("{v:.2}");
                let _ = writeln!(
                    s,
                    "{},{},{:.6},{cpu},{wait},{:.1},{:.4},{:e},{},{},{},{},{},{},{},{},",
                    o.n,
                    o.steps,
                    o.wall,
                    ps / o.wall,
                    1e6 * o.wall / ps,
                    o.error,
                    opt(o.l1.map(|l| l[0]), e),
                    opt(o.l1.map(|l| l[1]), e),
                    opt(o.l1.map(|l| l[2]), e),
                    opt(o.ratio.as_ref().map(|r| r.0), |v| format!("{v:.6}")),
                    opt(o.khi_rate, |v| format!("{v:.6}")),
                    opt(o.neighbours.map(|n| n.0), f2),
                    opt(o.neighbours.map(|n| n.1), f2),
                    u8::from(r.pareto)
                );
            }
            Err(e) => {
                let _ = writeln!(s, ",,,,,,,,,,,,,,,,0,{}", csv_escape(&e.to_string()));
            }
        }
    }
    std::fs::write(path, s)
}

fn family_colour(f: Family) -> usize {
    match f {
        Family::Sph => 0,
        Family::Cw03 => 1,
        Family::Gsph1 => 2,
        Family::Gsph2 => 3,
    }
}

fn front_series(front: &[(f64, f64)]) -> Series {
    Series {
        label: "Pareto front (all runs)".into(),
        points: front.to_vec(),
        style: Style::Dashed,
        colour: 6,
    }
}

/// One line+marker series per variant in `chosen` (those that ran), x = wall time or N.
fn variant_series(rows: &[Row], test: Test, chosen: &[Variant], by_n: bool) -> Vec<Series> {
    chosen
        .iter()
        .enumerate()
        .filter_map(|(k, var)| {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.test == test && r.variant == *var)
                .filter_map(|r| {
                    let (wall, err) = r.point()?;
                    let n = r.result.as_ref().ok()?.n as f64;
                    Some((if by_n { n } else { wall }, err))
                })
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            (!pts.is_empty()).then(|| Series {
                label: var.label(),
                points: pts,
                style: Style::LineMarkers,
                colour: k,
            })
        })
        .collect()
}

/// Log ranges with head room above the data, so that the legend (placed in the emptiest
/// corner) sits above the points rather than on them.
/// An axis range, if the data give one.
type Range = Option<(f64, f64)>;

fn ranges(series: &[Series], log_y: bool) -> (Range, Range) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, 0.0f64, f64::MAX, f64::MIN);
    for &(x, y) in series.iter().flat_map(|s| s.points.iter()) {
        if x > 0.0 && x.is_finite() && y.is_finite() && (!log_y || y > 0.0) {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
    }
    if x1 <= 0.0 {
        return (None, None);
    }
    let y = if log_y {
        (y0 / 1.4, y1 * (y1 / y0).max(1.5).powf(0.9))
    } else {
        let span = (y1 - y0).max(0.1);
        (y0 - 0.05 * span, y1 + 0.9 * span)
    };
    (Some((x0 / 1.4, x1 * 1.4)), Some(y))
}

fn chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    mut series: Vec<Series>,
    front: Option<&[(f64, f64)]>,
) -> Cell {
    if let Some(f) = front {
        series.push(front_series(f));
    }
    let (x_range, y_range) = ranges(&series, true);
    Cell::Chart(Panel {
        title: title.into(),
        x_label: x_label.into(),
        y_label: y_label.into(),
        log_x: true,
        log_y: true,
        x_range,
        y_range,
        series,
        legend: true,
    })
}

/// The two error charts of a test's `vars`: against time (with the Pareto front `front`) and
/// against N, titled `titles`.
fn error_charts(
    rows: &[Row],
    (test, vars): (Test, &[Variant]),
    titles: (&str, &str),
    err: &str,
    front: &[(f64, f64)],
) -> [Cell; 2] {
    [
        chart(
            titles.0,
            time_label(),
            err,
            variant_series(rows, test, vars, false),
            Some(front),
        ),
        chart(
            titles.1,
            "N (particles)",
            err,
            variant_series(rows, test, vars, true),
            None,
        ),
    ]
}

fn time_label() -> &'static str {
    if USE_CPU_TIME.load(std::sync::atomic::Ordering::Relaxed) {
        "CPU time per run [s]"
    } else {
        "wall time per run [s]"
    }
}
const SOD_ERR: &str = "Sod L1(ρ) at t = 0.2";
const DAMP_ERR: &str = "damping |1 − A(4 t_sc)/A(0)|";
const KHI_ERR: &str = "KHI 1:2 |1 − rate/theory|";

fn figure(
    rows: &[Row],
    fronts: &[(Test, Vec<(f64, f64)>)],
    damping_vars: &[Variant],
    khi_vars: &[Variant],
    threads: usize,
) -> Figure {
    use Family::*;
    use Precision::*;
    let front = |t: Test| -> &[(f64, f64)] {
        fronts
            .iter()
            .find(|f| f.0 == t)
            .map(|f| f.1.as_slice())
            .unwrap_or(&[])
    };
    // Panel 1: every Sod run, coloured by family.
    let mut by_family = Vec::new();
    for f in [Sph, Cw03, Gsph1, Gsph2] {
        let pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.test == Test::Sod && r.variant.spec.family() == f)
            .filter_map(Row::point)
            .collect();
        if !pts.is_empty() {
            by_family.push(Series {
                label: format!("{} (all variants)", f.as_str()),
                points: pts,
                style: Style::Markers,
                colour: family_colour(f),
            });
        }
    }
    let families = [
        v("sph", F64),
        v("cw03/exact", F64),
        v("gsph1/exact/linear", F64),
        v("gsph2/exact/linear", F64),
    ];
    let solvers: Vec<Variant> = SOLVERS
        .iter()
        .map(|s| v(&format!("gsph2/{s}/linear"), F64))
        .collect();
    let interp = [
        v("gsph2/exact/linear", F64),
        v("gsph2/exact/cubic", F64),
        v("gsph1/exact/cubic", F64),
        v("gsph2/exact/linear", F32),
        v("gsph2/exact/cubic", F32),
        v("gsph1/exact/linear", F32),
    ];
    let sod_front = front(Test::Sod);
    let mut cells = vec![
        chart(
            "Sod: all runs, by family",
            time_label(),
            SOD_ERR,
            by_family,
            Some(sod_front),
        ),
        chart(
            "Sod: families (exact solver, linear, f64)",
            time_label(),
            SOD_ERR,
            variant_series(rows, Test::Sod, &families, false),
            Some(sod_front),
        ),
        chart(
            "Sod: Riemann solvers (gsph2, linear, f64)",
            time_label(),
            SOD_ERR,
            variant_series(rows, Test::Sod, &solvers, false),
            Some(sod_front),
        ),
        chart(
            "Sod: interpolant, order and precision",
            time_label(),
            SOD_ERR,
            variant_series(rows, Test::Sod, &interp, false),
            Some(sod_front),
        ),
        chart(
            "Sod: error vs N, families",
            "N (particles)",
            SOD_ERR,
            variant_series(rows, Test::Sod, &families, true),
            None,
        ),
        chart(
            "Sod: error vs N, solvers, interpolants, precision",
            "N (particles)",
            SOD_ERR,
            variant_series(
                rows,
                Test::Sod,
                &[solvers.clone(), interp[1..].to_vec()].concat(),
                true,
            ),
            None,
        ),
    ];
    let mut nrows = 2;
    if rows.iter().any(|r| r.test == Test::Damping) {
        nrows = 3;
        let title = if USE_CPU_TIME.load(std::sync::atomic::Ordering::Relaxed) {
            "Fig. 2 damping: error vs CPU time"
        } else {
            "Fig. 2 damping: error vs wall time"
        };
        cells.extend(error_charts(
            rows,
            (Test::Damping, damping_vars),
            (title, "Fig. 2 damping: error vs N"),
            DAMP_ERR,
            front(Test::Damping),
        ));
        // The amplitude ratio over time at the largest resolution of every variant.
        let mut series = Vec::new();
        for (k, var) in damping_vars.iter().enumerate() {
            let best = rows
                .iter()
                .filter(|r| r.test == Test::Damping && r.variant == *var && r.result.is_ok())
                .max_by_key(|r| r.n_requested);
            if let Some(r) = best
                && let Ok(o) = &r.result
                && let Some((_, pts)) = &o.ratio
            {
                series.push(Series {
                    label: format!("{} (N = {})", var.label(), o.n),
                    points: pts.clone(),
                    style: Style::Line,
                    colour: k,
                });
            }
        }
        let (x_range, y_range) = ranges(&series, false);
        cells.push(Cell::Chart(Panel {
            title: "Fig. 2 damping: A(t)/A(0), largest N".into(),
            x_label: "t / t_sc".into(),
            y_label: "A(t)/A(0)".into(),
            log_x: false,
            log_y: false,
            x_range: x_range.map(|_| (0.0, DAMPING_T_END)),
            y_range,
            series,
            legend: true,
        }));
    }
    if rows.iter().any(|r| r.test == Test::Khi) {
        // A full grid row for the KHI: the cells of the damping row may be missing.
        while cells.len() < 3 * nrows {
            cells.push(Cell::Chart(Panel {
                title: String::new(),
                x_label: String::new(),
                y_label: String::new(),
                log_x: false,
                log_y: false,
                x_range: Some((0.0, 1.0)),
                y_range: Some((0.0, 1.0)),
                series: Vec::new(),
                legend: false,
            }));
        }
        nrows += 1;
        cells.extend(error_charts(
            rows,
            (Test::Khi, khi_vars),
            (
                "KHI 1:2 (CIN10 4.1, to 1 tau_KH): error vs time",
                "KHI 1:2: error vs N",
            ),
            KHI_ERR,
            front(Test::Khi),
        ));
    }
    Figure {
        title: format!(
            "Speed vs accuracy: 1-D Sod tube, the Fig. 2 damping test and the KHI ({threads} thread{}, {})",
            if threads == 1 { "" } else { "s" },
            if USE_CPU_TIME.load(std::sync::atomic::Ordering::Relaxed) {
                "CPU time"
            } else {
                "wall time"
            }
        ),
        rows: nrows,
        cols: 3,
        cell_px: (760, 600),
        cells,
    }
}

// ---------------------------------------------------------------------------------------------
// Command line

struct Opts {
    out: PathBuf,
    quick: bool,
    max_n: usize,
    max_nx: usize,
    damping: bool,
    max_columns: usize,
    khi: bool,
    threads: usize,
}

fn parse() -> Result<Option<Opts>> {
    let mut out = PathBuf::from("out/speed-accuracy");
    let mut quick = false;
    let mut max_n = None;
    let mut max_nx = None;
    let mut damping = true;
    let mut max_columns = None;
    let mut khi = true;
    let mut threads = 1usize;
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .ok_or_else(|| Error::Usage(format!("{name} needs a value")))
        };
        let mut number = |name: &str, min: usize| -> Result<usize> {
            let s = value(name)?;
            let n: usize = s
                .parse()
                .map_err(|e| Error::Usage(format!("bad value '{s}' for {name}: {e}")))?;
            if n < min {
                return Err(Error::Usage(format!("{name} {n}: must be at least {min}")));
            }
            Ok(n)
        };
        match a.as_str() {
            "--help" | "-h" => return Ok(None),
            "--quick" => quick = true,
            "--no-damping" => damping = false,
            "--no-khi" => khi = false,
            "--cpu-time" => USE_CPU_TIME.store(true, std::sync::atomic::Ordering::Relaxed),
            "--out" => out = PathBuf::from(value("--out")?),
            "--max-n" => max_n = Some(number("--max-n", 100)?),
            "--max-nx" => max_nx = Some(number("--max-nx", 16)?),
            "--max-columns" => max_columns = Some(number("--max-columns", 32)?),
            "--threads" => threads = number("--threads", 1)?,
            other => {
                return Err(Error::Usage(format!(
                    "unknown argument '{other}' (see --help)"
                )));
            }
        }
    }
    Ok(Some(Opts {
        out,
        quick,
        max_n: max_n.unwrap_or(if quick { 800 } else { 1600 }),
        max_nx: max_nx.unwrap_or(if quick { 32 } else { 64 }),
        damping,
        max_columns: max_columns.unwrap_or(if quick { 32 } else { 48 }),
        khi,
        threads,
    }))
}

fn main() {
    match real_main() {
        Ok(()) => {}
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    }
}

fn real_main() -> Result<()> {
    let Some(opts) = parse()? else {
        println!("{HELP}");
        return Ok(());
    };
    std::fs::create_dir_all(&opts.out).map_err(|e| Error::io(&opts.out, e))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| Error::Usage(format!("thread pool: {e}")))?;
    let mut sod_ladder = vec![];
    let mut n = 100;
    while n <= opts.max_n {
        sod_ladder.push(n);
        n *= 2;
    }
    let damping_ladder: Vec<usize> = if opts.damping {
        [16, 24, 32, 48, 64, 96, 128]
            .into_iter()
            .filter(|&nx| nx <= opts.max_nx)
            .collect()
    } else {
        vec![]
    };
    let vars = variants(opts.quick);
    // The damping test: the four families (quick), or the quick set of 11 variants (full).
    let damping_vars: Vec<Variant> = if opts.quick {
        variants(true)[..4].to_vec()
    } else {
        variants(true)
    };
    let khi_ladder: Vec<usize> = if opts.khi {
        [32, 48, 64, 96, 128]
            .into_iter()
            .filter(|&c| c <= opts.max_columns)
            .collect()
    } else {
        vec![]
    };
    // The KHI: the four families (quick), or the variants of the KHI ablation (full).
    let khi_vars: Vec<Variant> = if opts.quick {
        damping_vars[..4].to_vec()
    } else {
        paper_checks::khi_ablation::VARIANTS
            .iter()
            .map(|(spec, _)| v(spec, Precision::F64))
            .collect()
    };
    let mut plan: Vec<(Test, Variant, usize)> = Vec::new();
    // Resolution-major order: a partial run still covers every variant.
    for &n in &sod_ladder {
        plan.extend(vars.iter().map(|v| (Test::Sod, *v, n)));
    }
    for &nx in &damping_ladder {
        plan.extend(damping_vars.iter().map(|v| (Test::Damping, *v, nx)));
    }
    for &c in &khi_ladder {
        plan.extend(khi_vars.iter().map(|v| (Test::Khi, *v, c)));
    }
    let total = plan.len();
    eprintln!(
        "speed-accuracy: Sod {} variants x N {:?}, damping {} variants x nx {:?}, KHI {} variants x columns {:?}: {total} runs on {} thread(s)",
        vars.len(),
        sod_ladder,
        damping_vars.len(),
        damping_ladder,
        khi_vars.len(),
        khi_ladder,
        opts.threads
    );
    let started = Instant::now();
    let mut rows = Vec::with_capacity(total);
    for (k, (test, var, n)) in plan.into_iter().enumerate() {
        let result = match test {
            Test::Sod => run_sod(&var, n, &pool),
            Test::Damping => run_damping(&var, n, &pool),
            Test::Khi => run_khi(&var, n, &pool),
        };
        match &result {
            Ok(o) => eprintln!(
                "  [{:>3}/{total}] {:<7} {:<28} N = {:>5}: error {:.3e}, {:>5} steps, {:.3} s",
                k + 1,
                test.as_str(),
                var.label(),
                o.n,
                o.error,
                o.steps,
                o.wall
            ),
            Err(e) => eprintln!(
                "  [{:>3}/{total}] {:<7} {:<28} n = {n:>5}: FAILED: {e}",
                k + 1,
                test.as_str(),
                var.label()
            ),
        }
        rows.push(Row {
            test,
            variant: var,
            n_requested: n,
            result,
            pareto: false,
        });
    }
    let mut fronts = Vec::new();
    for test in [Test::Sod, Test::Damping, Test::Khi] {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.test == test)
            .filter_map(Row::point)
            .collect();
        let front = pareto_front(&points);
        for r in rows.iter_mut().filter(|r| r.test == test) {
            if let Some(p) = r.point() {
                r.pareto = front.iter().any(|f| f.0 == p.0 && f.1 == p.1);
            }
        }
        fronts.push((test, front));
    }
    let csv = opts.out.join("speed_accuracy.csv");
    write_csv(&csv, &rows).map_err(|e| Error::io(&csv, e))?;
    let png = opts.out.join("speed_accuracy.png");
    render(
        &figure(&rows, &fronts, &damping_vars, &khi_vars, opts.threads),
        &png,
    )?;

    // Summary: the largest resolution of every variant, and the fronts.
    println!(
        "{} runs ({} failed) in {:.1} s on {} thread(s)",
        rows.len(),
        rows.iter().filter(|r| r.result.is_err()).count(),
        started.elapsed().as_secs_f64(),
        opts.threads
    );
    for (test, list) in [
        (Test::Sod, &vars),
        (Test::Damping, &damping_vars),
        (Test::Khi, &khi_vars),
    ] {
        if !rows.iter().any(|r| r.test == test) {
            continue;
        }
        println!(
            "{:<8} {:<28} {:>6} {:>11} {:>9} {:>9} {:>12}  (largest resolution of each variant)",
            test.as_str(),
            "variant",
            "N",
            "error",
            "wall s",
            "cpu s",
            "cpu us/p-step"
        );
        for var in list.iter() {
            if let Some(r) = rows
                .iter()
                .filter(|r| r.test == test && r.variant == *var && r.result.is_ok())
                .max_by_key(|r| r.n_requested)
            {
                let o = r.result.as_ref().unwrap();
                let cpu = o.cpu.map_or(f64::NAN, |c| c.0);
                println!(
                    "{:<8} {:<28} {:>6} {:>11.4e} {:>9.3} {:>9.3} {:>12.3}",
                    "",
                    var.label(),
                    o.n,
                    o.error,
                    o.wall,
                    cpu,
                    1e6 * cpu / (o.n as f64 * o.steps as f64)
                );
            }
        }
        println!(
            "Pareto front of {} ({} s, error, run):",
            test.as_str(),
            if USE_CPU_TIME.load(std::sync::atomic::Ordering::Relaxed) {
                "CPU"
            } else {
                "wall"
            }
        );
        for r in rows.iter().filter(|r| r.test == test && r.pareto) {
            let (w, e) = r.point().unwrap();
            println!(
                "  {w:>9.4} {e:.4e}  {} N = {}",
                r.variant.label(),
                r.result.as_ref().unwrap().n
            );
        }
    }
    for r in rows.iter().filter(|r| r.result.is_err()) {
        println!(
            "failed: {} {} n = {}: {}",
            r.test.as_str(),
            r.variant.label(),
            r.n_requested,
            r.result.as_ref().unwrap_err()
        );
    }
    println!("wrote {} and {}", csv.display(), png.display());
    Ok(())
}
