//! The claims of Fig. 1 as rows: the measured profiles against the thresholds of the figure's
//! module docs.

use super::analysis::Profile;
use super::scene::labels;
use super::{CUBIC_2D_MAX_RATIO, FAR_BOUND, FAR_H, NET_FORCE_BOUND, SCHEMES, SPH_PEAK_RANGE};
use crate::report::{Cmp, Row};
use crate::variants::{CW03_GAUSS, SPH_EQ10};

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
                format!(
                    "{tag}: {what} repulsion peak (0.13-0.26 at 1:2 from an independent Eq.-10 calculation)"
                ),
                format!("max light-row a_n h_l rho_l/P ({res})"),
                sph.peak_light,
                // The range is for Eq. 10 at 1:2; grad-h SPH and 1:10 are reported.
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
                    format!(
                        "{tag}: {what} force grows as 1/h (the step scene is self-similar in a, \
                         so this holds by construction; see the fixed-width convergence rows)"
                    ),
                    format!("max/min - 1 of repulsion peak*h, a={}", a_list.join(",")),
                    hi / lo - 1.0,
                    Cmp::Info,
                ));
            }
        }
        for other in SCHEMES.into_iter().filter(|&s| s != SPH_EQ10) {
            let Some(g) = finest(&of(other)) else {
                continue;
            };
            let ratio_phys = g.peak_physical() / sph.peak_physical();
            // Asserted at 1:2; 1:10 is reported (see the module docs).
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
        let all: Vec<Profile> = labels().iter().filter_map(|s| finest(&of(s))).collect();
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
            format!("{tag}: the two mirror-image interfaces agree (to round-off)"),
            "|peak_B/peak_A - 1|",
            v,
            Cmp::Info,
        ));
    }
    out
}
