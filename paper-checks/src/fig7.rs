//! Figure 7: the blob test (CIN10 §4.4, after Agertz et al. 2007), I02 GSPH and standard SPH.
//!
//! The sentences checked: *"three fingers develop due to the Rayleigh–Taylor and
//! Richtmyer–Meshkov instabilities ... Finally, the blob is destroyed"* for GSPH, against A07's
//! *"the standard SPH codes show only compression of the blob"*, so that *"the blob survives for
//! a very long time"*. Measured by the cloud fraction of A07 (the mass still dense and cold,
//! [`Blob::cloud_fraction`]) against t/τ_cc, to 2.5 τ_KH,blob = 8 τ_cc; asserted: I02 GSPH
//! keeps less of the blob than standard SPH at the end.
//!
//! # Scene
//!
//! [`Blob::cin10`]: box [−2, 30] × [−6, 6], periodic; a blob of radius 1 and density 10 at rest
//! in a wind of density 1, sound speed 1, Mach 5; pressure equilibrium. Both media are copies of
//! one periodic glass of `glass_n` particles ([`gsph::scene::glass`]) in tiles of side 4
//! (ambient) and 4/√10 (blob), so every particle has the same mass; N ≈ 25.8 `glass_n`
//! (the paper's N = 100 827 at `glass_n` ≈ 3 910).

use std::path::Path;
use std::sync::Arc;

use gsph::kernel::CubicSpline;
use gsph::scene::blob::Blob;
use gsph::scene::glass::{Glass, GlassConfig};

use crate::error::{Error, Result};
use crate::memo::Memo;
use crate::plot::{Cell, Figure, MapPanel, Panel, Series, Style};
use crate::record::{Record, Unit, record};
use crate::render::{View, render};
use crate::report::{Cmp, Row};
use crate::variants::parse;

/// The schemes: the paper's first, standard SPH second.
pub const SCHEMES: [&str; 2] = ["gsph2/exact/linear/minmod", "sph"];
/// The paper's snapshot times (τ_cc), Fig. 7.
pub const SNAPSHOTS: [f64; 6] = [1.0, 3.0, 4.0, 5.0, 6.0, 7.0];
/// End of the runs: 2.5 τ_KH,blob = 8 τ_cc.
pub const T_END: f64 = 8.0;
/// Particles of the glass tile at the default resolution.
pub const GLASS_N: usize = 256;
/// ... of `--quick`, and of `--full` (N = 100 900, the paper's 7688 + 93139).
pub const QUICK_GLASS_N: usize = 128;
pub const FULL_GLASS_N: usize = 3910;
/// Glass tiles of the resolution study (`--study`): N ≈ 3 300, 6 600, 13 200.
pub const STUDY_GLASS_N: [usize; 3] = [128, 256, 512];

/// The periodic glass of `n` particles, made once per process.
pub fn glass(n: usize) -> Result<Arc<Glass<2>>> {
    static GLASSES: Memo<Glass<2>> = Memo::new();
    GLASSES.get_or(n.to_string(), || Ok(Glass::generate(&GlassConfig::new(n))?))
}

/// One blob run: the record of the cloud fraction and the blob's particle count.
#[derive(Clone, Debug)]
pub struct BlobRun {
    pub record: Record,
    pub glass_n: usize,
    pub n_blob: usize,
}

impl BlobRun {
    /// The cloud fraction at the end of the run ([`T_END`]), NaN for an empty record.
    pub fn end_fraction(&self) -> f64 {
        self.record.metric.last().copied().unwrap_or(f64::NAN)
    }
}

/// The run of `spec` at `glass_n` to [`T_END`], once per process.
pub fn run(spec: &str, glass_n: usize) -> Result<Arc<BlobRun>> {
    static RUNS: Memo<BlobRun> = Memo::new();
    let spec = parse(spec)?;
    RUNS.get_or(format!("{spec}|{glass_n}"), || {
        let setup = Blob::cin10();
        let scene = setup.build::<f64>(&*glass(glass_n)?, spec.eta(2))?;
        let n_blob = scene.particles.tag.iter().filter(|&&t| t == 1).count();
        let record = record(
            scene,
            &spec,
            Unit {
                value: setup.tau_cc(),
                name: "tau_cc",
            },
            T_END,
            &SNAPSHOTS,
            &format!("blob, glass of {glass_n}"),
            &|p| setup.cloud_fraction(p),
        )?;
        Ok(BlobRun {
            record,
            glass_n,
            n_blob,
        })
    })
}

