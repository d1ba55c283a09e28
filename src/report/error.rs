//! What can go wrong in the report commands: a run, a file, a figure, the
//! committed derivation table, a missing preset, evidence for no claim.

use std::path::PathBuf;

use crate::plot::FigureError;
use crate::sim::SimulationError;

/// Errors of the report commands.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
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
    /// No scenario was given to run.
    #[error("no scenario to run")]
    NoScenarios,
    /// A run the report needs is not a preset.
    #[error("no Section 5 preset named {0}")]
    MissingPreset(String),
}
