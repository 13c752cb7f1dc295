//! Initial conditions: lattices and the scenes built from them.

pub mod lattice;

pub use lattice::lattice;
