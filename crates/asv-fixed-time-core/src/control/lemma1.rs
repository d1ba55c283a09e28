//! The fixed-time double-integrator law of Lemma 1, eqs. (2)–(3), used as
//! u_n in eq. (23).
//!
//! Printed (2) has `k₂''⌈x₁⌋^ϱ₁` and `k₂''⌈x₂⌋^ϱ₂` where `k₁''⌈x₁⌋^ϱ₁'` and
//! `k₂''⌈x₂⌋^ϱ₂'` belong (errata E1); without the ϱ' terms the law is
//! only finite-time. [`Lemma1Form::Printed`] keeps the printed form so tests
//! can show the difference.

use nalgebra::{Matrix3, RealField, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{require_open_interval, require_positive, ParameterError};
use crate::scalar::math;
use crate::scalar::{constant, signed_powers, signed_powers_summing_to_two};

/// Which form of eq. (2) to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Lemma1Form {
    /// The corrected law: k₁⌈x₁⌋^ϱ₁ + k₁'x₁ + k₁''⌈x₁⌋^ϱ₁' + (same in x₂).
    #[default]
    Corrected,
    /// The law as printed in (2): k₂''⌈x₁⌋^ϱ₁ and k₂''⌈x₂⌋^ϱ₂ in place of the
    /// ϱ' terms (errata E1).
    Printed,
}

/// Gains and exponent parameter of Lemma 1 / eq. (23).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
// C layout: the C ABI (bindings/c) passes this struct as it is.
#[repr(C)]
pub struct FixedTimeGains {
    /// ϱ ∈ (0, 1), from which eq. (3) computes the four exponents.
    pub rho: f64,
    /// k₁ > 0 (position, exponent ϱ₁).
    pub k1: f64,
    /// k₁' > 0 (position, linear).
    pub k1_prime: f64,
    /// k₁'' > 0 (position, exponent ϱ₁').
    pub k1_double_prime: f64,
    /// k₂ > 0 (velocity, exponent ϱ₂).
    pub k2: f64,
    /// k₂' > 0 (velocity, linear).
    pub k2_prime: f64,
    /// k₂'' > 0 (velocity, exponent ϱ₂').
    pub k2_double_prime: f64,
}

impl FixedTimeGains {
    /// All six gains equal to `k` (Section 5: k = k' = k'' = 5).
    pub fn uniform(rho: f64, k: f64) -> Self {
        Self {
            rho,
            k1: k,
            k1_prime: k,
            k1_double_prime: k,
            k2: k,
            k2_prime: k,
            k2_double_prime: k,
        }
    }
}

/// The exponents of eq. (3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lemma1Exponents {
    /// ϱ₁ = ϱ/(2 − ϱ).
    pub rho1: f64,
    /// ϱ₂ = ϱ.
    pub rho2: f64,
    /// ϱ₁' = (4 − 3ϱ)/(2 − ϱ).
    pub rho1_prime: f64,
    /// ϱ₂' = (4 − 3ϱ)/(3 − 2ϱ).
    pub rho2_prime: f64,
}

impl Lemma1Exponents {
    /// Eq. (3) from ϱ.
    pub fn from_rho(rho: f64) -> Self {
        Self {
            rho1: rho / (2.0 - rho),
            rho2: rho,
            rho1_prime: (4.0 - 3.0 * rho) / (2.0 - rho),
            rho2_prime: (4.0 - 3.0 * rho) / (3.0 - 2.0 * rho),
        }
    }
}

/// The Lemma 1 law u_n of eq. (23), validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedTimeLaw {
    gains: FixedTimeGains,
    exponents: Lemma1Exponents,
    form: Lemma1Form,
    terms: Lemma1Terms,
}

/// Which terms of (2) are kept: all (fixed-time, Lemma 1), without the high
/// powers k₁''⌈x₁⌋^ϱ₁' and k₂''⌈x₂⌋^ϱ₂' (the finite-time law of the same
/// surface), or the linear terms k₁'x₁ + k₂'x₂ alone (exponential). Beyond
/// the paper: the comparison laws of the `fixed-time` study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Lemma1Terms {
    /// Every term of (2): fixed-time.
    #[default]
    FixedTime,
    /// k₁'' = k₂'' = 0: finite-time, the time growing with the initial error.
    FiniteTime,
    /// k₁ = k₁'' = k₂ = k₂'' = 0: a linear, exponentially stable law.
    Exponential,
}

impl FixedTimeLaw {
    /// Validates ϱ ∈ (0, 1) and every gain > 0, and computes the exponents (3).
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming `rho` if it is not finite or outside (0, 1),
    /// or the first gain that is not finite and positive.
    pub fn new(gains: FixedTimeGains) -> Result<Self, ParameterError> {
        require_open_interval("rho", gains.rho, 0.0, 1.0)?;
        require_positive("k1", gains.k1)?;
        require_positive("k1_prime", gains.k1_prime)?;
        require_positive("k1_double_prime", gains.k1_double_prime)?;
        require_positive("k2", gains.k2)?;
        require_positive("k2_prime", gains.k2_prime)?;
        require_positive("k2_double_prime", gains.k2_double_prime)?;
        Ok(Self {
            gains,
            exponents: Lemma1Exponents::from_rho(gains.rho),
            form: Lemma1Form::Corrected,
            terms: Lemma1Terms::FixedTime,
        })
    }

