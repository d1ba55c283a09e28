//! The experiments behind the report: each Section 5 run with its step
//! twins and bounds, and the γ = 1.5 observer variants (the certificate and
//! the decade sweeps are [`super::evidence`]).

use std::collections::BTreeMap;

use rayon::prelude::*;

use super::schema::{
    ObserverVariant, RunBounds, RunOutcome, RunSummary, StepConvergence, StepHalving,
};
use crate::analysis::bounds::{
    observer_time_bounds, reaching_time_bound, reaching_time_least_upper_bound,
    ObserverBoundUndefined,
};
use crate::analysis::certificate::SettlingCertificate;
use crate::analysis::metrics::{measure, RunMetrics};
use crate::analysis::verdict::within;
use crate::control::ObserverLaw;
use crate::decades::measured_reaching_time;
use crate::error::ParameterError;
use crate::scalar::math;
use crate::scenario::{LawSpec, Preset, Scenario};
use crate::sim::{SimConfig, SimulationError, StepSeries, STEP_LEVELS};

use super::evidence::{
    certificate_key, missing_certificate, not_an_observer_run, observer_rate_bound,
};

/// What `reproduce` and `simulate` compute beyond the runs themselves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReportOptions {
    step_levels: usize,
}

impl Default for ReportOptions {
    /// h … h/16 ([`STEP_LEVELS`]): the report's own evidence.
    fn default() -> Self {
        Self {
            step_levels: STEP_LEVELS,
        }
    }
}

impl ReportOptions {
    /// The fewest step levels of an observer run's step study: three give
    /// one observed order (h, h/2, h/4).
    pub const MIN_STEP_LEVELS: usize = 3;
    /// The most: h/64, 3.2 million steps of a 50 s run at h = 1 ms.
    pub const MAX_STEP_LEVELS: usize = 7;

    /// The observer runs' step study at h, h/2, …, h/2^(levels − 1); a count
    /// outside [`Self::MIN_STEP_LEVELS`]…[`Self::MAX_STEP_LEVELS`] is a
    /// parameter error naming `step_levels`.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming `step_levels` if `levels` is outside 3 ..= 7.
    pub fn with_step_levels(levels: usize) -> Result<Self, ParameterError> {
        if !(Self::MIN_STEP_LEVELS..=Self::MAX_STEP_LEVELS).contains(&levels) {
            return Err(ParameterError::rule(
                "step_levels",
                levels as f64,
                "must be 3 to 7 (h, h/2, h/4 at least; h/64 at most)",
            ));
        }
        Ok(Self {
            step_levels: levels,
        })
    }

    /// The number of step levels of an observer run.
    pub fn step_levels(&self) -> usize {
        self.step_levels
    }
}

/// Runs the γ = 1.5 variant of an observer run and checks its observer times
/// against the bound after (30)/(38), defined there.
pub(crate) fn observer_variant(scenario: &Scenario) -> Result<ObserverVariant, SimulationError> {
    let mut sc = scenario.clone();
    let gamma = [1.5; 3];
    let gains = sc
        .law
        .paper_observer_mut()
        .ok_or_else(|| not_an_observer_run(&scenario.name))?;
    gains.gamma = gamma;
    let gains = *gains;
    let built = sc.build()?;
    let trace = built.closed_loop().run(&sc.initial, &sc.sim)?;
    let m = measure(&trace, Some(gains.beta));
    let (Some(assumption), Some(observer)) = (m.assumption.as_ref(), m.observer.as_ref()) else {
        return Err(not_an_observer_run(&scenario.name));
    };
    let kappa = observer_rate_bound(
        trace.estimate_kind,
        built.disturbance.rate_bound(),
        assumption,
    );
    let b = observer_time_bounds(&gains, &kappa);
    let bound: [Result<f64, String>; 3] =
        core::array::from_fn(|i| b[i].clone().map_err(|e| e.to_string()));
    let measured = observer.convergence_time;
    let verdict = core::array::from_fn(|i| within(measured[i], bound[i].as_ref().ok().copied()));
    Ok(ObserverVariant {
        run: scenario.name.clone(),
        gamma,
        bound,
        measured,
        verdict,
    })
}

