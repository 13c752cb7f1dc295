//! Tests of `gsph::kernel`: normalisation, derivatives, support, monotonicity, f32/f64, moments.
//!
//! Tolerances are stated at each assertion together with the reason for their size. All
//! quickcheck properties map raw `u32`s into the physical ranges (h log-uniform in [0.1, 10],
//! q uniform in [0, 1.2·support]), so the generator covers the whole domain including the
//! outside of the support.

use gsph::kernel::{CubicSpline, Gaussian, Kernel, WendlandC2, WendlandC4};
use nalgebra::SVector;
use quickcheck::{QuickCheck, TestResult};
use std::f64::consts::PI;

// ----------------------------------------------------------------------------------------------
// helpers

/// Number of quickcheck cases per (kernel, dimension) and property.
const QC_TESTS: u64 = 2000;

/// quickcheck runner that insists on `QC_TESTS` passed (not discarded) cases.
fn qc() -> QuickCheck {
    QuickCheck::new()
        .tests(QC_TESTS)
        .max_tests(10 * QC_TESTS)
        .min_tests_passed(QC_TESTS)
}

/// u32 → [0, 1].
fn unit(a: u32) -> f64 {
    a as f64 / u32::MAX as f64
}
/// u32 → h ∈ [0.1, 10], log-uniform.
fn h_of(a: u32) -> f64 {
    0.1 * 100f64.powf(unit(a))
}
/// u32 → q ∈ [0, 1.2·support].
fn q_of<K: Kernel<f64>>(k: &K, a: u32) -> f64 {
    1.2 * k.support() * unit(a)
}

/// Surface of the unit sphere in D dimensions: 2, 2π, 4π.
fn s_d(d: usize) -> f64 {
    [2.0, 2.0 * PI, 4.0 * PI][d - 1]
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n, standard recurrence).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// ∫ q^p W(r, h) dV over all space in D dimensions, in radial form
/// ∫_0^{s h} (r/h)^p W(r, h) S_D r^{D−1} dr, by composite 8-point Gauss–Legendre on 32 panels
/// per unit of q. Panel edges fall on every integer q, hence on every breakpoint of the
/// kernels here (q = 1, 2, 3): each panel sees a polynomial of degree ≤ 14 (Wendland C⁴ in 3-D
/// with p = 2), which the 8-point rule integrates exactly (degree ≤ 15); for the Gaussian
/// the rule's error on panels of width 1/32 is far below f64 round-off.
fn moment<K: Kernel<f64>, const D: usize>(k: &K, h: f64, p: i32) -> f64 {
    let gl = gauss_legendre(8);
    let panels = (32.0 * k.support()).round() as usize;
    let dr = k.support() * h / panels as f64;
    let mut sum = 0.0;
    for i in 0..panels {
        let mid = (i as f64 + 0.5) * dr;
        let mut s = 0.0;
        for &(x, wt) in &gl {
            let r = mid + 0.5 * dr * x;
            s += wt * (r / h).powi(p) * k.w::<D>(r, h) * r.powi(D as i32 - 1);
        }
        sum += 0.5 * dr * s;
    }
    s_d(D) * sum
}

/// erfc(x) for x > 0 by the continued fraction
/// erfc x = e^{−x²}/√π · 1/(x + (1/2)/(x + 1/(x + (3/2)/(x + 2/(x + …))))), evaluated backwards.
fn erfc_cf(x: f64) -> f64 {
    let mut t = x;
    for k in (1..200).rev() {
        t = x + 0.5 * k as f64 / t;
    }
    (-x * x).exp() / PI.sqrt() / t
}

/// Analytic mass deficit 1 − ∫W dV of the Gaussian truncated at q = 3.
fn gaussian_deficit(d: usize) -> f64 {
    let e9 = (-9.0f64).exp();
    match d {
        1 => erfc_cf(3.0),                        // 2 ∫_3^∞ e^{−q²}/√π dq
        2 => e9,                                  // ∫_3^∞ 2q e^{−q²} dq
        3 => erfc_cf(3.0) + 6.0 / PI.sqrt() * e9, // 4/√π ∫_3^∞ q² e^{−q²} dq
        _ => unreachable!(),
    }
}

