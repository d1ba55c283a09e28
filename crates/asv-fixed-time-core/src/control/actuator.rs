//! Actuator limits, applied after the law (beyond the paper, which assumes
//! any τ is available: Section 5 asks 392/491 N at t = 0, 1134 N in case 2,
//! of a 23.8 kg model ship).
//!
//! Per axis, a magnitude limit |τᵢ| ≤ τ̄ᵢ and, for a sampled loop, a rate
//! limit |τᵢ(k) − τᵢ(k−1)| ≤ ṙᵢ dt. Anti-windup for the integral state z of
//! (22) by conditional integration (clamping): while any axis of τ is
//! limited, ż = u_n is suspended, so that z does not keep integrating a
//! correction the actuators cannot deliver (K. J. Åström and T. Hägglund,
//! *Advanced PID Control*, ISA 2006, Section 3.5, "conditional
//! integration"). The observers keep running on the applied τ, which is what
//! the plant receives.

use nalgebra::{RealField, Vector3};
use serde::{Deserialize, Serialize};

use super::Controller;
use crate::error::{Field, ParameterError, Requirement};

/// Per-axis limits on τ (N, N, N m); `f64::INFINITY` leaves an axis free.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorLimits {
    /// τ̄ᵢ > 0: |τᵢ| ≤ τ̄ᵢ.
    #[serde(default = "unlimited")]
    pub magnitude: [f64; 3],
    /// ṙᵢ > 0 (per second): |Δτᵢ| ≤ ṙᵢ dt between samples (sampled loops only).
    #[serde(default = "unlimited")]
    pub rate: [f64; 3],
    /// Conditional integration of z while limited (default on).
    #[serde(default = "yes")]
    pub anti_windup: bool,
}

fn unlimited() -> [f64; 3] {
    [f64::INFINITY; 3]
}

fn yes() -> bool {
    true
}

impl ActuatorLimits {
    /// The rate a law's state integrates over a stage in which τ was
    /// `limited` or not: `dx` itself, or `dx` with ż of (22) suspended
    /// ([`Controller::suspend_integral`]) while limited with anti-windup
    /// on. The one place anti-windup is decided, for the sampled controller
    /// and the closed loop alike.
    pub fn integrated_rate<T, C>(&self, law: &C, dx: C::State, limited: bool) -> C::State
    where
        T: RealField + Copy,
        C: Controller<T> + ?Sized,
    {
        if limited && self.anti_windup {
            law.suspend_integral(dx)
        } else {
            dx
        }
    }

    /// Magnitude limits only, with anti-windup.
    ///
    /// # Errors
    ///
    /// As [`Self::validate`]: a limit that is NaN or ≤ 0.
    pub fn magnitude(limits: [f64; 3]) -> Result<Self, ParameterError> {
        let l = Self {
            magnitude: limits,
            rate: unlimited(),
            anti_windup: true,
        };
        l.validate()?;
        Ok(l)
    }

    /// Every limit > 0 (infinity allowed), none NaN.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming `magnitude[i]` or `rate[i]` if it is NaN or
    /// ≤ 0.
    pub fn validate(&self) -> Result<(), ParameterError> {
        for (name, v) in [("magnitude", &self.magnitude), ("rate", &self.rate)] {
            for (i, x) in v.iter().enumerate() {
                if x.is_nan() || *x <= 0.0 {
                    return Err(ParameterError::new(
                        Field::at(name, i),
                        *x,
                        Requirement::Rule("must be > 0 (infinity for no limit)"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Whether the rate limit constrains anything.
    pub fn has_rate_limit(&self) -> bool {
        self.rate.iter().any(|r| r.is_finite())
    }

    /// The applied τ for the command `command`: clamped to the rate limit
    /// around `previous` over `dt` (when `previous` is given), then to the
    /// magnitude; and whether any axis was limited. Never panics: with
    /// limits that fail [`Self::validate`] (which the simulator and
    /// `SampledController::with_limits` call) the result is
    /// meaningless but defined.
    pub fn apply(
        &self,
        command: &Vector3<f64>,
        previous: Option<(&Vector3<f64>, f64)>,
    ) -> (Vector3<f64>, bool) {
        self.apply_in(command, previous)
    }

    /// [`Self::apply`] over any scalar `T` (f32 on a microcontroller): the
    /// limits are converted to `T`, the arithmetic is the same.
    pub fn apply_in<T: RealField + Copy>(
        &self,
        command: &Vector3<T>,
        previous: Option<(&Vector3<T>, T)>,
    ) -> (Vector3<T>, bool) {
        let mut tau = *command;
        if let Some((prev, dt)) = previous {
            for i in 0..3 {
                let step = T::from_subset(&self.rate[i]) * dt;
                tau[i] = tau[i].max(prev[i] - step).min(prev[i] + step);
            }
        }
        for i in 0..3 {
            let bound = T::from_subset(&self.magnitude[i]);
            tau[i] = tau[i].max(-bound).min(bound);
        }
        let limited = tau != *command;
        (tau, limited)
    }
}
