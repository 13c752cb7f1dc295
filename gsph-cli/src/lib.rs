//! The gsph run command: start a scene of [`gsph::scene`] with any scheme spec from one command
//! or a parameter file, write snapshots that ParaView opens, diagnostics, and checkpoints that
//! resume bit for bit.
//!
//! The binary `gsph` is [`cli::Cli`] over [`run::run`].

pub mod checkpoint;
pub mod cli;
pub mod diagnostics;
pub mod error;
pub mod params;
pub mod run;
pub mod snapshot;

pub use error::Error;
