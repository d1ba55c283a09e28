//! The coordinate transform of Section 4.1 that needs the vessel model: the
//! nonlinearity Θ(η, σ) of eq. (17) (Θ_d of (19)) and the transformed
//! dynamics (16), with the explicit Jacobian of Θ.

use nalgebra::{Matrix3, Matrix3x4, RealField, Vector3};

use crate::geometry::{rotation, skew, skew_product, skew_product_jacobian};
use crate::vessel::Vessel;

/// Θ(η, σ) = S(σ₃)σ − R M⁻¹ (C(Rᵀσ) + D(Rᵀσ)) Rᵀσ, eq. (17) with g(η) = 0.
/// Θ depends on η only through φ = η₃. With the desired state it is Θ_d of (19).
pub fn theta<T: RealField + Copy>(vessel: &Vessel, phi: T, sigma: &Vector3<T>) -> Vector3<T> {
    theta_rotated(vessel, &rotation(phi), sigma)
}

/// Θ(η, σ) of eq. (17) ([`theta`]) with R(φ) of (8) given: for a caller that already holds R(φ) (the laws
/// and the desired state evaluate it once per stage). `rotation` must be
/// R(φ) of [`rotation`]; the result is then the same number as [`theta`]'s.
pub fn theta_rotated<T: RealField + Copy>(
    vessel: &Vessel,
    rotation: &Matrix3<T>,
    sigma: &Vector3<T>,
) -> Vector3<T> {
    let nu = rotation.transpose() * sigma;
    skew_product(sigma)
        - rotation * (vessel.mass_matrix_inverse_as::<T>() * vessel.hydrodynamic_force(&nu))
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
