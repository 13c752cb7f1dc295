//! The KHI ablation on the smooth shear layer of McNally et al. (2012)
//! ([`gsph::scene::shear_layer`]: density 1 | 2 | 1, velocity ±0.5, ramps of width 0.025, seed
//! v_y = 0.01 sin 4πx, λ = 0.5): the variants of [`crate::khi_ablation::VARIANTS`] at
//! [`NXS`] particles per box side (32 per wavelength; `--full` adds 16 per wavelength,
//! [`FULL_NXS`]), each run to [`T_END`] with its CPU time.
//!
//! Measured: M(t), the mean of the mode amplitudes ([`crate::khi_metrics::mode_amplitude`],
//! k = 4π) at the two interfaces y = 1/4 and 3/4, after every step; the amplitude gain
//! M([`T_END`])/M(0); and the growth rate of an exponential fitted to M over [`FIT`]. The smooth
//! layer has no closed-form rate (McNally et al. compare with a converged reference run), so
//! the variants are compared with each other and across resolution.
//!
//! Asserted, against the no-effect value 1: the force kernel at h (σ = 1) keeps more of the
//! mode at [`T_END`] than the paper's √2 h at equal resolution, η and interpolant, at every
//! resolution. nx = 64 is the cheapest resolution that decides it: at nx = 32 every I02
//! variant but the cubic loses 90-95 % of the mode by [`T_END`], and the comparison is between
//! two damped modes.

use std::path::Path;

use gsph::scene::shear_layer;

use crate::error::{Error, Result};
use crate::khi_ablation::VARIANTS;
use crate::khi_metrics::{fit_growth, mode_amplitude};
use crate::plot::{Cell, Figure, Series, Style};
use crate::record::{Record, Unit, record};
use crate::report::{Cmp, Row};
use crate::variants::parse;

const CHECK: &str = "shear-ablation";

/// Lattice sides of the main job's runs.
pub const NXS: [usize; 1] = [64];

/// Lattice sides of `--full`.
pub const FULL_NXS: [usize; 2] = [32, 64];

/// End time of the runs: the time of the amplitude quoted against resolution.
pub const T_END: f64 = 1.5;

/// The window of the growth fit: after the seed's initial adjustment, before saturation.
pub const FIT: (f64, f64) = (0.25, 1.25);

/// The mode's wavenumber, 2π/λ.
const K: f64 = 4.0 * std::f64::consts::PI;

/// M of the module documentation.
fn mode(p: &gsph::Particles<f64, 2>) -> f64 {
    let pos: Vec<[f64; 2]> = p.x.iter().map(|x| [x[0], x[1]]).collect();
    let vy: Vec<f64> = p.v.iter().map(|v| v[1]).collect();
    let vol: Vec<f64> = p.m.iter().zip(&p.rho).map(|(m, r)| m / r).collect();
    0.5 * (mode_amplitude(&pos, &vy, &vol, K, 0.25) + mode_amplitude(&pos, &vy, &vol, K, 0.75))
}

/// One run of the matrix.
#[derive(Clone, Debug)]
pub struct Entry {
    pub spec: &'static str,
    pub change: &'static str,
    pub nx: usize,
    pub record: Record,
    /// M(T_END) / M(0).
    pub gain: f64,
    /// Fitted growth rate over [`FIT`] (NaN if the fit has too few samples).
    pub rate: f64,
}

impl Entry {
    /// CPU seconds (wall seconds where the platform reports no CPU time).
    pub fn cpu_s(&self) -> f64 {
        self.record.cpu_s.unwrap_or(self.record.wall_s)
    }

    /// CPU µs per particle-step.
    pub fn us_per_particle_step(&self) -> f64 {
        crate::record::us_per_particle_step(self.cpu_s(), self.record.n, self.record.steps)
    }
}

/// Runs `variants` at every side of `nxs` to [`T_END`].
pub fn measure(variants: &[(&'static str, &'static str)], nxs: &[usize]) -> Result<Vec<Entry>> {
    let mut out = Vec::new();
    for &(spec, change) in variants {
        let parsed = parse(spec)?;
        for &nx in nxs {
            let scene = shear_layer::<f64>(nx, parsed.eta(2))?;
            let record = record(
                scene,
                &parsed,
                Unit {
                    value: 1.0,
                    name: "t",
                },
                T_END,
                &[],
                &format!("shear layer nx={nx}"),
                &mode,
            )?;
            let (m0, m1) = (record.metric[0], *record.metric.last().unwrap_or(&f64::NAN));
            let rate =
                fit_growth(&record.t, &record.metric, FIT.0, FIT.1).map_or(f64::NAN, |f| f.rate);
            out.push(Entry {
                spec,
                change,
                nx,
                gain: m1 / m0,
                rate,
                record,
            });
        }
    }
    Ok(out)
}

fn find<'a>(entries: &'a [Entry], spec: &str, nx: usize) -> Option<&'a Entry> {
    entries.iter().find(|e| e.spec == spec && e.nx == nx)
}

