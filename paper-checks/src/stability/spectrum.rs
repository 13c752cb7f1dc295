//! Linear-stability spectrum of a uniform periodic 2-D lattice at rest.
//!
//! # Equilibrium and linearisation
//!
//! `n × n` particles on a periodic [`Lattice`] (square of spacing Δx = 1, or hexagonal with one
//! particle per unit area), equal masses m = 1, v = 0, u = [`U0`] with γ = [`GAMMA`] (so P/ρ = (γ−1)u = 1 and ρ ≈ 1), and
//! **fixed smoothing lengths h = η Δx** (the scheme's h mode set to [`HMode::Fixed`]). The
//! specific energies are held fixed while the positions move, so a density change δρ changes P
//! by δP = (γ−1)u δρ: the response is the isothermal one, c² = ∂P/∂ρ|_u = P/ρ.
//!
//! The semi-discrete equations ẍ_i = a_i(x) linearised about the lattice give δẍ = J δx with
//! the 2N × 2N Jacobian J_(i,a),(j,b) = ∂a_(i,a)/∂x_(j,b), assembled here by central differences
//! of the library's accelerations, J e_(j,b) = [a(x + δ e_(j,b)) − a(x − δ e_(j,b))] / (2δ), with
//! δ = [`STEP`] Δx. At v = 0 the viscosity and the velocity terms of the Riemann states do not
//! contribute to ∂a/∂x. A mode δx ∝ e^{−iωt} then has ω² = −λ for each eigenvalue λ of J;
//! ω² < 0 is an exponentially growing mode (the pairing instability when it sits at the
//! lattice scale). The eigenvalues are computed with faer: the symmetric solver when J is
//! symmetric to [`SYMMETRY_TOL`] (standard SPH at fixed u and h derives from the potential
//! Σ_i m (γ−1) u_i ln ρ_i, so its J is symmetric), the general solver otherwise.
//!
//! # Two independent spectra
//!
//! J is block-circulant on the lattice (translation invariance), so its spectrum is the union
//! over the n² wavevectors k of the periodic box ([`Lattice::wavevectors`]) of the eigenvalues of
//! a 2 × 2 matrix M(k):
//! - [`fourier_blocks`]: M(k) = Σ_j J_(0,j) e^{i k·(x_j − x_0)}, the Fourier sum of the
//!   assembled Jacobian's blocks (any scheme);
//! - [`LatticeSum`]: for standard SPH (Eq. 10 with all h equal, the paper's Eq. 10 form)
//!   the lattice sum derived from the equations directly, with A(ρ) = P/ρ² = (γ−1)u/ρ,
//!   A₀ = P₀/ρ₀², A' = dA/dρ = −A₀/ρ₀, S(k) = Σ_r ∇W(r) sin(k·r) and H(r) the Hessian of W:
//!
//!   ```text
//!   ω²(k) = eig[ m² A' S Sᵀ + 2 m A₀ Σ_r (1 − cos k·r) H(r) ],   r over the lattice vectors ≠ 0.
//!   ```
//!
//!   Its continuum limit is Dehnen & Aly (2012, MNRAS 425, 1068, §5) for the longitudinal mode,
//!   ω² = k² [c² Ŵ² + (2P/ρ) Ŵ (1 − Ŵ)] with Ŵ(k) the kernel's Fourier transform: a kernel
//!   whose Ŵ turns negative at a wavenumber the lattice carries is unstable there.
//!
//! H(r) = W''(r) r̂r̂ᵀ + (W'(r)/r)(1 − r̂r̂ᵀ) needs W'', which the kernels do not provide: it is
//! taken by the central difference of the analytic ∂W/∂r with step 10⁻⁵ h (truncation
//! (δ²/6) W'''' and round-off ε W'/δ both ~10⁻¹¹ relative), as long as no lattice distance lies
//! within 10⁻⁵ h of a break point of W'' (M4: q = 1, 2; the Gaussian's truncation at q = 3).
//!
//! # Accuracy of the comparison
//!
//! The central difference of the accelerations has truncation error (δ²/6) ∂³a/∂x³, relative
//! to J about (δ/h)² × O(1–10), and round-off ε Σ_j |a_ij| / δ, relative about
//! ε N_ngb h/δ; at δ = 10⁻⁴ Δx and h ≥ Δx both are below 10⁻⁸ of the spectral radius. The
//! spectra are compared eigenvalue by eigenvalue (both sorted), as the largest difference over
//! the spectral radius, and asserted below [`SPECTRUM_TOL`] = 10⁻⁶. The η values avoid lattice
//! distances at the kernel's break points (M4 at q = 1, 2; the Gaussian's truncation at 3h),
//! where W'' jumps and a difference quotient across the jump would be first-order accurate.

