//! The integration tests of gsph, one binary split into modules.

mod common;
mod custom_scheme;
mod density;
mod diagnostics;
mod glass;
mod interpolant;
mod kernel;
mod limiter;
mod neighbours;
mod resume;
mod riemann;
mod scene;
mod schemes;
mod select;
mod sod;
mod validation;
