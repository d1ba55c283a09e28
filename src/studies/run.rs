//! Running a study's points in parallel (rayon), one row each, collected
//! in order; the settling levels, the bounds and the observed order.

use rayon::prelude::*;

use crate::analysis::bounds::reaching_time_bound;
use crate::analysis::certificate::standard_lemma1_certificate;
use crate::analysis::metrics::{chattering_ratio, measure};
use crate::control::{FixedTimeLaw, Ismc, Lemma1Terms, ReachingLaw, SimulatedController};
use crate::error::{ParameterError, Requirement};
use crate::scenario::LawSpec;
use crate::sim::{
    integrate_adaptive, AdaptiveTolerances, ClosedLoop, ClosedLoopState, Sensor, SimConfig,
    SimulationError,
};

use super::row::{step_for, Integrator, Row};
use super::*;

/// Settling times of `err` sampled at `t` per [`LEVELS`].
pub(super) fn settling(t: &[f64], err: &[f64]) -> [Option<f64>; 3] {
    LEVELS.map(|l| crate::sim::settling_time(t, err, l))
}

pub(super) fn empty_row(
    index: usize,
    p: &Point,
    step: f64,
    bound: Option<f64>,
    extras: usize,
) -> Row {
    Row {
        index,
        law: p.law.clone(),
        inputs: p.inputs.clone(),
        step,
        settling: [None; 3],
        surface_time: None,
        peak_tau: f64::NAN,
        chattering_ratio: f64::NAN,
        bound,
        bound_held: None,
        diverged_at: None,
        extra: vec![None; extras],
        integrator: Integrator::Rk4,
        steps: 0,
        rejected_steps: 0,
    }
}