/// Analytic second moment ∫ q² W dV of the truncated Gaussian: D/2 minus the tail beyond q = 3.
fn gaussian_second_moment(d: usize) -> f64 {
    let e9 = (-9.0f64).exp();
    let erfc3 = erfc_cf(3.0);
    let tail = match d {
        1 => 3.0 / PI.sqrt() * e9 + 0.5 * erfc3, // 2/√π ∫_3^∞ q² e^{−q²}
        2 => 10.0 * e9,                          // 2 ∫_3^∞ q³ e^{−q²}
        3 => 63.0 / PI.sqrt() * e9 + 1.5 * erfc3, // 4/√π ∫_3^∞ q⁴ e^{−q²}
        _ => unreachable!(),
    };
    0.5 * d as f64 - tail
}

/// Max over q ∈ [0, support] of |f'(q)| (fine scan), the natural scale of ∂W/∂r in units of
/// σ_D/h^{D+1}.
fn max_abs_df<K: Kernel<f64>>(k: &K, dim: usize) -> f64 {
    (0..=10_000)
        .map(|i| k.df(k.support() * i as f64 / 10_000.0, dim).abs())
        .fold(0.0, f64::max)
}

/// Runs `$f::<K, D>()` for every kernel and D = 1, 2, 3.
macro_rules! all_kernels_dims {
    ($f:ident) => {{
        $f::<Gaussian, 1>();
        $f::<Gaussian, 2>();
        $f::<Gaussian, 3>();
        $f::<CubicSpline, 1>();
        $f::<CubicSpline, 2>();
        $f::<CubicSpline, 3>();
        $f::<WendlandC2, 1>();
        $f::<WendlandC2, 2>();
        $f::<WendlandC2, 3>();
        $f::<WendlandC4, 1>();
        $f::<WendlandC4, 2>();
        $f::<WendlandC4, 3>();
    }};
}

// ----------------------------------------------------------------------------------------------
// normalisation and moments

fn check_normalisation<K: Kernel<f64> + Default, const D: usize>() {
    let k = K::default();
    for h in [0.37, 1.0, 4.2] {
        let m = moment::<K, D>(&k, h, 0);
        let deficit = 1.0 - m;
        if k.name() == "gaussian" {
            // Deficit vs analytic truncation deficit: quadrature exact to round-off (~1e-15);
            // 1e-12 absolute is 3e-9 of the smallest deficit (2.2e-5), far tighter than the
            // 1e-8 requested, and a renormalised Gaussian (deficit 0) fails by ≥ 2.2e-5.
            let exact = gaussian_deficit(D);
            println!(
                "{} D={D} h={h}: deficit {deficit:.10e} (analytic {exact:.10e}, diff {:.1e})",
                k.name(),
                deficit - exact
            );
            assert!(
                (deficit - exact).abs() < 1e-12,
                "{} D={D} h={h}: deficit {deficit:e}, analytic {exact:e}",
                k.name()
            );
        } else {
            // Piecewise polynomials integrated exactly: only round-off (~1e-15) remains.
            println!("{} D={D} h={h}: 1 - ∫W dV = {deficit:.3e}", k.name());
            assert!(
                deficit.abs() < 1e-12,
                "{} D={D} h={h}: ∫W dV = {m}",
                k.name()
            );
        }
    }
}

#[test]
fn normalisation() {
    all_kernels_dims!(check_normalisation);
}

#[test]
fn erfc_reference() {
    // The continued fraction converges to round-off at x = 3; the literature value of
    // erfc(3) is 2.2090496998585441373e-5. 1e-14 relative ≈ 50 ulp.
    let e = erfc_cf(3.0);
    assert!(
        (e / 2.209_049_699_858_544e-5 - 1.0).abs() < 1e-14,
        "erfc(3) = {e:e}"
    );
    // The values quoted in the Gaussian's documentation (to the digits quoted).
    assert!((gaussian_deficit(1) - 2.2090e-5).abs() < 0.5e-9);
    assert!((gaussian_deficit(2) - 1.2341e-4).abs() < 0.5e-8);
    assert!((gaussian_deficit(3) - 4.3985e-4).abs() < 0.5e-8);
}

