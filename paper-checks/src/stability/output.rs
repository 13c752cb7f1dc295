//! The outputs of the stability check: `stability_chart.csv` (every spectrum of the chart),
//! `stability_toro.csv` (every tube run), `stability_courant.csv` (every run of the Courant
//! searches), `stability_pairing.csv` (the nonlinear pairing runs), `stability_sedov.csv` (the
//! blast radius at each sample time), `stability_runs.png` (those three and the lattice
//! spectra) and `stability.png` (the pairing chart as a heat map
//! and as curves against η).

use std::path::Path;

use super::spectrum::{self, KernelChoice, Lattice, LatticeKind, SpectrumScheme};
use super::{Config, Results};
use super::{courant, pairing};
use crate::error::{Error, Result};
use crate::plot::{Cell, Figure, MapPanel, Panel, Series, Style};
use crate::render::Map;

fn write(dir: &Path, name: &str, text: &str) -> Result<String> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
    Ok(path.display().to_string())
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.9e}")).unwrap_or_default()
}

/// Writes the CSV files and the PNG into `dir`; returns their paths.
pub fn write_outputs(config: &Config, results: &Results, dir: &Path) -> Result<Vec<String>> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut files = Vec::new();
    let mut csv = String::from(
        "scheme,eta,n,min_omega2_over_c2kN2,min_omega2_lattice_sum,residual_lattice_sum,\
         residual_blocks,max_imag,asymmetry,symmetric_solver,a_rest,k_unstable_x,k_unstable_y\n",
    );
    for c in &results.chart {
        csv.push_str(&format!(
            "{},{},{},{:.9e},{},{},{:.3e},{:.3e},{:.3e},{},{:.3e},{},{}\n",
            c.scheme.label(c.eta),
            c.eta,
            config.n,
            c.min_omega2,
            opt(c.min_omega2_sum),
            opt(c.residual_sum),
            c.residual_blocks,
            c.max_imag,
            c.asymmetry,
            c.symmetric,
            c.a_rest,
            opt(c.k_unstable.map(|k| k[0])),
            opt(c.k_unstable.map(|k| k[1])),
        ));
    }
    files.push(write(dir, "stability_chart.csv", &csv)?);

    let mut csv = String::from(
        "scheme,test,t_end,completed,l1_rho_over_mean,overshoot,min_p_over_exact,tv_excess,shock_oscillation,count,error\n",
    );
    for run in results.toro.iter().chain(&results.limiters) {
        match run.outcome.metrics() {
            Some(m) => csv.push_str(&format!(
                "{},{},{},1,{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},\n",
                run.spec,
                run.test,
                run.t_end,
                m.l1_rho,
                m.overshoot,
                m.min_p,
                m.tv_excess,
                m.shock_oscillation,
                m.count
            )),
            None => csv.push_str(&format!(
                "{},{},{},0,,,,,,,\"{}\"\n",
                run.spec,
                run.test,
                run.t_end,
                run.outcome.to_string().replace('"', "'")
            )),
        }
    }
    files.push(write(dir, "stability_toro.csv", &csv)?);

    let etas = &config.etas;
    let mut cells = Vec::new();
    for &kind in &config.lattices {
        let sph = |k: KernelChoice| {
            results
                .chart
                .iter()
                .filter(move |c| c.scheme == SpectrumScheme::Sph(k) && c.lattice == kind)
        };
        if etas.len() < 2 || config.kernels.is_empty() {
            continue;
        }
        let d_eta = etas[1] - etas[0];
        let mut values = Vec::new();
        for &k in &config.kernels {
            for &e in etas {
                let v = sph(k)
                    .find(|c| (c.eta - e).abs() < 1e-9)
                    .map(|c| c.min_omega2.min(0.0))
                    .unwrap_or(f64::NAN);
                values.push(v);
            }
        }
        let worst = values
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::min);
        let map = Map {
            nx: etas.len(),
            ny: config.kernels.len(),
            lo: [etas[0] - 0.5 * d_eta, 0.0],
            pixel: d_eta,
            values,
        };
        let rows_named: Vec<&str> = config
            .kernels
            .iter()
            .map(|k| match k {
                KernelChoice::M4 => "M4",
                KernelChoice::WendlandC2 => "C2",
                KernelChoice::WendlandC4 => "C4",
                KernelChoice::Gaussian => "Gauss",
            })
            .collect();
        let heat = MapPanel {
            title: format!("{}, rows bottom-up: {}", kind.name(), rows_named.join(", ")),
            map,
            range: (worst.min(-1e-3), 0.0),
            label: "min w2 / (c2 kN2), clipped at 0".into(),
        };
        let series = config
            .kernels
            .iter()
            .enumerate()
            .map(|(i, &k)| Series {
                label: k.name().into(),
                points: sph(k).map(|c| (c.eta, c.min_omega2)).collect(),
                style: Style::LineMarkers,
                colour: i,
            })
            .collect();
        let curves = Panel {
            title: format!(
                "SPH Eq. 10, fixed h, {}x{} {}",
                config.n,
                config.n,
                kind.name()
            ),
            x_label: "eta = h / dx".into(),
            y_label: "most negative w2 / (c2 kN2)".into(),
            log_x: false,
            log_y: false,
            x_range: None,
            y_range: None,
            series,
            legend: true,
        };
        cells.push(Cell::Map(heat));
        cells.push(Cell::Chart(curves));
    }
    if !cells.is_empty() {
        let fig = Figure {
            title: "Pairing instability: linear spectrum of a lattice at rest (w2 < 0 grows)"
                .into(),
            rows: cells.len() / 2,
            cols: 2,
            cell_px: (900, 520),
            cells,
        };
        let path = dir.join("stability.png");
        crate::plot::render(&fig, &path)?;
        files.push(path.display().to_string());
    }
    let mut csv = String::from("scheme,test,courant,error_over_reference,stable,stopped\n");
    for search in &results.courant {
        for p in &search.points {
            let (ratio, stopped) = match &p.error {
                Ok(e) => (format!("{:.6e}", e / search.reference), String::new()),
                Err(e) => (String::new(), format!("\"{}\"", e.replace('"', "'"))),
            };
            csv.push_str(&format!(
                "{},{},{},{ratio},{},{stopped}\n",
                search.spec,
                search.test.name(),
                p.courant,
                p.stable
            ));
        }
    }
    files.push(write(dir, "stability_courant.csv", &csv)?);

    let mut csv = String::from(
        "kernel,eta,linear_min_omega2,t_end,min_pair_end,min_pair_min,t_paired,density_scatter,mach_rms,steps,seconds,error\n",
    );
    for r in &results.pairing {
        csv.push_str(&format!(
            "{},{},{:.6e},{},{:.6e},{:.6e},{},{:.6e},{:.6e},{},{:.2},{}\n",
            r.cell.kernel.name(),
            r.cell.eta,
            r.linear,
            r.t,
            r.min_pair_end,
            r.min_pair_min,
            opt(r.t_paired),
            r.density_scatter,
            r.mach_rms,
            r.steps,
            r.seconds,
            r.error
                .as_deref()
                .map(|e| format!("\"{}\"", e.replace('"', "'")))
                .unwrap_or_default()
        ));
    }
    files.push(write(dir, "stability_pairing.csv", &csv)?);

    let mut csv =
        String::from("scheme,n,t,r_self_similar,r_half,r_peak,rho_max_over_4rho0,outcome\n");
    for r in &results.sedov {
        for smp in &r.samples {
            csv.push_str(&format!(
                "{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},\"{}\"\n",
                r.spec,
                r.n,
                smp.t,
                smp.r_self_similar,
                smp.r_half,
                smp.r_peak,
                smp.rho_max / 4.0,
                r.outcome
            ));
        }
    }
    files.push(write(dir, "stability_sedov.csv", &csv)?);
    let mut csv = String::from(
        "scheme,n,a_rest,omega2_mode,weight_mode,omega2_rayleigh,omega2_mean,min_omega2,unstable_weight,abs_weight,t0_mode,t0_stable,t0_linear,t0_measured,t0_measured_small\n",
    );
    for m in &results.interface {
        csv.push_str(&format!(
            "{},{},{:.4e},{:.6e},{:.4},{:.6e},{:.6e},{:.6e},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{}\n",
            m.scheme.spec(),
            m.n,
            m.a_rest,
            m.dominant.omega2,
            m.dominant.weight,
            m.omega2_rayleigh,
            m.omega2_mean,
            m.min_omega2,
            m.unstable_weight,
            m.abs_weight,
            m.t0_mode,
            m.t0_stable,
            m.t0_linear,
            m.t0_measured,
            opt(m.t0_measured_small)
        ));
    }
    if !results.interface.is_empty() {
        files.push(write(dir, "stability_interface.csv", &csv)?);
    }
    if !(results.courant.is_empty() && results.sedov.is_empty() && results.pairing.is_empty()) {
        let path = dir.join("stability_runs.png");
        crate::plot::render(&runs_figure(config, results), &path)?;
        files.push(path.display().to_string());
    }
    Ok(files)
}

