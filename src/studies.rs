//! Fixed-time stability tested the way its definition reads: the convergence
//! time must stay bounded as the initial error grows over decades. Each
//! function returns the measured convergence time per decade of initial error
//! for one claim of the paper; [`assess`] compares them with a theoretical
//! bound, or, where there is none, with the growth a bounded time allows.
//!
//! | claim | paper | function |
//! |---|---|---|
//! | Lemma 1 law, corrected and printed | (2)–(3) | [`lemma1_growth`] |
//! | reaching law | (25), Lemma 2 | [`reaching_growth`] |
//! | closed loop under a law | Theorems 1–3 | [`closed_loop_growth`] |
//! | observer error dynamics | (30), (38) | [`observer_growth`] |
//!
//! This layer sits above the simulator, the bounds and the certificate and
//! below scenarios and the report: a sweep takes a built closed loop, not a
//! scenario.

use nalgebra::{Vector2, Vector3};
use rayon::prelude::*;
use serde::Serialize;

use crate::bounds::exact_reaching_time;
use crate::certificate::lemma1_settling_time;
use crate::control::{FixedTimeLaw, ObserverLaw, ReachingGains, ReachingLaw};
use crate::error::{require_finite, require_positive, ParameterError};
use crate::geometry::rotation;
use crate::ode::{rk4_step, StageMemo};
use crate::sim::{
    integrate_adaptive_until, settling_time, AdaptiveTolerances, ClosedLoop, ClosedLoopState,
    InitialConditions, SimulationError,
};
use crate::verdict::{bounded_growth, running_max, Criteria, Verdict};

/// Convergence time per initial-error scale.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Growth {
    /// The id of the report's claim this sweep is evidence for (set by the
    /// report; empty for a sweep run on its own).
    pub claim_id: String,
    /// What was measured.
    pub claim: String,
    /// Initial-error scales (one per decade).
    pub scales: Vec<f64>,
    /// Convergence times (s); `None` = not converged within the horizon.
    pub times: Vec<Option<f64>>,
    /// The convergence threshold.
    pub threshold: f64,
    /// The theoretical fixed-time bound, where the paper gives or implies one.
    pub bound: Option<f64>,
    /// [`bounded_growth`] with [`Criteria::REPORT`]'s shrink factor and resolution.
    pub verdict: Verdict,
    /// Why, in numbers.
    pub evidence: String,
    /// The integration work per decade, where the sweep records it (the
    /// closed-loop sweeps; empty for the others).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub integration: Vec<DecadeIntegration>,
}

/// The integration work of one decade of a closed-loop sweep
/// ([`closed_loop_growth`]): its step statistics.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct DecadeIntegration {
    /// Accepted steps of the adaptive descent (0 where it did not run).
    pub adaptive_accepted: usize,
    /// Rejected steps of the adaptive descent.
    pub adaptive_rejected: usize,
    /// Where the descent handed over to RK4 (s; 0 where it did not run).
    pub handover: f64,
    /// RK4 steps after the hand-over.
    pub rk4_steps: usize,
    /// 10 ms intervals RK4 integrated.
    pub rk4_intervals: usize,
    /// Where the run stopped (s): the end of the settling window, the
    /// horizon, or the divergence.
    pub end: f64,
}

/// Judges `times` against `bound` (or, with none, against shrinking
/// increments), by [`bounded_growth`] with the report's criteria.
pub fn assess(
    claim: &str,
    scales: Vec<f64>,
    times: Vec<Option<f64>>,
    threshold: f64,
    bound: Option<f64>,
) -> Growth {
    let criteria = Criteria::REPORT;
    let verdict = bounded_growth(
        &times,
        bound,
        criteria.growth_shrink_factor,
        criteria.growth_time_resolution,
    );
    let finite: Vec<f64> = times.iter().flatten().copied().collect();
    let all = finite.len() == times.len();
    let (unsettled, scales_len) = (times.len() - finite.len(), times.len());
    let worst = finite.iter().copied().fold(0.0, f64::max);
    // The increments of the running maximum, which bounded_growth judges.
    let envelope = running_max(&finite);
    let increments: Vec<f64> = envelope.windows(2).map(|w| w[1] - w[0]).collect();
    let evidence = match bound {
        Some(b) => format!(
            "max time {worst:.3} s over scales {:e}..{:e} against the bound {b:.3} s",
            scales[0],
            scales[scales.len() - 1]
        ),
        None => format!(
            "decade increments of the running max {}: {}",
            increments
                .iter()
                .map(|d| format!("{d:.3}"))
                .collect::<Vec<_>>()
                .join(", "),
            match verdict {
                Verdict::Holds => "shrinking (bounded time)",
                Verdict::Fails => "not shrinking: the time grows with the initial error",
                Verdict::NotCheckable => "too few decades to show a trend",
            }
        ),
    };
    let ratio = match (finite.first(), finite.last()) {
        (Some(a), Some(b)) if *a > 0.0 => format!(
            "; time ratio last/first {:.1} for scale ratio {:.0e}",
            b / a,
            scales[scales.len() - 1] / scales[0]
        ),
        _ => String::new(),
    };
    Growth {
        claim_id: String::new(),
        claim: claim.into(),
        scales,
        times,
        threshold,
        bound,
        verdict,
        evidence: if all {
            evidence + &ratio
        } else {
            format!(
                "{} of {} scales did not converge, which fails the claim by itself",
                unsettled, scales_len
            )
        },
        integration: Vec::new(),
    }
}

