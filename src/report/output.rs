//! Orchestration and output: the `reproduce` and `simulate` commands run the
//! experiments, judge the claims and write traces, figures, `report.md` and
//! `summary.json`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::beyond::{convergence_figure, uniform_observer_study};
use super::claims::{fixed_time_claims, judge, FIXED_TIME_CLAIMS};
use super::csv;
use super::evidence::{certificates_of, fixed_time_evidence};
use super::experiments::{
    add_step_study, finer_traces, observer_variant, run_at_h_and_half, ReportOptions,
};
use super::markdown::markdown;
use super::paper_figures::{self, write_paper_figures, Drawn, FIRST};
use super::schema::{
    derivations, CertificateSummary, Integration, RunOutcome, RunSummary, Summary,
};
use crate::analysis::verdict::Criteria;
use crate::plot::{self, FigureError};
use crate::scenario::{Scenario, SECTION5_RUNS, UNIFORM_OBSERVER_RUNS};
use crate::sim::SimulationError;
use rayon::prelude::*;

/// Errors of the report commands.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A run failed.
    #[error("run {run}")]
    Run {
        /// Run name.
        run: String,
        /// The failure.
        #[source]
        error: SimulationError,
    },
    /// Writing a file or directory failed.
    #[error("writing {}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        #[source]
        source: std::io::Error,
    },
    /// A trace could not be written as CSV.
    #[error("writing the trace {}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        #[source]
        source: ::csv::Error,
    },
    /// A figure could not be drawn.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// The committed derivation table does not parse.
    #[error("verification/derivations.json")]
    Derivations(#[source] serde_json::Error),
    /// A run the report needs is not a preset.
    #[error("no Section 5 preset named {0}")]
    MissingPreset(String),
    /// A sweep names no claim of the report (its evidence would be dropped).
    #[error("sweep `{0}` is evidence for no fixed-time claim")]
    UntaggedEvidence(String),
}

fn write(path: &Path, text: &str) -> Result<(), ReportError> {
    std::fs::write(path, text).map_err(|source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn mkdir(path: &Path) -> Result<(), ReportError> {
    std::fs::create_dir_all(path).map_err(|source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    })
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
        Vec<crate::growth::Growth>,
        Vec<super::schema::ObserverVariant>,
        Option<super::schema::BeyondThePaper>,
    ),
    ReportError,
> {
    let mut variants = Vec::new();
    for outcome in outcomes.values().filter(|o| o.scenario.observer.is_some()) {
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
    if let Some(g) = evidence
        .iter()
        .find(|g| !FIXED_TIME_CLAIMS.iter().any(|(id, _, _)| *id == g.claim_id))
    {
        return Err(ReportError::UntaggedEvidence(g.claim.clone()));
    }
    let beyond = uniform_observer_study(outcomes, progress).map_err(|error| ReportError::Run {
        run: "uniform-observer sweeps".into(),
        error,
    })?;
    Ok((evidence, variants, beyond))
}

/// Runs `scenarios`, writes traces, summary and report into `out`, and returns
/// the outcomes. `progress` is told of each step.
pub fn run_all(
    scenarios: &[Scenario],
    out: &Path,
    options: &ReportOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<(BTreeMap<String, RunOutcome>, Summary), ReportError> {
    mkdir(&out.join("traces"))?;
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
        let path = out.join("traces").join(format!("{}.csv", sc.name));
        let text = csv::trace_csv(&outcome.trace, 1).map_err(|source| ReportError::Csv {
            path: path.clone(),
            source,
        })?;
        write(&path, &text)?;
        outcomes.insert(sc.name.clone(), outcome);
        starts.push(start);
    }
    let paper = scenarios
        .iter()
        .all(|s| Scenario::preset(&s.name).as_ref() == Some(s));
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
    let sweeping = paper && scenarios.len() > 1;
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
        schema: 3,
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
    // Serialising plain structs of numbers and strings cannot fail; NaN is
    // written as null by serde_json.
    let json = serde_json::to_string_pretty(&summary).map_err(|e| ReportError::Io {
        path: out.join("summary.json"),
        source: e.into(),
    })?;
    write(&out.join("summary.json"), &(json + "\n"))?;
    write(&out.join("report.md"), &markdown(&summary))?;
    Ok((outcomes, summary))
}

/// `reproduce`: the five Section 5 runs, their 17 figures, report and summary.
pub fn reproduce(
    out: &Path,
    options: &ReportOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<Summary, ReportError> {
    let scenarios: Vec<Scenario> = SECTION5_RUNS
        .iter()
        .chain(&UNIFORM_OBSERVER_RUNS)
        .map(|n| Scenario::preset(n).ok_or_else(|| ReportError::MissingPreset(n.to_string())))
        .collect::<Result<_, _>>()?;
    let (outcomes, summary) = run_all(&scenarios, out, options, progress)?;
    progress("figures 1-17 (SVG and PNG)");
    let dir = out.join("figures");
    mkdir(&dir)?;
    write_paper_figures(&dir, &outcomes)?;
    if let Some(b) = &summary.beyond {
        progress("figure 18 (beyond the paper)");
        plot::write_figure(&dir, &convergence_figure(b))?;
    }
    Ok(summary)
}

/// `simulate`: one user scenario, its trace, figures, report and summary.
pub fn simulate(
    scenario: &Scenario,
    out: &Path,
    options: &ReportOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<Summary, ReportError> {
    let (outcomes, summary) = run_all(std::slice::from_ref(scenario), out, options, progress)?;
    let run = &outcomes[&scenario.name];
    let dir = out.join("figures");
    mkdir(&dir)?;
    let drawn = |n| Drawn {
        trace: &run.trace,
        name: n,
        color: FIRST,
    };
    let bounds: Vec<(f64, String)> = run
        .summary
        .bounds
        .total
        .map(|t| vec![(t, paper_figures::total_bound_label(&run.summary.bounds, t))])
        .unwrap_or_default();
    let mut figs = vec![
        paper_figures::planar(
            1,
            "Planar trajectory tracking",
            &[drawn(scenario.name.as_str())],
        ),
        paper_figures::position(2, "Position tracking", &[drawn(scenario.name.as_str())]),
        paper_figures::velocity(3, "Velocity tracking", &[drawn(scenario.name.as_str())]),
        paper_figures::position_errors(
            4,
            "Position tracking errors",
            &[drawn(scenario.name.as_str())],
            &bounds,
            (0.0, scenario.sim.horizon),
        ),
        paper_figures::velocity_errors(
            5,
            "Velocity tracking errors",
            &[drawn(scenario.name.as_str())],
            &bounds,
            (0.0, scenario.sim.horizon),
        ),
        paper_figures::input(
            6,
            "Control input",
            &drawn(scenario.name.as_str()),
            (0.0, scenario.sim.horizon),
        ),
    ];
    if run.trace.estimate_kind.is_some() {
        let symbol =
            if run.trace.estimate_kind == Some(crate::control::EstimateKind::LumpedDisturbance) {
                "Φ"
            } else {
                "d"
            };
        figs.push(paper_figures::estimate(
            7,
            "Estimated disturbance",
            &drawn(scenario.name.as_str()),
            symbol,
            &[],
        ));
    }
    progress("figures (SVG and PNG)");
    for f in &figs {
        plot::write_figure(&dir, f)?;
    }
    Ok(summary)
}
