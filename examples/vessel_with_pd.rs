//! (b) The vessel model alone, under the user's own controller.
//!
//! CyberShip II of Section 3 (M (10), C(ν) (11), D(ν) (12), the plant
//! (6)–(7)), driven by a hand-written PD law in the body frame,
//! τ = −K_p R(φ)ᵀ(η − η*) − K_d ν, holding the vessel at η* = [1 m, −1 m, 0.5 rad]
//! from rest at the origin. The library's laws are not used: the PD law is
//! the user's own `Controller` (a static law: its state is `Stateless`),
//! sampled at 100 Hz by the library's `SampledController`.
//!
//! `cargo run --example vessel_with_pd`

use asv_fixed_time::control::{Controller, Desired, Measurement, SampledController, Stateless};
use asv_fixed_time::error::ParameterError;
use asv_fixed_time::geometry::rotation;
use asv_fixed_time::ode::rk4_step;
use asv_fixed_time::vessel::Vessel;
use nalgebra::{Matrix3, SVector, Vector3};

/// τ = −K_p R(φ)ᵀ(η − η_d) − K_d ν: the target is the desired pose.
struct Pd {
    kp: Matrix3<f64>,
    kd: Matrix3<f64>,
}

impl Controller<f64> for Pd {
    type State = Stateless;
    fn initial_state(&self, _y: &Measurement, _yd: &Desired) -> Stateless {
        Stateless
    }
    fn output(&self, _t: f64, _x: &Stateless, y: &Measurement, yd: &Desired) -> Vector3<f64> {
        -(self.kp * (rotation(y.eta[2]).transpose() * (y.eta - yd.eta()))) - self.kd * y.nu
    }
    fn derivative(
        &self,
        _t: f64,
        _x: &Stateless,
        _y: &Measurement,
        _yd: &Desired,
        _tau: &Vector3<f64>,
    ) -> Stateless {
        Stateless
    }
}

fn main() -> Result<(), ParameterError> {
    let vessel = Vessel::cybership2();
    let target = Vector3::new(1.0, -1.0, 0.5);
    let hold = Desired::of_model(&vessel, target, Vector3::zeros(), Vector3::zeros());
    let pd = Pd {
        kp: Matrix3::from_diagonal(&Vector3::new(20.0, 20.0, 5.0)),
        kd: Matrix3::from_diagonal(&Vector3::new(30.0, 30.0, 4.0)),
    };
    let mut controller = SampledController::new(pd, 1e-3)?;
    let period = 0.01;
    let substeps = 10;
    let h = period / substeps as f64;
    let mut x = SVector::<f64, 6>::zeros();
    println!("  t (s)   |eta - eta*|inf   |nu|inf   kinetic energy (J)");
    for k in 0..=3000 {
        let t = k as f64 * period;
        let y = Measurement {
            eta: x.fixed_rows::<3>(0).into_owned(),
            nu: x.fixed_rows::<3>(3).into_owned(),
        };
        let tau = controller.step(period, &y, &hold)?;
        if k % 300 == 0 {
            println!(
                "{t:7.1}   {:15.3e}   {:7.3e}   {:10.3e}",
                (y.eta - target).amax(),
                y.nu.amax(),
                vessel.kinetic_energy(&y.nu)
            );
        }
        for j in 0..substeps {
            let f = |_t: f64, x: &SVector<f64, 6>| {
                let (eta_dot, nu_dot) = vessel.plant_rhs(
                    &x.fixed_rows::<3>(0).into_owned(),
                    &x.fixed_rows::<3>(3).into_owned(),
                    &tau,
                    &Vector3::zeros(),
                );
                SVector::<f64, 6>::from_iterator(eta_dot.iter().chain(&nu_dot).copied())
            };
            x = rk4_step(f, t + j as f64 * h, &x, h);
        }
    }
    Ok(())
}