/// The paper's section of a run, by its name (a user's scenario has none;
/// the uniform-observer reruns are beyond the paper).
pub(super) fn section(name: &str) -> &'static str {
    match Preset::from_name(name) {
        Some(Preset::IsmcCase1 | Preset::IsmcCase2) => "5.1",
        Some(Preset::IsmcDisturbed | Preset::FtdoIsmc) => "5.2",
        Some(Preset::FtuoIsmc) => "5.3",
        Some(Preset::FtdoIsmcUniform | Preset::FtuoIsmcUniform) | None => "user scenario",
    }
}

/// The settings of step level k of a run: its step h/2^k, the rest as given.
pub(super) fn at_level(sim: &SimConfig, k: usize) -> SimConfig {
    SimConfig {
        step: sim.step / math::powi(2f64, k as i32),
        ..*sim
    }
}

/// What a step study keeps of a run at h and h/2 ([`run_at_h_and_half`])
/// for [`add_step_study`].
#[derive(Debug, Clone)]
pub(crate) struct StepStudyStart {
    /// The h/2 twin's measurements, the study's second level.
    half_step: RunMetrics,
    /// The observer's switching gain β, for an observer law.
    beta: Option<[f64; 3]>,
}

impl StepStudyStart {
    /// Whether the run has an observer, and so a step study beyond h/2.
    pub fn has_observer(&self) -> bool {
        self.beta.is_some()
    }
}

