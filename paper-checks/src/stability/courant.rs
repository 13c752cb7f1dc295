//! The largest stable Courant number of each scheme, on Sod's tube and on the smooth shear layer.
//!
//! Every scheme steps with Δt = C min_i h_i / v_sig,i ([`gsph::scheme::courant_step`]). The
//! driver's force criterion C_f √(h/|a|) is switched off here ([`config`]): with it, a large C
//! hands the step to the force criterion and the search would measure that instead.
//!
//! A run at Courant number C is *stable* when it reaches its end time without a typed error and
//! its error measure e(C) is at most [`GROWTH`] times e at [`C_REF`]. Below the stability limit
//! the time error changes e by a fraction (at most 1.3× on Sod's L1 over C = 0.1-1.25 for every
//! scheme); beyond it the step amplifies grid-scale noise by a factor each step and e grows by
//! orders of magnitude within the run, or the run stops with a negative energy.
//!
//! - Sod (Toro's test 1) in 1-D, [`SOD_N`] particles between walls, to t = 0.2; e = L1(ρ) of
//!   [`super::shocks`].
//! - The shear layer of [`gsph::scene::shear_layer`] on a [`SHEAR_NX`]² lattice, to
//!   t = [`SHEAR_T`]; e = the rms over particles of P/P₀ − 1 (P₀ = 2.5, the uniform initial
//!   pressure): the noise the step leaves in a flow that stays in pressure equilibrium.
//!
//! C is scanned on [`SCAN`] (the criterion is evaluated at every point, so a non-monotone
//! answer shows), then bisected to [`C_TOL`] between the last stable point before the first
//! unstable one and that unstable point.

use rayon::prelude::*;

use gsph::RunConfig;
use gsph::scene::shear_layer;
use gsph::select::SchemeSpec;

use super::shocks::{self, SOD_T};
use crate::error::{Error, Result};
use crate::report::{Cmp, Row};

const CHECK: &str = "stability";

/// Particles of the Sod tube, as in the Toro runs of [`super::shocks`].
pub const SOD_N: usize = 400;

/// Lattice side of the shear layer.
pub const SHEAR_NX: usize = 32;

/// End time of the shear layer runs.
pub const SHEAR_T: f64 = 1.0;

/// Initial (uniform) pressure of the shear layer.
const SHEAR_P0: f64 = 2.5;

/// Reference Courant number: a third of the default [`gsph::COURANT`].
pub const C_REF: f64 = 0.1;

/// Largest ratio e(C)/e(C_REF) of a stable run.
pub const GROWTH: f64 = 2.0;

/// Courant numbers of the scan.
pub const SCAN: [f64; 11] = [0.2, 0.3, 0.45, 0.6, 0.8, 1.0, 1.25, 1.5, 2.0, 3.0, 4.0];

/// Width of the final bracket of the bisection.
pub const C_TOL: f64 = 0.02;

/// A step cap of a run: at C ≥ [`C_REF`] the runs here take at most a few thousand steps.
const MAX_STEPS: u64 = 50_000;

/// The scene of a Courant search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Test {
    Sod,
    Shear,
}

impl Test {
    pub fn name(self) -> &'static str {
        match self {
            Test::Sod => "sod",
            Test::Shear => "shear",
        }
    }
    /// What the error measure is.
    pub fn measure(self) -> &'static str {
        match self {
            Test::Sod => "L1(rho)",
            Test::Shear => "rms(P/P0 - 1)",
        }
    }
}

/// The run parameters of the searches: the defaults with the force criterion switched off.
pub fn config() -> RunConfig {
    RunConfig {
        force_factor: 1e100,
        ..RunConfig::default()
    }
}

/// The error measure of one run at Courant number `courant`, or why the run stopped.
pub fn error_measure(
    spec: &SchemeSpec,
    test: Test,
    courant: f64,
) -> Result<std::result::Result<f64, String>> {
    let spec = spec.with_courant(Some(courant));
    match test {
        Test::Sod => {
            let run = shocks::run_tube_with(&spec, 1, SOD_N, SOD_T, config())?;
            Ok(run
                .outcome
                .metrics()
                .map(|m| m.l1_rho)
                .ok_or_else(|| run.outcome.to_string()))
        }
        Test::Shear => {
            let scene = shear_layer::<f64>(SHEAR_NX, spec.eta(2))?;
            let mut sim = spec.simulation(scene, config())?;
            Ok(
                match sim.run_until(SHEAR_T, &mut |s| s.step() < MAX_STEPS) {
                    Err(e) => Err(format!("failed: {e}")),
                    Ok(_) if sim.time() < SHEAR_T * (1.0 - 1e-12) => Err(format!(
                        "stopped after {MAX_STEPS} steps at t = {:.4e}",
                        sim.time()
                    )),
                    Ok(_) => {
                        let p = &sim.particles().p;
                        let sq: f64 = p.iter().map(|p| (p / SHEAR_P0 - 1.0).powi(2)).sum();
                        Ok((sq / p.len() as f64).sqrt())
                    }
                },
            )
        }
    }
}

