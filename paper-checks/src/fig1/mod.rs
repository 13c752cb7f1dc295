//! Figure 1: the spurious force of standard SPH across a density step in pressure equilibrium.
//!
//! The sentence of the paper checked here (CIN10 §2.3, after Eq. 10): *"Although a pressure
//! equilibrium is assumed, the hydrodynamic acceleration of particle i doesn't vanish, so the
//! particle will move. Figure 1 shows this unphysical force. [...] the acceleration shows a
//! repulsion of particles at the discontinuity."* And, for GSPH (§3.1, after Eq. 18): *"the
//! acceleration calculated by Eq. (17) vanishes in the pressure equilibrium regardless of the
//! density field, to the degree to which the interpolation of the density field used to compute
//! the integral in GSPH is exact."*
//!
//! # Scene
//!
//! Particles at rest on lattices, equal masses, a density step ρ_dense : ρ_light = R : 1
//! (R = 2 and 10) along x, in a box periodic on every axis: the dense slab fills
//! `0 ≤ x < T_d`, the light slab `T_d ≤ x < T_d + T_l`, so there are two interfaces (at
//! `x = T_d` and at `x = 0 ≡ L`), each analysed separately (they are mirror images).
//! Resolution `a`: light spacing Δ_l = 1/a (so h_l = η/a relative to the unit width of the
//! 2-D box); each slab is 32 Δ_l thick (T_l = T_d = 32 Δ_l, rounded to whole dense rows).
//! - 1-D: light spacing Δ_l, dense spacing Δ_l/R (32 and 32R particles per slab).
//! - 2-D: the interface direction y is periodic with width W = 1. The light lattice is square,
//!   Δ_l = 1/a in x and y. The dense lattice has `c = round(√R a)` columns along y
//!   (Δ_y = 1/c, commensurate with W) and the x spacing that gives exactly R times the light
//!   number density, Δ_x = Δ_l²/(R Δ_y): anisotropy Δ_x/Δ_y = c²/(R a²) within 1 % for the
//!   resolutions used (e.g. a = 41, c = 58 for R = 2: 0.9994). The two lattices
//!   are incommensurate along y, so the force on the rows next to the interface varies along y; the profile shows row means, the row maxima are reported too.
//!
//! **Pressure equilibrium at the particle level.** Each scheme first computes its own summation
//! densities ρ_i (adaptive h, its η); then u_i = P₀/((γ−1)ρ_i) so that every particle has
//! P_i = P₀ exactly (γ = 5/3, P₀ = 1), and the forces are evaluated once (Δt = 0). This is the
//! premise of the paper's Eq. 10 (a constant P) and of its Fig. 1 (flat pressure profile). The
//! remaining pressure deviation max |P_i/P₀ − 1| is measured and reported.
//!
//! # Metric
//!
//! The profile is the row-mean normal acceleration `a_n h_l ρ_l / P₀` against `s/h_l`, where
//! s is the distance from the interface, positive into the light side, a_n the acceleration
//! component along the normal pointing into the light side, and **h_l = η (m/ρ_l)^{1/D} = η Δ_l,
//! the nominal smoothing length of the light side with the scheme's own η** (M4 kernel:
//! 1.2 for `sph/eta=1.2/gradh=off`, 1.2 in 2-D and 2.0 in 1-D for the library's `sph` and `cw03`; Gaussian
//! kernel: 1.5). Positive a_n on the first light row is the repulsion of the paper (light
//! particles pushed away from the step). The *peak* is the largest |row mean|
//! of that quantity. Ratios between schemes compare **physical** accelerations on the same
//! particle layout (units P₀/(ρ_l Δ_l), independent of η); the ratio of the normalised peaks is
//! larger by η_GSPH/η_SPH (1.25 against `sph/eta=1.2/gradh=off`) and is reported as well.
//!
//! # Schemes and what is asserted
//!
//! `sph/eta=1.2/gradh=off` (the paper's Eq. 10: no grad-h terms, M4, η = 1.2) is the standard SPH of the
//! figure; the library's default `sph` (grad-h terms) is measured too. Then `cw03/exact`
//! (library: standard SPH's M4 kernel and η), the diagnostic `cw03/exact/kernel=gaussian/eta=1.5` (CW03 with the
//! Gaussian kernel of the GSPH families, η = 1.5), I02 GSPH first and second order with the
//! linear and the cubic interpolant (see [`crate::variants`]). The CW03 rows are reported, not asserted. Second order equals first
//! order here to round-off: with P uniform and v = 0 the Riemann problems are contacts,
//! P* = P₀ whatever the reconstructed densities.
//!
//! Asserted: Eq.-10 SPH repels the first light row (a_n > 0, every case) with a repulsion peak
//! in [0.13, 0.26] at 1:2 (1-D and 2-D; [`SPH_PEAK_RANGE`], an independent calculation of
//! Eq. 10 on this scene); at **1:2**, the largest row force of I02 GSPH is
//! below Eq.-10 SPH's with both interpolants and at most half of it with the cubic in 2-D
//! (ratios of physical accelerations). At 1:10 the ratios are reported, not asserted: at 1:10
//! in 2-D I02 GSPH with the linear interpolant is measured *not* below Eq.-10 SPH (ratio 1.00;
//! 0.72 against grad-h SPH).
//!
//! **Cubic interpolant and round-off slopes.** The library's `Cubic` falls back to the linear
//! interpolant unless `V'_i V'_j > 0`, and also when a slope is at round-off level
//! (|V'_k| Δs ≤ 10⁻⁶ (V_i + V_j)), as the slopes of the uniform regions of a lattice are. So
//! the two mirror-image interfaces of this scene agree to round-off for every scheme (measured
//! |peak_B/peak_A − 1| ≤ 2e-14, rows "mirror-image interfaces").
//!
//! Every scheme's net force Σ m_i a_i must vanish to round-off: |Σ m a| / Σ m |a| < 1e-12. Far
//! from the step (more than 8 h_l from both interfaces; in 1-D the η = 2 schemes have no such
//! particles, 32 Δ_l = 16 h_l) a particle's density and force neighbourhoods (Gaussian: 3 h
//! density support plus 3√2 h force reach, 7.3 h; M4: 4 h) see a perfect lattice, so the force is
//! zero up to round-off: |a| h_l ρ_l/P₀ < 1e-10. Between 4 h_l and 8 h_l the Gaussian's truncation at 3h (W(3h)/W(0) = e⁻⁹ = 1.2e-4) and the h
//! variation near the step leave a small tail, reported but not asserted.
//!
//! The peak·h of a sharp step is the same at a = 17, 29, 41 because the scene is built in units
//! of the light spacing (reported, not asserted). What resolution does to the spurious force is
//! measured on a step of fixed physical width instead ([`convergence`]): there it falls at
//! second order for every scheme (asserted).
//!
//! # Code
//!
//! [`scene`] builds the lattices and evaluates each scheme once, [`analysis`] measures the
//! profile ([`Profile`]), [`rows`](mod@rows) states the claims with their thresholds, and
//! [`output`] writes the CSV and PNG files.

