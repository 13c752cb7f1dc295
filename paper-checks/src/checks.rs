//! The table of checks the binary runs: one entry per figure of the paper.

use std::path::Path;

use crate::error::Result;
use crate::report::Row;
use crate::{
    ablation, fig1, fig2, fig3, fig5, fig6, fig7, khi_ablation, shear_ablation, stability,
};

/// Settings shared by the checks (from the command line).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    /// Fig. 2 resolution: upper-layer columns.
    pub nx: usize,
    /// KHI resolution (Figs. 3-6): upper-layer columns.
    pub khi_columns: usize,
    /// Blob resolution (Fig. 7): particles of the glass tile.
    pub glass_n: usize,
    /// The paper's resolution and the costly extensions (`--full`): Fig. 2 at 1:100, the KHI
    /// ablations at three and two resolutions.
    pub full: bool,
    /// The quick run (`--quick`): the figures only (unless a check is named), the KHI ablations
    /// at their lowest resolution only.
    pub quick: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            nx: fig2::NX_DEFAULT,
            khi_columns: fig3::COLUMNS,
            glass_n: fig7::GLASS_N,
            full: false,
            quick: false,
        }
    }
}

impl Settings {
    /// The quick run (`--quick`): Fig. 2 at [`fig2::NX_QUICK`], the KHI at
    /// [`fig3::QUICK_COLUMNS`] (Fig. 5 at [`fig5::QUICK_COLUMNS`]), the blob at
    /// [`fig7::QUICK_GLASS_N`]; the claims that need more resolution may fail.
    pub fn quick() -> Self {
        Self {
            nx: fig2::NX_QUICK,
            khi_columns: fig3::QUICK_COLUMNS,
            glass_n: fig7::QUICK_GLASS_N,
            quick: true,
            ..Self::default()
        }
    }

    /// The paper's resolution (`--full`): N ≈ 10^5 in the KHI 1:2 and blob scenes.
    pub fn full() -> Self {
        Self {
            khi_columns: fig3::FULL_COLUMNS,
            glass_n: fig7::FULL_GLASS_N,
            full: true,
            ..Self::default()
        }
    }
}

/// One check: its name (`--check <name>`), what it runs, and the run itself, which writes its
/// CSV and PNG files into the folder (if given) and returns its rows.
pub struct Check {
    pub name: &'static str,
    /// Help text, one or more lines.
    pub about: &'static str,
    /// Whether `--quick` runs it when no `--check` is given: the paper's figures (Figs. 1-7).
    pub figure: bool,
    pub run: fn(&Settings, Option<&Path>) -> Result<Vec<Row>>,
}

/// Every check, in the order the binary runs them.
pub static CHECKS: [Check; 12] = [
    Check {
        name: "fig1",
        about: "force across a density step in pressure equilibrium (1-D, 2-D;\n\
                1:2 and 1:10; standard SPH, CW03, I02 GSPH linear/cubic)",
        figure: true,
        run: |_, out| fig1::check(&fig1::Config::default(), out),
    },
    Check {
        name: "fig2",
        about: "perturbation damping test of section 3.2 to 4 t_sc",
        figure: true,
        run: |s, out| fig2::check(s.nx, out),
    },
    Check {
        name: "fig2-contrast",
        about: "the fig2 damping test between layers 1:10 (I02 GSPH's claim, its\n\
                convergence with resolution; every scheme at 1:2/1:10, with --full 1:100)",
        figure: false,
        run: |s, out| fig2::contrast::check(s.full, out),
    },
    Check {
        name: "fig3",
        about: "KHI between layers 1:2 to 2 tau_KH (growth rate against linear theory,\n\
                roll-up; I02 GSPH, standard SPH, first-order GSPH, CW03)",
        figure: true,
        run: |s, out| fig3::check(s.khi_columns, out),
    },
    Check {
        name: "fig4",
        about: "pressure noise at the interface of the fig3 runs (I02 GSPH against SPH)",
        figure: true,
        run: |s, out| fig3::check_pressure(s.khi_columns, out),
    },
    Check {
        name: "fig5",
        about: "KHI between layers 1:10 to 1.25 tau_KH (I02 GSPH, standard SPH)",
        figure: true,
        run: |s, out| fig5::check(fig5_columns(s), out),
    },
    Check {
        name: "fig6",
        about: "the fig3 KHI on a lattice rotated by 45 degrees (I02 GSPH)",
        figure: true,
        run: |s, out| fig6::check(s.khi_columns, out),
    },
    Check {
        name: "fig7",
        about: "blob test to 8 tau_cc: cloud fraction of I02 GSPH against standard SPH",
        figure: true,
        run: |s, out| fig7::check(s.glass_n, out),
    },
    Check {
        name: "stability",
        about: "linear spectrum of a lattice at rest (faer; pairing chart kernel x eta),\n\
                Toro's tests 1-5 for every scheme and solver, limiter oscillations at Sod",
        figure: false,
        run: |_, out| stability::check(&stability::Config::standard()?, out),
    },
    Check {
        name: "ablation",
        about: "the fig1 force and the fig2 damping for momentum equation x kernel x\n\
                force-kernel width x eta: which factor moves the result (like against like)",
        figure: false,
        run: |s, out| ablation::check(s.nx, out),
    },
    Check {
        name: "khi-ablation",
        about: "growth rate of the fig3 KHI mode for I02 GSPH with one ingredient changed\n\
                at a time, and SPH, at 32/48 columns (--full: 32/48/64; --columns or\n\
                --quick: one resolution), against CPU time",
        figure: false,
        run: |s, out| khi_ablation::check(&khi_ablation_columns(s), out),
    },
    Check {
        name: "shear-ablation",
        about: "the khi-ablation variants on the smooth shear layer at nx = 64 (--full: 32\n\
                and 64; --nx: that one; --quick: 32) to t = 1.5: amplitude gain and growth\n\
                rate against CPU time",
        figure: false,
        run: |s, out| shear_ablation::check(&shear_ablation_nxs(s), out),
    },
];

