//! Figure 2: the perturbation damping test (CIN10 §3.2).
//!
//! The sentences of the paper checked here: *"In the standard SPH results, the initial
//! perturbation is damped completely in 4 t_sc due to the repulsion of particles across the
//! density gradient, although the pressure is uniform. In contrast, the perturbation survives
//! in the GSPH results."* (caption of Fig. 2) and *"the initial contact discontinuity becomes
//! flattened in the standard SPH results. The contact discontinuity of the GSPH results
//! preserves its initial shape well."* (§3.2). And §3.3: *"The simplest GSPH shows also the
//! absence of the KHI in a density gradient"* (it keeps the SPH momentum form).
//!
//! # Scene (as §3.2)
//!
//! Domain [−π/2, π/2]², periodic in x, **mirror walls at y = ±π/2** (the displacement of
//! Eqs. 19–20 has ξ_y = 0 there: Eq. 19's ξ_y ∝ e^{−κy} − e^{κy−2κL_y} vanishes at y = L_y,
//! Eq. 20's at y = −L_y; so the walls are natural). Upper layer y > 0: ρ = 1; lower layer
//! y < 0: ρ = 2; **equal masses**. Both layers are cell-centred lattices (the "Δx/2 offset")
//! that fill their half of the box exactly, and both are **near-isotropic**: the upper layer
//! has `a = nx` columns and `b` rows, the lower `c` columns and `d` rows with `c d = 2 a b`
//! (exactly twice the number density), chosen to minimise the anisotropy of both lattices
//! (see [`Layout`]; nx = 40 gives 40×21 above and 56×30 below, Δx/Δy = 1.05 and 1.07, N = 2520).
//! I judged this closer to the physics than the alternative with equal x-spacing and twice the
//! rows in the dense layer (a 2:1 anisotropic dense lattice); the two lattices are therefore
//! incommensurate along the interface (the pattern repeats every π/gcd(a, c), which does not
//! alias onto cos 2x).
//! Uniform pressure with upper sound speed 1: P = ρ_u c²/γ = 0.6 (γ = 5/3, as in the paper's §4);
//! u is set per layer from the nominal densities (u = P/((γ−1)ρ_layer)), the usual way of
//! putting two layers in pressure equilibrium ([`Equilibrium::Layer`]). The perturbation is
//! Eq. 19 (upper layer) and Eq. 20 (lower layer) evaluated at the lattice positions,
//! A = 0.01π, κ = 2. t_sc = L_y / c_u = π/2. The schemes are the library's defaults
//! (`sph`, `cw03/exact`, `gsph1/exact/linear`, `gsph2/exact/linear/minmod`), adaptive h.
//!
//! # Schemes, and a measured kernel dependence
//!
//! `sph` (library default, grad-h terms, KDK), `sph/eta=1.2/gradh=off` (the paper's Eq. 10), `cw03/exact`
//! (library: standard SPH's M4 kernel and η = 1.2, literally "the same momentum equation of the
//! standard SPH, but an RPS instead of the artificial viscosity"), `gsph1/exact/linear`,
//! `gsph2/exact/linear`, and the diagnostic `cw03/exact/kernel=gaussian/eta=1.5` (CW03 with the Gaussian kernel of the
//! I02 GSPH families at η = 1.5, see [`crate::variants`]), reported but not asserted.
//!
//! Both SPH forms and the library's `cw03/exact` damp and invert the interface as the issue
//! expects (asserted), I02 GSPH keeps it (asserted). **Kernel dependence (measured):** with the
//! Gaussian kernel at η = 1.5, CW03 does **not** damp: `cw03/exact/kernel=gaussian/eta=1.5` has ratio ≈ 0.92 at
//! 2.7 t_sc and 0.85 at 4 t_sc at N = 2520 (0.96 and 0.92 at N = 10080), while the same
//! momentum form with M4 at η = 1.2 reaches 0.13 at 2.7 t_sc. Standard SPH with the Gaussian at
//! η = 1.5 (the variant `sph/kernel=gaussian/eta=1.5`, a diagnostic, not in [`SCHEMES`]) also damps much less
//! (0.865 at 2.7 t_sc). So the kernel (and η), not the Riemann solver, decides whether the
//! SPH momentum form damps the interface; the static force of Fig. 1 is comparable for these
//! schemes, so the difference is in how the force responds to the interface's curvature.
//! Viscosity is not the cause: SPH without viscosity damps too.
//!
//! # Metric
//!
//! The interface amplitude is the cos κx Fourier coefficient of the vertical displacement of
//! the two particle rows adjacent to y = 0 (followed by their tags),
//! `A_row = (2/N_row) Σ_k (y_k − ȳ_row) cos(κ x_k)` (the row mean ȳ is removed, so a uniform
//! drift of a row, e.g. a gap opening, does not count), averaged over the two rows, and divided
//! by its value at t = 0: a signed ratio that starts at 1 and is negative when the interface is
//! inverted. The kinetic energy Σ ½ m v² (zero at t = 0) measures the motion that appears.

