//! The experiments behind the report: each Section 5 run with its step
//! twins and bounds, the γ = 1.5 observer variants, the Lemma 1 certificate
//! and the decade sweeps of the fixed-time claims.

use std::collections::BTreeMap;

use rayon::prelude::*;

use super::measurement::{measure, AssumptionCheck, RunMetrics};
use super::schema::{
    ObserverVariant, RunBounds, RunOutcome, RunSummary, StepConvergence, StepHalving,
    CERTIFICATE_DIRECTIONS, CERTIFICATE_TOLERANCE,
};
use crate::bounds::{
    observer_time_bounds, reaching_time_bound, reaching_time_least_upper_bound,
    ObserverBoundUndefined,
};
use crate::certificate::{lemma1_settling_certificate, SettlingCertificate};
use crate::control::{EstimateKind, FixedTimeLaw, Lemma1Form, ObserverLaw};
use crate::error::ParameterError;
use crate::scenario::{Law, Scenario};
use crate::sim::{SimConfig, SimulationError, StepSeries, STEP_LEVELS};
use crate::studies::{
    closed_loop_growth, lemma1_growth, measured_reaching_time, observer_growth, reaching_growth,
    ClosedLoopSweep, ErrorKind, Growth, Lemma1Sweep, ObserverErrorSweep,
};
use crate::verdict::within;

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

/// κ of the observer bound after (30)/(38) for one run: |aᵢωᵢ| of the
/// disturbance model for the FTDO (Assumption 1), where the model gives it;
/// otherwise (the FTUO's Φ, Assumption 2) the measured sup rate.
fn observer_rate_bound(
    estimate: Option<EstimateKind>,
    model_bound: Option<nalgebra::Vector3<f64>>,
    measured: &AssumptionCheck,
) -> nalgebra::Vector3<f64> {
    match (estimate, model_bound) {
        (Some(EstimateKind::Disturbance), Some(k)) => k,
        _ => nalgebra::Vector3::from(measured.sup_rate),
    }
}

/// The error of an experiment that needs an observer run and got another.
fn not_an_observer_run(_name: &str) -> SimulationError {
    SimulationError::Parameter(ParameterError::rule(
        "observer",
        f64::NAN,
        "the run has no observer: the experiment needs FTDO-ISMC or FTUO-ISMC",
    ))
}

