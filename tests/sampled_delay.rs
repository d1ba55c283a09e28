//! One period of computational delay (`Timing::OnePeriodDelay`), the loop a
//! Jacobi co-simulation master runs: each step returns the τ computed at the
//! previous sample (zero at the first and after a reset), and the law's
//! state integrates that τ, the one the plant receives. Checked against a
//! second loop written here from the law's own `initial_state`, `output` and
//! `derivative` (it shares only `ode::rk4_step` and `ActuatorLimits::apply_in`
//! with the crate, so the two agree to the bit).

use asv_fixed_time::control::*;
use asv_fixed_time::ode::rk4_step;
use asv_fixed_time::vessel::Vessel;
use nalgebra::Vector3;

/// FTDO-ISMC with gains whose every pair differs: its observer (29)
/// integrates τ, so a state advanced with the wrong τ shows.
fn law() -> FtdoIsmc {
    let fixed = FixedTimeLaw::new(FixedTimeGains {
        rho: 0.4,
        k1: 3.0,
        k1_prime: 4.0,
        k1_double_prime: 5.0,
        k2: 6.0,
        k2_prime: 7.0,
        k2_double_prime: 8.0,
    })
    .unwrap();
    let reaching = ReachingLaw::new(ReachingGains {
        xi_1: 2.5,
        xi_2: 3.5,
        alpha: 0.3,
        beta: 1.7,
    })
    .unwrap();
    let observer = Ftdo::with_law(ObserverLaw::Paper(ObserverGains {
        lambda_1: [5.0, 6.0, 7.0],
        lambda_2: [8.0, 9.0, 10.0],
        beta: [9.5, 7.5, 4.5],
        gamma: [0.4, 0.5, 1.2],
    }))
    .unwrap();
    FtdoIsmc::new(Ismc::new(Vessel::cybership2(), fixed, reaching), observer)
}

/// Sample k's measurement and desired state: a pose that moves, so every
/// sample's τ differs from the last.
fn sample(k: usize) -> (Measurement, Desired) {
    let k = k as f64;
    let y = Measurement {
        eta: Vector3::new(2.0 - 0.01 * k, 1.0 + 0.02 * k, 0.5 + 0.003 * k),
        nu: Vector3::new(0.1 * (0.3 * k).sin(), -0.05, 0.02 * k.cos()),
    };
    let yd = Desired::of_model(
        &Vessel::cybership2(),
        Vector3::new(1.0, 2.0, 0.7),
        Vector3::new(0.05, 0.0, 0.01),
        Vector3::new(5.0, 2.0, 0.3),
    );
    (y, yd)
}

const DT: f64 = 0.02;
const SUBSTEPS: usize = 20; // DT / max_substep 1e-3

/// The delayed loop written out: (returned τ, state after) per sample.
fn by_hand(
    law: &FtdoIsmc,
    limits: Option<ActuatorLimits>,
    n: usize,
) -> Vec<(Vector3<f64>, ObserverLawState)> {
    let mut state = None;
    let (mut pending, mut pending_limited) = (Vector3::zeros(), false);
    let mut out = Vec::new();
    for k in 0..n {
        let (y, yd) = sample(k);
        let t = k as f64 * DT;
        let x = state.unwrap_or_else(|| law.initial_state(&y, &yd));
        let command = law.output(t, &x, &y, &yd);
        let base = (k > 0).then_some((&pending, DT));
        let (computed, limited) = match &limits {
            Some(l) => l.apply_in(&command, base),
            None => (command, false),
        };
        let applied = pending;
        let freeze = pending_limited && limits.is_some_and(|l| l.anti_windup);
        let h = DT / SUBSTEPS as f64;
        let mut next = x;
        for j in 0..SUBSTEPS {
            next = rk4_step(
                |s, x| {
                    let dx = law.derivative(s, x, &y, &yd, &applied);
                    if freeze {
                        law.suspend_integral(dx)
                    } else {
                        dx
                    }
                },
                t + j as f64 * h,
                &next,
                h,
            );
        }
        out.push((applied, next));
        state = Some(next);
        (pending, pending_limited) = (computed, limited);
    }
    out
}

