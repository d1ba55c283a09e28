//! The observer and closed-loop decade sweeps (`growth`): the observer error
//! time against the bound after (30), the uniform observer's plateau, the
//! sweep settings' validation, and the closed-loop sweep against plain
//! fixed-step loops. The formulas themselves: tests/bounds.rs (reaching
//! times) and tests/observer_bound.rs (the bound after (30)).

use asv_fixed_time::bounds::*;
use asv_fixed_time::control::*;
use asv_fixed_time::decades::{observer_growth, Growth, ObserverErrorSweep};
use asv_fixed_time::scenario::Scenario;
use asv_fixed_time::sim::Sensor;
use nalgebra::Vector3;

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
    let (h, window) = (1e-4, asv_fixed_time::decades::OBSERVER_SETTLING_WINDOW);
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
    let x = x.to_array();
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
    use asv_fixed_time::decades::{closed_loop_growth, ClosedLoopSweep, ErrorKind};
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
            let mut x = cl.initial_state(&kind.offset(&sc.initial, *r), &Sensor::Exact);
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
            let start =
                tracking_error(&cl.initial_state(&kind.offset(&sc.initial, *r), &Sensor::Exact));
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
    use asv_fixed_time::decades::{closed_loop_growth, ClosedLoopSweep, ErrorKind};
    let sc = Scenario::preset("ftdo-ismc").unwrap();
    let built = sc.build().unwrap();
    let cl = built.closed_loop();
    let r = 1e4;
    let mut x = cl.initial_state(&ErrorKind::Position.offset(&sc.initial, r), &Sensor::Exact);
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