/// One point of a search: C, the error measure (or why the run stopped), and whether it is
/// stable.
#[derive(Clone, Debug)]
pub struct Point {
    pub courant: f64,
    pub error: std::result::Result<f64, String>,
    pub stable: bool,
}

/// The search of one scheme on one test.
#[derive(Clone, Debug)]
pub struct Search {
    pub spec: String,
    pub test: Test,
    /// The error measure at [`C_REF`].
    pub reference: f64,
    /// The scan, then the bisection points, in the order run.
    pub points: Vec<Point>,
    /// The largest stable C found: the lower end of the final bracket (the largest scanned C
    /// if every point of the scan is stable).
    pub c_max: f64,
    /// Whether every scanned C is stable (`c_max` is then a lower bound).
    pub all_stable: bool,
    /// Whether a stable point of the scan lies above the first unstable one.
    pub non_monotone: bool,
}

impl Search {
    /// The point at `c`, if the search ran it.
    pub fn at(&self, c: f64) -> Option<&Point> {
        self.points.iter().find(|p| p.courant == c)
    }
}

fn point(spec: &SchemeSpec, test: Test, courant: f64, reference: f64) -> Result<Point> {
    let error = error_measure(spec, test, courant)?;
    let stable = matches!(error, Ok(e) if e.is_finite() && e <= GROWTH * reference);
    Ok(Point {
        courant,
        error,
        stable,
    })
}

/// Scans [`SCAN`] (in parallel) and bisects the first transition.
pub fn search(spec: &SchemeSpec, test: Test) -> Result<Search> {
    let reference = error_measure(spec, test, C_REF)?.map_err(|e| {
        Error::Usage(format!(
            "Courant search: {spec} on {} fails at C = {C_REF}: {e}",
            test.name()
        ))
    })?;
    let mut points = SCAN
        .par_iter()
        .map(|&c| point(spec, test, c, reference))
        .collect::<Result<Vec<_>>>()?;
    let first_bad = points.iter().position(|p| !p.stable);
    let non_monotone = first_bad.is_some_and(|i| points[i..].iter().any(|p| p.stable));
    let c_max = match first_bad {
        None => SCAN[SCAN.len() - 1],
        Some(i) => {
            let (mut lo, mut hi) = (if i == 0 { C_REF } else { SCAN[i - 1] }, SCAN[i]);
            while hi - lo > C_TOL {
                let mid = 0.5 * (lo + hi);
                let p = point(spec, test, mid, reference)?;
                if p.stable {
                    lo = mid;
                } else {
                    hi = mid;
                }
                points.push(p);
            }
            lo
        }
    };
    Ok(Search {
        spec: spec.to_string(),
        test,
        reference,
        points,
        c_max,
        all_stable: first_bad.is_none(),
        non_monotone,
    })
}

/// The rows of `searches`: the largest stable C of each (reported) and whether the default
/// [`gsph::COURANT`] is stable (asserted: e(C)/e(C_REF) at the default below [`GROWTH`]).
pub fn rows(searches: &[Search]) -> Vec<Row> {
    let mut rows = Vec::new();
    for s in searches {
        let label = format!("{}/{}", s.spec, s.test.name());
        let scanned: Vec<String> = s
            .points
            .iter()
            .map(|p| match &p.error {
                Ok(e) => format!("{}:{:.2}", p.courant, e / s.reference),
                Err(_) => format!("{}:stopped", p.courant),
            })
            .collect();
        rows.push(Row::new(
            CHECK,
            label.clone(),
            format!(
                "largest stable Courant number{} (force criterion off; stable: completes with \
                 {} at most {GROWTH} x its value at C = {C_REF}){}; e/e_ref at C: {}",
                if s.all_stable { ", at least" } else { "" },
                s.test.measure(),
                if s.non_monotone {
                    "; not monotone in C"
                } else {
                    ""
                },
                scanned.join(" ")
            ),
            "C_max",
            s.c_max,
            Cmp::Info,
        ));
        let at_default = s.at(gsph::COURANT).map_or(f64::NAN, |p| match p.error {
            Ok(e) => e / s.reference,
            Err(_) => f64::INFINITY,
        });
        rows.push(Row::new(
            CHECK,
            label,
            format!("the default Courant number {} is stable", gsph::COURANT),
            format!(
                "{} at C = {} over its value at C = {C_REF}",
                s.test.measure(),
                gsph::COURANT
            ),
            at_default,
            Cmp::Below(GROWTH),
        ));
    }
    rows
}
