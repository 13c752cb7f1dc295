//! The integration tests of gsph, one binary split into modules.

mod common;
mod density;
mod neighbours;
mod validation;