fn delayed(limits: Option<ActuatorLimits>) -> SampledController<FtdoIsmc> {
    let c = SampledController::new(law(), 1e-3)
        .unwrap()
        .with_timing(Timing::OnePeriodDelay);
    match limits {
        Some(l) => c.with_limits(l).unwrap(),
        None => c,
    }
}

/// Catches: the computed τ returned at once, the state advanced with the
/// computed τ instead of the applied one, the next τ computed from the
/// state after the step instead of before it.
#[test]
fn each_step_returns_and_integrates_the_previous_samples_tau() {
    let mut c = delayed(None);
    assert_eq!(c.timing(), Timing::OnePeriodDelay);
    let want = by_hand(&law(), None, 40);
    let mut immediate = SampledController::new(law(), 1e-3).unwrap();
    for (k, (tau, state)) in want.iter().enumerate() {
        let (y, yd) = sample(k);
        let got = c.step(DT, &y, &yd).unwrap();
        assert_eq!(got, *tau, "sample {k}");
        assert_eq!(c.held_thrust(), *tau);
        assert_eq!(*c.state().unwrap(), *state, "sample {k}: the state");
        // The immediate controller returns, one sample earlier, what the
        // delayed one returns now (same inputs, but its state integrated
        // another τ, so only the first pair is equal).
        let now = immediate.step(DT, &y, &yd).unwrap();
        if k == 0 {
            assert_eq!(got, Vector3::zeros());
            assert_ne!(now, got);
            assert_eq!(c.progress().pending, now);
        }
    }
}

/// Catches: the rate limit taken around the τ returned by the last step
/// (two samples back) instead of the one computed at it, and anti-windup
/// keyed to the computed τ's flag instead of the applied τ's.
#[test]
fn limits_act_on_consecutive_applied_taus_and_freeze_z_while_the_applied_one_is_limited() {
    let limits = ActuatorLimits {
        magnitude: [60.0, 80.0, 6.0],
        rate: [900.0, 1200.0, 80.0],
        anti_windup: true,
    };
    let want = by_hand(&law(), Some(limits), 40);
    let mut c = delayed(Some(limits));
    let mut previous: Option<Vector3<f64>> = None;
    let mut limited_steps = 0;
    for (k, (tau, state)) in want.iter().enumerate() {
        let (y, yd) = sample(k);
        let got = c.step(DT, &y, &yd).unwrap();
        assert_eq!(got, *tau, "sample {k}");
        assert_eq!(*c.state().unwrap(), *state, "sample {k}: the state");
        limited_steps += usize::from(c.was_limited());
        // From the third applied τ on (the second computed), consecutive
        // applied τ differ by at most rate·dt per axis.
        if let (Some(p), true) = (previous, k >= 2) {
            for i in 0..3 {
                assert!(
                    (got[i] - p[i]).abs() <= limits.rate[i] * DT * (1.0 + 1e-12),
                    "sample {k}, axis {i}: {} then {}",
                    p[i],
                    got[i]
                );
            }
        }
        previous = Some(got);
    }
    assert!(
        limited_steps >= 5,
        "the limits acted at {limited_steps} samples"
    );
}

/// Catches: a reset that keeps the pending τ, and progress that drops it.
#[test]
fn reset_forgets_the_pending_tau_and_progress_carries_it() {
    let mut a = delayed(None);
    for k in 0..10 {
        let (y, yd) = sample(k);
        a.step(DT, &y, &yd).unwrap();
    }
    let saved = a.progress();
    assert_ne!(saved.pending, Vector3::zeros());
    let mut b = delayed(None);
    b.resume(saved).unwrap();
    for k in 10..20 {
        let (y, yd) = sample(k);
        assert_eq!(a.step(DT, &y, &yd).unwrap(), b.step(DT, &y, &yd).unwrap());
        assert_eq!(a.state(), b.state());
    }
    let mut bad = b.progress();
    bad.pending[1] = f64::NAN;
    let message = b.resume(bad).unwrap_err().to_string();
    assert!(message.contains("pending[1]"), "{message}");
    a.reset(0.0).unwrap();
    let (y, yd) = sample(0);
    assert_eq!(a.step(DT, &y, &yd).unwrap(), Vector3::zeros());
}

