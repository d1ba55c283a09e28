//! Adaptive Dormand–Prince 5(4) integration (the `differential-equations`
//! crate's `dopri5`) for runs whose initial errors span many decades, where a
//! fixed RK4 step is either unstable or wasteful.

use differential_equations::prelude::{
    CrossingDirection, Event, EventConfig, ExplicitRungeKutta, IVP, ODE,
};
use nalgebra::SVector;

use super::SimulationError;

/// Relative and absolute tolerances of the adaptive pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveTolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step allowed.
    pub max_step: f64,
    /// Step budget: an integration that needs more steps (accepted or
    /// rejected) ends with [`SimulationError::StepBudgetExceeded`] instead of
    /// grinding on, so that a wrong law fails a test rather than hanging it.
    pub max_steps: usize,
}

/// The default step budget of the adaptive pair. Measured on the Lemma 1
/// certificate's hardest state, x(0) = (1e6, 0) over 20 s at rtol 1e-8:
/// 1.1e3 steps with its early stop, 5.1e4 without (the error control grinds
/// at x ≈ 0); the budget is 4× the latter.
pub const DEFAULT_STEP_BUDGET: usize = 200_000;

impl Default for AdaptiveTolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: 1e-12,
            max_step: 0.05,
            max_steps: DEFAULT_STEP_BUDGET,
        }
    }
}

/// The solution at evenly spaced output times, with the solver's statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptiveSolution<const N: usize> {
    /// Output times.
    pub t: Vec<f64>,
    /// States at the output times.
    pub y: Vec<SVector<f64, N>>,
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

struct Rhs<F>(F);

impl<const N: usize, F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>> ODE<f64, SVector<f64, N>>
    for Rhs<F>
{
    fn diff(&self, t: f64, y: &SVector<f64, N>, dydt: &mut SVector<f64, N>) {
        *dydt = (self.0)(t, y);
    }
}

/// A measure of the state and the level below which an integration stops.
pub type StopRule<'a, const N: usize> = (&'a dyn Fn(&SVector<f64, N>) -> f64, f64);

struct StopBelow<'a, const N: usize>(StopRule<'a, N>);

impl<const N: usize> Event<f64, SVector<f64, N>> for StopBelow<'_, N> {
    fn config(&self) -> EventConfig {
        EventConfig {
            direction: CrossingDirection::Negative,
            terminate: Some(1),
        }
    }
    fn event(&self, _t: f64, y: &SVector<f64, N>) -> f64 {
        (self.0 .0)(y) - self.0 .1
    }
}

/// Integrates ẏ = f(t, y) from t0 to t1 with Dormand–Prince 5(4), reporting
/// y every `output_interval`. A solver failure (step size underflow, too many
/// steps) or a non-finite state is an error with the time and state.
///
/// # Errors
///
/// As [`integrate_adaptive_until`].
pub fn integrate_adaptive<const N: usize>(
    f: impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t0: f64,
    t1: f64,
    y0: SVector<f64, N>,
    output_interval: f64,
    tolerances: AdaptiveTolerances,
) -> Result<AdaptiveSolution<N>, SimulationError> {
    integrate_adaptive_until(f, t0, t1, y0, output_interval, tolerances, None)
}

/// As [`integrate_adaptive`], but ends early the first time `measure(y)`
/// falls below `level` for `stop = Some((measure, level))` (the crossing is
/// located by root finding and is the last output point). Used for systems that reach the origin in finite time,
/// where the error control would otherwise grind on with ever smaller steps.
///
/// # Errors
///
/// [`SimulationError::StepBudgetExceeded`] if the solver needs more than
/// `tolerances.max_steps` steps; [`SimulationError::Diverged`] for any other
/// solver failure (reported at `t1` with `y0`) or a non-finite output state.
pub fn integrate_adaptive_until<const N: usize>(
    f: impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t0: f64,
    t1: f64,
    y0: SVector<f64, N>,
    output_interval: f64,
    tolerances: AdaptiveTolerances,
    stop: Option<StopRule<'_, N>>,
) -> Result<AdaptiveSolution<N>, SimulationError> {
    let diverged = |t: f64, y: &SVector<f64, N>, reason: String| {
        let mut state = [0.0; super::STATE_DIM];
        for (s, v) in state.iter_mut().zip(y.iter()) {
            *s = *v;
        }
        SimulationError::Diverged {
            time: t,
            reason,
            state: Box::new(state),
        }
    };
    let ode = Rhs(f);
    let method = ExplicitRungeKutta::dopri5()
        .rtol(tolerances.rtol)
        .atol(tolerances.atol)
        .h_max(tolerances.max_step)
        .max_steps(tolerances.max_steps);
    let fail = |e: differential_equations::error::Error<f64, SVector<f64, N>>| match e {
        differential_equations::error::Error::MaxSteps { t, .. } => {
            SimulationError::StepBudgetExceeded {
                integrator: "adaptive Dormand-Prince 5(4)",
                budget: tolerances.max_steps,
                time: t,
            }
        }
        e => diverged(t1, &y0, format!("adaptive solver failed: {e:?}")),
    };
    let problem = IVP::ode(&ode, t0, t1, y0).even(output_interval);
    let solution = match stop {
        None => problem.method(method).solve().map_err(fail)?,
        Some(rule) => problem
            .event(&StopBelow(rule))
            .method(method)
            .solve()
            .map_err(fail)?,
    };
    if let Some((t, y)) = solution
        .t
        .iter()
        .zip(solution.y.iter())
        .find(|(_, y)| y.iter().any(|v| !v.is_finite()))
    {
        return Err(diverged(*t, y, "state is not finite".into()));
    }
    Ok(AdaptiveSolution {
        t: solution.t.clone(),
        y: solution.y.clone(),
        accepted_steps: solution.steps.accepted,
        rejected_steps: solution.steps.rejected,
        evaluations: solution.evals.function,
    })
}
