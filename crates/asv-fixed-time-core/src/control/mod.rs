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
//! | [`Controller`], [`Analysis`], [`SimulatedController`] | a law as a dynamic system over any scalar; what analysis needs; the simulator's packed, object-safe view |
//! | [`SampledController`] | discrete-time use of any [`Controller<T>`] whose state is an [`IntegrableState<T>`] |
//! | [`ActuatorLimits`] | beyond the paper: magnitude and rate limits on τ, anti-windup of z (22) |
//!
//! A controller is a dynamic system: an output map τ = h(t, x_c, y, y_d) and
//! a state derivative ẋ_c = f(t, x_c, y, y_d, τ), so the closed loop
//! integrates its state in the same Runge–Kutta stages as the plant.

mod actuator;
mod ftdo;
mod ftuo;
mod ismc;
mod lemma1;
mod observer;
mod sampled;
mod state;
mod surface;

pub use actuator::ActuatorLimits;
pub use ftdo::{Ftdo, FtdoIsmc};
pub use ftuo::{Ftuo, FtuoIsmc, InertiaModel, Law39Form};
pub use ismc::Ismc;
pub use lemma1::{FixedTimeGains, FixedTimeLaw, Lemma1Exponents, Lemma1Form, Lemma1Terms};
pub use observer::{
    AxisGains, ObserverGains, ObserverLaw, ObserverWarning, SlidingObserver, UniformCondition,
    UniformObserverGains,
};
pub use sampled::{SampledController, SampledProgress, Timing};
pub use state::{ControllerState, IntegrableState, PackedState, Stateless};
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

/// A tracking law as a dynamic system over the scalar `T` (f64 in the
/// simulator, dual numbers in the Jacobian tests, f32 on a microcontroller):
/// an initial state, an output map and a state derivative, nothing else.
pub trait Controller<T: RealField + Copy = f64> {
    /// The law's own state x_c (z of (22) for the ISMC; z and the observer's
    /// state and estimate for the observer laws).
    type State: Copy;
    /// x_c(0): z(0) = 0 (22), χ(0) or e(0) = σ_e(0) and d̂(0) or Φ̂(0) = 0 ((29), (37)).
    fn initial_state(&self, y: &Measurement<T>, yd: &Desired<T>) -> Self::State;
    /// The output map τ = h(t, x_c, y, y_d): eq. (24), (31) or (39).
    fn output(&self, t: T, x: &Self::State, y: &Measurement<T>, yd: &Desired<T>) -> Vector3<T>;
    /// The state derivative ẋ_c = f(t, x_c, y, y_d, τ): ż = u_n (22) and the observer (29) or (37).
    fn derivative(
        &self,
        t: T,
        x: &Self::State,
        y: &Measurement<T>,
        yd: &Desired<T>,
        tau: &Vector3<T>,
    ) -> Self::State;
    /// ẋ_c with ż of (22) suspended, what anti-windup by conditional
    /// integration ([`ActuatorLimits`]) integrates while τ is limited. A law
    /// without a surface integral keeps the default, `dx` unchanged; the
    /// laws of (24), (31) and (39) set ż = 0 and keep the observer running.
    /// A user's law with an integral state gets anti-windup only by
    /// overriding this (a law sampled as `&dyn SimulatedController` has its
    /// packed z zeroed).
    fn suspend_integral(&self, dx: Self::State) -> Self::State {
        dx
    }
}

impl<T: RealField + Copy, C: Controller<T> + ?Sized> Controller<T> for &C {
    type State = C::State;
    fn initial_state(&self, y: &Measurement<T>, yd: &Desired<T>) -> Self::State {
        (**self).initial_state(y, yd)
    }
    fn output(&self, t: T, x: &Self::State, y: &Measurement<T>, yd: &Desired<T>) -> Vector3<T> {
        (**self).output(t, x, y, yd)
    }
    fn derivative(
        &self,
        t: T,
        x: &Self::State,
        y: &Measurement<T>,
        yd: &Desired<T>,
        tau: &Vector3<T>,
    ) -> Self::State {
        (**self).derivative(t, x, y, yd, tau)
    }
    fn suspend_integral(&self, dx: Self::State) -> Self::State {
        (**self).suspend_integral(dx)
    }
}

