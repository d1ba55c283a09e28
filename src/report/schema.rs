//! The report's data: every struct of `summary.json` (schema in
//! `docs/summary.md`), typed, and the SymPy derivation table it embeds.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::analysis::bounds::ConditionMargin;
use crate::analysis::certificate::{SettlingCertificate, CERTIFICATE_DIRECTIONS};
use crate::analysis::metrics::RunMetrics;
use crate::analysis::verdict::{Criteria, Verdict};
use crate::control::UniformCondition;
use crate::decades::{Growth, ObserverSupremum, SupremumGrid};
use crate::scenario::{Law, Scenario};
use crate::sim::{SimConfig, StepSeries, Trace};

/// The version of `summary.json`'s schema ([`Summary::schema`]; the
/// changes between versions are in `docs/summary.md`).
pub const SUMMARY_SCHEMA: u32 = 3;

/// The SymPy derivation records of `verification/derivations.json`.
pub const DERIVATIONS_JSON: &str = include_str!("../../verification/derivations.json");

/// One record of the derivation table.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct DerivationRecord {
    /// Check id.
    pub id: String,
    /// The paper's equation(s).
    pub equation: String,
    /// What is checked.
    pub statement: String,
    /// Verdict on the printed form, where the paper misprints it.
    pub printed: Option<String>,
    /// Verdict on the corrected reading.
    pub corrected: String,
    /// How it was decided.
    pub detail: String,
}

/// The derivation table (a parse error means the committed JSON is broken;
/// `tests/verification.rs` checks it against its scripts).
///
/// # Errors
///
/// A [`serde_json::Error`] if the committed `verification/derivations.json`
/// does not parse as a list of [`DerivationRecord`].
pub fn derivations() -> Result<Vec<DerivationRecord>, serde_json::Error> {
    serde_json::from_str(DERIVATIONS_JSON)
}

/// Step-halving evidence for one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepHalving {
    /// The run's step.
    pub step: f64,
    /// max over the record of max(|η_h − η_h/2|∞, |ν_h − ν_h/2|∞).
    pub max_state_difference: f64,
    /// max |τ_h − τ_h/2|∞.
    pub max_input_difference: f64,
}

/// The observer run's step-dependent numbers at h, h/2, …, h/16 by default
/// (`ReportOptions` of the experiments; the sign()
/// switching at step level inflates them), with observed orders and, where
/// asymptotic, the h → 0 estimate per axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepConvergence {
    /// h, h/2, …
    pub steps: Vec<f64>,
    /// Post-convergence band of |x − x̂| per axis.
    pub band: [StepSeries; 3],
    /// sup|ḋᵢ| or sup|Φ̇ᵢ| (Assumption 1 or 2) per axis.
    pub sup_rate: [StepSeries; 3],
    /// |ḋᵢ(0)| or |Φ̇ᵢ(0)|: exact and the same at every step, a lower bound of
    /// every sup.
    pub initial_rate: [f64; 3],
}

/// The theoretical times of one run (s); `None` where undefined, with why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunBounds {
    /// T₀ (= T₁ = T₂), Lemma 2 on (27): the paper's bound.
    pub reaching: f64,
    /// T*, the least upper bound of the reaching time of (25) over s(0)
    /// (closed form, `bounds::reaching_time_least_upper_bound`).
    pub reaching_least_upper_bound: f64,
    /// The reaching time of (25) integrated from s(0) = 1e6: the measured
    /// supremum (within 1e6^(1−β)/(ξ₂(β − 1)) of T*).
    pub reaching_measured_supremum: f64,
    /// t_f, Lemma 1 settling time (numerical certificate, see `lemma1`).
    pub lemma1: f64,
    /// Per axis observer time after (30)/(38), where defined.
    pub observer: Option<[Option<f64>; 3]>,
    /// Why an observer bound is undefined, per axis.
    pub observer_undefined: Option<[Option<String>; 3]>,
    /// T_f1 = T₀ + t_f, or T_f2/T_f3 = t_obs + T₀ + t_f where every axis is defined.
    pub total: Option<f64>,
    /// Why `total` is absent, where it is.
    pub total_undefined: Option<String>,
}

