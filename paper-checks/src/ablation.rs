//! Ablation of Figs. 1 and 2: which ingredient of Godunov SPH removes the spurious force at a
//! density step in pressure equilibrium, and which keeps the perturbed interface of Fig. 2.
//!
//! The scene and the metric are those of [`crate::fig1`]: one force evaluation on lattices with
//! a density step R : 1 (R = 2, 10; 1-D and 2-D) at uniform pressure, and the peak of the
//! row-mean normal acceleration in physical units P₀/(ρ_l Δ_l) ([`Profile::peak_physical`],
//! independent of η), at the figure's finest light resolution a = 41.
//!
//! # Factors
//!
//! - **Momentum equation**: Eq. 10 SPH (`sph/…/gradh=off`), grad-h SPH (`sph`), the simplest
//!   GSPH (CW03: the SPH momentum equation with P* from a Riemann solver, `cw03/exact`), and
//!   I02's Eq. 17 with V²_ij from the point (1/ρ_i ρ_j-type, no convolution), linear or cubic
//!   interpolant of 1/ρ (`gsph1/exact/<interpolant>`).
//! - **Kernel**: M4, Wendland C2, Wendland C4, Gaussian for the SPH forms; I02's interpolants
//!   and σ are derived for the Gaussian only.
//! - **Force-kernel width**: h for the SPH forms, σh with σ = 1 or √2 for I02
//!   ([`gsph::Gsph::kernel_scale`]). I02 with the point interpolant and σ = 1 is the simplest
//!   GSPH with the Gaussian kernel, so that cell is the CW03 entry.
//! - **η** = 1.2, 1.5, 2.0 (h = η (m/ρ)^{1/D}).
//!
//! # Effects
//!
//! The effect of a factor is the ratio of the peak at one level to the peak at a reference
//! level with every other factor equal (like against like), summarised per case by its range
//! over the other factors' levels ([`effects`]). Static state: P* = P₀ for every pair (the
//! Riemann problems are contacts), so the solver and the order do not enter.
//!
//! # Contrast 1:100
//!
//! [`contrast_cases`] (1-D and 2-D at 1:[`CONTRAST`]) for [`contrast_variants`]: the peak
//! force of each scheme over Eq. 10 SPH's at the same contrast, beside the same ratio at 1:2
//! and 1:10, where each scheme stops working (reported, [`contrast_rows`]).
//!
//! # Fig. 2
//!
//! The damping test of [`crate::fig2`] (N = 2520, to 4 t_sc) for a subset of the matrix
//! ([`damping_variants`]: Eq. 10 SPH with each kernel, CW03 with the Gaussian, I02 first
//! order with each V² and width, each at the three η): the interface amplitude ratio at 2.7 and
//! 4 t_sc. Effects are differences of the ratio at 4 t_sc (the ratio changes sign when the
//! interface inverts), like against like.

use std::path::Path;

use crate::error::{Error, Result};
use crate::fig1::{Case, Profile, profile};
use crate::fig2::DampingRun;
use crate::plot::{Cell, Figure, Panel, Series, Style};
use crate::report::{Cmp, Row};

/// Light resolution of the ablation (the finest of [`crate::fig1::Config::default`]).
pub const A: usize = 41;
/// The η levels.
pub const ETAS: [f64; 3] = [1.2, 1.5, 2.0];
/// The kernels of the SPH forms (spec tokens).
pub const KERNELS: [&str; 4] = ["m4", "wendland-c2", "wendland-c4", "gaussian"];
/// The SPH-form momentum equations.
pub const SPH_FORMS: [Equation; 3] = [Equation::Eq10, Equation::GradH, Equation::Cw03];
/// I02's interpolants of 1/ρ.
pub const INTERPOLANTS: [&str; 3] = ["point", "linear", "cubic"];

/// The momentum equation of a variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Equation {
    /// Eq. 10 SPH (no grad-h terms).
    Eq10,
    /// SPH with grad-h terms.
    GradH,
    /// The simplest GSPH (SPH momentum equation, P* of the exact solver).
    Cw03,
    /// I02's Eq. 17 with the named interpolant of 1/ρ.
    I02(&'static str),
}

impl Equation {
    /// Short name in rows and CSV.
    pub fn name(&self) -> String {
        match self {
            Equation::Eq10 => "eq10".into(),
            Equation::GradH => "gradh".into(),
            Equation::Cw03 => "cw03".into(),
            Equation::I02(i) => format!("i02-{i}"),
        }
    }
}

