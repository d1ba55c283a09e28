//! The sliding-mode observer core shared by the FTDO (29) and the FTUO (37):
//! a correction ψ(x₀) and an estimate rate, with x₀ = σ_e − (observer state)
//! as errata E7 corrects it (the printed χ₀ = σ − χ does not give the error
//! dynamics (30)). Two laws fill these two slots:
//!
//! - [`ObserverLaw::Paper`], eqs. (29)/(37): ψᵢ = λ₁ᵢ⌈x₀ᵢ⌋^(1/2) + λ₂ᵢ⌈x₀ᵢ⌋^γᵢ
//!   and the rate βᵢ sign(x₀ᵢ). Its estimate can change only at the bounded
//!   rate βᵢ, so its convergence time grows with the initial estimation
//!   error (the report measures this).
//! - [`ObserverLaw::Uniform`], beyond the paper: the uniform robust exact
//!   differentiator's structure after Cruz-Zavala, Moreno and Fridman,
//!   "Uniform robust exact differentiator", IEEE Trans. Automatic Control
//!   56(11):2727–2733, 2011, in the generalised super-twisting form
//!   ψᵢ = k₁ᵢ φ₁(x₀ᵢ), rate k₂ᵢ φ₂(x₀ᵢ), with
//!   φ₁(x) = μ₁⌈x⌋^(1/2) + μ₂⌈x⌋^(3/2) and
//!   φ₂(x) = φ₁′(x) φ₁(x) = (μ₁²/2) sign(x) + 2μ₁μ₂ x + (3/2)μ₂²⌈x⌋².
//!   The rate's terms in x and ⌈x⌋² let the estimate move as fast as the
//!   error is large; `docs/uniform_observer.md` states what is proved, what
//!   is cited and what is only measured.

