//! The paper's time bounds as certificates (issue: bounds), on their own and
//! on the Section 5 runs.

use asv_fixed_time::bounds::*;
use asv_fixed_time::control::*;
use asv_fixed_time::growth::{
    lemma1_growth, observer_growth, Growth, Lemma1Sweep, ObserverErrorSweep,
};
use asv_fixed_time::report::measurement::measure;
use asv_fixed_time::scenario::Scenario;
use asv_fixed_time::sim::{StepSeries, STEP_LEVELS};
use nalgebra::Vector3;
use proptest::prelude::*;

fn section5_reaching() -> [ReachingGains; 3] {
    [
        ReachingGains {
            xi_1: 3.0,
            xi_2: 3.0,
            alpha: 0.5,
            beta: 2.0,
        },
        ReachingGains {
            xi_1: 4.0,
            xi_2: 4.0,
            alpha: 0.5,
            beta: 2.0,
        },
        ReachingGains {
            xi_1: 4.0,
            xi_2: 4.0,
            alpha: 0.1,
            beta: 2.0,
        },
    ]
}

/// Time for the scalar (25) to bring |s| below 1e-10 from s0: the law's
/// reaching term integrated by the adaptive pair (`studies::measured_reaching_time`).
fn integrated_reaching_time(g: &ReachingGains, s0: f64) -> f64 {
    let t = asv_fixed_time::growth::measured_reaching_time(g, s0).unwrap();
    assert!(t.is_finite(), "s0 = {s0}: not reached within 10 T0");
    t
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn every_component_of_s_reaches_zero_before_t0(exponent in -6.0_f64..6.0, negative in any::<bool>(), which in 0usize..3) {
        // Lemma 2 on (27) per component: the reaching time from any s(0) is below T₀.
        let g = section5_reaching()[which];
        let s0 = if negative { -1.0 } else { 1.0 } * 10f64.powf(exponent);
        let t0 = reaching_time_bound(&g);
        let exact = exact_reaching_time(&g, s0);
        let integrated = integrated_reaching_time(&g, s0);
        prop_assert!(integrated <= t0, "s0 = {s0:e}: reached at {integrated} > T0 = {t0}");
        prop_assert!(exact <= t0, "s0 = {s0:e}: exact time {exact} > T0 = {t0}");
        // The quadrature and the integration agree (the last 1e-10 costs < 1e-3 s).
        prop_assert!((exact - integrated).abs() < 2e-3 + 1e-4 * exact, "quadrature {exact} vs integration {integrated}");
    }

    #[test]
    fn t0_bounds_the_exact_reaching_time_for_any_gains(alpha in 0.05_f64..0.95, beta in 1.05_f64..4.0, xi_1 in 0.5_f64..10.0, xi_2 in 0.5_f64..10.0, exponent in -6.0_f64..6.0) {
        let g = ReachingGains { xi_1, xi_2, alpha, beta };
        let t = exact_reaching_time(&g, 10f64.powf(exponent));
        prop_assert!(t <= reaching_time_supremum(&g) * (1.0 + 1e-9));
        prop_assert!(reaching_time_supremum(&g) <= reaching_time_bound(&g), "sup {} > T0 {}", reaching_time_supremum(&g), reaching_time_bound(&g));
    }
}

#[test]
fn t0_of_the_section_5_gains() {
    // T₀ = 1/(2^((α−1)/2) ξ₁(1−α)) + 1/(2^((β−1)/2) ξ₂(β−1)), by hand:
    let by_hand = |xi: f64, a: f64| {
        1.0 / (2f64.powf((a - 1.0) / 2.0) * xi * (1.0 - a)) + 1.0 / (2f64.sqrt() * xi)
    };
    let [a, b, c] = section5_reaching();
    assert!((reaching_time_bound(&a) - by_hand(3.0, 0.5)).abs() < 1e-14);
    assert!((reaching_time_bound(&a) - 1.0286).abs() < 1e-4);
    assert!((reaching_time_bound(&b) - 0.7714).abs() < 1e-4);
    assert!((reaching_time_bound(&c) - 0.5563).abs() < 1e-4);
}

