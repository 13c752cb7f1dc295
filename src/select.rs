//! Run-time choice of a scheme for command lines and scripts, dispatched once to fully
//! monomorphised code (no dynamic dispatch inside a step).
//!
//! ```
//! use gsph::select::{SchemeSpec, SchemeVisitor};
//! use gsph::ForceScheme;
//! struct Name;
//! impl SchemeVisitor<f64, 2> for Name {
//!     type Output = String;
//!     fn visit<S: ForceScheme<f64, 2>>(self, scheme: S, _eta: f64) -> String { scheme.name() }
//! }
//! let spec: SchemeSpec = "gsph2".parse().unwrap();
//! assert_eq!(spec.visit::<f64, 2, _>(Name), "gsph2/exact/linear/minmod");
//! ```

use std::fmt;
use std::str::FromStr;

use crate::interpolant::{Cubic, Linear};
use crate::kernel::{CubicSpline, Gaussian};
use crate::real::Real;
use crate::riemann::{Acoustic, Exact, Hllc, VanLeer};
use crate::scheme::{ForceScheme, Gsph, Order, StandardSph};

/// Scheme family.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Standard SPH (M4 kernel, grad-h terms, Monaghan viscosity, KDK leapfrog).
    Sph,
    /// Simplest GSPH of Cha & Whitworth (2003): standard SPH's momentum equation and kernel (M4,
    /// standard SPH's η) with P* from the Riemann solver in place of pressures and viscosity.
    Cw03,
    /// I02 GSPH, first order (Gaussian, η = 1.5).
    Gsph1,
    /// I02 GSPH, second order (Gaussian, η = 1.5, minmod limiter).
    Gsph2,
}

/// Riemann solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolverKind {
    Exact,
    VanLeer,
    Hllc,
    Acoustic,
}

/// Density interpolant of I02 GSPH.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InterpKind {
    Linear,
    Cubic,
}

/// A complete scheme choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SchemeSpec {
    pub family: Family,
    pub solver: SolverKind,
    pub interp: InterpKind,
}

impl Default for SchemeSpec {
    fn default() -> Self {
        Self {
            family: Family::Gsph2,
            solver: SolverKind::Exact,
            interp: InterpKind::Linear,
        }
    }
}

/// What to do with the chosen scheme: called once with the concrete type.
pub trait SchemeVisitor<T: Real, const D: usize> {
    type Output;
    /// `eta` is the scheme's h/Δx factor (η in h = η (m/ρ)^{1/D}).
    fn visit<S: ForceScheme<T, D>>(self, scheme: S, eta: f64) -> Self::Output;
}

/// A bad command-line value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError(pub String);

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ParseError {}

impl FromStr for Family {
    type Err = ParseError;
    fn from_str(s: &str) -> Result<Self, ParseError> {
        match s {
            "sph" => Ok(Family::Sph),
            "cw03" => Ok(Family::Cw03),
            "gsph1" => Ok(Family::Gsph1),
            "gsph2" => Ok(Family::Gsph2),
            _ => Err(ParseError(format!(
                "unknown scheme '{s}' (expected sph, cw03, gsph1 or gsph2)"
            ))),
        }
    }
}

impl FromStr for SolverKind {
    type Err = ParseError;
    fn from_str(s: &str) -> Result<Self, ParseError> {
        match s {
            "exact" => Ok(SolverKind::Exact),
            "vanleer" => Ok(SolverKind::VanLeer),
            "hllc" => Ok(SolverKind::Hllc),
            "acoustic" => Ok(SolverKind::Acoustic),
            _ => Err(ParseError(format!(
                "unknown solver '{s}' (expected exact, vanleer, hllc or acoustic)"
            ))),
        }
    }
}

impl FromStr for InterpKind {
    type Err = ParseError;
    fn from_str(s: &str) -> Result<Self, ParseError> {
        match s {
            "linear" => Ok(InterpKind::Linear),
            "cubic" => Ok(InterpKind::Cubic),
            _ => Err(ParseError(format!(
                "unknown interpolant '{s}' (expected linear or cubic)"
            ))),
        }
    }
}

