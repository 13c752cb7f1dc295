//! The scene of Fig. 2 (§3.2: two layers 1:2 on near-isotropic lattices, displaced by
//! Eqs. 19–20, between mirror walls) and its run to 4 t_sc; the only place of the figure that
//! names schemes.

use std::time::Instant;

use gsph::nalgebra::SVector;
use gsph::select::SchemeSpec;
use gsph::{Boundary, Domain, DynSimulation, IdealGas, Particles, Real, RunConfig};

use super::analysis::{DampingRun, Meta, Snapshot, amplitude, kinetic};
use super::{AMPLITUDE, Equilibrium, GAMMA, KAPPA, L, SCHEMES, SNAPSHOTS, T_SC};
use crate::error::{Error, Result};

/// The two lattices: upper a columns × b rows, lower c columns × d rows, c d = 2 a b.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    pub a: usize,
    pub b: usize,
    pub c: usize,
    pub d: usize,
}

impl Layout {
    /// The most isotropic pair of lattices with `nx` upper columns: minimises
    /// ln²(Δx/Δy)_upper + ln²(Δx/Δy)_lower over b (upper rows) and the divisors c of 2ab.
    pub fn for_nx(nx: usize) -> Layout {
        let a = nx.max(4);
        let mut best = (
            f64::INFINITY,
            Layout {
                a,
                b: a / 2,
                c: a,
                d: a,
            },
        );
        let b_lo = ((0.8 * a as f64 / 2.0).floor() as usize).max(2);
        let b_hi = (1.25 * a as f64 / 2.0).ceil() as usize;
        for b in b_lo..=b_hi {
            let target = 2 * a * b;
            for c in (a + 1)..(2 * a) {
                if !target.is_multiple_of(c) {
                    continue;
                }
                let d = target / c;
                // Δx/Δy = (π/a)/(L/b) = 2b/a above, 2d/c below.
                let up = (2.0 * b as f64 / a as f64).ln();
                let lo = (2.0 * d as f64 / c as f64).ln();
                let score = up * up + lo * lo;
                if score < best.0 - 1e-12 {
                    best = (score, Layout { a, b, c, d });
                }
            }
        }
        best.1
    }
    pub fn n(&self) -> usize {
        self.a * self.b + self.c * self.d
    }
    /// Particle mass (upper density 1).
    pub fn mass(&self) -> f64 {
        (std::f64::consts::PI / self.a as f64) * (L / self.b as f64)
    }
}

/// Eq. 19 (upper, y > 0) and Eq. 20 (lower) at the lattice position (x, y).
pub fn displacement(x: f64, y: f64, upper: bool) -> (f64, f64) {
    let (a, k) = (AMPLITUDE, KAPPA);
    if upper {
        let xi_x = -a * k * (k * x).sin() * ((-k * y).exp() + (k * y - 2.0 * k * L).exp());
        let xi_y = -a * k * (k * x).cos() * ((-k * y).exp() - (k * y - 2.0 * k * L).exp());
        (xi_x, xi_y)
    } else {
        let xi_x = -a * k * (k * x).sin() * (-(k * y).exp() - (-k * y - 2.0 * k * L).exp());
        let xi_y = a * k * (k * x).cos() * (-(k * y).exp() + (-k * y - 2.0 * k * L).exp());
        (xi_x, xi_y)
    }
}

/// The perturbed lattices: positions, nominal layer densities, metadata by tag, mass.
struct Scene {
    x: Vec<[f64; 2]>,
    rho0: Vec<f64>,
    meta: Vec<Meta>,
    m: f64,
}

/// The lattices of `lay` displaced by Eqs. 19–20.
fn scene(lay: &Layout) -> Scene {
    let pi = std::f64::consts::PI;
    let mut x = Vec::with_capacity(lay.n());
    let mut rho0 = Vec::with_capacity(lay.n());
    let mut meta = Vec::with_capacity(lay.n());
    for (upper, cols, rows, rho) in [(true, lay.a, lay.b, 1.0), (false, lay.c, lay.d, 2.0)] {
        let dx = pi / cols as f64;
        let dy = L / rows as f64;
        for k in 0..rows {
            let y0 = (k as f64 + 0.5) * dy;
            let y0 = if upper { y0 } else { -y0 };
            for i in 0..cols {
                let x0 = -L + (i as f64 + 0.5) * dx;
                let (ex, ey) = displacement(x0, y0, upper);
                x.push([x0 + ex, y0 + ey]);
                rho0.push(rho);
                meta.push(Meta {
                    layer: if upper { 0 } else { 1 },
                    row: k as u32,
                });
            }
        }
    }
    Scene {
        x,
        rho0,
        meta,
        m: lay.mass(),
    }
}

