//! Vessel model of Section 3: Jacobians against automatic differentiation and
//! finite differences, structural identities, passivity, validation.

use approx::assert_relative_eq;
use asv_fixed_time::vessel::{
    dissipated_power, failing_speed_along, is_dissipative, passivity_boundary_speed, Vessel,
    VesselParams,
};
use nalgebra::{SVector, Vector3, Vector6};
use num_dual::{gradient, jacobian, DualSVec64};
use proptest::prelude::*;

use crate::alloc_counter::allocations_during;
use crate::common::*;

fn split(x: &SVector<f64, 6>) -> (Vector3<f64>, Vector3<f64>) {
    (
        x.fixed_rows::<3>(0).into_owned(),
        x.fixed_rows::<3>(3).into_owned(),
    )
}

fn plant_as_vector(
    vessel: &Vessel,
    x: &Vector6<f64>,
    tau: &Vector3<f64>,
    d: &Vector3<f64>,
) -> Vector6<f64> {
    let (eta, nu) = split(x);
    let (eta_dot, nu_dot) = vessel.plant_rhs(&eta, &nu, tau, d);
    Vector6::new(
        eta_dot[0], eta_dot[1], eta_dot[2], nu_dot[0], nu_dot[1], nu_dot[2],
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The entry-wise N(ν) equals the product (C(ν) + D(ν))ν of (11)–(12) on
    /// random vessels (m₂₃ = m₃₂ ≠ 0 as symmetry requires, unequal damping):
    /// catches a swapped entry
    /// (C₂₃ for C₁₃, D₂₃ for D₃₂) or a lost sign of the skew-symmetric C.
    #[test]
    fn hydrodynamic_force_equals_the_matrix_product(
        nu in velocity(),
        scale in proptest::array::uniform8(0.5_f64..2.0),
        added in -3.0_f64..0.0,
    ) {
        let mut p = VesselParams::cybership2();
        p.m *= scale[0];
        p.y_r_dot = added;
        p.n_v_dot = added;
        p.x_abs_u_u *= scale[1];
        p.y_abs_v_v *= scale[2];
        p.y_abs_r_v *= scale[3];
        p.y_abs_v_r *= scale[4];
        p.n_abs_v_v *= scale[5];
        p.n_abs_r_r *= scale[6];
        p.n_r *= scale[7];
        let vessel = Vessel::new(p).unwrap();
        let fast = vessel.hydrodynamic_force(&nu);
        let plain = vessel.hydrodynamic_force_of_matrices(&nu);
        for i in 0..3 {
            prop_assert!((fast[i] - plain[i]).abs() <= 1e-14 * plain[i].abs().max(1e-300), "N[{i}]: {} vs {}", fast[i], plain[i]);
        }
    }

    #[test]
    fn plant_jacobian_matches_dual_numbers_and_finite_differences(
        eta in vector(5.0), phi in angle(), nu in velocity(), tau in vector(20.0), d in vector(10.0)
    ) {
        let vessel = Vessel::cybership2();
        let eta = Vector3::new(eta[0], eta[1], phi);
        let x = Vector6::new(eta[0], eta[1], eta[2], nu[0], nu[1], nu[2]);
        let explicit = vessel.plant_jacobian(&eta, &nu, &d);
        let (_, auto) = jacobian(
            |x: SVector<DualSVec64<6>, 6>| {
                let eta = x.fixed_rows::<3>(0).into_owned();
                let nu = x.fixed_rows::<3>(3).into_owned();
                let tau = tau.map(DualSVec64::from_re);
                let d = d.map(DualSVec64::from_re);
                let (a, b) = vessel.plant_rhs(&eta, &nu, &tau, &d);
                SVector::<DualSVec64<6>, 6>::from_iterator(a.iter().chain(b.iter()).copied())
            },
            &x,
        );
        assert_matrix_close("∂(η̇,ν̇)/∂(η,ν) vs AD", &explicit, &auto, AD_TOLERANCE);
        let fd = finite_difference_jacobian(|x| plant_as_vector(&vessel, x, &tau, &d), &x);
        assert_matrix_close("∂(η̇,ν̇)/∂(η,ν) vs FD", &explicit, &fd, FD_TOLERANCE);
    }

    #[test]
    fn input_jacobian_is_the_inverse_inertia(phi in angle(), nu in velocity(), tau in vector(20.0)) {
        let vessel = Vessel::cybership2();
        let (_, auto) = jacobian(
            |t: SVector<DualSVec64<3>, 3>| {
                let nu = nu.map(DualSVec64::from_re);
                vessel.acceleration(DualSVec64::from_re(phi), &nu, &t, &Vector3::zeros())
            },
            &tau,
        );
        assert_matrix_close("∂ν̇/∂τ vs AD", &vessel.acceleration_input_jacobian(), &auto, AD_TOLERANCE);
        assert_relative_eq!(vessel.acceleration_input_jacobian() * vessel.mass_matrix(), nalgebra::Matrix3::identity(), epsilon = 1e-14);
    }

    #[test]
    fn coriolis_is_skew_and_does_no_work(nu in vector(3.0)) {
        let vessel = Vessel::cybership2();
        let c = vessel.coriolis(&nu);
        assert_relative_eq!(c, -c.transpose(), epsilon = 0.0);
        let work = nu.dot(&(c * nu));
        prop_assert!(work.abs() <= 1e-12 * (1.0 + nu.norm_squared() * c.amax()), "νᵀCν = {work}");
    }

    #[test]
    fn kinetic_energy_is_half_nu_m_nu_and_changes_at_the_power_balance(
        phi in angle(), nu in vector(3.0), tau in vector(20.0), d in vector(10.0)
    ) {
        // ½ Σᵢⱼ Mᵢⱼνᵢνⱼ written out (M from the SymPy-checked mass matrix),
        // and dE/dt = ∇E·ν̇ by num-dual AD through the generic kinetic_energy
        // equal to νᵀ(τ − D(ν)ν) + νᵀMRᵀd. Catches a lost or wrong ½ (a
        // factor 2 or 4, or ½ added) in kinetic_energy.
        let vessel = Vessel::cybership2();
        let m = vessel.mass_matrix();
        let mut written = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                written += 0.5 * m[(i, j)] * nu[i] * nu[j];
            }
        }
        let e = vessel.kinetic_energy(&nu);
        prop_assert!((e - written).abs() <= 1e-12 * (1.0 + written.abs()), "{e} vs {written}");
        let (_, grad) = gradient(|x: SVector<DualSVec64<3>, 3>| vessel.kinetic_energy(&x), &nu);
        let rate = grad.dot(&vessel.acceleration(phi, &nu, &tau, &d));
        let r = asv_fixed_time::geometry::rotation(phi);
        let balance = nu.dot(&tau) - dissipated_power(&vessel, &nu) + nu.dot(&(m * r.transpose() * d));
        prop_assert!((rate - balance).abs() <= 1e-11 * (1.0 + balance.abs()), "{rate} vs {balance}");
    }

    #[test]
    fn energy_balance_holds_along_the_dynamics(phi in angle(), nu in vector(3.0), tau in vector(20.0), d in vector(10.0)) {
        // d/dt(½νᵀMν) = νᵀMν̇ (M symmetric) must equal νᵀ(τ − D(ν)ν) + νᵀMRᵀd.
        let vessel = Vessel::cybership2();
        let m = vessel.mass_matrix();
        let nu_dot = vessel.acceleration(phi, &nu, &tau, &d);
        let power = nu.dot(&(m * nu_dot));
        let r = asv_fixed_time::geometry::rotation(phi);
        let balance = nu.dot(&tau) - dissipated_power(&vessel, &nu) + nu.dot(&(m * r.transpose() * d));
        prop_assert!((power - balance).abs() <= 1e-11 * (1.0 + balance.abs()), "{power} vs {balance}");
    }

    #[test]
    fn above_the_boundary_speed_damping_dissipates(dir in vector(1.0), extra in 0.001_f64..5.0) {
        prop_assume!(dir.norm() > 1e-3);
        let vessel = Vessel::cybership2();
        let nu = dir.normalize() * (CYBERSHIP2_PASSIVITY_BOUNDARY * 1.0001 + extra);
        prop_assert!(is_dissipative(&vessel, &nu), "νᵀDν = {} ≤ 0 at ν = {nu}", dissipated_power(&vessel, &nu));
    }
}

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
const CYBERSHIP2_PASSIVITY_BOUNDARY: f64 = 0.3894;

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

