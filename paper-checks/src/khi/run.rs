//! One Kelvin-Helmholtz run: a [`Khi`] scene stepped with a scheme spec, the seeded mode's
//! amplitude recorded after every step and the particles kept at the snapshot times.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;

use gsph::scene::khi::Khi;
use gsph::select::SchemeSpec;
use gsph::{DynSimulation, RunConfig};

use crate::error::Result;
use crate::khi_metrics::mode_amplitude;

/// The particles at one time, in f64.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Time in τ_KH.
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
    fn of(sim: &dyn DynSimulation<f64, 2>, tau: f64) -> Frame {
        let p = sim.particles();
        Frame {
            t: sim.time() / tau,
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

    /// Amplitude of the seeded mode of v_y at the interface y = 0 ([`mode_amplitude`]).
    pub fn mode(&self, k: f64) -> f64 {
        mode_amplitude(&self.pos, &self.vy, &self.volumes(), k, 0.0)
    }
}

/// [`mode_amplitude`] of the simulation's particles at y = 0, volumes m/ρ.
fn mode_of(sim: &dyn DynSimulation<f64, 2>, k: f64) -> f64 {
    let p = sim.particles();
    let pos: Vec<[f64; 2]> = p.x.iter().map(|x| [x[0], x[1]]).collect();
    let vy: Vec<f64> = p.v.iter().map(|v| v[1]).collect();
    let vol: Vec<f64> = p.m.iter().zip(&p.rho).map(|(m, r)| m / r).collect();
    mode_amplitude(&pos, &vy, &vol, k, 0.0)
}

/// What one run recorded.
#[derive(Clone, Debug)]
pub struct KhiRun {
    /// Canonical spec of the scheme.
    pub scheme: String,
    /// Upper-layer columns, and particles in all.
    pub columns: usize,
    pub n: usize,
    pub steps: u64,
    pub wall_s: f64,
    /// Times (τ_KH) and mode amplitudes M/v_shear, one sample per step from t = 0.
    pub t: Vec<f64>,
    pub amp: Vec<f64>,
    /// The particles at the requested snapshot times.
    pub frames: Vec<Frame>,
}

/// The identity of a run: set-up, scheme, resolution, end time (τ_KH) and snapshot times.
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    pub setup: Khi,
    pub spec: SchemeSpec,
    pub columns: usize,
    pub t_end: f64,
    pub snaps: Vec<f64>,
}

impl Request {
    fn key(&self) -> String {
        format!(
            "{:?}|{}|{}|{}|{:?}",
            self.setup, self.spec, self.columns, self.t_end, self.snaps
        )
    }
}

/// Runs `req` once per process: a second request with the same identity (a figure that reads
/// the runs of another, e.g. the pressure maps of the density-map runs) gets the same record.
pub fn run_cached(req: &Request) -> Result<Arc<KhiRun>> {
    static CACHE: OnceLock<Mutex<HashMap<String, Arc<KhiRun>>>> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    let key = req.key();
    if let Some(r) = cache.lock().map_err(|_| poisoned())?.get(&key) {
        return Ok(r.clone());
    }
    let r = Arc::new(run(req)?);
    cache.lock().map_err(|_| poisoned())?.insert(key, r.clone());
    Ok(r)
}

fn poisoned() -> crate::Error {
    crate::Error::Usage("the KHI run cache was poisoned by a panic".into())
}

/// Runs `req`: the scene of [`Khi::build`] at h = η √(m/ρ) with the spec's η, to t_end τ_KH,
/// recording M(t)/v_shear after every step and a [`Frame`] at each snapshot time. Shows
/// progress on a terminal (stderr).
pub fn run(req: &Request) -> Result<KhiRun> {
    let setup = &req.setup;
    let tau = setup.tau_kh();
    let k = 2.0 * std::f64::consts::PI / setup.lambda;
    let vs = setup.v_shear();
    let scene = setup.build::<f64>(req.columns, req.spec.eta(2))?;
    let n = scene.particles.len();
    let mut sim = req.spec.simulation(scene, RunConfig::default())?;
    sim.refresh()?;
    let mut out = KhiRun {
        scheme: sim.scheme_name(),
        columns: req.columns,
        n,
        steps: 0,
        wall_s: 0.0,
        t: Vec::new(),
        amp: Vec::new(),
        frames: Vec::new(),
    };
    let mut stops: Vec<f64> = req
        .snaps
        .iter()
        .copied()
        .filter(|&t| t > 0.0 && t < req.t_end)
        .collect();
    stops.push(req.t_end);
    if req.snaps.contains(&0.0) {
        out.frames.push(Frame::of(sim.as_ref(), tau));
    }
    let progress = std::io::stderr().is_terminal();
    let start = Instant::now();
    for stop in stops {
        let (t, amp) = (&mut out.t, &mut out.amp);
        sim.run_until(stop * tau, &mut |s| {
            let f = s.time() / tau;
            if t.last().is_none_or(|&l| f > l) {
                t.push(f);
                amp.push(mode_of(s, k) / vs);
            }
            if progress && s.step() % 20 == 0 {
                let el = start.elapsed().as_secs_f64();
                let frac = f / req.t_end;
                eprint!(
                    "\r{} {} columns: t = {:.3}/{:.2} tau_KH, {:.0} steps/s, {:.2e} particle-steps/s, {:.0} s left   ",
                    out.scheme,
                    req.columns,
                    f,
                    req.t_end,
                    s.step() as f64 / el,
                    s.step() as f64 * n as f64 / el,
                    if frac > 0.0 { el * (1.0 - frac) / frac } else { 0.0 }
                );
            }
            true
        })?;
        if req.snaps.iter().any(|&t| (t - stop).abs() < 1e-12) {
            out.frames.push(Frame::of(sim.as_ref(), tau));
        }
    }
    if progress {
        eprint!("\r{:100}\r", "");
    }
    out.wall_s = start.elapsed().as_secs_f64();
    out.steps = sim.step();
    Ok(out)
}