/// One cell of the matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    pub equation: Equation,
    pub kernel: &'static str,
    /// Force-kernel scale σ (1 for the SPH forms).
    pub sigma: f64,
    pub eta: f64,
}

impl Variant {
    /// I02 (Gaussian) with interpolant `i`, force-kernel scale σ and η.
    pub fn i02(i: &'static str, sigma: f64, eta: f64) -> Self {
        Variant {
            equation: Equation::I02(i),
            kernel: "gaussian",
            sigma,
            eta,
        }
    }

    /// An SPH-form momentum equation with `kernel` at width h.
    pub fn sph_form(equation: Equation, kernel: &'static str, eta: f64) -> Self {
        Variant {
            equation,
            kernel,
            sigma: 1.0,
            eta,
        }
    }

    /// The variant as measured: I02's point form at σ = 1 is the CW03 Gaussian entry.
    fn measured(&self) -> Variant {
        if self.equation == Equation::I02("point") && self.sigma == 1.0 {
            Variant {
                equation: Equation::Cw03,
                ..self.clone()
            }
        } else {
            self.clone()
        }
    }

    /// `equation,kernel,sigma,eta` for the CSV files.
    fn csv_fields(&self) -> String {
        format!(
            "{},{},{:.6},{}",
            self.equation.name(),
            self.kernel,
            self.sigma,
            self.eta
        )
    }

    /// The scheme spec of the variant ([`gsph::select`]).
    pub fn spec(&self) -> String {
        let (k, e) = (self.kernel, self.eta);
        match self.equation {
            Equation::Eq10 => format!("sph/kernel={k}/eta={e}/gradh=off"),
            Equation::GradH => format!("sph/kernel={k}/eta={e}"),
            Equation::Cw03 => format!("cw03/exact/kernel={k}/eta={e}"),
            Equation::I02(i) => {
                let s = if self.sigma == 1.0 { "1" } else { "sqrt2" };
                format!("gsph1/exact/{i}/eta={e}/sigma={s}")
            }
        }
    }
}

/// Every variant of the matrix: the SPH forms × kernels × η, then I02 × interpolant × σ × η
/// without the point form at σ = 1 (the CW03 Gaussian entry).
pub fn variants() -> Vec<Variant> {
    let mut out = Vec::new();
    for equation in SPH_FORMS {
        for kernel in KERNELS {
            for eta in ETAS {
                out.push(Variant::sph_form(equation, kernel, eta));
            }
        }
    }
    for i in INTERPOLANTS {
        for sigma in [1.0, std::f64::consts::SQRT_2] {
            if i == "point" && sigma == 1.0 {
                continue;
            }
            for eta in ETAS {
                out.push(Variant::i02(i, sigma, eta));
            }
        }
    }
    out
}

/// A variant measured on one case.
#[derive(Clone, Debug)]
pub struct Entry {
    pub variant: Variant,
    pub case: Case,
    pub profile: Profile,
}

impl Entry {
    /// The peak force in P₀/(ρ_l Δ_l).
    pub fn peak(&self) -> f64 {
        self.profile.peak_physical()
    }
}

/// The four cases: 1-D and 2-D, 1:2 and 1:10, at [`A`].
pub fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for dim in [1, 2] {
        for ratio in [2.0, 10.0] {
            out.push(Case { dim, ratio, a: A });
        }
    }
    out
}

/// The contrast cases: 1-D and 2-D at 1:[`CONTRAST`], at [`A`].
pub fn contrast_cases() -> Vec<Case> {
    [1, 2]
        .map(|dim| Case {
            dim,
            ratio: CONTRAST,
            a: A,
        })
        .to_vec()
}

/// The density ratio beyond the paper's of the contrast cases.
pub const CONTRAST: f64 = 100.0;

/// The variants of the contrast cases, each scheme as the paper ran it and the ingredients that
/// matter at 1:2 and 1:10: Eq. 10 and grad-h SPH and CW03 with M4 (η = 1.2), Eq. 10 SPH with
/// the Gaussian (η = 1.5), I02 with each V² at σ = √2 and the linear V² at σ = 1 (η = 1.5).
/// The first is the reference of [`contrast_rows`].
pub fn contrast_variants() -> Vec<Variant> {
    let mut out = vec![
        Variant::sph_form(Equation::Eq10, "m4", 1.2),
        Variant::sph_form(Equation::GradH, "m4", 1.2),
        Variant::sph_form(Equation::Cw03, "m4", 1.2),
        Variant::sph_form(Equation::Eq10, "gaussian", PAPER_ETA),
    ];
    out.extend(paper_variants());
    out.push(Variant::i02("linear", 1.0, PAPER_ETA));
    out
}

