//! (a) FTUO-ISMC embedded in a user-written loop at 50 Hz.
//!
//! The vessel software samples η and ν every 20 ms, the law (39) with the
//! observer (37) computes τ, and τ is held until the next sample. Here a
//! user-written RK4 at 1 ms stands in for the real vessel (CyberShip II
//! under the disturbance (42)); the law knows only the inertia M and what
//! the reference model hands it. Gains and initial state of Section 5.3.
//!
//! `cargo run --example embedded_ftuo_ismc`

use asv_fixed_time::control::{
    FixedTimeGains, FixedTimeLaw, Ftuo, FtuoIsmc, InertiaModel, Measurement, ObserverGains,
    ReachingGains, ReachingLaw, SampledController,
};
use asv_fixed_time::disturbance::{Disturbance, SinusoidalDisturbance};
use asv_fixed_time::error::ParameterError;
use asv_fixed_time::reference::{PeriodicThrust, ReferenceModel, ReferenceModelSpec};
use asv_fixed_time::vessel::Vessel;
use nalgebra::{SVector, Vector3};

fn main() -> Result<(), ParameterError> {
    let vessel = Vessel::cybership2();
    // The law: Lemma 1 with ϱ = 0.3, the reaching law of 5.3, the FTUO of 5.3.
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
    let mut controller = SampledController::new(law, 1e-3)?;
    let period = 0.02; // 50 Hz
                       // The desired trajectory (13)–(14), from η_d(0) = [1, 2, π/4], ν_d(0) = 0.
    let pi = core::f64::consts::PI;
    let mut reference = ReferenceModel::new(ReferenceModelSpec {
        model: vessel,
        thrust: PeriodicThrust::paper(),
        t0: 0.0,
        eta_d: Vector3::new(1.0, 2.0, pi / 4.0),
        nu_d: Vector3::zeros(),
        max_step: 1e-3,
    })?;
    // The "real" vessel: η(0) = [2, 1, π/2], ν(0) = 0, under d(t) of (42).
    let disturbance = SinusoidalDisturbance::paper();
    let mut x = SVector::<f64, 6>::from_column_slice(&[2.0, 1.0, pi / 2.0, 0.0, 0.0, 0.0]);
    let substeps = 20;
    let h = period / substeps as f64;
    let mut desired = reference.desired();
    println!("   t (s)   |eta_e|inf (m, rad)   tau (N, N, N m)");
    for k in 0..=1000 {
        let t = k as f64 * period;
        let y = Measurement {
            eta: x.fixed_rows::<3>(0).into_owned(),
            nu: x.fixed_rows::<3>(3).into_owned(),
        };
        let tau = controller.step(period, &y, &desired)?;
        if k % 50 == 0 {
            println!(
                "{t:8.1}   {:18.3e}   [{:8.2}, {:8.2}, {:8.2}]",
                (y.eta - desired.eta()).amax(),
                tau[0],
                tau[1],
                tau[2]
            );
        }
        // The plant over one sample with τ held (the user's simulator).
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
            x = asv_fixed_time::ode::rk4_step(f, t + j as f64 * h, &x, h);
        }
        desired = reference.advance(period)?;
    }
    Ok(())
}
