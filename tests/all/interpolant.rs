//! Density interpolants: exactness against quadrature of the defining integral, mirror
//! symmetry, uniform states, positivity, degenerate inputs, f32 against f64.

use gsph::Real;
use gsph::interpolant::{Cubic, DensityInterpolant, Linear, PairLine, PairVolumes, Point};
use quickcheck::{Arbitrary, Gen, QuickCheck, TestResult};

// ---------------------------------------------------------------------------------------------
// Generators: map integers into physical ranges (raw quickcheck floats include NaN and inf).

/// Uniform in the open interval (0, 1).
fn unit(g: &mut Gen) -> f64 {
    (u32::arbitrary(g) as f64 + 0.5) / 4_294_967_296.0
}
fn uniform(g: &mut Gen, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * unit(g)
}
fn log_uniform(g: &mut Gen, lo: f64, hi: f64) -> f64 {
    lo * (hi / lo).powf(unit(g))
}
fn sign(g: &mut Gen) -> f64 {
    if bool::arbitrary(g) { 1.0 } else { -1.0 }
}

/// A physical pair: densities in 1e-2..1e2, h in [0.5, 2], r in (0, 3 h̄] (half of the cases
/// log-uniform down to 1e-9 h̄), slopes of either sign with |V'| h up to 10 V.
#[derive(Clone, Copy, Debug)]
struct Pair {
    v_i: f64,
    v_j: f64,
    dv_i: f64,
    dv_j: f64,
    r: f64,
    h_i: f64,
    h_j: f64,
}

impl Arbitrary for Pair {
    fn arbitrary(g: &mut Gen) -> Self {
        let v_i = 1.0 / log_uniform(g, 1e-2, 1e2);
        let v_j = 1.0 / log_uniform(g, 1e-2, 1e2);
        let h_i = uniform(g, 0.5, 2.0);
        let h_j = uniform(g, 0.5, 2.0);
        let h_bar = 0.5 * (h_i + h_j);
        let r = if bool::arbitrary(g) {
            3.0 * h_bar * unit(g)
        } else {
            3.0 * h_bar * log_uniform(g, 1e-9, 1.0)
        };
        let dv_i = sign(g) * v_i / h_i * log_uniform(g, 1e-3, 10.0);
        let dv_j = sign(g) * v_j / h_j * log_uniform(g, 1e-3, 10.0);
        Pair {
            v_i,
            v_j,
            dv_i,
            dv_j,
            r,
            h_i,
            h_j,
        }
    }
}

impl Pair {
    fn line<T: Real>(&self) -> PairLine<T> {
        PairLine {
            v_i: T::c(self.v_i),
            v_j: T::c(self.v_j),
            dv_i: T::c(self.dv_i),
            dv_j: T::c(self.dv_j),
            r: T::c(self.r),
        }
    }
    fn h_bar(&self) -> f64 {
        0.5 * (self.h_i + self.h_j)
    }
}

/// A cubic profile V(s) = c0 + c1 s + c2 s² + c3 s³ with c0 = 1/ρ, ρ in 1e-2..1e2, and
/// |c_k| h̄^k ≤ c0; r in [0.05, 3] h̄ (the rounding of the end data is amplified by
/// ~(h̄/r)² in the recovered A, so smaller r tests conditioning, not the formulas). Positivity of V
/// at the particles is checked by the tests.
#[derive(Clone, Copy, Debug)]
struct CubicProfile {
    c: [f64; 4],
    r: f64,
    h_i: f64,
    h_j: f64,
}

impl Arbitrary for CubicProfile {
    fn arbitrary(g: &mut Gen) -> Self {
        let h_i = uniform(g, 0.5, 2.0);
        let h_j = uniform(g, 0.5, 2.0);
        let h_bar = 0.5 * (h_i + h_j);
        let c0 = 1.0 / log_uniform(g, 1e-2, 1e2);
        let c1 = c0 * uniform(g, -1.0, 1.0) / h_bar;
        let c2 = c0 * uniform(g, -1.0, 1.0) / (h_bar * h_bar);
        let c3 = c0 * uniform(g, -1.0, 1.0) / (h_bar * h_bar * h_bar);
        let r = h_bar * uniform(g, 0.05, 3.0);
        CubicProfile {
            c: [c0, c1, c2, c3],
            r,
            h_i,
            h_j,
        }
    }
}