/// Runs Fig. 7 at `glass_n`, writes its outputs into `out` (if given), returns the rows.
pub fn check(glass_n: usize, out: Option<&Path>) -> Result<Vec<Row>> {
    let runs = SCHEMES
        .iter()
        .map(|s| run(s, glass_n))
        .collect::<Result<Vec<_>>>()?;
    if let Some(dir) = out {
        write_cloud(&runs, dir)?;
        write_maps(&runs, dir)?;
    }
    Ok(rows(&Blob::cin10(), &*glass(glass_n)?, &runs))
}

/// The resolution study: both schemes at each of [`STUDY_GLASS_N`], one row per run with the
/// cloud fraction at [`T_END`] and one per resolution with the ratio the check asserts at the
/// default resolution; writes `fig7_study.csv` into `out` (if given).
pub fn study(out: Option<&Path>) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    let mut csv = String::from("scheme,glass_n,n,n_blob,steps,wall_s,cloud_fraction_end,t_half\n");
    for glass_n in STUDY_GLASS_N {
        let runs = SCHEMES
            .iter()
            .map(|s| run(s, glass_n))
            .collect::<Result<Vec<_>>>()?;
        for r in &runs {
            let rec = &r.record;
            csv.push_str(&format!(
                "{},{glass_n},{},{},{},{:.3},{:.6e},{:.6e}\n",
                rec.scheme,
                rec.n,
                r.n_blob,
                rec.steps,
                rec.wall_s,
                r.end_fraction(),
                time_below(rec, 0.5)
            ));
            rows.push(Row::new(
                "fig7-study",
                rec.scheme.as_str(),
                "resolution study: cloud fraction at 2.5 tau_KH,blob",
                format!(
                    "cloud fraction at t = {T_END} tau_cc (glass of {glass_n}, N={}, blob {})",
                    rec.n, r.n_blob
                ),
                r.end_fraction(),
                Cmp::Info,
            ));
        }
        if let [gsph, sph] = &runs[..] {
            rows.push(Row::new(
                "fig7-study",
                format!("{}/{}", gsph.record.scheme, sph.record.scheme),
                "resolution study: I02 GSPH's cloud fraction over standard SPH's",
                format!("cloud fraction ratio at {T_END} tau_cc (glass of {glass_n})"),
                gsph.end_fraction() / sph.end_fraction(),
                Cmp::Info,
            ));
        }
    }
    if let Some(dir) = out {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let path = dir.join("fig7_study.csv");
        std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))?;
    }
    Ok(rows)
}

/// The first time (τ_cc) at which the cloud fraction falls below `level`, NaN if it never does.
pub fn time_below(r: &Record, level: f64) -> f64 {
    r.t.iter()
        .zip(&r.metric)
        .find(|&(_, &f)| f < level)
        .map_or(f64::NAN, |(&t, _)| t)
}

/// The rows of Fig. 7: time scales, the glass, and per scheme the cloud fraction at the end and
/// the time it halves; asserted: I02 GSPH's end fraction below standard SPH's.
pub fn rows(setup: &Blob, glass: &Glass<2>, runs: &[Arc<BlobRun>]) -> Vec<Row> {
    let mut out = vec![
        Row::new(
            "fig7",
            "-",
            "tau_cc of Eq. 26 from the stated parameters (the paper states 0.63)",
            "tau_cc",
            setup.tau_cc(),
            Cmp::Info,
        ),
        Row::new(
            "fig7",
            "-",
            "tau_KH,blob of Eq. 27 (1.6 x 2 tau_cc)",
            "tau_KH,blob",
            setup.tau_kh(),
            Cmp::Info,
        ),
        Row::new(
            "fig7",
            "-",
            "glass initial conditions (relaxed to a density scatter below 1 %)",
            format!("rms rho/mean - 1 of the glass of {} particles", glass.len()),
            glass.scatter,
            Cmp::Info,
        ),
    ];
    for r in runs {
        let rec = &r.record;
        let tag = format!("N={}, blob {}", rec.n, r.n_blob);
        out.push(Row::new(
            "fig7",
            rec.scheme.as_str(),
            "cloud fraction (A07: rho > 0.64 rho_blob, T < 0.9 T_ambient) at the start",
            format!("cloud fraction at t = 0 ({tag})"),
            rec.metric.first().copied().unwrap_or(f64::NAN),
            Cmp::Info,
        ));
        out.push(Row::new(
            "fig7",
            rec.scheme.as_str(),
            "cloud fraction at 2.5 tau_KH,blob (reported)",
            format!("cloud fraction at t = {T_END} tau_cc ({tag})"),
            r.end_fraction(),
            Cmp::Info,
        ));
        out.push(Row::new(
            "fig7",
            rec.scheme.as_str(),
            "time the blob loses half its mass (reported)",
            format!("first t / tau_cc with cloud fraction < 0.5 ({tag})"),
            time_below(rec, 0.5),
            Cmp::Info,
        ));
        out.push(Row::new(
            "fig7",
            rec.scheme.as_str(),
            "cost (reported)",
            format!(
                "wall seconds for {} steps to {T_END} tau_cc ({tag})",
                rec.steps
            ),
            rec.wall_s,
            Cmp::Info,
        ));
    }
    if let [gsph, sph, ..] = runs {
        out.push(Row::new(
            "fig7",
            format!("{}/{}", gsph.record.scheme, sph.record.scheme),
            "I02 GSPH destroys the blob faster than standard SPH (A07's contrast)",
            format!(
                "cloud fraction ratio at {T_END} tau_cc (glass of {})",
                gsph.glass_n
            ),
            gsph.end_fraction() / sph.end_fraction(),
            Cmp::Below(1.0),
        ));
    }
    out
}