/// ∫ q² W dV (second moment in units of h²), exact values: Gaussian D/2 − tail; cubic spline
/// 1/3 (1-D M4 = four-fold box convolution, variance 4/12), 31/49, 9/10; Wendland C2 8/21,
/// 5/9, 4/5; Wendland C4 4/15, 14/33, 8/13 (rational arithmetic on the polynomials).
#[test]
fn second_moment() {
    fn check<K: Kernel<f64> + Default, const D: usize>(exact: f64) {
        let k = K::default();
        let m = moment::<K, D>(&k, 1.7, 2);
        println!("{:>12} D={D}: ∫ q² W dV = {m:.12}", k.name());
        // Exact quadrature (see `moment`), so 1e-12 covers round-off only.
        assert!(
            (m - exact).abs() < 1e-12,
            "{} D={D}: {m} vs {exact}",
            k.name()
        );
    }
    check::<Gaussian, 1>(gaussian_second_moment(1));
    check::<Gaussian, 2>(gaussian_second_moment(2));
    check::<Gaussian, 3>(gaussian_second_moment(3));
    check::<CubicSpline, 1>(1.0 / 3.0);
    check::<CubicSpline, 2>(31.0 / 49.0);
    check::<CubicSpline, 3>(9.0 / 10.0);
    check::<WendlandC2, 1>(8.0 / 21.0);
    check::<WendlandC2, 2>(5.0 / 9.0);
    check::<WendlandC2, 3>(4.0 / 5.0);
    check::<WendlandC4, 1>(4.0 / 15.0);
    check::<WendlandC4, 2>(14.0 / 33.0);
    check::<WendlandC4, 3>(8.0 / 13.0);
}

// ----------------------------------------------------------------------------------------------
// shapes

#[test]
fn shapes_at_origin_and_wendland_dimension_dependence() {
    fn origin<K: Kernel<f64> + Default, const D: usize>() {
        let k = K::default();
        // f(0) = 1 and f'(0) = 0 exactly for all kernels here (exact arithmetic at q = 0).
        assert_eq!(k.f(0.0, D), 1.0, "{} D={D}", k.name());
        assert_eq!(k.df(0.0, D), 0.0, "{} D={D}", k.name());
        assert_eq!(
            k.grad_w::<D>(&SVector::zeros(), 0.0, 0.8),
            SVector::<f64, D>::zeros()
        );
    }
    all_kernels_dims!(origin);

    // Wendland: 1-D uses a different polynomial than 2-D = 3-D; compare with the closed forms
    // written independently here (relative 1e-14: a handful of roundings of O(1) values).
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs().max(1e-300);
    for i in 0..=200 {
        let q = 2.0 * i as f64 / 200.0;
        let u = 1.0 - q / 2.0;
        let c2_1 = u.powi(3) * (1.0 + 1.5 * q);
        let c2_3 = u.powi(4) * (1.0 + 2.0 * q);
        let c4_1 = u.powi(5) * (1.0 + 2.5 * q + 2.0 * q * q);
        let c4_3 = u.powi(6) * (1.0 + 3.0 * q + 35.0 / 12.0 * q * q);
        let k2 = WendlandC2;
        let k4 = WendlandC4;
        assert!(close(Kernel::<f64>::f(&k2, q, 1), c2_1), "C2 1-D q={q}");
        assert!(close(Kernel::<f64>::f(&k2, q, 2), c2_3), "C2 2-D q={q}");
        assert!(close(Kernel::<f64>::f(&k2, q, 3), c2_3), "C2 3-D q={q}");
        assert!(close(Kernel::<f64>::f(&k4, q, 1), c4_1), "C4 1-D q={q}");
        assert!(close(Kernel::<f64>::f(&k4, q, 2), c4_3), "C4 2-D q={q}");
        assert!(close(Kernel::<f64>::f(&k4, q, 3), c4_3), "C4 3-D q={q}");
    }
}

