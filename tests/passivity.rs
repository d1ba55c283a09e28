//! Where the damping of (12) dissipates: the passivity boundary speed against a
//! closed form per direction written here without `Vessel`, the failing speed
//! along a direction against the closed-form root, and the boundary scan.

use asv_fixed_time::vessel::{
    dissipated_power, failing_speed_along, is_dissipative, passivity_boundary_speed, Vessel,
    VesselParams,
};
use nalgebra::Vector3;
use proptest::prelude::*;

use crate::common::*;

/// The boundary speed for CyberShip II, computed here without `Vessel`, over
/// all directions ν = ρ(sin ψ, cos ψ cos θ, cos ψ sin θ): D is block-diagonal,
/// so νᵀD(ν)ν = ρ²q₂ + ρ³q₃ + ρ⁴q₄ with the coefficients of (12) (errata E4):
/// surge gives d₁₁(u)u² = (−X_u − X_|u|u|u| − X_uuu u²)u², sway–yaw the rest.
/// In a direction where q₂ + q₃ρ + q₄ρ² ≤ 0 for some ρ > 0, damping fails to
/// dissipate up to its largest root; the boundary is the sup of that root
/// (1200 × 1200 directions, ψ ∈ [0, π/2] by the symmetry u → −u).
fn independent_passivity_boundary() -> f64 {
    let n = 1200;
    let mut worst = 0.0_f64;
    for i in 0..=n {
        let psi = std::f64::consts::FRAC_PI_2 * i as f64 / n as f64;
        let (su, cu) = psi.sin_cos();
        for k in 0..2 * n {
            let th = std::f64::consts::PI * k as f64 / n as f64;
            let (s, c) = th.sin_cos();
            worst = worst.max(independent_failing_speed(su, cu * c, cu * s));
        }
    }
    worst
}

/// Along the unit direction (u, v, r), the largest ρ > 0 at which
/// q₂ + q₃ρ + q₄ρ² ≤ 0 (0 if none, ∞ if unbounded), with the coefficients
/// of (12) written out as in [`independent_passivity_boundary`].
fn independent_failing_speed(u: f64, v: f64, r: f64) -> f64 {
    independent_failing_speed_of(&VesselParams::cybership2(), u, v, r)
}

