//! The run: set up (or resume) a simulation, step it to the end time, and write its output.
//!
//! Output folder: `params.toml` (the resolved parameters), `snap_NNNNN.vtu` and `.csv`
//! snapshots at t = 0, Δ, 2Δ, … and at the end time (Δ = `snapshot_every`; the step before a
//! snapshot time is shortened to reach it), `series.pvd` (the time series), `diagnostics.csv`
//! and `checkpoint.bin` (every `checkpoint_every_steps` steps, every `checkpoint_every_seconds`
//! of wall clock, at the end and on interruption). After a failed step the last good state (the
//! particles before that step, restored by the driver) is written as `failure.vtu`,
//! `failure.csv` and the checkpoint `failure.bin`, leaving `checkpoint.bin` as it was; its
//! derivatives are those of the failed evaluation, so a restart from it steps like the failed
//! step again unless parameters change.

use std::any::Any;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use gsph::scene::blob::Blob;
use gsph::scene::glass::{Glass, GlassConfig};
use gsph::scene::{Damping, DensityStep, shear_layer};
use gsph::{Domain, DynSimulation, IdealGas, Real, Scene};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::Error;
use crate::checkpoint::{self, Checkpoint, RunRecord, write_atomic};
use crate::diagnostics::{self, Diagnostics, Metric};
use crate::error::io;
use crate::params::{ParamError, Params, Precision, Resolution, Resolved, SceneName};
use crate::snapshot;

/// The checkpoint file of an output folder.
pub const CHECKPOINT: &str = "checkpoint.bin";
/// The checkpoint of the last good state after a failed step.
pub const FAILURE: &str = "failure.bin";
/// The parameter file written into an output folder.
pub const PARAMS: &str = "params.toml";
/// The diagnostics file of an output folder.
pub const DIAGNOSTICS: &str = "diagnostics.csv";
/// The time-series collection of an output folder.
pub const SERIES: &str = "series.pvd";

/// How a run ended without error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// The end time was reached.
    Finished,
    /// The step count reached `max_steps`.
    StepLimit,
    /// The stop flag was raised (Ctrl-C); a checkpoint was written.
    Interrupted,
}

/// The end of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub status: Status,
    /// Steps taken since t = 0.
    pub step: u64,
    pub time: f64,
    pub particles: usize,
    pub out: PathBuf,
    /// Steps taken by this invocation and its wall-clock seconds.
    pub steps_run: u64,
    pub seconds: f64,
}