use faer::{Mat, Side, c64};
use gsph::density::HMode;
use gsph::interpolant::{Linear, Point};
use gsph::kernel::{CubicSpline, Gaussian, Kernel, WendlandC2, WendlandC4};
use gsph::nalgebra::{Matrix2, Vector2};
use gsph::riemann::Exact;
use gsph::{
    Boundary, Domain, ForceScheme, Gsph, IdealGas, Order, ParticleInit, Particles, RunConfig,
    Simulation, StandardSph,
};

use crate::error::{Error, Result};

/// γ of the lattice gas.
pub const GAMMA: f64 = 5.0 / 3.0;
/// Specific internal energy of the lattice: P/ρ = (γ−1) u = 1.
pub const U0: f64 = 1.5;
/// Difference step of the Jacobian, in units of Δx.
pub const STEP: f64 = 1e-4;
/// J counts as symmetric (symmetric eigensolver) when max |J − Jᵀ| ≤ this × max |J|.
pub const SYMMETRY_TOL: f64 = 1e-7;
/// Largest accepted difference between two spectra, over the spectral radius.
pub const SPECTRUM_TOL: f64 = 1e-6;
/// ω² below −this × c² k_N² (k_N = π/Δx) is an instability, not difference noise (the two zero
/// modes of a uniform translation sit at the level of the difference error, ~10⁻⁹).
pub const UNSTABLE_TOL: f64 = 1e-6;
/// The pairing instability is a lattice-scale mode: ω² < 0 at |k| ≥ this × k_N (half the
/// Nyquist wavenumber, wavelengths up to 4 Δx). Negative ω² at longer wavelengths are shear modes
/// of the lattice's anisotropy, reported separately.
pub const PAIRING_K_MIN: f64 = 0.5;

/// The lattice geometry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LatticeKind {
    /// Square, spacing Δx = 1.
    Square,
    /// Hexagonal (triangular), nearest-neighbour distance d = (2/√3)^{1/2} so that the area per
    /// particle is Δx² = 1; rows d √3/2 apart, every other row shifted by d/2.
    Hexagonal,
}

impl LatticeKind {
    pub fn name(self) -> &'static str {
        match self {
            LatticeKind::Square => "square",
            LatticeKind::Hexagonal => "hexagonal",
        }
    }
}

/// A periodic Bravais lattice of `n × n` points r = i a₁ + j a₂ (i, j = 0 … n−1) with one
/// particle of unit mass per unit area, in the box spanned by n a₁ and the vector along y that
/// closes it (n even for the hexagonal lattice).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Lattice {
    pub kind: LatticeKind,
    pub n: usize,
}

impl Lattice {
    pub fn new(kind: LatticeKind, n: usize) -> Result<Self> {
        if n < 2 || (kind == LatticeKind::Hexagonal && n % 2 == 1) {
            return Err(Error::Usage(format!(
                "stability lattice: {} lattice of side {n} (need n ≥ 2, even for hexagonal)",
                kind.name()
            )));
        }
        Ok(Self { kind, n })
    }

