//! The discrete-time (sampled) use of the laws (`control::SampledController`):
//! τ held between samples, actuator limits and anti-windup, RK4 sub-steps
//! and their times, input errors that name their field.

use asv_fixed_time::control::*;
use asv_fixed_time::vessel::Vessel;
use nalgebra::{SVector, Vector3};

use crate::common::*;

#[test]
fn sampled_controller_holds_thrust_and_tracks() {
    // The ISMC sampled every 2 ms (x_c advanced in two 1 ms RK4 sub-steps),
    // plant integrated by RK4 at 0.5 ms with τ held: tracking still converges
    // (to the level the sampling allows).
    use asv_fixed_time::ode::rk4_step;
    use asv_fixed_time::reference::{PeriodicThrust, ReferenceThrust};
    use asv_fixed_time::sim::InitialConditions;
    let vessel = Vessel::cybership2();
    let law = Ismc::new(vessel, fixed_time(0.7), reaching(0.5));
    let mut sampled = SampledController::new(law, 1e-3).unwrap();
    let period = 2e-3;
    let ic = InitialConditions::case2();
    let thrust = PeriodicThrust::paper();
    let mut x = SVector::<f64, 12>::from_iterator(
        ic.eta
            .iter()
            .chain(&ic.nu)
            .chain(&ic.eta_d)
            .chain(&ic.nu_d)
            .copied(),
    );
    let sub = 4;
    let h = period / sub as f64;
    let mut worst_late = 0.0_f64;
    for k in 0..5000 {
        let t = k as f64 * period;
        let y = Measurement {
            eta: x.fixed_rows::<3>(0).into_owned(),
            nu: x.fixed_rows::<3>(3).into_owned(),
        };
        let yd = Desired::of_model(
            &vessel,
            x.fixed_rows::<3>(6).into_owned(),
            x.fixed_rows::<3>(9).into_owned(),
            thrust.thrust(t),
        );
        let z_before = sampled.state().copied().unwrap_or_default();
        let tau = sampled.step(period, &y, &yd).unwrap();
        assert_eq!(tau, sampled.held_thrust());
        if k < 3 {
            // With y held, ż = u_n(η_e, σ_e) is constant over the sample, so
            // RK4 integrates it exactly: z gains dt·u_n (a closed form that
            // catches a wrong dt, a lost sub-step or an unheld measurement).
            let e = TrackingErrors::new(&y, &yd);
            let expected = z_before
                + period
                    * sampled
                        .controller()
                        .fixed_time_law()
                        .output(&e.eta_e, &e.sigma_e);
            let z = *sampled.state().unwrap();
            assert!(
                (z - expected).amax() <= 1e-14 * expected.amax().max(1.0),
                "{z} vs {expected}"
            );
        }
        if t > 8.0 {
            worst_late = worst_late.max((y.eta - yd.eta()).amax());
        }
        for j in 0..sub {
            let f = |t: f64, x: &SVector<f64, 12>| {
                let (a, b) = vessel.plant_rhs(
                    &x.fixed_rows::<3>(0).into_owned(),
                    &x.fixed_rows::<3>(3).into_owned(),
                    &tau,
                    &Vector3::zeros(),
                );
                let (c, d) = vessel.plant_rhs(
                    &x.fixed_rows::<3>(6).into_owned(),
                    &x.fixed_rows::<3>(9).into_owned(),
                    &thrust.thrust(t),
                    &Vector3::zeros(),
                );
                SVector::<f64, 12>::from_iterator(a.iter().chain(&b).chain(&c).chain(&d).copied())
            };
            x = rk4_step(f, t + j as f64 * h, &x, h);
        }
    }
    assert!((sampled.time() - 5000.0 * period).abs() < 1e-9);
    assert!(
        worst_late < 1e-3,
        "sampled ISMC: max |η_e| after 8 s = {worst_late:e}"
    );
}

