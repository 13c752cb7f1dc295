//! Symmetric lists kept across steps (Verlet lists with a skin).
//!
//! The list is built to the reach κ (1 + s) max(h_i, h_j) at the positions x^b and smoothing
//! lengths h^b of its build (s: the relative skin), with its reverse index, and kept. At every
//! call the pair view ([`Neighbours::pairs`]) yields only the entries within the current reach
//! κ max(h_i, h_j), by the same test as a fresh build, so a pair loop sees the same pairs as
//! after [`Neighbours::build`]; only the order of a particle's entries is that of the last
//! build. The list stays valid while no pair outside it can have come into reach. With d_i the
//! displacement of i since the build and g = max_k h_k / h^b_k, a pair absent from the list had
//! r^b ≥ κ (1 + s) max(h^b_i, h^b_j), so now r ≥ r^b − d_i − d_j and
//! κ max(h_i, h_j) ≤ g κ max(h^b_i, h^b_j); it stays out of reach when
//!
//!   d_i ≤ ½ κ h^b_i (1 + s − g)   for every i,
//!
//! since then d_i + d_j ≤ ½ κ (h^b_i + h^b_j)(1 + s − g) ≤ κ max(h^b_i, h^b_j)(1 + s − g).
//! The list is rebuilt when this fails (the half-skin rule of Verlet lists, per particle and
//! with h allowed to grow).
//!
//! **Periodic wraps.** An entry names its neighbour's image (a shift S by box lengths). When
//! particle j is wrapped back into the box (x_j → x_j − W_j, W_j a multiple of the box length
//! per periodic axis) the entry i → j must see j through S + W_j − W_i to keep the separation
//! continuous. The wraps since the build are recovered from x − x^b (the displacement is below
//! half a box length), and the entries of a particle whose wrap changed, and its neighbours'
//! entries naming it, get the new image code. A shift beyond one box length gets a far image
//! (three box lengths away), which the reach test drops; only pairs out of reach can get there.
//! A shared pair i ↔ j (both entries real, [`super::PairOnce`]) passes or fails the reach test
//! from both sides alike: x_i − x_j is the exact negative of x_j − x_i.

use nalgebra::SVector;
use rayon::prelude::*;

use super::{Neighbours, Reach, pack, unpack};
use crate::domain::{Boundary, Domain, Image};
use crate::error::Result;
use crate::real::Real;

/// What the kept list was built from (empty until the first [`Neighbours::build_kept`]).
#[derive(Clone, Debug)]
pub(super) struct Kept<T: Real, const D: usize> {
    /// The domain, κ, s and reverse flag of the build (`None`: no kept list).
    key: Option<(Domain<T, D>, T, T, bool)>,
    x: Vec<SVector<T, D>>,
    h: Vec<T>,
    /// Per particle and periodic axis, the wrap (in box lengths) already applied to the codes.
    wrap: Vec<[i8; D]>,
    /// κ² and the current h of every particle: the reach test of the pair view.
    pub(super) cut: Option<(T, Vec<T>)>,
    builds: u64,
    calls: u64,
}

impl<T: Real, const D: usize> Default for Kept<T, D> {
    fn default() -> Self {
        Self {
            key: None,
            x: Vec::new(),
            h: Vec::new(),
            wrap: Vec::new(),
            cut: None,
            builds: 0,
            calls: 0,
        }
    }
}

impl<T: Real, const D: usize> Kept<T, D> {
    pub(super) fn clear(&mut self) {
        self.key = None;
        self.cut = None;
    }
}

/// Displacement of `x` from `xb` along the continuous path, and the wrap W (in box lengths per
/// periodic axis) with x + W L = xb + displacement.
#[inline]
fn displacement<T: Real, const D: usize>(
    domain: &Domain<T, D>,
    xb: &SVector<T, D>,
    x: &SVector<T, D>,
) -> (T, [i8; D]) {
    let (lo, hi, bc) = (domain.lo(), domain.hi(), domain.boundary());
    let mut d2 = T::zero();
    let mut wrap = [0i8; D];
    for axis in 0..D {
        let mut raw = x[axis] - xb[axis];
        if bc[axis] == Boundary::Periodic {
            let len = hi[axis] - lo[axis];
            let k = (raw / len).round();
            raw -= k * len;
            wrap[axis] = -(k.to_f64() as i8);
        }
        d2 += raw * raw;
    }
    (d2.sqrt(), wrap)
}

/// The image code whose periodic shift is that of `code` plus `delta` box lengths per axis, or
/// `far` when a shift leaves {−1, 0, +1} (digits of [`Domain::images`]: 0 none, 1 +L, 2 −L).
#[inline]
fn shifted<const D: usize>(code: usize, delta: [i8; D], far: usize) -> usize {
    if code == far {
        return far;
    }
    let (mut c, mut out, mut pow) = (code, 0usize, 1usize);
    for d in delta {
        let digit = c % 3;
        c /= 3;
        let v = match digit {
            1 => 1,
            2 => -1,
            _ => 0,
        } + d as i32;
        out += pow
            * match v {
                0 => 0,
                1 => 1,
                -1 => 2,
                _ => return far,
            };
        pow *= 3;
    }
    out
}

