//! The pairing instability in a nonlinear run: a randomly perturbed hexagonal lattice evolved
//! with the full standard-SPH scheme, against the linear pairing chart of [`super::spectrum`].
//!
//! # Set-up
//!
//! The periodic `n × n` hexagonal [`Lattice`] of [`super::spectrum`] (one particle of mass
//! m = 1 per unit area, so Δx = (m/ρ)^{1/2} = 1 and the nearest-neighbour distance is
//! d = (2/√3)^{1/2} Δx ≈ 1.075 Δx), the gas at rest with u = [`U0`] and γ = [`GAMMA`]
//! (P/ρ = (γ−1)u = 1, adiabatic sound speed c = (γ P/ρ)^{1/2} = (5/3)^{1/2}). Each particle is
//! displaced by δ with components drawn uniformly from [−A, A] Δx, A = [`AMPLITUDE`], by the
//! library's seeded generator ([`gsph::scene::glass::random_positions`]), so every Fourier mode
//! of the lattice starts with a small amplitude. The scheme is the library's standard SPH through
//! [`SchemeSpec`] (`sph/kernel=…/eta=…`): adaptive h = η (m/ρ)^{1/2} (= η Δx at the lattice
//! density, the h of the linear chart), the energy equation, the Monaghan (1997) viscosity
//! (α = 1, β = 3) and the grad-h terms (on by default; `gradh=off` gives the Eq. 10 form of the
//! linear chart, [`PairingConfig::grad_h`]), KDK leapfrog at the scheme's own time step.
//!
//! # What the linear chart predicts
//!
//! A lattice-scale mode with ω² < 0 grows as e^{s t}. Without dissipation s = (−ω²)^{1/2}: M4's
//! deepest mode, ω² = −0.025 c_T² k_N² (c_T² = P/ρ, k_N = π/Δx) at η = 1.35, has
//! s = 0.50 c_T/Δx, an e-folding time of 2 Δx/c_T. The viscosity acts on approaching pairs as a
//! damping ν k² of the relative motion; a damping cannot stabilise a mode with ω² < 0, it only
//! slows it, s = −ν k²/2 + (ν² k⁴/4 − ω²)^{1/2} > 0. The energy equation replaces the isothermal
//! response of the chart (u held fixed) by the adiabatic one, which stiffens the density-coupled
//! part of ω² (the c² Ŵ² term of Dehnen & Aly 2012) but not the kernel term that makes the
//! lattice-scale modes unstable. So a cell the chart calls unstable should pair, later than its
//! inviscid e-folding time suggests, and a cell the chart calls stable should not.
//!
//! # Measured
//!
//! For each (kernel, η): the smallest pair distance min_{i<j} |x_i − x_j| (minimum image,
//! all pairs) over d, at the end of the run ([`PairingRun::min_pair_end`]) and its minimum over
//! every step ([`PairingRun::min_pair_min`]); the first time it falls below [`PAIRED`]
//! ([`PairingRun::t_paired`]); and at the end the density scatter rms(ρ/ρ̄ − 1) and the rms
//! velocity over c. Times are in units of Δx/c, the sound crossing time of the mean spacing.
//! The unperturbed lattice has min pair distance 1; the random start has at least
//! 1 − 2√2 A Δx/d = 0.947.
//!
//! # Run length
//!
//! [`T_END`] = 200 Δx/c, chosen by measurement as the shortest multiple of 50 Δx/c at which
//! every M4 cell of [`standard_cells`] in the chart's pairing range has paired for every seed
//! tried: M4's shallowest standard cell, η = 2.05 (ω² = −1.6 × 10⁻³ c_T² k_N²), first pairs at
//! t = 136-165 Δx/c (three seeds, n = 16 and 24), η = 1.65 at 49-54 and η = 1.35 at 21-23.
//!
//! # Claims
//!
//! A pair counts as formed when it is closer than [`PAIRED`] = 0.5 d: at half the lattice
//! spacing two particles have merged into one site of a lattice of pairs, a displacement of
//! 0.25 d each, more than ten times the initial offsets. A lattice counts as intact when its
//! smallest pair distance stays above [`INTACT`] = 0.8 d at every step: sound waves excited by the
//! random start keep displacements of order A (a few hundredths of d), and 0.8 d allows 0.1 d per
//! particle, five times the offsets.
//!
//! Asserted, against the chart on the run's own lattice (the lattice sum of
//! [`spectrum::LatticeSum`] at |k| ≥ [`spectrum::PAIRING_K_MIN`] k_N): every cell without a
//! pairing mode (ω² ≥ −[`spectrum::UNSTABLE_TOL`] c_T² k_N²) stays intact; every M4 cell with
//! one ends paired (B-splines pair beyond a neighbour number, Dehnen & Aly 2012). Reported, not
//! asserted: the cells of the other kernels with shallow pairing modes (Wendland C2, the
//! Gaussian, |ω²| ≲ 3 × 10⁻⁴ c_T² k_N², e-folding times of 24 Δx/c or more without
//! dissipation), listed in a row of their own with their smallest pair distance at the end. Run
//! on to t = 1000 Δx/c (n = 16), those cells distort the lattice (smallest pair distance 0.79-0.87 d for
//! C2 at η = 2.05 and the Gaussian at 1.15, 1.35, 2.05) without forming pairs.

