//! Shared strategies and comparison helpers.

use nalgebra::{SMatrix, Vector3};
use proptest::prelude::*;

/// A value of magnitude in [0.05, 3] with either sign: velocities and errors
/// are kept this far from 0, where |·|, sign and fractional powers have no
/// derivative (the Jacobian checks are only claimed away from those points).
pub fn away_from_zero() -> impl Strategy<Value = f64> {
    (0.05_f64..3.0, any::<bool>()).prop_map(|(m, neg)| if neg { -m } else { m })
}

/// A body-frame velocity with every component away from zero.
pub fn velocity() -> impl Strategy<Value = Vector3<f64>> {
    (away_from_zero(), away_from_zero(), away_from_zero())
        .prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

/// Any moderate vector (positions, thrusts, disturbances).
pub fn vector(bound: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-bound..bound, -bound..bound, -bound..bound).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

/// A heading angle in (−2π, 2π).
pub fn angle() -> impl Strategy<Value = f64> {
    -std::f64::consts::TAU..std::f64::consts::TAU
}

/// Asserts that two matrices agree entry by entry to `rel` relative to the
/// larger of the entry and the matrix's largest entry (so an entry that is a
/// cancellation of large terms is judged at the matrix's scale).
pub fn assert_matrix_close<const R: usize, const C: usize>(
    what: &str,
    explicit: &SMatrix<f64, R, C>,
    reference: &SMatrix<f64, R, C>,
    rel: f64,
) {
    let scale = reference.amax().max(1e-300);
    for i in 0..R {
        for j in 0..C {
            let (a, b) = (explicit[(i, j)], reference[(i, j)]);
            let tol = rel * scale.max(b.abs());
            assert!(
                (a - b).abs() <= tol,
                "{what}: entry ({i},{j}) explicit {a:e} vs reference {b:e} (|diff| {:e} > {tol:e})\nexplicit = {explicit}\nreference = {reference}",
                (a - b).abs()
            );
        }
    }
}

/// Central finite-difference Jacobian of `f` at `x`.
pub fn finite_difference_jacobian<const N: usize, const M: usize>(
    f: impl Fn(&SMatrix<f64, N, 1>) -> SMatrix<f64, M, 1>,
    x: &SMatrix<f64, N, 1>,
) -> SMatrix<f64, M, N> {
    let mut jac = SMatrix::<f64, M, N>::zeros();
    for j in 0..N {
        let h = 1e-6 * x[j].abs().max(1.0);
        let mut plus = *x;
        let mut minus = *x;
        plus[j] += h;
        minus[j] -= h;
        jac.set_column(j, &((f(&plus) - f(&minus)) / (2.0 * h)));
    }
    jac
}

/// Relative tolerance of the automatic-differentiation checks.
pub const AD_TOLERANCE: f64 = 1e-12;
/// Relative tolerance of the central finite-difference checks (truncation
/// error O(h²) with h = 1e-6 plus rounding O(ε/h)).
pub const FD_TOLERANCE: f64 = 1e-6;
