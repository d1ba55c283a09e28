//! Decade sweeps of the observer error dynamics (30), (38) of the paper's
//! and the uniform observer.

use nalgebra::Vector2;
use rayon::prelude::*;

use crate::control::ObserverLaw;
use crate::error::{require_finite, require_positive, ParameterError};
use crate::ode::{rk4_step, StageMemo};
use crate::scalar::math;
use crate::sim::{integrate_adaptive_until, AdaptiveTolerances, SimulationError};

use super::*;

/// A decade sweep of an observer's error dynamics on one axis, with the
/// law's own correction ψ and estimate rate (the code the laws run):
/// χ̇₀ = χ₁ − ψ(χ₀), χ̇₁ = −(estimate rate)(χ₀) + ḋ(t), ḋ = κ cos(ωt + φ),
/// from χ₀(0) = 0, χ₁(0) = 10^k. For the paper's observer this is (30) (and
/// (38), which has the same form); for the uniform observer its error system.
/// [`observer_settling_time`] runs the same system from any initial state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverErrorSweep {
    /// The observer law and its gains.
    pub observer: ObserverLaw,
    /// The axis whose gains are used (0-based).
    pub axis: usize,
    /// κ, the amplitude of ḋ.
    pub kappa: f64,
    /// ω of ḋ (rad/s).
    pub omega: f64,
    /// φ, the phase of ḋ at t = 0 (rad); the report's decade sweeps use 0.
    pub phase: f64,
    /// Lowest and highest decade k.
    pub decades: (i32, i32),
    /// |χ₁| below this counts as converged.
    pub threshold: f64,
    /// Fixed RK4 step (s) of the final phase.
    pub step: f64,
    /// The bound to judge against, if any.
    pub bound: Option<f64>,
}

/// How long |χ₁| must stay below the threshold for [`observer_growth`] to
/// count it as converged (s): one period of the slowest ḋ of (42)
/// (ω = 0.1π rad/s), so that every phase of the perturbation is seen once
/// after the last exit.
pub const OBSERVER_SETTLING_WINDOW: f64 = 20.0;

/// The most fixed RK4 steps [`observer_growth`] spends on one initial
/// error: 3 settling windows at h = 1e-4 (60 s, three periods of the slowest
/// ḋ, inside 8× the threshold without one window below it). Every decade of
/// the report's sweeps that settles does so within 205 038 fixed steps
/// (measured: 1.03 windows), so the budget is 2.9× the most any settling
/// decade needed. It was 50, then 10 windows; on the axes where the sign
/// gain does not cover ḋ every decade from 1e0 fails either way, and those
/// budgets cost 7 s, then 2.6 s of `reproduce` (2 cores).
pub const OBSERVER_FIXED_STEP_BUDGET: usize = 600_000;

/// The time after which |χ₁| stays below the threshold for
/// [`OBSERVER_SETTLING_WINDOW`] s, per decade of `sweep` (from χ₀(0) = 0,
/// χ₁(0) = 10^k, by [`observer_settling_time`]).
///
/// A decade that does not settle is `None`, and the evidence says why (see
/// [`NotSettled`]). Invalid sweep settings (axis ≥ 3, a threshold or step
/// that is not positive, non-finite κ, ω or φ, decades out of order) are a
/// parameter error.
///
/// # Errors
///
/// [`SimulationError::Parameter`] for those settings, naming `axis`,
/// `threshold`, `step`, `kappa`, `omega`, `phase` or `decades`.
pub fn observer_growth(sweep: &ObserverErrorSweep) -> Result<Growth, SimulationError> {
    let ObserverErrorSweep {
        observer,
        axis,
        kappa,
        decades: (lo, hi),
        threshold,
        bound,
        ..
    } = *sweep;
    validate(sweep)?;
    if lo > hi {
        return Err(SimulationError::Parameter(ParameterError::rule(
            "decades",
            f64::from(lo),
            "the lowest decade must not exceed the highest",
        )));
    }
    let scales = decades(lo, hi);
    // Collected per decade, then the first error in decade order (not the
    // first a thread met), so the outcome does not depend on scheduling.
    let outcomes = scales
        .par_iter()
        .map(|&c| observer_settling_time(sweep, [0.0, c]))
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    let times: Vec<Option<f64>> = outcomes.iter().map(|o| o.as_ref().ok().copied()).collect();
    let why: Vec<String> = scales
        .iter()
        .zip(&outcomes)
        .filter_map(|(c, o)| o.as_ref().err().map(|e| format!("{c:e}: {e}")))
        .collect();
    let mut growth = assess(
        &format!(
            "observer error, {}, kappa = {kappa:.3}: chi_1(0) = r",
            observer.describe_axis(axis)
        ),
        scales,
        times,
        threshold,
        bound,
    );
    if !why.is_empty() {
        growth.evidence = format!("{}; not settled: {}", growth.evidence, why.join("; "));
    }
    Ok(growth)
}

