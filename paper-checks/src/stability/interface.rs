//! The linear spectrum of the flat two-layer equilibrium of Fig. 2 and its interface mode.
//!
//! # Equilibrium
//!
//! The scene of Fig. 2 ([`gsph::scene::Damping`]) with zero amplitude: two cell-centred
//! lattices of equal masses, ρ = 1 above y = 0 and ρ = 2 below, u from the layer densities,
//! periodic in x, mirror walls at y = ±π/2, at rest. It is an equilibrium only up to the
//! residual force of the density step (Fig. 1's spurious force, which makes the interface rows
//! drift in the Fig. 2 runs); max |a| is reported in units of P/(ρ_u Δy_u).
//!
//! # Linearisation
//!
//! With v = 0 and u held fixed, ẍ = a(x) linearised about the equilibrium x₀ is δẍ = J δx with
//! J = ∂a/∂x (2N × 2N), assembled by central differences of the library's accelerations,
//! J e_(j,b) = [a(x₀ + δ e_(j,b)) − a(x₀ − δ e_(j,b))] / (2δ), δ = [`STEP`] Δy_u, as
//! [`super::spectrum::jacobian`] does on the lattice. The smoothing lengths are either the
//! scheme's own, adaptive h = η (m/ρ)^{1/2} re-converged at every perturbed state
//! ([`HChoice::Adaptive`], Newton iteration to [`H_TOL`]: the step changes h by ~δ/(Δx N_ngb)
//! ~ 10⁻⁵ relative and Newton's error after the step that meets the tolerance is quadratic in
//! it, far below the difference signal), or held at the equilibrium's converged values
//! ([`HChoice::Fixed`]). The viscosity and the velocity terms of the Riemann states vanish at
//! v = 0 and do not enter ∂a/∂x. u held fixed makes the response isothermal (δP = (γ−1) u δρ);
//! the interface mode of the seed is nearly incompressible (Eqs. 19–20 are a potential flow,
//! ∇·ξ = 0), so the bulk pressure response is small for it. J is not symmetric in general
//! (unequal h across the step, GSPH), so its eigen-decomposition J V = V Λ is taken with faer's
//! general solver; ω² = −λ.
//!
//! # The seed and its modes
//!
//! The seed s = x_pert − x₀ is the displacement of Eqs. 19–20 the Fig. 2 scene applies (the
//! perturbed scene minus the flat one). Released from rest, the linear motion is
//!
//! ```text
//! δx(t) = Σ_k c_k v_k cos(ω_k t),   c = V⁻¹ s   (the dual basis),
//! ```
//!
//! and the Fig. 2 amplitude, linearised about the flat interface, is the functional
//! g·δx = ½ Σ_rows (2/N_row) Σ_{i ∈ row} δy_i cos κx_i over the two rows next to y = 0 (the row
//! mean drops out: Σ cos κx_i = 0 on a row). So A(t)/A(0) = Σ_k w_k cos(ω_k t) with the
//! amplitude weights w_k = c_k (g·v_k)/(g·s), Σ_k w_k = 1. Reported for each scheme:
//! - the Rayleigh-like quotient ω²_R = −(s·J s)/(s·s) and the amplitude-weighted mean
//!   ω̄² = Σ_k w_k ω²_k = −(g·J s)/(g·s) = −Ä(0)/A(0) (both without the eigenvectors);
//! - the interface mode: among the oscillating modes (ω² real and positive), the eigenvalue or
//!   the cluster of eigenvalues within [`CLUSTER`] of each other (complex-conjugate pairs of
//!   the general solver) with the largest |Σ w_k|: its ω², weight, share of the seed's norm
//!   |Σ c_k v_k|/|s| and t₀ = π/(2ω), the first zero of A₀ cos ωt;
//! - Σ_k |w_k| (1 when the seed is a positive mixture; more when non-orthogonal modes cancel)
//!   and the weight on the modes that do not oscillate (ω² < 0: the flat state of two
//!   near-square lattices is linearly unstable, as the square lattice of [`super::spectrum`]);
//! - the first zero of the oscillating part Σ_stable w_k cos(ω_k t), and of the whole linear
//!   motion (every mode, by leapfrog integration of δẍ = J δx, [`linear_response`]), which
//!   the unstable modes dominate;
//! - the measured first zero crossing of the Fig. 2 amplitude at the same size
//!   ([`crate::fig2::run_damping`], A = 0.01π), and at a smaller amplitude (the same scene and
//!   metric, A × [`Config::small`]), which separates the nonlinearity of the Fig. 2 amplitude
//!   (its interface displacement A κ is ~0.8 of the upper row spacing at nx = 40) from the
//!   linearisation.
//!
//! Times are in t_sc = π/2. The first-order schemes are linear in x at v = 0 (see
//! [`super::spectrum`]); second-order I02 is not (limited slopes) and is not charted.

