//! Decade sweeps of the laws alone: Lemma 1's law (2)–(3) and the
//! reaching law of (25) against its exact time.

use nalgebra::{Vector2, Vector3};
use rayon::prelude::*;

use super::{assess, decades, Growth};
use crate::analysis::bounds::exact_reaching_time;
use crate::analysis::certificate::lemma1_settling_time;
use crate::control::{FixedTimeLaw, ReachingGains, ReachingLaw};
use crate::scalar::math;
use crate::sim::{integrate_adaptive_until, AdaptiveTolerances, SimulationError};

/// A decade sweep of the Lemma 1 law: x(0) = r·(cos θ, sin θ) for
/// r = 10^(k + `offset`), k = `decades.0`..=`decades.1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lemma1Sweep {
    /// θ (rad).
    pub angle: f64,
    /// Lowest and highest decade k.
    pub decades: (i32, i32),
    /// Offset of the radii in decades (0.5: half decades).
    pub offset: f64,
    /// Settling threshold on |x|∞.
    pub threshold: f64,
    /// Longest time integrated (s).
    pub horizon: f64,
    /// The bound to judge against, if any.
    pub bound: Option<f64>,
}

/// Lemma 1 settling times over `sweep`. With θ and the offset off the
/// certificate's grid (directions kπ/24, whole decades), the sweep tests the
/// certificate out of sample.
///
/// # Errors
///
/// As [`lemma1_settling_time`], for the first radius whose run fails.
pub fn lemma1_growth(law: &FixedTimeLaw, sweep: &Lemma1Sweep) -> Result<Growth, SimulationError> {
    let (lo, hi) = sweep.decades;
    let scales: Vec<f64> = (lo..=hi)
        .map(|d| math::powf(10f64, d as f64 + sweep.offset))
        .collect();
    let angle = sweep.angle;
    let (s, c) = math::sin_cos(angle);
    let times = scales
        .par_iter()
        .map(|&r| {
            lemma1_settling_time(
                law,
                Vector2::new(r * c, r * s),
                sweep.threshold,
                sweep.horizon,
            )
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<_, _>>()?;
    Ok(assess(
        &format!(
            "Lemma 1 law ({:?} form of (2)), x(0) = r(cos {angle:.4}, sin {angle:.4})",
            law.form()
        ),
        scales,
        times,
        sweep.threshold,
        sweep.bound,
    ))
}

/// Exact reaching times of (25) from s(0) = 10^k, against T₀.
pub fn reaching_growth(gains: &ReachingGains, lo: i32, hi: i32, t0: f64) -> Growth {
    let scales = decades(lo, hi);
    let times = scales
        .iter()
        .map(|&s| Some(exact_reaching_time(gains, s)))
        .collect();
    assess("reaching law (25), s(0) = r", scales, times, 0.0, Some(t0))
}

/// The reaching time of (25) from s(0) = `s0` measured by integration: the
/// law's own reaching term ([`ReachingLaw::term`]) integrated by the adaptive
/// pair at rtol 1e-10 until |s| < 1e-10, independent of the quadrature and the
/// closed form of `bounds`. At s0 = 1e6 it is the measured supremum the
/// report puts beside T₀ and T*. Infinite if |s| is not below 1e-10 within
/// 10·T₀.
///
/// # Errors
///
/// [`SimulationError::Parameter`] for gains [`ReachingLaw::new`] rejects;
/// otherwise as [`integrate_adaptive_until`].
pub fn measured_reaching_time(gains: &ReachingGains, s0: f64) -> Result<f64, SimulationError> {
    let law = ReachingLaw::new(*gains)?;
    let f = |_t: f64, s: &nalgebra::SVector<f64, 1>| {
        nalgebra::SVector::<f64, 1>::new(-law.term(&Vector3::new(s[0], 0.0, 0.0))[0])
    };
    let norm = |s: &nalgebra::SVector<f64, 1>| s[0].abs();
    let tolerances = AdaptiveTolerances {
        rtol: 1e-10,
        atol: 1e-13,
        max_step: 0.01,
        ..AdaptiveTolerances::default()
    };
    let horizon = 10.0 * crate::analysis::bounds::reaching_time_bound(gains);
    let sol = integrate_adaptive_until(
        f,
        0.0,
        horizon,
        nalgebra::SVector::<f64, 1>::new(s0),
        1e-3,
        tolerances,
        Some((&norm, 1e-10)),
    )?;
    match (sol.t.last(), sol.y.last()) {
        (Some(&t), Some(y)) if y[0].abs() <= 1.01e-10 => Ok(t),
        _ => Ok(f64::INFINITY),
    }
}
