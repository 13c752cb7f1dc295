//! Density interpolants for the effective volumes of Godunov SPH (I02).
//!
//! # What is computed
//!
//! The I02 momentum equation (CIN10 Eq. 17) for a pair (i, j) needs the integral of
//! `P/ρ²` over the product of the two particles' kernels. With the Gaussian kernel
//! `W(x, h) ∝ exp(−|x|²/h²)` the product factorises exactly,
//!
//! ```text
//! W(x − x_i, h) W(x − x_j, h) = W(x_ij, √2 h) · W(x − x̄_ij, h/√2),     x̄_ij = (x_i + x_j)/2,
//! ```
//!
//! and `W(·, h/√2)` is a normalised Gaussian whose one-dimensional marginal has variance
//! `σ² = h²/4`. Modelling `V = 1/ρ` as a function of the coordinate `s` along the pair line only,
//! the transverse integrals give 1 and what remains is
//!
//! ```text
//! V²_ij(h) = ∫ V(s)² G(s; h) ds,        G(s; h) = exp(−s²/(2σ²)) / (√(2π) σ),   σ² = h²/4,
//! s*_ij    = ⟨s V²⟩ / ⟨V²⟩               (the point where the pair's Riemann problem sits).
//! ```
//!
//! Coordinates: `e_ij = (x_i − x_j)/r`, origin at the pair midpoint, `j` at
//! `s = −r/2`, `i` at `s = +r/2`; `s*` is measured from the midpoint towards `i`.
//! The Gaussian moments used throughout are `⟨s²⟩ = σ² = h²/4`, `⟨s⁴⟩ = 3σ⁴ = 3h⁴/16`,
//! `⟨s⁶⟩ = 15σ⁶ = 15h⁶/64` (odd moments vanish).
//!
//! The scheme then uses
//! `dv_i/dt = −Σ_j m_j P*_ij [V²_ij(h_i) ∇_i W(x_ij, √2 h_i) + V²_ij(h_j) ∇_i W(x_ij, √2 h_j)]`.
//!
//! # Interpolants
//!
//! | type | profile `V(s)` | `V²(h)` | `s*` | slopes |
//! |---|---|---|---|---|
//! | [`Point`]  | particle values (CW03) | `V_i²`, `V_j²` | 0 | no |
//! | [`Linear`] | `C s + D` through `V_j`, `V_i` | `D² + C²h²/4` | `(h̄²/2) C D / V²(h̄)` | no |
//! | [`Cubic`]  | Hermite cubic through `V`, `V'` at both ends | see [`Cubic`] | see [`Cubic`] | yes |
//!
//! All reproduce a uniform density exactly (`V² = 1/ρ²`, `s* = 0`); `Linear` is exact for a
//! linear `1/ρ` profile and `Cubic` for a cubic one.
//!
//! # Variable smoothing lengths, and why pair forces stay antisymmetric
//!
//! The profile `V(s)` depends only on the pair (its values and slopes at the two particles),
//! never on `h`. The returned volumes are `v2_i = V²_ij(h_i)` (paired by the scheme with
//! `∇W(x_ij, √2 h_i)`) and `v2_j = V²_ij(h_j)` (paired with `∇W(x_ij, √2 h_j)`); `s_star` is
//! evaluated at the symmetric `h̄ = (h_i + h_j)/2`.
//!
//! Swapping the roles of i and j mirrors the line (`s → −s`): `V(s) → V(−s)`, which flips the
//! odd coefficients of the profile and leaves the even ones. Hence `V²(h)` (an even moment) is
//! unchanged *as a function of h* and `s*` (an odd moment) is negated, provided it is taken at an
//! h that is itself symmetric in (i, j), which `h̄` is. Consequently
//! - j computes the same two volumes `{V²(h_i), V²(h_j)}`, each multiplied by the same kernel
//!   gradient with the opposite sign (`∇_j W(x_ji) = −∇_i W(x_ij)`);
//! - j places its Riemann problem at the same physical point (`s*_ji = −s*_ij` in the mirrored
//!   coordinate), so the reconstructed left/right states are swapped and `P*` is identical.
//!
//! So the pair force is equal and opposite, `m_i a_i^(j) + m_j a_j^(i) = 0`, and total momentum
//! is conserved to round-off. In this implementation the mirror symmetry is exact in floating
//! point (every coefficient is formed from sums and differences that are exactly negated or
//! exactly unchanged by the swap), which the tests check bit for bit.
//!
//! # Degenerate separations
//!
//! When `r ≤ √ε · h̄` (ε the machine epsilon of `T`, so `1.5e-8 h̄` in f64 and `3.5e-4 h̄` in f32)
//! the slopes of the profile are not resolvable: the pair is treated as one point with
//! `V = (V_i + V_j)/2` (`C = 0`, and for the cubic `A = B = C = 0`), so `V² = V̄²`, `s* = 0`.
//! There is no continuous limit to match: for `ρ_i ≠ ρ_j` the linear `V²` grows like `1/r²`
//! as `r → 0`. The threshold only guarantees finite results; the scheme skips `r = 0` pairs.
//!
//! # Preconditions and remarks
//!
//! - `v_i, v_j > 0` and finite, `h_i, h_j > 0`, `r ≥ 0`. Then every result is finite and
//!   `V² > 0` (it is computed as a sum of squares, see [`Cubic`]).
//! - `s*` is *not* confined to the segment `[−r/2, r/2]`: for [`Linear`], `|s*| ≤ h̄/2`, which
//!   exceeds `r/2` for close neighbours; for [`Cubic`] it is unbounded in principle. The sign
//!   points towards the particle of larger specific volume (lower density). Clamping the
//!   reconstruction point is the scheme's decision ([`crate::scheme::Gsph`]), not the interpolant's.

