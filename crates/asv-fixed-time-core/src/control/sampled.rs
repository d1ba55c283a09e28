//! Discrete-time use of any law in a real control loop, the sampled-data
//! form of the laws of Section 4, over any scalar (f64 on a host, f32 on a
//! microcontroller).
//!
//! The discretisation, stated: at each call of [`SampledController::step`]
//! the caller passes the elapsed time dt since the previous call (finite
//! and positive) and the current measurement y and desired state y_d. The law's
//! output τ = h(t, x_c, y, y_d) is computed from the current controller
//! state and returned; τ, y and y_d are then held (zero-order hold) while
//! x_c advances over dt by ⌈dt/max_substep⌉ equal classical RK4 steps
//! ([`crate::ode::rk4_step`]) of ẋ_c = f(t, x_c, y, y_d, τ). So the τ returned
//! at a sample depends only on what was known at that sample, and a slower
//! loop only lengthens the hold. No allocation; no_std.
//!
//! When the computed τ reaches the plant is the [`Timing`]: at once
//! ([`Timing::Immediate`], the default), or one period later
//! ([`Timing::OnePeriodDelay`], a loop that computes during the period and
//! applies at the next sample, as a Jacobi co-simulation master does). In
//! both, x_c integrates the τ the step returns, the one the plant receives
//! over the interval.
//!
//! Any [`Controller<T>`] whose state is an [`IntegrableState<T>`] can be
//! sampled: the ISMC (24), FTDO-ISMC (31), FTUO-ISMC (39), a user's own law
//! (a static law has the state [`super::Stateless`]), or a law chosen at run
//! time as `&dyn SimulatedController`.

// f64 has no ceil without std: it comes from nalgebra's ComplexField
// (libm). Where std is in the build, std's inherent method takes precedence.
#[allow(unused_imports)]
use nalgebra::ComplexField;
use nalgebra::{RealField, Vector3};

use crate::error::{require_finite, require_positive, Field, ParameterError};
use crate::ode::rk4_step;

use super::{ActuatorLimits, Controller, Desired, IntegrableState, Measurement};

/// When the τ computed at the sample t_k is applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Timing {
    /// Over [t_k, t_k + dt): τ_k = h(t_k, x_c(t_k), y_k, y_d(t_k)) is
    /// returned by the step that reads y_k (a direct feedthrough; a
    /// co-simulation master that reads τ between setting y_k and stepping,
    /// Gauss–Seidel).
    #[default]
    Immediate,
    /// One period of computational delay: the step that reads y_k returns
    /// (and x_c integrates) the τ computed at the previous sample, zero at
    /// the first step after `new` or `reset`; the τ computed from y_k is
    /// returned by the next step. No feedthrough (a Jacobi master, which
    /// reads the outputs after every slave has stepped).
    OnePeriodDelay,
}

/// A controller run by a caller's loop at whatever rate it runs.
#[derive(Debug, Clone)]
pub struct SampledController<C: Controller<T>, T: RealField + Copy = f64> {
    controller: C,
    state: Option<C::State>,
    time: T,
    max_substep: T,
    held: Vector3<T>,
    limits: Option<ActuatorLimits>,
    limited: bool,
    /// Whether a τ has been computed since `new` or `reset` (the rate
    /// limit's base: `held` with no delay, `pending` with one).
    has_previous: bool,
    timing: Timing,
    /// With [`Timing::OnePeriodDelay`]: the τ computed at the last sample,
    /// which the next step applies, and whether it was limited.
    pending: Vector3<T>,
    pending_limited: bool,
}