#[test]
fn lemma1_certificate_matches_bi_limit_homogeneity() {
    // The far-field increment ratio per decade is ≈ 10^(−κ∞), κ∞ = (1−ϱ)/(2−ϱ).
    // (Its numbers against an independent implementation: tests/certificate.rs.)
    for rho in [0.7, 0.3] {
        let cert = crate::common::section5_certificate(rho);
        let kappa_inf = (1.0 - rho) / (2.0 - rho);
        let q = 10f64.powf(-kappa_inf);
        assert!(
            (cert.tail_ratio - q).abs() < 0.15 * q,
            "rho {rho}: measured ratio {} vs 10^-kappa_inf = {q}",
            cert.tail_ratio
        );
        assert!(cert.bound >= cert.grid_supremum);
        // The supremum is found in the far field, not at a small state.
        assert!(
            cert.argmax.0.hypot(cert.argmax.1) >= 1e5,
            "{:?}",
            cert.argmax
        );
    }
}

#[test]
fn printed_lemma1_is_not_fixed_time_and_corrected_is() {
    // errata E1: without the ϱ' terms the settling time keeps growing by a
    // constant ≈ ln 10 / 1.38 s per decade (the linear terms dominate far away).
    let law = FixedTimeLaw::new(FixedTimeGains::uniform(0.7, 5.0)).unwrap();
    // Off the certificate's grid (direction π/48, half decades out to 10^7.5):
    // the corrected law stays below the certified t_f.
    let t_f = crate::common::section5_certificate(0.7).bound;
    let angle = std::f64::consts::PI / 48.0;
    let sweep = Lemma1Sweep {
        angle,
        decades: (-2, 7),
        offset: 0.5,
        threshold: 1e-4,
        horizon: 40.0,
        bound: Some(t_f),
    };
    let corrected = lemma1_growth(&law, &sweep).unwrap();
    let printed = lemma1_growth(
        &law.with_form(Lemma1Form::Printed),
        &Lemma1Sweep {
            horizon: 60.0,
            bound: None,
            ..sweep
        },
    )
    .unwrap();
    assert_eq!(
        corrected.verdict,
        asv_fixed_time::verdict::Verdict::Holds,
        "{}",
        corrected.evidence
    );
    assert_eq!(
        printed.verdict,
        asv_fixed_time::verdict::Verdict::Fails,
        "{}",
        printed.evidence
    );
    let last = |g: &asv_fixed_time::growth::Growth| g.times.last().unwrap().unwrap();
    assert!(
        last(&printed) > 15.0 && last(&corrected) < t_f,
        "printed {} corrected {}",
        last(&printed),
        last(&corrected)
    );
    let n = printed.times.len();
    let increment = printed.times[n - 1].unwrap() - printed.times[n - 2].unwrap();
    assert!(
        (increment - 10f64.ln() / 1.382).abs() < 0.2,
        "printed increment per decade {increment}"
    );
}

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

/// The sweep of axis 1 of 5.2 (ḋ₁ = 0.9π cos(0.1πt), the disturbance (42)).
fn sweep_5_2_axis_1(observer: ObserverLaw, decades: (i32, i32)) -> Growth {
    observer_growth(&ObserverErrorSweep {
        observer,
        axis: 0,
        kappa: 0.9 * std::f64::consts::PI,
        omega: 0.1 * std::f64::consts::PI,
        phase: 0.0,
        decades,
        threshold: 0.2,
        step: 1e-4,
        bound: None,
    })
    .unwrap()
}

#[test]
fn the_observer_error_time_grows_with_the_initial_error() {
    // Finding: (30)/(38) are not fixed-time in χ₁: |χ₁| can fall only at rate ≤ β + κ,
    // so the time grows like |χ₁(0)|/β, whatever γ (measured: 1.56, 10.8, 111.6 s
    // for χ₁(0) = 10, 100, 1000 on axis 1 of 5.2). Independent of the sweep's
    // integration: χ₁ can fall at most at rate β + κ, so the time from χ₁(0) = c
    // is at least (c − 0.2)/(β + κ), and at most (c + 0.2)/(β − κ) + the last
    // sliding phase (Assumption 1 holds on this axis).
    for gamma in [0.3, 1.5] {
        let mut gains = ObserverGains::section_5_2();
        gains.gamma[0] = gamma;
        let g = sweep_5_2_axis_1(ObserverLaw::Paper(gains), (0, 3));
        assert_eq!(
            g.verdict,
            asv_fixed_time::verdict::Verdict::Fails,
            "{}",
            g.evidence
        );
        let t: Vec<f64> = g.times.iter().map(|t| t.unwrap()).collect();
        let (beta, kappa) = (9.0, 0.9 * std::f64::consts::PI);
        for (k, ti) in t.iter().enumerate() {
            let c = 10f64.powi(k as i32);
            assert!(
                *ti >= (c - 0.2) / (beta + kappa) && *ti <= (c + 0.2) / (beta - kappa) + 2.0,
                "gamma {gamma}, chi_1(0) = {c}: {ti} s outside [(c - 0.2)/(beta + kappa), (c + 0.2)/(beta - kappa) + 2]"
            );
        }
        assert!(
            t[3] > 100.0 && (t[3] / t[2] - 10.0).abs() < 1.0,
            "gamma {gamma}: {t:?}"
        );
        // The γ = 1.5 bound (≈ 1.56 s) is exceeded from χ₁(0) = 100 on.
        assert!(
            t[2] > observer_time_bound(6.0, 6.0, 1.5, 9.0, 0.9 * std::f64::consts::PI).unwrap()
        );
    }
}