/// Where each scheme stops working (reported): on each contrast case, the peak force of each of
/// [`contrast_variants`] over that of Eq. 10 SPH with M4 at the same density ratio, beside the
/// same ratio at 1:2 and 1:10 (from `entries`, where measured).
pub fn contrast_rows(entries: &[Entry]) -> Vec<Row> {
    let v = contrast_variants();
    let reference = &v[0];
    let ratio_at = |case: Case, w: &Variant| {
        Some(peak_of(entries, case, w)? / peak_of(entries, case, reference)?)
    };
    let mut out = Vec::new();
    for case in contrast_cases() {
        for w in &v {
            let lower: Vec<String> = [2.0, 10.0]
                .iter()
                .map(|&ratio| {
                    let c = Case { ratio, ..case };
                    match ratio_at(c, w) {
                        Some(r) => format!("1:{ratio} {r:.3}"),
                        None => format!("1:{ratio} -"),
                    }
                })
                .collect();
            let peak = peak_of(entries, case, w).unwrap_or(f64::NAN);
            out.push(Row::new(
                "ablation",
                w.spec(),
                format!(
                    "{}-D 1:{}: spurious force over Eq. 10 SPH (M4, eta 1.2) at the same contrast \
                     ({}); peak {peak:.3e} P0/(rho_l dx_l)",
                    case.dim,
                    case.ratio,
                    lower.join(", ")
                ),
                format!("peak force ratio to Eq. 10 SPH (a={})", case.a),
                ratio_at(case, w).unwrap_or(f64::NAN),
                Cmp::Info,
            ));
        }
    }
    out
}

/// Measures `variants` on every case.
pub fn measure(cases: &[Case], variants: &[Variant]) -> Result<Vec<Entry>> {
    let mut out = Vec::new();
    for &case in cases {
        for variant in variants.iter().cloned() {
            let profile = profile(&variant.spec(), case)?;
            out.push(Entry {
                variant,
                case,
                profile,
            });
        }
    }
    Ok(out)
}

/// The peak of the variant `v` on `case` (None if it was not measured).
fn peak_of(entries: &[Entry], case: Case, v: &Variant) -> Option<f64> {
    let v = v.measured();
    entries
        .iter()
        .find(|e| e.case == case && e.variant == v)
        .map(Entry::peak)
}

/// One like-against-like comparison: the factor, its two levels, and the peak ratio
/// level / reference for each setting of the other factors.
#[derive(Clone, Debug)]
pub struct Effect {
    pub factor: &'static str,
    pub level: String,
    pub reference: String,
    pub case: Case,
    /// (the other factors, ratio)
    pub ratios: Vec<(String, f64)>,
}

impl Effect {
    fn range(&self) -> (f64, f64) {
        self.ratios
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, r)| {
                (lo.min(*r), hi.max(*r))
            })
    }
}

