//! The 1-D Sod tube at t = 0.2 for every scheme at three resolutions (300, 600, 1200 particles
//! in all, 8/9 of them on the left): L1(ρ) thresholds, the observed convergence order, and the
//! ranking the method promises (second-order GSPH beats first-order GSPH and standard SPH).
//!
//! Measured (f64; L1(ρ) at N = 300 / 600 / 1200):
//! sph (M4, η = 2) 6.27e-3 / 3.15e-3 / 1.55e-3; cw03 (M4, η = 2) 7.93e-3 / 4.79e-3 / 2.85e-3;
//! gsph1 1.04e-2 / 6.42e-3 / 3.83e-3; gsph2 (linear) 5.06e-3 / 2.61e-3 / 1.32e-3;
//! gsph2 (cubic) 4.28e-3 / 2.06e-3 / 1.03e-3. Shocks and the contact limit L1 to first order;
//! the thresholds below are those values plus 30 %.

use gsph::scene::{ShockTube, l1_errors};
use gsph::select::{SchemeSpec, SchemeVisitor};
use gsph::{ForceScheme, Real, RunConfig};

struct Sod(usize);

impl<T: Real> SchemeVisitor<T, 1> for Sod {
    type Output = (f64, Vec<(f64, f64)>);
    fn visit<S: ForceScheme<T, 1>>(self, scheme: S) -> Self::Output {
        let sod = ShockTube::sod();
        let tube = sod.scene::<T, 1>(self.0, scheme.eta()).unwrap();
        let mut sim = tube.simulation(scheme, RunConfig::default()).unwrap();
        sim.run_until(0.2, |_| true).unwrap();
        let l1 = l1_errors(sod.exact(), sim.particles(), 0.2).rho;
        let mut profile: Vec<(f64, f64)> = (0..sim.particles().len())
            .map(|i| {
                (
                    sim.particles().x[i][0].to_f64(),
                    sim.particles().rho[i].to_f64(),
                )
            })
            .collect();
        profile.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
        (l1, profile)
    }
}

fn l1(spec: &str, n: usize) -> f64 {
    let spec: SchemeSpec = spec.parse().unwrap();
    spec.visit::<f64, 1, _>(Sod(n)).0
}

/// (scheme, L1 threshold at 300, 600, 1200)
const CASES: [(&str, [f64; 3]); 5] = [
    ("sph", [8.2e-3, 4.1e-3, 2.0e-3]),
    ("cw03/exact", [1.03e-2, 6.2e-3, 3.7e-3]),
    ("gsph1/exact/linear", [1.35e-2, 8.4e-3, 5.0e-3]),
    ("gsph2/exact/linear/minmod", [6.6e-3, 3.4e-3, 1.7e-3]),
    ("gsph2/exact/cubic/minmod", [5.6e-3, 2.7e-3, 1.35e-3]),
];

const N: [usize; 3] = [300, 600, 1200];

#[test]
fn sod_l1_thresholds_and_convergence() {
    let results: Vec<(&str, [f64; 3])> = std::thread::scope(|s| {
        let handles: Vec<_> = CASES
            .iter()
            .map(|(name, _)| s.spawn(move || (*name, N.map(|n| l1(name, n)))))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for ((name, errs), (_, limits)) in results.iter().zip(CASES.iter()) {
        for k in 0..3 {
            assert!(
                errs[k] < limits[k],
                "{name}: L1(rho) = {:.3e} at N = {} (limit {:.2e})",
                errs[k],
                N[k],
                limits[k]
            );
        }
        for k in 0..2 {
            let order = (errs[k] / errs[k + 1]).log2();
            assert!(
                order >= 0.6,
                "{name}: convergence order {order:.2} from N = {} to {}",
                N[k],
                N[k + 1]
            );
        }
    }
    let get = |name: &str| results.iter().find(|r| r.0 == name).unwrap().1;
    let (g2, g1, sph) = (
        get("gsph2/exact/linear/minmod"),
        get("gsph1/exact/linear"),
        get("sph"),
    );
    for k in 0..3 {
        assert!(
            g2[k] < g1[k] && g2[k] < sph[k],
            "N = {}: gsph2 {:.3e}, gsph1 {:.3e}, sph {:.3e}",
            N[k],
            g2[k],
            g1[k],
            sph[k]
        );
    }
}

/// f32 runs stay within round-off growth of the f64 runs: the L1 errors agree to 1 % and the
/// density profiles (sorted by x) to 1e-3 on average (f32 ε = 6e-8, amplified through ~10³ steps
/// and the shock).
#[test]
fn sod_f32_matches_f64() {
    for name in ["sph", "gsph2/exact/linear/minmod"] {
        let spec: SchemeSpec = name.parse().unwrap();
        let (l64, p64) = spec.visit::<f64, 1, _>(Sod(600));
        let (l32, p32) = spec.visit::<f32, 1, _>(Sod(600));
        assert!(
            (l32 / l64 - 1.0).abs() < 1e-2,
            "{name}: L1 f32 {l32:e} vs f64 {l64:e}"
        );
        let diff: f64 = p64
            .iter()
            .zip(&p32)
            .map(|(a, b)| (a.1 - b.1).abs())
            .sum::<f64>()
            / p64.len() as f64;
        assert!(diff < 1e-3, "{name}: mean |rho_f32 - rho_f64| = {diff:e}");
    }
}

/// Every monotonicity constraint offered for second order (MC, van Leer, and the I02-style
/// constraints on top of minmod) beats first-order GSPH (1.04e-2 at N = 300): L1(ρ) < 9e-3.
#[test]
fn second_order_variants_beat_first_order() {
    use gsph::interpolant::Linear;
    use gsph::kernel::Gaussian;
    use gsph::limiter::{Mc, VanLeerLimiter};
    use gsph::riemann::Exact;
    use gsph::{Gsph, Order};
    fn run<S: ForceScheme<f64, 1>>(s: S) -> f64 {
        let sod = ShockTube::sod();
        let tube = sod.scene::<f64, 1>(300, 1.5).unwrap();
        let mut sim = tube.simulation(s, RunConfig::default()).unwrap();
        sim.run_until(0.2, |_| true).unwrap();
        l1_errors(sod.exact(), sim.particles(), 0.2).rho
    }
    let base = Gsph::i02(Gaussian, Linear, Exact::default(), Order::Second, 1.5);
    let mut i02 = base;
    i02.i02_constraints = Some(0.5);
    let results = [
        ("mc", run(base.with_limiter(Mc))),
        ("vanleer", run(base.with_limiter(VanLeerLimiter))),
        ("i02-style", run(i02)),
    ];
    for (name, l1) in results {
        assert!(l1 < 9e-3, "{name}: L1(rho) = {l1:.3e}");
    }
}
