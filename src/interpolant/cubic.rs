//! The cubic (Hermite) interpolant of I02.

use super::{DensityInterpolant, PairLine, PairVolumes, degenerate};
use crate::Real;

/// `V(s) = A s³ + B s² + C s + D`, the Hermite cubic matching `V` and `V'` at both particles
/// (`V(±Δs/2) = V_i, V_j`, `V'(±Δs/2) = V'_i, V'_j`):
///
/// ```text
/// A = −2(V_i − V_j)/Δs³ + (V'_i + V'_j)/Δs²,    B = (V'_i − V'_j)/(2Δs),
/// C = 3(V_i − V_j)/(2Δs) − (V'_i + V'_j)/4,     D = (V_i + V_j)/2 − (V'_i − V'_j)Δs/8.
/// ```
///
/// With the Gaussian moments `⟨s²⟩ = h²/4`, `⟨s⁴⟩ = 3h⁴/16`, `⟨s⁶⟩ = 15h⁶/64`:
///
/// ```text
/// V²(h)     = (15/64)h⁶A² + (3/16)h⁴(2AC + B²) + (1/4)h²(2BD + C²) + D²,
/// ⟨s V²⟩(h) = (15/32)h⁶AB + (3/8)h⁴(AD + BC) + (1/2)h²CD,        s* = ⟨s V²⟩/V².
/// ```
///
/// These are the formulas of the reference notes (re-derived and confirmed). They are
/// evaluated in the equivalent orthogonal form: with `w = σ² = h²/4` and the Hermite
/// polynomials `He₂ = s² − w`, `He₃ = s³ − 3ws` (orthogonal under `G`, norms
/// `⟨He₂²⟩ = 2w²`, `⟨He₃²⟩ = 6w³`),
///
/// ```text
/// V(s) = p + q s + B He₂(s) + A He₃(s),    p = D + wB,   q = C + 3wA,
/// V²(h)     = p² + w q² + 2w² B² + 6w³ A²                    (a sum of squares: always > 0),
/// ⟨s V²⟩(h) = 2w [p q + 2w B (q + 3wA)].
/// ```
///
/// `v2_i = V²(h_i)`, `v2_j = V²(h_j)`, `s_star = s*(h̄)`, `h̄ = (h_i + h_j)/2`.
///
/// **Safeguard.** A cubic through inconsistent slopes overshoots, and its `h⁶A²` term can
/// dominate `V²`. Public I02 codes therefore use the cubic only when `V'_i V'_j > 0` and
/// otherwise fall back to [`Linear`](super::Linear) (which this reproduces bit for bit). This is
/// the field [`fallback_to_linear`](Self::fallback_to_linear), on by default ([`Cubic::new`],
/// `Default`); [`Cubic::pure`] turns it off. For `Δs ≤ √ε h̄`, `A = B = C = 0` and
/// `D = (V_i + V_j)/2` (see the module docs).
///
/// **Close pairs.** The Gaussian moments extrapolate the cubic over the kernel (standard
/// deviation h/2 in s) from an interval of length Δs. With slopes that do not match the
/// secant g, `A = (V'_i + V'_j − 2g)/Δs²` and `B = (V'_i − V'_j)/(2Δs)` grow without bound as
/// Δs → 0, and the `h⁶A²` term of `V²` with them (as (h/Δs)⁴): two particles that come close
/// get an unbounded pair force. The field [`blend_close_pairs`](Self::blend_close_pairs) (on
/// in [`Cubic::new`], off in [`Cubic::pure`]) scales the cubic's departure from the linear
/// interpolant by `φ = min(1, (2Δs/h̄)²)`:
///
/// ```text
/// (A, B, C, D) = (φ A_c, φ B_c, g + φ (C_c − g), V̄ + φ (D_c − V̄)),
/// ```
///
/// which keeps `A h̄³` and `B h̄²` bounded by the slope mismatch times h̄ and is continuous in
/// Δs. Pairs at `Δs ≥ h̄/2` (every lattice neighbour at η ≤ 2) are unchanged. Exact for any
/// cubic `1/ρ` profile whose slopes are passed in, on pairs at `Δs ≥ h̄/2` (and, with the
/// sign safeguard, whose end slopes share a sign).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cubic {
    /// Use the linear interpolant when the slopes disagree in sign (`V'_i V'_j ≤ 0`) or one of
    /// them is round-off (|V'_k| Δs ≤ 10⁻⁶ (V_i + V_j)).
    pub fallback_to_linear: bool,
    /// Blend toward the linear interpolant for pairs closer than h̄/2 (see **Close pairs**).
    pub blend_close_pairs: bool,
}