/// The observer sweep's fixed-step phase against a plain RK4 loop written
/// out here: ḋ = κ cos(ωt) evaluated at every stage (the sweep evaluates it
/// once per distinct stage time), the settling window rule restated. From
/// χ₁(0) = 0.01, below 4× the threshold, the sweep never enters its adaptive
/// phase, so the two loops take the same steps and must agree bit for bit;
/// the shared part is the law's own ψ and estimate rate (the code the laws
/// run). In the first case κ is near β and ω fast, so that ḋ shapes the
/// descent: evaluating ḋ at t instead of t + h/2 in stages 2 and 3, or at t
/// instead of t + h in stage 4, moves its settling time by one step (checked
/// with a copy of this loop). Also catches a window off by a step, a time
/// that drifts from t += h, and a gain of the wrong axis.
#[test]
fn the_observer_sweep_fixed_phase_equals_a_plain_loop() {
    let (h, window) = (1e-4, asv_fixed_time::growth::OBSERVER_SETTLING_WINDOW);
    let mut paper = ObserverGains::section_5_2();
    // Unequal gains and γ ≠ 1.5 on the axis used, so a mix-up shows.
    paper.lambda_1[1] = 4.0;
    paper.gamma[1] = 0.7;
    let uniform = UniformObserverGains::matching(&ObserverGains::section_5_2()).unwrap();
    for (law, axis, kappa, omega, threshold) in [
        (ObserverLaw::Paper(paper), 1, 5.4, 10.0, 0.003),
        (ObserverLaw::Uniform(uniform), 0, 8.55, 10.0, 0.003),
    ] {
        let f = |t: f64, x: &nalgebra::Vector2<f64>| {
            nalgebra::Vector2::new(
                x[1] - law.correction_axis(axis, x[0]),
                -law.estimate_rate_axis(axis, x[0]) + kappa * (omega * t).cos(),
            )
        };
        let (mut t, mut x, mut last_above, mut peak) =
            (0.0_f64, nalgebra::Vector2::new(0.0, 0.01), 0.0_f64, 0.0_f64);
        while t - last_above < window {
            assert!(
                t < 2.0 * window,
                "{law:?} axis {axis}: not settled by {t} s"
            );
            let k1 = f(t, &x);
            let k2 = f(t + 0.5 * h, &(x + k1 * (0.5 * h)));
            let k3 = f(t + 0.5 * h, &(x + k2 * (0.5 * h)));
            let k4 = f(t + h, &(x + k3 * h));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            t += h;
            peak = peak.max(x[1].abs());
            if x[1].abs() >= threshold {
                last_above = t;
            }
        }
        // The comparison holds only if the sweep stayed in its fixed phase
        // (|χ₁| never past 8× the threshold) and something was measured.
        assert!(peak <= 8.0 * threshold, "{law:?} axis {axis}: peak {peak}");
        assert!(last_above > 0.01, "{law:?} axis {axis}: {last_above}");
        let g = observer_growth(&ObserverErrorSweep {
            observer: law,
            axis,
            kappa,
            omega,
            phase: 0.0,
            decades: (-2, -2),
            threshold,
            step: h,
            bound: None,
        })
        .unwrap();
        assert_eq!(g.times, vec![Some(last_above)], "{law:?} axis {axis}");
    }
}

