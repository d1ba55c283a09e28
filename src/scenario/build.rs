//! A scenario's parts built and validated: the model, the plant, the law
//! (from the model only), the disturbance and τ_d.

use crate::control::{
    ActuatorLimits, FixedTimeLaw, Ftdo, FtdoIsmc, Ftuo, FtuoIsmc, InertiaModel, Ismc, ObserverLaw,
    ReachingLaw, SimulatedController,
};
use crate::disturbance::Disturbance;
use crate::error::ParameterError;
use crate::reference::PeriodicThrust;
use crate::sim::{ClosedLoop, MeasurementNoise};
use crate::vessel::Vessel;

use super::*;

impl Scenario {
    /// Builds plant, controller, disturbance and reference thrust.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] for a value outside its domain, its field in its table
    /// (`vessel`, `plant`, `fixed_time`, `reaching`, `observer`, `uniform_observer`,
    /// `initial`, `reference`, `sim`, `noise`, `actuator` or `disturbance`); also a
    /// finite `actuator.rate[i]`, which only sampled loops apply.
    pub fn build(&self) -> Result<ScenarioParts, ParameterError> {
        let model = Vessel::new(self.vessel).map_err(|e| prefix("vessel", e))?;
        let plant = match &self.plant {
            None => model,
            Some(spec) => {
                let in_plant = |e: ParameterError| {
                    if e.field.table.is_some() {
                        e
                    } else {
                        prefix("plant", e)
                    }
                };
                Vessel::new(spec.apply(&self.vessel).map_err(in_plant)?).map_err(in_plant)?
            }
        };
        let fixed_time = FixedTimeLaw::new(self.fixed_time).map_err(|e| prefix("fixed_time", e))?;
        let reaching = ReachingLaw::new(self.reaching).map_err(|e| prefix("reaching", e))?;
        // The observer's gains name their table: `observer` for (29)/(37),
        // `uniform_observer` for the uniform observer.
        let table = |o: &ObserverLaw| match o {
            ObserverLaw::Paper(_) => "observer",
            ObserverLaw::Uniform(_) => "uniform_observer",
        };
        let controller: Box<dyn SimulatedController> = match self.law {
            LawSpec::Ismc => Box::new(Ismc::new(model, fixed_time, reaching)),
            LawSpec::FtdoIsmc(o) => {
                let ftdo = Ftdo::with_law(o).map_err(|e| prefix(table(&o), e))?;
                Box::new(FtdoIsmc::new(Ismc::new(model, fixed_time, reaching), ftdo))
            }
            LawSpec::FtuoIsmc(o) => {
                let ftuo = Ftuo::with_law(InertiaModel::of(&model), o)
                    .map_err(|e| prefix(table(&o), e))?;
                Box::new(FtuoIsmc::new(fixed_time, reaching, ftuo))
            }
        };
        self.initial.validate().map_err(|e| prefix("initial", e))?;
        self.reference
            .validate()
            .map_err(|e| prefix("reference", e))?;
        self.sim.steps().map_err(|e| prefix("sim", e))?;
        if let Some(n) = &self.noise {
            n.validate().map_err(|e| prefix("noise", e))?;
        }
        if let Some(a) = &self.actuator {
            a.validate().map_err(|e| prefix("actuator", e))?;
            if let Some(i) = a.rate.iter().position(|r| r.is_finite()) {
                return Err(ParameterError::rule(
                    crate::error::Field::at("rate", i).in_table("actuator"),
                    a.rate[i],
                    "rate limits apply to sampled loops (SampledController::with_limits); the simulator integrates in continuous time and models magnitude limits only",
                ));
            }
        }
        Ok(ScenarioParts {
            actuator: self.actuator,
            noise: self.noise,
            plant,
            model,
            controller,
            disturbance: self.disturbance.build()?,
            thrust: self.reference,
        })
    }
}

/// The parts of a scenario, ready to simulate.
pub struct ScenarioParts {
    /// The plant the simulator integrates.
    pub plant: Vessel,
    /// The nominal model: the laws' knowledge and the reference model (13)–(14).
    pub model: Vessel,
    /// Actuator limits, if any.
    pub actuator: Option<ActuatorLimits>,
    /// Measurement noise, if any.
    pub noise: Option<MeasurementNoise>,
    /// The law.
    pub controller: Box<dyn SimulatedController>,
    /// d(t).
    pub disturbance: Box<dyn Disturbance>,
    /// τ_d(t).
    pub thrust: PeriodicThrust,
}

impl ScenarioParts {
    /// The closed loop of these parts.
    pub fn closed_loop(&self) -> ClosedLoop<'_> {
        ClosedLoop {
            plant: &self.plant,
            reference_model: &self.model,
            thrust: &self.thrust,
            disturbance: self.disturbance.as_ref(),
            controller: self.controller.as_ref(),
            actuator: self.actuator.as_ref(),
            noise: self.noise.as_ref(),
        }
    }
}
