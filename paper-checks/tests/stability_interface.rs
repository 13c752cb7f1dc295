//! The interface mode of the flat Fig. 2 equilibrium (`paper_checks::stability::interface`), at
//! the small sizes of [`interface::small`].

use std::time::Instant;

use gsph::scene::Damping;
use paper_checks::stability::interface::{self, HChoice, InterfaceScheme};

/// The rows of the small configuration: the asserted ones pass, and every scheme has an
/// oscillating mode carrying the seed.
#[test]
fn interface_mode_rows() {
    let start = Instant::now();
    let config = interface::small();
    let results = interface::compute(&config).unwrap();
    let rows = interface::rows(&config, &results);
    for r in &rows {
        println!(
            "{} | {} | {} | {:.4e} | {:?} | {}",
            r.scheme, r.claim, r.metric, r.value, r.cmp, r.pass
        );
    }
    let failed: Vec<_> = rows.iter().filter(|r| !r.pass).collect();
    assert!(failed.is_empty(), "failed rows: {failed:#?}");
    for m in &results {
        assert!(m.dominant.size > 0, "{:?}: no oscillating mode", m.scheme);
        assert!(m.dominant.omega2 > 0.0);
    }
    println!("time {:.1} s", start.elapsed().as_secs_f64());
}

/// The eigen-decomposition against a direct integration of δẍ = J δx: the modal sum
/// Re Σ w_k cos(√ω²_k t) over every mode equals the leapfrog amplitude at 0.5 t_sc to 10⁻³
/// of A(0) (the rows report three digits). The leapfrog's own phase error,
/// Σ |w_k| |ω_k|³ Δt² t / 24, is ~10⁻⁸ here; the difference measured (5 × 10⁻⁵ at nx = 12)
/// is the decomposition's: nearly parallel eigenvectors with large cancelling coefficients.
#[test]
fn modal_sum_matches_the_linear_motion() {
    let (nx, scheme) = (12, InterfaceScheme::SphEq10);
    let eta = scheme.eta().unwrap();
    let jac = interface::scheme_jacobian(scheme, nx, HChoice::Adaptive).unwrap();
    let seed = interface::seed(nx, eta).unwrap();
    let g = interface::amplitude_functional(nx);
    let exp = interface::expand(&jac, &seed, &g).unwrap();
    let t = 0.5;
    let steps = 4000;
    let lin = interface::linear_response(&jac, &seed, &g, steps, t);
    let leapfrog = lin.last().unwrap().1;
    let dt = 1.0 / steps as f64;
    let (mut modal, mut tol) = (0.0, 0.0);
    for (o, w) in exp.omega2.iter().zip(&exp.weights) {
        let omega = o.sqrt();
        modal += (*w * (omega * t).cos()).re;
        let growth = (omega.im.abs() * t).exp();
        tol += w.norm() * omega.norm().powi(3) * dt * dt * t / 24.0 * growth;
    }
    let sum_w: f64 = exp.weights.iter().map(|w| w.re).sum();
    assert!((sum_w - 1.0).abs() < 1e-8, "weights sum to {sum_w}");
    println!("leapfrog {leapfrog} modal {modal} tol {tol:.3e}");
    assert!(
        (leapfrog - modal).abs() <= 1e-3,
        "leapfrog {leapfrog}, modal {modal}"
    );
}

/// The amplitude of [`interface::measured_curve`] is Fig. 2's ([`paper_checks::fig2`]).
#[test]
fn measured_curve_is_fig2s_metric() {
    let spec = paper_checks::variants::SPH_EQ10;
    let nx = 12;
    let ours = interface::measured_curve(spec, nx, Damping::cin10().amplitude, 0.3, false).unwrap();
    let fig2 =
        paper_checks::fig2::run_damping(&paper_checks::variants::parse(spec).unwrap(), nx, 0.3)
            .unwrap();
    // Both record after every step (ours also at t = 0).
    let ours: Vec<(f64, f64)> = ours.into_iter().filter(|p| p.0 > 0.0).collect();
    let theirs: Vec<(f64, f64)> = fig2
        .times
        .iter()
        .zip(&fig2.ratio)
        .filter(|p| *p.0 > 0.0)
        .map(|(t, r)| (*t, *r))
        .collect();
    assert_eq!(ours.len(), theirs.len());
    assert!(!ours.is_empty());
    for ((t, r), (tf, rf)) in ours.iter().zip(&theirs) {
        assert!(
            (t - tf).abs() < 1e-12 && (r - rf).abs() < 1e-12,
            "{t} {r} / {tf} {rf}"
        );
    }
}
