//! The scene of Fig. 2 (§3.2: two layers 1:2, or 1:χ, on near-isotropic lattices, displaced by
//! Eqs. 19–20, between mirror walls) and its run to 4 t_sc; the only place of the figure that
//! names schemes.

use std::time::Instant;

use gsph::scene::Damping;
use gsph::scene::two_layer::TwoLayer;
use gsph::select::SchemeSpec;
use gsph::{DynSimulation, Real, RunConfig};

use super::analysis::{DampingRun, Meta, Snapshot, amplitude, kinetic, row_means};
use super::{DAMPING, Equilibrium, GAMMA, SCHEMES, SNAPSHOTS, T_SC};
use crate::error::{Error, Result};

/// The two lattices: upper a columns × b rows, lower c columns × d rows, c d = χ a b
/// ([`Damping::layout`]).
pub type Layout = TwoLayer;

/// Eq. 19 (upper, y > 0) and Eq. 20 (lower) at the lattice position (x, y)
/// ([`Damping::displacement`] of [`DAMPING`]).
pub fn displacement(x: f64, y: f64, upper: bool) -> (f64, f64) {
    DAMPING.displacement(x, y, upper)
}

/// The layer and row of each particle, by tag: the order of [`Damping::scene`] (upper layer
/// first, rows outward from the interface).
fn meta(lay: &Layout) -> Vec<Meta> {
    let mut meta = Vec::with_capacity(lay.len());
    for (layer, cols, rows) in [(0, lay.a, lay.b), (1, lay.c, lay.d)] {
        for k in 0..rows {
            meta.extend((0..cols).map(|_| Meta {
                layer,
                row: k as u32,
            }));
        }
    }
    meta
}

/// Runs a simulation of the scene (whose tags index `meta`) to `t_end` (t_sc), recording the
/// amplitude ratio, the kinetic energy and the interface rows' drifts (`spacing`: the upper and
/// lower row spacings) after every step and the particles at the snapshot times `snaps`.
fn drive<T: Real>(
    sim: &mut dyn DynSimulation<T, 2>,
    meta: &[Meta],
    spacing: [f64; 2],
    t_end: f64,
    snaps: &[f64],
    eq: Equilibrium,
) -> Result<(DampingRun, Vec<Snapshot>)> {
    let n = meta.len();
    if eq == Equilibrium::Particle {
        let (eos, p0) = (*sim.eos(), T::c(1.0 / GAMMA));
        sim.refresh()?;
        for i in 0..n {
            let rho = sim.particles().rho[i];
            sim.particles_mut().u[i] = eos.energy(rho, p0);
        }
    }
    let a0 = amplitude(sim.particles(), meta);
    let y0 = row_means(sim.particles(), meta);
    let mut run = DampingRun {
        n,
        steps: 0,
        wall_s: 0.0,
        times: Vec::new(),
        ratio: Vec::new(),
        kinetic: Vec::new(),
        drift_upper: Vec::new(),
        drift_lower: Vec::new(),
        gap: Vec::new(),
    };
    let mut shots = Vec::new();
    let snap = |sim: &dyn DynSimulation<T, 2>| Snapshot {
        t: sim.time() / T_SC,
        points: sim
            .particles()
            .x
            .iter()
            .zip(&sim.particles().tag)
            .map(|(p, &t)| {
                (
                    p[0].to_f64(),
                    p[1].to_f64(),
                    meta[t as usize].layer as usize,
                )
            })
            .collect(),
    };
    // Segments end exactly at the snapshot times.
    let stops = crate::record::stops(snaps, t_end);
    if snaps.contains(&0.0) {
        shots.push(snap(sim));
    }
    let start = Instant::now();
    for stop in stops {
        let times = &mut run.times;
        let ratio = &mut run.ratio;
        let kin = &mut run.kinetic;
        let (up, low, gap) = (&mut run.drift_upper, &mut run.drift_lower, &mut run.gap);
        sim.run_until(stop * T_SC, &mut |s| {
            let t = s.time() / T_SC;
            if times.last().is_none_or(|&l| t > l) {
                times.push(t);
                ratio.push(amplitude(s.particles(), meta) / a0);
                kin.push(kinetic(s.particles()));
                let y = row_means(s.particles(), meta);
                up.push((y[0] - y0[0]) / spacing[0]);
                low.push((y[1] - y0[1]) / spacing[1]);
                gap.push(((y[0] - y[1]) - (y0[0] - y0[1])) / spacing[0]);
            }
            true
        })?;
        if snaps.iter().any(|&t| (t - stop).abs() < 1e-12) {
            shots.push(snap(sim));
        }
    }
    run.wall_s = start.elapsed().as_secs_f64();
    run.steps = sim.step();
    Ok((run, shots))
}

