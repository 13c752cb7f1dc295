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
}

/// `c[0] + c[1] x + … + c[8] x⁸`. For `f64` by Estrin's scheme (a shorter dependency chain than
/// Horner's); for `f32` by Horner's, whose intermediates stay near the coefficients: the powers
/// `x⁴`, `x⁸` of Estrin's scheme are subnormal in `f32` for `|x| < 2e-5`, and subnormal
/// arithmetic is slow.
#[inline(always)]
pub(crate) fn poly9<T: Real>(x: T, c: &[T; 9]) -> T {
    if T::eps() > T::c(1e-10) {
        let mut acc = c[8];
        for k in (0..8).rev() {
            acc = acc * x + c[k];
        }
        return acc;
    }
    let x2 = x * x;
    let x4 = x2 * x2;
    let p01 = c[0] + c[1] * x;
    let p23 = c[2] + c[3] * x;
    let p45 = c[4] + c[5] * x;
    let p67 = c[6] + c[7] * x;
    let p03 = p01 + x2 * p23;
    let p47 = p45 + x2 * p67;
    (p03 + x4 * p47) + (x4 * x4) * c[8]
}
