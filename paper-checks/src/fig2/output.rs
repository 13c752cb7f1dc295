//! The outputs of Fig. 2: the amplitude and kinetic-energy curves (CSV, PNG) and the particle
//! snapshots at the paper's times (CSV, PNG, and a PNG zoomed on the interface).

use std::path::Path;

use super::analysis::DampingRun;
use super::scene::SchemeRun;
use super::{L, SNAPSHOTS};
use crate::error::{Error, Result};
use crate::plot::{Cell, Figure, Panel, Scatter, Series, Style};

/// Writes `fig2_curves.csv`, `fig2_curves.png`, `fig2_snapshots.png`, `fig2_snapshots_zoom.png`
/// and `fig2_snapshots.csv` into `dir`.
pub fn write_outputs(runs: &[SchemeRun], dir: &Path, suffix: &str) -> Result<Vec<String>> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut files = Vec::new();
    // Curves.
    let mut csv = String::from("scheme,t_over_tsc,ratio,kinetic\n");
    for r in runs {
        for k in 0..r.run.times.len() {
            csv.push_str(&format!(
                "{},{:.6e},{:.9e},{:.9e}\n",
                r.label, r.run.times[k], r.run.ratio[k], r.run.kinetic[k]
            ));
        }
    }
    let path = dir.join(format!("fig2_curves{suffix}.csv"));
    std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))?;
    files.push(path.display().to_string());
    let mut snap_csv = String::from("scheme,t_over_tsc,x,y,layer\n");
    for r in runs {
        for s in &r.snapshots {
            for &(x, y, l) in &s.points {
                snap_csv.push_str(&format!(
                    "{},{:.3},{:.6e},{:.6e},{}\n",
                    r.label, s.t, x, y, l
                ));
            }
        }
    }
    let path = dir.join(format!("fig2_snapshots{suffix}.csv"));
    std::fs::write(&path, snap_csv).map_err(|e| Error::io(&path, e))?;
    files.push(path.display().to_string());

    let n = runs.first().map(|r| r.run.n).unwrap_or(0);
    let series = |f: &dyn Fn(&DampingRun) -> Vec<(f64, f64)>| -> Vec<Series> {
        runs.iter()
            .enumerate()
            .map(|(k, r)| Series {
                label: r.label.clone(),
                points: f(&r.run),
                style: Style::Line,
                colour: k,
            })
            .collect()
    };
    let mut ratio_series = series(&DampingRun::ratio_curve);
    ratio_series.push(Series {
        label: String::new(),
        points: vec![(0.0, 0.0), (4.0, 0.0)],
        style: Style::Dashed,
        colour: 6,
    });
    let curves = Figure {
        title: format!("Fig. 2: perturbation damping, 1:2 layers, N = {n}"),
        rows: 1,
        cols: 2,
        cell_px: (900, 600),
        cells: vec![
            Cell::Chart(Panel {
                title: "interface amplitude / initial (cos 2x mode)".into(),
                x_label: "t / t_sc".into(),
                y_label: "ratio".into(),
                log_x: false,
                log_y: false,
                x_range: Some((0.0, 4.0)),
                y_range: None,
                series: ratio_series,
                legend: true,
            }),
            Cell::Chart(Panel {
                title: "kinetic energy".into(),
                x_label: "t / t_sc".into(),
                y_label: "sum m v^2 / 2".into(),
                log_x: false,
                log_y: true,
                x_range: Some((0.0, 4.0)),
                y_range: None,
                series: series(&|d| {
                    d.times
                        .iter()
                        .copied()
                        .zip(d.kinetic.iter().copied())
                        .filter(|p| p.1 > 0.0)
                        .collect()
                }),
                legend: true,
            }),
        ],
    };
    let path = dir.join(format!("fig2_curves{suffix}.png"));
    crate::plot::render(&curves, &path)?;
    files.push(path.display().to_string());

    // Snapshots: rows = schemes, columns = times (the paper has two schemes as columns).
    for (zoom, name, cell) in [
        (false, "fig2_snapshots", (440u32, 470u32)),
        (true, "fig2_snapshots_zoom", (620u32, 300u32)),
    ] {
        let mut cells = Vec::new();
        for r in runs {
            for &t in &SNAPSHOTS {
                let Some(s) = r.snapshots.iter().find(|s| (s.t - t).abs() < 1e-6) else {
                    continue;
                };
                let yr = if zoom { (-0.35, 0.35) } else { (-L, L) };
                cells.push(Cell::Scatter(Scatter {
                    title: format!("{}  t = {:.1} t_sc", r.label, t),
                    points: s
                        .points
                        .iter()
                        .filter(|p| p.1 >= yr.0 && p.1 <= yr.1)
                        .copied()
                        .collect(),
                    x_range: (-L, L),
                    y_range: yr,
                    dot_px: if zoom { 4 } else { 2 },
                }));
            }
        }
        let fig = Figure {
            title: format!(
                "Fig. 2 snapshots{} (blue: upper rho=1, orange: lower rho=2), N = {n}",
                if zoom { ", |y| < 0.35" } else { "" }
            ),
            rows: runs.len().max(1),
            cols: SNAPSHOTS.len(),
            cell_px: cell,
            cells,
        };
        let path = dir.join(format!("{name}{suffix}.png"));
        crate::plot::render(&fig, &path)?;
        files.push(path.display().to_string());
    }
    Ok(files)
}