/// Resolutions of the KHI ablation: `--columns` alone where given, [`fig3::QUICK_COLUMNS`]
/// with `--quick`, [`khi_ablation::FULL_COLUMNS`] with `--full`, else [`khi_ablation::COLUMNS`].
fn khi_ablation_columns(s: &Settings) -> Vec<usize> {
    if s.full {
        khi_ablation::FULL_COLUMNS.to_vec()
    } else if s.quick || s.khi_columns != fig3::COLUMNS {
        vec![s.khi_columns]
    } else {
        khi_ablation::COLUMNS.to_vec()
    }
}

/// Upper columns of Fig. 5: [`fig5::QUICK_COLUMNS`] with `--quick` unless `--columns` is given,
/// else the KHI resolution.
fn fig5_columns(s: &Settings) -> usize {
    if s.quick && s.khi_columns == fig3::QUICK_COLUMNS {
        fig5::QUICK_COLUMNS
    } else {
        s.khi_columns
    }
}

/// Lattice sides of the shear ablation: `--nx` alone where given, the smallest of
/// [`shear_ablation::FULL_NXS`] with `--quick`, all of them with `--full`, else
/// [`shear_ablation::NXS`].
fn shear_ablation_nxs(s: &Settings) -> Vec<usize> {
    if s.full {
        shear_ablation::FULL_NXS.to_vec()
    } else if s.quick {
        shear_ablation::FULL_NXS[..1].to_vec()
    } else if s.nx != fig2::NX_DEFAULT {
        vec![s.nx]
    } else {
        shear_ablation::NXS.to_vec()
    }
}

/// The check called `name`.
pub fn find(name: &str) -> Option<&'static Check> {
    CHECKS.iter().find(|c| c.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolutions_follow_the_flags() {
        let with = |f: fn(&mut Settings)| {
            let mut s = Settings::default();
            f(&mut s);
            (
                khi_ablation_columns(&s),
                shear_ablation_nxs(&s),
                fig5_columns(&s),
            )
        };
        assert_eq!(with(|_| ()), (vec![32, 48], vec![64], 64));
        assert_eq!(
            with(|s| *s = Settings::full()),
            (vec![32, 48, 64], vec![32, 64], 240)
        );
        assert_eq!(with(|s| *s = Settings::quick()), (vec![32], vec![32], 24));
        assert_eq!(
            with(|s| {
                s.khi_columns = 96;
                s.nx = 128;
            }),
            (vec![96], vec![128], 96)
        );
        assert_eq!(
            with(|s| {
                *s = Settings::quick();
                s.khi_columns = 40;
            }),
            (vec![40], vec![32], 40)
        );
    }
}
