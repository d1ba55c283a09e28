//! Decade sweeps of a closed loop under a law (Theorems 1–3): the initial
//! errors, one integration per decade ([`integrate_decade`]) and the
//! assessment of the times ([`assess`]).

use rayon::prelude::*;
use serde::Serialize;

use crate::error::require_positive;
use crate::sim::{ClosedLoop, InitialConditions, SimulationError};

use super::{assess, decades, integrate_decade, DecadeIntegration, Growth};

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

/// Closed-loop settling times of max(‖η_e‖∞, ‖σ_e‖∞) of the errors (20)
/// below the threshold over `sweep`, for the closed loop `cl` of the run
/// `name` from `initial`: the fixed-time claims of Theorems 1–3 (a time
/// bounded whatever the initial error), tested over decades of it.
///
/// # Errors
///
/// [`SimulationError::Parameter`] naming `step`, `horizon` or `threshold` if
/// not finite and positive; else as [`integrate_decade`], for the first
/// decade that fails.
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
        bound,
        ..
    } = *sweep;
    require_positive("step", step)?;
    require_positive("horizon", horizon)?;
    require_positive("threshold", threshold)?;
    let scales = decades(lo, hi);
    // One decade per task (rayon); collected in order, so the thread count
    // changes no number.
    let outcomes: Vec<(Option<f64>, DecadeIntegration)> = scales
        .par_iter()
        .map(|&r| integrate_decade(cl, &kind.offset(initial, r), r, sweep))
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
