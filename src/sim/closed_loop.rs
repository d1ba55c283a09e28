//! Fixed-step RK4 over the closed-loop state (η, ν, η_d, ν_d, x_c).

use nalgebra::{SVector, Vector3};

use crate::control::{
    ActuatorLimits, ControllerState, Desired, Measurement, SimulatedController, TrackingErrors,
};
use crate::disturbance::Disturbance;
use crate::geometry::{rotation, skew};
use crate::ode::{rk4_step, rk4_step_with, StageMemo};
use crate::reference::ReferenceThrust;
use crate::vessel::Vessel;

use super::records::{InitialConditions, Sample, SimConfig, SimulationError, Trace, STATE_DIM};

/// The closed-loop state vector [η, ν, η_d, ν_d, z, observer, estimate].
pub type ClosedLoopState = SVector<f64, STATE_DIM>;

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

    /// The tracking errors (15), (20) of the true state `x` (no noise): η_e
    /// and σ_e need η, ν, η_d and ν_d only, so the desired state is built
    /// without τ_d and Θ_d of (19), which they do not read.
    pub fn tracking_errors(&self, x: &ClosedLoopState) -> TrackingErrors {
        let y = Measurement {
            eta: v3(x, 0),
            nu: v3(x, 3),
        };
        let yd = Desired::from_parts(v3(x, 6), v3(x, 9), Vector3::zeros(), Vector3::zeros());
        TrackingErrors::new(&y, &yd)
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