use std::time::Instant;

use rayon::prelude::*;

use gsph::nalgebra::Vector2;
use gsph::scene::glass::{density_scatter, random_positions};
use gsph::select::SchemeSpec;
use gsph::{Boundary, Domain, IdealGas, RunConfig, Scene};

use super::spectrum::{self, GAMMA, KernelChoice, Lattice, LatticeKind, U0};
use crate::error::{Error, Result};
use crate::report::{Cmp, Row};

const CHECK: &str = "stability";

/// Largest offset of each coordinate of the random start, in units of Δx: small enough that
/// the start is in the linear regime (offsets of 2 % of the spacing), large enough
/// that an unstable mode needs only a few e-folds (ln(0.25 d / A Δx) ≈ 2.6) to reach [`PAIRED`].
pub const AMPLITUDE: f64 = 0.02;

/// Seed of the random offsets.
pub const SEED: u64 = 20_120_901;

/// Smallest pair distance, over d, below which the lattice has paired (module docs).
pub const PAIRED: f64 = 0.5;

/// Smallest pair distance, over d, above which the lattice is intact (module docs).
pub const INTACT: f64 = 0.8;

/// End time of the runs in units of Δx/c (module docs).
pub const T_END: f64 = 200.0;

/// One (kernel, η) of the nonlinear runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairingCell {
    pub kernel: KernelChoice,
    pub eta: f64,
}

/// Sizes of the runs.
#[derive(Clone, Debug)]
pub struct PairingConfig {
    /// Side of the hexagonal lattice (n × n particles, n even).
    pub n: usize,
    /// End time in units of Δx/c.
    pub t_end: f64,
    /// Offset amplitude in units of Δx ([`AMPLITUDE`]).
    pub amplitude: f64,
    pub seed: u64,
    /// The scheme's grad-h terms (the library's default is on).
    pub grad_h: bool,
    pub cells: Vec<PairingCell>,
}

/// M4, Wendland C2, C4 and the Gaussian at η = 1.15 (M4 stable in the chart), 1.35 (M4's
/// deepest mode), 1.65 and 2.05.
pub fn standard_cells() -> Vec<PairingCell> {
    let mut cells = Vec::new();
    for kernel in KernelChoice::ALL {
        for eta in [1.15, 1.35, 1.65, 2.05] {
            cells.push(PairingCell { kernel, eta });
        }
    }
    cells
}

