//! Measured quantities of a Kelvin-Helmholtz run between two tagged fluids: the amplitude of
//! the seeded mode, its exponential growth rate, roll-up (overturned columns) and the pressure
//! noise near the interface. Inputs are plain per-particle slices (2-D positions, volumes
//! m/ρ, tags), so the metrics serve any scene.

/// Amplitude of the mode exp(ikx) of v_y near the interface y = y0, after McNally et al. (2012,
/// ApJS 201, 18, Eqs. 10-13) with one interface:
///
/// ```text
/// s = Σ V_i v_y,i sin(k x_i) w_i,  c = Σ V_i v_y,i cos(k x_i) w_i,  d = Σ V_i w_i,
/// w_i = exp(−k |y_i − y0|),        M = 2 √((s/d)² + (c/d)²),
/// ```
///
/// V_i = m_i/ρ_i. For v_y = A sin(kx + φ) independent of y on a lattice that spans whole
/// wavelengths, M = A exactly.
pub fn mode_amplitude(pos: &[[f64; 2]], vy: &[f64], vol: &[f64], k: f64, y0: f64) -> f64 {
    let (mut s, mut c, mut d) = (0.0, 0.0, 0.0);
    for ((p, &v), &w0) in pos.iter().zip(vy).zip(vol) {
        let w = w0 * (-k * (p[1] - y0).abs()).exp();
        let (sn, cs) = (k * p[0]).sin_cos();
        s += v * sn * w;
        c += v * cs * w;
        d += w;
    }
    2.0 * ((s / d).powi(2) + (c / d).powi(2)).sqrt()
}

/// A least-squares fit ln a = ln a0 + σ t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExpFit {
    /// Growth rate σ.
    pub rate: f64,
    /// a0.
    pub a0: f64,
    /// Coefficient of determination of the fit in ln a (1 for an exact exponential).
    pub r2: f64,
    /// Number of samples in the window.
    pub samples: usize,
}

/// Fits an exponential to the samples (t, a) with t0 ≤ t ≤ t1 and a > 0; `None` with fewer than
/// three such samples.
pub fn fit_growth(t: &[f64], a: &[f64], t0: f64, t1: f64) -> Option<ExpFit> {
    let pts: Vec<(f64, f64)> = t
        .iter()
        .zip(a)
        .filter(|&(&t, &a)| t >= t0 && t <= t1 && a > 0.0)
        .map(|(&t, &a)| (t, a.ln()))
        .collect();
    let n = pts.len();
    if n < 3 {
        return None;
    }
    let nf = n as f64;
    let tm = pts.iter().map(|p| p.0).sum::<f64>() / nf;
    let ym = pts.iter().map(|p| p.1).sum::<f64>() / nf;
    let stt: f64 = pts.iter().map(|p| (p.0 - tm).powi(2)).sum();
    let sty: f64 = pts.iter().map(|p| (p.0 - tm) * (p.1 - ym)).sum();
    let syy: f64 = pts.iter().map(|p| (p.1 - ym).powi(2)).sum();
    let rate = sty / stt;
    let b = ym - rate * tm;
    let ss_res: f64 = pts.iter().map(|p| (p.1 - b - rate * p.0).powi(2)).sum();
    Some(ExpFit {
        rate,
        a0: b.exp(),
        r2: if syy > 0.0 { 1.0 - ss_res / syy } else { 1.0 },
        samples: n,
    })
}