use nalgebra::{RealField, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{require_finite, require_positive, Field, ParameterError, Requirement};
use crate::scalar::math;
use crate::scalar::{constant, sign, signed_powers};

/// Observer gains of (29) and (37), one per axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
// C layout: the C ABI (bindings/c) passes this struct as it is.
#[repr(C)]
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
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the first `lambda_1[i]`, `lambda_2[i]`,
    /// `beta[i]` or `gamma[i]` that is not finite and positive.
    pub fn validate(&self) -> Result<ObserverWarnings, ParameterError> {
        let mut warnings = ObserverWarnings::default();
        for i in 0..3 {
            require_positive(Field::at("lambda_1", i), self.lambda_1[i])?;
            require_positive(Field::at("lambda_2", i), self.lambda_2[i])?;
            require_positive(Field::at("beta", i), self.beta[i])?;
            require_finite(Field::at("gamma", i), self.gamma[i])?;
            require_positive(Field::at("gamma", i), self.gamma[i])?;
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
#[non_exhaustive]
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

/// Gains of the uniform observer ([`ObserverLaw::Uniform`]), one per axis:
/// ψᵢ = k₁ᵢ(μ₁ᵢ⌈x⌋^(1/2) + μ₂ᵢ⌈x⌋^(3/2)) and the estimate rate
/// k₂ᵢ((μ₁ᵢ²/2) sign(x) + 2μ₁ᵢμ₂ᵢ x + (3/2)μ₂ᵢ²⌈x⌋²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
// C layout: the C ABI (bindings/c) passes this struct as it is.
#[repr(C)]
pub struct UniformObserverGains {
    /// k₁ᵢ > 0, the gain of the correction φ₁.
    pub k_1: [f64; 3],
    /// k₂ᵢ > 0, the gain of the estimate rate φ₂.
    pub k_2: [f64; 3],
    /// μ₁ᵢ > 0, the weight of the ⌈x⌋^(1/2) (super-twisting) part.
    pub mu_1: [f64; 3],
    /// μ₂ᵢ > 0, the weight of the ⌈x⌋^(3/2) part that makes convergence uniform.
    pub mu_2: [f64; 3],
}

impl UniformObserverGains {
    /// The gains that keep the paper's observer's numbers where they have a
    /// counterpart: k₁μ₁ = λ₁ (the ⌈x⌋^(1/2) gain), k₁μ₂ = λ₂ (the gain of the
    /// second power, now 3/2 in place of γ), k₂μ₁²/2 = β (the switching gain);
    /// with μ₁ = μ₂ = 1, k₁ = λ₁ and k₂ = 2β. Requires λ₁ = λ₂ on every axis
    /// (as in Section 5); otherwise the error names the axis.
    ///
    /// # Errors
    ///
    /// As [`ObserverGains::validate`]; [`ParameterError`] naming
    /// `lambda_2[i]` where λ₂ᵢ ≠ λ₁ᵢ.
    pub fn matching(paper: &ObserverGains) -> Result<Self, ParameterError> {
        paper.validate()?;
        for i in 0..3 {
            if paper.lambda_1[i] != paper.lambda_2[i] {
                return Err(ParameterError::new(
                    Field::at("lambda_2", i),
                    paper.lambda_2[i],
                    Requirement::Derived {
                        rule: "the matching uniform gains need lambda_2 = lambda_1 on each axis, here lambda_1 =",
                        number: paper.lambda_1[i],
                    },
                ));
            }
        }
        Ok(Self {
            k_1: paper.lambda_1,
            k_2: paper.beta.map(|b| 2.0 * b),
            mu_1: [1.0; 3],
            mu_2: [1.0; 3],
        })
    }

    /// Validates every gain finite and > 0.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the first `k_1[i]`, `k_2[i]`, `mu_1[i]` or
    /// `mu_2[i]` that is not finite and positive.
    pub fn validate(&self) -> Result<(), ParameterError> {
        for i in 0..3 {
            require_positive(Field::at("k_1", i), self.k_1[i])?;
            require_positive(Field::at("k_2", i), self.k_2[i])?;
            require_positive(Field::at("mu_1", i), self.mu_1[i])?;
            require_positive(Field::at("mu_2", i), self.mu_2[i])?;
        }
        Ok(())
    }

    /// The gain of the sign term of the rate, k₂μ₁²/2: the counterpart of β.
    pub fn switching_gain(&self) -> [f64; 3] {
        core::array::from_fn(|i| self.k_2[i] * self.mu_1[i] * self.mu_1[i] / 2.0)
    }

    /// The convergence condition on axis `axis` for a perturbation rate
    /// |ρ| ≤ `rate_bound` (ḋ of Assumption 1 or Φ̇ of Assumption 2), derived
    /// in `docs/uniform_observer.md` and checked in `verification/`: with
    /// δ = 2L/μ₁², k₂ > δ (the switching gain exceeds L) and
    /// k₁ > √(k₂ + δ) − √(k₂ − δ) (a common quadratic Lyapunov function of the
    /// two vertex matrices exists). An axis ≥ 3, a negative or non-finite
    /// bound, or invalid gains are a parameter error.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming `axis` if it is ≥ 3, `rate_bound` if it is
    /// negative or not finite, or a gain as [`Self::validate`]. A failing
    /// condition is an `Ok` outcome, not an error.
    pub fn condition(
        &self,
        axis: usize,
        rate_bound: f64,
    ) -> Result<UniformCondition, ParameterError> {
        if axis >= 3 {
            return Err(ParameterError::rule(
                "axis",
                axis as f64,
                "must be 0, 1 or 2",
            ));
        }
        require_finite("rate_bound", rate_bound)?;
        if rate_bound < 0.0 {
            return Err(ParameterError::rule(
                "rate_bound",
                rate_bound,
                "a bound of |rho| must be >= 0",
            ));
        }
        self.validate()?;
        let delta = 2.0 * rate_bound / (self.mu_1[axis] * self.mu_1[axis]);
        let k_2 = self.k_2[axis];
        if k_2 <= delta {
            return Ok(UniformCondition::SwitchingGainTooSmall {
                switching_gain: self.switching_gain()[axis],
                rate_bound,
            });
        }
        let k_1_min = math::sqrt(k_2 + delta) - math::sqrt(k_2 - delta);
        Ok(if self.k_1[axis] > k_1_min {
            UniformCondition::Holds { k_1_min }
        } else {
            UniformCondition::CorrectionGainTooSmall {
                k_1: self.k_1[axis],
                k_1_min,
            }
        })
    }
}

/// The outcome of [`UniformObserverGains::condition`] on one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum UniformCondition {
    /// Both inequalities hold; `k_1_min` is the correction gain's lower limit.
    Holds {
        /// √(k₂ + δ) − √(k₂ − δ).
        k_1_min: f64,
    },
    /// k₂μ₁²/2 ≤ L: the sign term cannot cover the perturbation's rate.
    SwitchingGainTooSmall {
        /// k₂μ₁²/2.
        switching_gain: f64,
        /// L.
        rate_bound: f64,
    },
    /// k₁ ≤ √(k₂ + δ) − √(k₂ − δ).
    CorrectionGainTooSmall {
        /// k₁.
        k_1: f64,
        /// √(k₂ + δ) − √(k₂ − δ).
        k_1_min: f64,
    },
}

impl UniformCondition {
    /// Whether the condition holds.
    pub fn holds(&self) -> bool {
        matches!(self, UniformCondition::Holds { .. })
    }
}

/// Which observer law fills the correction and the estimate rate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ObserverLaw {
    /// The paper's observer, (29) and (37).
    Paper(ObserverGains),
    /// The uniform observer after Cruz-Zavala, Moreno and Fridman (2011).
    Uniform(UniformObserverGains),
}

impl ObserverLaw {
    /// ψ(x) on axis `i`.
    #[inline]
    pub fn correction_axis<T: RealField + Copy>(&self, i: usize, x: T) -> T {
        match self {
            ObserverLaw::Paper(g) => {
                // ⌈x⌋^½ as √|x| sign(x); ⌈x⌋^γ from ln|x|.
                let [root, power] = signed_powers(x, [0.5, g.gamma[i]]);
                constant::<T>(g.lambda_1[i]) * root + constant::<T>(g.lambda_2[i]) * power
            }
            ObserverLaw::Uniform(g) => {
                // k₁(μ₁⌈x⌋^(1/2) + μ₂⌈x⌋^(3/2)) = k₁⌈x⌋^(1/2)(μ₁ + μ₂|x|).
                let [root] = signed_powers(x, [0.5]);
                constant::<T>(g.k_1[i])
                    * root
                    * (constant::<T>(g.mu_1[i]) + constant::<T>(g.mu_2[i]) * x.abs())
            }
        }
    }

    /// The estimate's rate on axis `i`: βᵢ sign(x), or k₂ᵢ φ₂(x).
    #[inline]
    pub fn estimate_rate_axis<T: RealField + Copy>(&self, i: usize, x: T) -> T {
        match self {
            ObserverLaw::Paper(g) => constant::<T>(g.beta[i]) * sign(x),
            ObserverLaw::Uniform(g) => {
                let (m1, m2) = (constant::<T>(g.mu_1[i]), constant::<T>(g.mu_2[i]));
                let half: T = constant(0.5);
                let three_halves: T = constant(1.5);
                let two: T = constant(2.0);
                constant::<T>(g.k_2[i])
                    * (half * m1 * m1 * sign(x)
                        + two * m1 * m2 * x
                        + three_halves * m2 * m2 * x * x.abs())
            }
        }
    }

    /// The gain of the sign term of the rate: β, or k₂μ₁²/2.
    pub fn switching_gain(&self) -> [f64; 3] {
        match self {
            ObserverLaw::Paper(g) => g.beta,
            ObserverLaw::Uniform(g) => g.switching_gain(),
        }
    }

    /// A one-line description of axis `i`'s gains (its `Display`), without
    /// allocation.
    pub fn describe_axis(&self, i: usize) -> AxisGains<'_> {
        AxisGains { law: self, axis: i }
    }
}