fn decades(lo: i32, hi: i32) -> Vec<f64> {
    (lo..=hi).map(|d| 10f64.powi(d)).collect()
}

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
pub fn lemma1_growth(law: &FixedTimeLaw, sweep: &Lemma1Sweep) -> Result<Growth, SimulationError> {
    let (lo, hi) = sweep.decades;
    let scales: Vec<f64> = (lo..=hi)
        .map(|d| 10f64.powf(d as f64 + sweep.offset))
        .collect();
    let angle = sweep.angle;
    let (s, c) = angle.sin_cos();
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
    let horizon = 10.0 * crate::bounds::reaching_time_bound(gains);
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

/// Which part of the state the initial error is put in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ErrorKind {
    /// η(0) = η_d(0) + r·(1, −1, 0.5), ν(0) = ν_d(0).
    Position,
    /// η(0) = η_d(0), ν(0) = ν_d(0) + r·(1, 0.5, −0.2).
    Velocity,
}

impl ErrorKind {
    /// `initial` with the error of size `r` of this kind put on top of its
    /// desired state (the other part of the state equal to the desired one).
    pub fn offset(&self, initial: &InitialConditions, r: f64) -> InitialConditions {
        let mut ic = *initial;
        for i in 0..3 {
            match self {
                ErrorKind::Position => {
                    ic.eta[i] = ic.eta_d[i] + r * [1.0, -1.0, 0.5][i];
                    ic.nu[i] = ic.nu_d[i];
                }
                ErrorKind::Velocity => {
                    ic.eta[i] = ic.eta_d[i];
                    ic.nu[i] = ic.nu_d[i] + r * [1.0, 0.5, -0.2][i];
                }
            }
        }
        ic
    }
}

/// A decade sweep of a closed loop: initial errors 10^k of `kind` on top
/// of the run's desired initial state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoopSweep {
    /// Where the initial error is put.
    pub kind: ErrorKind,
    /// Lowest and highest decade k.
    pub decades: (i32, i32),
    /// Settling threshold on max(‖η_e‖∞, ‖σ_e‖∞).
    pub threshold: f64,
    /// Longest time integrated (s).
    pub horizon: f64,
    /// RK4's longest step (s): its steps are at most min(step, 0.2/e), e
    /// the error at the start of each 10 ms record interval.
    pub step: f64,
    /// The descent, while the error is at least 100 × the threshold, by the
    /// adaptive Dormand–Prince pair instead of RK4 (only for laws without
    /// sign() terms, which defeat step-size control). The report runs RK4
    /// throughout: for the ISMC the pair took more steps than RK4 for the
    /// same settling times (measured; src/report/experiments.rs).
    pub adaptive_descent: bool,
    /// The bound to judge against, if any.
    pub bound: Option<f64>,
}

/// How long the error of a closed-loop sweep must stay below the
/// threshold, after its last crossing, for [`closed_loop_growth`] to stop
/// integrating (s).
pub const CLOSED_LOOP_SETTLING_WINDOW: f64 = 5.0;

/// The spacing of the samples a closed-loop sweep keeps (s); its RK4 steps
/// divide it evenly.
pub const CLOSED_LOOP_RECORD_INTERVAL: f64 = 0.01;

/// The adaptive descent of a closed-loop sweep ends where the error
/// crosses this multiple of the threshold.
pub const CLOSED_LOOP_DESCENT_LEVEL: f64 = 100.0;

