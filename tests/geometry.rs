//! Kinematics and transform of Section 4.1: eqs. (8)–(9), (15)–(17).

use approx::assert_relative_eq;
use asv_fixed_time::geometry::*;
use asv_fixed_time::transform::*;
use asv_fixed_time::vessel::Vessel;
use nalgebra::{Matrix3, Matrix3x4, SVector, Vector3, Vector4};
use num_dual::{first_derivative, jacobian, Dual64, DualSVec64};
use proptest::prelude::*;

use crate::common::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    // Laws that hold at any angle and rate (any finite f64, reduced mod 100).
    #[test]
    fn rotation_is_orthogonal(phi in any::<f64>().prop_filter("finite", |x| x.is_finite())) {
        let r = rotation(phi % 100.0);
        prop_assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-15);
        prop_assert!((r.determinant() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn rotation_commutes_with_skew(
        phi in any::<f64>().prop_filter("finite", |x| x.is_finite()),
        rate in any::<f64>().prop_filter("finite", |x| x.is_finite()),
    ) {
        let (phi, rate) = (phi % 100.0, rate % 100.0);
        prop_assert!((rotation(phi) * skew(rate) - skew(rate) * rotation(phi)).amax() <= 1e-14 * (1.0 + rate.abs()));
    }

    #[test]
    fn rotation_rate_is_r_times_skew(phi in angle(), rate in -3.0_f64..3.0) {
        // Ṙ along φ̇ = r, computed by differentiating R(φ) with a dual number.
        let r_dot = rotation(Dual64::from_re(phi).derivative()).map(|x| x.eps) * rate;
        assert_relative_eq!(r_dot, rotation(phi) * skew(rate), epsilon = 1e-14);
        assert_relative_eq!(rotation_derivative(phi) * rate, rotation(phi) * skew(rate), epsilon = 1e-14);
        let (_, d) = first_derivative(|p: Dual64| rotation(p)[(1, 0)], phi);
        assert_relative_eq!(d, phi.cos(), epsilon = 1e-15);
    }

    #[test]
    fn earth_velocity_jacobian_matches_dual_numbers(phi in angle(), nu in vector(3.0)) {
        let x = Vector4::new(phi, nu[0], nu[1], nu[2]);
        let (_, auto) = jacobian(
            |x: SVector<DualSVec64<4>, 4>| earth_velocity(x[0], &Vector3::new(x[1], x[2], x[3])),
            &x,
        );
        let explicit: Matrix3x4<f64> = earth_velocity_jacobian(phi, &nu);
        assert_matrix_close("∂σ/∂(φ,ν) vs AD", &explicit, &auto, AD_TOLERANCE);
        let fd = finite_difference_jacobian(|x| earth_velocity(x[0], &Vector3::new(x[1], x[2], x[3])), &x);
        assert_matrix_close("∂σ/∂(φ,ν) vs FD", &explicit, &fd, FD_TOLERANCE);
        assert_relative_eq!(body_velocity(phi, &earth_velocity(phi, &nu)), nu, epsilon = 1e-14);
    }

    #[test]
    fn theta_jacobian_matches_dual_numbers(phi in angle(), nu in velocity()) {
        // Sample ν away from zero components, then σ = Rν (so Rᵀσ has no zero).
        let vessel = Vessel::cybership2();
        let sigma = earth_velocity(phi, &nu);
        let x = Vector4::new(phi, sigma[0], sigma[1], sigma[2]);
        let (_, auto) = jacobian(
            |x: SVector<DualSVec64<4>, 4>| theta(&vessel, x[0], &Vector3::new(x[1], x[2], x[3])),
            &x,
        );
        let explicit = theta_jacobian(&vessel, phi, &sigma);
        assert_matrix_close("∂Θ/∂(φ,σ) vs AD", &explicit, &auto, AD_TOLERANCE);
        let fd = finite_difference_jacobian(|x| theta(&vessel, x[0], &Vector3::new(x[1], x[2], x[3])), &x);
        assert_matrix_close("∂Θ/∂(φ,σ) vs FD", &explicit, &fd, FD_TOLERANCE);
    }

    #[test]
    fn transformed_dynamics_equal_the_derivative_of_r_nu(phi in angle(), nu in vector(3.0), tau in vector(20.0), d in vector(10.0)) {
        // (16): σ̇ = d/dt(Rν) = R ν̇ + Ṙ ν with ν̇ from (7) and Ṙ = R S(r), r = ν₃.
        let vessel = Vessel::cybership2();
        let nu_dot = vessel.acceleration(phi, &nu, &tau, &d);
        let expected = rotation(phi) * nu_dot + rotation(phi) * skew(nu[2]) * nu;
        let sigma = earth_velocity(phi, &nu);
        let got = transformed_dynamics(&vessel, phi, &sigma, &tau, &d);
        prop_assert!((got - expected).amax() <= 1e-12 * (1.0 + expected.amax()), "{got} vs {expected}");
    }
}
