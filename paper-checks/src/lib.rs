//! Numerical reproductions of the figures of Cha, Inutsuka & Nayakshin (2010), "Kelvin-Helmholtz
//! instabilities with Godunov SPH", with gsph. One module per figure; the binary runs them all.

pub mod fig1;
pub mod fig2;
pub mod kh_theory;
pub mod khi_metrics;
pub mod plot;
pub mod render;
pub mod report;
pub mod variants;
