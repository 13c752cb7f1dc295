//! Run-time choice of a scheme by name: the one way to name and build a scheme of this crate,
//! dispatched once to fully monomorphised code (no dynamic dispatch inside a step).
//!
//! # Grammar
//!
//! ```text
//! spec    = family { "/" part }
//! family  = "sph" | "cw03" | "gsph1" | "gsph2"
//! part    = value | key "=" value        (positional values first, then options)
//! ```
//!
//! The positional values of a family, in order (any trailing ones may be left out and take
//! their defaults):
//!
//! | family  | positional values                      | options                         |
//! |---------|----------------------------------------|---------------------------------|
//! | `sph`   | none                                   | `kernel`, `eta`, `courant`, `gradh`, `balsara` |
//! | `cw03`  | solver                                 | `kernel`, `eta`, `courant`      |
//! | `gsph1` | solver / interpolant                   | `eta`, `courant`, `sigma`       |
//! | `gsph2` | solver / interpolant / limiter         | `eta`, `courant`, `sigma`       |
//!
//! - solver: `exact` (default), `vanleer`, `hllc`, `acoustic`, `adaptive` ([`crate::riemann`]);
//! - interpolant: `linear` (default), `cubic`, `point` ([`crate::interpolant`]);
//! - limiter: `minmod` (default), `mc`, `vanleer`, `unlimited` ([`crate::limiter`]);
//! - `kernel=m4|wendland-c2|wendland-c4|gaussian` ([`crate::kernel`]; default `m4`);
//! - `eta=<number>`: η in h = η (m/ρ)^{1/D}, finite and positive (default [`Family::eta`]);
//! - `courant=<number>`: the Courant number C of Δt = C h / v_sig ([`crate::scheme::courant_step`]),
//!   finite and positive (default [`COURANT`]);
//! - `sigma=1|sqrt2`: the force-kernel scale σ of [`Gsph::kernel_scale`] (default `sqrt2`);
//! - `gradh=on|off`: the grad-h terms of [`StandardSph::grad_h`] (default `on`);
//! - `balsara=on|off`: the Balsara switch of [`crate::scheme::Viscosity`] (default `off`).
//!
//! Only what means something for the family is accepted: `sph/hllc` (standard SPH has no
//! Riemann solver), `gsph1/exact/linear/minmod` (first order has no limiter) and
//! `gsph2/kernel=m4` are errors. I02 GSPH takes no kernel option: its density interpolants
//! (V²_ij, s*) and σ = √2 are derived for the Gaussian kernel, the product of two Gaussians
//! being a Gaussian. `gsph1/<solver>/point/sigma=1` is the simplest GSPH and is spelled
//! `cw03/<solver>/kernel=gaussian/eta=1.5`.
//!
//! # Canonical form
//!
//! [`SchemeSpec`]'s `Display` writes the family, every positional value of the family, then the
//! options that differ from their defaults in the order `kernel`, `eta`, `courant`, `sigma`,
//! `gradh`, `balsara`: `sph`, `cw03/exact`, `gsph1/exact/linear`, `gsph2/exact/linear/minmod`,
//! `sph/eta=1.2/gradh=off`, `cw03/hllc/kernel=gaussian/eta=1.5`. Parsing the canonical form
//! gives the spec back, and parsing any accepted spelling then writing it gives the canonical
//! form. [`ForceScheme::name`] of a scheme built here is the canonical form of
//! [`SchemeSpec::in_dim`] (the default η of the dimension is not written).
//!
//! ```
//! use gsph::select::{SchemeSpec, SchemeVisitor};
//! use gsph::ForceScheme;
//! struct Name;
//! impl SchemeVisitor<f64, 2> for Name {
//!     type Output = (String, f64);
//!     fn visit<S: ForceScheme<f64, 2>>(self, scheme: S) -> (String, f64) {
//!         (scheme.name(), scheme.eta())
//!     }
//! }
//! let spec: SchemeSpec = "gsph2".parse().unwrap();
//! assert_eq!(spec.to_string(), "gsph2/exact/linear/minmod");
//! assert_eq!(spec.visit::<f64, 2, _>(Name), ("gsph2/exact/linear/minmod".to_string(), 1.5));
//! let eq10: SchemeSpec = "sph/gradh=off/eta=1.2".parse().unwrap();
//! assert_eq!(eq10.to_string(), "sph/eta=1.2/gradh=off");
//! assert!("sph/hllc".parse::<SchemeSpec>().is_err());
//! ```

use std::any::Any;
use std::fmt;
use std::str::FromStr;

use crate::domain::Domain;
use crate::eos::IdealGas;
use crate::error::Error;
use crate::integrate::{DynSimulation, RunConfig, Simulation, State};
use crate::interpolant::{Cubic, DensityInterpolant, Linear, Point};
use crate::kernel::{CubicSpline, Gaussian, Kernel, WendlandC2, WendlandC4};
use crate::limiter::{Limiter, Mc, Minmod, Unlimited, VanLeerLimiter};
use crate::real::Real;
use crate::riemann::{Acoustic, Adaptive, Exact, Hllc, RiemannSolver, VanLeer};
use crate::scene::Scene;
pub use crate::scheme::COURANT;
use crate::scheme::{ForceScheme, Gsph, Order, StandardSph};

/// Scheme family.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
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

/// Smoothing kernel ([`crate::kernel`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum KernelKind {
    /// [`CubicSpline`], the M4 B-spline.
    M4,
    /// [`WendlandC2`].
    WendlandC2,
    /// [`WendlandC4`].
    WendlandC4,
    /// [`Gaussian`].
    Gaussian,
}