/// The like-against-like effects of every factor on `case`.
pub fn effects(entries: &[Entry], case: Case) -> Vec<Effect> {
    let sqrt2 = std::f64::consts::SQRT_2;
    let mut out = Vec::new();
    let mut push =
        |factor, level: String, reference: String, pairs: Vec<(String, Variant, Variant)>| {
            let ratios = pairs
                .into_iter()
                .filter_map(|(what, a, b)| {
                    Some((
                        what,
                        peak_of(entries, case, &a)? / peak_of(entries, case, &b)?,
                    ))
                })
                .collect();
            out.push(Effect {
                factor,
                level,
                reference,
                case,
                ratios,
            });
        };
    let (i02, sph) = (Variant::i02, Variant::sph_form);
    // V² of I02 against the point form, at the same width and η.
    for i in ["linear", "cubic"] {
        let pairs = [1.0, sqrt2]
            .iter()
            .flat_map(|&s| {
                ETAS.map(|e| {
                    (
                        format!("sigma={s:.3} eta={e}"),
                        i02(i, s, e),
                        i02("point", s, e),
                    )
                })
            })
            .collect();
        push("V2 interpolant", i.to_string(), "point".into(), pairs);
    }
    // Force-kernel width √2h against h, at the same V² and η.
    let pairs = INTERPOLANTS
        .iter()
        .flat_map(|&i| ETAS.map(|e| (format!("{i} eta={e}"), i02(i, sqrt2, e), i02(i, 1.0, e))))
        .collect();
    push("force-kernel width", "sqrt2 h".into(), "h".into(), pairs);
    // Kernel of Eq. 10 SPH against M4, at the same η.
    for k in &KERNELS[1..] {
        let pairs = ETAS
            .map(|e| {
                (
                    format!("eta={e}"),
                    sph(Equation::Eq10, k, e),
                    sph(Equation::Eq10, "m4", e),
                )
            })
            .to_vec();
        push("kernel (Eq. 10 SPH)", k.to_string(), "m4".into(), pairs);
    }
    // η 2.0 against 1.2 for every momentum equation and kernel.
    let mut pairs = Vec::new();
    for equation in SPH_FORMS {
        for k in KERNELS {
            pairs.push((
                format!("{} {k}", equation.name()),
                sph(equation, k, 2.0),
                sph(equation, k, 1.2),
            ));
        }
    }
    for i in INTERPOLANTS {
        for s in [1.0, sqrt2] {
            pairs.push((
                format!("i02-{i} sigma={s:.3}"),
                i02(i, s, 2.0),
                i02(i, s, 1.2),
            ));
        }
    }
    push("eta", "2.0".into(), "1.2".into(), pairs);
    // The momentum equation at the same kernel (Gaussian), width h and η, against Eq. 10.
    for (name, eq) in [
        ("gradh", Equation::GradH),
        ("cw03", Equation::Cw03),
        ("i02-linear", Equation::I02("linear")),
        ("i02-cubic", Equation::I02("cubic")),
    ] {
        let pairs = ETAS
            .map(|e| {
                (
                    format!("gaussian eta={e}"),
                    sph(eq, "gaussian", e),
                    sph(Equation::Eq10, "gaussian", e),
                )
            })
            .to_vec();
        push(
            "momentum equation (Gaussian at h)",
            name.into(),
            "eq10".into(),
            pairs,
        );
    }
    out
}

/// The variants of the Fig. 2 part: Eq. 10 SPH × kernel × η, CW03 with the Gaussian × η, I02
/// × V² × width × η (the point form at σ = 1 being the CW03 entry).
pub fn damping_variants() -> Vec<Variant> {
    variants()
        .into_iter()
        .filter(|v| match v.equation {
            Equation::Eq10 => true,
            Equation::Cw03 => v.kernel == "gaussian",
            Equation::GradH => false,
            Equation::I02(_) => true,
        })
        .collect()
}

/// A variant's damping run.
#[derive(Clone, Debug)]
pub struct DampingEntry {
    pub variant: Variant,
    pub run: DampingRun,
    /// CPU seconds of the run, all threads (set-up included; `None` where the platform does
    /// not report CPU time).
    pub cpu_s: Option<f64>,
}

impl DampingEntry {
    /// The cost: CPU µs per particle-step (wall-clock µs where no CPU time is reported).
    pub fn us_per_particle_step(&self) -> f64 {
        let s = self.cpu_s.unwrap_or(self.run.wall_s);
        1e6 * s / (self.run.n as f64 * self.run.steps.max(1) as f64)
    }
}

/// Runs the damping test (to 4 t_sc at `nx` upper columns) for `variants`.
pub fn measure_damping(nx: usize, variants: &[Variant]) -> Result<Vec<DampingEntry>> {
    variants
        .iter()
        .map(|v| {
            let spec = crate::variants::parse(&v.spec())?;
            let before = gsph::timing::process_cpu_time();
            let run = crate::fig2::run_damping(&spec, nx, 4.0)?;
            let cpu_s = before
                .zip(gsph::timing::process_cpu_time())
                .map(|(a, b)| (b - a).as_secs_f64());
            Ok(DampingEntry {
                variant: v.clone(),
                run,
                cpu_s,
            })
        })
        .collect()
}

/// The damping run of `v` (the point form at σ = 1 is the CW03 entry).
fn run_of<'a>(entries: &'a [DampingEntry], v: &Variant) -> Option<&'a DampingRun> {
    let v = v.measured();
    entries.iter().find(|e| e.variant == v).map(|e| &e.run)
}