#[test]
fn sampled_controller_input_errors_name_their_field() {
    let vessel = Vessel::cybership2();
    let law = || Ismc::new(vessel, fixed_time(0.7), reaching(0.5));
    for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert_eq!(
            SampledController::new(law(), bad).unwrap_err().field,
            "max_substep"
        );
    }
    let mut c = SampledController::new(law(), 1e-3).unwrap();
    assert_eq!(c.max_substep(), 1e-3);
    let (y, yd) = sample_state(&vessel);
    for bad in [0.0, -0.02, f64::NAN, f64::INFINITY] {
        assert_eq!(c.step(bad, &y, &yd).unwrap_err().field, "dt");
    }
    let mut y_nan = y;
    y_nan.nu[1] = f64::NAN;
    assert_eq!(c.step(0.02, &y_nan, &yd).unwrap_err().field, "nu[1]");
    let mut theta = yd.theta();
    theta[2] = f64::INFINITY;
    let yd_inf = Desired::from_parts(yd.eta(), yd.nu(), yd.thrust(), theta);
    assert_eq!(c.step(0.02, &y, &yd_inf).unwrap_err().field, "theta_d[2]");
    // Nothing was advanced by the rejected calls.
    assert!(c.state().is_none());
    assert_eq!(c.time(), 0.0);
    c.step(0.02, &y, &yd).unwrap();
    assert!(c.state().is_some());
    assert!((c.time() - 0.02).abs() < 1e-15);
    // Reset forgets the state and restarts the clock; set_state checks it.
    c.reset(5.0).unwrap();
    assert!(c.state().is_none());
    assert_eq!(c.time(), 5.0);
    assert_eq!(c.reset(f64::NAN).unwrap_err().field, "t0");
    // The ISMC's own state is z of (22); the packed state of a law chosen
    // at run time names its three parts.
    assert_eq!(
        c.set_state(Vector3::new(0.0, f64::NAN, 0.0))
            .unwrap_err()
            .field,
        "z[1]"
    );
    let packed: Box<dyn SimulatedController> = Box::new(law());
    let mut c = SampledController::new(packed.as_ref(), 1e-3).unwrap();
    let mut slots = [0.0; 9];
    slots[6] = f64::NAN;
    assert_eq!(
        c.set_state(PackedState::from_array(&slots))
            .unwrap_err()
            .field,
        "estimate[0]"
    );
    slots[6] = 1.0;
    slots[5] = f64::INFINITY;
    assert_eq!(
        c.set_state(PackedState::from_array(&slots))
            .unwrap_err()
            .field,
        "observer[2]"
    );
    slots[5] = 0.0;
    c.set_state(PackedState::from_array(&slots)).unwrap();
    assert_eq!(c.state().unwrap().estimate()[0], 1.0);
}

#[test]
fn actuator_limits_clamp_rate_then_magnitude_and_suspend_z() {
    let l = ActuatorLimits {
        magnitude: [10.0, f64::INFINITY, 2.0],
        rate: [100.0, 5.0, f64::INFINITY],
        anti_windup: true,
    };
    // Rate around the previous τ over dt = 0.1 (±10, ±0.5), then magnitude.
    let prev = Vector3::new(0.0, 1.0, 0.0);
    let (tau, limited) = l.apply(&Vector3::new(50.0, -3.0, 1.5), Some((&prev, 0.1)));
    assert_eq!(tau, Vector3::new(10.0, 0.5, 1.5));
    assert!(limited);
    let (tau, limited) = l.apply(&Vector3::new(5.0, 1.2, -1.0), Some((&prev, 0.1)));
    assert_eq!(tau, Vector3::new(5.0, 1.2, -1.0));
    assert!(!limited);
    let (tau, _) = l.apply(&Vector3::new(-50.0, 0.0, -9.0), None);
    assert_eq!(tau, Vector3::new(-10.0, 0.0, -2.0));
    for (bad, field) in [
        (
            ActuatorLimits {
                magnitude: [1.0, 0.0, 1.0],
                ..l
            },
            "magnitude[1]",
        ),
        (
            ActuatorLimits {
                rate: [f64::NAN, 1.0, 1.0],
                ..l
            },
            "rate[0]",
        ),
    ] {
        assert_eq!(bad.validate().unwrap_err().field, field);
    }
    // In a sampled loop: while limited, z is held (anti-windup) — closed form
    // z(k+1) = z(k) — and without anti-windup it integrates u_n as before.
    let vessel = Vessel::cybership2();
    let (y, yd) = sample_state(&vessel);
    let tight = ActuatorLimits::magnitude([1.0, 1.0, 0.1]).unwrap();
    for anti_windup in [true, false] {
        let law = Ismc::new(vessel, fixed_time(0.7), reaching(0.5));
        let mut c = SampledController::new(law, 1e-3)
            .unwrap()
            .with_limits(ActuatorLimits {
                anti_windup,
                ..tight
            })
            .unwrap();
        let tau = c.step(0.05, &y, &yd).unwrap();
        assert!(c.was_limited());
        assert!(tau.iter().zip([1.0, 1.0, 0.1]).all(|(t, m)| t.abs() <= m));
        let z = *c.state().unwrap();
        let e = TrackingErrors::new(&y, &yd);
        let integrated = 0.05 * c.controller().fixed_time_law().output(&e.eta_e, &e.sigma_e);
        if anti_windup {
            assert_eq!(z, Vector3::zeros());
        } else {
            assert!((z - integrated).amax() <= 1e-14 * integrated.amax());
        }
        c.reset(0.0).unwrap();
        assert!(!c.was_limited());
        // After a reset and a warm start by set_state there is no previous τ:
        // the first step is not rate-limited around zero.
        let mut r = SampledController::new(Ismc::new(vessel, fixed_time(0.7), reaching(0.5)), 1e-3)
            .unwrap()
            .with_limits(ActuatorLimits {
                rate: [1e-6; 3],
                ..ActuatorLimits::magnitude([1e9; 3]).unwrap()
            })
            .unwrap();
        r.set_state(Vector3::zeros()).unwrap();
        let first = r.step(0.01, &y, &yd).unwrap();
        assert!(
            first.amax() > 1.0,
            "first step rate-limited around 0: {first}"
        );
        let second = r.step(0.01, &y, &yd).unwrap();
        assert!(
            // rate·dt = 1e-8, up to the rounding of |τ| ≈ 700 (ulp 1.1e-13)
            (second - first).amax() <= 1e-6 * 0.01 + 1e-12,
            "{first} -> {second}"
        );
    }
}

