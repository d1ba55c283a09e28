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
    pub fn build(&self) -> Result<Built, ParameterError> {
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
        let observer = || {
            self.observer.ok_or_else(|| {
                ParameterError::rule(
                    "observer",
                    f64::NAN,
                    "the law (ftdo-ismc, ftuo-ismc) needs an [observer] table",
                )
            })
        };
        let uniform = || {
            let g = self.uniform_observer.ok_or_else(|| {
                ParameterError::rule(
                    "uniform_observer",
                    f64::NAN,
                    "the law (ftdo-ismc-uniform, ftuo-ismc-uniform) needs a [uniform_observer] table",
                )
            })?;
            Ok::<_, ParameterError>(ObserverLaw::Uniform(g))
        };
        let (wants_paper, wants_uniform) = match self.law {
            Law::Ismc => (false, false),
            Law::FtdoIsmc | Law::FtuoIsmc => (true, false),
            Law::FtdoIsmcUniform | Law::FtuoIsmcUniform => (false, true),
        };
        for (table, present, wanted) in [
            ("observer", self.observer.is_some(), wants_paper),
            (
                "uniform_observer",
                self.uniform_observer.is_some(),
                wants_uniform,
            ),
        ] {
            if present && !wanted {
                return Err(ParameterError::rule(
                    table,
                    f64::NAN,
                    "the scenario's law does not use this table: remove it",
                ));
            }
        }
        let controller: Box<dyn SimulatedController> = match self.law {
            Law::Ismc => Box::new(Ismc::new(model, fixed_time, reaching)),
            Law::FtdoIsmc => {
                let ftdo = Ftdo::new(observer()?).map_err(|e| prefix("observer", e))?;
                Box::new(FtdoIsmc::new(Ismc::new(model, fixed_time, reaching), ftdo))
            }
            Law::FtuoIsmc => {
                let ftuo = Ftuo::new(InertiaModel::of(&model), observer()?)
                    .map_err(|e| prefix("observer", e))?;
                Box::new(FtuoIsmc::new(fixed_time, reaching, ftuo))
            }
            Law::FtdoIsmcUniform => {
                let ftdo = Ftdo::with_law(uniform()?).map_err(|e| prefix("uniform_observer", e))?;
                Box::new(FtdoIsmc::new(Ismc::new(model, fixed_time, reaching), ftdo))
            }
            Law::FtuoIsmcUniform => {
                let ftuo = Ftuo::with_law(InertiaModel::of(&model), uniform()?)
                    .map_err(|e| prefix("uniform_observer", e))?;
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
        Ok(Built {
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
pub struct Built {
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

impl Built {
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
