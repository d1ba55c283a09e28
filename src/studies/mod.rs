//! The sweep engine: the studies the paper did not run, as many closed-loop
//! runs in parallel, one CSV row per run and one figure per study.
//!
//! | study | what varies | the question |
//! |---|---|---|
//! | `fixed-time` | initial position error 10^k m, random direction and heading | Theorem 1's fixed time: does the ISMC's settling time plateau below T₀ + T_f of Lemma 1 while the finite-time (k'' = 0) and exponential (linear) laws of the same surface grow? |
//! | `initial-conditions` | η(0) − η_d(0), ν(0), ν_d(0) in a box, φ_d(0) | cases 1 and 2 of Section 5 generalised: the distribution of settling times of each law |
//! | `model-error` | the plant's inertia and damping, scaled by random factors in ±spread | the title's model uncertainty: where FTDO-ISMC and FTUO-ISMC still track, where they diverge |
//! | `sampling-and-limits` | sampling rate 10 … 1000 Hz, per-axis thrust limits | what a real loop does to each law: settling, peak demand, chattering |
//! | `computational-delay` (a `sampling-and-limits` file) | sampling rate 20 … 200 Hz, one period of delay or none | what a Jacobi master's delay costs: settling, band, the rate where tracking is lost |
//! | `step-size` | the RK4 step h = h₀/2^k | the observed order of the closed loop (mean log₂ ratio of successive differences), with and without the sign() observers |
//!
//! A study is a TOML file (or a preset, [`Study::preset`]); parsing refuses
//! an unknown key or a value outside its domain with its line. The points of
//! a study are drawn from a ChaCha8 stream seeded by the file, in order,
//! before any run; the runs go in parallel (rayon) and are collected in
//! order, so the CSV is the same for a seed whatever the thread count (the
//! test `studies::same_seed_same_csv_on_one_and_two_threads` pins it).
//!
//! A continuous-time run is the fixed-step RK4 closed loop of [`crate::sim`]
//! at h = 0.01/⌈0.01/min(h₀, 0.2/r)⌉ for an initial error of size r (h₀ the
//! preset's 1 ms): the stiffness of the ϱ' terms grows with the error and
//! RK4 at 1 ms leaves its stability region from r ≈ 1e2 on (measured in
//! [`crate::decades::closed_loop_growth`]). A sampled run is
//! [`crate::sim::run_sampled`] (plant RK4 at ≤ 1 ms inside each period).

mod csv;
mod figure;
mod kinds;
#[cfg(feature = "plot")]
mod page;
mod points;
mod row;
mod run;
mod spec;

pub use csv::rows_csv;
pub use figure::study_figure;
pub use kinds::{
    FixedTimeStudy, InitialConditionsStudy, ModelErrorStudy, SamplingAndLimitsStudy, StepSizeStudy,
};
pub use points::{Point, RunMode};
pub use row::{Integrator, Row};
pub use run::{join_rows, mean_observed_order, run_study, run_study_point};

use serde::{Deserialize, Serialize};

use crate::error::ParameterError;
#[cfg(feature = "plot")]
use crate::plot::write_figure;
use crate::plot::FigureError;
use crate::scenario::Preset;
use crate::sim::SimulationError;

/// The most RK4 steps one run of a study may take (2e7: about 0.5 GB of
/// recorded τ and 30 s of one core).
pub const MAX_STEPS_PER_RUN: f64 = 2e7;

/// Settling levels reported per run, on max(‖η_e‖∞, ‖σ_e‖∞) sampled every 10 ms.
pub const LEVELS: [f64; 3] = [1e-1, 1e-2, 1e-3];

/// A study file: its kind (the `study` tag) and that kind's fields. What
/// each kind checks, draws and computes is in its own file under `kinds/`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "study", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Study {
    /// Theorem 1's fixed time over decades of initial position error.
    FixedTime(FixedTimeStudy),
    /// Random initial states in a box around the reference, for each law.
    InitialConditions(InitialConditionsStudy),
    /// Plants scaled apart from the model the law keeps.
    ModelError(ModelErrorStudy),
    /// Each law sampled, with and without thrust limits.
    SamplingAndLimits(SamplingAndLimitsStudy),
    /// Each law at halving RK4 steps: the observed order.
    StepSize(StepSizeStudy),
}

/// A study file that could not be used, with its line where known.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// Malformed TOML, an unknown key or a missing field, with its line.
    #[error("study file{}: {message}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    Parse {
        /// What the parser said.
        message: String,
        /// 1-based line, where known.
        line: Option<usize>,
    },
    /// A value outside its domain.
    #[error("study file{}: {error}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    Invalid {
        /// The field and its domain.
        error: ParameterError,
        /// 1-based line of the key.
        line: Option<usize>,
    },
    /// A run could not be set up (not a divergence: that is a row).
    #[error("study point {index}: {error}")]
    Run {
        /// The point's index.
        index: usize,
        /// What failed.
        #[source]
        error: SimulationError,
    },
    /// Writing the CSV or the page, making a directory, or reading the
    /// figure back for the page failed.
    #[error("writing {}", path.display())]
    Io {
        /// The file or directory.
        path: std::path::PathBuf,
        /// What went wrong.
        #[source]
        source: std::io::Error,
    },
    /// The study's figure could not be drawn or written.
    #[error(transparent)]
    Figure(#[from] FigureError),
}

/// The preset names of [`Study::preset`].
pub const PRESETS: [&str; 6] = [
    "computational-delay",
    "fixed-time",
    "initial-conditions",
    "model-error",
    "sampling-and-limits",
    "step-size",
];

/// Runs `study` and writes `DIR/STUDY.csv`,
/// `DIR/STUDY-figures/fig01.{svg,png}` and the study's page
/// `DIR/STUDY-report.html` (named by the study, as the CSV is, so that one
/// directory can hold several studies); returns the rows (feature `plot`;
/// without it, [`run_study`], [`rows_csv`] and [`study_figure`] compute the
/// same rows, file and figure data).
///
/// # Errors
///
/// As [`run_study`]; [`StudyError::Io`] naming the directory or CSV file that
/// could not be made or written; [`StudyError::Figure`] for the figure.
#[cfg(feature = "plot")]
pub fn sweep(
    study: &Study,
    out: &std::path::Path,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Row>, StudyError> {
    let io = |path: &std::path::Path| {
        let path = path.to_path_buf();
        move |source| StudyError::Io { path, source }
    };
    std::fs::create_dir_all(out).map_err(io(out))?;
    let rows = run_study(study, progress)?;
    let csv_path = out.join(format!("{}.csv", study.name()));
    std::fs::write(&csv_path, rows_csv(study, &rows)).map_err(io(&csv_path))?;
    let dir = out.join(format!("{}-figures", study.name()));
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    let figure = study_figure(study, &rows);
    write_figure(&dir, &figure)?;
    let svg = crate::page::read_figures(&dir, &[figure.number]).map_err(|e| StudyError::Io {
        path: e.path,
        source: e.source,
    })?;
    let html = page::study_page(
        study,
        &rows,
        &figure,
        &svg,
        &crate::page::Provenance::of_this_process(),
    );
    let page_path = out.join(format!("{}-report.html", study.name()));
    std::fs::write(&page_path, html).map_err(io(&page_path))?;
    Ok(rows)
}