    /// The primitive vectors a₁, a₂.
    pub fn primitive(&self) -> (Vector2<f64>, Vector2<f64>) {
        match self.kind {
            LatticeKind::Square => (Vector2::new(1.0, 0.0), Vector2::new(0.0, 1.0)),
            LatticeKind::Hexagonal => {
                let d = (2.0 / 3f64.sqrt()).sqrt();
                (
                    Vector2::new(d, 0.0),
                    Vector2::new(0.5 * d, 0.5 * 3f64.sqrt() * d),
                )
            }
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.n * self.n
    }

    /// Never empty (n ≥ 2).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The box side lengths (L_x, L_y) = (n a₁ₓ, n a₂ᵧ).
    pub fn size(&self) -> Vector2<f64> {
        let (a1, a2) = self.primitive();
        Vector2::new(self.n as f64 * a1[0], self.n as f64 * a2[1])
    }

    /// Point `p` = i + n j, as its unwrapped lattice vector i a₁ + j a₂.
    pub fn vector(&self, p: usize) -> Vector2<f64> {
        let (a1, a2) = self.primitive();
        a1 * (p % self.n) as f64 + a2 * (p / self.n) as f64
    }

    /// The particle positions: the lattice offset by a quarter cell, wrapped into the box.
    pub fn positions(&self) -> Vec<Vector2<f64>> {
        let (a1, a2) = self.primitive();
        let size = self.size();
        let offset = (a1 + a2) * 0.25;
        (0..self.len())
            .map(|p| {
                let x = self.vector(p) + offset;
                Vector2::new(x[0].rem_euclid(size[0]), x[1].rem_euclid(size[1]))
            })
            .collect()
    }

    /// The n² wavevectors of the periodic box, k = 2π (p/L_x, q/L_y), p, q = 0 … n−1: distinct
    /// modulo the reciprocal lattice, so they label the n² Fourier modes.
    pub fn wavevectors(&self) -> impl Iterator<Item = Vector2<f64>> {
        let size = self.size();
        let n = self.n;
        let two_pi = 2.0 * std::f64::consts::PI;
        (0..n * n).map(move |i| {
            Vector2::new(
                two_pi * (i % n) as f64 / size[0],
                two_pi * (i / n) as f64 / size[1],
            )
        })
    }

    /// The lattice vectors r ≠ 0 (of the infinite lattice) with |r| < `reach`.
    pub fn vectors_within(&self, reach: f64) -> Vec<Vector2<f64>> {
        let (a1, a2) = self.primitive();
        let span = (2.0 * reach / a2[1].min(a1[0])).ceil() as i64 + 1;
        let mut out = Vec::new();
        for j in -span..=span {
            for i in -span..=span {
                let r = a1 * i as f64 + a2 * j as f64;
                let len = r.norm();
                if len > 0.0 && len < reach {
                    out.push(r);
                }
            }
        }
        out
    }
}

/// The kernels of the chart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelChoice {
    M4,
    WendlandC2,
    WendlandC4,
    Gaussian,
}

impl KernelChoice {
    pub const ALL: [KernelChoice; 4] = [
        KernelChoice::M4,
        KernelChoice::WendlandC2,
        KernelChoice::WendlandC4,
        KernelChoice::Gaussian,
    ];

    /// The name of the kernel in [`gsph::select::SchemeSpec`]'s grammar.
    pub fn name(self) -> &'static str {
        match self {
            KernelChoice::M4 => "m4",
            KernelChoice::WendlandC2 => "wendland-c2",
            KernelChoice::WendlandC4 => "wendland-c4",
            KernelChoice::Gaussian => "gaussian",
        }
    }

    /// Support radius in units of h.
    pub fn support(self) -> f64 {
        match self {
            KernelChoice::M4 => CubicSpline.support(),
            KernelChoice::WendlandC2 => WendlandC2.support(),
            KernelChoice::WendlandC4 => WendlandC4.support(),
            KernelChoice::Gaussian => Kernel::<f64>::support(&Gaussian),
        }
    }
}

/// A scheme whose spectrum is taken, all with fixed h.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpectrumScheme {
    /// Standard SPH, Eq. 10 (no grad-h terms; with equal h it is the form of [`LatticeSum`]).
    Sph(KernelChoice),
    /// The simplest GSPH (CW03) with the exact solver.
    Cw03(KernelChoice),
    /// I02 GSPH first order, exact solver, Gaussian, force kernel at √2 h, linear interpolant.
    Gsph1Linear,
    /// The same with the point interpolant (V² = 1/ρ²).
    Gsph1Point,
}

impl SpectrumScheme {
    /// The scheme's name in [`gsph::select::SchemeSpec`]'s grammar, with `/fixed-h` appended.
    pub fn label(self, eta: f64) -> String {
        match self {
            SpectrumScheme::Sph(k) => format!("sph/kernel={}/eta={eta}/gradh=off", k.name()),
            SpectrumScheme::Cw03(k) => format!("cw03/exact/kernel={}/eta={eta}", k.name()),
            SpectrumScheme::Gsph1Linear => format!("gsph1/exact/linear/eta={eta}"),
            SpectrumScheme::Gsph1Point => format!("gsph1/exact/point/eta={eta}"),
        }
    }

