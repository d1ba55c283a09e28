//! The desired trajectory of eqs. (13)–(14): the same vessel model with no
//! disturbance, driven by a desired thrust τ_d(t).

use nalgebra::{Matrix3, RealField, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{require_finite, require_positive, ParameterError};
use crate::geometry::rotation;
use crate::ode::rk4_step;
use crate::scalar::math;
use crate::transform::theta_rotated;
use crate::vessel::Vessel;
// f64 has no ceil without std: it comes from nalgebra's ComplexField. ceil
// is exact, so its source changes no bit; where std is in the build, std's
// inherent method takes precedence and the import goes unused.
#[allow(unused_imports)]
use nalgebra::ComplexField;

/// What the desired trajectory (13)–(14) lets a law know at one instant: the
/// desired state (η_d, ν_d), the thrust τ_d driving it, and Θ_d(η_d, σ_d) of
/// (19), so that σ̇_d = R(φ_d)M⁻¹τ_d + Θ_d. A law reads the reference
/// model's dynamics only through Θ_d: the model lives in one place, the
/// [`ReferenceModel`] (or the simulator) that produced this.
///
/// R(φ_d) is held by construction: it is computed from η_d when the value is
/// built, and the fields are read through accessors, so it is always
/// `rotation(eta()[2])`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Desired<T = f64> {
    eta: Vector3<T>,
    nu: Vector3<T>,
    thrust: Vector3<T>,
    theta: Vector3<T>,
    rotation: Matrix3<T>,
}

impl<T: RealField + Copy> Desired<T> {
    /// The desired state of `model` at (η_d, ν_d) under τ_d, with its Θ_d.
    pub fn of_model(model: &Vessel, eta: Vector3<T>, nu: Vector3<T>, thrust: Vector3<T>) -> Self {
        let r = rotation(eta[2]);
        let sigma = r * nu;
        Self {
            eta,
            nu,
            thrust,
            theta: theta_rotated(model, &r, &sigma),
            rotation: r,
        }
    }

    /// The desired state from its parts, with a Θ_d of (19) the caller
    /// computed (another reference model's); R(φ_d) is computed here.
    pub fn from_parts(
        eta: Vector3<T>,
        nu: Vector3<T>,
        thrust: Vector3<T>,
        theta: Vector3<T>,
    ) -> Self {
        Self {
            eta,
            nu,
            thrust,
            theta,
            rotation: rotation(eta[2]),
        }
    }

    /// The same desired state in the scalar `U` (f64 → f32 for a
    /// microcontroller): η_d, ν_d, τ_d and Θ_d converted, R(φ_d) computed
    /// again in `U` from the converted φ_d.
    pub fn cast<U>(&self) -> Desired<U>
    where
        U: RealField + Copy + simba::scalar::SupersetOf<T>,
    {
        Desired::from_parts(
            self.eta.cast::<U>(),
            self.nu.cast::<U>(),
            self.thrust.cast::<U>(),
            self.theta.cast::<U>(),
        )
    }

    /// η_d.
    pub fn eta(&self) -> Vector3<T> {
        self.eta
    }

    /// ν_d.
    pub fn nu(&self) -> Vector3<T> {
        self.nu
    }

    /// τ_d(t).
    pub fn thrust(&self) -> Vector3<T> {
        self.thrust
    }

    /// Θ_d = Θ(η_d, σ_d) of (17)/(19) with the reference model, σ_d = R(φ_d)ν_d.
    pub fn theta(&self) -> Vector3<T> {
        self.theta
    }

    /// R(φ_d) of (8), as evaluated for Θ_d: handed over so that a law need
    /// not evaluate it again.
    pub fn rotation(&self) -> &Matrix3<T> {
        &self.rotation
    }
}

/// A desired thrust τ_d(t) driving the reference model (13)–(14): a pure
/// function of t, shareable between threads (Sync) so that runs and sweeps
/// can go in parallel.
pub trait ReferenceThrust: Sync {
    /// τ_d at time `t`.
    fn thrust(&self, t: f64) -> Vector3<f64>;
}