#[test]
fn the_uniform_observer_converges_in_a_time_that_plateaus_over_eight_decades() {
    // Beyond the paper: the uniform observer with the gains matched to 5.2's
    // (k₁ = λ₁ = 6, k₂ = 2β = 18, μ₁ = μ₂ = 1) on the same perturbation. Its
    // condition holds on this axis (k₂μ₁²/2 = 9 > κ = 2.83). The verdict is the
    // same bounded_growth as the paper's observer's, which fails above.
    let gains = UniformObserverGains::matching(&ObserverGains::section_5_2()).unwrap();
    assert!(gains
        .condition(0, 0.9 * std::f64::consts::PI)
        .unwrap()
        .holds());
    let g = sweep_5_2_axis_1(ObserverLaw::Uniform(gains), (0, 8));
    assert_eq!(
        g.verdict,
        asv_fixed_time::verdict::Verdict::Holds,
        "{}",
        g.evidence
    );
    let t: Vec<f64> = g.times.iter().map(|t| t.unwrap()).collect();
    // The paper's observer needs at least (r − 0.2)/(β + κ) s: 844 s from 1e4,
    // 8.4e6 s from 1e8. Measured here: at most 1.07 s over all nine decades.
    assert!(t.iter().all(|&ti| ti < 1.5), "{t:?}");
    // Without the ⌈x⌋^(3/2) part (μ₂ → 0 in both φ₁ and φ₂) the observer is
    // the super-twisting one, whose time grows with the initial error: catches a
    // correction or a rate that lost its μ₂ terms.
    let sta = UniformObserverGains {
        mu_2: [1e-9; 3],
        ..gains
    };
    let g = sweep_5_2_axis_1(ObserverLaw::Uniform(sta), (0, 4));
    assert_eq!(
        g.verdict,
        asv_fixed_time::verdict::Verdict::Fails,
        "mu_2 -> 0 should lose uniformity: {}",
        g.evidence
    );
}

// The Section 5 runs against T₀, T_f1 and the observer chain: tests/tmax.rs
// (from the golden traces); their Lyapunov inequalities: tests/lyapunov.rs.

#[test]
fn assumptions_1_and_2_measured_along_the_runs() {
    // Assumption 1 holds for (42): sup|ḋ| = [0.9π, 1.8π, 0.6π] < β = [9, 6, 3].
    let sc = Scenario::preset("ftdo-ismc").unwrap();
    let m = measure(&sc.run().unwrap(), Some(sc.observer.unwrap().beta));
    let a = m.assumption.unwrap();
    assert_eq!(a.holds, [true, true, true]);
    for (got, want) in a.sup_rate.iter().zip([0.9, 1.8, 0.6]) {
        assert!((got - want * std::f64::consts::PI).abs() < 1e-3, "{got}");
    }
    // Finding: along the 5.3 run Assumption 2 (|Φ̇| ≤ h₀ < β) fails on axis 3
    // at t = 0: Φ̇₃(0) = 7.11 > β₃ = 4, exact and the same at every step (the
    // initial thrust jump). The sups carry the step-level switching: at
    // h … h/16 axis 2 falls 9.49, 8.71, 8.29, 8.10, 7.06 with differences that
    // do not shrink geometrically (not in the asymptotic range), so whether
    // its h → 0 value exceeds β₂ = 7 is not decided; axis 1 stays below β₁.
    let sc = Scenario::preset("ftuo-ismc").unwrap();
    let beta = sc.observer.unwrap().beta;
    let mut initial = None;
    let rates: Vec<[f64; 3]> = (0..STEP_LEVELS)
        .map(|k| {
            let h = sc.sim.step / 2f64.powi(k as i32);
            let trace = sc
                .run_with(&asv_fixed_time::sim::SimConfig { step: h, ..sc.sim })
                .unwrap();
            let at_zero = trace.samples[0].lumped_disturbance_rate.map(f64::abs);
            assert_eq!(
                *initial.get_or_insert(at_zero),
                at_zero,
                "Φ̇(0) depends on the step"
            );
            measure(&trace, Some(beta)).assumption.unwrap().sup_rate
        })
        .collect();
    let initial = initial.unwrap();
    let series: [StepSeries; 3] = core::array::from_fn(|i| {
        StepSeries::from_halvings(&rates.iter().map(|r| r[i]).collect::<Vec<_>>())
    });
    println!("sup |dPhi/dt| at h … h/16: {series:?}; |dPhi/dt(0)| = {initial:?}");
    // Refining the step never raises the sup (it removes switching spikes),
    // and no sup falls below the exact t = 0 value.
    for (i, x) in series.iter().enumerate() {
        assert!(
            x.values.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-9)),
            "axis {i}: {:?}",
            x.values
        );
        assert!(x.finest() >= initial[i] * (1.0 - 1e-12));
    }
    use asv_fixed_time::verdict::{converged_below, Verdict};
    let verdicts: [Verdict; 3] =
        core::array::from_fn(|i| converged_below(&series[i], initial[i], beta[i]));
    assert!(initial[2] > beta[2], "{initial:?}");
    assert_eq!(
        verdicts,
        [Verdict::Holds, Verdict::NotCheckable, Verdict::Fails]
    );
}