impl Cubic {
    /// The cubic with both safeguards: the public-code sign rule (`fallback_to_linear`) and the
    /// close-pair blend (`blend_close_pairs`).
    pub const fn new() -> Self {
        Cubic {
            fallback_to_linear: true,
            blend_close_pairs: true,
        }
    }
    /// The cubic of I02 without safeguards.
    pub const fn pure() -> Self {
        Cubic {
            fallback_to_linear: false,
            blend_close_pairs: false,
        }
    }
}

impl Default for Cubic {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> DensityInterpolant<T> for Cubic {
    #[inline]
    fn name(&self) -> &'static str {
        match (self.fallback_to_linear, self.blend_close_pairs) {
            (true, true) => "cubic",
            (false, false) => "cubic (pure)",
            (true, false) => "cubic (sign safeguard only)",
            (false, true) => "cubic (close-pair blend only)",
        }
    }

    const NEEDS_SLOPES: bool = true;

    #[inline]
    fn volumes(&self, line: &PairLine<T>, h_i: T, h_j: T) -> PairVolumes<T> {
        let half = T::c(0.5);
        let h_bar = (h_i + h_j) * half;
        let mean = (line.v_i + line.v_j) * half;
        let unresolved = degenerate(line.r, h_bar);
        // Selects rather than branches: no mispredictions when slope signs vary pair to pair.
        let inv = if unresolved {
            T::zero()
        } else {
            T::one() / line.r
        };
        // Secant slope (the linear interpolant's C; 0 for an unresolved pair).
        let g = (line.v_i - line.v_j) * inv;
        // The safeguard compares signs of slopes that are significant: a slope whose change over
        // the pair is below 1e-6 of V is round-off (e.g. on a uniform lattice, where it would let
        // noise pick the interpolant); the same threshold in f32 and f64 keeps them consistent.
        let noise = T::c(1e-6) * (line.v_i + line.v_j);
        let significant = |dv: T| (dv * line.r).abs() > noise;
        let agree =
            line.dv_i * line.dv_j > T::zero() && significant(line.dv_i) && significant(line.dv_j);
        let cubic = !unresolved && (!self.fallback_to_linear || agree);
        let sum = line.dv_i + line.dv_j;
        let diff = line.dv_i - line.dv_j;
        let zero = T::zero();
        // A = (V'_i + V'_j − 2g)/Δs², written with slopes so that nothing like Δs³ can underflow.
        let a = if cubic {
            (sum - g - g) * inv * inv
        } else {
            zero
        };
        let b = if cubic { diff * inv * half } else { zero };
        let c = if cubic {
            T::c(1.5) * g - T::c(0.25) * sum
        } else {
            g
        };
        let d = if cubic {
            mean - T::c(0.125) * diff * line.r
        } else {
            mean
        };
        // φ < 1 only below h̄/2; at φ = 1 the coefficients are the cubic's, bit for bit.
        let t = (line.r + line.r) / h_bar;
        let (a, b, c, d) = if cubic && self.blend_close_pairs && t < T::one() {
            let phi = t * t;
            (phi * a, phi * b, g + phi * (c - g), mean + phi * (d - mean))
        } else {
            (a, b, c, d)
        };

        let v2_i = cubic_v2(a, b, c, d, h_i);
        let v2_j = cubic_v2(a, b, c, d, h_j);
        let w = h_bar * h_bar * T::c(0.25);
        let p = d + w * b;
        let q = c + T::c(3.0) * w * a;
        let v2_bar = p * p + w * (q * q + w * (T::c(2.0) * b * b + T::c(6.0) * w * a * a));
        let num = T::c(2.0) * w * (p * q + T::c(2.0) * w * b * (q + T::c(3.0) * w * a));
        PairVolumes {
            v2_i,
            v2_j,
            s_star: num / v2_bar,
        }
    }
}

/// `V²(h) = p² + w q² + 2w²B² + 6w³A²`, `w = h²/4`, `p = D + wB`, `q = C + 3wA`.
#[inline(always)]
fn cubic_v2<T: Real>(a: T, b: T, c: T, d: T, h: T) -> T {
    let w = h * h * T::c(0.25);
    let p = d + w * b;
    let q = c + T::c(3.0) * w * a;
    p * p + w * (q * q + w * (T::c(2.0) * b * b + T::c(6.0) * w * a * a))
}
