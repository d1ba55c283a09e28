//! The closed loop of Sections 4–5: surface dynamics (25), observers,
//! Lemma 1 from many decades, step halving, divergence, no allocation.

use asv_fixed_time::control::*;
use asv_fixed_time::disturbance::NoDisturbance;
use asv_fixed_time::ode::{rk4_step, rk4_step_with};
use asv_fixed_time::reference::PeriodicThrust;
use asv_fixed_time::scenario::{DisturbanceSpec, Scenario};
use asv_fixed_time::sim::*;
use asv_fixed_time::vessel::Vessel;
use nalgebra::{SVector, Vector2, Vector3};

use crate::alloc_counter::allocations_during;

fn preset(name: &str) -> Scenario {
    Scenario::preset(name).unwrap()
}

/// The scenario with a shorter horizon (same step and recording).
fn with_horizon(sc: Scenario, horizon: f64) -> Scenario {
    Scenario {
        sim: SimConfig { horizon, ..sc.sim },
        ..sc
    }
}

/// The scalar reaching dynamics ṡ = −ξ₁⌈s⌋^α − ξ₂⌈s⌋^β of (25), solved
/// independently by the adaptive pair at tight tolerance.
fn reaching_solution(law: &ReachingLaw, s0: f64, t1: f64, dt: f64) -> Vec<f64> {
    let f = |_t: f64, s: &SVector<f64, 1>| {
        -law.term(&Vector3::new(s[0], 0.0, 0.0))
            .fixed_rows::<1>(0)
            .into_owned()
    };
    // atol 1e-10: below it the non-Lipschitz |s|^α at s = 0 stalls the error control.
    let tol = AdaptiveTolerances {
        rtol: 1e-12,
        atol: 1e-10,
        max_step: 1e-3,
        ..AdaptiveTolerances::default()
    };
    integrate_adaptive(f, 0.0, t1, SVector::<f64, 1>::new(s0), dt, tol)
        .unwrap()
        .y
        .iter()
        .map(|y| y[0])
        .collect()
}

#[test]
fn surface_follows_eq_25_under_ismc() {
    // Case 2 starts off the surface (s(0) = σ_e(0) ≠ 0): each sᵢ(t) of the closed
    // loop must be the solution of the scalar ODE (25) from sᵢ(0).
    let sc = with_horizon(preset("ismc-case2"), 3.0);
    let trace = sc.run().unwrap();
    let law = ReachingLaw::new(sc.reaching).unwrap();
    let s0 = trace.samples[0].s;
    assert!(
        s0.amax() > 1.0,
        "case 2 starts off the surface: s(0) = {s0}"
    );
    let mut worst = 0.0_f64;
    for axis in 0..2 {
        let exact = reaching_solution(&law, s0[axis], 3.0, 0.01);
        for (p, e) in trace.samples.iter().zip(&exact) {
            worst = worst.max((p.s[axis] - e).abs());
        }
    }
    // RK4 at 1 ms on the non-Lipschitz |s|^0.5 term: measured 2.6e-7.
    assert!(worst < 1e-6, "max |s_closed_loop − s_exact| = {worst:e}");
    // And at every recorded point ṡ from the right-hand side is (25) to rounding.
    for p in &trace.samples {
        let expected = -law.term(&p.s);
        assert!(
            (p.s_dot - expected).amax() <= 1e-9 * (1.0 + expected.amax()),
            "t = {}: ṡ = {} vs {}",
            p.t,
            p.s_dot,
            expected
        );
    }
}

#[test]
fn surface_follows_eq_32_and_40_under_the_observer_laws() {
    // ṡ = (x − x̂) − ξ₁⌈s⌋^α − ξ₂⌈s⌋^β, eqs. (32) and (40), at every recorded
    // point of the paper's runs; the Lyapunov identity (33)/(41) with it.
    for name in ["ftdo-ismc", "ftuo-ismc"] {
        let sc = preset(name);
        let sc = with_horizon(sc, 10.0);
        let trace = sc.run().unwrap();
        let law = ReachingLaw::new(sc.reaching).unwrap();
        for p in &trace.samples {
            let error = p.estimated_truth(trace.estimate_kind).unwrap() - p.controller.estimate;
            let expected = error - law.term(&p.s);
            assert!(
                (p.s_dot - expected).amax() <= 1e-9 * (1.0 + expected.amax()),
                "{name} t = {}: ṡ = {} vs {}",
                p.t,
                p.s_dot,
                expected
            );
        }
        for point in lyapunov_monitor(&trace, &law) {
            let rhs = point.reaching_rate + point.estimation_term;
            assert!(
                (point.v_dot - rhs).abs() <= 1e-9 * (1.0 + rhs.abs()),
                "{name}: {point:?}"
            );
        }
    }
}

#[test]
fn ftdo_without_disturbance_stays_near_zero_and_surface_follows_eq_25() {
    // With d ≡ 0 the FTDO starts at its equilibrium (χ₀ = 0, d̂ = 0). In exact
    // arithmetic it stays there; in floating point σ_e − χ picks up rounding,
    // sign(χ₀) switches and d̂ random-walks in steps of βᵢh. Measured: |d̂| ≤ 1.5e-3
    // over 10 s at h = 1 ms, below one switching step β₁h = 9e-3.
    let sc = Scenario {
        law: asv_fixed_time::scenario::Law::FtdoIsmc,
        disturbance: DisturbanceSpec::None,
        observer: Some(ObserverGains::section_5_2()),
        ..preset("ismc-case2")
    };
    let sc = with_horizon(sc, 10.0);
    let trace = sc.run().unwrap();
    let law = ReachingLaw::new(sc.reaching).unwrap();
    let switching_step = 9.0 * sc.sim.step;
    let worst_estimate = trace
        .samples
        .iter()
        .map(|p| p.controller.estimate.amax())
        .fold(0.0, f64::max);
    assert!(
        worst_estimate < switching_step,
        "d̂ drifted to {worst_estimate:e} with d = 0"
    );
    for p in &trace.samples {
        let expected = -law.term(&p.s);
        assert!(
            (p.s_dot - expected).amax() <= switching_step,
            "t = {}: ṡ = {} vs (25) {}",
            p.t,
            p.s_dot,
            expected
        );
    }
}

