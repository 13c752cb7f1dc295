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
//! (A common x-spacing in both layers would make the dense lattice 2:1 anisotropic.) The two
//! lattices are therefore incommensurate along the interface (the pattern repeats every
//! π/gcd(a, c), which does not alias onto cos 2x).
//! Uniform pressure with upper sound speed 1: P = ρ_u c²/γ = 0.6 (γ = 5/3, as in the paper's §4);
//! u is set per layer from the nominal densities (u = P/((γ−1)ρ_layer)), the usual way of
//! putting two layers in pressure equilibrium ([`Equilibrium::Layer`]). The perturbation is
//! Eq. 19 (upper layer) and Eq. 20 (lower layer) evaluated at the lattice positions,
//! A = 0.01π, κ = 2. t_sc = L_y / c_u = π/2. The schemes are the library's defaults
//! (`sph`, `cw03/exact`, `gsph1/exact/linear`, `gsph2/exact/linear`), adaptive h.
//!
//! # Schemes, and a measured kernel dependence
//!
//! `sph` (library default, grad-h terms, KDK), `sph/eta=1.2/gradh=off` (the paper's Eq. 10), `cw03/exact`
//! (library: standard SPH's M4 kernel and η = 1.2, literally "the same momentum equation of the
//! standard SPH, but an RPS instead of the artificial viscosity"), `gsph1/exact/linear`,
//! `gsph2/exact/linear`, and the diagnostic `cw03/exact/kernel=gaussian/eta=1.5` (CW03 with the Gaussian kernel of the
//! I02 GSPH families at η = 1.5, see [`crate::variants`]), reported but not asserted.
//!
//! Both SPH forms and the library's `cw03/exact` damp and invert the interface (asserted: ratio
//! below 0.2 before 3.2 t_sc), I02 GSPH keeps it (asserted: above 0.8 at 2.7 t_sc, above 0.65
//! at 4 t_sc, never inverted, and above SPH's by 0.5 at 2.7 t_sc), the paper's Fig. 2. **Kernel dependence (measured):** with the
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
//! What the amplitude removes is reported beside it: the drift of each interface row's mean
//! height from t = 0 (in its layer's row spacing) and the opening of the interface, the change
//! of the distance between the two row means (in upper row spacings). Asserted besides the
//! paper's claims: both SPH forms have inverted the interface at 4 t_sc (ratio < 0).
//!
//! # Code
//!
//! [`scene`] builds the layers and runs a scheme to 4 t_sc, [`analysis`] holds the measured
//! amplitude and kinetic energy ([`DampingRun`]), [`rows`](mod@rows) states the claims with
//! their thresholds, and [`output`] writes the CSV and PNG files. [`contrast`] runs the same
//! test at 1:10 and 1:100 (`--check fig2-contrast`).

use std::path::Path;

use crate::error::Result;
use crate::report::Row;
use crate::variants::{CW03_GAUSS, SPH_EQ10};

pub mod analysis;
pub mod contrast;
pub mod output;
pub mod rows;
pub mod scene;

pub use analysis::{DampingRun, Snapshot};
pub use output::write_outputs;
pub use rows::rows;
pub use scene::{
    Layout, SchemeRun, displacement, run_all, run_damping, run_damping_f32, run_damping_full,
    run_named, run_named_at,
};

/// The scene of §3.2 ([`gsph::scene::damping`]).
pub const DAMPING: gsph::scene::Damping = gsph::scene::Damping::cin10();
/// γ of the paper's tests.
pub const GAMMA: f64 = gsph::scene::Damping::GAMMA;
/// Perturbation amplitude A and wavenumber κ (§3.2).
pub const AMPLITUDE: f64 = DAMPING.amplitude;
pub const KAPPA: f64 = DAMPING.kappa;
/// L_x = L_y = π/2.
pub const L: f64 = gsph::scene::Damping::L;
/// Sound crossing time of the upper layer, L_y / c_u.
pub const T_SC: f64 = gsph::scene::Damping::T_SC;
/// Snapshot times of the paper's Fig. 2, in t_sc.
pub const SNAPSHOTS: [f64; 4] = [0.0, 1.3, 2.7, 4.0];
/// Default resolution (upper-layer columns) of the tests and of the main job.
pub const NX_DEFAULT: usize = 40;
/// Resolution of `--quick` (N = 896).
pub const NX_QUICK: usize = 24;
/// The larger resolution of the ignored test.
pub const NX_LARGE: usize = 80;

/// The schemes of the figure: the library's specs, the paper's Eq. 10 ([`SPH_EQ10`]) and the
/// diagnostic [`CW03_GAUSS`],
/// the simplest GSPH with the Gaussian kernel of the GSPH families (see [`crate::variants`]).
pub const SCHEMES: [&str; 6] = [
    "sph",
    SPH_EQ10,
    "cw03/exact",
    CW03_GAUSS,
    "gsph1/exact/linear",
    "gsph2/exact/linear/minmod",
];

/// Thresholds of the asserted rows: the paper's "damped completely in 4 t_sc" and "the
/// perturbation survives" (Fig. 2) as numbers.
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

/// Runs Fig. 2 at `nx`, writes the outputs to `out` (if given) and returns the rows.
pub fn check(nx: usize, out: Option<&Path>) -> Result<Vec<Row>> {
    let runs = run_all(nx, Equilibrium::Layer)?;
    if let Some(dir) = out {
        write_outputs(&runs, dir, "")?;
    }
    Ok(rows(&runs))
}
