//! Verdict logic fed synthetic measurements: each decision function at its
//! boundary (a time equal to its bound holds, one ulp above fails; a value
//! equal to a strict limit fails), and the report's claims judged on
//! hand-built run summaries, so that a wrong threshold, an inverted
//! comparison or evidence picked for the wrong claim fails here.

use std::collections::BTreeMap;

use asv_fixed_time::analysis::metrics::{
    AssumptionCheck, ObserverMetrics, RunMetrics, SettlingTimes,
};
use asv_fixed_time::decades::assess;
use asv_fixed_time::report::{
    fixed_time_claims, judge, Claim, ClaimEvidence, RunBounds, RunSummary, StepHalving, SweepClaim,
};
use asv_fixed_time::scenario::Law;
use asv_fixed_time::verdict::*;

use Verdict::{Fails, Holds, NotCheckable};

#[test]
fn within_is_inclusive_at_the_bound_and_needs_a_bound() {
    assert_eq!(within(Some(2.0), Some(2.0)), Holds);
    assert_eq!(within(Some(2f64.next_up()), Some(2.0)), Fails);
    assert_eq!(within(None, Some(2.0)), Fails, "not settled is a failure");
    assert_eq!(within(Some(1.0), None), NotCheckable);
    assert_eq!(within(None, None), NotCheckable);
}

#[test]
fn a_conjunction_fails_on_any_failure_and_is_unknown_on_any_unknown() {
    assert_eq!(Verdict::all([Holds, Holds]), Holds);
    assert_eq!(Verdict::all([Holds, NotCheckable]), NotCheckable);
    assert_eq!(Verdict::all([NotCheckable, Fails, Holds]), Fails);
    assert_eq!(Verdict::all([]), NotCheckable, "nothing measured");
    assert_eq!(Verdict::from_bool(true), Holds);
    assert_eq!(Verdict::from_bool(false), Fails);
    assert_eq!(format!("{:<6}|", Holds), "holds |");
    assert_eq!(
        serde_json::to_string(&NotCheckable).unwrap(),
        "\"not checkable\""
    );
}

#[test]
fn similarity_and_strict_limits_at_their_boundaries() {
    assert_eq!(
        similar(Some(0.5), Some(1.0), 0.5),
        Holds,
        "|a − b| = fraction × max"
    );
    assert_eq!(similar(Some(0.5 - 1e-12), Some(1.0), 0.5), Fails);
    assert_eq!(similar(Some(1.0), None, 0.5), Fails);
    assert_eq!(all_below(&[1.0, 2.0], &[1.5, 2.5]), Holds);
    assert_eq!(all_below(&[1.0, 2.5], &[1.5, 2.5]), Fails, "strict");
}

