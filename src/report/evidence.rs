//! The evidence for the fixed-time claims: the Lemma 1 t_f certificate
//! (errata E15, R6) of each law's gains and the decade sweeps of Lemma 1,
//! the reaching law (25), the closed loops (Theorems 1–3) and the observers
//! (30), (38).

use std::collections::BTreeMap;

use rayon::prelude::*;

use super::schema::{ClaimEvidence, RunOutcome, SweepClaim};
use crate::analysis::certificate::{
    standard_lemma1_certificate, SettlingCertificate, CERTIFICATE_TOLERANCE,
};
use crate::analysis::metrics::AssumptionCheck;
use crate::control::{EstimateKind, FixedTimeLaw, Lemma1Form, ObserverLaw};
use crate::decades::{
    closed_loop_growth, lemma1_growth, observer_growth, reaching_growth, ClosedLoopSweep,
    ErrorKind, Growth, Lemma1Sweep, ObserverErrorSweep,
};
use crate::scenario::Preset;
use crate::scenario::Scenario;
use crate::sim::SimulationError;

/// κ of the observer bound after (30)/(38) for one run: |aᵢωᵢ| of the
/// disturbance model for the FTDO (Assumption 1), where the model gives it;
/// otherwise (the FTUO's Φ, Assumption 2) the measured sup rate.
pub(super) fn observer_rate_bound(
    estimate: Option<EstimateKind>,
    model_bound: Option<nalgebra::Vector3<f64>>,
    measured: &AssumptionCheck,
) -> nalgebra::Vector3<f64> {
    match (estimate, model_bound) {
        (Some(EstimateKind::Disturbance), Some(k)) => k,
        _ => nalgebra::Vector3::from(measured.sup_rate),
    }
}

/// The error of an experiment that needs an observer run and got another
/// (the report hands it only its observer runs).
pub(super) fn not_an_observer_run(_name: &str) -> SimulationError {
    SimulationError::Invariant("an observer experiment was handed a run without an observer")
}

