//! One Kelvin-Helmholtz run: a [`Khi`] scene stepped with a scheme spec, the seeded mode's
//! amplitude recorded after every step and the particles kept at the snapshot times.

use std::sync::Arc;

use gsph::Particles;
use gsph::scene::khi::Khi;
use gsph::select::SchemeSpec;

use crate::error::Result;
use crate::khi_metrics::mode_amplitude;
use crate::memo::Memo;
pub use crate::record::Frame;
use crate::record::{Unit, record};

/// [`mode_amplitude`] of the particles at y = 0, volumes m/ρ.
fn mode_of(p: &Particles<f64, 2>, k: f64) -> f64 {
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
    /// CPU time, all threads together (`None` where the platform does not report it).
    pub cpu_s: Option<f64>,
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
    static RUNS: Memo<KhiRun> = Memo::new();
    RUNS.get_or(req.key(), || run(req))
}

/// Runs `req`: the scene of [`Khi::build`] at h = η √(m/ρ) with the spec's η, to t_end τ_KH,
/// recording M(t)/v_shear after every step and a [`Frame`] at each snapshot time
/// ([`record`]).
pub fn run(req: &Request) -> Result<KhiRun> {
    let setup = &req.setup;
    let k = 2.0 * std::f64::consts::PI / setup.lambda;
    let vs = setup.v_shear();
    let scene = setup.build::<f64>(req.columns, req.spec.eta(2))?;
    let r = record(
        scene,
        &req.spec,
        Unit {
            value: setup.tau_kh(),
            name: "tau_KH",
        },
        req.t_end,
        &req.snaps,
        &format!("{} columns", req.columns),
        &|p| mode_of(p, k) / vs,
    )?;
    Ok(KhiRun {
        scheme: r.scheme,
        columns: req.columns,
        n: r.n,
        steps: r.steps,
        wall_s: r.wall_s,
        cpu_s: r.cpu_s,
        t: r.t,
        amp: r.metric,
        frames: r.frames,
    })
}
