//! `scalar::math` takes f64 and f32 functions from libm in this build, with
//! or without `nalgebra/std` (CI runs this file in both builds, as
//! `corpus_bits.rs`), and `powi` powers as its doc says.

use asv_fixed_time_core::scalar::math;

/// A seeded spread of arguments over many binades, both signs.
fn arguments() -> impl Iterator<Item = f64> {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    (0..2000).map(move |_| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
        let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
        sign * 10f64.powf(-6.0 + 12.0 * unit)
    })
}

#[test]
fn f64_and_f32_take_libm_in_this_build() {
    for x in arguments() {
        let a = x.abs();
        assert_eq!(math::sin(x).to_bits(), libm::sin(x).to_bits(), "sin {x}");
        assert_eq!(math::cos(x).to_bits(), libm::cos(x).to_bits(), "cos {x}");
        assert_eq!(math::exp(x / 1e4).to_bits(), libm::exp(x / 1e4).to_bits());
        assert_eq!(math::ln(a).to_bits(), libm::log(a).to_bits(), "ln {a}");
        assert_eq!(math::powf(a, 0.7).to_bits(), libm::pow(a, 0.7).to_bits());
        assert_eq!(math::log10(a).to_bits(), libm::log10(a).to_bits());
        assert_eq!(math::log2(a).to_bits(), libm::log2(a).to_bits());
        assert_eq!(math::cbrt(x).to_bits(), libm::cbrt(x).to_bits());
        let (s, c) = math::sin_cos(x);
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (libm::sin(x).to_bits(), libm::cos(x).to_bits())
        );
        let y = x as f32;
        assert_eq!(math::sin(y).to_bits(), libm::sinf(y).to_bits(), "sinf {y}");
        assert_eq!(
            math::powf(y.abs(), 0.7f32).to_bits(),
            libm::powf(y.abs(), 0.7).to_bits()
        );
        assert_eq!(math::exp(y / 1e4).to_bits(), libm::expf(y / 1e4).to_bits());
    }
}

#[test]
fn powi_is_exact_on_powers_of_two_and_reciprocal_for_negative_n() {
    // 1/2^|k| as the doc says: down to 2^-1023 (2^1024 overflows).
    for k in -1023..=1023 {
        let exact = if k >= -1022 {
            f64::from_bits(((k + 1023) as u64) << 52)
        } else {
            f64::from_bits(1u64 << (k + 1074))
        };
        assert_eq!(math::powi(2.0f64, k), exact, "2^{k}");
    }
    for x in arguments().take(200) {
        assert_eq!(math::powi(x, 0), 1.0);
        assert_eq!(math::powi(x, 1), x);
        assert_eq!(math::powi(x, 2), x * x);
        assert_eq!(math::powi(x, 3), x * (x * x));
        assert_eq!(math::powi(x, 5), x * ((x * x) * (x * x)));
        assert_eq!(math::powi(x, -3), 1.0 / math::powi(x, 3));
        // Within a few ulps of the correctly rounded-ish pow.
        let (p, q) = (math::powi(x, 7), libm::pow(x, 7.0));
        assert!(
            (p - q).abs() <= 8.0 * f64::EPSILON * q.abs(),
            "{x}^7: {p} vs {q}"
        );
    }
    assert_eq!(math::powi(10.0f64, 3), 1000.0);
}
