//! Linear theory of the Kelvin-Helmholtz instability of a vortex sheet between two uniform
//! layers, incompressible and compressible, between mirror walls.
//!
//! Layer j (upper y > 0, lower y < 0) has density ρ_j, sound speed c_j, velocity U_j along x and
//! depth H_j to its wall. A mode ∝ exp(i(kx − ωt)) has, in each layer, the pressure perturbation
//! P_j(y) ∝ cosh(κ_j (H_j − |y|)) with κ_j² = k² − Ω_j²/c_j², Ω_j = ω − kU_j (linearised Euler
//! equations; the wall makes ∂P/∂y = 0 there). Continuity of pressure and of the interface
//! displacement gives the dispersion relation (Miles 1958, J. Fluid Mech. 4, 538, with walls)
//!
//! ```text
//! F(ω) = ρ_u Ω_u² coth(κ_u H_u)/κ_u + ρ_l Ω_l² coth(κ_l H_l)/κ_l = 0.
//! ```
//!
//! coth(κH)/κ is even in κ, so F does not depend on the branch of the square root. For c → ∞
//! (κ_j = k) and deep layers it reduces to ρ_u Ω_u² + ρ_l Ω_l² = 0, the incompressible vortex
//! sheet, with growth rate σ = k |U_u − U_l| √(ρ_u ρ_l)/(ρ_u + ρ_l); the KHI time of Cha,
//! Inutsuka & Nayakshin (2010, Eq. 25) is τ_KH = 2π/σ at k = 2π/λ.
//!
//! For the set-up of their §4.1 (γ = 5/3, P = 2.5, ρ = 1 : 2, Mach 0.22 and 0.3 of each layer's
//! own sound speed, λ = 1/6, walls at ±1/6) these give v_shear = 0.882, τ_KH = 0.401 (the paper
//! states 0.43; sound speeds with γ = 1.4 would give 0.437), and a compressible growth rate
//! 0.953 σ_incompressible (the walls change it by 4e-6); for §4.2 (1 : 10, Mach 0.2 and 0.63)
//! τ_KH = 0.711 and 1.018 σ_incompressible.

use gsph::nalgebra::Complex;

type C = Complex<f64>;

/// One layer of the two-layer shear flow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layer {
    pub rho: f64,
    /// Sound speed.
    pub c: f64,
    /// Velocity along the interface.
    pub u: f64,
    /// Distance from the interface to the mirror wall (`f64::INFINITY`: no wall).
    pub depth: f64,
}

impl Layer {
    /// A layer of an ideal gas at pressure `p` moving at Mach `mach` (signed) of its own sound
    /// speed √(γP/ρ).
    pub fn ideal_gas(gamma: f64, rho: f64, p: f64, mach: f64, depth: f64) -> Self {
        let c = (gamma * p / rho).sqrt();
        Self {
            rho,
            c,
            u: mach * c,
            depth,
        }
    }
}

/// Growth rate of the incompressible vortex sheet, σ = k Δv √(ρ_u ρ_l)/(ρ_u + ρ_l).
pub fn incompressible_rate(k: f64, dv: f64, rho_u: f64, rho_l: f64) -> f64 {
    k * dv.abs() * (rho_u * rho_l).sqrt() / (rho_u + rho_l)
}

/// τ_KH = λ (ρ_u + ρ_l)/(v_shear √(ρ_u ρ_l)) (Cha, Inutsuka & Nayakshin 2010, Eq. 25), i.e.
/// 2π over the incompressible growth rate of wavelength λ.
pub fn tau_kh(lambda: f64, rho_u: f64, rho_l: f64, v_shear: f64) -> f64 {
    lambda * (rho_u + rho_l) / (v_shear.abs() * (rho_u * rho_l).sqrt())
}

/// coth(κH)/κ for complex κ, with its limit 1/κ for H = ∞ (and H for κ → 0).
fn coth_over(kappa: C, depth: f64) -> C {
    if depth.is_infinite() {
        return C::new(1.0, 0.0) / kappa;
    }
    // Even in κ: take the root with Re(κH) ≥ 0, where e^{−2κH} does not overflow.
    let kappa = if kappa.re < 0.0 { -kappa } else { kappa };
    let z = kappa * depth;
    if z.norm() < 1e-6 {
        // coth z = 1/z + z/3 + O(z³).
        return C::new(1.0, 0.0) / (kappa * kappa * depth) + C::new(depth / 3.0, 0.0);
    }
    let e = (-z * 2.0).exp();
    (C::new(1.0, 0.0) + e) / ((C::new(1.0, 0.0) - e) * kappa)
}

/// The dispersion function F(ω) of the module docs.
pub fn dispersion(omega: C, k: f64, upper: &Layer, lower: &Layer) -> C {
    let term = |l: &Layer| {
        let om = omega - k * l.u;
        let kappa = (C::new(k * k, 0.0) - om * om / (l.c * l.c)).sqrt();
        om * om * l.rho * coth_over(kappa, l.depth)
    };
    term(upper) + term(lower)
}

