//! Section 5 reproduced: traces, the 17 figures, and a report that puts each
//! claim of the paper beside what was measured (`report.md`, `summary.json`).

pub mod claims;
pub mod csv;
pub mod figures;
pub mod metrics;
pub mod paper_figures;

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use crate::bounds::{
    lemma1_settling_certificate, observer_time_bounds, reaching_time_bound, SettlingCertificate,
};
use crate::control::FixedTimeLaw;
use crate::scenario::{Law, Scenario, SECTION5_RUNS};
use crate::sim::{SimConfig, SimulationError, StepSeries, Trace};
use crate::verdict::{within, Criteria, Verdict};
pub use claims::{fixed_time_claims, judge};
use metrics::{measure, RunMetrics};
use paper_figures::{Drawn, FIRST, SECOND};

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

/// The derivation table.
pub fn derivations() -> Vec<DerivationRecord> {
    serde_json::from_str(DERIVATIONS_JSON).expect("verification/derivations.json is valid")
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

/// The observer run's step-dependent numbers at h, h/2, h/4 (the sign()
/// switching at step level inflates them), with observed order and h → 0
/// estimate per axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepConvergence {
    /// h, h/2, h/4.
    pub steps: [f64; 3],
    /// Post-convergence band of |x − x̂| per axis.
    pub band: [StepSeries; 3],
    /// sup|ḋᵢ| or sup|Φ̇ᵢ| (Assumption 1 or 2) per axis.
    pub sup_rate: [StepSeries; 3],
}

/// The theoretical times of one run (s); `None` where undefined, with why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunBounds {
    /// T₀ (= T₁ = T₂), Lemma 2 on (27).
    pub reaching: f64,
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
    pub integration: BTreeMap<String, serde_json::Value>,
    /// Every threshold the verdicts use.
    pub criteria: Criteria,
    /// Lemma 1 certificates by ϱ.
    pub lemma1: BTreeMap<String, CertificateSummary>,
    /// Per run.
    pub runs: BTreeMap<String, RunSummary>,
    /// Claims and verdicts.
    pub claims: Vec<Claim>,
    /// Fixed-time claims tested over decades of initial error.
    pub fixed_time: Vec<crate::fixed_time::Growth>,
    /// Observer time bound after (30)/(38) checked on γ > 1 variants of 5.2 and 5.3.
    pub observer_variants: Vec<ObserverVariant>,
    /// The SymPy derivation table.
    pub derivations: Vec<DerivationRecord>,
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

/// Runs the γ = 1.5 variant of `run` and checks its observer times against the bound.
pub fn observer_variant(run: &str) -> Result<ObserverVariant, SimulationError> {
    let mut sc = Scenario::preset(run).expect("observer preset");
    let gamma = [1.5; 3];
    if let Some(g) = sc.observer.as_mut() {
        g.gamma = gamma;
    }
    let built = sc.build()?;
    let trace = built.closed_loop().run(&sc.initial, &sc.sim)?;
    let gains = sc.observer.expect("observer gains");
    let m = measure(&trace, Some(gains.beta));
    let kappa = match (sc.law, built.disturbance.rate_bound()) {
        (Law::FtdoIsmc, Some(k)) => k,
        _ => nalgebra::Vector3::from(m.assumption.as_ref().expect("observer run").sup_rate),
    };
    let b = observer_time_bounds(&gains, &kappa);
    let bound: [Result<f64, String>; 3] =
        core::array::from_fn(|i| b[i].clone().map_err(|e| e.to_string()));
    let measured = m.observer.expect("observer run").convergence_time;
    let verdict = core::array::from_fn(|i| within(measured[i], bound[i].as_ref().ok().copied()));
    Ok(ObserverVariant {
        run: run.into(),
        gamma,
        bound,
        measured,
        verdict,
    })
}

