pub mod density;
pub mod domain;
pub mod eos;
pub mod error;
pub mod kernel;
pub mod neighbours;
pub mod particles;
pub mod real;
pub mod riemann;
pub mod scene;

pub use domain::{Boundary, Domain};
pub use eos::IdealGas;
pub use error::{Error, Quantity, Result};
pub use nalgebra;
pub use particles::Particles;
pub use real::Real;