use std::path::Path;
use std::time::Instant;

use gsph::nalgebra::SVector;
use gsph::select::{SchemeSpec, SchemeVisitor};
use gsph::{Boundary, Domain, ForceScheme, IdealGas, Particles, Real, RunConfig, Simulation};

use crate::plot::{Cell, Figure, Panel, Scatter, Series, Style};
use crate::report::{Cmp, Row};
use crate::variants::{CW03_GAUSS, SPH_EQ10, SPH_GAUSS};

/// γ of the paper's tests.
pub const GAMMA: f64 = 5.0 / 3.0;
/// Perturbation amplitude A and wavenumber κ (§3.2).
pub const AMPLITUDE: f64 = 0.01 * std::f64::consts::PI;
pub const KAPPA: f64 = 2.0;
/// L_x = L_y = π/2.
pub const L: f64 = std::f64::consts::FRAC_PI_2;
/// Sound crossing time of the upper layer, L_y / c_u.
pub const T_SC: f64 = std::f64::consts::FRAC_PI_2;
/// Snapshot times of the paper's Fig. 2, in t_sc.
pub const SNAPSHOTS: [f64; 4] = [0.0, 1.3, 2.7, 4.0];
/// Default resolution (upper-layer columns) of the tests and of the main job.
pub const NX_DEFAULT: usize = 40;
/// The larger resolution of the ignored test.
pub const NX_LARGE: usize = 80;

/// The schemes of the figure: the library's specs, `sph/eta=1.2/gradh=off` and the diagnostic `cw03/exact/kernel=gaussian/eta=1.5`,
/// the simplest GSPH with the Gaussian kernel of the GSPH families (see [`crate::variants`]).
pub const SCHEMES: [&str; 6] = [
    "sph",
    SPH_EQ10,
    "cw03/exact",
    CW03_GAUSS,
    "gsph1/exact/linear",
    "gsph2/exact/linear/minmod",
];

/// Thresholds of the issue (not to be tuned).
pub mod thresholds {
    /// SPH's and CW03's ratio falls below this ...
    pub const SPH_LOW: f64 = 0.2;
    /// ... before this time (t_sc).
    pub const SPH_LOW_BY: f64 = 3.2;
    /// I02 GSPH's ratio at 2.7 t_sc stays above this.
    pub const GSPH_AT_2_7: f64 = 0.8;
    /// I02 GSPH's ratio at 4 t_sc stays above this.
    pub const GSPH_AT_4: f64 = 0.65;
    /// I02 GSPH's ratio minus SPH's at 2.7 t_sc exceeds this.
    pub const GAP_AT_2_7: f64 = 0.5;
}