#[test]
fn sampled_controller_sub_steps_follow_max_substep() {
    // One step of dt = 0.1 with max_substep = 1e-3 is 100 RK4 sub-steps of
    // the FTDO-ISMC's state with τ, y and y_d held: against the same
    // integration written out here (catches a wrong sub-step count, e.g.
    // one step of 0.1 s, which the nonlinear observer makes visible).
    use asv_fixed_time::ode::rk4_step;
    let vessel = Vessel::cybership2();
    let law = || {
        FtdoIsmc::new(
            Ismc::new(vessel, fixed_time(0.7), reaching(0.5)),
            Ftdo::new(ObserverGains::section_5_2()).unwrap(),
        )
    };
    let y = Measurement {
        eta: Vector3::new(2.0, 1.0, 0.5),
        nu: Vector3::new(0.3, -0.2, 0.1),
    };
    let yd = Desired::of_model(
        &vessel,
        Vector3::new(1.0, 2.0, 0.7),
        Vector3::zeros(),
        Vector3::new(5.0, 2.0, 0.0),
    );
    let mut c = SampledController::new(law(), 1e-3).unwrap();
    let tau = c.step(0.1, &y, &yd).unwrap();
    let l = law();
    let f = |t: f64, x: &SVector<f64, 9>| {
        SVector::from(
            l.derivative(
                t,
                &ObserverLawState::from_array(&(*x).into()),
                &y,
                &yd,
                &tau,
            )
            .to_array(),
        )
    };
    let mut x = SVector::from(l.initial_state(&y, &yd).to_array());
    for k in 0..100 {
        x = rk4_step(f, k as f64 * 1e-3, &x, 1e-3);
    }
    let got = SVector::from(c.state().unwrap().to_array());
    assert!((got - x).amax() <= 1e-12 * x.amax(), "{got} vs {x}");
    let mut one = SVector::from(l.initial_state(&y, &yd).to_array());
    one = rk4_step(f, 0.0, &one, 0.1);
    assert!(
        (got - one).amax() > 1e-6,
        "one 0.1 s step must differ from 100 sub-steps"
    );
    // An elapsed time needing more than 1e9 sub-steps is refused by name.
    assert_eq!(c.step(1e7, &y, &yd).unwrap_err().field, "dt");
    let mut r = asv_fixed_time::reference::ReferenceModel::new(
        asv_fixed_time::reference::ReferenceModelSpec {
            model: vessel,
            thrust: asv_fixed_time::reference::PeriodicThrust::paper(),
            t0: 0.0,
            eta_d: Vector3::zeros(),
            nu_d: Vector3::zeros(),
            max_step: 1e-3,
        },
    )
    .unwrap();
    assert_eq!(r.advance(1e7).unwrap_err().field, "dt");
}

/// A measured state 1.4 m and 0.2 rad off a desired state at rest, under the
/// τ_d of Section 5 at t = 0.
fn sample_state(vessel: &Vessel) -> (Measurement, Desired) {
    (
        Measurement {
            eta: Vector3::new(2.0, 1.0, 0.5),
            nu: Vector3::zeros(),
        },
        Desired::of_model(
            vessel,
            Vector3::new(1.0, 2.0, 0.7),
            Vector3::zeros(),
            Vector3::new(5.0, 2.0, 0.0),
        ),
    )
}

