//! The Lemma 1 settling time t_f as a numerical certificate (the paper names
//! t_f but gives no formula, errata E15): the settling time of the double
//! integrator (1)–(2) under the corrected law, measured with the adaptive
//! pair over a grid of initial states, plus the geometric far-field tail that
//! the law's bi-limit homogeneity predicts (errata R6). Checked against an
//! independent SciPy implementation in `tests/certificate.rs`.

use nalgebra::Vector2;

use crate::control::{FixedTimeGains, FixedTimeLaw};
use crate::scalar::math;
use crate::sim::{integrate_adaptive_until, settling_time, AdaptiveTolerances, SimulationError};

/// The spacing of the output samples a settling time is read from (s). A
/// sampled settling time can be late by up to one spacing, and early by up
/// to one where |x|∞ rises above the threshold between two samples below it;
/// the certificate's bound adds it.
pub const SETTLING_RESOLUTION: f64 = 1e-3;

/// Settling threshold of the standard certificate, equal to the strictest
/// settling threshold the report judges.
pub const CERTIFICATE_TOLERANCE: f64 = 1e-4;

/// Directions of the standard certificate's grid over [0, π) (the law is
/// odd, so x and −x settle alike).
pub const CERTIFICATE_DIRECTIONS: usize = 24;

/// Settling time of the Lemma 1 double integrator (1)–(2) from x(0) = `x0`
/// to |x|∞ < `threshold` (adaptive pair; see [`lemma1_settling_certificate`]
/// for the early stop).
///
/// # Errors
///
/// As [`integrate_adaptive_until`]: a step budget exceeded or a diverged
/// run. A run that has not settled by `horizon` is `Ok(None)`, not an error.
pub fn lemma1_settling_time(
    law: &FixedTimeLaw,
    x0: Vector2<f64>,
    threshold: f64,
    horizon: f64,
) -> Result<Option<f64>, SimulationError> {
    let f = |_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -law.scalar(x[0], x[1]));
    let norm = |y: &Vector2<f64>| y.amax();
    let stop = threshold * 1e-3;
    let tolerances = AdaptiveTolerances {
        rtol: 1e-8,
        atol: 1e-12,
        max_step: 0.01,
        ..AdaptiveTolerances::default()
    };
    let sol = integrate_adaptive_until(
        f,
        0.0,
        horizon,
        x0,
        SETTLING_RESOLUTION,
        tolerances,
        Some((&norm, stop)),
    )?;
    let norms: Vec<f64> = sol.y.iter().map(|y| y.amax()).collect();
    Ok(if norms.last().is_some_and(|&n| n <= stop * 1.01) {
        settling_time(&sol.t, &norms, threshold)
    } else {
        None
    })
}

/// A numerical certificate for the Lemma 1 settling time t_f.
#[derive(Debug, Clone, PartialEq)]
pub struct SettlingCertificate {
    /// The largest measured settling time over the grid.
    pub grid_supremum: f64,
    /// The initial state (x₁, x₂) where it was measured.
    pub argmax: (f64, f64),
    /// The bound t_f: the grid supremum plus the geometric tail beyond the
    /// grid's largest radius plus [`SETTLING_RESOLUTION`] (see
    /// [`lemma1_settling_certificate`]).
    pub bound: f64,
    /// Settling times along the radius, one per decade, for the direction of
    /// the argmax (how the time grows with the initial state).
    pub decade_times: Vec<(f64, f64)>,
    /// The ratio q of successive per-decade increments in the far field.
    pub tail_ratio: f64,
    /// Settling threshold on |x|∞.
    pub tolerance: f64,
    /// The gains of the law certified.
    pub gains: FixedTimeGains,
}

