//! Discrete-time use of any [`Controller`] for embedding in vessel software:
//! measurements arrive every sampling period, τ is held between samples
//! (zero-order hold), and the controller advances its own state x_c by one
//! classical RK4 step ([`crate::ode::rk4_step`]) over the period with the
//! measurement held.

use nalgebra::{SVector, Vector3};

use crate::ode::rk4_step;

use super::{Controller, ControllerState, Desired, Measurement};

/// A controller run at a fixed sampling period.
#[derive(Debug, Clone)]
pub struct SampledController<C> {
    controller: C,
    state: Option<ControllerState>,
    period: f64,
    held: Vector3<f64>,
}

impl<C: Controller> SampledController<C> {
    /// Wraps `controller`; its state is initialised at the first sample.
    /// Returns `None` unless `period` is finite and > 0.
    pub fn new(controller: C, period: f64) -> Option<Self> {
        (period.is_finite() && period > 0.0).then_some(Self {
            controller,
            state: None,
            period,
            held: Vector3::zeros(),
        })
    }

    /// The sampling period.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The controller's state (None before the first sample).
    pub fn state(&self) -> Option<&ControllerState> {
        self.state.as_ref()
    }

    /// The thrust held since the last sample.
    pub fn held_thrust(&self) -> Vector3<f64> {
        self.held
    }

    /// Takes the sample (y, y_d) at time t: computes τ from the current state,
    /// holds it, advances x_c to t + period, and returns τ.
    pub fn sample(&mut self, t: f64, y: &Measurement, yd: &Desired) -> Vector3<f64> {
        let c = &self.controller;
        let xc = *self.state.get_or_insert_with(|| c.initial_state(y, yd));
        let tau = c.output(t, &xc, y, yd);
        let f = |t: f64, x: &SVector<f64, { ControllerState::DIM }>| {
            let xc = ControllerState::from_slice(x.as_slice());
            SVector::from(c.derivative(t, &xc, y, yd, &tau).to_array())
        };
        let next = rk4_step(f, t, &SVector::from(xc.to_array()), self.period);
        self.state = Some(ControllerState::from_slice(next.as_slice()));
        self.held = tau;
        tau
    }
}
