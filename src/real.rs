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
