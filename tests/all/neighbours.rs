//! Cell-grid neighbour lists against the brute-force reference.

use gsph::nalgebra::SVector;
use gsph::neighbours::{NO_REVERSE, Neighbours, PairOnce, Reach, brute_force};
use gsph::{Boundary, Domain};
use quickcheck::{QuickCheck, TestResult};

use crate::common::Rng;

const KINDS: [Boundary; 3] = [Boundary::Periodic, Boundary::Mirror, Boundary::Open];

/// Random particles in a box with random per-axis boundaries and per-particle h varying by a
/// factor of 3, at random or (`graded`) rising along axis 0 so that the grid's cells differ in
/// their largest h and a query skips cells; the grid lists must equal the brute-force lists
/// exactly (as sets).
fn agrees<const D: usize>(seed: u64, n: usize, reach: Reach, graded: bool) -> TestResult {
    let mut rng = Rng(seed);
    let bc: [Boundary; D] = std::array::from_fn(|_| KINDS[(rng.next_u64() % 3) as usize]);
    let lo = SVector::<f64, D>::from_fn(|_, _| rng.range(-1.0, 0.0));
    let hi = lo + SVector::<f64, D>::from_fn(|_, _| rng.range(1.5, 3.0));
    let domain = Domain::new(lo, hi, bc).unwrap();
    let x: Vec<SVector<f64, D>> = (0..n)
        .map(|_| SVector::from_fn(|a, _| rng.range(lo[a], hi[a])))
        .collect();
    let kappa = 2.0;
    let h: Vec<f64> = if graded {
        x.iter()
            .map(|p| 0.1 + 0.2 * (p[0] - lo[0]) / (hi[0] - lo[0]))
            .collect()
    } else {
        (0..n).map(|_| rng.range(0.1, 0.3)).collect()
    };
    let mut nb = Neighbours::new();
    nb.build(&domain, &x, &h, kappa, reach).unwrap();
    let reference = brute_force(&domain, &x, &h, kappa, reach);
    if reach == Reach::Symmetric {
        // The reverse index: entry i → (j, 0) points at j → (i, 0), an involution; image
        // entries have none. Merged in three blocks of slots (three threads), and the same
        // index from one block.
        let pool = |t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
        };
        let mut serial = nb.clone();
        pool(1).install(|| serial.compute_reverse());
        pool(3).install(|| nb.compute_reverse());
        let rev = nb.reverse();
        let one = serial.reverse();
        if (0..rev.len()).any(|k| rev.get(k) != one.get(k)) || rev.len() != one.len() {
            return TestResult::error("the reverse index depends on the thread count");
        }
        let once = PairOnce::new(&nb);
        for i in 0..n {
            for pair in nb.pairs(i, &x) {
                let (j, r) = (pair.j, rev.get(pair.entry));
                if !pair.is_real() {
                    if r != NO_REVERSE {
                        return TestResult::error("image entry with a reverse");
                    }
                    if !once.owns(i, &pair) {
                        return TestResult::error("image entry not solved by its particle");
                    }
                    continue;
                }
                let r = r as usize;
                let back = nb.pairs(j, &x).find(|q| q.entry == r);
                if back.map(|q| (q.j, q.is_real())) != Some((i, true))
                    || rev.get(r) as usize != pair.entry
                {
                    return TestResult::error(format!("reverse of {i} -> {j} is wrong"));
                }
                // Solved once: by exactly one of the two members, the lower index.
                let back = back.unwrap();
                if once.owns(i, &pair) == once.owns(j, &back) || once.owns(i, &pair) != (j > i) {
                    return TestResult::error(format!("pair {i}, {j} not solved once"));
                }
            }
        }
    }
    for i in 0..n {
        let mut got = nb.listed(i);
        got.sort();
        if got != reference[i] {
            return TestResult::error(format!(
                "D={D} bc={bc:?} particle {i}: grid {got:?} != brute {:?}",
                reference[i]
            ));
        }
        // The stored image really is within reach.
        for pair in nb.pairs(i, &x) {
            let (j, r) = (pair.j, pair.r);
            let hh = if reach == Reach::Gather {
                h[i]
            } else {
                h[i].max(h[j])
            };
            if r >= kappa * hh {
                return TestResult::error("entry beyond reach");
            }
        }
    }
    TestResult::passed()
}

fn run(f: fn(u64) -> TestResult) {
    QuickCheck::new().tests(60).quickcheck(f);
}

#[test]
fn grid_matches_brute_force_1d() {
    run(|s| agrees::<1>(s, 40, Reach::Gather, false));
    run(|s| agrees::<1>(s, 40, Reach::Symmetric, false));
    run(|s| agrees::<1>(s, 40, Reach::Gather, true));
    run(|s| agrees::<1>(s, 40, Reach::Symmetric, true));
}

