//! The report as a computation: the runs, their certificates, the sweeps
//! and the judged claims of a [`Summary`], with no file written.

use std::collections::BTreeMap;

use rayon::prelude::*;

use super::claims::{fixed_time_claims, judge};
use super::error::ReportError;
use super::evidence::{certificates_of, fixed_time_evidence};
use super::experiments::{
    add_step_study, finer_traces, observer_variant, run_at_h_and_half, ReportOptions,
};
use super::observer_comparison::uniform_observer_study;
use super::schema::{
    derivations, CertificateSummary, Integration, RunOutcome, RunSummary, Summary, SUMMARY_SCHEMA,
};
use crate::analysis::verdict::Criteria;
use crate::scenario::Scenario;
use crate::sim::SimulationError;

/// What a report computes beside its runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Scope {
    /// The runs alone: their traces, measurements, bounds and step study,
    /// and the claims judged on them (`simulate`).
    Runs,
    /// Also the paper's further evidence (`reproduce`): the γ = 1.5
    /// observer variants (errata E8), the fixed-time sweeps over decades of
    /// initial error and the uniform-observer study beside the paper's.
    /// Its sweeps start from the runs given; the uniform-observer study
    /// compares the pairs of Section 5 runs it finds among them by name
    /// (none found: no study).
    Paper,
}

/// A computed report: each run's outcome (its scenario, trace and summary)
/// by name, and the whole summary.
#[derive(Debug, Clone)]
pub struct Report {
    /// The runs, by scenario name.
    pub runs: BTreeMap<String, RunOutcome>,
    /// What `summary.json` holds.
    pub summary: Summary,
}

/// The γ = 1.5 observer variants, the fixed-time sweeps and the
/// uniform-observer study of the report's runs (at h).
#[allow(clippy::type_complexity)]
fn variants_and_sweeps(
    certificates: &BTreeMap<String, crate::analysis::certificate::SettlingCertificate>,
    outcomes: &BTreeMap<String, RunOutcome>,
    progress: &mut dyn FnMut(&str),
) -> Result<
    (
        Vec<super::schema::ClaimEvidence>,
        Vec<super::schema::ObserverVariant>,
        Option<super::schema::BeyondThePaper>,
    ),
    ReportError,
> {
    let mut variants = Vec::new();
    for outcome in outcomes
        .values()
        .filter(|o| o.scenario.law.paper_observer().is_some())
    {
        progress(&format!(
            "{}: gamma = 1.5 observer variant",
            outcome.scenario.name
        ));
        variants.push(
            observer_variant(&outcome.scenario).map_err(|error| ReportError::Run {
                run: format!("{} (gamma = 1.5)", outcome.scenario.name),
                error,
            })?,
        );
    }
    let evidence = fixed_time_evidence(certificates, outcomes, progress).map_err(|error| {
        ReportError::Run {
            run: "fixed-time sweeps".into(),
            error,
        }
    })?;
    let beyond = uniform_observer_study(outcomes, progress).map_err(|error| ReportError::Run {
        run: "uniform-observer sweeps".into(),
        error,
    })?;
    Ok((evidence, variants, beyond))
}

