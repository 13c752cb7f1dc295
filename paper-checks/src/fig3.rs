//! Figures 3 and 4: the Kelvin-Helmholtz instability between layers of density 1 : 2 (CIN10
//! §4.1), run with I02 GSPH (second order, the paper's scheme), standard SPH, first-order I02
//! GSPH and the simplest GSPH (CW03).
//!
//! The sentences checked: *"There are nicely rolled vortices developing around the
//! discontinuity in the later snapshots"* (Fig. 3, at 1.0-2.0 τ_KH), the growth of the seeded
//! mode that makes them (measured against the linear theory of [`crate::kh_theory`]), and
//! *"\[the pressure maps\] are less noisy than the standard SPH results"* (Fig. 4). Footnote 1
//! (first-order GSPH "doesn't develop very well") and §3.3 (the simplest GSPH shows no KHI) are
//! reported for the first-order schemes.
//!
//! # Scene
//!
//! [`Khi::cin10_1to2`]: box [0, 1/3] × [−1/6, 1/6], periodic in x, mirror walls in y; ρ = 1
//! above, 2 below, P = 2.5, γ = 5/3; Mach 0.22 above and 0.3 below (v_shear = 0.882); the seed
//! of Eq. 24 with λ = 1/6, A₀ = v_shear/40. Equal-mass lattices ([`gsph::scene::two_layer`]):
//! `columns` upper-layer columns, N ≈ 1.7 columns². τ_KH (Eq. 25) from the stated parameters
//! is 0.401, not the 0.43 the paper states (γ = 1.4 would give 0.437).
//!
//! # Metrics ([`crate::khi::analysis`])
//!
//! - growth rate of M(t) (the seeded mode of v_y at the interface) fitted over the linear phase,
//!   over the compressible vortex-sheet rate between the walls (0.953 of the incompressible
//!   2π/τ_KH);
//! - roll-up: the fraction of x-columns in which the fluids overturn, at 1.5 and 2.0 τ_KH;
//! - pressure noise: rms of P/P₀ − 1 within 2 h of the other fluid, at 1.0 and 2.0 τ_KH.

use std::path::Path;
use std::sync::Arc;

use gsph::scene::khi::Khi;

use crate::error::Result;
use crate::khi::analysis::{frame_at, growth, pressure_noise, rollup, scale_rows, theory_rate};
use crate::khi::{KhiRun, Request, output, run_cached};
use crate::report::{Cmp, Row};
use crate::variants::parse;

/// The schemes: the paper's (I02 GSPH, second order) first, standard SPH second.
pub const SCHEMES: [&str; 4] = [
    "gsph2/exact/linear/minmod",
    "sph",
    "gsph1/exact/linear",
    "cw03/exact",
];
/// The paper's snapshot times (τ_KH), Fig. 3; Fig. 4 shows 1.0 and 2.0.
pub const SNAPSHOTS: [f64; 4] = [0.5, 1.0, 1.5, 2.0];
/// Upper-layer columns of the default run (N = 6 336; 32 particles per wavelength above, 45
/// below): the smallest resolution at which the asserted claims are decided, within the main
/// job's time budget (see the resolution study).
pub const COLUMNS: usize = 64;
/// Upper-layer columns of `--quick` and of `--full` (N = 85 680, the paper's N ≈ 10^5).
pub const QUICK_COLUMNS: usize = 32;
pub const FULL_COLUMNS: usize = 240;
/// Resolutions of the resolution study (`--study`), to [`STUDY_T_END`].
pub const STUDY_COLUMNS: [usize; 3] = [64, 96, 128];
pub const STUDY_T_END: f64 = 1.0;

/// Thresholds of the asserted rows.
pub mod thresholds {
    /// I02 GSPH's growth rate over the theory's exceeds this: the seeded mode grows. (The
    /// rate is not converged at affordable resolutions; see the resolution study.)
    pub const GROWTH: f64 = 0.0;
    /// I02 GSPH's roll-up fraction at 2.0 τ_KH exceeds this.
    pub const ROLLUP: f64 = 0.1;
}

/// The run of `spec` on the 1 : 2 scene at `columns` to 2 τ_KH (shared by Figs. 3 and 4).
pub fn run_scheme(spec: &str, columns: usize) -> Result<Arc<KhiRun>> {
    run_cached(&Request {
        setup: Khi::cin10_1to2(),
        spec: parse(spec)?,
        columns,
        t_end: 2.0,
        snaps: SNAPSHOTS.to_vec(),
    })
}

/// Runs Fig. 3 at `columns`, writes its outputs into `out` (if given), returns the rows.
pub fn check(columns: usize, out: Option<&Path>) -> Result<Vec<Row>> {
    let setup = Khi::cin10_1to2();
    let runs = SCHEMES
        .iter()
        .map(|s| run_scheme(s, columns))
        .collect::<Result<Vec<_>>>()?;
    if let Some(dir) = out {
        output::write_mode(&setup, &runs, dir, "fig3")?;
        output::write_maps(
            &setup,
            &runs[..2],
            &SNAPSHOTS,
            output::Field::Density,
            dir,
            "fig3",
        )?;
    }
    Ok(rows(&setup, &runs))
}

