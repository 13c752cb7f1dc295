//! Figure 1: the spurious force of standard SPH across a density step in pressure equilibrium.
//!
//! The sentence of the paper checked here (CIN10 §2.3, after Eq. 10): *"Although a pressure
//! equilibrium is assumed, the hydrodynamic acceleration of particle i doesn't vanish, so the
//! particle will move. Figure 1 shows this unphysical force. [...] the acceleration shows a
//! repulsion of particles at the discontinuity."* And, for GSPH (§3.1, after Eq. 18): *"the
//! acceleration calculated by Eq. (17) vanishes in the pressure equilibrium regardless of the
//! density field, to the degree to which the interpolation of the density field used to compute
//! the integral in GSPH is exact."*
//!
//! # Scene
//!
//! Particles at rest on lattices, equal masses, a density step ρ_dense : ρ_light = R : 1
//! (R = 2 and 10) along x, in a box periodic on every axis: the dense slab fills
//! `0 ≤ x < T_d`, the light slab `T_d ≤ x < T_d + T_l`, so there are two interfaces (at
//! `x = T_d` and at `x = 0 ≡ L`), each analysed separately (they are mirror images).
//! Resolution `a`: light spacing Δ_l = 1/a (so h_l = η/a relative to the unit width of the
//! 2-D box); each slab is 32 Δ_l thick (T_l = T_d = 32 Δ_l, rounded to whole dense rows).
//! - 1-D: light spacing Δ_l, dense spacing Δ_l/R (32 and 32R particles per slab).
//! - 2-D: the interface direction y is periodic with width W = 1. The light lattice is square,
//!   Δ_l = 1/a in x and y. The dense lattice has `c = round(√R a)` columns along y
//!   (Δ_y = 1/c, commensurate with W) and the x spacing that gives exactly R times the light
//!   number density, Δ_x = Δ_l²/(R Δ_y): anisotropy Δ_x/Δ_y = c²/(R a²) within 1 % for the
//!   resolutions used (e.g. a = 41, c = 58 for R = 2: 0.9994). The two lattices are incommensurate along y, so the force on the rows next to the
//!   interface varies along y; the profile shows row means, the row maxima are reported too.
//!
//! **Pressure equilibrium at the particle level.** Each scheme first computes its own summation
//! densities ρ_i (adaptive h, its η); then u_i = P₀/((γ−1)ρ_i) so that every particle has
//! P_i = P₀ exactly (γ = 5/3, P₀ = 1), and the forces are evaluated once (Δt = 0). This is the
//! premise of the paper's Eq. 10 (a constant P) and of its Fig. 1 (flat pressure profile). The
//! remaining pressure deviation max |P_i/P₀ − 1| is measured and reported.
//!
//! # Metric
//!
//! The profile is the row-mean normal acceleration `a_n h_l ρ_l / P₀` against `s/h_l`, where
//! s is the distance from the interface, positive into the light side, a_n the acceleration
//! component along the normal pointing into the light side, and **h_l = η (m/ρ_l)^{1/D} = η Δ_l,
//! the nominal smoothing length of the light side with the scheme's own η** (M4 kernel:
//! 1.2 for `sph/eta=1.2/gradh=off`, 1.2 in 2-D and 2.0 in 1-D for the library's `sph` and `cw03`; Gaussian
//! kernel: 1.5). Positive a_n on the first light row is the repulsion of the paper (light
//! particles pushed away from the step). The *peak* is the largest |row mean|
//! of that quantity. Ratios between schemes compare **physical** accelerations on the same
//! particle layout (units P₀/(ρ_l Δ_l), independent of η); the ratio of the normalised peaks is
//! larger by η_GSPH/η_SPH (1.25 against `sph/eta=1.2/gradh=off`) and is reported as well.
//!
//! # Schemes and what is asserted
//!
//! `sph/eta=1.2/gradh=off` (the paper's Eq. 10: no grad-h terms, M4, η = 1.2) is the
//! standard SPH of the figure; the library's default `sph` (grad-h terms) is measured too.
//! Then `cw03/exact` (library: standard SPH's M4 kernel and η), the diagnostic
//! `cw03/exact/kernel=gaussian/eta=1.5` (CW03 with the Gaussian kernel of the GSPH families,
//! η = 1.5), I02 GSPH first and second order with the linear and the cubic interpolant. The
//! CW03 rows are reported, not asserted. Second order equals first order here to round-off:
//! with P uniform and v = 0 the Riemann problems are contacts, P* = P₀ whatever the
//! reconstructed densities.
//!
//! Asserted, from the issue: Eq.-10 SPH repels the first light row (a_n > 0, every case) with a
//! repulsion peak in [0.13, 0.26] at 1:2 (1-D and 2-D); its repulsion peak·h is independent of
//! the resolution within 5 % over a = 17, 29, 41; at **1:2**, the largest row force of I02 GSPH
//! is below Eq.-10 SPH's with both interpolants and at most half of it with the cubic in 2-D
//! (ratios of physical accelerations). At 1:10 the ratios are reported, not asserted: the
//! issue's expectations are for 1:2, and at 1:10 in 2-D I02 GSPH with the linear interpolant
//! is measured *not* below Eq.-10 SPH (ratio ≈ 1.00; 0.72 against grad-h SPH).
//!
//! **Cubic interpolant on a lattice.** The library's `Cubic` uses the cubic only where both
//! slopes are significant (|V'_k| Δs > 10⁻⁶ (V_i + V_j)) and agree in sign, so the round-off
//! slopes of the uniform regions select the linear interpolant: the two mirror-image interfaces
//! of the scene agree to round-off for every scheme (rows "mirror-image interfaces").
//!
//! Every scheme's net force Σ m_i a_i must vanish to round-off: |Σ m a| / Σ m |a| < 1e-12. Far
//! from the step (more than 8 h_l from both interfaces; in 1-D the η = 2 schemes have no such
//! particles, 32 Δ_l = 16 h_l) a particle's density and force neighbourhoods (Gaussian: 3 h
//! density support plus 3√2 h force reach, 7.3 h; M4: 4 h) see a perfect lattice, so the force is zero up to round-off: |a| h_l ρ_l/P₀ < 1e-10. Between
//! 4 h_l and 8 h_l the Gaussian's truncation at 3h (W(3h)/W(0) = e⁻⁹ = 1.2e-4) and the h
//! variation near the step leave a small tail, reported but not asserted.

