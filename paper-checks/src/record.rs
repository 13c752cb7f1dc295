//! One run of a 2-D scene with a scheme spec: a scalar metric of the particles recorded after
//! every step, the particles kept at snapshot times, progress shown on a terminal.

use std::io::IsTerminal;
use std::time::Instant;

use gsph::select::SchemeSpec;
use gsph::timing::process_cpu_time;
use gsph::{DynSimulation, Particles, RunConfig, Scene};

use crate::error::Result;

/// The particles at one time, in f64.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Time in the scene's unit (τ_KH, τ_cc).
    pub t: f64,
    pub pos: Vec<[f64; 2]>,
    pub vy: Vec<f64>,
    pub rho: Vec<f64>,
    pub p: Vec<f64>,
    pub h: Vec<f64>,
    pub m: Vec<f64>,
    pub tag: Vec<u32>,
}

impl Frame {
    fn of(p: &Particles<f64, 2>, t: f64) -> Frame {
        Frame {
            t,
            pos: p.x.iter().map(|x| [x[0], x[1]]).collect(),
            vy: p.v.iter().map(|v| v[1]).collect(),
            rho: p.rho.clone(),
            p: p.p.clone(),
            h: p.h.clone(),
            m: p.m.clone(),
            tag: p.tag.clone(),
        }
    }

    /// Particle volumes m/ρ.
    pub fn volumes(&self) -> Vec<f64> {
        self.m.iter().zip(&self.rho).map(|(m, r)| m / r).collect()
    }
}

/// What a run recorded.
#[derive(Clone, Debug)]
pub struct Record {
    /// Canonical spec of the scheme.
    pub scheme: String,
    /// Particles in all.
    pub n: usize,
    pub steps: u64,
    pub wall_s: f64,
    /// CPU time of the run, all threads together ([`gsph::timing::process_cpu_time`]; `None`
    /// where the platform does not report it).
    pub cpu_s: Option<f64>,
    /// Times (in the unit) and metric values, one sample per step from t = 0.
    pub t: Vec<f64>,
    pub metric: Vec<f64>,
    /// The particles at the requested snapshot times.
    pub frames: Vec<Frame>,
}

/// CPU µs per particle-step of a run of `n` particles and `steps` steps that took `cpu_s`.
pub fn us_per_particle_step(cpu_s: f64, n: usize, steps: u64) -> f64 {
    1e6 * cpu_s / (n as f64 * steps.max(1) as f64)
}

/// The time unit of a run and its name in progress lines (e.g. τ_KH, `"tau_KH"`).
#[derive(Clone, Copy, Debug)]
pub struct Unit {
    pub value: f64,
    pub name: &'static str,
}

/// The ends of the segments of a run to `t_end` that stops at each time of `snaps` inside
/// (0, t_end), in order, `t_end` last.
pub fn stops(snaps: &[f64], t_end: f64) -> Vec<f64> {
    let mut out: Vec<f64> = snaps
        .iter()
        .copied()
        .filter(|&t| t > 0.0 && t < t_end)
        .collect();
    out.push(t_end);
    out
}

/// Runs `scene` with `spec` to `t_end` (in `unit`), recording `metric` of the particles after
/// every step (and at t = 0, after the first density evaluation) and a [`Frame`] at each time
/// of `snaps` (0 included if listed). `label` names the run in the progress line, shown on a
/// terminal (stderr) only.
pub fn record(
    scene: Scene<f64, 2>,
    spec: &SchemeSpec,
    unit: Unit,
    t_end: f64,
    snaps: &[f64],
    label: &str,
    metric: &dyn Fn(&Particles<f64, 2>) -> f64,
) -> Result<Record> {
    let n = scene.particles.len();
    let mut sim = spec.simulation(scene, RunConfig::default())?;
    sim.refresh()?;
    let mut out = Record {
        scheme: sim.scheme_name(),
        n,
        steps: 0,
        wall_s: 0.0,
        cpu_s: None,
        t: vec![0.0],
        metric: vec![metric(sim.particles())],
        frames: Vec::new(),
    };
    if snaps.contains(&0.0) {
        out.frames.push(Frame::of(sim.particles(), 0.0));
    }
    let progress = std::io::stderr().is_terminal();
    let start = Instant::now();
    let cpu_start = process_cpu_time();
    for stop in stops(snaps, t_end) {
        let (t, values) = (&mut out.t, &mut out.metric);
        sim.run_until(stop * unit.value, &mut |s: &dyn DynSimulation<f64, 2>| {
            let f = s.time() / unit.value;
            if t.last().is_none_or(|&l| f > l) {
                t.push(f);
                values.push(metric(s.particles()));
            }
            if progress && s.step() % 20 == 0 {
                let el = start.elapsed().as_secs_f64();
                let frac = f / t_end;
                eprint!(
                    "\r{} {label}: t = {f:.3}/{t_end:.2} {}, {:.0} steps/s, {:.2e} particle-steps/s, {:.0} s left   ",
                    out.scheme,
                    unit.name,
                    s.step() as f64 / el,
                    s.step() as f64 * n as f64 / el,
                    if frac > 0.0 { el * (1.0 - frac) / frac } else { 0.0 }
                );
            }
            true
        })?;
        if snaps.iter().any(|&t| (t - stop).abs() < 1e-12) {
            out.frames
                .push(Frame::of(sim.particles(), sim.time() / unit.value));
        }
    }
    if progress {
        eprint!("\r{:110}\r", "");
    }
    out.wall_s = start.elapsed().as_secs_f64();
    out.cpu_s = cpu_start
        .zip(process_cpu_time())
        .map(|(a, b)| (b - a).as_secs_f64());
    out.steps = sim.step();
    Ok(out)
}