/// The scene of a layout in precision `T` with h = η √(m/ρ_layer): positions, zero velocities,
/// u from the layer densities, tags indexing `meta`.
fn build<T: Real>(sc: &Scene, eta: f64) -> Result<gsph::Scene<T, 2>> {
    let n = sc.x.len();
    let eos = IdealGas::new(T::c(GAMMA))?;
    let p0 = 1.0 / GAMMA; // ρ_u c_u² / γ with ρ_u = c_u = 1
    let x: Vec<SVector<T, 2>> =
        sc.x.iter()
            .map(|p| SVector::<T, 2>::new(T::c(p[0]), T::c(p[1])))
            .collect();
    let u: Vec<T> = sc
        .rho0
        .iter()
        .map(|&r| T::c(p0 / ((GAMMA - 1.0) * r)))
        .collect();
    let h: Vec<T> = sc
        .rho0
        .iter()
        .map(|&r| T::c(eta * (sc.m / r).sqrt()))
        .collect();
    let particles = Particles::new(gsph::ParticleInit {
        x,
        v: vec![SVector::zeros(); n],
        m: vec![T::c(sc.m); n],
        u,
        h,
    })
    .and_then(|p| p.with_tags((0..n as u32).collect()))?;
    let domain = Domain::new(
        SVector::<T, 2>::new(T::c(-L), T::c(-L)),
        SVector::<T, 2>::new(T::c(L), T::c(L)),
        [Boundary::Periodic, Boundary::Mirror],
    )?;
    Ok(gsph::Scene {
        domain,
        eos,
        particles,
    })
}

/// Runs a simulation of the scene `sc` to `t_end` (t_sc), recording the amplitude ratio and the
/// kinetic energy after every step and the particles at the snapshot times `snaps`.
fn drive<T: Real>(
    sim: &mut dyn DynSimulation<T, 2>,
    sc: &Scene,
    t_end: f64,
    snaps: &[f64],
    eq: Equilibrium,
) -> Result<(DampingRun, Vec<Snapshot>)> {
    let n = sc.x.len();
    if eq == Equilibrium::Particle {
        let (eos, p0) = (*sim.eos(), T::c(1.0 / GAMMA));
        sim.refresh()?;
        for i in 0..n {
            let rho = sim.particles().rho[i];
            sim.particles_mut().u[i] = eos.energy(rho, p0);
        }
    }
    let meta = &sc.meta;
    let a0 = amplitude(sim.particles(), meta);
    let mut run = DampingRun {
        n,
        steps: 0,
        wall_s: 0.0,
        times: Vec::new(),
        ratio: Vec::new(),
        kinetic: Vec::new(),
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
        sim.run_until(stop * T_SC, &mut |s| {
            let t = s.time() / T_SC;
            if times.last().is_none_or(|&l| t > l) {
                times.push(t);
                ratio.push(amplitude(s.particles(), meta) / a0);
                kin.push(kinetic(s.particles()));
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

/// Runs the damping test with `spec` at `nx` upper columns to `t_end_over_tsc`, taking
/// snapshots at `snap_times` (t_sc), with the given equilibrium.
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(t > 0)` is true for NaN, which must be refused"
)]
pub fn run_damping_full<T: Real>(
    spec: &SchemeSpec,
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
    let sc = scene(&Layout::for_nx(nx));
    let mut sim = spec.simulation(build::<T>(&sc, spec.eta(2))?, RunConfig::default())?;
    drive(sim.as_mut(), &sc, t_end_over_tsc, snap_times, eq)
}

/// The damping test in f64 (for speed–accuracy charts): ratio and kinetic energy over time.
pub fn run_damping(spec: &SchemeSpec, nx: usize, t_end_over_tsc: f64) -> Result<DampingRun> {
    run_damping_full::<f64>(spec, nx, t_end_over_tsc, &[], Equilibrium::Layer).map(|r| r.0)
}

/// The damping test in f32.
pub fn run_damping_f32(spec: &SchemeSpec, nx: usize, t_end_over_tsc: f64) -> Result<DampingRun> {
    run_damping_full::<f32>(spec, nx, t_end_over_tsc, &[], Equilibrium::Layer).map(|r| r.0)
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
    let (run, snapshots) =
        run_damping_full::<f64>(&crate::variants::parse(name)?, nx, 4.0, &SNAPSHOTS, eq)?;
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