use std::path::Path;

use gsph::nalgebra::SVector;
use gsph::select::{SchemeSpec, SchemeVisitor};
use gsph::{Boundary, Domain, ForceScheme, IdealGas, Particles, RunConfig, Simulation};

use crate::plot::{Cell, Figure, Panel, Series, Style};
use crate::report::{Cmp, Row};
use crate::variants::{CW03_GAUSS, SPH_EQ10};

/// γ of the paper's tests (§4).
pub const GAMMA: f64 = 5.0 / 3.0;
/// The uniform pressure.
pub const P0: f64 = 1.0;
/// Particles further than this many h_l from both interfaces are "far" (zero force expected).
pub const FAR_H: f64 = 8.0;
/// Thickness of each slab in light spacings (21 h_l for η = 1.5, 27 h_l for η = 1.2): every
/// slab has particles further than [`FAR_H`] h_l from both of its interfaces, except for the
/// η = 2 schemes of 1-D (the library's `sph` and `cw03`: 16 h_l, so no particle is further
/// than 8 h_l and the far-field row does not cover them).
pub const SLAB_ROWS: usize = 32;
/// Bound on the net force relative to Σ m |a|.
pub const NET_FORCE_BOUND: f64 = 1e-12;
/// Bound on the far-field normalised acceleration (round-off).
pub const FAR_BOUND: f64 = 1e-10;
/// Resolution independence of the standard-SPH peak (max/min − 1) over three resolutions.
pub const RESOLUTION_TOL: f64 = 0.05;
/// The independent calculation's range of standard-SPH peaks for a 1:2 step (units P/(ρ_l h)).
pub const SPH_PEAK_RANGE: (f64, f64) = (0.13, 0.26);
/// Largest cubic-GSPH / SPH peak ratio allowed in 2-D.
pub const CUBIC_2D_MAX_RATIO: f64 = 0.5;