/// What a [`SampledController`] carries from one sample to the next besides
/// its law and settings: enough to checkpoint a rollout and resume it (or
/// branch it) bit for bit, in this process or, serialised, in another.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledProgress<S, T> {
    /// The law's state x_c: z of (22), and χ of (29) or e of (37) with the
    /// estimate (`None` before the first step or after a reset).
    pub state: Option<S>,
    /// The time of the next sample.
    pub time: T,
    /// The τ the last step returned (zero before the first).
    pub held: Vector3<T>,
    /// Whether the last step's τ was limited.
    pub limited: bool,
    /// Whether a τ has been computed, the base of the rate limit (false
    /// before the first step and after a reset).
    pub has_previous: bool,
    /// With [`Timing::OnePeriodDelay`], the τ computed at the last sample,
    /// which the next step returns (zero before the first step and with
    /// [`Timing::Immediate`]).
    pub pending: Vector3<T>,
    /// Whether `pending` was limited.
    pub pending_limited: bool,
}

/// `x` as f64, for the error messages (f32 and f64 convert exactly).
fn as_f64<T: RealField + Copy>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

fn check_vector<T: RealField + Copy>(
    name: &'static str,
    v: &Vector3<T>,
) -> Result<(), ParameterError> {
    for i in 0..3 {
        require_finite(Field::at(name, i), as_f64(v[i]))?;
    }
    Ok(())
}

fn check_state<T: RealField + Copy, S: IntegrableState<T>>(s: &S) -> Result<(), ParameterError> {
    match s.first_non_finite() {
        None => Ok(()),
        Some((field, value)) => require_finite(field, as_f64(value)),
    }
}

