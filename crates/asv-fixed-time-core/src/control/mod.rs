//! Section 4: the fixed-time laws and observers.
//!
//! | item | paper |
//! |---|---|
//! | [`FixedTimeLaw`] | Lemma 1, eqs. (2)–(3), u_n of (23) |
//! | [`sliding_surface`], [`ReachingLaw`] | eq. (22), reaching law of (24)–(27) |
//! | [`Ismc`] | eq. (24), Theorem 1 |
//! | [`Ftdo`], [`FtdoIsmc`] | observer (29)–(30), law (31), Theorem 2 |
//! | [`Ftuo`], [`FtuoIsmc`] | observer (36)–(38), law (39) completed, Theorem 3 |
//! | [`ObserverLaw::Uniform`] | beyond the paper: a uniform observer in the slots of (29)/(37) |
//! | [`Controller`], [`Analysis`] | a law: a dynamic system over any scalar, and what the analysis reads of it |
//! | [`SimulatedController`], [`PackedState`], [`Pack`] | the simulator's object-safe f64 view of any law, derived from the two above, its state packed |
//! | [`SampledController`] | discrete-time use of any [`Controller<T>`] whose state is an [`IntegrableState<T>`] |
//! | [`ActuatorLimits`] | beyond the paper: magnitude and rate limits on τ, anti-windup of z (22) |
//!
//! A controller is a dynamic system: an output map τ = h(t, x_c, y, y_d) and
//! a state derivative ẋ_c = f(t, x_c, y, y_d, τ), so the closed loop
//! integrates its state in the same Runge–Kutta stages as the plant. A law
//! implements [`Controller<T>`] and [`Analysis`]; everything else (the
//! simulator's packed view, sampling, anti-windup) is derived from them.

mod actuator;
mod ftdo;
mod ftuo;
mod ismc;
mod law;
mod lemma1;
mod observer;
mod packed;
mod sampled;
mod simulated;
mod state;
mod surface;

pub use actuator::ActuatorLimits;
pub use ftdo::{Ftdo, FtdoIsmc};
pub use ftuo::{Ftuo, FtuoIsmc, InertiaModel, Law39Form};
pub use ismc::Ismc;
pub use law::{Analysis, Controller};
pub use lemma1::{FixedTimeGains, FixedTimeLaw, Lemma1Exponents, Lemma1Form, Lemma1Terms};
pub use observer::{
    AxisGains, ObserverGains, ObserverLaw, ObserverWarning, SlidingObserver, UniformCondition,
    UniformObserverGains,
};
pub use packed::{Pack, PackedState};
pub use sampled::{SampledController, SampledProgress, Timing};
pub use simulated::SimulatedController;
pub use state::{IntegrableState, ObserverLawState, Stateless};
pub use surface::{lyapunov_function, sliding_surface, ReachingGains, ReachingLaw};

use nalgebra::{Matrix3, RealField, Vector3};

use crate::geometry::rotation;

/// The measured plant state y = (η, ν) of (6)–(7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<T = f64> {
    /// η = [x, y, φ].
    pub eta: Vector3<T>,
    /// ν = [u, v, r].
    pub nu: Vector3<T>,
}

pub use crate::reference::Desired;

/// Tracking errors of eq. (20) and the transformed velocities of (15).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingErrors<T = f64> {
    /// R(φ).
    pub rotation: Matrix3<T>,
    /// R(φ_d).
    pub rotation_d: Matrix3<T>,
    /// σ = R(φ)ν.
    pub sigma: Vector3<T>,
    /// σ_d = R(φ_d)ν_d.
    pub sigma_d: Vector3<T>,
    /// η_e = η − η_d.
    pub eta_e: Vector3<T>,
    /// σ_e = σ − σ_d.
    pub sigma_e: Vector3<T>,
}

impl<T: RealField + Copy> TrackingErrors<T> {
    /// Eqs. (15) and (20) from the measured and desired states.
    pub fn new(y: &Measurement<T>, yd: &Desired<T>) -> Self {
        let r = rotation(y.eta[2]);
        // R(φ_d) as the desired state hands it over (Desired::rotation).
        let rd = *yd.rotation();
        let sigma = r * y.nu;
        let sigma_d = rd * yd.nu();
        Self {
            rotation: r,
            rotation_d: rd,
            sigma,
            sigma_d,
            eta_e: y.eta - yd.eta(),
            sigma_e: sigma - sigma_d,
        }
    }
}

/// What a controller's observer estimates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EstimateKind {
    /// The external disturbance d(t) (FTDO, (29)).
    Disturbance,
    /// The lumped disturbance Φ of (36) (FTUO, (37)).
    LumpedDisturbance,
}

/// x_c(0) of the observer laws: z(0) = 0 (22), χ(0) = σ_e(0) (29) or
/// e(0) = σ_e(0) (37), and a zero estimate d̂(0) = 0 or Φ̂(0) = 0.
pub(crate) fn observer_initial_state<T: RealField + Copy>(
    y: &Measurement<T>,
    yd: &Desired<T>,
) -> ObserverLawState<T> {
    ObserverLawState {
        z: Vector3::zeros(),
        observer: TrackingErrors::new(y, yd).sigma_e,
        estimate: Vector3::zeros(),
    }
}

/// τ = M R(φ)ᵀ b: the common output map of (24), (31), (39), where b is the
/// bracket of the law (the paper writes R⁻¹ = Rᵀ).
pub(crate) fn thrust_from_bracket<T: RealField + Copy>(
    mass: &Matrix3<T>,
    rotation: &Matrix3<T>,
    bracket: &Vector3<T>,
) -> Vector3<T> {
    mass * (rotation.transpose() * bracket)
}

/// ∂τ/∂(η_e, σ_e) for τ = M R(φ)ᵀ b(η_e, σ_e) with φ = φ_d + η_e₃:
/// ∂τ/∂η_e = −M S(1) Rᵀ b e₃ᵀ + M Rᵀ ∂b/∂η_e and ∂τ/∂σ_e = M Rᵀ ∂b/∂σ_e.
pub(crate) fn thrust_jacobian(
    mass: &Matrix3<f64>,
    rotation: &Matrix3<f64>,
    bracket: &Vector3<f64>,
    bracket_d_eta: &Matrix3<f64>,
    bracket_d_sigma: &Matrix3<f64>,
) -> nalgebra::Matrix3x6<f64> {
    let rt = rotation.transpose();
    let mut d_eta = mass * rt * bracket_d_eta;
    let d_phi = -(mass * crate::geometry::skew(1.0) * rt * bracket);
    for i in 0..3 {
        d_eta[(i, 2)] += d_phi[i];
    }
    let d_sigma = mass * rt * bracket_d_sigma;
    let mut jac = nalgebra::Matrix3x6::zeros();
    jac.fixed_view_mut::<3, 3>(0, 0).copy_from(&d_eta);
    jac.fixed_view_mut::<3, 3>(0, 3).copy_from(&d_sigma);
    jac
}
