//! Stability where methods fail: the linear-stability spectrum of a uniform lattice (the pairing
//! instability), and strong shocks (Toro's tests, the oscillations of the slope limiters).
//!
//! # Linear spectrum ([`spectrum`])
//!
//! The Jacobian ∂a/∂x of each scheme on a periodic `n × n` lattice (square, hexagonal) at rest (fixed
//! h = η Δx, u held fixed), its eigenvalues by faer, ω² = −λ, checked against the block-circulant
//! spectra (the Fourier sum of the Jacobian's blocks for every scheme; for standard SPH the lattice
//! sum derived from the equations, computed from the kernel alone).
//!
//! The pairing chart: for standard SPH (Eq. 10) with each kernel, on the square and the
//! hexagonal lattice, the most negative ω² over c² k_N² (c² = P/ρ, k_N = π/Δx) against η, over
//! all modes and over the lattice-scale modes |k| ≥ k_N/2 ([`spectrum::PAIRING_K_MIN`]), the
//! pairing measure (from the lattice sum, which equals faer's spectrum to 10⁻⁸). Dehnen & Aly
//! (2012, MNRAS 425, 1068) showed in 3-D that the B-splines become unstable beyond a neighbour
//! number and the Wendland kernels do not, the instability following the sign of the kernel's
//! Fourier transform. The square lattice has negative ω² for every kernel at every charted η
//! (it is not a stable arrangement of SPH particles), so the claims are taken on the hexagonal
//! lattice. Asserted there: M4 has no pairing mode at the smallest charted η and one at the
//! largest; the deepest pairing mode of each Wendland kernel over the range is shallower than
//! M4's. Reported, not asserted: whether the Wendland kernels are free of pairing modes. On this
//! 2-D lattice with u held fixed they are not quite (C4 at three η with ω² ≈ −2 × 10⁻⁶ c² k_N²,
//! C2 at six η down to −4 × 10⁻³), unlike Dehnen & Aly's 3-D result. The M4 threshold η*
//! (bisection on the lattice sum between the last η without and the first with a pairing mode)
//! is reported with its neighbour number π (2η*)².
//!
//! The GSPH schemes at first order (CW03, I02 with the linear and the point interpolant) are
//! linear in the positions at v = 0 (P* is a smooth function of the two pressures when the
//! velocities are equal), so their Jacobian is a linearisation and its spectrum is charted too.
//! The second-order schemes are not: their limited slopes are homogeneous of degree one but
//! not linear in the perturbation, so they are not charted.
//!
//! # Nonlinear pairing ([`pairing`])
//!
//! Standard SPH on the hexagonal lattice with small random offsets, run for 200 Δx/c: the
//! smallest pair distance against the linear chart's verdict for each kernel and η.
//!
//! # Sedov-Taylor blast ([`sedov`])
//!
//! A 2-D point blast against the self-similar radius ξ0 (E t²/ρ0)^{1/4} (ξ0 from the similarity
//! equations) and its exponent ½, for the four families.
//!
//! # Largest stable Courant number ([`courant`])
//!
//! For the four families on Sod's tube and on the shear layer, by a scan and a bisection with
//! the force criterion off; asserted: the default [`gsph::COURANT`] is stable.
//!
//! # The two-layer state of Fig. 2 ([`interface`])
//!
//! The Jacobian of the flat two-layer state, its modes, and whether the mode carrying the Fig. 2
//! seed predicts the first zero crossing of the Fig. 2 amplitude (reported; it does not).
//!
//! # Strong shocks ([`shocks`])
//!
//! Toro's tests 1-5 for every scheme and solver, and the total-variation excess at the Sod shock
//! of I02 GSPH second order with each limiter. Asserted: every scheme completes Toro's test 1;
//! at the Sod shock the unlimited reconstruction leaves a larger non-monotone variation right of
//! the contact ([`shocks::ShockMetrics::shock_oscillation`]) than minmod. Reported against
//! [`OSCILLATION`]: whether minmod's profile is monotone there (it is not, at the 10 % level).

pub mod courant;
pub mod interface;
pub mod output;
pub mod pairing;
pub mod sedov;
pub mod shocks;
pub mod spectrum;