/// How the two layers are put in pressure equilibrium.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Equilibrium {
    /// u from the layer's nominal density (the usual two-layer set-up; default).
    Layer,
    /// u_i from each particle's summation density at t = 0 of the scheme run (every P_i = P).
    Particle,
}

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
                if target % c != 0 {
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

/// Particle metadata by tag.
#[derive(Clone, Copy, Debug)]
struct Meta {
    /// 0: upper (light), 1: lower (dense).
    layer: u8,
    /// Row counted from the interface (0 = adjacent to y = 0).
    row: u32,
}

/// The result of one damping run.
#[derive(Clone, Debug, PartialEq)]
pub struct DampingRun {
    pub n: usize,
    pub steps: u64,
    pub wall_s: f64,
    /// Sample times in t_sc (t = 0 first, then after every step).
    pub times: Vec<f64>,
    /// Interface amplitude over its t = 0 value (signed).
    pub ratio: Vec<f64>,
    /// Kinetic energy Σ ½ m v².
    pub kinetic: Vec<f64>,
}

impl DampingRun {
    /// Linear interpolation of a sampled quantity at `t` (t_sc); NaN outside the run.
    fn at(&self, q: &[f64], t: f64) -> f64 {
        if self.times.is_empty() || t < self.times[0] || t > *self.times.last().unwrap() + 1e-9 {
            return f64::NAN;
        }
        for k in 1..self.times.len() {
            let (t0, t1) = (self.times[k - 1], self.times[k]);
            if t <= t1 + 1e-12 {
                if t1 - t0 <= 0.0 {
                    return q[k];
                }
                let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
                return q[k - 1] + w * (q[k] - q[k - 1]);
            }
        }
        *q.last().unwrap()
    }
    /// The ratio at `t` (t_sc).
    pub fn ratio_at(&self, t: f64) -> f64 {
        self.at(&self.ratio, t)
    }
    /// The kinetic energy at `t` (t_sc).
    pub fn kinetic_at(&self, t: f64) -> f64 {
        self.at(&self.kinetic, t)
    }
    /// First time (t_sc, interpolated) the ratio falls below `level`; +∞ if never.
    pub fn first_below(&self, level: f64) -> f64 {
        for k in 1..self.ratio.len() {
            if self.ratio[k] < level {
                let (r0, r1) = (self.ratio[k - 1], self.ratio[k]);
                let w = if r0 != r1 {
                    (r0 - level) / (r0 - r1)
                } else {
                    1.0
                };
                return self.times[k - 1] + w.clamp(0.0, 1.0) * (self.times[k] - self.times[k - 1]);
            }
        }
        f64::INFINITY
    }
    /// First zero crossing of the ratio (t_sc); +∞ if it never changes sign.
    pub fn first_zero(&self) -> f64 {
        self.first_below(0.0)
    }
    /// Smallest ratio of the run.
    pub fn min_ratio(&self) -> f64 {
        self.ratio.iter().copied().fold(f64::INFINITY, f64::min)
    }
}

/// Particle positions at one time, with the layer (0 upper, 1 lower).
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub t: f64,
    pub points: Vec<(f64, f64, usize)>,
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

struct Scene {
    x: Vec<[f64; 2]>,
    rho0: Vec<f64>,
    meta: Vec<Meta>,
    m: f64,
}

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

/// The signed interface amplitude of the current state (positions by tag).
fn amplitude<T: Real>(p: &Particles<T, 2>, meta: &[Meta]) -> f64 {
    // Two passes: row means, then the cos κx coefficient of y − ȳ.
    let mut sum_y = [0.0f64; 2];
    let mut cnt = [0usize; 2];
    for i in 0..p.len() {
        let md = meta[p.tag[i] as usize];
        if md.row == 0 {
            sum_y[md.layer as usize] += p.x[i][1].to_f64();
            cnt[md.layer as usize] += 1;
        }
    }
    let mean = [sum_y[0] / cnt[0] as f64, sum_y[1] / cnt[1] as f64];
    let mut coef = [0.0f64; 2];
    for i in 0..p.len() {
        let md = meta[p.tag[i] as usize];
        if md.row == 0 {
            let l = md.layer as usize;
            let (x, y) = (p.x[i][0].to_f64(), p.x[i][1].to_f64());
            coef[l] += (y - mean[l]) * (KAPPA * x).cos();
        }
    }
    0.5 * (2.0 * coef[0] / cnt[0] as f64 + 2.0 * coef[1] / cnt[1] as f64)
}

fn kinetic<T: Real>(p: &Particles<T, 2>) -> f64 {
    gsph::diagnostics::totals(p).kinetic
}

struct Run<'a> {
    lay: Layout,
    t_end: f64,
    snaps: &'a [f64],
    eq: Equilibrium,
}

