//! Convergence of the spurious force at a density step of fixed physical width (1-D).
//!
//! The Fig. 1 step is sharp and the scene is built in units of the light spacing, so its force
//! times h is the same at every resolution by construction. Here the step has a fixed width
//! w instead, and more particles resolve it as h shrinks:
//!
//! ρ(x) = 1 + (R − 1) · ½ [tanh((x − 1/2)/w) − tanh((x − 3/2)/w)] on the periodic [0, 2),
//!
//! w = 0.05, R = 2 (the tanh tails at the box edge are below 1e-8). Equal masses m = M/N with
//! particle i at the mass coordinate (i + ½) m, M(x) = ∫₀ˣ ρ (closed form:
//! x + (R − 1)(w/2)[ln cosh((x − 1/2)/w) − ln cosh((x − 3/2)/w)] − M(0)), inverted by
//! bisection. Every P_i = P₀ as in Fig. 1 (u_i from each scheme's own summation density), one
//! force evaluation, and the metric max_i |a_i| w ρ_l / P₀ (the continuum force is zero).
//!
//! For a smooth density on a smoothly varying lattice the SPH sums are second-order
//! interpolants of ∇ρ and ∇(1/ρ), whose combination in the momentum equation cancels in the
//! continuum (−∇P/ρ = 0), so the force is the sums' error and falls as h^p once h ≪ w. The order
//! p is measured between successive resolutions.

use gsph::nalgebra::SVector;
use gsph::select::SchemeSpec;
use gsph::{Boundary, Domain, IdealGas, ParticleInit, Particles, RunConfig, Scene};

use super::{GAMMA, P0};
use crate::error::Result;
use crate::report::{Cmp, Row};

/// Width of the step.
pub const WIDTH: f64 = 0.05;
/// Density ratio.
pub const RATIO: f64 = 2.0;
/// Particles in the box (N/3 in the light half): the light spacing 3/N ranges from w/4
/// (h ≈ w/2 at η = 2) to w/32.
pub const RESOLUTIONS: [usize; 4] = [240, 480, 960, 1920];
/// The schemes: Eq. 10 SPH, grad-h SPH, CW03, I02 first order (linear, cubic).
pub const SCHEMES: [&str; 5] = [
    "sph/eta=1.2/gradh=off",
    "sph",
    "cw03/exact",
    "gsph1/exact/linear",
    "gsph1/exact/cubic",
];
/// The measured order between the two finest resolutions must be second order within this
/// (the sums' error is O(h²); measured: 1.96-2.04 for every scheme, while the coarsest pair,
/// with h closer to w, gives 1.45-1.80).
pub const ORDER_TOL: f64 = 0.25;

/// ρ(x) of the step.
pub fn density(x: f64) -> f64 {
    1.0 + (RATIO - 1.0) * 0.5 * (((x - 0.5) / WIDTH).tanh() - ((x - 1.5) / WIDTH).tanh())
}

/// ln cosh(z) without overflow.
fn ln_cosh(z: f64) -> f64 {
    let a = z.abs();
    a + (-2.0 * a).exp().ln_1p() - std::f64::consts::LN_2
}

/// M(x) = ∫₀ˣ ρ.
fn mass_to(x: f64) -> f64 {
    let f = |x: f64| {
        x + (RATIO - 1.0) * 0.5 * WIDTH * (ln_cosh((x - 0.5) / WIDTH) - ln_cosh((x - 1.5) / WIDTH))
    };
    f(x) - f(0.0)
}

/// The scene at `n` particles (h from η and the local density).
pub fn scene(n: usize, eta: f64) -> Result<Scene<f64, 1>> {
    let total = mass_to(2.0);
    let m = total / n as f64;
    let x: Vec<SVector<f64, 1>> = (0..n)
        .map(|i| {
            let target = (i as f64 + 0.5) * m;
            let (mut lo, mut hi) = (0.0, 2.0);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if mass_to(mid) < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            SVector::from([0.5 * (lo + hi)])
        })
        .collect();
    let eos = IdealGas::new(GAMMA)?;
    let h = x.iter().map(|x| eta * m / density(x[0])).collect();
    let u = x.iter().map(|x| eos.energy(density(x[0]), P0)).collect();
    let particles = Particles::new(ParticleInit {
        x,
        v: vec![SVector::zeros(); n],
        m: vec![m; n],
        u,
        h,
    })?;
    let domain = Domain::uniform(
        SVector::from([0.0]),
        SVector::from([2.0]),
        Boundary::Periodic,
    )?;
    Ok(Scene {
        domain,
        eos,
        particles,
    })
}