/// Numerical certificate for t_f of Lemma 1 (the paper gives no bound, errata
/// E15). For initial states on a grid of `directions` angles × the
/// decades 10^`min_decade` … 10^`max_decade` in radius, the settling time to
/// |x|∞ < `tolerance` is measured with the adaptive pair.
///
/// Why the grid supremum bounds all states: the closed loop is bi-limit
/// homogeneous (errata R6; Andrieu, Praly and Astolfi, SIAM J. Control Optim.
/// 47(4), 2008, and ref. \[33\]): its ϱ' part has degree κ∞ = (1−ϱ)/(2−ϱ) > 0,
/// so far from the origin the time to cross a decade of radius shrinks by
/// ≈ q = 10^(−κ∞) per decade. The certificate measures q on the outermost
/// decades and adds the geometric tail Δ·q/(1−q) of the last increment Δ; it is
/// a numerical certificate, not a proof, and says so. An integration that
/// exceeds its step budget is an error, not an infinite bound.
///
/// # Errors
///
/// As [`lemma1_settling_time`], for the first run of the grid that fails; a
/// run that does not settle gives an infinite bound, not an error.
pub fn lemma1_settling_certificate(
    law: &FixedTimeLaw,
    directions: usize,
    min_decade: i32,
    max_decade: i32,
    tolerance: f64,
    horizon: f64,
) -> Result<SettlingCertificate, SimulationError> {
    // Each run stops once |x|∞ < tolerance·1e-3: near the origin the ϱ₁, ϱ₂
    // part is homogeneous of negative degree, so a trajectory from a ball of
    // radius r stays within c·r with c independent of r and does not return above
    // the tolerance; without the stop the error control grinds on at x ≈ 0.
    let settle = |x1: f64, x2: f64| -> Result<f64, SimulationError> {
        Ok(
            lemma1_settling_time(law, nalgebra::Vector2::new(x1, x2), tolerance, horizon)?
                .unwrap_or(f64::INFINITY),
        )
    };
    let mut best = (f64::NEG_INFINITY, (0.0, 0.0), 0usize);
    for k in 0..directions {
        let angle = core::f64::consts::PI * k as f64 / directions as f64;
        let (s, c) = math::sin_cos(angle);
        for decade in min_decade..=max_decade {
            let r = math::powi(10f64, decade);
            // Both half-planes: the law is odd, so (−x) settles like x.
            let t = settle(r * c, r * s)?;
            if t > best.0 {
                best = (t, (r * c, r * s), k);
            }
        }
    }
    let angle = core::f64::consts::PI * best.2 as f64 / directions as f64;
    let (s, c) = math::sin_cos(angle);
    let decade_times: Vec<(f64, f64)> = (min_decade..=max_decade)
        .map(|d| {
            let r = math::powi(10f64, d);
            Ok((r, settle(r * c, r * s)?))
        })
        .collect::<Result<_, SimulationError>>()?;
    let n = decade_times.len();
    let (tail_ratio, last_increment) = if n >= 3 {
        let d1 = decade_times[n - 2].1 - decade_times[n - 3].1;
        let d2 = decade_times[n - 1].1 - decade_times[n - 2].1;
        ((d2 / d1).clamp(0.0, 1.0), d2.max(0.0))
    } else {
        (1.0, f64::INFINITY)
    };
    let tail = if tail_ratio < 1.0 {
        last_increment * tail_ratio / (1.0 - tail_ratio)
    } else {
        f64::INFINITY
    };
    Ok(SettlingCertificate {
        grid_supremum: best.0,
        argmax: best.1,
        bound: best.0 + tail + SETTLING_RESOLUTION,
        decade_times,
        tail_ratio,
        tolerance,
        gains: *law.gains(),
    })
}

/// The Lemma 1 t_f certificate of `law` on the standard grid: the one the
/// report, the studies and the bindings use — [`CERTIFICATE_DIRECTIONS`]
/// directions, radii 1e-3 … 1e6 (one per decade), threshold
/// [`CERTIFICATE_TOLERANCE`], horizon 20 s.
///
/// # Errors
///
/// As [`lemma1_settling_certificate`]: a run of the grid that exceeds its
/// step budget or diverges (one that does not settle gives an infinite bound).
pub fn standard_lemma1_certificate(
    law: &FixedTimeLaw,
) -> Result<SettlingCertificate, SimulationError> {
    lemma1_settling_certificate(
        law,
        CERTIFICATE_DIRECTIONS,
        -3,
        6,
        CERTIFICATE_TOLERANCE,
        20.0,
    )
}
