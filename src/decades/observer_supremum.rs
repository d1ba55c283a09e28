//! The uniform observer's worst case (beyond the paper): the supremum of the
//! observer error's settling time over the phase of the disturbance's rate
//! and over initial states of mixed signs and magnitudes of both observer
//! states, on the error system of [`observer_settling_time`] ((30)/(38) for
//! the paper's observer, the uniform observer's error system otherwise).
//! A uniform (fixed-time) observer has a settling time bounded over every
//! initial state; the decade sweep of [`super::observer_growth`] samples one
//! phase and one direction of that set.

use rayon::prelude::*;
use serde::Serialize;

use crate::error::ParameterError;
use crate::scalar::math;
use crate::sim::SimulationError;

use super::{observer_settling_time, ObserverErrorSweep};

/// The largest |e| of a [`SupremumGrid`]'s magnitudes 10^e: far inside the
/// f64 range, so that no start is rounded to 0 or ∞.
pub const MAX_EXPONENT: i32 = 100;

/// The grid of the supremum: `phases` phases φ = 2πj/`phases` of
/// ḋ = κ cos(ωt + φ), and each observer state from {0} ∪ {±10^e : e in
/// `exponents`}, every pair but (0, 0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SupremumGrid {
    /// The number of evenly spaced phases (even, at least 2).
    pub phases: usize,
    /// The decades e of the initial magnitudes 10^e (not empty, distinct,
    /// |e| ≤ [`MAX_EXPONENT`]).
    pub exponents: Vec<i32>,
}

impl SupremumGrid {
    /// The report's grid: 8 phases, each state 0 or ±1e0, ±1e4, ±1e8
    /// (24 starts after the odd symmetry of [`Self::starts`]; 192 runs per
    /// axis).
    pub fn report() -> Self {
        SupremumGrid {
            phases: 8,
            exponents: vec![0, 4, 8],
        }
    }

    /// The phases φ (rad), in grid order.
    pub fn phase_values(&self) -> Vec<f64> {
        (0..self.phases)
            .map(|j| core::f64::consts::TAU * j as f64 / self.phases as f64)
            .collect()
    }

    /// The initial states (χ₀(0), χ₁(0)), in grid order: χ₀ outer, χ₁
    /// inner, each 0 then +10^e and −10^e in the order of `exponents`; of
    /// each pair x, −x only the one with χ₁ > 0, or χ₁ = 0 and χ₀ > 0. The
    /// error system is odd (ψ and the estimate rate are odd, and
    /// ḋ(t; φ + π) = −ḋ(t; φ)), so −x at φ settles as x at φ + π up to the
    /// rounding of the cosine (measured within 2 steps), and the grid's even
    /// phase count holds φ + π beside φ.
    pub fn starts(&self) -> Vec<[f64; 2]> {
        let mut values = vec![0.0];
        for &e in &self.exponents {
            let m = math::powi(10f64, e);
            values.push(m);
            values.push(-m);
        }
        let mut out = Vec::with_capacity(values.len() * values.len());
        for &c0 in &values {
            for &c1 in &values {
                if c1 > 0.0 || (c1 == 0.0 && c0 > 0.0) {
                    out.push([c0, c1]);
                }
            }
        }
        out
    }
}

/// The run of a [`SupremumGrid`] that settled last.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WorstRun {
    /// Its settling time (s).
    pub time: f64,
    /// Its φ (rad).
    pub phase: f64,
    /// Its (χ₀(0), χ₁(0)).
    pub start: [f64; 2],
}

/// The supremum of [`observer_settling_time`] over a [`SupremumGrid`]: a
/// lower bound of the supremum over every phase and start, the tighter the
/// finer the grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObserverSupremum {
    /// The settled run with the largest time, the first in grid order among
    /// equal ones; `None` if no run settled.
    pub worst: Option<WorstRun>,
    /// The runs in the grid.
    pub runs: usize,
    /// The largest time of the grid's starts along the decade sweep's
    /// direction (φ = 0, χ₀(0) = 0, χ₁(0) > 0), at the grid's step; 0 if
    /// none of them settled.
    pub one_direction: f64,
    /// The runs that did not settle: phase, start and why.
    pub unsettled: Vec<String>,
}

/// Runs `sweep`'s error system (its observer, axis, κ, ω, threshold and
/// step; its `phase` and `decades` are replaced by the grid's) from every
/// phase and start of `grid`, in parallel, and returns the largest settling
/// time with the phase and start where it is reached. Invalid grids (see
/// [`SupremumGrid`]) are a parameter error naming `phases` or `exponents`.
/// The outcome does not
/// depend on the thread count: the runs are collected in grid order and the
/// first largest time wins.
///
/// # Errors
///
/// [`SimulationError::Parameter`] naming `phases` (odd or < 2) or `exponents`
/// (empty, repeated or outside ±100); else as [`observer_settling_time`].
pub fn observer_supremum(
    sweep: &ObserverErrorSweep,
    grid: &SupremumGrid,
) -> Result<ObserverSupremum, SimulationError> {
    if grid.phases < 2 || grid.phases % 2 == 1 {
        return Err(SimulationError::Parameter(ParameterError::rule(
            "phases",
            grid.phases as f64,
            "must be even and at least 2 (the grid holds φ + π beside φ)",
        )));
    }
    if grid.exponents.is_empty() {
        return Err(SimulationError::Parameter(ParameterError::rule(
            "exponents",
            0.0,
            "must name at least one decade",
        )));
    }
    for (k, &e) in grid.exponents.iter().enumerate() {
        if !(-MAX_EXPONENT..=MAX_EXPONENT).contains(&e) || grid.exponents[..k].contains(&e) {
            return Err(SimulationError::Parameter(ParameterError::rule(
                "exponents",
                f64::from(e),
                "each decade once, within -100 ..= 100",
            )));
        }
    }
    let cases: Vec<(f64, [f64; 2])> = grid
        .phase_values()
        .into_iter()
        .flat_map(|phase| grid.starts().into_iter().map(move |s| (phase, s)))
        .collect();
    let outcomes = cases
        .par_iter()
        .map(|&(phase, start)| {
            observer_settling_time(&ObserverErrorSweep { phase, ..*sweep }, start)
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    let mut best = ObserverSupremum {
        worst: None,
        runs: cases.len(),
        one_direction: 0.0,
        unsettled: Vec::new(),
    };
    for (&(phase, start), outcome) in cases.iter().zip(&outcomes) {
        match outcome {
            Ok(time) => {
                if best.worst.is_none_or(|w| *time > w.time) {
                    best.worst = Some(WorstRun {
                        time: *time,
                        phase,
                        start,
                    });
                }
                if phase == 0.0 && start[0] == 0.0 && start[1] > 0.0 {
                    best.one_direction = best.one_direction.max(*time);
                }
            }
            Err(why) => best.unsettled.push(format!(
                "phase {phase:.3}, start ({:e}, {:e}): {why}",
                start[0], start[1]
            )),
        }
    }
    Ok(best)
}