impl CubicProfile {
    fn v(&self, s: f64) -> f64 {
        let [c0, c1, c2, c3] = self.c;
        c0 + s * (c1 + s * (c2 + s * c3))
    }
    fn dv(&self, s: f64) -> f64 {
        let [_, c1, c2, c3] = self.c;
        c1 + s * (2.0 * c2 + s * 3.0 * c3)
    }
    fn line(&self) -> PairLine<f64> {
        let a = 0.5 * self.r;
        PairLine {
            v_i: self.v(a),
            v_j: self.v(-a),
            dv_i: self.dv(a),
            dv_j: self.dv(-a),
            r: self.r,
        }
    }
}

fn qc() -> QuickCheck {
    QuickCheck::new().tests(2000).max_tests(20000)
}

// ---------------------------------------------------------------------------------------------
// The defining integral by quadrature.

/// `(∫ V² G ds, ∫ s V² G ds)` with G the normalised Gaussian of variance h²/4: composite
/// Simpson over ±12σ with 4800 intervals (step σ/200). For a polynomial V of degree ≤ 3 the
/// truncation error is below 1e-25 relative and the rule error below 1e-14.
fn quadrature(v: impl Fn(f64) -> f64, h: f64) -> (f64, f64) {
    let sigma = 0.5 * h;
    let n = 4800;
    let a = -12.0 * sigma;
    let step = 24.0 * sigma / n as f64;
    let norm = 1.0 / ((2.0 * std::f64::consts::PI).sqrt() * sigma);
    let (mut m0, mut m1) = (0.0, 0.0);
    for k in 0..=n {
        let s = a + step * k as f64;
        let weight = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let f = weight * v(s).powi(2) * norm * (-0.5 * (s / sigma).powi(2)).exp();
        m0 += f;
        m1 += f * s;
    }
    (m0 * step / 3.0, m1 * step / 3.0)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Checks `v2_i`, `v2_j`, `s_star` against the quadrature of `v`: V² to `tol` relative,
/// s* to `tol · h̄` absolute.
fn matches_quadrature(
    got: PairVolumes<f64>,
    v: impl Fn(f64) -> f64,
    h_i: f64,
    h_j: f64,
    tol: f64,
) -> TestResult {
    let h_bar = 0.5 * (h_i + h_j);
    let (v2_i, _) = quadrature(&v, h_i);
    let (v2_j, _) = quadrature(&v, h_j);
    let (m0, m1) = quadrature(&v, h_bar);
    let s_star = m1 / m0;
    let ok = rel(got.v2_i, v2_i) < tol
        && rel(got.v2_j, v2_j) < tol
        && (got.s_star - s_star).abs() < tol * h_bar;
    if ok {
        TestResult::passed()
    } else {
        TestResult::error(format!(
            "got {got:?}, quadrature v2_i {v2_i}, v2_j {v2_j}, s* {s_star}"
        ))
    }
}

/// Every interpolant (the cubic with and without its safeguard) on one pair.
fn all<T: Real>(line: &PairLine<T>, h_i: T, h_j: T) -> [(&'static str, PairVolumes<T>); 4] {
    [
        (
            DensityInterpolant::<T>::name(&Point),
            Point.volumes(line, h_i, h_j),
        ),
        (
            DensityInterpolant::<T>::name(&Linear),
            Linear.volumes(line, h_i, h_j),
        ),
        (
            DensityInterpolant::<T>::name(&Cubic::new()),
            Cubic::new().volumes(line, h_i, h_j),
        ),
        (
            DensityInterpolant::<T>::name(&Cubic::pure()),
            Cubic::pure().volumes(line, h_i, h_j),
        ),
    ]
}

// ---------------------------------------------------------------------------------------------
// The moments the closed forms rest on.

#[test]
fn quadrature_reproduces_gaussian_moments() {
    for h in [0.5, 1.0, 1.7] {
        let moment = |k: i32| quadrature(|s| s.abs().powf(k as f64 / 2.0), h).0;
        assert!((moment(0) - 1.0).abs() < 1e-13);
        assert!(rel(moment(2), h.powi(2) / 4.0) < 1e-12, "<s²>");
        assert!(rel(moment(4), 3.0 * h.powi(4) / 16.0) < 1e-12, "<s⁴>");
        assert!(rel(moment(6), 15.0 * h.powi(6) / 64.0) < 1e-12, "<s⁶>");
        // With V = s the first-moment output is ⟨s·s²⟩ = ⟨s³⟩, which must vanish.
        let (_, m1) = quadrature(|s| s, h);
        assert!(m1.abs() < 1e-14 * h.powi(3), "<s³> = 0");
    }
}

// ---------------------------------------------------------------------------------------------
// Uniform density: V² = 1/ρ², s* = 0, for any h_i, h_j, r (including r = 0).

fn uniform_density<T: Real>(p: Pair) -> TestResult {
    let expected = (1.0 / p.v_i).powi(-2);
    for r in [p.r, 0.0] {
        let q = Pair {
            v_j: p.v_i,
            dv_i: 0.0,
            dv_j: 0.0,
            r,
            ..p
        };
        for (name, got) in all(&q.line::<T>(), T::c(p.h_i), T::c(p.h_j)) {
            let tol = 4.0 * T::eps().to_f64();
            let ok = rel(got.v2_i.to_f64(), expected) < tol
                && rel(got.v2_j.to_f64(), expected) < tol
                && got.s_star == T::zero();
            if !ok {
                return TestResult::error(format!(
                    "{name} ({}): {got:?}, expected V² = {expected}",
                    T::NAME
                ));
            }
        }
    }
    TestResult::passed()
}

#[test]
fn uniform_density_gives_inverse_square_and_centred_interface() {
    qc().quickcheck(uniform_density::<f64> as fn(Pair) -> TestResult);
    qc().quickcheck(uniform_density::<f32> as fn(Pair) -> TestResult);
}

// ---------------------------------------------------------------------------------------------
// Exactness: Linear for linear 1/ρ, Cubic for cubic 1/ρ, against the defining integral.

/// Tolerance of the exactness tests (f64): 1e-10 relative for V², 1e-10 h̄ for s*.
const EXACT_TOL: f64 = 1e-10;

#[test]
fn linear_is_exact_for_a_linear_profile() {
    fn prop(p: Pair) -> TestResult {
        if p.r <= 1e-6 * p.h_bar() {
            return TestResult::discard(); // degenerate: C = 0 by design
        }
        let c = (p.v_i - p.v_j) / p.r;
        let d = 0.5 * (p.v_i + p.v_j);
        let got = Linear.volumes(&p.line::<f64>(), p.h_i, p.h_j);
        matches_quadrature(got, |s| c * s + d, p.h_i, p.h_j, EXACT_TOL)
    }
    qc().tests(500).quickcheck(prop as fn(Pair) -> TestResult);
}

#[test]
fn cubic_is_exact_for_a_cubic_profile() {
    fn prop(c: CubicProfile) -> TestResult {
        let line = c.line();
        if !(line.v_i > 0.0 && line.v_j > 0.0 && line.dv_i * line.dv_j > 0.0) {
            return TestResult::discard(); // unphysical, or the safeguard would pick the linear
        }
        if line.r < 0.5 * 0.5 * (c.h_i + c.h_j) {
            return TestResult::discard(); // a close pair: the blend toward the linear applies
        }
        let got = Cubic::new().volumes(&line, c.h_i, c.h_j);
        matches_quadrature(got, |s| c.v(s), c.h_i, c.h_j, EXACT_TOL)
    }
    qc().tests(500)
        .quickcheck(prop as fn(CubicProfile) -> TestResult);
}

#[test]
fn pure_cubic_is_exact_for_any_cubic_profile() {
    fn prop(c: CubicProfile) -> TestResult {
        let line = c.line();
        if !(line.v_i > 0.0 && line.v_j > 0.0) {
            return TestResult::discard();
        }
        let got = Cubic::pure().volumes(&line, c.h_i, c.h_j);
        matches_quadrature(got, |s| c.v(s), c.h_i, c.h_j, EXACT_TOL)
    }
    qc().tests(500)
        .quickcheck(prop as fn(CubicProfile) -> TestResult);
}

/// The formulas of the reference notes (§5.1), expanded form, evaluated literally.
fn reference_cubic(l: &PairLine<f64>, h: f64) -> (f64, f64) {
    let (vi, vj, di, dj, ds) = (l.v_i, l.v_j, l.dv_i, l.dv_j, l.r);
    let a = -2.0 * (vi - vj) / ds.powi(3) + (di + dj) / ds.powi(2);
    let b = (di - dj) / (2.0 * ds);
    let c = 3.0 * (vi - vj) / (2.0 * ds) - (di + dj) / 4.0;
    let d = (vi + vj) / 2.0 - (di - dj) * ds / 8.0;
    let v2 = 15.0 / 64.0 * h.powi(6) * a * a
        + 3.0 / 16.0 * h.powi(4) * (2.0 * a * c + b * b)
        + 0.25 * h * h * (2.0 * b * d + c * c)
        + d * d;
    let num = 15.0 / 32.0 * h.powi(6) * a * b
        + 3.0 / 8.0 * h.powi(4) * (a * d + b * c)
        + 0.5 * h * h * c * d;
    (v2, num / v2)
}

#[test]
fn cubic_orthogonal_form_equals_reference_expanded_form() {
    fn prop(p: Pair) -> TestResult {
        if p.r < 0.05 * p.h_bar() {
            return TestResult::discard(); // the expanded form loses digits to cancellation there
        }
        let line = p.line::<f64>();
        let got = Cubic::pure().volumes(&line, p.h_i, p.h_j);
        let (v2_i, _) = reference_cubic(&line, p.h_i);
        let (v2_j, _) = reference_cubic(&line, p.h_j);
        let (_, s_star) = reference_cubic(&line, p.h_bar());
        TestResult::from_bool(
            rel(got.v2_i, v2_i) < 1e-11
                && rel(got.v2_j, v2_j) < 1e-11
                && (got.s_star - s_star).abs() < 1e-11 * p.h_bar(),
        )
    }
    qc().quickcheck(prop as fn(Pair) -> TestResult);
}

/// Close pairs (`Cubic::blend_close_pairs`): equal volumes V_i = V_j = 1 (secant g = 0), slopes
/// 0.1 and 0.3 (same sign, so the sign safeguard keeps the cubic), h_i = h_j = 1. The pure
/// cubic's A = (V'_i + V'_j)/Δs² makes V² grow as Δs⁻⁴; the blended cubic tends, as Δs → 0, to
/// A = 4 (V'_i + V'_j)/h̄² = 1.6, B = C = 0, D = 1, whose V² is p² + w q² + 6 w³ A² with
/// w = 1/4, p = 1, q = 3wA = 1.2: 1 + 0.36 + 0.24 = 1.6.
#[test]
fn cubic_close_pairs_have_bounded_volumes() {
    let line = |r: f64| PairLine::<f64> {
        v_i: 1.0,
        v_j: 1.0,
        dv_i: 0.1,
        dv_j: 0.3,
        r,
    };
    let pure = Cubic::pure().volumes(&line(1e-3), 1.0, 1.0);
    assert!(
        pure.v2_i > 1e9,
        "pure cubic V² {} at Δs = 1e-3 h",
        pure.v2_i
    );
    // Separations at which the slopes still count as significant for the sign safeguard
    // (|V'| Δs > 2e-6 V); the blend's corrections to the limit are O(Δs), 2e-4 at Δs = 1e-3.
    for r in [1e-3, 3e-4] {
        let got = Cubic::new().volumes(&line(r), 1.0, 1.0);
        assert!(
            (got.v2_i - 1.6).abs() < 1e-3 && (got.v2_j - 1.6).abs() < 1e-3,
            "blended V² {got:?} at Δs = {r}, limit 1.6"
        );
    }
    // At and above h̄/2 the blend is off: bit for bit the cubic with the sign safeguard alone.
    let sign_only = Cubic {
        fallback_to_linear: true,
        blend_close_pairs: false,
    };
    for r in [0.5, 0.7, 1.3, 2.9] {
        assert_eq!(
            Cubic::new().volumes(&line(r), 1.0, 1.0),
            sign_only.volumes(&line(r), 1.0, 1.0)
        );
    }
    // Continuous at h̄/2.
    let below = Cubic::new().volumes(&line(0.5 * (1.0 - 1e-9)), 1.0, 1.0);
    let at = Cubic::new().volumes(&line(0.5), 1.0, 1.0);
    assert!(rel(below.v2_i, at.v2_i) < 1e-7 && (below.s_star - at.s_star).abs() < 1e-7);
}

#[test]
fn cubic_reduces_to_linear() {
    fn prop(p: Pair) -> TestResult {
        if p.r <= 1e-6 * p.h_bar() {
            return TestResult::discard();
        }
        let lin = Linear.volumes(&p.line::<f64>(), p.h_i, p.h_j);
        // Slopes of opposite sign (or zero): the safeguard returns the linear result bit for bit.
        let opposite = Pair {
            dv_j: -p.dv_j.abs() * p.dv_i.signum(),
            ..p
        };
        let zero = Pair { dv_j: 0.0, ..p };
        for q in [opposite, zero] {
            if Cubic::new().volumes(&q.line::<f64>(), p.h_i, p.h_j) != lin {
                return TestResult::error(format!("safeguard did not fall back for {q:?}"));
            }
        }
        // Slopes equal to the secant slope: the Hermite cubic *is* the line.
        if p.r < 1e-3 * p.h_bar() {
            return TestResult::passed(); // A = (2g − 2g)/r² is then round-off over r²
        }
        let g = (p.v_i - p.v_j) / p.r;
        let secant = Pair {
            dv_i: g,
            dv_j: g,
            ..p
        };
        let cub = Cubic::pure().volumes(&secant.line::<f64>(), p.h_i, p.h_j);
        let tol = 1e-13 * (1.0 + (p.h_bar() / p.r).powi(2));
        TestResult::from_bool(
            rel(cub.v2_i, lin.v2_i) < tol
                && rel(cub.v2_j, lin.v2_j) < tol
                && (cub.s_star - lin.s_star).abs() < tol * p.h_bar(),
        )
    }
    qc().quickcheck(prop as fn(Pair) -> TestResult);
}

// ---------------------------------------------------------------------------------------------
// Mirror symmetry: swapping i and j swaps the volumes and negates s*, bit for bit.

fn swap_symmetry<T: Real>(p: Pair) -> TestResult {
    let line = p.line::<T>();
    let (h_i, h_j) = (T::c(p.h_i), T::c(p.h_j));
    let forward = all(&line, h_i, h_j);
    let backward = all(&line.swapped(), h_j, h_i);
    for ((name, f), (_, b)) in forward.iter().zip(backward.iter()) {
        if !(f.v2_i == b.v2_j && f.v2_j == b.v2_i && f.s_star == -b.s_star) {
            return TestResult::error(format!("{name} ({}): {f:?} vs swapped {b:?}", T::NAME));
        }
    }
    TestResult::passed()
}

#[test]
fn swapping_i_and_j_mirrors_the_pair() {
    qc().quickcheck(swap_symmetry::<f64> as fn(Pair) -> TestResult);
    qc().quickcheck(swap_symmetry::<f32> as fn(Pair) -> TestResult);
}

#[test]
fn swapped_line_is_the_mirror_image() {
    let l = PairLine {
        v_i: 1.0,
        v_j: 2.0,
        dv_i: 3.0,
        dv_j: 4.0,
        r: 0.5,
    };
    let m = l.swapped();
    assert_eq!(
        (m.v_i, m.v_j, m.dv_i, m.dv_j, m.r),
        (2.0, 1.0, -4.0, -3.0, 0.5)
    );
}

// ---------------------------------------------------------------------------------------------
// Positivity and finiteness.

fn positive_and_finite<T: Real>(p: Pair) -> TestResult {
    for (name, got) in all(&p.line::<T>(), T::c(p.h_i), T::c(p.h_j)) {
        let finite = [got.v2_i, got.v2_j, got.s_star]
            .iter()
            .all(|x| x.to_f64().is_finite());
        if !(finite && got.v2_i > T::zero() && got.v2_j > T::zero()) {
            return TestResult::error(format!("{name} ({}): {got:?}", T::NAME));
        }
    }
    TestResult::passed()
}

#[test]
fn volumes_are_positive_and_finite() {
    qc().quickcheck(positive_and_finite::<f64> as fn(Pair) -> TestResult);
    qc().quickcheck(positive_and_finite::<f32> as fn(Pair) -> TestResult);
}

fn degenerate_inputs<T: Real>(rs: &[f64]) {
    let thr = T::eps().sqrt().to_f64();
    let mut seps: Vec<f64> = rs.to_vec();
    for f in [0.5, 1.0, 1.0 + 1e-6, 1.01, 2.0, 10.0] {
        seps.push(f * thr * 1.25); // around the threshold for h̄ = 1.25
    }
    seps.extend([1e-6, 1e-3, 0.1, 1.0, 3.0]);
    for &r in &seps {
        for (rho_i, rho_j) in [(1.0, 1.0), (1e-2, 1e2), (1e2, 1e-2), (1.0, 1.0 + 1e-7)] {
            let (v_i, v_j) = (1.0 / rho_i, 1.0 / rho_j);
            for (si, sj) in [
                (0.0, 0.0),
                (1.0, 1.0),
                (-1.0, -1.0),
                (1.0, -1.0),
                (10.0, 10.0),
                (-10.0, 10.0),
            ] {
                let p = Pair {
                    v_i,
                    v_j,
                    dv_i: si * v_i,
                    dv_j: sj * v_j,
                    r,
                    h_i: 0.5,
                    h_j: 2.0,
                };
                let res = positive_and_finite::<T>(p);
                assert!(
                    !res.is_failure() && !res.is_error(),
                    "{} r = {r:e}: {:?} -> {:?}",
                    T::NAME,
                    p,
                    all(&p.line::<T>(), T::c(0.5), T::c(2.0))
                );
            }
        }
    }
}

#[test]
fn no_nan_or_inf_for_degenerate_separations() {
    degenerate_inputs::<f64>(&[0.0, 5e-324, 1e-300, f64::MIN_POSITIVE, 1e-200, 1e-20]);
    degenerate_inputs::<f32>(&[0.0, 1e-45, 1e-40, 1e-38, 1e-30, 1e-10]);
}

#[test]
fn degenerate_separation_treats_the_pair_as_one_point() {
    let line = PairLine {
        v_i: 2.0,
        v_j: 1.0,
        dv_i: 5.0,
        dv_j: 7.0,
        r: 1e-300,
    };
    let expected = PairVolumes {
        v2_i: 2.25,
        v2_j: 2.25,
        s_star: 0.0,
    };
    assert_eq!(Linear.volumes(&line, 1.0, 1.5), expected);
    assert_eq!(Cubic::new().volumes(&line, 1.0, 1.5), expected);
    assert_eq!(Cubic::pure().volumes(&line, 1.0, 1.5), expected);
    assert_eq!(
        Point.volumes(&line, 1.0, 1.5),
        PairVolumes {
            v2_i: 4.0,
            v2_j: 1.0,
            s_star: 0.0
        }
    );
}

// ---------------------------------------------------------------------------------------------
// f32 against f64, and the linear interface position.

#[test]
fn f32_agrees_with_f64() {
    fn prop(p: Pair) -> TestResult {
        if p.r < 0.01 * p.h_bar() {
            return TestResult::discard(); // below this the types' degenerate thresholds differ
        }
        // The same inputs in both types: round to f32 first.
        let q = |x: f64| x as f32 as f64;
        let p = Pair {
            v_i: q(p.v_i),
            v_j: q(p.v_j),
            dv_i: q(p.dv_i),
            dv_j: q(p.dv_j),
            r: q(p.r),
            h_i: q(p.h_i),
            h_j: q(p.h_j),
        };
        let lo = all(&p.line::<f32>(), p.h_i as f32, p.h_j as f32);
        let hi = all(&p.line::<f64>(), p.h_i, p.h_j);
        // Forming slopes from differences over r amplifies input rounding by up to (h̄/r)².
        let tol = 32.0 * f32::EPSILON as f64 * (1.0 + (p.h_bar() / p.r).powi(2));
        for ((name, a), (_, b)) in lo.iter().zip(hi.iter()) {
            let scale = b.v2_i.max(b.v2_j);
            let ok = (a.v2_i as f64 - b.v2_i).abs() < tol * scale
                && (a.v2_j as f64 - b.v2_j).abs() < tol * scale
                && (a.s_star as f64 - b.s_star).abs() < tol * p.h_bar();
            if !ok {
                return TestResult::error(format!("{name}: f32 {a:?} vs f64 {b:?} (tol {tol:e})"));
            }
        }
        TestResult::passed()
    }
    qc().quickcheck(prop as fn(Pair) -> TestResult);
}

#[test]
fn linear_interface_lies_towards_the_lower_density_within_half_h() {
    fn prop(p: Pair) -> TestResult {
        if p.r <= 1e-6 * p.h_bar() || p.v_i == p.v_j {
            return TestResult::discard();
        }
        let s = Linear.volumes(&p.line::<f64>(), p.h_i, p.h_j).s_star;
        TestResult::from_bool(s.abs() <= 0.5 * p.h_bar() && s.signum() == (p.v_i - p.v_j).signum())
    }
    qc().quickcheck(prop as fn(Pair) -> TestResult);
}

#[test]
fn point_is_cw03_and_slope_requirements_are_declared() {
    let line = PairLine {
        v_i: 0.5,
        v_j: 4.0,
        dv_i: 1.0,
        dv_j: 1.0,
        r: 0.3,
    };
    assert_eq!(
        Point.volumes(&line, 1.0, 2.0),
        PairVolumes {
            v2_i: 0.25,
            v2_j: 16.0,
            s_star: 0.0
        }
    );
    let needs = [
        <Point as DensityInterpolant<f64>>::NEEDS_SLOPES,
        <Linear as DensityInterpolant<f64>>::NEEDS_SLOPES,
        <Cubic as DensityInterpolant<f64>>::NEEDS_SLOPES,
    ];
    assert_eq!(needs, [false, false, true]);
    assert_eq!(
        Cubic::default(),
        Cubic {
            fallback_to_linear: true,
            blend_close_pairs: true,
        }
    );
}

#[test]
fn linear_known_value() {
    // V_i = 1, V_j = 0.5, r = 0.5, h = 1: C = 1, D = 0.75, V² = 0.5625 + 0.25, s* = 0.375/0.8125.
    let v = Linear.volumes(
        &PairLine::<f64> {
            v_i: 1.0,
            v_j: 0.5,
            dv_i: 0.0,
            dv_j: 0.0,
            r: 0.5,
        },
        1.0,
        1.0,
    );
    assert!((v.v2_i - 0.8125).abs() < 1e-15 && (v.v2_j - 0.8125).abs() < 1e-15);
    assert!((v.s_star - 0.375 / 0.8125).abs() < 1e-15);
}

/// The shear layer at nx = 128 with the cubic interpolant (otherwise the default I02 scheme):
/// with the sign safeguard alone, two particles came to 0.056 h of each other, their pair's
/// `h⁶A²` term drove them apart at |v| ≈ 1.4 (three times the shear speed), and the run stopped
/// at t = 0.906 (step 1149) with a negative specific internal energy. With the close-pair blend
/// it runs (to t = 2 in `gsph run shear --nx 128 --scheme gsph2/exact/cubic/minmod`). The
/// smallest lattice that fails (nx = 64 and 96 run to t = 2 without the blend), to t = 1.
#[test]
#[ignore = "large: cargo test --release --test all -- --ignored cubic_shear"]
fn cubic_shear_layer_at_nx_128_runs_past_the_old_failure() {
    use gsph::RunConfig;
    use gsph::scene::shear_layer;
    use gsph::select::SchemeSpec;
    let spec: SchemeSpec = "gsph2/exact/cubic/minmod".parse().unwrap();
    let scene = shear_layer::<f64>(128, spec.eta(2)).unwrap();
    let mut sim = spec.simulation(scene, RunConfig::default()).unwrap();
    let t_end = 1.0;
    sim.run_until(t_end, &mut |_| true)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(sim.time() >= t_end);
}