/// The fixed-time claims tested over decades of initial error, on the runs
/// of `outcomes` (their scenarios, not presets looked up by name); `progress`
/// is told of each sweep.
pub(crate) fn fixed_time_evidence(
    certificates: &BTreeMap<String, SettlingCertificate>,
    outcomes: &BTreeMap<String, RunOutcome>,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<ClaimEvidence>, SimulationError> {
    let mut out = Vec::new();
    let tagged = |sweep: Growth, claim_id: SweepClaim| ClaimEvidence { claim_id, sweep };
    // Out of sample: a direction between the certificate's grid directions
    // (kπ/24) and radii at half decades, out to 10^7.5, past the grid's 1e6.
    let angle = core::f64::consts::PI / 48.0;
    for cert in certificates.values() {
        let law = FixedTimeLaw::new(cert.gains)?;
        let rho = cert.gains.rho;
        progress(&format!(
            "Lemma 1 sweeps, rho = {rho}: corrected and printed (2), 10 half-decades"
        ));
        let sweep = Lemma1Sweep {
            angle,
            decades: (-2, 7),
            offset: 0.5,
            threshold: CERTIFICATE_TOLERANCE,
            horizon: 40.0,
            bound: Some(cert.bound),
        };
        let mut g = tagged(lemma1_growth(&law, &sweep)?, SweepClaim::LawsFixedTime);
        g.sweep.claim = format!("Lemma 1 (corrected (2)), rho = {rho}: x(0) = r(cos pi/48, sin pi/48), off the certificate grid");
        out.push(g);
        let printed = law.with_form(Lemma1Form::Printed);
        let sweep = Lemma1Sweep {
            horizon: 60.0,
            bound: None,
            ..sweep
        };
        let mut g = tagged(lemma1_growth(&printed, &sweep)?, SweepClaim::PrintedLemma1);
        g.sweep.claim =
            format!("Lemma 1 as printed in (2) (no rho' terms), rho = {rho}: same initial states");
        out.push(g);
    }
    for name in [Preset::IsmcCase1.name(), Preset::FtuoIsmc.name()] {
        if let Some(r) = outcomes.get(name) {
            let mut g = tagged(
                reaching_growth(&r.scenario.reaching, -6, 6, r.summary.bounds.reaching),
                SweepClaim::LawsFixedTime,
            );
            g.sweep.claim =
                format!("reaching law (25) with the gains of {name}: s(0) = r, against T0");
            out.push(g);
        }
    }
    // RK4 with the error-scaled step throughout, the ISMC too. With the
    // adaptive descent its position decades took 22 000–77 000 accepted
    // Dormand–Prince steps before the hand-over from r = 0.1 on (the error
    // control stalls on the fractional powers wherever a component crosses
    // 0, at any error size), against 6 400–62 700 RK4 steps for the whole
    // run without it, with the same settling times (measured on the
    // report's decades, 2026-12-15); the sweep took 0.41 s instead of 0.11 s.
    for (name, sweep) in [
        (
            Preset::IsmcCase1.name(),
            ClosedLoopSweep {
                kind: ErrorKind::Position,
                decades: (-2, 4),
                threshold: CERTIFICATE_TOLERANCE,
                horizon: 30.0,
                step: 1e-3,
                adaptive_descent: false,
                bound: None,
            },
        ),
        (
            Preset::IsmcCase1.name(),
            ClosedLoopSweep {
                kind: ErrorKind::Velocity,
                decades: (-2, 4),
                threshold: CERTIFICATE_TOLERANCE,
                horizon: 30.0,
                step: 1e-3,
                adaptive_descent: false,
                bound: None,
            },
        ),
        (
            Preset::FtdoIsmc.name(),
            ClosedLoopSweep {
                kind: ErrorKind::Position,
                decades: (-2, 4),
                threshold: 1e-2,
                horizon: 20.0,
                step: 1e-4,
                adaptive_descent: false,
                bound: None,
            },
        ),
    ] {
        let Some(r) = outcomes.get(name) else {
            continue;
        };
        progress(&format!(
            "closed-loop sweep of {name}: {:?} errors 1e-2..1e4",
            sweep.kind
        ));
        // Judged against the run's total bound: T_f1 for the ISMC; for the
        // FTDO-ISMC it is undefined (γ ≤ 1) and the sweep is judged by its growth.
        let sweep = ClosedLoopSweep {
            bound: r.summary.bounds.total,
            ..sweep
        };
        let built = r.scenario.build()?;
        out.push(tagged(
            closed_loop_growth(name, &built.closed_loop(), &r.scenario.initial, &sweep)?,
            SweepClaim::LawsFixedTime,
        ));
    }
    // The observer error dynamics (30)/(38): chi_1(0) is the initial estimation error.
    // (FTUO axis 1: on axes 2 and 3 the measured sup|Φ̇| exceeds β, Assumption 2 fails.)
    for (run, axis) in [
        (Preset::FtdoIsmc.name(), 0usize),
        (Preset::FtdoIsmc.name(), 1),
        (Preset::FtuoIsmc.name(), 0),
    ] {
        let Some(r) = outcomes.get(run) else { continue };
        let sc = &r.scenario;
        let (Some(g), Some(a)) = (
            sc.law.paper_observer(),
            r.summary.metrics.assumption.as_ref(),
        ) else {
            return Err(not_an_observer_run(run));
        };
        let omega = match sc.disturbance {
            crate::scenario::DisturbanceSpec::Sinusoidal {
                angular_frequency, ..
            } => angular_frequency[axis],
            crate::scenario::DisturbanceSpec::None => 0.0,
        };
        progress(&format!("observer error sweeps, {run} axis {}", axis + 1));
        for gamma in [g.gamma[axis], 1.5] {
            let mut gains = g;
            gains.gamma[axis] = gamma;
            let sweep = ObserverErrorSweep {
                observer: ObserverLaw::Paper(gains),
                axis,
                kappa: a.sup_rate[axis],
                omega,
                phase: 0.0,
                decades: (0, 4),
                threshold: 0.2,
                step: 1e-4,
                bound: None,
            };
            let mut e = tagged(observer_growth(&sweep)?, SweepClaim::ObserversFixedTime);
            e.sweep.claim = format!("{run} observer error, axis {}: {}", axis + 1, e.sweep.claim);
            out.push(e);
        }
    }
    Ok(out)
}

/// The key of a run's Lemma 1 certificate in the report: ϱ alone for the
/// paper's k = 5 gains, ϱ and the gains otherwise.
pub(crate) fn certificate_key(gains: &crate::control::FixedTimeGains) -> String {
    if *gains == crate::control::FixedTimeGains::uniform(gains.rho, 5.0) {
        format!("{}", gains.rho)
    } else {
        format!("{} {:?}", gains.rho, gains)
    }
}

/// The Lemma 1 certificates of `scenarios`, one per distinct key, computed in
/// parallel.
pub(crate) fn certificates_of(
    scenarios: &[Scenario],
) -> Result<BTreeMap<String, SettlingCertificate>, SimulationError> {
    let mut laws = BTreeMap::new();
    for sc in scenarios {
        laws.entry(certificate_key(&sc.fixed_time))
            .or_insert(sc.fixed_time);
    }
    laws.into_par_iter()
        .map(|(key, gains)| {
            Ok((
                key,
                standard_lemma1_certificate(&FixedTimeLaw::new(gains)?)?,
            ))
        })
        .collect::<Vec<Result<_, SimulationError>>>()
        .into_iter()
        .collect()
}

/// A run whose gains have no certificate (`certificates_of` computes one
/// for every run's gains).
pub(super) fn missing_certificate(_key: &str) -> SimulationError {
    SimulationError::Invariant("no Lemma 1 certificate was computed for a run's gains")
}