/// Runs `scenarios` (at h and h/2 in parallel, the observer runs' finer
/// step levels of `options`), computes their Lemma 1 certificates and, with
/// [`Scope::Paper`], the variants and sweeps beside them, and judges the
/// claims: the whole [`Summary`] and each run's trace, without writing a file
/// (`reproduce` and `simulate` write them). `progress` is
/// told of each phase.
///
/// # Errors
///
/// [`ReportError::NoScenarios`] for an empty `scenarios`,
/// [`ReportError::Run`] naming the run or the phase that failed (a
/// parameter outside its domain, a divergence), and
/// [`ReportError::Derivations`] if the committed derivation table does not
/// parse.
///
/// # Examples
///
/// ```
/// use asv_fixed_time::report::{self, ReportOptions, Scope};
/// use asv_fixed_time::scenario::Scenario;
/// use asv_fixed_time::sim::SimConfig;
///
/// let mut scenario = Scenario::preset("ismc-case1").unwrap();
/// scenario.sim = SimConfig { horizon: 5.0, ..scenario.sim };
/// let options = ReportOptions::with_step_levels(3).unwrap(); // h, h/2, h/4
/// let report = report::run(&[scenario], Scope::Runs, &options, &mut |_| {}).unwrap();
/// assert_eq!(report.summary.runs.len(), 1);
/// assert!(report.runs["ismc-case1"].trace.samples.len() > 1);
/// ```
pub fn run(
    scenarios: &[Scenario],
    scope: Scope,
    options: &ReportOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<Report, ReportError> {
    if scenarios.is_empty() {
        return Err(ReportError::NoScenarios);
    }
    progress(&format!(
        "Lemma 1 certificates, then {} runs at h and h/2 in parallel",
        scenarios.len()
    ));
    let certificates = certificates_of(scenarios).map_err(|error| ReportError::Run {
        run: "Lemma 1 certificates".into(),
        error,
    })?;
    let run_error = |sc: &Scenario, error| ReportError::Run {
        run: sc.name.clone(),
        error,
    };
    let coarse: Vec<Result<_, ReportError>> = scenarios
        .par_iter()
        .map(|sc| run_at_h_and_half(sc, &certificates).map_err(|e| run_error(sc, e)))
        .collect();
    let mut outcomes = BTreeMap::new();
    let mut starts = Vec::new();
    for (sc, run) in scenarios.iter().zip(coarse) {
        let (outcome, start) = run?;
        outcomes.insert(sc.name.clone(), outcome);
        starts.push(start);
    }
    // The observer runs' step levels h/4 … go on as rayon tasks beside the
    // variants and sweeps, which need only the runs at h (the traces and
    // measurements above); every task is deterministic and its result is
    // collected in order, so the overlap changes no number.
    let mut finer: Vec<Option<Result<Vec<crate::sim::Trace>, SimulationError>>> =
        scenarios.iter().map(|_| None).collect();
    let mut sweeps = Ok((Vec::new(), Vec::new(), None));
    let observer_runs = starts.iter().filter(|s| s.has_observer()).count();
    let levels = format!(
        "{observer_runs} observer runs' step levels h/4 … h/{}",
        1 << (options.step_levels() - 1)
    );
    let sweeping = scope == Scope::Paper;
    if observer_runs > 0 {
        // With the sweeps, the phases below run beside these levels, and
        // their times include them (--timings).
        progress(&if sweeping {
            format!("{levels}, beside the variants and sweeps")
        } else {
            levels.clone()
        });
    }
    rayon::in_place_scope(|s| {
        for (slot, sc) in finer.iter_mut().zip(scenarios) {
            s.spawn(move |_| *slot = Some(finer_traces(sc, options)));
        }
        if sweeping {
            sweeps = variants_and_sweeps(&certificates, &outcomes, progress);
            if observer_runs > 0 {
                progress(&format!("{levels}: the last of them"));
            }
        }
    });
    let (fixed_time, observer_variants, beyond) = sweeps?;
    for ((sc, start), traces) in scenarios.iter().zip(starts).zip(finer) {
        // Cannot fail: the scope above ends only after every task it spawned,
        // one per scenario, has filled its slot; and `outcomes` was filled
        // from the same scenarios.
        let traces = traces
            .expect("every scenario's task ran in the scope")
            .map_err(|e| run_error(sc, e))?;
        let outcome = outcomes
            .get_mut(&sc.name)
            .expect("every scenario has an outcome");
        add_step_study(outcome, start, &traces);
    }
    let runs: BTreeMap<String, RunSummary> = outcomes
        .iter()
        .map(|(k, v)| (k.clone(), v.summary.clone()))
        .collect();
    let summary = Summary {
        schema: SUMMARY_SCHEMA,
        integration: Integration::of(&scenarios[0].sim),
        lemma1: certificates
            .iter()
            .map(|(k, c)| (k.clone(), CertificateSummary::from(c)))
            .collect(),
        claims: [
            judge(&runs, &Criteria::REPORT),
            fixed_time_claims(&fixed_time),
        ]
        .concat(),
        criteria: Criteria::REPORT,
        runs,
        fixed_time,
        observer_variants,
        beyond,
        derivations: derivations().map_err(ReportError::Derivations)?,
    };
    Ok(Report {
        runs: outcomes,
        summary,
    })
}
