//! Scheme variants of the figures, as [`SchemeSpec`] names (see [`gsph::select`] for the
//! grammar). Besides the library's defaults (`sph`, `cw03/exact`, `gsph1/exact/linear`, ...)
//! the figures use three variants that separate causes:
//!
//! - [`SPH_EQ10`] `sph/eta=1.2/gradh=off`: standard SPH in the literal form of the paper's
//!   Eq. 10 (no grad-h terms, pressure terms with the mean kernel W̄), M4, η = 1.2 in every
//!   dimension ([`gsph::StandardSph::eq10`]). The library's `sph` has grad-h terms.
//! - [`CW03_GAUSS`] `cw03/exact/kernel=gaussian/eta=1.5`: the simplest GSPH (CW03 momentum form,
//!   exact Riemann solver) with the **Gaussian kernel of the I02 GSPH families** at η = 1.5. A
//!   diagnostic of the kernel dependence: the library's `cw03` family uses standard SPH's M4
//!   kernel and η (1.2 in 2-D, 2.0 in 1-D), as "the same momentum equation of the standard SPH,
//!   but \[with\] an RPS instead of the artificial viscosity" (CIN10 §3.3) suggests.
//! - [`SPH_GAUSS`] `sph/kernel=gaussian/eta=1.5`: standard SPH with the Gaussian kernel and
//!   η = 1.5 (the GSPH kernel), the same diagnostic for standard SPH.

use gsph::select::{SchemeSpec, SpecError};

use crate::error::{Error, Result};

/// Standard SPH in the form of the paper's Eq. 10 (no grad-h terms), M4, η = 1.2.
pub const SPH_EQ10: &str = "sph/eta=1.2/gradh=off";
/// CW03 with the Gaussian kernel of I02 GSPH, η = 1.5.
pub const CW03_GAUSS: &str = "cw03/exact/kernel=gaussian/eta=1.5";
/// Standard SPH with the Gaussian kernel, η = 1.5.
pub const SPH_GAUSS: &str = "sph/kernel=gaussian/eta=1.5";

/// The spec of a scheme name (an [`Error::Scheme`] naming the fault if it does not parse).
pub fn parse(name: &str) -> Result<SchemeSpec> {
    name.parse()
        .map_err(|e: SpecError| Error::Scheme(format!("'{name}': {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The variants are written in canonical form, so that they equal the names the figures
    /// compare with (the `Display` of their parsed spec).
    #[test]
    fn variants_are_canonical() {
        for name in [SPH_EQ10, CW03_GAUSS, SPH_GAUSS] {
            let spec: SchemeSpec = name.parse().unwrap();
            assert_eq!(spec.to_string(), name);
        }
    }
}
