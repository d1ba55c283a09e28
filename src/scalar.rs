//! Scalar helpers shared by the model and the laws: the conversion of a
//! parameter into the generic scalar, and the signed power ⌈x⌋^a of Lemma 1.

use nalgebra::{RealField, Vector3};

/// Converts an `f64` parameter into the generic scalar `T` (exact for `f64`,
/// a constant with zero derivative for dual numbers).
#[inline]
pub fn cst<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

/// Signed power ⌈x⌋^a = |x|^a sign(x) of Lemma 1 (a ≥ 0), with ⌈0⌋^a = 0.
#[inline]
pub fn signed_power<T: RealField + Copy>(x: T, a: T) -> T {
    if x == T::zero() {
        T::zero()
    } else {
        x.abs().powf(a) * x.signum()
    }
}

/// Componentwise ⌈x⌋^a.
#[inline]
pub fn signed_power_vec<T: RealField + Copy>(x: &Vector3<T>, a: T) -> Vector3<T> {
    x.map(|xi| signed_power(xi, a))
}

/// sign(x) with sign(0) = 0, as the observers' switching terms (29), (37) read it.
#[inline]
pub fn sign<T: RealField + Copy>(x: T) -> T {
    if x > T::zero() {
        T::one()
    } else if x < T::zero() {
        -T::one()
    } else {
        T::zero()
    }
}