/// The schemes of the figure (library specs, and the variants of [`crate::variants`]).
pub const SCHEMES: [&str; 8] = [
    SPH_EQ10,
    "sph",
    "cw03/exact",
    CW03_GAUSS,
    "gsph1/exact/linear",
    "gsph1/exact/cubic",
    "gsph2/exact/linear/minmod",
    "gsph2/exact/cubic/minmod",
];

/// One density step: dimension (1 or 2), density ratio R, light resolution a (Δ_l = 1/a).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Case {
    pub dim: usize,
    pub ratio: f64,
    pub a: usize,
}

impl Case {
    pub fn label(&self) -> String {
        format!("{}d_1to{}", self.dim, self.ratio)
    }
}

/// Resolutions and cases of a Fig. 1 run.
#[derive(Clone, Debug)]
pub struct Config {
    /// Three (or more) light resolutions a; the profile is plotted at the last one.
    pub resolutions: Vec<usize>,
    pub ratios: Vec<f64>,
    pub dims: Vec<usize>,
}

impl Default for Config {
    /// a = 17, 29, 41 (h_l = η/a), R = 2 and 10, 1-D and 2-D.
    fn default() -> Self {
        Self {
            resolutions: vec![17, 29, 41],
            ratios: vec![2.0, 10.0],
            dims: vec![1, 2],
        }
    }
}

/// One lattice row (particles of equal x) with its means.
#[derive(Clone, Debug)]
pub struct ProfileRow {
    /// Distance from the interface in units of h_l (positive into the light side).
    pub s: f64,
    /// Row-mean normal acceleration a_n h_l ρ_l / P₀.
    pub a: f64,
    /// Largest |a_n| h_l ρ_l / P₀ in the row.
    pub a_max: f64,
    /// Row-mean ρ / ρ_l.
    pub rho: f64,
    /// Row-mean P / P₀.
    pub p: f64,
    /// Row-mean h / h_l.
    pub h: f64,
}

/// The measured force of one scheme on one step.
#[derive(Clone, Debug)]
pub struct Profile {
    pub scheme: String,
    pub case: Case,
    pub n: usize,
    /// The nominal light-side smoothing length h_l = η Δ_l.
    pub h_l: f64,
    /// Interface at x = T_d (light at larger x): rows within the slabs' half thicknesses.
    pub rows: Vec<ProfileRow>,
    /// The same for the interface at x = 0 ≡ L.
    pub rows_b: Vec<ProfileRow>,
    /// Peak |row mean| of a_n h_l ρ_l/P₀ over all rows, the larger of the two interfaces, and
    /// its position s/h_l.
    pub peak: f64,
    pub peak_s: f64,
    /// Peak |row mean| at interface A and at interface B separately.
    pub peak_a: f64,
    pub peak_b: f64,
    /// Repulsion peak: the largest row-mean a_n h_l ρ_l/P₀ on the light side (s > 0, positive =
    /// pushed away from the step), the larger of the two interfaces.
    pub peak_light: f64,
    /// Peak of the row maxima (individual particles).
    pub peak_particle: f64,
    /// Row-mean a_n h_l ρ_l/P₀ of the first light row and of the first dense row (interface A).
    pub first_light: f64,
    pub first_dense: f64,
    /// |Σ m a| / Σ m |a|.
    pub net_force: f64,
    /// max |a| h_l ρ_l / P₀ over particles further than 8 h_l from both interfaces.
    pub far: f64,
    /// The same between 4 h_l and 8 h_l.
    pub tail: f64,
    /// max |P_i/P₀ − 1| at the evaluation.
    pub p_dev: f64,
}

impl Profile {
    /// The peak in physical units P₀/(ρ_l Δ_l) (independent of the scheme's η).
    pub fn peak_physical(&self) -> f64 {
        self.peak * (1.0 / self.case.a as f64) / self.h_l
    }
}

/// A built scene (positions, masses, lattice row of each particle, box).
struct Scene<const D: usize> {
    x: Vec<SVector<f64, D>>,
    m: f64,
    rho0: Vec<f64>,
    row: Vec<u32>,
    /// x coordinate of each row.
    row_x: Vec<f64>,
    lo: SVector<f64, D>,
    hi: SVector<f64, D>,
    /// Interface A position (x = T_d); interface B is at x = 0.
    x_a: f64,
    rho_l: f64,
    dx_l: f64,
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

struct Eval<'a, const D: usize> {
    scene: &'a Scene<D>,
    case: Case,
}

