//! Fixed-step RK4 over the closed-loop state (η, ν, η_d, ν_d, x_c).

use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::control::{
    ActuatorLimits, ControllerState, Desired, EstimateKind, Measurement, SimulatedController,
    TrackingErrors,
};
use crate::disturbance::Disturbance;
use crate::error::{require_finite, require_positive, Field, ParameterError, Requirement};
use crate::geometry::{rotation, skew};
use crate::ode::{rk4_step, rk4_step_with, StageMemo};
use crate::reference::ReferenceThrust;
use crate::vessel::Vessel;

/// Dimension of the closed-loop state: η, ν, η_d, ν_d (3 each) and x_c (9).
pub const STATE_DIM: usize = 12 + ControllerState::<f64>::DIM;

/// The closed-loop state vector [η, ν, η_d, ν_d, z, observer, estimate].
pub type ClosedLoopState = SVector<f64, STATE_DIM>;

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
    pub controller: ControllerState,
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
}

fn describe_state(x: &[f64; STATE_DIM]) -> String {
    const NAMES: [&str; 7] = ["eta", "nu", "eta_d", "nu_d", "z", "observer", "estimate"];
    NAMES
        .iter()
        .enumerate()
        .map(|(k, n)| {
            format!(
                "{n} = [{:.6e}, {:.6e}, {:.6e}]",
                x[3 * k],
                x[3 * k + 1],
                x[3 * k + 2]
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// τ_d(t) and d(t) at one time.
#[derive(Debug, Clone, Copy)]
struct Forcing {
    thrust: Vector3<f64>,
    disturbance: Vector3<f64>,
}

/// The closed loop of a plant, a reference model and a controller.
pub struct ClosedLoop<'a> {
    /// The plant (6)–(7).
    pub plant: &'a Vessel,
    /// The desired-trajectory model (13)–(14).
    pub reference_model: &'a Vessel,
    /// τ_d(t).
    pub thrust: &'a dyn ReferenceThrust,
    /// d(t).
    pub disturbance: &'a dyn Disturbance,
    /// The controller.
    pub controller: &'a dyn SimulatedController,
    /// Magnitude limits on τ after the law, with conditional integration of
    /// z while limited (rate limits are for sampled loops and are ignored here).
    pub actuator: Option<&'a ActuatorLimits>,
    /// Noise and bias on what the controller measures (none: exact). Applied
    /// by [`Self::run`] only; [`Self::step`], [`Self::rhs`] and the sweeps
    /// built on them are noise-free.
    pub noise: Option<&'a super::MeasurementNoise>,
}

fn v3(x: &ClosedLoopState, offset: usize) -> Vector3<f64> {
    x.fixed_rows::<3>(offset).into_owned()
}

/// x_c, the entries 12.. of the closed-loop state.
fn controller_state_at(x: &ClosedLoopState) -> ControllerState {
    ControllerState {
        z: v3(x, 12),
        observer: v3(x, 15),
        estimate: v3(x, 18),
    }
}

impl ClosedLoop<'_> {
    /// Splits the state into measurement, desired state (with τ_d(t)) and x_c.
    pub fn unpack(&self, t: f64, x: &ClosedLoopState) -> (Measurement, Desired, ControllerState) {
        self.unpack_measured(t, x, None)
    }

    /// As [`Self::unpack`], the measurement offset by `offset` (η then ν)
    /// where one is given: what a noisy sensor hands the controller.
    pub fn unpack_measured(
        &self,
        t: f64,
        x: &ClosedLoopState,
        offset: Option<&[f64; 6]>,
    ) -> (Measurement, Desired, ControllerState) {
        let (mut y, yd, xc) = self.unpack_true(t, x);
        if let Some(o) = offset {
            y.eta += Vector3::new(o[0], o[1], o[2]);
            y.nu += Vector3::new(o[3], o[4], o[5]);
        }
        (y, yd, xc)
    }

    fn unpack_true(&self, t: f64, x: &ClosedLoopState) -> (Measurement, Desired, ControllerState) {
        self.unpack_forced(x, self.thrust.thrust(t))
    }

    /// [`Self::unpack_true`] with τ_d(t) given.
    fn unpack_forced(
        &self,
        x: &ClosedLoopState,
        thrust: Vector3<f64>,
    ) -> (Measurement, Desired, ControllerState) {
        (
            Measurement {
                eta: v3(x, 0),
                nu: v3(x, 3),
            },
            Desired::of_model(self.reference_model, v3(x, 6), v3(x, 9), thrust),
            controller_state_at(x),
        )
    }

    /// x(0) from the initial conditions; x_c(0) from the controller.
    pub fn initial_state(&self, ic: &InitialConditions) -> ClosedLoopState {
        self.initial_state_measured(ic, None)
    }

    /// As [`Self::initial_state`], x_c(0) initialised from the measurement
    /// offset by `offset` (a noisy first sample).
    pub fn initial_state_measured(
        &self,
        ic: &InitialConditions,
        offset: Option<&[f64; 6]>,
    ) -> ClosedLoopState {
        let mut x = ClosedLoopState::zeros();
        x.as_mut_slice()[0..3].copy_from_slice(&ic.eta);
        x.as_mut_slice()[3..6].copy_from_slice(&ic.nu);
        x.as_mut_slice()[6..9].copy_from_slice(&ic.eta_d);
        x.as_mut_slice()[9..12].copy_from_slice(&ic.nu_d);
        let (y, yd, _) = self.unpack_measured(0.0, &x, offset);
        let xc = self.controller.initial_packed(&y, &yd);
        x.as_mut_slice()[12..].copy_from_slice(&xc.to_array());
        x
    }

    /// The closed-loop right-hand side ẋ = f(t, x) of (6)–(7), (13)–(14) and the
    /// controller's state, with the thrust τ it applied.
    pub fn rhs(&self, t: f64, x: &ClosedLoopState) -> (ClosedLoopState, Vector3<f64>) {
        self.rhs_measured(t, x, None)
    }

    /// As [`Self::rhs`], the controller seeing the measurement offset by
    /// `offset` (the plant and the reference are integrated on the true state).
    pub fn rhs_measured(
        &self,
        t: f64,
        x: &ClosedLoopState,
        offset: Option<&[f64; 6]>,
    ) -> (ClosedLoopState, Vector3<f64>) {
        self.rhs_forced(t, x, offset, &self.forcing(t))
    }

    /// τ_d(t) and d(t): what the right-hand side needs of t.
    fn forcing(&self, t: f64) -> Forcing {
        Forcing {
            thrust: self.thrust.thrust(t),
            disturbance: self.disturbance.value(t),
        }
    }

    /// One RK4 step's right-hand side with τ_d and d evaluated once per
    /// distinct stage time ([`StageMemo`]): stages 2 and 3 share t + h/2, so
    /// a step evaluates them three times, not four (the same numbers either
    /// way).
    fn rk4_rhs<'s>(
        &'s self,
        offset: Option<&'s [f64; 6]>,
    ) -> impl Fn(f64, &ClosedLoopState) -> (ClosedLoopState, Vector3<f64>) + 's {
        let forcing = StageMemo::new(|t| self.forcing(t));
        move |t, x| self.rhs_forced(t, x, offset, &forcing.at(t))
    }

    /// [`Self::rhs_measured`] with τ_d(t) and d(t) given.
    fn rhs_forced(
        &self,
        t: f64,
        x: &ClosedLoopState,
        offset: Option<&[f64; 6]>,
        forcing: &Forcing,
    ) -> (ClosedLoopState, Vector3<f64>) {
        let (y_true, yd, xc) = self.unpack_forced(x, forcing.thrust);
        let mut y = y_true;
        if let Some(o) = offset {
            y.eta += Vector3::new(o[0], o[1], o[2]);
            y.nu += Vector3::new(o[3], o[4], o[5]);
        }
        // τ and ẋ_c in one fused call, the actuator between output and state.
        let mut limited = false;
        let actuator = self.actuator;
        let (tau, mut xc_dot) = self
            .controller
            .evaluate_packed(t, &xc, &y, &yd, &mut |command| match actuator {
                None => command,
                Some(l) => {
                    let (tau, hit) = l.apply(&command, None);
                    limited = hit;
                    tau
                }
            });
        let d = forcing.disturbance;
        let (eta_dot, nu_dot) = self.plant.plant_rhs(&y_true.eta, &y_true.nu, &tau, &d);
        // The reference model (13)–(14) with the desired state's R(φ_d).
        let (eta_d_dot, nu_d_dot) = self.reference_model.plant_rhs_rotated(
            yd.rotation(),
            &yd.nu(),
            &yd.thrust(),
            &Vector3::zeros(),
        );
        if limited && actuator.is_some_and(|l| l.anti_windup) {
            xc_dot.z = Vector3::zeros();
        }
        let xc_dot = xc_dot.to_array();
        let mut dx = ClosedLoopState::zeros();
        let out = dx.as_mut_slice();
        out[0..3].copy_from_slice(eta_dot.as_slice());
        out[3..6].copy_from_slice(nu_dot.as_slice());
        out[6..9].copy_from_slice(eta_d_dot.as_slice());
        out[9..12].copy_from_slice(nu_d_dot.as_slice());
        out[12..].copy_from_slice(&xc_dot);
        (dx, tau)
    }

    /// One RK4 step of the closed loop, every law evaluated in every stage.
    pub fn step(&self, t: f64, x: &ClosedLoopState, h: f64) -> ClosedLoopState {
        let f = self.rk4_rhs(None);
        rk4_step(|t, x| f(t, x).0, t, x, h)
    }

    /// The recorded quantities at (t, x): errors (20), s (22), ṡ, τ, d and Φ (36).
    pub fn sample(&self, t: f64, x: &ClosedLoopState) -> Sample {
        self.sample_measured(t, x, None)
    }

    /// As [`Self::sample`], with τ from the measurement offset by `offset`;
    /// the recorded state, errors and disturbances are the true ones.
    pub fn sample_measured(
        &self,
        t: f64,
        x: &ClosedLoopState,
        offset: Option<&[f64; 6]>,
    ) -> Sample {
        let (y, yd, xc) = self.unpack(t, x);
        let (dx, tau) = self.rhs_measured(t, x, offset);
        let e = TrackingErrors::new(&y, &yd);
        // σ̇_e = R S(r) ν + R ν̇ − R_d S(r_d) ν_d − R_d ν̇_d, ż = u_n: ṡ = σ̇_e + ż.
        let r = rotation(y.eta[2]);
        let rd = rotation(yd.eta()[2]);
        let sigma_e_dot = r * (skew(y.nu[2]) * y.nu + v3(&dx, 3))
            - rd * (skew(yd.nu()[2]) * yd.nu() + v3(&dx, 9));
        let d = self.disturbance.value(t);
        let m_inv = self.plant.mass_matrix_inverse();
        let force = self.plant.hydrodynamic_force(&y.nu);
        let lumped = -(r * (m_inv * force)) + d;
        let d_rate = self.disturbance.rate(t);
        let lumped_rate = -(r * skew(y.nu[2]) * (m_inv * force))
            - r * (m_inv * (self.plant.hydrodynamic_force_jacobian(&y.nu) * v3(&dx, 3)))
            + d_rate;
        Sample {
            t,
            eta: y.eta,
            nu: y.nu,
            eta_d: yd.eta(),
            nu_d: yd.nu(),
            eta_e: e.eta_e,
            sigma_e: e.sigma_e,
            s: e.sigma_e + xc.z,
            s_dot: sigma_e_dot + v3(&dx, 12),
            tau,
            disturbance: d,
            lumped_disturbance: lumped,
            lumped_disturbance_rate: lumped_rate,
            disturbance_rate: d_rate,
            controller: xc,
        }
    }

    fn check(&self, t: f64, x: &ClosedLoopState, bound: f64) -> Result<(), SimulationError> {
        let reason = if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            Some(format!("state component {i} is not finite"))
        } else {
            x.iter().position(|v| v.abs() > bound).map(|i| {
                format!(
                    "state component {i} = {:e} exceeds the divergence bound {bound:e}",
                    x[i]
                )
            })
        };
        match reason {
            None => Ok(()),
            Some(reason) => {
                let mut state = [0.0; STATE_DIM];
                state.copy_from_slice(x.as_slice());
                Err(SimulationError::Diverged {
                    time: t,
                    reason,
                    state: Box::new(state),
                })
            }
        }
    }

    /// Runs from `ic` over `config`, recording every `record_interval`.
    /// The trace buffer is allocated once; a step allocates nothing.
    pub fn run(
        &self,
        ic: &InitialConditions,
        config: &SimConfig,
    ) -> Result<Trace, SimulationError> {
        ic.validate()?;
        let (steps, stride) = config.steps()?;
        if let Some(a) = self.actuator {
            a.validate()?;
        }
        if let Some(n) = self.noise {
            n.validate()?;
        }
        let mut samples = Vec::with_capacity(steps / stride + 1);
        let mut step_tau = Vec::with_capacity(steps);
        // One measurement offset per step, held over its RK4 stages; the
        // offset of step k is drawn before the sample at t_k, which records
        // the τ of that step.
        let mut stream = self.noise.map(|n| n.stream());
        let mut offset = stream.as_mut().map(|s| s.next_offset());
        let mut x = self.initial_state_measured(ic, offset.as_ref());
        self.check(0.0, &x, config.divergence_bound)?;
        samples.push(self.sample_measured(0.0, &x, offset.as_ref()));
        let h = config.step;
        for k in 0..steps {
            let t = k as f64 * h;
            // Classical RK4, its first stage kept for the applied τ.
            let (next, tau) = rk4_step_with(self.rk4_rhs(offset.as_ref()), t, &x, h);
            step_tau.push([tau[0], tau[1], tau[2]]);
            x = next;
            offset = stream.as_mut().map(|s| s.next_offset());
            let t_next = (k + 1) as f64 * config.step;
            self.check(t_next, &x, config.divergence_bound)?;
            if (k + 1) % stride == 0 {
                samples.push(self.sample_measured(t_next, &x, offset.as_ref()));
            }
        }
        Ok(Trace {
            controller: self.controller.name(),
            estimate_kind: self.controller.estimate_kind(),
            config: *config,
            samples,
            step_tau,
        })
    }
}