/// Runs `cli` over the parameter file `config` (if any), or resumes the checkpoint `restart`
/// (a checkpoint file, or a folder: its `checkpoint.bin`), until the end time, `max_steps`, or
/// `stop` is raised.
///
/// A restart takes the checkpoint's parameters; only [`crate::params::RESTART_KEYS`] may be
/// given different values (the others must be left out or equal the checkpoint's, else
/// [`Error::RestartMismatch`]), and the output goes to the checkpoint's folder.
pub fn run(
    cli: Params,
    config: Option<&Path>,
    restart: Option<&Path>,
    stop: &AtomicBool,
) -> Result<Outcome, Error> {
    let file = match config {
        Some(path) => Params::read(path)?,
        None => Params::default(),
    };
    let given = cli.over(file);
    let (resolved, bytes) = match restart {
        None => (given.resolve()?, None),
        Some(from) => {
            let (dir, path) = if from.is_dir() {
                (from, from.join(CHECKPOINT))
            } else {
                let parent = from.parent().filter(|p| !p.as_os_str().is_empty());
                (parent.unwrap_or(Path::new(".")), from.to_path_buf())
            };
            let bytes = std::fs::read(&path).map_err(io(&path))?;
            let header = checkpoint::peek(&bytes).map_err(|source| Error::Checkpoint {
                path: path.clone(),
                source,
            })?;
            let saved = Params::from_toml(&header.params).map_err(|message| Error::Config {
                path: path.clone(),
                message,
            })?;
            if let Some(out) = &given.out
                && out != dir
            {
                return Err(Error::RestartMismatch {
                    key: "out",
                    checkpoint: dir.display().to_string(),
                    given: out.display().to_string(),
                });
            }
            let before = saved.resolve()?;
            let mut merged = given.over(saved);
            merged.out = Some(dir.to_path_buf());
            let resolved = merged.resolve()?;
            if let Some((key, checkpoint, given)) = resolved.differs_from(&before) {
                return Err(Error::RestartMismatch {
                    key,
                    checkpoint,
                    given,
                });
            }
            (resolved, Some((path, bytes)))
        }
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(resolved.threads)
        .build()
        .map_err(|e| Error::Threads(e.to_string()))?;
    let restart = bytes.as_ref().map(|(p, b)| (p.as_path(), b.as_slice()));
    pool.install(|| dispatch(&resolved, restart, stop))
}

/// Picks the types of the run, precision and dimension; the scheme is chosen at run time
/// behind [`DynSimulation`] ([`gsph::select::SchemeSpec::simulation`]).
fn dispatch(
    r: &Resolved,
    restart: Option<(&Path, &[u8])>,
    stop: &AtomicBool,
) -> Result<Outcome, Error> {
    match (r.precision, r.dim) {
        (Precision::F64, 1) => drive::<f64, 1>(r, restart, stop),
        (Precision::F64, 2) => drive::<f64, 2>(r, restart, stop),
        (Precision::F64, 3) => drive::<f64, 3>(r, restart, stop),
        (Precision::F32, 1) => drive::<f32, 1>(r, restart, stop),
        (Precision::F32, 2) => drive::<f32, 2>(r, restart, stop),
        (Precision::F32, 3) => drive::<f32, 3>(r, restart, stop),
        (_, d) => Err(ParamError {
            key: "dim",
            message: format!("{d}: 1, 2 or 3"),
        }
        .into()),
    }
}

/// A 2-D scene (or its domain) as the `D`-dimensional one of the dispatch (`D` = 2 by the
/// parameter checks).
fn planar<A: Any, B: Any>(planar: A) -> Result<B, Error> {
    let planar: Box<dyn Any> = Box::new(planar);
    planar.downcast::<B>().map(|s| *s).map_err(|_| {
        ParamError {
            key: "dim",
            message: "the scene is 2-D".into(),
        }
        .into()
    })
}

/// The scene of `r` for a scheme of η `eta`, and its metric.
pub fn build_scene<T: Real, const D: usize>(
    r: &Resolved,
    eta: f64,
) -> Result<(Scene<T, D>, Metric), Error> {
    let cols = |res: Resolution| match res {
        Resolution::Columns(nx) => nx,
        Resolution::Particles(n) => n,
    };
    let n = cols(r.resolution);
    if r.scene.is_tube() {
        let tube = r.tube.ok_or(ParamError {
            key: "scene",
            message: "a shock-tube scene without its tube".into(),
        })?;
        let scene = tube.scene::<T, D>(n, eta).map_err(Error::Setup)?;
        return Ok((scene, Metric::L1Rho(tube)));
    }
    if r.scene == SceneName::Shear {
        let scene = shear_layer::<T>(n, eta).map_err(Error::Setup)?;
        let metric = Metric::ModeAmplitude {
            k: 4.0 * std::f64::consts::PI,
            interfaces: vec![0.25, 0.75],
        };
        return Ok((planar(scene)?, metric));
    }
    if let Some(ratio) = r.scene.step_ratio() {
        let scene = DensityStep::cin10(ratio, n)
            .scene::<T, D>(eta)
            .map_err(Error::Setup)?;
        return Ok((scene, Metric::MaxSpeed));
    }
    if r.scene == SceneName::Damping {
        let damping = Damping::cin10().with_chi(r.chi.unwrap_or(Damping::cin10().chi));
        let scene = damping.scene::<T>(n, eta).map_err(Error::Setup)?;
        let metric = Metric::ModeAmplitude {
            k: damping.kappa,
            interfaces: vec![0.0],
        };
        return Ok((planar(scene)?, metric));
    }
    if r.scene == SceneName::Blob {
        let blob = Blob::cin10();
        let glass = Glass::<2>::generate(&GlassConfig::new(n)).map_err(Error::Setup)?;
        let scene = blob.build::<T>(&glass, eta).map_err(Error::Setup)?;
        return Ok((planar(scene)?, Metric::CloudFraction(blob)));
    }
    let khi = r.scene.khi().ok_or(ParamError {
        key: "scene",
        message: format!("unknown scene {}", r.scene),
    })?;
    let scene = khi.build::<T>(n, eta).map_err(Error::Setup)?;
    let metric = Metric::ModeAmplitude {
        k: 2.0 * std::f64::consts::PI / khi.lambda,
        interfaces: vec![0.0],
    };
    Ok((planar(scene)?, metric))
}

/// The box, gas and metric of the scene of `r`: all that a resume takes from the scene (the
/// checkpoint holds the particles). The blob's come without relaxing its glass.
fn frame<T: Real, const D: usize>(
    r: &Resolved,
    eta: f64,
) -> Result<(Domain<T, D>, IdealGas<T>, Metric), Error> {
    if r.scene == SceneName::Blob {
        let blob = Blob::cin10();
        let (domain, eos) = blob.frame::<T>().map_err(Error::Setup)?;
        return Ok((planar(domain)?, eos, Metric::CloudFraction(blob)));
    }
    let (scene, metric) = build_scene::<T, D>(r, eta)?;
    Ok((scene.domain, scene.eos, metric))
}

/// The time of the next snapshot after those at `written`, or `None` when the one at the end
/// time has been written: the next multiple of `every` after the last, clipped to `t_end`.
pub fn next_snapshot(written: &[f64], every: f64, t_end: f64) -> Option<f64> {
    let Some(&last) = written.last() else {
        return Some(0.0);
    };
    if last >= t_end * (1.0 - 1e-12) {
        return None;
    }
    let k = (last / every + 1e-9).floor() + 1.0;
    Some((k * every).min(t_end))
}

struct Output<'a> {
    dir: &'a Path,
    record: RunRecord,
    pvd: Vec<(f64, String)>,
}

