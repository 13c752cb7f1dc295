//! Ideal-gas equation of state.

use crate::error::{Error, Result};
use crate::real::Real;

/// Ideal gas, P = (γ − 1) ρ u, c = √(γ P / ρ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdealGas<T> {
    gamma: T,
}

impl<T: Real> IdealGas<T> {
    /// Requires a finite γ > 1.
    pub fn new(gamma: T) -> Result<Self> {
        let g = gamma.to_f64();
        if !g.is_finite() || g <= 1.0 {
            return Err(Error::InvalidParameter {
                name: "gamma",
                value: g,
                reason: "the ratio of specific heats must be finite and > 1",
            });
        }
        Ok(Self { gamma })
    }
    #[inline(always)]
    pub fn gamma(&self) -> T {
        self.gamma
    }
    /// Pressure from density and specific internal energy.
    #[inline(always)]
    pub fn pressure(&self, rho: T, u: T) -> T {
        (self.gamma - T::one()) * rho * u
    }
    /// Adiabatic sound speed from density and pressure.
    #[inline(always)]
    pub fn sound_speed(&self, rho: T, p: T) -> T {
        (self.gamma * p / rho).sqrt()
    }
    /// Specific internal energy that gives pressure `p` at density `rho`.
    #[inline(always)]
    pub fn energy(&self, rho: T, p: T) -> T {
        p / ((self.gamma - T::one()) * rho)
    }
}
