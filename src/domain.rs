//! The computational box and its boundaries.
//!
//! A [`Domain`] is an axis-aligned box `[lo, hi]` with one [`Boundary`] per axis. Boundaries are
//! realised by **ghost images**: an image of particle j is the affine
//! map `x ↦ s ⊙ x + o` with `s` a vector of ±1 and `o` an offset:
//! - periodic: `s = 1`, `o = ±L` (a shifted copy);
//! - mirror (a reflecting wall): `s = −1` on that axis, `o = 2·lo` or `2·hi`; the ghost's velocity
//!   is `s ⊙ v`, i.e. the normal component reversed, its scalars (m, ρ, P, u, h) are copied;
//! - open: no images; particles may leave the box along that axis.
//!
//! The domain owns its images: [`Domain::images`] lists the maps of every face combination
//! (one per axis at most, up to 3^D − 1 besides the identity), `axis_images` the
//! faces a position is near. Images are applied on the fly in the pair loops (a neighbour entry
//! of [`crate::neighbours`] stores the real particle and the image), so no field is ever copied
//! to ghosts. Single images are enough when [`Domain::check_support`] passes.

use nalgebra::SVector;

use crate::error::{Error, Result};
use crate::particles::Particles;
use crate::real::Real;

/// Boundary condition along one axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Boundary {
    /// The box repeats along this axis.
    Periodic,
    /// Reflecting walls at `lo` and `hi`: mirror ghosts with the normal velocity reversed.
    Mirror,
    /// Nothing beyond the box: no ghosts, particles may leave.
    Open,
}

/// An affine image map `x ↦ sign ⊙ x + offset`; vectors map by `sign ⊙ v`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Image<T: Real, const D: usize> {
    pub sign: SVector<T, D>,
    pub offset: SVector<T, D>,
}

impl<T: Real, const D: usize> Image<T, D> {
    /// The identity map.
    pub fn identity() -> Self {
        Self {
            sign: SVector::repeat(T::one()),
            offset: SVector::zeros(),
        }
    }
    /// Image of a position.
    #[inline(always)]
    pub fn point(&self, x: &SVector<T, D>) -> SVector<T, D> {
        self.sign.component_mul(x) + self.offset
    }
    /// Image of a vector (velocity, gradient of a scalar).
    #[inline(always)]
    pub fn vector(&self, v: &SVector<T, D>) -> SVector<T, D> {
        self.sign.component_mul(v)
    }
    /// Image of a tensor `∂v_a/∂x_b` (gradient of a vector field).
    #[inline(always)]
    pub fn tensor(&self, g: &nalgebra::SMatrix<T, D, D>) -> nalgebra::SMatrix<T, D, D> {
        let mut out = *g;
        for a in 0..D {
            for b in 0..D {
                out[(a, b)] = g[(a, b)] * self.sign[a] * self.sign[b];
            }
        }
        out
    }
}

/// An axis-aligned box with a boundary per axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain<T: Real, const D: usize> {
    lo: SVector<T, D>,
    hi: SVector<T, D>,
    boundary: [Boundary; D],
}

impl<T: Real, const D: usize> Domain<T, D> {
    /// A box `[lo, hi]`; every axis needs finite bounds with `hi > lo`.
    pub fn new(lo: SVector<T, D>, hi: SVector<T, D>, boundary: [Boundary; D]) -> Result<Self> {
        for axis in 0..D {
            let (l, h) = (lo[axis].to_f64(), hi[axis].to_f64());
            if !l.is_finite() || !h.is_finite() || h <= l {
                return Err(Error::InvalidDomain { axis, lo: l, hi: h });
            }
        }
        Ok(Self { lo, hi, boundary })
    }

    /// A box with the same boundary on every axis.
    pub fn uniform(lo: SVector<T, D>, hi: SVector<T, D>, b: Boundary) -> Result<Self> {
        Self::new(lo, hi, [b; D])
    }

    pub fn lo(&self) -> SVector<T, D> {
        self.lo
    }
    pub fn hi(&self) -> SVector<T, D> {
        self.hi
    }
    pub fn boundary(&self) -> [Boundary; D] {
        self.boundary
    }
    /// Edge lengths `hi − lo`.
    pub fn size(&self) -> SVector<T, D> {
        self.hi - self.lo
    }
    /// Volume (area in 2-D, length in 1-D).
    pub fn volume(&self) -> T {
        self.size().iter().fold(T::one(), |a, &b| a * b)
    }

    /// Checks that every particle lies inside the box along the non-periodic axes (closed
    /// interval) and, after wrapping, along periodic ones.
    pub fn check(&self, particles: &Particles<T, D>) -> Result<()> {
        for (index, x) in particles.x.iter().enumerate() {
            for axis in 0..D {
                if self.boundary[axis] == Boundary::Periodic {
                    continue;
                }
                if x[axis] < self.lo[axis] || x[axis] > self.hi[axis] {
                    return Err(Error::OutsideDomain {
                        index,
                        axis,
                        value: x[axis].to_f64(),
                        lo: self.lo[axis].to_f64(),
                        hi: self.hi[axis].to_f64(),
                    });
                }
            }
        }
        Ok(())
    }

