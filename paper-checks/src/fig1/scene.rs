//! The scene of Fig. 1 (lattices with a density step in a periodic box, every P_i = P₀) and its
//! one force evaluation per scheme; the only place of the figure that names schemes.

use gsph::nalgebra::SVector;
use gsph::scene::DensityStep;
use gsph::select::SchemeSpec;
use gsph::{DynSimulation, IdealGas, RunConfig};

use super::analysis::{Profile, analyse};
use super::{Case, Config, GAMMA, P0, SCHEMES};
use crate::error::{Error, Result};

/// The lattice of a step as the analysis reads it (positions, lattice row of each particle, box).
pub(super) struct Scene<const D: usize> {
    pub(super) x: Vec<SVector<f64, D>>,
    pub(super) row: Vec<u32>,
    /// x coordinate of each row.
    pub(super) row_x: Vec<f64>,
    pub(super) lo: SVector<f64, D>,
    pub(super) hi: SVector<f64, D>,
    /// Interface A position (x = T_d); interface B is at x = 0.
    pub(super) x_a: f64,
    pub(super) rho_l: f64,
    pub(super) dx_l: f64,
}

/// The density step of `case`: [`DensityStep::cin10`], with [`super::SLAB_ROWS`] light rows,
/// γ = [`GAMMA`] and P₀ = [`P0`].
fn step(case: &Case) -> DensityStep {
    DensityStep::cin10(case.ratio, case.a)
}

fn build_scene<const D: usize>(case: &Case) -> Result<Scene<D>> {
    let lat = step(case).lattice::<D>()?;
    Ok(Scene {
        x: lat.x,
        row: lat.row,
        row_x: lat.row_x,
        lo: lat.lo,
        hi: lat.hi,
        x_a: lat.x_a,
        rho_l: 1.0,
        dx_l: lat.dx_l,
    })
}

/// What one scheme computed on the scene: accelerations and the particles' state.
pub(super) struct Raw<const D: usize> {
    pub(super) name: String,
    pub(super) eta: f64,
    pub(super) a: Vec<SVector<f64, D>>,
    pub(super) m: Vec<f64>,
    pub(super) rho: Vec<f64>,
    pub(super) p: Vec<f64>,
    pub(super) h: Vec<f64>,
    pub(super) p_dev: f64,
}

/// Evaluates `sim` with u_i = P₀/((γ−1)ρ_i) from its own densities, repeated until every
/// P_i = P₀ to 1e-13 (h converges at once; at most six evaluations); returns max |P_i/P₀ − 1|.
pub(super) fn uniform_pressure<const D: usize>(
    sim: &mut dyn DynSimulation<f64, D>,
    eos: &IdealGas<f64>,
) -> Result<f64> {
    let n = sim.particles().len();
    let mut p_dev = f64::INFINITY;
    for _ in 0..6 {
        sim.evaluate()?;
        p_dev = sim
            .particles()
            .p
            .iter()
            .map(|p| (p / P0 - 1.0).abs())
            .fold(0.0, f64::max);
        if p_dev < 1e-13 {
            break;
        }
        for i in 0..n {
            let rho = sim.particles().rho[i];
            sim.particles_mut().u[i] = eos.energy(rho, P0);
        }
    }
    Ok(p_dev)
}

/// One force evaluation of `spec` on the scene of `case`, with u_i iterated until every
/// P_i = P0.
fn evaluate<const D: usize>(spec: &SchemeSpec, case: &Case) -> Result<Raw<D>> {
    let eta = spec.eta(D);
    let eos = IdealGas::new(GAMMA)?;
    let scene = step(case).scene::<f64, D>(eta)?;
    let config = RunConfig {
        sort_every: 0,
        skin: 0.0,
        ..RunConfig::default()
    };
    let mut sim = spec.simulation(scene, config)?;
    let name = sim.scheme_name();
    let p_dev = uniform_pressure(sim.as_mut(), &eos)?;
    let p = sim.particles();
    Ok(Raw {
        name,
        eta,
        a: sim.derivatives().a.clone(),
        m: p.m.clone(),
        rho: p.rho.clone(),
        p: p.p.clone(),
        h: p.h.clone(),
        p_dev,
    })
}

fn run_dim<const D: usize>(name: &str, case: Case) -> Result<Profile> {
    let scene = build_scene::<D>(&case)?;
    let mut raw = evaluate::<D>(&crate::variants::parse(name)?, &case)?;
    raw.name = label(name)?;
    Ok(analyse(case, &scene, &raw))
}

/// The force profile of one scheme on one density step (one force evaluation). `name` is a
/// scheme spec (`sph`, `gsph1/exact/cubic`, ...) or a variant of [`crate::variants`].
pub fn profile(name: &str, case: Case) -> Result<Profile> {
    match case.dim {
        1 => run_dim::<1>(name, case),
        2 => run_dim::<2>(name, case),
        d => Err(Error::Usage(format!(
            "fig1: dimension {d} not supported (1 or 2)"
        ))),
    }
}

/// Every profile of a configuration: `[dim][ratio][scheme][resolution]`, flattened.
pub fn all_profiles(cfg: &Config) -> Result<Vec<Profile>> {
    let mut out = Vec::new();
    for &dim in &cfg.dims {
        for &ratio in &cfg.ratios {
            for s in SCHEMES {
                for &a in &cfg.resolutions {
                    out.push(profile(s, Case { dim, ratio, a })?);
                }
            }
        }
    }
    Ok(out)
}

/// The label of a scheme in rows and outputs: the canonical form of its spec (`gsph2/exact` →
/// `gsph2/exact/linear/minmod`).
pub fn label(name: &str) -> Result<String> {
    Ok(crate::variants::parse(name)?.to_string())
}

/// The labels of [`SCHEMES`], in their order.
pub fn labels() -> Vec<String> {
    SCHEMES.iter().map(|s| s.to_string()).collect()
}

#[cfg(test)]
mod tests {
    use super::super::SLAB_ROWS;
    use super::*;

    /// The library's step is the one this figure documents.
    #[test]
    fn library_step_has_the_figure_parameters() {
        let s = step(&Case {
            dim: 2,
            ratio: 2.0,
            a: 17,
        });
        assert_eq!((s.slab_rows, s.gamma, s.pressure), (SLAB_ROWS, GAMMA, P0));
    }

    /// Rows and outputs match profiles by name: every scheme of both figures must be written in
    /// its canonical form, the name its spec prints.
    #[test]
    fn figure_schemes_are_canonical_spec_names() {
        for s in SCHEMES.iter().chain(crate::fig2::SCHEMES.iter()) {
            assert_eq!(label(s).unwrap(), *s);
        }
    }
}
