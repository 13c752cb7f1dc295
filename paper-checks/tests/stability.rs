//! The stability check at test sizes: the faer spectrum of the lattice Jacobian against the two
//! block-circulant spectra, the pairing chart's claims (Dehnen & Aly 2012), Toro's test 1 for
//! every scheme, and the oscillations of the unlimited reconstruction at the Sod shock.

use paper_checks::report::assert_all;
use paper_checks::stability::shocks::{self, SOD_N, SOD_T, TORO_T};
use paper_checks::stability::spectrum::{KernelChoice, SPECTRUM_TOL, SpectrumScheme, UNSTABLE_TOL};
use paper_checks::stability::{self, Config, TV_MINMOD_MAX, TV_UNLIMITED_MIN, chart_cell};

/// Lattice side of the tests: wider than twice the reach of every kernel at the η used.
const N: usize = 12;

#[test]
fn faer_spectrum_equals_the_lattice_sums() {
    for kernel in KernelChoice::ALL {
        for eta in [1.15, 1.75] {
            let c = chart_cell(SpectrumScheme::Sph(kernel), N, eta).unwrap();
            assert!(
                c.symmetric,
                "{kernel:?} η = {eta}: asymmetry {}",
                c.asymmetry
            );
            let sum = c.residual_sum.unwrap();
            assert!(
                sum < SPECTRUM_TOL && c.residual_blocks < SPECTRUM_TOL,
                "{kernel:?} η = {eta}: lattice sum {sum:.2e}, blocks {:.2e}",
                c.residual_blocks
            );
            assert!(
                c.a_rest < 1e-10,
                "{kernel:?} η = {eta}: a at rest {}",
                c.a_rest
            );
        }
    }
}

#[test]
fn gsph_first_order_spectrum_is_block_circulant() {
    for scheme in [
        SpectrumScheme::Gsph1Linear,
        SpectrumScheme::Gsph1Point,
        SpectrumScheme::Cw03(KernelChoice::M4),
    ] {
        let c = chart_cell(scheme, N, 1.25).unwrap();
        assert!(
            c.residual_blocks < SPECTRUM_TOL,
            "{scheme:?}: blocks {:.2e}",
            c.residual_blocks
        );
    }
}

#[test]
fn wendland_kernels_do_not_pair_and_m4_does_beyond_a_threshold() {
    let etas = [1.05, 1.45, 1.85, 2.25, 2.45];
    let n = 16;
    for kernel in [KernelChoice::WendlandC2, KernelChoice::WendlandC4] {
        for eta in etas {
            let c = chart_cell(SpectrumScheme::Sph(kernel), n, eta).unwrap();
            assert!(
                c.min_omega2 > -UNSTABLE_TOL,
                "{kernel:?} pairs at η = {eta}: min ω² {}",
                c.min_omega2
            );
        }
    }
    let m4: Vec<f64> = etas
        .iter()
        .map(|&e| {
            chart_cell(SpectrumScheme::Sph(KernelChoice::M4), n, e)
                .unwrap()
                .min_omega2
        })
        .collect();
    assert!(
        m4[0] > -UNSTABLE_TOL,
        "M4 unstable already at η = 1.05: {m4:?}"
    );
    assert!(m4[4] < -UNSTABLE_TOL, "M4 stable at η = 2.45: {m4:?}");
    let first = m4.iter().position(|&w| w < -UNSTABLE_TOL).unwrap();
    let threshold = stability::pairing_threshold(KernelChoice::M4, n, etas[first - 1], etas[first]);
    eprintln!(
        "M4 pairing threshold η* = {threshold:.4}, N_ngb = {:.1}",
        std::f64::consts::PI * (2.0 * threshold).powi(2)
    );
}

#[test]
fn every_scheme_survives_toro_test_1() {
    for spec in shocks::all_schemes().unwrap() {
        let run = shocks::run_tube(&spec, 1, 400, TORO_T[0]).unwrap();
        let m = run
            .outcome
            .metrics()
            .unwrap_or_else(|| panic!("{spec}: {}", run.outcome));
        // Sod converges: L1(ρ) at 400 particles is a few per cent of the mean density.
        assert!(m.l1_rho < 0.05, "{spec}: L1(ρ)/mean ρ = {}", m.l1_rho);
    }
}

#[test]
fn unlimited_reconstruction_oscillates_at_the_sod_shock_and_minmod_does_not() {
    let mut tv = Vec::new();
    for spec in shocks::limiter_schemes().unwrap() {
        let run = shocks::run_tube(&spec, 1, SOD_N, SOD_T).unwrap();
        let m = run
            .outcome
            .metrics()
            .unwrap_or_else(|| panic!("{spec}: {}", run.outcome));
        tv.push((spec.to_string(), m.tv_excess));
    }
    let get = |l: &str| tv.iter().find(|(s, _)| s.ends_with(l)).unwrap().1;
    assert!(get("/unlimited") > TV_UNLIMITED_MIN, "{tv:?}");
    assert!(get("/minmod") < TV_MINMOD_MAX, "{tv:?}");
}

#[test]
fn check_rows_pass_at_a_small_configuration() {
    let config = Config {
        n: N,
        etas: stability::eta_grid(1.45),
        kernels: vec![KernelChoice::M4, KernelChoice::WendlandC2],
        gsph: vec![(SpectrumScheme::Gsph1Linear, vec![1.25])],
        shock_n: 300,
        shock_schemes: vec!["sph".parse().unwrap(), "gsph2".parse().unwrap()],
        toro_tests: vec![1, 3],
    };
    let dir = std::env::temp_dir().join("paper-checks-stability-test");
    let rows = stability::check(&config, Some(&dir)).unwrap();
    assert!(rows.iter().all(|r| r.check == "stability"));
    assert!(dir.join("stability.png").exists() && dir.join("stability_chart.csv").exists());
    // The M4 claim needs the unstable end of the chart, which this small range leaves out.
    let rows: Vec<_> = rows
        .into_iter()
        .filter(|r| !r.claim.starts_with("M4 pairs"))
        .collect();
    assert_all(&rows);
}
