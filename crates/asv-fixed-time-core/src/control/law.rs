//! What a law is: a dynamic system over a scalar ([`Controller`]) and what
//! the analysis reads of it beyond its dynamics ([`Analysis`]).
//!
//! A law of Section 4 — (24), (31) or (39) — is an output map
//! τ = h(t, x_c, y, y_d) and a state derivative ẋ_c = f(t, x_c, y, y_d, τ).
//! Implement [`Controller<T>`] and the law can be sampled
//! (`SampledController`); implement [`Analysis`] too and, when the law is
//! `Sync` and its state has a packed form (`Pack`), it is a
//! `SimulatedController` with nothing more to write.

use nalgebra::{RealField, Vector3};

use super::{
    Desired, EstimateKind, FixedTimeLaw, Measurement, ObserverWarning, ReachingLaw, SlidingObserver,
};

/// A tracking law as a dynamic system over the scalar `T` (f64 in the
/// simulator, dual numbers in the Jacobian tests, f32 on a microcontroller):
/// an initial state, an output map and a state derivative.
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
    /// τ = `limit`(h(t, x_c, y, y_d)) and ẋ_c = f(t, x_c, y, y_d, τ) in one
    /// call, `limit` being the actuator after the law (or the identity): what
    /// the closed loop needs in each Runge–Kutta stage. The default is
    /// [`Self::output`] then [`Self::derivative`]; the laws of this crate
    /// override it with a fused evaluation that computes the errors (20),
    /// R(φ), R(φ_d) and u_n (23) once (test `law_domain::fused_evaluation_*`).
    fn evaluate(
        &self,
        t: T,
        x: &Self::State,
        y: &Measurement<T>,
        yd: &Desired<T>,
        limit: &mut dyn FnMut(Vector3<T>) -> Vector3<T>,
    ) -> (Vector3<T>, Self::State) {
        let tau = limit(self.output(t, x, y, yd));
        (tau, self.derivative(t, x, y, yd, &tau))
    }
    /// ẋ_c with ż of (22) suspended: what anti-windup by conditional
    /// integration integrates while τ is limited. The one caller is
    /// `ActuatorLimits::integrated_rate`, which decides when. A law
    /// without a surface integral keeps the default, `dx` unchanged; the
    /// laws of (24), (31) and (39) set ż = 0 and keep the observer running.
    /// A user's law with an integral state gets anti-windup only by
    /// overriding this, simulated and sampled alike (before issue 30 the
    /// simulator zeroed the first packed slot of any law).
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
    fn evaluate(
        &self,
        t: T,
        x: &Self::State,
        y: &Measurement<T>,
        yd: &Desired<T>,
        limit: &mut dyn FnMut(Vector3<T>) -> Vector3<T>,
    ) -> (Vector3<T>, Self::State) {
        (**self).evaluate(t, x, y, yd, limit)
    }
    fn suspend_integral(&self, dx: Self::State) -> Self::State {
        (**self).suspend_integral(dx)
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

impl<C: Analysis + ?Sized> Analysis for &C {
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