use std::f64::consts::PI;

use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use gsph::density::HMode;
use gsph::interpolant::Linear;
use gsph::kernel::{CubicSpline, Gaussian};
use gsph::riemann::Exact;
use gsph::scene::{Damping, Scene};
use gsph::{ForceScheme, Gsph, Order, RunConfig, Simulation, StandardSph};

use super::spectrum;
use crate::error::{Error, Result};
use crate::report::{Cmp, Row};

const CHECK: &str = "stability";

/// Difference step of the Jacobian in units of the upper row spacing Δy_u.
pub const STEP: f64 = 1e-4;
/// Relative tolerance of the adaptive-h Newton iteration during the differences.
pub const H_TOL: f64 = 1e-10;
/// Eigenvalues whose ω² differ by less than this × the spectral radius form one cluster (a
/// complex-conjugate pair, or modes degenerate to the difference error).
pub const CLUSTER: f64 = 1e-9;
/// An eigenvalue counts as real when |Im ω²| ≤ this × the spectral radius.
pub const REAL_TOL: f64 = 1e-8;
/// Largest accepted |V c − s|/|s| of the seed's dual-basis coefficients: the decomposition is
/// accurate (round-off ε times the condition of V, which the weights' Σ|w| bounds from below).
pub const RESIDUAL_TOL: f64 = 1e-8;
/// Leapfrog steps per t_sc of [`linear_response`].
pub const LINEAR_STEPS: usize = 400;
/// Sampling of the linear prediction: steps per t_sc.
const SAMPLES_PER_TSC: usize = 2000;

/// The smoothing lengths of the linearisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HChoice {
    /// The scheme's adaptive h, re-converged at every perturbed state (the Fig. 2 scheme).
    Adaptive,
    /// h held at the equilibrium's converged values.
    Fixed,
}

impl HChoice {
    pub fn name(self) -> &'static str {
        match self {
            HChoice::Adaptive => "adaptive-h",
            HChoice::Fixed => "fixed-h",
        }
    }
}

/// The linearisable schemes of Fig. 2, each the concrete scheme of its spec.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InterfaceScheme {
    /// `sph/eta=1.2/gradh=off`: Eq. 10 as the paper ran it.
    SphEq10,
    /// `sph`: the library default (grad-h terms).
    Sph,
    /// `cw03/exact`.
    Cw03,
    /// `gsph1/exact/linear`.
    Gsph1Linear,
}

impl InterfaceScheme {
    pub const ALL: [InterfaceScheme; 4] = [
        InterfaceScheme::SphEq10,
        InterfaceScheme::Sph,
        InterfaceScheme::Cw03,
        InterfaceScheme::Gsph1Linear,
    ];

    /// The spec of the scheme (as Fig. 2 names it).
    pub fn spec(self) -> &'static str {
        match self {
            InterfaceScheme::SphEq10 => crate::variants::SPH_EQ10,
            InterfaceScheme::Sph => "sph",
            InterfaceScheme::Cw03 => "cw03/exact",
            InterfaceScheme::Gsph1Linear => "gsph1/exact/linear",
        }
    }

    /// η of the scheme in 2-D.
    pub fn eta(self) -> Result<f64> {
        Ok(crate::variants::parse(self.spec())?.eta(2))
    }
}

/// Sizes of the check.
#[derive(Clone, Debug)]
pub struct Config {
    /// Upper-layer columns of the Fig. 2 layout ([`Damping::layout`]).
    pub nx: usize,
    pub schemes: Vec<InterfaceScheme>,
    pub h: HChoice,
    /// The measured runs go to this time (t_sc); a crossing later than it is +∞.
    pub t_end: f64,
    /// The smaller amplitude of the second measured run, as a fraction of A = 0.01π (none if
    /// `None`).
    pub small: Option<f64>,
}

/// The main job's sizes: nx = 16 (N = 432), all four schemes, adaptive h, runs to 4 t_sc.
pub fn standard() -> Config {
    Config {
        nx: 16,
        schemes: InterfaceScheme::ALL.to_vec(),
        h: HChoice::Adaptive,
        t_end: 4.0,
        small: Some(0.1),
    }
}

