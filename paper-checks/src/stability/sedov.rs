//! A 2-D Sedov-Taylor blast against its self-similar radius.
//!
//! # The self-similar solution
//!
//! Energy E released at a point (a line, in 2-D: E per unit length) in a uniform gas of density
//! ρ0 and negligible pressure drives a strong shock whose radius can depend only on E, ρ0 and t
//! (Sedov 1959; Taylor 1950; Landau & Lifshitz, Fluid Mechanics §106). In ν dimensions
//! (ν = 1, 2, 3: planar, cylindrical, spherical)
//!
//! R(t) = ξ0 (E t² / ρ0)^{1/(ν+2)},   E = α ρ0 R^{ν+2} / t²,   ξ0 = α^{−1/(ν+2)},
//!
//! so in 2-D R ∝ t^{1/2}. With ξ = r/R, Ṙ = δ R/t (δ = 2/(ν+2)) and u = Ṙ U(ξ), ρ = ρ0 G(ξ),
//! p = ρ0 Ṙ² P(ξ), the Euler equations (mass, momentum, entropy p ρ^{−γ} along a path) become
//!
//! (U − ξ) G' + G U' = −(ν − 1) G U / ξ,
//! (U − ξ) U' + P'/G = −((δ − 1)/δ) U,
//! (U − ξ) (P'/P − γ G'/G) = −2 (δ − 1)/δ,
//!
//! with the strong-shock (Rankine-Hugoniot) values at ξ = 1: G = (γ+1)/(γ−1), U = P = 2/(γ+1).
//! [`sedov_alpha`] integrates them inward (classical RK4 in ln ξ, [`ODE_STEPS`] steps from ξ = 1
//! to [`XI_MIN`]) together with the energy integral
//!
//! α = σ_ν δ² ∫_0^1 (½ G U² + P/(γ − 1)) ξ^{ν−1} dξ,   σ_ν = 2, 2π, 4π,
//!
//! (E = σ_ν ∫ (½ρu² + p/(γ−1)) r^{ν−1} dr over the blast; planar E counts both half-spaces), the
//! part of the integral inside [`XI_MIN`] taken as its pressure term at [`XI_MIN`] (the density
//! vanishes at the centre and the pressure tends to a constant). Validated in the tests against
//! Kamm & Timmes (2007, "On efficient generation of numerically robust Sedov solutions",
//! LA-UR-07-2849, §4.1): at γ = 1.4 and ρ0 = 1 their energies E = 0.0673185 (planar, one
//! half-space), 0.311357 (cylindrical) and 0.851072 (spherical) put the shock at r = 0.5, 0.75
//! and 1.0 at t = 1; and against ξ0 = 1.15167 of the spherical γ = 5/3 blast. Here, γ = 5/3 and
//! ν = 2: α = 0.56428, ξ0 = 1.15379. The density at the front is (γ+1)/(γ−1) ρ0 = 4 ρ0.
//!
//! # The scene ([`scene`])
//!
//! The periodic box [−½, ½]² filled with an n × n cell-centred lattice
//! ([`gsph::scene::lattice()`], spacing Δx = 1/n, mass ρ0 Δx² each, ρ0 = 1, h = η Δx with the
//! scheme's η), gas at rest, γ = 5/3, ambient pressure [`P_AMBIENT`] = 10⁻⁵ ρ0 (in the units
//! E = ρ0 = 1, i.e. c0 = 4 × 10⁻³ against a front speed Ṙ = R/(2t) ≈ 1.9 at t_end: Mach ≈ 470, and
//! P_AMBIENT/(ρ0 Ṙ²) < 10⁻⁵ is the error of the strong-shock limit). The blast energy
//! E = [`E_BLAST`] = 1 is added as internal energy with weights W_M4(|x_i|, h_b),
//! h_b = [`DEPOSIT_H`] Δx (the 32 particles within 3Δx of the centre), normalised so that
//! Σ m_i Δu_i = E. [`T_END`] puts the self-similar front at 0.35, 0.15 inside the box's edge, so
//! the periodic images never meet the shock.
//!
//! # Measured ([`measure`])
//!
//! The azimuthal mean density ρ̄(r) in annuli of width Δx about the centre (the mean of the
//! particle densities in each annulus: equal masses, so the mass-weighted mean). The shock
//! radius is the front's half height: the radius outside the profile's maximum where ρ̄ falls
//! to (ρ̄_max + ρ0)/2 (linear between annulus centres). A discontinuity smeared symmetrically by
//! the kernel keeps its half height at the discontinuity, where the maximum of a smeared spike
//! moves inward by about a kernel width; so the half height tracks R, and the radius of the
//! maximum (parabola through the three annuli about it) is reported beside it. Also reported:
//! the largest particle density over 4ρ0 (SPH smears the spike at the front, so it stays below
//! 1) and the total energy's drift.
//!
//! Asserted for each scheme, with the ambient smoothing length h0 = η Δx:
//! - the run reaches [`T_END`] (a run that stops with a typed [`gsph::Error`], e.g. a
//!   non-positive energy at the centre, fails this row with the error named);
//! - |R_½ − R| ≤ 2 h0 at [`T_END`]: the viscosity or the Riemann solver spreads a shock over the
//!   kernel's support, 2h for M4 (the Gaussian exp(−r²/h²) holds 98 % of its weight within 2h in
//!   2-D), so a front moving at the right speed lies within one support of R;
//! - the exponent of a least-squares fit ln R_½ = a + b ln t over [`SAMPLE_FRACTIONS`] (R from
//!   0.4 to 1 of the final radius) within the band that an offset R_½ = R + d, |d| ≤ 2 h0, gives
//!   between the first and the last sample: ln((R_last + d)/(R_first + d)) / ln(t_last/t_first),
//!   ½ at d = 0.

