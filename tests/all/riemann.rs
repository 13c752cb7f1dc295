//! Tests of `gsph::riemann`: published star states, invariances, failure modes, agreement of the
//! approximate solvers, f32/f64 consistency and the sampled exact solution.

use gsph::Real;
use gsph::riemann::*;
use quickcheck::{Arbitrary, Gen, QuickCheck, TestResult};

const G14: f64 = 1.4;

/// A state from Toro's `(ρ, u, P)` ordering.
fn st<T: Real>(rho: f64, u: f64, p: f64) -> State<T> {
    State {
        rho: T::c(rho),
        p: T::c(p),
        u: T::c(u),
    }
}

/// Toro (2009) Table 4.1 tests 1–5 with the exact star values of Table 4.2 as published:
/// (name, left, right, P*, unit of last digit of P*, u*, unit of last digit of u*, ρ*L, ρ*R).
#[allow(clippy::type_complexity)]
fn toro() -> Vec<(
    &'static str,
    State<f64>,
    State<f64>,
    f64,
    f64,
    f64,
    f64,
    f64,
    f64,
)> {
    vec![
        (
            "sod",
            st(1.0, 0.0, 1.0),
            st(0.125, 0.0, 0.1),
            0.30313,
            1e-5,
            0.92745,
            1e-5,
            0.42632,
            0.26557,
        ),
        (
            "123",
            st(1.0, -2.0, 0.4),
            st(1.0, 2.0, 0.4),
            0.00189,
            1e-5,
            0.0,
            1e-5,
            0.02185,
            0.02185,
        ),
        (
            "blast_left",
            st(1.0, 0.0, 1000.0),
            st(1.0, 0.0, 0.01),
            460.894,
            1e-3,
            19.5975,
            1e-4,
            0.57506,
            5.99924,
        ),
        (
            "blast_right",
            st(1.0, 0.0, 0.01),
            st(1.0, 0.0, 100.0),
            46.0950,
            1e-4,
            -6.19633,
            1e-5,
            5.99242,
            0.57511,
        ),
        (
            "colliding",
            st(5.99924, 19.5975, 460.894),
            st(5.99242, -6.19633, 46.0950),
            1691.64,
            1e-2,
            8.68975,
            1e-5,
            14.2823,
            31.0426,
        ),
    ]
}

/// `value` matches `published`, whose last digit has weight `unit`:
/// |value − published| ≤ unit/2 + 5e-6 |published|. The second term allows for Toro's own iteration, which stops at a relative
/// pressure change of 1e-6 (TOLPRE) and approaches from below: his test-5 P* = 1691.64 is
/// 1691.647 to full precision. For the other values it is below one unit in the last digit.
fn rounds_to(value: f64, published: f64, unit: f64) -> bool {
    (value - published).abs() <= 0.5 * unit + 5e-6 * published.abs()
}

fn sound(s: &State<f64>, g: f64) -> f64 {
    (g * s.p / s.rho).sqrt()
}

/// Independent implementation of Toro's pressure function, `(f_K(P), f_K'(P))`.
fn f_k(p: f64, s: &State<f64>, g: f64) -> (f64, f64) {
    let c = sound(s, g);
    if p > s.p {
        let a = 2.0 / ((g + 1.0) * s.rho);
        let b = (g - 1.0) / (g + 1.0) * s.p;
        let q = (a / (p + b)).sqrt();
        ((p - s.p) * q, q * (1.0 - (p - s.p) / (2.0 * (b + p))))
    } else {
        let e = (g - 1.0) / (2.0 * g);
        (
            2.0 * c / (g - 1.0) * ((p / s.p).powf(e) - 1.0),
            (p / s.p).powf(-(g + 1.0) / (2.0 * g)) / (s.rho * c),
        )
    }
}

fn is_vacuum(l: &State<f64>, r: &State<f64>, g: f64) -> bool {
    2.0 * (sound(l, g) + sound(r, g)) / (g - 1.0) <= r.u - l.u
}

fn mirror<T: Real>(s: &State<T>) -> State<T> {
    State {
        rho: s.rho,
        p: s.p,
        u: -s.u,
    }
}

fn to32(s: &State<f64>) -> State<f32> {
    State {
        rho: s.rho as f32,
        p: s.p as f32,
        u: s.u as f32,
    }
}

// ---------------------------------------------------------------------------------------------
// Generators: integers mapped into physical ranges.

fn unit(g: &mut Gen) -> f64 {
    u32::arbitrary(g) as f64 / u32::MAX as f64
}

fn log_uniform(g: &mut Gen, lo: f64, hi: f64) -> f64 {
    10f64.powf(lo + (hi - lo) * unit(g))
}

/// A general pair: ρ, P log-uniform over 8 decades each, u within ±3c of each side, γ ∈ [1.05, 3].
/// About 10% of the draws are range endpoints (quickcheck's integer edge values).
#[derive(Clone, Debug)]
struct Pair {
    l: State<f64>,
    r: State<f64>,
    gamma: f64,
}

impl Arbitrary for Pair {
    fn arbitrary(g: &mut Gen) -> Self {
        let gamma = 1.05 + 1.95 * unit(g);
        let side = |g: &mut Gen| {
            let rho = log_uniform(g, -4.0, 4.0);
            let p = log_uniform(g, -4.0, 4.0);
            let c = (gamma * p / rho).sqrt();
            State {
                rho,
                p,
                u: c * (6.0 * unit(g) - 3.0),
            }
        };
        let l = side(g);
        let r = side(g);
        Pair { l, r, gamma }
    }
}

/// A weak-wave pair: arbitrary density ratio (contact), |P_R/P_L − 1| < 0.09, velocity jump below
/// 0.09 P_min/C_max, a common drift of up to ±2c. Wave strength is checked on the exact solution.
#[derive(Clone, Debug)]
struct WeakPair {
    l: State<f64>,
    r: State<f64>,
    gamma: f64,
}

impl Arbitrary for WeakPair {
    fn arbitrary(g: &mut Gen) -> Self {
        let gamma = 1.05 + 1.95 * unit(g);
        let rl = log_uniform(g, -3.0, 3.0);
        let rr = log_uniform(g, -3.0, 3.0);
        let pl = log_uniform(g, -3.0, 3.0);
        let pr = pl * (1.0 + 0.18 * (unit(g) - 0.5));
        let cmax = (gamma * pl * rl).sqrt().max((gamma * pr * rr).sqrt());
        let drift = (gamma * pl / rl).sqrt() * (4.0 * unit(g) - 2.0);
        let du = 0.18 * (unit(g) - 0.5) * pl.min(pr) / cmax;
        WeakPair {
            l: st(rl, drift, pl),
            r: st(rr, drift + du, pr),
            gamma,
        }
    }
}

fn qc(n: u64) -> QuickCheck {
    QuickCheck::new().tests(n).max_tests(20 * n)
}

// ---------------------------------------------------------------------------------------------
// Published star states.

#[test]
fn exact_sod_star_state() {
    // Toro publishes 5 significant digits; the exact value must round to them.
    let s = Exact::default()
        .solve(&st(1.0, 0.0, 1.0), &st(0.125, 0.0, 0.1), G14)
        .unwrap();
    // Published to 5 digits: the exact values must round to them (|Δ| ≤ half a unit = 0.5e-5,
    // i.e. 1.7e-5 relative for P*, 5.4e-6 for u*).
    assert!((s.p - 0.30313).abs() <= 0.5e-5, "P* = {}", s.p);
    assert!((s.u - 0.92745).abs() <= 0.5e-5, "u* = {}", s.u);
}

#[test]
fn exact_toro_star_states_to_published_digits() {
    for (name, l, r, p, pu, u, uu, rho_l, rho_r) in toro() {
        let s = Exact::default().solve(&l, &r, G14).unwrap();
        assert!(rounds_to(s.p, p, pu), "{name}: P* = {} vs {p}", s.p);
        assert!(rounds_to(s.u, u, uu), "{name}: u* = {} vs {u}", s.u);
        // Star densities, 5 significant digits (sampled just either side of the contact).
        let sol = ExactSolution::new(l, r, G14).unwrap();
        let eps = 1e-9 * (1.0 + s.u.abs());
        let (dl, dr) = (sol.sample(s.u - eps).rho, sol.sample(s.u + eps).rho);
        // Toro prints 5 decimals below 10 and 4 above.
        let du = |x: f64| if x < 10.0 { 1e-5 } else { 1e-4 };
        assert!(
            rounds_to(dl, rho_l, du(rho_l)),
            "{name}: rho*L = {dl} vs {rho_l}"
        );
        assert!(
            rounds_to(dr, rho_r, du(rho_r)),
            "{name}: rho*R = {dr} vs {rho_r}"
        );
    }
}

#[test]
fn exact_123_velocity_is_zero_by_symmetry() {
    let s = Exact::default()
        .solve(&st(1.0, -2.0, 0.4), &st(1.0, 2.0, 0.4), G14)
        .unwrap();
    assert_eq!(s.u, 0.0);
}