use std::path::Path;

use rayon::prelude::*;

use crate::error::Result;
use crate::report::{Cmp, Row};
use gsph::select::SchemeSpec;
use shocks::{ShockRun, TORO_T};
use spectrum::{KernelChoice, Lattice, LatticeKind, SpectrumScheme};

const CHECK: &str = "stability";

/// Non-monotone variation, over the shock's density jump, above which a profile counts as
/// oscillating: one overshoot and one undershoot of 1 % of the jump each add 2 × 2 × 0.01.
pub const OSCILLATION: f64 = 0.04;

/// Sizes and ranges of the check.
#[derive(Clone, Debug)]
pub struct Config {
    /// Lattice side (n × n particles).
    pub n: usize,
    /// Lattices of the standard-SPH chart (the GSPH spectra use the hexagonal one).
    pub lattices: Vec<LatticeKind>,
    /// η of the standard-SPH pairing chart.
    pub etas: Vec<f64>,
    pub kernels: Vec<KernelChoice>,
    /// GSPH spectra: scheme and its η values.
    pub gsph: Vec<(SpectrumScheme, Vec<f64>)>,
    /// 1-D particles of the Toro tubes.
    pub shock_n: usize,
    /// Schemes of the Toro runs.
    pub shock_schemes: Vec<SchemeSpec>,
    /// Toro tests run (1-5).
    pub toro_tests: Vec<usize>,
    /// The nonlinear pairing runs (none if `None`).
    pub pairing: Option<pairing::PairingConfig>,
    /// The Sedov blasts (none if `None`).
    pub sedov: Option<sedov::Config>,
    /// The Courant searches: scheme and test.
    pub courant: Vec<(SchemeSpec, courant::Test)>,
    /// The spectrum of the flat two-layer state of Fig. 2 (none if `None`).
    pub interface: Option<interface::Config>,
}

/// The four families at their defaults: `sph`, `cw03/exact`, `gsph1/exact/linear`,
/// `gsph2/exact/linear/minmod`.
pub fn families() -> Vec<SchemeSpec> {
    gsph::select::Family::ALL
        .iter()
        .map(|f| SchemeSpec::of(*f))
        .collect()
}

/// η = 1.05, 1.15, …, `hi`: values whose lattice distances miss the kernels' break points (see
/// [`spectrum`]).
pub fn eta_grid(hi: f64) -> Vec<f64> {
    (0..)
        .map(|k| 1.05 + 0.1 * k as f64)
        .take_while(|&e| e <= hi + 1e-9)
        .map(|e| (e * 100.0).round() / 100.0)
        .collect()
}

impl Config {
    /// The main job's sizes: a 16 × 16 lattice, η up to 2.45 (N_ngb = π(2η)² ≈ 75 for the
    /// compact kernels), 400-particle Toro tubes.
    pub fn standard() -> Result<Self> {
        let gsph_etas = vec![1.25, 1.45, 1.65];
        Ok(Self {
            n: 16,
            lattices: vec![LatticeKind::Square, LatticeKind::Hexagonal],
            etas: eta_grid(2.45),
            kernels: KernelChoice::ALL.to_vec(),
            gsph: vec![
                (SpectrumScheme::Cw03(KernelChoice::M4), gsph_etas.clone()),
                (SpectrumScheme::Gsph1Linear, gsph_etas.clone()),
                (SpectrumScheme::Gsph1Point, gsph_etas),
            ],
            shock_n: 400,
            shock_schemes: shocks::all_schemes()?,
            toro_tests: (1..=5).collect(),
            pairing: Some(pairing::PairingConfig::standard()),
            sedov: Some(sedov::standard()?),
            courant: [courant::Test::Sod, courant::Test::Shear]
                .into_iter()
                .flat_map(|t| families().into_iter().map(move |s| (s, t)))
                .collect(),
            interface: Some(interface::standard()),
        })
    }
}