/// The test's sizes: nx = 12 (N = 216; too narrow a box for I02's Gaussian at √2 h), the two
/// standard-SPH forms.
pub fn small() -> Config {
    Config {
        nx: 12,
        schemes: vec![InterfaceScheme::SphEq10, InterfaceScheme::Sph],
        h: HChoice::Adaptive,
        t_end: 4.0,
        small: None,
    }
}

/// The scene of Fig. 2 at `nx` with amplitude `amplitude` (κ = 2).
pub fn scene(nx: usize, eta: f64, amplitude: f64) -> Result<Scene<f64, 2>> {
    Ok(Damping {
        amplitude,
        ..Damping::cin10()
    }
    .scene::<f64>(nx, eta)?)
}

/// The seed s = x_pert − x₀ (Eqs. 19–20 at A = 0.01π), interleaved (x₀, y₀, x₁, …).
pub fn seed(nx: usize, eta: f64) -> Result<Vec<f64>> {
    let flat = scene(nx, eta, 0.0)?;
    let pert = scene(nx, eta, Damping::cin10().amplitude)?;
    let mut s = Vec::with_capacity(2 * flat.particles.len());
    for (a, b) in pert.particles.x.iter().zip(&flat.particles.x) {
        s.push(a[0] - b[0]);
        s.push(a[1] - b[1]);
    }
    Ok(s)
}

/// The linearised Fig. 2 amplitude g (2N entries): δA = g·δx, A as [`crate::fig2`] measures
/// it (the cos κx coefficient of the two rows next to y = 0, averaged).
pub fn amplitude_functional(nx: usize) -> Vec<f64> {
    let lay = Damping::cin10().layout(nx);
    let flat = lay.positions(-Damping::L, PI, Damping::L);
    let kappa = Damping::cin10().kappa;
    let mut g = vec![0.0; 2 * flat.len()];
    // Upper layer first (rows outward), so row 0 of each layer is its first `cols` particles.
    for (start, cols) in [(0, lay.a), (lay.a * lay.b, lay.c)] {
        for i in start..start + cols {
            g[2 * i + 1] = (kappa * flat[i].0[0]).cos() / cols as f64;
        }
    }
    g
}

/// The assembled Jacobian of the flat two-layer equilibrium.
#[derive(Clone, Debug)]
pub struct InterfaceJacobian {
    /// ∂a_(i,a)/∂x_(j,b) at row 2i + a, column 2j + b.
    pub j: Mat<f64>,
    /// max |a| at the equilibrium in units of P/(ρ_u Δy_u).
    pub a_rest: f64,
    /// max |J − Jᵀ| / max |J|.
    pub asymmetry: f64,
}

/// J of `scheme` at the equilibrium `scene` by central differences with step `step`
/// (absolute); `scale` is the unit of the residual force.
pub fn jacobian<S: ForceScheme<f64, 2>>(
    scheme: S,
    scene: Scene<f64, 2>,
    step: f64,
    scale: f64,
) -> Result<InterfaceJacobian> {
    let (mut sim, a_max) =
        spectrum::evaluated_at_rest(scheme, scene.domain, scene.eos, scene.particles)?;
    // Every evaluation starts from the equilibrium's h (adaptive h re-converges).
    let j = spectrum::difference_jacobian(&mut sim, step)?;
    Ok(InterfaceJacobian {
        asymmetry: spectrum::asymmetry(&j),
        j,
        a_rest: a_max / scale,
    })
}