impl<T, C> SampledController<C, T>
where
    T: RealField + Copy,
    C: Controller<T>,
    C::State: IntegrableState<T>,
{
    /// Wraps `controller`, starting at t = 0; its state is initialised at
    /// the first step from that step's (y, y_d), as (22), (29), (37) set it.
    /// `max_substep` (> 0, finite) bounds the RK4 step that advances x_c
    /// within one sample (1e-3 s resolves the observers of Section 5).
    ///
    /// # Errors
    ///
    /// A `max_substep` that is not finite and positive, named.
    ///
    /// # Examples
    ///
    /// FTUO-ISMC sampled at 50 Hz: the first step initialises x_c from its
    /// sample and returns τ_d there (the vessel at rest on its trajectory);
    /// the clock advances by the time that passed; a zero period is refused.
    ///
    /// ```
    /// use asv_fixed_time_core::control::{
    ///     Desired, FixedTimeGains, FixedTimeLaw, Ftuo, FtuoIsmc, InertiaModel, Measurement,
    ///     ObserverGains, ReachingGains, ReachingLaw, SampledController,
    /// };
    /// use asv_fixed_time_core::vessel::Vessel;
    /// use nalgebra::Vector3;
    ///
    /// let vessel = Vessel::cybership2();
    /// let law = FtuoIsmc::new(
    ///     FixedTimeLaw::new(FixedTimeGains::uniform(0.3, 5.0)).unwrap(),
    ///     ReachingLaw::new(ReachingGains { xi_1: 3.0, xi_2: 3.0, alpha: 0.5, beta: 2.0 }).unwrap(),
    ///     Ftuo::new(InertiaModel::of(&vessel), ObserverGains::section_5_3()).unwrap(),
    /// );
    /// let mut controller = SampledController::new(law, 1e-3).unwrap();
    /// let (eta, tau_d) = (Vector3::new(1.0, 2.0, 0.8), Vector3::new(5.0, 1.0, 0.2));
    /// let yd = Desired::of_model(&vessel, eta, Vector3::zeros(), tau_d);
    /// let y = Measurement { eta, nu: Vector3::zeros() };
    /// let tau = controller.step(0.02, &y, &yd).unwrap();
    /// assert!((tau - tau_d).amax() < 1e-12);
    /// assert_eq!(controller.time(), 0.02);
    /// assert_eq!(controller.step(0.0, &y, &yd).unwrap_err().field, "dt");
    /// ```
    pub fn new(controller: C, max_substep: T) -> Result<Self, ParameterError> {
        require_positive("max_substep", as_f64(max_substep))?;
        Ok(Self {
            controller,
            state: None,
            time: T::zero(),
            max_substep,
            held: Vector3::zeros(),
            limits: None,
            limited: false,
            has_previous: false,
            timing: Timing::Immediate,
            pending: Vector3::zeros(),
            pending_limited: false,
        })
    }

    /// The same controller with `timing` ([`Timing::Immediate`] unless set).
    /// Switched to one period of delay after steps, the τ the last step
    /// returned goes on over the next period (as a delayed loop holds its
    /// output); switched back, the pending τ is dropped.
    pub fn with_timing(mut self, timing: Timing) -> Self {
        if timing != self.timing {
            (self.pending, self.pending_limited) = match timing {
                Timing::OnePeriodDelay => (self.held, self.limited),
                _ => (Vector3::zeros(), false),
            };
        }
        self.timing = timing;
        self
    }

    /// When a computed τ is applied.
    pub fn timing(&self) -> Timing {
        self.timing
    }

    /// The same controller with actuator limits applied after the law: the
    /// returned τ is rate-limited around the previous sample's (from the
    /// second step after `new` or `reset` on, also after a `set_state`) and
    /// clamped in magnitude; while any axis is limited, ż is suspended
    /// ([`ActuatorLimits::integrated_rate`]) if `anti_windup` is set; the
    /// observers see the applied τ.
    ///
    /// # Errors
    ///
    /// As [`ActuatorLimits::validate`]: a limit that is NaN or ≤ 0.
    pub fn with_limits(mut self, limits: ActuatorLimits) -> Result<Self, ParameterError> {
        limits.validate()?;
        self.limits = Some(limits);
        Ok(self)
    }

    /// Whether the last step's τ was limited.
    pub fn was_limited(&self) -> bool {
        self.limited
    }

    /// The law.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// The time of the next sample (the sum of the dt passed so far).
    pub fn time(&self) -> T {
        self.time
    }

    /// The largest RK4 step within a sample.
    pub fn max_substep(&self) -> T {
        self.max_substep
    }

    /// The controller's state (`None` before the first step or after a reset).
    pub fn state(&self) -> Option<&C::State> {
        self.state.as_ref()
    }

    /// Sets the controller's state (a warm start, or a state restored after
    /// a restart); every entry must be finite (the error names the first
    /// that is not).
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the first non-finite entry of `state`.
    pub fn set_state(&mut self, state: C::State) -> Result<(), ParameterError> {
        check_state(&state)?;
        self.state = Some(state);
        Ok(())
    }

    /// Forgets the state and restarts the clock at `t0` (finite): the next
    /// step initialises x_c again from its (y, y_d).
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming `t0` if it is not finite.
    pub fn reset(&mut self, t0: T) -> Result<(), ParameterError> {
        require_finite("t0", as_f64(t0))?;
        self.state = None;
        self.time = t0;
        self.held = Vector3::zeros();
        self.limited = false;
        self.has_previous = false;
        self.pending = Vector3::zeros();
        self.pending_limited = false;
        Ok(())
    }

    /// Everything the next step depends on besides the law and the settings.
    pub fn progress(&self) -> SampledProgress<C::State, T> {
        SampledProgress {
            state: self.state,
            time: self.time,
            held: self.held,
            limited: self.limited,
            has_previous: self.has_previous,
            pending: self.pending,
            pending_limited: self.pending_limited,
        }
    }

    /// Resumes from a [`SampledProgress`] (of this controller or another of
    /// the same law and settings): the next step is the one that would have
    /// followed. Every number must be finite (the error names the first
    /// that is not: an entry of the state, `time`, `held[i]` or `pending[i]`).
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the first non-finite entry of the state,
    /// `time`, `held[i]` or `pending[i]`; the controller is then unchanged.
    pub fn resume(&mut self, progress: SampledProgress<C::State, T>) -> Result<(), ParameterError> {
        if let Some(s) = &progress.state {
            check_state(s)?;
        }
        require_finite("time", as_f64(progress.time))?;
        check_vector("held", &progress.held)?;
        check_vector("pending", &progress.pending)?;
        self.state = progress.state;
        self.time = progress.time;
        self.held = progress.held;
        self.limited = progress.limited;
        self.has_previous = progress.has_previous;
        self.pending = progress.pending;
        self.pending_limited = progress.pending_limited;
        Ok(())
    }

    /// The thrust returned by the last step (zero before the first).
    pub fn held_thrust(&self) -> Vector3<T> {
        self.held
    }

    /// One sample: τ from (y, y_d) and the current state, then x_c advanced
    /// over `dt` with the applied τ, y and y_d held; the applied τ (returned)
    /// is that τ with [`Timing::Immediate`], the previous sample's with
    /// [`Timing::OnePeriodDelay`]. Errors name the field: `dt` not
    /// finite and > 0, a non-finite `eta[i]`, `nu[i]`, `eta_d[i]`, `nu_d[i]`,
    /// `tau_d[i]`, `theta_d[i]` or `rotation_d[i]`, or a law whose `tau[i]` or
    /// state came out non-finite (the state is then left as it was).
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the field, as above; also `dt` if it needs
    /// more than 1e9 sub-steps or more than `T` counts exactly.
    pub fn step(
        &mut self,
        dt: T,
        y: &Measurement<T>,
        yd: &Desired<T>,
    ) -> Result<Vector3<T>, ParameterError> {
        require_positive("dt", as_f64(dt))?;
        check_vector("eta", &y.eta)?;
        check_vector("nu", &y.nu)?;
        check_vector("eta_d", &yd.eta())?;
        check_vector("nu_d", &yd.nu())?;
        check_vector("tau_d", &yd.thrust())?;
        check_vector("theta_d", &yd.theta())?;
        for (i, v) in yd.rotation().iter().enumerate() {
            require_finite(Field::at("rotation_d", i), as_f64(*v))?;
        }
        let c = &self.controller;
        let xc = match self.state {
            Some(s) => s,
            None => c.initial_state(y, yd),
        };
        let t = self.time;
        let command = c.output(t, &xc, y, yd);
        check_vector("tau", &command)?;
        let base = match self.timing {
            Timing::Immediate => &self.held,
            Timing::OnePeriodDelay => &self.pending,
        };
        let (computed, computed_limited) = match &self.limits {
            None => (command, false),
            Some(l) => l.apply_in(&command, self.has_previous.then_some((base, dt))),
        };
        // What the plant receives over [t, t + dt), which x_c integrates.
        let (tau, limited) = match self.timing {
            Timing::Immediate => (computed, computed_limited),
            Timing::OnePeriodDelay => (self.pending, self.pending_limited),
        };
        let limits = self.limits;
        let f = |t: T, x: &C::State| {
            let dx = c.derivative(t, x, y, yd, &tau);
            match &limits {
                None => dx,
                Some(l) => l.integrated_rate(c, dx, limited),
            }
        };
        let n = (as_f64(dt) / as_f64(self.max_substep)).ceil().max(1.0);
        if n > 1e9 {
            return Err(ParameterError::rule(
                "dt",
                as_f64(dt),
                "needs more than 1e9 sub-steps of max_substep",
            ));
        }
        // The count and each sub-step index must be exact in T (f32 holds
        // whole numbers exactly only up to 2^24).
        if T::from_subset(&n).to_subset() != Some(n) {
            return Err(ParameterError::rule(
                "dt",
                as_f64(dt),
                "needs more sub-steps of max_substep than this scalar counts exactly",
            ));
        }
        let h = dt / T::from_subset(&n);
        let mut x = xc;
        for k in 0..n as u64 {
            x = rk4_step(f, t + T::from_subset(&(k as f64)) * h, &x, h);
        }
        check_state(&x)?;
        self.state = Some(x);
        self.time = t + dt;
        self.held = tau;
        self.limited = limited;
        self.has_previous = true;
        if self.timing == Timing::OnePeriodDelay {
            self.pending = computed;
            self.pending_limited = computed_limited;
        }
        Ok(tau)
    }
}