struct Raw<const D: usize> {
    name: String,
    eta: f64,
    a: Vec<SVector<f64, D>>,
    m: Vec<f64>,
    rho: Vec<f64>,
    p: Vec<f64>,
    h: Vec<f64>,
    p_dev: f64,
}

impl<const D: usize> SchemeVisitor<f64, D> for Eval<'_, D> {
    type Output = Result<Raw<D>, String>;
    fn visit<S: ForceScheme<f64, D>>(self, scheme: S) -> Self::Output {
        let eta = scheme.eta();
        let sc = self.scene;
        let eos = IdealGas::new(GAMMA).map_err(|e| e.to_string())?;
        let n = sc.x.len();
        let h0: Vec<f64> = sc
            .rho0
            .iter()
            .map(|&rho| eta * (sc.m / rho).powf(1.0 / D as f64))
            .collect();
        let u: Vec<f64> = sc.rho0.iter().map(|&rho| eos.energy(rho, P0)).collect();
        let particles = Particles::new(
            sc.x.clone(),
            vec![SVector::zeros(); n],
            vec![sc.m; n],
            u,
            h0,
        )
        .map_err(|e| e.to_string())?;
        let domain =
            Domain::new(sc.lo, sc.hi, [Boundary::Periodic; D]).map_err(|e| e.to_string())?;
        let config = RunConfig {
            sort_every: 0,
            ..RunConfig::default()
        };
        let name = scheme.name();
        let mut sim =
            Simulation::new(scheme, domain, eos, particles, config).map_err(|e| e.to_string())?;
        // Densities, then u_i = P0/((γ−1)ρ_i) until every P_i = P0 (h converges at once).
        let mut p_dev = f64::INFINITY;
        for _ in 0..6 {
            sim.evaluate().map_err(|e| e.to_string())?;
            p_dev = sim
                .particles
                .p
                .iter()
                .map(|p| (p / P0 - 1.0).abs())
                .fold(0.0, f64::max);
            if p_dev < 1e-13 {
                break;
            }
            for i in 0..n {
                sim.particles.u[i] = eos.energy(sim.particles.rho[i], P0);
            }
        }
        let _ = self.case;
        let p = &sim.particles;
        Ok(Raw {
            name,
            eta,
            a: sim.derivatives.a.clone(),
            m: p.m.clone(),
            rho: p.rho.clone(),
            p: p.p.clone(),
            h: p.h.clone(),
            p_dev,
        })
    }
}

fn wrap(d: f64, len: f64) -> f64 {
    let mut d = d % len;
    if d > 0.5 * len {
        d -= len;
    } else if d < -0.5 * len {
        d += len;
    }
    d
}