/// The cells of the integration test: M4 at 1.15 (stable in the chart), 1.35 (deepest mode) and
/// 2.05 (shallowest standard M4 mode); Wendland C2 at 1.35 and C4 at 1.35 and 2.05 (stable).
pub fn test_cells() -> Vec<PairingCell> {
    let cell = |kernel, eta| PairingCell { kernel, eta };
    vec![
        cell(KernelChoice::M4, 1.15),
        cell(KernelChoice::M4, 1.35),
        cell(KernelChoice::M4, 2.05),
        cell(KernelChoice::WendlandC2, 1.35),
        cell(KernelChoice::WendlandC4, 1.35),
        cell(KernelChoice::WendlandC4, 2.05),
    ]
}

impl PairingConfig {
    /// The main job's runs: [`standard_cells`] on a 16 × 16 lattice (its short side, 14.9 Δx,
    /// is wider than twice the Gaussian's 3h reach at η = 2.05) to [`T_END`].
    pub fn standard() -> Self {
        Self {
            n: 16,
            t_end: T_END,
            amplitude: AMPLITUDE,
            seed: SEED,
            grad_h: true,
            cells: standard_cells(),
        }
    }

    /// The integration test's runs: [`test_cells`] with the sizes of [`PairingConfig::standard`].
    pub fn test() -> Self {
        Self {
            cells: test_cells(),
            ..Self::standard()
        }
    }
}

/// What one run measured.
#[derive(Clone, Debug)]
pub struct PairingRun {
    pub cell: PairingCell,
    /// The scheme spec run.
    pub spec: String,
    /// The chart's deepest lattice-scale ω² / (c_T² k_N²) on the run's lattice
    /// ([`linear_pairing`]).
    pub linear: f64,
    /// Time reached, in units of Δx/c.
    pub t: f64,
    /// Smallest pair distance over d at the end.
    pub min_pair_end: f64,
    /// Smallest pair distance over d over all steps.
    pub min_pair_min: f64,
    /// First time (Δx/c) the smallest pair distance fell below [`PAIRED`].
    pub t_paired: Option<f64>,
    /// rms(ρ/ρ̄ − 1) at the end.
    pub density_scatter: f64,
    /// rms velocity over c at the end.
    pub mach_rms: f64,
    pub steps: u64,
    /// Wall time of the run.
    pub seconds: f64,
    /// The library's error if the run stopped early.
    pub error: Option<String>,
}

/// The smallest distance between two of `x` (minimum image in `domain`), by brute force.
pub fn min_pair_distance(domain: &Domain<f64, 2>, x: &[Vector2<f64>]) -> f64 {
    let mut best = f64::INFINITY;
    for (i, a) in x.iter().enumerate() {
        for b in &x[i + 1..] {
            best = best.min(domain.separation(a, b).norm_squared());
        }
    }
    best.sqrt()
}

/// The nearest-neighbour distance d of the hexagonal lattice, in units of Δx.
pub fn spacing() -> f64 {
    (2.0 / 3f64.sqrt()).sqrt()
}

/// Adiabatic sound speed of the lattice gas, (γ (γ−1) u)^{1/2}.
pub fn sound_speed() -> f64 {
    (GAMMA * (GAMMA - 1.0) * U0).sqrt()
}

/// The perturbed lattice of the module documentation: `lattice` with each coordinate offset by
/// a uniform draw from [−`amplitude`, `amplitude`] Δx (seed `seed`), at rest, h = η Δx.
pub fn perturbed_lattice(
    lattice: Lattice,
    eta: f64,
    amplitude: f64,
    seed: u64,
) -> Result<Scene<f64, 2>> {
    if !(eta.is_finite() && eta > 0.0 && amplitude.is_finite() && amplitude >= 0.0) {
        return Err(Error::Usage(format!(
            "pairing lattice: η = {eta}, amplitude = {amplitude}"
        )));
    }
    let size = lattice.size();
    let domain = Domain::uniform(Vector2::zeros(), size, Boundary::Periodic)?;
    let offsets = random_positions::<2>(lattice.len(), seed);
    let x: Vec<Vector2<f64>> = lattice
        .positions()
        .iter()
        .zip(&offsets)
        .map(|(p, r)| {
            let q = p + (r * 2.0 - Vector2::repeat(1.0)) * amplitude;
            Vector2::new(q[0].rem_euclid(size[0]), q[1].rem_euclid(size[1]))
        })
        .collect();
    Ok(Scene {
        domain,
        eos: IdealGas::new(GAMMA)?,
        particles: spectrum::at_rest(x, eta)?,
    })
}

