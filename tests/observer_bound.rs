//! The observer time bound after (30) (and (38)) with the reading of errata E9:
//! undefined for the paper's γ, the reasons it gives with their numbers, and
//! its minimum over ε against a search written here.

use asv_fixed_time::bounds::*;
use asv_fixed_time::control::ObserverGains;
use nalgebra::Vector3;
use proptest::prelude::*;

#[test]
fn observer_bound_is_undefined_for_the_papers_gamma_and_defined_above_one() {
    let kappa = Vector3::new(0.9, 1.8, 0.6) * std::f64::consts::PI;
    for b in observer_time_bounds(&ObserverGains::section_5_2(), &kappa) {
        assert!(
            matches!(b, Err(ObserverBoundUndefined::GammaNotAboveOne(_))),
            "{b:?}"
        );
    }
    // γ = 1.5: minimise the printed bound over ε by scanning, independently of
    // the closed-form ε* the library uses.
    let (l1, l2, g, beta, k) = (6.0, 6.0, 1.5, 9.0, kappa[0]);
    let bound = observer_time_bound(l1, l2, g, beta, k).unwrap();
    let (big_m, m) = (beta - k, beta + k);
    let h = 1.0 / l1 + (2.0 * std::f64::consts::E / (m * l1)).cbrt();
    let factor = 1.0 + 1.0 / (m * (1.0 / big_m - h / l1));
    let scanned = (1..20000)
        .map(|i| 10f64.powf(-4.0 + 8.0 * i as f64 / 20000.0))
        .map(|e| (1.0 / (l2 * (g - 1.0) * e.powf(g - 1.0)) + 2.0 * e.sqrt() / l1) * factor)
        .fold(f64::INFINITY, f64::min);
    assert!(
        (bound - scanned).abs() < 1e-6 * scanned,
        "{bound} vs scanned minimum {scanned}"
    );
    // β ≤ κ: undefined, named.
    assert!(matches!(
        observer_time_bound(6.0, 6.0, 1.5, 4.0, 4.35),
        Err(ObserverBoundUndefined::GainNotAboveRateBound { .. })
    ));
}

