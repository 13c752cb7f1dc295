//! The smooth shear layer of McNally et al. (2012), the reference scene for performance: cost
//! per particle-step of a chosen scheme, precision and thread count.
//!
//! cargo run --release --example shear -- --scheme gsph2/exact/linear \
//!     --nx 316 --steps 20 --precision f64 --threads 1 [--json]
//!
//! Periodic unit box, density 1 | 2 | 1 (dense band 0.25 < y < 0.75) joined by McNally's
//! exponential ramps of scale L = 0.025, v_x = +0.5 | −0.5 | +0.5 with the same ramps,
//! v_y = 0.01 sin 4πx, P = 2.5, γ = 5/3. Particles on an nx × nx square lattice with masses set
//! by the local density (m_i = ρ(y_i) Δx²) and h = η Δx (η of the scheme family: 1.5 for the
//! Gaussian GSPH family, 1.2 for standard SPH with M4).
//!
//! Timing: one warm-up step (h iteration from the lattice guess, buffer allocation) is run and
//! excluded; then `--steps` steps are timed with the wall clock (setup excluded). Particle
//! reordering by cell every 50 steps (the driver default) is part of the timed steps.

#[path = "common/cli.rs"]
mod cli;

use std::time::Instant;

use clap::Parser;

use gsph::select::SchemeSpec;
use gsph::timing::task_times;
use gsph::{Real, RunConfig};

/// Smooth shear layer of McNally et al. (2012) in a periodic unit box: cost per particle-step.
#[derive(Debug, Parser)]
#[command(name = "shear")]
struct Opts {
    #[command(flatten)]
    common: cli::Common,

    /// Lattice side, N = nx² particles (at least 16).
    #[arg(long, value_name = "SIDE", default_value_t = 100)]
    nx: usize,

    /// Timed steps after one untimed warm-up step.
    #[arg(long, value_name = "K", default_value_t = 20)]
    steps: u64,
}

struct Report {
    name: String,
    n: usize,
    steps: u64,
    wall: f64,
    warmup: f64,
    t_end: f64,
    neighbours: (f64, f64),
    threads: usize,
    /// Wall-clock seconds per phase of the timed steps.
    timings: gsph::Timings,
    /// CPU time and run-queue wait of the timed steps (all threads), if known.
    cpu: Option<(f64, f64)>,
}

/// The timed run of `spec` in precision `T`.
fn run<T: Real>(spec: &SchemeSpec, o: &Opts) -> Result<Report, String> {
    let scene = gsph::scene::shear_layer::<T>(o.nx, spec.eta(2)).map_err(|e| e.to_string())?;
    let n = scene.particles.len();
    let mut sim = spec
        .simulation(scene, RunConfig::default())
        .map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    sim.advance(f64::INFINITY).map_err(|e| e.to_string())?;
    let warmup = t0.elapsed().as_secs_f64();
    sim.reset_timings();
    let before = task_times();
    let start = Instant::now();
    for _ in 0..o.steps {
        sim.advance(f64::INFINITY).map_err(|e| e.to_string())?;
    }
    let wall = start.elapsed().as_secs_f64();
    let cpu = match (before, task_times()) {
        (Some(a), Some(b)) => Some((b.0 - a.0, b.1 - a.1)),
        _ => None,
    };
    Ok(Report {
        name: sim.scheme_name(),
        n,
        steps: o.steps,
        wall,
        warmup,
        t_end: sim.time(),
        neighbours: sim.neighbour_counts(),
        threads: rayon::current_num_threads(),
        timings: sim.timings(),
        cpu,
    })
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
    let nx = opts.nx;
    // The force loop of I02 GSPH reaches 3√2 η Δx ≈ 6.4 Δx; a periodic axis must be longer
    // than twice that.
    if nx < 16 {
        return Err(format!(
            "--nx {nx}: need at least 16 (the periodic box must exceed twice the force reach)"
        ));
    }
    if nx > 11_585 {
        return Err(format!(
            "--nx {nx}: at most 11585 (N = nx^2 must stay below 2^27 particles)"
        ));
    }
    if opts.steps == 0 {
        return Err("--steps 0: need at least one timed step".into());
    }
    let precision = opts.common.precision.as_str();
    let report = cli::with_threads(opts.common.threads, || match opts.common.precision {
        cli::Precision::F64 => run::<f64>(&spec, &opts),
        cli::Precision::F32 => run::<f32>(&spec, &opts),
    })??;
    let pps = report.n as f64 * report.steps as f64 / report.wall;
    let us = 1e6 / pps;
    // CPU µs per particle-step: robust against other load on a shared machine.
    let cpu_json = match report.cpu {
        Some((cpu, wait)) => format!(
            ",\"cpu_s\":{cpu:.6},\"runqueue_wait_s\":{wait:.6},\"cpu_us_per_particle_step\":{:.4}",
            1e6 * cpu / (report.n as f64 * report.steps as f64)
        ),
        None => String::new(),
    };
    let t = &report.timings;
    let per_ps = 1e6 / (report.n as f64 * report.steps as f64);
    let phases = [
        ("density", t.density),
        ("gradients", t.gradients),
        ("force_build", t.force_build),
        ("time_step", t.time_step),
        ("forces", t.forces),
        ("update", t.update),
    ];
    let phase_json = phases
        .iter()
        .map(|(k, v)| format!("\"{k}\":{:.4}", v * per_ps))
        .collect::<Vec<_>>()
        .join(",");
    let cpu_json = format!("{cpu_json},\"us_per_particle_step_by_phase\":{{{phase_json}}}");
    if opts.common.json {
        println!(
            "{{\"scene\":\"shear\",\"scheme\":\"{spec}\",\"name\":\"{}\",\"precision\":\"{precision}\",\"threads\":{},\"nx\":{nx},\"n\":{},\"steps\":{},\"t_end\":{:e},\"warmup_s\":{:.6},\"wall_s\":{:.6},\"particle_steps_per_s\":{:.1},\"us_per_particle_step\":{:.4},\"neighbours_density\":{:.2},\"neighbours_force\":{:.2}{cpu_json}}}",
            report.name,
            report.threads,
            report.n,
            report.steps,
            report.t_end,
            report.warmup,
            report.wall,
            pps,
            us,
            report.neighbours.0,
            report.neighbours.1
        );
    } else {
        println!(
            "{} (2-D shear, {precision}, {} threads), N = {} ({nx}^2)",
            report.name, report.threads, report.n
        );
        println!(
            "{} steps (after 1 warm-up step of {:.3} s) in {:.3} s to t = {:.4e}: {:.3e} particle-steps/s, {:.3} µs per particle-step",
            report.steps, report.warmup, report.wall, report.t_end, pps, us
        );
        if let Some((cpu, wait)) = report.cpu {
            println!(
                "CPU time {cpu:.3} s ({:.3} µs per particle-step), run-queue wait {wait:.3} s",
                1e6 * cpu / (report.n as f64 * report.steps as f64)
            );
        }
        let text: Vec<String> = phases
            .iter()
            .map(|(k, v)| format!("{k} {:.3}", v * per_ps))
            .collect();
        println!(
            "µs per particle-step by phase (wall clock): {}",
            text.join(", ")
        );
        println!(
            "mean neighbours: density (gather list, with the {} search margin) {:.1}, force {:.1}",
            gsph::density::MARGIN,
            report.neighbours.0,
            report.neighbours.1
        );
    }
    Ok(())
}