/// Per-axis post-convergence band of |x − x̂| over t ∈ [10 s, horizon].
fn estimation_band(trace: &Trace) -> [f64; 3] {
    let mut band = [0.0_f64; 3];
    for p in trace.samples.iter().filter(|p| p.t >= 10.0) {
        let err = p.estimated_truth(trace.estimate_kind).unwrap() - p.controller.estimate;
        for i in 0..3 {
            band[i] = band[i].max(err[i].abs());
        }
    }
    band
}

#[test]
fn observers_converge_to_a_band_that_shrinks_with_the_step() {
    // Measured bands (|x − x̂| after 10 s, per axis) at h = 1 ms:
    // FTDO [0.167, 0.332, 0.0065], FTUO [0.163, 0.335, 0.0126]; on halving the step
    // axes 1–2 (γ = 0.3) shrink by ≈ 2^0.5, axis 3 (γ = 0.8 or 0.6) by ≈ 2.
    // The order is the mean log₂ ratio over h, h/2, h/4: the band is a maximum
    // of a chattering signal, so one ratio alone scatters by ±0.2 (FTUO axis 3:
    // 1.19 then 1.03 after the fast powers of `scalar` moved the last bits).
    for (name, stated) in [
        ("ftdo-ismc", [0.2, 0.4, 0.01]),
        ("ftuo-ismc", [0.2, 0.4, 0.02]),
    ] {
        let sc = preset(name);
        let runs: Vec<Trace> = [1e-3, 5e-4, 2.5e-4]
            .iter()
            .map(|&step| {
                sc.run_with(&SimConfig {
                    step,
                    horizon: 30.0,
                    ..sc.sim
                })
                .unwrap()
            })
            .collect();
        let coarse = &runs[0];
        let bands: Vec<[f64; 3]> = runs.iter().map(estimation_band).collect();
        let (b1, b4) = (bands[0], bands[2]);
        for i in 0..3 {
            assert!(
                b1[i] < stated[i],
                "{name} axis {i}: band {} ≥ stated {}",
                b1[i],
                stated[i]
            );
            let order = (b1[i] / b4[i]).log2() / 2.0;
            let expected = if i < 2 { 0.5 } else { 1.0 };
            assert!(
                (order - expected).abs() < 0.15,
                "{name} axis {i}: band order {order} (bands {} → {} → {})",
                b1[i],
                bands[1][i],
                b4[i]
            );
        }
        // Before convergence the error is the full disturbance: d(0) or Φ(0).
        let first = &coarse.samples[0];
        assert!(
            (first.estimated_truth(coarse.estimate_kind).unwrap() - first.controller.estimate)
                .amax()
                > 2.0
        );
    }
}

#[test]
fn lemma1_converges_from_many_decades_with_the_adaptive_pair() {
    // ẋ₁ = x₂, ẋ₂ = −u(x₁, x₂) from |x(0)| = 1e-3 … 1e4 along four directions.
    // Measured settling times to |x|∞ < 1e-6 (direction (1, 0)): 0.83 s at 1e-3,
    // 5.1 s at 1, 8.05 s at 1e2, 8.93 s at 1e4; each decade adds less than the
    // one before (ratio ≈ 0.55 ≈ 10^(−κ∞), κ∞ = (1−ϱ)/(2−ϱ)), so the time stays
    // bounded as the initial state grows: fixed time, as Lemma 1 claims.
    let law = FixedTimeLaw::new(FixedTimeGains::uniform(0.7, 5.0)).unwrap();
    let tolerances = AdaptiveTolerances {
        rtol: 1e-8,
        atol: 1e-12,
        max_step: 0.01,
        ..AdaptiveTolerances::default()
    };
    let mut worst: f64 = 0.0;
    for dir in [
        Vector2::new(1.0, 0.0),
        Vector2::new(0.0, 1.0),
        Vector2::new(1.0, -1.0),
        Vector2::new(-1.0, -1.0),
    ] {
        let mut times = Vec::new();
        for decade in -3..=4 {
            let x0 = dir * 10f64.powi(decade);
            let f = |_t: f64, x: &SVector<f64, 2>| Vector2::new(x[1], -law.scalar(x[0], x[1]));
            let sol = integrate_adaptive(f, 0.0, 12.0, x0, 0.01, tolerances).unwrap();
            let norms: Vec<f64> = sol.y.iter().map(|y| y.amax()).collect();
            let t = settling_time(&sol.t, &norms, 1e-6).unwrap_or_else(|| {
                panic!(
                    "x0 = {:?}: not settled by 12 s (final {:e})",
                    x0.as_slice(),
                    norms.last().unwrap()
                )
            });
            times.push(t);
            worst = worst.max(t);
        }
        let increments: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        // From |x0| = 10 on, every decade adds less than the last (for x0 along
        // (0, 1) the increments still grow up to |x0| = 10: 0.34, 0.71, 1.40, 2.06, 1.89, 1.16, 0.63 s).
        for w in increments[4..].windows(2) {
            assert!(
                w[1] < 0.8 * w[0],
                "direction {:?}: increments {increments:?} do not shrink",
                dir.as_slice()
            );
        }
    }
    assert!(worst < 9.5, "worst settling time {worst}");
}

