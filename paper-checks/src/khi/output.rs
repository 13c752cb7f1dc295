//! Outputs of the KHI checks: the mode amplitude against time (CSV, PNG, with the linear-theory
//! line) and SPH-interpolated maps of density or pressure at the snapshot times (PNG).

use std::path::Path;
use std::sync::Arc;

use gsph::kernel::CubicSpline;
use gsph::scene::khi::Khi;

use super::analysis::{frame_at, growth, theory_rate};
use super::run::KhiRun;
use crate::error::{Error, Result};
use crate::plot::{Cell, Figure, MapPanel, Panel, Series, Style};
use crate::render::{View, render};

/// The field a map shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    Density,
    Pressure,
}

/// Writes `<name>_mode.csv` (scheme, t/τ_KH, M/v_shear) and `<name>_mode.png` (M/v_shear on a
/// log axis, with the theory's e^{σt} through the paper's scheme's fit at the window start).
pub fn write_mode(setup: &Khi, runs: &[Arc<KhiRun>], dir: &Path, name: &str) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut csv = String::from("scheme,columns,t_over_tau_kh,mode_over_v_shear\n");
    for r in runs {
        for (t, a) in r.t.iter().zip(&r.amp) {
            csv.push_str(&format!("{},{},{t:.6e},{a:.9e}\n", r.scheme, r.columns));
        }
    }
    let path = dir.join(format!("{name}_mode.csv"));
    std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))?;
    let t_end = runs
        .iter()
        .filter_map(|r| r.t.last())
        .fold(0.0f64, |a, &b| a.max(b));
    let mut series: Vec<Series> = runs
        .iter()
        .enumerate()
        .map(|(k, r)| Series {
            label: format!("{}, {} columns, N = {}", r.scheme, r.columns, r.n),
            points: r.t.iter().copied().zip(r.amp.iter().copied()).collect(),
            style: Style::Line,
            colour: k,
        })
        .collect();
    if let Some(r) = runs.first() {
        let g = growth(r);
        if let Some(f) = g.fit {
            let sigma = theory_rate(setup);
            let t0 = g.window.0;
            let a0 = f.a0 * (f.rate * t0).exp();
            let t1 = t0 + (0.5f64 / a0).ln() / sigma;
            series.push(Series {
                label: format!("linear theory, sigma tau_KH = {sigma:.2}"),
                points: vec![
                    (t0, a0),
                    (t1.min(t_end), a0 * (sigma * (t1.min(t_end) - t0)).exp()),
                ],
                style: Style::Dashed,
                colour: 6,
            });
        }
    }
    let n = runs.first().map_or(0, |r| r.n);
    let fig = Figure {
        title: format!("KHI 1:{}: amplitude of the seeded mode, N = {n}", setup.chi),
        rows: 1,
        cols: 1,
        cell_px: (1000, 650),
        cells: vec![Cell::Chart(Panel {
            title: String::new(),
            x_label: "t / tau_KH".into(),
            y_label: "M / v_shear".into(),
            log_x: false,
            log_y: true,
            x_range: Some((0.0, t_end)),
            y_range: None,
            series,
            legend: true,
        })],
    };
    crate::plot::render(&fig, &dir.join(format!("{name}_mode.png")))
}

/// Writes `<name>_<field>.png`: one row of maps per run, one column per time in `times`
/// (τ_KH), each the field interpolated with the M4 kernel at the particles' h (normalised
/// form), 400 pixels across the box; a shared colour range per figure.
pub fn write_maps(
    setup: &Khi,
    runs: &[Arc<KhiRun>],
    times: &[f64],
    field: Field,
    dir: &Path,
    name: &str,
) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let view = View {
        lo: [0.0, -setup.height],
        hi: [setup.width, setup.height],
        nx: 400,
        period_x: Some(setup.width),
        normalised: true,
    };
    let (range, label, what) = match field {
        Field::Density => ((setup.rho_u, setup.rho_l()), "density", "density"),
        Field::Pressure => ((0.9 * setup.p0, 1.1 * setup.p0), "pressure", "pressure"),
    };
    let mut cells = Vec::new();
    for r in runs {
        for &t in times {
            let Some(f) = frame_at(r, t) else {
                continue;
            };
            let q = match field {
                Field::Density => &f.rho,
                Field::Pressure => &f.p,
            };
            let map = render(&CubicSpline, &f.pos, q, &f.volumes(), &f.h, &view);
            cells.push(Cell::Map(MapPanel {
                title: format!("{}  t = {t:.1} tau_KH", r.scheme),
                map,
                range,
                label: label.into(),
            }));
        }
    }
    let n = runs.first().map_or(0, |r| r.n);
    let fig = Figure {
        title: format!("KHI 1:{}: {what}, N = {n}", setup.chi),
        rows: runs.len().max(1),
        cols: times.len().max(1),
        cell_px: (520, 480),
        cells,
    };
    crate::plot::render(&fig, &dir.join(format!("{name}_{what}.png")))
}
