//! The one floating-point bound of gsph.

use nalgebra::RealField;

/// A floating-point scalar: `f32` or `f64`.
///
/// `Real` is `nalgebra::RealField` (which brings `sqrt`, `exp`, `abs`, `max`, …) plus `Copy`,
/// thread safety and two conversions used for literals and output. It deliberately does not also
/// require `num_traits::Float`: both traits provide `sqrt` and calls would become ambiguous.
pub trait Real:
    RealField + Copy + Default + Send + Sync + 'static + std::fmt::Debug + std::fmt::Display
{
    /// Converts an `f64` literal or parameter (rounding to the nearest value for `f32`).
    fn c(x: f64) -> Self;
    /// Converts to `f64` for output and diagnostics.
    fn to_f64(self) -> f64;
    /// Machine epsilon of the type.
    fn eps() -> Self;
    /// Name of the type, `"f32"` or `"f64"`.
    const NAME: &'static str;
    /// `e^x` lane by lane for `x ≤ 0`, without a branch or a call, so that a loop over lanes
    /// compiles to vector instructions: see [`exp_nonpositive_f64`] (f64) and
    /// [`exp_nonpositive_f32`] (f32) for the method, the domain and the error.
    fn exp_lanes<const N: usize>(x: &[Self; N]) -> [Self; N];
}