/// The Jacobian of `scheme` on the flat Fig. 2 equilibrium at `nx` with smoothing lengths `h`.
pub fn scheme_jacobian(
    scheme: InterfaceScheme,
    nx: usize,
    h: HChoice,
) -> Result<InterfaceJacobian> {
    let eta = scheme.eta()?;
    let lay = Damping::cin10().layout(nx);
    let dy = Damping::L / lay.b as f64;
    // P/(ρ_u Δy_u), the unit of the residual force.
    let scale = Damping::pressure() / (Damping::RHO_UPPER * dy);
    let adaptive = HMode::Adaptive {
        eta,
        tol: H_TOL,
        max_iter: 50,
    };
    let sc = scene(nx, eta, 0.0)?;
    let step = STEP * dy;
    match scheme {
        InterfaceScheme::SphEq10 => with_h(
            |m| {
                let mut s = StandardSph::eq10(CubicSpline, eta);
                s.h_mode = m;
                s
            },
            h,
            adaptive,
            sc,
            step,
            scale,
        ),
        InterfaceScheme::Sph => with_h(
            |m| {
                let mut s = StandardSph::new(CubicSpline, eta);
                s.h_mode = m;
                s
            },
            h,
            adaptive,
            sc,
            step,
            scale,
        ),
        InterfaceScheme::Cw03 => with_h(
            |m| {
                let mut s = Gsph::cw03(CubicSpline, Exact::default(), eta);
                s.h_mode = m;
                s
            },
            h,
            adaptive,
            sc,
            step,
            scale,
        ),
        InterfaceScheme::Gsph1Linear => with_h(
            |m| {
                let mut s = Gsph::i02(Gaussian, Linear, Exact::default(), Order::First, eta);
                s.h_mode = m;
                s
            },
            h,
            adaptive,
            sc,
            step,
            scale,
        ),
    }
}

/// [`jacobian`] of the scheme `make(mode)`: adaptive, or fixed at the h the adaptive scheme
/// converges to at the equilibrium.
fn with_h<S: ForceScheme<f64, 2>>(
    make: impl Fn(HMode) -> S,
    h: HChoice,
    adaptive: HMode,
    mut sc: Scene<f64, 2>,
    step: f64,
    scale: f64,
) -> Result<InterfaceJacobian> {
    match h {
        HChoice::Adaptive => jacobian(make(adaptive), sc, step, scale),
        HChoice::Fixed => {
            let mut sim = Simulation::new(
                make(adaptive),
                sc.domain,
                sc.eos,
                sc.particles.clone(),
                RunConfig {
                    sort_every: 0,
                    skin: 0.0,
                    ..RunConfig::default()
                },
            )?;
            sim.refresh()?;
            sc.particles.h.copy_from_slice(&sim.particles().h);
            let eta = adaptive.eta();
            jacobian(make(HMode::Fixed { eta }), sc, step, scale)
        }
    }
}

/// One mode (or cluster of near-degenerate modes) of the seed's expansion.
#[derive(Clone, Copy, Debug)]
pub struct SeedMode {
    /// ω² (Re) in units of 1/t_sc².
    pub omega2: f64,
    /// Amplitude weight Re Σ w_k over the cluster.
    pub weight: f64,
    /// Number of eigenvalues in the cluster.
    pub size: usize,
    /// The seed's component in the cluster, |Σ_k c_k v_k| / |s|: its share of the seed's
    /// norm (the components of non-orthogonal modes need not add up to 1).
    pub norm_fraction: f64,
}

/// The expansion of the seed in the eigenvectors of J: ω²_k (1/t_sc²) and amplitude weights.
#[derive(Clone, Debug)]
pub struct SeedExpansion {
    pub omega2: Vec<c64>,
    /// w_k = c_k (g·v_k)/(g·s).
    pub weights: Vec<c64>,
    /// |V c − s| / |s|: the accuracy of the dual-basis coefficients.
    pub residual: f64,
    /// The eigenvectors V (columns) and the coefficients c.
    vectors: Mat<c64>,
    coefficients: Vec<c64>,
    seed_norm: f64,
}

/// The eigen-decomposition of J and the seed's coefficients in it; ω² in units of 1/t_sc².
pub fn expand(jac: &InterfaceJacobian, s: &[f64], g: &[f64]) -> Result<SeedExpansion> {
    let n = s.len();
    let eig = jac.j.eigen().map_err(Error::Eigen)?;
    let u = eig.U();
    let lam = eig.S();
    let t2 = Damping::T_SC * Damping::T_SC;
    let omega2: Vec<c64> = (0..n).map(|k| -lam[k] * t2).collect();
    let rhs = Mat::<c64>::from_fn(n, 1, |r, _| c64::new(s[r], 0.0));
    let c = u.partial_piv_lu().solve(&rhs);
    let mut res = 0.0f64;
    for r in 0..n {
        let mut acc = c64::new(0.0, 0.0);
        for k in 0..n {
            acc += u[(r, k)] * c[(k, 0)];
        }
        res += (acc - rhs[(r, 0)]).norm_sqr();
    }
    let s_norm = s.iter().map(|v| v * v).sum::<f64>().sqrt();
    let gs: f64 = g.iter().zip(s).map(|(a, b)| a * b).sum();
    let weights = (0..n)
        .map(|k| {
            let gv: c64 = (0..n).map(|r| u[(r, k)] * g[r]).sum();
            c[(k, 0)] * gv / gs
        })
        .collect();
    Ok(SeedExpansion {
        omega2,
        weights,
        residual: res.sqrt() / s_norm,
        vectors: u.to_owned(),
        coefficients: (0..n).map(|k| c[(k, 0)]).collect(),
        seed_norm: s_norm,
    })
}