/// The rows: every run (reported) and the asserted width claim of the module documentation.
pub fn rows(entries: &[Entry]) -> Vec<Row> {
    let mut out = Vec::new();
    for e in entries {
        out.push(Row::new(
            CHECK,
            e.record.scheme.as_str(),
            format!(
                "shear layer, nx={} ({}; reported): growth rate over t in [{}, {}] {:.3}",
                e.nx, e.change, FIT.0, FIT.1, e.rate
            ),
            format!(
                "M({T_END}) / M(0) (N={}, {} steps, {:.1} CPU s, {:.2} us per particle-step)",
                e.record.n,
                e.record.steps,
                e.cpu_s(),
                e.us_per_particle_step()
            ),
            e.gain,
            Cmp::Info,
        ));
    }
    let (paper, narrow) = (VARIANTS[0].0, VARIANTS[1].0);
    for a in entries.iter().filter(|e| e.spec == paper) {
        if let Some(b) = find(entries, narrow, a.nx) {
            out.push(Row::new(
                CHECK,
                format!("{}/{}", b.record.scheme, a.record.scheme),
                "shear layer: the force kernel at h keeps more of the KHI mode than at sqrt2 h \
                 (equal resolution, eta, V2)",
                format!(
                    "M({T_END}) at sigma = 1 over at sigma = sqrt2 (nx={})",
                    a.nx
                ),
                b.gain / a.gain,
                Cmp::Above(1.0),
            ));
        }
    }
    out
}

/// `ablation_shear.csv` (one line per run) and `ablation_shear.png` (gain and rate against nx;
/// M(t) at the largest nx).
pub fn write_outputs(entries: &[Entry], dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut csv =
        String::from("spec,change,scheme,nx,n,steps,wall_s,cpu_s,us_per_particle_step,gain,rate\n");
    for e in entries {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{:.3},{:.3},{:.4},{:.6e},{:.6e}\n",
            e.spec,
            e.change.replace(',', ";"),
            e.record.scheme,
            e.nx,
            e.record.n,
            e.record.steps,
            e.record.wall_s,
            e.cpu_s(),
            e.us_per_particle_step(),
            e.gain,
            e.rate
        ));
    }
    let path = dir.join("ablation_shear.csv");
    std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))?;
    let by_variant = |f: &dyn Fn(&Entry) -> f64, style: Style| -> Vec<Series> {
        VARIANTS
            .iter()
            .enumerate()
            .map(|(i, &(spec, change))| Series {
                label: change.into(),
                points: entries
                    .iter()
                    .filter(|e| e.spec == spec)
                    .map(|e| (e.nx as f64, f(e)))
                    .collect(),
                style,
                colour: i,
            })
            .filter(|s| !s.points.is_empty())
            .collect()
    };
    let top = entries.iter().map(|e| e.nx).max().unwrap_or(0);
    let curves = VARIANTS
        .iter()
        .enumerate()
        .filter_map(|(i, &(spec, change))| {
            let e = find(entries, spec, top)?;
            Some(Series {
                label: change.into(),
                points: e
                    .record
                    .t
                    .iter()
                    .zip(&e.record.metric)
                    .map(|(&t, &m)| (t, m))
                    .collect(),
                style: Style::Line,
                colour: i,
            })
        })
        .collect();
    // The nx axis runs to twice the largest nx, so that the legend has the right half.
    let low = entries.iter().map(|e| e.nx).min().unwrap_or(0);
    let x_range = Some((0.75 * low as f64, 2.0 * top as f64));
    let chart = |title: String, x: &str, y: &str, log_y: bool, series: Vec<Series>| {
        let legend = series.len() > 1 && title.starts_with("amplitude");
        let mut cell = crate::plot::chart(title, x, y, log_y, series, legend);
        if let Cell::Chart(panel) = &mut cell
            && x == "nx"
        {
            panel.x_range = x_range;
        }
        cell
    };
    let fig = Figure {
        title: "KHI ablation on the smooth shear layer (McNally et al. 2012)".into(),
        rows: 1,
        cols: 3,
        cell_px: (760, 860),
        cells: vec![
            chart(
                format!("amplitude gain M({T_END}) / M(0)"),
                "nx",
                "M(1.5) / M(0)",
                true,
                by_variant(&|e| e.gain, Style::LineMarkers),
            ),
            chart(
                format!("growth rate fitted over t in [{}, {}]", FIT.0, FIT.1),
                "nx",
                "rate",
                false,
                by_variant(&|e| e.rate, Style::LineMarkers),
            ),
            chart(format!("M(t) at nx = {top}"), "t", "M", true, curves),
        ],
    };
    crate::plot::render(&fig, &dir.join("ablation_shear.png"))
}

/// Runs the matrix at `nxs`, writes the outputs to `out` (if given), returns the rows.
pub fn check(nxs: &[usize], out: Option<&Path>) -> Result<Vec<Row>> {
    let entries = measure(&VARIANTS, nxs)?;
    if let Some(dir) = out {
        write_outputs(&entries, dir)?;
    }
    Ok(rows(&entries))
}