/// The rows of the Fig. 2 part: asserted, at the paper's configuration the linear and the cubic
/// V² keep more of the interface at 4 t_sc than the point form (difference of the ratios > 0,
/// the no-effect value; the runs are deterministic); reported, the range of each factor's
/// effect over the other factors.
pub fn damping_rows(entries: &[DampingEntry], nx: usize) -> Vec<Row> {
    let sqrt2 = std::f64::consts::SQRT_2;
    let r4 = |v: &Variant| run_of(entries, v).map(|r| r.ratio_at(4.0));
    let i02 = Variant::i02;
    let mut out = Vec::new();
    let v = paper_variants();
    if let Some(point) = r4(&v[0]) {
        for w in &v[1..] {
            let (Some(r), Equation::I02(name)) = (r4(w), w.equation) else {
                continue;
            };
            out.push(Row::new(
                "ablation",
                w.spec(),
                format!(
                    "Fig. 2: the {name} V2 keeps more of the interface at 4 t_sc than the point \
                     form at the same kernel, width sqrt2 h and eta = {PAPER_ETA}"
                ),
                format!("ratio at 4 t_sc, {name} - point (nx={nx})"),
                r - point,
                Cmp::Above(0.0),
            ));
        }
    }
    let range = |d: Vec<f64>| {
        d.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            })
    };
    let mut effects: Vec<(String, Vec<f64>)> = Vec::new();
    for i in ["linear", "cubic"] {
        let d = [1.0, sqrt2]
            .iter()
            .flat_map(|&s| ETAS.map(|e| (s, e)))
            .filter_map(|(s, e)| Some(r4(&i02(i, s, e))? - r4(&i02("point", s, e))?))
            .collect();
        effects.push((format!("V2 interpolant {i} - point"), d));
    }
    let d = INTERPOLANTS
        .iter()
        .flat_map(|&i| ETAS.map(|e| (i, e)))
        .filter_map(|(i, e)| Some(r4(&i02(i, sqrt2, e))? - r4(&i02(i, 1.0, e))?))
        .collect();
    effects.push(("force-kernel width sqrt2 h - h".into(), d));
    for k in &KERNELS[1..] {
        let sph = |kernel, eta| Variant::sph_form(Equation::Eq10, kernel, eta);
        let d = ETAS
            .iter()
            .filter_map(|&e| Some(r4(&sph(k, e))? - r4(&sph("m4", e))?))
            .collect();
        effects.push((format!("kernel (Eq. 10 SPH) {k} - m4"), d));
    }
    for (name, d) in effects.into_iter().filter(|(_, d)| !d.is_empty()) {
        let n = d.len();
        let (lo, hi) = range(d);
        for (value, end) in [(lo, "min"), (hi, "max")] {
            out.push(Row::new(
                "ablation",
                name.clone(),
                format!(
                    "Fig. 2: ratio at 4 t_sc, difference with other factors equal ({n} settings)"
                ),
                format!("{end} over the other factors (nx={nx})"),
                value,
                Cmp::Info,
            ));
        }
    }
    out
}

/// Writes `ablation_fig2.csv` (each variant's ratio at 2.7 and 4 t_sc) and `ablation_fig2.png`.
fn write_damping_csv(entries: &[DampingEntry], nx: usize, dir: &Path) -> Result<()> {
    let mut csv = String::from(
        "equation,kernel,sigma,eta,spec,ratio_2_7,ratio_4,n,steps,wall_s,cpu_s,\
         us_per_particle_step\n",
    );
    for e in entries {
        let v = &e.variant;
        csv.push_str(&format!(
            "{},{},{:.9e},{:.9e},{},{},{:.3},{},{:.3}\n",
            v.csv_fields(),
            v.spec(),
            e.run.ratio_at(2.7),
            e.run.ratio_at(4.0),
            e.run.n,
            e.run.steps,
            e.run.wall_s,
            e.cpu_s.map_or(String::new(), |c| format!("{c:.3}")),
            e.us_per_particle_step()
        ));
    }
    let path = dir.join("ablation_fig2.csv");
    std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))?;
    crate::plot::render(&damping_figure(entries, nx), &dir.join("ablation_fig2.png"))
}

/// η of the paper's I02 scheme (the library's default for the GSPH families).
pub const PAPER_ETA: f64 = 1.5;