/// The adaptive descent runs in chunks of this length (s), each stopped by
/// the solver's event at the level; the hand-over is at the chunk's last
/// 10 ms sample (or its first sample below the level, should the event be
/// missed, so that the chunk bounds how far past the crossing the pair can
/// run). The pair's step budget applies to each chunk.
pub const CLOSED_LOOP_DESCENT_CHUNK: f64 = 0.5;

/// A closed-loop sweep's decade whose error exceeds this multiple of
/// max(r, 1) has diverged. (Where the error-scaled step spends the step
/// budget before that with the error above max(r, 1), the decade has
/// diverged too.)
pub const CLOSED_LOOP_DIVERGENCE: f64 = 1e6;

/// The most RK4 steps one decade of a closed-loop sweep may take (its
/// error-scaled rule takes 0.05·e steps per 10 ms while 0.2/e is below the
/// longest step): 25× the 2e5 steps of 20 s at 1e-4 s; the report's
/// largest decade (FTDO-ISMC, r = 1e4) took 171 312 (summary.json).
pub const CLOSED_LOOP_STEP_BUDGET: usize = 5_000_000;

/// Closed-loop settling times of max(‖η_e‖∞, ‖σ_e‖∞) of the errors (20)
/// below the threshold over `sweep`, for the closed loop `cl` of the run
/// `name` from `initial`: the fixed-time claims of Theorems 1–3 (a time
/// bounded whatever the initial error), tested over decades of it.
pub fn closed_loop_growth(
    name: &str,
    cl: &ClosedLoop<'_>,
    initial: &InitialConditions,
    sweep: &ClosedLoopSweep,
) -> Result<Growth, SimulationError> {
    let ClosedLoopSweep {
        kind,
        decades: (lo, hi),
        threshold,
        horizon,
        step,
        adaptive_descent,
        bound,
    } = *sweep;
    require_positive("step", step)?;
    require_positive("horizon", horizon)?;
    require_positive("threshold", threshold)?;
    let scales = decades(lo, hi);
    // One decade per task (rayon); collected in order, so the thread count
    // changes no number.
    let outcomes: Vec<(Option<f64>, DecadeIntegration)> = scales
        .par_iter()
        .map(|&r| {
            let ic = kind.offset(initial, r);
            let err = |x: &ClosedLoopState| {
                let v = |o: usize| Vector3::new(x[o], x[o + 1], x[o + 2]);
                let sigma_e = rotation(x[2]) * v(3) - rotation(x[8]) * v(9);
                (v(0) - v(6)).amax().max(sigma_e.amax())
            };
            let x0 = cl.initial_state(&ic);
            let mut work = DecadeIntegration::default();
            let (mut t, mut e) = (vec![0.0], vec![err(&x0)]);
            // A decade whose error grows past this has diverged: a measured
            // outcome.
            let divergence = CLOSED_LOOP_DIVERGENCE * r.max(1.0);
            let mut x = x0;
            // Samples on the grid k · 10 ms, the last one at the horizon
            // itself (k = last); `k` indexes the last sample taken. The grid
            // is counted in whole intervals, so a horizon a few ulps past a
            // grid point cannot leave a zero-length interval.
            let mut k = 0usize;
            let last = ((horizon / CLOSED_LOOP_RECORD_INTERVAL) * (1.0 - 1e-12)).ceil() as usize;
            let grid = |k: usize| {
                if k >= last {
                    horizon
                } else {
                    k as f64 * CLOSED_LOOP_RECORD_INTERVAL
                }
            };
            if adaptive_descent && e[0] >= CLOSED_LOOP_DESCENT_LEVEL * threshold {
                // The descent through the decades: Dormand–Prince 5(4) in
                // chunks of CLOSED_LOOP_DESCENT_CHUNK s, sampled on the grid,
                // until the error crosses 100 × the threshold; RK4 goes on
                // from the last grid sample. (Near the origin the fractional
                // powers make its error control collapse the step: ~30 000
                // steps per 5 s, measured, against 5 000 fixed ones at 1 ms.)
                let tolerances = AdaptiveTolerances {
                    rtol: 1e-8,
                    atol: 1e-10,
                    max_step: 0.01,
                    ..AdaptiveTolerances::default()
                };
                let per_chunk =
                    (CLOSED_LOOP_DESCENT_CHUNK / CLOSED_LOOP_RECORD_INTERVAL).round() as usize;
                'descent: while k < last {
                    let end = (k + per_chunk).min(last);
                    // The solver's event stops the chunk where the error
                    // crosses the level; the hand-over is then at the last
                    // grid sample, so that it costs at most one step past the
                    // crossing. (An event missed or not reached leaves the
                    // chunk whole; a sample below the level ends it too.)
                    let level = CLOSED_LOOP_DESCENT_LEVEL * threshold;
                    let chunk = match integrate_adaptive_until(
                        |t, x| cl.rhs(t, x).0,
                        grid(k),
                        grid(end),
                        x,
                        CLOSED_LOOP_RECORD_INTERVAL,
                        tolerances,
                        Some((&err, level)),
                    ) {
                        Ok(sol) => sol,
                        // A budget is a limit of this study, named, not a result.
                        Err(e @ SimulationError::StepBudgetExceeded { .. }) => return Err(e),
                        // A diverging run did not converge: a measured outcome.
                        Err(_) => return Ok((None, work)),
                    };
                    work.adaptive_accepted += chunk.accepted_steps;
                    work.adaptive_rejected += chunk.rejected_steps;
                    // The chunk's samples after its start that lie on the grid
                    // (the event's own point does not, and is dropped).
                    let before = k;
                    for (ti, xi) in chunk.t.iter().zip(&chunk.y).skip(1) {
                        if k >= end || (ti - grid(k + 1)).abs() > 1e-9 {
                            continue;
                        }
                        let ei = err(xi);
                        if ei.is_nan() || ei > divergence {
                            work.end = *ti;
                            return Ok((None, work));
                        }
                        k += 1;
                        x = *xi;
                        t.push(grid(k));
                        e.push(ei);
                        if ei < level || k >= last {
                            break 'descent;
                        }
                    }
                    let stopped = chunk.t.last().is_some_and(|&tl| tl < grid(end) - 1e-9);
                    if stopped {
                        // The event fired between two grid samples.
                        break 'descent;
                    }
                    if k == before {
                        // No sample after the chunk's start (cannot happen on
                        // whole intervals; never spin on it).
                        return Ok((None, work));
                    }
                }
                work.handover = grid(k);
            }
            // RK4 from grid sample to grid sample, each 10 ms cut into equal
            // steps no longer than min(step, 0.2/e), e the error at its start:
            // the stiffness of the ϱ' terms grows with the error (RK4 at 1e-4 s
            // diverges from r = 1e4, measured), and the step follows the error
            // down. The run stops once the error has stayed below the
            // threshold for a settling window after its last crossing.
            let mut last_above = e
                .iter()
                .rposition(|&v| v >= threshold)
                .map_or(0.0, |i| t[i]);
            while k < last {
                if grid(k) - last_above >= CLOSED_LOOP_SETTLING_WINDOW * (1.0 - 1e-12) {
                    break;
                }
                let (t0, t1) = (grid(k), grid(k + 1));
                let e_start = e[e.len() - 1];
                let h_rule = step.min(0.2 / e_start);
                let n = ((t1 - t0) / h_rule * (1.0 - 1e-9)).ceil().max(1.0) as usize;
                work.rk4_steps += n;
                if work.rk4_steps > CLOSED_LOOP_STEP_BUDGET {
                    if e_start > r.max(1.0) {
                        // The error grew past its start and the rule's steps
                        // with it: diverging, not a limit of the study.
                        work.end = t0;
                        return Ok((None, work));
                    }
                    return Err(SimulationError::StepBudgetExceeded {
                        integrator: "RK4 with the error-scaled step of a closed-loop sweep",
                        budget: CLOSED_LOOP_STEP_BUDGET,
                        time: t0,
                    });
                }
                let h = (t1 - t0) / n as f64;
                for j in 0..n {
                    x = cl.step(t0 + j as f64 * h, &x, h);
                }
                k += 1;
                work.rk4_intervals += 1;
                let ek = err(&x);
                // Not finite, or past the divergence bound: diverged.
                if ek.is_nan() || ek > divergence {
                    work.end = t1;
                    return Ok((None, work));
                }
                t.push(t1);
                e.push(ek);
                if ek >= threshold {
                    last_above = t1;
                }
            }
            work.end = grid(k);
            Ok((settling_time(&t, &e, threshold), work))
        })
        .collect::<Vec<Result<_, SimulationError>>>()
        .into_iter()
        .collect::<Result<_, SimulationError>>()?;
    let (times, integration): (Vec<Option<f64>>, Vec<DecadeIntegration>) =
        outcomes.into_iter().unzip();
    let mut growth = assess(
        &format!("{name} closed loop, {kind:?} error of size r"),
        scales,
        times,
        threshold,
        bound,
    );
    growth.integration = integration;
    Ok(growth)
}

