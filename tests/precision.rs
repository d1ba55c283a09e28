//! The f32 laws against the f64 laws (the no_std core runs either, example
//! (c) and the Cortex-M firmware run f32): over random valid gains and
//! states, the output maps (24), (31) and (39) evaluated in f32 agree with
//! the same maps in f64 within a bound derived from f32 rounding.
//!
//! - **What is compared.** Every input (gains, η, ν, η_d, ν_d, τ_d, Θ_d, z,
//!   the estimate) is drawn, then rounded to f32; the f64 law gets those
//!   f32 values exactly. So the rounding of these inputs is the same on
//!   both sides, and what differs is the f32 arithmetic inside the law and
//!   the constants the law derives in f64 and rounds on the f32 side only
//!   (the vessel's M, the exponents of (3) from ρ).
//! - **The bound.** Each f32 operation rounds its result with a relative
//!   error of at most u = 2⁻²⁴ (libm's f32 powf, sin and cos to within a
//!   few ulp). To first order, a chain of d dependent operations moves τᵢ
//!   by at most d·u times the sensitivity of τᵢ to relative changes of its
//!   operands. The componentwise condition number κᵢ = Σₖ |∂τᵢ/∂xₖ| |xₖ|
//!   measures that sensitivity for the inputs, and |τᵢ| measures it for the
//!   output's own rounding. It is an estimate, not a proof: an
//!   intermediate's sensitivity can exceed the inputs' where terms cancel,
//!   which the depth allowance is there to cover. ∂τ/∂x comes from
//!   automatic differentiation of the f64 map (num-dual), not from the code
//!   under test. The bound is
//!   |τᵢ,f32 − τᵢ,f64| ≤ D·u·(κᵢ + |τᵢ|), where D = 64 is the operation
//!   depth allowed: the longest dependent chain of the FTUO-ISMC output map
//!   is about 40 operations (R(φ) 2, Θ of (17) about 10 with a 3×3 solve,
//!   the fractional powers of (2) and (25) about 8 each with powf, the sums
//!   of (39) about 10), rounded up to a power of two. The exponents of (3)
//!   and the gains enter as constants rounded once (covered by |τᵢ| and
//!   the factor).
//! - **What it catches.** An f32-only defect: a constant cast through the
//!   wrong type, a branch on a precision-dependent threshold, an f32 path
//!   that drops a term, from about 1e-4 relative on a term (measured with
//!   a planted defect below; 1e-5 on the reaching gains stays within). A
//!   bug shared by both precisions is the other tests' to catch. The test
//!   prints the largest ratio of the gap to its bound, to show that the
//!   bound is not vacuous.

use asv_fixed_time::control::*;
use asv_fixed_time::reference::Desired;
use asv_fixed_time::vessel::Vessel;
use nalgebra::{SVector, Vector3};
use num_dual::{jacobian, DualSVec64};
use proptest::prelude::*;

type D24 = DualSVec64<24>;

/// f32's unit roundoff.
const U32: f64 = 1.0 / (1u64 << 24) as f64;
/// The operation depth allowed (module doc).
const DEPTH: f64 = 64.0;

/// `x` rounded to the nearest f32, as an f64.
fn f32_valued(x: f64) -> f64 {
    x as f32 as f64
}

fn v3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vector3::new(a, b, c).map(f32_valued))
}

/// A positive gain in [lo, hi], f32-valued.
fn gain(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi).prop_map(f32_valued)
}

fn fixed_time_gains() -> impl Strategy<Value = FixedTimeGains> {
    (
        gain(0.2, 0.9),
        [gain(1.0, 8.0), gain(1.0, 8.0), gain(1.0, 8.0)],
        [gain(1.0, 8.0), gain(1.0, 8.0), gain(1.0, 8.0)],
    )
        .prop_map(|(rho, k1, k2)| FixedTimeGains {
            rho,
            k1: k1[0],
            k1_prime: k1[1],
            k1_double_prime: k1[2],
            k2: k2[0],
            k2_prime: k2[1],
            k2_double_prime: k2[2],
        })
}

fn reaching_gains() -> impl Strategy<Value = ReachingGains> {
    (
        gain(0.5, 8.0),
        gain(0.5, 8.0),
        gain(0.1, 0.9),
        gain(1.2, 3.0),
    )
        .prop_map(|(xi_1, xi_2, alpha, beta)| ReachingGains {
            xi_1,
            xi_2,
            alpha,
            beta,
        })
}