/// Riemann solver ([`crate::riemann`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SolverKind {
    /// [`Exact`] with its default tolerances.
    Exact,
    /// [`VanLeer`] (two-shock) with its default tolerances.
    VanLeer,
    /// [`Hllc`].
    Hllc,
    /// [`Acoustic`].
    Acoustic,
    /// [`Adaptive`] with its default switching ratio and tolerances.
    Adaptive,
}

/// Density interpolant of I02 GSPH ([`crate::interpolant`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum InterpKind {
    /// [`Point`]: V² = 1/ρ², s* = 0.
    Point,
    /// [`Linear`].
    Linear,
    /// [`Cubic::new`], with the linear fallback for slopes that disagree.
    Cubic,
}

/// Slope limiter of second-order I02 GSPH ([`crate::limiter`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LimiterKind {
    /// [`Minmod`].
    Minmod,
    /// [`Mc`].
    Mc,
    /// [`VanLeerLimiter`].
    VanLeer,
    /// [`Unlimited`].
    Unlimited,
}

/// Force-kernel scale σ of I02 GSPH ([`Gsph::kernel_scale`]): the force uses ∇W(r, σh).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum KernelScale {
    /// σ = 1 (CW03).
    One,
    /// σ = √2 (I02: the product of two Gaussians of width h is a Gaussian of width √2 h).
    Sqrt2,
}

/// The floating-point type of a run chosen at run time: [`SchemeSpec::simulation`] is generic
/// over it, and a program picks `f32` or `f64` by this name (`"f32"`, `"f64"`, as
/// [`crate::Real::NAME`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Precision {
    F32,
    F64,
}

/// Order of I02 GSPH, with the limiter of the second-order reconstruction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GsphOrder {
    /// First order: the particle values are the Riemann states.
    First,
    /// Second order: limited, time-centred reconstruction at s*.
    Second(LimiterKind),
}

/// Standard SPH ([`StandardSph`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphSpec {
    pub kernel: KernelKind,
    /// η; `None` is [`Family::eta`] of the dimension.
    pub eta: Option<f64>,
    /// Courant number; `None` is [`COURANT`].
    pub courant: Option<f64>,
    /// Grad-h terms ([`StandardSph::grad_h`]); off is the paper's Eq. 10.
    pub grad_h: bool,
    /// Balsara switch on the viscosity.
    pub balsara: bool,
}

/// The simplest GSPH of CW03 ([`Gsph::cw03`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cw03Spec {
    pub solver: SolverKind,
    pub kernel: KernelKind,
    /// η; `None` is [`Family::eta`] of the dimension.
    pub eta: Option<f64>,
    /// Courant number; `None` is [`COURANT`].
    pub courant: Option<f64>,
}

/// I02 GSPH ([`Gsph::i02`], Gaussian kernel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GsphSpec {
    pub order: GsphOrder,
    pub solver: SolverKind,
    pub interp: InterpKind,
    /// η; `None` is [`Family::eta`] (1.5).
    pub eta: Option<f64>,
    /// Courant number; `None` is [`COURANT`].
    pub courant: Option<f64>,
    pub sigma: KernelScale,
}

/// A complete scheme choice: what a name such as `gsph2/hllc/cubic` means. See the
/// [module documentation](self) for the grammar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SchemeSpec {
    Sph(SphSpec),
    Cw03(Cw03Spec),
    Gsph(GsphSpec),
}

impl Default for SchemeSpec {
    /// `gsph2/exact/linear/minmod`.
    fn default() -> Self {
        Self::of(Family::Gsph2)
    }
}

/// What to do with the chosen scheme: called once with the concrete type. The scheme knows its
/// η ([`ForceScheme::eta`]). Every scheme built here owns its parts (`'static`), so it can be
/// boxed.
pub trait SchemeVisitor<T: Real, const D: usize> {
    type Output;
    fn visit<S: ForceScheme<T, D> + 'static>(self, scheme: S) -> Self::Output;
}

/// A scheme name that does not parse, or a spec that names no scheme.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SpecError {
    /// The family (the part before the first `/`) is not one of sph, cw03, gsph1, gsph2.
    UnknownFamily { found: String },
    /// A part between two `/` (or after the last one) is empty.
    EmptyPart { spec: String },
    /// A value that is not one of those of its place (`what`: "Riemann solver", "kernel", ...).
    UnknownValue {
        what: &'static str,
        found: String,
        expected: &'static str,
    },
    /// A positional value beyond those of the family (`what`: what it would have been, e.g.
    /// "Riemann solver").
    ExtraPart {
        family: Family,
        what: &'static str,
        found: String,
    },
    /// A positional value after a `key=value` option.
    ValueAfterOption { found: String },
    /// A `key=value` option that no family has.
    UnknownOption { key: String },
    /// An option that this family does not take.
    OptionNotForFamily { family: Family, key: &'static str },
    /// An option given more than once.
    RepeatedOption { key: &'static str },
    /// η not a finite positive number.
    BadEta { found: String },
    /// The Courant number not a finite positive number.
    BadCourant { found: String },
    /// `gsph1` with the point interpolant and σ = 1 is the simplest GSPH; `cw03` is its name.
    IsCw03 { cw03: String },
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SpecError::UnknownFamily { found } => write!(
                f,
                "unknown scheme family '{found}' (expected sph, cw03, gsph1 or gsph2)"
            ),
            SpecError::EmptyPart { spec } => write!(f, "empty part in scheme '{spec}'"),
            SpecError::UnknownValue {
                what,
                found,
                expected,
            } => write!(f, "unknown {what} '{found}' (expected {expected})"),
            SpecError::ExtraPart {
                family,
                what,
                found,
            } => write!(
                f,
                "{} takes no {what} ('{found}'): {}",
                family.as_str(),
                family.positional_help()
            ),
            SpecError::ValueAfterOption { found } => write!(
                f,
                "'{found}' after a key=value option: solver, interpolant and limiter come first"
            ),
            SpecError::UnknownOption { key } => write!(
                f,
                "unknown option '{key}' (expected kernel, eta, courant, sigma, gradh or balsara)"
            ),
            SpecError::OptionNotForFamily { family, key } => {
                write!(f, "{} takes no option {key}", family.as_str())?;
                if *key == "kernel" {
                    f.write_str(
                        " (I02's density interpolants and sigma = sqrt2 are derived for the \
                         Gaussian kernel)",
                    )?;
                }
                write!(f, "; its options: {}", family.options().join(", "))
            }
            SpecError::RepeatedOption { key } => write!(f, "option {key} given twice"),
            SpecError::BadEta { found } => {
                write!(f, "eta must be a finite positive number, got '{found}'")
            }
            SpecError::BadCourant { found } => {
                write!(f, "courant must be a finite positive number, got '{found}'")
            }
            SpecError::IsCw03 { cw03 } => write!(
                f,
                "gsph1 with the point interpolant and sigma=1 is the simplest GSPH: write '{cw03}'"
            ),
        }
    }
}