impl Real for f64 {
    #[inline(always)]
    fn c(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn eps() -> Self {
        f64::EPSILON
    }
    const NAME: &'static str = "f64";
    #[inline(always)]
    fn exp_lanes<const N: usize>(x: &[f64; N]) -> [f64; N] {
        lanes(x, exp_nonpositive_f64)
    }
}

impl Real for f32 {
    #[inline(always)]
    fn c(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn eps() -> Self {
        f32::EPSILON
    }
    const NAME: &'static str = "f32";
    #[inline(always)]
    fn exp_lanes<const N: usize>(x: &[f32; N]) -> [f32; N] {
        lanes(x, exp_nonpositive_f32)
    }
}

/// `$body` with the constant `$lanes` bound to the batch size of the lane loops over
/// neighbours (density sums, gradients) in precision `$t`: 64 bytes of lanes, 8 for `f64` and
/// 16 for `f32`, so that a batch fills the same number of vector registers in both precisions
/// (four of 128 bits). Each register carries an independent evaluation of the `exp` polynomial,
/// whose Horner chain is bound by latency: with 8 `f32` lanes half as many chains would run
/// side by side.
macro_rules! with_batch_lanes {
    ($t:ty, |$lanes:ident| $body:expr) => {
        if std::mem::size_of::<$t>() == 4 {
            const $lanes: usize = 16;
            $body
        } else {
            const $lanes: usize = 8;
            $body
        }
    };
}
pub(crate) use with_batch_lanes;

/// `$avx2` where the CPU has AVX2 (on x86-64, detected at run time), else `$portable`: the
/// choice between a lane loop's copy compiled with `#[target_feature(enable = "avx2")]` and
/// its portable copy. `$avx2` is compiled on x86-64 only, so it may name functions that exist
/// there only.
macro_rules! avx2_or_portable {
    ($avx2:expr, $portable:expr $(,)?) => {{
        #[cfg(target_arch = "x86_64")]
        let chosen = if std::is_x86_feature_detected!("avx2") {
            $avx2
        } else {
            $portable
        };
        #[cfg(not(target_arch = "x86_64"))]
        let chosen = $portable;
        chosen
    }};
}
pub(crate) use avx2_or_portable;

/// `f` lane by lane, as a loop inlined into the caller (`<[T; N]>::map` is not always inlined,
/// which leaves a call per batch).
#[inline(always)]
pub(crate) fn lanes<T: Copy, U: Copy + Default, const N: usize>(
    x: &[T; N],
    f: impl Fn(T) -> U,
) -> [U; N] {
    let mut out = [U::default(); N];
    for k in 0..N {
        out[k] = f(x[k]);
    }
    out
}

/// `e^x` for `x ∈ [−708, 0]` (smaller `x` taken as −708; NaN gives NaN), within 2 ulp:
/// Cody–Waite reduction `x = k ln 2 + s`, `|s| ≤ ln 2 / 2`, with `k = round(x / ln 2)` by
/// adding and subtracting `1.5 · 2^52` and `ln 2 = L_hi + L_lo` (fdlibm's split: `k L_hi` is
/// exact for `|k| < 2^20`); `e^s` by its Taylor polynomial of degree 13 (truncation
/// `(ln 2/2)^14/14! < 5e-18`, below ε/40), by Horner's scheme; `2^k` from the exponent bits of
/// the integer left in the low bits of `x / ln 2 + 1.5 · 2^52` (normal for `k ≥ −1022`).
#[inline(always)]
pub fn exp_nonpositive_f64(x: f64) -> f64 {
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5 · 2^52
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    const C: [f64; 14] = {
        let mut c = [1.0; 14];
        let mut k = 1;
        while k < 14 {
            c[k] = c[k - 1] / k as f64;
            k += 1;
        }
        c
    };
    // A select, not `max`: NaN stays NaN.
    let x = if x < -708.0 { -708.0 } else { x };
    let t = x * std::f64::consts::LOG2_E + ROUND;
    let k = t - ROUND;
    let s = (x - k * LN2_HI) - k * LN2_LO;
    let mut p = C[13];
    for &c in C[..13].iter().rev() {
        p = p * s + c;
    }
    let bits = t.to_bits().wrapping_sub(ROUND.to_bits()).wrapping_add(1023) << 52;
    p * f64::from_bits(bits)
}

/// `e^x` for `x ∈ [−87, 0]` (smaller `x` taken as −87; NaN gives NaN), within 2 ulp: the
/// method of [`exp_nonpositive_f64`] with `1.5 · 2^23`, `ln 2 = L_hi + L_lo` (`L_hi` of 9 bits:
/// `k L_hi` is exact for `|k| < 2^15`) and the Taylor polynomial of degree 7 (truncation
/// `(ln 2/2)^8/8! < 5.3e-9`, below ε/20).
#[inline(always)]
pub fn exp_nonpositive_f32(x: f32) -> f32 {
    const ROUND: f32 = 12_582_912.0; // 1.5 · 2^23
    const LN2_HI: f32 = 0.693_359_4; // 355/512
    const LN2_LO: f32 = -2.121_944_4e-4;
    const C: [f32; 8] = [
        1.0,
        1.0,
        0.5,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
    ];
    // A select, not `max`: NaN stays NaN.
    let x = if x < -87.0 { -87.0 } else { x };
    let t = x * std::f32::consts::LOG2_E + ROUND;
    let k = t - ROUND;
    let s = (x - k * LN2_HI) - k * LN2_LO;
    let mut p = C[7];
    for &c in C[..7].iter().rev() {
        p = p * s + c;
    }
    let bits = t.to_bits().wrapping_sub(ROUND.to_bits()).wrapping_add(127) << 23;
    p * f32::from_bits(bits)
}

/// `c[0] + c[1] x + … + c[8] x⁸` by Estrin's scheme (a shorter dependency chain than Horner's).
/// For `f64` as `(p₀₃ + x⁴ p₄₇) + x⁸ c₈`; for `f32` with `c₈` folded into the top pair,
/// `p₀₃ + x⁴ (p₄₅ + x² (c₆ + x (c₇ + x c₈)))`, so that the highest power formed is x⁴: x⁸ is
/// subnormal in `f32` for `|x| < 2e-5`, x⁴ only for `|x| < 3e-10`, and the arguments of the
/// series of this crate (relative differences of pressures, differences of squared kernel
/// radii of order one) are zero or well above that (subnormal arithmetic is slow).
#[inline(always)]
pub(crate) fn poly9<T: Real>(x: T, c: &[T; 9]) -> T {
    let x2 = x * x;
    let x4 = x2 * x2;
    let p03 = (c[0] + c[1] * x) + x2 * (c[2] + c[3] * x);
    let p45 = c[4] + c[5] * x;
    if T::eps() > T::c(1e-10) {
        return p03 + x4 * (p45 + x2 * (c[6] + x * (c[7] + c[8] * x)));
    }
    (p03 + x4 * (p45 + x2 * (c[6] + c[7] * x))) + (x4 * x4) * c[8]
}

/// Pseudo-random numbers uniform in [0, 1) from a xorshift generator seeded with `seed`
/// (non-zero), for the unit tests' random batches.
#[cfg(test)]
pub(crate) fn uniform_draws(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}
