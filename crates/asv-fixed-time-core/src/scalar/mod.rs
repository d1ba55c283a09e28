//! Scalar helpers shared by the model and the laws: the conversion of a
//! parameter into the generic scalar, and the signed power ⌈x⌋^a of Lemma 1
//! in its plain form ([`signed_power`], one `powf` per power) and its fast
//! form ([`signed_powers`], the powers of one argument sharing one ln|x|).

pub mod math;

use nalgebra::{RealField, Vector3};

/// Converts an `f64` parameter into the generic scalar `T` (exact for `f64`,
/// a constant with zero derivative for dual numbers).
#[inline]
pub fn constant<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

/// Signed power ⌈x⌋^a = |x|^a sign(x) of Lemma 1 (a ≥ 0), with ⌈0⌋^a = 0.
#[inline]
pub fn signed_power<T: RealField + Copy>(x: T, a: T) -> T {
    if x == T::zero() {
        T::zero()
    } else {
        math::powf(x.abs(), a) * x.signum()
    }
}

/// Several signed powers of one argument, ⌈x⌋^a₁ … ⌈x⌋^a_N (Lemma 1, after
/// (3)): the fast form of [`signed_power`] that the laws (23)–(24), (29) and
/// (37) evaluate in every Runge–Kutta stage.
///
/// |x|^a = exp(a ln|x|) with ln|x| computed once for all the exponents, and
/// the exponents ½, 1 and 2 special-cased as √|x|, |x| and |x|·|x| (exact
/// up to one rounding; no ln is taken when every exponent is one of them).
/// ⌈0⌋^a = 0 for every a, as [`signed_power`] reads it. Against the plain
/// form the relative difference is the absolute rounding of a·ln|x|, which
/// exp carries into the result: at most (|a ln|x|| + 4)·2⁻⁵², so below
/// 1e-14 where |a ln|x|| ≤ 41, e.g. |x| in 1e-8 … 1e8 with a ≤ 2 (the tests
/// `scalar::fast_powers_match_the_plain_form` and
/// `scalar::fast_powers_err_by_the_rounding_of_a_ln_x` check both on random
/// inputs).
#[inline]
pub fn signed_powers<T: RealField + Copy, const N: usize>(x: T, exponents: [f64; N]) -> [T; N] {
    if x == T::zero() {
        return [T::zero(); N];
    }
    let special = |a: f64| a == 0.5 || a == 1.0 || a == 2.0;
    let abs = x.abs();
    let sign = x.signum();
    let ln = if exponents.iter().all(|&a| special(a)) {
        T::zero()
    } else {
        math::ln(abs)
    };
    exponents.map(|a| {
        let magnitude = if a == 0.5 {
            math::sqrt(abs)
        } else if a == 1.0 {
            abs
        } else if a == 2.0 {
            abs * abs
        } else {
            math::exp(constant::<T>(a) * ln)
        };
        magnitude * sign
    })
}

/// ⌈x⌋^a and ⌈x⌋^b where a + b = 2 (Lemma 1's ϱ₁ + ϱ₁' = 2 by (3)): one
/// exp, the second power as x²/|x|^a = |x|^(2−a) (the identity of (3),
/// ϱ₁' = 2 − ϱ₁), not a second exp. Taken where 0 ≤ a ≤ 1 (Lemma 1's
/// ϱ₁ = ϱ/(2 − ϱ) < 1), b and 2 − a
/// differ by at most 2⁻⁵² (one unit in the last place in [1, 2): (3)'s two
/// quotients round that far apart for ϱ = 0.3 and 0.9, and agree for
/// ϱ = 0.2, 0.5, 0.7), and 1e-8 ≤ |x| ≤ 1e8, where x² neither overflows nor
/// loses bits for f32 or f64; elsewhere both powers come from
/// [`signed_powers`]. Against the plain form in f64 the second power
/// differs by at most 2⁻⁵²·|ln|x|| (the exponents' mismatch) plus the
/// first power's (|a ln|x|| + 4)·2⁻⁵² and two roundings, at most
/// (2·18.5 + 6)·2⁻⁵² ≈ 9.5e-15 relative on that range
/// (`scalar::complementary_powers_match_the_plain_form`). For f32 the test
/// on the exponents is made in f64, and a and b are then each rounded to
/// f32 on their own, so the f32 result is within f32's rounding, not 1e-14.
#[inline]
pub fn signed_powers_summing_to_two<T: RealField + Copy>(x: T, [a, b]: [f64; 2]) -> [T; 2] {
    let abs = x.abs();
    // Two comparisons, not `(0.0..=2.0).contains(&a)`: in this generic
    // function that form cost 700 more instructions per closed-loop step
    // (valgrind, examples/closed_loop_steps.rs), the comparisons 40.
    #[allow(clippy::manual_range_contains)]
    let complementary = (b - (2.0 - a)).abs() <= f64::EPSILON && a <= 1.0 && a >= 0.0;
    if !(complementary && abs >= constant::<T>(1e-8) && abs <= constant::<T>(1e8)) {
        return signed_powers(x, [a, b]);
    }
    let [first] = signed_powers(x, [a]);
    // |x|^(2−a) = |x|²/|x|^a, signed by x.
    let magnitude = abs * abs / first.abs();
    [first, magnitude * x.signum()]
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