#[test]
fn van_leer_is_exact_for_two_shocks() {
    // Colliding flows and a symmetric collision: both waves are shocks, where the two-shock
    // approximation is exact once converged (default 6 steps, tol 1e-6).
    let cases = [
        (
            st(5.99924, 19.5975, 460.894),
            st(5.99242, -6.19633, 46.0950),
        ),
        (st(1.0, 2.0, 1.0), st(1.0, -2.0, 1.0)),
        (st(0.3, 10.0, 0.01), st(2.0, -1.0, 3.0)),
    ];
    for (l, r) in cases {
        let e = Exact::default().solve(&l, &r, G14).unwrap();
        let v = VanLeer::default().solve(&l, &r, G14).unwrap();
        assert!((v.p - e.p).abs() / e.p < 1e-6, "{v:?} vs {e:?}");
        assert!(
            (v.u - e.u).abs() < 1e-6 * (l.u.abs() + r.u.abs() + sound(&l, G14)),
            "{v:?} vs {e:?}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Invariances, for every solver.

fn uniform_returns_itself<T: Real, S: RiemannSolver<T>>(solver: S) {
    let tol = 4.0 * T::eps().to_f64();
    for &(rho, p, u) in &[
        (1.0, 1.0, 0.0),
        (1e-3, 5e2, -7.0),
        (3e3, 2e-4, 0.3),
        (0.7, 0.9, 1e3),
    ] {
        for &g in &[1.4, 5.0 / 3.0, 1.1] {
            let s: State<T> = st(rho, u, p);
            let out = solver.solve(&s, &s, T::c(g)).unwrap();
            let (ps, us) = (out.p.to_f64(), out.u.to_f64());
            let (p, u) = (s.p.to_f64(), s.u.to_f64());
            assert!(
                (ps - p).abs() <= tol * p,
                "{}: P* = {ps} vs {p}",
                solver.name()
            );
            assert!(
                (us - u).abs() <= tol * u.abs(),
                "{}: u* = {us} vs {u}",
                solver.name()
            );
        }
    }
}

#[test]
fn uniform_state_returns_itself() {
    uniform_returns_itself::<f64, _>(Exact::default());
    uniform_returns_itself::<f64, _>(VanLeer::default());
    uniform_returns_itself::<f64, _>(Hllc);
    uniform_returns_itself::<f64, _>(Acoustic);
    uniform_returns_itself::<f64, _>(Adaptive::default());
    uniform_returns_itself::<f32, _>(Exact::default());
    uniform_returns_itself::<f32, _>(VanLeer::default());
    uniform_returns_itself::<f32, _>(Hllc);
    uniform_returns_itself::<f32, _>(Acoustic);
    uniform_returns_itself::<f32, _>(Adaptive::default());
}

/// Swapping the sides and negating velocities gives the same P* and −u*, bit for bit.
fn mirror_prop<S: RiemannSolver<f64> + RiemannSolver<f32>>(solver: S, pair: &Pair) -> bool {
    let (l, r, g) = (pair.l, pair.r, pair.gamma);
    let a: Result<Star<f64>, _> = solver.solve(&l, &r, g);
    let b: Result<Star<f64>, _> = solver.solve(&mirror(&r), &mirror(&l), g);
    let (l32, r32) = (to32(&l), to32(&r));
    let a32: Result<Star<f32>, _> = solver.solve(&l32, &r32, g as f32);
    let b32: Result<Star<f32>, _> = solver.solve(&mirror(&r32), &mirror(&l32), g as f32);
    let ok64 = match (a, b) {
        (Ok(a), Ok(b)) => a.p == b.p && a.u == -b.u,
        (a, b) => a == b,
    };
    let ok32 = match (a32, b32) {
        (Ok(a), Ok(b)) => a.p == b.p && a.u == -b.u,
        (a, b) => a == b,
    };
    ok64 && ok32
}

#[test]
fn mirror_symmetry_is_exact_for_every_solver() {
    fn prop(pair: Pair) -> bool {
        mirror_prop(Exact::default(), &pair)
            && mirror_prop(VanLeer::default(), &pair)
            && mirror_prop(Hllc, &pair)
            && mirror_prop(Acoustic, &pair)
            && mirror_prop(Adaptive::default(), &pair)
    }
    qc(5000).quickcheck(prop as fn(Pair) -> bool);
}

#[test]
fn approximate_solvers_are_finite_and_nonnegative() {
    fn check<S: RiemannSolver<f64> + RiemannSolver<f32>>(s: S, pair: &Pair) -> bool {
        let a: Star<f64> = s.solve(&pair.l, &pair.r, pair.gamma).unwrap();
        let b: Star<f32> = s
            .solve(&to32(&pair.l), &to32(&pair.r), pair.gamma as f32)
            .unwrap();
        a.p >= 0.0
            && a.p.is_finite()
            && a.u.is_finite()
            && b.p >= 0.0
            && b.p.is_finite()
            && b.u.is_finite()
    }
    fn prop(pair: Pair) -> bool {
        check(VanLeer::default(), &pair) && check(Hllc, &pair) && check(Acoustic, &pair)
    }
    qc(5000).quickcheck(prop as fn(Pair) -> bool);
}

// ---------------------------------------------------------------------------------------------
// The exact solver satisfies its equations.

#[test]
fn exact_star_satisfies_pressure_equation() {
    fn prop(pair: Pair) -> TestResult {
        let (l, r, g) = (pair.l, pair.r, pair.gamma);
        if is_vacuum(&l, &r, g) {
            return TestResult::discard();
        }
        let s = Exact::default().solve(&l, &r, g).unwrap();
        let (fl, dfl) = f_k(s.p, &l, g);
        let (fr, dfr) = f_k(s.p, &r, g);
        let f = fl + fr + (r.u - l.u);
        // Residual as the Newton step it implies (relative to P*), or at round-off in f.
        let newton = (f / (dfl + dfr)).abs() / s.p;
        let roundoff = f.abs() <= 1e-13 * (fl.abs() + fr.abs() + (r.u - l.u).abs());
        let u_rel = 0.5 * (l.u + r.u) + 0.5 * (fr - fl);
        let vscale = l.u.abs() + r.u.abs() + sound(&l, g) + sound(&r, g);
        let ok =
            (newton <= 1e-10 || roundoff) && (s.u - u_rel).abs() <= 1e-10 * vscale && s.p > 0.0;
        if !ok {
            eprintln!(
                "{pair:?}: {s:?} newton {newton:e} f {f:e} du* {:e}",
                s.u - u_rel
            );
        }
        TestResult::from_bool(ok)
    }
    qc(5000).quickcheck(prop as fn(Pair) -> TestResult);
}

/// The condition number of P* in the two-rarefaction closed form (Toro Eq. 4.46),
/// P* = [n / (c_L P_L^−z + c_R P_R^−z)]^(1/z) with n = c_L + c_R − ½(γ−1)(u_R − u_L): a relative
/// error δ in the terms of n changes P* by (1/z) δ S / n relative, S = c_L + c_R +
/// ½(γ−1)(|u_L| + |u_R|). 0 when the solution has a shock (P* ≥ min(P_L, P_R)).
fn two_rarefaction_condition(l: &State<f64>, r: &State<f64>, g: f64, p_star: f64) -> f64 {
    let (cl, cr) = (sound(l, g), sound(r, g));
    let n = cl + cr - 0.5 * (g - 1.0) * (r.u - l.u);
    if p_star >= l.p.min(r.p) || n <= 0.0 {
        return 0.0;
    }
    let z = (g - 1.0) / (2.0 * g);
    (cl + cr + 0.5 * (g - 1.0) * (l.u.abs() + r.u.abs())) / (z * n)
}

/// f32 against f64: within 2e-4 relative, or, for two rarefactions, within 4 ε_f32 times the
/// condition number of P* (the rounding of the inputs to f32 alone perturbs n by about ε_f32 S).
fn f32_matches_f64(l: &State<f64>, r: &State<f64>, g: f64) -> Result<(), String> {
    let a = Exact::default().solve(l, r, g).unwrap();
    let b = Exact::default()
        .solve(&to32(l), &to32(r), g as f32)
        .map_err(|e| e.to_string())?;
    let vscale = l.u.abs() + r.u.abs() + sound(l, g) + sound(r, g);
    let pscale = a.p + 1e-3 * l.p.min(r.p);
    let cond = two_rarefaction_condition(l, r, g, a.p);
    let p_tol = (2e-4 * pscale).max(4.0 * f32::EPSILON as f64 * cond * a.p);
    if (b.p as f64 - a.p).abs() <= p_tol && (b.u as f64 - a.u).abs() <= 2e-4 * vscale {
        Ok(())
    } else {
        Err(format!(
            "{a:?} vs {b:?} (P* tolerance {p_tol:e}, condition {cond:e})"
        ))
    }
}

#[test]
fn exact_f32_converges_and_matches_f64() {
    // f32 must converge (to max(tol, ε_f32) or round-off) and agree with f64 on this wide random
    // set; near-vacuum and 8-decade pressure ratios lose digits in f32.
    fn prop(pair: Pair) -> TestResult {
        let (l, r, g) = (pair.l, pair.r, pair.gamma);
        if is_vacuum(&l, &r, g) {
            return TestResult::discard();
        }
        match f32_matches_f64(&l, &r, g) {
            Ok(()) => TestResult::passed(),
            Err(e) => {
                eprintln!("{pair:?}: {e}");
                TestResult::failed()
            }
        }
    }
    qc(5000).quickcheck(prop as fn(Pair) -> TestResult);
}

/// A drawn pair near vacuum with an 8-decade pressure ratio: n = 0.3 is the difference of terms
/// of 388, so P* carries a condition number of about 8 × 10^3 and f32 differs from f64 by
/// 4e-4 relative, beyond a fixed 2e-4 but within 4 ε_f32 times the condition number.
#[test]
fn exact_f32_near_vacuum_within_its_condition() {
    let l = State {
        rho: 0.01790889224194315,
        p: 0.00010000000042888989,
        u: 0.2885633923470003,
    };
    let r = State {
        rho: 0.18053220951386648,
        p: 9336.986362313017,
        u: 405.95505620843204,
    };
    let g = 2.9122768163476787;
    let p_star = Exact::default().solve(&l, &r, g).unwrap().p;
    let cond = two_rarefaction_condition(&l, &r, g, p_star);
    assert!(cond > 1e3, "condition {cond:e}");
    f32_matches_f64(&l, &r, g).unwrap();
}

/// Weak and moderate waves around the exact solver's series and fourth-order-start limits:
/// `|P_R/P_L − 1|` log-uniform in [1e-9, 0.06] (series for `|P/P_K − 1| ≤ 1/64`), normal velocity
/// jump `±b P_min/max(ρc)` with `b` log-uniform in [1e-9, 0.1] (the start is accepted for
/// `ν ≲ 4.5e-3` and used up to `ν = 1/32`), arbitrary density ratio, γ ∈ [1.05, 3].
#[derive(Clone, Debug)]
struct SeriesPair {
    l: State<f64>,
    r: State<f64>,
    gamma: f64,
}

impl Arbitrary for SeriesPair {
    fn arbitrary(g: &mut Gen) -> Self {
        let gamma = 1.05 + 1.95 * unit(g);
        let sign = |g: &mut Gen| if bool::arbitrary(g) { 1.0 } else { -1.0 };
        let (rl, rr) = (log_uniform(g, -3.0, 3.0), log_uniform(g, -3.0, 3.0));
        let pl = log_uniform(g, -3.0, 3.0);
        let pr = pl * (1.0 + sign(g) * log_uniform(g, -9.0, (0.06f64).log10()));
        let imp = (gamma * pl * rl).sqrt().max((gamma * pr * rr).sqrt());
        let du = sign(g) * log_uniform(g, -9.0, -1.0) * pl.min(pr) / imp;
        let drift = (gamma * pl / rl).sqrt() * (2.0 * unit(g) - 1.0);
        SeriesPair {
            l: st(rl, drift, pl),
            r: st(rr, drift + du, pr),
            gamma,
        }
    }
}

/// Independent reference star state from the test's own `f_k`: safeguarded Newton (bisection
/// when a step leaves the bracket) on [0, P_hi], to a bracket of a few ulps or a zero residual.
/// Also returns the round-off amplification `κ = S/(P* f'(P*))` of `f`, with `S` the round-off
/// scale `|f_L| + |f_R| + |Δu| + 2(c_L + c_R)/(γ−1)`.
fn reference_star(l: &State<f64>, r: &State<f64>, g: f64) -> (f64, f64, f64) {
    let du = r.u - l.u;
    let f = |p: f64| {
        let (fl, dfl) = f_k(p, l, g);
        let (fr, dfr) = f_k(p, r, g);
        (fl + fr + du, dfl + dfr)
    };
    let (mut lo, mut hi) = (0.0, l.p.max(r.p));
    while f(hi).0 < 0.0 {
        lo = hi;
        hi *= 2.0;
    }
    let mut p = hi;
    for _ in 0..400 {
        let (fp, dfp) = f(p);
        if fp == 0.0 {
            break;
        }
        if fp < 0.0 {
            lo = p
        } else {
            hi = p
        }
        if hi - lo <= 4.0 * f64::EPSILON * hi {
            break;
        }
        let pn = p - fp / dfp;
        p = if pn > lo && pn < hi {
            pn
        } else {
            0.5 * (lo + hi)
        };
    }
    let (fl, dfl) = f_k(p, l, g);
    let (fr, dfr) = f_k(p, r, g);
    let scale = fl.abs() + fr.abs() + du.abs() + 2.0 * (sound(l, g) + sound(r, g)) / (g - 1.0);
    let u = 0.5 * (l.u + r.u) + 0.5 * (fr - fl);
    (p, u, scale / (p * (dfl + dfr)))
}

/// `Exact` with tolerance `tol` against the independent reference: |ΔP*| ≤ tol P* (the solver
/// promises tol/2) and |Δu*| ≤ tol (|u_L| + |u_R| + c_L + c_R), both plus a round-off allowance
/// of 64 ε κ (in `P*`, and times `P* f'` in `u*`); 1e-13 instead of `tol` for the closed form
/// (two rarefactions); mirror symmetry bit for bit in f64 and f32.
/// Returns the number of Newton steps, or `None` for vacuum generation.
fn check_against_reference(l: &State<f64>, r: &State<f64>, g: f64, tol: f64) -> Option<u32> {
    if is_vacuum(l, r, g) {
        return None;
    }
    let solver = Exact {
        tol,
        ..Exact::default()
    };
    let (s, steps) = solver.solve_counted(l, r, g).unwrap();
    let (p_ref, u_ref, kappa) = reference_star(l, r, g);
    let slack = 64.0 * f64::EPSILON * kappa;
    let dp = (s.p - p_ref).abs() / p_ref;
    let vscale = l.u.abs() + r.u.abs() + sound(l, g) + sound(r, g);
    let df = f_k(p_ref, l, g).1 + f_k(p_ref, r, g).1;
    let du = (s.u - u_ref).abs();
    assert!(
        dp <= tol + slack && du <= tol * vscale + slack * p_ref * df,
        "{l:?} {r:?} γ={g} tol {tol:e}: P* {} vs {p_ref} (rel {dp:e}), u* {} vs {u_ref} \
         ({steps} steps, κ {kappa:e})",
        s.p,
        s.u
    );
    // Two rarefactions (P* ≤ P_min) are answered in closed form: exact to round-off.
    if s.p <= l.p.min(r.p) {
        assert!(
            steps == 0 && dp <= 1e-13 + slack,
            "{l:?} {r:?} γ={g}: closed form P* {} vs {p_ref} (rel {dp:e}, {steps} steps)",
            s.p
        );
    }
    let m = solver.solve(&mirror(r), &mirror(l), g).unwrap();
    assert!(
        m.p == s.p && m.u == -s.u,
        "{l:?} {r:?}: {s:?} vs mirrored {m:?}"
    );
    let (l32, r32) = (to32(l), to32(r));
    let a: Result<Star<f32>, _> = solver.solve(&l32, &r32, g as f32);
    let b: Result<Star<f32>, _> = solver.solve(&mirror(&r32), &mirror(&l32), g as f32);
    match (a, b) {
        (Ok(a), Ok(b)) => assert!(a.p == b.p && a.u == -b.u, "f32 {l:?} {r:?}: {a:?} {b:?}"),
        (a, b) => assert_eq!(a, b, "f32 {l:?} {r:?}"),
    }
    Some(steps)
}

#[test]
fn exact_matches_independent_reference() {
    // Every path of the exact solver (series and `powf` evaluations, closed form, fourth-order
    // start, Newton with the quadratic stopping test) against a full-precision reference, at the
    // default tolerance and at 1e-14.
    let mut g = Gen::new(100);
    for tol in [1e-10, 1e-14] {
        let mut hist = [0usize; 3]; // 0 steps, 1 step, more
        for _ in 0..20000 {
            let w = SeriesPair::arbitrary(&mut g);
            if let Some(steps) = check_against_reference(&w.l, &w.r, w.gamma, tol) {
                hist[(steps as usize).min(2)] += 1;
            }
        }
        // The generator reaches every path: zero-step answers (closed form and accepted
        // fourth-order starts) and Newton.
        let n: usize = hist.iter().sum();
        assert!(
            hist[0] > n / 5 && hist[1] + hist[2] > n / 10,
            "tol {tol:e}: {hist:?}"
        );
        for _ in 0..5000 {
            let w = WeakPair::arbitrary(&mut g);
            check_against_reference(&w.l, &w.r, w.gamma, tol);
            let w = Pair::arbitrary(&mut g);
            check_against_reference(&w.l, &w.r, w.gamma, tol);
        }
    }
}

#[test]
fn exact_default_agrees_with_tight_tolerance() {
    // The default solve against the solver's own tol = 1e-14 solve: |ΔP*|/P* ≤ 10 tol
    // (the solver promises tol/2), on series-range, weak and general random states.
    let tight = Exact {
        tol: 1e-14,
        ..Exact::default()
    };
    let mut g = Gen::new(100);
    let mut worst = 0.0f64;
    for k in 0..30000 {
        let (l, r, gm) = match k % 3 {
            0 => {
                let w = SeriesPair::arbitrary(&mut g);
                (w.l, w.r, w.gamma)
            }
            1 => {
                let w = WeakPair::arbitrary(&mut g);
                (w.l, w.r, w.gamma)
            }
            _ => {
                let w = Pair::arbitrary(&mut g);
                (w.l, w.r, w.gamma)
            }
        };
        if is_vacuum(&l, &r, gm) {
            continue;
        }
        let a = Exact::default().solve(&l, &r, gm).unwrap();
        let b = tight.solve(&l, &r, gm).unwrap();
        let rel = (a.p - b.p).abs() / b.p;
        worst = worst.max(rel);
        assert!(rel <= 1e-9, "{l:?} {r:?} γ={gm}: {a:?} vs {b:?}");
    }
    println!("exact default vs tol 1e-14: worst |ΔP*|/P* {worst:e}");
}

// ---------------------------------------------------------------------------------------------
// Vacuum, failures, bad input.

#[test]
fn vacuum_generation_returns_documented_result() {
    let g = G14;
    let (l, r) = (st(1.0, -5.0, 0.4), st(0.5, 6.0, 0.1));
    assert!(is_vacuum(&l, &r, g));
    let (s, it) = Exact::default().solve_counted(&l, &r, g).unwrap();
    let front_l = l.u + 2.0 * sound(&l, g) / (g - 1.0);
    let front_r = r.u - 2.0 * sound(&r, g) / (g - 1.0);
    assert_eq!(s.p, 0.0);
    assert!((s.u - 0.5 * (front_l + front_r)).abs() < 1e-14);
    assert_eq!(it, 0);
    // Approaching the vacuum limit from the non-vacuum side, P* → 0 and u* → the same value.
    let (l, r) = (st(1.0, 0.0, 1.0), st(0.3, 0.0, 0.2));
    let crit = 2.0 * (sound(&l, g) + sound(&r, g)) / (g - 1.0);
    let near = Exact::default()
        .solve(
            &l,
            &State {
                u: crit * (1.0 - 1e-6),
                ..r
            },
            g,
        )
        .unwrap();
    let at = Exact::default()
        .solve(&l, &State { u: crit, ..r }, g)
        .unwrap();
    assert_eq!(at.p, 0.0);
    assert!(near.p > 0.0 && near.p < 1e-30, "{near:?}");
    assert!((near.u - at.u).abs() < 1e-5 * crit, "{near:?} vs {at:?}");
}

#[test]
fn exact_reports_non_convergence() {
    let (l, r) = (st(1.0, 0.0, 1000.0), st(1.0, 0.0, 0.01));
    for max_iter in [0, 1, 2] {
        let e = Exact {
            max_iter,
            ..Exact::default()
        }
        .solve(&l, &r, G14);
        match e {
            Err(RiemannFailure::NoConvergence {
                iterations,
                residual,
            }) => {
                assert_eq!(iterations, max_iter);
                assert!(residual > 1e-10, "{residual}");
            }
            other => panic!("max_iter {max_iter}: {other:?}"),
        }
    }
    let msg = Exact {
        max_iter: 1,
        ..Exact::default()
    }
    .solve(&l, &r, G14)
    .unwrap_err()
    .to_string();
    assert!(msg.contains("did not converge in 1"), "{msg}");
    assert!(Exact::default().solve(&l, &r, G14).is_ok());
}

#[test]
fn bad_input_is_rejected_by_every_solver() {
    fn check<S: RiemannSolver<f64>>(s: S) {
        let good = st(1.0, 0.0, 1.0);
        let bad = [
            st(f64::NAN, 0.0, 1.0),
            st(-1.0, 0.0, 1.0),
            st(0.0, 0.0, 1.0),
            st(1.0, 0.0, 0.0),
            st(1.0, 0.0, -1.0),
            st(1.0, 0.0, f64::NAN),
            st(1.0, 0.0, f64::INFINITY),
            st(f64::INFINITY, 0.0, 1.0),
            st(1.0, f64::NAN, 1.0),
            st(1.0, f64::NEG_INFINITY, 1.0),
        ];
        for b in bad {
            assert_eq!(
                s.solve(&b, &good, G14),
                Err(RiemannFailure::NonPhysicalInput),
                "{} {b:?}",
                s.name()
            );
            assert_eq!(
                s.solve(&good, &b, G14),
                Err(RiemannFailure::NonPhysicalInput),
                "{} {b:?}",
                s.name()
            );
        }
        for g in [1.0, 0.5, f64::NAN, f64::INFINITY] {
            assert_eq!(
                s.solve(&good, &good, g),
                Err(RiemannFailure::NonPhysicalInput),
                "{} γ={g}",
                s.name()
            );
        }
        assert!(s.solve(&good, &good, G14).is_ok());
    }
    check(Exact::default());
    check(VanLeer::default());
    check(Hllc);
    check(Acoustic);
    check(Adaptive::default());
    assert!(ExactSolution::new(st(0.0, 0.0, 1.0), st(1.0, 0.0, 1.0), G14).is_err());
    assert!(!RiemannFailure::NonPhysicalInput.to_string().is_empty());
}

// ---------------------------------------------------------------------------------------------
// Approximate solvers against exact.

/// Wave strength ε = max_K |P* − P_K|/P_K of the exact solution.
fn strength(l: &State<f64>, r: &State<f64>, p: f64) -> f64 {
    ((p - l.p).abs() / l.p).max((p - r.p).abs() / r.p)
}

#[test]
fn approximate_solvers_agree_on_weak_waves() {
    // All three are exact to first order in ε and the exact shock and rarefaction curves agree
    // to second order, so the errors are O(ε²): |ΔP*| ≤ K ε² P*, |Δu*| ≤ K ε² (P_L/C_L + P_R/C_R)
    // (a pressure error δP moves u* by ~δP/C). The leading coefficient of the linearised
    // solvers is the curvature of the wave curves, (γ+1)/(4γ) ≤ ½ per wave; measured worst cases
    // over this generator (test `weak_wave_error_coefficients`): K_P = 0.50, K_u = 0.13 (acoustic,
    // HLLC), 0.0017, 0.0008 (van Leer: shocks exact, rarefactions O(ε³)). K = 1 is asserted,
    // which for ε < 0.1 bounds the relative P* error by 1%.
    fn prop(w: WeakPair) -> TestResult {
        let (l, r, g) = (w.l, w.r, w.gamma);
        let e = Exact::default().solve(&l, &r, g).unwrap();
        let eps = strength(&l, &r, e.p);
        if eps >= 0.1 {
            return TestResult::discard();
        }
        let uscale = l.p / (g * l.p * l.rho).sqrt() + r.p / (g * r.p * r.rho).sqrt();
        let k = eps * eps;
        let mut ok = true;
        for (name, s) in [
            ("van_leer", VanLeer::default().solve(&l, &r, g).unwrap()),
            ("hllc", Hllc.solve(&l, &r, g).unwrap()),
            ("acoustic", Acoustic.solve(&l, &r, g).unwrap()),
        ] {
            let (dp, du) = ((s.p - e.p).abs() / e.p, (s.u - e.u).abs() / uscale);
            if dp > k || du > k {
                eprintln!(
                    "{name}: eps {eps:.3e}: dP {:.3} du {:.3} (units of eps^2)",
                    dp / (eps * eps),
                    du / (eps * eps)
                );
                ok = false;
            }
        }
        TestResult::from_bool(ok)
    }
    qc(5000).quickcheck(prop as fn(WeakPair) -> TestResult);
}

#[test]
fn weak_wave_error_coefficients() {
    // Deterministic sweep reporting max error / ε² (the K of the test above) for the record.
    let mut g = Gen::new(100);
    let mut kmax = [[0.0f64; 2]; 3];
    let mut n = 0;
    while n < 20000 {
        let w = WeakPair::arbitrary(&mut g);
        let (l, r, gm) = (w.l, w.r, w.gamma);
        let e = Exact::default().solve(&l, &r, gm).unwrap();
        let eps = strength(&l, &r, e.p);
        if !(1e-4..0.1).contains(&eps) {
            continue;
        }
        n += 1;
        let uscale = l.p / (gm * l.p * l.rho).sqrt() + r.p / (gm * r.p * r.rho).sqrt();
        let sols = [
            VanLeer::default().solve(&l, &r, gm).unwrap(),
            Hllc.solve(&l, &r, gm).unwrap(),
            Acoustic.solve(&l, &r, gm).unwrap(),
        ];
        for (k, s) in kmax.iter_mut().zip(sols) {
            k[0] = k[0].max((s.p - e.p).abs() / e.p / (eps * eps));
            k[1] = k[1].max((s.u - e.u).abs() / uscale / (eps * eps));
        }
    }
    println!(
        "weak-wave K (P, u): van_leer {:?} hllc {:?} acoustic {:?}",
        kmax[0], kmax[1], kmax[2]
    );
    for k in kmax {
        assert!(k[0] < 0.55 && k[1] < 0.15, "{kmax:?}");
    }
    // van Leer is third order: its coefficients are far smaller.
    assert!(kmax[0][0] < 0.01 && kmax[0][1] < 0.01, "{kmax:?}");
}

/// Errors on strong problems: (problem, [(solver, rel P* err, rel u* err)]).
#[allow(clippy::type_complexity)]
fn strong_errors() -> Vec<(&'static str, Vec<(&'static str, f64, f64)>)> {
    let mut problems: Vec<(&'static str, State<f64>, State<f64>)> =
        toro().into_iter().map(|t| (t.0, t.1, t.2)).collect();
    problems.push(("strong_rarefaction", st(1.0, 0.0, 1.0), st(1.0, 3.0, 1.0)));
    let mut out = Vec::new();
    for (name, l, r) in problems {
        let e = Exact::default().solve(&l, &r, G14).unwrap();
        let scale = if e.u.abs() > 1e-12 {
            e.u.abs()
        } else {
            sound(&l, G14)
        };
        let errs = [
            ("van_leer", VanLeer::default().solve(&l, &r, G14).unwrap()),
            ("hllc", Hllc.solve(&l, &r, G14).unwrap()),
            ("acoustic", Acoustic.solve(&l, &r, G14).unwrap()),
        ]
        .into_iter()
        .map(|(n, s)| (n, (s.p - e.p).abs() / e.p, (s.u - e.u).abs() / scale))
        .collect();
        out.push((name, errs));
    }
    out
}

/// Independent acoustic star state: the tangents of the two wave curves at P_L and P_R
/// (impedances C_K = ρ_K c_K), intersected.
fn acoustic_reference(l: &State<f64>, r: &State<f64>, g: f64) -> (f64, f64) {
    let (zl, zr) = (l.rho * sound(l, g), r.rho * sound(r, g));
    let p = (zr * l.p + zl * r.p + zl * zr * (l.u - r.u)) / (zl + zr);
    let u = (zl * l.u + zr * r.u + l.p - r.p) / (zl + zr);
    (p.max(0.0), u)
}

/// Independent HLLC star state in its original form (Toro 2009 Eqs. 10.36-10.37), with the
/// wave speeds of `Hllc`'s documented estimate (√ρ-weighted impedances at the mean pressure).
fn hllc_reference(l: &State<f64>, r: &State<f64>, g: f64) -> (f64, f64) {
    let pbar = 0.5 * (l.p + r.p);
    let (zl, zr) = (
        l.rho.sqrt() * (g * pbar).sqrt(),
        r.rho.sqrt() * (g * pbar).sqrt(),
    );
    let pe = ((zr * l.p + zl * r.p + zl * zr * (l.u - r.u)) / (zl + zr)).max(0.0);
    let q = |s: &State<f64>| {
        if pe <= s.p {
            1.0
        } else {
            (1.0 + (g + 1.0) / (2.0 * g) * (pe / s.p - 1.0)).sqrt()
        }
    };
    let sl = l.u - sound(l, g) * q(l);
    let sr = r.u + sound(r, g) * q(r);
    let (ml, mr) = (l.rho * (sl - l.u), r.rho * (sr - r.u));
    let s_star = (r.p - l.p + ml * l.u - mr * r.u) / (ml - mr);
    ((l.p + ml * (s_star - l.u)).max(0.0), s_star)
}

/// Independent two-shock star state: the root of f_L(P) + f_R(P) + Δu = 0 with both f_K on
/// their shock branch, by bisection (van Leer's approximation solved exactly); P* = 0 when the
/// root is negative.
fn two_shock_reference(l: &State<f64>, r: &State<f64>, g: f64) -> (f64, f64) {
    let shock = |p: f64, s: &State<f64>| {
        let a = 2.0 / ((g + 1.0) * s.rho);
        let b = (g - 1.0) / (g + 1.0) * s.p;
        (p - s.p) * (a / (p + b)).sqrt()
    };
    let f = |p: f64| shock(p, l) + shock(p, r) + (r.u - l.u);
    let p = if f(0.0) >= 0.0 {
        0.0
    } else {
        let (mut lo, mut hi) = (0.0, l.p.max(r.p));
        while f(hi) < 0.0 {
            hi *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) < 0.0 { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    };
    (p, 0.5 * (l.u + r.u) + 0.5 * (shock(p, r) - shock(p, l)))
}

#[test]
fn error_table() {
    // Each approximate solver against an independent calculation of what it claims to compute
    // (to round-off, or to its iteration tolerance for van Leer), then the documented error
    // table of the `gsph::riemann` docs against those errors to its 3 printed digits, and the
    // documented claims: acoustic and HLLC underestimate P* on every problem, van Leer is exact
    // where both waves are shocks.
    let mut problems: Vec<(&'static str, State<f64>, State<f64>)> =
        toro().into_iter().map(|t| (t.0, t.1, t.2)).collect();
    problems.push(("strong_rarefaction", st(1.0, 0.0, 1.0), st(1.0, 3.0, 1.0)));
    let close = |a: f64, b: f64, rel: f64, scale: f64| (a - b).abs() <= rel * scale.max(1e-300);
    for (name, l, r) in &problems {
        let e = Exact::default().solve(l, r, G14).unwrap();
        let scale = e.p.abs().max(l.p.min(r.p));
        let c = sound(l, G14).max(e.u.abs());
        let ac = Acoustic.solve(l, r, G14).unwrap();
        let (p, u) = acoustic_reference(l, r, G14);
        assert!(
            close(ac.p, p, 1e-13, scale) && close(ac.u, u, 1e-13, c),
            "acoustic {name}"
        );
        let hl = Hllc.solve(l, r, G14).unwrap();
        let (p, u) = hllc_reference(l, r, G14);
        assert!(
            close(hl.p, p, 1e-12, scale) && close(hl.u, u, 1e-12, c),
            "hllc {name}"
        );
        // Newton stops on a relative step below 1e-6: quadratic convergence leaves < 1e-8.
        let vl = VanLeer::default().solve(l, r, G14).unwrap();
        let (p, u) = two_shock_reference(l, r, G14);
        assert!(
            close(vl.p, p, 1e-8, scale) && close(vl.u, u, 1e-8, c),
            "van Leer {name}: {} {p}",
            vl.p
        );
        assert!(
            ac.p <= e.p && hl.p <= e.p,
            "{name}: acoustic/HLLC above exact P*"
        );
    }
    let documented: &[(&str, [(f64, f64); 3])] = &[
        ("sod", [(4.08e-4, 4.15e-4), (0.187, 0.313), (0.372, 0.262)]),
        ("123", [(1.0, 0.0), (1.0, 0.0), (1.0, 0.0)]),
        (
            "blast_left",
            [(1.41e-3, 7.06e-4), (0.142, 0.176), (0.993, 0.359)],
        ),
        (
            "blast_right",
            [(1.41e-3, 7.06e-4), (0.142, 0.176), (0.978, 0.350)],
        ),
        (
            "colliding",
            [(1e-15, 1e-15), (0.243, 0.0985), (0.686, 1.13)],
        ),
        (
            "strong_rarefaction",
            [(0.0700, 0.0), (1.0, 0.0), (1.0, 0.0)],
        ),
    ];
    let errs = strong_errors();
    println!(
        "| problem | van Leer P* | van Leer u* | HLLC P* | HLLC u* | acoustic P* | acoustic u* |"
    );
    println!("|---|---|---|---|---|---|---|");
    assert_eq!(errs.len(), documented.len());
    for (name, e) in &errs {
        print!("| {name} ");
        for (_, p, u) in e {
            print!("| {p:.2e} | {u:.2e} ");
        }
        println!("|");
    }
    // A printed value d of 3 significant digits stands for [d − ½ ulp, d + ½ ulp] (0.5 % of d at
    // most); "< 1e-15" and exact zeros are upper bounds.
    let matches = |computed: f64, doc: f64| {
        if doc <= 1e-15 {
            computed <= 1e-15
        } else {
            (computed - doc).abs() <= 5e-3 * doc
        }
    };
    for (name, doc) in documented {
        let e = &errs.iter().find(|x| x.0 == *name).unwrap().1;
        for (i, (dp, du)) in doc.iter().enumerate() {
            assert!(
                matches(e[i].1, *dp) && matches(e[i].2, *du),
                "{name} {}: computed {:?}, documented ({dp}, {du})",
                e[i].0,
                e[i]
            );
        }
    }
}

#[test]
fn exact_iteration_counts() {
    let count = |set: &[(State<f64>, State<f64>, f64)]| {
        let its: Vec<u32> = set
            .iter()
            .map(|(l, r, g)| Exact::default().solve_counted(l, r, *g).unwrap().1)
            .collect();
        let its32: Vec<u32> = set
            .iter()
            .map(|(l, r, g)| {
                Exact::default()
                    .solve_counted(&to32(l), &to32(r), *g as f32)
                    .unwrap()
                    .1
            })
            .collect();
        let mean = |v: &[u32]| v.iter().sum::<u32>() as f64 / v.len() as f64;
        (
            mean(&its),
            *its.iter().max().unwrap(),
            mean(&its32),
            *its32.iter().max().unwrap(),
        )
    };
    let mut g = Gen::new(100);
    let weak: Vec<_> = (0..5000)
        .map(|_| WeakPair::arbitrary(&mut g))
        .map(|w| (w.l, w.r, w.gamma))
        .collect();
    let mixed: Vec<_> = (0..5000)
        .map(|_| Pair::arbitrary(&mut g))
        .map(|w| (w.l, w.r, w.gamma))
        .collect();
    let (wm, wx, wm32, wx32) = count(&weak);
    let (mm, mx, mm32, mx32) = count(&mixed);
    println!("exact Newton steps, weak: mean {wm:.2} max {wx} (f32 mean {wm32:.2} max {wx32})");
    println!("exact Newton steps, mixed: mean {mm:.2} max {mx} (f32 mean {mm32:.2} max {mx32})");
    // Measured: weak mean 0.87 (max 2), mixed 3.5 (max 11); f32 0.37 and 3.05.
    assert!(wm <= 1.2 && mm <= 4.0 && wx <= 3 && mx <= 13 && wm32 <= 0.8 && mm32 <= 3.6);
}

// ---------------------------------------------------------------------------------------------
// f32 and f64 agree.

#[test]
fn f32_matches_f64_on_problem_set() {
    // f32 has ε = 1.2e-7; the star state is a well-conditioned function of the inputs on these
    // problems (condition number ≲ 10), so 1e-5 relative is asserted for P* and for u* relative
    // to the velocity scale |u_L| + |u_R| + c_L + c_R (u* itself is 0 for the 123 problem).
    let mut set: Vec<(State<f64>, State<f64>)> = toro().into_iter().map(|t| (t.1, t.2)).collect();
    set.push((st(1.0, 0.0, 1.0), st(1.0, 3.0, 1.0)));
    set.push((st(2.0, 0.5, 1.5), st(1.8, 0.4, 1.4)));
    set.push((st(1e3, -1.0, 1e-2), st(1e-2, 1.0, 1e2)));
    fn both<S: RiemannSolver<f64> + RiemannSolver<f32>>(s: S, l: &State<f64>, r: &State<f64>) {
        let a: Star<f64> = s.solve(l, r, G14).unwrap();
        let b: Star<f32> = s.solve(&to32(l), &to32(r), G14 as f32).unwrap();
        let vs = l.u.abs() + r.u.abs() + sound(l, G14) + sound(r, G14);
        let ps = a.p.max(1e-6 * l.p.max(r.p));
        assert!(
            (b.p as f64 - a.p).abs() <= 1e-5 * ps,
            "{}: {a:?} vs {b:?}",
            RiemannSolver::<f64>::name(&s)
        );
        assert!(
            (b.u as f64 - a.u).abs() <= 1e-5 * vs,
            "{}: {a:?} vs {b:?}",
            RiemannSolver::<f64>::name(&s)
        );
    }
    for (l, r) in &set {
        both(Exact::default(), l, r);
        both(VanLeer::default(), l, r);
        both(Hllc, l, r);
        both(Acoustic, l, r);
    }
}

// ---------------------------------------------------------------------------------------------
// The sampled exact solution.

#[test]
fn sod_profile_at_t_0_2() {
    let (t, x0, g) = (0.2, 0.5, G14);
    let sol = ExactSolution::new(st(1.0, 0.0, 1.0), st(0.125, 0.0, 0.1), g).unwrap();
    let at = |x: f64| sol.sample((x - x0) / t);
    let cl = 1.4f64.sqrt();
    let head = x0 - cl * t;
    let [(lh, lt), (rh, rt)] = sol.wave_speeds();
    // Tail of the fan u* − c*_L with c*_L from the published star values (5 digits).
    let c_star_l = (g * 0.30313 / 0.42632f64).sqrt();
    assert!((lt - (0.92745 - c_star_l)).abs() < 2e-5, "{lt}");
    let tail = x0 + lt * t;
    let contact = x0 + sol.star().u * t;
    let shock = x0 + 1.75216 * t;
    let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol;
    // Undisturbed states outside the waves.
    assert_eq!(at(head - 1e-6), st(1.0, 0.0, 1.0));
    assert_eq!(at(shock + 1e-4), st(0.125, 0.0, 0.1));
    // Inside the fan, just behind the head: continuous, below the left state.
    let h = at(head + 1e-6);
    assert!(h.rho < 1.0 && h.rho > 0.9999 && h.u > 0.0 && h.u < 1e-5);
    // Star regions (5-digit published values).
    let sl = at(0.5 * (tail + contact));
    let sr = at(0.5 * (contact + shock));
    assert!(
        close(sl.rho, 0.42632, 5e-6) && close(sr.rho, 0.26557, 5e-6),
        "{sl:?} {sr:?}"
    );
    assert!(close(sl.p, 0.30313, 5e-6) && close(sr.p, 0.30313, 5e-6));
    assert!(close(sl.u, 0.92745, 5e-6) && sl.u == sr.u);
    // Shock position 0.5 + 1.75216 t (5 digits), rarefaction tail and head.
    assert!(at(shock - 2e-5).rho > 0.26 && at(shock + 2e-5).rho == 0.125);
    assert!(at(tail - 1e-6).rho > 0.42632 && close(at(tail + 1e-6).rho, 0.42632, 5e-6));
    assert!(close(lh, -cl, 1e-14) && rh == rt && close(rh, 1.75216, 5e-6));
    // Toro's fan formula at the midpoint of the fan.
    let xi = 0.5 * (lh + lt);
    let f = sol.sample(xi);
    let u = 2.0 / (g + 1.0) * (cl + 0.5 * (g - 1.0) * 0.0 + xi);
    let c = 2.0 / (g + 1.0) * (cl + 0.5 * (g - 1.0) * (0.0 - xi));
    assert!(close(f.u, u, 1e-14) && close(f.rho, (c / cl).powf(2.0 / (g - 1.0)), 1e-14));
    // ξ = 0 (the state a Godunov flux would use) lies in the star-left region for Sod.
    assert_eq!(sol.sample(0.0), sl);
}

/// ∫ q dx over [−L, L] at t = 1 by Gauss–Legendre (5 points) on cells split at every wave edge,
/// so that the integrand is smooth on each cell: (mass, momentum, energy).
fn integrals(sol: &ExactSolution<f64>, g: f64, half_width: f64) -> [f64; 3] {
    let [(a, b), (c, d)] = sol.wave_speeds();
    let mut edges = [-half_width, a, b, sol.star().u, c, d, half_width];
    edges.sort_by(|x, y| x.partial_cmp(y).unwrap());
    let nodes = [
        0.0,
        -0.5384693101056831,
        0.5384693101056831,
        -0.906179845938664,
        0.906179845938664,
    ];
    let weights = [
        0.5688888888888889,
        0.47862867049936647,
        0.47862867049936647,
        0.2369268850561891,
        0.2369268850561891,
    ];
    let mut sum = [0.0; 3];
    for w in edges.windows(2) {
        let n = 64;
        let hcell = (w[1] - w[0]) / n as f64;
        for k in 0..n {
            let mid = w[0] + (k as f64 + 0.5) * hcell;
            for (x, wt) in nodes.iter().zip(weights) {
                let s = sol.sample(mid + 0.5 * hcell * x);
                let q = [
                    s.rho,
                    s.rho * s.u,
                    0.5 * s.rho * s.u * s.u + s.p / (g - 1.0),
                ];
                for i in 0..3 {
                    sum[i] += 0.5 * hcell * wt * q[i];
                }
            }
        }
    }
    sum
}

#[test]
fn sampled_profile_conserves_mass_momentum_energy() {
    // At t = 1 over [−L, L] (wider than all waves): mass and energy are their initial values,
    // momentum gains (P_L + ρ_L u_L² − P_R − ρ_R u_R²)·t through the boundaries, and energy gains
    // the boundary energy fluxes u(E + P). Includes generated vacuum and the 123 problem.
    let g = G14;
    let mut cases: Vec<(State<f64>, State<f64>)> = toro().into_iter().map(|t| (t.1, t.2)).collect();
    cases.push((st(1.0, -5.0, 0.4), st(0.5, 6.0, 0.1)));
    cases.push((st(1.0, 0.0, 1.0), st(0.3, 6.5, 0.2)));
    for (l, r) in cases {
        let sol = ExactSolution::new(l, r, g).unwrap();
        let [(a, _), (c, _)] = sol.wave_speeds();
        let big = 2.0 * a.abs().max(c.abs()) + 1.0;
        let [m, mom, en] = integrals(&sol, g, big);
        let e = |s: &State<f64>| 0.5 * s.rho * s.u * s.u + s.p / (g - 1.0);
        let m0 = big * (l.rho + r.rho) - (r.rho * r.u - l.rho * l.u);
        let mom0 = big * (l.rho * l.u + r.rho * r.u) + (l.p + l.rho * l.u * l.u)
            - (r.p + r.rho * r.u * r.u);
        let en0 = big * (e(&l) + e(&r)) + l.u * (e(&l) + l.p) - r.u * (e(&r) + r.p);
        let rel = |x: f64, y: f64, s: f64| (x - y).abs() / s;
        let ms = big * (l.rho + r.rho);
        let ps = big * (l.rho * (l.u.abs() + sound(&l, g)) + r.rho * (r.u.abs() + sound(&r, g)))
            + l.p
            + r.p;
        let es = big * (e(&l) + e(&r)) + en0.abs();
        assert!(rel(m, m0, ms) < 1e-10, "{l:?} {r:?}: mass {m} vs {m0}");
        assert!(
            rel(mom, mom0, ps) < 1e-10,
            "{l:?} {r:?}: momentum {mom} vs {mom0}"
        );
        assert!(
            rel(en, en0, es) < 1e-10,
            "{l:?} {r:?}: energy {en} vs {en0}"
        );
    }
}

#[test]
fn vacuum_profile_has_empty_gap() {
    let g = G14;
    let (l, r) = (st(1.0, -5.0, 0.4), st(0.5, 6.0, 0.1));
    let sol = ExactSolution::new(l, r, g).unwrap();
    let front_l = l.u + 2.0 * sound(&l, g) / (g - 1.0);
    let front_r = r.u - 2.0 * sound(&r, g) / (g - 1.0);
    let [(lh, lt), (rh, rt)] = sol.wave_speeds();
    assert!((lt - front_l).abs() < 1e-14 && (rt - front_r).abs() < 1e-14);
    assert!((lh - (l.u - sound(&l, g))).abs() < 1e-14 && (rh - (r.u + sound(&r, g))).abs() < 1e-14);
    let mid = sol.sample(0.5 * (front_l + front_r));
    assert_eq!((mid.rho, mid.p), (0.0, 0.0));
    // Density falls continuously to 0 at each front.
    assert!(sol.sample(front_l - 1e-6).rho < 1e-10 && sol.sample(front_l - 1e-6).rho > 0.0);
    assert!(sol.sample(front_r + 1e-6).rho < 1e-10 && sol.sample(front_r + 1e-6).rho > 0.0);
    assert_eq!(sol.sample(lh - 1e-9), l);
    assert_eq!(sol.sample(rh + 1e-9), r);
}

// ---------------------------------------------------------------------------------------------
// The adaptive solver.

/// A pair around the PVRS branch of [`Adaptive`] (default `w = 0.1`): `P_R/P_L` within a
/// factor 1.25 either way, densities log-uniform over 6 decades each (contacts),
/// `u_R − u_L` within `±0.25 (P_L/C_L + P_R/C_R)` (linearised strengths up to ~0.25), a common
/// drift of up to ±2c_L, γ ∈ [1.05, 3].
#[derive(Clone, Debug)]
struct NearPair {
    l: State<f64>,
    r: State<f64>,
    gamma: f64,
}

impl Arbitrary for NearPair {
    fn arbitrary(g: &mut Gen) -> Self {
        let gamma = 1.05 + 1.95 * unit(g);
        let pl = log_uniform(g, -3.0, 3.0);
        let pr = pl * 1.25f64.powf(2.0 * unit(g) - 1.0);
        let rl = log_uniform(g, -3.0, 3.0);
        let rr = log_uniform(g, -3.0, 3.0);
        let (il, ir) = (
            1.0 / (gamma * pl * rl).sqrt(),
            1.0 / (gamma * pr * rr).sqrt(),
        );
        let drift = (gamma * pl / rl).sqrt() * (4.0 * unit(g) - 2.0);
        let du = 0.5 * (unit(g) - 0.5) * (pl * il + pr * ir);
        NearPair {
            l: st(rl, drift, pl),
            r: st(rr, drift + du, pr),
            gamma,
        }
    }
}

/// [`Adaptive`] answers by its PVRS branch exactly as [`Acoustic`] (the same formulas; the floor
/// of `Acoustic` is inactive there since `P_pv ≥ P_min > 0`) and everywhere else exactly as
/// [`Exact`], errors included: bit for bit, on weak, near-branch and general pairs, f64 and f32.
fn adaptive_is_pvrs_or_exact(l: &State<f64>, r: &State<f64>, g: f64) -> bool {
    fn one<T: Real>(l: &State<T>, r: &State<T>, g: T) -> bool {
        let a = Adaptive::default();
        let got = a.solve(l, r, g);
        if a.uses_pvrs(l, r, g) {
            got == Acoustic.solve(l, r, g)
        } else {
            got == Exact::default().solve(l, r, g)
        }
    }
    one(l, r, g) && one(&to32(l), &to32(r), g as f32)
}

#[test]
fn adaptive_is_pvrs_or_exact_bit_for_bit() {
    fn general(p: Pair) -> bool {
        adaptive_is_pvrs_or_exact(&p.l, &p.r, p.gamma)
    }
    fn near(p: NearPair) -> bool {
        adaptive_is_pvrs_or_exact(&p.l, &p.r, p.gamma)
    }
    fn weak(p: WeakPair) -> bool {
        adaptive_is_pvrs_or_exact(&p.l, &p.r, p.gamma)
    }
    qc(5000).quickcheck(general as fn(Pair) -> bool);
    qc(5000).quickcheck(near as fn(NearPair) -> bool);
    qc(5000).quickcheck(weak as fn(WeakPair) -> bool);
    // Both branches occur on the near-branch pairs, and the rule is that of the documentation.
    let mut g = Gen::new(100);
    let (mut pvrs, mut exact) = (0, 0);
    for _ in 0..20000 {
        let NearPair { l, r, gamma } = NearPair::arbitrary(&mut g);
        let ac = Acoustic.solve(&l, &r, gamma).unwrap().p;
        let rule = (ac - l.p).abs() <= 0.1 * l.p && (ac - r.p).abs() <= 0.1 * r.p;
        assert_eq!(
            Adaptive::default().uses_pvrs(&l, &r, gamma),
            rule,
            "{l:?} {r:?}"
        );
        if rule {
            pvrs += 1;
        } else {
            exact += 1;
        }
    }
    assert!(pvrs > 2000 && exact > 2000, "pvrs {pvrs}, exact {exact}");
    // w = 0 leaves only P_pv = P_L = P_R to PVRS.
    let never = Adaptive {
        weak: 0.0,
        ..Adaptive::default()
    };
    let (l, r) = (st(1.0, 0.0, 1.0), st(1.0, 0.0, 1.0 + 1e-9));
    assert!(Adaptive::default().uses_pvrs(&l, &r, G14));
    assert!(!never.uses_pvrs(&l, &r, G14));
    assert_eq!(
        never.solve(&l, &r, G14),
        Exact::default().solve(&l, &r, G14)
    );
}

#[test]
fn adaptive_matches_exact_on_toro_tests() {
    // None of Toro's five tests is weak (pressure ratios 10 to 10⁵, or P_pv < 0 in the 123
    // problem): the adaptive answer is the exact one, bit for bit, and so has its published
    // digits.
    for (k, (name, l, r, p, dp, u, du, _, _)) in toro().into_iter().enumerate() {
        let tube = gsph::scene::ShockTube::toro(k + 1).unwrap();
        assert_eq!((tube.left(), tube.right()), (l, r), "{name}");
        let a = Adaptive::default();
        assert!(!a.uses_pvrs(&l, &r, G14), "{name}");
        let s = a.solve(&l, &r, G14).unwrap();
        assert_eq!(s, Exact::default().solve(&l, &r, G14).unwrap(), "{name}");
        assert!(
            rounds_to(s.p, p, dp) && rounds_to(s.u, u, du),
            "{name}: {s:?}"
        );
    }
}

/// The bound of [`Adaptive`]'s documentation on its PVRS branch, with the exact star state
/// `(p, u)`: `0 ≤ P* − P_pv ≤ B` and `|u* − u_pv| ≤ max(I_L, I_R)(P* − P_pv)`, up to the exact
/// solver's tolerance (5e-11 relative in `P*`, so `(I_L + I_R) 1e-10 P*` in `u*`) and round-off
/// (1e-13 of the velocity scale `|u_L| + |u_R| + P_max (I_L + I_R)`).
fn pvrs_error_within_bound(l: &State<f64>, r: &State<f64>, g: f64) -> Option<(f64, f64)> {
    let a = Adaptive::default();
    if !a.uses_pvrs(l, r, g) {
        return None;
    }
    let pv = a.solve(l, r, g).unwrap();
    let ex = Exact::default().solve(l, r, g).unwrap();
    let (tau, z) = ((g + 1.0) / (2.0 * g), (g - 1.0) / (2.0 * g));
    let (il, ir) = (
        1.0 / (g * l.p * l.rho).sqrt(),
        1.0 / (g * r.p * r.rho).sqrt(),
    );
    let w = a.weak;
    let sq = |x: f64| x * x;
    let b = 0.5
        * tau
        * (1.0 - w).powf(z - 2.0)
        * (il * sq(ex.p - l.p) / l.p + ir * sq(ex.p - r.p) / r.p)
        / (il + ir);
    let dp = ex.p - pv.p;
    let slack_p = 1e-10 * ex.p;
    let uscale = l.u.abs() + r.u.abs() + l.p.max(r.p) * (il + ir);
    let slack_u = (il + ir) * 1e-10 * ex.p + 1e-13 * uscale;
    let ok_p = -slack_p <= dp && dp <= b + slack_p;
    let ok_u = (ex.u - pv.u).abs() <= il.max(ir) * dp.max(0.0) + slack_u;
    assert!(
        ok_p && ok_u,
        "{l:?} {r:?} γ {g}: P* {} P_pv {} B {b:e}; u* {} u_pv {}",
        ex.p,
        pv.p,
        ex.u,
        pv.u
    );
    let eps = strength(l, r, ex.p);
    Some((dp / ex.p, dp / (ex.p * eps * eps)))
}

#[test]
fn adaptive_pvrs_error_within_its_bound() {
    fn near(p: NearPair) -> TestResult {
        match pvrs_error_within_bound(&p.l, &p.r, p.gamma) {
            Some(_) => TestResult::passed(),
            None => TestResult::discard(),
        }
    }
    fn weak(p: WeakPair) -> TestResult {
        match pvrs_error_within_bound(&p.l, &p.r, p.gamma) {
            Some(_) => TestResult::passed(),
            None => TestResult::discard(),
        }
    }
    qc(5000).quickcheck(near as fn(NearPair) -> TestResult);
    qc(5000).quickcheck(weak as fn(WeakPair) -> TestResult);
    // The worst relative P* error (5e-3) and P* error / ε² (0.57) of the documentation, over a
    // fixed sweep of near-branch pairs.
    let mut g = Gen::new(100);
    let (mut rel, mut coef) = (0.0f64, 0.0f64);
    for _ in 0..200_000 {
        let NearPair { l, r, gamma } = NearPair::arbitrary(&mut g);
        if let Some((e, k)) = pvrs_error_within_bound(&l, &r, gamma) {
            rel = rel.max(e);
            coef = coef.max(k);
        }
    }
    eprintln!("PVRS branch: worst relative P* error {rel:.3e}, worst error / eps^2 {coef:.3}");
    assert!(
        (4.5e-3..5.5e-3).contains(&rel),
        "worst relative P* error {rel}"
    );
    assert!((0.55..0.6).contains(&coef), "worst P* error / eps^2 {coef}");
}

// ---------------------------------------------------------------------------------------------
// Batches of lanes.

/// A batch of 8 problems with one γ: per lane a general pair, a weak pair (pressure ratio within
/// 1 ± 0.09) or a very weak one (within 1 ± 2e-3, velocity jump below 2e-3 P/C: the answers
/// without a Newton step), and in about one lane in 16 a non-physical side.
#[derive(Clone, Debug)]
struct Batch {
    l: Vec<State<f64>>,
    r: Vec<State<f64>>,
    gamma: f64,
}

impl Arbitrary for Batch {
    fn arbitrary(g: &mut Gen) -> Self {
        let gamma = 1.05 + 1.95 * unit(g);
        let (mut l, mut r) = (Vec::new(), Vec::new());
        for _ in 0..8 {
            let kind = u8::arbitrary(g) % 16;
            let (a, b) = match kind {
                0..=3 => {
                    let p = Pair::arbitrary(g);
                    (p.l, p.r)
                }
                4..=7 => {
                    let p = WeakPair::arbitrary(g);
                    (p.l, p.r)
                }
                15 => {
                    let bad = [f64::NAN, -1.0, 0.0, f64::INFINITY][usize::arbitrary(g) % 4];
                    let good = st(1.0, 0.0, 1.0);
                    if bool::arbitrary(g) {
                        (st(bad, 0.0, 1.0), good)
                    } else {
                        (good, st(1.0, 0.0, bad))
                    }
                }
                _ => {
                    let rl = log_uniform(g, -3.0, 3.0);
                    let rr = log_uniform(g, -3.0, 3.0);
                    let pl = log_uniform(g, -3.0, 3.0);
                    let pr = pl * (1.0 + 4e-3 * (unit(g) - 0.5));
                    let cmax = (gamma * pl * rl).sqrt().max((gamma * pr * rr).sqrt());
                    let drift = (gamma * pl / rl).sqrt() * (4.0 * unit(g) - 2.0);
                    let du = 4e-3 * (unit(g) - 0.5) * pl.min(pr) / cmax;
                    (st(rl, drift, pl), st(rr, drift + du, pr))
                }
            };
            l.push(a);
            r.push(b);
        }
        Batch { l, r, gamma }
    }
}

/// `solve_lanes` of `solver` against `solve` lane by lane in precision `T`: the same answers
/// bit for bit, or the first failing lane with its failure.
fn lanes_match_solve<T: Real, S: RiemannSolver<T>>(
    solver: S,
    b: &Batch,
    to: fn(&State<f64>) -> State<T>,
) {
    let gamma = T::c(b.gamma);
    let (mut left, mut right) = (StateLanes::<T, 8>::default(), StateLanes::<T, 8>::default());
    for k in 0..8 {
        left.set(k, &to(&b.l[k]));
        right.set(k, &to(&b.r[k]));
    }
    let expected: Vec<_> = (0..8)
        .map(|k| solver.solve(&left.lane(k), &right.lane(k), gamma))
        .collect();
    let mut out = StarLanes::default();
    let got = solver.solve_lanes(&left, &right, gamma, &mut out);
    match expected.iter().position(|e| e.is_err()) {
        Some(k) => assert_eq!(
            got,
            Err((k, expected[k].unwrap_err())),
            "{}: {b:?}",
            solver.name()
        ),
        None => {
            assert_eq!(got, Ok(()), "{}: {b:?}", solver.name());
            for (k, e) in expected.iter().enumerate() {
                let e = e.unwrap();
                assert_eq!(
                    (out.p[k].to_f64().to_bits(), out.u[k].to_f64().to_bits()),
                    (e.p.to_f64().to_bits(), e.u.to_f64().to_bits()),
                    "{} lane {k}: {:?} against {e:?}, {b:?}",
                    solver.name(),
                    (out.p[k], out.u[k])
                );
            }
        }
    }
}

/// Lanes of `b` that `Exact::solve_counted` answers without a Newton step, in precision `T`.
fn without_newton<T: Real>(b: &Batch, to: fn(&State<f64>) -> State<T>) -> usize {
    let gamma = T::c(b.gamma);
    (0..8)
        .filter(|&k| {
            let s = Exact::default().solve_counted(&to(&b.l[k]), &to(&b.r[k]), gamma);
            matches!(s, Ok((_, 0)))
        })
        .count()
}

#[test]
fn batched_solves_answer_as_single_ones_bit_for_bit() {
    let (mut direct64, mut direct32, mut lanes) = (0, 0, 0);
    let mut g = Gen::new(100);
    let id: fn(&State<f64>) -> State<f64> = |s| *s;
    for _ in 0..2000 {
        let b = Batch::arbitrary(&mut g);
        lanes_match_solve(Exact::default(), &b, id);
        lanes_match_solve(Exact::default(), &b, to32);
        lanes_match_solve(Adaptive::default(), &b, id);
        lanes_match_solve(Adaptive::default(), &b, to32);
        lanes_match_solve(Hllc, &b, id);
        direct64 += without_newton(&b, id);
        direct32 += without_newton(&b, to32);
        lanes += 8;
    }
    // The generator must exercise the answers without a Newton step in both precisions.
    assert!(direct64 * 10 > 3 * lanes, "{direct64} of {lanes}");
    assert!(direct32 * 10 > 3 * lanes, "{direct32} of {lanes}");
}