/// The sweep settings every start shares, checked: axis < 3, threshold and
/// step > 0, κ, ω and φ finite.
fn validate(sweep: &ObserverErrorSweep) -> Result<(), SimulationError> {
    if sweep.axis >= 3 {
        return Err(SimulationError::Parameter(ParameterError::rule(
            "axis",
            sweep.axis as f64,
            "must be 0, 1 or 2",
        )));
    }
    require_positive("threshold", sweep.threshold)?;
    require_positive("step", sweep.step)?;
    require_finite("kappa", sweep.kappa)?;
    require_finite("omega", sweep.omega)?;
    require_finite("phase", sweep.phase)?;
    Ok(())
}

/// The time after which |χ₁| stays below `sweep.threshold` for
/// [`OBSERVER_SETTLING_WINDOW`] s on the error system (30)/(38) (or the
/// uniform observer's), from (χ₀(0), χ₁(0)) = `start`, under the rate
/// ḋ = κ cos(ωt + φ) of a sinusoid of (42) (`sweep.decades` is not read).
/// Two integrators,
/// because the error spans decades: where |χ₁| ≥ 4× the threshold,
/// Dormand–Prince 5(4) (rtol 1e-10) until it falls below that (outside the
/// sliding phase sign(χ₀) switches rarely — the paper's law from 1e4
/// crosses χ₀ = 0 once, at χ₁ ≈ −234 — and the error control rejects the
/// steps across a switch); inside, fixed-step RK4 at `sweep.step` through
/// the sliding phase, where sign(χ₀) switches at step level, back to the
/// adaptive pair if |χ₁| leaves 8× the threshold (an overshoot). A fixed
/// step from a large, stiff χ₀ (the uniform observer's from 1e6 up) is cut
/// into RK4 sub-steps that keep it stable. The handover's time counts as a
/// time above the threshold.
///
/// Not settled (the inner `Err`): not settled by the horizon
/// 3·max(|χ₀(0)|, |χ₁(0)|)/β plus 10 s plus the window, β the sign term's
/// gain; the adaptive pair's step budget used up;
/// [`OBSERVER_FIXED_STEP_BUDGET`] fixed steps used up (|χ₁| kept
/// inside 8× the threshold without settling: the sign term does
/// not cover ḋ); or a non-finite state. Invalid settings or a non-finite
/// start are a parameter error.
///
/// # Errors
///
/// [`SimulationError::Parameter`] naming `axis`, `threshold`, `step`,
/// `kappa`, `omega` or `phase` (as [`observer_growth`] checks them),
/// `start[0]` or `start[1]`; every failure to settle is the inner `Err`.
pub fn observer_settling_time(
    sweep: &ObserverErrorSweep,
    start: [f64; 2],
) -> Result<Result<f64, NotSettled>, SimulationError> {
    validate(sweep)?;
    require_finite("start[0]", start[0])?;
    require_finite("start[1]", start[1])?;
    let ObserverErrorSweep {
        observer,
        axis,
        kappa,
        omega,
        phase,
        threshold,
        step,
        ..
    } = *sweep;
    let beta = observer.switching_gain()[axis];
    let error_rate = |x: &Vector2<f64>, rate: f64| {
        Vector2::new(
            x[1] - observer.correction_axis(axis, x[0]),
            -observer.estimate_rate_axis(axis, x[0]) + rate,
        )
    };
    // ḋ(t) = κ cos(ωt + φ), the rate of a sinusoidal disturbance of (42).
    let disturbance_rate = |t: f64| kappa * math::cos(omega * t + phase);
    let f = |t: f64, x: &Vector2<f64>| error_rate(x, disturbance_rate(t));
    let tolerances = AdaptiveTolerances {
        rtol: 1e-10,
        atol: 1e-10 * threshold,
        max_step: 0.5,
        ..AdaptiveTolerances::default()
    };
    let measure = |x: &Vector2<f64>| x[1].abs();
    // RK4 sub-steps per fixed step: one, unless |χ₀| is outside the sliding
    // band (≥ 4× the threshold) and the error system is stiff there. From a
    // large χ₀ the uniform observer's correction is (from χ₀ = 1e8 with
    // k₁ = 6 its eigenvalues lie near −3e4 and −6e4, where a fixed step of
    // 0.1 ms is unstable). The stiffness estimate is |ψ(χ₀)/χ₀| +
    // √|rate(χ₀)/χ₀| (the secant slopes bound the linearisation's
    // eigenvalues within the powers' factor 3/2); above 0.5/h the step is
    // cut into ⌈2h·stiffness⌉ sub-steps. Near χ₀ = 0, where ⌈x⌋^½'s slope
    // is unbounded, the sliding phase is stepped as before, and every run of
    // the decade sweeps (χ₀(0) = 0) keeps one step: their numbers are
    // unchanged bit for bit (summary.json compared).
    let substeps = |x0: f64| -> usize {
        if x0.abs() < 4.0 * threshold {
            return 1;
        }
        let stiffness = (observer.correction_axis(axis, x0) / x0).abs()
            + math::sqrt((observer.estimate_rate_axis(axis, x0) / x0).abs());
        let ratio = step * stiffness;
        if ratio > 0.5 {
            // At most 1e6 sub-steps (a χ₀ near 1e20 at a 1 ms step).
            (2.0 * ratio).ceil().min(1e6) as usize
        } else {
            1
        }
    };
    let (enter, leave) = (4.0 * threshold, 8.0 * threshold);
    let size = start[0].abs().max(start[1].abs());
    let horizon = 3.0 * size / beta + 10.0 + OBSERVER_SETTLING_WINDOW;
    let (mut t, mut x, mut last_above) = (0.0, Vector2::new(start[0], start[1]), 0.0);
    let mut fixed_steps = 0usize;
    // The fixed steps' right-hand side, with ḋ(t) once per distinct
    // stage time (two cosines a step, the same numbers as `f`).
    let rate = StageMemo::new(disturbance_rate);
    let fixed = |t: f64, x: &Vector2<f64>| error_rate(x, rate.at(t));
    while t < horizon {
        if measure(&x) >= enter {
            let descent = match integrate_adaptive_until(
                f,
                t,
                horizon,
                x,
                horizon - t,
                tolerances,
                Some((&measure, enter)),
            ) {
                Ok(d) => d,
                Err(SimulationError::StepBudgetExceeded { time, .. }) => {
                    return Ok(Err(NotSettled::AdaptiveBudget(time)))
                }
                Err(SimulationError::Diverged { time, .. }) => {
                    return Ok(Err(NotSettled::NonFinite(time)))
                }
                Err(e) => return Err(e),
            };
            match (descent.t.last(), descent.y.last()) {
                (Some(&t1), Some(&x1)) if t1 < horizon => (t, x, last_above) = (t1, x1, t1),
                _ => return Ok(Err(NotSettled::Horizon(horizon))),
            }
        }
        while t < horizon {
            if fixed_steps == OBSERVER_FIXED_STEP_BUDGET {
                return Ok(Err(NotSettled::FixedStepBudget(t)));
            }
            fixed_steps += 1;
            let n = substeps(x[0]);
            if n == 1 {
                x = rk4_step(fixed, t, &x, step);
            } else {
                let h = step / n as f64;
                for k in 0..n {
                    x = rk4_step(fixed, t + k as f64 * h, &x, h);
                }
            }
            t += step;
            if !x.iter().all(|v| v.is_finite()) {
                return Ok(Err(NotSettled::NonFinite(t)));
            }
            if measure(&x) >= threshold {
                last_above = t;
            }
            if t - last_above >= OBSERVER_SETTLING_WINDOW {
                return Ok(Ok(last_above));
            }
            if measure(&x) > leave {
                break;
            }
        }
    }
    Ok(Err(NotSettled::Horizon(horizon)))
}

/// Why a run of [`observer_settling_time`] did not settle, with the time (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NotSettled {
    /// Not settled by the horizon.
    Horizon(f64),
    /// The adaptive pair's step budget was used up at this time.
    AdaptiveBudget(f64),
    /// [`OBSERVER_FIXED_STEP_BUDGET`] was used up at this time.
    FixedStepBudget(f64),
    /// The state became non-finite at this time.
    NonFinite(f64),
}

impl core::fmt::Display for NotSettled {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            NotSettled::Horizon(t) => {
                write!(f, "still above the threshold at the horizon {t:.1} s")
            }
            NotSettled::AdaptiveBudget(t) => {
                write!(f, "adaptive step budget used up at t = {t:.1} s")
            }
            NotSettled::FixedStepBudget(t) => write!(
                f,
                "fixed-step budget used up at t = {t:.1} s without settling"
            ),
            NotSettled::NonFinite(t) => write!(f, "state not finite at t = {t:.3} s"),
        }
    }
}