#[test]
fn step_series_recovers_order_and_limit_of_a_power_law() {
    // X(h) = X₀ + C h^p exactly: Richardson gives p and X₀ back.
    for (x0, c, p) in [(5.0, 2.0, 0.5), (-1.0, 0.3, 1.0), (7.8, -4.0, 2.0)] {
        let x = |h: f64| x0 + c * h.powf(p);
        let s = StepSeries::from_halvings(&[x(1e-3), x(5e-4), x(2.5e-4), x(1.25e-4)]);
        assert!(s.asymptotic, "{s:?}");
        assert!(s.orders.iter().all(|o| (o - p).abs() < 1e-6), "{s:?}");
        assert!(
            (s.extrapolated.unwrap() - x0).abs() < 1e-9 * (1.0 + x0.abs()),
            "{s:?}"
        );
        let (lo, hi) = s.bracket().unwrap();
        assert!(lo <= x0 + 1e-9 && x0 - 1e-9 <= hi);
    }
    // Too few halvings show nothing, without a panic.
    for values in [&[][..], &[1.0], &[1.0, 0.5]] {
        let s = StepSeries::from_halvings(values);
        assert!(!s.asymptotic && s.bracket().is_none(), "{values:?}");
    }
    assert!(StepSeries::from_halvings(&[]).finest().is_nan());
    // A step-independent value is its own limit.
    let s = StepSeries::from_halvings(&[2.0, 2.0, 2.0]);
    assert_eq!(s.bracket(), Some((2.0, 2.0)));
    // Not in the asymptotic range: a difference that grows again (the FTUO's
    // sup|Φ̇₂| at h … h/16), a sign change, orders that disagree, or a single
    // order (three values: nothing to agree with, however geometric).
    for values in [
        &[9.49, 8.71, 8.29, 8.10, 7.06][..],
        &[1.0, 2.0, 1.5],
        &[3.0, 2.0, 1.5, 1.45],
        &[1.0, 0.5, 0.25],
    ] {
        let s = StepSeries::from_halvings(values);
        assert!(
            !s.asymptotic && s.extrapolated.is_none() && s.bracket().is_none(),
            "{values:?}"
        );
    }
}

