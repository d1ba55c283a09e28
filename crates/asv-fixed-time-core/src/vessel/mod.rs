//! The CyberShip II vessel model of Section 3: inertia M (10), Coriolis C(ν)
//! (11), damping D(ν) (12), and the plant (6)–(7), with explicit Jacobians and
//! the passivity finding of errata R5.
//!
//! Every function a simulation step calls is generic over the scalar
//! `T: RealField + Copy`, so the very same code is evaluated in `f64` by the
//! simulator and in dual numbers by the Jacobian tests. Nothing here allocates
//! or uses a std-only API.

mod params;
mod passivity;

pub use params::VesselParams;
pub use passivity::{
    dissipated_power, failing_speed_along, is_dissipative, passivity_boundary_speed,
};

use nalgebra::{Matrix3, Matrix6, RealField, Vector3};

use crate::error::ParameterError;
use crate::geometry::{rotation, rotation_derivative, skew};
use crate::scalar::constant;

/// A validated vessel: its parameters, and M, M⁻¹ of eq. (10) computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vessel {
    params: VesselParams,
    mass: Matrix3<f64>,
    mass_inverse: Matrix3<f64>,
}

impl Vessel {
    /// Validates `params` (see [`VesselParams::validate`]) and computes M, M⁻¹.
    ///
    /// # Errors
    ///
    /// As [`VesselParams::validate`]; a singular M, named `n_r_dot`.
    pub fn new(params: VesselParams) -> Result<Self, ParameterError> {
        params.validate()?;
        let p = &params;
        let m23 = p.m * p.x_g - p.y_r_dot;
        let m32 = p.m * p.x_g - p.n_v_dot;
        let mass = Matrix3::new(
            p.m - p.x_u_dot,
            0.0,
            0.0,
            0.0,
            p.m - p.y_v_dot,
            m23,
            0.0,
            m32,
            p.i_z - p.n_r_dot,
        );
        let mass_inverse = mass.try_inverse().ok_or_else(|| {
            ParameterError::rule("n_r_dot", p.n_r_dot, "M of eq. (10) is singular")
        })?;
        Ok(Self {
            params,
            mass,
            mass_inverse,
        })
    }

    /// CyberShip II with the parameters of errata R1.
    pub fn cybership2() -> Self {
        // Cannot fail: errata R1's parameters give a symmetric positive
        // definite M (tests/vessel.rs checks its eigenvalues).
        Self::new(VesselParams::cybership2()).expect("CyberShip II parameters are valid")
    }

    /// The parameters this vessel was built from.
    pub fn params(&self) -> &VesselParams {
        &self.params
    }

    /// Inertia matrix M of eq. (10), rigid body plus added mass.
    pub fn mass_matrix(&self) -> Matrix3<f64> {
        self.mass
    }

    /// M⁻¹ of eq. (10), computed once at construction.
    pub fn mass_matrix_inverse(&self) -> Matrix3<f64> {
        self.mass_inverse
    }

    /// M of eq. (10) in the scalar `T`.
    pub fn mass_matrix_in<T: RealField + Copy>(&self) -> Matrix3<T> {
        self.mass.map(constant)
    }

    /// M⁻¹ of eq. (10) in the scalar `T`.
    pub fn mass_matrix_inverse_as<T: RealField + Copy>(&self) -> Matrix3<T> {
        self.mass_inverse.map(constant)
    }

    /// Coriolis and centripetal matrix C(ν) of eq. (11), with the corrected
    /// c13 = −(m − Y_v̇)v − (m x_g − Y_ṙ)r (errata E3) and c23 = (m − X_u̇)u.
    pub fn coriolis<T: RealField + Copy>(&self, nu: &Vector3<T>) -> Matrix3<T> {
        let (c13, c23) = self.coriolis_entries(nu);
        let o = T::zero();
        Matrix3::new(o, o, c13, o, o, c23, -c13, -c23, o)
    }

    fn coriolis_entries<T: RealField + Copy>(&self, nu: &Vector3<T>) -> (T, T) {
        let m = self.mass_matrix_in::<T>();
        let c13 = -(m[(1, 1)] * nu[1]) - m[(1, 2)] * nu[2];
        let c23 = m[(0, 0)] * nu[0];
        (c13, c23)
    }

