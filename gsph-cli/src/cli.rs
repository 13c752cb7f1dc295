//! The command line: `gsph run <scene> [options]`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::params::{Ends, Params, Precision, SceneName};

/// gsph: smoothed particle hydrodynamics with plug-in schemes.
#[derive(Debug, Parser)]
#[command(name = "gsph", version)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scene: snapshots (VTK .vtu with a .pvd series, CSV), diagnostics.csv, checkpoints.
    ///
    /// Options override the parameter file (--config); the resolved parameters are written to
    /// OUT/params.toml, which `gsph run --config OUT/params.toml` repeats exactly.
    #[command(allow_negative_numbers = true)]
    Run(RunArgs),
}

/// The options of `gsph run`; each is also a key (with `_` for `-`) of the parameter file.
#[derive(Debug, Default, Args)]
pub struct RunArgs {
    /// The scene (may instead be given as `scene` in the parameter file).
    #[arg(value_enum)]
    pub scene: Option<SceneName>,

    /// Parameter file (TOML) with any of the keys below; the command line overrides it.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,

    /// Resume the checkpoint of a run folder (its checkpoint.bin) or a checkpoint file. Only
    /// --t-end, --max-steps, --threads, --quiet and the checkpoint intervals may differ from
    /// the checkpoint's run.
    #[arg(long, value_name = "DIR")]
    pub restart: Option<PathBuf>,

    /// Scheme spec, e.g. sph, cw03/exact, gsph1/hllc/cubic, gsph2/exact/linear/vanleer,
    /// sph/eta=1.2/gradh=off [default: gsph2/exact/linear/minmod].
    #[arg(long, value_name = "SPEC")]
    pub scheme: Option<String>,

    /// Floating-point type: f32 or f64 [default: f64].
    #[arg(long, value_name = "TYPE")]
    pub precision: Option<Precision>,

    /// Dimension: 1, 2 or 3 for shock tubes, 1 or 2 for the density steps [default: 1]; the
    /// other scenes are 2-D.
    #[arg(long, value_name = "D")]
    pub dim: Option<usize>,

    /// Shock tubes: about this many particles in all, at least 18 [default: 400]. Blob:
    /// particles of its glass tile (side 4 in the wind), at least 64 [default: 256; the paper's
    /// resolution is 3910].
    #[arg(long, value_name = "N")]
    pub n: Option<usize>,

    /// Shear layer: nx × nx lattice [default: 64]; KHI: upper-layer lattice columns
    /// [default: 64]; density steps: light-side columns per unit length, 1/Δ_l [default: 41];
    /// damping: upper-layer columns [default: 40]; at least 4.
    #[arg(long, value_name = "NX")]
    pub nx: Option<usize>,

    /// Damping: the lower layer's density over the upper's, an integer of at least 1
    /// [default: 2, the paper's Fig. 2].
    #[arg(long, value_name = "CHI")]
    pub chi: Option<usize>,

    /// Tube scene: the state for x < 0 as rho,u,P.
    #[arg(long, value_name = "RHO,U,P", value_parser = parse_state)]
    pub left: Option<[f64; 3]>,

    /// Tube scene: the state for x > 0 as rho,u,P.
    #[arg(long, value_name = "RHO,U,P", value_parser = parse_state)]
    pub right: Option<[f64; 3]>,

    /// Tube scene: ratio of specific heats, above 1 [default: 1.4].
    #[arg(long)]
    pub gamma: Option<f64>,

    /// Shock tubes: the ends at x = ±0.5 [default: open for toro2 and toro5, else mirror].
    #[arg(long, value_enum)]
    pub ends: Option<Ends>,

    /// End time [default: per scene: sod 0.2, Toro's times for toro1-5, shear 1, KHI 2 τ_KH,
    /// density steps the sound crossing time of the light slab, damping 4 t_sc = 2π,
    /// blob 8 τ_cc].
    #[arg(long, value_name = "T")]
    pub t_end: Option<f64>,

    /// Stop (with a checkpoint) when the step count reaches this.
    #[arg(long, value_name = "K")]
    pub max_steps: Option<u64>,

    /// Simulated time between snapshots [default: t_end/10].
    #[arg(long, value_name = "T")]
    pub snapshot_every: Option<f64>,

    /// A diagnostics row every this many steps [default: 1].
    #[arg(long, value_name = "K")]
    pub diagnostics_every: Option<u64>,

    /// A checkpoint every this many steps, 0 for none [default: 0].
    #[arg(long, value_name = "K")]
    pub checkpoint_every_steps: Option<u64>,

    /// A checkpoint every this many seconds of wall clock, 0 for none [default: 600].
    #[arg(long, value_name = "SECONDS")]
    pub checkpoint_every_seconds: Option<f64>,

    /// Output folder [default: runs/SCENE].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,

    /// Worker threads, 0 for one per core [default: 0]. Results do not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,

    /// No progress bar and no summary.
    #[arg(long)]
    pub quiet: bool,

    /// Force time-step criterion C_f in dt <= C_f sqrt(h/|a|) [default: 0.25].
    #[arg(long)]
    pub force_factor: Option<f64>,

    /// Largest time step [default: inf].
    #[arg(long)]
    pub dt_max: Option<f64>,

    /// A time step below this stops the run as a collapse [default: 1e-12].
    #[arg(long)]
    pub dt_min: Option<f64>,

    /// Reorder the particles by grid cell every this many steps, 0 for never [default: 50].
    #[arg(long, value_name = "K")]
    pub sort_every: Option<u64>,

    /// Relative skin of the force lists, kept across steps until a particle has moved too far;
    /// 0 rebuilds them at every step [default: 0]. Same pairs, sums in another order.
    #[arg(long, value_name = "S")]
    pub skin: Option<f64>,
}

/// `rho,u,P` as three numbers.
fn parse_state(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|e| format!("'{x}': {e}")))
        .collect::<Result<_, _>>()?;
    <[f64; 3]>::try_from(v).map_err(|v| format!("three numbers rho,u,P, got {}", v.len()))
}

impl RunArgs {
    /// The parameters given on the command line (the others unset).
    pub fn params(&self) -> Params {
        Params {
            scene: self.scene,
            scheme: self.scheme.clone(),
            precision: self.precision,
            dim: self.dim,
            n: self.n,
            nx: self.nx,
            chi: self.chi,
            left: self.left,
            right: self.right,
            gamma: self.gamma,
            ends: self.ends,
            t_end: self.t_end,
            max_steps: self.max_steps,
            snapshot_every: self.snapshot_every,
            diagnostics_every: self.diagnostics_every,
            checkpoint_every_steps: self.checkpoint_every_steps,
            checkpoint_every_seconds: self.checkpoint_every_seconds,
            out: self.out.clone(),
            threads: self.threads,
            quiet: self.quiet.then_some(true),
            force_factor: self.force_factor,
            dt_max: self.dt_max,
            dt_min: self.dt_min,
            sort_every: self.sort_every,
            skin: self.skin,
        }
    }
}