impl SeedExpansion {
    fn radius(&self) -> f64 {
        self.omega2.iter().map(|z| z.norm()).fold(0.0, f64::max)
    }

    /// Whether mode k is an oscillation: ω² real (to [`REAL_TOL`]) and positive.
    pub fn stable(&self, k: usize) -> bool {
        let z = self.omega2[k];
        z.re > 0.0 && z.im.abs() <= REAL_TOL * self.radius()
    }

    /// The oscillating modes ([`SeedExpansion::stable`]) clustered by ω² (within [`CLUSTER`]
    /// of the spectral radius), sorted by |weight| descending; ω² of a cluster is its
    /// weight-averaged value.
    pub fn clusters(&self) -> Vec<SeedMode> {
        let radius = self.radius();
        let mut idx: Vec<usize> = (0..self.omega2.len()).filter(|&k| self.stable(k)).collect();
        idx.sort_by(|&a, &b| self.omega2[a].re.total_cmp(&self.omega2[b].re));
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut last = f64::NEG_INFINITY;
        for k in idx {
            let w2 = self.omega2[k].re;
            match groups.last_mut() {
                Some(g) if w2 - last <= CLUSTER * radius => g.push(k),
                _ => groups.push(vec![k]),
            }
            last = w2;
        }
        let mut modes: Vec<SeedMode> = groups
            .iter()
            .map(|g| {
                let w: f64 = g.iter().map(|&k| self.weights[k].re).sum();
                let w2w: f64 = g
                    .iter()
                    .map(|&k| self.weights[k].re * self.omega2[k].re)
                    .sum();
                SeedMode {
                    omega2: if w != 0.0 {
                        w2w / w
                    } else {
                        self.omega2[g[0]].re
                    },
                    weight: w,
                    size: g.len(),
                    norm_fraction: self.component_norm(g) / self.seed_norm,
                }
            })
            .collect();
        modes.sort_by(|a, b| b.weight.abs().total_cmp(&a.weight.abs()));
        modes
    }

    /// |Σ_{k ∈ group} c_k v_k|.
    fn component_norm(&self, group: &[usize]) -> f64 {
        (0..self.vectors.nrows())
            .map(|r| {
                group
                    .iter()
                    .map(|&k| self.coefficients[k] * self.vectors[(r, k)])
                    .sum::<c64>()
                    .norm_sqr()
            })
            .sum::<f64>()
            .sqrt()
    }

    /// Σ |w_k| over the modes that do not oscillate (Re ω² ≤ 0 or complex ω²).
    pub fn unstable_weight(&self) -> f64 {
        (0..self.omega2.len())
            .filter(|&k| !self.stable(k))
            .map(|k| self.weights[k].norm())
            .sum()
    }

    /// Σ_k |w_k| (1 if every weight is positive; large when the seed is a cancelling sum of
    /// non-orthogonal modes).
    pub fn abs_weight(&self) -> f64 {
        self.weights.iter().map(|w| w.norm()).sum()
    }

    /// The oscillating part of the linear prediction, Re Σ w_k cos(ω_k t) over the modes of
    /// [`SeedExpansion::stable`], at t in t_sc.
    pub fn prediction(&self, t: f64) -> f64 {
        (0..self.omega2.len())
            .filter(|&k| self.stable(k))
            .map(|k| self.weights[k].re * (self.omega2[k].re.sqrt() * t).cos())
            .sum()
    }

    /// The first zero of [`SeedExpansion::prediction`] before `t_end` (t_sc), +∞ if none.
    pub fn first_zero(&self, t_end: f64) -> f64 {
        let steps = (t_end * SAMPLES_PER_TSC as f64).ceil() as usize;
        let dt = t_end / steps as f64;
        let mut prev = self.prediction(0.0);
        for k in 1..=steps {
            let t = k as f64 * dt;
            let cur = self.prediction(t);
            if cur < 0.0 {
                return t - dt + dt * prev / (prev - cur);
            }
            prev = cur;
        }
        f64::INFINITY
    }
}