#[test]
fn grid_matches_brute_force_2d() {
    run(|s| agrees::<2>(s, 150, Reach::Gather, false));
    run(|s| agrees::<2>(s, 150, Reach::Symmetric, false));
    run(|s| agrees::<2>(s, 150, Reach::Gather, true));
    run(|s| agrees::<2>(s, 150, Reach::Symmetric, true));
}

#[test]
fn grid_matches_brute_force_3d() {
    run(|s| agrees::<3>(s, 300, Reach::Gather, false));
    run(|s| agrees::<3>(s, 300, Reach::Symmetric, false));
    run(|s| agrees::<3>(s, 300, Reach::Gather, true));
    run(|s| agrees::<3>(s, 300, Reach::Symmetric, true));
}

/// Every boundary kind on every axis at once, explicitly (quickcheck's draws could miss one).
#[test]
fn every_uniform_boundary_kind() {
    for (k, &b) in KINDS.iter().enumerate() {
        let mut rng = Rng(k as u64 + 7);
        let domain = Domain::<f64, 2>::uniform(SVector::zeros(), SVector::repeat(2.0), b).unwrap();
        let x: Vec<_> = (0..200).map(|_| rng.vector::<2>(0.0, 2.0)).collect();
        let h: Vec<f64> = (0..200).map(|_| rng.range(0.1, 0.25)).collect();
        for reach in [Reach::Gather, Reach::Symmetric] {
            let mut nb = Neighbours::new();
            nb.build(&domain, &x, &h, 2.0, reach).unwrap();
            let reference = brute_force(&domain, &x, &h, 2.0, reach);
            let total: usize = reference.iter().map(Vec::len).sum();
            assert_eq!(nb.total(), total, "{b:?} {reach:?}");
            for (i, want) in reference.iter().enumerate() {
                let mut got = nb.listed(i);
                got.sort();
                assert_eq!(&got, want, "{b:?} {reach:?} particle {i}");
            }
        }
    }
}

/// Symmetric lists are symmetric: j lists i (through the inverse image) whenever i lists j.
#[test]
fn symmetric_reach_is_symmetric() {
    let mut rng = Rng(99);
    let domain =
        Domain::<f64, 2>::uniform(SVector::zeros(), SVector::repeat(2.0), Boundary::Periodic)
            .unwrap();
    let x: Vec<_> = (0..300).map(|_| rng.vector::<2>(0.0, 2.0)).collect();
    let h: Vec<f64> = (0..300).map(|_| rng.range(0.05, 0.2)).collect();
    let mut nb = Neighbours::new();
    nb.build(&domain, &x, &h, 2.0, Reach::Symmetric).unwrap();
    let count = |i: usize, j: usize| nb.pairs(i, &x).filter(|p| p.j == j).count();
    for i in 0..x.len() {
        for pair in nb.pairs(i, &x) {
            let j = pair.j;
            assert_eq!(count(i, j), count(j, i), "pair ({i}, {j})");
        }
    }
}

#[test]
fn too_small_periodic_box_is_rejected() {
    let domain =
        Domain::<f64, 1>::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Periodic)
            .unwrap();
    let x = vec![SVector::repeat(0.5); 3];
    let h = vec![0.3; 3];
    let err = Neighbours::new()
        .build(&domain, &x, &h, 2.0, Reach::Gather)
        .unwrap_err();
    assert!(
        matches!(err, gsph::Error::DomainTooSmall { axis: 0, .. }),
        "{err}"
    );
}

/// A mirror axis narrower than the kernel support would need doubly reflected images: the build
/// fails with the axis, its boundary and the support κ h_max.
#[test]
fn too_narrow_mirror_strip_is_rejected() {
    let domain = Domain::<f64, 2>::new(
        SVector::zeros(),
        SVector::<f64, 2>::new(2.0, 0.5),
        [Boundary::Periodic, Boundary::Mirror],
    )
    .unwrap();
    let x = vec![SVector::<f64, 2>::new(1.0, 0.25); 3];
    let h = vec![0.3; 3];
    let err = Neighbours::new()
        .build(&domain, &x, &h, 2.0, Reach::Gather)
        .unwrap_err();
    match err {
        gsph::Error::DomainTooSmall {
            axis,
            boundary,
            length,
            support,
        } => {
            assert_eq!((axis, boundary), (1, Boundary::Mirror));
            assert_eq!(length, 0.5);
            assert_eq!(support, 2.0 * 0.3);
        }
        e => panic!("unexpected error {e}"),
    }
    assert!(err.to_string().contains("mirror axis 1"), "{err}");
    // As wide as the support: accepted.
    let h = vec![0.25; 3];
    assert!(
        Neighbours::new()
            .build(&domain, &x, &h, 2.0, Reach::Gather)
            .is_ok()
    );
}

