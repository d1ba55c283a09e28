//! Section 5 reproduced: traces, the 17 figures, and a report that puts each
//! claim of the paper beside what was measured (`report.md`, `summary.json`).
//!
//! What a user calls: [`reproduce`] and [`simulate`] (the commands, writing
//! their files), [`run`] (the same computation, no file written), the
//! summary's schema ([`Summary`] and its parts), [`judge`] and
//! [`fixed_time_claims`] (the verdicts of a summary's runs and sweeps),
//! [`markdown`](fn@markdown) (`report.md` of a summary), the trace file
//! format ([`trace_csv`]), [`ReportOptions`] and [`ReportError`].
//!
//! One job per file, each private: `schema` (the typed `summary.json`),
//! `experiments` (runs, variants), `evidence` (certificates, sweeps),
//! `claims` (the judging), `markdown`, `paper_figures` (the paper's layouts
//! as [`crate::plot`] data), `csv` (trace files), `beyond` (the uniform
//! observer beside the paper's), `compute` ([`run`]), `output` (the
//! commands and their files) and `error`. What is measured on a trace is
//! [`crate::analysis::metrics`].

mod claims;
mod compute;
mod csv;
mod error;
mod evidence;
mod experiments;
mod html;
mod markdown;
mod observer_comparison;
mod output;
mod paper_figures;
mod schema;

pub use claims::{fixed_time_claims, judge};
pub use compute::{run, Report, Scope};
pub use csv::{trace_csv, TraceRow, TRACE_HEADER, TRACE_OBSERVER_HEADER};
pub use error::ReportError;
pub use experiments::ReportOptions;
pub use markdown::markdown;
pub use output::{reproduce, simulate};
pub use schema::{
    derivations, BeyondThePaper, CertificateSummary, Claim, ClaimEvidence, DerivationRecord,
    Integration, ObserverPair, ObserverVariant, RunBounds, RunOutcome, RunSummary, StepConvergence,
    StepHalving, Summary, SupremumEvidence, SweepClaim, DERIVATIONS_JSON, SUMMARY_SCHEMA,
};