/// The simulator's sampled loop takes the timing from its config: with one
/// period of delay the first period's τ is zero and each later τ is the
/// immediate loop's law evaluated one sample late (checked on the first
/// two, where both loops have seen the same plant).
#[test]
fn the_sampled_loop_applies_the_timing_it_is_given() {
    use asv_fixed_time::scenario::Scenario;
    use asv_fixed_time::sim::{SampleClock, SampledConfig};
    let sc = Scenario::preset("ftuo-ismc").unwrap();
    let run = |timing| {
        sc.run_sampled(
            None,
            &SampledConfig {
                rate: 50.0,
                plant_step: 1e-3,
                horizon: 1.0,
                divergence_bound: 1e6,
                timing,
                clock: SampleClock::Multiples,
            },
        )
        .unwrap()
    };
    let now = run(Timing::Immediate);
    let late = run(Timing::OnePeriodDelay);
    assert_eq!(late.tau[0], [0.0; 3]);
    assert_ne!(now.tau[0], [0.0; 3]);
    // Sample 0 sees the same plant in both runs and the same initial state.
    assert_eq!(late.tau[1], now.tau[0]);
    assert_eq!(late.tau.len(), now.tau.len());
}

/// The nanosecond clock gives libcosim's sample times, (k·2·10⁷)/10⁹ for
/// 50 Hz, computed here as C++'s `std::chrono` conversion does; they differ
/// from k·0.02 in the last bit at some samples (so a clock ignored shows), and
/// the plant sees them through the disturbance (42). A period that is not a
/// whole number of nanoseconds is refused, naming the rate.
#[test]
fn the_nanosecond_clock_gives_a_masters_integer_nanosecond_times() {
    use asv_fixed_time::scenario::Scenario;
    use asv_fixed_time::sim::{SampleClock, SampledConfig};
    let sc = Scenario::preset("ftuo-ismc").unwrap();
    let config = |rate, clock| SampledConfig {
        rate,
        plant_step: 1e-3,
        horizon: 2.0,
        divergence_bound: 1e6,
        timing: Timing::OnePeriodDelay,
        clock,
    };
    let ns = sc
        .run_sampled(None, &config(50.0, SampleClock::Nanoseconds))
        .unwrap();
    let k_t = sc
        .run_sampled(None, &config(50.0, SampleClock::Multiples))
        .unwrap();
    let mut apart = 0;
    for (k, t) in ns.t.iter().enumerate() {
        assert_eq!(*t, (k as f64 * 2e7) / 1e9, "sample {k}");
        apart += usize::from(*t != k as f64 * 0.02);
    }
    assert!(apart > 0, "the two clocks agree at every sample");
    assert_ne!(ns.plant, k_t.plant);
    assert_eq!(ns.plant[0], k_t.plant[0]);
    assert_eq!(ns.plant.len(), ns.t.len());
    // 13 ms: 1/(1/0.013) is an ulp above 0.013, still 13 000 000 ns.
    let t13 = sc
        .run_sampled(None, &config(1.0 / 0.013, SampleClock::Nanoseconds))
        .unwrap()
        .t;
    for (k, t) in t13.iter().enumerate() {
        assert_eq!(*t, (k as f64 * 1.3e7) / 1e9, "sample {k}");
    }
    // A period 1e-12 off a whole number of nanoseconds is not one.
    let off = 1.0 / (0.02 * (1.0 + 1e-12));
    assert!(sc
        .run_sampled(None, &config(off, SampleClock::Nanoseconds))
        .is_err());
    let err = sc
        .run_sampled(None, &config(3e4, SampleClock::Nanoseconds))
        .unwrap_err()
        .to_string();
    assert!(err.contains("rate") && err.contains("nanoseconds"), "{err}");
}