fn observer_gains() -> impl Strategy<Value = ObserverGains> {
    let axis = || [gain(1.0, 10.0), gain(1.0, 10.0), gain(1.0, 10.0)];
    (
        axis(),
        axis(),
        axis(),
        [gain(0.2, 0.9), gain(0.2, 0.9), gain(0.2, 0.9)],
    )
        .prop_map(|(lambda_1, lambda_2, beta, gamma)| ObserverGains {
            lambda_1,
            lambda_2,
            beta,
            gamma,
        })
}

/// The inputs of an output map: y = (η, ν), y_d = (η_d, ν_d, τ_d, Θ_d), z,
/// the estimate; f32-valued, packed in that order.
fn inputs() -> impl Strategy<Value = SVector<f64, 24>> {
    (
        v3(5.0),
        v3(2.0),
        v3(5.0),
        v3(2.0),
        v3(10.0),
        v3(3.0),
        v3(1.0),
        v3(8.0),
    )
        .prop_map(|(eta, nu, eta_d, nu_d, thrust, theta, z, estimate)| {
            SVector::from_iterator(
                [eta, nu, eta_d, nu_d, thrust, theta, z, estimate]
                    .iter()
                    .flat_map(|v| v.iter().copied()),
            )
        })
}

/// A law's state from z and the estimate (the ISMC's is z alone).
trait FromParts<T: nalgebra::RealField + Copy> {
    fn from_parts(z: Vector3<T>, estimate: Vector3<T>) -> Self;
}

impl<T: nalgebra::RealField + Copy> FromParts<T> for Vector3<T> {
    fn from_parts(z: Vector3<T>, _: Vector3<T>) -> Self {
        z
    }
}

impl<T: nalgebra::RealField + Copy> FromParts<T> for ObserverLawState<T> {
    fn from_parts(z: Vector3<T>, estimate: Vector3<T>) -> Self {
        ObserverLawState {
            z,
            observer: Vector3::zeros(),
            estimate,
        }
    }
}

/// τ of `law` at the packed inputs `x`, in any scalar the core runs on.
fn output<T: nalgebra::RealField + Copy, C: Controller<T>>(
    law: &C,
    x: &SVector<T, 24>,
) -> Vector3<T>
where
    C::State: FromParts<T>,
{
    let part = |k: usize| x.fixed_rows::<3>(3 * k).into_owned();
    let y = Measurement {
        eta: part(0),
        nu: part(1),
    };
    let yd = Desired::from_parts(part(2), part(3), part(4), part(5));
    let state = <C::State as FromParts<T>>::from_parts(part(6), part(7));
    law.output(T::zero(), &state, &y, &yd)
}

/// The gap |τ_f32 − τ_f64| per axis against its bound D·u·(κᵢ + |τᵢ|).
fn gaps<C>(law: &C, x: &SVector<f64, 24>) -> [(f64, f64); 3]
where
    C: Controller<f64> + Controller<f32> + Controller<D24>,
    <C as Controller<f64>>::State: FromParts<f64>,
    <C as Controller<f32>>::State: FromParts<f32>,
    <C as Controller<D24>>::State: FromParts<D24>,
{
    gaps_between(law, law, x)
}

/// As [`gaps`], the f32 side evaluated by `on_f32` (the same law, or a
/// planted defect of it).
fn gaps_between<C, E>(law: &C, on_f32: &E, x: &SVector<f64, 24>) -> [(f64, f64); 3]
where
    C: Controller<f64> + Controller<D24>,
    E: Controller<f32>,
    <C as Controller<f64>>::State: FromParts<f64>,
    <E as Controller<f32>>::State: FromParts<f32>,
    <C as Controller<D24>>::State: FromParts<D24>,
{
    let tau64 = output::<f64, _>(law, x);
    let tau32 = output::<f32, _>(on_f32, &x.map(|v| v as f32));
    let (_, jac) = jacobian(|x: SVector<D24, 24>| output::<D24, _>(law, &x), x);
    core::array::from_fn(|i| {
        let kappa: f64 = (0..24).map(|k| jac[(i, k)].abs() * x[k].abs()).sum();
        let bound = DEPTH * U32 * (kappa + tau64[i].abs());
        ((f64::from(tau32[i]) - tau64[i]).abs(), bound)
    })
}