/// First zero of A₀ cos ωt, π/(2ω), for ω² in 1/t_sc² (+∞ for ω² ≤ 0).
pub fn quarter_period(omega2: f64) -> f64 {
    if omega2 > 0.0 {
        0.5 * PI / omega2.sqrt()
    } else {
        f64::INFINITY
    }
}

/// The Fig. 2 amplitude ratio of `spec` at `nx` with amplitude `amplitude` (κ = 2), run to
/// `t_end` (t_sc) or to its first zero crossing if `stop_at_zero`: the samples (t/t_sc, ratio)
/// after every step. The metric is Fig. 2's (the cos κx coefficient of the two rows next to
/// y = 0, row means removed, averaged), by tag.
pub fn measured_curve(
    spec: &str,
    nx: usize,
    amplitude: f64,
    t_end: f64,
    stop_at_zero: bool,
) -> Result<Vec<(f64, f64)>> {
    let spec = crate::variants::parse(spec)?;
    let sc = scene(nx, spec.eta(2), amplitude)?;
    let lay = Damping::cin10().layout(nx);
    let kappa = Damping::cin10().kappa;
    let rows = [(0u32, lay.a as u32), ((lay.a * lay.b) as u32, lay.c as u32)];
    let amp = |p: &gsph::Particles<f64, 2>| -> f64 {
        let mut sum_y = [0.0f64; 2];
        let mut coef = [0.0f64; 2];
        let mut cs = [0.0f64; 2];
        for i in 0..p.len() {
            let t = p.tag[i];
            for (l, &(start, cols)) in rows.iter().enumerate() {
                if t >= start && t < start + cols {
                    let c = (kappa * p.x[i][0]).cos();
                    sum_y[l] += p.x[i][1];
                    coef[l] += p.x[i][1] * c;
                    cs[l] += c;
                }
            }
        }
        // Σ (y − ȳ) cos κx = Σ y cos κx − ȳ Σ cos κx.
        (0..2)
            .map(|l| {
                let n = rows[l].1 as f64;
                (coef[l] - sum_y[l] / n * cs[l]) / n
            })
            .sum::<f64>()
    };
    let mut sim = spec.simulation(sc, RunConfig::default())?;
    let a0 = amp(sim.particles());
    let mut out = vec![(0.0, 1.0)];
    sim.run_until(t_end * Damping::T_SC, &mut |s| {
        let r = amp(s.particles()) / a0;
        out.push((s.time() / Damping::T_SC, r));
        !(stop_at_zero && r < 0.0)
    })?;
    Ok(out)
}

/// The first zero crossing (interpolated) of a sampled ratio, +∞ if none.
pub fn first_zero(curve: &[(f64, f64)]) -> f64 {
    curve
        .windows(2)
        .find(|w| w[1].1 < 0.0)
        .map_or(f64::INFINITY, |w| {
            let ((t0, r0), (t1, r1)) = (w[0], w[1]);
            t0 + (t1 - t0) * r0 / (r0 - r1)
        })
}

/// The first zero crossing of the Fig. 2 amplitude of `spec` at `nx` with amplitude
/// `amplitude` before `t_end` (t_sc), +∞ if none ([`measured_curve`]).
pub fn measured_first_zero(spec: &str, nx: usize, amplitude: f64, t_end: f64) -> Result<f64> {
    Ok(first_zero(&measured_curve(
        spec, nx, amplitude, t_end, true,
    )?))
}

/// The linear motion δẍ = J δx from δx(0) = `s` at rest, by leapfrog with `steps` steps per
/// t_sc to `t_end` (t_sc): the samples (t/t_sc, g·δx / g·s).
pub fn linear_response(
    jac: &InterfaceJacobian,
    s: &[f64],
    g: &[f64],
    steps: usize,
    t_end: f64,
) -> Vec<(f64, f64)> {
    let n = s.len();
    // Time in t_sc: d²x/dτ² = t_sc² J x.
    let t2 = Damping::T_SC * Damping::T_SC;
    let dt = 1.0 / steps as f64;
    let total = (t_end * steps as f64).round() as usize;
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let gs = dot(g, s);
    let accel = |x: &[f64]| -> Vec<f64> {
        let col = Mat::<f64>::from_fn(n, 1, |r, _| x[r]);
        let a = &jac.j * &col;
        (0..n).map(|r| a[(r, 0)] * t2).collect()
    };
    let mut x = s.to_vec();
    let mut v = vec![0.0; n];
    let mut a = accel(&x);
    let mut out = vec![(0.0, 1.0)];
    for k in 1..=total {
        for i in 0..n {
            v[i] += 0.5 * dt * a[i];
            x[i] += dt * v[i];
        }
        a = accel(&x);
        for i in 0..n {
            v[i] += 0.5 * dt * a[i];
        }
        out.push((k as f64 / steps as f64, dot(g, &x) / gs));
    }
    out
}

