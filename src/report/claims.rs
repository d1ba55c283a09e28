//! Claim judging: each claim of the paper, its verdict computed from the
//! measured runs and sweeps by the functions of [`crate::analysis::verdict`], with the
//! thresholds of one [`Criteria`], and its evidence in numbers.

use std::collections::BTreeMap;

use super::{Claim, ClaimEvidence, RunSummary, SweepClaim};
use crate::analysis::verdict::{
    all_below, converged_below, level_key, similar, within, Criteria, Verdict,
};
use crate::decades::Growth;
use crate::scenario::Preset;

/// When a run tracked to a level: both ‖η_e‖∞ and ‖σ_e‖∞ below it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Tracking {
    /// The level was not among the run's measured settling levels.
    NotMeasured,
    /// η_e or σ_e did not settle by the horizon.
    NotSettled,
    /// Both settled; the later of the two times (s).
    SettledAt(f64),
}

impl Tracking {
    /// The settling time, if there is one.
    fn time(self) -> Option<f64> {
        match self {
            Tracking::SettledAt(t) => Some(t),
            Tracking::NotMeasured | Tracking::NotSettled => None,
        }
    }
}

/// When `run` tracked to `level` ([`Tracking`]).
pub(crate) fn tracking_time(run: &RunSummary, level: f64) -> Tracking {
    let k = level_key(level);
    let (Some(eta), Some(sigma)) = (
        run.metrics.settling_time.eta.get(&k),
        run.metrics.settling_time.sigma.get(&k),
    ) else {
        return Tracking::NotMeasured;
    };
    match eta.zip(*sigma) {
        Some((a, b)) => Tracking::SettledAt(a.max(b)),
        None => Tracking::NotSettled,
    }
}

/// [`within`] for a tracking time that may not have been measured (not checkable).
fn tracked_within(time: Tracking, bound: Option<f64>) -> Verdict {
    match time {
        Tracking::NotMeasured => Verdict::NotCheckable,
        t => within(t.time(), bound),
    }
}

fn fmt_opt(t: Option<f64>) -> String {
    t.map(|v| format!("{v:.2} s"))
        .unwrap_or_else(|| "not settled".into())
}