    /// Reach of the force and density loops in units of h: the box must be wider than twice it.
    pub fn reach(self) -> f64 {
        match self {
            SpectrumScheme::Sph(k) | SpectrumScheme::Cw03(k) => k.support(),
            SpectrumScheme::Gsph1Linear | SpectrumScheme::Gsph1Point => {
                3.0 * std::f64::consts::SQRT_2
            }
        }
    }
}

/// The lattice at rest: box, gas and particles (h = η Δx, Δx = 1).
pub fn lattice_scene(
    lattice: Lattice,
    eta: f64,
) -> Result<(Domain<f64, 2>, IdealGas<f64>, Particles<f64, 2>)> {
    if !(eta.is_finite() && eta > 0.0) {
        return Err(Error::Usage(format!("stability lattice: η = {eta}")));
    }
    let domain = Domain::uniform(Vector2::zeros(), lattice.size(), Boundary::Periodic)?;
    Ok((
        domain,
        IdealGas::new(GAMMA)?,
        at_rest(lattice.positions(), eta)?,
    ))
}

/// Particles at `x` at rest: unit masses, u = [`U0`], h = η.
pub fn at_rest(x: Vec<Vector2<f64>>, eta: f64) -> Result<Particles<f64, 2>> {
    let count = x.len();
    Ok(Particles::new(ParticleInit {
        v: vec![Vector2::zeros(); count],
        m: vec![1.0; count],
        u: vec![U0; count],
        h: vec![eta; count],
        x,
    })?)
}

/// The assembled Jacobian and what it was taken of.
#[derive(Clone, Debug)]
pub struct Jacobian {
    pub lattice: Lattice,
    pub eta: f64,
    /// ∂a_(i,a)/∂x_(j,b) at row 2i + a, column 2j + b.
    pub j: Mat<f64>,
    /// Equilibrium density and pressure (the library's summation density at the lattice).
    pub rho: f64,
    pub p: f64,
    /// max_i |a_i| at the lattice, in units of P/(ρ Δx): the residual force of the equilibrium.
    pub a_rest: f64,
}

/// The Jacobian of `scheme` (its h mode set to fixed h = η Δx) on `lattice`, by central
/// differences with step `step` Δx.
pub fn jacobian<S: ForceScheme<f64, 2>>(
    scheme: S,
    lattice: Lattice,
    eta: f64,
    step: f64,
) -> Result<Jacobian> {
    let (domain, eos, particles) = lattice_scene(lattice, eta)?;
    let (mut sim, a_max) = evaluated_at_rest(scheme, domain, eos, particles)?;
    let (rho, p) = (sim.particles().rho[0], sim.particles().p[0]);
    let a_rest = a_max / (p / rho);
    let j = difference_jacobian(&mut sim, step)?;
    Ok(Jacobian {
        lattice,
        eta,
        j,
        rho,
        p,
        a_rest,
    })
}

/// A simulation of `scheme` on the state at rest (no reordering of the particles, so rows and
/// columns of a Jacobian follow the particles' indices), evaluated once, and max_i |a_i| there.
pub fn evaluated_at_rest<S: ForceScheme<f64, 2>>(
    scheme: S,
    domain: Domain<f64, 2>,
    eos: IdealGas<f64>,
    particles: Particles<f64, 2>,
) -> Result<(Simulation<f64, 2, S>, f64)> {
    let config = RunConfig {
        sort_every: 0,
        skin: 0.0,
        ..RunConfig::default()
    };
    let mut sim = Simulation::new(scheme, domain, eos, particles, config)?;
    sim.evaluate()?;
    let a_max = sim
        .derivatives()
        .a
        .iter()
        .map(|a| a.norm())
        .fold(0.0, f64::max);
    Ok((sim, a_max))
}

/// max_{r<c} |J_rc − J_cr| over max |J_rc|: 0 for a symmetric matrix.
pub fn asymmetry(j: &Mat<f64>) -> f64 {
    let mut asym = 0.0f64;
    for c in 0..j.ncols() {
        for r in 0..c {
            asym = asym.max((j[(r, c)] - j[(c, r)]).abs());
        }
    }
    asym / max_abs(j).max(f64::MIN_POSITIVE)
}

