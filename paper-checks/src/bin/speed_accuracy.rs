//! The speed–accuracy chart: error against wall time for a matrix of scheme × Riemann solver ×
//! interpolant × order × precision × resolution on the 1-D Sod tube (L1 error of the density at
//! t = 0.2 against the exact solution), with the Pareto front of all runs.
//!
//! cargo run --release -p paper-checks --bin speed-accuracy [-- --out <dir> --quick]
//!
//! Writes `<dir>/speed_accuracy.png` and `<dir>/speed_accuracy.csv` (one row per run, failed
//! runs included with their error message) and prints a summary. Every run is timed with the
//! wall clock around `Simulation::run_until` only (setup and error evaluation excluded), on a
//! rayon pool of `--threads` threads (default 1, so that runs are comparable on a shared
//! machine); the CSV also holds the CPU time and the run-queue wait of the run (Linux), which
//! tell whether a run was slowed by other load.
//!
//! Matrices: `--quick` runs 10 variants (the four families with the exact solver and linear
//! interpolant in f64, the other three solvers and the cubic interpolant for second-order GSPH,
//! the cubic interpolant for first order, and second order in f32) at N ≈ 100, 200, 400, 800:
//! about a minute on one free core. The full matrix runs all 21 scheme variants in f32 and
//! f64 at N ≈ 100 … 1600 (`--max-n` raises the top resolution; each doubling of N costs 4×):
//! about 25 minutes on one free core.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use gsph::scene::{ShockTube, l1_errors};
use gsph::select::{Family, InterpKind, SchemeSpec, SchemeVisitor, SolverKind};
use gsph::{ForceScheme, Real, RunConfig, Simulation};
use paper_checks::plot::{Cell, Figure, Panel, Series, Style, pareto_front, render};

const HELP: &str = "\
speed-accuracy: L1(rho) of the Sod tube at t = 0.2 against wall time, for scheme x solver x
interpolant x order x precision x resolution, with the Pareto front

Options:
  --out <dir>      output directory (default out/speed-accuracy)
  --quick          10 variants at N = 100..800 (about a minute); default: the full matrix
  --max-n <n>      largest N of the resolution ladder 100, 200, 400, ... (default 800 with
                   --quick, 1600 otherwise)
  --threads <k>    rayon threads per run (default 1)
  --help           this text";

const T_END: f64 = 0.2;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Precision {
    F32,
    F64,
}

