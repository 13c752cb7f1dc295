//! The measured quantities of Fig. 1: the row-mean normal acceleration profile about each
//! interface, its peaks, the net force, the far field and the pressure deviation.

use gsph::nalgebra::SVector;

use super::scene::{Raw, Scene};
use super::{Case, FAR_H, P0};

/// One lattice row (particles of equal x) with its means.
#[derive(Clone, Debug)]
pub struct ProfileRow {
    /// Distance from the interface in units of h_l (positive into the light side).
    pub s: f64,
    /// Row-mean normal acceleration a_n h_l ρ_l / P₀.
    pub a: f64,
    /// Largest |a_n| h_l ρ_l / P₀ in the row.
    pub a_max: f64,
    /// Row-mean ρ / ρ_l.
    pub rho: f64,
    /// Row-mean P / P₀.
    pub p: f64,
    /// Row-mean h / h_l.
    pub h: f64,
}

/// The measured force of one scheme on one step.
#[derive(Clone, Debug)]
pub struct Profile {
    pub scheme: String,
    pub case: Case,
    pub n: usize,
    /// The nominal light-side smoothing length h_l = η Δ_l.
    pub h_l: f64,
    /// Interface at x = T_d (light at larger x): rows within the slabs' half thicknesses.
    pub rows: Vec<ProfileRow>,
    /// The same for the interface at x = 0 ≡ L.
    pub rows_b: Vec<ProfileRow>,
    /// Peak |row mean| of a_n h_l ρ_l/P₀ over all rows, the larger of the two interfaces, and
    /// its position s/h_l.
    pub peak: f64,
    pub peak_s: f64,
    /// Peak |row mean| at interface A and at interface B separately.
    pub peak_a: f64,
    pub peak_b: f64,
    /// Repulsion peak: the largest row-mean a_n h_l ρ_l/P₀ on the light side (s > 0, positive =
    /// pushed away from the step), the larger of the two interfaces.
    pub peak_light: f64,
    /// Peak of the row maxima (individual particles).
    pub peak_particle: f64,
    /// Row-mean a_n h_l ρ_l/P₀ of the first light row and of the first dense row (interface A).
    pub first_light: f64,
    pub first_dense: f64,
    /// |Σ m a| / Σ m |a|.
    pub net_force: f64,
    /// max |a| h_l ρ_l / P₀ over particles further than 8 h_l from both interfaces.
    pub far: f64,
    /// The same between 4 h_l and 8 h_l.
    pub tail: f64,
    /// max |P_i/P₀ − 1| at the evaluation.
    pub p_dev: f64,
}

impl Profile {
    /// The peak in physical units P₀/(ρ_l Δ_l) (independent of the scheme's η).
    pub fn peak_physical(&self) -> f64 {
        self.peak * (1.0 / self.case.a as f64) / self.h_l
    }
}

/// The periodic image of a separation `d` in a box of length `len`: in [−len/2, len/2].
fn wrap(d: f64, len: f64) -> f64 {
    let mut d = d % len;
    if d > 0.5 * len {
        d -= len;
    } else if d < -0.5 * len {
        d += len;
    }
    d
}

/// The profile of one scheme's evaluation `raw` on the scene `sc` (see the figure's Metric).
pub(super) fn analyse<const D: usize>(case: Case, sc: &Scene<D>, raw: &Raw<D>) -> Profile {
    let len = sc.hi[0] - sc.lo[0];
    let h_l = raw.eta * sc.dx_l;
    let norm = h_l * sc.rho_l / P0;
    let n_rows = sc.row_x.len();
    // Row sums.
    let mut cnt = vec![0usize; n_rows];
    let mut ax = vec![0.0; n_rows];
    let mut amax = vec![0.0f64; n_rows];
    let mut rho = vec![0.0; n_rows];
    let mut p = vec![0.0; n_rows];
    let mut h = vec![0.0; n_rows];
    let mut far = 0.0f64;
    let mut tail = 0.0f64;
    let mut net = SVector::<f64, D>::zeros();
    let mut abs_sum = 0.0;
    for i in 0..sc.x.len() {
        let k = sc.row[i] as usize;
        cnt[k] += 1;
        ax[k] += raw.a[i][0];
        amax[k] = amax[k].max(raw.a[i][0].abs());
        rho[k] += raw.rho[i];
        p[k] += raw.p[i];
        h[k] += raw.h[i];
        net += raw.a[i] * raw.m[i];
        abs_sum += raw.m[i] * raw.a[i].norm();
        let dist = wrap(sc.x[i][0] - sc.x_a, len)
            .abs()
            .min(wrap(sc.x[i][0], len).abs());
        let an = raw.a[i].norm() * norm;
        if dist > FAR_H * h_l {
            far = far.max(an);
        } else if dist > 4.0 * h_l {
            tail = tail.max(an);
        }
    }
    let t_d = sc.x_a;
    let t_l = len - t_d;
    let rows_for = |x_i: f64, sigma: f64| -> Vec<ProfileRow> {
        let mut out: Vec<ProfileRow> = (0..n_rows)
            .filter_map(|k| {
                let s = sigma * wrap(sc.row_x[k] - x_i, len);
                let half = if s > 0.0 { 0.5 * t_l } else { 0.5 * t_d };
                if s.abs() >= half {
                    return None;
                }
                let c = cnt[k] as f64;
                Some(ProfileRow {
                    s: s / h_l,
                    a: sigma * ax[k] / c * norm,
                    a_max: amax[k] * norm,
                    rho: rho[k] / c / sc.rho_l,
                    p: p[k] / c / P0,
                    h: h[k] / c / h_l,
                })
            })
            .collect();
        out.sort_by(|a, b| a.s.total_cmp(&b.s));
        out
    };
    let rows = rows_for(t_d, 1.0);
    let rows_b = rows_for(0.0, -1.0);
    let peak_of = |rows: &[ProfileRow]| {
        rows.iter()
            .map(|r| (r.a.abs(), r.s))
            .fold((0.0, 0.0), |acc, v| if v.0 > acc.0 { v } else { acc })
    };
    let (peak_a, s_a) = peak_of(&rows);
    let (peak_b, s_b) = peak_of(&rows_b);
    let (peak, peak_s) = if peak_b > peak_a {
        (peak_b, s_b)
    } else {
        (peak_a, s_a)
    };
    let light_of = |rows: &[ProfileRow]| {
        rows.iter()
            .filter(|r| r.s > 0.0)
            .map(|r| r.a)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let peak_light = light_of(&rows).max(light_of(&rows_b));
    let peak_particle = rows.iter().map(|r| r.a_max).fold(0.0, f64::max);
    let first_light = rows
        .iter()
        .find(|r| r.s > 0.0)
        .map(|r| r.a)
        .unwrap_or(f64::NAN);
    let first_dense = rows
        .iter()
        .rev()
        .find(|r| r.s < 0.0)
        .map(|r| r.a)
        .unwrap_or(f64::NAN);
    Profile {
        scheme: raw.name.clone(),
        case,
        n: sc.x.len(),
        h_l,
        rows,
        rows_b,
        peak,
        peak_s,
        peak_a,
        peak_b,
        peak_light,
        peak_particle,
        first_light,
        first_dense,
        net_force: net.norm() / abs_sum.max(f64::MIN_POSITIVE),
        far,
        tail,
        p_dev: raw.p_dev,
    }
}