fn analyse<const D: usize>(case: Case, sc: &Scene<D>, raw: &Raw<D>) -> Profile {
    let len = sc.hi[0] - sc.lo[0];
    let h_l = raw.eta * sc.dx_l;
    let norm = h_l * sc.rho_l / P0;
    let n_rows = sc.row_x.len();
    // Row sums.
    let mut cnt = vec![0usize; n_rows];
    let mut ax = vec![0.0; n_rows];
    let mut amax = vec![0.0f64; n_rows];
    let mut rho = vec![0.0; n_rows];
    let mut p = vec![0.0; n_rows];
    let mut h = vec![0.0; n_rows];
    let mut far = 0.0f64;
    let mut tail = 0.0f64;
    let mut net = SVector::<f64, D>::zeros();
    let mut abs_sum = 0.0;
    for i in 0..sc.x.len() {
        let k = sc.row[i] as usize;
        cnt[k] += 1;
        ax[k] += raw.a[i][0];
        amax[k] = amax[k].max(raw.a[i][0].abs());
        rho[k] += raw.rho[i];
        p[k] += raw.p[i];
        h[k] += raw.h[i];
        net += raw.a[i] * raw.m[i];
        abs_sum += raw.m[i] * raw.a[i].norm();
        let dist = wrap(sc.x[i][0] - sc.x_a, len)
            .abs()
            .min(wrap(sc.x[i][0], len).abs());
        let an = raw.a[i].norm() * norm;
        if dist > FAR_H * h_l {
            far = far.max(an);
        } else if dist > 4.0 * h_l {
            tail = tail.max(an);
        }
    }
    let t_d = sc.x_a;
    let t_l = len - t_d;
    let rows_for = |x_i: f64, sigma: f64| -> Vec<ProfileRow> {
        let mut out: Vec<ProfileRow> = (0..n_rows)
            .filter_map(|k| {
                let s = sigma * wrap(sc.row_x[k] - x_i, len);
                let half = if s > 0.0 { 0.5 * t_l } else { 0.5 * t_d };
                if s.abs() >= half {
                    return None;
                }
                let c = cnt[k] as f64;
                Some(ProfileRow {
                    s: s / h_l,
                    a: sigma * ax[k] / c * norm,
                    a_max: amax[k] * norm,
                    rho: rho[k] / c / sc.rho_l,
                    p: p[k] / c / P0,
                    h: h[k] / c / h_l,
                })
            })
            .collect();
        out.sort_by(|a, b| a.s.total_cmp(&b.s));
        out
    };
    let rows = rows_for(t_d, 1.0);
    let rows_b = rows_for(0.0, -1.0);
    let peak_of = |rows: &[ProfileRow]| {
        rows.iter()
            .map(|r| (r.a.abs(), r.s))
            .fold((0.0, 0.0), |acc, v| if v.0 > acc.0 { v } else { acc })
    };
    let (peak_a, s_a) = peak_of(&rows);
    let (peak_b, s_b) = peak_of(&rows_b);
    let (peak, peak_s) = if peak_b > peak_a {
        (peak_b, s_b)
    } else {
        (peak_a, s_a)
    };
    let light_of = |rows: &[ProfileRow]| {
        rows.iter()
            .filter(|r| r.s > 0.0)
            .map(|r| r.a)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let peak_light = light_of(&rows).max(light_of(&rows_b));
    let peak_particle = rows.iter().map(|r| r.a_max).fold(0.0, f64::max);
    let first_light = rows
        .iter()
        .find(|r| r.s > 0.0)
        .map(|r| r.a)
        .unwrap_or(f64::NAN);
    let first_dense = rows
        .iter()
        .rev()
        .find(|r| r.s < 0.0)
        .map(|r| r.a)
        .unwrap_or(f64::NAN);
    Profile {
        scheme: raw.name.clone(),
        case,
        n: sc.x.len(),
        h_l,
        rows,
        rows_b,
        peak,
        peak_s,
        peak_a,
        peak_b,
        peak_light,
        peak_particle,
        first_light,
        first_dense,
        net_force: net.norm() / abs_sum.max(f64::MIN_POSITIVE),
        far,
        tail,
        p_dev: raw.p_dev,
    }
}

fn run_dim<const D: usize>(name: &str, case: Case) -> Result<Profile, String> {
    let scene = build_scene::<D>(&case);
    let mut raw = crate::variants::visit::<f64, D, _>(
        name,
        Eval {
            scene: &scene,
            case,
        },
    )
    .map_err(|e| e.to_string())??;
    raw.name = name
        .parse::<SchemeSpec>()
        .map_err(|e| e.to_string())?
        .to_string();
    Ok(analyse(case, &scene, &raw))
}

/// The force profile of one scheme on one density step (one force evaluation). `name` is a
/// scheme spec (`sph`, `gsph1/exact/cubic`, ...) or a variant of [`crate::variants`].
pub fn profile(name: &str, case: Case) -> Result<Profile, String> {
    match case.dim {
        1 => run_dim::<1>(name, case),
        2 => run_dim::<2>(name, case),
        d => Err(format!("fig1: dimension {d} not supported (1 or 2)")),
    }
}

/// Every profile of a configuration: `[dim][ratio][scheme][resolution]`, flattened.
pub fn all_profiles(cfg: &Config) -> Result<Vec<Profile>, String> {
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

/// The rows (claims, metrics, thresholds) of Fig. 1 from measured profiles.
pub fn rows(profiles: &[Profile]) -> Vec<Row> {
    let mut out = Vec::new();
    let mut cases: Vec<(usize, f64)> = Vec::new();
    for p in profiles {
        if !cases.contains(&(p.case.dim, p.case.ratio)) {
            cases.push((p.case.dim, p.case.ratio));
        }
    }
    for (dim, ratio) in cases {
        let tag = format!("{dim}-D 1:{ratio}");
        let of = |prefix: &str| -> Vec<&Profile> {
            profiles
                .iter()
                .filter(|p| p.case.dim == dim && p.case.ratio == ratio && p.scheme == prefix)
                .collect()
        };
        let finest = |v: &[&Profile]| -> Option<Profile> {
            v.iter().max_by_key(|p| p.case.a).map(|p| (*p).clone())
        };
        let Some(sph) = finest(&of(SPH_EQ10)) else {
            continue;
        };
        let res = format!("a={}", sph.case.a);
        for reference in [SPH_EQ10, "sph"] {
            let sph_all = of(reference);
            let Some(sph) = finest(&sph_all) else {
                continue;
            };
            let what = if reference == "sph" {
                "SPH (grad-h)"
            } else {
                "SPH (Eq. 10)"
            };
            out.push(Row::new(
                "fig1",
                reference,
                format!("{tag}: {what} repels the light particles next to the step"),
                format!("a_n h_l rho_l/P of the first light row ({res})"),
                sph.first_light,
                Cmp::Above(0.0),
            ));
            out.push(Row::new(
                "fig1",
                reference,
                format!("{tag}: {what} repulsion peak (issue: 0.13-0.26 at 1:2)"),
                format!("max light-row a_n h_l rho_l/P ({res})"),
                sph.peak_light,
                // The range is for Eq. 10 at 1:2; grad-h SPH is reported.
                if ratio == 2.0 && reference == SPH_EQ10 {
                    Cmp::Within(SPH_PEAK_RANGE.0, SPH_PEAK_RANGE.1)
                } else {
                    Cmp::Info
                },
            ));
            out.push(Row::new(
                "fig1",
                reference,
                format!("{tag}: first dense row (>0: pulled towards the light side)"),
                format!("a_n h_l rho_l/P of the first dense row ({res})"),
                sph.first_dense,
                Cmp::Info,
            ));
            out.push(Row::new(
                "fig1",
                reference,
                format!(
                    "{tag}: {what} largest spurious force (any row, s/h_l={:.2})",
                    sph.peak_s
                ),
                format!("max row |a_n| h_l rho_l/P ({res})"),
                sph.peak,
                Cmp::Info,
            ));
            if dim == 2 {
                out.push(Row::new(
                    "fig1",
                    reference,
                    format!("{tag}: {what} largest force on one particle"),
                    format!("max particle |a_n| h_l rho_l/P ({res})"),
                    sph.peak_particle,
                    Cmp::Info,
                ));
            }
            // Resolution independence of peak·h: the force grows as 1/h.
            let peaks: Vec<f64> = sph_all.iter().map(|p| p.peak_light).collect();
            if peaks.len() >= 2 {
                let (lo, hi) = peaks
                    .iter()
                    .fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
                let a_list: Vec<String> = sph_all.iter().map(|p| p.case.a.to_string()).collect();
                out.push(Row::new(
                    "fig1",
                    reference,
                    format!("{tag}: {what} force grows as 1/h (does not converge away)"),
                    format!("max/min - 1 of repulsion peak*h, a={}", a_list.join(",")),
                    hi / lo - 1.0,
                    Cmp::Below(RESOLUTION_TOL),
                ));
            }
        }
        for other in [
            "sph",
            "cw03/exact",
            CW03_GAUSS,
            "gsph1/exact/linear",
            "gsph1/exact/cubic",
            "gsph2/exact/linear/minmod",
            "gsph2/exact/cubic/minmod",
        ] {
            let Some(g) = finest(&of(other)) else {
                continue;
            };
            let ratio_phys = g.peak_physical() / sph.peak_physical();
            // Asserted at 1:2, where the expectations are; 1:10 is reported.
            let cmp = match other {
                _ if ratio != 2.0 => Cmp::Info,
                "sph" | "cw03/exact" | CW03_GAUSS => Cmp::Info,
                "gsph1/exact/cubic" | "gsph2/exact/cubic/minmod" if dim == 2 => {
                    Cmp::Below(CUBIC_2D_MAX_RATIO)
                }
                _ => Cmp::Below(1.0),
            };
            out.push(Row::new(
                "fig1",
                format!("{other} vs {SPH_EQ10}"),
                if other == "sph" {
                    format!("{tag}: grad-h SPH vs Eq. 10")
                } else if other == CW03_GAUSS {
                    format!("{tag}: diagnostic: simplest GSPH with the Gaussian kernel (eta 1.5)")
                } else if other == "cw03/exact" {
                    format!("{tag}: CW03 (SPH momentum form and kernel) vs SPH")
                } else {
                    format!("{tag}: I02 GSPH's spurious force is below SPH's")
                },
                "ratio of max row |a| (physical units)",
                ratio_phys,
                cmp,
            ));
            out.push(Row::new(
                "fig1",
                other,
                format!(
                    "{tag}: {other} peaks (light-side {:.4}, ratio in own-h units {:.3})",
                    g.peak_light,
                    g.peak / sph.peak
                ),
                format!("max row |a_n| h_l rho_l/P ({res})"),
                g.peak,
                Cmp::Info,
            ));
        }
        // Conservation and far field: the worst scheme (finest resolution).
        let all: Vec<Profile> = SCHEMES.iter().filter_map(|s| finest(&of(s))).collect();
        let worst = |f: &dyn Fn(&Profile) -> f64| -> (f64, String) {
            all.iter().map(|p| (f(p), p.scheme.clone())).fold(
                (f64::NEG_INFINITY, String::new()),
                |a, b| {
                    if b.0 > a.0 { b } else { a }
                },
            )
        };
        let (v, who) = worst(&|p| p.net_force);
        out.push(Row::new(
            "fig1",
            format!("all (worst {who})"),
            format!("{tag}: net force vanishes (momentum)"),
            "|sum m a| / sum m|a|",
            v,
            Cmp::Below(NET_FORCE_BOUND),
        ));
        let (v, who) = worst(&|p| p.far);
        out.push(Row::new(
            "fig1",
            format!("all (worst {who})"),
            format!("{tag}: zero force far from the step"),
            format!("max |a| h_l rho_l/P beyond {FAR_H} h_l"),
            v,
            Cmp::Below(FAR_BOUND),
        ));
        let (v, who) = worst(&|p| p.tail);
        out.push(Row::new(
            "fig1",
            format!("all (worst {who})"),
            format!("{tag}: truncation/h-variation tail"),
            "max |a| h_l rho_l/P at 4-8 h_l",
            v,
            Cmp::Info,
        ));
        let (v, who) = worst(&|p| p.p_dev);
        out.push(Row::new(
            "fig1",
            format!("all (worst {who})"),
            format!("{tag}: pressure equilibrium of the scene"),
            "max |P_i/P0 - 1|",
            v,
            Cmp::Info,
        ));
        let mirror = |p: &Profile| (p.peak_b / p.peak_a - 1.0).abs();
        let (v, who) = worst(&mirror);
        out.push(Row::new(
            "fig1",
            format!("library (worst {who})"),
            format!("{tag}: the two mirror-image interfaces agree"),
            "|peak_B/peak_A - 1|",
            v,
            Cmp::Info,
        ));
    }
    out
}

/// Writes `fig1_<case>.csv` (every scheme's profile at the finest resolution) and `fig1.png`.
pub fn write_outputs(profiles: &[Profile], dir: &Path) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut files = Vec::new();
    let mut cases: Vec<(usize, f64)> = Vec::new();
    for p in profiles {
        if !cases.contains(&(p.case.dim, p.case.ratio)) {
            cases.push((p.case.dim, p.case.ratio));
        }
    }
    let mut cells = Vec::new();
    for &(dim, ratio) in &cases {
        let a_max = profiles
            .iter()
            .filter(|p| p.case.dim == dim && p.case.ratio == ratio)
            .map(|p| p.case.a)
            .max()
            .unwrap_or(0);
        let set: Vec<&Profile> = profiles
            .iter()
            .filter(|p| p.case.dim == dim && p.case.ratio == ratio && p.case.a == a_max)
            .collect();
        let mut csv = String::from(
            "scheme,dim,ratio,a,h_l,s_over_h_l,a_n_h_l_rho_l_over_p,row_max_abs,rho_over_rho_l,p_over_p0,h_over_h_l\n",
        );
        for p in &set {
            for r in &p.rows {
                csv.push_str(&format!(
                    "{},{},{},{},{:.6e},{:.6e},{:.9e},{:.9e},{:.9e},{:.12e},{:.6e}\n",
                    p.scheme, dim, ratio, a_max, p.h_l, r.s, r.a, r.a_max, r.rho, r.p, r.h
                ));
            }
        }
        let name = format!("fig1_{}.csv", set[0].case.label());
        let path = dir.join(&name);
        std::fs::write(&path, csv).map_err(|e| format!("{}: {e}", path.display()))?;
        files.push(path.display().to_string());

        let window = |r: &&ProfileRow| r.s.abs() <= 6.0;
        // gsph2 equals gsph1 in this static state (P* = P0 for any reconstruction of ρ);
        // the diagnostic cubic is in the CSV only.
        const PLOTTED: [&str; 6] = [
            SPH_EQ10,
            "sph",
            "cw03/exact",
            CW03_GAUSS,
            "gsph1/exact/linear",
            "gsph1/exact/cubic",
        ];
        let accel: Vec<Series> = set
            .iter()
            .filter(|p| PLOTTED.contains(&p.scheme.as_str()))
            .enumerate()
            .map(|(k, p)| Series {
                label: p.scheme.clone(),
                points: p.rows.iter().filter(window).map(|r| (r.s, r.a)).collect(),
                style: Style::LineMarkers,
                colour: k,
            })
            .collect();
        let mut expected = vec![Series {
            label: "expected (0)".into(),
            points: vec![(-6.0, 0.0), (6.0, 0.0)],
            style: Style::Dashed,
            colour: 6,
        }];
        expected.extend(accel);
        cells.push(Cell::Chart(Panel {
            title: format!("{dim}-D, 1:{ratio}: acceleration (a={a_max})"),
            x_label: "s / h_l (light side > 0)".into(),
            y_label: "a_n h_l rho_l / P".into(),
            log_x: false,
            log_y: false,
            x_range: Some((-6.0, 6.0)),
            y_range: None,
            series: expected,
            legend: true,
        }));
        let mut dp = Vec::new();
        for (k, p) in set.iter().enumerate() {
            let sn = &p.scheme;
            if sn == SPH_EQ10 || sn == "gsph1/exact/linear" {
                dp.push(Series {
                    label: format!("rho/rho_l {sn}"),
                    points: p.rows.iter().filter(window).map(|r| (r.s, r.rho)).collect(),
                    style: Style::LineMarkers,
                    colour: k,
                });
            }
        }
        if let Some(p) = set.first() {
            dp.push(Series {
                label: "P/P0".into(),
                points: p.rows.iter().filter(window).map(|r| (r.s, r.p)).collect(),
                style: Style::LineMarkers,
                colour: 6,
            });
        }
        cells.push(Cell::Chart(Panel {
            title: format!("{dim}-D, 1:{ratio}: density and pressure"),
            x_label: "s / h_l".into(),
            y_label: "rho/rho_l, P/P0".into(),
            log_x: false,
            log_y: false,
            x_range: Some((-6.0, 6.0)),
            y_range: Some((0.0, ratio * 1.1)),
            series: dp,
            legend: true,
        }));
    }
    let fig = Figure {
        title: "Fig. 1: force across a density step in pressure equilibrium (one evaluation)"
            .into(),
        rows: cases.len(),
        cols: 2,
        cell_px: (900, 560),
        cells,
    };
    let path = dir.join("fig1.png");
    crate::plot::render(&fig, &path).map_err(|e| e.to_string())?;
    files.push(path.display().to_string());
    Ok(files)
}

/// Runs Fig. 1 at `cfg`, writes the outputs to `out` (if given) and returns the rows.
pub fn check(cfg: &Config, out: Option<&Path>) -> Result<Vec<Row>, String> {
    let profiles = all_profiles(cfg)?;
    if let Some(dir) = out {
        write_outputs(&profiles, dir)?;
    }
    Ok(rows(&profiles))
}
