//! The integral sliding surface of eq. (22) and its reaching law
//! −ξ₁⌈s⌋^α − ξ₂⌈s⌋^β of eqs. (24)–(25), with the Lyapunov function (26).

use nalgebra::{Matrix3, RealField, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{require_open_interval, require_positive, ParameterError};
use crate::scalar::math;
use crate::scalar::{constant, signed_powers};

/// Integral sliding surface s = σ_e + z, z = ∫u_n dt, eq. (22).
pub fn sliding_surface<T: RealField + Copy>(sigma_e: &Vector3<T>, z: &Vector3<T>) -> Vector3<T> {
    sigma_e + z
}

/// Lyapunov function V = ½ sᵀs of eq. (26).
pub fn lyapunov_function(s: &Vector3<f64>) -> f64 {
    0.5 * s.norm_squared()
}

/// Reaching-law gains of eq. (24): ξ₁, ξ₂ > 0, 0 < α < 1 < β.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
// C layout: the C ABI (bindings/c) passes this struct as it is.
#[repr(C)]
pub struct ReachingGains {
    /// ξ₁ > 0.
    pub xi_1: f64,
    /// ξ₂ > 0.
    pub xi_2: f64,
    /// α ∈ (0, 1).
    pub alpha: f64,
    /// β > 1.
    pub beta: f64,
}

/// The validated reaching law of (24)–(25).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachingLaw {
    gains: ReachingGains,
}

impl ReachingLaw {
    /// Validates α ∈ (0, 1), β > 1, ξ₁, ξ₂ > 0.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming `xi_1` or `xi_2` if not finite and positive,
    /// `alpha` outside (0, 1), or `beta` not finite or ≤ 1.
    pub fn new(gains: ReachingGains) -> Result<Self, ParameterError> {
        require_positive("xi_1", gains.xi_1)?;
        require_positive("xi_2", gains.xi_2)?;
        require_open_interval("alpha", gains.alpha, 0.0, 1.0)?;
        require_open_interval("beta", gains.beta, 1.0, f64::INFINITY)?;
        Ok(Self { gains })
    }

    /// The gains.
    pub fn gains(&self) -> &ReachingGains {
        &self.gains
    }

    /// ξ₁⌈s⌋^α + ξ₂⌈s⌋^β: the term the laws (24), (31), (39) subtract, so that
    /// ṡ = −[`Self::term`] on the surface dynamics (25).
    pub fn term<T: RealField + Copy>(&self, s: &Vector3<T>) -> Vector3<T> {
        let g = &self.gains;
        // ⌈sᵢ⌋^α and ⌈sᵢ⌋^β share one ln|sᵢ| (none when β = 2).
        s.map(|si| {
            let [s_alpha, s_beta] = signed_powers(si, [g.alpha, g.beta]);
            s_alpha * constant::<T>(g.xi_1) + s_beta * constant::<T>(g.xi_2)
        })
    }

    /// ∂(ξ₁⌈s⌋^α + ξ₂⌈s⌋^β)/∂s of the term of (24), diagonal: ξ₁α|sᵢ|^(α−1) + ξ₂β|sᵢ|^(β−1) (sᵢ ≠ 0).
    pub fn term_jacobian(&self, s: &Vector3<f64>) -> Matrix3<f64> {
        let g = &self.gains;
        Matrix3::from_diagonal(&s.map(|x| {
            g.xi_1 * g.alpha * math::powf(x.abs(), g.alpha - 1.0)
                + g.xi_2 * g.beta * math::powf(x.abs(), g.beta - 1.0)
        }))
    }

    /// The right-hand side of (27) and (34): −ξ₁Σ|sᵢ|^(α+1) − ξ₂Σ|sᵢ|^(β+1).
    pub fn lyapunov_rate(&self, s: &Vector3<f64>) -> f64 {
        let g = &self.gains;
        -s.iter()
            .map(|x| {
                g.xi_1 * math::powf(x.abs(), g.alpha + 1.0)
                    + g.xi_2 * math::powf(x.abs(), g.beta + 1.0)
            })
            .sum::<f64>()
    }
}
