//! Numerical reproductions of the figures of Cha, Inutsuka & Nayakshin (2010), "Kelvin-Helmholtz
//! instabilities with Godunov SPH", with gsph. One module per figure, each split into its scene
//! (set-up and run), analysis (measured quantities), rows (the paper's claims with thresholds)
//! and output (CSV and PNG); [`checks::CHECKS`] lists the figures the binary runs.

pub mod ablation;
pub mod checks;
pub mod error;
pub mod fig1;
pub mod fig2;
pub mod fig3;
pub mod fig5;
pub mod fig6;
pub mod fig7;
pub mod kh_theory;
pub mod khi;
pub mod khi_ablation;
pub mod khi_metrics;
pub mod memo;
pub mod plot;
pub mod record;
pub mod render;
pub mod report;
pub mod shear_ablation;
pub mod stability;
pub mod variants;

pub use error::{Error, Result};