impl Output<'_> {
    fn snapshot<T: Real, const D: usize>(
        &mut self,
        sim: &dyn DynSimulation<T, D>,
    ) -> Result<(), Error> {
        let k = self.record.snapshots.len();
        let stem = snapshot::stem(k);
        let title = format!(
            "{} t = {} step {}",
            sim.scheme_name(),
            sim.time(),
            sim.step()
        );
        let vtu = format!("{stem}.vtu");
        snapshot::write_vtu(&self.dir.join(&vtu), sim.particles(), &title)?;
        snapshot::write_csv(&self.dir.join(format!("{stem}.csv")), sim.particles())?;
        self.record.snapshots.push(sim.time());
        self.pvd.push((sim.time(), vtu));
        snapshot::write_pvd(&self.dir.join(SERIES), &self.pvd)
    }

    fn checkpoint<T: Real, const D: usize>(
        &self,
        sim: &dyn DynSimulation<T, D>,
        file: &str,
    ) -> Result<PathBuf, Error> {
        let path = self.dir.join(file);
        let bytes = checkpoint::encode(&Checkpoint {
            record: self.record.clone(),
            state: sim.state(),
        });
        write_atomic(&path, &bytes).map_err(io(&path))?;
        Ok(path)
    }
}

/// Progress on a terminal: simulated time against the end time, steps/s, particle-steps/s and
/// the time left. Hidden with `quiet` or when standard error is not a terminal.
struct Progress {
    bar: ProgressBar,
    t_end: f64,
    n: usize,
    start: Instant,
    step0: u64,
}

impl Progress {
    const TICKS: u64 = 10_000;