/// A law whose state grows at the rate t (ẋ = t, its output x): the
/// sampled controller must hand each RK4 sub-step its own time, t_k + j·h,
/// so that after periods of 0.1 s cut into ten sub-steps x is ∫₀ᵗ s ds =
/// t²/2 (exact for RK4 on a polynomial of degree 1). The paper's laws do
/// not read t, so a sub-step time written wrongly (t − j·h, t·j·h, t + j + h,
/// t + j/h: cargo-mutants' survivors) passes every other test.
#[test]
fn each_sub_step_of_a_sample_sees_its_own_time() {
    struct Clock;
    impl Controller<f64> for Clock {
        type State = Vector3<f64>;
        fn initial_state(
            &self,
            _: &Measurement,
            _: &asv_fixed_time::reference::Desired,
        ) -> Vector3<f64> {
            Vector3::zeros()
        }
        fn output(
            &self,
            _: f64,
            x: &Vector3<f64>,
            _: &Measurement,
            _: &asv_fixed_time::reference::Desired,
        ) -> Vector3<f64> {
            *x
        }
        fn derivative(
            &self,
            t: f64,
            _: &Vector3<f64>,
            _: &Measurement,
            _: &asv_fixed_time::reference::Desired,
            _: &Vector3<f64>,
        ) -> Vector3<f64> {
            Vector3::repeat(t)
        }
    }
    let vessel = Vessel::cybership2();
    let y = Measurement {
        eta: Vector3::zeros(),
        nu: Vector3::zeros(),
    };
    let yd = asv_fixed_time::reference::Desired::of_model(
        &vessel,
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
    );
    let mut sampled = SampledController::new(Clock, 0.01).unwrap();
    for k in 0..20 {
        // The output at the start of sample k is x(t_k) = t_k²/2.
        let t = 0.1 * k as f64;
        let tau = sampled.step(0.1, &y, &yd).unwrap();
        assert!(
            (tau[0] - t * t / 2.0).abs() < 1e-12,
            "sample {k}: {} vs {}",
            tau[0],
            t * t / 2.0
        );
    }
}

/// A rollout checkpointed with `progress` and resumed in a new controller
/// (`resume`) goes on bit for bit: the state, the clock, the held τ and the
/// rate limiter's base all travel. Leaving the base out (`has_previous`
/// false) changes the next τ, which the rate limit would have bound; a
/// progress with a non-finite entry is refused by name.
#[test]
fn a_resumed_rollout_continues_bit_for_bit() {
    let vessel = Vessel::cybership2();
    let law = || {
        Ismc::new(
            vessel,
            FixedTimeLaw::new(FixedTimeGains::uniform(0.3, 5.0)).unwrap(),
            ReachingLaw::new(ReachingGains {
                xi_1: 2.5,
                xi_2: 3.5,
                alpha: 0.3,
                beta: 1.7,
            })
            .unwrap(),
        )
    };
    let limits = ActuatorLimits {
        magnitude: [f64::INFINITY; 3],
        rate: [500.0, 800.0, 50.0],
        anti_windup: true,
    };
    let fresh = || {
        SampledController::new(law(), 1e-3)
            .unwrap()
            .with_limits(limits)
            .unwrap()
    };
    let (y, yd) = sample_state(&vessel);
    let y_at = |k: usize| Measurement {
        eta: y.eta + Vector3::new(0.01, -0.02, 0.005) * k as f64,
        ..y
    };
    let mut a = fresh();
    for k in 0..10 {
        a.step(0.02, &y_at(k), &yd).unwrap();
    }
    let saved = a.progress();
    assert!(saved.has_previous && saved.state.is_some());
    let mut b = fresh();
    b.resume(saved).unwrap();
    for k in 10..20 {
        let (ta, tb) = (
            a.step(0.02, &y_at(k), &yd).unwrap(),
            b.step(0.02, &y_at(k), &yd).unwrap(),
        );
        assert_eq!(ta, tb, "step {k}");
        assert_eq!(a.state(), b.state());
        assert_eq!(a.time().to_bits(), b.time().to_bits());
    }
    // Without the base, the next τ is not rate-limited: another τ.
    let far = Measurement {
        eta: Vector3::new(3.0, -1.0, 0.5),
        ..y
    };
    let mut c = fresh();
    c.resume(SampledProgress {
        has_previous: false,
        ..a.progress()
    })
    .unwrap();
    let limited = a.step(0.02, &far, &yd).unwrap();
    assert!(a.was_limited());
    assert_ne!(c.step(0.02, &far, &yd).unwrap(), limited);
    // Non-finite entries are refused and named; the controller is unchanged.
    let before = b.progress();
    let mut bad = before;
    bad.held[1] = f64::NAN;
    assert!(b.resume(bad).unwrap_err().to_string().contains("held[1]"));
    bad = before;
    bad.time = f64::INFINITY;
    assert!(b.resume(bad).unwrap_err().to_string().contains("time"));
    bad = before;
    bad.state = Some(Vector3::new(0.0, f64::NAN, 0.0));
    assert!(b.resume(bad).is_err());
    assert_eq!(b.progress(), before);
}
