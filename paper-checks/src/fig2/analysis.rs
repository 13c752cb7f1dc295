//! The measured quantities of Fig. 2: the signed interface amplitude (the cos κx coefficient
//! of the rows next to y = 0) over its initial value, and the kinetic energy, over time.

use gsph::{Particles, Real};

use super::KAPPA;

/// Particle metadata by tag.
#[derive(Clone, Copy, Debug)]
pub(super) struct Meta {
    /// 0: upper (light), 1: lower (dense).
    pub(super) layer: u8,
    /// Row counted from the interface (0 = adjacent to y = 0).
    pub(super) row: u32,
}

/// The result of one damping run.
#[derive(Clone, Debug, PartialEq)]
pub struct DampingRun {
    pub n: usize,
    pub steps: u64,
    pub wall_s: f64,
    /// Sample times in t_sc (t = 0 first, then after every step).
    pub times: Vec<f64>,
    /// Interface amplitude over its t = 0 value (signed).
    pub ratio: Vec<f64>,
    /// Kinetic energy Σ ½ m v².
    pub kinetic: Vec<f64>,
    /// Mean height of the upper (light) row next to the interface, minus its t = 0 value, in
    /// units of the upper row spacing.
    pub drift_upper: Vec<f64>,
    /// The same for the lower (dense) row, in units of the lower row spacing.
    pub drift_lower: Vec<f64>,
    /// Opening of the interface: the distance between the two row means minus its t = 0
    /// value, in units of the upper row spacing (> 0: the rows move apart).
    pub gap: Vec<f64>,
}

impl DampingRun {
    /// Linear interpolation of a sampled quantity at `t` (t_sc); NaN outside the run.
    fn at(&self, q: &[f64], t: f64) -> f64 {
        if self.times.is_empty() || t < self.times[0] || t > *self.times.last().unwrap() + 1e-9 {
            return f64::NAN;
        }
        for k in 1..self.times.len() {
            let (t0, t1) = (self.times[k - 1], self.times[k]);
            if t <= t1 + 1e-12 {
                if t1 - t0 <= 0.0 {
                    return q[k];
                }
                let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
                return q[k - 1] + w * (q[k] - q[k - 1]);
            }
        }
        *q.last().unwrap()
    }
    /// The ratio at `t` (t_sc).
    pub fn ratio_at(&self, t: f64) -> f64 {
        self.at(&self.ratio, t)
    }
    /// The kinetic energy at `t` (t_sc).
    pub fn kinetic_at(&self, t: f64) -> f64 {
        self.at(&self.kinetic, t)
    }
    /// First time (t_sc, interpolated) the ratio falls below `level`; +∞ if never.
    pub fn first_below(&self, level: f64) -> f64 {
        for k in 1..self.ratio.len() {
            if self.ratio[k] < level {
                let (r0, r1) = (self.ratio[k - 1], self.ratio[k]);
                let w = if r0 != r1 {
                    (r0 - level) / (r0 - r1)
                } else {
                    1.0
                };
                return self.times[k - 1] + w.clamp(0.0, 1.0) * (self.times[k] - self.times[k - 1]);
            }
        }
        f64::INFINITY
    }
    /// First zero crossing of the ratio (t_sc); +∞ if it never changes sign.
    pub fn first_zero(&self) -> f64 {
        self.first_below(0.0)
    }
    /// The upper row's drift at `t` (t_sc), in upper row spacings.
    pub fn drift_upper_at(&self, t: f64) -> f64 {
        self.at(&self.drift_upper, t)
    }
    /// The lower row's drift at `t` (t_sc), in lower row spacings.
    pub fn drift_lower_at(&self, t: f64) -> f64 {
        self.at(&self.drift_lower, t)
    }
    /// The interface opening at `t` (t_sc), in upper row spacings.
    pub fn gap_at(&self, t: f64) -> f64 {
        self.at(&self.gap, t)
    }
    /// The ratio against time, (t/t_sc, ratio) per sample.
    pub fn ratio_curve(&self) -> Vec<(f64, f64)> {
        self.times
            .iter()
            .copied()
            .zip(self.ratio.iter().copied())
            .collect()
    }
    /// Smallest ratio of the run.
    pub fn min_ratio(&self) -> f64 {
        self.ratio.iter().copied().fold(f64::INFINITY, f64::min)
    }
}

/// Particle positions at one time, with the layer (0 upper, 1 lower).
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub t: f64,
    pub points: Vec<(f64, f64, usize)>,
}

/// The mean heights of the upper and the lower row next to the interface.
pub(super) fn row_means<T: Real>(p: &Particles<T, 2>, meta: &[Meta]) -> [f64; 2] {
    let mut sum_y = [0.0f64; 2];
    let mut cnt = [0usize; 2];
    for i in 0..p.len() {
        let md = meta[p.tag[i] as usize];
        if md.row == 0 {
            sum_y[md.layer as usize] += p.x[i][1].to_f64();
            cnt[md.layer as usize] += 1;
        }
    }
    [sum_y[0] / cnt[0] as f64, sum_y[1] / cnt[1] as f64]
}

/// The signed interface amplitude of the current state (positions by tag).
pub(super) fn amplitude<T: Real>(p: &Particles<T, 2>, meta: &[Meta]) -> f64 {
    // Two passes: row means, then the cos κx coefficient of y − ȳ.
    let mean = row_means(p, meta);
    let mut cnt = [0usize; 2];
    for i in 0..p.len() {
        let md = meta[p.tag[i] as usize];
        if md.row == 0 {
            cnt[md.layer as usize] += 1;
        }
    }
    let mut coef = [0.0f64; 2];
    for i in 0..p.len() {
        let md = meta[p.tag[i] as usize];
        if md.row == 0 {
            let l = md.layer as usize;
            let (x, y) = (p.x[i][0].to_f64(), p.x[i][1].to_f64());
            coef[l] += (y - mean[l]) * (KAPPA * x).cos();
        }
    }
    0.5 * (2.0 * coef[0] / cnt[0] as f64 + 2.0 * coef[1] / cnt[1] as f64)
}

/// The kinetic energy Σ ½ m v².
pub(super) fn kinetic<T: Real>(p: &Particles<T, 2>) -> f64 {
    gsph::diagnostics::totals(p).kinetic
}