mod cubic;
mod linear;
mod point;

pub use cubic::Cubic;
pub use linear::Linear;
pub use point::Point;

use crate::Real;

/// What a density interpolant sees of a pair on its line.
///
/// `s` runs along `e_ij = (x_i − x_j)/r` from the midpoint: `j` at `s = −r/2`, `i` at `s = +r/2`.
#[derive(Clone, Copy, Debug)]
pub struct PairLine<T> {
    /// Specific volume of i: `1/ρ_i`.
    pub v_i: T,
    /// Specific volume of j: `1/ρ_j`.
    pub v_j: T,
    /// Slope of `1/ρ` along `e_ij` at i: `−(∇ρ_i·e_ij)/ρ_i²`.
    pub dv_i: T,
    /// Slope of `1/ρ` along `e_ij` at j: `−(∇ρ_j·e_ij)/ρ_j²`.
    pub dv_j: T,
    /// Separation `Δs = |x_i − x_j|` (may be 0).
    pub r: T,
}

impl<T: Real> PairLine<T> {
    /// The same pair seen from j: values swapped, slopes swapped and negated (the line is
    /// mirrored, `e_ji = −e_ij`), same separation.
    #[inline]
    pub fn swapped(&self) -> Self {
        PairLine {
            v_i: self.v_j,
            v_j: self.v_i,
            dv_i: -self.dv_j,
            dv_j: -self.dv_i,
            r: self.r,
        }
    }
}

/// Effective volumes of a pair, and where its Riemann problem sits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairVolumes<T> {
    /// `V²_ij(h_i)`, to be multiplied by `∇_i W(x_ij, √2 h_i)`.
    pub v2_i: T,
    /// `V²_ij(h_j)`, to be multiplied by `∇_i W(x_ij, √2 h_j)`.
    pub v2_j: T,
    /// `s*_ij` at `h̄ = (h_i + h_j)/2`, measured from the pair midpoint towards i.
    pub s_star: T,
}

/// A model of `V = 1/ρ` along the pair line, and the Gaussian moments of its square.
pub trait DensityInterpolant<T: Real>: Copy + Send + Sync + 'static {
    /// Short name for output and benches.
    fn name(&self) -> &'static str;
    /// Whether this interpolant uses the slopes dv_i, dv_j (so the scheme must compute density
    /// gradients).
    const NEEDS_SLOPES: bool;
    /// `V²_ij(h_i)`, `V²_ij(h_j)` and `s*_ij(h̄)` for one pair.
    fn volumes(&self, line: &PairLine<T>, h_i: T, h_j: T) -> PairVolumes<T>;
}

/// Whether the separation is too small (relative to `h̄`) to resolve slopes.
#[inline(always)]
pub(crate) fn degenerate<T: Real>(r: T, h_bar: T) -> bool {
    r <= T::eps().sqrt() * h_bar
}