/// One run of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// The law.
    pub law: Law,
    /// The paper's section.
    pub section: String,
    /// Measurements.
    #[serde(flatten)]
    pub metrics: RunMetrics,
    /// Theoretical times.
    pub bounds: RunBounds,
    /// Step-halving evidence.
    pub step_halving: StepHalving,
    /// For the observer runs: band and assumption rate at h, h/2, h/4.
    pub step_convergence: Option<StepConvergence>,
    /// Warnings of the law's parameters (γ ≤ 1).
    pub warnings: Vec<String>,
}

/// A claim of the paper and its verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// Short id.
    pub id: String,
    /// Where the paper makes it.
    pub source: String,
    /// The claim.
    pub claim: String,
    /// The verdict.
    pub verdict: Verdict,
    /// The numbers behind it.
    pub evidence: String,
}

/// The whole report, as written to `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Schema version of this file.
    pub schema: u32,
    /// Integration method and settings.
    pub integration: Integration,
    /// Every threshold the verdicts use.
    pub criteria: Criteria,
    /// Lemma 1 certificates by ϱ.
    pub lemma1: BTreeMap<String, CertificateSummary>,
    /// Per run.
    pub runs: BTreeMap<String, RunSummary>,
    /// Claims and verdicts.
    pub claims: Vec<Claim>,
    /// Fixed-time claims tested over decades of initial error.
    pub fixed_time: Vec<ClaimEvidence>,
    /// Observer time bound after (30)/(38) checked on γ > 1 variants of 5.2 and 5.3.
    pub observer_variants: Vec<ObserverVariant>,
    /// Beyond the paper: the uniform observer beside the paper's (schema 3).
    pub beyond: Option<BeyondThePaper>,
    /// The SymPy derivation table.
    pub derivations: Vec<DerivationRecord>,
}

/// The integration method and settings of the runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Integration {
    /// The method, in words.
    pub method: String,
    /// RK4 step (s).
    pub step: f64,
    /// Final time (s).
    pub horizon: f64,
    /// Time between recorded samples (s).
    pub record_interval: f64,
}

impl Integration {
    /// The settings of `config`, integrated by fixed-step RK4.
    pub fn of(config: &SimConfig) -> Self {
        Self {
            method: "classical RK4, fixed step, laws and observers evaluated in every stage".into(),
            step: config.step,
            horizon: config.horizon,
            record_interval: config.record_interval,
        }
    }
}

/// The Lemma 1 settling-time certificate as reported.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CertificateSummary {
    /// t_f bound (grid supremum + geometric tail).
    pub bound: f64,
    /// Largest settling time on the grid.
    pub grid_supremum: f64,
    /// Where it was reached.
    pub argmax: (f64, f64),
    /// (radius, settling time) per decade along the argmax direction.
    pub decade_times: Vec<(f64, f64)>,
    /// Ratio of successive far-field increments.
    pub tail_ratio: f64,
    /// Settling threshold on |x|∞.
    pub tolerance: f64,
    /// What kind of bound this is.
    pub kind: String,
}

impl From<&SettlingCertificate> for CertificateSummary {
    fn from(c: &SettlingCertificate) -> Self {
        Self {
            bound: c.bound,
            grid_supremum: c.grid_supremum,
            argmax: c.argmax,
            decade_times: c.decade_times.clone(),
            tail_ratio: c.tail_ratio,
            tolerance: c.tolerance,
            kind: format!("numerical certificate: sup of measured settling times over {CERTIFICATE_DIRECTIONS} directions x radii 1e-3..1e6 (one per decade), plus the geometric tail of the bi-limit homogeneous far field"),
        }
    }
}

/// A γ > 1 variant of an observer run, where the bound after (30)/(38) is defined.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObserverVariant {
    /// The run it varies.
    pub run: String,
    /// The γ used.
    pub gamma: [f64; 3],
    /// Per axis bound (s), or why undefined.
    pub bound: [Result<f64, String>; 3],
    /// Per axis measured convergence time (|x − x̂| ≤ 2 × band).
    pub measured: [Option<f64>; 3],
    /// Per axis: measured ≤ bound; not checkable where the bound is undefined.
    pub verdict: [Verdict; 3],
}

/// A run with everything measured on it.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// The scenario.
    pub scenario: Scenario,
    /// Its trace at the scenario's step.
    pub trace: Trace,
    /// Its summary.
    pub summary: RunSummary,
}