/// A decade sweep of an observer's error dynamics on one axis, with the
/// law's own correction ψ and estimate rate (the code the laws run):
/// χ̇₀ = χ₁ − ψ(χ₀), χ̇₁ = −(estimate rate)(χ₀) + ḋ(t), ḋ = κ cos(ωt), from
/// χ₀(0) = 0, χ₁(0) = 10^k. For the paper's observer this is (30) (and (38),
/// which has the same form); for the uniform observer its error system.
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
/// [`OBSERVER_SETTLING_WINDOW`] s, per decade of `sweep`. Two integrators,
/// because the error spans decades: where |χ₁| ≥ 4× the threshold,
/// Dormand–Prince 5(4) (rtol 1e-10) until it falls below that (outside the
/// sliding phase sign(χ₀) switches rarely — the paper's law from 1e4
/// crosses χ₀ = 0 once, at χ₁ ≈ −234 — and the error control rejects the
/// steps across a switch); inside, fixed-step RK4 at `sweep.step` through
/// the sliding phase, where sign(χ₀) switches at step level, back to the
/// adaptive pair if |χ₁| leaves 8× the threshold (an overshoot).
///
/// A decade that does not settle is `None`, and the evidence says why:
/// not settled by 3·10^k/β + 10 + the window (s), β the sign term's gain;
/// the adaptive pair's step budget used up; [`OBSERVER_FIXED_STEP_BUDGET`]
/// fixed steps used up (|χ₁| kept inside 8× the threshold without
/// settling: the sign term does not cover ḋ); or a non-finite state.
/// Invalid sweep settings (axis ≥ 3, threshold or step not > 0, decades
/// out of order) are a parameter error.
pub fn observer_growth(sweep: &ObserverErrorSweep) -> Result<Growth, SimulationError> {
    let ObserverErrorSweep {
        observer,
        axis,
        kappa,
        omega,
        decades: (lo, hi),
        threshold,
        step,
        bound,
    } = *sweep;
    if axis >= 3 {
        return Err(SimulationError::Parameter(ParameterError::rule(
            "axis",
            axis as f64,
            "must be 0, 1 or 2",
        )));
    }
    require_positive("threshold", threshold)?;
    require_positive("step", step)?;
    require_finite("kappa", kappa)?;
    require_finite("omega", omega)?;
    if lo > hi {
        return Err(SimulationError::Parameter(ParameterError::rule(
            "decades",
            f64::from(lo),
            "the lowest decade must not exceed the highest",
        )));
    }
    let beta = observer.switching_gain()[axis];
    let scales = decades(lo, hi);
    let error_rate = |x: &Vector2<f64>, rate: f64| {
        Vector2::new(
            x[1] - observer.correction_axis(axis, x[0]),
            -observer.estimate_rate_axis(axis, x[0]) + rate,
        )
    };
    // ḋ(t) = κ cos(ωt), the rate of a sinusoidal disturbance of (42).
    let disturbance_rate = |t: f64| kappa * (omega * t).cos();
    let f = |t: f64, x: &Vector2<f64>| error_rate(x, disturbance_rate(t));
    let tolerances = AdaptiveTolerances {
        rtol: 1e-10,
        atol: 1e-10 * threshold,
        max_step: 0.5,
        ..AdaptiveTolerances::default()
    };
    let measure = |x: &Vector2<f64>| x[1].abs();
    let (enter, leave) = (4.0 * threshold, 8.0 * threshold);
    let settle = |c: f64| -> Result<Result<f64, NotSettled>, SimulationError> {
        let horizon = 3.0 * c / beta + 10.0 + OBSERVER_SETTLING_WINDOW;
        let (mut t, mut x, mut last_above) = (0.0, Vector2::new(0.0, c), 0.0);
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
                x = rk4_step(fixed, t, &x, step);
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
    };
    // Collected per decade, then the first error in decade order (not the
    // first a thread met), so the outcome does not depend on scheduling.
    let outcomes = scales
        .par_iter()
        .map(|&c| settle(c))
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

/// Why a decade of [`observer_growth`] did not settle, with the time (s).
#[derive(Debug, Clone, Copy, PartialEq)]
enum NotSettled {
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