/// The spec of `cell`: `sph/kernel=…/eta=…`, with `/gradh=off` when `grad_h` is false.
pub fn cell_spec(cell: PairingCell, grad_h: bool) -> Result<SchemeSpec> {
    let name = format!(
        "sph/kernel={}/eta={}{}",
        cell.kernel.name(),
        cell.eta,
        if grad_h { "" } else { "/gradh=off" }
    );
    name.parse::<SchemeSpec>()
        .map_err(|e| Error::Scheme(e.to_string()))
}

/// Runs `cell` with the sizes of `config`.
pub fn run_cell(config: &PairingConfig, cell: PairingCell) -> Result<PairingRun> {
    let lattice = Lattice::new(LatticeKind::Hexagonal, config.n)?;
    let side = lattice.size().min();
    let reach = cell.kernel.support() * cell.eta;
    if side <= 2.0 * reach {
        return Err(Error::Usage(format!(
            "pairing lattice: the box side {side:.2} is not wider than twice the reach {reach:.2} of {} at η = {}",
            cell.kernel.name(),
            cell.eta
        )));
    }
    let spec = cell_spec(cell, config.grad_h)?;
    let scene = perturbed_lattice(lattice, cell.eta, config.amplitude, config.seed)?;
    let domain = scene.domain;
    let d = spacing();
    let c = sound_speed();
    let start = Instant::now();
    let mut sim = spec.simulation(scene, RunConfig::default())?;
    let mut min_pair = f64::INFINITY;
    let mut t_paired = None;
    let t_end = config.t_end / c;
    let result = sim.run_until(t_end, &mut |s| {
        let m = min_pair_distance(&domain, &s.particles().x) / d;
        min_pair = min_pair.min(m);
        if m < PAIRED && t_paired.is_none() {
            t_paired = Some(s.time() * c);
        }
        true
    });
    let p = sim.particles();
    let mass: f64 = p.m.iter().sum();
    let ke2: f64 =
        p.m.iter()
            .zip(&p.v)
            .map(|(m, v)| m * v.norm_squared())
            .sum();
    Ok(PairingRun {
        cell,
        spec: spec.to_string(),
        linear: linear_pairing(config, cell)?,
        t: sim.time() * c,
        min_pair_end: min_pair_distance(&domain, &p.x) / d,
        min_pair_min: min_pair,
        t_paired,
        density_scatter: density_scatter(p),
        mach_rms: (ke2 / mass).sqrt() / c,
        steps: sim.step(),
        seconds: start.elapsed().as_secs_f64(),
        error: result.err().map(|e| e.to_string()),
    })
}

/// Runs every cell of `config` in parallel.
pub fn run_cells(config: &PairingConfig) -> Result<Vec<PairingRun>> {
    config
        .cells
        .par_iter()
        .map(|&cell| run_cell(config, cell))
        .collect()
}

/// The chart's deepest lattice-scale ω² / (c_T² k_N²) of `cell` on the lattice of `config`
/// (the lattice sum at |k| ≥ [`spectrum::PAIRING_K_MIN`] k_N).
pub fn linear_pairing(config: &PairingConfig, cell: PairingCell) -> Result<f64> {
    let lattice = Lattice::new(LatticeKind::Hexagonal, config.n)?;
    let sum = spectrum::lattice_sum(cell.kernel, lattice, cell.eta);
    Ok(sum.most_unstable(&lattice, spectrum::PAIRING_K_MIN).0)
}

