//! The scene of Fig. 1 (lattices with a density step in a periodic box, every P_i = P₀) and its
//! one force evaluation per scheme; the only place of the figure that names schemes.

use gsph::nalgebra::SVector;
use gsph::select::SchemeSpec;
use gsph::{Boundary, Domain, IdealGas, Particles, RunConfig};

use super::analysis::{Profile, analyse};
use super::{Case, Config, GAMMA, P0, SCHEMES, SLAB_ROWS};
use crate::error::{Error, Result};

/// A built scene (positions, masses, lattice row of each particle, box).
pub(super) struct Scene<const D: usize> {
    pub(super) x: Vec<SVector<f64, D>>,
    pub(super) m: f64,
    pub(super) rho0: Vec<f64>,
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

fn build_scene<const D: usize>(case: &Case) -> Scene<D> {
    let a = case.a;
    let r = case.ratio;
    let dx_l = 1.0 / a as f64;
    let n_l = SLAB_ROWS; // light rows: T_l = 32 Δ_l
    let (dx_d, ny_l, ny_d, width) = if D == 1 {
        (dx_l / r, 1usize, 1usize, 1.0)
    } else {
        let c = ((r.sqrt() * a as f64).round() as usize).max(1);
        let dy_d = 1.0 / c as f64;
        (dx_l * dx_l / (r * dy_d), a, c, 1.0)
    };
    let n_d = (SLAB_ROWS as f64 * dx_l / dx_d).round() as usize; // dense rows: T_d ≈ T_l
    let t_d = n_d as f64 * dx_d;
    let t_l = n_l as f64 * dx_l;
    let m = if D == 1 { dx_l } else { dx_l * dx_l }; // ρ_l = 1
    let mut x = Vec::new();
    let mut row = Vec::new();
    let mut row_x = Vec::new();
    let mut rho0 = Vec::new();
    let mut push_rows = |n_rows: usize, dx: f64, x0: f64, ny: usize, rho: f64| {
        for k in 0..n_rows {
            let xr = x0 + (k as f64 + 0.5) * dx;
            let id = row_x.len() as u32;
            row_x.push(xr);
            for jy in 0..ny {
                let mut p = SVector::<f64, D>::zeros();
                p[0] = xr;
                if D == 2 {
                    p[1] = (jy as f64 + 0.5) * width / ny as f64;
                }
                x.push(p);
                row.push(id);
                rho0.push(rho);
            }
        }
    };
    push_rows(n_d, dx_d, 0.0, ny_d, r);
    push_rows(n_l, dx_l, t_d, ny_l, 1.0);
    let lo = SVector::<f64, D>::zeros();
    let mut hi = SVector::<f64, D>::repeat(width);
    hi[0] = t_d + t_l;
    Scene {
        x,
        m,
        rho0,
        row,
        row_x,
        lo,
        hi,
        x_a: t_d,
        rho_l: 1.0,
        dx_l,
    }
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

/// One force evaluation of `spec` on the scene, with u_i iterated until every P_i = P0.
fn evaluate<const D: usize>(spec: &SchemeSpec, sc: &Scene<D>) -> Result<Raw<D>> {
    let eta = spec.eta(D);
    let eos = IdealGas::new(GAMMA)?;
    let n = sc.x.len();
    let h0: Vec<f64> = sc
        .rho0
        .iter()
        .map(|&rho| eta * (sc.m / rho).powf(1.0 / D as f64))
        .collect();
    let u: Vec<f64> = sc.rho0.iter().map(|&rho| eos.energy(rho, P0)).collect();
    let particles = Particles::new(gsph::ParticleInit {
        x: sc.x.clone(),
        v: vec![SVector::zeros(); n],
        m: vec![sc.m; n],
        u,
        h: h0,
    })?;
    let domain = Domain::new(sc.lo, sc.hi, [Boundary::Periodic; D])?;
    let config = RunConfig {
        sort_every: 0,
        ..RunConfig::default()
    };
    let mut sim = spec.simulation(
        gsph::Scene {
            domain,
            eos,
            particles,
        },
        config,
    )?;
    let name = sim.scheme_name();
    // Densities, then u_i = P0/((γ−1)ρ_i) until every P_i = P0 (h converges at once).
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
    let scene = build_scene::<D>(&case);
    let mut raw = evaluate(&crate::variants::parse(name)?, &scene)?;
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
    use super::*;

    /// Rows and outputs match profiles by name: every scheme of both figures must be written in
    /// its canonical form, the name its spec prints.
    #[test]
    fn figure_schemes_are_canonical_spec_names() {
        for s in SCHEMES.iter().chain(crate::fig2::SCHEMES.iter()) {
            assert_eq!(label(s).unwrap(), *s);
        }
    }
}