/// Any simulated law is a [`Controller<f64>`] on its packed state, so that
/// a law chosen at run time (a scenario's `Box<dyn SimulatedController>`)
/// can be sampled: `SampledController::new(&*boxed, h)`.
impl Controller<f64> for dyn SimulatedController + '_ {
    type State = ControllerState;
    fn initial_state(&self, y: &Measurement, yd: &Desired) -> ControllerState {
        self.initial_packed(y, yd)
    }
    fn output(&self, t: f64, x: &ControllerState, y: &Measurement, yd: &Desired) -> Vector3<f64> {
        self.output_packed(t, x, y, yd)
    }
    fn derivative(
        &self,
        t: f64,
        x: &ControllerState,
        y: &Measurement,
        yd: &Desired,
        tau: &Vector3<f64>,
    ) -> ControllerState {
        self.derivative_packed(t, x, y, yd, tau)
    }
    /// ż = 0: z comes first in every packed state.
    fn suspend_integral(&self, dx: ControllerState) -> ControllerState {
        dx.without_surface_integral()
    }
}

/// What the analysis (the simulator's monitors, the bounds, the report)
/// needs of a law beyond its dynamics.
pub trait Analysis {
    /// A short name ("ismc", "ftdo-ismc", "ftuo-ismc", …).
    fn name(&self) -> &'static str;
    /// What the observer estimates, if the law has one.
    fn estimate_kind(&self) -> Option<EstimateKind> {
        None
    }
    /// The reaching law, for Lyapunov monitoring and the bound T₀.
    fn reaching_law(&self) -> &ReachingLaw;
    /// The Lemma 1 law u_n.
    fn fixed_time_law(&self) -> &FixedTimeLaw;
    /// Conditions of the paper's theorems that these parameters violate.
    fn warnings(&self) -> &[ObserverWarning] {
        &[]
    }
    /// The observer core (its law and gains), if the law has one.
    fn observer(&self) -> Option<&SlidingObserver> {
        None
    }
}

/// The simulator's view of a law: f64, its state packed in a
/// [`ControllerState`], object-safe so that a scenario can hold any law.
/// Implemented for each law from its [`Controller<f64>`] and [`Analysis`].
/// Sync: a law is its parameters, so one closed loop can be shared by the
/// threads of a sweep.
pub trait SimulatedController: Analysis + Sync {
    /// [`Controller::initial_state`], packed.
    fn initial_packed(&self, y: &Measurement, yd: &Desired) -> ControllerState;
    /// [`Controller::output`] on the packed state.
    fn output_packed(
        &self,
        t: f64,
        xc: &ControllerState,
        y: &Measurement,
        yd: &Desired,
    ) -> Vector3<f64>;
    /// [`Controller::derivative`], packed.
    fn derivative_packed(
        &self,
        t: f64,
        xc: &ControllerState,
        y: &Measurement,
        yd: &Desired,
        tau: &Vector3<f64>,
    ) -> ControllerState;
    /// τ = `limit`(h(t, x_c, y, y_d)) and ẋ_c = f(t, x_c, y, y_d, τ) in one
    /// call: what the closed loop needs in each Runge–Kutta stage, `limit`
    /// being the actuator after the law (or the identity). The default is
    /// [`Self::output_packed`] then [`Self::derivative_packed`]; the laws of
    /// this crate override it with a fused evaluation that computes the
    /// errors (20), R(φ), R(φ_d) and u_n (23) once instead of in both.
    fn evaluate_packed(
        &self,
        t: f64,
        xc: &ControllerState,
        y: &Measurement,
        yd: &Desired,
        limit: &mut dyn FnMut(Vector3<f64>) -> Vector3<f64>,
    ) -> (Vector3<f64>, ControllerState) {
        let tau = limit(self.output_packed(t, xc, y, yd));
        (tau, self.derivative_packed(t, xc, y, yd, &tau))
    }
}