/// Gaussian: the product identity W(x−x_i,h) W(x−x_j,h) = W(x_ij,√2h) W(x−mid,h/√2) holds to
/// round-off inside the truncation radius (this is why the kernel is not renormalised), and
/// ∇_i W = −(2/h²) W x_ij.
#[test]
fn gaussian_product_identity_and_gradient() {
    fn prop<const D: usize>(hs: u32, a: Vec<u32>) -> TestResult {
        if a.len() < 3 * D {
            return TestResult::discard();
        }
        let h = h_of(hs);
        // Three points in the cube [−h/√D, h/√D]^D ⊂ ball of radius h: every q of the identity
        // is ≤ 2h/(h/√2) = 2√2 < 3, inside the truncation.
        let p = |o: usize| {
            SVector::<f64, D>::from_fn(|i, _| (2.0 * unit(a[o + i]) - 1.0) * h / (D as f64).sqrt())
        };
        let (x, xi, xj) = (p(0), p(D), p(2 * D));
        let g = Gaussian;
        let w = |v: SVector<f64, D>, h: f64| g.w::<D>(v.norm(), h);
        let lhs = w(x - xi, h) * w(x - xj, h);
        let rhs = w(xi - xj, 2f64.sqrt() * h) * w(x - (xi + xj) * 0.5, h / 2f64.sqrt());
        // Relative 1e-13: each side is a product of two exp()s of arguments ≤ 8 in magnitude
        // (relative error ~ 8 ε each) plus a few roundings in the norms.
        if (lhs - rhs).abs() > 1e-13 * lhs {
            return TestResult::error(format!("D={D}: product identity {lhs:e} vs {rhs:e}"));
        }
        let xij = xi - xj;
        let r = xij.norm();
        let grad = g.grad_w::<D>(&xij, r, h);
        let expect = xij * (-2.0 / (h * h) * g.w::<D>(r, h));
        // Same relative tolerance: a few roundings.
        if (grad - expect).norm() > 1e-13 * expect.norm() {
            return TestResult::error(format!("D={D}: grad {grad:?} vs {expect:?}"));
        }
        TestResult::passed()
    }
    qc().quickcheck(prop::<1> as fn(u32, Vec<u32>) -> TestResult);
    qc().quickcheck(prop::<2> as fn(u32, Vec<u32>) -> TestResult);
    qc().quickcheck(prop::<3> as fn(u32, Vec<u32>) -> TestResult);
}

// ----------------------------------------------------------------------------------------------
// derivatives against centred finite differences

/// Excludes q within 1e-3 of 0, of the cubic spline's break at 1 and of the support, where the
/// centred stencil (half-width 1e-5 q-units) would straddle a point of reduced smoothness
/// (or, at q = 0, reach negative r). Elsewhere the kernels are at least C² along the stencil.
fn near_break<K: Kernel<f64>>(k: &K, q: f64) -> bool {
    q < 1e-3 || (q - 1.0).abs() < 1e-3 || (q - k.support()).abs() < 1e-3
}