/// The fixed-time claims tested over decades of initial error.
pub fn fixed_time_evidence(
    certificates: &BTreeMap<String, SettlingCertificate>,
    runs: &BTreeMap<String, RunSummary>,
) -> Vec<crate::fixed_time::Growth> {
    use crate::control::Lemma1Form;
    use crate::fixed_time::{
        closed_loop_growth, lemma1_growth, observer_growth, reaching_growth, ErrorKind,
    };
    let mut out = Vec::new();
    let laws = |mut g: crate::fixed_time::Growth| {
        g.claim_id = "laws-fixed-time".into();
        g
    };
    // Out of sample: a direction between the certificate's grid directions
    // (kπ/24) and radii at half decades, out to 10^7.5, past the grid's 1e6.
    let angle = core::f64::consts::PI / 48.0;
    for cert in certificates.values() {
        let law = FixedTimeLaw::new(cert.gains).expect("certified gains are valid");
        let rho = cert.gains.rho;
        let mut g = lemma1_growth(
            &law,
            angle,
            -2,
            7,
            0.5,
            CERTIFICATE_TOLERANCE,
            40.0,
            Some(cert.bound),
        );
        g.claim = format!("Lemma 1 (corrected (2)), rho = {rho}: x(0) = r(cos pi/48, sin pi/48), off the certificate grid");
        g.claim_id = "laws-fixed-time".into();
        out.push(g);
        let printed = law.with_form(Lemma1Form::Printed);
        let mut g = lemma1_growth(
            &printed,
            angle,
            -2,
            7,
            0.5,
            CERTIFICATE_TOLERANCE,
            60.0,
            None,
        );
        g.claim =
            format!("Lemma 1 as printed in (2) (no rho' terms), rho = {rho}: same initial states");
        g.claim_id = "printed-lemma1".into();
        out.push(g);
    }
    for name in ["ismc-case1", "ftuo-ismc"] {
        if let Some(r) = runs.get(name) {
            let sc = Scenario::preset(name).expect("preset");
            let mut g = reaching_growth(&sc.reaching, -6, 6, r.bounds.reaching);
            g.claim = format!("reaching law (25) with the gains of {name}: s(0) = r, against T0");
            g.claim_id = "laws-fixed-time".into();
            out.push(g);
        }
    }
    if let Some(r) = runs.get("ismc-case1") {
        let sc = Scenario::preset("ismc-case1").expect("preset");
        for kind in [ErrorKind::Position, ErrorKind::Velocity] {
            out.push(laws(closed_loop_growth(
                &sc,
                kind,
                -2,
                4,
                CERTIFICATE_TOLERANCE,
                30.0,
                None,
                r.bounds.total,
            )));
        }
    }
    if runs.contains_key("ftdo-ismc") {
        let sc = Scenario::preset("ftdo-ismc").expect("preset");
        out.push(laws(closed_loop_growth(
            &sc,
            ErrorKind::Position,
            -2,
            4,
            1e-2,
            20.0,
            Some(1e-4),
            None,
        )));
    }
    // The observer error dynamics (30)/(38): chi_1(0) is the initial estimation error.
    // (FTUO axis 1: on axes 2 and 3 the measured sup|Φ̇| exceeds β, Assumption 2 fails.)
    for (run, axis) in [("ftdo-ismc", 0usize), ("ftdo-ismc", 1), ("ftuo-ismc", 0)] {
        let Some(r) = runs.get(run) else { continue };
        let sc = Scenario::preset(run).expect("preset");
        let g = sc.observer.expect("observer gains");
        let a = r.metrics.assumption.as_ref().expect("observer run");
        let omega = match sc.disturbance {
            crate::scenario::DisturbanceSpec::Sinusoidal {
                angular_frequency, ..
            } => angular_frequency[axis],
            crate::scenario::DisturbanceSpec::None => 0.0,
        };
        for gamma in [g.gamma[axis], 1.5] {
            let mut e = observer_growth(
                g.lambda_1[axis],
                g.lambda_2[axis],
                gamma,
                g.beta[axis],
                a.sup_rate[axis],
                omega,
                0,
                3,
                0.2,
                1e-4,
                None,
            );
            e.claim = format!("{run} observer error, axis {}: {}", axis + 1, e.claim);
            e.claim_id = "observers-fixed-time".into();
            out.push(e);
        }
    }
    out
}

