//! The measured quantities of a KHI run against linear theory: the growth rate of the seeded
//! mode over its linear phase, the roll-up (overturned columns) and the pressure noise at the
//! interface at the snapshot times.

use gsph::scene::khi::Khi;

use super::run::{Frame, KhiRun};
use crate::kh_theory::{Layer, unstable_mode};
use crate::khi_metrics::{ExpFit, fit_growth, interface_pressure_noise, overturned_fraction};
use crate::report::{Cmp, Row};

/// The linear phase of the fit starts here (τ_KH): the seed v_y = A₀ sin kx for |y| < 0.05 is
/// not the eigenfunction (∝ e^{−k|y|}); it excites the growing and the decaying mode alike, and
/// the decaying one has fallen by e^{−σ t} = e^{−0.6} = 0.55 after 0.1 τ_KH.
pub const FIT_START: f64 = 0.1;
/// ... and ends where M/v_shear first exceeds this (nonlinear: the displacement amplitude
/// M/σ reaches ≈ λ/12 at M ≈ v_shear/2; a fifth of that keeps the fit linear) ...
pub const FIT_SATURATION: f64 = 0.1;
/// ... or at this time (τ_KH), whichever comes first.
pub const FIT_END: f64 = 1.0;

/// Growth rate of the seeded mode in units of 1/τ_KH from the compressible vortex-sheet
/// dispersion relation between the walls ([`unstable_mode`]); σ_incompressible τ_KH = 2π.
pub fn theory_rate(setup: &Khi) -> f64 {
    let (vu, vl) = setup.velocities();
    let layer = |rho: f64, v: f64| {
        let c = (setup.gamma * setup.p0 / rho).sqrt();
        Layer::ideal_gas(setup.gamma, rho, setup.p0, v / c, setup.height)
    };
    let k = 2.0 * std::f64::consts::PI / setup.lambda;
    let upper = layer(setup.rho_u, vu);
    let lower = layer(setup.rho_l(), vl);
    unstable_mode(k, &upper, &lower).map_or(0.0, |w| w.im * setup.tau_kh())
}

/// The fitted growth of a run: the window used and the fit (`None` with fewer than three
/// samples in it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Growth {
    pub window: (f64, f64),
    pub fit: Option<ExpFit>,
}

impl Growth {
    /// The fitted rate in units of 1/τ_KH (NaN without a fit).
    pub fn rate(&self) -> f64 {
        self.fit.map_or(f64::NAN, |f| f.rate)
    }
}

/// Fits ln M = ln M₀ + σ t over [`FIT_START`], up to the first sample with M/v_shear ≥
/// [`FIT_SATURATION`] after it, or [`FIT_END`].
pub fn growth(run: &KhiRun) -> Growth {
    let end = run
        .t
        .iter()
        .zip(&run.amp)
        .find(|&(&t, &a)| t > FIT_START && a >= FIT_SATURATION)
        .map_or(FIT_END, |(&t, _)| t.min(FIT_END));
    Growth {
        window: (FIT_START, end),
        fit: fit_growth(&run.t, &run.amp, FIT_START, end),
    }
}

/// Columns of the roll-up count: one per two upper-layer lattice columns, so that a column
/// holds at least two particles of each row.
pub fn rollup_columns(run: &KhiRun) -> usize {
    (run.columns / 2).max(4)
}

/// Fraction of x-columns in which the two fluids overturn in `frame`
/// ([`overturned_fraction`], runs of at least two particles).
pub fn rollup(setup: &Khi, run: &KhiRun, frame: &Frame) -> f64 {
    overturned_fraction(
        &frame.pos,
        &frame.tag,
        0.0,
        setup.width,
        rollup_columns(run),
        2,
    )
}

/// rms of P/P₀ − 1 over the particles within 2 h of the other fluid in `frame`.
pub fn pressure_noise(setup: &Khi, frame: &Frame) -> f64 {
    interface_pressure_noise(
        &frame.pos,
        &frame.p,
        &frame.h,
        &frame.tag,
        setup.p0,
        2.0,
        Some(setup.width),
    )
    .0
}

/// The frame of `run` at time `t` (τ_KH), if it was kept.
pub fn frame_at(run: &KhiRun, t: f64) -> Option<&Frame> {
    run.frames.iter().find(|f| (f.t - t).abs() < 1e-9)
}

/// The two reported rows of the set-up's time and rate scales: τ_KH of Eq. 25 (with `note`,
/// e.g. the paper's stated value) and [`theory_rate`].
pub fn scale_rows(check: &str, setup: &Khi, note: &str) -> Vec<Row> {
    vec![
        Row::new(
            check,
            "-",
            format!("tau_KH of Eq. 25 from the stated parameters{note}"),
            "tau_KH",
            setup.tau_kh(),
            Cmp::Info,
        ),
        Row::new(
            check,
            "-",
            "compressible vortex-sheet growth rate between the walls (incompressible: 2 pi)",
            "sigma tau_KH",
            theory_rate(setup),
            Cmp::Info,
        ),
    ]
}
