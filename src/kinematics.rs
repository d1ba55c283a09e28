//! Kinematics and the coordinate transform of Section 4.1: the rotation R(φ)
//! and skew matrix S(r) of eqs. (8)–(9), the earth-frame velocity σ = R(φ)ν of
//! eq. (15), the transformed dynamics (16) and the nonlinearity Θ(η, σ) of
//! eq. (17), with their explicit Jacobians.

use nalgebra::{Matrix3, Matrix3x4, RealField, Vector3};

use crate::vessel::Vessel;

/// Rotation from body to earth frame about the z axis, eq. (8).
pub fn rotation<T: RealField + Copy>(phi: T) -> Matrix3<T> {
    let (s, c) = phi.sin_cos();
    let (o, l) = (T::zero(), T::one());
    Matrix3::new(c, -s, o, s, c, o, o, o, l)
}

/// Skew-symmetric matrix S(r) of eq. (9), so that Ṙ = R(φ) S(r) when φ̇ = r.
pub fn skew<T: RealField + Copy>(r: T) -> Matrix3<T> {
    let o = T::zero();
    Matrix3::new(o, -r, o, r, o, o, o, o, o)
}

/// dR/dφ = R(φ) S(1), the Jacobian of eq. (8) in φ.
pub fn rotation_derivative<T: RealField + Copy>(phi: T) -> Matrix3<T> {
    rotation(phi) * skew(T::one())
}

/// Earth-frame velocity σ = R(φ) ν, eq. (15).
pub fn earth_velocity<T: RealField + Copy>(phi: T, nu: &Vector3<T>) -> Vector3<T> {
    rotation(phi) * nu
}

/// Body-frame velocity ν = R(φ)ᵀ σ, the inverse of eq. (15).
pub fn body_velocity<T: RealField + Copy>(phi: T, sigma: &Vector3<T>) -> Vector3<T> {
    rotation(phi).transpose() * sigma
}

/// Jacobian ∂σ/∂(φ, ν) of eq. (15): first column ∂σ/∂φ = R S(1) ν, then R.
pub fn earth_velocity_jacobian<T: RealField + Copy>(phi: T, nu: &Vector3<T>) -> Matrix3x4<T> {
    let mut jac = Matrix3x4::zeros();
    jac.set_column(0, &(rotation_derivative(phi) * nu));
    jac.fixed_view_mut::<3, 3>(0, 1).copy_from(&rotation(phi));
    jac
}

/// S(σ₃)σ, the rotation part of Θ in (17) (and of (35), which the FTUO keeps).
pub fn skew_product<T: RealField + Copy>(sigma: &Vector3<T>) -> Vector3<T> {
    skew(sigma[2]) * sigma
}

/// ∂(S(σ₃)σ)/∂σ = [[0, −σ₃, −σ₂], [σ₃, 0, σ₁], [0, 0, 0]].
pub fn skew_product_jacobian<T: RealField + Copy>(sigma: &Vector3<T>) -> Matrix3<T> {
    let o = T::zero();
    Matrix3::new(o, -sigma[2], -sigma[1], sigma[2], o, sigma[0], o, o, o)
}

/// Θ(η, σ) = S(σ₃)σ − R M⁻¹ (C(Rᵀσ) + D(Rᵀσ)) Rᵀσ, eq. (17) with g(η) = 0.
/// Θ depends on η only through φ = η₃. With the desired state it is Θ_d of (19).
pub fn theta<T: RealField + Copy>(vessel: &Vessel, phi: T, sigma: &Vector3<T>) -> Vector3<T> {
    let r = rotation(phi);
    let nu = r.transpose() * sigma;
    skew_product(sigma)
        - r * (vessel.mass_matrix_inverse_as::<T>() * vessel.hydrodynamic_force(&nu))
}

/// Jacobian ∂Θ/∂(φ, σ) of eq. (17), derived by hand: with ν = Rᵀσ,
/// N(ν) = (C(ν) + D(ν))ν and S₁ = S(1),
/// ∂Θ/∂φ = −R S₁ M⁻¹ N(ν) + R M⁻¹ ∂N/∂ν S₁ ν and
/// ∂Θ/∂σ = ∂(S(σ₃)σ)/∂σ − R M⁻¹ ∂N/∂ν Rᵀ.
pub fn theta_jacobian<T: RealField + Copy>(
    vessel: &Vessel,
    phi: T,
    sigma: &Vector3<T>,
) -> Matrix3x4<T> {
    let r = rotation(phi);
    let s1 = skew(T::one());
    let nu = r.transpose() * sigma;
    let m_inv = vessel.mass_matrix_inverse_as::<T>();
    let force = vessel.hydrodynamic_force(&nu);
    let force_jac = vessel.hydrodynamic_force_jacobian(&nu);
    let d_phi = -(r * s1 * m_inv * force) + r * m_inv * force_jac * (s1 * nu);
    let d_sigma = skew_product_jacobian(sigma) - r * m_inv * force_jac * r.transpose();
    let mut jac = Matrix3x4::zeros();
    jac.set_column(0, &d_phi);
    jac.fixed_view_mut::<3, 3>(0, 1).copy_from(&d_sigma);
    jac
}

/// σ̇ = R M⁻¹ τ + Θ(η, σ) + d, the transformed dynamics of eq. (16).
pub fn transformed_dynamics<T: RealField + Copy>(
    vessel: &Vessel,
    phi: T,
    sigma: &Vector3<T>,
    tau: &Vector3<T>,
    disturbance: &Vector3<T>,
) -> Vector3<T> {
    rotation(phi) * (vessel.mass_matrix_inverse_as::<T>() * tau)
        + theta(vessel, phi, sigma)
        + disturbance
}
