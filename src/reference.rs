//! The desired trajectory of eqs. (13)–(14): the same vessel model with no
//! disturbance, driven by a desired thrust τ_d(t).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::{require_finite, ParameterError};

/// A desired thrust τ_d(t) driving the reference model (13)–(14).
pub trait ReferenceThrust {
    /// τ_d at time `t`.
    fn thrust(&self, t: f64) -> Vector3<f64>;
}

/// τ_d(t) = [surge, sway cos²(ωt), yaw sin²(ωt)], the form of Section 5;
/// the paper's values are [`PeriodicThrust::paper`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeriodicThrust {
    /// Constant surge force (N).
    pub surge: f64,
    /// Amplitude of the sway force × cos²(ωt) (N).
    pub sway: f64,
    /// Amplitude of the yaw moment × sin²(ωt) (N m).
    pub yaw: f64,
    /// ω (rad/s).
    pub angular_frequency: f64,
}

impl PeriodicThrust {
    /// τ_d(t) = [5, 2cos²(0.1πt), sin²(0.1πt)] of Section 5.
    pub const fn paper() -> Self {
        Self {
            surge: 5.0,
            sway: 2.0,
            yaw: 1.0,
            angular_frequency: 0.1 * core::f64::consts::PI,
        }
    }

    /// Checks every field is finite.
    pub fn validate(&self) -> Result<(), ParameterError> {
        require_finite("surge", self.surge)?;
        require_finite("sway", self.sway)?;
        require_finite("yaw", self.yaw)?;
        require_finite("angular_frequency", self.angular_frequency)
    }
}

impl Default for PeriodicThrust {
    fn default() -> Self {
        Self::paper()
    }
}

impl ReferenceThrust for PeriodicThrust {
    fn thrust(&self, t: f64) -> Vector3<f64> {
        let (s, c) = (self.angular_frequency * t).sin_cos();
        Vector3::new(self.surge, self.sway * c * c, self.yaw * s * s)
    }
}

impl<F: Fn(f64) -> Vector3<f64>> ReferenceThrust for F {
    fn thrust(&self, t: f64) -> Vector3<f64> {
        self(t)
    }
}
