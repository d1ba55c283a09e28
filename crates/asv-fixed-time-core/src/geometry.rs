//! Planar geometry, below the vessel model: the rotation R(φ) and skew
//! matrix S(r) of eqs. (8)–(9), the earth-frame velocity σ = R(φ)ν of eq. (15)
//! and S(σ₃)σ of (17), with their explicit Jacobians. Nothing here knows the
//! vessel.

use nalgebra::{Matrix3, Matrix3x4, RealField, Vector3};

use crate::scalar::math;

/// Rotation from body to earth frame about the z axis, eq. (8).
pub fn rotation<T: RealField + Copy>(phi: T) -> Matrix3<T> {
    let (s, c) = math::sin_cos(phi);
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