use std::time::Instant;

use gsph::kernel::{CubicSpline, Kernel};
use gsph::nalgebra::SVector;
use gsph::select::SchemeSpec;
use gsph::{Boundary, Domain, IdealGas, ParticleInit, Particles, RunConfig, Scene};
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::report::{Cmp, Row};

/// The check's name in the rows.
pub const CHECK: &str = "stability";

/// Adiabatic index of the blast.
pub const GAMMA: f64 = 5.0 / 3.0;

/// Ambient density.
pub const RHO0: f64 = 1.0;

/// Ambient pressure (see the module documentation).
pub const P_AMBIENT: f64 = 1e-5;

/// Blast energy (per unit length of the 2-D plane).
pub const E_BLAST: f64 = 1.0;

/// Half width of the periodic box [−½, ½]².
pub const HALF_WIDTH: f64 = 0.5;

/// Smoothing length of the M4 weights of the energy deposit, in units of Δx (support 3Δx).
pub const DEPOSIT_H: f64 = 1.5;

/// End time: the self-similar front at 0.35 (ξ0 (E t²/ρ0)^{1/4} = 0.35).
pub const T_END: f64 = 0.092;

/// Sample times t_k = T_END f_k²: the self-similar radius at f_k of its final value.
pub const SAMPLE_FRACTIONS: [f64; 7] = [0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];

/// The radius tolerance in units of the ambient h0 = η Δx (module documentation).
pub const RADIUS_TOL_H: f64 = 2.0;

/// A run that has not reached its end time after this many steps is stopped and reported: the
/// blasts here take hundreds to a few thousand steps.
pub const MAX_STEPS: u64 = 100_000;

/// Inner end of the similarity integration.
pub const XI_MIN: f64 = 1e-3;

/// RK4 steps in ln ξ from 1 to [`XI_MIN`].
pub const ODE_STEPS: usize = 4000;

/// The right-hand side of the similarity equations in s = ln ξ: d(G, U, P, I)/ds, I the energy
/// integral ∫ (½GU² + P/(γ−1)) ξ^{ν−1} dξ.
fn similarity_rhs(xi: f64, y: [f64; 4], gamma: f64, nu: f64) -> [f64; 4] {
    let [g, u, p, _] = y;
    let delta = 2.0 / (nu + 2.0);
    let k = (delta - 1.0) / delta;
    let w = u - xi;
    // A (G', U', P') = b, solved by Cramer's rule.
    let a = [[w, g, 0.0], [0.0, w, 1.0 / g], [-gamma * w / g, 0.0, w / p]];
    let b = [-(nu - 1.0) * g * u / xi, -k * u, -2.0 * k];
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&a);
    let mut out = [0.0; 4];
    for (col, o) in out.iter_mut().take(3).enumerate() {
        let mut m = a;
        for (row, bi) in b.iter().enumerate() {
            m[row][col] = *bi;
        }
        *o = det(&m) / d * xi;
    }
    out[3] = (0.5 * g * u * u + p / (gamma - 1.0)) * xi.powf(nu - 1.0) * xi;
    out
}