fn check(name: &str, found: [(f64, f64); 3]) -> Result<(), TestCaseError> {
    for (i, (gap, bound)) in found.into_iter().enumerate() {
        prop_assert!(
            gap <= bound,
            "{name} axis {i}: |tau_f32 - tau_f64| = {gap:e} > {bound:e}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn the_f32_output_maps_agree_with_the_f64_maps_within_f32_rounding(
        fixed in fixed_time_gains(),
        reaching in reaching_gains(),
        observer in observer_gains(),
        x in inputs(),
    ) {
        let vessel = Vessel::cybership2();
        let ismc = Ismc::new(vessel, FixedTimeLaw::new(fixed).unwrap(), ReachingLaw::new(reaching).unwrap());
        let ftdo = FtdoIsmc::new(ismc.clone(), Ftdo::new(observer).unwrap());
        let ftuo = FtuoIsmc::new(
            FixedTimeLaw::new(fixed).unwrap(),
            ReachingLaw::new(reaching).unwrap(),
            Ftuo::new(InertiaModel::of(&vessel), observer).unwrap(),
        );
        // Each check fails the case when a gap exceeds its bound; the
        // measured ratios are printed by the test below.
        check("ISMC (24)", gaps(&ismc, &x))?;
        check("FTDO-ISMC (31)", gaps(&ftdo, &x))?;
        check("FTUO-ISMC (39)", gaps(&ftuo, &x))?;
    }
}

/// The measured ratio of the gap to its bound over fixed draws, printed, and
/// required to be above 1e-3 somewhere (a bound a thousand times looser than
/// every gap could not fail on an f32 defect of a few ulp); and a planted
/// f32-side defect, the reaching gains off by a relative 1e-4 (about 1700
/// ulp of f32), fails the bound. Measured on the ISMC: gaps reach 2.4e-2 of
/// the bound (2.2e-2 and 1.9e-2 on the observer laws); the defect 7.3 times it at 1e-4, 0.74 times at 1e-5 (which
/// the bound therefore does not catch: its depth of 64 is counted, not
/// fitted to the gaps). The observer laws' ratios are printed too.
#[test]
fn the_f32_bound_is_within_three_decades_of_the_gaps() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let vessel = Vessel::cybership2();
    let (mut worst, mut planted) = (0.0_f64, 0.0_f64);
    let mut observers = [0.0_f64; 2];
    for _ in 0..200 {
        let fixed = fixed_time_gains().new_tree(&mut runner).unwrap().current();
        let reaching = reaching_gains().new_tree(&mut runner).unwrap().current();
        let observer = observer_gains().new_tree(&mut runner).unwrap().current();
        let x = inputs().new_tree(&mut runner).unwrap().current();
        let ftdo = FtdoIsmc::new(
            Ismc::new(
                vessel,
                FixedTimeLaw::new(fixed).unwrap(),
                ReachingLaw::new(reaching).unwrap(),
            ),
            Ftdo::new(observer).unwrap(),
        );
        let ftuo = FtuoIsmc::new(
            FixedTimeLaw::new(fixed).unwrap(),
            ReachingLaw::new(reaching).unwrap(),
            Ftuo::new(InertiaModel::of(&vessel), observer).unwrap(),
        );
        for (gap, bound) in gaps(&ftdo, &x) {
            observers[0] = observers[0].max(gap / bound);
        }
        for (gap, bound) in gaps(&ftuo, &x) {
            observers[1] = observers[1].max(gap / bound);
        }
        let ismc = Ismc::new(
            vessel,
            FixedTimeLaw::new(fixed).unwrap(),
            ReachingLaw::new(reaching).unwrap(),
        );
        for (gap, bound) in gaps(&ismc, &x) {
            worst = worst.max(gap / bound);
        }
        let off = ReachingGains {
            xi_1: reaching.xi_1 * (1.0 + 1e-4),
            xi_2: reaching.xi_2 * (1.0 + 1e-4),
            ..reaching
        };
        let defect = Ismc::new(
            vessel,
            FixedTimeLaw::new(fixed).unwrap(),
            ReachingLaw::new(off).unwrap(),
        );
        for (gap, bound) in gaps_between(&ismc, &defect, &x) {
            planted = planted.max(gap / bound);
        }
    }
    println!("largest |tau_f32 - tau_f64| / bound over 200 draws: ISMC {worst:.3e}, FTDO-ISMC {:.3e}, FTUO-ISMC {:.3e}; the ISMC with the planted defect: {planted:.3e}", observers[0], observers[1]);
    assert!(observers.iter().all(|w| *w <= 1.0), "{observers:?}");
    assert!(worst > 1e-3 && worst <= 1.0, "{worst:e}");
    assert!(
        planted > 1.0,
        "the planted defect stays within the bound: {planted:e}"
    );
}
