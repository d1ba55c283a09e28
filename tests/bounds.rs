//! The paper's time bounds as certificates (issue: bounds), on their own and
//! on the Section 5 runs, with the Lemma 1 decade sweep of the printed and the
//! corrected (2). The observer and closed-loop decade sweeps: tests/growth.rs;
//! the observer bound after (30): tests/observer_bound.rs.

use asv_fixed_time::analysis::metrics::measure;
use asv_fixed_time::bounds::*;
use asv_fixed_time::control::*;
use asv_fixed_time::decades::{lemma1_growth, Lemma1Sweep};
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
    let t = asv_fixed_time::decades::measured_reaching_time(g, s0).unwrap();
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
    let last = |g: &asv_fixed_time::decades::Growth| g.times.last().unwrap().unwrap();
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

// The Section 5 runs against T₀, T_f1 and the observer chain: tests/tmax.rs
// (from the golden traces); their Lyapunov inequalities: tests/lyapunov.rs.

#[test]
fn assumptions_1_and_2_measured_along_the_runs() {
    // Assumption 1 holds for (42): sup|ḋ| = [0.9π, 1.8π, 0.6π] < β = [9, 6, 3].
    let sc = Scenario::preset("ftdo-ismc").unwrap();
    let m = measure(
        &sc.run().unwrap(),
        Some(sc.law.paper_observer().unwrap().beta),
    );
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
    let beta = sc.law.paper_observer().unwrap().beta;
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
        // Measured: at most 1.9e-14 relative over 2000 random gains.
        prop_assert!((sharp - quadrature).abs() <= 1e-12 * quadrature, "closed form {sharp} vs quadrature {quadrature}");
        prop_assert!(sharp < reaching_time_bound(&g));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// For α = 1/2, β = 3/2 the reaching time of (25) has an elementary
    /// closed form (u = √s): T(s₀) = ∫₀^s₀ ds/(√s(ξ₁ + ξ₂s)) =
    /// 2/√(ξ₁ξ₂)·arctan(√(ξ₂s₀/ξ₁)), and its supremum is π/√(ξ₁ξ₂). From
    /// s₀ = 1e-20 to 1e20 and gains over twelve decades this crosses both
    /// ends of the quadrature (the power series near 0, the log grid, the
    /// tail series beyond 1e12). Measured: at most 3.2e-14 relative over
    /// 20000 random gains and s₀. Catches a
    /// switch point or a series that no longer meets its neighbour (the
    /// quadrature limits' mutants).
    #[test]
    fn the_exact_reaching_time_matches_the_arctan_closed_form(
        log_xi_1 in -6.0_f64..6.0, log_xi_2 in -6.0_f64..6.0, exponent in -20.0_f64..20.0,
    ) {
        let (xi_1, xi_2) = (10f64.powf(log_xi_1), 10f64.powf(log_xi_2));
        let g = ReachingGains { xi_1, xi_2, alpha: 0.5, beta: 1.5 };
        let s0 = 10f64.powf(exponent);
        let scale = 2.0 / (xi_1 * xi_2).sqrt();
        let closed = scale * (xi_2 * s0 / xi_1).sqrt().atan();
        let exact = exact_reaching_time(&g, s0);
        prop_assert!((exact - closed).abs() <= 1e-12 * closed, "s0 = {s0:e}: {exact} vs {closed}");
        let sup = 0.5 * scale * std::f64::consts::PI;
        let quadrature = reaching_time_supremum(&g);
        prop_assert!((quadrature - sup).abs() <= 1e-12 * sup, "sup {quadrature} vs {sup}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    /// The closed form and the quadrature far from Section 5: each gain over
    /// twelve decades (ξ₂/ξ₁ from 1e-12 to 1e12), α from 0.01 to 0.99 and
    /// β − 1 from 0.01 to 19, so β − α down to about 0.02. There the
    /// quadrature's switch points decide: the series near 0 converges only
    /// where (ξ₂/ξ₁)s^(β−α) is small, the tail series only where
    /// (ξ₁/ξ₂)s^(α−β) is, and the points lie beyond f64's range of s (the
    /// quadrature works in ln s). Measured: at most 4.3e-14 relative over
    /// 20000 random draws of this domain; before the switch to ln s, whose
    /// clamp at s = 1e±300 stopped the tail series short, 5.7e-3. Catches a
    /// switch point computed with β + α or a ratio of the gains inverted
    /// (errors up to 16× the value: cargo-mutants' survivors of the
    /// narrower test above).
    #[test]
    fn the_least_upper_bound_is_the_supremum_far_from_section_5(
        log_xi_1 in -6.0_f64..6.0, log_xi_2 in -6.0_f64..6.0,
        alpha in 0.01_f64..0.99, log_beta_above_one in -2.0_f64..1.27,
    ) {
        let g = ReachingGains {
            xi_1: 10f64.powf(log_xi_1),
            xi_2: 10f64.powf(log_xi_2),
            alpha,
            beta: 1.0 + 10f64.powf(log_beta_above_one),
        };
        let sharp = reaching_time_least_upper_bound(&g);
        let quadrature = reaching_time_supremum(&g);
        prop_assert!((sharp - quadrature).abs() <= 1e-12 * sharp, "{g:?}: closed form {sharp} vs quadrature {quadrature}");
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