/// The traces of `scenario` at h/4 … h/2^(levels − 1) for an observer law
/// (the step study's levels beyond h and h/2), none otherwise; independent
/// runs, in parallel.
pub(crate) fn finer_traces(
    scenario: &Scenario,
    options: &ReportOptions,
) -> Result<Vec<crate::sim::Trace>, SimulationError> {
    let built = scenario.build()?;
    if built.controller.observer().is_none() {
        return Ok(Vec::new());
    }
    (2..options.step_levels())
        .collect::<Vec<usize>>()
        .par_iter()
        .map(|&k| {
            built
                .closed_loop()
                .run(&scenario.initial, &at_level(&scenario.sim, k))
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect()
}

/// Completes `outcome` with its step study from the traces at h/4 …
/// (`finer`, in order; nothing for a law without an observer).
pub(crate) fn add_step_study(
    outcome: &mut RunOutcome,
    start: StepStudyStart,
    finer: &[crate::sim::Trace],
) {
    let StepStudyStart { half_step, beta } = start;
    let Some(beta) = beta else {
        return;
    };
    let trace = &outcome.trace;
    // h/4 … beyond the two runs above: the sup rate and the band carry the
    // step-level switching, and three levels were shown not to be in the
    // asymptotic range (five are the default).
    let mut by_step = vec![outcome.summary.metrics.clone(), half_step];
    by_step.extend(finer.iter().map(|t| measure(t, Some(beta))));
    let steps: Vec<f64> = (0..by_step.len())
        .map(|k| at_level(&outcome.scenario.sim, k).step)
        .collect();
    let series = |pick: &dyn Fn(&RunMetrics) -> Option<[f64; 3]>| -> Option<[StepSeries; 3]> {
        let v: Vec<[f64; 3]> = by_step.iter().map(pick).collect::<Option<_>>()?;
        Some(core::array::from_fn(|i| {
            StepSeries::from_halvings(&v.iter().map(|x| x[i]).collect::<Vec<_>>())
        }))
    };
    let first = &trace.samples[0];
    let initial_rate = match trace.estimate_kind {
        Some(crate::control::EstimateKind::LumpedDisturbance) => first.lumped_disturbance_rate,
        _ => first.disturbance_rate,
    };
    outcome.summary.step_convergence = match (
        series(&|m| m.observer.as_ref().map(|o| o.band)),
        series(&|m| m.assumption.as_ref().map(|a| a.sup_rate)),
    ) {
        (Some(band), Some(sup_rate)) => Some(StepConvergence {
            steps,
            band,
            sup_rate,
            initial_rate: initial_rate.map(f64::abs).into(),
        }),
        _ => None,
    };
}

/// Runs one scenario at h and h/2 and measures and bounds it: everything of
/// a run's outcome but the step study at h/4 … ([`add_step_study`]), which
/// the report's `run` adds when the finer levels are done.
pub(crate) fn run_at_h_and_half(
    scenario: &Scenario,
    certificates: &BTreeMap<String, SettlingCertificate>,
) -> Result<(RunOutcome, StepStudyStart), SimulationError> {
    let built = scenario.build()?;
    let controller = built.controller.as_ref();
    let beta = controller.observer().map(|o| o.law().switching_gain());
    let configs: Vec<SimConfig> = (0..2).map(|k| at_level(&scenario.sim, k)).collect();
    let mut runs: Vec<crate::sim::Trace> = configs
        .par_iter()
        .map(|c| built.closed_loop().run(&scenario.initial, c))
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<_, _>>()?;
    // Cannot fail: `configs` holds two settings, and an error of either
    // run returned above.
    let fine = runs.pop().expect("two runs");
    let trace = runs.pop().expect("two runs");
    let (mut ds, mut dt) = (0.0_f64, 0.0_f64);
    for (p, q) in trace.samples.iter().zip(&fine.samples) {
        ds = ds.max((p.eta - q.eta).amax()).max((p.nu - q.nu).amax());
        dt = dt.max((p.tau - q.tau).amax());
    }
    let metrics = measure(&trace, beta);
    let half_step = measure(&fine, beta);
    let reaching = reaching_time_bound(controller.reaching_law().gains());
    let key = certificate_key(&scenario.fixed_time);
    let cert = certificates
        .get(&key)
        .ok_or_else(|| missing_certificate(&key))?;
    let (observer, observer_undefined, observer_total) = match (
        controller.observer(),
        &metrics.assumption,
    ) {
        (Some(o), Some(a)) => {
            let kappa = observer_rate_bound(trace.estimate_kind, built.disturbance.rate_bound(), a);
            let b = match o.law() {
                ObserverLaw::Paper(g) => observer_time_bounds(g, &kappa),
                ObserverLaw::Uniform(_) => core::array::from_fn(|_| {
                    Err(ObserverBoundUndefined::NotAvailable(
                            "no bound: the uniform observer's reference bound is not reproduced here (docs/uniform_observer.md)",
                        ))
                }),
            };
            let values: [Option<f64>; 3] = core::array::from_fn(|i| b[i].as_ref().ok().copied());
            let why: [Option<String>; 3] =
                core::array::from_fn(|i| b[i].as_ref().err().map(|e| e.to_string()));
            let total = values
                .iter()
                .copied()
                .collect::<Option<Vec<f64>>>()
                .map(|v| v.into_iter().fold(0.0, f64::max));
            (Some(values), Some(why), total)
        }
        _ => (None, None, Some(0.0)),
    };
    let disturbed = scenario.disturbance != crate::scenario::DisturbanceSpec::None;
    let (total, total_undefined) = if scenario.law == LawSpec::Ismc && disturbed {
        (
            None,
            Some("Theorem 1 assumes d = 0: no bound for the ISMC under a disturbance".to_string()),
        )
    } else if observer_total.is_none() {
        (
            None,
            Some("an observer bound after (30)/(38) is undefined on some axis".to_string()),
        )
    } else {
        (observer_total.map(|t| t + reaching + cert.bound), None)
    };
    let reaching_gains = controller.reaching_law().gains();
    let bounds = RunBounds {
        reaching,
        reaching_least_upper_bound: reaching_time_least_upper_bound(reaching_gains),
        reaching_measured_supremum: measured_reaching_time(reaching_gains, 1e6)?,
        lemma1: cert.bound,
        observer,
        observer_undefined,
        total,
        total_undefined,
    };
    let summary = RunSummary {
        law: scenario.law.kind(),
        section: section(&scenario.name).into(),
        metrics,
        bounds,
        step_halving: StepHalving {
            step: scenario.sim.step,
            max_state_difference: ds,
            max_input_difference: dt,
        },
        step_convergence: None,
        warnings: controller
            .warnings()
            .iter()
            .map(|w| w.to_string())
            .collect(),
    };
    Ok((
        RunOutcome {
            scenario: scenario.clone(),
            trace,
            summary,
        },
        StepStudyStart { half_step, beta },
    ))
}