/// [`independent_failing_speed`] for the vessel of `p`.
fn independent_failing_speed_of(p: &VesselParams, u: f64, v: f64, r: f64) -> f64 {
    let (q2, q3, q4) = independent_form_coefficients(p, u, v, r);
    // Largest root of q4 ρ² + q3 ρ + q2 = 0 with ρ > 0, if the
    // polynomial is negative somewhere on ρ > 0.
    if q4 < -1e-15 {
        // Negative for all large ρ: dissipation fails at unbounded speed.
        f64::INFINITY
    } else if q4 > 1e-15 {
        let disc = q3 * q3 - 4.0 * q4 * q2;
        if disc < 0.0 {
            0.0
        } else if q3 <= 0.0 {
            ((-q3 + disc.sqrt()) / (2.0 * q4)).max(0.0)
        } else {
            // The product of the roots is q2/q4: the larger one without
            // the cancellation of −q3 + √disc.
            ((2.0 * q2) / (-q3 - disc.sqrt())).max(0.0)
        }
    } else if q3 > 0.0 {
        (-q2 / q3).max(0.0)
    } else if q2 < 0.0 || q3 < 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// How far the scan's root along `w` may lie from the closed form's
/// `expected` (0 where that is 0 or unbounded, compared exactly): the scan
/// reads its coefficients off three evaluations of the form, each rounded to
/// about 64 ulps of the largest damping term (|Y_|v|v|| = 36.5); a
/// coefficient error δ moves the root by δ(1 + ρ + ρ²)/|q₃ + 2q₄ρ|, capped
/// near a double root by the square-root shift 2√(δ(1 + ρ + ρ²)/q₄).
fn root_tolerance(p: &VesselParams, w: &Vector3<f64>, expected: f64) -> f64 {
    if !(expected.is_finite() && expected > 0.0) {
        return 0.0;
    }
    let (_, q3, q4) = independent_form_coefficients(p, w[0], w[1], w[2]);
    let shift = 64.0 * f64::EPSILON * 36.5 * (1.0 + expected + expected * expected);
    (shift / (q3 + 2.0 * q4 * expected).abs()).min(2.0 * (shift / q4.abs()).sqrt())
}

/// (q₂, q₃, q₄) of νᵀD(ν)ν = ρ²q₂ + ρ³q₃ + ρ⁴q₄ along the unit direction
/// (u, v, r), from the coefficients of (12).
fn independent_form_coefficients(p: &VesselParams, u: f64, v: f64, r: f64) -> (f64, f64, f64) {
    let q2 = -p.x_u * u * u - p.y_v * v * v - (p.y_r + p.n_v) * v * r - p.n_r * r * r;
    let q3 = -p.x_abs_u_u * u.abs() * u * u
        - (p.y_abs_v_v * v.abs() + p.y_abs_r_v * r.abs()) * v * v
        - (p.y_abs_v_r * v.abs()
            + p.y_abs_r_r * r.abs()
            + p.n_abs_v_v * v.abs()
            + p.n_abs_r_v * r.abs())
            * v
            * r
        - (p.n_abs_v_r * v.abs() + p.n_abs_r_r * r.abs()) * r * r;
    let q4 = -p.x_uuu * u * u * u * u;
    (q2, q3, q4)
}

/// The boundary speed (regression guard: the value both scans give, 0.3894,
/// also written in the doc comment of `vessel::passivity`).
pub(crate) const CYBERSHIP2_PASSIVITY_BOUNDARY: f64 = 0.3894;

#[test]
fn the_passivity_boundary_agrees_with_a_closed_form_per_direction() {
    let independent = independent_passivity_boundary();
    let (scanned, _) = passivity_boundary_speed(&Vessel::cybership2(), 400);
    let scanned = scanned.unwrap();
    assert!(
        (independent - scanned).abs() < 5e-4,
        "closed form {independent} vs the library's scan {scanned}"
    );
    assert!((independent - CYBERSHIP2_PASSIVITY_BOUNDARY).abs() < 5e-4);
}

#[test]
fn damping_is_not_dissipative_at_low_speed() {
    let vessel = Vessel::cybership2();
    let (boundary, direction) = passivity_boundary_speed(&vessel, 400);
    let boundary = boundary.expect("CyberShip II dissipates at high speed in every direction");
    assert!(
        (boundary - CYBERSHIP2_PASSIVITY_BOUNDARY).abs() < 5e-4,
        "boundary {boundary}, direction {direction}"
    );
    // Sway and yaw rate of opposite sign, as the doc comment says.
    assert!(
        direction[0].abs() < 1e-6 && direction[1] * direction[2] < 0.0,
        "{direction}"
    );
    // Just below the boundary, in its direction, damping feeds energy in.
    let below = direction * (0.95 * boundary);
    assert!(
        !is_dissipative(&vessel, &below),
        "νᵀDν = {}",
        dissipated_power(&vessel, &below)
    );
    // At small speeds in that direction it fails too (the D(0) cross terms win) …
    assert!(!is_dissipative(&vessel, &(direction * 1e-3)));
    // … but pure surge always dissipates.
    assert!(is_dissipative(&vessel, &Vector3::new(1e-3, 0.0, 0.0)));
    // The numbers of errata R5: d23 + d32 ≈ 7.2 at ν = 0 while d22 d33 ≈ 1.7.
    let d0 = vessel.damping(&Vector3::<f64>::zeros());
    assert!((d0[(1, 2)] + d0[(2, 1)] - 7.2187).abs() < 1e-3);
    assert!((d0[(1, 1)] * d0[(2, 2)] - 1.6903).abs() < 1e-3);
    assert!(
        (d0[(1, 2)] + d0[(2, 1)]).powi(2) > 4.0 * d0[(1, 1)] * d0[(2, 2)],
        "symmetric part of D(0) indefinite"
    );
}
proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn the_failing_speed_along_a_direction_is_the_closed_form_root(dir in vector(1.0)) {
        // Every direction with surge (the X_uuu u² term makes the form a
        // quadratic in ρ), where the boundary's own direction (u = 0) says
        // nothing: catches a wrong root (−b − √disc), a wrong coefficient
        // (c, b from the three evaluations) or a flipped branch. It also
        // found −b + √disc losing seven digits where b > 0 and C ∝ u⁴ is
        // small (both sides now take the root from the product of the
        // roots there; the exact root of the saved case, 0.0204928687371,
        // by 50-digit arithmetic, is what both give).
        prop_assume!(dir.norm() > 1e-3);
        let w = dir.normalize();
        prop_assume!(w[0].abs() > 1e-2);
        let expected = independent_failing_speed(w[0], w[1], w[2]);
        let got = failing_speed_along(&Vessel::cybership2(), &w).unwrap_or(f64::INFINITY);
        let tolerance = root_tolerance(&VesselParams::cybership2(), &w, expected);
        prop_assert!(tolerance.is_finite(), "tolerance {tolerance} along {w}");
        prop_assert!(
            got == expected || (got - expected).abs() <= tolerance + 1e-12,
            "along {w}: {got} vs {expected} (tolerance {tolerance})"
        );
    }

    #[test]
    fn the_failing_speed_with_negative_quadratic_surge_damping_is_the_closed_form_root(
        dir in vector(1.0), x_abs_u_u in 0.5_f64..5.0, cubic_pushes in any::<bool>(),
    ) {
        // X_|u|u > 0 (a vessel whose quadratic surge damping pushes): along
        // directions of mostly surge the form's ρ³ coefficient is negative,
        // the branch (−b + √disc)/(2c) that CyberShip II never takes; with
        // X_uuu > 0 as well the ρ⁴ coefficient is negative and dissipation
        // fails at unbounded speed (`None`).
        prop_assume!(dir.norm() > 1e-3);
        let w = dir.normalize();
        prop_assume!(w[0].abs() > 0.5);
        let mut p = VesselParams::cybership2();
        p.x_abs_u_u = x_abs_u_u;
        if cubic_pushes {
            p.x_uuu = -p.x_uuu;
        }
        let (_, q3, _) = independent_form_coefficients(&p, w[0], w[1], w[2]);
        let expected = independent_failing_speed_of(&p, w[0], w[1], w[2]);
        let tolerance = root_tolerance(&p, &w, expected);
        let got = failing_speed_along(&Vessel::new(p).unwrap(), &w).unwrap_or(f64::INFINITY);
        prop_assert!(tolerance.is_finite(), "tolerance {tolerance} along {w}");
        prop_assert!(
            got == expected || (got - expected).abs() <= tolerance + 1e-12,
            "along {w}, X_|u|u = {x_abs_u_u}: {got} vs {expected} (q3 = {q3})"
        );
    }

    #[test]
    fn the_failing_speed_without_surge_is_the_closed_form_root_for_any_damping_signs(
        psi in 0.0_f64..std::f64::consts::TAU, linear in -1.0_f64..1.0, quadratic in 0usize..3,
    ) {
        // Along u = 0 the form has no ρ⁴ term, so its branches for a linear
        // or constant A + Bρ decide: sway–yaw's linear damping scaled by
        // `linear` (A of either sign), its quadratic damping by −1, 0 or 1
        // (B < 0, B = 0, B > 0). Catches the B ≤ 0 branches' tests
        // (`a > 0 && b >= −tiny`) read another way.
        let w = Vector3::new(0.0, psi.cos(), psi.sin());
        let mut p = VesselParams::cybership2();
        let q = [-1.0, 0.0, 1.0][quadratic];
        for (name, value) in p.fields_mut() {
            if ["y_v", "y_r", "n_v", "n_r"].contains(&name) {
                *value *= linear;
            } else if name.starts_with("y_abs") || name.starts_with("n_abs") {
                *value *= q;
            }
        }
        let expected = independent_failing_speed_of(&p, w[0], w[1], w[2]);
        let (a, b, _) = independent_form_coefficients(&p, w[0], w[1], w[2]);
        prop_assume!(a.abs() > 1e-9 && (b == 0.0 || b.abs() > 1e-9));
        let got = failing_speed_along(&Vessel::new(p).unwrap(), &w).unwrap_or(f64::INFINITY);
        let agree = if expected.is_finite() {
            (got - expected).abs() <= 1e-12 * (1.0 + expected)
        } else {
            got == expected
        };
        prop_assert!(agree, "along {w}, A = {a}, B = {b}: {got} vs {expected}");
    }

}