/// The claims of the paper, judged on the Section 5 runs.
pub fn judge(runs: &BTreeMap<String, RunSummary>, criteria: &Criteria) -> Vec<Claim> {
    let mut claims = Vec::new();
    if let (Some(c1), Some(c2)) = (
        runs.get(Preset::IsmcCase1.name()),
        runs.get(Preset::IsmcCase2.name()),
    ) {
        let t0 = c1.bounds.reaching;
        let reached = Verdict::all([c1, c2].map(|r| within(r.metrics.surface_time, Some(t0))));
        claims.push(Claim {
            id: "ismc-reaching".into(),
            source: "Theorem 1, (25)-(27), Lemma 2".into(),
            claim: "ISMC brings s to 0 within T0".into(),
            verdict: reached,
            evidence: format!(
                "|s|inf < {:e} from {} (case 1, s(0) = 0 exactly) and {} (case 2); T0 = {t0:.3} s",
                criteria.surface_level,
                fmt_opt(c1.metrics.surface_time),
                fmt_opt(c2.metrics.surface_time)
            ),
        });
        let level = criteria.ismc_tracking_level;
        let tf1 = c1.bounds.total;
        let (ma, mb) = (tracking_time(c1, level), tracking_time(c2, level));
        let converged = Verdict::all([tracked_within(ma, tf1), tracked_within(mb, tf1)]);
        let (a, b) = (ma.time(), mb.time());
        let tf1 = tf1.unwrap_or(f64::INFINITY);
        claims.push(Claim {
            id: "ismc-fixed-time".into(),
            source: "Theorem 1".into(),
            claim: "eta_e and sigma_e converge within T_f1 = T0 + t_f".into(),
            verdict: converged,
            evidence: format!("|eta_e|, |sigma_e| < {level:e} from {} (case 1) and {} (case 2); T_f1 = {:.3} + {:.3} = {tf1:.3} s", fmt_opt(a), fmt_opt(b), c1.bounds.reaching, c1.bounds.lemma1),
        });
        let measured = |t: Tracking| t != Tracking::NotMeasured;
        let alike = match (measured(ma), measured(mb)) {
            (true, true) => Verdict::all([similar(a, b, criteria.similarity_fraction), converged]),
            _ => Verdict::NotCheckable,
        };
        claims.push(Claim {
            id: "initial-condition-independence".into(),
            source: "Section 5.1, Figures 4-5".into(),
            claim: "the convergence time is similar for different initial states".into(),
            verdict: alike,
            evidence: format!(
                "settling to {level:e}: {} vs {} (within {:.0}% and both below T_f1 = {tf1:.2} s required)",
                fmt_opt(a),
                fmt_opt(b),
                100.0 * criteria.similarity_fraction
            ),
        });
    }
    for (run, id, source, what, reference) in [
        (
            Preset::FtdoIsmc.name(),
            "ftdo",
            "Section 5.2, Figure 12; Theorem 2",
            "the FTDO estimates d(t) accurately",
            Preset::IsmcDisturbed.name(),
        ),
        (
            Preset::FtuoIsmc.name(),
            "ftuo",
            "Section 5.3, Figure 17; Theorem 3",
            "the FTUO estimates the lumped disturbance Phi",
            Preset::IsmcDisturbed.name(),
        ),
    ] {
        let Some(r) = runs.get(run) else { continue };
        let Some(o) = &r.metrics.observer else {
            continue;
        };
        let rel: [f64; 3] = core::array::from_fn(|i| o.band[i] / o.peak_truth[i].max(1e-12));
        let accurate = all_below(&rel, &[criteria.estimation_band_fraction; 3]);
        claims.push(Claim {
            id: format!("{id}-estimation"),
            source: source.into(),
            claim: what.into(),
            verdict: accurate,
            evidence: format!(
                "post-convergence band |x - x_hat| = [{:.3}, {:.3}, {:.4}] ({:.1}%, {:.1}%, {:.2}% of peak |x|), reached by [{}, {}, {}]; the band is the RK4 discretisation of the sign() switching and shrinks with the step (h^0.5 on the gamma = 0.3 axes)",
                o.band[0], o.band[1], o.band[2], 100.0 * rel[0], 100.0 * rel[1], 100.0 * rel[2],
                fmt_opt(o.convergence_time[0]), fmt_opt(o.convergence_time[1]), fmt_opt(o.convergence_time[2])
            ),
        });
        let undefined = r
            .bounds
            .observer_undefined
            .as_ref()
            .map(|w| w.iter().flatten().cloned().collect::<Vec<_>>())
            .unwrap_or_default();
        claims.push(Claim {
            id: format!("{id}-fixed-time-observer"),
            source: "after (30) / (38)".into(),
            claim: format!("{}: the observer error is zero after the fixed time t1 (t2)", id.to_uppercase()),
            // Per axis: measured within the bound, not checkable where it is
            // undefined; a defined axis that fails fails the claim.
            verdict: {
                let bounds = r.bounds.observer.unwrap_or([None; 3]);
                Verdict::all((0..3).map(|i| within(o.convergence_time[i], bounds[i])))
            },
            evidence: if undefined.is_empty() {
                format!(
                    "measured convergence (|x - x_hat| <= 2 x band) [{}, {}, {}] against the bounds [{}, {}, {}]",
                    fmt_opt(o.convergence_time[0]), fmt_opt(o.convergence_time[1]), fmt_opt(o.convergence_time[2]),
                    fmt_opt(r.bounds.observer.and_then(|b| b[0])), fmt_opt(r.bounds.observer.and_then(|b| b[1])), fmt_opt(r.bounds.observer.and_then(|b| b[2]))
                )
            } else {
                format!("the bound is undefined for the paper's own gains: {}; the guarantee needs gamma > 1 (errata E8)", undefined.join("; "))
            },
        });
        let Some(a) = r.metrics.assumption.as_ref() else {
            continue;
        };
        // The verdict from the step study where it was made (h … h/16 by
        // default, `ReportOptions`): per
        // axis, fails if the exact t = 0 value already reaches β, else decided
        // only where the series is asymptotic and its bracket lies on one side.
        let (verdict, how) = match &r.step_convergence {
            Some(c) => {
                let per_axis: [Verdict; 3] = core::array::from_fn(|i| {
                    converged_below(&c.sup_rate[i], c.initial_rate[i], a.beta[i])
                });
                let axis = |i: usize| {
                    let x = &c.sup_rate[i];
                    format!(
                        "axis {}: {} at h = {:e} … h/{} ({}), |rate(0)| = {:.3}: {}",
                        i + 1,
                        x.values
                            .iter()
                            .map(|v| format!("{v:.3}"))
                            .collect::<Vec<_>>()
                            .join(", "),
                        c.steps[0],
                        1 << (c.steps.len() - 1),
                        match x.extrapolated {
                            Some(v) if x.asymptotic => format!("h -> 0 estimate {v:.3}"),
                            _ => "not in the asymptotic range".to_string(),
                        },
                        c.initial_rate[i],
                        per_axis[i]
                    )
                };
                (
                    Verdict::all(per_axis),
                    format!("; {}", (0..3).map(axis).collect::<Vec<_>>().join("; ")),
                )
            }
            None => (all_below(&a.sup_rate, &a.beta), String::new()),
        };
        claims.push(Claim {
            id: format!("{id}-assumption-{}", a.assumption),
            source: format!("Assumption {}", a.assumption),
            claim: format!("sup |d/dt {}_i| < beta_i", o.estimates),
            verdict,
            evidence: format!("beta [{}, {}, {}]{how}", a.beta[0], a.beta[1], a.beta[2]),
        });
        let level = criteria.observer_tracking_level;
        let measured = tracking_time(r, level);
        let tracked = measured.time();
        let comparison = runs
            .get(reference)
            .map(|q| format!(", against {:.2e} for {reference} (the ISMC of 5.2: rho = 0.7, alpha = 0.5, no estimate)", q.metrics.final_error.get("eta").copied().unwrap_or(f64::NAN)))
            .unwrap_or_default();
        claims.push(Claim {
            id: format!("{id}-ismc-tracking"),
            source: source.into(),
            claim: format!(
                "{}-ISMC tracks the desired trajectory under the disturbance",
                id.to_uppercase()
            ),
            verdict: match measured {
                Tracking::NotMeasured => Verdict::NotCheckable,
                t => Verdict::from_bool(t.time().is_some()),
            },
            evidence: format!(
                "|eta_e|, |sigma_e| < {level:e} from {}; final |eta_e| = {:.2e}{comparison}",
                fmt_opt(tracked),
                r.metrics
                    .final_error
                    .get("eta")
                    .copied()
                    .unwrap_or(f64::NAN)
            ),
        });
        let chat = r.metrics.chattering_ratio;
        claims.push(Claim {
            id: format!("{id}-chattering-free"),
            source: "Abstract, Section 4.3".into(),
            claim: format!("{}-ISMC: the control input is chattering-free", id.to_uppercase()),
            verdict: all_below(&chat, &[criteria.chattering_ratio_limit; 3]),
            evidence: format!("TV(tau_i) / TV(0.5 s moving average of tau_i) over [10 s, end] = [{:.1}, {:.1}, {:.1}] (1 for a smooth input; < {} required); total variation [{:.0}, {:.0}, {:.0}]", chat[0], chat[1], chat[2], criteria.chattering_ratio_limit, r.metrics.total_variation_tau[0], r.metrics.total_variation_tau[1], r.metrics.total_variation_tau[2]),
        });
    }
    claims
}