#[test]
fn step_halving_traces_agree() {
    // Max |Δη|, |Δν| between runs at h and h/2 over 50 s. Measured at 1 ms:
    // ISMC case 2: 5.7e-6 (observed order ≈ 1.6–1.9, not 4: |·|^a with a < 1
    // is not smooth at 0); FTDO-ISMC: 1.7e-3 (order ≈ 0.7: the sign switching).
    for (name, tolerance) in [("ismc-case2", 2e-5), ("ftdo-ismc", 5e-3)] {
        let sc = preset(name);
        let runs: Vec<Trace> = [1e-3, 5e-4, 2.5e-4]
            .iter()
            .map(|&h| sc.run_with(&SimConfig { step: h, ..sc.sim }).unwrap())
            .collect();
        let diff = |a: &Trace, b: &Trace| {
            a.samples
                .iter()
                .zip(&b.samples)
                .map(|(p, q)| (p.eta - q.eta).amax().max((p.nu - q.nu).amax()))
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (diff(&runs[0], &runs[1]), diff(&runs[1], &runs[2]));
        let order = (e1 / e2).log2();
        println!(
            "{name}: |x_h − x_h/2| = {e1:e}, |x_h/2 − x_h/4| = {e2:e}, observed order {order:.2}"
        );
        assert!(
            e1 < tolerance,
            "{name}: step-halving difference {e1:e} ≥ {tolerance:e}"
        );
        assert!(
            e2 < e1,
            "{name}: halving the step again did not reduce the difference ({e1:e} → {e2:e})"
        );
        // The observed order, asserted: RK4's 4 is not reachable here (|·|^a,
        // a < 1, and sign() are not smooth at 0), but convergence must stay above
        // first order for the ISMC (Hölder-continuous right-hand side, measured
        // 1.6–1.9) and above ½ for the sign() observers (measured ≈ 0.7), the
        // order of a first-order method at a discontinuity. These are floors
        // the measured orders clear, not predictions; RK4's own order is
        // asserted on a smooth problem below.
        let minimum = if name.starts_with("ismc") { 1.0 } else { 0.5 };
        assert!(
            order > minimum,
            "{name}: observed order {order:.2} <= {minimum}"
        );
    }
}

#[test]
fn the_stage_memo_gives_the_plain_values_twice_a_step() {
    // ẋ = −x + cos(3t) over 1000 steps of t += h, once with cos at every
    // stage and once through the memo: the same state bit for bit, with
    // 2 evaluations a step (+1 for the first), not 4. Catches a memo that
    // answers for a nearby time, keeps a stale value, or misses the stage-4
    // to next-step reuse.
    use asv_fixed_time::ode::StageMemo;
    let calls = std::cell::Cell::new(0usize);
    let memo = StageMemo::new(|t: f64| {
        calls.set(calls.get() + 1);
        (3.0 * t).cos()
    });
    let plain = |t: f64, x: &SVector<f64, 1>| -x + SVector::<f64, 1>::new((3.0 * t).cos());
    let cached = |t: f64, x: &SVector<f64, 1>| -x + SVector::<f64, 1>::new(memo.at(t));
    let (h, n) = (0.01, 1000);
    let (mut t, mut a, mut b) = (
        0.0_f64,
        SVector::<f64, 1>::new(1.0),
        SVector::<f64, 1>::new(1.0),
    );
    for _ in 0..n {
        a = rk4_step(plain, t, &a, h);
        b = rk4_step(cached, t, &b, h);
        assert_eq!(a[0].to_bits(), b[0].to_bits(), "t = {t}");
        t += h;
    }
    assert_eq!(calls.get(), 2 * n + 1);
    // A time one ulp away is another time: it is evaluated, and so is the
    // way back (cos may round both to one value, so the count decides).
    memo.at(t);
    let before = calls.get();
    memo.at(f64::from_bits(t.to_bits() + 1));
    memo.at(t);
    assert_eq!(calls.get(), before + 2);
}

#[test]
fn rk4_has_order_four_on_a_smooth_problem() {
    // ẋ = cos(t)·x, x(0) = 1: x(t) = exp(sin t), smooth and non-autonomous, so
    // a stage evaluated at the wrong time loses the order. Steps 0.2/2^k over
    // [0, 4]; observed order = mean log2 of successive error ratios
    // (DiffEqDevTools-style), asserted within 0.2 of 4.
    let f = |t: f64, x: &SVector<f64, 1>| x * t.cos();
    let errors: Vec<f64> = (0..5)
        .map(|k| {
            let h = 0.2 / 2f64.powi(k);
            let n = (4.0 / h).round() as usize;
            let mut x = SVector::<f64, 1>::new(1.0);
            for i in 0..n {
                x = rk4_step(f, i as f64 * h, &x, h);
            }
            (x[0] - 4f64.sin().exp()).abs()
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    let mean = orders.iter().sum::<f64>() / orders.len() as f64;
    println!("rk4: errors {errors:?}, orders {orders:.3?}, mean {mean:.3}");
    assert!(
        (mean - 4.0).abs() < 0.2,
        "observed order {mean} (errors {errors:?})"
    );
    // The first-stage output is f at (t, x) itself, not at a later stage.
    let g = |t: f64, x: &SVector<f64, 1>| (x * t.cos(), t);
    let (_, first) = rk4_step_with(g, 0.3, &SVector::<f64, 1>::new(1.0), 0.1);
    assert_eq!(first, 0.3);
}

#[test]
fn three_laws_track_case_1() {
    for name in ["ismc-case1", "ftdo-ismc", "ftuo-ismc"] {
        let trace = preset(name).run().unwrap();
        let late = trace.samples.iter().filter(|p| p.t >= 10.0);
        let worst = late.map(|p| p.eta_e.amax()).fold(0.0, f64::max);
        assert!(worst < 1e-4, "{name}: max |η_e| after 10 s = {worst:e}");
    }
}

#[test]
fn a_diverging_run_reports_time_and_state() {
    // A step far too large for the stiff ϱ' terms blows the state up.
    let sc = preset("ismc-case2");
    let err = sc
        .run_with(&SimConfig {
            step: 0.25,
            horizon: 50.0,
            record_interval: 0.25,
            divergence_bound: 1e6,
        })
        .unwrap_err();
    match &err {
        SimulationError::Diverged {
            time,
            state,
            reason,
        } => {
            assert!(*time > 0.0 && *time <= 50.0, "{time}");
            assert!(
                state.iter().any(|v| !v.is_finite() || v.abs() > 1e6),
                "{reason}"
            );
        }
        other => panic!("expected divergence, got {other}"),
    }
    let text = err.to_string();
    assert!(
        text.contains("diverged at t =") && text.contains("eta = [") && text.contains("nu_d = ["),
        "{text}"
    );
    // A tight bound stops a healthy run at the first crossing.
    // The reference drifts to |y_d| > 2 within 50 s.
    match sc.run_with(&SimConfig {
        divergence_bound: 2.0,
        ..sc.sim
    }) {
        Err(SimulationError::Diverged { time, reason, .. }) => {
            assert!(
                time > 0.0 && time < 50.0 && reason.contains("exceeds the divergence bound"),
                "{time}: {reason}"
            )
        }
        Err(other) => panic!("expected divergence, got {other}"),
        Ok(trace) => panic!(
            "run within |x| ≤ 2 finished ({} samples)",
            trace.samples.len()
        ),
    }
}

#[test]
fn bad_run_settings_name_the_field() {
    let sc = preset("ismc-case1");
    let field = |c: SimConfig| match sc.run_with(&c) {
        Err(SimulationError::Parameter(e)) => e.field,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        field(SimConfig {
            step: 0.0,
            ..sc.sim
        }),
        "step"
    );
    assert_eq!(
        field(SimConfig {
            step: f64::NAN,
            ..sc.sim
        }),
        "step"
    );
    assert_eq!(
        field(SimConfig {
            horizon: 1.0005,
            ..sc.sim
        }),
        "horizon"
    );
    assert_eq!(
        field(SimConfig {
            record_interval: 0.0125,
            step: 0.01,
            ..sc.sim
        }),
        "record_interval"
    );
    let nan_start = Scenario {
        initial: InitialConditions {
            nu: [0.0, f64::NAN, 0.0],
            ..sc.initial
        },
        ..sc.clone()
    };
    match nan_start.run() {
        Err(SimulationError::Parameter(e)) => assert_eq!(e.field, "initial.nu[1]"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_closed_loop_step_does_not_allocate() {
    let vessel = Vessel::cybership2();
    let ftuo = Ftuo::new(InertiaModel::of(&vessel), ObserverGains::section_5_3()).unwrap();
    let law = FtuoIsmc::new(
        FixedTimeLaw::new(FixedTimeGains::uniform(0.3, 5.0)).unwrap(),
        ReachingLaw::new(ReachingGains {
            xi_1: 4.0,
            xi_2: 4.0,
            alpha: 0.1,
            beta: 2.0,
        })
        .unwrap(),
        ftuo,
    );
    let thrust = PeriodicThrust::paper();
    let d = asv_fixed_time::disturbance::SinusoidalDisturbance::paper();
    // With magnitude limits active (the limited path, anti-windup included).
    let limits = ActuatorLimits::magnitude([100.0, 100.0, 10.0]).unwrap();
    let cl = ClosedLoop {
        plant: &vessel,
        reference_model: &vessel,
        thrust: &thrust,
        disturbance: &d,
        controller: &law,
        actuator: Some(&limits),
        noise: None,
    };
    let mut x = cl.initial_state(&InitialConditions::case1());
    let (count, _) = allocations_during(|| {
        for k in 0..1000 {
            x = cl.step(k as f64 * 1e-3, &x, 1e-3);
            let _ = cl.sample(k as f64 * 1e-3, &x);
        }
    });
    assert_eq!(count, 0, "1000 closed-loop steps allocated {count} times");
    let _ = NoDisturbance;
}

#[test]
fn an_integration_past_its_step_budget_is_an_error_naming_it() {
    // A wrong law must fail a test, not hang it: a stiff ẋ = −1e7 x forces
    // explicit steps of ~1e-7 s, so 1 s needs ~1e7 steps, far past the budget.
    let f = |_t: f64, x: &SVector<f64, 1>| x * -1e7;
    let tolerances = AdaptiveTolerances {
        max_steps: 10_000,
        ..AdaptiveTolerances::default()
    };
    let err =
        integrate_adaptive(f, 0.0, 1.0, SVector::<f64, 1>::new(1.0), 0.1, tolerances).unwrap_err();
    match &err {
        SimulationError::StepBudgetExceeded { budget, time, .. } => {
            assert_eq!(*budget, 10_000);
            assert!(*time > 0.0 && *time < 1.0, "{err}");
        }
        other => panic!("expected a budget error, got {other}"),
    }
    assert!(err.to_string().contains("10000 steps"), "{err}");
    // The Lemma 1 certificate's hardest state stays well inside the default budget.
    let law = FixedTimeLaw::new(FixedTimeGains::uniform(0.7, 5.0)).unwrap();
    let g = |_t: f64, x: &SVector<f64, 2>| Vector2::new(x[1], -law.scalar(x[0], x[1]));
    let tol = AdaptiveTolerances {
        rtol: 1e-8,
        atol: 1e-12,
        max_step: 0.01,
        ..AdaptiveTolerances::default()
    };
    // With the certificate's early stop at |x|∞ < 1e-7 (without it the error
    // control grinds on at x ≈ 0, for about 5e4 steps).
    let norm = |x: &SVector<f64, 2>| x.amax();
    let sol = integrate_adaptive_until(
        g,
        0.0,
        20.0,
        Vector2::new(1e6, 0.0),
        0.01,
        tol,
        Some((&norm, 1e-7)),
    )
    .unwrap();
    let steps = sol.accepted_steps + sol.rejected_steps;
    println!("Lemma 1 from (1e6, 0) to 1e-7: {steps} steps");
    assert!(steps * 10 < DEFAULT_STEP_BUDGET, "{steps} steps");
}

#[test]
fn the_reference_model_reproduces_the_simulators_desired_trajectory() {
    // ReferenceModel integrates (13)–(14) on its own (a 6-state RK4), the
    // simulator inside its 21-state closed loop: against the committed golden
    // trace of ismc-case1 (x_d … r_d every 0.1 s, h = 1 ms), advanced in 0.1 s
    // calls of 100 sub-steps. The same arithmetic in another code path, so
    // the agreement is to rounding; a wrong τ_d time, sub-step count or
    // state layout shows at the first row.
    use asv_fixed_time::reference::{ReferenceModel, ReferenceModelSpec};
    let golden = crate::common::golden_rows("ismc-case1");
    let ic = InitialConditions::case1();
    let mut reference = ReferenceModel::new(ReferenceModelSpec {
        model: Vessel::cybership2(),
        thrust: PeriodicThrust::paper(),
        t0: 0.0,
        eta_d: Vector3::from(ic.eta_d),
        nu_d: Vector3::from(ic.nu_d),
        max_step: 1e-3,
    })
    .unwrap();
    let mut worst = 0.0_f64;
    for row in &golden[1..] {
        let d = reference.advance(0.1).unwrap();
        assert!((reference.time() - row.t).abs() < 1e-9);
        let expected = [row.x_d, row.y_d, row.phi_d, row.u_d, row.v_d, row.r_d];
        for (a, b) in d.eta().iter().chain(d.nu().iter()).zip(expected) {
            worst = worst.max((a - b).abs());
        }
    }
    assert!(worst < 1e-9, "max |ReferenceModel − golden| = {worst:e}");
    // Θ_d handed over is Θ of (17) at (η_d, σ_d) with the reference model.
    let d = reference.desired();
    let sigma_d = asv_fixed_time::geometry::rotation(d.eta()[2]) * d.nu();
    let theta = asv_fixed_time::transform::theta(&Vessel::cybership2(), d.eta()[2], &sigma_d);
    assert_eq!(d.theta(), theta);
    // Bad input names its field.
    assert_eq!(reference.advance(0.0).unwrap_err().field, "dt");
    assert_eq!(
        ReferenceModel::new(ReferenceModelSpec {
            model: Vessel::cybership2(),
            thrust: PeriodicThrust::paper(),
            t0: 0.0,
            eta_d: Vector3::new(0.0, f64::NAN, 0.0),
            nu_d: Vector3::zeros(),
            max_step: 1e-3
        })
        .unwrap_err()
        .field,
        "eta_d[1]"
    );
}

#[test]
fn the_reference_model_converges_at_order_four() {
    // Halving max_step over 10 s: the differences of successive levels shrink
    // by 2⁴ (RK4 on the smooth (13)–(14)).
    use asv_fixed_time::reference::ReferenceModel;
    let ic = InitialConditions::case1();
    let end = |h: f64| {
        let mut r = ReferenceModel::new(asv_fixed_time::reference::ReferenceModelSpec {
            model: Vessel::cybership2(),
            thrust: PeriodicThrust::paper(),
            t0: 0.0,
            eta_d: Vector3::from(ic.eta_d),
            nu_d: Vector3::from(ic.nu_d),
            max_step: h,
        })
        .unwrap();
        let d = r.advance(10.0).unwrap();
        SVector::<f64, 6>::from_iterator(d.eta().iter().chain(d.nu().iter()).copied())
    };
    let (a, b, c) = (end(0.1), end(0.05), end(0.025));
    let order = ((a - b).amax() / (b - c).amax()).log2();
    assert!((order - 4.0).abs() < 0.3, "observed order {order}");
}

#[test]
fn actuator_limits_bound_the_applied_thrust_and_their_effect_is_measured() {
    // Section 5.1 case 2 asks 1134 N at t = 0 of a 23.8 kg model ship. With
    // |τ| ≤ [100 N, 100 N, 20 N m]: every applied τ within the limits (checked
    // on every RK4 step's τ), with and without the anti-windup of z (printed;
    // README "Embedding").
    let nominal = Scenario::preset("ismc-case2").unwrap();
    let limit = [100.0, 100.0, 20.0];
    println!("ismc-case2 |tau| <= {limit:?}: settle |eta_e| 1e-2 / 1e-3 (s), max |eta_e| 40-50 s");
    let mut results = Vec::new();
    for anti_windup in [None, Some(true), Some(false)] {
        let sc = Scenario {
            actuator: anti_windup.map(|a| ActuatorLimits {
                anti_windup: a,
                ..ActuatorLimits::magnitude(limit).unwrap()
            }),
            ..nominal.clone()
        };
        let trace = sc.run().unwrap();
        if anti_windup.is_some() {
            for tau in &trace.step_tau {
                for i in 0..3 {
                    assert!(tau[i].abs() <= limit[i], "applied {tau:?} beyond {limit:?}");
                }
            }
        }
        let settle = |level: f64| crate::common::eta_settling(&trace, level);
        let late = crate::common::late_eta_error(&trace, 40.0);
        let label = match anti_windup {
            None => "no limits",
            Some(true) => "limits, anti-windup",
            Some(false) => "limits, no anti-windup",
        };
        println!(
            "  {label:24} {:?} / {:?}   {late:.2e}",
            settle(1e-2),
            settle(1e-3)
        );
        // Anti-windup by conditional integration: case 2 asks far beyond
        // the limits over the first record interval, so every RK4 stage
        // there is limited and z of (22) stays exactly 0 with anti-windup,
        // while without it z integrates u_n from the first step.
        let z_first = trace.samples[1].controller.z;
        match anti_windup {
            Some(true) => assert_eq!(z_first, Vector3::zeros(), "z moved while limited"),
            Some(false) | None => assert!(z_first.amax() > 0.0, "{label}: z did not integrate"),
        }
        results.push((settle(1e-3), late));
    }
    // And the suspension changes the run: the late error differs.
    assert_ne!(
        results[1].1, results[2].1,
        "anti-windup on and off ran alike"
    );
    // Applied after the law: at t = 0 (same state) the limited τ is the
    // unlimited command clamped, axis by axis (1134 N asked in case 2).
    let free = nominal.run().unwrap().step_tau[0];
    let limited = Scenario {
        actuator: Some(ActuatorLimits::magnitude(limit).unwrap()),
        ..nominal.clone()
    }
    .run()
    .unwrap()
    .step_tau[0];
    for i in 0..3 {
        assert_eq!(
            limited[i],
            free[i].clamp(-limit[i], limit[i]),
            "axis {i}: {free:?} -> {limited:?}"
        );
    }
    assert!(
        free.iter().zip(limit).any(|(t, l)| t.abs() > l),
        "case 2 must exceed the limits at t = 0"
    );
    // A rate limit is for sampled loops: the simulator refuses it by name.
    let sc = Scenario {
        actuator: Some(ActuatorLimits {
            rate: [f64::INFINITY, 50.0, f64::INFINITY],
            ..ActuatorLimits::magnitude(limit).unwrap()
        }),
        ..nominal.clone()
    };
    match sc.build() {
        Err(e) => assert_eq!(e.field, "actuator.rate[1]"),
        Ok(_) => panic!("a rate limit in the simulator must be refused"),
    }
}

#[test]
fn measurement_noise_is_seeded_has_its_statistics_and_its_effect_is_measured() {
    // The stream: mean = bias, standard deviation = std (closed forms), to
    // 5 standard errors over 200 000 draws.
    let noise = MeasurementNoise {
        eta_std: [0.01, 0.02, 0.005],
        nu_std: [0.03, 0.0, 0.002],
        eta_bias: [0.1, 0.0, -0.01],
        nu_bias: [0.0, 0.05, 0.0],
        seed: 7,
    };
    let mut s = noise.stream();
    let n = 200_000;
    let bias = [0.1, 0.0, -0.01, 0.0, 0.05, 0.0];
    let (mut sum, mut sq) = ([0.0; 6], [0.0; 6]);
    for _ in 0..n {
        let o = s.next_offset();
        for i in 0..6 {
            sum[i] += o[i];
            // about the bias, so a zero deviation gives exactly zero
            sq[i] += (o[i] - bias[i]) * (o[i] - bias[i]);
        }
    }
    let std = [0.01, 0.02, 0.005, 0.03, 0.0, 0.002];
    for i in 0..6 {
        let mean = sum[i] / n as f64;
        let var = sq[i] / n as f64 - (mean - bias[i]) * (mean - bias[i]);
        assert!(
            (mean - bias[i]).abs() <= 5.0 * std[i] / (n as f64).sqrt() + 1e-12,
            "mean {i}: {mean}"
        );
        assert!(
            (var.max(0.0).sqrt() - std[i]).abs() <= 0.02 * std[i] + 1e-12,
            "std {i}: {}",
            var.sqrt()
        );
    }
    // Reproducible by seed, different across seeds; the true state is
    // recorded (the first record is the exact initial state, not y).
    let sc = |seed: u64| Scenario {
        noise: Some(MeasurementNoise { seed, ..noise }),
        ..Scenario::preset("ftdo-ismc").unwrap()
    };
    let config = SimConfig {
        horizon: 2.0,
        ..sc(1).sim
    };
    let (a, b, c) = (
        sc(1).run_with(&config).unwrap(),
        sc(1).run_with(&config).unwrap(),
        sc(2).run_with(&config).unwrap(),
    );
    assert!(a
        .samples
        .iter()
        .zip(&b.samples)
        .all(|(p, q)| p.eta == q.eta && p.tau == q.tau));
    assert!(a
        .samples
        .iter()
        .zip(&c.samples)
        .any(|(p, q)| p.eta != q.eta));
    // Bad input names the field.
    let bad = Scenario {
        noise: Some(MeasurementNoise {
            nu_std: [0.0, -1.0, 0.0],
            ..noise
        }),
        ..Scenario::preset("ftdo-ismc").unwrap()
    };
    match bad.build() {
        Err(e) => assert_eq!(e.field, "noise.nu_std[1]"),
        Ok(_) => panic!("a negative std must be refused"),
    }
    // Measured (printed; README "Embedding"): the observer runs under noise
    // (no bias), against the exact runs.
    let white = MeasurementNoise {
        eta_std: [0.01, 0.01, 0.005],
        nu_std: [0.01, 0.01, 0.005],
        seed: 1,
        ..MeasurementNoise::default_off()
    };
    println!("run                noise        observer band (2nd half)     max |eta_e| 40-50 s");
    for name in [
        "ftdo-ismc",
        "ftuo-ismc",
        "ftdo-ismc-uniform",
        "ftuo-ismc-uniform",
    ] {
        for noisy in [false, true] {
            let sc = Scenario {
                noise: noisy.then_some(white),
                ..Scenario::preset(name).unwrap()
            };
            let trace = sc.run().unwrap();
            let m = asv_fixed_time::report::measurement::measure(&trace, Some([9.0, 6.0, 3.0]));
            let band = m.observer.map(|o| o.band).unwrap_or([f64::NAN; 3]);
            let late = crate::common::late_eta_error(&trace, 40.0);
            println!(
                "{name:18} {:11}  [{:.4}, {:.4}, {:.4}]   {late:.2e}",
                if noisy { "1 cm, 5 mrad" } else { "none" },
                band[0],
                band[1],
                band[2]
            );
        }
    }
}

/// `ClosedLoop::step` evaluates τ_d and d once for RK4's two mid stages;
/// it must equal plain RK4 over `rhs` bit for bit on a run where both vary
/// with t (FTDO-ISMC of 5.2): catches a cache that hands a stage the forcing
/// of another time.
#[test]
fn the_shared_mid_stage_forcing_changes_no_bit() {
    let sc = Scenario::preset("ftdo-ismc").unwrap();
    let built = sc.build().unwrap();
    let cl = built.closed_loop();
    let mut x = cl.initial_state(&sc.initial);
    let mut y = x;
    let h = 1e-3;
    for k in 0..2000 {
        let t = 0.37 + k as f64 * h;
        x = cl.step(t, &x, h);
        y = rk4_step(|t, x| cl.rhs(t, x).0, t, &y, h);
        assert_eq!(x, y, "step {k}");
    }
}

/// The sampled loop refuses a horizon of no whole period and one of over
/// 1e8 periods, naming the horizon (cargo-mutants found both guards untested).
#[test]
fn a_sampled_run_needs_one_to_1e8_periods() {
    let sc = Scenario::preset("ismc-case1").unwrap();
    let run = |rate: f64, horizon: f64| {
        sc.run_sampled(
            None,
            &SampledConfig {
                rate,
                plant_step: 1e-3,
                horizon,
                divergence_bound: 1e6,
            },
        )
    };
    for (rate, horizon) in [(10.0, 0.04), (1e5, 2e3)] {
        match run(rate, horizon) {
            Err(SimulationError::Parameter(e)) => assert_eq!(e.field.name, "horizon", "{e}"),
            other => panic!("{rate} Hz over {horizon} s: {other:?}"),
        }
    }
    // One whole period is enough.
    assert_eq!(run(10.0, 0.1).unwrap().tau.len(), 1);
}

/// What a sampled run records besides τ, against values known here: the
/// error max(‖η − η_d‖∞, ‖σ_e‖∞) at t = 0 (fixed by the initial
/// conditions, both vessels at rest) and its decrease, the count of limited
/// samples under a limit every sample hits, `peak_thrust` as the largest
/// recorded |τᵢ|, and a divergence with its time. Written for the mutants
/// cargo-mutants found untested in `sim/sampled.rs`.
#[test]
fn a_sampled_run_records_errors_limits_peaks_and_divergence() {
    let sc = Scenario::preset("ismc-case1").unwrap();
    let ic = sc.initial;
    let run = |limits: Option<ActuatorLimits>, bound: f64| {
        sc.run_sampled(
            limits,
            &SampledConfig {
                rate: 50.0,
                plant_step: 1e-3,
                horizon: 2.0,
                divergence_bound: bound,
            },
        )
    };
    let free = run(None, 1e6).unwrap();
    // t = 0: η − η_d = (1, −1, π/4), σ_e = 0 (both at rest): the error is 1.
    let eta_e = Vector3::new(
        ic.eta[0] - ic.eta_d[0],
        ic.eta[1] - ic.eta_d[1],
        ic.eta[2] - ic.eta_d[2],
    );
    assert_eq!(free.error[0], eta_e.amax());
    assert_eq!(free.t.len(), 101);
    assert_eq!(free.error.len(), 101);
    // After the first period the vessel moves: σ_e ≠ 0 enters the error,
    // which stays at least ‖η_e‖∞ and is finite.
    assert!(free.error.iter().all(|e| e.is_finite() && *e >= 0.0));
    assert!(free.error[100] < free.error[0]);
    let peak = free
        .tau
        .iter()
        .flat_map(|v| v.iter())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    assert_eq!(peak_thrust(&free), peak);
    assert!(peak > 100.0, "the case-1 demand starts near 490 N");
    // A 1 N limit is hit at every sample.
    let limited = run(Some(ActuatorLimits::magnitude([1.0; 3]).unwrap()), 1e6).unwrap();
    assert_eq!(limited.limited_samples, limited.tau.len());
    assert!(peak_thrust(&limited) <= 1.0);
    // A divergence bound below the initial state: diverged after the first period.
    match run(None, 1.5) {
        Err(SimulationError::Diverged { time, .. }) => assert_eq!(time, 0.02),
        other => panic!("{other:?}"),
    }
}

/// `ClosedLoop::tracking_errors`, which the closed-loop decade sweeps judge
/// settling by, equals η − η_d and R(φ)ν − R(φ_d)ν_d of (15), (20) written
/// here from the documented layout [η, ν, η_d, ν_d, …] of the state, with
/// nalgebra's rotation: catches errors read from the wrong part of the state
/// or the wrong heading.
#[test]
fn the_closed_loops_tracking_errors_are_those_of_its_state() {
    let sc = Scenario::preset("ftuo-ismc").unwrap();
    let built = sc.build().unwrap();
    let cl = built.closed_loop();
    let mut x = cl.initial_state(&sc.initial);
    let h = 1e-3;
    let part = |x: &ClosedLoopState, i: usize| Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    let rot = |phi: f64| nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), phi);
    for k in 0..1500 {
        let t = k as f64 * h;
        if k % 100 == 0 {
            let (eta, nu, eta_d, nu_d) = (part(&x, 0), part(&x, 1), part(&x, 2), part(&x, 3));
            let e = cl.tracking_errors(&x);
            let sigma_e = rot(eta[2]) * nu - rot(eta_d[2]) * nu_d;
            assert!((e.eta_e - (eta - eta_d)).amax() < 1e-15, "t = {t}");
            assert!((e.sigma_e - sigma_e).amax() < 1e-12, "t = {t}");
        }
        x = cl.step(t, &x, h);
    }
}

/// Noise goes to the law's input, not to the plant, and the record holds
/// the true state. With a bias b on x and y alone (no noise), the law of a
/// run from η(0) sees η + b, exactly what the law of a noise-free run from
/// η(0) + b sees; neither the plant (6)–(7) nor the reference depends on x
/// or y, so the two runs have the same τ at every step and the first's true
/// η is the second's minus b throughout. Catches the offset added to the
/// plant's state (the recorded η would carry b), the offset missing from
/// the law's input (τ would differ at the first step), and a first record
/// that is the measurement rather than the exact initial state. Over 0.5 s:
/// from about 0.6 s on, the observer's sign() turns the last-bit difference
/// of η + b against η(0) + b into 1e-1 N (measured).
#[test]
fn a_bias_reaches_the_law_not_the_plant_and_the_record_is_true() {
    let b = [0.5, -0.3];
    let base = Scenario::preset("ftdo-ismc").unwrap();
    let noisy = Scenario {
        noise: Some(MeasurementNoise {
            eta_bias: [b[0], b[1], 0.0],
            seed: 3,
            ..MeasurementNoise::default_off()
        }),
        ..base.clone()
    };
    let mut shifted = base.clone();
    shifted.initial.eta[0] += b[0];
    shifted.initial.eta[1] += b[1];
    let config = SimConfig {
        horizon: 0.5,
        ..base.sim
    };
    let (a, s) = (
        noisy.run_with(&config).unwrap(),
        shifted.run_with(&config).unwrap(),
    );
    // The first record is the exact initial state, not the measurement.
    assert_eq!(a.samples[0].eta, Vector3::from(base.initial.eta));
    assert_eq!(a.samples[0].nu, Vector3::from(base.initial.nu));
    // The law saw η + b: the same τ as the shifted run, from the first step
    // on, and not the τ of the exact run from η(0).
    assert_eq!(a.step_tau[0], s.step_tau[0]);
    let exact = base.run_with(&config).unwrap();
    assert_ne!(a.step_tau[0], exact.step_tau[0]);
    for (k, (p, q)) in a.step_tau.iter().zip(&s.step_tau).enumerate() {
        let gap = (0..3).map(|i| (p[i] - q[i]).abs()).fold(0.0, f64::max);
        assert!(gap < 1e-6, "tau at step {k} differs by {gap}");
    }
    // The plant integrated the true state: η is the shifted run's minus b.
    for (p, q) in a.samples.iter().zip(&s.samples) {
        let d = Vector3::new(q.eta[0] - b[0], q.eta[1] - b[1], q.eta[2]) - p.eta;
        assert!(d.amax() < 1e-9, "t = {}: eta off by {}", p.t, d.amax());
        assert!((p.nu - q.nu).amax() < 1e-9, "t = {}", p.t);
    }
}

/// The noise stream is bias + std × the seeded ChaCha8 standard normals, η
/// then ν, one normal per component in that order (drawn here from the
/// same crates, not through the crate's stream). The statistics test cannot
/// see a sign flip of the normal (a symmetric law); this pins the stream.
/// Found by cargo-mutants (`+` → `-` in `next_offset`, two survivors).
#[test]
fn the_noise_stream_is_bias_plus_std_times_the_seeded_normals() {
    use rand::SeedableRng;
    use rand_distr::Distribution;
    let noise = MeasurementNoise {
        eta_std: [0.01, 0.02, 0.005],
        nu_std: [0.03, 0.04, 0.002],
        eta_bias: [0.1, -0.2, 0.3],
        nu_bias: [-0.05, 0.06, 0.07],
        seed: 11,
    };
    let mut stream = noise.stream();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for step in 0..100 {
        let offset = stream.next_offset();
        for (i, value) in offset.iter().enumerate() {
            let normal: f64 = rand_distr::StandardNormal.sample(&mut rng);
            let (bias, std) = if i < 3 {
                (noise.eta_bias[i], noise.eta_std[i])
            } else {
                (noise.nu_bias[i - 3], noise.nu_std[i - 3])
            };
            assert_eq!(*value, bias + std * normal, "step {step}, component {i}");
        }
    }
}

/// The measurement offset in the closed loop's right-hand side, η and ν
/// both: the law's τ from the true state x with offset o is the τ of the
/// offset-free right-hand side at the state whose η and ν are x's plus o
/// (the law reads only the measurement, the desired state and its own
/// state), bit for bit, and unlike the τ at x itself; the plant's part of ẋ
/// is that of the true state (η̇ = R(ψ)ν of x). `unpack_measured` hands out
/// η + o and ν + o. Catches an offset subtracted, or added to ν's place
/// from η's, in either (cargo-mutants: `y.nu += …` → `-=` survived in both;
/// the bias test above moves η only).
#[test]
fn a_measurement_offset_reaches_the_law_as_eta_plus_o_and_nu_plus_o() {
    for name in ["ismc-case1", "ftdo-ismc", "ftuo-ismc"] {
        let sc = Scenario::preset(name).unwrap();
        let built = sc.build().unwrap();
        let cl = built.closed_loop();
        let x = cl.initial_state(&sc.initial);
        let o = [0.05, -0.04, 0.03, 0.2, -0.1, 0.07];
        let mut shifted = x;
        for i in 0..6 {
            shifted[i] += o[i];
        }
        let t = 0.3;
        let (dx, tau) = cl.rhs_measured(t, &x, Some(&o));
        let (_, tau_shifted) = cl.rhs(t, &shifted);
        let (_, tau_true) = cl.rhs(t, &x);
        assert_eq!(tau, tau_shifted, "{name}");
        assert_ne!(tau, tau_true, "{name}");
        let (true_dx, _) = cl.rhs(t, &x);
        let eta_dot = Vector3::new(dx[0], dx[1], dx[2]);
        let true_eta_dot = Vector3::new(true_dx[0], true_dx[1], true_dx[2]);
        assert_eq!(eta_dot, true_eta_dot, "{name}: η̇ is the true state's");
        let (y, _, _) = cl.unpack_measured(t, &x, Some(&o));
        let (y_true, _, _) = cl.unpack(t, &x);
        assert_eq!(y.eta, y_true.eta + Vector3::new(o[0], o[1], o[2]), "{name}");
        assert_eq!(y.nu, y_true.nu + Vector3::new(o[3], o[4], o[5]), "{name}");
    }
}

/// The recorded lumped disturbance's rate Φ̇ (which Assumption 2's sup|Φ̇|
/// is measured from) is the time derivative of the recorded Φ along the
/// closed loop: a central difference of Φ at x ± δẋ, t ± δ (δ = 1e-6; Φ
/// depends on the state through ψ and ν only, so this is dΦ/dt to O(δ²),
/// also where τ switches), at four states along each run, away from ν = 0. Catches a
/// sign of the S(r) term or of the Jacobian term, or ḋ dropped
/// (cargo-mutants: three such mutants survived).
#[test]
fn the_lumped_disturbance_rate_is_the_derivative_of_the_lumped_disturbance() {
    for name in ["ismc-case1", "ftdo-ismc", "ftuo-ismc"] {
        let sc = Scenario::preset(name).unwrap();
        let built = sc.build().unwrap();
        let cl = built.closed_loop();
        let mut x = cl.initial_state(&sc.initial);
        let (h, delta) = (1e-3, 1e-6);
        for k in 0..2000 {
            let t = k as f64 * h;
            // Not at t = 0, where ν = 0 sits on the kinks of |u|, |v|, |r|.
            if k % 500 == 250 {
                let (dx, _) = cl.rhs(t, &x);
                // The premise: no component of ν crosses 0 (a kink of |·|)
                // within x ± δẋ.
                for i in 0..3 {
                    assert!(
                        x[3 + i].abs() > 1e3 * delta * dx[3 + i].abs(),
                        "{name}, t = {t}: ν[{i}] = {} is at a kink",
                        x[3 + i]
                    );
                }
                let s = cl.sample(t, &x);
                let plus = cl.sample(t + delta, &(x + dx * delta));
                let minus = cl.sample(t - delta, &(x - dx * delta));
                let fd = (plus.lumped_disturbance - minus.lumped_disturbance) / (2.0 * delta);
                let gap = (fd - s.lumped_disturbance_rate).amax();
                assert!(
                    gap <= 1e-6 * (1.0 + s.lumped_disturbance_rate.amax()),
                    "{name}, t = {t}: {fd} vs {}",
                    s.lumped_disturbance_rate
                );
            }
            x = cl.step(t, &x, h);
        }
    }
}

/// A state at the divergence bound is not beyond it: a run whose largest
/// initial |component| equals the bound passes the check at t = 0 (any
/// divergence comes later). Catches `>` read as `>=` in the bound's check.
#[test]
fn a_state_exactly_at_the_divergence_bound_has_not_diverged() {
    let sc = Scenario::preset("ismc-case1").unwrap();
    let built = sc.build().unwrap();
    let x0 = built.closed_loop().initial_state(&sc.initial);
    let bound = x0.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(bound > 0.0);
    let config = SimConfig {
        horizon: sc.sim.step,
        divergence_bound: bound,
        ..sc.sim
    };
    match sc.run_with(&config) {
        Ok(_) => {}
        Err(SimulationError::Diverged { time, .. }) => {
            assert!(time > 0.0, "diverged at t = {time}")
        }
        Err(other) => panic!("{other}"),
    }
}
