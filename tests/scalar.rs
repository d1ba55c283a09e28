//! The fast signed powers of `scalar` against the plain form: the laws'
//! hot path (one ln|x| shared by the powers of one argument, ½, 1, 2
//! special-cased) must equal ⌈x⌋^a = |x|^a sign(x) by `powf` to 1e-14
//! relative, or the speed would have changed the equations.

use asv_fixed_time::scalar::{signed_power, signed_powers, signed_powers_summing_to_two};
use proptest::prelude::*;

/// |x| log-uniform over 10^-decades … 10^decades, either sign.
fn magnitude_and_sign(decades: f64) -> impl Strategy<Value = f64> {
    (-decades..decades, any::<bool>()).prop_map(|(d, neg)| {
        let x = 10f64.powf(d);
        if neg {
            -x
        } else {
            x
        }
    })
}

/// An exponent: one of the special ones or any in (0, `max`].
fn exponent_up_to(max: f64) -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.5), Just(1.0), Just(2.0), 1e-3_f64..max]
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Catches a wrong special case (x·x for x|x|, |x|^½ without the sign),
    /// a ln taken of x instead of |x|, or powers matched to the wrong exponent.
    #[test]
    /// Inside |a ln|x|| ≤ 41 (|x| in 1e-8 … 1e8, a ≤ 2: every exponent of
    /// Section 5 but β of a reaching law) the difference is below 1e-14.
    fn fast_powers_match_the_plain_form(x in magnitude_and_sign(8.0), a in exponent_up_to(2.0), b in exponent_up_to(2.0), c in exponent_up_to(2.0)) {
        let fast = signed_powers(x, [a, b, c]);
        for (k, e) in [a, b, c].into_iter().enumerate() {
            let plain = signed_power(x, e);
            prop_assert!(relative(fast[k], plain) < 1e-14, "x = {x:e}, a = {e}: {} vs {plain}", fast[k]);
            prop_assert_eq!(fast[k].signum(), x.signum());
        }
    }

    /// Over the whole range of f64 the difference grows with |a ln|x||, the
    /// absolute rounding of a ln|x| that exp turns into relative error: at
    /// most (|a ln|x|| + 4) · 2⁻⁵² (where neither form overflows).
    #[test]
    fn fast_powers_err_by_the_rounding_of_a_ln_x(x in magnitude_and_sign(100.0), a in exponent_up_to(3.0)) {
        let [fast] = signed_powers(x, [a]);
        let plain = signed_power(x, a);
        let allowed = ((a * x.abs().ln()).abs() + 4.0) * f64::EPSILON;
        prop_assert!(relative(fast, plain) <= allowed, "x = {x:e}, a = {a}: {} > {allowed:e}", relative(fast, plain));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// ϱ₁ and ϱ₁' of (3) for a random ϱ, |x| in 1e-8 … 1e8: the second power
    /// from x²/|x|^ϱ₁ within 1e-14 of powf. Catches x²·|x|^ϱ₁ for the
    /// quotient, a lost sign, and a guard that lets the identity run where
    /// b ≠ 2 − a.
    #[test]
    fn complementary_powers_match_the_plain_form(x in magnitude_and_sign(8.0), rho in 0.01f64..0.99) {
        let (a, b) = (rho / (2.0 - rho), (4.0 - 3.0 * rho) / (2.0 - rho));
        let fast = signed_powers_summing_to_two(x, [a, b]);
        for (k, e) in [a, b].into_iter().enumerate() {
            let plain = signed_power(x, e);
            prop_assert!(relative(fast[k], plain) < 1e-14, "x = {x:e}, a = {e}: {} vs {plain}", fast[k]);
            prop_assert_eq!(fast[k].signum(), x.signum());
        }
    }

    /// For the ϱ of the Section 5 presets (0.3, 0.7; for 0.3 (3)'s two
    /// quotients round one ulp apart) the second power is the identity's
    /// x|x|/|x|^ϱ₁ bit for bit: catches a guard that never lets it run.
    #[test]
    fn complementary_powers_take_the_identity_for_the_presets(x in magnitude_and_sign(8.0), preset in prop_oneof![Just(0.3f64), Just(0.7f64)]) {
        let (a, b) = (preset / (2.0 - preset), (4.0 - 3.0 * preset) / (2.0 - preset));
        let [first, second] = signed_powers_summing_to_two(x, [a, b]);
        let [p] = signed_powers(x, [a]);
        prop_assert_eq!(first, p);
        prop_assert_eq!(second, x.abs() * x.abs() / p.abs() * x.signum());
    }

    /// Outside 1e-8 … 1e8, or for exponents that do not sum to 2, the pair
    /// is [`signed_powers`]' bit for bit (no x² that could overflow).
    #[test]
    fn complementary_powers_fall_back_outside_their_domain(x in magnitude_and_sign(300.0), a in exponent_up_to(2.0), b in exponent_up_to(2.0)) {
        let inside = x.abs() >= 1e-8 && x.abs() <= 1e8;
        if !inside {
            prop_assert_eq!(signed_powers_summing_to_two(x, [a, 2.0 - a]), signed_powers(x, [a, 2.0 - a]));
        }
        if (b - (2.0 - a)).abs() > 1e-15 {
            prop_assert_eq!(signed_powers_summing_to_two(x, [a, b]), signed_powers(x, [a, b]));
        }
    }

    /// Inside 1e-8 … 1e8 the identity is refused for a outside [0, 1] and
    /// for exponents two ulps from summing to 2: catches either range check
    /// deleted and a looser match (4 ulps for 1).
    #[test]
    fn complementary_powers_refuse_exponents_outside_the_guard(x in magnitude_and_sign(8.0), a in 0.01f64..0.99) {
        for pair in [[1.0 + a, 1.0 - a], [-a, 2.0 + a], [a, 2.0 - a + 2.0 * f64::EPSILON], [a, 2.0 - a - 2.0 * f64::EPSILON]] {
            prop_assert_eq!(signed_powers_summing_to_two(x, pair), signed_powers(x, pair));
        }
    }
}

#[test]
fn fast_powers_of_zero_are_zero_and_of_nan_are_nan() {
    assert_eq!(signed_powers(0.0, [0.3, 0.5, 2.0]), [0.0; 3]);
    assert_eq!(signed_powers_summing_to_two(0.0, [0.3, 1.7]), [0.0; 2]);
    assert!(signed_powers_summing_to_two(f64::NAN, [0.3, 1.7])
        .iter()
        .all(|v| v.is_nan()));
    assert!(signed_powers(f64::NAN, [0.3, 0.5])
        .iter()
        .all(|v| v.is_nan()));
    // The special exponents are exact: √4 = 2, ⌈−3⌋² = −9, ⌈−3⌋¹ = −3.
    assert_eq!(signed_powers(4.0, [0.5]), [2.0]);
    assert_eq!(signed_powers(-3.0, [2.0, 1.0]), [-9.0, -3.0]);
}

/// sign(0) = 0, as the observers' switching terms (29), (37) read it: a
/// `>=` for `>` (sign(0) = 1) would kick an observer sitting exactly on
/// χ₀ = 0 (found missed by cargo-mutants with the scalar tests alone).
#[test]
fn sign_of_zero_is_zero() {
    use asv_fixed_time::scalar::sign;
    assert_eq!(sign(0.0), 0.0);
    assert_eq!(sign(-0.0), 0.0);
    assert_eq!(sign(1e-300), 1.0);
    assert_eq!(sign(-1e-300), -1.0);
}
