//! The outputs of the stability check: `stability_chart.csv` (every spectrum of the chart),
//! `stability_toro.csv` (every tube run), `stability_courant.csv` (every run of the Courant
//! searches), `stability_pairing.csv` (the nonlinear pairing runs), `stability_sedov.csv` (the
//! blast radius at each sample time) and `stability.png` (the pairing chart as a heat map
//! and as curves against η).

use std::path::Path;

use super::spectrum::{KernelChoice, SpectrumScheme};
use super::{Config, Results};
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
            r.error.as_deref().map(|e| format!("\"{}\"", e.replace('"', "'"))).unwrap_or_default()
        ));
    }
    files.push(write(dir, "stability_pairing.csv", &csv)?);

    let mut csv = String::from(
        "scheme,n,t,r_self_similar,r_half,r_peak,rho_max_over_4rho0,outcome\n",
    );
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
    Ok(files)
}