    fn new(quiet: bool, t_end: f64, n: usize, time: f64, step: u64) -> Self {
        use std::io::IsTerminal;
        let target = if quiet || !std::io::stderr().is_terminal() {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let bar = ProgressBar::with_draw_target(Some(Self::TICKS), target);
        if let Ok(style) = ProgressStyle::with_template("{bar:30} {msg}  ETA {eta}") {
            bar.set_style(style);
        }
        let p = Self {
            bar,
            t_end,
            n,
            start: Instant::now(),
            step0: step,
        };
        p.update(time, step);
        p.bar.reset_eta();
        p
    }

    fn update(&self, time: f64, step: u64) {
        let frac = (time / self.t_end).clamp(0.0, 1.0);
        self.bar.set_position((frac * Self::TICKS as f64) as u64);
        let secs = self.start.elapsed().as_secs_f64().max(1e-9);
        let rate = (step - self.step0) as f64 / secs;
        self.bar.set_message(format!(
            "t = {time:.4e} / {:.4e}  step {step}  {rate:.1} steps/s  {:.3e} particle-steps/s",
            self.t_end,
            rate * self.n as f64
        ));
    }
}

/// Steps a simulation of the scheme of `r` through the run `r` (resuming the checkpoint
/// `restart`).
fn drive<T: Real, const D: usize>(
    r: &Resolved,
    restart: Option<(&Path, &[u8])>,
    stop: &AtomicBool,
) -> Result<Outcome, Error> {
    let started = Instant::now();
    let dir = r.out.as_path();
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let params = r.to_toml()?;
    let params_path = dir.join(PARAMS);
    write_atomic(&params_path, params.as_bytes()).map_err(io(&params_path))?;
    let diag_path = dir.join(DIAGNOSTICS);
    let (mut sim, mut out, mut diag) = match restart {
        None => {
            let (scene, metric) = build_scene::<T, D>(r, r.scheme.eta(D))?;
            let mut sim = r.scheme.simulation(scene, r.config).map_err(Error::Setup)?;
            // ρ, P, h of the initial snapshot.
            sim.refresh().map_err(Error::Setup)?;
            let reference = diagnostics::reference(sim.particles());
            let mut diag = Diagnostics::create(&diag_path, D, reference.clone(), metric)?;
            diag.row(sim.particles(), 0, 0.0, 0.0)?;
            let record = RunRecord {
                scheme: sim.scheme_name(),
                params,
                snapshots: Vec::new(),
                reference,
            };
            let mut out = Output {
                dir,
                record,
                pvd: Vec::new(),
            };
            out.snapshot(sim.as_ref())?;
            (sim, out, diag)
        }
        Some((path, bytes)) => {
            let (domain, eos, metric) = frame::<T, D>(r, r.scheme.eta(D))?;
            // The scheme's `ForceScheme::name`, which the checkpoint records.
            let name = r.scheme.in_dim(D).to_string();
            let ck =
                checkpoint::decode::<T, D>(bytes, &name).map_err(|source| Error::Checkpoint {
                    path: path.to_path_buf(),
                    source,
                })?;
            let sim = r
                .scheme
                .resume(domain, eos, ck.state, r.config)
                .map_err(Error::Setup)?;
            let record = RunRecord {
                params,
                ..ck.record
            };
            let diag =
                Diagnostics::resume(&diag_path, D, sim.step(), record.reference.clone(), metric)?;
            let pvd = (0..record.snapshots.len())
                .map(|k| (record.snapshots[k], format!("{}.vtu", snapshot::stem(k))))
                .collect();
            let out = Output { dir, record, pvd };
            snapshot::write_pvd(&dir.join(SERIES), &out.pvd)?;
            (sim, out, diag)
        }
    };
    let n = sim.particles().len();
    let step0 = sim.step();
    let progress = Progress::new(r.quiet, r.t_end, n, sim.time(), step0);
    let mut last_checkpoint = Instant::now();
    let status = loop {
        if stop.load(Ordering::Relaxed) {
            break Status::Interrupted;
        }
        if sim.time() >= r.t_end * (1.0 - 1e-12) {
            break Status::Finished;
        }
        if r.max_steps.is_some_and(|m| sim.step() >= m) {
            break Status::StepLimit;
        }
        let target = next_snapshot(&out.record.snapshots, r.snapshot_every, r.t_end);
        match sim.advance(target.unwrap_or(r.t_end)) {
            Ok(info) => {
                if info.step % r.diagnostics_every == 0 {
                    diag.row(sim.particles(), info.step, info.time, info.dt)?;
                }
                if target.is_some_and(|t| info.time >= t * (1.0 - 1e-12)) {
                    out.snapshot(sim.as_ref())?;
                }
                let by_steps =
                    r.checkpoint_every_steps > 0 && info.step % r.checkpoint_every_steps == 0;
                let by_clock = r.checkpoint_every_seconds > 0.0
                    && last_checkpoint.elapsed().as_secs_f64() >= r.checkpoint_every_seconds;
                if by_steps || by_clock {
                    diag.flush()?;
                    out.checkpoint(sim.as_ref(), CHECKPOINT)?;
                    last_checkpoint = Instant::now();
                }
                progress.update(info.time, info.step);
            }
            Err(error) => {
                progress.bar.abandon();
                diag.flush()?;
                // The driver has restored the state before the failed step.
                let snap = dir.join("failure.vtu");
                let title = format!("last good state, step {}", sim.step());
                snapshot::write_vtu(&snap, sim.particles(), &title)?;
                snapshot::write_csv(&dir.join("failure.csv"), sim.particles())?;
                let checkpoint = out.checkpoint(sim.as_ref(), FAILURE)?;
                return Err(Error::Step {
                    error,
                    step: sim.step(),
                    time: sim.time(),
                    snapshot: snap,
                    checkpoint,
                });
            }
        }
    };
    diag.flush()?;
    out.checkpoint(sim.as_ref(), CHECKPOINT)?;
    progress.bar.finish_and_clear();
    Ok(Outcome {
        status,
        step: sim.step(),
        time: sim.time(),
        particles: n,
        out: dir.to_path_buf(),
        steps_run: sim.step() - step0,
        seconds: started.elapsed().as_secs_f64(),
    })
}