/// The energy constant α of the module documentation, E = α ρ0 R^{ν+2}/t², from `steps` RK4
/// steps in ln ξ.
pub fn sedov_alpha_steps(gamma: f64, nu: u32, steps: usize) -> Result<f64> {
    let valid = gamma > 1.0 && gamma.is_finite() && (1..=3).contains(&nu) && steps > 0;
    if !valid {
        return Err(Error::Usage(format!(
            "Sedov constant needs γ > 1, ν in 1..=3 and steps > 0 (γ = {gamma}, ν = {nu}, steps = {steps})"
        )));
    }
    let nuf = f64::from(nu);
    let mut y = [
        (gamma + 1.0) / (gamma - 1.0),
        2.0 / (gamma + 1.0),
        2.0 / (gamma + 1.0),
        0.0,
    ];
    let ds = XI_MIN.ln() / steps as f64;
    let axpy = |y: [f64; 4], k: [f64; 4], c: f64| std::array::from_fn(|i| y[i] + c * k[i]);
    for i in 0..steps {
        let s = i as f64 * ds;
        let f = |s: f64, y| similarity_rhs(s.exp(), y, gamma, nuf);
        let k1 = f(s, y);
        let k2 = f(s + 0.5 * ds, axpy(y, k1, 0.5 * ds));
        let k3 = f(s + 0.5 * ds, axpy(y, k2, 0.5 * ds));
        let k4 = f(s + ds, axpy(y, k3, ds));
        y = std::array::from_fn(|j| y[j] + ds / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
    }
    // y[3] is ∫_1^{ξ_min}, negative; the centre's part is the pressure term at ξ_min.
    let integral = -y[3] + y[2] / (gamma - 1.0) * XI_MIN.powf(nuf) / nuf;
    let sigma = match nu {
        1 => 2.0,
        2 => 2.0 * std::f64::consts::PI,
        _ => 4.0 * std::f64::consts::PI,
    };
    let delta = 2.0 / (nuf + 2.0);
    let alpha = sigma * delta * delta * integral;
    if !alpha.is_finite() || alpha <= 0.0 {
        return Err(Error::Usage(format!(
            "Sedov integration failed at γ = {gamma}, ν = {nu}: α = {alpha}"
        )));
    }
    Ok(alpha)
}

/// α of [`sedov_alpha_steps`] with [`ODE_STEPS`].
pub fn sedov_alpha(gamma: f64, nu: u32) -> Result<f64> {
    sedov_alpha_steps(gamma, nu, ODE_STEPS)
}

/// ξ0 = α^{−1/(ν+2)}: R(t) = ξ0 (E t²/ρ0)^{1/(ν+2)}.
pub fn xi0(gamma: f64, nu: u32) -> Result<f64> {
    Ok(sedov_alpha(gamma, nu)?.powf(-1.0 / (f64::from(nu) + 2.0)))
}

/// The self-similar radius of the 2-D blast of the module at `t`.
pub fn self_similar_radius(xi0: f64, t: f64) -> f64 {
    xi0 * (E_BLAST * t * t / RHO0).powf(0.25)
}

/// The blast scene of the module documentation: `n × n` particles, h = `eta` Δx.
pub fn scene(n: usize, eta: f64) -> Result<Scene<f64, 2>> {
    if n < 8 || !n.is_multiple_of(2) {
        return Err(Error::Usage(format!(
            "the Sedov lattice needs an even n >= 8 (n = {n})"
        )));
    }
    let lo = SVector::<f64, 2>::repeat(-HALF_WIDTH);
    let hi = SVector::<f64, 2>::repeat(HALF_WIDTH);
    let x = gsph::scene::lattice(lo, hi, [n, n]);
    let dx = 2.0 * HALF_WIDTH / n as f64;
    let m = RHO0 * dx * dx;
    let u_amb = P_AMBIENT / ((GAMMA - 1.0) * RHO0);
    let w: Vec<f64> = x
        .iter()
        .map(|p| Kernel::<f64>::f(&CubicSpline, p.norm() / (DEPOSIT_H * dx), 2))
        .collect();
    let total: f64 = w.iter().sum();
    let u = w
        .iter()
        .map(|wi| u_amb + E_BLAST * wi / (m * total))
        .collect();
    let count = x.len();
    let particles = Particles::new(ParticleInit {
        v: vec![SVector::zeros(); count],
        m: vec![m; count],
        h: vec![eta * dx; count],
        u,
        x,
    })?;
    Ok(Scene {
        domain: Domain::uniform(lo, hi, Boundary::Periodic)?,
        eos: IdealGas::new(GAMMA)?,
        particles,
    })
}

/// The measures of one instant (module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    /// Self-similar radius ξ0 (E t²/ρ0)^{1/4}.
    pub r_self_similar: f64,
    /// Half height of the front of ρ̄(r).
    pub r_half: f64,
    /// Radius of the maximum of ρ̄(r).
    pub r_peak: f64,
    /// max ρ̄(r) / ρ0.
    pub rho_bin_max: f64,
    /// Largest particle density / ρ0.
    pub rho_max: f64,
}

