//! One decade of a closed-loop sweep integrated: RK4 on a 10 ms grid with a
//! step that follows the error (after an optional adaptive descent),
//! stopped after a settling window. What the decades' times mean is judged
//! apart, by [`assess`](super::assess) in [`closed_loop_growth`](super::closed_loop_growth).

use nalgebra::SVector;
use serde::Serialize;

use crate::sim::{
    integrate_adaptive_until, settling_time, AdaptiveTolerances, ClosedLoop, ClosedLoopState,
    InitialConditions, Sensor, SimulationError, STATE_DIM,
};

use super::ClosedLoopSweep;

/// The integration work of one decade of a closed-loop sweep
/// ([`closed_loop_growth`](super::closed_loop_growth)): its step statistics.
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

/// How long the error of a closed-loop sweep must stay below the
/// threshold, after its last crossing, for [`super::closed_loop_growth`] to stop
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

/// The settling time of max(‖η_e‖∞, ‖σ_e‖∞) of the errors (20) below the
/// sweep's threshold for the closed loop `cl` from `ic`, whose initial error
/// has size `r` (which scales the divergence bound), and the integration
/// work; `None` where the run diverged or did not settle within the horizon.
///
/// # Errors
///
/// [`SimulationError::StepBudgetExceeded`] if a chunk of the adaptive descent
/// exceeds its step budget, or RK4 exceeds [`CLOSED_LOOP_STEP_BUDGET`] while
/// the error is at most max(r, 1); a divergence is `Ok` with `None`.
pub fn integrate_decade(
    cl: &ClosedLoop<'_>,
    ic: &InitialConditions,
    r: f64,
    sweep: &ClosedLoopSweep,
) -> Result<(Option<f64>, DecadeIntegration), SimulationError> {
    let ClosedLoopSweep {
        threshold,
        horizon,
        step,
        adaptive_descent,
        ..
    } = *sweep;
    let err = |x: &ClosedLoopState| {
        let e = cl.tracking_errors(x);
        e.eta_e.amax().max(e.sigma_e.amax())
    };
    let err_of_vector = |v: &SVector<f64, STATE_DIM>| err(&ClosedLoopState::from_vector(*v));
    let x0 = cl.initial_state(ic, &Sensor::Exact);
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
        let per_chunk = (CLOSED_LOOP_DESCENT_CHUNK / CLOSED_LOOP_RECORD_INTERVAL).round() as usize;
        'descent: while k < last {
            let end = (k + per_chunk).min(last);
            // The solver's event stops the chunk where the error
            // crosses the level; the hand-over is then at the last
            // grid sample, so that it costs at most one step past the
            // crossing. (An event missed or not reached leaves the
            // chunk whole; a sample below the level ends it too.)
            let level = CLOSED_LOOP_DESCENT_LEVEL * threshold;
            let chunk = match integrate_adaptive_until(
                cl.vector_field(),
                grid(k),
                grid(end),
                *x.vector(),
                CLOSED_LOOP_RECORD_INTERVAL,
                tolerances,
                Some((&err_of_vector, level)),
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
                let xi = ClosedLoopState::from_vector(*xi);
                let ei = err(&xi);
                if ei.is_nan() || ei > divergence {
                    work.end = *ti;
                    return Ok((None, work));
                }
                k += 1;
                x = xi;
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
}