/// τ_d(t) = [surge, sway cos²(ωt), yaw sin²(ωt)], the form of Section 5;
/// the paper's values are [`PeriodicThrust::paper`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
// C layout: the C ABI (bindings/c) passes this struct as it is.
#[repr(C)]
pub struct PeriodicThrust {
    /// Constant surge force (N).
    pub surge: f64,
    /// Amplitude of the sway force × cos²(ωt) (N).
    pub sway: f64,
    /// Amplitude of the yaw moment × sin²(ωt) (N m).
    pub yaw: f64,
    /// ω (rad/s).
    pub angular_frequency: f64,
}

impl PeriodicThrust {
    /// τ_d(t) = [5, 2cos²(0.1πt), sin²(0.1πt)] of Section 5.
    pub const fn paper() -> Self {
        Self {
            surge: 5.0,
            sway: 2.0,
            yaw: 1.0,
            angular_frequency: 0.1 * core::f64::consts::PI,
        }
    }

    /// Checks every field is finite.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the first non-finite field.
    pub fn validate(&self) -> Result<(), ParameterError> {
        require_finite("surge", self.surge)?;
        require_finite("sway", self.sway)?;
        require_finite("yaw", self.yaw)?;
        require_finite("angular_frequency", self.angular_frequency)
    }
}

impl Default for PeriodicThrust {
    fn default() -> Self {
        Self::paper()
    }
}

impl ReferenceThrust for PeriodicThrust {
    fn thrust(&self, t: f64) -> Vector3<f64> {
        let (s, c) = math::sin_cos(self.angular_frequency * t);
        Vector3::new(self.surge, self.sway * c * c, self.yaw * s * s)
    }
}

impl<F: Fn(f64) -> Vector3<f64> + Sync> ReferenceThrust for F {
    fn thrust(&self, t: f64) -> Vector3<f64> {
        self(t)
    }
}

/// The desired trajectory (13)–(14) for a user's control loop: the reference
/// model M, C, D driven by τ_d(t) with no disturbance, integrated by
/// classical RK4 in sub-steps of at most `max_step`, handing each law the
/// [`Desired`] of the current instant. The simulator integrates the same
/// equations inside its own state; this is the same model for code that
/// owns its loop (no allocation, no_std).
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceModel<R: ReferenceThrust> {
    model: Vessel,
    thrust: R,
    time: f64,
    eta: Vector3<f64>,
    nu: Vector3<f64>,
    max_step: f64,
}

/// Where a [`ReferenceModel`] starts and how it integrates, by name.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceModelSpec<R: ReferenceThrust> {
    /// The reference model M, C, D of (13)–(14) (the law's model, not the plant).
    pub model: Vessel,
    /// τ_d(t).
    pub thrust: R,
    /// The start time t₀ (finite).
    pub t0: f64,
    /// η_d(t₀) (finite).
    pub eta_d: Vector3<f64>,
    /// ν_d(t₀) (finite).
    pub nu_d: Vector3<f64>,
    /// The largest RK4 sub-step (> 0; 1e-3 s in Section 5).
    pub max_step: f64,
}

