//! The Sod shock tube with a chosen scheme: L1 errors, cost, and a CSV profile.
//!
//! cargo run --release --example sod -- --scheme gsph2/exact/linear \
//!     --n 900 --dim 1 --precision f64 --threads 2 --t-end 0.2 --csv sod.csv [--json]
//! cargo run --release --example sod -- --dim 3 --n 100000 --steps 3 --threads 1 [--json]
//!
//! With `--steps K` the tube is not run to `--t-end`: one untimed warm-up step, then K steps
//! timed with the wall clock and split by phase, as in the shear example (the cost of a step in
//! 1-D, 2-D or 3-D).

#[path = "common/cli.rs"]
mod cli;
#[path = "common/cost.rs"]
mod cost;

use std::io::Write;
use std::time::Instant;

use clap::Parser;

use gsph::scene::{ShockTube, l1_errors};
use gsph::select::SchemeSpec;
use gsph::{Real, RunConfig};

/// Sod shock tube (x in [-0.5, 0.5], interface at 0, mirror walls, γ = 1.4): L1 errors, cost,
/// and a CSV profile.
#[derive(Debug, Parser)]
#[command(name = "sod")]
struct Opts {
    #[command(flatten)]
    common: cli::Common,

    /// All particles, equal masses.
    #[arg(long, value_name = "PARTICLES", default_value_t = 900)]
    n: usize,

    /// 1-D tube, 2-D strip or 3-D bar (periodic transverse axes).
    #[arg(long, value_name = "D", default_value_t = 1)]
    dim: usize,

    /// Time this many steps after a warm-up step instead of running to --t-end.
    #[arg(long, value_name = "K")]
    steps: Option<u64>,

    /// End time, in (0, 0.28] (before the waves reach the walls).
    #[arg(long, value_name = "T", default_value_t = 0.2)]
    t_end: f64,

    /// Write x, rho, u, p, m, rho_exact, u_exact, p_exact per particle.
    #[arg(long, value_name = "PATH")]
    csv: Option<String>,
}

struct Report {
    name: String,
    n: usize,
    steps: u64,
    l1: gsph::scene::L1,
    wall: f64,
    neighbours: (f64, f64),
}

/// What a run printed: its errors at `--t-end`, or the cost of `--steps` steps.
enum Outcome {
    Run(Report),
    Cost(cost::Cost),
}

/// The run of `spec` in precision `T` and `D` dimensions.
fn run<T: Real, const D: usize>(spec: &SchemeSpec, o: &Opts) -> Result<Outcome, String> {
    let sod = ShockTube::sod();
    let tube = sod
        .scene::<T, D>(o.n, spec.eta(D))
        .map_err(|e| e.to_string())?;
    let n = tube.particles.len();
    let mut sim = spec
        .simulation(tube, RunConfig::default())
        .map_err(|e| e.to_string())?;
    if let Some(steps) = o.steps {
        return cost::timed_steps(sim.as_mut(), steps).map(Outcome::Cost);
    }
    let start = Instant::now();
    let steps = sim
        .run_until(o.t_end, &mut |_| true)
        .map_err(|e| e.to_string())?;
    let wall = start.elapsed().as_secs_f64();
    let l1 = l1_errors(sod.exact(), sim.particles(), o.t_end);
    if let Some(path) = &o.csv {
        write_csv(path, sim.particles(), sod.exact(), o.t_end)
            .map_err(|e| format!("{path}: {e}"))?;
    }
    Ok(Outcome::Run(Report {
        name: sim.scheme_name(),
        n,
        steps,
        l1,
        wall,
        neighbours: sim.neighbour_counts(),
    }))
}

fn write_csv<T: Real, const D: usize>(
    path: &str,
    p: &gsph::Particles<T, D>,
    exact: &gsph::riemann::ExactSolution<f64>,
    t: f64,
) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, "x,rho,u,p,m,rho_exact,u_exact,p_exact")?;
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| {
        p.x[a][0]
            .partial_cmp(&p.x[b][0])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    for i in order {
        let x = p.x[i][0].to_f64();
        let s = exact.sample(x / t);
        writeln!(
            f,
            "{x},{},{},{},{},{},{},{}",
            p.rho[i], p.v[i][0], p.p[i], p.m[i], s.rho, s.u, s.p
        )?;
    }
    Ok(())
}

fn main() {
    if let Err(e) = real_main() {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}

fn real_main() -> Result<(), String> {
    let opts = Opts::parse();
    let spec = opts.common.scheme;
    let (dim, t_end) = (opts.dim, opts.t_end);
    let precision = opts.common.precision.as_str();
    if opts.steps == Some(0) {
        return Err("--steps 0: need at least one timed step".into());
    }
    if !(t_end > 0.0 && t_end <= 0.28) {
        return Err(format!("--t-end {t_end}: must lie in (0, 0.28]"));
    }
    let report = cli::with_threads(opts.common.threads, || match (dim, opts.common.precision) {
        (1, cli::Precision::F64) => run::<f64, 1>(&spec, &opts),
        (1, cli::Precision::F32) => run::<f32, 1>(&spec, &opts),
        (2, cli::Precision::F64) => run::<f64, 2>(&spec, &opts),
        (2, cli::Precision::F32) => run::<f32, 2>(&spec, &opts),
        (3, cli::Precision::F64) => run::<f64, 3>(&spec, &opts),
        (3, cli::Precision::F32) => run::<f32, 3>(&spec, &opts),
        (d, _) => Err(format!("--dim {d}: expected 1, 2 or 3")),
    })??;
    let report = match report {
        Outcome::Run(r) => r,
        Outcome::Cost(c) => {
            c.emit(
                opts.common.json,
                &format!(
                    "\"scene\":\"sod\",\"scheme\":\"{spec}\",\"dim\":{dim},\"precision\":\"{precision}\""
                ),
                &format!(
                    "{} (Sod, {dim}-D, {precision}, {} threads), N = {}",
                    c.name, c.threads, c.n
                ),
            );
            return Ok(());
        }
    };
    let pps = report.n as f64 * report.steps as f64 / report.wall;
    if opts.common.json {
        println!(
            "{{\"scheme\":\"{spec}\",\"name\":\"{}\",\"dim\":{dim},\"precision\":\"{precision}\",\"n\":{},\"steps\":{},\"t_end\":{t_end},\"l1_rho\":{:e},\"l1_u\":{:e},\"l1_p\":{:e},\"wall_s\":{:.6},\"particle_steps_per_s\":{:.1},\"neighbours_density\":{:.2},\"neighbours_force\":{:.2}}}",
            report.name,
            report.n,
            report.steps,
            report.l1.rho,
            report.l1.u,
            report.l1.p,
            report.wall,
            pps,
            report.neighbours.0,
            report.neighbours.1
        );
    } else {
        println!(
            "{} ({dim}-D, {precision}), N = {}, t = {t_end}",
            report.name, report.n
        );
        println!(
            "L1: rho {:.4e}  u {:.4e}  p {:.4e}",
            report.l1.rho, report.l1.u, report.l1.p
        );
        println!(
            "{} steps in {:.3} s: {:.3e} particle-steps/s; neighbours: density {:.1}, force {:.1}",
            report.steps, report.wall, pps, report.neighbours.0, report.neighbours.1
        );
    }
    Ok(())
}