/// The three I02 variants of the paper's configuration (Gaussian, σ = √2, η = 1.5) that differ
/// only in V²: point, linear, cubic.
pub fn paper_variants() -> Vec<Variant> {
    INTERPOLANTS
        .iter()
        .map(|&i| Variant::i02(i, std::f64::consts::SQRT_2, PAPER_ETA))
        .collect()
}

/// The asserted rows: at the paper's configuration ([`paper_variants`]) the linear and the cubic
/// V² give a smaller peak force than the point form, on every case. The threshold is the
/// no-effect value 1; the measurement's own scatter is round-off (the scene's two mirror-image
/// interfaces agree to 2e-14, rows of [`crate::fig1`]), so the point form itself, whose ratio
/// is 1, fails these rows.
pub fn asserted_rows(entries: &[Entry], cases: &[Case]) -> Vec<Row> {
    let v = paper_variants();
    let mut out = Vec::new();
    for &case in cases {
        let tag = format!("{}-D 1:{}", case.dim, case.ratio);
        let Some(point) = peak_of(entries, case, &v[0]) else {
            continue;
        };
        for w in &v[1..] {
            let Some(peak) = peak_of(entries, case, w) else {
                continue;
            };
            let Equation::I02(name) = w.equation else {
                continue;
            };
            out.push(Row::new(
                "ablation",
                w.spec(),
                format!(
                    "{tag}: the {name} V2 (Eq. 17) lowers the spurious force below the point form \
                     at the same kernel, width sqrt2 h and eta = {PAPER_ETA}"
                ),
                format!("peak force ratio {name} / point (a={})", case.a),
                peak / point,
                Cmp::Below(1.0),
            ));
        }
    }
    out
}

/// The rows of the ablation: the asserted rows, then each effect's range per case (reported).
pub fn rows(entries: &[Entry], cases: &[Case]) -> Vec<Row> {
    let mut out = asserted_rows(entries, cases);
    for &case in cases {
        let tag = format!("{}-D 1:{}", case.dim, case.ratio);
        for e in effects(entries, case) {
            let (lo, hi) = e.range();
            for (value, end) in [(lo, "min"), (hi, "max")] {
                out.push(Row::new(
                    "ablation",
                    format!("{} {} / {}", e.factor, e.level, e.reference),
                    format!(
                        "{tag}: peak force ratio, other factors equal ({} settings)",
                        e.ratios.len()
                    ),
                    format!("{end} over the other factors (a={})", case.a),
                    value,
                    Cmp::Info,
                ));
            }
        }
    }
    out
}

/// The series of the figure: (label, equation, kernel, σ).
const PLOTTED: [(&str, Equation, &str, f64); 8] = [
    ("Eq. 10 SPH, M4", Equation::Eq10, "m4", 1.0),
    ("Eq. 10 SPH, Gaussian", Equation::Eq10, "gaussian", 1.0),
    ("CW03 = I02 point, h", Equation::Cw03, "gaussian", 1.0),
    (
        "I02 point, sqrt2 h",
        Equation::I02("point"),
        "gaussian",
        std::f64::consts::SQRT_2,
    ),
    ("I02 linear, h", Equation::I02("linear"), "gaussian", 1.0),
    (
        "I02 linear, sqrt2 h",
        Equation::I02("linear"),
        "gaussian",
        std::f64::consts::SQRT_2,
    ),
    ("I02 cubic, h", Equation::I02("cubic"), "gaussian", 1.0),
    (
        "I02 cubic, sqrt2 h",
        Equation::I02("cubic"),
        "gaussian",
        std::f64::consts::SQRT_2,
    ),
];