impl std::error::Error for SpecError {}

/// The name tables of a kind: spec token, the built component's `name()`.
macro_rules! kind_tables {
    ($ty:ident, $what:literal, $expected:literal, [$($v:ident => $tok:literal),+ $(,)?]) => {
        impl $ty {
            /// Every value, in the order of the grammar's list.
            pub const ALL: &'static [$ty] = &[$($ty::$v),+];
            /// The spelling in a scheme name.
            pub fn as_str(&self) -> &'static str {
                match self {
                    $($ty::$v => $tok),+
                }
            }
        }
        impl FromStr for $ty {
            type Err = SpecError;
            fn from_str(s: &str) -> Result<Self, SpecError> {
                match s {
                    $($tok => Ok($ty::$v),)+
                    _ => Err(SpecError::UnknownValue {
                        what: $what,
                        found: s.to_string(),
                        expected: $expected,
                    }),
                }
            }
        }
        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

kind_tables!(KernelKind, "kernel", "m4, wendland-c2, wendland-c4 or gaussian", [
    M4 => "m4",
    WendlandC2 => "wendland-c2",
    WendlandC4 => "wendland-c4",
    Gaussian => "gaussian",
]);
kind_tables!(SolverKind, "Riemann solver", "exact, vanleer, hllc, acoustic or adaptive", [
    Exact => "exact",
    VanLeer => "vanleer",
    Hllc => "hllc",
    Acoustic => "acoustic",
    Adaptive => "adaptive",
]);
kind_tables!(InterpKind, "density interpolant", "linear, cubic or point", [
    Linear => "linear",
    Cubic => "cubic",
    Point => "point",
]);
kind_tables!(LimiterKind, "limiter", "minmod, mc, vanleer or unlimited", [
    Minmod => "minmod",
    Mc => "mc",
    VanLeer => "vanleer",
    Unlimited => "unlimited",
]);
kind_tables!(KernelScale, "value of sigma", "1 or sqrt2", [
    One => "1",
    Sqrt2 => "sqrt2",
]);
kind_tables!(Precision, "precision", "f32 or f64", [
    F32 => "f32",
    F64 => "f64",
]);

impl FromStr for Family {
    type Err = SpecError;
    fn from_str(s: &str) -> Result<Self, SpecError> {
        match s {
            "sph" => Ok(Family::Sph),
            "cw03" => Ok(Family::Cw03),
            "gsph1" => Ok(Family::Gsph1),
            "gsph2" => Ok(Family::Gsph2),
            _ => Err(SpecError::UnknownFamily {
                found: s.to_string(),
            }),
        }
    }
}

impl fmt::Display for Family {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The places of positional values, in order (a family takes the first `positional()` of them).
const PLACES: [&str; 3] = ["Riemann solver", "density interpolant", "limiter"];

impl Family {
    /// Every family.
    pub const ALL: &'static [Family] = &[Family::Sph, Family::Cw03, Family::Gsph1, Family::Gsph2];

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

    /// The number of positional values (solver, interpolant, limiter) the family takes.
    fn positional(&self) -> usize {
        match self {
            Family::Sph => 0,
            Family::Cw03 => 1,
            Family::Gsph1 => 2,
            Family::Gsph2 => 3,
        }
    }

    /// The options (`key=value`) the family takes.
    pub fn options(&self) -> &'static [&'static str] {
        match self {
            Family::Sph => &["kernel", "eta", "courant", "gradh", "balsara"],
            Family::Cw03 => &["kernel", "eta", "courant"],
            Family::Gsph1 | Family::Gsph2 => &["eta", "courant", "sigma"],
        }
    }

    fn positional_help(&self) -> &'static str {
        match self {
            Family::Sph => "standard SPH takes only options (kernel, eta, courant, gradh, balsara)",
            Family::Cw03 => {
                "cw03 takes a Riemann solver (its interpolant is point, its order first)"
            }
            Family::Gsph1 => {
                "gsph1 takes a Riemann solver and a density interpolant (a limiter is gsph2's)"
            }
            Family::Gsph2 => "gsph2 takes a Riemann solver, a density interpolant and a limiter",
        }
    }
}

impl KernelScale {
    /// σ.
    pub fn value(&self) -> f64 {
        match self {
            KernelScale::One => 1.0,
            KernelScale::Sqrt2 => std::f64::consts::SQRT_2,
        }
    }
}