/// Settling threshold of the Lemma 1 certificate, equal to the strictest settling threshold reported.
pub const CERTIFICATE_TOLERANCE: f64 = 1e-4;

/// Directions of the certificate grid over [0, π) (the law is odd, so x and −x settle alike).
pub const CERTIFICATE_DIRECTIONS: usize = 24;

/// The Lemma 1 t_f certificate for `law` on the report's grid.
pub fn certificate(law: &FixedTimeLaw) -> SettlingCertificate {
    lemma1_settling_certificate(
        law,
        CERTIFICATE_DIRECTIONS,
        -3,
        6,
        CERTIFICATE_TOLERANCE,
        20.0,
    )
}

/// A run with everything measured on it.
pub struct RunOutcome {
    /// The scenario.
    pub scenario: Scenario,
    /// Its trace at the scenario's step.
    pub trace: Trace,
    /// Its summary.
    pub summary: RunSummary,
}

fn section(name: &str) -> &'static str {
    match name {
        "ismc-case1" | "ismc-case2" => "5.1",
        "ismc-disturbed" | "ftdo-ismc" => "5.2",
        "ftuo-ismc" => "5.3",
        _ => "user scenario",
    }
}

/// Runs one scenario, its step-halving twin, and measures it.
pub fn run_scenario(
    scenario: &Scenario,
    certificates: &mut BTreeMap<String, SettlingCertificate>,
) -> Result<RunOutcome, SimulationError> {
    let built = scenario.build()?;
    let trace = built.closed_loop().run(&scenario.initial, &scenario.sim)?;
    let half = SimConfig {
        step: scenario.sim.step / 2.0,
        ..scenario.sim
    };
    let fine = built.closed_loop().run(&scenario.initial, &half)?;
    let (mut ds, mut dt) = (0.0_f64, 0.0_f64);
    for (p, q) in trace.samples.iter().zip(&fine.samples) {
        ds = ds.max((p.eta - q.eta).amax()).max((p.nu - q.nu).amax());
        dt = dt.max((p.tau - q.tau).amax());
    }
    let controller = built.controller.as_ref();
    let beta = controller.observer_gains().map(|g| g.beta);
    let metrics = measure(&trace, beta);
    let step_convergence = match beta {
        None => None,
        Some(_) => {
            let quarter = SimConfig {
                step: scenario.sim.step / 4.0,
                ..scenario.sim
            };
            let finest = built.closed_loop().run(&scenario.initial, &quarter)?;
            let by_step = [&metrics, &measure(&fine, beta), &measure(&finest, beta)];
            let series =
                |pick: &dyn Fn(&RunMetrics) -> Option<[f64; 3]>| -> Option<[StepSeries; 3]> {
                    let v: Vec<[f64; 3]> =
                        by_step.iter().map(|m| pick(m)).collect::<Option<_>>()?;
                    Some(core::array::from_fn(|i| {
                        StepSeries::from_halvings([v[0][i], v[1][i], v[2][i]])
                    }))
                };
            match (
                series(&|m| m.observer.as_ref().map(|o| o.band)),
                series(&|m| m.assumption.as_ref().map(|a| a.sup_rate)),
            ) {
                (Some(band), Some(sup_rate)) => Some(StepConvergence {
                    steps: [scenario.sim.step, half.step, quarter.step],
                    band,
                    sup_rate,
                }),
                _ => None,
            }
        }
    };
    let reaching = reaching_time_bound(controller.reaching_law().gains());
    let gains = scenario.fixed_time;
    let key = if gains == crate::control::FixedTimeGains::uniform(gains.rho, 5.0) {
        format!("{}", gains.rho)
    } else {
        format!("{} {:?}", gains.rho, gains)
    };
    let cert = certificates
        .entry(key)
        .or_insert_with(|| certificate(controller.fixed_time_law()));
    let (observer, observer_undefined, observer_total) =
        match (controller.observer_gains(), &metrics.assumption) {
            (Some(g), Some(a)) => {
                // κ (Assumption 1) from the disturbance model where known, else the measured sup.
                let kappa = match (scenario.law, built.disturbance.rate_bound()) {
                    (Law::FtdoIsmc, Some(k)) => k,
                    _ => nalgebra::Vector3::from(a.sup_rate),
                };
                let b = observer_time_bounds(g, &kappa);
                let values: [Option<f64>; 3] =
                    core::array::from_fn(|i| b[i].as_ref().ok().copied());
                let why: [Option<String>; 3] =
                    core::array::from_fn(|i| b[i].as_ref().err().map(|e| e.to_string()));
                let total = values
                    .iter()
                    .all(|v| v.is_some())
                    .then(|| values.iter().map(|v| v.unwrap()).fold(0.0, f64::max));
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
    let bounds = RunBounds {
        reaching,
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
        step_convergence,
        warnings: controller
            .warnings()
            .iter()
            .map(|w| w.to_string())
            .collect(),
    };
    Ok(RunOutcome {
        scenario: scenario.clone(),
        trace,
        summary,
    })
}

/// A Markdown table cell: `|` escaped.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// The report as Markdown.
pub fn markdown(summary: &Summary) -> String {
    let mut md = String::new();
    md.push_str("# Section 5 of Cui & Sun (2020), reproduced\n\n");
    md.push_str(&format!(
        "Integration: {}, step {} s (step-halving check at {} s), horizon {} s, one record every {} s.\n\n",
        summary.integration["method"].as_str().unwrap_or(""),
        summary.integration["step"],
        summary.integration["step"].as_f64().unwrap_or(0.0) / 2.0,
        summary.integration["horizon"],
        summary.integration["record_interval"]
    ));
    md.push_str("## Claims\n\n| claim | source | verdict | evidence |\n|---|---|---|---|\n");
    for c in &summary.claims {
        md.push_str(&format!(
            "| {} | {} | **{}** | {} |\n",
            cell(&c.claim),
            cell(&c.source),
            c.verdict,
            cell(&c.evidence)
        ));
    }
    md.push_str("\n## Runs\n\n| run | law | settle ‖η_e‖∞ 1e-2 / 1e-3 / 1e-4 (s) | settle ‖σ_e‖∞ 1e-3 (s) | ‖s‖∞ < 1e-3 from (s) | T₀ (s) | t_f (s) | T_f (s) | peak \\|τ\\| | step-halving Δ |\n|---|---|---|---|---|---|---|---|---|---|\n");
    let o = |t: Option<f64>| t.map(|v| format!("{v:.2}")).unwrap_or_else(|| "—".into());
    for (name, r) in &summary.runs {
        let e = &r.metrics.settling_time.eta;
        md.push_str(&format!(
            "| {name} | {:?} | {} / {} / {} | {} | {} | {:.3} | {:.2} | {} | [{:.0}, {:.0}, {:.1}] | {:.1e} |\n",
            r.law,
            o(e["1e-2"]), o(e["1e-3"]), o(e["1e-4"]),
            o(r.metrics.settling_time.sigma["1e-3"]),
            o(r.metrics.surface_time),
            r.bounds.reaching,
            r.bounds.lemma1,
            r.bounds.total.map(|t| format!("{t:.2}")).unwrap_or_else(|| format!("undefined: {}", r.bounds.total_undefined.clone().unwrap_or_default())),
            r.metrics.peak_tau[0], r.metrics.peak_tau[1], r.metrics.peak_tau[2],
            r.step_halving.max_state_difference
        ));
    }
    md.push_str("\n## Observers\n\n| run | estimates | band per axis | converged by (s) | observer bound per axis | sup rate vs β |\n|---|---|---|---|---|---|\n");
    for (name, r) in &summary.runs {
        if let (Some(ob), Some(a)) = (&r.metrics.observer, &r.metrics.assumption) {
            let bounds = r.bounds.observer.as_ref().unwrap();
            let why = r.bounds.observer_undefined.as_ref().unwrap();
            let b: Vec<String> = (0..3)
                .map(|i| {
                    bounds[i].map(|v| format!("{v:.3} s")).unwrap_or_else(|| {
                        format!("undefined ({})", why[i].clone().unwrap_or_default())
                    })
                })
                .collect();
            md.push_str(&format!(
                "| {name} | {} | [{:.3}, {:.3}, {:.4}] | [{}, {}, {}] | {} | [{:.2}, {:.2}, {:.2}] vs [{}, {}, {}] |\n",
                ob.estimates, ob.band[0], ob.band[1], ob.band[2],
                o(ob.convergence_time[0]), o(ob.convergence_time[1]), o(ob.convergence_time[2]),
                b.join("; "),
                a.sup_rate[0], a.sup_rate[1], a.sup_rate[2], a.beta[0], a.beta[1], a.beta[2]
            ));
        }
    }
    let convergence: Vec<(&String, &StepConvergence)> = summary
        .runs
        .iter()
        .filter_map(|(n, r)| r.step_convergence.as_ref().map(|c| (n, c)))
        .collect();
    if !convergence.is_empty() {
        md.push_str("
Both the band and the sup rate depend on the step (the sign() switching acts at step level). At h, h/2, h/4, with the observed order p = log₂ of the ratio of successive differences and the Richardson estimate for h → 0 (the Assumption verdicts use it; `—`: the differences do not shrink geometrically, the h/4 value is used). The bands tend to 0: a small negative estimate is 0 within the extrapolation's error.

| run | quantity | axis | h | h/2 | h/4 | p | h → 0 |
|---|---|---|---|---|---|---|---|
");
        for (name, c) in convergence {
            for (what, series) in [("band", &c.band), ("sup rate", &c.sup_rate)] {
                for (i, x) in series.iter().enumerate() {
                    md.push_str(&format!(
                        "| {name} | {what} | {} | {:.4} | {:.4} | {:.4} | {} | {} |\n",
                        i + 1,
                        x.values[0],
                        x.values[1],
                        x.values[2],
                        x.order.map_or("—".to_string(), |p| format!("{p:.2}")),
                        x.extrapolated
                            .map_or("—".to_string(), |v| format!("{v:.4}")),
                    ));
                }
            }
        }
    }
    md.push_str(concat!(
        "\n## Bounds and their sources\n\n",
        "- T₀ (= T₁ of Theorem 2, T₂ of Theorem 3): Lemma 2 (ref. [34]) applied per component to V = sᵢ²/2 with (27) as corrected in errata E6: ",
        "T₀ = 1/(2^((α−1)/2) ξ₁(1−α)) + 1/(2^((β−1)/2) ξ₂(β−1)) (`bounds::reaching_time_bound`).\n",
        "- t_f: the paper names it (Lemma 1, ref. [33]) without a formula (errata E15); here a numerical certificate (`bounds::lemma1_settling_certificate`), below.\n",
        "- T_f1 = T₀ + t_f (Theorem 1); not defined for the ISMC under a disturbance (Theorem 1 assumes d = 0).\n",
        "- t₁, t₂: the formula printed after (30) and (38) (refs. [36], [37]) with M = β − κ, m = β + κ (errata E9), minimised over ε (`bounds::observer_time_bound`); ",
        "undefined for γ ≤ 1 (the paper's own runs, errata E8), for β ≤ κ, or where 1/M − h(λ₁)/λ₁ ≤ 0. κ is |aᵢωᵢ| of (42) for the FTDO (Assumption 1) and the measured sup|Φ̇ᵢ| for the FTUO (Assumption 2).\n",
        "- T_f2 = t₁ + T₁ + t_f, T_f3 = t₂ + T₂ + t_f (Theorems 2, 3): defined only where every axis' observer bound is.\n",
    ));
    md.push_str("\n## Lemma 1 settling time t_f (numerical certificate)\n\n");
    for (rho, c) in &summary.lemma1 {
        md.push_str(&format!(
            "- ϱ = {rho}: t_f ≤ {:.3} s to |x|∞ < {:e}: grid supremum {:.3} s at x(0) = ({:.3e}, {:.3e}), far-field increment ratio per decade {:.3}; times per decade along that direction: {}\n",
            c.bound, c.tolerance, c.grid_supremum, c.argmax.0, c.argmax.1, c.tail_ratio,
            c.decade_times.iter().map(|(r, t)| format!("{r:e}: {t:.2}")).collect::<Vec<_>>().join(", ")
        ));
    }
    if !summary.fixed_time.is_empty() {
        md.push_str("\n## Fixed-time claims over decades of initial error\n\nThe definition of fixed-time stability: the convergence time stays below one bound however large the initial error. Times are to the threshold given; `—` = not converged.\n\n| claim | threshold | r → time (s) | bound (s) | verdict | evidence |\n|---|---|---|---|---|---|\n");
        for g in &summary.fixed_time {
            let times: Vec<String> = g
                .scales
                .iter()
                .zip(&g.times)
                .map(|(r, t)| {
                    format!(
                        "{r:.0e}: {}",
                        t.map(|v| format!("{v:.2}")).unwrap_or_else(|| "—".into())
                    )
                })
                .collect();
            md.push_str(&format!(
                "| {} | {:e} | {} | {} | **{}** | {} |\n",
                cell(&g.claim),
                g.threshold,
                times.join(", "),
                g.bound
                    .map(|b| format!("{b:.2}"))
                    .unwrap_or_else(|| "—".into()),
                g.verdict,
                cell(&g.evidence)
            ));
        }
    }
    if !summary.observer_variants.is_empty() {
        md.push_str("\n## Observer time bound after (30)/(38) on γ = 1.5 variants\n\nThe paper's own γ (0.3–0.8) leave the bound undefined; with γ = 1.5 on every axis it is defined, and the measured convergence (|x − x̂| ≤ 2 × post-convergence band) is compared with it.\n\n| run | axis | bound (s) | measured (s) | verdict |\n|---|---|---|---|---|\n");
        for v in &summary.observer_variants {
            for i in 0..3 {
                let b = match &v.bound[i] {
                    Ok(b) => format!("{b:.3}"),
                    Err(e) => format!("undefined: {e}"),
                };
                md.push_str(&format!(
                    "| {} | {} | {} | {} | **{}** |\n",
                    v.run,
                    i + 1,
                    b,
                    o(v.measured[i]),
                    v.verdict[i]
                ));
            }
        }
    }
    md.push_str("\n## Derivations (SymPy, `verification/`)\n\n| equation | check | printed | corrected |\n|---|---|---|---|\n");
    for d in &summary.derivations {
        md.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            d.equation,
            d.statement.replace('|', "\\|"),
            d.printed.clone().unwrap_or_else(|| "—".into()),
            d.corrected
        ));
    }
    md
}

/// Writes the paper's 17 figures of the Section 5 runs.
pub fn write_paper_figures(dir: &Path, runs: &BTreeMap<String, RunOutcome>) -> Result<(), String> {
    let get = |n: &str| runs.get(n).ok_or_else(|| format!("run {n} missing"));
    let (c1, c2, dist, ftdo, ftuo) = (
        get("ismc-case1")?,
        get("ismc-case2")?,
        get("ismc-disturbed")?,
        get("ftdo-ismc")?,
        get("ftuo-ismc")?,
    );
    fn dr<'a>(r: &'a RunOutcome, name: &'a str, color: plotters::style::RGBColor) -> Drawn<'a> {
        Drawn {
            trace: &r.trace,
            name,
            color,
        }
    }
    let tf = |r: &RunOutcome| -> Vec<(f64, String)> {
        match r.summary.bounds.total {
            Some(t) => vec![
                (t, format!("T_f = {t:.2} s")),
                (
                    r.summary.bounds.reaching,
                    format!("T₀ = {:.2} s", r.summary.bounds.reaching),
                ),
            ],
            None => vec![(
                r.summary.bounds.reaching + r.summary.bounds.lemma1,
                format!(
                    "T₁ + t_f = {:.2} s (t₁ undefined, γ ≤ 1)",
                    r.summary.bounds.reaching + r.summary.bounds.lemma1
                ),
            )],
        }
    };
    let window = (0.0, 15.0);
    let figs = vec![
        paper_figures::planar(
            1,
            "Planar trajectory tracking on ISMC",
            &[dr(c1, "ISMC", FIRST)],
        ),
        paper_figures::position(2, "Position tracking on ISMC", &[dr(c1, "ISMC", FIRST)]),
        paper_figures::velocity(3, "Velocity tracking on ISMC", &[dr(c1, "ISMC", FIRST)]),
        paper_figures::position_errors(
            4,
            "Position tracking errors on ISMC with different conditions",
            &[dr(c1, "case 1", FIRST), dr(c2, "case 2", SECOND)],
            &tf(c1),
            window,
        ),
        paper_figures::velocity_errors(
            5,
            "Velocity tracking errors on ISMC with different conditions",
            &[dr(c1, "case 1", FIRST), dr(c2, "case 2", SECOND)],
            &tf(c1),
            window,
        ),
        paper_figures::input(6, "Control input on ISMC", &dr(c1, "ISMC", FIRST), window),
        paper_figures::planar(
            7,
            "Planar trajectory tracking on ISMC and FTDO-ISMC",
            &[dr(dist, "ISMC", FIRST), dr(ftdo, "FTDO-ISMC", SECOND)],
        ),
        paper_figures::position(
            8,
            "Position tracking on ISMC and FTDO-ISMC",
            &[dr(dist, "ISMC", FIRST), dr(ftdo, "FTDO-ISMC", SECOND)],
        ),
        paper_figures::velocity(
            9,
            "Velocity tracking on ISMC and FTDO-ISMC",
            &[dr(dist, "ISMC", FIRST), dr(ftdo, "FTDO-ISMC", SECOND)],
        ),
        paper_figures::position_errors(
            10,
            "Position tracking errors on ISMC and FTDO-ISMC",
            &[dr(dist, "ISMC", FIRST), dr(ftdo, "FTDO-ISMC", SECOND)],
            &tf(ftdo),
            window,
        ),
        paper_figures::velocity_errors(
            11,
            "Velocity tracking errors on ISMC and FTDO-ISMC",
            &[dr(dist, "ISMC", FIRST), dr(ftdo, "FTDO-ISMC", SECOND)],
            &tf(ftdo),
            window,
        ),
        paper_figures::estimate(
            12,
            "External disturbances and their estimations on FTDO-ISMC",
            &dr(ftdo, "FTDO-ISMC", SECOND),
            "d",
            &[],
        ),
        paper_figures::input(
            13,
            "Control input under FTDO-ISMC",
            &dr(ftdo, "FTDO-ISMC", SECOND),
            window,
        ),
        paper_figures::planar(
            14,
            "Planar trajectory tracking",
            &[dr(ftuo, "FTUO-ISMC", FIRST)],
        ),
        paper_figures::position(
            15,
            "Position tracking on FTUO-ISMC",
            &[dr(ftuo, "FTUO-ISMC", FIRST)],
        ),
        paper_figures::velocity(
            16,
            "Velocity tracking on FTUO-ISMC",
            &[dr(ftuo, "FTUO-ISMC", FIRST)],
        ),
        paper_figures::estimate(
            17,
            "Unknown disturbance and its estimation on FTUO-ISMC",
            &dr(ftuo, "FTUO-ISMC", FIRST),
            "Φ",
            &[],
        ),
    ];
    for f in &figs {
        figures::write_figure(dir, f)?;
    }
    Ok(())
}

/// Errors of the report commands.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A run failed.
    #[error("run {run}: {error}")]
    Run {
        /// Run name.
        run: String,
        /// The failure.
        error: SimulationError,
    },
    /// Writing a file failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
}