/// Runs the γ = 1.5 variant of an observer run and checks its observer times
/// against the bound after (30)/(38), defined there.
pub fn observer_variant(scenario: &Scenario) -> Result<ObserverVariant, SimulationError> {
    let mut sc = scenario.clone();
    let gamma = [1.5; 3];
    let gains = sc
        .observer
        .as_mut()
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

/// The fixed-time claims tested over decades of initial error, on the runs
/// of `outcomes` (their scenarios, not presets looked up by name); `progress`
/// is told of each sweep.
pub fn fixed_time_evidence(
    certificates: &BTreeMap<String, SettlingCertificate>,
    outcomes: &BTreeMap<String, RunOutcome>,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<Growth>, SimulationError> {
    let mut out = Vec::new();
    let tagged = |mut g: Growth, id: &str| {
        g.claim_id = id.into();
        g
    };
    // Out of sample: a direction between the certificate's grid directions
    // (kπ/24) and radii at half decades, out to 10^7.5, past the grid's 1e6.
    let angle = core::f64::consts::PI / 48.0;
    for cert in certificates.values() {
        let law = FixedTimeLaw::new(cert.gains)?;
        let rho = cert.gains.rho;
        progress(&format!(
            "Lemma 1 sweeps, rho = {rho}: corrected and printed (2), 10 half-decades"
        ));
        let sweep = Lemma1Sweep {
            angle,
            decades: (-2, 7),
            offset: 0.5,
            threshold: CERTIFICATE_TOLERANCE,
            horizon: 40.0,
            bound: Some(cert.bound),
        };
        let mut g = tagged(lemma1_growth(&law, &sweep)?, "laws-fixed-time");
        g.claim = format!("Lemma 1 (corrected (2)), rho = {rho}: x(0) = r(cos pi/48, sin pi/48), off the certificate grid");
        out.push(g);
        let printed = law.with_form(Lemma1Form::Printed);
        let sweep = Lemma1Sweep {
            horizon: 60.0,
            bound: None,
            ..sweep
        };
        let mut g = tagged(lemma1_growth(&printed, &sweep)?, "printed-lemma1");
        g.claim =
            format!("Lemma 1 as printed in (2) (no rho' terms), rho = {rho}: same initial states");
        out.push(g);
    }
    for name in ["ismc-case1", "ftuo-ismc"] {
        if let Some(r) = outcomes.get(name) {
            let mut g = tagged(
                reaching_growth(&r.scenario.reaching, -6, 6, r.summary.bounds.reaching),
                "laws-fixed-time",
            );
            g.claim = format!("reaching law (25) with the gains of {name}: s(0) = r, against T0");
            out.push(g);
        }
    }
    // RK4 with the error-scaled step throughout, the ISMC too. With the
    // adaptive descent its position decades took 22 000–77 000 accepted
    // Dormand–Prince steps before the hand-over from r = 0.1 on (the error
    // control stalls on the fractional powers wherever a component crosses
    // 0, at any error size), against 6 400–62 700 RK4 steps for the whole
    // run without it, with the same settling times (measured on the
    // report's decades, 2026-12-15); the sweep took 0.41 s instead of 0.11 s.
    for (name, sweep) in [
        (
            "ismc-case1",
            ClosedLoopSweep {
                kind: ErrorKind::Position,
                decades: (-2, 4),
                threshold: CERTIFICATE_TOLERANCE,
                horizon: 30.0,
                step: 1e-3,
                adaptive_descent: false,
                bound: None,
            },
        ),
        (
            "ismc-case1",
            ClosedLoopSweep {
                kind: ErrorKind::Velocity,
                decades: (-2, 4),
                threshold: CERTIFICATE_TOLERANCE,
                horizon: 30.0,
                step: 1e-3,
                adaptive_descent: false,
                bound: None,
            },
        ),
        (
            "ftdo-ismc",
            ClosedLoopSweep {
                kind: ErrorKind::Position,
                decades: (-2, 4),
                threshold: 1e-2,
                horizon: 20.0,
                step: 1e-4,
                adaptive_descent: false,
                bound: None,
            },
        ),
    ] {
        let Some(r) = outcomes.get(name) else {
            continue;
        };
        progress(&format!(
            "closed-loop sweep of {name}: {:?} errors 1e-2..1e4",
            sweep.kind
        ));
        // Judged against the run's total bound: T_f1 for the ISMC; for the
        // FTDO-ISMC it is undefined (γ ≤ 1) and the sweep is judged by its growth.
        let sweep = ClosedLoopSweep {
            bound: r.summary.bounds.total,
            ..sweep
        };
        let built = r.scenario.build()?;
        out.push(tagged(
            closed_loop_growth(name, &built.closed_loop(), &r.scenario.initial, &sweep)?,
            "laws-fixed-time",
        ));
    }
    // The observer error dynamics (30)/(38): chi_1(0) is the initial estimation error.
    // (FTUO axis 1: on axes 2 and 3 the measured sup|Φ̇| exceeds β, Assumption 2 fails.)
    for (run, axis) in [("ftdo-ismc", 0usize), ("ftdo-ismc", 1), ("ftuo-ismc", 0)] {
        let Some(r) = outcomes.get(run) else { continue };
        let sc = &r.scenario;
        let (Some(g), Some(a)) = (sc.observer, r.summary.metrics.assumption.as_ref()) else {
            return Err(not_an_observer_run(run));
        };
        let omega = match sc.disturbance {
            crate::scenario::DisturbanceSpec::Sinusoidal {
                angular_frequency, ..
            } => angular_frequency[axis],
            crate::scenario::DisturbanceSpec::None => 0.0,
        };
        progress(&format!("observer error sweeps, {run} axis {}", axis + 1));
        for gamma in [g.gamma[axis], 1.5] {
            let mut gains = g;
            gains.gamma[axis] = gamma;
            let sweep = ObserverErrorSweep {
                observer: ObserverLaw::Paper(gains),
                axis,
                kappa: a.sup_rate[axis],
                omega,
                decades: (0, 4),
                threshold: 0.2,
                step: 1e-4,
                bound: None,
            };
            let mut e = tagged(observer_growth(&sweep)?, "observers-fixed-time");
            e.claim = format!("{run} observer error, axis {}: {}", axis + 1, e.claim);
            out.push(e);
        }
    }
    Ok(out)
}

/// The key of a run's Lemma 1 certificate in the report: ϱ alone for the
/// paper's k = 5 gains, ϱ and the gains otherwise.
pub fn certificate_key(gains: &crate::control::FixedTimeGains) -> String {
    if *gains == crate::control::FixedTimeGains::uniform(gains.rho, 5.0) {
        format!("{}", gains.rho)
    } else {
        format!("{} {:?}", gains.rho, gains)
    }
}

/// The Lemma 1 certificates of `scenarios`, one per distinct key, computed in
/// parallel.
pub fn certificates_of(
    scenarios: &[Scenario],
) -> Result<BTreeMap<String, SettlingCertificate>, SimulationError> {
    let mut laws = BTreeMap::new();
    for sc in scenarios {
        laws.entry(certificate_key(&sc.fixed_time))
            .or_insert(sc.fixed_time);
    }
    laws.into_par_iter()
        .map(|(key, gains)| Ok((key, certificate(&FixedTimeLaw::new(gains)?)?)))
        .collect::<Vec<Result<_, SimulationError>>>()
        .into_iter()
        .collect()
}

fn missing_certificate(_key: &str) -> SimulationError {
    SimulationError::Parameter(ParameterError::rule(
        "fixed_time",
        f64::NAN,
        "no Lemma 1 certificate was computed for these gains (certificates_of)",
    ))
}

/// The Lemma 1 t_f certificate for `law` on the report's grid.
pub fn certificate(law: &FixedTimeLaw) -> Result<SettlingCertificate, SimulationError> {
    lemma1_settling_certificate(
        law,
        CERTIFICATE_DIRECTIONS,
        -3,
        6,
        CERTIFICATE_TOLERANCE,
        20.0,
    )
}

fn section(name: &str) -> &'static str {
    match name {
        "ismc-case1" | "ismc-case2" => "5.1",
        "ismc-disturbed" | "ftdo-ismc" => "5.2",
        "ftuo-ismc" => "5.3",
        _ => "user scenario",
    }
}

/// Runs one scenario, its step-halving twin and, for an observer law, the
/// further halvings to h/2^(levels − 1) of `options`, and measures it.
pub fn run_scenario(
    scenario: &Scenario,
    certificates: &BTreeMap<String, SettlingCertificate>,
    options: &ReportOptions,
) -> Result<RunOutcome, SimulationError> {
    // The run at h and its twin at h/2, then (for an observer law) h/4 …,
    // each level an independent run (rayon; each is deterministic, so the
    // thread count changes no number).
    let (mut outcome, start) = run_at_h_and_half(scenario, certificates)?;
    let finer = finer_traces(scenario, options)?;
    add_step_study(&mut outcome, start, &finer);
    Ok(outcome)
}

/// The settings of step level k of a run: its step h/2^k, the rest as given.
fn at_level(sim: &SimConfig, k: usize) -> SimConfig {
    SimConfig {
        step: sim.step / 2f64.powi(k as i32),
        ..*sim
    }
}

/// What a step study keeps of a run at h and h/2 ([`run_at_h_and_half`])
/// for [`add_step_study`].
#[derive(Debug, Clone)]
pub struct StepStudyStart {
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
pub fn finer_traces(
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
pub fn add_step_study(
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
/// [`run_scenario`] but the step study at h/4 … ([`add_step_study`]).
pub fn run_at_h_and_half(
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
    let (total, total_undefined) = if scenario.law == Law::Ismc && disturbed {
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
        law: scenario.law,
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
