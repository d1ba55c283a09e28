//! The sweep engine: the studies the paper did not run, as many closed-loop
//! runs in parallel, one CSV row per run and one figure per study.
//!
//! | study | what varies | the question |
//! |---|---|---|
//! | `fixed-time` | initial position error 10^k m, random direction and heading | Theorem 1's fixed time: does the ISMC's settling time plateau below T₀ + T_f of Lemma 1 while the finite-time (k'' = 0) and exponential (linear) laws of the same surface grow? |
//! | `initial-conditions` | η(0) − η_d(0), ν(0), ν_d(0) in a box, φ_d(0) | cases 1 and 2 of Section 5 generalised: the distribution of settling times of each law |
//! | `model-error` | the plant's inertia and damping, scaled by random factors in ±spread | the title's model uncertainty: where FTDO-ISMC and FTUO-ISMC still track, where they diverge |
//! | `sampling-and-limits` | sampling rate 10 … 1000 Hz, per-axis thrust limits | what a real loop does to each law: settling, peak demand, chattering |
//! | `step-size` | the RK4 step h = h₀/2^k | the observed order of the closed loop (mean log₂ ratio of successive differences), with and without the sign() observers |
//!
//! A study is a TOML file (or a preset, [`Study::preset`]); parsing refuses
//! an unknown key or a value outside its domain with its line. The points of
//! a study are drawn from a ChaCha8 stream seeded by the file, in order,
//! before any run; the runs go in parallel (rayon) and are collected in
//! order, so the CSV is the same for a seed whatever the thread count (the
//! test `sweep::same_seed_same_csv_on_one_and_two_threads` pins it).
//!
//! A continuous-time run is the fixed-step RK4 closed loop of [`crate::sim`]
//! at h = 0.01/⌈0.01/min(h₀, 0.2/r)⌉ for an initial error of size r (h₀ the
//! preset's 1 ms): the stiffness of the ϱ' terms grows with the error and
//! RK4 at 1 ms leaves its stability region from r ≈ 1e2 on (measured in
//! [`crate::growth::closed_loop_growth`]). A sampled run is
//! [`crate::sim::run_sampled`] (plant RK4 at ≤ 1 ms inside each period).

mod csv;
mod figure;
mod points;
mod run;
mod spec;

pub use csv::rows_csv;
pub use figure::study_figure;
pub use points::{How, Point};
pub use run::{join_rows, mean_observed_order, run_study, run_study_point, Integrator, Row};

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::control::Lemma1Terms;
use crate::error::ParameterError;
use crate::report::figures::write_figure;
use crate::scenario::Preset;
use crate::sim::SimulationError;

/// The most RK4 steps one run of a study may take (2e7: about 0.5 GB of
/// recorded τ and 30 s of one core).
pub const MAX_STEPS_PER_RUN: f64 = 2e7;

/// Settling levels reported per run, on max(‖η_e‖∞, ‖σ_e‖∞) sampled every 10 ms.
pub const LEVELS: [f64; 3] = [1e-1, 1e-2, 1e-3];

/// A study file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "study", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Study {
    /// Initial position errors r = 10^k m over decades, in random directions,
    /// with heading errors uniform in ±min(r, π), for the ISMC of case 1 with
    /// the terms of (2) that `laws` keeps.
    FixedTime {
        /// Seed of the directions and headings.
        seed: u64,
        /// Lowest and highest decade k of the error 10^k m.
        decades: [i32; 2],
        /// Random directions (and headings) per decade.
        samples_per_decade: usize,
        /// Simulated time per run (s).
        horizon: f64,
        /// The laws compared: "fixed-time", "finite-time", "exponential".
        laws: Vec<Lemma1Terms>,
    },
    /// Random initial states in a box around the reference, for each law
    /// (the Section 5 preset of the law: case 1's gains and reference).
    InitialConditions {
        /// Seed of the initial states.
        seed: u64,
        /// Runs per law.
        runs: usize,
        /// Simulated time per run (s).
        horizon: f64,
        /// Half-width of the box of x(0) − x_d(0) and y(0) − y_d(0) (m).
        position_box: f64,
        /// Half-width of the box of φ(0) − φ_d(0) (rad).
        heading_box: f64,
        /// Half-width of the box of ν(0) and ν_d(0) components (m/s, rad/s).
        velocity_box: f64,
        /// The laws, by preset name: "ismc-case1", "ftdo-ismc", "ftuo-ismc", …
        laws: Vec<Preset>,
    },
    /// Plants whose inertia and damping are scaled by random factors in
    /// [1 − spread, 1 + spread]; the controller keeps the nominal model.
    ModelError {
        /// Seed of the factors.
        seed: u64,
        /// Runs per law.
        runs: usize,
        /// Simulated time per run (s).
        horizon: f64,
        /// Largest relative change of a coefficient group (0.3 = ±30 %).
        spread: f64,
        /// The laws, by preset name.
        laws: Vec<Preset>,
    },
    /// Each law sampled at each rate, without limits (if `unlimited`) and
    /// under each per-axis magnitude limit on τ (with conditional
    /// integration of z), from the law's Section 5 initial state.
    SamplingAndLimits {
        /// Sampling rates (Hz).
        rates: Vec<f64>,
        /// Per-axis magnitude limits [surge N, sway N, yaw N·m].
        limits: Vec<[f64; 3]>,
        /// Whether to include the unlimited runs.
        unlimited: bool,
        /// Simulated time per run (s).
        horizon: f64,
        /// The laws, by preset name.
        laws: Vec<Preset>,
    },
    /// Each law at h = `coarsest`/2^k, k = 0 … `levels` − 1, each against its
    /// own run at h/2: the state difference and the observed order.
    StepSize {
        /// The largest step (s).
        coarsest: f64,
        /// Number of halvings.
        levels: usize,
        /// Simulated time per run (s).
        horizon: f64,
        /// The laws, by preset name.
        laws: Vec<Preset>,
    },
}

/// A study file that could not be used, with its line where known.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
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
    /// Writing the CSV or the figure failed.
    #[error("writing {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
}

/// The preset names of [`Study::preset`].
pub const PRESETS: [&str; 5] = [
    "fixed-time",
    "initial-conditions",
    "model-error",
    "sampling-and-limits",
    "step-size",
];

/// Runs `study` and writes `DIR/STUDY.csv` and
/// `DIR/STUDY-figures/fig01.{svg,png}`; returns the rows.
pub fn sweep(
    study: &Study,
    out: &Path,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Row>, StudyError> {
    let io = |path: &Path, e: String| StudyError::Io {
        path: path.display().to_string(),
        message: e,
    };
    std::fs::create_dir_all(out).map_err(|e| io(out, e.to_string()))?;
    let rows = run_study(study, progress)?;
    let csv_path = out.join(format!("{}.csv", study.name()));
    std::fs::write(&csv_path, rows_csv(study, &rows)).map_err(|e| io(&csv_path, e.to_string()))?;
    let dir = out.join(format!("{}-figures", study.name()));
    std::fs::create_dir_all(&dir).map_err(|e| io(&dir, e.to_string()))?;
    write_figure(&dir, &study_figure(study, &rows)).map_err(|e| io(&dir, e.message))?;
    Ok(rows)
}