/// Centred FD with step δ = 1e-5 h. Error: truncation δ²/6·|W'''| ≤ 1e-10·max|f'''|/6 (max|f'''|
/// ≲ 30 here) plus round-off ε·W/δ ≈ 2e-11, both in units of σ_D/h^{D+1}. Tolerance
/// 1e-7·σ_D/h^{D+1}·max(1, max|f'|): > 100× the FD error, ~1e-7 of the derivative's peak, so
/// any error in a formula, coefficient, σ_D or power of h fails by orders of magnitude.
fn derivs_prop<K: Kernel<f64> + Default, const D: usize>(
    hs: u32,
    qs: u32,
    d: Vec<u32>,
) -> TestResult {
    let k = K::default();
    let h = h_of(hs);
    let q = q_of(&k, qs);
    if near_break(&k, q) {
        return TestResult::discard();
    }
    let r = q * h;
    let scale = k.sigma(D) / h.powi(D as i32 + 1) * max_abs_df(&k, D).max(1.0);
    let tol = 1e-7 * scale;
    let del = 1e-5 * h;
    let name = k.name();

    // ∂W/∂r
    let fd_r = (k.w::<D>(r + del, h) - k.w::<D>(r - del, h)) / (2.0 * del);
    let dwdr = k.dw_dr::<D>(r, h);
    if (dwdr - fd_r).abs() > tol {
        return TestResult::error(format!(
            "{name} D={D} q={q} h={h}: dw_dr {dwdr:e} vs FD {fd_r:e}"
        ));
    }
    // (W, ∂W/∂r) together agrees with the separate calls (same arithmetic up to ordering:
    // 1e-14 of the scales).
    let (w1, dw1) = k.w_dw_dr::<D>(r, h);
    let w0 = k.w::<D>(r, h);
    if (w1 - w0).abs() > 1e-14 * scale * h || (dw1 - dwdr).abs() > 1e-14 * scale {
        return TestResult::error(format!(
            "{name} D={D} q={q}: w_dw_dr ({w1},{dw1}) vs ({w0},{dwdr})"
        ));
    }
    // ∂W/∂h at fixed r
    let fd_h = (k.w::<D>(r, h + del) - k.w::<D>(r, h - del)) / (2.0 * del);
    let dwdh = k.dw_dh::<D>(r, h);
    // |∂W/∂h| ≤ σ (D + q|f'|)/h^{D+1}: scale by (D + 1.2 s) too.
    if (dwdh - fd_h).abs() > tol * (D as f64 + 1.2 * k.support()) {
        return TestResult::error(format!(
            "{name} D={D} q={q} h={h}: dw_dh {dwdh:e} vs FD {fd_h:e}"
        ));
    }
    // ∇W along a random direction, each coordinate by FD of W(|x|).
    if d.len() < D {
        return TestResult::discard();
    }
    let n = SVector::<f64, D>::from_fn(|i, _| 2.0 * unit(d[i]) - 1.0);
    if n.norm() < 0.1 {
        return TestResult::discard();
    }
    let x = n * (r / n.norm());
    let g = k.grad_w::<D>(&x, x.norm(), h);
    for c in 0..D {
        let mut e = SVector::<f64, D>::zeros();
        e[c] = del;
        let fd = (k.w::<D>((x + e).norm(), h) - k.w::<D>((x - e).norm(), h)) / (2.0 * del);
        if (g[c] - fd).abs() > tol {
            return TestResult::error(format!(
                "{name} D={D} q={q} h={h} x={x:?}: grad[{c}] {} vs FD {fd:e}",
                g[c]
            ));
        }
    }
    TestResult::passed()
}

#[test]
fn derivatives_match_finite_differences() {
    fn run<K: Kernel<f64> + Default, const D: usize>() {
        qc().quickcheck(derivs_prop::<K, D> as fn(u32, u32, Vec<u32>) -> TestResult);
    }
    all_kernels_dims!(run);
}

// ----------------------------------------------------------------------------------------------
// positivity, compact support, monotonicity

/// For q ≥ support: W, ∂W/∂r, ∂W/∂h, ∇W are exactly 0 (exact: explicit branch). For q < support:
/// W > 0 and ∂W/∂r ≤ 0. For q₁ < q₂: W(q₁) ≥ W(q₂) − 4ε·W(0) (4 ulp of the peak allow for
/// rounding of the polynomial evaluation at nearly equal q; a genuinely non-monotone kernel
/// violates it by many orders more).
fn support_prop<K: Kernel<f64> + Default, const D: usize>(hs: u32, a: u32, b: u32) -> TestResult {
    let k = K::default();
    let h = h_of(hs);
    let s = k.support();
    let name = k.name();
    let peak = k.sigma(D) / h.powi(D as i32);
    let (qa, qb) = (q_of(&k, a), q_of(&k, b));
    for q in [qa, qb] {
        let r = q * h;
        let (w, dw) = k.w_dw_dr::<D>(r, h);
        let x = SVector::<f64, D>::from_element(r / (D as f64).sqrt());
        if q >= s {
            let g = k.grad_w::<D>(&x, r, h);
            if w != 0.0 || dw != 0.0 || k.dw_dh::<D>(r, h) != 0.0 || g != SVector::<f64, D>::zeros()
            {
                return TestResult::error(format!("{name} D={D} q={q}: nonzero outside support"));
            }
        } else if !(w > 0.0 && dw <= 0.0) {
            return TestResult::error(format!("{name} D={D} q={q}: w={w:e}, dw_dr={dw:e}"));
        }
    }
    let (lo, hi) = if qa <= qb { (qa, qb) } else { (qb, qa) };
    let (wlo, whi) = (k.w::<D>(lo * h, h), k.w::<D>(hi * h, h));
    if wlo < whi - 4.0 * f64::EPSILON * peak {
        return TestResult::error(format!(
            "{name} D={D}: W({lo}) = {wlo:e} < W({hi}) = {whi:e}"
        ));
    }
    TestResult::passed()
}

