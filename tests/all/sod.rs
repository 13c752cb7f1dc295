//! The 1-D Sod tube at t = 0.2 for every scheme at three resolutions (300, 600, 1200 particles
//! in all, 8/9 of them on the left): the observed convergence order of L1(ρ), its consistency
//! across the resolutions, and the ranking the method promises (second-order GSPH beats
//! first-order GSPH and standard SPH).
//!
//! Measured (f64; L1(ρ) at N = 300 / 600 / 1200):
//! sph (M4, η = 2) 6.27e-3 / 3.15e-3 / 1.55e-3; cw03 (M4, η = 2) 7.93e-3 / 4.79e-3 / 2.85e-3;
//! gsph1 1.04e-2 / 6.42e-3 / 3.83e-3; gsph2 (linear) 5.06e-3 / 2.61e-3 / 1.32e-3;
//! gsph2 (cubic) 4.16e-3 / 2.07e-3 / 1.04e-3.
//!
//! The shock and the contact limit L1 to first order, so the error of a scheme without
//! dissipation at the contact (standard SPH) or with second-order states (gsph2) falls as N⁻¹;
//! first-order Godunov SPH (cw03, gsph1) spreads the contact by its Riemann-solver dissipation
//! and converges more slowly. Tolerances: in the asymptotic regime the two local orders
//! (300 → 600, 600 → 1200) agree, to [`ORDER_SPREAD`]; the first-order-rate schemes must reach
//! order 1 less that spread; every scheme at least 0.6.

use gsph::scene::{ShockTube, l1_errors};
use gsph::select::SchemeSpec;
use gsph::{ForceScheme, Real, RunConfig};

/// L1(ρ) of Sod at t = 0.2 with `spec` at `n` particles, and the density profile sorted by x.
fn run<T: Real>(spec: &SchemeSpec, n: usize) -> (f64, Vec<(f64, f64)>) {
    let sod = ShockTube::sod();
    let tube = sod.scene::<T, 1>(n, spec.eta(1)).unwrap();
    let mut sim = spec.simulation(tube, RunConfig::default()).unwrap();
    sim.run_until(0.2, &mut |_| true).unwrap();
    let p = sim.particles();
    let l1 = l1_errors(sod.exact(), p, 0.2).rho;
    let mut profile: Vec<(f64, f64)> = (0..p.len())
        .map(|i| (p.x[i][0].to_f64(), p.rho[i].to_f64()))
        .collect();
    profile.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    (l1, profile)
}

fn l1(spec: &str, n: usize) -> f64 {
    run::<f64>(&spec.parse().unwrap(), n).0
}

/// Largest difference between the local orders of a scheme over the two resolution steps.
const ORDER_SPREAD: f64 = 0.15;

/// (scheme, smallest local order): 1 − [`ORDER_SPREAD`] for the first-order-rate schemes.
const CASES: [(&str, f64); 5] = [
    ("sph", 1.0 - ORDER_SPREAD),
    ("cw03/exact", 0.6),
    ("gsph1/exact/linear", 0.6),
    ("gsph2/exact/linear/minmod", 1.0 - ORDER_SPREAD),
    ("gsph2/exact/cubic/minmod", 1.0 - ORDER_SPREAD),
];

const N: [usize; 3] = [300, 600, 1200];

#[test]
fn sod_l1_convergence_and_ranking() {
    let results: Vec<(&str, [f64; 3])> = std::thread::scope(|s| {
        let handles: Vec<_> = CASES
            .iter()
            .map(|(name, _)| s.spawn(move || (*name, N.map(|n| l1(name, n)))))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for ((name, errs), (_, min_order)) in results.iter().zip(CASES.iter()) {
        eprintln!("{name}: L1(rho) {errs:?}");
        let orders = [(errs[0] / errs[1]).log2(), (errs[1] / errs[2]).log2()];
        for (k, order) in orders.iter().enumerate() {
            assert!(
                *order >= *min_order,
                "{name}: convergence order {order:.2} from N = {} to {} (at least {min_order})",
                N[k],
                N[k + 1]
            );
        }
        assert!(
            (orders[0] - orders[1]).abs() <= ORDER_SPREAD,
            "{name}: local orders {orders:?} not in the asymptotic regime (L1 {errs:?})"
        );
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
        let (l64, p64) = run::<f64>(&spec, 600);
        let (l32, p32) = run::<f32>(&spec, 600);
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

/// The default limiter of `Gsph::i02` is minmod because it gives the lowest Sod L1(ρ) of the
/// limiters offered (linear interpolant, exact solver): minmod < van Leer < MC, at two
/// resolutions (N = 450 and 900) so that the ordering is not an accident of one lattice.
#[test]
fn minmod_gives_the_lowest_sod_error_of_the_limiters() {
    let at = |n: usize| {
        ["minmod", "vanleer", "mc"].map(|lim| l1(&format!("gsph2/exact/linear/{lim}"), n))
    };
    for n in [450, 900] {
        let [minmod, vanleer, mc] = at(n);
        assert!(
            minmod < vanleer && vanleer < mc,
            "N = {n}: minmod {minmod:.3e}, van Leer {vanleer:.3e}, MC {mc:.3e}"
        );
    }
}

/// gsph2 with the adaptive solver gives the exact solver's L1(ρ) to 1 % at every resolution: its
/// PVRS branch answers only weak pairs (|P_pv − P_K| ≤ 0.1 P_K on both sides, P* error ≤ 5e-3
/// relative, `riemann::adaptive`), small against the discretisation error of L1(ρ).
#[test]
fn adaptive_solver_sod_l1_matches_exact() {
    let results: Vec<[f64; 2]> = std::thread::scope(|s| {
        let handles: Vec<_> = N
            .iter()
            .map(|&n| {
                s.spawn(move || {
                    [
                        l1("gsph2/exact/linear/minmod", n),
                        l1("gsph2/adaptive/linear/minmod", n),
                    ]
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (n, [exact, adaptive]) in N.iter().zip(&results) {
        let rel = (adaptive / exact - 1.0).abs();
        eprintln!("N = {n}: L1 exact {exact:.5e}, adaptive {adaptive:.5e}, relative {rel:.2e}");
        assert!(
            rel < 1e-2,
            "N = {n}: L1 exact {exact:e}, adaptive {adaptive:e}"
        );
    }
}
