//! Slope limiters: reference values, second-order exactness on linear data, zero slope at
//! extrema, oddness, boundedness.

use gsph::Real;
use gsph::limiter::{Limiter, Mc, Minmod, Unlimited, VanLeerLimiter, mc_min};
use quickcheck::{Arbitrary, Gen, QuickCheck, TestResult};

/// A signed value of magnitude 1e-6..1e6 (one case in ten exactly zero).
#[derive(Clone, Copy, Debug)]
struct Val(f64);

impl Arbitrary for Val {
    fn arbitrary(g: &mut Gen) -> Self {
        let n = u32::arbitrary(g);
        if n % 10 == 0 {
            return Val(0.0);
        }
        let u = (u32::arbitrary(g) as f64 + 0.5) / 4_294_967_296.0;
        let sign = if bool::arbitrary(g) { 1.0 } else { -1.0 };
        Val(sign * 10f64.powf(12.0 * u - 6.0))
    }
}

fn qc() -> QuickCheck {
    QuickCheck::new().tests(5000)
}

/// The three-argument minmod of grid codes.
fn minmod3(a: f64, b: f64, c: f64) -> f64 {
    if a > 0.0 && b > 0.0 && c > 0.0 {
        a.min(b).min(c)
    } else if a < 0.0 && b < 0.0 && c < 0.0 {
        a.max(b).max(c)
    } else {
        0.0
    }
}

#[test]
fn mc_min_reference_values() {
    assert_eq!(mc_min(1.0, 0.8, 0.3), 0.6);
    assert_eq!(mc_min(1.0, 3.0, 5.0), 2.0);
    assert_eq!(mc_min(1.0, -0.1, 0.2), 0.0);
    assert_eq!(mc_min(-1.0, -3.0, -5.0), -2.0);
    assert_eq!(mc_min(0.0, 1.0, 1.0), 0.0);
    assert_eq!(mc_min(1.0f32, 0.8, 0.3), 0.6);
    assert_eq!(mc_min(1.0f32, 3.0, 5.0), 2.0);
    assert_eq!(mc_min(1.0f32, 0.2, -0.1), 0.0);
}

#[test]
fn known_values() {
    // Mc: mc_min(Δq, δq, 2δq − Δq).
    assert_eq!(Mc.limit(1.0, 0.8), 0.8); // min(2, 0.8, 2·0.6)
    assert!((Mc.limit(1.0f64, 0.6) - 0.4).abs() < 1e-15); // min(2, 0.6, 2·0.2)
    assert_eq!(Mc.limit(1.0, 0.4), 0.0); // far-side difference 2·0.4 − 1 < 0
    assert_eq!(Mc.limit(1.0, 3.0), 2.0); // min(2, 3, 2·5)
    assert_eq!(VanLeerLimiter.limit(1.0, 3.0), 1.5); // 2·3/4
    assert_eq!(VanLeerLimiter.limit(-1.0, -3.0), -1.5);
    assert_eq!(Minmod.limit(1.0, 3.0), 1.0);
    assert_eq!(Minmod.limit(-2.0, -0.5), -0.5);
    assert_eq!(Unlimited.limit(1.0, -3.0), -3.0);
    let names: Vec<&str> = vec![
        Limiter::<f64>::name(&Mc),
        Limiter::<f64>::name(&VanLeerLimiter),
        Limiter::<f64>::name(&Minmod),
        Limiter::<f64>::name(&Unlimited),
    ];
    assert_eq!(names, ["mc", "van Leer", "minmod", "unlimited"]);
}

/// Properties shared by all limiters (`tvd = false` for [`Unlimited`]).
fn check<T: Real, L: Limiter<T>>(l: L, a: f64, b: f64, tvd: bool) -> Result<(), String> {
    let (ta, tb) = (T::c(a), T::c(b));
    let (a, b) = (ta.to_f64(), tb.to_f64());
    let out = l.limit(ta, tb);
    let name = l.name();
    let lim = out.to_f64();
    if !lim.is_finite() {
        return Err(format!("{name}: limit({a}, {b}) = {lim}"));
    }
    if l.limit(ta, ta) != ta {
        return Err(format!(
            "{name}: linear profile changed: limit({a}, {a}) = {}",
            l.limit(ta, ta)
        ));
    }
    if l.limit(-ta, -tb) != -out {
        return Err(format!("{name}: not odd at ({a}, {b})"));
    }
    if tvd {
        if a * b <= 0.0 && lim != 0.0 {
            return Err(format!("{name}: extremum ({a}, {b}) gave slope {lim}"));
        }
        if lim.abs() > 2.0 * a.abs() || lim * a < 0.0 {
            return Err(format!(
                "{name}: limit({a}, {b}) = {lim} exceeds 2|Δq| or reverses it"
            ));
        }
    }
    Ok(())
}

fn all_limiters<T: Real>(a: Val, b: Val) -> TestResult {
    let res = check::<T, _>(Mc, a.0, b.0, true)
        .and(check::<T, _>(VanLeerLimiter, a.0, b.0, true))
        .and(check::<T, _>(Minmod, a.0, b.0, true))
        .and(check::<T, _>(Unlimited, a.0, b.0, false));
    match res {
        Ok(()) => TestResult::passed(),
        Err(e) => TestResult::error(format!("{}: {e}", T::NAME)),
    }
}

#[test]
fn limiters_are_second_order_odd_and_bounded() {
    qc().quickcheck(all_limiters::<f64> as fn(Val, Val) -> TestResult);
    qc().quickcheck(all_limiters::<f32> as fn(Val, Val) -> TestResult);
}

#[test]
fn extremum_gives_zero_slope() {
    for (a, b) in [(1.0, -1.0), (-2.0, 0.5), (1.0, 0.0), (0.0, 1.0), (0.0, 0.0)] {
        assert_eq!(Mc.limit(a, b), 0.0);
        assert_eq!(VanLeerLimiter.limit(a, b), 0.0);
        assert_eq!(Minmod.limit(a, b), 0.0);
    }
    // Unlimited is documented not to be monotone.
    assert_eq!(Unlimited.limit(1.0, -1.0), -1.0);
}

#[test]
fn limiter_specific_bounds() {
    fn prop(a: Val, b: Val) -> bool {
        let (a, b) = (a.0, b.0);
        let mc = Mc.limit(a, b);
        let vl = VanLeerLimiter.limit(a, b);
        let mm = Minmod.limit(a, b);
        // MC is the grid MC limiter minmod(centred, 2 Δ₋, 2 Δ₊) with centred = δq_k, Δ₋ = Δq,
        // Δ₊ = 2δq_k − Δq.
        let grid_mc = minmod3(b, 2.0 * a, 2.0 * (2.0 * b - a));
        mc == grid_mc
            && mc.abs() <= b.abs()
            && vl.abs() <= 2.0 * a.abs().min(b.abs()) * (1.0 + 4.0 * f64::EPSILON)
            && mm.abs() <= a.abs().min(b.abs())
            && Unlimited.limit(a, b) == b
    }
    qc().quickcheck(prop as fn(Val, Val) -> bool);
}
