//! The sliding-mode observer core shared by the FTDO (29) and the FTUO (37):
//! the correction ψᵢ = λ₁ᵢ⌈x₀ᵢ⌋^(1/2) + λ₂ᵢ⌈x₀ᵢ⌋^γᵢ and the estimate's
//! derivative βᵢ sign(x₀ᵢ), with x₀ = σ_e − (observer state) as errata E7
//! corrects it (the printed χ₀ = σ − χ does not give the error dynamics (30)).

use nalgebra::{RealField, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{require_finite, require_positive, ParameterError};
use crate::scalar::{cst, sign, signed_power};

/// Observer gains of (29) and (37), one per axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverGains {
    /// λ₁ᵢ > 0 (the ⌈·⌋^(1/2) term).
    pub lambda_1: [f64; 3],
    /// λ₂ᵢ > 0 (the ⌈·⌋^γᵢ term).
    pub lambda_2: [f64; 3],
    /// βᵢ > 0, the switching gain; the theorems need βᵢ > κᵢ (Assumption 1)
    /// or βᵢ > h₀ (Assumption 2).
    pub beta: [f64; 3],
    /// γᵢ > 0; the fixed-time guarantee after (30) needs γᵢ > 1.
    pub gamma: [f64; 3],
}

impl ObserverGains {
    /// Section 5.2: λ₁ = λ₂ = 6, β = [9, 6, 3], γ = [0.3, 0.3, 0.8].
    pub fn section_5_2() -> Self {
        Self {
            lambda_1: [6.0; 3],
            lambda_2: [6.0; 3],
            beta: [9.0, 6.0, 3.0],
            gamma: [0.3, 0.3, 0.8],
        }
    }

    /// Section 5.3: λ₁ = λ₂ = 6, β = [9, 7, 4], γ = [0.3, 0.3, 0.6].
    pub fn section_5_3() -> Self {
        Self {
            lambda_1: [6.0; 3],
            lambda_2: [6.0; 3],
            beta: [9.0, 7.0, 4.0],
            gamma: [0.3, 0.3, 0.6],
        }
    }

    /// Validates every gain > 0 and reports the γᵢ ≤ 1 that void the
    /// fixed-time observer guarantee (errata E8) as warnings.
    pub fn validate(&self) -> Result<Vec<ObserverWarning>, ParameterError> {
        let mut warnings = Vec::new();
        for i in 0..3 {
            require_positive(&format!("lambda_1[{i}]"), self.lambda_1[i])?;
            require_positive(&format!("lambda_2[{i}]"), self.lambda_2[i])?;
            require_positive(&format!("beta[{i}]"), self.beta[i])?;
            require_finite(&format!("gamma[{i}]"), self.gamma[i])?;
            require_positive(&format!("gamma[{i}]"), self.gamma[i])?;
            if self.gamma[i] <= 1.0 {
                warnings.push(ObserverWarning::GammaNotAboveOne {
                    axis: i,
                    gamma: self.gamma[i],
                });
            }
        }
        Ok(warnings)
    }
}

/// A condition of the paper's observer theorems that the parameters violate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ObserverWarning {
    /// γᵢ ≤ 1: the fixed-time bound after (30)/(38) needs γᵢ > 1, so only the
    /// finite-time (super-twisting) convergence remains.
    GammaNotAboveOne {
        /// The axis i (0-based).
        axis: usize,
        /// γᵢ.
        gamma: f64,
    },
}

impl core::fmt::Display for ObserverWarning {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ObserverWarning::GammaNotAboveOne { axis, gamma } => write!(
                f,
                "gamma[{axis}] = {gamma} <= 1: the fixed-time observer guarantee after (30)/(38) requires gamma > 1 and does not hold"
            ),
        }
    }
}

/// The validated observer core.
#[derive(Debug, Clone, PartialEq)]
pub struct SlidingObserver {
    gains: ObserverGains,
    warnings: Vec<ObserverWarning>,
}

impl SlidingObserver {
    /// Validates the gains; γᵢ ≤ 1 is accepted with a warning.
    pub fn new(gains: ObserverGains) -> Result<Self, ParameterError> {
        let warnings = gains.validate()?;
        Ok(Self { gains, warnings })
    }

    /// The gains.
    pub fn gains(&self) -> &ObserverGains {
        &self.gains
    }

    /// Violated conditions (γᵢ ≤ 1).
    pub fn warnings(&self) -> &[ObserverWarning] {
        &self.warnings
    }

    /// ψᵢ = λ₁ᵢ⌈x₀ᵢ⌋^(1/2) + λ₂ᵢ⌈x₀ᵢ⌋^γᵢ of (29) and (37).
    pub fn correction<T: RealField + Copy>(&self, x0: &Vector3<T>) -> Vector3<T> {
        let g = &self.gains;
        Vector3::from_fn(|i, _| {
            cst::<T>(g.lambda_1[i]) * signed_power(x0[i], cst(0.5))
                + cst::<T>(g.lambda_2[i]) * signed_power(x0[i], cst(g.gamma[i]))
        })
    }

    /// βᵢ sign(x₀ᵢ): the derivative of the estimate d̂ (29) or Φ̂ (37).
    pub fn estimate_rate<T: RealField + Copy>(&self, x0: &Vector3<T>) -> Vector3<T> {
        let g = &self.gains;
        Vector3::from_fn(|i, _| cst::<T>(g.beta[i]) * sign(x0[i]))
    }
}
