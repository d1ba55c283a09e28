//! (c) FTUO-ISMC on f32, as a microcontroller with a single-precision FPU
//! would run it.
//!
//! Every law implements `Controller<T>` for every scalar, and
//! `SampledController<C, T>` samples any of them: the same law code runs on
//! f64 (the simulator), on dual numbers (the Jacobian tests) and here on
//! f32. The plant (CyberShip II under the disturbance (42), Section 5.3's
//! initial state) is integrated in f64 at 1 ms; FTUO-ISMC (39) with the
//! observer (37) runs sampled at 50 Hz on f32 (what the microcontroller
//! would compute), its thrust driving the plant. At each sample the same
//! law's f64 output map is evaluated at the f32 controller's state and
//! measurement, so the printed gap is the f32 rounding of one evaluation of
//! (39), not the drift of two loops apart: near the surface the terms
//! ⌈s⌋^α with α = 0.1 of 5.3 magnify a small difference in s steeply.
//!
//! `cargo run --example law_on_f32`

use asv_fixed_time::control::{
    Controller, FixedTimeGains, FixedTimeLaw, Ftuo, FtuoIsmc, InertiaModel, Measurement,
    ObserverGains, ReachingGains, ReachingLaw, SampledController,
};
use asv_fixed_time::disturbance::{Disturbance, SinusoidalDisturbance};
use asv_fixed_time::error::ParameterError;
use asv_fixed_time::ode::rk4_step;
use asv_fixed_time::reference::{PeriodicThrust, ReferenceModel, ReferenceModelSpec};
use asv_fixed_time::vessel::Vessel;
use nalgebra::{SVector, Vector3};

fn main() -> Result<(), ParameterError> {
    let vessel = Vessel::cybership2();
    let law = FtuoIsmc::new(
        FixedTimeLaw::new(FixedTimeGains::uniform(0.3, 5.0))?,
        ReachingLaw::new(ReachingGains {
            xi_1: 4.0,
            xi_2: 4.0,
            alpha: 0.1,
            beta: 2.0,
        })?,
        Ftuo::new(InertiaModel::of(&vessel), ObserverGains::section_5_3())?,
    );
    let period = 0.02; // 50 Hz
    let mut on_f32 = SampledController::<_, f32>::new(law.clone(), 1e-3)?;
    let pi = core::f64::consts::PI;
    let mut reference = ReferenceModel::new(ReferenceModelSpec {
        model: vessel,
        thrust: PeriodicThrust::paper(),
        t0: 0.0,
        eta_d: Vector3::new(1.0, 2.0, pi / 4.0),
        nu_d: Vector3::zeros(),
        max_step: 1e-3,
    })?;
    let disturbance = SinusoidalDisturbance::paper();
    let mut x = SVector::<f64, 6>::from_column_slice(&[2.0, 1.0, pi / 2.0, 0.0, 0.0, 0.0]);
    let mut desired = reference.desired();
    let mut worst_tau_gap = 0.0_f64;
    println!("  t (s)   |eta_e|inf (f32 law)   max |tau_f32 - tau_f64| so far (N)");
    for k in 0..=500 {
        let t = k as f64 * period;
        let y = Measurement {
            eta: x.fixed_rows::<3>(0).into_owned(),
            nu: x.fixed_rows::<3>(3).into_owned(),
        };
        // What the microcontroller sees: everything in f32.
        let y32 = Measurement {
            eta: y.eta.cast::<f32>(),
            nu: y.nu.cast::<f32>(),
        };
        let desired32 = desired.cast::<f32>();
        // x_c before this sample (x_c(0) as the first step sets it).
        let state32 = match on_f32.state() {
            Some(s) => *s,
            None => Controller::<f32>::initial_state(&law, &y32, &desired32),
        };
        let t32 = on_f32.time();
        let tau32 = on_f32.step(period as f32, &y32, &desired32)?;
        let tau64 = Controller::<f64>::output(
            &law,
            f64::from(t32),
            &state32.cast::<f64>(),
            &Measurement {
                eta: y32.eta.cast::<f64>(),
                nu: y32.nu.cast::<f64>(),
            },
            &desired32.cast::<f64>(),
        );
        worst_tau_gap = worst_tau_gap.max((tau32.cast::<f64>() - tau64).amax());
        if k % 50 == 0 {
            println!(
                "{t:7.1}   {:20.3e}   {worst_tau_gap:10.3e}",
                (y.eta - desired.eta()).amax()
            );
        }
        let tau = tau32.cast::<f64>();
        let substeps = 20;
        let h = period / substeps as f64;
        for j in 0..substeps {
            let f = |t: f64, x: &SVector<f64, 6>| {
                let (eta_dot, nu_dot) = vessel.plant_rhs(
                    &x.fixed_rows::<3>(0).into_owned(),
                    &x.fixed_rows::<3>(3).into_owned(),
                    &tau,
                    &disturbance.value(t),
                );
                SVector::<f64, 6>::from_iterator(eta_dot.iter().chain(&nu_dot).copied())
            };
            x = rk4_step(f, t + j as f64 * h, &x, h);
        }
        desired = reference.advance(period)?;
    }
    Ok(())
}