fn line(label: &str, points: Vec<(f64, f64)>, style: Style, colour: usize) -> Series {
    Series {
        label: label.into(),
        points,
        style,
        colour,
    }
}

fn panel(title: &str, x: &str, y: &str, log_y: bool, series: Vec<Series>) -> Cell {
    crate::plot::chart(title, x, y, log_y, series, true)
}

/// `stability_runs.png`: the Courant searches, the Sedov radii, the nonlinear pairing runs and
/// the lattice-sum spectra of M4 and Wendland C4 at η = 1.35.
fn runs_figure(config: &Config, results: &Results) -> Figure {
    let mut courant: Vec<Series> = results
        .courant
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .filter_map(|p| p.error.as_ref().ok().map(|e| (p.courant, e / s.reference)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            line(
                &format!("{} {}", s.spec, s.test.name()),
                pts,
                Style::LineMarkers,
                i,
            )
        })
        .collect();
    let c_hi = courant::SCAN[courant::SCAN.len() - 1];
    courant.push(line(
        "stability limit (x2)",
        vec![(0.0, courant::GROWTH), (c_hi, courant::GROWTH)],
        Style::Dashed,
        0,
    ));
    let mut sedov: Vec<Series> = results
        .sedov
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let pts = r
                .samples
                .iter()
                .map(|s| (s.t, s.r_half / s.r_self_similar))
                .collect();
            line(&format!("{} n={}", r.spec, r.n), pts, Style::LineMarkers, i)
        })
        .collect();
    if let Some(t) = results.sedov.first().map(|r| r.t_end) {
        sedov.push(line(
            "self-similar",
            vec![(0.0, 1.0), (t, 1.0)],
            Style::Dashed,
            0,
        ));
    }
    let mut pairing: Vec<Series> = KernelChoice::ALL
        .iter()
        .enumerate()
        .map(|(i, &k)| {
            let pts = results
                .pairing
                .iter()
                .filter(|r| r.cell.kernel == k)
                .map(|r| (r.cell.eta, r.min_pair_end))
                .collect();
            line(k.name(), pts, Style::LineMarkers, i)
        })
        .filter(|s| !s.points.is_empty())
        .collect();
    pairing.push(line(
        "paired below",
        vec![(1.0, pairing::PAIRED), (2.5, pairing::PAIRED)],
        Style::Dashed,
        0,
    ));
    let hex = Lattice::new(LatticeKind::Hexagonal, config.n).ok();
    let spectra: Vec<Series> = [KernelChoice::M4, KernelChoice::WendlandC4]
        .iter()
        .enumerate()
        .filter_map(|(i, &k)| {
            let lattice = hex?;
            let sum = spectrum::lattice_sum(k, lattice, SPECTRUM_ETA);
            let kn = std::f64::consts::PI;
            let pts = lattice
                .wavevectors()
                .flat_map(|q| {
                    let w = sum.omega2(&q);
                    let scale = sum.p0 / sum.rho0 * kn * kn;
                    w.map(|z| (q.norm() / kn, z.re / scale))
                })
                .collect();
            Some(line(
                &format!("{} eta={SPECTRUM_ETA}", k.name()),
                pts,
                Style::Markers,
                i,
            ))
        })
        .collect();
    Figure {
        title: "Stability: Courant limits, Sedov blast, nonlinear pairing, lattice spectra".into(),
        rows: 2,
        cols: 2,
        cell_px: (900, 560),
        cells: vec![
            panel(
                "Courant search (force criterion off)",
                "Courant number C",
                "error / error at C = 0.1",
                true,
                courant,
            ),
            panel(
                "2-D Sedov blast: front half-height radius",
                "t",
                "R / (xi0 (E t^2/rho0)^(1/4))",
                false,
                sedov,
            ),
            panel(
                "Nonlinear pairing, standard SPH, t = 200 dx/c",
                "eta = h / dx",
                "min pair distance / d at the end",
                false,
                pairing,
            ),
            panel(
                &format!(
                    "Lattice-sum spectrum, SPH Eq. 10, {0}x{0} hexagonal",
                    config.n
                ),
                "|k| / k_N",
                "w2 / (c2 kN2)",
                false,
                spectra,
            ),
        ],
    }
}

/// η of the spectra of `stability_runs.png`: M4's deepest pairing mode of the chart.
const SPECTRUM_ETA: f64 = 1.35;