/// Runs one point. A divergence is a measured outcome (a row, NaN peak and
/// chattering); a scenario that cannot be built is an error.
pub(super) fn run_point(
    index: usize,
    p: &Point,
    bound: Option<f64>,
    kind: &dyn kinds::StudyKind,
) -> Result<Row, SimulationError> {
    let extras = kind.extra_names().len();
    let built = p.scenario.build()?;
    if let RunMode::Sampled {
        rate,
        limit,
        delayed,
    } = p.mode
    {
        let limits = limit
            .map(crate::control::ActuatorLimits::magnitude)
            .transpose()?;
        let config = crate::sim::SampledConfig {
            rate,
            plant_step: p.scenario.sim.step,
            horizon: p.horizon,
            divergence_bound: 1e6,
            timing: if delayed {
                crate::control::Timing::OnePeriodDelay
            } else {
                crate::control::Timing::Immediate
            },
            clock: crate::sim::SampleClock::Multiples,
        };
        let mut row = empty_row(index, p, 1.0 / rate, bound, extras);
        let trace = match p.scenario.run_sampled(limits, &config) {
            Ok(t) => t,
            Err(SimulationError::Diverged { time, .. }) => {
                row.diverged_at = Some(time);
                return Ok(row);
            }
            Err(e) => return Err(e),
        };
        row.settling = settling(&trace.t, &trace.error);
        row.peak_tau = crate::sim::peak_thrust(&trace);
        row.chattering_ratio = crate::sim::tau_columns(&trace)
            .iter()
            .map(|c| chattering_ratio(c, 1.0 / rate, p.horizon))
            .fold(0.0, f64::max);
        row.extra[0] = Some(trace.limited_samples as f64 / trace.tau.len().max(1) as f64);
        row.integrator = Integrator::Sampled;
        row.steps = trace.tau.len();
        return Ok(row);
    }
    let custom;
    let controller: &dyn SimulatedController = if p.terms == Lemma1Terms::FixedTime {
        built.controller.as_ref()
    } else {
        custom = Ismc::new(
            built.model,
            FixedTimeLaw::new(p.scenario.fixed_time)?.with_terms(p.terms),
            ReachingLaw::new(p.scenario.reaching)?,
        );
        &custom
    };
    let cl = ClosedLoop {
        plant: &built.plant,
        reference_model: &built.model,
        thrust: &built.thrust,
        disturbance: built.disturbance.as_ref(),
        controller,
        actuator: built.actuator.as_ref(),
        noise: None,
    };
    let step = match p.mode {
        RunMode::StepHalving { step } => step,
        _ => step_for(p.scenario.sim.step, p.scale),
    };
    let config = SimConfig {
        step,
        horizon: p.horizon,
        record_interval: 0.01,
        divergence_bound: 1e6_f64.max(100.0 * p.scale),
    };
    let mut row = empty_row(index, p, step, bound, extras);
    // Where the step rule shrinks h below the preset's (r > 200) and the law
    // has no sign() observer, the adaptive pair: the stiffness of the ϱ'
    // terms lasts only while the error is large, so a fixed h sized for t = 0
    // wastes nearly every step after it. Where its step control collapses
    // (the budget: near the origin the fractional powers are not smooth),
    // the fixed step after all; the row says which ran.
    if matches!(p.mode, RunMode::Continuous)
        && step < p.scenario.sim.step
        && controller.observer().is_none()
    {
        if let Some(adaptive) = adaptive_row(&cl, p, row.clone())? {
            return Ok(adaptive);
        }
    }
    row.steps = (p.horizon / step).round() as usize;
    let trace = match cl.run(&p.scenario.initial, &config) {
        Ok(t) => t,
        Err(SimulationError::Diverged { time, .. }) => {
            row.diverged_at = Some(time);
            row.bound_held = bound.map(|_| false);
            return Ok(row);
        }
        Err(e) => return Err(e),
    };
    let beta = controller.observer().map(|o| o.law().switching_gain());
    let metrics = fill_from_trace(&mut row, &trace, beta);
    if matches!(p.mode, RunMode::Continuous) {
        for (slot, value) in row
            .extra
            .iter_mut()
            .zip(kind.extras_of_trace(&trace, &metrics))
        {
            *slot = value;
        }
    }
    if let RunMode::StepHalving { step } = p.mode {
        // The same run at h/2: max over the common 10 ms records of the
        // plant state's difference (a diverged twin leaves it empty).
        let half = SimConfig {
            step: step / 2.0,
            ..config
        };
        if let Ok(fine) = cl.run(&p.scenario.initial, &half) {
            let d = trace
                .samples
                .iter()
                .zip(&fine.samples)
                .map(|(a, b)| (a.eta - b.eta).amax().max((a.nu - b.nu).amax()))
                .fold(0.0_f64, f64::max);
            row.extra[0] = Some(d);
        }
    }
    Ok(row)
}

/// The row's measurements from a recorded run, by the report's
/// [`measure`]: settling per [`LEVELS`] of max(‖η_e‖∞, ‖σ_e‖∞), the surface
/// time, peak |τ|, the chattering ratio, and whether the bound held.
pub(super) fn fill_from_trace(
    row: &mut Row,
    trace: &crate::sim::Trace,
    beta: Option<[f64; 3]>,
) -> crate::analysis::metrics::RunMetrics {
    let m = measure(trace, beta);
    let t: Vec<f64> = trace.samples.iter().map(|s| s.t).collect();
    let err: Vec<f64> = trace
        .samples
        .iter()
        .map(|s| s.eta_e.amax().max(s.sigma_e.amax()))
        .collect();
    row.settling = settling(&t, &err);
    row.surface_time = m.surface_time;
    row.peak_tau = m.peak_tau.iter().copied().fold(0.0, f64::max);
    row.chattering_ratio = m.chattering_ratio.iter().copied().fold(0.0, f64::max);
    row.bound_held = row.bound.map(|b| row.settling[2].is_some_and(|s| s <= b));
    m
}