fn label(run: &PairingRun, n: usize) -> String {
    format!("{}/hexagonal-{n}x{n}", run.spec)
}

/// The rows of `runs` (module docs): one reported row per run, the asserted agreement with the
/// linear chart, and the cells with a shallow linear mode that did not pair.
pub fn rows(config: &PairingConfig, runs: &[PairingRun]) -> Vec<Row> {
    let mut rows = Vec::new();
    let start = format!(
        "hexagonal {n}x{n} lattice, offsets up to {a} dx, to t = {t} dx/c",
        n = config.n,
        a = config.amplitude,
        t = config.t_end
    );
    let unstable = |r: &PairingRun| r.linear < -spectrum::UNSTABLE_TOL;
    for r in runs {
        let chart = if unstable(r) { "pairs" } else { "stable" };
        rows.push(Row::new(
            CHECK,
            label(r, config.n),
            format!(
                "nonlinear run ({start}); linear chart: {chart}, min w2 = {:.2e} c_T^2 k_N^2 at |k| >= k_N/2{}",
                r.linear,
                r.error
                    .as_ref()
                    .map_or(String::new(), |e| format!("; stopped: {e}"))
            ),
            format!(
                "min pair distance / d at the end; min over the run {:.3}, first < {PAIRED} at t = {}, rho scatter {:.1e}, rms v/c {:.1e}, {} steps, {:.1} s",
                r.min_pair_min,
                r.t_paired.map_or("-".to_string(), |t| format!("{t:.1}")),
                r.density_scatter,
                r.mach_rms,
                r.steps,
                r.seconds
            ),
            r.min_pair_end,
            Cmp::Info,
        ));
    }
    let finished = |r: &PairingRun, v: f64| if r.error.is_none() { v } else { f64::NAN };
    for r in runs.iter().filter(|r| !unstable(r)) {
        rows.push(Row::new(
            CHECK,
            label(r, config.n),
            format!(
                "no linear pairing mode (min w2 = {:.2e} c_T^2 k_N^2): the lattice stays intact ({start})",
                r.linear
            ),
            "min pair distance / d over the run",
            finished(r, r.min_pair_min),
            Cmp::Above(INTACT),
        ));
    }
    for r in runs
        .iter()
        .filter(|r| unstable(r) && r.cell.kernel == KernelChoice::M4)
    {
        rows.push(Row::new(
            CHECK,
            label(r, config.n),
            format!(
                "M4 with a linear pairing mode (min w2 = {:.2e} c_T^2 k_N^2) pairs ({start}; Dehnen & Aly 2012)",
                r.linear
            ),
            "min pair distance / d at the end",
            finished(r, r.min_pair_end),
            Cmp::Below(PAIRED),
        ));
    }
    let shallow: Vec<String> = runs
        .iter()
        .filter(|r| unstable(r) && r.cell.kernel != KernelChoice::M4 && r.min_pair_end >= PAIRED)
        .map(|r| {
            format!(
                "{} eta={} (w2 {:.1e}, min pair {:.3})",
                r.cell.kernel.name(),
                r.cell.eta,
                r.linear,
                r.min_pair_end
            )
        })
        .collect();
    rows.push(Row::new(
        CHECK,
        format!("sph/kernel=*/eta=*/hexagonal-{n}x{n}", n = config.n),
        format!(
            "cells of the other kernels with a linear pairing mode that have not paired ({start}): {shallow:?}"
        ),
        "count",
        shallow.len() as f64,
        Cmp::Info,
    ));
    rows
}

/// Runs `config` and returns its rows.
pub fn check(config: &PairingConfig) -> Result<Vec<Row>> {
    Ok(rows(config, &run_cells(config)?))
}