/// One spectrum of the chart.
#[derive(Clone, Debug)]
pub struct ChartCell {
    pub scheme: SpectrumScheme,
    pub lattice: LatticeKind,
    pub eta: f64,
    /// Most negative Re ω² / (c² k_N²) of the faer spectrum.
    pub min_omega2: f64,
    /// The same from the lattice sum (standard SPH only).
    pub min_omega2_sum: Option<f64>,
    /// Largest difference faer − lattice sum over the spectral radius (standard SPH only).
    pub residual_sum: Option<f64>,
    /// Largest difference faer − Fourier sum of the blocks over the spectral radius.
    pub residual_blocks: f64,
    /// Largest |Im ω²| over the spectral radius.
    pub max_imag: f64,
    pub asymmetry: f64,
    pub symmetric: bool,
    /// Residual force of the equilibrium, max |a| ρ Δx / P.
    pub a_rest: f64,
    /// Most negative ω² / (c² k_N²) of the lattice sum at |k| ≥ [`spectrum::PAIRING_K_MIN`] k_N,
    /// the pairing measure (standard SPH only).
    pub pairing: Option<f64>,
    /// The most unstable k of the lattice sum in units of π/Δx (standard SPH only).
    pub k_unstable: Option<[f64; 2]>,
}

/// The spectrum of `scheme` at η on `lattice` and its checks.
pub fn chart_cell(scheme: SpectrumScheme, lattice: Lattice, eta: f64) -> Result<ChartCell> {
    let jac = spectrum::scheme_jacobian(scheme, lattice, eta)?;
    let spec = spectrum::spectrum(&jac)?;
    let c2 = jac.p / jac.rho;
    let radius = spec.omega2.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let blocks = spectrum::fourier_blocks(&jac);
    let (min_sum, residual_sum, k_unstable, pairing) = match scheme {
        SpectrumScheme::Sph(kernel) => {
            let sum = spectrum::lattice_sum(kernel, lattice, eta);
            let (w, k) = sum.most_unstable(&lattice, 0.0);
            let (short, _) = sum.most_unstable(&lattice, spectrum::PAIRING_K_MIN);
            (
                Some(w),
                Some(spectrum::spectrum_difference(
                    &spec.omega2,
                    &sum.spectrum(&lattice),
                )),
                Some([k[0], k[1]]),
                Some(short),
            )
        }
        _ => (None, None, None, None),
    };
    Ok(ChartCell {
        scheme,
        lattice: lattice.kind,
        eta,
        min_omega2: spectrum::min_omega2(&spec.omega2, c2),
        min_omega2_sum: min_sum,
        residual_sum,
        residual_blocks: spectrum::spectrum_difference(&spec.omega2, &blocks),
        max_imag: spec.omega2.iter().map(|z| z.im.abs()).fold(0.0, f64::max) / radius,
        asymmetry: spec.asymmetry,
        symmetric: spec.symmetric,
        a_rest: jac.a_rest,
        pairing,
        k_unstable,
    })
}

