//! SPH-interpolated maps of a 2-D particle field on a pixel grid, as SPLASH renders SPH data
//! (Price 2007, PASA 24, 159): each particle's kernel is spread onto the pixels it covers,
//!
//! ```text
//! A(x) = Σ_j V_j A_j W(|x − x_j|, h_j)            (standard),
//! A(x) = Σ_j V_j A_j W_j / Σ_j V_j W_j            (normalised),
//! ```
//!
//! with V_j = m_j/ρ_j, evaluated at pixel centres. The normalised form is exact for a uniform
//! field and has no deficit next to a wall or an empty region; the standard form keeps the
//! kernel's own zeroth-order error (Σ_j V_j W_j ≠ 1 on a disordered set).

use gsph::kernel::Kernel;

/// A map: `values[iy * nx + ix]` at the pixel centre (x_lo + (ix + ½) Δ, y_lo + (iy + ½) Δ),
/// iy counted from the bottom. Pixels no particle reaches hold NaN in the normalised form.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    pub nx: usize,
    pub ny: usize,
    pub lo: [f64; 2],
    /// Pixel size Δ (square pixels).
    pub pixel: f64,
    pub values: Vec<f64>,
}

impl Map {
    /// The value at pixel (ix, iy).
    pub fn at(&self, ix: usize, iy: usize) -> f64 {
        self.values[iy * self.nx + ix]
    }

    /// The smallest and largest finite values.
    pub fn range(&self) -> (f64, f64) {
        self.values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            })
    }
}

/// What to render and where.
#[derive(Clone, Copy, Debug)]
pub struct View {
    pub lo: [f64; 2],
    pub hi: [f64; 2],
    /// Pixels along x; the y count follows from the aspect ratio.
    pub nx: usize,
    /// Period along x (particles near one edge also cover pixels at the other), if any.
    pub period_x: Option<f64>,
    pub normalised: bool,
}

/// Renders `q` (per particle) with kernel `kernel` onto the pixel grid of `view`.
pub fn render<K: Kernel<f64>>(
    kernel: &K,
    pos: &[[f64; 2]],
    q: &[f64],
    vol: &[f64],
    h: &[f64],
    view: &View,
) -> Map {
    let pixel = (view.hi[0] - view.lo[0]) / view.nx as f64;
    let ny = (((view.hi[1] - view.lo[1]) / pixel).round() as usize).max(1);
    let nx = view.nx;
    let mut num = vec![0.0; nx * ny];
    let mut den = vec![0.0; nx * ny];
    let support = kernel.support();
    let shifts: &[f64] = match view.period_x {
        Some(_) => &[-1.0, 0.0, 1.0],
        None => &[0.0],
    };
    for j in 0..pos.len() {
        let reach = support * h[j];
        for &s in shifts {
            let xj = pos[j][0] + s * view.period_x.unwrap_or(0.0);
            let yj = pos[j][1];
            let ix0 = ((xj - reach - view.lo[0]) / pixel).floor().max(0.0) as usize;
            let ix1 = (((xj + reach - view.lo[0]) / pixel).ceil().max(0.0) as usize).min(nx);
            let iy0 = ((yj - reach - view.lo[1]) / pixel).floor().max(0.0) as usize;
            let iy1 = (((yj + reach - view.lo[1]) / pixel).ceil().max(0.0) as usize).min(ny);
            for iy in iy0..iy1 {
                let py = view.lo[1] + (iy as f64 + 0.5) * pixel;
                for ix in ix0..ix1 {
                    let px = view.lo[0] + (ix as f64 + 0.5) * pixel;
                    let r = ((px - xj).powi(2) + (py - yj).powi(2)).sqrt();
                    if r < reach {
                        let w = vol[j] * kernel.w::<2>(r, h[j]);
                        num[iy * nx + ix] += w * q[j];
                        den[iy * nx + ix] += w;
                    }
                }
            }
        }
    }
    let values = if view.normalised {
        num.iter()
            .zip(&den)
            .map(|(&a, &b)| if b > 0.0 { a / b } else { f64::NAN })
            .collect()
    } else {
        num
    };
    Map {
        nx,
        ny,
        lo: view.lo,
        pixel,
        values,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gsph::kernel::CubicSpline;

    fn lattice(n: usize) -> (Vec<[f64; 2]>, Vec<f64>, Vec<f64>) {
        let dx = 1.0 / n as f64;
        let pos: Vec<[f64; 2]> = (0..n * n)
            .map(|k| [((k % n) as f64 + 0.5) * dx, ((k / n) as f64 + 0.5) * dx])
            .collect();
        let len = pos.len();
        (pos, vec![dx * dx; len], vec![1.2 * dx; len])
    }

    #[test]
    fn uniform_field_renders_uniform() {
        let (pos, vol, h) = lattice(40);
        let q = vec![3.0; pos.len()];
        let view = View {
            lo: [0.0, 0.0],
            hi: [1.0, 1.0],
            nx: 57,
            period_x: Some(1.0),
            normalised: true,
        };
        let m = render(&CubicSpline, &pos, &q, &vol, &h, &view);
        assert_eq!((m.nx, m.ny), (57, 57));
        let (lo, hi) = m.range();
        assert!(
            (lo - 3.0).abs() < 1e-13 && (hi - 3.0).abs() < 1e-13,
            "{lo} {hi}"
        );
        // Standard form, away from the (non-periodic) y edges: the M4 lattice sum at η = 1.2
        // is 1 to a few 1e-3 (the E0 error), never the 3/4 of a half-covered edge pixel.
        let m = render(
            &CubicSpline,
            &pos,
            &q,
            &vol,
            &h,
            &View {
                normalised: false,
                ..view
            },
        );
        for iy in 10..47 {
            for ix in 0..57 {
                assert!(
                    (m.at(ix, iy) / 3.0 - 1.0).abs() < 1e-2,
                    "{ix} {iy}: {}",
                    m.at(ix, iy)
                );
            }
        }
        assert!(m.at(20, 0) / 3.0 < 0.8, "edge deficit {}", m.at(20, 0));
    }

    #[test]
    fn a_step_stays_where_it_is() {
        let (pos, vol, h) = lattice(40);
        let q: Vec<f64> = pos
            .iter()
            .map(|p| if p[1] < 0.5 { 2.0 } else { 1.0 })
            .collect();
        let view = View {
            lo: [0.0, 0.0],
            hi: [1.0, 1.0],
            nx: 80,
            period_x: Some(1.0),
            normalised: true,
        };
        let m = render(&CubicSpline, &pos, &q, &vol, &h, &view);
        // Farther than the support 2h = 2.4 Δx (6 pixels) from the step: the layer values.
        for ix in 0..80 {
            assert!((m.at(ix, 30) - 2.0).abs() < 1e-13 && (m.at(ix, 50) - 1.0).abs() < 1e-13);
            // Mirror symmetry of the step about y = 0.5: q(0.5 − s) + q(0.5 + s) = 3.
            for d in 0..6 {
                let s = m.at(ix, 39 - d) + m.at(ix, 40 + d);
                assert!((s - 3.0).abs() < 1e-12, "{ix} {d}: {s}");
            }
        }
    }
}