/// A fixed-time claim of the paper, judged on the decade sweeps.
pub(crate) struct FixedTimeClaim {
    /// The claim's id in `summary.json`; a sweep is evidence for the claim
    /// its `claim_id` names.
    pub(crate) id: SweepClaim,
    /// Where the paper makes it.
    pub(crate) source: &'static str,
    /// What it claims.
    pub(crate) claim: &'static str,
}

/// The fixed-time claims.
pub(crate) const FIXED_TIME_CLAIMS: [FixedTimeClaim; 3] = [
    FixedTimeClaim {
        id: SweepClaim::LawsFixedTime,
        source: "Lemma 1, Lemma 2, Theorems 1-2",
        claim: "the convergence time of the corrected Lemma 1 law, the reaching law and the ISMC and FTDO-ISMC closed loops stays bounded as the initial error grows",
    },
    FixedTimeClaim {
        id: SweepClaim::ObserversFixedTime,
        source: "after (30) and (38), Theorems 2-3",
        claim: "the observer errors vanish in a time independent of the initial estimation error",
    },
    FixedTimeClaim {
        id: SweepClaim::PrintedLemma1,
        source: "(2) as printed (errata E1)",
        claim: "the printed law (2) is fixed-time",
    },
];

/// Claims of fixed-time convergence judged on the decade sweeps: the laws
/// (Lemma 1, reaching law, closed loop) and the observers (30)/(38).
pub fn fixed_time_claims(evidence: &[ClaimEvidence]) -> Vec<Claim> {
    let mut claims = Vec::new();
    for FixedTimeClaim { id, source, claim } in FIXED_TIME_CLAIMS {
        let picked: Vec<&Growth> = evidence
            .iter()
            .filter(|e| e.claim_id == id)
            .map(|e| &e.sweep)
            .collect();
        if picked.is_empty() {
            continue;
        }
        let failing: Vec<String> = picked
            .iter()
            .filter(|g| g.verdict != Verdict::Holds)
            .map(|g| format!("{}: {}", g.claim, g.evidence))
            .collect();
        claims.push(Claim {
            id: id.id().into(),
            source: source.into(),
            claim: claim.into(),
            verdict: Verdict::all(picked.iter().map(|g| g.verdict)),
            evidence: if failing.is_empty() {
                format!("{} sweeps over decades of initial error, all within their bounds (see Fixed-time section)", picked.len())
            } else {
                format!("{} of {} sweeps do not hold (grow, or too few decades to tell): {}", failing.len(), picked.len(), failing.join("; "))
            },
        });
    }
    claims
}