/// One chart of the figures: `value` of each [`PLOTTED`] series against η (dashed: width h,
/// solid: √2 h). With the legend, the y range leaves a band above the data for it.
fn chart(
    title: String,
    y_label: &str,
    value: impl Fn(&Variant) -> Option<f64>,
    legend: bool,
    y_range: Option<(f64, f64)>,
) -> Cell {
    let series: Vec<Series> = PLOTTED
        .iter()
        .enumerate()
        .map(|(k, &(label, equation, kernel, sigma))| Series {
            label: label.into(),
            points: ETAS
                .iter()
                .filter_map(|&eta| {
                    let v = Variant {
                        equation,
                        kernel,
                        sigma,
                        eta,
                    };
                    value(&v).map(|p| (eta, p))
                })
                .collect(),
            style: if sigma == 1.0 && k >= 2 {
                Style::Dashed
            } else {
                Style::LineMarkers
            },
            colour: k,
        })
        .collect();
    let values = series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
    let (lo, hi) = values.fold((0.0f64, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
    let top = if legend {
        hi + 1.6 * (hi - lo)
    } else {
        hi + 0.05 * (hi - lo)
    };
    Cell::Chart(Panel {
        title,
        x_label: "eta".into(),
        y_label: y_label.into(),
        log_x: false,
        log_y: false,
        x_range: Some((1.1, 2.1)),
        y_range: y_range.or(Some((lo - 0.05 * (hi - lo), top))),
        series,
        legend,
    })
}

/// `ablation_fig1.png`: the peak force against η per case, one line per momentum equation,
/// V² and width.
fn figure(entries: &[Entry], cases: &[Case]) -> Figure {
    let cells = cases
        .iter()
        .enumerate()
        .map(|(panel, &case)| {
            chart(
                format!("{}-D, 1:{} (a = {})", case.dim, case.ratio, case.a),
                "peak |a_n| rho_l Delta_l / P",
                |v| peak_of(entries, case, v),
                panel == 0,
                None,
            )
        })
        .collect();
    Figure {
        title: "Fig. 1 ablation: spurious force at a density step by momentum equation, V2 and \
                force-kernel width"
            .into(),
        rows: 2,
        cols: 2,
        cell_px: (900, 620),
        cells,
    }
}

/// `ablation_fig2.png`: the Fig. 2 amplitude ratio at 2.7 and 4 t_sc against η.
fn damping_figure(entries: &[DampingEntry], nx: usize) -> Figure {
    let cells = [2.7, 4.0]
        .iter()
        .enumerate()
        .map(|(panel, &t)| {
            // Values beyond the range (a growing interface) run along the top edge.
            let legend = panel == 0;
            chart(
                format!("Fig. 2 damping test (nx = {nx}): ratio at {t} t_sc"),
                "interface amplitude / initial",
                |v| run_of(entries, v).map(|r| r.ratio_at(t)),
                legend,
                Some((-0.6, if legend { 2.2 } else { 1.2 })),
            )
        })
        .collect();
    Figure {
        title: "Fig. 2 ablation: interface kept by momentum equation, V2 and force-kernel width"
            .into(),
        rows: 1,
        cols: 2,
        cell_px: (900, 620),
        cells,
    }
}

/// Writes `ablation_fig1.csv` (every variant on every case), `ablation_effects.csv` and
/// `ablation_fig1.png`.
pub fn write_outputs(entries: &[Entry], cases: &[Case], dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut csv = String::from(
        "equation,kernel,sigma,eta,dim,ratio,a,spec,peak_physical,first_light_a_n,net_force\n",
    );
    for e in entries {
        let v = &e.variant;
        csv.push_str(&format!(
            "{},{},{},{},{},{:.9e},{:.9e},{:.3e}\n",
            v.csv_fields(),
            e.case.dim,
            e.case.ratio,
            e.case.a,
            v.spec(),
            e.peak(),
            e.profile.first_light,
            e.profile.net_force
        ));
    }
    let path = dir.join("ablation_fig1.csv");
    std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))?;
    let mut csv = String::from("dim,ratio,factor,level,reference,other_factors,peak_ratio\n");
    for &case in cases {
        for e in effects(entries, case) {
            for (what, r) in &e.ratios {
                csv.push_str(&format!(
                    "{},{},{},{},{},{},{:.9e}\n",
                    case.dim, case.ratio, e.factor, e.level, e.reference, what, r
                ));
            }
        }
    }
    let path = dir.join("ablation_effects.csv");
    std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))?;
    crate::plot::render(&figure(entries, cases), &dir.join("ablation_fig1.png"))
}

/// Runs the ablation (Fig. 2 part at `nx` upper columns), writes its outputs to `out` (if
/// given) and returns its rows.
pub fn check(nx: usize, out: Option<&Path>) -> Result<Vec<Row>> {
    let cases = cases();
    let mut entries = measure(&cases, &variants())?;
    entries.extend(measure(&contrast_cases(), &contrast_variants())?);
    let damping = measure_damping(nx, &damping_variants())?;
    if let Some(dir) = out {
        write_outputs(&entries, &cases, dir)?;
        write_damping_csv(&damping, nx, dir)?;
    }
    let mut rows = rows(&entries, &cases);
    rows.extend(contrast_rows(&entries));
    rows.extend(damping_rows(&damping, nx));
    Ok(rows)
}
