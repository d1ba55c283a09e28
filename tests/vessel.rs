//! Vessel model of Section 3: Jacobians against automatic differentiation and
//! finite differences, structural identities, validation, and that damping
//! dissipates above the boundary speed. The boundary itself and the failing
//! speed along a direction: tests/passivity.rs.

use approx::assert_relative_eq;
use asv_fixed_time::vessel::{dissipated_power, is_dissipative, Vessel, VesselParams};
use nalgebra::{SVector, Vector3, Vector6};
use num_dual::{gradient, jacobian, DualSVec64};
use proptest::prelude::*;

use crate::alloc_counter::allocations_during;
use crate::common::*;
use crate::passivity::CYBERSHIP2_PASSIVITY_BOUNDARY;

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