/// [`SimulatedController`] for a law from its [`Controller<f64>`].
macro_rules! simulated_controller {
    ($law:ty) => {
        impl $crate::control::SimulatedController for $law {
            fn initial_packed(
                &self,
                y: &$crate::control::Measurement,
                yd: &$crate::control::Desired,
            ) -> $crate::control::ControllerState {
                $crate::control::PackedState::pack(
                    &<Self as $crate::control::Controller<f64>>::initial_state(self, y, yd),
                )
            }
            fn output_packed(
                &self,
                t: f64,
                xc: &$crate::control::ControllerState,
                y: &$crate::control::Measurement,
                yd: &$crate::control::Desired,
            ) -> nalgebra::Vector3<f64> {
                let x = $crate::control::PackedState::unpack(xc);
                <Self as $crate::control::Controller<f64>>::output(self, t, &x, y, yd)
            }
            fn derivative_packed(
                &self,
                t: f64,
                xc: &$crate::control::ControllerState,
                y: &$crate::control::Measurement,
                yd: &$crate::control::Desired,
                tau: &nalgebra::Vector3<f64>,
            ) -> $crate::control::ControllerState {
                let x = $crate::control::PackedState::unpack(xc);
                $crate::control::PackedState::pack(
                    &<Self as $crate::control::Controller<f64>>::derivative(
                        self, t, &x, y, yd, tau,
                    ),
                )
            }
            fn evaluate_packed(
                &self,
                _t: f64,
                xc: &$crate::control::ControllerState,
                y: &$crate::control::Measurement,
                yd: &$crate::control::Desired,
                limit: &mut dyn FnMut(nalgebra::Vector3<f64>) -> nalgebra::Vector3<f64>,
            ) -> (nalgebra::Vector3<f64>, $crate::control::ControllerState) {
                let x = $crate::control::PackedState::unpack(xc);
                let (tau, dx) = self.evaluate(&x, y, yd, limit);
                (tau, $crate::control::PackedState::pack(&dx))
            }
        }
    };
}
pub(crate) use simulated_controller;

/// Forwards [`Analysis`] and [`SimulatedController`] to the pointee.
macro_rules! forward_simulated {
    ($($ptr:tt)*) => {
        impl<C: SimulatedController + ?Sized> Analysis for $($ptr)* {
            fn name(&self) -> &'static str {
                (**self).name()
            }
            fn estimate_kind(&self) -> Option<EstimateKind> {
                (**self).estimate_kind()
            }
            fn reaching_law(&self) -> &ReachingLaw {
                (**self).reaching_law()
            }
            fn fixed_time_law(&self) -> &FixedTimeLaw {
                (**self).fixed_time_law()
            }
            fn warnings(&self) -> &[ObserverWarning] {
                (**self).warnings()
            }
            fn observer(&self) -> Option<&SlidingObserver> {
                (**self).observer()
            }
        }
        impl<C: SimulatedController + ?Sized> SimulatedController for $($ptr)* {
            fn initial_packed(&self, y: &Measurement, yd: &Desired) -> ControllerState {
                (**self).initial_packed(y, yd)
            }
            fn output_packed(&self, t: f64, xc: &ControllerState, y: &Measurement, yd: &Desired) -> Vector3<f64> {
                (**self).output_packed(t, xc, y, yd)
            }
            fn derivative_packed(
                &self,
                t: f64,
                xc: &ControllerState,
                y: &Measurement,
                yd: &Desired,
                tau: &Vector3<f64>,
            ) -> ControllerState {
                (**self).derivative_packed(t, xc, y, yd, tau)
            }
            fn evaluate_packed(
                &self,
                t: f64,
                xc: &ControllerState,
                y: &Measurement,
                yd: &Desired,
                limit: &mut dyn FnMut(Vector3<f64>) -> Vector3<f64>,
            ) -> (Vector3<f64>, ControllerState) {
                (**self).evaluate_packed(t, xc, y, yd, limit)
            }
        }
    };
}

forward_simulated!(&C);

/// x_c(0) of the observer laws: z(0) = 0 (22), χ(0) = σ_e(0) (29) or
/// e(0) = σ_e(0) (37), and a zero estimate d̂(0) = 0 or Φ̂(0) = 0.
pub(crate) fn observer_initial_state<T: RealField + Copy>(
    y: &Measurement<T>,
    yd: &Desired<T>,
) -> ControllerState<T> {
    ControllerState {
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