#[test]
fn positivity_compact_support_monotonicity() {
    fn run<K: Kernel<f64> + Default, const D: usize>() {
        let k = K::default();
        // Exactly at the support radius both f and f' vanish.
        assert_eq!(k.f(k.support(), D), 0.0, "{}", k.name());
        assert_eq!(k.df(k.support(), D), 0.0, "{}", k.name());
        qc().quickcheck(support_prop::<K, D> as fn(u32, u32, u32) -> TestResult);
    }
    all_kernels_dims!(run);
}

// ----------------------------------------------------------------------------------------------
// f32 vs f64

/// f32 and f64 agree to f32 precision: on a dense grid of q ∈ [0, 1.2 s] and h ∈ {0.13, 1, 7.7},
/// |W₃₂ − W₆₄| ≤ 1e-6·W(0) and |∂W/∂r₃₂ − ∂W/∂r₆₄| ≤ 1e-6·max|∂W/∂r|, likewise ∂W/∂h.
/// 1e-6 ≈ 8 ε_f32: an f32 evaluation is a dozen roundings of O(1) numbers (1/h, h^−D, σ, the
/// polynomial), each ≤ ε/2 relative. Inputs are f32 values, so both see the same r and h.
/// For the Gaussian, q within 1e-5 of the truncation is skipped: there W jumps by e^{−9} of its
/// peak and the f32 rounding of q = r/h can land on the other side.
#[test]
fn f32_agrees_with_f64() {
    fn run<K: Kernel<f64> + Kernel<f32> + Default, const D: usize>() {
        let k = K::default();
        let s = Kernel::<f64>::support(&k);
        let sig = Kernel::<f64>::sigma(&k, D);
        let dfmax = max_abs_df::<K>(&k, D);
        let mut worst = [0.0f64; 3];
        for h in [0.13f32, 1.0, 7.7] {
            let h64 = h as f64;
            let peak = [
                sig / h64.powi(D as i32),
                sig * dfmax / h64.powi(D as i32 + 1),
            ];
            // |∂W/∂h| ≤ σ (D + s max|f'|)/h^{D+1}
            let peak_h = sig * (D as f64 + s * dfmax) / h64.powi(D as i32 + 1);
            for i in 0..=100_000 {
                let r = (1.2 * s * h64 * i as f64 / 100_000.0) as f32;
                let q = r as f64 / h64;
                if Kernel::<f64>::name(&k) == "gaussian" && (q - 3.0).abs() < 1e-5 {
                    continue;
                }
                let (w32, dw32) = Kernel::<f32>::w_dw_dr::<D>(&k, r, h);
                let (w64, dw64) = Kernel::<f64>::w_dw_dr::<D>(&k, r as f64, h64);
                let dh32 = Kernel::<f32>::dw_dh::<D>(&k, r, h);
                let dh64 = Kernel::<f64>::dw_dh::<D>(&k, r as f64, h64);
                let e = [
                    (w32 as f64 - w64).abs() / peak[0],
                    (dw32 as f64 - dw64).abs() / peak[1],
                    (dh32 as f64 - dh64).abs() / peak_h,
                ];
                for j in 0..3 {
                    worst[j] = worst[j].max(e[j]);
                }
                assert!(
                    e.iter().all(|&x| x <= 1e-6),
                    "{} D={D} h={h} q={q}: relative errors {e:?}",
                    Kernel::<f64>::name(&k)
                );
            }
        }
        println!(
            "{:>12} D={D}: max f32 error / peak (W, dW/dr, dW/dh) = {:.2e} {:.2e} {:.2e}",
            Kernel::<f64>::name(&k),
            worst[0],
            worst[1],
            worst[2]
        );
    }
    all_kernels_dims!(run);
}

// ----------------------------------------------------------------------------------------------
// the pair derivative