/// The rows of Fig. 3 from the runs (the first is the paper's scheme).
pub fn rows(setup: &Khi, runs: &[Arc<KhiRun>]) -> Vec<Row> {
    let theory = theory_rate(setup);
    let mut out = scale_rows("fig3", setup, " (the paper states 0.43)");
    for (k, r) in runs.iter().enumerate() {
        let tag = format!("columns={}, N={}", r.columns, r.n);
        let g = growth(r);
        let paper = k == 0;
        out.push(Row::new(
            "fig3",
            r.scheme.as_str(),
            if paper {
                "I02 GSPH grows the seeded mode (its rate against linear theory)"
            } else {
                "growth of the seeded mode (reported)"
            },
            format!(
                "fitted rate / theory over t in [{:.2}, {:.2}] tau_KH ({tag})",
                g.window.0, g.window.1
            ),
            g.rate() / theory,
            if paper {
                Cmp::Above(thresholds::GROWTH)
            } else {
                Cmp::Info
            },
        ));
        for t in [1.5, 2.0] {
            let asserted = paper && t == 2.0;
            out.push(Row::new(
                "fig3",
                r.scheme.as_str(),
                if asserted {
                    "vortices roll up (I02 GSPH, by 2 tau_KH)"
                } else {
                    "roll-up (reported)"
                },
                format!("overturned column fraction at {t} tau_KH ({tag})"),
                frame_at(r, t).map_or(f64::NAN, |f| rollup(setup, r, f)),
                if asserted {
                    Cmp::Above(thresholds::ROLLUP)
                } else {
                    Cmp::Info
                },
            ));
        }
        out.push(Row::new(
            "fig3",
            r.scheme.as_str(),
            "cost (reported)",
            format!("wall seconds for {} steps to 2 tau_KH ({tag})", r.steps),
            r.wall_s,
            Cmp::Info,
        ));
    }
    out
}

/// The resolution study: I02 GSPH on the 1 : 2 scene at each of [`STUDY_COLUMNS`] to
/// [`STUDY_T_END`], one row per resolution with the fitted rate over the theory's.
pub fn study(out: Option<&Path>) -> Result<Vec<Row>> {
    let setup = Khi::cin10_1to2();
    let theory = theory_rate(&setup);
    let mut runs = Vec::new();
    for columns in STUDY_COLUMNS {
        runs.push(run_cached(&Request {
            setup,
            spec: parse(SCHEMES[0])?,
            columns,
            t_end: STUDY_T_END,
            snaps: vec![STUDY_T_END],
        })?);
    }
    if let Some(dir) = out {
        output::write_mode(&setup, &runs, dir, "fig3_study")?;
    }
    Ok(runs
        .iter()
        .map(|r| {
            let g = growth(r);
            Row::new(
                "fig3-study",
                r.scheme.as_str(),
                "resolution study: growth rate of the seeded mode against linear theory",
                format!(
                    "fitted rate / theory over t in [{:.2}, {:.2}] (columns={}, N={})",
                    g.window.0, g.window.1, r.columns, r.n
                ),
                g.rate() / theory,
                Cmp::Info,
            )
        })
        .collect())
}

/// Runs Fig. 4 (the pressure maps of the Fig. 3 runs) at `columns`.
pub fn check_pressure(columns: usize, out: Option<&Path>) -> Result<Vec<Row>> {
    let setup = Khi::cin10_1to2();
    let runs = SCHEMES[..2]
        .iter()
        .map(|s| run_scheme(s, columns))
        .collect::<Result<Vec<_>>>()?;
    if let Some(dir) = out {
        output::write_maps(
            &setup,
            &runs,
            &[1.0, 2.0],
            output::Field::Pressure,
            dir,
            "fig4",
        )?;
    }
    Ok(pressure_rows(&setup, &runs[0], &runs[1]))
}

/// The rows of Fig. 4: I02 GSPH's pressure noise at the interface against standard SPH's.
pub fn pressure_rows(setup: &Khi, gsph: &KhiRun, sph: &KhiRun) -> Vec<Row> {
    let mut out = Vec::new();
    for t in [1.0, 2.0] {
        let noise = |r: &KhiRun| frame_at(r, t).map_or(f64::NAN, |f| pressure_noise(setup, f));
        let (g, s) = (noise(gsph), noise(sph));
        let tag = format!("columns={}", gsph.columns);
        for (r, v) in [(gsph, g), (sph, s)] {
            out.push(Row::new(
                "fig4",
                r.scheme.as_str(),
                "pressure noise at the interface (reported)",
                format!("rms P/P0 - 1 within 2h of the other fluid at {t} tau_KH ({tag})"),
                v,
                Cmp::Info,
            ));
        }
        out.push(Row::new(
            "fig4",
            format!("{}/{}", gsph.scheme, sph.scheme),
            "I02 GSPH's pressure is less noisy than standard SPH's",
            format!("noise ratio at {t} tau_KH ({tag})"),
            g / s,
            Cmp::Below(1.0),
        ));
    }
    out
}
