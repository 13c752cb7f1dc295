//! The outputs of Fig. 1: `fig1_<case>.csv` (the profiles at the finest resolution) and
//! `fig1.png` (acceleration, density and pressure against s/h_l).

use std::path::Path;

use super::SCHEMES;
use super::analysis::{Profile, ProfileRow};
use crate::error::{Error, Result};
use crate::plot::{Cell, Figure, Panel, Series, Style};
use crate::variants::SPH_EQ10;

/// Writes `fig1_<case>.csv` (every scheme's profile at the finest resolution) and `fig1.png`.
pub fn write_outputs(profiles: &[Profile], dir: &Path) -> Result<Vec<String>> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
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
        std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))?;
        files.push(path.display().to_string());

        let window = |r: &&ProfileRow| r.s.abs() <= 6.0;
        // gsph2 equals gsph1 in this static state (P* = P0 for any reconstruction of ρ);
        let plotted = &SCHEMES[..6];
        let accel: Vec<Series> = set
            .iter()
            .filter(|p| plotted.contains(&p.scheme.as_str()))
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
            let sn = p.scheme.as_str();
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
    crate::plot::render(&fig, &path)?;
    files.push(path.display().to_string());
    Ok(files)
}