/// Measures `particles` at `t` with annuli of width `dx` (module documentation).
pub fn measure(particles: &Particles<f64, 2>, t: f64, dx: f64, xi0: f64) -> Sample {
    let bins = (HALF_WIDTH / dx).floor() as usize;
    let mut sum = vec![0.0; bins];
    let mut count = vec![0usize; bins];
    for (x, rho) in particles.x.iter().zip(&particles.rho) {
        let k = (x.norm() / dx).floor() as usize;
        if k < bins {
            sum[k] += rho;
            count[k] += 1;
        }
    }
    let mean: Vec<f64> = sum
        .iter()
        .zip(&count)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect();
    let centre = |k: usize| (k as f64 + 0.5) * dx;
    let (kmax, rho_bin_max) = mean.iter().enumerate().filter(|(_, r)| r.is_finite()).fold(
        (0, f64::NEG_INFINITY),
        |acc, (k, &r)| {
            if r > acc.1 { (k, r) } else { acc }
        },
    );
    let r_peak = if kmax > 0 && kmax + 1 < bins && mean[kmax - 1].is_finite() {
        let (a, b, c) = (mean[kmax - 1], mean[kmax], mean[kmax + 1]);
        let denom = a - 2.0 * b + c;
        let shift = if denom != 0.0 {
            (0.5 * (a - c) / denom).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        centre(kmax) + shift * dx
    } else {
        centre(kmax)
    };
    let half = 0.5 * (rho_bin_max + RHO0);
    let r_half = (kmax + 1..bins)
        .find(|&k| mean[k] < half)
        .map_or(f64::NAN, |k| {
            let (r0, r1) = (mean[k - 1], mean[k]);
            centre(k - 1) + dx * (r0 - half) / (r0 - r1)
        });
    let rho_max = particles
        .rho
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
        / RHO0;
    Sample {
        t,
        r_self_similar: self_similar_radius(xi0, t),
        r_half,
        r_peak,
        rho_bin_max: rho_bin_max / RHO0,
        rho_max,
    }
}

/// How a blast run ended.
#[derive(Debug)]
pub enum Outcome {
    /// Reached its end time.
    Completed,
    /// Stopped with the library's typed error.
    Failed(gsph::Error),
    /// Stopped by [`MAX_STEPS`] at time `t`.
    StepCap { t: f64 },
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Completed => write!(f, "completed"),
            Outcome::Failed(e) => write!(f, "failed: {e}"),
            Outcome::StepCap { t } => write!(f, "stopped after {MAX_STEPS} steps at t = {t:.4e}"),
        }
    }
}

/// One blast run: its samples up to the end or the failure.
#[derive(Debug)]
pub struct SedovRun {
    pub spec: String,
    /// Lattice side.
    pub n: usize,
    /// Spacing Δx = 1/n.
    pub dx: f64,
    /// Ambient smoothing length η Δx.
    pub h0: f64,
    pub t_end: f64,
    pub xi0: f64,
    /// At t_end f² for each f of [`SAMPLE_FRACTIONS`] reached.
    pub samples: Vec<Sample>,
    pub outcome: Outcome,
    pub steps: u64,
    /// Wall-clock seconds of the run.
    pub seconds: f64,
    /// (E_total(end) − E_total(0)) / E_BLAST, E_total = Σ m (u + ½v²), at the last sample.
    pub energy_drift: f64,
}