/// Why the bound after (30) is undefined, in words that carry the numbers
/// (the report prints them beside each axis): γ ≤ 1 (also at γ = 1), β ≤ κ
/// (also at β = κ), and the last factor 1/M − h(λ₁)/λ₁ ≤ 0, whose value is
/// computed here from the formula (λ₁ = 0.5, β = 9, κ = 1: M = 8, m = 10).
/// Catches a message that drops its numbers or names the wrong one, and a
/// boundary read as `<`.
#[test]
fn an_undefined_observer_bound_says_why_with_its_numbers() {
    use ObserverBoundUndefined::*;
    let gamma = observer_time_bound(6.0, 6.0, 0.9, 9.0, 1.0).unwrap_err();
    assert_eq!(gamma, GammaNotAboveOne(0.9));
    assert_eq!(
        gamma.to_string(),
        "gamma = 0.9 <= 1 (the bound needs gamma > 1)"
    );
    assert_eq!(
        observer_time_bound(6.0, 6.0, 1.0, 9.0, 1.0),
        Err(GammaNotAboveOne(1.0))
    );
    let rate = observer_time_bound(6.0, 6.0, 1.5, 4.0, 4.35).unwrap_err();
    assert_eq!(
        rate,
        GainNotAboveRateBound {
            beta: 4.0,
            kappa: 4.35
        }
    );
    assert_eq!(rate.to_string(), "beta = 4 <= kappa = 4.35");
    assert_eq!(
        observer_time_bound(6.0, 6.0, 1.5, 4.0, 4.0),
        Err(GainNotAboveRateBound {
            beta: 4.0,
            kappa: 4.0
        })
    );
    let expected = 1.0 / 8.0 - (2.0 + (2.0 * std::f64::consts::E / 5.0).cbrt()) / 0.5;
    match observer_time_bound(0.5, 6.0, 1.5, 9.0, 1.0) {
        Err(NonPositiveFactor(v)) => {
            assert!((v - expected).abs() < 1e-14, "{v} vs {expected}");
            assert_eq!(
                NonPositiveFactor(v).to_string(),
                format!("1/M - h(lambda_1)/lambda_1 = {v} <= 0")
            );
            assert!(NonPositiveFactor(v)
                .to_string()
                .starts_with("1/M - h(lambda_1)/lambda_1 = -5.9"));
        }
        other => panic!("expected a non-positive factor, got {other:?}"),
    }
    assert_eq!(
        NotAvailable("no bound for this law").to_string(),
        "no bound for this law"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// The bound after (30) is the minimum over ε > 0 of
    /// (1/(λ₂(γ−1)ε^(γ−1)) + 2ε^(1/2)/λ₁)·factor: found here by a scan of
    /// ln ε and a golden-section refinement, with random gains. (The Section
    /// 5-like case above puts the library's ε* at exactly 1, where a wrong
    /// exponent of ε* or of ε goes unseen: cargo-mutants found eight such.)
    /// Also: the factor is the printed one, with M = β − κ, m = β + κ.
    #[test]
    fn the_observer_bound_is_the_minimum_over_epsilon_for_any_gains(
        lambda_1 in 2.0_f64..20.0, lambda_2 in 0.5_f64..20.0, gamma in 1.05_f64..3.0,
        kappa in 0.1_f64..3.0, margin in 1.0_f64..10.0,
    ) {
        let beta = kappa + margin;
        let Ok(bound) = observer_time_bound(lambda_1, lambda_2, gamma, beta, kappa) else {
            return Ok(());
        };
        let (big_m, m) = (beta - kappa, beta + kappa);
        let h = 1.0 / lambda_1 + (2.0 * std::f64::consts::E / (m * lambda_1)).cbrt();
        let factor = 1.0 + 1.0 / (m * (1.0 / big_m - h / lambda_1));
        let g = |u: f64| {
            let e = u.exp();
            (1.0 / (lambda_2 * (gamma - 1.0) * e.powf(gamma - 1.0)) + 2.0 * e.sqrt() / lambda_1) * factor
        };
        let (lo, hi, n) = (-30.0_f64, 30.0_f64, 6000);
        let best = (0..=n).map(|i| lo + (hi - lo) * i as f64 / n as f64)
            .min_by(|a, b| g(*a).total_cmp(&g(*b))).unwrap();
        let (mut a, mut b) = (best - 0.01, best + 0.01);
        let ratio = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..100 {
            let (c, d) = (b - ratio * (b - a), a + ratio * (b - a));
            if g(c) < g(d) { b = d } else { a = c }
        }
        let minimum = g(0.5 * (a + b));
        prop_assert!((bound - minimum).abs() <= 1e-12 * minimum, "{bound} vs minimum {minimum}");
    }
}

/// The post-convergence band of `measure` is max |x − x̂| over the second
/// half of the record (`Criteria::REPORT.observer_band_from` = ½), written
/// here from the trace's own samples: an error read as x + x̂ instead
/// (cargo-mutants' survivor in `metrics.rs`) would give about twice the
/// peak disturbance, not the band.
#[test]
fn the_band_is_the_largest_estimation_error_over_the_second_half() {
    use asv_fixed_time::analysis::metrics::measure;
    let sc = asv_fixed_time::scenario::Scenario::preset("ftdo-ismc").unwrap();
    let config = asv_fixed_time::sim::SimConfig {
        horizon: 10.0,
        ..sc.sim
    };
    let trace = sc.run_with(&config).unwrap();
    let m = measure(&trace, sc.law.paper_observer().map(|g| g.beta));
    let band = m.observer.expect("an observer run has a band").band;
    let half = trace.samples.len() / 2;
    for (i, got) in band.iter().enumerate() {
        let want = trace.samples[half..]
            .iter()
            .map(|p| (p.disturbance[i] - p.controller.estimate()[i]).abs())
            .fold(0.0, f64::max);
        assert_eq!(*got, want, "axis {}", i + 1);
        assert!(
            want < 1.0,
            "axis {}: the estimate has not converged ({want})",
            i + 1
        );
    }
}