impl<T: Real> SchemeVisitor<T, 2> for Run<'_> {
    type Output = Result<(DampingRun, Vec<Snapshot>), String>;
    fn visit<S: ForceScheme<T, 2>>(self, scheme: S) -> Self::Output {
        let eta = scheme.eta();
        let sc = scene(&self.lay);
        let n = sc.x.len();
        let eos = IdealGas::new(T::c(GAMMA)).map_err(|e| e.to_string())?;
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
        let particles = Particles::new(x, vec![SVector::zeros(); n], vec![T::c(sc.m); n], u, h)
            .and_then(|p| p.with_tags((0..n as u32).collect()))
            .map_err(|e| e.to_string())?;
        let domain = Domain::new(
            SVector::<T, 2>::new(T::c(-L), T::c(-L)),
            SVector::<T, 2>::new(T::c(L), T::c(L)),
            [Boundary::Periodic, Boundary::Mirror],
        )
        .map_err(|e| e.to_string())?;
        let mut sim = Simulation::new(scheme, domain, eos, particles, RunConfig::default())
            .map_err(|e| e.to_string())?;
        if self.eq == Equilibrium::Particle {
            sim.refresh().map_err(|e| e.to_string())?;
            for i in 0..n {
                let rho = sim.particles.rho[i];
                sim.particles.u[i] = eos.energy(rho, T::c(p0));
            }
        }
        let meta = &sc.meta;
        let a0 = amplitude(&sim.particles, meta);
        let mut run = DampingRun {
            n,
            steps: 0,
            wall_s: 0.0,
            times: Vec::new(),
            ratio: Vec::new(),
            kinetic: Vec::new(),
        };
        let mut snaps = Vec::new();
        let snap = |sim: &Simulation<T, 2, S>| Snapshot {
            t: sim.time / T_SC,
            points: sim
                .particles
                .x
                .iter()
                .zip(&sim.particles.tag)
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
        let mut stops: Vec<f64> = self
            .snaps
            .iter()
            .copied()
            .filter(|&t| t > 0.0 && t < self.t_end)
            .collect();
        stops.push(self.t_end);
        if self.snaps.contains(&0.0) {
            snaps.push(snap(&sim));
        }
        let start = Instant::now();
        for stop in stops {
            let times = &mut run.times;
            let ratio = &mut run.ratio;
            let kin = &mut run.kinetic;
            sim.run_until(stop * T_SC, |s| {
                let t = s.time / T_SC;
                if times.last().is_none_or(|&l| t > l) {
                    times.push(t);
                    ratio.push(amplitude(&s.particles, meta) / a0);
                    kin.push(kinetic(&s.particles));
                }
                true
            })
            .map_err(|e| e.to_string())?;
            if self.snaps.iter().any(|&t| (t - stop).abs() < 1e-12) {
                snaps.push(snap(&sim));
            }
        }
        run.wall_s = start.elapsed().as_secs_f64();
        run.steps = sim.step;
        Ok((run, snaps))
    }
}

/// Runs the damping test with `spec` at `nx` upper columns to `t_end_over_tsc` (f64), taking
/// snapshots at `snap_times` (t_sc), with the given equilibrium.
pub fn run_damping_full<T: Real>(
    spec: &SchemeSpec,
    nx: usize,
    t_end_over_tsc: f64,
    snap_times: &[f64],
    eq: Equilibrium,
) -> Result<(DampingRun, Vec<Snapshot>), String> {
    if !(t_end_over_tsc > 0.0) {
        return Err(format!("t_end must be positive, got {t_end_over_tsc}"));
    }
    spec.visit::<T, 2, _>(Run {
        lay: Layout::for_nx(nx),
        t_end: t_end_over_tsc,
        snaps: snap_times,
        eq,
    })
}