/// Fraction of `columns` equal x-columns of [x_lo, x_lo + width) in which the two fluids
/// overturn: reading a column from the bottom up, the tags form more than two runs (more than
/// one interface crossing), counting only runs of at least `min_run` particles so that single
/// stray particles do not count. A flat or wavy interface gives 0; rolled-up vortices give the
/// fraction of columns their overturned cores span.
pub fn overturned_fraction(
    pos: &[[f64; 2]],
    tag: &[u32],
    x_lo: f64,
    width: f64,
    columns: usize,
    min_run: usize,
) -> f64 {
    let mut cols: Vec<Vec<(f64, u32)>> = vec![Vec::new(); columns];
    for (p, &t) in pos.iter().zip(tag) {
        let f = ((p[0] - x_lo) / width).rem_euclid(1.0);
        let c = ((f * columns as f64) as usize).min(columns - 1);
        cols[c].push((p[1], t));
    }
    for col in &mut cols {
        col.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let overturned = cols
        .iter()
        .filter(|col| {
            let mut runs: Vec<(u32, usize)> = Vec::new();
            for &(_, t) in col.iter() {
                match runs.last_mut() {
                    Some((rt, len)) if *rt == t => *len += 1,
                    _ => runs.push((t, 1)),
                }
            }
            // Drop short runs, then merge neighbours of equal tag.
            let mut kept: Vec<u32> = Vec::new();
            for (t, len) in runs {
                if len >= min_run && kept.last() != Some(&t) {
                    kept.push(t);
                }
            }
            kept.len() > 2
        })
        .count();
    overturned as f64 / columns as f64
}

/// rms of P_i/P0 − 1 over the particles within `reach` h_i of a particle of the other tag (the
/// particles a kernel sum across the interface reaches), and how many there are. `period_x`
/// wraps distances along x for a periodic box.
pub fn interface_pressure_noise(
    pos: &[[f64; 2]],
    p: &[f64],
    h: &[f64],
    tag: &[u32],
    p0: f64,
    reach: f64,
    period_x: Option<f64>,
) -> (f64, usize) {
    let n = pos.len();
    if n == 0 {
        return (0.0, 0);
    }
    let cell = h.iter().fold(0.0f64, |a, &b| a.max(b)) * reach;
    let (xmin, ymin) = pos.iter().fold((f64::INFINITY, f64::INFINITY), |a, q| {
        (a.0.min(q[0]), a.1.min(q[1]))
    });
    let key = |q: &[f64; 2]| {
        (
            ((q[0] - xmin) / cell).floor() as i64,
            ((q[1] - ymin) / cell).floor() as i64,
        )
    };
    let mut grid: std::collections::HashMap<(i64, i64), Vec<usize>> =
        std::collections::HashMap::new();
    for (i, q) in pos.iter().enumerate() {
        grid.entry(key(q)).or_default().push(i);
    }
    let ncx = period_x.map(|l| (l / cell).ceil() as i64);
    let (mut sum, mut count) = (0.0, 0usize);
    for i in 0..n {
        let (cx, cy) = key(&pos[i]);
        let r2max = (reach * h[i]).powi(2);
        let mut near = false;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                let mut kx = cx + dx;
                if let Some(m) = ncx {
                    kx = kx.rem_euclid(m.max(1));
                }
                let cand = grid.get(&(kx, cy + dy)).into_iter().flatten();
                for &j in cand {
                    if tag[j] == tag[i] {
                        continue;
                    }
                    let mut ddx = pos[i][0] - pos[j][0];
                    if let Some(l) = period_x {
                        ddx -= l * (ddx / l).round();
                    }
                    let ddy = pos[i][1] - pos[j][1];
                    if ddx * ddx + ddy * ddy <= r2max {
                        near = true;
                        break 'search;
                    }
                }
            }
        }
        if near {
            sum += (p[i] / p0 - 1.0).powi(2);
            count += 1;
        }
    }
    if count == 0 {
        (0.0, 0)
    } else {
        ((sum / count as f64).sqrt(), count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A cell-centred n × n lattice of the unit square and its cell volumes.
    fn lattice(n: usize) -> (Vec<[f64; 2]>, Vec<f64>) {
        let dx = 1.0 / n as f64;
        let pos: Vec<[f64; 2]> = (0..n * n)
            .map(|k| {
                [
                    ((k % n) as f64 + 0.5) * dx,
                    ((k / n) as f64 + 0.5) * dx - 0.5,
                ]
            })
            .collect();
        (pos, vec![dx * dx; n * n])
    }

    #[test]
    fn mode_amplitude_recovers_a_seeded_mode_and_ignores_others() {
        let (pos, vol) = lattice(48);
        let k = 2.0 * PI / 0.5;
        for phase in [0.0, 0.7, 2.0] {
            let vy: Vec<f64> = pos
                .iter()
                .map(|p| 0.03 * (k * p[0] + phase).sin())
                .collect();
            let m = mode_amplitude(&pos, &vy, &vol, k, 0.0);
            assert!((m - 0.03).abs() < 1e-13, "phase {phase}: {m}");
        }
        // The harmonic 2k and a uniform v_y project to zero on a lattice of whole wavelengths.
        let vy: Vec<f64> = pos
            .iter()
            .map(|p| 0.05 * (2.0 * k * p[0]).cos() + 0.01)
            .collect();
        assert!(mode_amplitude(&pos, &vy, &vol, k, 0.0) < 1e-14);
    }

    #[test]
    fn exponential_fit_is_exact_on_an_exponential() {
        let t: Vec<f64> = (0..40).map(|i| 0.05 * i as f64).collect();
        let a: Vec<f64> = t.iter().map(|&t| 1e-3 * (3.5 * t).exp()).collect();
        let f = fit_growth(&t, &a, 0.19, 1.21).unwrap();
        assert!((f.rate - 3.5).abs() < 1e-12 && (f.a0 / 1e-3 - 1.0).abs() < 1e-12);
        assert!((f.r2 - 1.0).abs() < 1e-12 && f.samples == 21);
        assert!(fit_growth(&t, &a, 0.2, 0.25).is_none());
    }

    #[test]
    fn overturn_counts_columns_across_a_dense_blob_above_the_interface() {
        let (pos, _) = lattice(96);
        let flat: Vec<u32> = pos.iter().map(|p| u32::from(p[1] < 0.0)).collect();
        assert_eq!(overturned_fraction(&pos, &flat, 0.0, 1.0, 32, 2), 0.0);
        // A wavy interface does not overturn.
        let wavy: Vec<u32> = pos
            .iter()
            .map(|p| u32::from(p[1] < 0.1 * (2.0 * PI * p[0]).sin()))
            .collect();
        assert_eq!(overturned_fraction(&pos, &wavy, 0.0, 1.0, 32, 2), 0.0);
        // Dense fluid in a disc of radius 0.125 above the interface: the columns it spans
        // (0.25 of the width) overturn, within one column at each edge.
        let blob: Vec<u32> = pos
            .iter()
            .map(|p| {
                let inside = (p[0] - 0.5).powi(2) + (p[1] - 0.25).powi(2) < 0.125f64.powi(2);
                u32::from(p[1] < 0.0 || inside)
            })
            .collect();
        let f = overturned_fraction(&pos, &blob, 0.0, 1.0, 32, 2);
        assert!((f - 0.25).abs() <= 2.0 / 32.0 + 1e-12, "{f}");
        // One stray particle is not an overturn.
        let mut stray = flat.clone();
        let i = pos.iter().position(|p| p[1] > 0.3 && p[0] > 0.5).unwrap();
        stray[i] = 1;
        assert_eq!(overturned_fraction(&pos, &stray, 0.0, 1.0, 32, 2), 0.0);
    }

    #[test]
    fn pressure_noise_sees_only_the_interface_band() {
        let n = 64;
        let (pos, _) = lattice(n);
        let dx = 1.0 / n as f64;
        let h = vec![1.4 * dx; pos.len()];
        let tag: Vec<u32> = pos.iter().map(|p| u32::from(p[1] < 0.0)).collect();
        // 2 % excess pressure within 2h of the interface, 30 % noise far from it.
        let p: Vec<f64> = pos
            .iter()
            .map(|q| {
                if q[1].abs() < 2.8 * dx {
                    2.5 * 1.02
                } else {
                    2.5 * (1.0 + 0.3 * (37.0 * q[0] + 11.0 * q[1]).sin())
                }
            })
            .collect();
        let (rms, count) = interface_pressure_noise(&pos, &p, &h, &tag, 2.5, 2.0, Some(1.0));
        assert!((rms - 0.02).abs() < 1e-12, "{rms}");
        // Rows at |y| = dx/2 and 3dx/2 have a particle of the other fluid within 2h = 2.8 dx.
        assert_eq!(count, 4 * n);
    }
}