#[test]
fn bounded_growth_with_and_without_a_bound() {
    let t = |v: &[f64]| v.iter().map(|&x| Some(x)).collect::<Vec<_>>();
    // With a bound: every time at most it, every time present.
    assert_eq!(
        bounded_growth(&t(&[1.0, 2.0, 3.0]), Some(3.0), 0.8, 0.0),
        Holds
    );
    assert_eq!(
        bounded_growth(&t(&[1.0, 2.0, 3.0]), Some(2.999), 0.8, 0.0),
        Fails
    );
    assert_eq!(
        bounded_growth(&[Some(1.0), None, Some(2.0)], Some(10.0), 0.8, 0.0),
        Fails
    );
    // Without: the last three increments shrink by the factor (here exact in binary).
    let halving = t(&[0.0, 1.0, 1.5, 1.75, 1.875]);
    assert_eq!(
        bounded_growth(&halving, None, 0.5, 0.0),
        Holds,
        "ratio = 0.5 exactly"
    );
    assert_eq!(bounded_growth(&halving, None, 0.49, 0.0), Fails);
    assert_eq!(
        bounded_growth(&halving, None, 0.49, 0.02),
        Holds,
        "within resolution"
    );
    // A constant increment per decade (the printed (2)) grows without end.
    assert_eq!(
        bounded_growth(&t(&[1.0, 2.67, 4.34, 6.01, 7.68]), None, 0.8, 0.02),
        Fails
    );
    // Saturated times (increments ≈ 0) count as bounded.
    assert_eq!(
        bounded_growth(&t(&[8.0, 8.7, 8.7, 8.7, 8.7]), None, 0.8, 0.02),
        Holds
    );
    // Only the last three increments count: early growth (increments 1, 2, 4,
    // 8, 16) before a shrinking far field (8, 4, 2) is bounded.
    let cumulative: Vec<Option<f64>> = [0.0, 1.0, 2.0, 4.0, 8.0, 16.0, 8.0, 4.0, 2.0]
        .iter()
        .scan(0.0, |acc, d| {
            *acc += d;
            Some(Some(*acc))
        })
        .collect();
    assert_eq!(bounded_growth(&cumulative, None, 0.5, 0.0), Holds);
    // The running maximum decides: a time that oscillates below a fixed
    // maximum is bounded (the raw increments 1, -0.5, 0.5, -0.2, 0.2 would
    // not shrink), a sawtooth whose maximum keeps rising is not.
    assert_eq!(
        bounded_growth(&t(&[1.0, 2.0, 1.5, 2.0, 1.8, 2.0]), None, 0.8, 0.02),
        Holds
    );
    assert_eq!(
        bounded_growth(&t(&[1.0, 3.0, 2.0, 5.0, 4.0, 9.0]), None, 0.8, 0.02),
        Fails
    );
    // A new maximum in the last decade after two flat ones is growth.
    assert_eq!(
        bounded_growth(&t(&[1.0, 2.0, 2.0, 2.0, 2.5]), None, 0.8, 0.02),
        Fails
    );
    // Too few decades for a trend.
    assert_eq!(
        bounded_growth(&t(&[1.0, 2.0, 2.1]), None, 0.8, 0.02),
        NotCheckable
    );
}

#[test]
fn assess_uses_the_report_criteria() {
    let c = Criteria::REPORT;
    let scales = vec![1.0, 10.0, 100.0, 1e3, 1e4];
    // Increments 1, 0.8, 0.64, 0.512: exactly the shrink factor (within resolution).
    let g = assess(
        "x",
        scales.clone(),
        vec![Some(0.0), Some(1.0), Some(1.8), Some(2.44), Some(2.952)],
        1e-3,
        None,
    );
    assert_eq!(g.verdict, Holds, "{}", g.evidence);
    // Increments 1, 0.9, 0.81: above 0.8 by more than the resolution.
    let g = assess(
        "x",
        scales.clone(),
        vec![Some(0.0), Some(1.0), Some(1.9), Some(2.71), Some(3.439)],
        1e-3,
        None,
    );
    assert_eq!(g.verdict, Fails, "{}", g.evidence);
    assert_eq!(c.growth_shrink_factor, 0.8);
    let g = assess("x", scales, vec![Some(1.0); 5], 1e-3, Some(1.0));
    assert_eq!(g.verdict, Holds);
}

/// A run summary with the given times; everything else neutral.
fn run(
    surface: Option<f64>,
    tracking: BTreeMap<&str, Option<f64>>,
    total: Option<f64>,
) -> RunSummary {
    let map: BTreeMap<String, Option<f64>> =
        tracking.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    RunSummary {
        law: Law::Ismc,
        section: "5.1".into(),
        metrics: RunMetrics {
            settling_time: SettlingTimes {
                eta: map.clone(),
                sigma: map,
            },
            surface_time: surface,
            final_error: [("eta".to_string(), 1e-6)].into_iter().collect(),
            peak_tau: [1.0; 3],
            total_variation_tau: [1.0; 3],
            chattering_ratio: [1.0; 3],
            observer: None,
            assumption: None,
        },
        bounds: RunBounds {
            reaching: 1.0,
            reaching_least_upper_bound: 0.8,
            reaching_measured_supremum: 0.8,
            lemma1: 9.0,
            observer: None,
            observer_undefined: None,
            total,
            total_undefined: None,
        },
        step_halving: StepHalving {
            step: 1e-3,
            max_state_difference: 0.0,
            max_input_difference: 0.0,
        },
        step_convergence: None,
        warnings: Vec::new(),
    }
}

fn claim<'a>(claims: &'a [Claim], id: &str) -> &'a Claim {
    claims
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no claim {id}"))
}

