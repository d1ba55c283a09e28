//! External disturbances d(t) entering the plant (7) as M Rᵀ d: the paper's
//! sinusoid (42), none, and the rate bound κ of Assumption 1.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::{require_finite, Field, ParameterError};
use crate::scalar::math;

/// An external disturbance d(t) in the earth frame, eq. (7): a pure function
/// of t, shareable between threads (Sync) for parallel runs.
pub trait Disturbance: Sync {
    /// d(t).
    fn value(&self, t: f64) -> Vector3<f64>;
    /// ḋ(t), for checking Assumption 1 along a run.
    fn rate(&self, t: f64) -> Vector3<f64>;
    /// A bound κ with |ḋᵢ(t)| ≤ κᵢ for all t, where one is known (Assumption 1).
    fn rate_bound(&self) -> Option<Vector3<f64>>;
}

/// No disturbance: d ≡ 0 (Section 5.1).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct NoDisturbance;

impl Disturbance for NoDisturbance {
    fn value(&self, _t: f64) -> Vector3<f64> {
        Vector3::zeros()
    }
    fn rate(&self, _t: f64) -> Vector3<f64> {
        Vector3::zeros()
    }
    fn rate_bound(&self) -> Option<Vector3<f64>> {
        Some(Vector3::zeros())
    }
}

/// dᵢ(t) = aᵢ sin(ωᵢ t + φᵢ), the form of eq. (42).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SinusoidalDisturbance {
    /// Amplitudes aᵢ.
    pub amplitude: [f64; 3],
    /// Angular frequencies ωᵢ (rad/s).
    pub angular_frequency: [f64; 3],
    /// Phases φᵢ (rad).
    pub phase: [f64; 3],
}

impl SinusoidalDisturbance {
    /// Eq. (42): d = [9 sin(0.1πt − π/5), 6 sin(0.3πt + π/6), 3 sin(0.2πt + π/3)].
    pub fn paper() -> Self {
        use core::f64::consts::PI;
        Self {
            amplitude: [9.0, 6.0, 3.0],
            angular_frequency: [0.1 * PI, 0.3 * PI, 0.2 * PI],
            phase: [-PI / 5.0, PI / 6.0, PI / 3.0],
        }
    }

    /// Checks every field is finite.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the first non-finite `amplitude[i]`,
    /// `angular_frequency[i]` or `phase[i]`.
    pub fn validate(&self) -> Result<(), ParameterError> {
        for i in 0..3 {
            require_finite(Field::at("amplitude", i), self.amplitude[i])?;
            require_finite(Field::at("angular_frequency", i), self.angular_frequency[i])?;
            require_finite(Field::at("phase", i), self.phase[i])?;
        }
        Ok(())
    }
}

impl Disturbance for SinusoidalDisturbance {
    fn value(&self, t: f64) -> Vector3<f64> {
        Vector3::from_fn(|i, _| {
            self.amplitude[i] * math::sin(self.angular_frequency[i] * t + self.phase[i])
        })
    }
    fn rate(&self, t: f64) -> Vector3<f64> {
        Vector3::from_fn(|i, _| {
            self.amplitude[i]
                * self.angular_frequency[i]
                * math::cos(self.angular_frequency[i] * t + self.phase[i])
        })
    }
    /// κᵢ = |aᵢ ωᵢ|; for (42), κ = [0.9π, 1.8π, 0.6π] (errata E10).
    fn rate_bound(&self) -> Option<Vector3<f64>> {
        Some(Vector3::from_fn(|i, _| {
            (self.amplitude[i] * self.angular_frequency[i]).abs()
        }))
    }
}