fn write(path: &Path, text: &str) -> Result<(), ReportError> {
    std::fs::write(path, text).map_err(|e| ReportError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

fn mkdir(path: &Path) -> Result<(), ReportError> {
    std::fs::create_dir_all(path).map_err(|e| ReportError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

fn integration(config: &SimConfig) -> BTreeMap<String, serde_json::Value> {
    [
        (
            "method",
            serde_json::json!(
                "classical RK4, fixed step, laws and observers evaluated in every stage"
            ),
        ),
        ("step", serde_json::json!(config.step)),
        ("horizon", serde_json::json!(config.horizon)),
        ("record_interval", serde_json::json!(config.record_interval)),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

/// Runs `scenarios`, writes traces, summary and report into `out`, and returns
/// the outcomes. `progress` is told of each step.
pub fn run_all(
    scenarios: &[Scenario],
    out: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<(BTreeMap<String, RunOutcome>, Summary), ReportError> {
    mkdir(&out.join("traces"))?;
    let mut certificates = BTreeMap::new();
    let mut outcomes = BTreeMap::new();
    for (k, sc) in scenarios.iter().enumerate() {
        progress(&format!(
            "[{}/{}] {}: {} s at step {} s, and at {} s for step halving",
            k + 1,
            scenarios.len(),
            sc.name,
            sc.sim.horizon,
            sc.sim.step,
            sc.sim.step / 2.0
        ));
        let outcome = run_scenario(sc, &mut certificates).map_err(|error| ReportError::Run {
            run: sc.name.clone(),
            error,
        })?;
        write(
            &out.join("traces").join(format!("{}.csv", sc.name)),
            &csv::trace_csv(&outcome.trace, 1),
        )?;
        outcomes.insert(sc.name.clone(), outcome);
    }
    let runs: BTreeMap<String, RunSummary> = outcomes
        .iter()
        .map(|(k, v)| (k.clone(), v.summary.clone()))
        .collect();
    let paper = scenarios
        .iter()
        .all(|s| Scenario::preset(&s.name).as_ref() == Some(s));
    let (fixed_time, observer_variants) = if paper && scenarios.len() > 1 {
        progress("fixed-time claims over decades of initial error; gamma = 1.5 observer variants");
        let variants = ["ftdo-ismc", "ftuo-ismc"]
            .iter()
            .filter(|r| runs.contains_key(**r))
            .map(|r| {
                observer_variant(r).map_err(|error| ReportError::Run {
                    run: format!("{r} (gamma = 1.5)"),
                    error,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        (fixed_time_evidence(&certificates, &runs), variants)
    } else {
        (Vec::new(), Vec::new())
    };
    let summary = Summary {
        schema: 2,
        integration: integration(&scenarios[0].sim),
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
        derivations: derivations(),
    };
    write(
        &out.join("summary.json"),
        &(serde_json::to_string_pretty(&summary).expect("summary serialises") + "\n"),
    )?;
    write(&out.join("report.md"), &markdown(&summary))?;
    Ok((outcomes, summary))
}

/// `reproduce`: the five Section 5 runs, their 17 figures, report and summary.
pub fn reproduce(out: &Path, progress: &mut dyn FnMut(&str)) -> Result<Summary, ReportError> {
    let scenarios: Vec<Scenario> = SECTION5_RUNS
        .iter()
        .map(|n| Scenario::preset(n).expect("preset"))
        .collect();
    let (outcomes, summary) = run_all(&scenarios, out, progress)?;
    progress("figures 1-17 (SVG and PNG)");
    let dir = out.join("figures");
    mkdir(&dir)?;
    write_paper_figures(&dir, &outcomes).map_err(|message| ReportError::Io {
        path: dir.display().to_string(),
        message,
    })?;
    Ok(summary)
}

/// `simulate`: one user scenario, its trace, figures, report and summary.
pub fn simulate(
    scenario: &Scenario,
    out: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<Summary, ReportError> {
    let (outcomes, summary) = run_all(std::slice::from_ref(scenario), out, progress)?;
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
        .map(|t| vec![(t, format!("T_f = {t:.2} s"))])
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
        let symbol = if scenario.law == Law::FtuoIsmc {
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
        figures::write_figure(&dir, f).map_err(|message| ReportError::Io {
            path: dir.display().to_string(),
            message,
        })?;
    }
    Ok(summary)
}