    /// The same gains evaluated in another form of (2).
    pub fn with_form(mut self, form: Lemma1Form) -> Self {
        self.form = form;
        self
    }

    /// The same gains with only the terms `terms` of (2) kept.
    pub fn with_terms(mut self, terms: Lemma1Terms) -> Self {
        self.terms = terms;
        self
    }

    /// Which terms of (2) are kept.
    pub fn terms(&self) -> Lemma1Terms {
        self.terms
    }

    /// (k₁, k₁', third x₁ gain, k₂, k₂', k₂'') with the removed terms' gains zero.
    fn kept_gains(&self, k1b: f64) -> [f64; 6] {
        let g = &self.gains;
        match self.terms {
            Lemma1Terms::FixedTime => [g.k1, g.k1_prime, k1b, g.k2, g.k2_prime, g.k2_double_prime],
            Lemma1Terms::FiniteTime => [g.k1, g.k1_prime, 0.0, g.k2, g.k2_prime, 0.0],
            Lemma1Terms::Exponential => [0.0, g.k1_prime, 0.0, 0.0, g.k2_prime, 0.0],
        }
    }

    /// The gains.
    pub fn gains(&self) -> &FixedTimeGains {
        &self.gains
    }

    /// The exponents of eq. (3).
    pub fn exponents(&self) -> &Lemma1Exponents {
        &self.exponents
    }

    /// The form of (2) this law evaluates.
    pub fn form(&self) -> Lemma1Form {
        self.form
    }

    /// Exponents (x₁ first, x₁ third, x₂ first, x₂ third term) and the gain of
    /// the third x₁ term: (ϱ₁, ϱ₁', ϱ₂, ϱ₂', k₁'') corrected, (ϱ₁, ϱ₁, ϱ₂, ϱ₂, k₂'')
    /// as printed in (2).
    fn third_terms(&self) -> (f64, f64, f64, f64, f64) {
        let e = &self.exponents;
        match self.form {
            Lemma1Form::Corrected => (
                e.rho1,
                e.rho1_prime,
                e.rho2,
                e.rho2_prime,
                self.gains.k1_double_prime,
            ),
            Lemma1Form::Printed => (e.rho1, e.rho1, e.rho2, e.rho2, self.gains.k2_double_prime),
        }
    }

    /// The scalar law of (2) without its leading minus sign, so that the closed
    /// loop is ẋ₁ = x₂, ẋ₂ = −u(x₁, x₂).
    pub fn scalar<T: RealField + Copy>(&self, x1: T, x2: T) -> T {
        let (p1, p1b, p2, p2b, k1b) = self.third_terms();
        let [k1, k1p, k1b, k2, k2p, k2pp] = self.kept_gains(k1b);
        if self.terms == Lemma1Terms::Exponential {
            return constant::<T>(k1p) * x1 + constant::<T>(k2p) * x2;
        }
        // The two powers of x₁ share one ln|x₁| (and, ϱ₁ + ϱ₁' = 2 in the
        // corrected (3), one exp), those of x₂ one ln|x₂|.
        let [x1_p1, x1_p1b] = signed_powers_summing_to_two(x1, [p1, p1b]);
        let [x2_p2, x2_p2b] = signed_powers(x2, [p2, p2b]);
        constant::<T>(k1) * x1_p1
            + constant::<T>(k1p) * x1
            + constant::<T>(k1b) * x1_p1b
            + constant::<T>(k2) * x2_p2
            + constant::<T>(k2p) * x2
            + constant::<T>(k2pp) * x2_p2b
    }

    /// u_n(η_e, σ_e) of eq. (23), componentwise.
    pub fn output<T: RealField + Copy>(
        &self,
        eta_e: &Vector3<T>,
        sigma_e: &Vector3<T>,
    ) -> Vector3<T> {
        Vector3::from_fn(|i, _| self.scalar(eta_e[i], sigma_e[i]))
    }

    /// Explicit partial derivatives (∂u/∂x₁, ∂u/∂x₂) of the scalar law (2), using
    /// d⌈x⌋^a/dx = a|x|^(a−1) (valid for x ≠ 0).
    pub fn scalar_gradient(&self, x1: f64, x2: f64) -> (f64, f64) {
        let (p1, p1b, p2, p2b, k1b) = self.third_terms();
        let [k1, k1p, k1b, k2, k2p, k2pp] = self.kept_gains(k1b);
        // A removed term contributes nothing (not 0 · ∞ at x = 0).
        let d = |k: f64, a: f64, x: f64| {
            if k == 0.0 {
                0.0
            } else {
                k * (a * math::powf(x.abs(), a - 1.0))
            }
        };
        (
            d(k1, p1, x1) + k1p + d(k1b, p1b, x1),
            d(k2, p2, x2) + k2p + d(k2pp, p2b, x2),
        )
    }

    /// Explicit Jacobians (∂u_n/∂η_e, ∂u_n/∂σ_e) of eq. (23): both diagonal.
    pub fn jacobian(
        &self,
        eta_e: &Vector3<f64>,
        sigma_e: &Vector3<f64>,
    ) -> (Matrix3<f64>, Matrix3<f64>) {
        let mut d_eta = Matrix3::zeros();
        let mut d_sigma = Matrix3::zeros();
        for i in 0..3 {
            let (a, b) = self.scalar_gradient(eta_e[i], sigma_e[i]);
            d_eta[(i, i)] = a;
            d_sigma[(i, i)] = b;
        }
        (d_eta, d_sigma)
    }
}
