//! A scenario as its TOML file writes it: `law = "…"` beside optional
//! `[observer]` and `[uniform_observer]` tables. [`Scenario`] holds the law
//! and its observer as one [`LawSpec`]; this file maps between the two, and
//! the map back refuses a law without its table or a table without its law.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::control::{
    ActuatorLimits, FixedTimeGains, ObserverGains, ReachingGains, UniformObserverGains,
};
use crate::reference::PeriodicThrust;
use crate::sim::{InitialConditions, MeasurementNoise, SimConfig};
use crate::vessel::VesselParams;

use super::{DisturbanceSpec, Law, LawSpec, LawTableError, PlantSpec, Scenario};

/// The fields of a scenario file, in the order it writes them; see
/// [`Scenario`] for what each means.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ScenarioFile {
    name: String,
    law: Law,
    #[serde(default, alias = "model")]
    vessel: VesselParams,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    plant: Option<PlantSpec>,
    fixed_time: FixedTimeGains,
    reaching: ReachingGains,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    observer: Option<ObserverGains>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    uniform_observer: Option<UniformObserverGains>,
    initial: InitialConditions,
    disturbance: DisturbanceSpec,
    #[serde(default)]
    reference: PeriodicThrust,
    sim: SimConfig,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    actuator: Option<ActuatorLimits>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    noise: Option<MeasurementNoise>,
}

impl ScenarioFile {
    /// The scenario, or the law and tables that do not go together.
    pub(super) fn into_scenario(self) -> Result<Scenario, LawTableError> {
        Ok(Scenario {
            law: LawSpec::from_tables(self.law, self.observer, self.uniform_observer)?,
            name: self.name,
            vessel: self.vessel,
            plant: self.plant,
            fixed_time: self.fixed_time,
            reaching: self.reaching,
            initial: self.initial,
            disturbance: self.disturbance,
            reference: self.reference,
            sim: self.sim,
            actuator: self.actuator,
            noise: self.noise,
        })
    }

    fn of(s: &Scenario) -> Self {
        Self {
            name: s.name.clone(),
            law: s.law.kind(),
            vessel: s.vessel,
            plant: s.plant,
            fixed_time: s.fixed_time,
            reaching: s.reaching,
            observer: s.law.paper_observer(),
            uniform_observer: s.law.uniform_observer(),
            initial: s.initial,
            disturbance: s.disturbance,
            reference: s.reference,
            sim: s.sim,
            actuator: s.actuator,
            noise: s.noise,
        }
    }
}

impl Serialize for Scenario {
    /// As its file writes it: `law` by name, its observer gains in the table
    /// of that observer.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        ScenarioFile::of(self).serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Scenario {
    /// From its file's fields; a law and tables that do not go together are
    /// a custom error with [`LawTableError`]'s message.
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        ScenarioFile::deserialize(deserializer)?
            .into_scenario()
            .map_err(serde::de::Error::custom)
    }
}