/// The adaptive Dormand–Prince 5(4) run of a continuous point (rtol 1e-8,
/// atol 1e-10, h ≤ 10 ms, output every 10 ms): the row from the recorded
/// samples (peak |τ| and the chattering ratio at 10 ms resolution, not every
/// step), or `None` if the step budget ran out.
pub(super) fn adaptive_row(
    cl: &ClosedLoop<'_>,
    p: &Point,
    mut row: Row,
) -> Result<Option<Row>, SimulationError> {
    let tolerances = AdaptiveTolerances {
        rtol: 1e-8,
        atol: 1e-10,
        max_step: 0.01,
        ..AdaptiveTolerances::default()
    };
    let x0 = cl.initial_state(&p.scenario.initial, &Sensor::Exact);
    let field = cl.vector_field();
    let sol = match integrate_adaptive(field, 0.0, p.horizon, *x0.vector(), 0.01, tolerances) {
        Ok(sol) => sol,
        Err(SimulationError::StepBudgetExceeded { .. }) => return Ok(None),
        Err(SimulationError::Diverged { time, .. }) => {
            row.diverged_at = Some(time);
            row.bound_held = row.bound.map(|_| false);
            row.integrator = Integrator::Dopri5;
            return Ok(Some(row));
        }
        Err(e) => return Err(e),
    };
    // The samples as a trace without per-step τ: `measure` then reads τ at
    // the 10 ms records.
    let trace = crate::sim::Trace {
        controller: cl.controller.name(),
        estimate_kind: cl.controller.estimate_kind(),
        config: SimConfig {
            step: 0.01,
            horizon: p.horizon,
            record_interval: 0.01,
            divergence_bound: f64::INFINITY,
        },
        samples: sol
            .t
            .iter()
            .zip(&sol.y)
            .map(|(t, x)| cl.sample(*t, &ClosedLoopState::from_vector(*x), &Sensor::Exact))
            .collect(),
        step_tau: Vec::new(),
    };
    let _ = fill_from_trace(&mut row, &trace, None);
    row.integrator = Integrator::Dopri5;
    row.steps = sol.accepted_steps;
    row.rejected_steps = sol.rejected_steps;
    Ok(Some(row))
}

/// The bound of a point: T₀ of (27) plus Lemma 1's certified T_f, for the
/// continuous-time ISMC of Theorem 1 (no disturbance, the plant equal to
/// the model, no actuator limit) with every term of (2); none for the
/// comparison laws, the observer laws (their observer bound is undefined
/// for the paper's γ ≤ 1), a disturbed ISMC, a plant apart from the model and
/// a sampled loop. An error names the point.
pub(super) fn bounds_of(points: &[Point]) -> Result<Vec<Option<f64>>, StudyError> {
    let mut cache: Vec<(crate::control::FixedTimeGains, f64)> = Vec::new();
    points
        .iter()
        .enumerate()
        .map(|(index, p)| {
            let sc = &p.scenario;
            let theorem1 = sc.law == LawSpec::Ismc
                && sc.disturbance == crate::scenario::DisturbanceSpec::None
                && sc.plant.is_none()
                && sc.actuator.is_none()
                && p.terms == Lemma1Terms::FixedTime
                && !matches!(p.mode, RunMode::Sampled { .. });
            if !theorem1 {
                return Ok(None);
            }
            let lemma1 = match cache.iter().find(|(g, _)| *g == sc.fixed_time) {
                Some((_, b)) => *b,
                None => {
                    let law = FixedTimeLaw::new(sc.fixed_time).map_err(|e| StudyError::Run {
                        index,
                        error: e.into(),
                    })?;
                    let b = standard_lemma1_certificate(&law)
                        .map_err(|error| StudyError::Run { index, error })?
                        .bound;
                    cache.push((sc.fixed_time, b));
                    b
                }
            };
            Ok(Some(reaching_time_bound(&sc.reaching) + lemma1))
        })
        .collect()
}