impl SedovRun {
    /// Whether the run reached its end time.
    pub fn completed(&self) -> bool {
        matches!(self.outcome, Outcome::Completed)
    }

    /// The sample at the end time, if the run reached it.
    pub fn last(&self) -> Option<&Sample> {
        if self.completed() {
            self.samples.last()
        } else {
            None
        }
    }

    /// R_½ / R at the end time (NaN if the run did not reach it).
    pub fn radius_ratio(&self) -> f64 {
        self.last()
            .map_or(f64::NAN, |s| s.r_half / s.r_self_similar)
    }

    /// Radius of the density maximum over R at the end time.
    pub fn peak_radius_ratio(&self) -> f64 {
        self.last()
            .map_or(f64::NAN, |s| s.r_peak / s.r_self_similar)
    }

    /// Largest particle density over the strong-shock 4ρ0 at the end time.
    pub fn peak_density_ratio(&self) -> f64 {
        self.last()
            .map_or(f64::NAN, |s| s.rho_max * (GAMMA - 1.0) / (GAMMA + 1.0))
    }

    /// The radius tolerance [`RADIUS_TOL_H`] h0 over R at the end time, relative.
    pub fn radius_tolerance(&self) -> f64 {
        RADIUS_TOL_H * self.h0 / self_similar_radius(self.xi0, self.t_end)
    }

    /// The least-squares slope of ln R_½ against ln t over the samples (NaN unless the run
    /// completed).
    pub fn exponent(&self) -> f64 {
        if !self.completed() || self.samples.len() < 2 {
            return f64::NAN;
        }
        let pts: Vec<(f64, f64)> = self
            .samples
            .iter()
            .map(|s| (s.t.ln(), s.r_half.ln()))
            .collect();
        let k = pts.len() as f64;
        let (mx, my) = (
            pts.iter().map(|p| p.0).sum::<f64>() / k,
            pts.iter().map(|p| p.1).sum::<f64>() / k,
        );
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
        sxy / sxx
    }

    /// The exponent band of an offset |d| ≤ [`RADIUS_TOL_H`] h0 (module documentation).
    pub fn exponent_band(&self) -> (f64, f64) {
        let f = SAMPLE_FRACTIONS;
        let (f0, f1) = (f[0], f[f.len() - 1]);
        let (t0, t1) = (self.t_end * f0 * f0, self.t_end * f1 * f1);
        let (r0, r1) = (
            self_similar_radius(self.xi0, t0),
            self_similar_radius(self.xi0, t1),
        );
        let d = RADIUS_TOL_H * self.h0;
        let slope = |d: f64| ((r1 + d) / (r0 + d)).ln() / (t1 / t0).ln();
        (slope(d), slope(-d))
    }
}

fn total_energy(p: &Particles<f64, 2>) -> f64 {
    (0..p.len())
        .map(|i| p.m[i] * (p.u[i] + 0.5 * p.v[i].norm_squared()))
        .sum()
}

/// Runs `spec` on the `n × n` blast to `t_end`, sampling at t_end f² for f in
/// [`SAMPLE_FRACTIONS`].
pub fn run(spec: &SchemeSpec, n: usize, t_end: f64) -> Result<SedovRun> {
    let xi0 = xi0(GAMMA, 2)?;
    let eta = spec.eta(2);
    let scene = scene(n, eta)?;
    let dx = 2.0 * HALF_WIDTH / n as f64;
    let e0 = total_energy(&scene.particles);
    let start = Instant::now();
    let mut sim = spec.simulation(scene, RunConfig::default())?;
    let mut samples = Vec::new();
    let mut outcome = Outcome::Completed;
    let mut energy_drift = f64::NAN;
    for f in SAMPLE_FRACTIONS {
        let t = t_end * f * f;
        match sim.run_until(t, &mut |s| s.step() < MAX_STEPS) {
            Err(e) => {
                outcome = Outcome::Failed(e);
                break;
            }
            Ok(_) if sim.time() < t * (1.0 - 1e-12) => {
                outcome = Outcome::StepCap { t: sim.time() };
                break;
            }
            Ok(_) => {
                samples.push(measure(sim.particles(), t, dx, xi0));
                energy_drift = (total_energy(sim.particles()) - e0) / E_BLAST;
            }
        }
    }
    Ok(SedovRun {
        spec: spec.to_string(),
        n,
        dx,
        h0: eta * dx,
        t_end,
        xi0,
        samples,
        outcome,
        steps: sim.step(),
        seconds: start.elapsed().as_secs_f64(),
        energy_drift,
    })
}