#[test]
fn cybership2_inertia_is_symmetric_positive_definite() {
    let vessel = Vessel::cybership2();
    let m = vessel.mass_matrix();
    assert_eq!(m, m.transpose());
    let eig = m.symmetric_eigenvalues();
    assert!(eig.iter().all(|&l| l > 0.0), "{eig}");
    assert_relative_eq!(m[(0, 0)], 25.8);
    assert_relative_eq!(m[(1, 1)], 33.8);
    assert_relative_eq!(m[(1, 2)], 23.8 * 0.046);
    assert_relative_eq!(m[(2, 2)], 2.76);
}

fn rejected(params: VesselParams) -> String {
    match Vessel::new(params) {
        Ok(_) => panic!("accepted invalid parameters {params:?}"),
        Err(e) => e.field.to_string(),
    }
}

#[test]
fn invalid_parameters_name_their_field() {
    let base = VesselParams::cybership2();
    assert_eq!(
        rejected(VesselParams {
            y_abs_v_v: f64::NAN,
            ..base
        }),
        "y_abs_v_v"
    );
    assert_eq!(
        rejected(VesselParams {
            n_r: f64::INFINITY,
            ..base
        }),
        "n_r"
    );
    assert_eq!(rejected(VesselParams { m: 0.0, ..base }), "m");
    assert_eq!(rejected(VesselParams { i_z: -1.0, ..base }), "i_z");
    assert_eq!(
        rejected(VesselParams {
            x_u_dot: 30.0,
            ..base
        }),
        "x_u_dot"
    );
    assert_eq!(
        rejected(VesselParams {
            y_v_dot: 24.0,
            ..base
        }),
        "y_v_dot"
    );
    assert_eq!(
        rejected(VesselParams {
            n_v_dot: 0.5,
            ..base
        }),
        "n_v_dot"
    );
    // A large cross term makes M indefinite although its diagonal is positive.
    assert_eq!(
        rejected(VesselParams {
            y_r_dot: -20.0,
            n_v_dot: -20.0,
            ..base
        }),
        "n_r_dot"
    );
    let err = Vessel::new(VesselParams {
        m: f64::NAN,
        ..base
    })
    .unwrap_err();
    assert!(err.to_string().contains("`m`"), "{err}");
}

