//! Anti-windup has one rule, `ActuatorLimits::integrated_rate`, and it
//! applies the law's own `Controller::suspend_integral` in the closed loop
//! and in the sampled controller alike. The law below suspends a quarter of
//! ż instead of all of it, a rule no built-in law has: a closed loop that
//! zeroed the first packed slot on its own (the convention this replaced)
//! would give 0 instead of a quarter, and a sampled controller that
//! ignored the law would give the whole rate.

use asv_fixed_time::control::*;
use asv_fixed_time::disturbance::NoDisturbance;
use asv_fixed_time::reference::PeriodicThrust;
use asv_fixed_time::sim::*;
use asv_fixed_time::vessel::Vessel;
use nalgebra::Vector3;

/// The ISMC (24) with a suspension of its own: ż becomes ż / 4.
struct QuarterSuspension(Ismc);

impl Controller<f64> for QuarterSuspension {
    type State = Vector3<f64>;
    fn initial_state(&self, y: &Measurement, yd: &Desired) -> Vector3<f64> {
        self.0.initial_state(y, yd)
    }
    fn output(&self, t: f64, z: &Vector3<f64>, y: &Measurement, yd: &Desired) -> Vector3<f64> {
        self.0.output(t, z, y, yd)
    }
    fn derivative(
        &self,
        t: f64,
        z: &Vector3<f64>,
        y: &Measurement,
        yd: &Desired,
        tau: &Vector3<f64>,
    ) -> Vector3<f64> {
        Controller::<f64>::derivative(&self.0, t, z, y, yd, tau)
    }
    fn suspend_integral(&self, dz: Vector3<f64>) -> Vector3<f64> {
        dz * 0.25
    }
}

impl Analysis for QuarterSuspension {
    fn name(&self) -> &'static str {
        "quarter-suspension"
    }
    fn reaching_law(&self) -> &ReachingLaw {
        self.0.reaching_law()
    }
    fn fixed_time_law(&self) -> &FixedTimeLaw {
        self.0.fixed_time_law()
    }
}

fn law() -> QuarterSuspension {
    QuarterSuspension(Ismc::new(
        Vessel::cybership2(),
        FixedTimeLaw::new(FixedTimeGains::uniform(0.3, 5.0)).unwrap(),
        ReachingLaw::new(ReachingGains {
            xi_1: 4.0,
            xi_2: 3.0,
            alpha: 0.3,
            beta: 1.7,
        })
        .unwrap(),
    ))
}

/// Limits far below what Section 5.1's initial error asks, so every axis is limited.
fn tight(anti_windup: bool) -> ActuatorLimits {
    ActuatorLimits {
        anti_windup,
        ..ActuatorLimits::magnitude([1.0, 1.0, 0.1]).unwrap()
    }
}

#[test]
fn the_closed_loop_suspends_z_by_the_laws_own_rule() {
    let vessel = Vessel::cybership2();
    let thrust = PeriodicThrust::paper();
    let law = law();
    let z_rate = |limits: Option<&ActuatorLimits>| {
        let cl = ClosedLoop {
            plant: &vessel,
            reference_model: &vessel,
            thrust: &thrust,
            disturbance: &NoDisturbance,
            controller: &law,
            actuator: limits,
            noise: None,
        };
        let x = cl.initial_state(&InitialConditions::case1(), &Sensor::Exact);
        let (dx, tau) = cl.rhs(0.0, &x, &Sensor::Exact);
        (dx.controller().z(), tau)
    };
    let (free, _) = z_rate(None);
    let (kept, tau_kept) = z_rate(Some(&tight(false)));
    let (suspended, tau_suspended) = z_rate(Some(&tight(true)));
    assert!(free.amax() > 0.0, "u_n is zero at case 1's initial error");
    // ż = u_n of (22) does not depend on τ: limiting alone leaves it.
    assert_eq!(kept, free);
    assert_eq!(tau_kept, tau_suspended);
    assert_eq!(tau_kept.abs(), Vector3::new(1.0, 1.0, 0.1), "not limited");
    assert_eq!(
        suspended,
        free * 0.25,
        "the closed loop did not apply the law's rule"
    );
}

#[test]
fn the_sampled_controller_suspends_z_by_the_laws_own_rule() {
    let law = law();
    let vessel = Vessel::cybership2();
    let y = Measurement {
        eta: Vector3::new(1.0, 1.5, 0.5),
        nu: Vector3::new(0.1, 0.0, 0.0),
    };
    let yd = Desired::of_model(
        &vessel,
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
    );
    let z_after_one_step = |limits: ActuatorLimits| {
        let mut c = SampledController::new(&law, 0.01)
            .unwrap()
            .with_limits(limits)
            .unwrap();
        c.step(0.01, &y, &yd).unwrap();
        *c.state().unwrap()
    };
    let kept = z_after_one_step(tight(false));
    let suspended = z_after_one_step(tight(true));
    assert!(kept.amax() > 0.0);
    // y and y_d are held over the step, so ż is constant and RK4 integrates
    // it exactly: a quarter of the rate gives a quarter of z.
    for i in 0..3 {
        assert!(
            (suspended[i] - 0.25 * kept[i]).abs() <= 1e-15 * kept[i].abs(),
            "axis {i}: {} against a quarter of {}",
            suspended[i],
            kept[i]
        );
    }
}

/// While limited, anti-windup suspends ż and nothing else: the observer of
/// an FTDO-ISMC keeps running on the applied τ (the rates of χ and d̂ are
/// those without anti-windup), as `ActuatorLimits` says. A suspension that
/// zeroed the whole packed rate would stop the observer too.
#[test]
fn anti_windup_keeps_the_observer_running() {
    let vessel = Vessel::cybership2();
    let thrust = PeriodicThrust::paper();
    let law = FtdoIsmc::new(
        Ismc::new(
            vessel,
            FixedTimeLaw::new(FixedTimeGains::uniform(0.7, 5.0)).unwrap(),
            ReachingLaw::new(ReachingGains {
                xi_1: 4.0,
                xi_2: 4.0,
                alpha: 0.5,
                beta: 2.0,
            })
            .unwrap(),
        ),
        Ftdo::new(ObserverGains::section_5_2()).unwrap(),
    );
    let d = asv_fixed_time::disturbance::SinusoidalDisturbance::paper();
    let rate = |limits: &ActuatorLimits| {
        let cl = ClosedLoop {
            plant: &vessel,
            reference_model: &vessel,
            thrust: &thrust,
            disturbance: &d,
            controller: &law,
            actuator: Some(limits),
            noise: None,
        };
        let x0 = cl.initial_state(&InitialConditions::case1(), &Sensor::Exact);
        // A state off the initial one, so that the observer's rates are not zero.
        let x = cl.step(0.0, &x0, 0.05);
        cl.rhs(0.05, &x, &Sensor::Exact).0.controller()
    };
    let kept = rate(&tight(false));
    let suspended = rate(&tight(true));
    assert!(kept.z().amax() > 0.0);
    assert_eq!(suspended.z(), Vector3::zeros(), "ż not suspended");
    assert!(kept.observer().amax() > 0.0 && kept.estimate().amax() > 0.0);
    assert_eq!(
        suspended.observer(),
        kept.observer(),
        "the observer stopped"
    );
    assert_eq!(
        suspended.estimate(),
        kept.estimate(),
        "the estimate stopped"
    );
}