// The `name()` of the component each kind builds, to recognise built components.
impl KernelKind {
    fn component_name(&self) -> &'static str {
        match self {
            KernelKind::M4 => Kernel::<f64>::name(&CubicSpline),
            KernelKind::WendlandC2 => Kernel::<f64>::name(&WendlandC2),
            KernelKind::WendlandC4 => Kernel::<f64>::name(&WendlandC4),
            KernelKind::Gaussian => Kernel::<f64>::name(&Gaussian),
        }
    }
}
impl SolverKind {
    fn component_name(&self) -> &'static str {
        match self {
            SolverKind::Exact => RiemannSolver::<f64>::name(&Exact::default()),
            SolverKind::VanLeer => RiemannSolver::<f64>::name(&VanLeer::default()),
            SolverKind::Hllc => RiemannSolver::<f64>::name(&Hllc),
            SolverKind::Acoustic => RiemannSolver::<f64>::name(&Acoustic),
            SolverKind::Adaptive => RiemannSolver::<f64>::name(&Adaptive::default()),
        }
    }
}
impl InterpKind {
    fn component_name(&self) -> &'static str {
        match self {
            InterpKind::Point => DensityInterpolant::<f64>::name(&Point),
            InterpKind::Linear => DensityInterpolant::<f64>::name(&Linear),
            InterpKind::Cubic => DensityInterpolant::<f64>::name(&Cubic::new()),
        }
    }
}
impl LimiterKind {
    fn component_name(&self) -> &'static str {
        match self {
            LimiterKind::Minmod => Limiter::<f64>::name(&Minmod),
            LimiterKind::Mc => Limiter::<f64>::name(&Mc),
            LimiterKind::VanLeer => Limiter::<f64>::name(&VanLeerLimiter),
            LimiterKind::Unlimited => Limiter::<f64>::name(&Unlimited),
        }
    }
}

/// The spec token of a built component's `name()`, or that name itself for a component that
/// no spec builds.
fn token<K: Copy>(
    all: &[K],
    component: fn(&K) -> &'static str,
    tok: fn(&K) -> &'static str,
    name: &str,
) -> (Option<K>, String) {
    match all.iter().find(|k| component(k) == name) {
        Some(k) => (Some(*k), tok(k).to_string()),
        None => (None, name.to_string()),
    }
}

/// Writes `family/positional.../key=value...`.
fn write_parts(
    f: &mut impl fmt::Write,
    family: Family,
    positional: &[&str],
    options: &[(&str, String)],
) -> fmt::Result {
    f.write_str(family.as_str())?;
    for p in positional {
        write!(f, "/{p}")?;
    }
    for (k, v) in options {
        write!(f, "/{k}={v}")?;
    }
    Ok(())
}

fn on_off(b: bool) -> &'static str {
    if b { "on" } else { "off" }
}

impl fmt::Display for SchemeSpec {
    /// The canonical form (see the [module documentation](self)).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut opts: Vec<(&str, String)> = Vec::new();
        let kernel = |opts: &mut Vec<(&str, String)>, k: KernelKind| {
            if k != KernelKind::M4 {
                opts.push(("kernel", k.as_str().to_string()));
            }
        };
        let eta = |opts: &mut Vec<(&str, String)>, e: Option<f64>, c: Option<f64>| {
            if let Some(e) = e {
                opts.push(("eta", e.to_string()));
            }
            if let Some(c) = c {
                opts.push(("courant", c.to_string()));
            }
        };
        match self {
            SchemeSpec::Sph(s) => {
                kernel(&mut opts, s.kernel);
                eta(&mut opts, s.eta, s.courant);
                if !s.grad_h {
                    opts.push(("gradh", on_off(s.grad_h).to_string()));
                }
                if s.balsara {
                    opts.push(("balsara", on_off(s.balsara).to_string()));
                }
                write_parts(f, Family::Sph, &[], &opts)
            }
            SchemeSpec::Cw03(s) => {
                kernel(&mut opts, s.kernel);
                eta(&mut opts, s.eta, s.courant);
                write_parts(f, Family::Cw03, &[s.solver.as_str()], &opts)
            }
            SchemeSpec::Gsph(s) => {
                eta(&mut opts, s.eta, s.courant);
                if s.sigma != KernelScale::Sqrt2 {
                    opts.push(("sigma", s.sigma.as_str().to_string()));
                }
                match s.order {
                    GsphOrder::First => write_parts(
                        f,
                        Family::Gsph1,
                        &[s.solver.as_str(), s.interp.as_str()],
                        &opts,
                    ),
                    GsphOrder::Second(l) => write_parts(
                        f,
                        Family::Gsph2,
                        &[s.solver.as_str(), s.interp.as_str(), l.as_str()],
                        &opts,
                    ),
                }
            }
        }
    }
}

fn parse_on_off(what: &'static str, v: &str) -> Result<bool, SpecError> {
    match v {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(SpecError::UnknownValue {
            what,
            found: v.to_string(),
            expected: "on or off",
        }),
    }
}

fn parse_courant(v: &str) -> Result<f64, SpecError> {
    match v.parse::<f64>() {
        Ok(c) if c.is_finite() && c > 0.0 => Ok(c),
        _ => Err(SpecError::BadCourant {
            found: v.to_string(),
        }),
    }
}

fn parse_eta(v: &str) -> Result<f64, SpecError> {
    match v.parse::<f64>() {
        Ok(e) if e.is_finite() && e > 0.0 => Ok(e),
        _ => Err(SpecError::BadEta {
            found: v.to_string(),
        }),
    }
}

