//! The stability check at test sizes: the faer spectrum of the lattice Jacobian against the two
//! block-circulant spectra, the pairing chart's claims (Dehnen & Aly 2012), Toro's test 1 for
//! every scheme, and the oscillations of the unlimited reconstruction at the Sod shock.

use paper_checks::report::assert_all;
use paper_checks::stability::shocks::{self, SOD_N, SOD_T, TORO_T};
use paper_checks::stability::spectrum::{
    KernelChoice, Lattice, LatticeKind, SPECTRUM_TOL, SpectrumScheme, UNSTABLE_TOL,
};
use paper_checks::stability::{self, Config, OSCILLATION, chart_cell};

/// Lattice side of the tests: wider than twice the reach of every kernel at the η used.
const N: usize = 12;

fn hex(n: usize) -> Lattice {
    Lattice::new(LatticeKind::Hexagonal, n).unwrap()
}

#[test]
fn faer_spectrum_equals_the_lattice_sums() {
    let square = Lattice::new(LatticeKind::Square, N).unwrap();
    for (kernel, lattice) in KernelChoice::ALL
        .into_iter()
        .flat_map(|k| [(k, square), (k, hex(N))])
    {
        for eta in [1.15, 1.65] {
            let c = chart_cell(SpectrumScheme::Sph(kernel), lattice, eta).unwrap();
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
        let c = chart_cell(scheme, hex(N + 2), 1.25).unwrap();
        assert!(
            c.residual_blocks < SPECTRUM_TOL,
            "{scheme:?}: blocks {:.2e}",
            c.residual_blocks
        );
    }
}

/// Pairing measure: the most negative ω² at |k| ≥ k_N/2 of the lattice sum (checked against
/// faer's spectrum by `faer_spectrum_equals_the_lattice_sums`).
fn pairing(kernel: KernelChoice, lattice: Lattice, eta: f64) -> f64 {
    chart_cell(SpectrumScheme::Sph(kernel), lattice, eta)
        .unwrap()
        .pairing
        .unwrap()
}

#[test]
fn m4_pairs_beyond_a_threshold_and_wendland_less_than_m4() {
    let etas = [1.05, 1.45, 1.85, 2.25, 2.45];
    let lattice = hex(16);
    let deepest =
        |k: KernelChoice| -> Vec<f64> { etas.iter().map(|&e| pairing(k, lattice, e)).collect() };
    let m4 = deepest(KernelChoice::M4);
    assert!(
        m4[0] > -UNSTABLE_TOL,
        "M4 pairs already at η = 1.05: {m4:?}"
    );
    assert!(
        m4[4] < -UNSTABLE_TOL,
        "M4 does not pair at η = 2.45: {m4:?}"
    );
    let m4_min = m4.iter().copied().fold(f64::INFINITY, f64::min);
    for k in [KernelChoice::WendlandC2, KernelChoice::WendlandC4] {
        let w = deepest(k);
        let w_min = w.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(w_min > m4_min, "{k:?} {w:?} pairs deeper than M4 {m4:?}");
    }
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
fn unlimited_reconstruction_oscillates_more_than_minmod_at_the_sod_shock() {
    let mut tv = Vec::new();
    for spec in shocks::limiter_schemes().unwrap() {
        let run = shocks::run_tube(&spec, 1, SOD_N, SOD_T).unwrap();
        let m = run
            .outcome
            .metrics()
            .unwrap_or_else(|| panic!("{spec}: {}", run.outcome));
        tv.push((spec.to_string(), m.shock_oscillation));
    }
    let get = |l: &str| tv.iter().find(|(s, _)| s.ends_with(l)).unwrap().1;
    assert!(get("/unlimited") > get("/minmod"), "{tv:?}");
    // Either way the profile right of the contact is not monotone at this resolution.
    assert!(get("/unlimited") > OSCILLATION, "{tv:?}");
}

#[test]
fn check_rows_pass_at_a_small_configuration() {
    let config = Config {
        n: N,
        lattices: vec![LatticeKind::Hexagonal],
        etas: stability::eta_grid(1.45),
        kernels: vec![KernelChoice::M4, KernelChoice::WendlandC4],
        gsph: vec![(SpectrumScheme::Gsph1Linear, vec![1.25])],
        shock_n: 300,
        shock_schemes: vec!["sph".parse().unwrap(), "gsph2".parse().unwrap()],
        toro_tests: vec![1, 3],
        pairing: None,
        sedov: None,
        courant: vec![(
            "sph".parse().unwrap(),
            paper_checks::stability::courant::Test::Sod,
        )],
        interface: None,
    };
    let dir = std::env::temp_dir().join("paper-checks-stability-test");
    let rows = stability::check(&config, Some(&dir)).unwrap();
    assert!(rows.iter().all(|r| r.check == "stability"));
    assert!(dir.join("stability.png").exists() && dir.join("stability_chart.csv").exists());
    assert!(dir.join("stability_courant.csv").exists());
    assert_all(&rows);
}

/// On Sod's tube, standard SPH and I02 second order are stable at the default Courant number,
/// and standard SPH's explicit step has a limit within the scan (an explicit step is stable
/// only up to a Courant number of order one: there the error measure grows by orders of
/// magnitude or the run stops).
#[test]
fn default_courant_is_stable_and_sph_has_a_limit_on_sod() {
    use paper_checks::stability::courant::{self, GROWTH, SCAN, Test};
    for name in ["sph", "gsph2"] {
        let spec = name.parse().unwrap();
        let s = courant::search(&spec, Test::Sod).unwrap();
        let at = s.at(gsph::COURANT).unwrap();
        assert!(at.stable, "{name}: {:?} against {}", at.error, s.reference);
        assert!(s.c_max > gsph::COURANT, "{name}: C_max {}", s.c_max);
        if name == "sph" {
            assert!(!s.all_stable && s.c_max < SCAN[SCAN.len() - 1], "{s:?}");
            // Past the limit, the error is far beyond the criterion, not at its edge.
            let beyond = s.points.iter().filter(|p| p.courant > s.c_max + 0.2);
            for p in beyond {
                if let Ok(e) = p.error {
                    assert!(
                        e > 5.0 * GROWTH * s.reference,
                        "{name} at C = {}: {e}",
                        p.courant
                    );
                }
            }
        }
    }
}