fn ismc_runs(case1: RunSummary, case2: RunSummary) -> BTreeMap<String, RunSummary> {
    [
        ("ismc-case1".to_string(), case1),
        ("ismc-case2".to_string(), case2),
    ]
    .into_iter()
    .collect()
}

#[test]
fn the_ismc_claims_at_their_boundaries() {
    let c = Criteria::REPORT;
    let at = |t: f64| BTreeMap::from([("1e-4", Some(t))]);
    // Surface reached exactly at T₀ = 1, tracking exactly at T_f1 = 10: holds.
    let claims = judge(
        &ismc_runs(
            run(Some(1.0), at(10.0), Some(10.0)),
            run(Some(0.5), at(9.5), Some(10.0)),
        ),
        &c,
    );
    assert_eq!(claim(&claims, "ismc-reaching").verdict, Holds);
    assert_eq!(claim(&claims, "ismc-fixed-time").verdict, Holds);
    assert_eq!(
        claim(&claims, "initial-condition-independence").verdict,
        Holds,
        "0.5 ≤ 0.1 × 10"
    );
    // One ulp late on the surface, or on tracking: fails.
    let claims = judge(
        &ismc_runs(
            run(Some(1f64.next_up()), at(10f64.next_up()), Some(10.0)),
            run(Some(0.5), at(8.0), Some(10.0)),
        ),
        &c,
    );
    assert_eq!(claim(&claims, "ismc-reaching").verdict, Fails);
    assert_eq!(claim(&claims, "ismc-fixed-time").verdict, Fails);
    assert_eq!(
        claim(&claims, "initial-condition-independence").verdict,
        Fails,
        "2 > 0.1 × 10"
    );
    // The level the criteria name is the one read: a run measured only at
    // 1e-3 has no 1e-4 time: not checkable (never a panic, never a fail).
    let only_1e3 = || run(Some(0.5), BTreeMap::from([("1e-3", Some(3.0))]), Some(10.0));
    let claims = judge(&ismc_runs(only_1e3(), only_1e3()), &c);
    assert_eq!(claim(&claims, "ismc-fixed-time").verdict, NotCheckable);
    assert_eq!(
        claim(&claims, "initial-condition-independence").verdict,
        NotCheckable
    );
    // Measured but not settled: fails.
    let never = || run(Some(0.5), BTreeMap::from([("1e-4", None)]), Some(10.0));
    let claims = judge(&ismc_runs(never(), never()), &c);
    assert_eq!(claim(&claims, "ismc-fixed-time").verdict, Fails);
    // No T_f1 (undefined): not checkable.
    let claims = judge(
        &ismc_runs(run(Some(0.5), at(3.0), None), run(Some(0.5), at(3.0), None)),
        &c,
    );
    assert_eq!(claim(&claims, "ismc-fixed-time").verdict, NotCheckable);
}

fn observer_run(
    bounds: [Option<f64>; 3],
    converged: [Option<f64>; 3],
    chattering: f64,
) -> RunSummary {
    let mut r = run(Some(1.0), BTreeMap::from([("1e-3", Some(4.0))]), None);
    r.law = Law::FtdoIsmc;
    r.metrics.chattering_ratio = [chattering; 3];
    r.metrics.observer = Some(ObserverMetrics {
        estimates: "d".into(),
        band: [0.1; 3],
        convergence_time: converged,
        peak_truth: [1.0 + 1e-12; 3],
    });
    r.metrics.assumption = Some(AssumptionCheck {
        assumption: "1".into(),
        sup_rate: [2.0, 5.0, 1.0],
        beta: [9.0, 5.0, 3.0],
        holds: [true, false, true],
    });
    r.bounds.observer = Some(bounds);
    r.bounds.observer_undefined = Some(core::array::from_fn(|i| {
        bounds[i].is_none().then(|| "gamma <= 1".to_string())
    }));
    r
}