/// ∂a_(i,a)/∂x_(j,b) of `sim` at its current positions (row 2i + a, column 2j + b), by central
/// differences with step `step`: J e_(j,b) = [a(x + δ e_(j,b)) − a(x − δ e_(j,b))] / (2δ). Every
/// evaluation starts from the smoothing lengths the particles have on entry (a fixed-h scheme
/// keeps them; an adaptive one re-converges from them); the positions and h are restored.
pub fn difference_jacobian<S: ForceScheme<f64, 2>>(
    sim: &mut Simulation<f64, 2, S>,
    step: f64,
) -> Result<Mat<f64>> {
    let count = sim.particles().len();
    let h0 = sim.particles().h.clone();
    let mut j = Mat::<f64>::zeros(2 * count, 2 * count);
    for col in 0..2 * count {
        let (k, b) = (col / 2, col % 2);
        let x0 = sim.particles().x[k][b];
        let mut accel = |x: f64| -> Result<Vec<Vector2<f64>>> {
            sim.particles_mut().x[k][b] = x;
            sim.particles_mut().h.copy_from_slice(&h0);
            sim.evaluate()?;
            Ok(sim.derivatives().a.clone())
        };
        let plus = accel(x0 + step)?;
        let minus = accel(x0 - step)?;
        sim.particles_mut().x[k][b] = x0;
        for (i, (ap, am)) in plus.iter().zip(&minus).enumerate() {
            for a in 0..2 {
                j[(2 * i + a, col)] = (ap[a] - am[a]) / (2.0 * step);
            }
        }
    }
    sim.particles_mut().h.copy_from_slice(&h0);
    Ok(j)
}

/// The Jacobian of `scheme` at η on the `n × n` lattice, fixed h.
pub fn scheme_jacobian(scheme: SpectrumScheme, lattice: Lattice, eta: f64) -> Result<Jacobian> {
    let side = lattice.size().min();
    if side <= 2.0 * scheme.reach() * eta {
        return Err(Error::Usage(format!(
            "stability lattice: the box side {side:.2} is not wider than twice the reach {:.2} h of {}",
            scheme.reach(),
            scheme.label(eta)
        )));
    }
    let fixed = HMode::Fixed { eta };
    fn sph<K: Kernel<f64>>(k: K, fixed: HMode, n: Lattice, eta: f64) -> Result<Jacobian> {
        let mut s = StandardSph::eq10(k, eta);
        s.h_mode = fixed;
        jacobian(s, n, eta, STEP)
    }
    fn cw03<K: Kernel<f64>>(k: K, fixed: HMode, n: Lattice, eta: f64) -> Result<Jacobian> {
        let mut s = Gsph::cw03(k, Exact::default(), eta);
        s.h_mode = fixed;
        jacobian(s, n, eta, STEP)
    }
    match scheme {
        SpectrumScheme::Sph(k) => match k {
            KernelChoice::M4 => sph(CubicSpline, fixed, lattice, eta),
            KernelChoice::WendlandC2 => sph(WendlandC2, fixed, lattice, eta),
            KernelChoice::WendlandC4 => sph(WendlandC4, fixed, lattice, eta),
            KernelChoice::Gaussian => sph(Gaussian, fixed, lattice, eta),
        },
        SpectrumScheme::Cw03(k) => match k {
            KernelChoice::M4 => cw03(CubicSpline, fixed, lattice, eta),
            KernelChoice::WendlandC2 => cw03(WendlandC2, fixed, lattice, eta),
            KernelChoice::WendlandC4 => cw03(WendlandC4, fixed, lattice, eta),
            KernelChoice::Gaussian => cw03(Gaussian, fixed, lattice, eta),
        },
        SpectrumScheme::Gsph1Linear => {
            let mut s = Gsph::i02(Gaussian, Linear, Exact::default(), Order::First, eta);
            s.h_mode = fixed;
            jacobian(s, lattice, eta, STEP)
        }
        SpectrumScheme::Gsph1Point => {
            let mut s = Gsph::i02(Gaussian, Point, Exact::default(), Order::First, eta);
            s.h_mode = fixed;
            jacobian(s, lattice, eta, STEP)
        }
    }
}