impl FromStr for SchemeSpec {
    type Err = SpecError;
    /// A name in the grammar of the [module documentation](self), e.g. `gsph2/hllc/cubic`,
    /// `sph/gradh=off`, `cw03/exact/kernel=gaussian/eta=1.5`.
    #[allow(
        clippy::explicit_counter_loop,
        reason = "the counter advances on positional parts only, not on options"
    )]
    fn from_str(s: &str) -> Result<Self, SpecError> {
        let mut parts = s.split('/');
        let family: Family = parts.next().unwrap_or("").parse()?;
        let mut spec = SchemeSpec::of(family);
        let mut positional = 0;
        let mut seen: Vec<&'static str> = Vec::new();
        for part in parts {
            if part.is_empty() {
                return Err(SpecError::EmptyPart {
                    spec: s.to_string(),
                });
            }
            let Some((key, value)) = part.split_once('=') else {
                if !seen.is_empty() {
                    return Err(SpecError::ValueAfterOption {
                        found: part.to_string(),
                    });
                }
                let place = positional;
                positional += 1;
                if place >= family.positional() {
                    return Err(SpecError::ExtraPart {
                        family,
                        what: PLACES.get(place).copied().unwrap_or("further part"),
                        found: part.to_string(),
                    });
                }
                match (&mut spec, place) {
                    (SchemeSpec::Cw03(c), 0) => c.solver = part.parse()?,
                    (SchemeSpec::Gsph(g), 0) => g.solver = part.parse()?,
                    (SchemeSpec::Gsph(g), 1) => g.interp = part.parse()?,
                    (SchemeSpec::Gsph(g), 2) => g.order = GsphOrder::Second(part.parse()?),
                    _ => unreachable!("positional() bounds the places"),
                }
                continue;
            };
            let key: &'static str = match key {
                "kernel" => "kernel",
                "eta" => "eta",
                "courant" => "courant",
                "sigma" => "sigma",
                "gradh" => "gradh",
                "balsara" => "balsara",
                _ => {
                    return Err(SpecError::UnknownOption {
                        key: key.to_string(),
                    });
                }
            };
            if !family.options().contains(&key) {
                return Err(SpecError::OptionNotForFamily { family, key });
            }
            if seen.contains(&key) {
                return Err(SpecError::RepeatedOption { key });
            }
            seen.push(key);
            if key == "courant" {
                *spec.courant_option() = Some(parse_courant(value)?);
                continue;
            }
            match (&mut spec, key) {
                (SchemeSpec::Sph(p), "kernel") => p.kernel = value.parse()?,
                (SchemeSpec::Cw03(c), "kernel") => c.kernel = value.parse()?,
                (SchemeSpec::Sph(p), "eta") => p.eta = Some(parse_eta(value)?),
                (SchemeSpec::Cw03(c), "eta") => c.eta = Some(parse_eta(value)?),
                (SchemeSpec::Gsph(g), "eta") => g.eta = Some(parse_eta(value)?),
                (SchemeSpec::Gsph(g), "sigma") => g.sigma = value.parse()?,
                (SchemeSpec::Sph(p), "gradh") => p.grad_h = parse_on_off("value of gradh", value)?,
                (SchemeSpec::Sph(p), "balsara") => {
                    p.balsara = parse_on_off("value of balsara", value)?
                }
                _ => unreachable!("options() lists the keys of each family"),
            }
        }
        spec.validate()?;
        Ok(spec)
    }
}

/// The Riemann solver of a kind, bound to `$s` in `$body`.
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
            SolverKind::Adaptive => {
                let $s = Adaptive::default();
                $body
            }
        }
    };
}

macro_rules! with_kernel {
    ($kind:expr, |$k:ident| $body:expr) => {
        match $kind {
            KernelKind::M4 => {
                let $k = CubicSpline;
                $body
            }
            KernelKind::WendlandC2 => {
                let $k = WendlandC2;
                $body
            }
            KernelKind::WendlandC4 => {
                let $k = WendlandC4;
                $body
            }
            KernelKind::Gaussian => {
                let $k = Gaussian;
                $body
            }
        }
    };
}

macro_rules! with_interp {
    ($kind:expr, |$i:ident| $body:expr) => {
        match $kind {
            InterpKind::Point => {
                let $i = Point;
                $body
            }
            InterpKind::Linear => {
                let $i = Linear;
                $body
            }
            InterpKind::Cubic => {
                let $i = Cubic::new();
                $body
            }
        }
    };
}

macro_rules! with_limiter {
    ($kind:expr, |$l:ident| $body:expr) => {
        match $kind {
            LimiterKind::Minmod => {
                let $l = Minmod;
                $body
            }
            LimiterKind::Mc => {
                let $l = Mc;
                $body
            }
            LimiterKind::VanLeer => {
                let $l = VanLeerLimiter;
                $body
            }
            LimiterKind::Unlimited => {
                let $l = Unlimited;
                $body
            }
        }
    };
}

impl SchemeSpec {
    /// The default spec of a family: `sph`, `cw03/exact`, `gsph1/exact/linear`,
    /// `gsph2/exact/linear/minmod` (the constructors [`StandardSph::new`], [`Gsph::cw03`] and
    /// [`Gsph::i02`] with the family's η).
    pub fn of(family: Family) -> Self {
        match family {
            Family::Sph => SchemeSpec::Sph(SphSpec {
                kernel: KernelKind::M4,
                eta: None,
                courant: None,
                grad_h: true,
                balsara: false,
            }),
            Family::Cw03 => SchemeSpec::Cw03(Cw03Spec {
                solver: SolverKind::Exact,
                kernel: KernelKind::M4,
                eta: None,
                courant: None,
            }),
            Family::Gsph1 | Family::Gsph2 => SchemeSpec::Gsph(GsphSpec {
                order: if family == Family::Gsph1 {
                    GsphOrder::First
                } else {
                    GsphOrder::Second(LimiterKind::Minmod)
                },
                solver: SolverKind::Exact,
                interp: InterpKind::Linear,
                eta: None,
                courant: None,
                sigma: KernelScale::Sqrt2,
            }),
        }
    }

    /// The family.
    pub fn family(&self) -> Family {
        match self {
            SchemeSpec::Sph(_) => Family::Sph,
            SchemeSpec::Cw03(_) => Family::Cw03,
            SchemeSpec::Gsph(g) => match g.order {
                GsphOrder::First => Family::Gsph1,
                GsphOrder::Second(_) => Family::Gsph2,
            },
        }
    }