/// Runs the damping test with `spec` on the set-up `scene` at `nx` upper columns to
/// `t_end_over_tsc`, taking snapshots at `snap_times` (t_sc), with the given equilibrium.
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(t > 0)` is true for NaN, which must be refused"
)]
pub fn run_damping_full<T: Real>(
    spec: &SchemeSpec,
    scene: &Damping,
    nx: usize,
    t_end_over_tsc: f64,
    snap_times: &[f64],
    eq: Equilibrium,
) -> Result<(DampingRun, Vec<Snapshot>)> {
    if !(t_end_over_tsc > 0.0) {
        return Err(Error::Usage(format!(
            "t_end must be positive, got {t_end_over_tsc}"
        )));
    }
    let layout = scene.layout(nx);
    let meta = meta(&layout);
    // Each layer fills its half of the box (height π/2) with cell-centred rows.
    let half = std::f64::consts::FRAC_PI_2;
    let spacing = [half / layout.b as f64, half / layout.d as f64];
    let mut sim = spec.simulation(scene.scene::<T>(nx, spec.eta(2))?, RunConfig::default())?;
    drive(sim.as_mut(), &meta, spacing, t_end_over_tsc, snap_times, eq)
}

/// The damping test in f64 (for speed–accuracy charts): ratio and kinetic energy over time.
pub fn run_damping(spec: &SchemeSpec, nx: usize, t_end_over_tsc: f64) -> Result<DampingRun> {
    run_damping_full::<f64>(spec, &DAMPING, nx, t_end_over_tsc, &[], Equilibrium::Layer)
        .map(|r| r.0)
}

/// The damping test in f32.
pub fn run_damping_f32(spec: &SchemeSpec, nx: usize, t_end_over_tsc: f64) -> Result<DampingRun> {
    run_damping_full::<f32>(spec, &DAMPING, nx, t_end_over_tsc, &[], Equilibrium::Layer)
        .map(|r| r.0)
}

/// One scheme's run with its snapshots.
#[derive(Clone, Debug)]
pub struct SchemeRun {
    pub label: String,
    pub run: DampingRun,
    pub snapshots: Vec<Snapshot>,
}

/// Runs the named scheme (a spec or a variant of [`crate::variants`]) to 4 t_sc at `nx`.
pub fn run_named(name: &str, nx: usize, eq: Equilibrium) -> Result<SchemeRun> {
    run_named_at(name, &DAMPING, nx, eq)
}

/// [`run_named`] on the given set-up (e.g. [`DAMPING`] at another density ratio).
pub fn run_named_at(name: &str, scene: &Damping, nx: usize, eq: Equilibrium) -> Result<SchemeRun> {
    let spec = crate::variants::parse(name)?;
    let (run, snapshots) = run_damping_full::<f64>(&spec, scene, nx, 4.0, &SNAPSHOTS, eq)?;
    Ok(SchemeRun {
        label: crate::fig1::scene::label(name)?,
        run,
        snapshots,
    })
}

/// Runs every scheme of the figure to 4 t_sc at `nx`.
pub fn run_all(nx: usize, eq: Equilibrium) -> Result<Vec<SchemeRun>> {
    SCHEMES.iter().map(|s| run_named(s, nx, eq)).collect()
}
