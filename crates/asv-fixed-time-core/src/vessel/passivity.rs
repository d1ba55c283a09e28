//! The passivity finding of errata R5: for CyberShip II the damping D(ν) of
//! eq. (12) is not positive definite at low speed, so νᵀD(ν)ν > 0 (the
//! dissipativity a passivity argument would need) fails in part of the
//! velocity space.
//!
//! Along a ray ν = ρw (‖w‖ = 1) every entry of D is affine in ρ except the
//! X_uuu u² term, so νᵀD(ρw)ν = ρ²(A(w) + B(w)ρ + C(w)ρ²) exactly, and the
//! speeds at which dissipation fails are those where that quadratic is ≤ 0.
//! For the CyberShip II values the largest such speed, over a grid of 400 × 800
//! directions, is ‖ν‖ ≈ 0.3894 (in the mixed units of (u, v, r): m/s and
//! rad/s), reached near w = (0, 0.383, −0.924), that is sway and yaw rate of
//! opposite sign; at ν → 0 the worst quadratic form value is A ≈ −2.25.
//! Above that speed νᵀDν > 0 in every sampled direction.

use core::f64::consts::PI;

use nalgebra::{RealField, Vector3};

use crate::scalar::math;

use super::Vessel;

/// The power dissipated by damping, νᵀD(ν)ν (eq. (12)); the energy balance of
/// eq. (7) reads d/dt(½νᵀMν) = νᵀτ − νᵀD(ν)ν + νᵀMRᵀd because νᵀC(ν)ν = 0.
pub fn dissipated_power<T: RealField + Copy>(vessel: &Vessel, nu: &Vector3<T>) -> T {
    nu.dot(&(vessel.damping(nu) * nu))
}

/// Whether damping dissipates energy at ν: νᵀD(ν)ν > 0. False at ν = 0 and,
/// for CyberShip II, in a region of low speeds (see the module docs).
pub fn is_dissipative(vessel: &Vessel, nu: &Vector3<f64>) -> bool {
    dissipated_power(vessel, nu) > 0.0
}

/// The largest speed ‖ν‖ at which νᵀD(ν)ν ≤ 0 for some direction of a
/// `polar × 2·polar` grid of unit directions
/// w = (cos θ, sin θ cos ψ, sin θ sin ψ), θ = πi/`polar` (i = 0 … `polar`),
/// ψ = πj/`polar` (j = 0 … 2·`polar` − 1), i outer, with the direction where
/// it is reached (the first in that order among equal speeds; `polar` below
/// 2 counts as 2). `None` for the speed means dissipation fails at unbounded
/// speed along some sampled direction (the first such direction).
pub fn passivity_boundary_speed(vessel: &Vessel, polar: usize) -> (Option<f64>, Vector3<f64>) {
    let polar = polar.max(2);
    let mut worst = 0.0_f64;
    let mut worst_direction = Vector3::zeros();
    for i in 0..=polar {
        let theta = PI * i as f64 / polar as f64;
        for j in 0..2 * polar {
            let psi = PI * j as f64 / polar as f64;
            let w = Vector3::new(
                math::cos(theta),
                math::sin(theta) * math::cos(psi),
                math::sin(theta) * math::sin(psi),
            );
            let speed = failing_speed_along(vessel, &w);
            match speed {
                None => return (None, w),
                Some(s) if s > worst => {
                    worst = s;
                    worst_direction = w;
                }
                Some(_) => {}
            }
        }
    }
    (Some(worst), worst_direction)
}

/// Along the ray ν = ρw (w a unit direction), the largest ρ ≥ 0 with
/// A(w) + B(w)ρ + C(w)ρ² ≤ 0, where νᵀD(ν)ν = ρ²(A + Bρ + Cρ²) with D(ν) of
/// eq. (12) (errata R5; 0 if there
/// is none); `None` if the quadratic is ≤ 0 for all large ρ (dissipation
/// fails at unbounded speed).
pub fn failing_speed_along(vessel: &Vessel, w: &Vector3<f64>) -> Option<f64> {
    // Exact polynomial coefficients from three evaluations of the form.
    let form = |rho: f64| {
        if rho == 0.0 {
            w.dot(&(vessel.damping(&Vector3::zeros()) * w))
        } else {
            dissipated_power(vessel, &(w * rho)) / (rho * rho)
        }
    };
    let a = form(0.0);
    let f1 = form(1.0);
    let f2 = form(2.0);
    let c = (f2 - 2.0 * f1 + a) / 2.0;
    let b = f1 - a - c;
    let tiny = 1e-12;
    if c > tiny {
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            Some(0.0)
        } else {
            // The larger root without cancellation: where b > 0, −b + √disc
            // loses the digits of 4ac (seven of them from a direction of
            // small surge, where C ∝ u⁴), so it is 2a/(−b − √disc) there.
            let root = if b <= 0.0 {
                (-b + math::sqrt(disc)) / (2.0 * c)
            } else {
                (2.0 * a) / (-b - math::sqrt(disc))
            };
            // A root at or below 0 (−0.0 from a = −0) is 0.
            Some(if root > 0.0 { root } else { 0.0 })
        }
    } else if c < -tiny {
        // The quadratic is negative for all large ρ: dissipation fails at unbounded speed.
        None
    } else if b > tiny {
        Some((-a / b).max(0.0))
    } else if a > 0.0 && b >= -tiny {
        Some(0.0)
    } else {
        None
    }
}