    /// The kernel ([`KernelKind::Gaussian`] for I02 GSPH).
    pub fn kernel(&self) -> KernelKind {
        match self {
            SchemeSpec::Sph(s) => s.kernel,
            SchemeSpec::Cw03(s) => s.kernel,
            SchemeSpec::Gsph(_) => KernelKind::Gaussian,
        }
    }

    /// The Riemann solver, if the family has one.
    pub fn solver(&self) -> Option<SolverKind> {
        match self {
            SchemeSpec::Sph(_) => None,
            SchemeSpec::Cw03(s) => Some(s.solver),
            SchemeSpec::Gsph(s) => Some(s.solver),
        }
    }

    /// The density interpolant ([`InterpKind::Point`] for CW03), if the family has one.
    pub fn interp(&self) -> Option<InterpKind> {
        match self {
            SchemeSpec::Sph(_) => None,
            SchemeSpec::Cw03(_) => Some(InterpKind::Point),
            SchemeSpec::Gsph(s) => Some(s.interp),
        }
    }

    fn eta_option(&mut self) -> &mut Option<f64> {
        match self {
            SchemeSpec::Sph(s) => &mut s.eta,
            SchemeSpec::Cw03(s) => &mut s.eta,
            SchemeSpec::Gsph(s) => &mut s.eta,
        }
    }

    fn courant_option(&mut self) -> &mut Option<f64> {
        match self {
            SchemeSpec::Sph(s) => &mut s.courant,
            SchemeSpec::Cw03(s) => &mut s.courant,
            SchemeSpec::Gsph(s) => &mut s.courant,
        }
    }

    /// The Courant number of the scheme: the spec's, else [`COURANT`].
    pub fn courant(&self) -> f64 {
        let mut s = *self;
        s.courant_option().unwrap_or(COURANT)
    }

    /// The same spec with the Courant number set (`None`: [`COURANT`]).
    pub fn with_courant(mut self, courant: Option<f64>) -> Self {
        *self.courant_option() = courant;
        self
    }

    /// η of the scheme built in `dim` dimensions: the spec's, else [`Family::eta`].
    pub fn eta(&self, dim: usize) -> f64 {
        let mut s = *self;
        s.eta_option().unwrap_or_else(|| self.family().eta(dim))
    }

    /// The same spec with η set (`None`: the family's default).
    pub fn with_eta(mut self, eta: Option<f64>) -> Self {
        *self.eta_option() = eta;
        self
    }

    /// The spec with an η equal to the family's default in `dim` dimensions, and a Courant
    /// number equal to [`COURANT`], left out: both build the same scheme in `dim` dimensions,
    /// and its [`ForceScheme::name`] is this spec's canonical form.
    pub fn in_dim(mut self, dim: usize) -> Self {
        let default = self.family().eta(dim);
        let eta = self.eta_option();
        if *eta == Some(default) {
            *eta = None;
        }
        let courant = self.courant_option();
        if *courant == Some(COURANT) {
            *courant = None;
        }
        self
    }

    /// Checks what the types cannot: η and the Courant number finite and positive, and no I02
    /// spelling of CW03 (`gsph1` with the point interpolant and σ = 1). Every spec that parses
    /// passes.
    pub fn validate(&self) -> Result<(), SpecError> {
        let mut s = *self;
        if let Some(e) = *s.eta_option()
            && !(e.is_finite() && e > 0.0)
        {
            return Err(SpecError::BadEta {
                found: e.to_string(),
            });
        }
        if let Some(c) = *s.courant_option()
            && !(c.is_finite() && c > 0.0)
        {
            return Err(SpecError::BadCourant {
                found: c.to_string(),
            });
        }
        if let SchemeSpec::Gsph(g) = self
            && g.order == GsphOrder::First
            && g.interp == InterpKind::Point
            && g.sigma == KernelScale::One
        {
            let cw03 = SchemeSpec::Cw03(Cw03Spec {
                solver: g.solver,
                kernel: KernelKind::Gaussian,
                eta: Some(g.eta.unwrap_or(Family::Gsph1.eta(1))),
                courant: g.courant,
            });
            return Err(SpecError::IsCw03 {
                cw03: cw03.to_string(),
            });
        }
        Ok(())
    }

    /// Builds the chosen scheme in `D` dimensions and hands it to `visitor`: [`StandardSph::new`]
    /// with the kernel, η, grad-h and Balsara options; [`Gsph::cw03`] with the kernel, solver and
    /// η; [`Gsph::i02`] with the Gaussian kernel, interpolant ([`Cubic::new`] for `cubic`),
    /// solver, order and η, then the limiter ([`Gsph::with_limiter`]) and σ; every scheme with
    /// the spec's Courant number. Solvers have their default tolerances.
    pub fn visit<T: Real, const D: usize, V: SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output {
        let eta = self.eta(D);
        let courant = self.courant();
        match *self {
            SchemeSpec::Sph(s) => with_kernel!(s.kernel, |k| {
                let mut scheme = StandardSph::new(k, eta);
                scheme.courant = courant;
                scheme.grad_h = s.grad_h;
                scheme.viscosity.balsara = s.balsara;
                visitor.visit(scheme)
            }),
            SchemeSpec::Cw03(s) => with_kernel!(s.kernel, |k| with_solver!(s.solver, |r| {
                let mut scheme = Gsph::cw03(k, r, eta);
                scheme.courant = courant;
                visitor.visit(scheme)
            })),
            SchemeSpec::Gsph(s) => {
                let sigma = s.sigma.value();
                match s.order {
                    GsphOrder::First => with_interp!(s.interp, |i| with_solver!(s.solver, |r| {
                        let mut scheme = Gsph::i02(Gaussian, i, r, Order::First, eta);
                        scheme.kernel_scale = sigma;
                        scheme.courant = courant;
                        visitor.visit(scheme)
                    })),
                    GsphOrder::Second(l) => with_interp!(s.interp, |i| with_solver!(
                        s.solver,
                        |r| with_limiter!(l, |lim| {
                            let mut scheme =
                                Gsph::i02(Gaussian, i, r, Order::Second, eta).with_limiter(lim);
                            scheme.kernel_scale = sigma;
                            scheme.courant = courant;
                            visitor.visit(scheme)
                        })
                    )),
                }
            }
        }
    }
}

