//! The Kelvin-Helmholtz scenes of Cha, Inutsuka & Nayakshin (2010, §4.1-4.3) as runs, measured
//! metrics and pictures, shared by the checks of Figs. 3-6.

pub mod analysis;
pub mod output;
pub mod run;

pub use run::{Frame, KhiRun, Request, run, run_cached};
