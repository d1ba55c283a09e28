//! Discrete-time use of any [`Controller`] for embedding in vessel software:
//! measurements arrive every sampling period, τ is held between samples
//! (zero-order hold), and the controller advances its own state x_c by one
//! classical RK4 step over the period with the measurement held.

use nalgebra::Vector3;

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
        let h = self.period;
        let f = |t: f64, x: &ControllerState| -> [f64; 9] {
            c.derivative(t, x, y, yd, &tau).to_array()
        };
        let x0 = xc.to_array();
        let shift = |k: &[f64; 9], a: f64| {
            let mut out = x0;
            for i in 0..9 {
                out[i] += a * k[i];
            }
            ControllerState::from_slice(&out)
        };
        let k1 = f(t, &xc);
        let k2 = f(t + h / 2.0, &shift(&k1, h / 2.0));
        let k3 = f(t + h / 2.0, &shift(&k2, h / 2.0));
        let k4 = f(t + h, &shift(&k3, h));
        let mut next = x0;
        for i in 0..9 {
            next[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        self.state = Some(ControllerState::from_slice(&next));
        self.held = tau;
        tau
    }
}
