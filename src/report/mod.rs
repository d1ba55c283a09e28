//! Section 5 reproduced: traces, the 17 figures, and a report that puts each
//! claim of the paper beside what was measured (`report.md`, `summary.json`).
//!
//! One job per file: [`schema`] (the typed `summary.json`), [`experiments`]
//! (runs, variants), [`evidence`] (certificates, sweeps), [`claims`] (the
//! judging), [`markdown`](mod@markdown), [`paper_figures`] (the paper's
//! layouts as [`crate::plot`] data), [`csv`] (trace files), [`beyond`] (the
//! uniform observer beside the paper's) and [`output`] (the commands and
//! their files). What is measured on a trace is [`crate::analysis::metrics`].

pub mod beyond;
pub mod claims;
pub mod csv;
pub mod evidence;
pub mod experiments;
pub mod markdown;
pub mod output;
pub mod paper_figures;
pub mod schema;

pub use claims::{fixed_time_claims, judge};
pub use evidence::fixed_time_evidence;
pub use experiments::{observer_variant, run_scenario, ReportOptions};
pub use markdown::markdown;
pub use output::{reproduce, run_all, simulate, ReportError};
pub use paper_figures::write_paper_figures;
pub use schema::*;