#[test]
fn the_exact_lumped_disturbance_rate_matches_finite_differences() {
    // Φ̇ of `Sample` (Φ of (36) differentiated along (6)–(7)) against a central
    // difference of Φ along the same velocity field, φ ± δr, ν ± δν̇, t ± δ, at
    // every recorded point of the 5.3 run after 0.1 s (away from ν = 0).
    use asv_fixed_time::disturbance::{Disturbance, SinusoidalDisturbance};
    use asv_fixed_time::geometry::rotation;
    use asv_fixed_time::vessel::Vessel;
    let vessel = Vessel::cybership2();
    let d = SinusoidalDisturbance::paper();
    let phi_of = |phi: f64, nu: &Vector3<f64>, t: f64| {
        -(rotation(phi) * (vessel.mass_matrix_inverse() * vessel.hydrodynamic_force(nu)))
            + d.value(t)
    };
    let sc = Scenario::preset("ftuo-ismc").unwrap();
    let trace = sc.run().unwrap();
    let delta = 1e-6;
    let mut worst = 0.0_f64;
    for p in trace
        .samples
        .iter()
        .filter(|p| p.t >= 0.1 && p.nu.iter().all(|v| v.abs() > 1e-3))
    {
        assert!((phi_of(p.eta[2], &p.nu, p.t) - p.lumped_disturbance).amax() < 1e-12);
        let nu_dot = vessel.acceleration(p.eta[2], &p.nu, &p.tau, &p.disturbance);
        let r = p.nu[2];
        let fd = (phi_of(p.eta[2] + delta * r, &(p.nu + nu_dot * delta), p.t + delta)
            - phi_of(p.eta[2] - delta * r, &(p.nu - nu_dot * delta), p.t - delta))
            / (2.0 * delta);
        worst = worst.max((fd - p.lumped_disturbance_rate).amax() / (1.0 + fd.amax()));
    }
    assert!(worst < 1e-6, "max relative |FD − exact| = {worst:e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn the_least_upper_bound_is_the_supremum_of_the_reaching_time(
        alpha in 0.05_f64..0.95, beta in 1.05_f64..4.0, xi_1 in 0.2_f64..10.0, xi_2 in 0.2_f64..10.0,
    ) {
        // Aldana-López et al. 2019 (k = 1), against the library's quadrature of
        // ∫₀^∞ ds/(ξ₁s^α + ξ₂s^β), with unequal gains (a ξ₁ ↔ ξ₂ or α ↔ β swap
        // in the closed form changes it), and below T₀ of Lemma 2.
        let g = ReachingGains { xi_1, xi_2, alpha, beta };
        let sharp = reaching_time_least_upper_bound(&g);
        let quadrature = reaching_time_supremum(&g);
        prop_assert!((sharp - quadrature).abs() <= 1e-6 * quadrature, "closed form {sharp} vs quadrature {quadrature}");
        prop_assert!(sharp < reaching_time_bound(&g));
    }
}

#[test]
fn the_reaching_sweep_plateaus_at_the_least_upper_bound() {
    // The measured supremum: the exact reaching time from s(0) = 10^k rises to
    // T* from below and, at 1e6, sits within the analytic tail 1e6^(1−β)/(ξ₂(β−1))
    // of it; the integrated time from 1e6 (adaptive pair) agrees.
    for g in section5_reaching() {
        let sharp = reaching_time_least_upper_bound(&g);
        let times: Vec<f64> = (-6..=6)
            .map(|k| exact_reaching_time(&g, 10f64.powi(k)))
            .collect();
        assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
        let last = *times.last().unwrap();
        let tail = 1e6_f64.powf(1.0 - g.beta) / (g.xi_2 * (g.beta - 1.0));
        assert!(
            last < sharp && sharp - last <= tail * (1.0 + 1e-6),
            "T(1e6) = {last}, T* = {sharp}, tail {tail}"
        );
        let integrated = integrated_reaching_time(&g, 1e6);
        assert!(integrated < sharp + 2e-3, "{integrated} vs {sharp}");
        println!(
            "xi = {}, alpha = {}: T* = {sharp:.6}, T(1e6) = {last:.6}, T0 = {:.6}",
            g.xi_1,
            g.alpha,
            reaching_time_bound(&g)
        );
    }
}

#[test]
fn observer_sweep_settings_are_validated_and_unsettled_decades_say_why() {
    let law = ObserverLaw::Paper(ObserverGains::section_5_2());
    let sweep = ObserverErrorSweep {
        observer: law,
        axis: 0,
        kappa: 0.9 * std::f64::consts::PI,
        omega: 0.1 * std::f64::consts::PI,
        phase: 0.0,
        decades: (0, 1),
        threshold: 0.2,
        step: 1e-4,
        bound: None,
    };
    let field = |s: ObserverErrorSweep| match observer_growth(&s) {
        Err(asv_fixed_time::sim::SimulationError::Parameter(e)) => e.field.to_string(),
        other => panic!("expected a parameter error, got {other:?}"),
    };
    assert_eq!(field(ObserverErrorSweep { axis: 3, ..sweep }), "axis");
    assert_eq!(
        field(ObserverErrorSweep {
            threshold: 0.0,
            ..sweep
        }),
        "threshold"
    );
    assert_eq!(
        field(ObserverErrorSweep {
            step: f64::NAN,
            ..sweep
        }),
        "step"
    );
    assert_eq!(
        field(ObserverErrorSweep {
            decades: (2, 1),
            ..sweep
        }),
        "decades"
    );
    // β = 3 below κ = 9.4 (axis 3 gains against a rate the sign term cannot
    // cover): no decade settles, and the evidence names why for each.
    let mut weak = ObserverGains::section_5_2();
    weak.beta[0] = 3.0;
    let g = observer_growth(&ObserverErrorSweep {
        observer: ObserverLaw::Paper(weak),
        kappa: 9.4,
        ..sweep
    })
    .unwrap();
    assert!(g.times.iter().all(|t| t.is_none()), "{:?}", g.times);
    assert_eq!(g.verdict, asv_fixed_time::verdict::Verdict::Fails);
    assert!(
        g.evidence.contains("did not converge")
            && g.evidence.contains("1e0:")
            && g.evidence.contains("1e1:"),
        "{}",
        g.evidence
    );
}

