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
#[path = "common/cost.rs"]
mod cost;

use clap::Parser;

use gsph::select::SchemeSpec;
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

    /// Relative skin of the force lists (0: rebuilt at every step; see `RunConfig::skin`).
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    skin: f64,
}

/// The timed run of `spec` in precision `T`.
fn run<T: Real>(spec: &SchemeSpec, o: &Opts) -> Result<cost::Cost, String> {
    let scene = gsph::scene::shear_layer::<T>(o.nx, spec.eta(2)).map_err(|e| e.to_string())?;
    let mut sim = spec
        .simulation(
            scene,
            RunConfig {
                skin: o.skin,
                ..RunConfig::default()
            },
        )
        .map_err(|e| e.to_string())?;
    cost::timed_steps(sim.as_mut(), o.steps)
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
    report.emit(
        opts.common.json,
        &format!(
            "\"scene\":\"shear\",\"scheme\":\"{spec}\",\"precision\":\"{precision}\",\"nx\":{nx},\"skin\":{}",
            opts.skin
        ),
        &format!(
            "{} (2-D shear, {precision}, {} threads), N = {} ({nx}^2)",
            report.name, report.threads, report.n
        ),
    );
    Ok(())
}
