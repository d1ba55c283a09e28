//! Where the transcendental functions come from: the `libm` crate for `f64`
//! and `f32`, in every build.
//!
//! nalgebra's `ComplexField` takes them from libm when std is absent and
//! from std (the platform's C library) when any crate in the build turns on
//! `nalgebra/std`, so the same law gave different last bits in a crate that
//! depends on the core alone and in the root crate, and could on Linux,
//! macOS and Windows. Called through these functions, `f64` and `f32` get
//! libm's pure-Rust functions whatever the build unifies
//! (`tests/corpus_bits.rs` replays the corpus bit for bit in both builds);
//! any other scalar (the dual numbers of the Jacobian checks) keeps its own
//! `RealField` method. Rust has no specialisation: the scalar type is
//! recognised by `Any`, a comparison of type ids the compiler folds away in
//! each monomorphised copy.

use core::any::Any;

use nalgebra::RealField;

/// `f(x)` through `U` when `T` is `U`, else `None`.
#[inline(always)]
fn through<T: Copy + 'static, U: Copy + 'static>(x: T, f: impl FnOnce(U) -> U) -> Option<T> {
    let u = *(&x as &dyn Any).downcast_ref::<U>()?;
    (&f(u) as &dyn Any).downcast_ref::<T>().copied()
}

/// `f(x, a)` through `U` when `T` is `U`, else `None`.
#[inline(always)]
fn through2<T: Copy + 'static, U: Copy + 'static>(
    x: T,
    a: T,
    f: impl FnOnce(U, U) -> U,
) -> Option<T> {
    let u = *(&x as &dyn Any).downcast_ref::<U>()?;
    let b = *(&a as &dyn Any).downcast_ref::<U>()?;
    (&f(u, b) as &dyn Any).downcast_ref::<T>().copied()
}

/// sin x (libm's `sin`, `sinf`).
#[inline]
pub fn sin<T: RealField + Copy>(x: T) -> T {
    through(x, libm::sin)
        .or_else(|| through(x, libm::sinf))
        .unwrap_or_else(|| x.sin())
}

/// cos x (libm's `cos`, `cosf`).
#[inline]
pub fn cos<T: RealField + Copy>(x: T) -> T {
    through(x, libm::cos)
        .or_else(|| through(x, libm::cosf))
        .unwrap_or_else(|| x.cos())
}

/// eˣ (libm's `exp`, `expf`).
#[inline]
pub fn exp<T: RealField + Copy>(x: T) -> T {
    through(x, libm::exp)
        .or_else(|| through(x, libm::expf))
        .unwrap_or_else(|| x.exp())
}

/// ln x (libm's `log`, `logf`).
#[inline]
pub fn ln<T: RealField + Copy>(x: T) -> T {
    through(x, libm::log)
        .or_else(|| through(x, libm::logf))
        .unwrap_or_else(|| x.ln())
}

/// √x (libm's `sqrt`, `sqrtf`; correctly rounded, as std's).
#[inline]
pub fn sqrt<T: RealField + Copy>(x: T) -> T {
    through(x, libm::sqrt)
        .or_else(|| through(x, libm::sqrtf))
        .unwrap_or_else(|| x.sqrt())
}

/// ∛x (libm's `cbrt`, `cbrtf`).
#[inline]
pub fn cbrt<T: RealField + Copy>(x: T) -> T {
    through(x, libm::cbrt)
        .or_else(|| through(x, libm::cbrtf))
        .unwrap_or_else(|| x.cbrt())
}

/// log₁₀ x (libm's `log10`, `log10f`).
#[inline]
pub fn log10<T: RealField + Copy>(x: T) -> T {
    through(x, libm::log10)
        .or_else(|| through(x, libm::log10f))
        .unwrap_or_else(|| x.log10())
}

/// log₂ x (libm's `log2`, `log2f`).
#[inline]
pub fn log2<T: RealField + Copy>(x: T) -> T {
    through(x, libm::log2)
        .or_else(|| through(x, libm::log2f))
        .unwrap_or_else(|| x.log2())
}

/// xⁿ by binary powering, in this order of roundings on every platform
/// (std's `powi` leaves its rounding unspecified); n < 0 is 1/x^|n|.
#[inline]
pub fn powi<T: RealField + Copy>(x: T, n: i32) -> T {
    let (mut base, mut e, mut r) = (x, n.unsigned_abs(), T::one());
    while e > 0 {
        if e & 1 == 1 {
            r *= base;
        }
        e >>= 1;
        if e > 0 {
            base *= base;
        }
    }
    if n < 0 {
        T::one() / r
    } else {
        r
    }
}

/// (sin x, cos x), each as [`sin`] and [`cos`] give it.
#[inline]
pub fn sin_cos<T: RealField + Copy>(x: T) -> (T, T) {
    (sin(x), cos(x))
}

/// xᵃ (libm's `pow`, `powf`).
#[inline]
pub fn powf<T: RealField + Copy>(x: T, a: T) -> T {
    through2(x, a, libm::pow)
        .or_else(|| through2(x, a, libm::powf))
        .unwrap_or_else(|| x.powf(a))
}