/// max_i |a_i| w ρ_l / P₀ of `spec` at `n` particles, every P_i = P₀.
pub fn max_force(spec: &SchemeSpec, n: usize) -> Result<f64> {
    let eos = IdealGas::new(GAMMA)?;
    let config = RunConfig {
        sort_every: 0,
        skin: 0.0,
        ..RunConfig::default()
    };
    let mut sim = spec.simulation(scene(n, spec.eta(1))?, config)?;
    super::scene::uniform_pressure(sim.as_mut(), &eos)?;
    let a = sim
        .derivatives()
        .a
        .iter()
        .map(|a| a[0].abs())
        .fold(0.0, f64::max);
    Ok(a * WIDTH / P0)
}

/// One scheme's force at every resolution and the orders between successive ones.
#[derive(Clone, Debug)]
pub struct Series {
    pub scheme: String,
    pub force: Vec<(usize, f64)>,
}

impl Series {
    /// log₂(F(N)/F(2N)) between successive resolutions (h halves with N).
    pub fn orders(&self) -> Vec<f64> {
        self.force
            .windows(2)
            .map(|w| (w[0].1 / w[1].1).ln() / ((w[1].0 as f64) / (w[0].0 as f64)).ln())
            .collect()
    }
}

/// Measures every scheme of [`SCHEMES`] at `resolutions`.
pub fn measure(resolutions: &[usize]) -> Result<Vec<Series>> {
    SCHEMES
        .iter()
        .map(|s| {
            let spec = crate::variants::parse(s)?;
            let force = resolutions
                .iter()
                .map(|&n| Ok((n, max_force(&spec, n)?)))
                .collect::<Result<Vec<_>>>()?;
            Ok(Series {
                scheme: spec.to_string(),
                force,
            })
        })
        .collect()
}

/// The rows: each scheme's force at the finest resolution (reported) and its order between the
/// two finest (asserted within [`ORDER_TOL`] of 2).
pub fn rows(series: &[Series]) -> Vec<Row> {
    let mut out = Vec::new();
    for s in series {
        let Some(&(n, f)) = s.force.last() else {
            continue;
        };
        let orders = s.orders();
        let list: Vec<String> = orders.iter().map(|o| format!("{o:.2}")).collect();
        out.push(Row::new(
            "fig1",
            &s.scheme,
            format!("smooth 1:{RATIO} step of width {WIDTH} (1-D): spurious force at N = {n}"),
            "max |a| w rho_l / P",
            f,
            Cmp::Info,
        ));
        if let Some(&last) = orders.last() {
            out.push(Row::new(
                "fig1",
                &s.scheme,
                format!(
                    "the spurious force converges at a step of fixed width (orders {})",
                    list.join(", ")
                ),
                format!("order of max |a| between N = {} and {n}", n / 2),
                last,
                Cmp::Within(2.0 - ORDER_TOL, 2.0 + ORDER_TOL),
            ));
        }
    }
    out
}

/// Writes `fig1_convergence.csv`: scheme, N, max |a| w ρ_l / P₀.
pub fn write_csv(series: &[Series], dir: &std::path::Path) -> Result<()> {
    let mut csv = String::from("scheme,n,max_a_w_rho_l_over_p\n");
    for s in series {
        for (n, f) in &s.force {
            csv.push_str(&format!("{},{n},{f:.9e}\n", s.scheme));
        }
    }
    let path = dir.join("fig1_convergence.csv");
    std::fs::write(&path, csv).map_err(|e| crate::error::Error::io(&path, e))
}