/// The density search widens the list by a margin; the domain check and the error quote the
/// kernel support alone.
#[test]
fn search_margin_is_not_part_of_the_checked_support() {
    let domain =
        Domain::<f64, 1>::uniform(SVector::zeros(), SVector::repeat(1.0), Boundary::Periodic)
            .unwrap();
    let x = vec![SVector::repeat(0.5); 3];
    // 2 · 2 · 0.24 = 0.96 < 1 < 2 · 2 · 0.24 · 1.1.
    let h = vec![0.24; 3];
    let mut nb = Neighbours::new();
    nb.build_with_margin(&domain, &x, &h, 2.0, 1.1, Reach::Gather)
        .unwrap();
    let h = vec![0.26; 3];
    let err = nb
        .build_with_margin(&domain, &x, &h, 2.0, 1.1, Reach::Gather)
        .unwrap_err();
    assert!(
        matches!(err, gsph::Error::DomainTooSmall { axis: 0, boundary: Boundary::Periodic, support, .. } if support == 2.0 * 0.26),
        "{err}"
    );
}

/// Kept lists (skin s) over a random walk: at every step the pair view yields exactly the pairs
/// of a fresh build, with the same images and bit-identical separations, although the list is
/// rebuilt only now and then; shared pairs stay shared consistently from both sides.
fn kept_agrees<const D: usize>(seed: u64, n: usize) -> TestResult {
    let mut rng = Rng(seed);
    let bc: [Boundary; D] = std::array::from_fn(|_| KINDS[(rng.next_u64() % 3) as usize]);
    let lo = SVector::<f64, D>::from_fn(|_, _| rng.range(-1.0, 0.0));
    let hi = lo + SVector::<f64, D>::from_fn(|_, _| rng.range(1.5, 3.0));
    let domain = Domain::new(lo, hi, bc).unwrap();
    let mut x: Vec<SVector<f64, D>> = (0..n)
        .map(|_| SVector::from_fn(|a, _| rng.range(lo[a], hi[a])))
        .collect();
    let mut h: Vec<f64> = (0..n).map(|_| rng.range(0.1, 0.3)).collect();
    // Large steady velocities, so that particles cross periodic faces and mirror walls.
    let mut v: Vec<SVector<f64, D>> = (0..n)
        .map(|_| SVector::from_fn(|_, _| rng.range(-1.0, 1.0)))
        .collect();
    let (kappa, skin) = (2.0, 0.25);
    let (mut kept, mut fresh) = (Neighbours::new(), Neighbours::new());
    let steps = 40;
    for step in 0..steps {
        kept.build_kept(&domain, &x, &h, kappa, skin, true).unwrap();
        fresh
            .build(&domain, &x, &h, kappa, Reach::Symmetric)
            .unwrap();
        let once = PairOnce::new(&kept);
        for i in 0..n {
            let key = |p: gsph::neighbours::Pair<'_, f64, D>| {
                (
                    p.j,
                    p.is_real(),
                    p.xij.iter().map(|c| c.to_bits()).collect::<Vec<_>>(),
                    p.r.to_bits(),
                )
            };
            let mut a: Vec<_> = kept.pairs(i, &x).map(key).collect();
            let mut b: Vec<_> = fresh.pairs(i, &x).map(key).collect();
            a.sort();
            b.sort();
            if a != b {
                return TestResult::error(format!(
                    "D={D} bc={bc:?} step {step} particle {i}: kept {} pairs, fresh {}",
                    a.len(),
                    b.len()
                ));
            }
            for pair in kept.pairs(i, &x) {
                if once.owns(i, &pair) {
                    continue;
                }
                // Not owned: the owner j lists i through the reverse entry and solves it.
                let r = kept.reverse().get(pair.entry) as usize;
                let back = kept.pairs(pair.j, &x).find(|q| q.entry == r);
                if !back.is_some_and(|q| q.j == i && q.is_real() && once.owns(pair.j, &q)) {
                    return TestResult::error(format!("step {step}: shared pair {i} not solved"));
                }
            }
        }
        // Drift 0.004 per step in each component at most, h within ±1 % of its start, walls
        // and periodic faces applied as the integrator does.
        for ((xi, vi), hi) in x.iter_mut().zip(&mut v).zip(&mut h) {
            *xi += *vi * 0.004;
            domain.enforce(xi, vi);
            *hi *= 1.0 + 0.01 * rng.range(-1.0, 1.0) / steps as f64;
        }
    }
    let (builds, calls) = kept.kept_counts();
    if calls != steps || builds * 3 > calls {
        return TestResult::error(format!("{builds} builds in {calls} calls"));
    }
    TestResult::passed()
}

#[test]
fn kept_lists_yield_the_pairs_of_a_fresh_build() {
    QuickCheck::new()
        .tests(20)
        .quickcheck((|s| kept_agrees::<1>(s, 30)) as fn(u64) -> TestResult);
    QuickCheck::new()
        .tests(20)
        .quickcheck((|s| kept_agrees::<2>(s, 120)) as fn(u64) -> TestResult);
    QuickCheck::new()
        .tests(10)
        .quickcheck((|s| kept_agrees::<3>(s, 250)) as fn(u64) -> TestResult);
}
