//! The integration tests of gsph, one binary split into modules.

mod common;
mod density;
mod interpolant;
mod kernel;
mod limiter;
mod neighbours;
mod riemann;
mod schemes;
mod validation;
