//! Two lattices of equal particle mass, one per layer, filling the two halves of a box that is
//! periodic along x: the particle set of the two-layer tests of Cha, Inutsuka & Nayakshin
//! (2010) (Fig. 2, §4.1-4.3).
//!
//! The upper half (height H, density ρ_u) holds `a` columns × `b` rows, the lower half (density
//! χ ρ_u) `c` columns × `d` rows with c d = χ a b, so that both halves are filled exactly and
//! every particle has the mass m = ρ_u (W/a)(H/b). Each layer is cell-centred (rows at
//! (k + ½) Δy from the interface) and every row tiles the periodic length W, so there is no
//! seam. With [`Rows::Staggered`] every other row is shifted by half a column: at Δx/Δy = 2 that
//! is a square lattice rotated by 45° (spacing Δx/√2), the diagonal lattice of their §4.3.

/// Row arrangement of both layers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rows {
    /// Rows on top of each other: a rectangular lattice, as square as the counts allow.
    Aligned,
    /// Every other row shifted by half a column, Δx/Δy as close to 2 as the counts allow (a
    /// square lattice rotated by 45°).
    Staggered,
}

/// Column and row counts of the two layers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TwoLayer {
    /// Upper columns, upper rows, lower columns, lower rows.
    pub a: usize,
    pub b: usize,
    pub c: usize,
    pub d: usize,
    pub rows: Rows,
}

impl TwoLayer {
    /// The most isotropic pair of lattices with `a` upper columns for a box of periodic width
    /// `width`, layer height `height` and integer density ratio `chi`: minimises
    /// ln²(r_u/r₀) + ln²(r_l/r₀) of the cell aspect ratios r = Δx/Δy (target r₀ = 1 aligned,
    /// 2 staggered) over the upper rows b and the divisors c of χ a b.
    pub fn isotropic(a: usize, width: f64, height: f64, chi: usize, rows: Rows) -> Self {
        let a = a.max(2);
        let target: f64 = match rows {
            Rows::Aligned => 1.0,
            Rows::Staggered => 2.0,
        };
        // r = (W/a)/(H/b) = (W/H)(b/a).
        let aspect = |cols: usize, rws: usize| (width / height) * rws as f64 / cols as f64;
        let b0 = target * a as f64 * height / width;
        let (b_lo, b_hi) = (
            ((0.7 * b0).floor() as usize).max(1),
            ((1.4 * b0).ceil() as usize).max(2),
        );
        let c_hi = (2.0 * a as f64 * (chi as f64).sqrt()).ceil() as usize + 1;
        let mut best = (f64::INFINITY, None);
        for b in b_lo..=b_hi {
            let total = chi * a * b;
            for c in a..=c_hi {
                if !total.is_multiple_of(c) {
                    continue;
                }
                let d = total / c;
                let up = (aspect(a, b) / target).ln();
                let lo = (aspect(c, d) / target).ln();
                let score = up * up + lo * lo;
                if score < best.0 - 1e-12 {
                    best = (score, Some(TwoLayer { a, b, c, d, rows }));
                }
            }
        }
        best.1.unwrap_or(TwoLayer {
            a,
            b: b0.round().max(1.0) as usize,
            c: a,
            d: chi * b0.round().max(1.0) as usize,
            rows,
        })
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.a * self.b + self.c * self.d
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Particle mass for upper density `rho_u`, periodic width `width`, layer height `height`.
    pub fn mass(&self, rho_u: f64, width: f64, height: f64) -> f64 {
        rho_u * (width / self.a as f64) * (height / self.b as f64)
    }

    /// Lattice positions (x, y) with the interface at y = 0 and x in [x_lo, x_lo + width), and
    /// whether each is in the upper layer; upper layer first, rows outward from the interface.
    pub fn positions(&self, x_lo: f64, width: f64, height: f64) -> Vec<([f64; 2], bool)> {
        let mut out = Vec::with_capacity(self.len());
        for (upper, cols, rws) in [(true, self.a, self.b), (false, self.c, self.d)] {
            let (dx, dy) = (width / cols as f64, height / rws as f64);
            for k in 0..rws {
                let y = (k as f64 + 0.5) * dy;
                // Cell-centred columns; odd staggered rows half a column to the left.
                let offset = match self.rows {
                    Rows::Staggered if k % 2 == 1 => 0.0,
                    _ => 0.5,
                };
                for i in 0..cols {
                    let x = x_lo + (i as f64 + offset) * dx;
                    out.push(([x, if upper { y } else { -y }], upper));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_layers_fill_their_halves_with_equal_masses() {
        for (chi, rows) in [
            (2, Rows::Aligned),
            (10, Rows::Aligned),
            (2, Rows::Staggered),
        ] {
            let l = TwoLayer::isotropic(40, 1.0 / 3.0, 1.0 / 6.0, chi, rows);
            assert_eq!(l.c * l.d, chi * l.a * l.b);
            let m_u = (1.0 / 3.0 / l.a as f64) * (1.0 / 6.0 / l.b as f64);
            let m_l = chi as f64 * (1.0 / 3.0 / l.c as f64) * (1.0 / 6.0 / l.d as f64);
            assert!((m_u / m_l - 1.0).abs() < 1e-14);
            let target = if rows == Rows::Aligned { 1.0 } else { 2.0 };
            for (cols, rws) in [(l.a, l.b), (l.c, l.d)] {
                let r = 2.0 * rws as f64 / cols as f64;
                assert!((r / target - 1.0).abs() < 0.1, "{chi} {rows:?}: aspect {r}");
            }
        }
    }
}