/// Writes `fig7_cloud.csv` (scheme, t/τ_cc, cloud fraction) and `fig7_cloud.png`.
pub fn write_cloud(runs: &[Arc<BlobRun>], dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut csv = String::from("scheme,glass_n,t_over_tau_cc,cloud_fraction\n");
    for r in runs {
        for (t, f) in r.record.t.iter().zip(&r.record.metric) {
            csv.push_str(&format!(
                "{},{},{t:.6e},{f:.9e}\n",
                r.record.scheme, r.glass_n
            ));
        }
    }
    let path = dir.join("fig7_cloud.csv");
    std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))?;
    let series = runs
        .iter()
        .enumerate()
        .map(|(k, r)| Series {
            label: format!("{}, N = {}", r.record.scheme, r.record.n),
            points: r
                .record
                .t
                .iter()
                .copied()
                .zip(r.record.metric.iter().copied())
                .collect(),
            style: Style::Line,
            colour: k,
        })
        .collect();
    let fig = Figure {
        title: "Blob test: mass of the dense cold cloud".into(),
        rows: 1,
        cols: 1,
        cell_px: (1000, 650),
        cells: vec![Cell::Chart(Panel {
            title: String::new(),
            x_label: "t / tau_cc".into(),
            y_label: "cloud fraction".into(),
            log_x: false,
            log_y: false,
            x_range: Some((0.0, T_END)),
            y_range: Some((0.0, 1.2)),
            series,
            legend: true,
        })],
    };
    crate::plot::render(&fig, &dir.join("fig7_cloud.png"))
}

/// Writes `fig7_density.png`: √ρ (the paper maps the square root of the column density)
/// interpolated with the M4 kernel (normalised form) over [−2, 14] × [−4, 4], one row per run,
/// one column per snapshot.
pub fn write_maps(runs: &[Arc<BlobRun>], dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let setup = Blob::cin10();
    let view = View {
        lo: [-2.0, -4.0],
        hi: [14.0, 4.0],
        nx: 480,
        period_x: Some(setup.hi[0] - setup.lo[0]),
        normalised: true,
    };
    let mut cells = Vec::new();
    for r in runs {
        for f in &r.record.frames {
            let q: Vec<f64> = f.rho.iter().map(|r| r.sqrt()).collect();
            let map = render(&CubicSpline, &f.pos, &q, &f.volumes(), &f.h, &view);
            cells.push(Cell::Map(MapPanel {
                title: format!("{}  t = {:.0} tau_cc", r.record.scheme, f.t),
                map,
                range: (
                    setup.rho_ambient.sqrt(),
                    (setup.chi * setup.rho_ambient).sqrt(),
                ),
                label: "sqrt(density)".into(),
            }));
        }
    }
    let fig = Figure {
        title: format!(
            "Blob test: sqrt(density), N = {}",
            runs.first().map_or(0, |r| r.record.n)
        ),
        rows: runs.len().max(1),
        cols: SNAPSHOTS.len(),
        cell_px: (560, 320),
        cells,
    };
    crate::plot::render(&fig, &dir.join("fig7_density.png"))
}
