//! The closed loop's guards: a diverging run reports its time and state, bad
//! settings name their field, a step allocates nothing, a step budget is an
//! error, a sampled run's period count and records, the tracking errors read
//! from the state, and the divergence bound itself.

use asv_fixed_time::control::*;
use asv_fixed_time::disturbance::NoDisturbance;
use asv_fixed_time::reference::PeriodicThrust;
use asv_fixed_time::scenario::Scenario;
use asv_fixed_time::sim::*;
use asv_fixed_time::vessel::Vessel;
use nalgebra::{SVector, Vector2, Vector3};

use crate::alloc_counter::allocations_during;
use crate::common::*;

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
    let mut x = cl.initial_state(&InitialConditions::case1(), &Sensor::Exact);
    let (count, _) = allocations_during(|| {
        for k in 0..1000 {
            x = cl.step(k as f64 * 1e-3, &x, 1e-3);
            let _ = cl.sample(k as f64 * 1e-3, &x, &Sensor::Exact);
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
                timing: asv_fixed_time::control::Timing::Immediate,
                clock: asv_fixed_time::sim::SampleClock::Multiples,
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
                timing: asv_fixed_time::control::Timing::Immediate,
                clock: asv_fixed_time::sim::SampleClock::Multiples,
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
    let mut x = cl.initial_state(&sc.initial, &Sensor::Exact);
    let h = 1e-3;
    // The layout written out here: [η, ν, η_d, ν_d, …].
    let part = |x: &ClosedLoopState, i: usize| {
        let x = x.to_array();
        Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2])
    };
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

/// A state at the divergence bound is not beyond it: a run whose largest
/// initial |component| equals the bound passes the check at t = 0 (any
/// divergence comes later). Catches `>` read as `>=` in the bound's check.
#[test]
fn a_state_exactly_at_the_divergence_bound_has_not_diverged() {
    let sc = Scenario::preset("ismc-case1").unwrap();
    let built = sc.build().unwrap();
    let x0 = built
        .closed_loop()
        .initial_state(&sc.initial, &Sensor::Exact);
    let bound = x0.vector().iter().fold(0.0_f64, |m, v| m.max(v.abs()));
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
