//! Initial conditions: lattices and the scenes built from them.

pub mod khi;
pub mod lattice;
pub mod shear;
pub mod shock_tube;
pub mod two_layer;

pub use lattice::lattice;
pub use shear::shear_layer;
pub use shock_tube::{L1, ShockTube, l1_errors};
