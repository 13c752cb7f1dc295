//! The claims of Fig. 2 as rows: the runs against the [`super::thresholds`].

use super::scene::SchemeRun;
use super::thresholds;
use crate::report::{Cmp, Row};
use crate::variants::{CW03_GAUSS, SPH_EQ10, SPH_GAUSS};

/// The rows of Fig. 2 from the runs.
pub fn rows(runs: &[SchemeRun]) -> Vec<Row> {
    use thresholds::*;
    let mut out = Vec::new();
    let sphs: Vec<&SchemeRun> = runs
        .iter()
        .filter(|r| r.label == "sph" || r.label == SPH_EQ10)
        .collect();
    for r in runs {
        let d = &r.run;
        let name = r.label.as_str();
        let n_tag = format!("N={}", d.n);
        match name {
            "sph" | SPH_EQ10 | "cw03/exact" | CW03_GAUSS | SPH_GAUSS => {
                // The Gaussian-kernel variants are diagnostics (kernel dependence, see the
                // module docs): reported, not asserted.
                let diagnostic = name == CW03_GAUSS || name == SPH_GAUSS;
                out.push(Row::new(
                    "fig2",
                    name,
                    match name {
                        "sph" => "SPH (grad-h) damps the interface (ratio < 0.2 before 3.2 t_sc)",
                        SPH_EQ10 => "SPH (Eq. 10) damps the interface (ratio < 0.2 before 3.2)",
                        "cw03/exact" => "simplest GSPH (SPH's M4 kernel, eta 1.2) damps it too",
                        CW03_GAUSS => {
                            "diagnostic: simplest GSPH with the Gaussian kernel (eta 1.5)"
                        }
                        _ => "diagnostic: standard SPH with the Gaussian kernel (eta 1.5)",
                    },
                    format!("first t/t_sc with ratio < {SPH_LOW} ({n_tag})"),
                    d.first_below(SPH_LOW),
                    if diagnostic {
                        Cmp::Info
                    } else {
                        Cmp::Below(SPH_LOW_BY)
                    },
                ));
            }
            _ => {
                out.push(Row::new(
                    "fig2",
                    name,
                    "I02 GSPH keeps the perturbation at 2.7 t_sc",
                    format!("ratio at 2.7 t_sc ({n_tag})"),
                    d.ratio_at(2.7),
                    Cmp::Above(GSPH_AT_2_7),
                ));
                out.push(Row::new(
                    "fig2",
                    name,
                    "I02 GSPH keeps the perturbation at 4 t_sc",
                    format!("ratio at 4.0 t_sc ({n_tag})"),
                    d.ratio_at(4.0),
                    Cmp::Above(GSPH_AT_4),
                ));
                out.push(Row::new(
                    "fig2",
                    name,
                    "I02 GSPH's interface never inverts",
                    "min ratio over 0-4 t_sc",
                    d.min_ratio(),
                    Cmp::Above(0.0),
                ));
                for s in &sphs {
                    out.push(Row::new(
                        "fig2",
                        format!("{name} - {}", s.label),
                        "at 2.7 t_sc I02 GSPH's ratio exceeds SPH's by 0.5",
                        "ratio difference at 2.7 t_sc",
                        d.ratio_at(2.7) - s.run.ratio_at(2.7),
                        Cmp::Above(GAP_AT_2_7),
                    ));
                }
            }
        }
        for t in [1.3, 2.7, 4.0] {
            if name.starts_with("gsph") && t != 1.3 {
                continue; // asserted above
            }
            out.push(Row::new(
                "fig2",
                name,
                "interface amplitude (paper Fig. 2: damped by 4 t_sc in SPH, kept in GSPH)",
                format!("ratio at {t} t_sc"),
                d.ratio_at(t),
                Cmp::Info,
            ));
        }
        if name == "sph" || name == SPH_EQ10 {
            out.push(Row::new(
                "fig2",
                name,
                "SPH's interface is inverted at 4 t_sc (measured, beyond the paper's 'damped')",
                format!("ratio at 4.0 t_sc ({n_tag})"),
                d.ratio_at(4.0),
                Cmp::Below(0.0),
            ));
        }
        out.push(Row::new(
            "fig2",
            name,
            "opening of the interface (row means; the amplitude removes it)",
            "gap at 4 t_sc (upper row spacings)",
            d.gap_at(4.0),
            Cmp::Info,
        ));
        out.push(Row::new(
            "fig2",
            name,
            format!(
                "drift of the interface rows (dense row at 4 t_sc: {} of its spacing)",
                crate::report::fmt_num(d.drift_lower_at(4.0))
            ),
            "light row's mean height at 4 t_sc - at 0 (upper row spacings)",
            d.drift_upper_at(4.0),
            Cmp::Info,
        ));
        out.push(Row::new(
            "fig2",
            name,
            "first sign change of the interface amplitude",
            "first zero crossing (t/t_sc; inf = none)",
            d.first_zero(),
            Cmp::Info,
        ));
        out.push(Row::new(
            "fig2",
            name,
            format!(
                "kinetic energy that appears (at 1.3 / 2.7: {} / {})",
                crate::report::fmt_num(d.kinetic_at(1.3)),
                crate::report::fmt_num(d.kinetic_at(2.7))
            ),
            "kinetic energy at 4 t_sc",
            d.kinetic_at(4.0),
            Cmp::Info,
        ));
        out.push(Row::new(
            "fig2",
            name,
            format!("cost ({} steps)", d.steps),
            "wall-clock s",
            d.wall_s,
            Cmp::Info,
        ));
    }
    out
}