#[test]
fn the_observer_claims_at_their_boundaries() {
    let c = Criteria::REPORT;
    let judge_one = |r: RunSummary| judge(&BTreeMap::from([("ftdo-ismc".to_string(), r)]), &c);
    // Undefined bounds on every axis: not checkable; band 0.1 of a peak just
    // above 1: below the 10 % criterion; sup rate 5 = β on axis 2: fails
    // (strict); chattering ratio exactly 2: fails (strict).
    let claims = judge_one(observer_run([None; 3], [Some(1.0); 3], 2.0));
    assert_eq!(
        claim(&claims, "ftdo-fixed-time-observer").verdict,
        NotCheckable
    );
    assert_eq!(claim(&claims, "ftdo-estimation").verdict, Holds);
    assert_eq!(claim(&claims, "ftdo-assumption-1").verdict, Fails);
    assert_eq!(claim(&claims, "ftdo-chattering-free").verdict, Fails);
    assert_eq!(claim(&claims, "ftdo-ismc-tracking").verdict, Holds);
    // One defined axis exceeded fails the claim, whatever the others.
    let claims = judge_one(observer_run(
        [Some(1.0), None, None],
        [Some(1.5), Some(0.1), Some(0.1)],
        1.0,
    ));
    assert_eq!(claim(&claims, "ftdo-fixed-time-observer").verdict, Fails);
    assert_eq!(claim(&claims, "ftdo-chattering-free").verdict, Holds);
    // Defined everywhere and met (at equality): holds.
    let claims = judge_one(observer_run([Some(1.0); 3], [Some(1.0); 3], 1.0));
    assert_eq!(claim(&claims, "ftdo-fixed-time-observer").verdict, Holds);
}

fn growth(claim_id: SweepClaim, claim: &str, verdict: Verdict) -> ClaimEvidence {
    let mut g = assess(
        claim,
        vec![1.0, 10.0],
        vec![Some(1.0), Some(1.0)],
        1e-3,
        Some(2.0),
    );
    g.verdict = verdict;
    ClaimEvidence { claim_id, sweep: g }
}

#[test]
fn fixed_time_claims_take_their_evidence_by_id_not_by_prose() {
    // The prose says "printed" and "observer error", the ids say otherwise.
    let evidence = [
        growth(
            SweepClaim::LawsFixedTime,
            "printed observer error sweep",
            Holds,
        ),
        growth(SweepClaim::LawsFixedTime, "another", Holds),
        growth(SweepClaim::PrintedLemma1, "corrected law", Fails),
        // Evidence for a claim that is not a fixed-time one is not taken.
        growth(SweepClaim::BeyondPaperObserver, "observer error", Fails),
    ];
    let claims = fixed_time_claims(&evidence);
    assert_eq!(claim(&claims, "laws-fixed-time").verdict, Holds);
    assert_eq!(claim(&claims, "printed-lemma1").verdict, Fails);
    assert!(
        claims.iter().all(|c| c.id != "observers-fixed-time"),
        "no evidence, no claim"
    );
    let with_failure = [
        growth(SweepClaim::LawsFixedTime, "x", Holds),
        growth(SweepClaim::LawsFixedTime, "y", Fails),
    ];
    assert_eq!(
        claim(&fixed_time_claims(&with_failure), "laws-fixed-time").verdict,
        Fails
    );
}

#[test]
fn converged_below_decides_only_on_an_exact_bound_or_an_asymptotic_bracket() {
    use asv_fixed_time::sim::StepSeries;
    let power = |x0: f64, c: f64| {
        StepSeries::from_halvings(&[x0 + c, x0 + c / 2.0, x0 + c / 4.0, x0 + c / 8.0])
    };
    // Asymptotic, bracket [x0, x0 + c/8] below or above the limit.
    assert_eq!(converged_below(&power(5.0, 1.0), 0.0, 5.2), Holds);
    assert_eq!(
        converged_below(&power(5.0, 1.0), 0.0, 4.9),
        Fails,
        "bracket [5, 5.125] above"
    );
    assert_eq!(
        converged_below(&power(5.0, 1.0), 0.0, 5.1),
        NotCheckable,
        "limit inside the bracket"
    );
    assert_eq!(
        converged_below(&power(5.0, 1.0), 0.0, 5.0),
        Fails,
        "x0 = limit"
    );
    // An exact lower bound at the limit fails whatever the series.
    let erratic = StepSeries::from_halvings(&[9.49, 8.71, 8.29, 8.10, 7.06]);
    assert_eq!(converged_below(&erratic, 7.11, 4.0), Fails);
    assert_eq!(converged_below(&erratic, 4.39, 7.0), NotCheckable);
}