/// `dw_dr_pair_inv_h(r, 1/h_i, 1/h_j)` against two `dw_dr_inv_h` calls: bit for bit when
/// `h_i = h_j` (every kernel) and for every kernel but the Gaussian (the default method); for the
/// Gaussian with `h_i ≠ h_j` within 8 ε relative to the derivative's magnitude: the polynomial
/// for `exp(q_i² − q_j²)` (truncation below ε/2), the product with `exp(−q_i²)` and the two
/// `exp` calls it replaces each round by at most ~1 ulp. `h_j/h_i` is within ±10 % half the
/// time (the series branch) and anywhere in [0.1, 10] otherwise; `q_i` covers the support and
/// beyond.
fn pair_prop<K: Kernel<f64> + Default, const D: usize>(hs: u32, qa: u32, ra: u32) -> TestResult {
    let k = K::default();
    let h_i = h_of(hs);
    let h_j = if ra.is_multiple_of(2) {
        h_i * (1.0 + 0.2 * (unit(ra) - 0.5))
    } else {
        h_of(ra)
    };
    let r = q_of(&k, qa) * h_i;
    let (hi, hj) = (1.0 / h_i, 1.0 / h_j);
    let (a, b) = k.dw_dr_pair_inv_h::<D>(r, hi, hj);
    let (ea, eb) = (k.dw_dr_inv_h::<D>(r, hi), k.dw_dr_inv_h::<D>(r, hj));
    let same = k.dw_dr_pair_inv_h::<D>(r, hi, hi);
    if same != (ea, ea) || a != ea {
        return TestResult::failed();
    }
    let gaussian = k.name() == "gaussian";
    let tol = if gaussian {
        8.0 * f64::EPSILON * eb.abs()
    } else {
        0.0
    };
    TestResult::from_bool((b - eb).abs() <= tol)
}

#[test]
fn pair_derivative_matches_two_single_derivatives() {
    fn run<K: Kernel<f64> + Default, const D: usize>() {
        qc().quickcheck(pair_prop::<K, D> as fn(u32, u32, u32) -> TestResult);
    }
    all_kernels_dims!(run);
}

/// `dw_dr_pair_inv_h_batch` against two `dw_dr_inv_h` calls per lane: bit for bit for every
/// kernel but the Gaussian (the default method, with the scalar pair derivative); for the
/// Gaussian within 4 ε relative, both values each: its lanes take `exp` from `Real::exp_lanes`
/// (within 2 ulp, i.e. 2 ε relative) and the three products after it round on their own (ε/2
/// each). Eight pairs per batch, h_j anywhere in [0.1, 10] h_i or within ±10 %, q_i over the
/// support and beyond.
fn pair_batch_prop<K: Kernel<f64> + Default, const D: usize>(
    hs: u32,
    qa: [u32; 8],
    ra: [u32; 8],
) -> bool {
    let k = K::default();
    let h_i = h_of(hs);
    let r: [f64; 8] = std::array::from_fn(|l| q_of(&k, qa[l]) * h_i);
    let hinv_j: [f64; 8] = std::array::from_fn(|l| {
        let h_j = if ra[l].is_multiple_of(2) {
            h_i * (1.0 + 0.2 * (unit(ra[l]) - 0.5))
        } else {
            h_of(ra[l])
        };
        1.0 / h_j
    });
    let (a, b) = k.dw_dr_pair_inv_h_batch::<D, 8>(&r, 1.0 / h_i, &hinv_j);
    let gaussian = k.name() == "gaussian";
    (0..8).all(|l| {
        let (ea, eb) = (
            k.dw_dr_inv_h::<D>(r[l], 1.0 / h_i),
            k.dw_dr_inv_h::<D>(r[l], hinv_j[l]),
        );
        if gaussian {
            let close = |x: f64, y: f64| (x - y).abs() <= 4.0 * f64::EPSILON * y.abs();
            close(a[l], ea) && close(b[l], eb)
        } else {
            (a[l], b[l]) == k.dw_dr_pair_inv_h::<D>(r[l], 1.0 / h_i, hinv_j[l])
        }
    })
}