/// max(‖η_e‖∞, ‖σ_e‖∞) of a closed-loop state, written out here.
fn tracking_error(x: &asv_fixed_time::sim::ClosedLoopState) -> f64 {
    use asv_fixed_time::geometry::rotation;
    let p = (0..3).map(|i| (x[i] - x[6 + i]).abs()).fold(0.0, f64::max);
    let v = rotation(x[2]) * Vector3::new(x[3], x[4], x[5])
        - rotation(x[8]) * Vector3::new(x[9], x[10], x[11]);
    p.max(v.amax())
}

/// The closed-loop decade sweep (adaptive descent, then RK4 whose step follows
/// the error, stopped after a settling window) against a plain loop that
/// shares none of that: fixed-step RK4 at 1e-4 s over the whole horizon, the
/// error sampled every 10 ms. Every sweep time must lie on the 10 ms grid;
/// the FTDO-ISMC runs (RK4 at 1e-4 s in both) must agree exactly, the ISMC
/// runs (RK4 at 1 ms, with or without the DP5 descent at rtol 1e-8) within one
/// sample. Catches samples off the grid, an off-by-one in the settling
/// sample, an early stop before the window is full. (A descent handed over
/// one sample off the grid is caught by the sweep's own debug assertion,
/// which test builds keep.)
#[test]
fn the_closed_loop_sweep_agrees_with_a_plain_fixed_step_run() {
    use asv_fixed_time::growth::{closed_loop_growth, ClosedLoopSweep, ErrorKind};
    for (name, kind, threshold, step, adaptive_descent, allowed) in [
        (
            "ismc-case1",
            ErrorKind::Position,
            1e-4,
            1e-3,
            true,
            0.01 + 1e-9,
        ),
        (
            "ismc-case1",
            ErrorKind::Velocity,
            1e-4,
            1e-3,
            true,
            0.01 + 1e-9,
        ),
        // The report's configuration: RK4 throughout, for the ISMC too.
        (
            "ismc-case1",
            ErrorKind::Position,
            1e-4,
            1e-3,
            false,
            0.01 + 1e-9,
        ),
        ("ftdo-ismc", ErrorKind::Position, 1e-2, 1e-4, false, 1e-9),
    ] {
        let sc = Scenario::preset(name).unwrap();
        let built = sc.build().unwrap();
        let cl = built.closed_loop();
        let horizon = 20.0;
        let sweep = ClosedLoopSweep {
            kind,
            decades: (-2, 2),
            threshold,
            horizon,
            step,
            adaptive_descent,
            bound: None,
        };
        let growth = closed_loop_growth(name, &cl, &sc.initial, &sweep).unwrap();
        assert_eq!(growth.scales, vec![1e-2, 1e-1, 1.0, 10.0, 100.0]);
        // The plain loop's first sample below the descent's level, per decade.
        let mut first_below_level = Vec::new();
        for (r, got) in growth.scales.iter().zip(&growth.times) {
            let mut x = cl.initial_state(&kind.offset(&sc.initial, *r));
            let h = 1e-4;
            let mut last_above = (tracking_error(&x) >= threshold).then_some(0.0);
            let mut below_level = (tracking_error(&x) < 100.0 * threshold).then_some(0.0);
            for k in 0..(horizon / h).round() as usize {
                x = cl.step(k as f64 * h, &x, h);
                if (k + 1) % 100 == 0 {
                    let e = tracking_error(&x);
                    if e >= threshold {
                        last_above = Some((k + 1) as f64 * h);
                    }
                    if e < 100.0 * threshold && below_level.is_none() {
                        below_level = Some((k + 1) as f64 * h);
                    }
                }
            }
            first_below_level.push(below_level);
            let plain = last_above.map_or(0.0, |t| t + 0.01);
            let got = got.unwrap_or_else(|| panic!("{name} {kind:?} r = {r}: not settled"));
            assert!(
                (got / 0.01 - (got / 0.01).round()).abs() < 1e-6,
                "{name} {kind:?} r = {r}: {got} s is off the 10 ms grid"
            );
            assert!(
                (got - plain).abs() <= allowed,
                "{name} {kind:?} r = {r}: sweep {got} s, plain fixed-step run {plain} s"
            );
        }
        // The work the sweep records, against what its rule implies.
        for (i, (r, (w, got))) in growth
            .scales
            .iter()
            .zip(growth.integration.iter().zip(&growth.times))
            .enumerate()
        {
            let got = got.unwrap();
            let ctx = format!("{name} {kind:?} r = {r}: {w:?}");
            // The descent runs exactly where the error starts at 100 × the
            // threshold or more, and hands over before the settling time.
            let start = tracking_error(&cl.initial_state(&kind.offset(&sc.initial, *r)));
            let descends = adaptive_descent && start >= 100.0 * threshold;
            assert_eq!(w.adaptive_accepted > 0, descends, "{ctx}");
            assert!(w.handover < got, "{ctx}");
            if descends {
                // The hand-over is at the last sample before the error crosses
                // 100 × the threshold, or at the first one below it.
                let below = first_below_level[i].expect("the plain loop crosses the level");
                assert!(
                    w.handover >= below - 0.02 - 1e-9 && w.handover <= below + 1e-9,
                    "{ctx}: the plain loop is below the level from {below} s"
                );
            }
            // RK4 covers the rest on the 10 ms grid, and stops one settling
            // window after the last sample above the threshold.
            assert!(
                (w.handover + w.rk4_intervals as f64 * 0.01 - w.end).abs() < 1e-9,
                "{ctx}"
            );
            assert!((w.end - (got - 0.01 + 5.0)).abs() < 1e-9, "{ctx}");
            // After the descent the error is below 0.2/step, so every 10 ms
            // is 0.01/step steps of `step`.
            let per_interval = (0.01 / step).round() as usize;
            assert_eq!(w.rk4_steps, per_interval * w.rk4_intervals, "{ctx}");
        }
    }
}