#[test]
fn the_assumption_claim_uses_the_step_study_when_there_is_one() {
    use asv_fixed_time::report::StepConvergence;
    use asv_fixed_time::sim::StepSeries;
    let c = Criteria::REPORT;
    let mut r = observer_run([None; 3], [Some(1.0); 3], 1.0);
    // At h the rates [2, 5, 1] vs β [9, 5, 3] fail on axis 2 (5 = β, strict);
    // the step study says axis 2 converges to 4.5 < 5: the claim holds.
    let flat = |v: f64| StepSeries::from_halvings(&[v, v, v]);
    let falling = StepSeries::from_halvings(&[5.0, 4.75, 4.625, 4.5625]);
    r.step_convergence = Some(StepConvergence {
        steps: vec![1e-3, 5e-4, 2.5e-4, 1.25e-4],
        band: [flat(0.1), flat(0.1), flat(0.1)],
        sup_rate: [flat(2.0), falling, flat(1.0)],
        initial_rate: [0.5, 0.5, 0.5],
    });
    let judged = |r: RunSummary| judge(&BTreeMap::from([("ftdo-ismc".to_string(), r)]), &c);
    assert_eq!(
        claim(&judged(r.clone()), "ftdo-assumption-1").verdict,
        Holds
    );
    // An exact t = 0 rate at β on axis 3 fails it.
    r.step_convergence.as_mut().unwrap().initial_rate[2] = 3.0;
    assert_eq!(claim(&judged(r), "ftdo-assumption-1").verdict, Fails);
}

/// The FTDO's estimation and tracking claims on their Fails side too, and
/// the FTUO's claims through the same judging code (the FTUO run under its
/// own name, estimating Φ, Assumption 2): a band at 10 % of the peak fails
/// (strict), just below holds; tracking that never reaches 1e-3 fails, an
/// unmeasured level is not checkable. Catches claims judged only on the
/// Holds side, a threshold off by its strictness, and an FTUO branch that
/// reads the FTDO's run or names its claims after it.
#[test]
fn both_observer_runs_fail_and_hold_their_estimation_and_tracking_claims() {
    let c = Criteria::REPORT;
    for (name, id, law, estimates, assumption) in [
        ("ftdo-ismc", "ftdo", Law::FtdoIsmc, "d", "1"),
        ("ftuo-ismc", "ftuo", Law::FtuoIsmc, "Phi", "2"),
    ] {
        let judged = |band: f64, tracked: Option<Option<f64>>| {
            let mut r = observer_run([None; 3], [Some(1.0); 3], 1.0);
            r.law = law;
            let o = r.metrics.observer.as_mut().unwrap();
            o.estimates = estimates.into();
            o.band = [0.01, band, 0.01];
            o.peak_truth = [1.0; 3];
            r.metrics.assumption.as_mut().unwrap().assumption = assumption.into();
            let times = match tracked {
                None => BTreeMap::new(),
                Some(t) => BTreeMap::from([("1e-3".to_string(), t)]),
            };
            r.metrics.settling_time.eta = times.clone();
            r.metrics.settling_time.sigma = times;
            judge(&BTreeMap::from([(name.to_string(), r)]), &c)
        };
        let at = |band, tracked, claim_id: &str| {
            let claims = judged(band, tracked);
            assert!(
                claims.iter().all(|k| k.id.starts_with(id)),
                "{name}: {:?}",
                claims.iter().map(|k| &k.id).collect::<Vec<_>>()
            );
            claim(&claims, &format!("{id}-{claim_id}")).verdict
        };
        let fraction = c.estimation_band_fraction;
        assert_eq!(at(fraction, Some(Some(4.0)), "estimation"), Fails, "{name}");
        assert_eq!(
            at(fraction * 0.999, Some(Some(4.0)), "estimation"),
            Holds,
            "{name}"
        );
        assert_eq!(at(0.01, Some(None), "ismc-tracking"), Fails, "{name}");
        assert_eq!(at(0.01, Some(Some(49.0)), "ismc-tracking"), Holds, "{name}");
        assert_eq!(at(0.01, None, "ismc-tracking"), NotCheckable, "{name}");
        let assumed = format!("assumption-{assumption}");
        assert_eq!(at(0.01, Some(Some(4.0)), &assumed), Fails, "{name}");
    }
}