impl Precision {
    fn as_str(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Variant {
    spec: SchemeSpec,
    precision: Precision,
}

impl Variant {
    fn label(&self) -> String {
        format!("{} {}", self.spec.label(), self.precision.as_str())
    }
    fn order(&self) -> &'static str {
        match self.spec.family {
            Family::Gsph2 => "2",
            Family::Sph => "-",
            _ => "1",
        }
    }
}

fn spec(family: Family, solver: SolverKind, interp: InterpKind) -> SchemeSpec {
    SchemeSpec {
        family,
        solver,
        interp,
    }
}

fn v(family: Family, solver: SolverKind, interp: InterpKind, precision: Precision) -> Variant {
    Variant {
        spec: spec(family, solver, interp),
        precision,
    }
}

const SOLVERS: [SolverKind; 4] = [
    SolverKind::Exact,
    SolverKind::VanLeer,
    SolverKind::Hllc,
    SolverKind::Acoustic,
];

fn variants(quick: bool) -> Vec<Variant> {
    use Family::*;
    use InterpKind::*;
    use Precision::*;
    use SolverKind::*;
    if quick {
        return vec![
            v(Sph, Exact, Linear, F64),
            v(Cw03, Exact, Linear, F64),
            v(Gsph1, Exact, Linear, F64),
            v(Gsph2, Exact, Linear, F64),
            v(Gsph2, VanLeer, Linear, F64),
            v(Gsph2, Hllc, Linear, F64),
            v(Gsph2, Acoustic, Linear, F64),
            v(Gsph2, Exact, Cubic, F64),
            v(Gsph1, Exact, Cubic, F64),
            v(Gsph2, Exact, Linear, F32),
        ];
    }
    let mut out = Vec::new();
    for precision in [F64, F32] {
        out.push(v(Sph, Exact, Linear, precision));
        for s in SOLVERS {
            out.push(v(Cw03, s, Linear, precision));
        }
        for family in [Gsph1, Gsph2] {
            for interp in [Linear, Cubic] {
                for s in SOLVERS {
                    out.push(v(family, s, interp, precision));
                }
            }
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// One run

/// (CPU time, run-queue wait) of this process's threads in seconds (Linux schedstat).
fn task_times() -> Option<(f64, f64)> {
    let mut cpu = 0u64;
    let mut wait = 0u64;
    for entry in std::fs::read_dir("/proc/self/task").ok()? {
        let path = entry.ok()?.path().join("schedstat");
        let text = std::fs::read_to_string(path).ok()?;
        let mut f = text.split_whitespace();
        cpu += f.next()?.parse::<u64>().ok()?;
        wait += f.next()?.parse::<u64>().ok()?;
    }
    Some((cpu as f64 * 1e-9, wait as f64 * 1e-9))
}

#[derive(Clone, Debug)]
struct Outcome {
    n: usize,
    steps: u64,
    wall: f64,
    cpu: Option<(f64, f64)>,
    l1: [f64; 3],
    neighbours: (f64, f64),
}

struct Sod {
    n: usize,
}

impl<T: Real> SchemeVisitor<T, 1> for Sod {
    type Output = Result<Outcome, String>;
    fn visit<S: ForceScheme<T, 1>>(self, scheme: S, eta: f64) -> Self::Output {
        let tube = ShockTube::<T, 1>::sod(self.n, eta).map_err(|e| e.to_string())?;
        let n = tube.particles.len();
        let mut sim = Simulation::new(
            scheme,
            tube.domain,
            tube.eos,
            tube.particles,
            RunConfig::default(),
        )
        .map_err(|e| e.to_string())?;
        let before = task_times();
        let start = Instant::now();
        let steps = sim
            .run_until(T_END, |_| true)
            .map_err(|e| e.to_string())?;
        let wall = start.elapsed().as_secs_f64();
        let cpu = match (before, task_times()) {
            (Some(a), Some(b)) => Some((b.0 - a.0, b.1 - a.1)),
            _ => None,
        };
        let l1 = l1_errors(&tube.exact, &sim.particles, T_END);
        Ok(Outcome {
            n,
            steps,
            wall,
            cpu,
            l1: [l1.rho, l1.u, l1.p],
            neighbours: sim.neighbour_counts(),
        })
    }
}

fn run_sod(variant: &Variant, n: usize, pool: &rayon::ThreadPool) -> Result<Outcome, String> {
    let spec = variant.spec;
    let precision = variant.precision;
    // A panic inside the library must not end a long matrix: it becomes a failed run.
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        pool.install(|| match precision {
            Precision::F64 => spec.visit::<f64, 1, _>(Sod { n }),
            Precision::F32 => spec.visit::<f32, 1, _>(Sod { n }),
        })
    }));
    match r {
        Ok(r) => r,
        Err(e) => Err(format!(
            "panic: {}",
            e.downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default()
        )),
    }
}

struct Row {
    variant: Variant,
    n_requested: usize,
    result: Result<Outcome, String>,
    pareto: bool,
}

impl Row {
    fn point(&self) -> Option<(f64, f64)> {
        let o = self.result.as_ref().ok()?;
        let err = o.l1[0];
        (err.is_finite() && err > 0.0 && o.wall > 0.0).then_some((o.wall, err))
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
         runqueue_wait_s,particle_steps_per_s,us_per_particle_step,l1_rho,l1_u,l1_p,\
         neighbours_density,neighbours_force,pareto,failure\n",
    );
    for r in rows {
        let sp = r.variant.spec;
        let _ = write!(
            s,
            "sod,{},{},{},{},{},{},{},",
            csv_escape(&r.variant.label()),
            sp.family.as_str(),
            if sp.family == Family::Sph {
                "-"
            } else {
                sp.solver.as_str()
            },
            if matches!(sp.family, Family::Gsph1 | Family::Gsph2) {
                sp.interp.as_str()
            } else {
                "-"
            },
            r.variant.order(),
            r.variant.precision.as_str(),
            r.n_requested
        );
        match &r.result {
            Ok(o) => {
                let ps = o.n as f64 * o.steps as f64;
                let (cpu, wait) = match o.cpu {
                    Some((c, w)) => (format!("{c:.6}"), format!("{w:.6}")),
                    None => (String::new(), String::new()),
                };
                let _ = writeln!(
                    s,
                    "{},{},{:.6},{cpu},{wait},{:.1},{:.4},{:e},{:e},{:e},{:.2},{:.2},{},",
                    o.n,
                    o.steps,
                    o.wall,
                    ps / o.wall,
                    1e6 * o.wall / ps,
                    o.l1[0],
                    o.l1[1],
                    o.l1[2],
                    o.neighbours.0,
                    o.neighbours.1,
                    u8::from(r.pareto)
                );
            }
            Err(e) => {
                let _ = writeln!(s, ",,,,,,,,,,,,0,{}", csv_escape(e));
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
fn variant_series(rows: &[Row], chosen: &[Variant], by_n: bool) -> Vec<Series> {
    chosen
        .iter()
        .enumerate()
        .filter_map(|(k, var)| {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.variant == *var)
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

fn chart(title: &str, by_n: bool, mut series: Vec<Series>, front: Option<&[(f64, f64)]>) -> Cell {
    if let Some(f) = front {
        series.push(front_series(f));
    }
    // Log ranges with head room above the data, so that the legend (placed in the emptiest
    // corner) sits above the points rather than on them.
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, 0.0f64, f64::MAX, 0.0f64);
    for &(x, y) in series.iter().flat_map(|s| s.points.iter()) {
        if x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite() {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
    }
    let (x_range, y_range) = if x1 > 0.0 {
        (
            Some((x0 / 1.4, x1 * 1.4)),
            Some((y0 / 1.4, y1 * (y1 / y0).max(1.5).powf(0.9))),
        )
    } else {
        (None, None)
    };
    Cell::Chart(Panel {
        title: title.into(),
        x_label: if by_n {
            "N (particles)".into()
        } else {
            "wall time per run [s]".into()
        },
        y_label: "L1(ρ) at t = 0.2".into(),
        log_x: true,
        log_y: true,
        x_range,
        y_range,
        series,
        legend: true,
    })
}

fn figure(rows: &[Row], front: &[(f64, f64)], threads: usize) -> Figure {
    use Family::*;
    use InterpKind::*;
    use Precision::*;
    use SolverKind::*;
    // Panel 1: every run, coloured by family.
    let mut by_family = Vec::new();
    for f in [Sph, Cw03, Gsph1, Gsph2] {
        let pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.variant.spec.family == f)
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
        v(Sph, Exact, Linear, F64),
        v(Cw03, Exact, Linear, F64),
        v(Gsph1, Exact, Linear, F64),
        v(Gsph2, Exact, Linear, F64),
    ];
    let solvers: Vec<Variant> = SOLVERS
        .iter()
        .map(|&s| v(Gsph2, s, Linear, F64))
        .collect();
    let interp = [
        v(Gsph2, Exact, Linear, F64),
        v(Gsph2, Exact, Cubic, F64),
        v(Gsph1, Exact, Cubic, F64),
        v(Gsph2, Exact, Linear, F32),
        v(Gsph2, Exact, Cubic, F32),
        v(Gsph1, Exact, Linear, F32),
    ];
    Figure {
        title: format!(
            "Speed vs accuracy: 1-D Sod tube, L1(ρ) at t = 0.2 ({threads} thread{})",
            if threads == 1 { "" } else { "s" }
        ),
        rows: 2,
        cols: 3,
        cell_px: (760, 600),
        cells: vec![
            chart("all runs, by family", false, by_family, Some(front)),
            chart(
                "families (exact solver, linear, f64)",
                false,
                variant_series(rows, &families, false),
                Some(front),
            ),
            chart(
                "Riemann solvers (gsph2, linear, f64)",
                false,
                variant_series(rows, &solvers, false),
                Some(front),
            ),
            chart(
                "interpolant, order and precision",
                false,
                variant_series(rows, &interp, false),
                Some(front),
            ),
            chart(
                "error vs N: families",
                true,
                variant_series(rows, &families, true),
                None,
            ),
            chart(
                "error vs N: solvers, interpolants, precision",
                true,
                variant_series(
                    rows,
                    &[solvers.clone(), interp[1..].to_vec()].concat(),
                    true,
                ),
                None,
            ),
        ],
    }
}

// ---------------------------------------------------------------------------------------------
// Command line

struct Opts {
    out: PathBuf,
    quick: bool,
    max_n: usize,
    threads: usize,
}

fn parse() -> Result<Option<Opts>, String> {
    let mut out = PathBuf::from("out/speed-accuracy");
    let mut quick = false;
    let mut max_n = None;
    let mut threads = 1usize;
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = |name: &str| it.next().ok_or_else(|| format!("{name} needs a value"));
        match a.as_str() {
            "--help" | "-h" => return Ok(None),
            "--quick" => quick = true,
            "--out" => out = PathBuf::from(value("--out")?),
            "--max-n" => {
                let s = value("--max-n")?;
                let n: usize = s
                    .parse()
                    .map_err(|e| format!("bad value '{s}' for --max-n: {e}"))?;
                if n < 100 {
                    return Err(format!("--max-n {n}: must be at least 100"));
                }
                max_n = Some(n);
            }
            "--threads" => {
                let s = value("--threads")?;
                threads = s
                    .parse()
                    .map_err(|e| format!("bad value '{s}' for --threads: {e}"))?;
                if threads == 0 {
                    return Err("--threads 0: need at least one thread".into());
                }
            }
            other => return Err(format!("unknown argument '{other}' (see --help)")),
        }
    }
    Ok(Some(Opts {
        out,
        quick,
        max_n: max_n.unwrap_or(if quick { 800 } else { 1600 }),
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

fn real_main() -> Result<(), String> {
    let Some(opts) = parse()? else {
        println!("{HELP}");
        return Ok(());
    };
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| e.to_string())?;
    let mut ladder = vec![];
    let mut n = 100;
    while n <= opts.max_n {
        ladder.push(n);
        n *= 2;
    }
    let vars = variants(opts.quick);
    let total = vars.len() * ladder.len();
    eprintln!(
        "speed-accuracy: {} variants x {} resolutions ({:?}) = {total} Sod runs on {} thread(s)",
        vars.len(),
        ladder.len(),
        ladder,
        opts.threads
    );
    let started = Instant::now();
    let mut rows = Vec::with_capacity(total);
    // Resolution-major order: a partial run still covers every variant.
    for &n in &ladder {
        for var in &vars {
            let result = run_sod(var, n, &pool);
            match &result {
                Ok(o) => eprintln!(
                    "  [{:>3}/{total}] {:<28} N = {:>5}: L1(ρ) {:.3e}, {:>5} steps, {:.3} s",
                    rows.len() + 1,
                    var.label(),
                    o.n,
                    o.l1[0],
                    o.steps,
                    o.wall
                ),
                Err(e) => eprintln!(
                    "  [{:>3}/{total}] {:<28} N = {n:>5}: FAILED: {e}",
                    rows.len() + 1,
                    var.label()
                ),
            }
            rows.push(Row {
                variant: *var,
                n_requested: n,
                result,
                pareto: false,
            });
        }
    }
    let points: Vec<(f64, f64)> = rows.iter().filter_map(Row::point).collect();
    let front = pareto_front(&points);
    for r in &mut rows {
        if let Some(p) = r.point() {
            r.pareto = front.iter().any(|f| f.0 == p.0 && f.1 == p.1);
        }
    }
    let csv = opts.out.join("speed_accuracy.csv");
    write_csv(&csv, &rows).map_err(|e| format!("{}: {e}", csv.display()))?;
    let png = opts.out.join("speed_accuracy.png");
    render(&figure(&rows, &front, opts.threads), &png).map_err(|e| e.to_string())?;

    // Summary: the largest N of every variant, and the front.
    println!(
        "Sod tube, t = {T_END}: {} runs ({} failed) in {:.1} s on {} thread(s)",
        rows.len(),
        rows.iter().filter(|r| r.result.is_err()).count(),
        started.elapsed().as_secs_f64(),
        opts.threads
    );
    println!(
        "{:<28} {:>6} {:>11} {:>9} {:>12}  (largest N of each variant)",
        "variant", "N", "L1(rho)", "wall s", "us/part-step"
    );
    for var in &vars {
        if let Some(r) = rows
            .iter()
            .filter(|r| r.variant == *var && r.result.is_ok())
            .max_by_key(|r| r.n_requested)
        {
            let o = r.result.as_ref().unwrap();
            println!(
                "{:<28} {:>6} {:>11.4e} {:>9.3} {:>12.3}",
                var.label(),
                o.n,
                o.l1[0],
                o.wall,
                1e6 * o.wall / (o.n as f64 * o.steps as f64)
            );
        }
    }
    println!("Pareto front (wall s, L1(rho), run):");
    for r in rows.iter().filter(|r| r.pareto) {
        let (w, e) = r.point().unwrap();
        println!(
            "  {w:>9.4} {e:.4e}  {} N = {}",
            r.variant.label(),
            r.result.as_ref().unwrap().n
        );
    }
    for r in rows.iter().filter(|r| r.result.is_err()) {
        println!(
            "failed: {} N = {}: {}",
            r.variant.label(),
            r.n_requested,
            r.result.as_ref().unwrap_err()
        );
    }
    println!("wrote {} and {}", csv.display(), png.display());
    Ok(())
}