impl SchemeSpec {
    /// The scheme of this spec in `D` dimensions running `scene` with `config`, behind
    /// [`DynSimulation`]: built with [`SchemeSpec::visit`] and [`Simulation::new`] (which
    /// validates the scheme, the run parameters and the particles). Build the scene with
    /// h = [`SchemeSpec::eta`]`(D)` (m/ρ)^{1/D}, the η the scheme reports.
    ///
    /// Every scheme a spec names is compiled once, in this crate, for `f32` and `f64` in 1, 2
    /// and 3 dimensions; other precisions or dimensions are an [`Error::UnsupportedInstance`]
    /// (build their scheme with [`SchemeSpec::visit`]). The steps run the concrete
    /// [`Simulation`] with its loops statically dispatched; only the calls between steps go
    /// through the vtable.
    pub fn simulation<T: Real, const D: usize>(
        &self,
        scene: Scene<T, D>,
        config: RunConfig,
    ) -> crate::Result<Box<dyn DynSimulation<T, D>>> {
        self.instance(Start::New(scene), config)
    }

    /// The scheme of this spec in `D` dimensions continuing `state` (from
    /// [`DynSimulation::state`] or [`Simulation::state`]) in `domain` with `eos` and `config`,
    /// behind [`DynSimulation`]: built with [`SchemeSpec::visit`] and [`Simulation::resume`]
    /// (which validates the state). With the domain, gas and run parameters of the simulation
    /// the state was taken from, and a spec naming its scheme, the continuation is that
    /// simulation's, bit for bit. Compiled for the instances of [`SchemeSpec::simulation`],
    /// with the same [`Error::UnsupportedInstance`] for the others.
    pub fn resume<T: Real, const D: usize>(
        &self,
        domain: Domain<T, D>,
        eos: IdealGas<T>,
        state: State<T, D>,
        config: RunConfig,
    ) -> crate::Result<Box<dyn DynSimulation<T, D>>> {
        self.instance(Start::Resume(domain, eos, state), config)
    }

    /// The boxed simulation of `start` for `T` and `D` among the compiled instances: the
    /// generic parameters are matched by downcasting, and the instance's non-generic builder
    /// (`build_f64_2`, ...) runs [`Build`].
    fn instance<T: Real, const D: usize>(
        &self,
        start: Start<T, D>,
        config: RunConfig,
    ) -> crate::Result<Box<dyn DynSimulation<T, D>>> {
        let unsupported = || Error::UnsupportedInstance {
            precision: std::any::type_name::<T>(),
            dim: D,
        };
        let mut start: Box<dyn Any> = Box::new(start);
        macro_rules! compiled {
            ($($t:ty, $d:literal => $build:ident;)+) => {$(
                start = match start.downcast::<Start<$t, $d>>() {
                    Ok(st) => {
                        // T = $t and D = $d here: the box holds a Box<dyn DynSimulation<T, D>>.
                        let sim: Box<dyn Any> = Box::new($build(self, *st, config)?);
                        return sim
                            .downcast::<Box<dyn DynSimulation<T, D>>>()
                            .map(|sim| *sim)
                            .map_err(|_| unsupported());
                    }
                    Err(other) => other,
                };
            )+};
        }
        compiled! {
            f64, 1 => build_f64_1;
            f64, 2 => build_f64_2;
            f64, 3 => build_f64_3;
            f32, 1 => build_f32_1;
            f32, 2 => build_f32_2;
            f32, 3 => build_f32_3;
        }
        drop(start);
        Err(unsupported())
    }
}

/// What a boxed simulation starts from: a scene ([`SchemeSpec::simulation`]) or a saved state
/// ([`SchemeSpec::resume`]).
enum Start<T: Real, const D: usize> {
    New(Scene<T, D>),
    Resume(Domain<T, D>, IdealGas<T>, State<T, D>),
}

macro_rules! build_fn {
    ($($name:ident: $t:ty, $d:literal;)+) => {$(
        /// [`SchemeSpec::simulation`] and [`SchemeSpec::resume`] for one precision and
        /// dimension (not generic: compiled here once).
        fn $name(
            spec: &SchemeSpec,
            start: Start<$t, $d>,
            config: RunConfig,
        ) -> crate::Result<Box<dyn DynSimulation<$t, $d>>> {
            spec.visit(Build { start, config })
        }
    )+};
}

build_fn! {
    build_f64_1: f64, 1;
    build_f64_2: f64, 2;
    build_f64_3: f64, 3;
    build_f32_1: f32, 1;
    build_f32_2: f32, 2;
    build_f32_3: f32, 3;
}

/// The visitor behind [`SchemeSpec::simulation`] and [`SchemeSpec::resume`].
struct Build<T: Real, const D: usize> {
    start: Start<T, D>,
    config: RunConfig,
}

impl<T: Real, const D: usize> SchemeVisitor<T, D> for Build<T, D> {
    type Output = crate::Result<Box<dyn DynSimulation<T, D>>>;
    fn visit<S: ForceScheme<T, D> + 'static>(self, scheme: S) -> Self::Output {
        Ok(match self.start {
            Start::New(Scene {
                domain,
                eos,
                particles,
            }) => Box::new(Simulation::new(
                scheme,
                domain,
                eos,
                particles,
                self.config,
            )?),
            Start::Resume(domain, eos, state) => {
                Box::new(Simulation::resume(scheme, domain, eos, state, self.config)?)
            }
        })
    }
}