#[test]
fn parameters_round_trip_through_toml_and_reject_unknown_keys() {
    let params = VesselParams::cybership2();
    let text = toml::to_string(&params).unwrap();
    let back: VesselParams = toml::from_str(&text).unwrap();
    assert_eq!(params, back);
    let bad = format!("{text}\nx_uu = 1.0\n");
    let err = toml::from_str::<VesselParams>(&bad)
        .unwrap_err()
        .to_string();
    assert!(err.contains("x_uu"), "{err}");
}

#[test]
fn the_plant_step_does_not_allocate() {
    let vessel = Vessel::cybership2();
    let eta = Vector3::new(1.0, 2.0, 0.3);
    let nu = Vector3::new(0.4, -0.2, 0.1);
    let tau = Vector3::new(5.0, 1.0, 0.5);
    let d = Vector3::new(1.0, -1.0, 0.2);
    let (count, out) = allocations_during(|| {
        let mut acc = 0.0_f64;
        for _ in 0..100 {
            let (a, b) = vessel.plant_rhs(&eta, &nu, &tau, &d);
            acc += a.sum() + b.sum();
            acc += vessel.plant_jacobian(&eta, &nu, &d).sum();
            acc += asv_fixed_time::transform::theta(&vessel, eta[2], &nu).sum();
        }
        acc
    });
    assert!(out.is_finite());
    assert_eq!(count, 0, "the plant allocated {count} times in 100 steps");
}

/// `fields()` and `fields_mut()` name each field as serde's derive does (an
/// independent list): a name paired with the wrong field, or a field left
/// out, fails here.
#[test]
fn every_field_is_listed_once_under_its_serde_name() {
    let params = VesselParams::cybership2();
    let names: Vec<&str> = params.fields().iter().map(|(n, _)| *n).collect();
    let serde = serde_json::to_value(params).unwrap();
    let serde = serde.as_object().unwrap();
    assert_eq!(names.len(), serde.len());
    for (i, name) in names.iter().enumerate() {
        let mut p = params;
        let marker = 1000.0 + i as f64;
        *p.fields_mut()[i].1 = marker;
        let set = serde_json::to_value(p).unwrap();
        for (key, value) in set.as_object().unwrap() {
            let expected = if key == name {
                marker
            } else {
                serde[key].as_f64().unwrap()
            };
            assert_eq!(value.as_f64(), Some(expected), "setting {name} moved {key}");
        }
        assert_eq!(
            p.fields()[i],
            (*name, marker),
            "fields() reads {name} elsewhere"
        );
    }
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

    #[test]
    fn the_mass_matrix_check_is_sylvester_on_the_matrix_of_10(
        coupling in -3.0_f64..3.0, x_g in -0.5_f64..0.5, log_gap in -6.0_f64..0.0, above in any::<bool>(),
    ) {
        // n_r_dot put 10^log_gap above or below the value that makes M of
        // (10) singular, with Y_ṙ = N_v̇ ≠ 0 and x_g ≠ 0.046: validate
        // accepts exactly where a Cholesky factorisation of M, written out
        // here from the fields, exists. Catches m x_g − Y_ṙ or I_z − N_ṙ
        // with a flipped sign and the minor's product read as a sum.
        let mut p = VesselParams::cybership2();
        p.x_g = x_g;
        p.y_r_dot = coupling;
        p.n_v_dot = coupling;
        let m22 = p.m - p.y_v_dot;
        let m23 = p.m * x_g - coupling;
        let singular = p.i_z - m23 * m23 / m22;
        let gap = 10f64.powf(log_gap);
        p.n_r_dot = if above { singular + gap } else { singular - gap };
        let m = nalgebra::Matrix3::new(
            p.m - p.x_u_dot, 0.0, 0.0,
            0.0, p.m - p.y_v_dot, p.m * p.x_g - p.y_r_dot,
            0.0, p.m * p.x_g - p.n_v_dot, p.i_z - p.n_r_dot,
        );
        let positive_definite = m.cholesky().is_some();
        prop_assert_eq!(positive_definite, !above);
        prop_assert_eq!(p.validate().is_ok(), positive_definite, "{:?}", p.validate());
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