/// The interface mode of one scheme.
#[derive(Clone, Debug)]
pub struct InterfaceMode {
    pub scheme: InterfaceScheme,
    pub h: HChoice,
    /// Particles.
    pub n: usize,
    /// max |a| at the equilibrium, P/(ρ_u Δy_u).
    pub a_rest: f64,
    pub asymmetry: f64,
    /// |V c − s|/|s| of the dual-basis coefficients.
    pub residual: f64,
    /// −(s·J s)/(s·s) (1/t_sc²).
    pub omega2_rayleigh: f64,
    /// −(g·J s)/(g·s) = Σ w_k ω²_k = −Ä(0)/A(0) (1/t_sc²).
    pub omega2_mean: f64,
    /// The oscillating cluster of largest amplitude weight: the interface mode.
    pub dominant: SeedMode,
    /// The runner-up oscillating cluster.
    pub second: Option<SeedMode>,
    /// Σ |w_k| over the modes that do not oscillate.
    pub unstable_weight: f64,
    /// Σ |w_k| over all modes.
    pub abs_weight: f64,
    /// Most negative Re ω² of the spectrum (1/t_sc²).
    pub min_omega2: f64,
    /// π/(2ω) of the dominant cluster (t_sc).
    pub t0_mode: f64,
    /// First zero of the oscillating part Σ_stable w_k cos ω_k t (t_sc).
    pub t0_stable: f64,
    /// First zero of the whole linear motion (leapfrog, every mode) before `t_end` (t_sc).
    pub t0_linear: f64,
    /// Measured first zero crossing of the Fig. 2 amplitude at A = 0.01π (t_sc).
    pub t0_measured: f64,
    /// The same at the smaller amplitude of [`Config::small`].
    pub t0_measured_small: Option<f64>,
}

/// The interface mode of `scheme` at the sizes of `config`.
pub fn interface_mode(scheme: InterfaceScheme, config: &Config) -> Result<InterfaceMode> {
    let nx = config.nx;
    let eta = scheme.eta()?;
    let jac = scheme_jacobian(scheme, nx, config.h)?;
    let s = seed(nx, eta)?;
    let g = amplitude_functional(nx);
    let n = s.len();
    let t2 = Damping::T_SC * Damping::T_SC;
    let col = Mat::<f64>::from_fn(n, 1, |r, _| s[r]);
    let js = &jac.j * &col;
    let js: Vec<f64> = (0..n).map(|r| js[(r, 0)]).collect();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let omega2_rayleigh = -dot(&s, &js) / dot(&s, &s) * t2;
    let omega2_mean = -dot(&g, &js) / dot(&g, &s) * t2;
    let exp = expand(&jac, &s, &g)?;
    let clusters = exp.clusters();
    let dominant = clusters.first().copied().unwrap_or(SeedMode {
        omega2: f64::NAN,
        weight: 0.0,
        size: 0,
        norm_fraction: 0.0,
    });
    let linear = linear_response(&jac, &s, &g, LINEAR_STEPS, config.t_end);
    let amplitude = Damping::cin10().amplitude;
    let t0_measured =
        crate::fig2::run_damping(&crate::variants::parse(scheme.spec())?, nx, config.t_end)?
            .first_zero();
    let t0_measured_small = match config.small {
        Some(f) => Some(measured_first_zero(
            scheme.spec(),
            nx,
            f * amplitude,
            config.t_end,
        )?),
        None => None,
    };
    Ok(InterfaceMode {
        scheme,
        h: config.h,
        n: n / 2,
        a_rest: jac.a_rest,
        asymmetry: jac.asymmetry,
        residual: exp.residual,
        omega2_rayleigh,
        omega2_mean,
        dominant,
        second: clusters.get(1).copied(),
        unstable_weight: exp.unstable_weight(),
        abs_weight: exp.abs_weight(),
        min_omega2: exp
            .omega2
            .iter()
            .map(|z| z.re)
            .fold(f64::INFINITY, f64::min),
        t0_mode: quarter_period(dominant.omega2),
        t0_stable: exp.first_zero(config.t_end),
        t0_linear: first_zero(&linear),
        t0_measured,
        t0_measured_small,
    })
}

