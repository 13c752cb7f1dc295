//! The KHI ablation on the smooth shear layer at a resolution beyond the opt-in check's:
//! whether the paper's scheme and the two variants that grow the mode most at nx = 64 keep
//! more of it at nx = 128 (64 particles per wavelength).
//!
//! Ignored (about 15 minutes on two cores): `cargo test --release -p paper-checks --test
//! shear_ablation -- --ignored --nocapture`.

use paper_checks::khi_ablation::VARIANTS;
use paper_checks::shear_ablation::measure;

#[test]
#[ignore]
fn the_mode_amplitude_rises_from_nx_64_to_128() {
    let chosen: Vec<_> = [0, 2, 9].iter().map(|&i| VARIANTS[i]).collect();
    let entries = measure(&chosen, &[64, 128]).unwrap();
    for e in &entries {
        println!(
            "{} nx={}: M(1.5)/M(0) = {:.4}, rate = {:.4}, {:.2} us per particle-step",
            e.spec,
            e.nx,
            e.gain,
            e.rate,
            e.us_per_particle_step()
        );
    }
    for (spec, _) in &chosen {
        let at = |nx| {
            entries
                .iter()
                .find(|e| e.spec == *spec && e.nx == nx)
                .unwrap()
        };
        assert!(
            at(128).gain > at(64).gain,
            "{spec}: {} at 128 against {} at 64",
            at(128).gain,
            at(64).gain
        );
    }
}