/// One axis's observer gains, displayed on one line
/// ([`ObserverLaw::describe_axis`]).
#[derive(Debug, Clone, Copy)]
pub struct AxisGains<'a> {
    law: &'a ObserverLaw,
    axis: usize,
}

impl core::fmt::Display for AxisGains<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let i = self.axis;
        match self.law {
            ObserverLaw::Paper(g) => write!(
                f,
                "paper's observer, lambda = ({}, {}), gamma = {}, beta = {}",
                g.lambda_1[i], g.lambda_2[i], g.gamma[i], g.beta[i]
            ),
            ObserverLaw::Uniform(g) => write!(
                f,
                "uniform observer, k = ({}, {}), mu = ({}, {})",
                g.k_1[i], g.k_2[i], g.mu_1[i], g.mu_2[i]
            ),
        }
    }
}

/// Up to one warning per axis, without allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverWarnings {
    list: [ObserverWarning; 3],
    len: usize,
}

impl Default for ObserverWarnings {
    fn default() -> Self {
        Self {
            list: [ObserverWarning::GammaNotAboveOne {
                axis: 0,
                gamma: 0.0,
            }; 3],
            len: 0,
        }
    }
}

impl ObserverWarnings {
    /// Adds a warning (at most three: one per axis; a fourth is dropped).
    pub fn push(&mut self, warning: ObserverWarning) {
        if self.len < self.list.len() {
            self.list[self.len] = warning;
            self.len += 1;
        }
    }

