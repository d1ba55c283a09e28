//! The simulator's packed form of a law's state (`PackedState`, `Pack`):
//! a law chosen at run time (`Box<dyn SimulatedController>`) sampled through
//! its packed state must step exactly as the law itself on its own state.
//! The observer laws fill all three slots, so a slot added, scaled or
//! unpacked wrongly in the RK4 sub-steps shows; the ISMC, whose state is
//! z alone, would not show one in the observer's slots.

use asv_fixed_time::control::*;
use asv_fixed_time::vessel::Vessel;
use nalgebra::Vector3;

use crate::common::*;

fn ftdo_ismc() -> FtdoIsmc {
    FtdoIsmc::new(
        Ismc::new(Vessel::cybership2(), fixed_time(0.7), reaching(0.5)),
        Ftdo::new(ObserverGains::section_5_2()).unwrap(),
    )
}

fn ftuo_ismc() -> FtuoIsmc {
    FtuoIsmc::new(
        fixed_time(0.3),
        reaching(0.1),
        Ftuo::new(
            InertiaModel::of(&Vessel::cybership2()),
            ObserverGains::section_5_3(),
        )
        .unwrap(),
    )
}

/// τ and the state over 40 samples of 20 ms (4 RK4 sub-steps each) along a
/// measured state that moves, so the observer's state and estimate move.
fn rollout<C>(law: C) -> Vec<(Vector3<f64>, [f64; 9])>
where
    C: Controller<f64>,
    C::State: IntegrableState<f64> + Pack,
{
    let vessel = Vessel::cybership2();
    let mut c = SampledController::new(law, 5e-3).unwrap();
    (0..40)
        .map(|k| {
            let t = k as f64 * 0.02;
            let y = Measurement {
                eta: Vector3::new(2.0 - 0.3 * t, 1.0 + 0.2 * t, 0.5 + 0.1 * t),
                nu: Vector3::new(0.1 * t, -0.05, 0.02),
            };
            let yd = Desired::of_model(
                &vessel,
                Vector3::new(1.0, 2.0, 0.7),
                Vector3::new(0.2, 0.0, 0.01),
                Vector3::new(5.0, 2.0, 1.0),
            );
            let tau = c.step(0.02, &y, &yd).unwrap();
            (tau, c.state().unwrap().pack().to_array())
        })
        .collect()
}

#[test]
fn a_law_sampled_through_its_packed_state_steps_as_the_law_itself() {
    let laws: [(Box<dyn SimulatedController>, Vec<_>); 2] = [
        (Box::new(ftdo_ismc()), rollout(ftdo_ismc())),
        (Box::new(ftuo_ismc()), rollout(ftuo_ismc())),
    ];
    for (boxed, own) in laws {
        let packed = rollout(boxed.as_ref());
        assert_eq!(packed, own, "{}", boxed.name());
        // A reference to the boxed law is a simulated law too, its own state
        // the packed one (the blanket impl over `&dyn SimulatedController`).
        let by_ref = boxed.as_ref();
        let xc = PackedState::from_array(&own[20].1);
        let (y, yd) = (
            Measurement {
                eta: Vector3::new(1.5, 1.3, 0.6),
                nu: Vector3::new(0.1, 0.0, 0.02),
            },
            Desired::of_model(
                &Vessel::cybership2(),
                Vector3::new(1.0, 2.0, 0.7),
                Vector3::zeros(),
                Vector3::new(5.0, 2.0, 1.0),
            ),
        );
        let tau = boxed.output_packed(0.4, &xc, &y, &yd);
        assert_eq!(
            SimulatedController::output_packed(&by_ref, 0.4, &xc, &y, &yd),
            tau
        );
        assert_eq!(
            SimulatedController::derivative_packed(&by_ref, 0.4, &xc, &y, &yd, &tau),
            boxed.derivative_packed(0.4, &xc, &y, &yd, &tau)
        );
        assert_eq!(
            SimulatedController::initial_packed(&by_ref, &y, &yd),
            boxed.initial_packed(&y, &yd)
        );
        let last = own.last().unwrap().1;
        assert!(
            last[3..6].iter().any(|v| *v != 0.0) && last[6..].iter().any(|v| *v != 0.0),
            "{}: the observer's slots did not move, so the test shows nothing",
            boxed.name()
        );
    }
}

#[test]
fn packing_keeps_each_slot_in_its_place() {
    let x = ObserverLawState {
        z: Vector3::new(1.0, 2.0, 3.0),
        observer: Vector3::new(4.0, 5.0, 6.0),
        estimate: Vector3::new(7.0, 8.0, 9.0),
    };
    let p = x.pack();
    assert_eq!(p.to_array(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    assert_eq!(
        (p.z(), p.observer(), p.estimate()),
        (x.z, x.observer, x.estimate)
    );
    assert_eq!(ObserverLawState::unpack(&p), x);
    assert_eq!(PackedState::from_array(&p.to_array()), p);
    // The ISMC's z alone: the first slot, the rest zero.
    let z = Vector3::new(-1.0, 0.5, 2.0);
    assert_eq!(
        z.pack().to_array(),
        [-1.0, 0.5, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    );
    assert_eq!(<Vector3<f64> as Pack>::unpack(&p), x.z);
    // Entry by entry, as RK4 adds and scales.
    let q = PackedState::from_array(&[0.5; 9]);
    let sum = (p + q * 2.0).to_array();
    for (i, v) in sum.iter().enumerate() {
        assert_eq!(*v, (i + 1) as f64 + 1.0);
    }
}