/// The interface modes of the schemes of `config`.
pub fn compute(config: &Config) -> Result<Vec<InterfaceMode>> {
    config
        .schemes
        .iter()
        .map(|&s| interface_mode(s, config))
        .collect()
}

/// The rows of the results: everything reported (the linear prediction does not describe the
/// Fig. 2 curve well enough for a tolerance to be derived, see the module documentation),
/// except the accuracy of the seed's decomposition.
pub fn rows(config: &Config, results: &[InterfaceMode]) -> Vec<Row> {
    let mut out = Vec::new();
    for m in results {
        let name = format!("{}/{}/fig2-flat", m.scheme.spec(), m.h.name());
        let tag = format!("nx={}, N={}", config.nx, m.n);
        out.push(Row::new(
            CHECK,
            &name,
            format!("the seed's eigen-decomposition is accurate ({tag})"),
            "|V c - s| / |s|",
            m.residual,
            Cmp::Below(RESIDUAL_TOL),
        ));
        let mut row = |claim: String, metric: &str, value: f64| {
            out.push(Row::new(CHECK, &name, claim, metric, value, Cmp::Info));
        };
        row(
            format!("residual force of the flat two-layer state ({tag})"),
            "max |a| rho_u dy_u / P at rest",
            m.a_rest,
        );
        row(
            format!("Jacobian asymmetry ({tag})"),
            "max |J - J^T| / max |J|",
            m.asymmetry,
        );
        row(
            format!("seed's Rayleigh quotient ({tag})"),
            "-(s.J s)/(s.s) t_sc^2",
            m.omega2_rayleigh,
        );
        row(
            format!("amplitude-weighted mean w2 = -A''(0)/A(0) ({tag})"),
            "-(g.J s)/(g.s) t_sc^2",
            m.omega2_mean,
        );
        row(
            format!(
                "interface mode: the oscillating mode of largest amplitude weight ({} eigenvalues; {tag})",
                m.dominant.size
            ),
            "w2 t_sc^2",
            m.dominant.omega2,
        );
        row(
            format!("its weight in the linear amplitude (sum of all weights = 1; {tag})"),
            "w_k summed over the cluster",
            m.dominant.weight,
        );
        row(
            format!("its share of the seed's norm ({tag})"),
            "|sum c_k v_k| / |s| over the cluster",
            m.dominant.norm_fraction,
        );
        if let Some(s) = m.second {
            row(
                format!(
                    "runner-up oscillating mode, w2 t_sc^2 = {:.4} ({tag})",
                    s.omega2
                ),
                "w_k summed over the cluster",
                s.weight,
            );
        }
        row(
            format!(
                "seed weight on non-oscillating modes, most negative w2 t_sc^2 {:.3e} ({tag})",
                m.min_omega2
            ),
            "sum |w_k| over Re w2 <= 0 or complex w2",
            m.unstable_weight,
        );
        row(
            format!("conditioning of the expansion ({tag})"),
            "sum |w_k| over all modes",
            m.abs_weight,
        );
        row(
            format!("predicted first zero of A0 cos(w t), interface mode ({tag})"),
            "t0 / t_sc = pi/(2 w)",
            m.t0_mode,
        );
        row(
            format!("predicted first zero of the oscillating modes' sum ({tag})"),
            "t0 / t_sc",
            m.t0_stable,
        );
        row(
            format!("predicted first zero of the whole linear motion, every mode ({tag})"),
            "t0 / t_sc (inf: none before the end)",
            m.t0_linear,
        );
        row(
            format!("measured first zero crossing of the Fig. 2 amplitude, A = 0.01 pi ({tag})"),
            "first zero crossing (t/t_sc)",
            m.t0_measured,
        );
        if let (Some(t), Some(f)) = (m.t0_measured_small, config.small) {
            row(
                format!("measured first zero crossing at A = {f} x 0.01 pi ({tag})"),
                "first zero crossing (t/t_sc)",
                t,
            );
        }
    }
    out
}

/// The check: computes and returns the rows.
pub fn check(config: &Config) -> Result<Vec<Row>> {
    Ok(rows(config, &compute(config)?))
}