use std::path::Path;

use crate::error::Result;
use crate::report::Row;
use crate::variants::{CW03_GAUSS, SPH_EQ10};

pub mod analysis;
pub mod convergence;
pub mod output;
pub mod rows;
pub mod scene;

pub use analysis::{Profile, ProfileRow};
pub use output::write_outputs;
pub use rows::rows;
pub use scene::{all_profiles, profile};

/// γ of the paper's tests (§4).
pub const GAMMA: f64 = 5.0 / 3.0;
/// The uniform pressure.
pub const P0: f64 = 1.0;
/// Particles further than this many h_l from both interfaces are "far" (zero force expected).
pub const FAR_H: f64 = 8.0;
/// Thickness of each slab in light spacings (21 h_l for η = 1.5, 27 h_l for η = 1.2): every
/// slab has particles further than [`FAR_H`] h_l from both of its interfaces, except for the
/// η = 2 schemes of 1-D (the library's `sph` and `cw03`: 16 h_l, so no particle is further
/// than 8 h_l and the far-field row does not cover them).
pub const SLAB_ROWS: usize = 32;
/// Bound on the net force relative to Σ m |a|.
pub const NET_FORCE_BOUND: f64 = 1e-12;
/// Bound on the far-field normalised acceleration (round-off).
pub const FAR_BOUND: f64 = 1e-10;
/// The range of the Eq.-10 SPH repulsion peak a_n h_l ρ_l/P₀ for a 1:2 step, from an independent
/// calculation of Eq. 10 on this scene.
pub const SPH_PEAK_RANGE: (f64, f64) = (0.13, 0.26);
/// Largest cubic-GSPH / SPH peak ratio allowed in 2-D.
pub const CUBIC_2D_MAX_RATIO: f64 = 0.5;

/// The schemes of the figure (library specs, and the variants of [`crate::variants`]).
pub const SCHEMES: [&str; 8] = [
    SPH_EQ10,
    "sph",
    "cw03/exact",
    CW03_GAUSS,
    "gsph1/exact/linear",
    "gsph1/exact/cubic",
    "gsph2/exact/linear/minmod",
    "gsph2/exact/cubic/minmod",
];

/// One density step: dimension (1 or 2), density ratio R, light resolution a (Δ_l = 1/a).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Case {
    pub dim: usize,
    pub ratio: f64,
    pub a: usize,
}

impl Case {
    pub fn label(&self) -> String {
        format!("{}d_1to{}", self.dim, self.ratio)
    }
}

/// Resolutions and cases of a Fig. 1 run.
#[derive(Clone, Debug)]
pub struct Config {
    /// Three (or more) light resolutions a; the profile is plotted at the last one.
    pub resolutions: Vec<usize>,
    pub ratios: Vec<f64>,
    pub dims: Vec<usize>,
}

impl Default for Config {
    /// a = 17, 29, 41 (h_l = η/a), R = 2 and 10, 1-D and 2-D.
    fn default() -> Self {
        Self {
            resolutions: vec![17, 29, 41],
            ratios: vec![2.0, 10.0],
            dims: vec![1, 2],
        }
    }
}

/// Runs Fig. 1 at `cfg`, writes the outputs to `out` (if given) and returns the rows.
pub fn check(cfg: &Config, out: Option<&Path>) -> Result<Vec<Row>> {
    let profiles = all_profiles(cfg)?;
    let series = convergence::measure(&convergence::RESOLUTIONS)?;
    if let Some(dir) = out {
        write_outputs(&profiles, dir)?;
        convergence::write_csv(&series, dir)?;
    }
    let mut out = rows(&profiles);
    out.extend(convergence::rows(&series));
    Ok(out)
}