    /// Damping matrix D(ν) of eq. (12), with −Y_|r|v |r| in d22 as the
    /// CyberShip II model has it (errata E4).
    pub fn damping<T: RealField + Copy>(&self, nu: &Vector3<T>) -> Matrix3<T> {
        let p = &self.params;
        let (u, v, r) = (nu[0], nu[1], nu[2]);
        let (au, av, ar) = (u.abs(), v.abs(), r.abs());
        let d11 = -constant::<T>(p.x_u)
            - constant::<T>(p.x_abs_u_u) * au
            - constant::<T>(p.x_uuu) * u * u;
        let d22 = -constant::<T>(p.y_v)
            - constant::<T>(p.y_abs_v_v) * av
            - constant::<T>(p.y_abs_r_v) * ar;
        let d23 = -constant::<T>(p.y_r)
            - constant::<T>(p.y_abs_v_r) * av
            - constant::<T>(p.y_abs_r_r) * ar;
        let d32 = -constant::<T>(p.n_v)
            - constant::<T>(p.n_abs_v_v) * av
            - constant::<T>(p.n_abs_r_v) * ar;
        let d33 = -constant::<T>(p.n_r)
            - constant::<T>(p.n_abs_v_r) * av
            - constant::<T>(p.n_abs_r_r) * ar;
        let o = T::zero();
        Matrix3::new(d11, o, o, o, d22, d23, o, d32, d33)
    }

    /// Hydrodynamic force N(ν) = (C(ν) + D(ν)) ν, the velocity-dependent part
    /// of eq. (7) and of Θ in eq. (17).
    ///
    /// Evaluated entry by entry from the nonzero entries of C (11) and D (12),
    /// C₁₃ = −(m₂₂v + m₂₃r), C₂₃ = m₁₁u (the matrices are never formed; the
    /// simulator calls this four times per Runge–Kutta stage):
    /// N = [D₁₁u + C₁₃r, D₂₂v + (C₂₃ + D₂₃)r, −C₁₃u + (D₃₂ − C₂₃)v + D₃₃r],
    /// the sums in the order of the product (C + D)ν, which
    /// [`Self::hydrodynamic_force_of_matrices`] forms; the test
    /// `vessel::hydrodynamic_force_equals_the_matrix_product` holds them equal.
    pub fn hydrodynamic_force<T: RealField + Copy>(&self, nu: &Vector3<T>) -> Vector3<T> {
        let (c13, c23) = self.coriolis_entries(nu);
        let d = self.damping(nu);
        let (u, v, r) = (nu[0], nu[1], nu[2]);
        Vector3::new(
            d[(0, 0)] * u + c13 * r,
            d[(1, 1)] * v + (c23 + d[(1, 2)]) * r,
            -c13 * u + (-c23 + d[(2, 1)]) * v + d[(2, 2)] * r,
        )
    }

    /// N(ν) = (C(ν) + D(ν)) ν as the matrix product of (11) and (12): the
    /// plain form of [`Self::hydrodynamic_force`].
    pub fn hydrodynamic_force_of_matrices<T: RealField + Copy>(
        &self,
        nu: &Vector3<T>,
    ) -> Vector3<T> {
        (self.coriolis(nu) + self.damping(nu)) * nu
    }

    /// Explicit Jacobian ∂N/∂ν of N(ν) = (C(ν) + D(ν))ν, derived by hand from
    /// (11)–(12) with d|x|/dx = sign(x) (valid away from u, v, r = 0).
    pub fn hydrodynamic_force_jacobian<T: RealField + Copy>(&self, nu: &Vector3<T>) -> Matrix3<T> {
        let p = &self.params;
        let m = self.mass_matrix_in::<T>();
        let (m11, m22, m23) = (m[(0, 0)], m[(1, 1)], m[(1, 2)]);
        let (u, v, r) = (nu[0], nu[1], nu[2]);
        let (au, av, ar) = (u.abs(), v.abs(), r.abs());
        let (sv, sr) = (v.signum(), r.signum());
        let two = constant::<T>(2.0);
        let three = constant::<T>(3.0);
        let k = |x: f64| constant::<T>(x);
        // C(ν)ν = [c13 r, c23 r, −c13 u − c23 v].
        let coriolis = Matrix3::new(
            T::zero(),
            -m22 * r,
            -m22 * v - two * m23 * r,
            m11 * r,
            T::zero(),
            m11 * u,
            m22 * v + m23 * r - m11 * v,
            m22 * u - m11 * u,
            m23 * u,
        );
        // D(ν)ν = [d11 u, d22 v + d23 r, d32 v + d33 r].
        let g11 = -k(p.x_u) - two * k(p.x_abs_u_u) * au - three * k(p.x_uuu) * u * u;
        let g22 =
            -k(p.y_v) - two * k(p.y_abs_v_v) * av - k(p.y_abs_r_v) * ar - k(p.y_abs_v_r) * sv * r;
        let g23 =
            -k(p.y_abs_r_v) * sr * v - k(p.y_r) - k(p.y_abs_v_r) * av - two * k(p.y_abs_r_r) * ar;
        let g32 =
            -k(p.n_v) - two * k(p.n_abs_v_v) * av - k(p.n_abs_r_v) * ar - k(p.n_abs_v_r) * sv * r;
        let g33 =
            -k(p.n_abs_r_v) * sr * v - k(p.n_r) - k(p.n_abs_v_r) * av - two * k(p.n_abs_r_r) * ar;
        let o = T::zero();
        let damping = Matrix3::new(g11, o, o, o, g22, g23, o, g32, g33);
        coriolis + damping
    }

