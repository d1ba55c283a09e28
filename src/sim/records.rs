//! What a closed-loop run starts from, how it integrates and what it
//! records: the initial conditions of Section 5, the step settings, the
//! samples of the trace, and a failed run's error with its time and state.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::control::{EstimateKind, PackedState};

use super::state::{describe_state, STATE_DIM};
use crate::error::{require_finite, require_positive, Field, ParameterError, Requirement};

/// Initial conditions of Section 5 (the controller's own follow from them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialConditions {
    /// η(0).
    pub eta: [f64; 3],
    /// ν(0).
    pub nu: [f64; 3],
    /// η_d(0).
    pub eta_d: [f64; 3],
    /// ν_d(0).
    pub nu_d: [f64; 3],
}

impl InitialConditions {
    /// Case 1 of Section 5: η(0) = [2, 1, π/2], ν(0) = 0, η_d(0) = [1, 2, π/4], ν_d(0) = 0.
    pub fn case1() -> Self {
        use core::f64::consts::PI;
        Self {
            eta: [2.0, 1.0, PI / 2.0],
            nu: [0.0; 3],
            eta_d: [1.0, 2.0, PI / 4.0],
            nu_d: [0.0; 3],
        }
    }

    /// Case 2 of Section 5.1: η(0) = [1, 1, π/3], ν(0) = [1, 0, 0],
    /// η_d(0) = [1, 0, π/2], ν_d(0) = [0, 1, 0].
    pub fn case2() -> Self {
        use core::f64::consts::PI;
        Self {
            eta: [1.0, 1.0, PI / 3.0],
            nu: [1.0, 0.0, 0.0],
            eta_d: [1.0, 0.0, PI / 2.0],
            nu_d: [0.0, 1.0, 0.0],
        }
    }

    /// Checks every value is finite, naming the field.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the first non-finite `eta[i]`, `nu[i]`,
    /// `eta_d[i]` or `nu_d[i]`.
    pub fn validate(&self) -> Result<(), ParameterError> {
        for (name, v) in [
            ("eta", &self.eta),
            ("nu", &self.nu),
            ("eta_d", &self.eta_d),
            ("nu_d", &self.nu_d),
        ] {
            for (i, x) in v.iter().enumerate() {
                require_finite(Field::at(name, i), *x)?;
            }
        }
        Ok(())
    }
}

/// Step, horizon, recording and divergence settings of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimConfig {
    /// RK4 step (s).
    pub step: f64,
    /// Final time (s); a whole number of steps.
    pub horizon: f64,
    /// Time between recorded samples (s); a whole number of steps.
    pub record_interval: f64,
    /// A state component past this magnitude ends the run as diverged.
    pub divergence_bound: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            step: 1e-3,
            horizon: 50.0,
            record_interval: 0.01,
            divergence_bound: 1e6,
        }
    }
}

impl SimConfig {
    /// Validates the fields and returns (number of steps, steps per record).
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming `step`, `horizon`, `record_interval` or
    /// `divergence_bound` if not finite and positive, or `horizon` or
    /// `record_interval` if not 1 to 1e9 whole steps ([`Requirement::MultipleOf`]).
    pub fn steps(&self) -> Result<(usize, usize), ParameterError> {
        require_positive("step", self.step)?;
        require_positive("horizon", self.horizon)?;
        require_positive("record_interval", self.record_interval)?;
        require_positive("divergence_bound", self.divergence_bound)?;
        let whole = |field: &'static str, value: f64| -> Result<usize, ParameterError> {
            let n = (value / self.step).round();
            if n < 1.0 || (n * self.step - value).abs() > 1e-9 * value.max(1.0) || n > 1e9 {
                Err(ParameterError::new(
                    field,
                    value,
                    Requirement::MultipleOf { step: self.step },
                ))
            } else {
                Ok(n as usize)
            }
        };
        let steps = whole("horizon", self.horizon)?;
        let stride = whole("record_interval", self.record_interval)?;
        Ok((steps, stride))
    }
}

/// One recorded point of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time t.
    pub t: f64,
    /// η of (6).
    pub eta: Vector3<f64>,
    /// ν of (6)–(7).
    pub nu: Vector3<f64>,
    /// η_d.
    pub eta_d: Vector3<f64>,
    /// ν_d.
    pub nu_d: Vector3<f64>,
    /// η_e = η − η_d (20).
    pub eta_e: Vector3<f64>,
    /// σ_e = Rν − R_dν_d (20).
    pub sigma_e: Vector3<f64>,
    /// s = σ_e + z (22).
    pub s: Vector3<f64>,
    /// ṡ evaluated from the closed-loop right-hand side ((25), (32), (40)).
    pub s_dot: Vector3<f64>,
    /// τ, the output map at this state ((24), (31), (39)).
    pub tau: Vector3<f64>,
    /// d(t), eq. (7).
    pub disturbance: Vector3<f64>,
    /// Φ of eq. (36), from the plant's own C and D.
    pub lumped_disturbance: Vector3<f64>,
    /// Φ̇ = −R S(r) M⁻¹N(ν) − R M⁻¹ (∂N/∂ν) ν̇ + ḋ, exactly, with ν̇ of (7)
    /// (Assumption 2).
    pub lumped_disturbance_rate: Vector3<f64>,
    /// ḋ(t) (Assumption 1).
    pub disturbance_rate: Vector3<f64>,
    /// The controller state x_c.
    pub controller: PackedState,
}

impl Sample {
    /// What the controller's observer estimates at this point (d or Φ), if any.
    pub fn estimated_truth(&self, kind: Option<EstimateKind>) -> Option<Vector3<f64>> {
        kind.map(|k| match k {
            EstimateKind::Disturbance => self.disturbance,
            EstimateKind::LumpedDisturbance => self.lumped_disturbance,
        })
    }
}

/// A recorded run.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// The controller's name.
    pub controller: &'static str,
    /// What the observer estimates, if any.
    pub estimate_kind: Option<EstimateKind>,
    /// The settings of the run.
    pub config: SimConfig,
    /// Samples every `config.record_interval`, from t = 0 to the horizon.
    pub samples: Vec<Sample>,
    /// τ at the start of every RK4 step (its first stage), t = k·step: the
    /// input at full time resolution, for the chattering measures.
    pub step_tau: Vec<[f64; 3]>,
}

/// A run that could not finish.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimulationError {
    /// A parameter of the run is outside its domain.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The state became non-finite or left the divergence bound.
    #[error("run diverged at t = {time} s: {reason}; {}", describe_state(state))]
    Diverged {
        /// Time of the first offending state.
        time: f64,
        /// Why the state was rejected.
        reason: String,
        /// The offending state [η, ν, η_d, ν_d, z, observer, estimate].
        state: Box<[f64; STATE_DIM]>,
    },
    /// An integration used up its step budget before its end time.
    #[error("{integrator} used its budget of {budget} steps by t = {time} s without reaching the end time")]
    StepBudgetExceeded {
        /// Which integrator.
        integrator: &'static str,
        /// The budget (steps).
        budget: usize,
        /// Where the budget ran out.
        time: f64,
    },
    /// An invariant of this crate broke: a bug, not the input's fault.
    #[error("internal error (a bug in asv-fixed-time, please report it): {0}")]
    Invariant(&'static str),
}