/// The parts of a built [`StandardSph`] that its name shows.
pub(crate) struct SphParts<'a> {
    pub kernel: &'a str,
    pub eta: f64,
    pub courant: f64,
    pub grad_h: bool,
    pub balsara: bool,
}

/// [`ForceScheme::name`] of standard SPH: the canonical spec of the scheme's kernel, η (in `dim`
/// dimensions), Courant number, grad-h and Balsara settings, with the kernel written by its
/// `name()` when no spec builds that kernel.
pub(crate) fn sph_name(p: &SphParts<'_>, dim: usize) -> String {
    let SphParts {
        kernel,
        eta,
        courant,
        grad_h,
        balsara,
    } = *p;
    let (kind, kernel) = token(
        KernelKind::ALL,
        KernelKind::component_name,
        KernelKind::as_str,
        kernel,
    );
    if let Some(kind) = kind {
        let spec = SchemeSpec::Sph(SphSpec {
            kernel: kind,
            eta: Some(eta),
            courant: Some(courant),
            grad_h,
            balsara,
        });
        if spec.validate().is_ok() {
            return spec.in_dim(dim).to_string();
        }
    }
    let mut opts = vec![("kernel", kernel)];
    if eta != Family::Sph.eta(dim) {
        opts.push(("eta", eta.to_string()));
    }
    if courant != COURANT {
        opts.push(("courant", courant.to_string()));
    }
    if !grad_h {
        opts.push(("gradh", "off".into()));
    }
    if balsara {
        opts.push(("balsara", "on".into()));
    }
    let mut s = String::new();
    write_parts(&mut s, Family::Sph, &[], &opts).expect("writing to a String");
    s
}

/// The parts of a built [`Gsph`] that its name shows: the `name()`s of its components, the
/// order, σ and η.
pub(crate) struct GsphParts<'a> {
    pub kernel: &'a str,
    pub interp: &'a str,
    pub solver: &'a str,
    pub limiter: &'a str,
    pub order: Order,
    pub sigma: f64,
    pub eta: f64,
    pub courant: f64,
}

/// [`ForceScheme::name`] of [`Gsph`]: the canonical spec of the scheme in `dim` dimensions
/// (`cw03/...` for the point interpolant with σ = 1 at first order). A component that no spec
/// builds is written by its `name()`, a σ other than 1 and √2 by its value, a kernel of I02
/// GSPH other than the Gaussian as `kernel=...`: names that do not parse, for schemes that
/// no spec builds.
pub(crate) fn gsph_name(p: &GsphParts<'_>, dim: usize) -> String {
    let (kernel_kind, kernel) = token(
        KernelKind::ALL,
        KernelKind::component_name,
        KernelKind::as_str,
        p.kernel,
    );
    let (interp_kind, interp) = token(
        InterpKind::ALL,
        InterpKind::component_name,
        InterpKind::as_str,
        p.interp,
    );
    let (solver_kind, solver) = token(
        SolverKind::ALL,
        SolverKind::component_name,
        SolverKind::as_str,
        p.solver,
    );
    let (limiter_kind, limiter) = token(
        LimiterKind::ALL,
        LimiterKind::component_name,
        LimiterKind::as_str,
        p.limiter,
    );
    let sigma_kind = KernelScale::ALL
        .iter()
        .copied()
        .find(|k| k.value() == p.sigma);
    let first = p.order == Order::First;
    let cw03 =
        first && interp_kind == Some(InterpKind::Point) && sigma_kind == Some(KernelScale::One);
    let family = match (cw03, first) {
        (true, _) => Family::Cw03,
        (false, true) => Family::Gsph1,
        (false, false) => Family::Gsph2,
    };
    // The spec, when one builds this scheme.
    let spec = match (
        cw03,
        kernel_kind,
        interp_kind,
        solver_kind,
        limiter_kind,
        sigma_kind,
    ) {
        (true, Some(k), _, Some(s), _, _) => Some(SchemeSpec::Cw03(Cw03Spec {
            solver: s,
            kernel: k,
            eta: Some(p.eta),
            courant: Some(p.courant),
        })),
        (false, Some(KernelKind::Gaussian), Some(i), Some(s), Some(l), Some(sigma)) => {
            Some(SchemeSpec::Gsph(GsphSpec {
                order: if first {
                    GsphOrder::First
                } else {
                    GsphOrder::Second(l)
                },
                solver: s,
                interp: i,
                eta: Some(p.eta),
                courant: Some(p.courant),
                sigma,
            }))
        }
        _ => None,
    };
    if let Some(spec) = spec
        && spec.validate().is_ok()
    {
        return spec.in_dim(dim).to_string();
    }
    let mut positional = vec![solver.as_str()];
    let mut opts: Vec<(&str, String)> = Vec::new();
    if cw03 {
        if kernel_kind != Some(KernelKind::M4) {
            opts.push(("kernel", kernel.clone()));
        }
    } else {
        positional.push(interp.as_str());
        if !first {
            positional.push(limiter.as_str());
        }
        if kernel_kind != Some(KernelKind::Gaussian) {
            opts.push(("kernel", kernel.clone()));
        }
    }
    if p.eta != family.eta(dim) {
        opts.push(("eta", p.eta.to_string()));
    }
    if p.courant != COURANT {
        opts.push(("courant", p.courant.to_string()));
    }
    if !cw03 && sigma_kind != Some(KernelScale::Sqrt2) {
        let v = match sigma_kind {
            Some(k) => k.as_str().to_string(),
            None => p.sigma.to_string(),
        };
        opts.push(("sigma", v));
    }
    let mut s = String::new();
    write_parts(&mut s, family, &positional, &opts).expect("writing to a String");
    s
}