/// The unstable mode of wavenumber k: the root ω of F with the largest growth rate Im ω,
/// found by Newton's method (complex-step derivative) from the incompressible root; `None` when
/// Newton does not converge to a root with Im ω > 0 (a stable sheet).
pub fn unstable_mode(k: f64, upper: &Layer, lower: &Layer) -> Option<C> {
    let (ru, rl) = (upper.rho, lower.rho);
    let start = C::new(
        k * (ru * upper.u + rl * lower.u) / (ru + rl),
        incompressible_rate(k, upper.u - lower.u, ru, rl),
    );
    let mut w = start;
    let scale = start.norm();
    for _ in 0..100 {
        let f = dispersion(w, k, upper, lower);
        let d = 1e-7 * scale;
        let df =
            (dispersion(w + d, k, upper, lower) - dispersion(w - d, k, upper, lower)) / (2.0 * d);
        let step = f / df;
        // Damped Newton: never more than a tenth of the scale at once.
        let step = if step.norm() > 0.1 * scale {
            step * (0.1 * scale / step.norm())
        } else {
            step
        };
        w -= step;
        if step.norm() <= 1e-13 * scale {
            return (w.im > 1e-9 * scale).then_some(w);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Equal densities and sound speeds, U_u = −U_l = U, deep layers: ω = iσ with
    /// σ²/(kc)² = √(1 + 4m²) − 1 − m², m = U/c, unstable for m < √2 (Δv < 2√2 c, Miles 1958).
    fn symmetric_rate(k: f64, c: f64, u: f64) -> f64 {
        let m = u / c;
        let s = (1.0 + 4.0 * m * m).sqrt() - 1.0 - m * m;
        k * c * s.max(0.0).sqrt()
    }

    #[test]
    fn symmetric_sheet_matches_the_closed_form() {
        let k = 2.0 * std::f64::consts::PI;
        for m in [0.05, 0.3, 0.7, 1.0, 1.3] {
            let up = Layer {
                rho: 1.0,
                c: 1.0,
                u: m,
                depth: f64::INFINITY,
            };
            let lo = Layer { u: -m, ..up };
            let w = unstable_mode(k, &up, &lo).expect("unstable below sqrt(2)");
            let sigma = symmetric_rate(k, 1.0, m);
            assert!(
                (w.im - sigma).abs() <= 1e-9 * sigma,
                "m = {m}: {} vs {sigma}",
                w.im
            );
            assert!(w.re.abs() <= 1e-9 * sigma, "m = {m}: Re w = {}", w.re);
        }
        let up = Layer {
            rho: 1.0,
            c: 1.0,
            u: 1.5,
            depth: f64::INFINITY,
        };
        let lo = Layer { u: -1.5, ..up };
        assert!(unstable_mode(k, &up, &lo).is_none(), "stable above sqrt(2)");
    }

    #[test]
    fn incompressible_limit_with_unequal_layers() {
        // c → ∞ at fixed velocities: the rate tends to the incompressible one as O(M²).
        let k = 12.0;
        for c in [1e2, 1e3] {
            let up = Layer {
                rho: 1.0,
                c,
                u: 0.45,
                depth: f64::INFINITY,
            };
            let lo = Layer {
                rho: 2.0,
                c: c / 2f64.sqrt(),
                u: -0.43,
                depth: f64::INFINITY,
            };
            let w = unstable_mode(k, &up, &lo).unwrap();
            let s0 = incompressible_rate(k, 0.88, 1.0, 2.0);
            let m2 = (0.88 / lo.c).powi(2);
            assert!(
                (w.im / s0 - 1.0).abs() <= 2.0 * m2,
                "c = {c}: {} vs {s0}",
                w.im
            );
            let re0 = k * (0.45 - 2.0 * 0.43) / 3.0;
            assert!(
                (w.re - re0).abs() <= 2.0 * m2 * s0,
                "c = {c}: {} vs {re0}",
                w.re
            );
        }
    }

    #[test]
    fn walls_in_the_incompressible_limit() {
        // ρ_u Ω_u² coth(kH_u) + ρ_l Ω_l² coth(kH_l) = 0, a quadratic in ω.
        let k = 2.0 * std::f64::consts::PI / 0.5;
        let (hu, hl) = (0.1, 0.2);
        let up = Layer {
            rho: 1.0,
            c: 1e4,
            u: 0.5,
            depth: hu,
        };
        let lo = Layer {
            rho: 3.0,
            c: 1e4,
            u: -0.5,
            depth: hl,
        };
        let (a, b) = (1.0 / (k * hu).tanh(), 3.0 / (k * hl).tanh());
        let re = k * (a * 0.5 - b * 0.5) / (a + b);
        let sigma = k * 1.0 * (a * b).sqrt() / (a + b);
        let w = unstable_mode(k, &up, &lo).unwrap();
        assert!((w.im / sigma - 1.0).abs() < 1e-6, "{} vs {sigma}", w.im);
        assert!((w.re - re).abs() < 1e-6 * sigma, "{} vs {re}", w.re);
    }

    #[test]
    fn tau_kh_is_two_pi_over_the_incompressible_rate() {
        let (lambda, dv) = (1.0 / 6.0, 0.88);
        let k = 2.0 * std::f64::consts::PI / lambda;
        let t = tau_kh(lambda, 1.0, 2.0, dv);
        let s = incompressible_rate(k, dv, 1.0, 2.0);
        assert!((t * s / (2.0 * std::f64::consts::PI) - 1.0).abs() < 1e-14);
    }
}