    /// The warnings, in axis order.
    pub fn as_slice(&self) -> &[ObserverWarning] {
        &self.list[..self.len]
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// The validated observer core.
#[derive(Debug, Clone, PartialEq)]
pub struct SlidingObserver {
    law: ObserverLaw,
    warnings: ObserverWarnings,
}

impl SlidingObserver {
    /// The paper's observer; validates the gains (γᵢ ≤ 1 is accepted with a warning).
    ///
    /// # Errors
    ///
    /// As [`ObserverGains::validate`].
    pub fn new(gains: ObserverGains) -> Result<Self, ParameterError> {
        let warnings = gains.validate()?;
        Ok(Self {
            law: ObserverLaw::Paper(gains),
            warnings,
        })
    }

    /// The uniform observer; validates the gains.
    ///
    /// # Errors
    ///
    /// As [`UniformObserverGains::validate`].
    pub fn uniform(gains: UniformObserverGains) -> Result<Self, ParameterError> {
        gains.validate()?;
        Ok(Self {
            law: ObserverLaw::Uniform(gains),
            warnings: ObserverWarnings::default(),
        })
    }

    /// Either observer from its law.
    ///
    /// # Errors
    ///
    /// As [`Self::new`] or [`Self::uniform`], for the gains of `law`.
    pub fn from_law(law: ObserverLaw) -> Result<Self, ParameterError> {
        match law {
            ObserverLaw::Paper(g) => Self::new(g),
            ObserverLaw::Uniform(g) => Self::uniform(g),
        }
    }

    /// The law and its gains.
    pub fn law(&self) -> &ObserverLaw {
        &self.law
    }

    /// The paper's gains, if this is the paper's observer.
    pub fn gains(&self) -> Option<&ObserverGains> {
        match &self.law {
            ObserverLaw::Paper(g) => Some(g),
            ObserverLaw::Uniform(_) => None,
        }
    }

    /// Violated conditions (γᵢ ≤ 1).
    pub fn warnings(&self) -> &[ObserverWarning] {
        self.warnings.as_slice()
    }

    /// ψ(x₀) of (29) and (37), or of the uniform observer.
    pub fn correction<T: RealField + Copy>(&self, x0: &Vector3<T>) -> Vector3<T> {
        Vector3::from_fn(|i, _| self.law.correction_axis(i, x0[i]))
    }

    /// The derivative of the estimate d̂ (29) or Φ̂ (37): βᵢ sign(x₀ᵢ), or k₂ᵢφ₂(x₀ᵢ).
    pub fn estimate_rate<T: RealField + Copy>(&self, x0: &Vector3<T>) -> Vector3<T> {
        Vector3::from_fn(|i, _| self.law.estimate_rate_axis(i, x0[i]))
    }
}
