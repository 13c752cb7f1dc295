//! TEMPORARY stand-in until the kernel module lands.
use crate::real::Real;
use nalgebra::SVector;
pub trait Kernel<T: Real>: Copy + Send + Sync + 'static {
    fn name(&self) -> &'static str;
    fn support(&self) -> T;
    fn sigma(&self, dim: usize) -> T;
    fn f(&self, q: T) -> T;
    fn df(&self, q: T) -> T;
    #[inline]
    fn f_df(&self, q: T) -> (T, T) {
        (self.f(q), self.df(q))
    }
    #[inline]
    fn w<const D: usize>(&self, r: T, h: T) -> T {
        self.sigma(D) * self.f(r / h) / h.powi(D as i32)
    }
    #[inline]
    fn dw_dr<const D: usize>(&self, r: T, h: T) -> T {
        self.sigma(D) * self.df(r / h) / h.powi(D as i32 + 1)
    }
    #[inline]
    fn w_dw_dr<const D: usize>(&self, r: T, h: T) -> (T, T) {
        let (f, df) = self.f_df(r / h);
        let s = self.sigma(D) / h.powi(D as i32);
        (s * f, s * df / h)
    }
    #[inline]
    fn dw_dh<const D: usize>(&self, r: T, h: T) -> T {
        let q = r / h;
        let (f, df) = self.f_df(q);
        -self.sigma(D) * (T::c(D as f64) * f + q * df) / h.powi(D as i32 + 1)
    }
    #[inline]
    fn grad_w<const D: usize>(&self, x_ij: &SVector<T, D>, r: T, h: T) -> SVector<T, D> {
        if r > T::zero() {
            x_ij * (self.dw_dr::<D>(r, h) / r)
        } else {
            SVector::zeros()
        }
    }
}
#[derive(Clone, Copy, Debug, Default)]
pub struct Gaussian;
impl<T: Real> Kernel<T> for Gaussian {
    fn name(&self) -> &'static str {
        "gaussian"
    }
    fn support(&self) -> T {
        T::c(3.0)
    }
    fn sigma(&self, dim: usize) -> T {
        T::c(std::f64::consts::PI.powf(-(dim as f64) / 2.0))
    }
    fn f(&self, q: T) -> T {
        if q < T::c(3.0) {
            (-q * q).exp()
        } else {
            T::zero()
        }
    }
    fn df(&self, q: T) -> T {
        if q < T::c(3.0) {
            T::c(-2.0) * q * (-q * q).exp()
        } else {
            T::zero()
        }
    }
}
#[derive(Clone, Copy, Debug, Default)]
pub struct CubicSpline;
impl<T: Real> Kernel<T> for CubicSpline {
    fn name(&self) -> &'static str {
        "m4"
    }
    fn support(&self) -> T {
        T::c(2.0)
    }
    fn sigma(&self, dim: usize) -> T {
        T::c(
            [
                2.0 / 3.0,
                10.0 / (7.0 * std::f64::consts::PI),
                1.0 / std::f64::consts::PI,
            ][dim - 1],
        )
    }
    fn f(&self, q: T) -> T {
        if q < T::one() {
            T::one() - T::c(1.5) * q * q + T::c(0.75) * q * q * q
        } else if q < T::c(2.0) {
            let t = T::c(2.0) - q;
            T::c(0.25) * t * t * t
        } else {
            T::zero()
        }
    }
    fn df(&self, q: T) -> T {
        if q < T::one() {
            T::c(-3.0) * q + T::c(2.25) * q * q
        } else if q < T::c(2.0) {
            let t = T::c(2.0) - q;
            T::c(-0.75) * t * t
        } else {
            T::zero()
        }
    }
}