impl FromStr for SchemeSpec {
    type Err = ParseError;
    /// `family[/solver[/interp]]`, e.g. `gsph2/hllc/cubic`.
    fn from_str(s: &str) -> Result<Self, ParseError> {
        let mut parts = s.split('/');
        let mut spec = SchemeSpec {
            family: parts.next().unwrap_or("").parse()?,
            ..Default::default()
        };
        if let Some(p) = parts.next() {
            spec.solver = p.parse()?;
        }
        if let Some(p) = parts.next() {
            spec.interp = p.parse()?;
        }
        if parts.next().is_some() {
            return Err(ParseError(format!("too many parts in scheme '{s}'")));
        }
        Ok(spec)
    }
}

impl Family {
    pub fn as_str(&self) -> &'static str {
        match self {
            Family::Sph => "sph",
            Family::Cw03 => "cw03",
            Family::Gsph1 => "gsph1",
            Family::Gsph2 => "gsph2",
        }
    }
    /// The default η (h = η (m/ρ)^{1/D}) of the family's kernel in `dim` dimensions. Standard
    /// SPH uses M4 with η = 1.2 in 2-D and 3-D, and η = 2 in 1-D, where the M4 lattice sum is
    /// exact: at η = 1.2 a 1-D lattice has a density bias of 1.8e-3 (the E0 error), which floors
    /// the Sod L1 error near 1.4e-3. CW03 shares standard SPH's kernel and η (its momentum
    /// equation is standard SPH's). The Gaussian families use η = 1.5 (h = 1.5 Δx).
    pub fn eta(&self, dim: usize) -> f64 {
        match (self, dim) {
            (Family::Sph | Family::Cw03, 1) => 2.0,
            (Family::Sph | Family::Cw03, _) => 1.2,
            _ => 1.5,
        }
    }
}

impl SolverKind {
    pub fn as_str(&self) -> &'static str {
        match self {
            SolverKind::Exact => "exact",
            SolverKind::VanLeer => "vanleer",
            SolverKind::Hllc => "hllc",
            SolverKind::Acoustic => "acoustic",
        }
    }
}

impl InterpKind {
    pub fn as_str(&self) -> &'static str {
        match self {
            InterpKind::Linear => "linear",
            InterpKind::Cubic => "cubic",
        }
    }
}

macro_rules! with_solver {
    ($kind:expr, |$s:ident| $body:expr) => {
        match $kind {
            SolverKind::Exact => {
                let $s = Exact::default();
                $body
            }
            SolverKind::VanLeer => {
                let $s = VanLeer::default();
                $body
            }
            SolverKind::Hllc => {
                let $s = Hllc;
                $body
            }
            SolverKind::Acoustic => {
                let $s = Acoustic;
                $body
            }
        }
    };
}

impl SchemeSpec {
    /// Builds the chosen scheme (with the family's defaults) and hands it to `visitor`.
    pub fn visit<T: Real, const D: usize, V: SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output {
        let eta = self.family.eta(D);
        match self.family {
            Family::Sph => visitor.visit(StandardSph::new(CubicSpline, eta), eta),
            Family::Cw03 => with_solver!(self.solver, |s| visitor
                .visit(Gsph::cw03(CubicSpline, s, eta), eta)),
            Family::Gsph1 | Family::Gsph2 => {
                let order = if self.family == Family::Gsph1 {
                    Order::First
                } else {
                    Order::Second
                };
                match self.interp {
                    InterpKind::Linear => with_solver!(self.solver, |s| visitor
                        .visit(Gsph::i02(Gaussian, Linear, s, order, eta), eta)),
                    InterpKind::Cubic => with_solver!(self.solver, |s| visitor
                        .visit(Gsph::i02(Gaussian, Cubic::default(), s, order, eta), eta)),
                }
            }
        }
    }

    /// A label such as `gsph2/exact/linear`, `cw03/hllc` or `sph`.
    pub fn label(&self) -> String {
        match self.family {
            Family::Sph => "sph".into(),
            Family::Cw03 => format!("cw03/{}", self.solver.as_str()),
            _ => format!(
                "{}/{}/{}",
                self.family.as_str(),
                self.solver.as_str(),
                self.interp.as_str()
            ),
        }
    }
}