/// The spectrum ω² = −λ(J) and how it was computed.
#[derive(Clone, Debug)]
pub struct Spectrum {
    /// ω², sorted by real part.
    pub omega2: Vec<c64>,
    /// max |J − Jᵀ| / max |J|.
    pub asymmetry: f64,
    /// Whether the symmetric solver was used (`asymmetry ≤ SYMMETRY_TOL`).
    pub symmetric: bool,
}

fn max_abs(m: &Mat<f64>) -> f64 {
    let mut s = 0.0f64;
    for c in 0..m.ncols() {
        for r in 0..m.nrows() {
            s = s.max(m[(r, c)].abs());
        }
    }
    s
}

fn sort_by_re(v: &mut [c64]) {
    v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
}

/// ω² of the Jacobian by faer (symmetric solver on ½(J + Jᵀ) when J is symmetric to
/// [`SYMMETRY_TOL`], the general solver on J otherwise).
pub fn spectrum(jac: &Jacobian) -> Result<Spectrum> {
    let j = &jac.j;
    let size = j.nrows();
    let asymmetry = asymmetry(j);
    let symmetric = asymmetry <= SYMMETRY_TOL;
    let mut omega2: Vec<c64> = if symmetric {
        let sym = Mat::<f64>::from_fn(size, size, |r, c| 0.5 * (j[(r, c)] + j[(c, r)]));
        sym.self_adjoint_eigenvalues(Side::Lower)
            .map_err(Error::Eigen)?
            .into_iter()
            .map(|l| c64::new(-l, 0.0))
            .collect()
    } else {
        j.eigenvalues()
            .map_err(Error::Eigen)?
            .into_iter()
            .map(|l| -l)
            .collect()
    };
    sort_by_re(&mut omega2);
    Ok(Spectrum {
        omega2,
        asymmetry,
        symmetric,
    })
}

/// Eigenvalues of a complex 2 × 2 matrix [[a, b], [c, d]].
fn eig2(a: c64, b: c64, c: c64, d: c64) -> [c64; 2] {
    let half_tr = (a + d) * 0.5;
    let disc = (half_tr * half_tr - (a * d - b * c)).sqrt();
    [half_tr - disc, half_tr + disc]
}

/// ω² from the Fourier sums of the Jacobian's blocks: for every lattice k, the eigenvalues of
/// −M(k), M(k) = Σ_j J_(0,j) e^{i k·(x_j − x_0)} (see the module documentation).
pub fn fourier_blocks(jac: &Jacobian) -> Vec<c64> {
    let lattice = jac.lattice;
    let mut out = Vec::with_capacity(2 * lattice.len());
    for k in lattice.wavevectors() {
        let mut m = [[c64::new(0.0, 0.0); 2]; 2];
        for jdx in 0..lattice.len() {
            // x_j − x_0 as an unwrapped lattice vector (box periods drop out of the phase).
            let r = lattice.vector(jdx);
            let phase = c64::new(0.0, k.dot(&r)).exp();
            for (a, row) in m.iter_mut().enumerate() {
                for (b, e) in row.iter_mut().enumerate() {
                    *e += phase * jac.j[(a, 2 * jdx + b)];
                }
            }
        }
        out.extend(eig2(-m[0][0], -m[0][1], -m[1][0], -m[1][1]));
    }
    sort_by_re(&mut out);
    out
}

/// W''(r) by the central difference of the analytic ∂W/∂r with step 10⁻⁵ h.
fn d2w_dr2<K: Kernel<f64>>(k: &K, r: f64, h: f64) -> f64 {
    let d = 1e-5 * h;
    (k.dw_dr::<2>(r + d, h) - k.dw_dr::<2>(r - d, h)) / (2.0 * d)
}

/// The lattice sum of standard SPH (Eq. 10, all h = η Δx, u fixed, m = 1) from the kernel
/// alone: the lattice vectors r ≠ 0 within the support with ∇W(r) and the Hessian H(r), and
/// the equilibrium ρ₀, A₀ = P₀/ρ₀².
#[derive(Clone, Debug)]
pub struct LatticeSum {
    /// (r, ∇W(r), H(r)).
    terms: Vec<(Vector2<f64>, Vector2<f64>, Matrix2<f64>)>,
    pub rho0: f64,
    pub p0: f64,
}