    /// Body-frame acceleration of eq. (7) with g(η) = 0:
    /// ν̇ = M⁻¹(τ − C(ν)ν − D(ν)ν) + R(φ)ᵀ d.
    pub fn acceleration<T: RealField + Copy>(
        &self,
        phi: T,
        nu: &Vector3<T>,
        tau: &Vector3<T>,
        disturbance: &Vector3<T>,
    ) -> Vector3<T> {
        self.acceleration_rotated(&rotation(phi), nu, tau, disturbance)
    }

    /// [`Self::acceleration`] with R(φ) given (evaluated once per stage by
    /// [`Self::plant_rhs`]); the same number for `rotation` = R(φ).
    fn acceleration_rotated<T: RealField + Copy>(
        &self,
        rotation: &Matrix3<T>,
        nu: &Vector3<T>,
        tau: &Vector3<T>,
        disturbance: &Vector3<T>,
    ) -> Vector3<T> {
        self.mass_matrix_inverse_as::<T>() * (tau - self.hydrodynamic_force(nu))
            + rotation.transpose() * disturbance
    }

    /// The plant (6)–(7): returns (η̇, ν̇) with η̇ = R(φ)ν.
    pub fn plant_rhs<T: RealField + Copy>(
        &self,
        eta: &Vector3<T>,
        nu: &Vector3<T>,
        tau: &Vector3<T>,
        disturbance: &Vector3<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        self.plant_rhs_rotated(&rotation(eta[2]), nu, tau, disturbance)
    }

    /// The plant (6)–(7) ([`Self::plant_rhs`]) with R(φ) of (8) given (one evaluation for both
    /// equations; the simulator passes the desired state's R(φ_d) to the
    /// reference model). `rotation` must be R(η₃); η enters only through it.
    pub fn plant_rhs_rotated<T: RealField + Copy>(
        &self,
        rotation: &Matrix3<T>,
        nu: &Vector3<T>,
        tau: &Vector3<T>,
        disturbance: &Vector3<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        (
            rotation * nu,
            self.acceleration_rotated(rotation, nu, tau, disturbance),
        )
    }

    /// Explicit Jacobian ∂(η̇, ν̇)/∂(η, ν) of the plant (6)–(7), 6×6 with rows
    /// (η̇, ν̇) and columns (x, y, φ, u, v, r):
    /// ∂η̇/∂φ = R S(1) ν, ∂η̇/∂ν = R, ∂ν̇/∂φ = −S(1) Rᵀ d, ∂ν̇/∂ν = −M⁻¹ ∂N/∂ν.
    pub fn plant_jacobian<T: RealField + Copy>(
        &self,
        eta: &Vector3<T>,
        nu: &Vector3<T>,
        disturbance: &Vector3<T>,
    ) -> Matrix6<T> {
        let phi = eta[2];
        let r = rotation(phi);
        let mut jac = Matrix6::zeros();
        jac.fixed_view_mut::<3, 1>(0, 2)
            .copy_from(&(rotation_derivative(phi) * nu));
        jac.fixed_view_mut::<3, 3>(0, 3).copy_from(&r);
        jac.fixed_view_mut::<3, 1>(3, 2)
            .copy_from(&(-(skew(T::one()) * r.transpose() * disturbance)));
        jac.fixed_view_mut::<3, 3>(3, 3).copy_from(
            &(-(self.mass_matrix_inverse_as::<T>() * self.hydrodynamic_force_jacobian(nu))),
        );
        jac
    }

    /// ∂ν̇/∂τ = M⁻¹, the input Jacobian of eq. (7).
    pub fn acceleration_input_jacobian(&self) -> Matrix3<f64> {
        self.mass_inverse
    }

    /// Kinetic energy ½ νᵀ M ν (M symmetric, eq. (10)).
    pub fn kinetic_energy<T: RealField + Copy>(&self, nu: &Vector3<T>) -> T {
        nu.dot(&(self.mass_matrix_in::<T>() * nu)) * constant(0.5)
    }
}

impl Default for Vessel {
    fn default() -> Self {
        Self::cybership2()
    }
}
