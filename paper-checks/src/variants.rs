//! Scheme variants of the figures: the library's scheme specs (`sph`, `cw03/exact`,
//! `gsph1/exact/linear`, ...) plus a few variants built here to separate causes:
//!
//! - `sph-eq10`: standard SPH in the literal form of the paper's Eq. 10 (no grad-h terms,
//!   pressure terms with the mean kernel W̄), M4, η = 1.2 ([`StandardSph::eq10`]). The
//!   library's `sph` spec has grad-h terms by default.
//! - `cw03-gauss`: the simplest GSPH (CW03 momentum form, exact Riemann solver) with the
//!   **Gaussian kernel of the I02 GSPH families** at η = 1.5. A diagnostic of the kernel
//!   dependence: the library's `cw03` family uses standard SPH's M4 kernel and η (1.2 in 2-D,
//!   2.0 in 1-D), as "the same momentum equation of the standard SPH, but [with] an RPS instead
//!   of the artificial viscosity" (CIN10 §3.3) suggests.
//! - `sph-gauss`: standard SPH with the Gaussian kernel and η = 1.5 (the GSPH kernel), the
//!   same diagnostic for standard SPH.
//! - `gsph1-cubictol`: I02 GSPH, first order, with the library's cubic interpolant whose
//!   slopes are first set to zero when they are at round-off level
//!   (|V'| < 1e-8 (V_i + V_j)/Δs). A diagnostic of the library's `V'_i V'_j > 0` switch, which
//!   otherwise decides between cubic and linear on the sign of round-off noise (see Fig. 1).

use gsph::interpolant::{Cubic, DensityInterpolant, PairLine, PairVolumes};
use gsph::kernel::{CubicSpline, Gaussian};
use gsph::riemann::Exact;
use gsph::select::{SchemeSpec, SchemeVisitor};
use gsph::{Gsph, Order, Real, StandardSph};

/// The cubic interpolant with round-off-level slopes zeroed (a diagnostic, see module docs).
#[derive(Clone, Copy, Debug, Default)]
pub struct CubicTol;

impl<T: Real> DensityInterpolant<T> for CubicTol {
    fn name(&self) -> &'static str {
        "cubic-tol"
    }
    const NEEDS_SLOPES: bool = true;
    fn volumes(&self, line: &PairLine<T>, h_i: T, h_j: T) -> PairVolumes<T> {
        let mut l = *line;
        if l.r > T::zero() {
            let tol = T::c(1e-8) * (l.v_i + l.v_j) / l.r;
            if l.dv_i.abs() < tol {
                l.dv_i = T::zero();
            }
            if l.dv_j.abs() < tol {
                l.dv_j = T::zero();
            }
        }
        Cubic::default().volumes(&l, h_i, h_j)
    }
}

/// Builds the named scheme and hands it to `visitor`: a [`SchemeSpec`] string or one of the
/// variants of the module docs.
pub fn visit<T: Real, const D: usize, V: SchemeVisitor<T, D>>(
    name: &str,
    visitor: V,
) -> Result<V::Output, String> {
    Ok(match name {
        "sph-eq10" => visitor.visit(StandardSph::eq10(CubicSpline, 1.2), 1.2),
        "cw03-gauss" => visitor.visit(Gsph::cw03(Gaussian, Exact::default(), 1.5), 1.5),
        "sph-gauss" => visitor.visit(StandardSph::new(Gaussian, 1.5), 1.5),
        "gsph1-cubictol" => visitor.visit(
            Gsph::i02(Gaussian, CubicTol, Exact::default(), Order::First, 1.5),
            1.5,
        ),
        s => {
            let spec: SchemeSpec = s.parse().map_err(|e| format!("{e}"))?;
            spec.visit::<T, D, _>(visitor)
        }
    })
}

/// A short label: `gsph1/exact/linear` → `gsph1-linear`, `cw03/exact` → `cw03`, `sph` → `sph`;
/// the variants keep their names.
pub fn short(name: &str) -> String {
    let parts: Vec<&str> = name.split('/').collect();
    match parts[0] {
        "gsph1" | "gsph2" if parts.len() >= 3 => format!("{}-{}", parts[0], parts[2]),
        "gsph1" | "gsph2" => format!("{}-linear", parts[0]),
        p => p.to_string(),
    }
}