impl<R: ReferenceThrust> ReferenceModel<R> {
    /// A reference model starting at (η_d(t₀), ν_d(t₀)) at time `t0`;
    /// `max_step` > 0 bounds the RK4 sub-step. Errors name the field.
    ///
    /// # Errors
    ///
    /// A non-finite t₀, τ_d(t₀), η_d(t₀) or ν_d(t₀), or a `max_step` that is
    /// not finite and positive, named.
    ///
    /// # Examples
    ///
    /// From rest under a constant surge thrust of 5 N, (13)–(14) start as
    /// u̇_d = τ_d,1/m₁₁ with m₁₁ = m − X_u̇ = 25.8 kg of (10):
    ///
    /// ```
    /// use asv_fixed_time_core::reference::{PeriodicThrust, ReferenceModel, ReferenceModelSpec};
    /// use asv_fixed_time_core::vessel::Vessel;
    /// use nalgebra::Vector3;
    ///
    /// let thrust = PeriodicThrust { surge: 5.0, sway: 0.0, yaw: 0.0, angular_frequency: 0.0 };
    /// let spec = ReferenceModelSpec {
    ///     model: Vessel::cybership2(),
    ///     thrust,
    ///     t0: 0.0,
    ///     eta_d: Vector3::zeros(),
    ///     nu_d: Vector3::zeros(),
    ///     max_step: 1e-3,
    /// };
    /// let mut reference = ReferenceModel::new(spec.clone()).unwrap();
    /// let desired = reference.advance(0.01).unwrap();
    /// let expected = 5.0 / 25.8 * 0.01;
    /// assert!((desired.nu()[0] - expected).abs() < 1e-2 * expected);
    /// assert_eq!(reference.time(), 0.01);
    /// let bad = ReferenceModelSpec { t0: f64::NAN, ..spec };
    /// assert_eq!(ReferenceModel::new(bad).unwrap_err().field, "t0");
    /// ```
    pub fn new(spec: ReferenceModelSpec<R>) -> Result<Self, ParameterError> {
        let ReferenceModelSpec {
            model,
            thrust,
            t0,
            eta_d,
            nu_d,
            max_step,
        } = spec;
        require_finite("t0", t0)?;
        require_positive("max_step", max_step)?;
        let tau_d = thrust.thrust(t0);
        for i in 0..3 {
            require_finite(crate::error::Field::at("tau_d", i), tau_d[i])?;
        }
        for i in 0..3 {
            require_finite(crate::error::Field::at("eta_d", i), eta_d[i])?;
            require_finite(crate::error::Field::at("nu_d", i), nu_d[i])?;
        }
        Ok(Self {
            model,
            thrust,
            time: t0,
            eta: eta_d,
            nu: nu_d,
            max_step,
        })
    }

    /// The time of the current state.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// What (19) lets a law know now.
    pub fn desired(&self) -> Desired<f64> {
        Desired::of_model(
            &self.model,
            self.eta,
            self.nu,
            self.thrust.thrust(self.time),
        )
    }

    /// Advances by `dt` > 0 (finite) in ⌈dt/max_step⌉ equal RK4 sub-steps and
    /// returns the new [`Desired`]. A non-finite state after the step is an
    /// error naming the time; the model is then left unchanged.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming `dt` if it is not finite and positive, needs
    /// more than 1e9 sub-steps, or leaves the state non-finite.
    pub fn advance(&mut self, dt: f64) -> Result<Desired<f64>, ParameterError> {
        require_positive("dt", dt)?;
        let n = (dt / self.max_step).ceil().max(1.0);
        if n > 1e9 {
            return Err(ParameterError::rule(
                "dt",
                dt,
                "needs more than 1e9 sub-steps of max_step",
            ));
        }
        let h = dt / n;
        let f = |t: f64, x: &nalgebra::SVector<f64, 6>| {
            let eta = x.fixed_rows::<3>(0).into_owned();
            let nu = x.fixed_rows::<3>(3).into_owned();
            let (eta_dot, nu_dot) =
                self.model
                    .plant_rhs(&eta, &nu, &self.thrust.thrust(t), &Vector3::zeros());
            let mut dx = nalgebra::SVector::<f64, 6>::zeros();
            dx.fixed_rows_mut::<3>(0).copy_from(&eta_dot);
            dx.fixed_rows_mut::<3>(3).copy_from(&nu_dot);
            dx
        };
        let mut x = nalgebra::SVector::<f64, 6>::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&self.eta);
        x.fixed_rows_mut::<3>(3).copy_from(&self.nu);
        let mut t = self.time;
        for _ in 0..n as u64 {
            x = rk4_step(f, t, &x, h);
            t += h;
        }
        if !x.iter().all(|v| v.is_finite()) {
            return Err(ParameterError::rule(
                "dt",
                dt,
                "the reference state became non-finite within this advance",
            ));
        }
        self.time += dt;
        self.eta = x.fixed_rows::<3>(0).into_owned();
        self.nu = x.fixed_rows::<3>(3).into_owned();
        Ok(self.desired())
    }
}
