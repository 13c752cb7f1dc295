//! Strong shocks: Toro's tests 1-5 for every scheme and solver, and the oscillations each slope
//! limiter leaves at the Sod shock.
//!
//! # Tubes
//!
//! [`gsph::scene::ShockTube::toro`] in 1-D on `[−0.5, 0.5]` with the diaphragm at x = 0
//! ([`gsph::scene::ShockTube::scene`], `n` particles in all, h = η (m/ρ)). Tests 1, 3 and 4
//! (gas at rest) run between mirror walls; tests 2 and 5 (moving gas) with open ends. Toro
//! (2009, Table 4.1) stops them at t = 0.25, 0.15, 0.012, 0.035, 0.035 with the diaphragm at
//! 0.5 of a unit tube (0.8 for test 5). Here test 5 stops at [`TORO5_T`] = 0.01: its left state
//! streams in at u + c = 30, so the disturbance of the open left end crosses the whole tube
//! before t = 0.035.
//!
//! # Measured
//!
//! Only the particles within the window not yet reached by the ends are compared with the exact
//! solution: at an open end the gas expands into vacuum, a wave whose head enters the gas at
//! u + c (left end) or u − c (right end); mirror walls with gas at rest disturb nothing until a
//! wave arrives. In the window:
//! - L1(ρ): the mean of |ρ_i − ρ_exact(x_i, t)| over the mean exact density of the window;
//! - the largest excess max_i (ρ_i − ρ_exact(x_i, t)) over the exact density range of the
//!   window (0 for a profile that never rises above the exact solution; the smearing of a
//!   discontinuity counts, so it bounds the overshoot from above);
//! - min P: the smallest particle pressure over the smallest exact pressure of the window;
//! - the total-variation excess TV(ρ_i) − TV(ρ_exact(x_i)) over the particles sorted by x,
//!   over the exact TV: 0 for a profile as monotone as the exact one, positive for
//!   oscillations anywhere in the window (the rarefaction's ends, the contact, the shock);
//! - the oscillation at the right-going wave: over the particles from [`CONTACT_MARGIN`] right of
//!   the contact (x > u* t + margin) to the window's end, where the exact density is monotone,
//!   the variation beyond the net change, TV(ρ_i) − |ρ_last − ρ_first|, over the exact jump
//!   |ρ*_R − ρ_R| of that wave. It is 0 exactly for a monotone profile and measures the
//!   over- and undershoots a reconstruction leaves at the shock (at Sod's, t = 0.2).
//!
//! A run that stops with an error (non-positive energy, non-finite state, time-step collapse)
//! keeps its typed [`gsph::Error`]; the row reports it.

use gsph::Boundary;
use gsph::RunConfig;
use gsph::scene::ShockTube;
use gsph::select::SchemeSpec;

use crate::error::{Error, Result};

/// End time of Toro's test 5 here (see the module documentation).
pub const TORO5_T: f64 = 0.01;

/// End times of Toro's tests 1-5 here.
pub const TORO_T: [f64; 5] = [0.25, 0.15, 0.012, 0.035, TORO5_T];

/// Sod's tube (Toro 1) at the end time the library's Sod tests use.
pub const SOD_T: f64 = 0.2;

/// Distance right of the contact where the oscillation measure starts: at [`SOD_N`] the
/// post-contact gas of Sod has h ≈ 0.0075 (η = 1.5, spacing 0.005), so this leaves out the
/// contact's smeared width of a few h.
pub const CONTACT_MARGIN: f64 = 0.05;

/// Particles of the Sod tubes of the limiter comparison (100 on the thin side).
pub const SOD_N: usize = 900;

/// A tube run that has not reached its end time after this many steps is stopped and reported
/// as such: at 400-900 particles the tubes that complete take at most a few thousand steps, so
/// the cap only stops runs whose time step has collapsed by orders of magnitude without
/// reaching the driver's `dt_min`.
pub const MAX_STEPS: u64 = 50_000;

/// Toro's test `k` (1-5) with the ends of the module documentation.
pub fn toro_tube(k: usize) -> Result<ShockTube> {
    let tube = ShockTube::toro(k)?;
    Ok(if k == 2 || k == 5 {
        tube.with_ends(Boundary::Open)?
    } else {
        tube
    })
}

/// The window `[x_lo, x_hi]` of `tube` at `t` that no disturbance from its ends has reached.
pub fn window(tube: &ShockTube, t: f64) -> (f64, f64) {
    if tube.ends() != Boundary::Open {
        return (-0.5, 0.5);
    }
    let g = tube.gamma();
    let (l, r) = (tube.left(), tube.right());
    let (cl, cr) = ((g * l.p / l.rho).sqrt(), (g * r.p / r.rho).sqrt());
    (
        -0.5 + (l.u + cl).max(0.0) * t,
        0.5 - (cr - r.u).max(0.0) * t,
    )
}

/// What one tube run measured, or its error.
#[derive(Debug)]
pub struct ShockRun {
    pub spec: String,
    /// Toro test number (1-5).
    pub test: usize,
    pub t_end: f64,
    pub outcome: Outcome,
}

/// How a tube run ended.
#[derive(Debug)]
pub enum Outcome {
    /// Reached its end time.
    Completed(ShockMetrics),
    /// Stopped with the library's typed error.
    Failed(gsph::Error),
    /// Stopped by [`MAX_STEPS`] at time `t`.
    StepCap { t: f64 },
}