/// From r = 1e4 the FTDO-ISMC loop diverges under RK4 at a fixed 1e-4 s (its
/// ϱ' terms are stiff at that error), and the sweep's error-scaled step
/// (at most 0.2/e) carries it to settling. Catches the step rule deleted or
/// loosened (0.2/e → 2/e).
#[test]
fn the_error_scaled_step_carries_the_sweep_where_a_fixed_step_diverges() {
    use asv_fixed_time::growth::{closed_loop_growth, ClosedLoopSweep, ErrorKind};
    let sc = Scenario::preset("ftdo-ismc").unwrap();
    let built = sc.build().unwrap();
    let cl = built.closed_loop();
    let r = 1e4;
    let mut x = cl.initial_state(&ErrorKind::Position.offset(&sc.initial, r));
    let h = 1e-4;
    let mut diverged = false;
    for k in 0..(20.0 / h) as usize {
        x = cl.step(k as f64 * h, &x, h);
        let e = tracking_error(&x);
        if e.is_nan() || e > 1e6 * r {
            diverged = true;
            break;
        }
    }
    assert!(
        diverged,
        "RK4 at a fixed 1e-4 s did not diverge from r = 1e4"
    );
    let sweep = ClosedLoopSweep {
        kind: ErrorKind::Position,
        decades: (4, 4),
        threshold: 1e-2,
        horizon: 20.0,
        step: 1e-4,
        adaptive_descent: false,
        bound: None,
    };
    let growth = closed_loop_growth("ftdo-ismc", &cl, &sc.initial, &sweep).unwrap();
    assert!(
        growth.times[0].is_some_and(|t| t < 20.0),
        "the sweep did not settle from r = 1e4: {:?}",
        growth.times
    );
    // The rule's steps: more than the fixed 1e-4 s would take (the error
    // exceeds 2000 at the start), fewer than 0.2/r for the whole run.
    let w = growth.integration[0];
    assert!(
        w.rk4_steps > 100 * w.rk4_intervals,
        "the step never followed the error: {w:?}"
    );
    assert!(
        w.rk4_steps < 500 * w.rk4_intervals,
        "the step stayed at 0.2/r: {w:?}"
    );
}