/// η* of `kernel` between `lo` without and `hi` with a pairing mode (lattice sum on the
/// wavevectors of `lattice`, |k| ≥ [`spectrum::PAIRING_K_MIN`] k_N), by bisection to 10⁻⁴.
pub fn pairing_threshold(kernel: KernelChoice, lattice: Lattice, mut lo: f64, mut hi: f64) -> f64 {
    while hi - lo > 1e-4 {
        let mid = 0.5 * (lo + hi);
        let sum = spectrum::lattice_sum(kernel, lattice, mid);
        if sum.most_unstable(&lattice, spectrum::PAIRING_K_MIN).0 < -spectrum::UNSTABLE_TOL {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Everything the check computes.
#[derive(Debug)]
pub struct Results {
    pub chart: Vec<ChartCell>,
    pub toro: Vec<ShockRun>,
    /// Sod with each limiter of [`shocks::limiter_schemes`].
    pub limiters: Vec<ShockRun>,
    pub pairing: Vec<pairing::PairingRun>,
    pub sedov: Vec<sedov::SedovRun>,
    pub courant: Vec<courant::Search>,
    pub interface: Vec<interface::InterfaceMode>,
}

/// Runs the spectra and the tubes of `config`.
pub fn compute(config: &Config) -> Result<Results> {
    let mut jobs: Vec<(SpectrumScheme, Lattice, f64)> = Vec::new();
    for &kind in &config.lattices {
        let lattice = Lattice::new(kind, config.n)?;
        for &k in &config.kernels {
            jobs.extend(
                config
                    .etas
                    .iter()
                    .map(|&e| (SpectrumScheme::Sph(k), lattice, e)),
            );
        }
    }
    let hex = Lattice::new(LatticeKind::Hexagonal, config.n)?;
    for (s, etas) in &config.gsph {
        jobs.extend(etas.iter().map(|&e| (*s, hex, e)));
    }
    let chart = jobs
        .par_iter()
        .map(|&(s, l, e)| chart_cell(s, l, e))
        .collect::<Result<Vec<_>>>()?;
    let mut tubes: Vec<(SchemeSpec, usize)> = Vec::new();
    for s in &config.shock_schemes {
        tubes.extend(config.toro_tests.iter().map(|&k| (*s, k)));
    }
    let toro = tubes
        .par_iter()
        .map(|(s, k)| shocks::run_tube(s, *k, config.shock_n, TORO_T[k - 1]))
        .collect::<Result<Vec<_>>>()?;
    let limiters = shocks::limiter_schemes()?
        .par_iter()
        .map(|s| shocks::run_tube(s, 1, shocks::SOD_N, shocks::SOD_T))
        .collect::<Result<Vec<_>>>()?;
    let pairing = match &config.pairing {
        Some(p) => pairing::run_cells(p)?,
        None => Vec::new(),
    };
    let sedov = match &config.sedov {
        Some(s) => sedov::compute(s)?,
        None => Vec::new(),
    };
    let courant = config
        .courant
        .iter()
        .map(|(s, t)| courant::search(s, *t))
        .collect::<Result<Vec<_>>>()?;
    let interface = match &config.interface {
        Some(c) => interface::compute(c)?,
        None => Vec::new(),
    };
    Ok(Results {
        chart,
        toro,
        limiters,
        pairing,
        sedov,
        courant,
        interface,
    })
}

fn fold_max(it: impl Iterator<Item = f64>) -> f64 {
    it.fold(f64::NEG_INFINITY, f64::max)
}

/// The rows of `results`.
pub fn rows(config: &Config, results: &Results) -> Vec<Row> {
    let mut rows = Vec::new();
    let row = |scheme: &str, claim: &str, metric: &str, value: f64, cmp: Cmp| {
        Row::new(CHECK, scheme, claim, metric, value, cmp)
    };
    let range = |etas: &[f64], kind: LatticeKind| {
        format!(
            "eta in [{}, {}], {}x{} {} lattice",
            etas.first().copied().unwrap_or(f64::NAN),
            etas.last().copied().unwrap_or(f64::NAN),
            config.n,
            config.n,
            kind.name()
        )
    };
    let groups: Vec<(SpectrumScheme, LatticeKind)> = {
        let mut g: Vec<(SpectrumScheme, LatticeKind)> = Vec::new();
        for c in &results.chart {
            if !g.contains(&(c.scheme, c.lattice)) {
                g.push((c.scheme, c.lattice));
            }
        }
        g
    };
    for (scheme, kind) in groups {
        let Ok(lattice) = Lattice::new(kind, config.n) else {
            continue;
        };
        let cells: Vec<&ChartCell> = results
            .chart
            .iter()
            .filter(|c| c.scheme == scheme && c.lattice == kind)
            .collect();
        let etas: Vec<f64> = cells.iter().map(|c| c.eta).collect();
        let name = scheme.label(etas[0]);
        let name = name.replace(&format!("eta={}", etas[0]), "eta=*") + "/fixed-h/" + kind.name();
        rows.push(row(
            &name,
            &format!("the lattice is an equilibrium ({})", range(&etas, kind)),
            "max |a| rho dx / P at rest",
            fold_max(cells.iter().map(|c| c.a_rest)),
            Cmp::Below(1e-10),
        ));
        rows.push(row(
            &name,
            "faer spectrum of the Jacobian = Fourier sum of its blocks (block-circulant)",
            "max |dw2| / spectral radius",
            fold_max(cells.iter().map(|c| c.residual_blocks)),
            Cmp::Below(spectrum::SPECTRUM_TOL),
        ));
        if let SpectrumScheme::Sph(kernel) = scheme {
            rows.push(row(
                &name,
                "faer spectrum of the Jacobian = lattice sum from the kernel (independent)",
                "max |dw2| / spectral radius",
                fold_max(cells.iter().filter_map(|c| c.residual_sum)),
                Cmp::Below(spectrum::SPECTRUM_TOL),
            ));
            rows.push(row(
                &name,
                "the Jacobian is symmetric (the force derives from a potential)",
                "max |J - J^T| / max |J|",
                fold_max(cells.iter().map(|c| c.asymmetry)),
                Cmp::Below(spectrum::SYMMETRY_TOL),
            ));
            let worst = cells
                .iter()
                .map(|c| c.min_omega2)
                .fold(f64::INFINITY, f64::min);
            let pairing: Vec<f64> = cells
                .iter()
                .map(|c| c.pairing.unwrap_or(f64::NAN))
                .collect();
            let worst_pairing = pairing.iter().copied().fold(f64::INFINITY, f64::min);
            rows.push(row(
                &name,
                &format!("most negative w2, any k ({})", range(&etas, kind)),
                "min w2 / (c^2 k_N^2) over the range",
                worst,
                Cmp::Info,
            ));
            let hex = kind == LatticeKind::Hexagonal;
            let pairing_metric = "min w2 / (c^2 k_N^2) at |k| >= k_N/2 over the range";
            let pairing_claim = format!(
                "no pairing mode, w2 < 0 at |k| >= k_N/2 ({}; Dehnen & Aly 2012)",
                range(&etas, kind)
            );
            rows.push(row(
                &name,
                &pairing_claim,
                pairing_metric,
                worst_pairing,
                Cmp::Info,
            ));
            if kernel == KernelChoice::M4 && hex {
                rows.push(row(
                    &name,
                    &format!(
                        "M4 does not pair at the smallest eta, {}",
                        etas.first().copied().unwrap_or(f64::NAN)
                    ),
                    "min w2 / (c^2 k_N^2) at |k| >= k_N/2",
                    pairing.first().copied().unwrap_or(f64::NAN),
                    Cmp::Above(-spectrum::UNSTABLE_TOL),
                ));
                rows.push(row(
                    &name,
                    &format!(
                        "M4 pairs at the largest eta, {} (B-splines pair beyond a neighbour number, Dehnen & Aly 2012)",
                        etas.last().copied().unwrap_or(f64::NAN)
                    ),
                    "min w2 / (c^2 k_N^2) at |k| >= k_N/2",
                    pairing.last().copied().unwrap_or(f64::NAN),
                    Cmp::Below(-spectrum::UNSTABLE_TOL),
                ));
            }
            let unstable: Vec<f64> = cells
                .iter()
                .zip(&pairing)
                .filter(|(_, w)| **w < -spectrum::UNSTABLE_TOL)
                .map(|(c, _)| c.eta)
                .collect();
            rows.push(row(
                &name,
                &format!("eta with a pairing mode: {unstable:?}"),
                "count of eta with w2 < 0 at |k| >= k_N/2",
                unstable.len() as f64,
                Cmp::Info,
            ));
            if let Some(first) = pairing.iter().position(|w| *w < -spectrum::UNSTABLE_TOL) {
                let threshold = if first > 0 {
                    pairing_threshold(kernel, lattice, cells[first - 1].eta, cells[first].eta)
                } else {
                    f64::NAN
                };
                rows.push(row(
                    &name,
                    "pairing threshold eta* (first eta with a pairing mode, bisection on the lattice sum)",
                    "eta* = h/dx",
                    threshold,
                    Cmp::Info,
                ));
                rows.push(row(
                    &name,
                    "pairing threshold as a neighbour number",
                    "pi (support eta*)^2",
                    std::f64::consts::PI * (kernel.support() * threshold).powi(2),
                    Cmp::Info,
                ));
            }
        } else {
            for c in &cells {
                rows.push(row(
                    &scheme.label(c.eta),
                    &format!(
                        "most negative w2, {} solver, asymmetry {:.1e}",
                        if c.symmetric { "symmetric" } else { "general" },
                        c.asymmetry
                    ),
                    "min Re w2 / (c^2 k_N^2)",
                    c.min_omega2,
                    Cmp::Info,
                ));
            }
        }
    }
    let hex_pairing = |k: KernelChoice| {
        results
            .chart
            .iter()
            .filter(|c| c.scheme == SpectrumScheme::Sph(k) && c.lattice == LatticeKind::Hexagonal)
            .filter_map(|c| c.pairing)
            .fold(f64::INFINITY, f64::min)
    };
    let m4 = hex_pairing(KernelChoice::M4);
    for k in [KernelChoice::WendlandC2, KernelChoice::WendlandC4] {
        let w = hex_pairing(k);
        if w.is_finite() && m4.is_finite() {
            rows.push(row(
                &format!("sph/kernel={}/gradh=off/fixed-h/hexagonal", k.name()),
                &format!(
                    "the deepest pairing mode is shallower than M4's ({m4:.3e}) over the same eta (Dehnen & Aly 2012: Wendland kernels are stable, B-splines are not)"
                ),
                "min w2 / (c^2 k_N^2) at |k| >= k_N/2",
                w,
                Cmp::Above(m4),
            ));
        }
    }
    for run in &results.toro {
        let claim = format!("Toro test {} to t = {}", run.test, run.t_end);
        match run.outcome.metrics() {
            Some(m) => {
                rows.push(row(
                    &run.spec,
                    &claim,
                    &format!(
                        "L1(rho)/mean rho; max excess {:.3}, min P/min P_exact {:.3}",
                        m.overshoot, m.min_p
                    ),
                    m.l1_rho,
                    Cmp::Info,
                ));
            }
            None => rows.push(row(
                &run.spec,
                &claim,
                &run.outcome.to_string(),
                f64::NAN,
                Cmp::Info,
            )),
        }
        if run.test == 1 {
            rows.push(row(
                &run.spec,
                "every scheme survives Toro test 1 (Sod)",
                "completed (1) or stopped with an error (0)",
                if run.outcome.metrics().is_some() {
                    1.0
                } else {
                    0.0
                },
                Cmp::Above(0.5),
            ));
        }
    }
    for run in &results.limiters {
        let tv = run.outcome.metrics().map_or(f64::NAN, |m| m.tv_excess);
        let osc = run
            .outcome
            .metrics()
            .map_or(f64::NAN, |m| m.shock_oscillation);
        let minmod = results
            .limiters
            .iter()
            .find(|r| r.spec.ends_with("/minmod"))
            .and_then(|r| r.outcome.metrics())
            .map_or(f64::NAN, |m| m.shock_oscillation);
        let cmp = if run.spec.ends_with("/unlimited") {
            Cmp::Above(minmod)
        } else {
            Cmp::Info
        };
        rows.push(row(
            &run.spec,
            &format!(
                "Sod at t = {}: {}",
                run.t_end,
                if run.spec.ends_with("/unlimited") {
                    "the unlimited reconstruction oscillates more than minmod".to_string()
                } else {
                    format!("non-monotone variation at the shock (monotone: < {OSCILLATION})")
                }
            ),
            &format!(
                "(TV - |net change|) / jump right of the contact; whole-tube TV excess {tv:.4}"
            ),
            osc,
            cmp,
        ));
    }
    if let Some(p) = &config.pairing {
        rows.extend(pairing::rows(p, &results.pairing));
    }
    rows.extend(sedov::rows(&results.sedov));
    rows.extend(courant::rows(&results.courant));
    if let Some(c) = &config.interface {
        rows.extend(interface::rows(c, &results.interface));
    }
    rows
}

/// The check: computes, writes the outputs into `out` (if given) and returns the rows.
pub fn check(config: &Config, out: Option<&Path>) -> Result<Vec<Row>> {
    let results = compute(config)?;
    if let Some(dir) = out {
        output::write_outputs(config, &results, dir)?;
    }
    Ok(rows(config, &results))
}