/// The damping test with a scheme built by the caller (any [`ForceScheme`], e.g. a variant
/// with another kernel or viscosity); its η sets the initial h = η √(m/ρ).
pub fn run_scheme<T: Real, S: ForceScheme<T, 2>>(
    scheme: S,
    nx: usize,
    t_end_over_tsc: f64,
    snap_times: &[f64],
    eq: Equilibrium,
) -> Result<(DampingRun, Vec<Snapshot>), String> {
    Run {
        lay: Layout::for_nx(nx),
        t_end: t_end_over_tsc,
        snaps: snap_times,
        eq,
    }
    .visit(scheme)
}

/// The damping test in f64 (for speed–accuracy charts): ratio and kinetic energy over time.
pub fn run_damping(
    spec: &SchemeSpec,
    nx: usize,
    t_end_over_tsc: f64,
) -> Result<DampingRun, String> {
    run_damping_full::<f64>(spec, nx, t_end_over_tsc, &[], Equilibrium::Layer).map(|r| r.0)
}

/// The damping test in f32.
pub fn run_damping_f32(
    spec: &SchemeSpec,
    nx: usize,
    t_end_over_tsc: f64,
) -> Result<DampingRun, String> {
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
pub fn run_named(name: &str, nx: usize, eq: Equilibrium) -> Result<SchemeRun, String> {
    let (run, snapshots) = crate::variants::visit::<f64, 2, _>(
        name,
        Run {
            lay: Layout::for_nx(nx),
            t_end: 4.0,
            snaps: &SNAPSHOTS,
            eq,
        },
    )
    .map_err(|e| e.to_string())??;
    Ok(SchemeRun {
        label: name
            .parse::<SchemeSpec>()
            .map_err(|e| e.to_string())?
            .to_string(),
        run,
        snapshots,
    })
}

/// Runs every scheme of the figure to 4 t_sc at `nx`.
pub fn run_all(nx: usize, eq: Equilibrium) -> Result<Vec<SchemeRun>, String> {
    SCHEMES.iter().map(|s| run_named(s, nx, eq)).collect()
}

/// The rows of Fig. 2 from the runs.
pub fn rows(runs: &[SchemeRun]) -> Vec<Row> {
    use thresholds::*;
    let mut out = Vec::new();
    let sphs: Vec<&SchemeRun> = runs
        .iter()
        .filter(|r| r.label == "sph" || r.label == SPH_EQ10)
        .collect();
    for r in runs {
        let d = &r.run;
        let name = r.label.as_str();
        let n_tag = format!("N={}", d.n);
        match name {
            "sph" | SPH_EQ10 | "cw03/exact" | CW03_GAUSS | SPH_GAUSS => {
                // The Gaussian-kernel variants are diagnostics (kernel dependence, see the
                // module docs): reported, not asserted.
                let diagnostic = name == CW03_GAUSS || name == SPH_GAUSS;
                out.push(Row::new(
                    "fig2",
                    name,
                    match name {
                        "sph" => "SPH (grad-h) damps the interface (ratio < 0.2 before 3.2 t_sc)",
                        SPH_EQ10 => "SPH (Eq. 10) damps the interface (ratio < 0.2 before 3.2)",
                        "cw03/exact" => "simplest GSPH (SPH's M4 kernel, eta 1.2) damps it too",
                        CW03_GAUSS => {
                            "diagnostic: simplest GSPH with the Gaussian kernel (eta 1.5)"
                        }
                        _ => "diagnostic: standard SPH with the Gaussian kernel (eta 1.5)",
                    },
                    format!("first t/t_sc with ratio < {SPH_LOW} ({n_tag})"),
                    d.first_below(SPH_LOW),
                    if diagnostic {
                        Cmp::Info
                    } else {
                        Cmp::Below(SPH_LOW_BY)
                    },
                ));
            }
            _ => {
                out.push(Row::new(
                    "fig2",
                    name,
                    "I02 GSPH keeps the perturbation at 2.7 t_sc",
                    format!("ratio at 2.7 t_sc ({n_tag})"),
                    d.ratio_at(2.7),
                    Cmp::Above(GSPH_AT_2_7),
                ));
                out.push(Row::new(
                    "fig2",
                    name,
                    "I02 GSPH keeps the perturbation at 4 t_sc",
                    format!("ratio at 4.0 t_sc ({n_tag})"),
                    d.ratio_at(4.0),
                    Cmp::Above(GSPH_AT_4),
                ));
                out.push(Row::new(
                    "fig2",
                    name,
                    "I02 GSPH's interface never inverts",
                    "min ratio over 0-4 t_sc",
                    d.min_ratio(),
                    Cmp::Above(0.0),
                ));
                for s in &sphs {
                    out.push(Row::new(
                        "fig2",
                        format!("{name} - {}", s.label),
                        "at 2.7 t_sc I02 GSPH's ratio exceeds SPH's by 0.5",
                        "ratio difference at 2.7 t_sc",
                        d.ratio_at(2.7) - s.run.ratio_at(2.7),
                        Cmp::Above(GAP_AT_2_7),
                    ));
                }
            }
        }
        for t in [1.3, 2.7, 4.0] {
            if name.starts_with("gsph") && t != 1.3 {
                continue; // asserted above
            }
            out.push(Row::new(
                "fig2",
                name,
                "interface amplitude (issue: SPH ~0 at 2.7, ~-0.3 at 4; GSPH ~0.9, 0.75-0.82)",
                format!("ratio at {t} t_sc"),
                d.ratio_at(t),
                Cmp::Info,
            ));
        }
        out.push(Row::new(
            "fig2",
            name,
            "first sign change of the interface amplitude",
            "first zero crossing (t/t_sc; inf = none)",
            d.first_zero(),
            Cmp::Info,
        ));
        out.push(Row::new(
            "fig2",
            name,
            format!(
                "kinetic energy that appears (at 1.3 / 2.7: {} / {})",
                crate::report::fmt_num(d.kinetic_at(1.3)),
                crate::report::fmt_num(d.kinetic_at(2.7))
            ),
            "kinetic energy at 4 t_sc",
            d.kinetic_at(4.0),
            Cmp::Info,
        ));
        out.push(Row::new(
            "fig2",
            name,
            format!("cost ({} steps)", d.steps),
            "wall-clock s",
            d.wall_s,
            Cmp::Info,
        ));
    }
    out
}

/// Writes `fig2_curves.csv`, `fig2_curves.png`, `fig2_snapshots.png`, `fig2_snapshots_zoom.png`
/// and `fig2_snapshots.csv` into `dir`.
pub fn write_outputs(runs: &[SchemeRun], dir: &Path, suffix: &str) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut files = Vec::new();
    let io = |p: &Path, e: std::io::Error| format!("{}: {e}", p.display());
    // Curves.
    let mut csv = String::from("scheme,t_over_tsc,ratio,kinetic\n");
    for r in runs {
        for k in 0..r.run.times.len() {
            csv.push_str(&format!(
                "{},{:.6e},{:.9e},{:.9e}\n",
                r.label, r.run.times[k], r.run.ratio[k], r.run.kinetic[k]
            ));
        }
    }
    let path = dir.join(format!("fig2_curves{suffix}.csv"));
    std::fs::write(&path, csv).map_err(|e| io(&path, e))?;
    files.push(path.display().to_string());
    let mut snap_csv = String::from("scheme,t_over_tsc,x,y,layer\n");
    for r in runs {
        for s in &r.snapshots {
            for &(x, y, l) in &s.points {
                snap_csv.push_str(&format!(
                    "{},{:.3},{:.6e},{:.6e},{}\n",
                    r.label, s.t, x, y, l
                ));
            }
        }
    }
    let path = dir.join(format!("fig2_snapshots{suffix}.csv"));
    std::fs::write(&path, snap_csv).map_err(|e| io(&path, e))?;
    files.push(path.display().to_string());

    let n = runs.first().map(|r| r.run.n).unwrap_or(0);
    let series = |f: &dyn Fn(&DampingRun) -> Vec<(f64, f64)>| -> Vec<Series> {
        runs.iter()
            .enumerate()
            .map(|(k, r)| Series {
                label: r.label.clone(),
                points: f(&r.run),
                style: Style::Line,
                colour: k,
            })
            .collect()
    };
    let mut ratio_series = series(&|d| {
        d.times
            .iter()
            .copied()
            .zip(d.ratio.iter().copied())
            .collect()
    });
    ratio_series.push(Series {
        label: String::new(),
        points: vec![(0.0, 0.0), (4.0, 0.0)],
        style: Style::Dashed,
        colour: 6,
    });
    let curves = Figure {
        title: format!("Fig. 2: perturbation damping, 1:2 layers, N = {n}"),
        rows: 1,
        cols: 2,
        cell_px: (900, 600),
        cells: vec![
            Cell::Chart(Panel {
                title: "interface amplitude / initial (cos 2x mode)".into(),
                x_label: "t / t_sc".into(),
                y_label: "ratio".into(),
                log_x: false,
                log_y: false,
                x_range: Some((0.0, 4.0)),
                y_range: None,
                series: ratio_series,
                legend: true,
            }),
            Cell::Chart(Panel {
                title: "kinetic energy".into(),
                x_label: "t / t_sc".into(),
                y_label: "sum m v^2 / 2".into(),
                log_x: false,
                log_y: true,
                x_range: Some((0.0, 4.0)),
                y_range: None,
                series: series(&|d| {
                    d.times
                        .iter()
                        .copied()
                        .zip(d.kinetic.iter().copied())
                        .filter(|p| p.1 > 0.0)
                        .collect()
                }),
                legend: true,
            }),
        ],
    };
    let path = dir.join(format!("fig2_curves{suffix}.png"));
    crate::plot::render(&curves, &path).map_err(|e| e.to_string())?;
    files.push(path.display().to_string());

    // Snapshots: rows = schemes, columns = times (the paper has two schemes as columns).
    for (zoom, name, cell) in [
        (false, "fig2_snapshots", (440u32, 470u32)),
        (true, "fig2_snapshots_zoom", (620u32, 300u32)),
    ] {
        let mut cells = Vec::new();
        for r in runs {
            for &t in &SNAPSHOTS {
                let Some(s) = r.snapshots.iter().find(|s| (s.t - t).abs() < 1e-6) else {
                    continue;
                };
                let yr = if zoom { (-0.35, 0.35) } else { (-L, L) };
                cells.push(Cell::Scatter(Scatter {
                    title: format!("{}  t = {:.1} t_sc", r.label, t),
                    points: s
                        .points
                        .iter()
                        .filter(|p| p.1 >= yr.0 && p.1 <= yr.1)
                        .copied()
                        .collect(),
                    x_range: (-L, L),
                    y_range: yr,
                    dot_px: if zoom { 4 } else { 2 },
                }));
            }
        }
        let fig = Figure {
            title: format!(
                "Fig. 2 snapshots{} (blue: upper rho=1, orange: lower rho=2), N = {n}",
                if zoom { ", |y| < 0.35" } else { "" }
            ),
            rows: runs.len().max(1),
            cols: SNAPSHOTS.len(),
            cell_px: cell,
            cells,
        };
        let path = dir.join(format!("{name}{suffix}.png"));
        crate::plot::render(&fig, &path).map_err(|e| e.to_string())?;
        files.push(path.display().to_string());
    }
    Ok(files)
}

/// Runs Fig. 2 at `nx`, writes the outputs to `out` (if given) and returns the rows.
pub fn check(nx: usize, out: Option<&Path>) -> Result<Vec<Row>, String> {
    let runs = run_all(nx, Equilibrium::Layer)?;
    if let Some(dir) = out {
        write_outputs(&runs, dir, "")?;
    }
    Ok(rows(&runs))
}
