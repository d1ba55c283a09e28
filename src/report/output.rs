//! The `reproduce` and `simulate` commands: [`super::run`] computes the
//! report, these write its traces, `summary.json`, `report.md` and figures.

use std::path::Path;

use super::compute::{run, Report, Scope};
use super::csv;
use super::error::ReportError;
use super::experiments::ReportOptions;
use super::markdown::markdown;
use super::observer_comparison::convergence_figure;
use super::paper_figures::{self, write_paper_figures, StyledTrace, FIRST};
use super::schema::Summary;
use crate::plot;
use crate::scenario::{Scenario, SECTION5_RUNS, UNIFORM_OBSERVER_RUNS};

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

/// Writes `report`'s traces (`out/traces/<run>.csv`), `summary.json` and
/// `report.md` into `out`.
fn write_report(out: &Path, report: &Report) -> Result<(), ReportError> {
    mkdir(&out.join("traces"))?;
    for (name, outcome) in &report.runs {
        let path = out.join("traces").join(format!("{name}.csv"));
        let text = csv::trace_csv(&outcome.trace, 1).map_err(|source| ReportError::Csv {
            path: path.clone(),
            source,
        })?;
        write(&path, &text)?;
    }
    // Serialising plain structs of numbers and strings cannot fail; NaN is
    // written as null by serde_json.
    let json = serde_json::to_string_pretty(&report.summary).map_err(|e| ReportError::Io {
        path: out.join("summary.json"),
        source: e.into(),
    })?;
    write(&out.join("summary.json"), &(json + "\n"))?;
    write(&out.join("report.md"), &markdown(&report.summary))
}

/// `reproduce`: the five Section 5 runs and the two uniform-observer runs
/// with the paper's further evidence ([`Scope::Paper`]), their traces, the
/// 17 figures and figure 18, `report.md` and `summary.json`, into `out`.
///
/// # Errors
///
/// As [`run`], and [`ReportError::Io`], [`ReportError::Csv`] or
/// [`ReportError::Figure`] naming the file that could not be written.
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
    let report = run(&scenarios, Scope::Paper, options, progress)?;
    write_report(out, &report)?;
    let Report {
        runs: outcomes,
        summary,
    } = report;
    progress("figures 1-17 (SVG and PNG)");
    let dir = out.join("figures");
    mkdir(&dir)?;
    write_paper_figures(&dir, &outcomes)?;
    if let Some(b) = &summary.beyond {
        progress("figure 18 (beyond the paper)");
        plot::write_figure(&dir, &convergence_figure(b))?;
    }
    progress("report.html");
    let mut written: Vec<u8> = (1..=17).collect();
    if summary.beyond.is_some() {
        written.push(18);
    }
    super::html::write_html(out, &summary, &outcomes, &written)?;
    Ok(summary)
}

/// `simulate`: one user scenario ([`Scope::Runs`]), its trace, figures,
/// `report.md` and `summary.json`, into `out`.
///
/// # Errors
///
/// As [`reproduce`].
pub fn simulate(
    scenario: &Scenario,
    out: &Path,
    options: &ReportOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<Summary, ReportError> {
    let report = run(
        std::slice::from_ref(scenario),
        Scope::Runs,
        options,
        progress,
    )?;
    write_report(out, &report)?;
    let Report {
        runs: outcomes,
        summary,
    } = report;
    let run = &outcomes[&scenario.name];
    let dir = out.join("figures");
    mkdir(&dir)?;
    let drawn = |n| StyledTrace {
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
    progress("report.html");
    let written: Vec<u8> = figs.iter().map(|f| f.number).collect();
    super::html::write_html(out, &summary, &outcomes, &written)?;
    Ok(summary)
}
