//! The one error type of gsph.

use std::fmt;

use crate::riemann::RiemannFailure;

/// A per-particle quantity, as named in error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    Position,
    Velocity,
    Mass,
    InternalEnergy,
    Density,
    Pressure,
    SoundSpeed,
    SmoothingLength,
    Acceleration,
    EnergyRate,
    /// The free user label [`crate::Particles::tag`].
    Tag,
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Quantity::Position => "position",
            Quantity::Velocity => "velocity",
            Quantity::Mass => "mass",
            Quantity::InternalEnergy => "specific internal energy",
            Quantity::Density => "density",
            Quantity::Pressure => "pressure",
            Quantity::SoundSpeed => "sound speed",
            Quantity::SmoothingLength => "smoothing length",
            Quantity::Acceleration => "acceleration",
            Quantity::EnergyRate => "internal energy rate",
            Quantity::Tag => "tag",
        };
        f.write_str(s)
    }
}

/// Where in a run an error happened: the step number and the simulation time at its start.
/// `None` for errors found outside a run (construction, a single force evaluation).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct When {
    pub step: u64,
    pub time: f64,
}

/// Everything that can go wrong in gsph, with the quantity and the particle it concerns.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// No particles were given.
    Empty,
    /// Two per-particle arrays have different lengths.
    LengthMismatch {
        quantity: Quantity,
        expected: usize,
        found: usize,
    },
    /// A particle quantity is non-finite, or non-positive where it must be positive.
    InvalidParticle {
        index: usize,
        quantity: Quantity,
        value: f64,
    },
    /// A particle lies outside the box along a non-periodic axis.
    OutsideDomain {
        index: usize,
        axis: usize,
        value: f64,
        lo: f64,
        hi: f64,
    },
    /// The box itself is malformed (non-finite bounds, `hi <= lo`).
    InvalidDomain { axis: usize, lo: f64, hi: f64 },
    /// An axis is too short for the support of a loop's kernel, κ h_max (3 h for the Gaussian,
    /// 2 h for M4; κ σ h_max for GSPH's force kernel at σ h), without the density search margin:
    /// a periodic axis needs `length > 2 * support` (else a pair interacts through two images),
    /// a mirror axis `length >= support` (else a pair needs a doubly reflected image).
    DomainTooSmall {
        axis: usize,
        boundary: crate::domain::Boundary,
        length: f64,
        support: f64,
    },
    /// A scheme or run parameter is out of its valid range.
    InvalidParameter {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// The smoothing-length iteration of particle `index` did not converge.
    SmoothingLengthIteration {
        index: usize,
        iterations: u32,
        h: f64,
        when: Option<When>,
    },
    /// A run reached an unphysical value (negative pressure, NaN acceleration, …).
    Unphysical {
        index: usize,
        quantity: Quantity,
        value: f64,
        when: Option<When>,
    },
    /// The time step fell below the allowed minimum.
    TimeStepCollapse {
        index: usize,
        dt: f64,
        dt_min: f64,
        when: Option<When>,
    },
    /// The Riemann solver failed for the pair (i, j) (j may be a ghost image of a real particle;
    /// the index is the real particle's).
    Riemann {
        i: usize,
        j: usize,
        failure: RiemannFailure,
        when: Option<When>,
    },
    /// A Riemann problem given by its two states (not a particle pair), e.g. the initial states of
    /// a shock tube for [`crate::riemann::ExactSolution::new`], has no solution: non-physical
    /// input or no convergence.
    RiemannProblem { failure: RiemannFailure },
    /// A run-time built scheme asked for in a precision or dimension the library does not
    /// compile specs for ([`crate::select::SchemeSpec::simulation`]: `f32`, `f64` in 1-3 D).
    UnsupportedInstance { precision: &'static str, dim: usize },
    /// A glass relaxation ([`crate::scene::glass`]) did not bring the density scatter below its
    /// tolerance within the steps allowed.
    GlassNotSettled {
        scatter: f64,
        tolerance: f64,
        steps: u64,
    },
}

impl From<RiemannFailure> for Error {
    /// A failure of a Riemann problem outside a pair loop: [`Error::RiemannProblem`].
    fn from(failure: RiemannFailure) -> Self {
        Error::RiemannProblem { failure }
    }
}

impl Error {
    /// Attaches the step and time to a run-time error (no effect on construction errors).
    pub fn at(mut self, step: u64, time: f64) -> Self {
        let w = Some(When { step, time });
        match &mut self {
            Error::SmoothingLengthIteration { when, .. }
            | Error::Unphysical { when, .. }
            | Error::TimeStepCollapse { when, .. }
            | Error::Riemann { when, .. } => *when = w,
            _ => {}
        }
        self
    }

    /// The step and time of a run-time error, when known.
    pub fn when(&self) -> Option<When> {
        match self {
            Error::SmoothingLengthIteration { when, .. }
            | Error::Unphysical { when, .. }
            | Error::TimeStepCollapse { when, .. }
            | Error::Riemann { when, .. } => *when,
            _ => None,
        }
    }

    /// The quantity an error names, where it names one.
    pub fn quantity(&self) -> Option<Quantity> {
        match self {
            Error::LengthMismatch { quantity, .. }
            | Error::InvalidParticle { quantity, .. }
            | Error::Unphysical { quantity, .. } => Some(*quantity),
            Error::OutsideDomain { .. } => Some(Quantity::Position),
            Error::SmoothingLengthIteration { .. } => Some(Quantity::SmoothingLength),
            Error::Riemann { .. } => Some(Quantity::Pressure),
            _ => None,
        }
    }

    /// The particle an error names, where it names one.
    pub fn particle(&self) -> Option<usize> {
        match self {
            Error::InvalidParticle { index, .. }
            | Error::OutsideDomain { index, .. }
            | Error::SmoothingLengthIteration { index, .. }
            | Error::Unphysical { index, .. }
            | Error::TimeStepCollapse { index, .. } => Some(*index),
            Error::Riemann { i, .. } => Some(*i),
            _ => None,
        }
    }
}

fn when_str(w: &Option<When>) -> String {
    match w {
        Some(w) => format!(" at step {} (t = {:.6e})", w.step, w.time),
        None => String::new(),
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Empty => write!(f, "the particle set is empty"),
            Error::LengthMismatch {
                quantity,
                expected,
                found,
            } => write!(f, "{quantity}: expected {expected} values, found {found}"),
            Error::InvalidParticle {
                index,
                quantity,
                value,
            } => write!(f, "particle {index}: invalid {quantity} {value:e}"),
            Error::OutsideDomain {
                index,
                axis,
                value,
                lo,
                hi,
            } => write!(
                f,
                "particle {index}: position {value:e} on axis {axis} lies outside the box [{lo:e}, {hi:e}]"
            ),
            Error::InvalidDomain { axis, lo, hi } => {
                write!(f, "box axis {axis}: invalid bounds [{lo:e}, {hi:e}]")
            }
            Error::DomainTooSmall {
                axis,
                boundary,
                length,
                support,
            } => match boundary {
                crate::domain::Boundary::Periodic => write!(
                    f,
                    "periodic axis {axis} of length {length:e} is not longer than twice the kernel support {support:e}"
                ),
                _ => write!(
                    f,
                    "mirror axis {axis} of length {length:e} is shorter than the kernel support {support:e}"
                ),
            },
            Error::InvalidParameter {
                name,
                value,
                reason,
            } => write!(f, "parameter {name} = {value:e}: {reason}"),
            Error::SmoothingLengthIteration {
                index,
                iterations,
                h,
                when,
            } => write!(
                f,
                "particle {index}: smoothing length iteration did not converge in {iterations} iterations (h = {h:e}){}",
                when_str(when)
            ),
            Error::Unphysical {
                index,
                quantity,
                value,
                when,
            } => write!(
                f,
                "particle {index}: unphysical {quantity} {value:e}{}",
                when_str(when)
            ),
            Error::TimeStepCollapse {
                index,
                dt,
                dt_min,
                when,
            } => write!(
                f,
                "time step collapsed to {dt:e} < {dt_min:e}, limited by particle {index}{}",
                when_str(when)
            ),
            Error::Riemann {
                i,
                j,
                failure,
                when,
            } => write!(
                f,
                "Riemann solver failed for pair ({i}, {j}): {failure}{}",
                when_str(when)
            ),
            Error::RiemannProblem { failure } => write!(f, "Riemann problem: {failure}"),
            Error::UnsupportedInstance { precision, dim } => write!(
                f,
                "no scheme built from a spec for {precision} in {dim} dimensions (f32 or f64, \
                 1 to 3 dimensions; other types build their scheme with SchemeSpec::visit)"
            ),
            Error::GlassNotSettled {
                scatter,
                tolerance,
                steps,
            } => write!(
                f,
                "glass relaxation reached a density scatter of {scatter:.3e} after {steps} steps, \
                 not below the tolerance {tolerance:.3e} (allow more steps or more damping)"
            ),
        }
    }
}

impl std::error::Error for Error {}

/// Result with gsph's error.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// `Ok` when `value` is finite and positive, else an [`Error::InvalidParameter`] naming it.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "must be finite and positive",
        })
    }
}