/// Runs every point of `study` in parallel, telling `progress` of each
/// finished run (from any thread), and returns the rows in point order (an
/// error: the first in point order, whatever the schedule). The study is
/// validated first.
///
/// # Errors
///
/// [`StudyError::Invalid`] (with no line) as [`Study::points`];
/// [`StudyError::Run`] naming the point whose run or Theorem 1 bound could
/// not be set up (a divergence is a row, not an error).
pub fn run_study(study: &Study, progress: &(dyn Fn() + Sync)) -> Result<Vec<Row>, StudyError> {
    let points = study
        .points()
        .map_err(|error| StudyError::Invalid { error, line: None })?;
    let bounds = bounds_of(&points)?;
    let kind = study.kind();
    let mut rows = points
        .par_iter()
        .zip(bounds.par_iter())
        .enumerate()
        .map(|(i, (p, b))| {
            let r = run_point(i, p, *b, kind).map_err(|error| StudyError::Run { index: i, error });
            progress();
            r
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<Vec<Row>, _>>()?;
    join_rows(study, &mut rows);
    Ok(rows)
}

/// Runs point `index` of `study` alone: the same row as row `index` of
/// [`run_study`], for a caller that spreads a study's points over processes or
/// machines (the Python binding's Dask example). A step-size study's observed
/// order joins successive rows: [`join_rows`] fills it once the rows are
/// together. An index past the last point is an error naming it.
///
/// # Errors
///
/// [`StudyError::Invalid`] for a study whose points cannot be drawn or an
/// index past the last point; [`StudyError::Run`] for a run that could not
/// be set up (a divergence is a row, not an error).
///
/// # Examples
///
/// The `step-size` study's first point is the ISMC at the coarsest step,
/// h = 1e-2, run against its own run at h/2, and it does not diverge; an
/// index past the last point is refused (the whole study: `cargo run
/// --release -- sweep --preset step-size`).
///
/// ```
/// use asv_fixed_time::studies::{run_study_point, Study, StudyError};
///
/// let study = Study::preset("step-size").unwrap();
/// let row = run_study_point(&study, 0).unwrap();
/// assert_eq!((row.law.as_str(), row.step), ("ismc-case1", 1e-2));
/// assert!(row.diverged_at.is_none());
/// let past = run_study_point(&study, 10_000);
/// assert!(matches!(past, Err(StudyError::Invalid { .. })));
/// ```
pub fn run_study_point(study: &Study, index: usize) -> Result<Row, StudyError> {
    let points = study
        .points()
        .map_err(|error| StudyError::Invalid { error, line: None })?;
    let Some(point) = points.get(index) else {
        return Err(StudyError::Invalid {
            error: ParameterError::new(
                "index",
                index as f64,
                Requirement::Derived {
                    rule: "must be below the study's number of points",
                    number: points.len() as f64,
                },
            ),
            line: None,
        });
    };
    let bound = bounds_of(std::slice::from_ref(point))?[0];
    run_point(index, point, bound, study.kind()).map_err(|error| StudyError::Run { index, error })
}

/// What joins rows run apart: for a `step-size` study, the observed order
/// between successive levels of one law (log₂ of the ratio of their
/// differences to the half step, in `extra[1]`); nothing for the others.
/// Idempotent: it reads only `extra[0]`; a row without those entries is
/// left as it is.
pub fn join_rows(study: &Study, rows: &mut [Row]) {
    study.kind().join(rows);
}

/// The mean observed order of one law in a `step-size` study: the mean of
/// its successive log₂ ratios over the levels whose differences lie above
/// `floor` (below it, rounding, not the method, sets the difference).
pub fn mean_observed_order(rows: &[Row], law: &str, floor: f64) -> Option<f64> {
    let orders: Vec<f64> = rows
        .windows(2)
        .filter(|w| w[0].law == law && w[1].law == law)
        .filter(|w| {
            w[1].extra
                .first()
                .copied()
                .flatten()
                .is_some_and(|d| d > floor)
        })
        .filter_map(|w| w[0].extra.get(1).copied().flatten())
        .collect();
    (!orders.is_empty()).then(|| orders.iter().sum::<f64>() / orders.len() as f64)
}