/// The runs of a Sedov check.
#[derive(Clone, Debug)]
pub struct Config {
    /// (scheme, lattice side) of each run.
    pub runs: Vec<(SchemeSpec, usize)>,
    pub t_end: f64,
}

/// The four families ([`super::families`]).
pub fn schemes() -> Result<Vec<SchemeSpec>> {
    Ok(super::families())
}

/// Lattice side of the main job's runs.
pub const STANDARD_N: usize = 64;

/// Lattice side of the test's runs.
pub const TEST_N: usize = 48;

/// The main job: every scheme of [`schemes`] at [`STANDARD_N`].
pub fn standard() -> Result<Config> {
    Ok(Config {
        runs: schemes()?.into_iter().map(|s| (s, STANDARD_N)).collect(),
        t_end: T_END,
    })
}

/// The test's configuration: every scheme of [`schemes`] at [`TEST_N`].
pub fn test_config() -> Result<Config> {
    Ok(Config {
        runs: schemes()?.into_iter().map(|s| (s, TEST_N)).collect(),
        t_end: T_END,
    })
}

/// Runs `config` (the runs in parallel).
pub fn compute(config: &Config) -> Result<Vec<SedovRun>> {
    config
        .runs
        .par_iter()
        .map(|(s, n)| run(s, *n, config.t_end))
        .collect()
}

/// The rows of `runs` (module documentation).
pub fn rows(runs: &[SedovRun]) -> Vec<Row> {
    let mut rows = Vec::new();
    let row = |scheme: &str, claim: &str, metric: &str, value: f64, cmp: Cmp| {
        Row::new(CHECK, scheme, claim, metric, value, cmp)
    };
    rows.push(row(
        "(analytic)",
        "2-D Sedov constant at gamma = 5/3 from the similarity ODEs: R = xi0 (E t^2/rho0)^(1/4)",
        "xi0",
        xi0(GAMMA, 2).unwrap_or(f64::NAN),
        Cmp::Info,
    ));
    for r in runs {
        let name = format!("{}/n={}", r.spec, r.n);
        let t = r.t_end;
        rows.push(row(
            &name,
            &format!(
                "2-D Sedov blast (gamma = 5/3, E = 1, P0 = 1e-5) reaches t = {t}: {} in {} steps, {:.1} s",
                r.outcome, r.steps, r.seconds
            ),
            "completed (1) or stopped (0)",
            if r.completed() { 1.0 } else { 0.0 },
            Cmp::Above(0.5),
        ));
        let tol = r.radius_tolerance();
        rows.push(row(
            &name,
            &format!(
                "shock radius (front half height) at t = {t} within 2 h0 = {:.4} of the self-similar {:.4}",
                RADIUS_TOL_H * r.h0,
                self_similar_radius(r.xi0, t)
            ),
            "R_half / R_selfsimilar",
            r.radius_ratio(),
            Cmp::Within(1.0 - tol, 1.0 + tol),
        ));
        let (lo, hi) = r.exponent_band();
        rows.push(row(
            &name,
            "R(t) grows as t^(1/2) (band: an offset of up to 2 h0 in R)",
            "fitted exponent of R_half(t)",
            r.exponent(),
            Cmp::Within(lo, hi),
        ));
        rows.push(row(
            &name,
            &format!("radius of the density maximum at t = {t}"),
            "R_peak / R_selfsimilar",
            r.peak_radius_ratio(),
            Cmp::Info,
        ));
        rows.push(row(
            &name,
            &format!(
                "peak density at t = {t} against the strong-shock (gamma+1)/(gamma-1) rho0 = 4"
            ),
            "max rho / 4 rho0",
            r.peak_density_ratio(),
            Cmp::Info,
        ));
        rows.push(row(
            &name,
            "total energy conserved",
            "(E_tot(end) - E_tot(0)) / E",
            r.energy_drift,
            Cmp::Info,
        ));
    }
    rows
}

/// The check: runs `config` and returns its rows.
pub fn check(config: &Config) -> Result<Vec<Row>> {
    Ok(rows(&compute(config)?))
}