impl LatticeSum {
    pub fn new<K: Kernel<f64>>(kernel: &K, lattice: Lattice, eta: f64) -> Self {
        let h = eta;
        let mut rho0 = kernel.w::<2>(0.0, h);
        let mut terms = Vec::new();
        for r in lattice.vectors_within(kernel.support() * h) {
            let len = r.norm();
            rho0 += kernel.w::<2>(len, h);
            let e = r / len;
            let dw = kernel.dw_dr::<2>(len, h);
            let radial = e * e.transpose();
            let hess =
                radial * d2w_dr2(kernel, len, h) + (Matrix2::identity() - radial) * (dw / len);
            terms.push((r, e * dw, hess));
        }
        Self {
            terms,
            rho0,
            p0: (GAMMA - 1.0) * rho0 * U0,
        }
    }

    /// The matrix whose eigenvalues are ω²(k): m² A' S Sᵀ + 2 m A₀ Σ_r (1 − cos k·r) H(r).
    pub fn omega2_matrix(&self, k: &Vector2<f64>) -> Matrix2<f64> {
        let a0 = self.p0 / (self.rho0 * self.rho0);
        let a_prime = -a0 / self.rho0;
        let mut s = Vector2::zeros();
        let mut t = Matrix2::zeros();
        for (r, grad, hess) in &self.terms {
            let kr = k.dot(r);
            s += grad * kr.sin();
            t += hess * (1.0 - kr.cos());
        }
        s * s.transpose() * a_prime + t * (2.0 * a0)
    }

    /// The two ω² at k.
    pub fn omega2(&self, k: &Vector2<f64>) -> [c64; 2] {
        let w = self.omega2_matrix(k);
        let c = |x: f64| c64::new(x, 0.0);
        eig2(c(w[(0, 0)]), c(w[(0, 1)]), c(w[(1, 0)]), c(w[(1, 1)]))
    }

    /// ω² over the wavevectors of `lattice`, sorted.
    pub fn spectrum(&self, lattice: &Lattice) -> Vec<c64> {
        let mut out: Vec<c64> = lattice
            .wavevectors()
            .flat_map(|k| self.omega2(&k))
            .collect();
        sort_by_re(&mut out);
        out
    }

    /// The most negative ω² over c² k_N² on the wavevectors of `lattice` with |k| ≥ `k_min`
    /// (in units of π/Δx), and its k in units of π/Δx.
    pub fn most_unstable(&self, lattice: &Lattice, k_min: f64) -> (f64, Vector2<f64>) {
        let kn2 = std::f64::consts::PI * std::f64::consts::PI;
        let mut best = (f64::INFINITY, Vector2::zeros());
        for k in lattice
            .wavevectors()
            .filter(|k| k.norm() >= k_min * std::f64::consts::PI)
        {
            let w = self.omega2(&k)[0].re / (self.p0 / self.rho0 * kn2);
            if w < best.0 {
                best = (w, k / std::f64::consts::PI);
            }
        }
        best
    }
}

/// [`LatticeSum::new`] for a [`KernelChoice`].
pub fn lattice_sum(kernel: KernelChoice, lattice: Lattice, eta: f64) -> LatticeSum {
    match kernel {
        KernelChoice::M4 => LatticeSum::new(&CubicSpline, lattice, eta),
        KernelChoice::WendlandC2 => LatticeSum::new(&WendlandC2, lattice, eta),
        KernelChoice::WendlandC4 => LatticeSum::new(&WendlandC4, lattice, eta),
        KernelChoice::Gaussian => LatticeSum::new(&Gaussian, lattice, eta),
    }
}

/// The largest eigenvalue-by-eigenvalue difference of two sorted spectra of equal length over
/// the spectral radius of the first (∞ for different lengths).
pub fn spectrum_difference(a: &[c64], b: &[c64]) -> f64 {
    if a.len() != b.len() || a.is_empty() {
        return f64::INFINITY;
    }
    let radius = a.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let diff = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max);
    diff / radius.max(f64::MIN_POSITIVE)
}

/// The most negative Re ω² over c² k_N² (c² = P/ρ, k_N = π/Δx).
pub fn min_omega2(omega2: &[c64], p_over_rho: f64) -> f64 {
    let kn2 = std::f64::consts::PI * std::f64::consts::PI;
    omega2.iter().map(|z| z.re).fold(f64::INFINITY, f64::min) / (p_over_rho * kn2)
}