/// One observer pair of Section 5.2 or 5.3.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObserverPair {
    /// "5.2" or "5.3".
    pub section: String,
    /// The paper's run (its summary is in `runs`).
    pub paper_run: String,
    /// The rerun with the uniform observer (its summary is in `runs`).
    pub uniform_run: String,
    /// Per axis: the rate bound L of the perturbation, used both for the
    /// condition and for the sweeps: |aᵢωᵢ| of (42) (FTDO, Assumption 1,
    /// exact) or the measured sup|Φ̇ᵢ| along the paper's run at its step
    /// (FTUO, Assumption 2; step-dependent, see the report's Observers section).
    pub rate_bound: [f64; 3],
    /// Per axis: whether the paper's own Assumption holds at that L (β > L).
    pub paper_assumption: [bool; 3],
    /// Per axis: the uniform observer's convergence condition at that L.
    pub condition: [UniformCondition; 3],
    /// Per axis where the condition holds: how far each of its two
    /// inequalities holds.
    pub margin: [Option<ConditionMargin>; 3],
    /// Per axis where the condition holds: the uniform observer's settling
    /// time, supremum over phases of ḋ and initial states.
    pub supremum: [Option<SupremumEvidence>; 3],
}

/// The uniform observer's worst case on one axis: the supremum over the
/// grid at one step, and its largest run again at finer steps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SupremumEvidence {
    /// The phases and initial states.
    pub grid: SupremumGrid,
    /// The RK4 step of the grid's runs (s).
    pub step: f64,
    /// The supremum, where and what the decade sweep's direction shows.
    pub supremum: ObserverSupremum,
    /// (step, time) of the supremum's run at h/2, h/4 and the decade
    /// sweep's step; the time `None` where it did not settle; empty if no
    /// run of the grid settled.
    pub at_finer_steps: Vec<(f64, Option<f64>)>,
}

/// The claim a decade sweep is evidence for; `claim_id` in `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepClaim {
    /// `laws-fixed-time`: Lemma 1, Lemma 2, Theorems 1–2.
    LawsFixedTime,
    /// `observers-fixed-time`: after (30) and (38), Theorems 2–3.
    ObserversFixedTime,
    /// `printed-lemma1`: (2) as printed (errata E1).
    PrintedLemma1,
    /// `beyond-paper-observer`: the paper's observer beside the uniform one.
    BeyondPaperObserver,
    /// `beyond-uniform-observer`: the uniform observer (beyond the paper).
    BeyondUniformObserver,
}

impl SweepClaim {
    /// The id `summary.json` writes.
    pub fn id(self) -> &'static str {
        match self {
            SweepClaim::LawsFixedTime => "laws-fixed-time",
            SweepClaim::ObserversFixedTime => "observers-fixed-time",
            SweepClaim::PrintedLemma1 => "printed-lemma1",
            SweepClaim::BeyondPaperObserver => "beyond-paper-observer",
            SweepClaim::BeyondUniformObserver => "beyond-uniform-observer",
        }
    }
}

impl Serialize for SweepClaim {
    /// As its [`Self::id`].
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.id())
    }
}

/// A decade sweep and the claim it is evidence for: `summary.json` writes
/// the sweep's fields after `claim_id`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimEvidence {
    /// The claim.
    pub claim_id: SweepClaim,
    /// The sweep.
    #[serde(flatten)]
    pub sweep: Growth,
}

/// The uniform observer against the paper's: runs, conditions and sweeps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BeyondThePaper {
    /// The pairs that were run.
    pub pairs: Vec<ObserverPair>,
    /// Decade sweeps 1e0 … 1e4 of both observers on every axis of every
    /// pair (κ and ω of the paper's run on that axis), paper's first.
    pub sweeps: Vec<ClaimEvidence>,
    /// Decade sweeps 1e0 … 1e8 of the uniform observer alone.
    pub extended_sweeps: Vec<ClaimEvidence>,
    /// The paper's observer over 1e0 … 1e4 on the axes where its Assumption holds.
    pub paper_verdict: Verdict,
    /// The uniform observer over 1e0 … 1e4 on the axes where its condition holds.
    pub uniform_verdict: Verdict,
    /// The uniform observer over 1e0 … 1e8 on the axes where its condition holds.
    pub uniform_extended_verdict: Verdict,
}