/// Switched to one period of delay after steps, the next step applies the τ
/// the last one returned (a delayed loop holds its output), not zero;
/// switched back, it applies its own τ at once. Catches a switch that
/// keeps a stale pending τ or restarts the delay from zero.
#[test]
fn switching_timing_mid_run_holds_the_last_tau_over_the_next_period() {
    let mut now = SampledController::new(law(), 1e-3).unwrap();
    for k in 0..5 {
        let (y, yd) = sample(k);
        now.step(DT, &y, &yd).unwrap();
    }
    let last = now.held_thrust();
    let mut twin = now.clone();
    let mut late = now.with_timing(Timing::OnePeriodDelay);
    let (y, yd) = sample(5);
    assert_eq!(late.step(DT, &y, &yd).unwrap(), last);
    let computed = twin.step(DT, &y, &yd).unwrap();
    assert_eq!(late.progress().pending, computed);
    let mut back = late.with_timing(Timing::Immediate);
    assert_eq!(back.progress().pending, Vector3::zeros());
    let (y, yd) = sample(6);
    let own = back
        .controller()
        .output(back.time(), back.state().unwrap(), &y, &yd);
    assert_eq!(back.step(DT, &y, &yd).unwrap(), own);
}

/// The sampled loop on the nanosecond clock with one period of delay
/// against a loop written here from its definition (t_k = (k·2·10⁷)/10⁹,
/// each period t_{k+1} − t_k for the law, the plant's ⌈dt/1 ms⌉ RK4
/// sub-steps and the reference model; the τ applied is the one computed a
/// sample earlier): τ and the recorded η, ν equal at every sample. Catches
/// the period taken as T on this clock, a ν recorded from the wrong
/// component, the timing not handed to the controller.
#[test]
fn the_nanosecond_delayed_loop_equals_one_written_from_its_definition() {
    use asv_fixed_time::scenario::Scenario;
    use asv_fixed_time::sim::{SampleClock, SampledConfig};
    use nalgebra::SVector;
    let sc = Scenario::preset("ftdo-ismc").unwrap();
    let built = sc.build().unwrap();
    let mut law = SampledController::new(built.controller.as_ref(), 1e-3)
        .unwrap()
        .with_timing(Timing::OnePeriodDelay);
    let mut reference = crate::common::scenario_reference(&sc, &built);
    let ic = sc.initial;
    let mut x = SVector::<f64, 6>::from_iterator(ic.eta.iter().chain(&ic.nu).copied());
    let mut desired = reference.desired();
    let (mut taus, mut plant) = (Vec::new(), Vec::new());
    let time = |k: usize| (k as f64 * 2e7) / 1e9;
    for k in 0..150 {
        let (t, dt) = (time(k), time(k + 1) - time(k));
        plant.push(core::array::from_fn::<f64, 6, _>(|i| x[i]));
        let y = Measurement {
            eta: x.fixed_rows::<3>(0).into_owned(),
            nu: x.fixed_rows::<3>(3).into_owned(),
        };
        let tau = law.step(dt, &y, &desired).unwrap();
        taus.push([tau[0], tau[1], tau[2]]);
        let n = (dt / 1e-3).ceil().max(1.0);
        x = crate::common::plant_over(&built, &tau, t, x, dt / n, n as usize);
        desired = reference.advance(dt).unwrap();
    }
    plant.push(core::array::from_fn(|i| x[i]));
    let lib = sc
        .run_sampled(
            None,
            &SampledConfig {
                rate: 50.0,
                plant_step: 1e-3,
                horizon: 3.0,
                divergence_bound: 1e6,
                timing: Timing::OnePeriodDelay,
                clock: SampleClock::Nanoseconds,
            },
        )
        .unwrap();
    assert_eq!(lib.tau, taus);
    assert_eq!(lib.plant, plant);
    // Some periods are not T: the clock's own step.
    assert!((0..150).any(|k| time(k + 1) - time(k) != 0.02));
}