impl<T: Real, const D: usize> Neighbours<T, D> {
    /// Symmetric lists to the reach `kappa · max(h_i, h_j)` kept across calls (see the module
    /// `kept`): they are searched to `kappa · (1 + skin) · max(h_i, h_j)` and rebuilt only when
    /// a particle has moved too far or h has grown too much since the last build. The pair view
    /// yields the same pairs as after [`Neighbours::build`] with [`Reach::Symmetric`] (same
    /// reach test), each particle's in the order of the last build; with `reverse` the reverse
    /// index is kept too ([`Neighbours::reverse`]; an entry that a wrap turned into an image
    /// entry is solved by its own particle, [`super::PairOnce`]). Entry counts
    /// ([`Neighbours::total`]) include the skin. Returns whether the lists were rebuilt. Fails
    /// on a `skin` that is not finite and positive ([`crate::Error::InvalidParameter`]) and as
    /// [`Neighbours::build`] does.
    pub fn build_kept(
        &mut self,
        domain: &Domain<T, D>,
        x: &[SVector<T, D>],
        h: &[T],
        kappa: T,
        skin: T,
        reverse: bool,
    ) -> Result<bool> {
        crate::error::positive("skin", skin.to_f64())?;
        let n = x.len();
        let key = (*domain, kappa, skin, reverse);
        let moves = if self.kept.key == Some(key) && self.kept.x.len() == n {
            self.kept_moves(domain, x, h, kappa, skin)
        } else {
            None
        };
        let rebuild = moves.is_none();
        if let Some(moves) = moves {
            self.apply_wraps(moves);
        } else {
            self.build_with_margin(domain, x, h, kappa, T::one() + skin, Reach::Symmetric)?;
            if reverse {
                self.compute_reverse();
            }
            let mut far = Image::identity();
            let (lo, hi, bc) = (domain.lo(), domain.hi(), domain.boundary());
            for axis in 0..D {
                if bc[axis] == Boundary::Periodic {
                    far.offset[axis] = T::c(3.0) * (hi[axis] - lo[axis]);
                }
            }
            self.images.push(far);
            let k = &mut self.kept;
            k.key = Some(key);
            k.x.clear();
            k.x.extend_from_slice(x);
            k.h.clear();
            k.h.extend_from_slice(h);
            k.wrap.clear();
            k.wrap.resize(n, [0; D]);
            k.builds += 1;
        }
        let k = &mut self.kept;
        k.calls += 1;
        let (_, cut_h) = k.cut.get_or_insert_with(|| (kappa * kappa, Vec::new()));
        cut_h.clear();
        cut_h.extend_from_slice(h);
        Ok(rebuild)
    }

    /// (builds, calls) of [`Neighbours::build_kept`] since this value was created.
    pub fn kept_counts(&self) -> (u64, u64) {
        (self.kept.builds, self.kept.calls)
    }

    /// The particles whose periodic wrap changed since the codes were last moved, with the
    /// change, or `None` when the kept list may miss a pair in reach (the rule of the module
    /// `kept`).
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "`!(a > b)` is true for NaN, which must fail the check"
    )]
    fn kept_moves(
        &self,
        domain: &Domain<T, D>,
        x: &[SVector<T, D>],
        h: &[T],
        kappa: T,
        skin: T,
    ) -> Option<Vec<(usize, [i8; D])>> {
        let k = &self.kept;
        let g = h
            .par_iter()
            .zip(k.h.par_iter())
            .map(|(&a, &b)| a / b)
            .reduce(T::zero, |a, b| a.max(b));
        let room = T::one() + skin - g;
        // `!(room > 0)` also catches a NaN ratio.
        if !(room > T::zero()) {
            return None;
        }
        let half = T::c(0.5) * kappa * room;
        x.par_iter()
            .zip(k.x.par_iter())
            .zip(k.h.par_iter().zip(k.wrap.par_iter()))
            .enumerate()
            .filter_map(|(i, ((xi, xb), (&hb, applied)))| {
                let (d, w) = displacement(domain, xb, xi);
                if !(d <= half * hb) {
                    return Some(Err(()));
                }
                (w != *applied).then(|| Ok((i, std::array::from_fn(|a| w[a] - applied[a]))))
            })
            .collect::<Result<Vec<_>, ()>>()
            .ok()
    }

    /// Moves the image codes of the kept list by the wrap changes `moves` (particle, change).
    fn apply_wraps(&mut self, moves: Vec<(usize, [i8; D])>) {
        let far = self.images.len() - 1;
        let k = &mut self.kept;
        let mut others: Vec<usize> = Vec::new();
        for (i, delta) in moves {
            let minus = delta.map(|d| -d);
            others.clear();
            for e in &mut self.entries[self.offsets[i]..self.offsets[i + 1]] {
                let (j, code) = unpack(*e);
                *e = pack(j, shifted(code, minus, far));
                others.push(j);
            }
            others.sort_unstable();
            others.dedup();
            for &j in &others {
                for e in &mut self.entries[self.offsets[j]..self.offsets[j + 1]] {
                    let (m, code) = unpack(*e);
                    if m == i {
                        *e = pack(m, shifted(code, delta, far));
                    }
                }
            }
            for (w, d) in k.wrap[i].iter_mut().zip(delta) {
                *w += d;
            }
        }
    }
}
