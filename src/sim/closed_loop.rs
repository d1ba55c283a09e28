//! Fixed-step RK4 over the closed-loop state (η, ν, η_d, ν_d, x_c).

use nalgebra::{SVector, Vector3};

use crate::control::{
    ActuatorLimits, Desired, Measurement, PackedState, SimulatedController, TrackingErrors,
};
use crate::disturbance::Disturbance;
use crate::geometry::{rotation, skew};
use crate::ode::{rk4_step, rk4_step_with, StageMemo};
use crate::reference::ReferenceThrust;
use crate::vessel::Vessel;

use super::noise::Sensor;
use super::records::{InitialConditions, Sample, SimConfig, SimulationError, Trace};
use super::state::{ClosedLoopState, STATE_DIM};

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
    /// Noise and bias on what the controller measures (none: exact), drawn
    /// by [`Self::run`] once per step as a [`Sensor`]; [`Self::rhs`],
    /// [`Self::sample`] and [`Self::initial_state`] read the sensor they are
    /// given, [`Self::step`] and the sweeps built on it the exact one.
    pub noise: Option<&'a super::MeasurementNoise>,
}

impl ClosedLoop<'_> {
    /// Splits the state into what the controller reads through `sensor`,
    /// the desired state (with τ_d(t) and Θ_d of (19)) and x_c.
    pub fn unpack(
        &self,
        t: f64,
        x: &ClosedLoopState,
        sensor: &Sensor,
    ) -> (Measurement, Desired, PackedState) {
        let (y, yd, xc) = self.unpack_forced(x, self.thrust.thrust(t));
        (sensor.read(&y), yd, xc)
    }

    /// The true state split, with τ_d(t) given.
    fn unpack_forced(
        &self,
        x: &ClosedLoopState,
        thrust: Vector3<f64>,
    ) -> (Measurement, Desired, PackedState) {
        (
            x.plant(),
            Desired::of_model(self.reference_model, x.eta_d(), x.nu_d(), thrust),
            x.controller(),
        )
    }

    /// The tracking errors (15), (20) of the true state `x` (no noise): η_e
    /// and σ_e need η, ν, η_d and ν_d only, so the desired state is built
    /// without τ_d and Θ_d of (19), which they do not read.
    pub fn tracking_errors(&self, x: &ClosedLoopState) -> TrackingErrors {
        let yd = Desired::from_parts(x.eta_d(), x.nu_d(), Vector3::zeros(), Vector3::zeros());
        TrackingErrors::new(&x.plant(), &yd)
    }

    /// x(0) from the initial conditions; x_c(0) from the controller, from
    /// what it reads through `sensor` (a noisy first sample where offset).
    pub fn initial_state(&self, ic: &InitialConditions, sensor: &Sensor) -> ClosedLoopState {
        let plant = Measurement {
            eta: ic.eta.into(),
            nu: ic.nu.into(),
        };
        let x = ClosedLoopState::new(
            &plant,
            &ic.eta_d.into(),
            &ic.nu_d.into(),
            &PackedState::default(),
        );
        let (y, yd, _) = self.unpack(0.0, &x, sensor);
        x.with_controller(&self.controller.initial_packed(&y, &yd))
    }

    /// The closed-loop right-hand side ẋ = f(t, x) of (6)–(7), (13)–(14) and
    /// the controller's state, with the thrust τ it applied: the controller
    /// reads the plant through `sensor`, the plant and the reference are
    /// integrated on the true state.
    pub fn rhs(
        &self,
        t: f64,
        x: &ClosedLoopState,
        sensor: &Sensor,
    ) -> (ClosedLoopState, Vector3<f64>) {
        self.rhs_forced(t, x, sensor, &self.forcing(t))
    }

    /// The right-hand side on the flat state vector, the controller reading
    /// the true state: what the adaptive integrator integrates.
    pub fn vector_field(
        &self,
    ) -> impl Fn(f64, &SVector<f64, STATE_DIM>) -> SVector<f64, STATE_DIM> + '_ {
        move |t, v| {
            let (dx, _) = self.rhs(t, &ClosedLoopState::from_vector(*v), &Sensor::Exact);
            *dx.vector()
        }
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
        sensor: &'s Sensor,
    ) -> impl Fn(f64, &ClosedLoopState) -> (ClosedLoopState, Vector3<f64>) + 's {
        let forcing = StageMemo::new(|t| self.forcing(t));
        move |t, x| self.rhs_forced(t, x, sensor, &forcing.at(t))
    }

    /// [`Self::rhs`] with τ_d(t) and d(t) given.
    fn rhs_forced(
        &self,
        t: f64,
        x: &ClosedLoopState,
        sensor: &Sensor,
        forcing: &Forcing,
    ) -> (ClosedLoopState, Vector3<f64>) {
        let (y_true, yd, xc) = self.unpack_forced(x, forcing.thrust);
        let y = sensor.read(&y_true);
        // τ and ẋ_c in one fused call, the actuator between output and state.
        let mut limited = false;
        let actuator = self.actuator;
        let (tau, xc_dot) = self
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
        let xc_dot = match actuator {
            None => xc_dot,
            Some(l) => l.integrated_rate(self.controller, xc_dot, limited),
        };
        let dx = ClosedLoopState::new(
            &Measurement {
                eta: eta_dot,
                nu: nu_dot,
            },
            &eta_d_dot,
            &nu_d_dot,
            &xc_dot,
        );
        (dx, tau)
    }

    /// One RK4 step of the closed loop, every law evaluated in every stage,
    /// the controller reading the true state ([`Sensor::Exact`]).
    pub fn step(&self, t: f64, x: &ClosedLoopState, h: f64) -> ClosedLoopState {
        let f = self.rk4_rhs(&Sensor::Exact);
        rk4_step(|t, x| f(t, x).0, t, x, h)
    }

    /// The recorded quantities at (t, x): errors (20), s (22), ṡ, τ, d and
    /// Φ (36); τ from what the controller reads through `sensor`, the
    /// recorded state, errors and disturbances the true ones.
    pub fn sample(&self, t: f64, x: &ClosedLoopState, sensor: &Sensor) -> Sample {
        let (y, yd, xc) = self.unpack(t, x, &Sensor::Exact);
        let (dx, tau) = self.rhs(t, x, sensor);
        let e = TrackingErrors::new(&y, &yd);
        // σ̇_e = R S(r) ν + R ν̇ − R_d S(r_d) ν_d − R_d ν̇_d, ż = u_n: ṡ = σ̇_e + ż.
        let r = rotation(y.eta[2]);
        let rd = rotation(yd.eta()[2]);
        let sigma_e_dot =
            r * (skew(y.nu[2]) * y.nu + dx.nu()) - rd * (skew(yd.nu()[2]) * yd.nu() + dx.nu_d());
        let d = self.disturbance.value(t);
        let m_inv = self.plant.mass_matrix_inverse();
        let force = self.plant.hydrodynamic_force(&y.nu);
        let lumped = -(r * (m_inv * force)) + d;
        let d_rate = self.disturbance.rate(t);
        let lumped_rate = -(r * skew(y.nu[2]) * (m_inv * force))
            - r * (m_inv * (self.plant.hydrodynamic_force_jacobian(&y.nu) * dx.nu()))
            + d_rate;
        Sample {
            t,
            eta: y.eta,
            nu: y.nu,
            eta_d: yd.eta(),
            nu_d: yd.nu(),
            eta_e: e.eta_e,
            sigma_e: e.sigma_e,
            s: e.sigma_e + xc.z(),
            s_dot: sigma_e_dot + dx.controller().z(),
            tau,
            disturbance: d,
            lumped_disturbance: lumped,
            lumped_disturbance_rate: lumped_rate,
            disturbance_rate: d_rate,
            controller: xc,
        }
    }

    fn check(&self, t: f64, x: &ClosedLoopState, bound: f64) -> Result<(), SimulationError> {
        let v = x.vector();
        let reason = if let Some(i) = v.iter().position(|v| !v.is_finite()) {
            Some(format!("state component {i} is not finite"))
        } else {
            v.iter().position(|v| v.abs() > bound).map(|i| {
                format!(
                    "state component {i} = {:e} exceeds the divergence bound {bound:e}",
                    v[i]
                )
            })
        };
        match reason {
            None => Ok(()),
            Some(reason) => Err(SimulationError::Diverged {
                time: t,
                reason,
                state: Box::new(x.to_array()),
            }),
        }
    }

    /// Runs from `ic` over `config`, recording every `record_interval`.
    /// The trace buffer is allocated once; a step allocates nothing.
    ///
    /// # Errors
    ///
    /// [`SimulationError::Parameter`] as [`InitialConditions::validate`],
    /// [`SimConfig::steps`], [`ActuatorLimits::validate`] or
    /// [`MeasurementNoise::validate`](super::MeasurementNoise::validate);
    /// [`SimulationError::Diverged`] with the time and state once a state
    /// component is non-finite or past the divergence bound.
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
        let mut next = || stream.as_mut().map_or(Sensor::Exact, |s| s.next_reading());
        let mut sensor = next();
        let mut x = self.initial_state(ic, &sensor);
        self.check(0.0, &x, config.divergence_bound)?;
        samples.push(self.sample(0.0, &x, &sensor));
        let h = config.step;
        for k in 0..steps {
            let t = k as f64 * h;
            // Classical RK4, its first stage kept for the applied τ.
            let (after, tau) = rk4_step_with(self.rk4_rhs(&sensor), t, &x, h);
            step_tau.push([tau[0], tau[1], tau[2]]);
            x = after;
            sensor = next();
            let t_next = (k + 1) as f64 * config.step;
            self.check(t_next, &x, config.divergence_bound)?;
            if (k + 1) % stride == 0 {
                samples.push(self.sample(t_next, &x, &sensor));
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