#[test]
fn pair_derivative_batch_matches_single_derivatives() {
    fn run<K: Kernel<f64> + Default, const D: usize>() {
        qc().quickcheck(pair_batch_prop::<K, D> as fn(u32, [u32; 8], [u32; 8]) -> bool);
    }
    all_kernels_dims!(run);
    // f32, the Gaussian: the same bound in ε_f32 over a grid of q_i ∈ [0, 3.6].
    let k = Gaussian;
    for a in 0..45 {
        let h_i = 0.7f32;
        let r: [f32; 8] = std::array::from_fn(|l| 0.01 * (8 * a + l) as f32 * h_i);
        let hinv_j: [f32; 8] = std::array::from_fn(|l| 1.0 / (h_i * (0.8 + 0.05 * l as f32)));
        let (x, y) = k.dw_dr_pair_inv_h_batch::<3, 8>(&r, 1.0 / h_i, &hinv_j);
        for l in 0..8 {
            let ex = k.dw_dr_inv_h::<3>(r[l], 1.0 / h_i);
            let ey = k.dw_dr_inv_h::<3>(r[l], hinv_j[l]);
            assert!(
                (x[l] - ex).abs() <= 4.0 * f32::EPSILON * ex.abs(),
                "r {}",
                r[l]
            );
            assert!(
                (y[l] - ey).abs() <= 4.0 * f32::EPSILON * ey.abs(),
                "r {}",
                r[l]
            );
        }
    }
}

/// `Real::exp_lanes` is within 2 ulp of `exp` over its domain (f64: [−708, 0], f32: [−87, 0]),
/// on a dense grid and on the Gaussian's range [−9, 0] more densely, exact at 0, and NaN at NaN.
#[test]
fn exp_lanes_within_two_ulp() {
    use gsph::Real;
    const N: usize = 8;
    let ulp64 = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).abs();
    let ulp32 = |a: f32, b: f32| (a.to_bits() as i32 - b.to_bits() as i32).abs();
    for (lo, m) in [(-708.0, 400_000), (-9.0, 400_000)] {
        for c in 0..m / N {
            let x: [f64; N] = std::array::from_fn(|l| lo * ((c * N + l) as f64 / m as f64));
            for (e, x) in f64::exp_lanes(&x).iter().zip(&x) {
                assert!(ulp64(*e, x.exp()) <= 2, "f64 exp({x}): {e} vs {}", x.exp());
            }
            let x32: [f32; N] = std::array::from_fn(|l| x[l].max(-87.0) as f32);
            for (e, x) in f32::exp_lanes(&x32).iter().zip(&x32) {
                let exact = (*x as f64).exp() as f32;
                assert!(ulp32(*e, exact) <= 2, "f32 exp({x}): {e} vs {exact}");
            }
        }
    }
    assert_eq!(f64::exp_lanes(&[0.0; N]), [1.0; N]);
    assert_eq!(f32::exp_lanes(&[0.0; N]), [1.0; N]);
    // A non-finite argument is not hidden as a small exponential.
    assert!(f64::exp_lanes(&[f64::NAN; N]).iter().all(|e| e.is_nan()));
    assert!(f32::exp_lanes(&[f32::NAN; N]).iter().all(|e| e.is_nan()));
}

/// The same for the Gaussian in f32 (the f32 form of its polynomial), over a grid of
/// q_i ∈ [0, 3.6] and h_j/h_i ∈ [0.9, 1.1]: within 8 ε_f32 of two single derivatives.
#[test]
fn gaussian_pair_derivative_f32() {
    let k = Gaussian;
    for a in 0..=360 {
        for b in 0..=40 {
            let (h_i, h_j) = (0.7f32, 0.7 * (0.9 + 0.005 * b as f32));
            let r = 0.01 * a as f32 * h_i;
            let (hi, hj) = (1.0 / h_i, 1.0 / h_j);
            let (x, y) = k.dw_dr_pair_inv_h::<2>(r, hi, hj);
            let (ex, ey) = (k.dw_dr_inv_h::<2>(r, hi), k.dw_dr_inv_h::<2>(r, hj));
            assert_eq!(x, ex, "r {r} h_j {h_j}");
            assert!(
                (y - ey).abs() <= 8.0 * f32::EPSILON * ey.abs(),
                "r {r} h_j {h_j}: {y} vs {ey}"
            );
        }
    }
}