impl Outcome {
    /// The metrics of a completed run.
    pub fn metrics(&self) -> Option<&ShockMetrics> {
        match self {
            Outcome::Completed(m) => Some(m),
            _ => None,
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Completed(_) => write!(f, "completed"),
            Outcome::Failed(e) => write!(f, "failed: {e}"),
            Outcome::StepCap { t } => write!(f, "stopped after {MAX_STEPS} steps at t = {t:.4e}"),
        }
    }
}

/// The window measures of the module documentation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShockMetrics {
    pub l1_rho: f64,
    pub overshoot: f64,
    pub min_p: f64,
    pub tv_excess: f64,
    /// Non-monotone variation right of the contact over the right wave's jump.
    pub shock_oscillation: f64,
    /// Particles in the window.
    pub count: usize,
}

/// Measures `particles` at `t` against `tube`'s exact solution within [`window`].
pub fn metrics(tube: &ShockTube, particles: &gsph::Particles<f64, 1>, t: f64) -> ShockMetrics {
    let (lo, hi) = window(tube, t);
    let mut pts: Vec<(f64, f64, f64, f64, f64)> = (0..particles.len())
        .filter_map(|i| {
            let x = particles.x[i][0];
            (x >= lo && x <= hi).then(|| {
                let s = tube.exact().sample(x / t);
                (x, particles.rho[i], s.rho, particles.p[i], s.p)
            })
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let count = pts.len();
    let fold = |f: fn(f64, f64) -> f64, init: f64, sel: fn(&(f64, f64, f64, f64, f64)) -> f64| {
        pts.iter().map(sel).fold(init, f)
    };
    let (ex_min, ex_max) = (
        fold(f64::min, f64::INFINITY, |p| p.2),
        fold(f64::max, f64::NEG_INFINITY, |p| p.2),
    );
    let mean_exact = pts.iter().map(|p| p.2).sum::<f64>() / count as f64;
    let l1 = pts.iter().map(|p| (p.1 - p.2).abs()).sum::<f64>() / count as f64;
    let over = fold(f64::max, f64::NEG_INFINITY, |p| p.1 - p.2);
    let min_p = fold(f64::min, f64::INFINITY, |p| p.3) / fold(f64::min, f64::INFINITY, |p| p.4);
    let tv = |sel: fn(&(f64, f64, f64, f64, f64)) -> f64| -> f64 {
        pts.windows(2)
            .map(|w| (sel(&w[1]) - sel(&w[0])).abs())
            .sum()
    };
    let (tv_num, tv_exact) = (tv(|p| p.1), tv(|p| p.2));
    let u_star = tube.exact().star().u;
    let right: Vec<f64> = pts
        .iter()
        .filter(|p| p.0 > u_star * t + CONTACT_MARGIN)
        .map(|p| p.1)
        .collect();
    let rho_star_r = tube.exact().sample(u_star + 1e-9).rho;
    let jump = (rho_star_r - tube.right().rho).abs();
    let shock_oscillation = match (right.first(), right.last()) {
        (Some(a), Some(b)) => {
            let tv_r: f64 = right.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
            (tv_r - (b - a).abs()) / jump
        }
        _ => f64::NAN,
    };
    ShockMetrics {
        shock_oscillation,
        l1_rho: l1 / mean_exact,
        overshoot: over / (ex_max - ex_min),
        min_p,
        tv_excess: (tv_num - tv_exact) / tv_exact,
        count,
    }
}

/// Runs `spec` on Toro's test `k` with `n` particles to `t_end`.
pub fn run_tube(spec: &SchemeSpec, k: usize, n: usize, t_end: f64) -> Result<ShockRun> {
    run_tube_with(spec, k, n, t_end, RunConfig::default())
}

/// [`run_tube`] with the run parameters `config`.
pub fn run_tube_with(
    spec: &SchemeSpec,
    k: usize,
    n: usize,
    t_end: f64,
    config: RunConfig,
) -> Result<ShockRun> {
    let tube = toro_tube(k)?;
    let scene = tube.scene::<f64, 1>(n, spec.eta(1))?;
    let mut sim = spec.simulation(scene, config)?;
    let outcome = match sim.run_until(t_end, &mut |s| s.step() < MAX_STEPS) {
        Err(e) => Outcome::Failed(e),
        Ok(_) if sim.time() < t_end * (1.0 - 1e-12) => Outcome::StepCap { t: sim.time() },
        Ok(_) => Outcome::Completed(metrics(&tube, sim.particles(), t_end)),
    };
    Ok(ShockRun {
        spec: spec.to_string(),
        test: k,
        t_end,
        outcome,
    })
}

/// Every scheme and solver: `sph`, then `cw03`, `gsph1` and `gsph2` (linear interpolant,
/// minmod) with each Riemann solver.
pub fn all_schemes() -> Result<Vec<SchemeSpec>> {
    let mut names = vec!["sph".to_string()];
    for solver in ["exact", "vanleer", "hllc", "acoustic", "adaptive"] {
        names.push(format!("cw03/{solver}"));
        names.push(format!("gsph1/{solver}/linear"));
        names.push(format!("gsph2/{solver}/linear/minmod"));
    }
    names
        .iter()
        .map(|s| {
            s.parse::<SchemeSpec>()
                .map_err(|e| Error::Scheme(e.to_string()))
        })
        .collect()
}

/// Second-order I02 GSPH (exact solver, linear interpolant) with each limiter.
pub fn limiter_schemes() -> Result<Vec<SchemeSpec>> {
    ["minmod", "vanleer", "mc", "unlimited"]
        .iter()
        .map(|l| {
            format!("gsph2/exact/linear/{l}")
                .parse::<SchemeSpec>()
                .map_err(|e| Error::Scheme(e.to_string()))
        })
        .collect()
}
