//! # gsph: smoothed particle hydrodynamics with plug-in schemes
//!
//! See the README for the scheme zoo and the paper checks.

pub mod density;
pub mod diagnostics;
pub mod domain;
pub mod eos;
pub mod error;
pub mod integrate;
pub mod interpolant;
pub mod kernel;
pub mod limiter;
pub mod neighbours;
pub mod particles;
pub mod real;
pub mod riemann;
pub mod scene;
pub mod scheme;
pub mod select;
pub mod timing;

pub use nalgebra;

pub use domain::{Boundary, Domain};
pub use eos::IdealGas;
pub use error::{Error, Quantity, Result};
pub use integrate::{DynSimulation, RunConfig, Simulation, State, StepInfo};
pub use particles::{ParticleInit, Particles};
pub use real::Real;
pub use scene::Scene;
pub use scheme::{COURANT, Derivatives, ForceScheme, Gsph, Integrator, Order, StandardSph};
pub use timing::Timings;

/// The README's examples, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