    /// Checks that the single images of [`Domain::images`] serve every pair within `support`
    /// (the kernel support κ h_max: 3 h for the Gaussian, 2 h for M4):
    /// - a periodic axis needs length L > 2 · support, so that each pair interacts through one
    ///   image at most;
    /// - a mirror axis needs L ≥ support: the nearest image of a double reflection, x ± 2L, lies
    ///   at least L from any point of the box, so only then is it out of reach.
    ///
    /// Fails with [`Error::DomainTooSmall`] naming the axis, its boundary, its length and
    /// `support`.
    pub fn check_support(&self, support: T) -> Result<()> {
        for axis in 0..D {
            let len = self.hi[axis] - self.lo[axis];
            let too_small = match self.boundary[axis] {
                Boundary::Periodic => len <= support + support,
                Boundary::Mirror => len < support,
                Boundary::Open => false,
            };
            if too_small {
                return Err(Error::DomainTooSmall {
                    axis,
                    boundary: self.boundary[axis],
                    length: len.to_f64(),
                    support: support.to_f64(),
                });
            }
        }
        Ok(())
    }

    /// Applies the boundaries to a particle after a drift: wraps periodic axes and reflects
    /// position and velocity at mirror walls. Open axes are left alone.
    #[inline]
    pub fn enforce(&self, x: &mut SVector<T, D>, v: &mut SVector<T, D>) {
        for axis in 0..D {
            let (lo, hi) = (self.lo[axis], self.hi[axis]);
            match self.boundary[axis] {
                Boundary::Periodic => {
                    let len = hi - lo;
                    if x[axis] < lo || x[axis] >= hi {
                        let k = ((x[axis] - lo) / len).floor();
                        x[axis] -= k * len;
                        // Round-off can leave x == hi after the shift.
                        if x[axis] >= hi {
                            x[axis] = lo;
                        }
                    }
                }
                Boundary::Mirror => {
                    if x[axis] < lo {
                        x[axis] = lo + lo - x[axis];
                        v[axis] = -v[axis];
                    } else if x[axis] > hi {
                        x[axis] = hi + hi - x[axis];
                        v[axis] = -v[axis];
                    }
                }
                Boundary::Open => {}
            }
        }
    }

    /// Displacement `a − b` with periodic axes taken as the minimum image (for diagnostics).
    pub fn separation(&self, a: &SVector<T, D>, b: &SVector<T, D>) -> SVector<T, D> {
        let mut d = a - b;
        for axis in 0..D {
            if self.boundary[axis] == Boundary::Periodic {
                let len = self.hi[axis] - self.lo[axis];
                let half = len * T::c(0.5);
                if d[axis] > half {
                    d[axis] -= len;
                } else if d[axis] < -half {
                    d[axis] += len;
                }
            }
        }
        d
    }

    /// The per-axis image options of a position within `width` of a face: for each axis, the
    /// list of (sign, offset) candidates besides the identity.
    pub(crate) fn axis_images(&self, x: &SVector<T, D>, width: T, axis: usize) -> [(T, T); 2] {
        // Returns up to two candidates; a zero sign marks "none".
        let none = (T::zero(), T::zero());
        let (lo, hi) = (self.lo[axis], self.hi[axis]);
        let near_lo = x[axis] - lo < width;
        let near_hi = hi - x[axis] < width;
        match self.boundary[axis] {
            Boundary::Periodic => {
                let len = hi - lo;
                [
                    if near_lo { (T::one(), len) } else { none },
                    if near_hi { (T::one(), -len) } else { none },
                ]
            }
            Boundary::Mirror => [
                if near_lo { (-T::one(), lo + lo) } else { none },
                if near_hi { (-T::one(), hi + hi) } else { none },
            ],
            Boundary::Open => [none, none],
        }
    }
}

impl<T: Real, const D: usize> Domain<T, D> {
    /// The image maps of the domain, indexed by the code `Σ_a choice_a 3^a` with choice 0 (none),
    /// 1 (the lo face's image) or 2 (the hi face's image) per axis; code 0 is the identity.
    /// Periodic: `x ↦ x + L` (lo face), `x − L` (hi face); mirror: `x ↦ 2 lo − x`, `2 hi − x`.
    /// Codes with a non-zero choice on an open axis map like the choice 0 and are never used.
    pub fn images(&self) -> Vec<Image<T, D>> {
        let count = 3usize.pow(D as u32);
        let (lo, hi, bc) = (self.lo, self.hi, self.boundary);
        (0..count)
            .map(|code| {
                let mut img = Image::identity();
                let mut c = code;
                for axis in 0..D {
                    let choice = c % 3;
                    c /= 3;
                    let len = hi[axis] - lo[axis];
                    match (bc[axis], choice) {
                        (_, 0) => {}
                        (Boundary::Periodic, 1) => img.offset[axis] = len,
                        (Boundary::Periodic, _) => img.offset[axis] = -len,
                        (Boundary::Mirror, 1) => {
                            img.sign[axis] = -T::one();
                            img.offset[axis] = lo[axis] + lo[axis];
                        }
                        (Boundary::Mirror, _) => {
                            img.sign[axis] = -T::one();
                            img.offset[axis] = hi[axis] + hi[axis];
                        }
                        (Boundary::Open, _) => {}
                    }
                }
                img
            })
            .collect()
    }

    /// Whether the image code uses only periodic and mirror axes (see [`Domain::images`]).
    #[cfg(feature = "testing")]
    pub(crate) fn image_is_valid(&self, code: usize) -> bool {
        let mut c = code;
        (0..D).all(|axis| {
            let choice = c % 3;
            c /= 3;
            choice == 0 || self.boundary[axis] != Boundary::Open
        })
    }
}