#[test]
fn the_boundary_scan_returns_the_first_unit_direction_of_its_grid_with_its_speed() {
    // The scan's grid as its doc states it, walked here: catches a direction
    // that is not a unit vector (a product of the angles' sines and cosines
    // read as a sum), a later direction among equal speeds, and a speed that
    // is not the one along the direction returned; −w fails up to the same
    // speed (the form is even in ν). Not dissipative at ν = 0 (νᵀDν = 0 is not > 0).
    let vessel = Vessel::cybership2();
    let polar = 60;
    let (speed, direction) = passivity_boundary_speed(&vessel, polar);
    let speed = speed.unwrap();
    assert!((direction.norm() - 1.0).abs() < 1e-12, "{direction}");
    assert_eq!(failing_speed_along(&vessel, &direction), Some(speed));
    let expected = independent_failing_speed(direction[0], direction[1], direction[2]);
    assert!((speed - expected).abs() <= 1e-9, "{speed} vs {expected}");
    let pi = std::f64::consts::PI;
    let mut first = None;
    let mut largest = 0.0_f64;
    for i in 0..=polar {
        let theta = pi * i as f64 / polar as f64;
        for j in 0..2 * polar {
            let psi = pi * j as f64 / polar as f64;
            let w = Vector3::new(
                theta.cos(),
                theta.sin() * psi.cos(),
                theta.sin() * psi.sin(),
            );
            // The scan's own per-direction speeds (held to the closed form
            // by the proptest above): w and −w differ in their last bits.
            let along = failing_speed_along(&vessel, &w).unwrap();
            largest = largest.max(along);
            if first.is_none() && along == speed {
                first = Some(w);
            }
        }
    }
    // The largest over the whole grid (w and −w differ in their last bits:
    // a scan over half the ψ range returns the smaller of a pair).
    assert_eq!(speed, largest);
    assert_eq!(first, Some(direction));
    let opposite = failing_speed_along(&vessel, &-direction).unwrap();
    assert!((opposite - speed).abs() <= 1e-12, "{opposite} vs {speed}");
    assert!(!is_dissipative(&vessel, &Vector3::zeros()));
}
