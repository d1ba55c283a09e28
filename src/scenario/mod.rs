//! Scenarios: the Section 5 presets (errata R3) and user scenario files in TOML.
//!
//! A scenario names the law, its gains, the vessel, the initial conditions,
//! the disturbance, τ_d and the integration settings. Parsing rejects an
//! unknown key or a missing field, and validation rejects a value outside its
//! domain; both errors name the field and its line in the file.
//!
//! One job per file: `law` (the law and its observer, one tagged value),
//! `file` (a scenario as its TOML file writes it), `plant` (the plant
//! beside the model, `[plant]`), `presets` (Section 5's runs), `build` (a
//! scenario's parts built and validated); this file holds the scenario's
//! types and its parsing.

mod build;
mod file;
mod law;
mod plant;
mod presets;

pub use build::ScenarioParts;
pub use law::{Law, LawSpec, LawTableError, TableProblem};
pub use plant::{PlantSpec, VesselOverrides};
pub use presets::Preset;

use serde::{Deserialize, Serialize};

use crate::control::{ActuatorLimits, FixedTimeGains, ReachingGains};
use crate::disturbance::{Disturbance, NoDisturbance, SinusoidalDisturbance};
use crate::error::ParameterError;
use crate::reference::PeriodicThrust;
use crate::sim::{InitialConditions, MeasurementNoise, SimConfig, SimulationError, Trace};
use crate::vessel::VesselParams;

/// The disturbance d(t) of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DisturbanceSpec {
    /// d ≡ 0.
    None,
    /// dᵢ = aᵢ sin(ωᵢt + φᵢ), eq. (42) form.
    Sinusoidal {
        /// aᵢ.
        amplitude: [f64; 3],
        /// ωᵢ.
        angular_frequency: [f64; 3],
        /// φᵢ.
        phase: [f64; 3],
    },
}

impl DisturbanceSpec {
    /// Eq. (42).
    pub fn paper() -> Self {
        let d = SinusoidalDisturbance::paper();
        DisturbanceSpec::Sinusoidal {
            amplitude: d.amplitude,
            angular_frequency: d.angular_frequency,
            phase: d.phase,
        }
    }

    /// The disturbance model.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] in table `disturbance`, as
    /// [`SinusoidalDisturbance::validate`].
    pub fn build(&self) -> Result<Box<dyn Disturbance>, ParameterError> {
        Ok(match *self {
            DisturbanceSpec::None => Box::new(NoDisturbance),
            DisturbanceSpec::Sinusoidal {
                amplitude,
                angular_frequency,
                phase,
            } => {
                let d = SinusoidalDisturbance {
                    amplitude,
                    angular_frequency,
                    phase,
                };
                d.validate().map_err(|e| prefix("disturbance", e))?;
                Box::new(d)
            }
        })
    }
}

/// A complete simulation scenario (one run). Its TOML file writes the law
/// by name with its observer's gains in an `[observer]` or
/// `[uniform_observer]` table (`scenario/file.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Run name, used for file names.
    pub name: String,
    /// The law, with the observer it runs.
    pub law: LawSpec,
    /// The nominal model of (10)–(12): what the laws know (ISMC and FTDO-ISMC
    /// its M, C, D; FTUO-ISMC only its M) and the reference model (13)–(14);
    /// CyberShip II by default. `[model]` is accepted for `[vessel]`.
    pub vessel: VesselParams,
    /// The plant the simulator integrates, as a deviation from the model
    /// (none: the plant is the model).
    pub plant: Option<PlantSpec>,
    /// Lemma 1 gains of u_n (23).
    pub fixed_time: FixedTimeGains,
    /// Reaching-law gains of (24).
    pub reaching: ReachingGains,
    /// Initial conditions (Section 5, cases 1 and 2).
    pub initial: InitialConditions,
    /// d(t).
    pub disturbance: DisturbanceSpec,
    /// τ_d(t) of (13)–(14).
    pub reference: PeriodicThrust,
    /// Integration settings.
    pub sim: SimConfig,
    /// Magnitude limits on τ with anti-windup (beyond the paper; none by default).
    pub actuator: Option<ActuatorLimits>,
    /// Seeded noise and bias on the measured η, ν (beyond the paper; none by default).
    pub noise: Option<MeasurementNoise>,
}

pub(super) fn prefix(table: &'static str, e: ParameterError) -> ParameterError {
    e.in_table(table)
}

/// Step, horizon and recording of the Section 5 runs (chosen from the
/// step-halving evidence in the report: see README).
pub const SECTION5_SIM: SimConfig = SimConfig {
    step: 1e-3,
    horizon: 50.0,
    record_interval: 0.01,
    divergence_bound: 1e6,
};

/// The runs beyond the paper: Sections 5.2 and 5.3 with the uniform
/// observer in place of the paper's, its gains matched to the paper's
/// ([`crate::control::UniformObserverGains::matching`]); everything else as in the paper's run.
pub const UNIFORM_OBSERVER_RUNS: [&str; 2] = [
    Preset::FtdoIsmcUniform.name(),
    Preset::FtuoIsmcUniform.name(),
];

/// Names of the five Section 5 runs, in report order.
pub const SECTION5_RUNS: [&str; 5] = [
    Preset::IsmcCase1.name(),
    Preset::IsmcCase2.name(),
    Preset::IsmcDisturbed.name(),
    Preset::FtdoIsmc.name(),
    Preset::FtuoIsmc.name(),
];

impl Scenario {
    /// Parses a scenario file; errors name the key and line.
    ///
    /// # Errors
    ///
    /// [`ScenarioError::Parse`] for malformed TOML, an unknown key or a
    /// missing field (toml's message gives the line);
    /// [`ScenarioError::LawTable`] for a law without its observer table or
    /// a table the law does not use, with the line;
    /// [`ScenarioError::Invalid`] for a value outside its domain, with the
    /// field and its line.
    ///
    /// # Examples
    ///
    /// A preset's file read back is the preset; a negative mass is refused
    /// with its field and line:
    ///
    /// ```
    /// use asv_fixed_time::scenario::{Scenario, ScenarioError};
    ///
    /// let preset = Scenario::preset("ismc-case1").unwrap();
    /// let text = preset.to_toml();
    /// assert_eq!(Scenario::from_toml(&text).unwrap(), preset);
    /// let bad = text.replacen("m = 23.8", "m = -23.8", 1);
    /// let Err(ScenarioError::Invalid { error, line }) = Scenario::from_toml(&bad) else {
    ///     panic!("a negative mass is refused");
    /// };
    /// assert_eq!(error.field.to_string(), "vessel.m");
    /// assert_eq!(bad.lines().nth(line.unwrap() - 1).unwrap().trim(), "m = -23.8");
    /// ```
    pub fn from_toml(text: &str) -> Result<Scenario, ScenarioError> {
        let file: file::ScenarioFile = toml::from_str(text).map_err(ScenarioError::Parse)?;
        let scenario = file
            .into_scenario()
            .map_err(|error| ScenarioError::LawTable {
                line: locate(text, error.table).or_else(|| locate(text, "law")),
                error,
            })?;
        if let Err(e) = scenario.validate() {
            let line = locate(text, &e.field.to_string());
            return Err(ScenarioError::Invalid { error: e, line });
        }
        Ok(scenario)
    }

    /// The scenario as TOML.
    pub fn to_toml(&self) -> String {
        // Cannot fail: a scenario is tables of numbers, strings and arrays,
        // all of which TOML holds (tests/scenario.rs round-trips every preset).
        toml::to_string(self).expect("a scenario always serialises")
    }

    /// Checks every value's domain by building the run's parts.
    ///
    /// # Errors
    ///
    /// As [`Self::build`].
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.build().map(|_| ())
    }

    /// Builds and runs the scenario with its own settings.
    ///
    /// # Errors
    ///
    /// As [`Self::run_with`].
    pub fn run(&self) -> Result<Trace, SimulationError> {
        self.run_with(&self.sim)
    }

    /// Runs the scenario's law sampled around its plant from its initial
    /// conditions ([`crate::sim::run_sampled`]: τ held over each period, the
    /// plant (6)–(7) by RK4 inside), under `limits` if given (the scenario's
    /// own `[actuator]` is not applied: the caller chooses).
    ///
    /// # Errors
    ///
    /// [`SimulationError::Parameter`] as [`Self::build`]; otherwise as
    /// [`crate::sim::run_sampled`].
    pub fn run_sampled(
        &self,
        limits: Option<ActuatorLimits>,
        config: &crate::sim::SampledConfig,
    ) -> Result<crate::sim::SampledTrace, SimulationError> {
        let built = self.build()?;
        crate::sim::run_sampled(
            &built.plant,
            built.model,
            built.thrust,
            built.disturbance.as_ref(),
            built.controller.as_ref(),
            limits,
            &self.initial,
            config,
        )
    }

    /// Builds and runs the scenario with other integration settings.
    ///
    /// # Errors
    ///
    /// [`SimulationError::Parameter`] as [`Self::build`]; otherwise as
    /// [`ClosedLoop::run`](crate::sim::ClosedLoop::run) with `config`.
    pub fn run_with(&self, config: &SimConfig) -> Result<Trace, SimulationError> {
        let built = self.build()?;
        built.closed_loop().run(&self.initial, config)
    }
}

/// A scenario file that could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// Malformed TOML, an unknown key or a missing field (the message has the line).
    #[error("scenario file: {0}")]
    Parse(#[source] toml::de::Error),
    /// A law and observer tables that do not go together: the law needs a
    /// table the file lacks, or the file has one the law does not use.
    #[error("scenario file{}: {error}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    LawTable {
        /// The law, the table and what is wrong with it.
        error: LawTableError,
        /// The 1-based line of the table in the file (of `law` if the
        /// table is missing), where found.
        line: Option<usize>,
    },
    /// A value outside its domain.
    #[error("scenario file{}: {error}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    Invalid {
        /// The validation error, naming the field as `table.key`.
        error: ParameterError,
        /// The 1-based line of the key in the file, where found.
        line: Option<usize>,
    },
}

/// The 1-based line where `table.key[i]` is set in a TOML text, from the
/// spans of `toml_edit`'s parse (so `[table]` sections, inline tables,
/// dotted keys and multi-line arrays all resolve). A key the file does not
/// set (a default) resolves to the nearest enclosing table that it does.
pub(crate) fn locate(text: &str, field: &str) -> Option<usize> {
    let doc = toml_edit::Document::parse(text).ok()?;
    let (path, index) = match field.split_once('[') {
        Some((p, rest)) => (p, rest.trim_end_matches(']').parse::<usize>().ok()),
        None => (field, None),
    };
    let parts: Vec<&str> = path.split('.').collect();
    let mut table: &dyn toml_edit::TableLike = doc.as_table();
    let mut span = None;
    for (k, part) in parts.iter().enumerate() {
        let Some((key, item)) = table.get_key_value(part) else {
            break;
        };
        span = key.span().or_else(|| item.span()).or(span);
        if k + 1 < parts.len() {
            match item.as_table_like() {
                Some(t) => table = t,
                None => break,
            }
        } else if let Some(v) = index.and_then(|i| item.as_array().and_then(|a| a.get(i))) {
            span = v.span().or(span);
        }
    }
    let offset = span?.start;
    Some(text[..offset.min(text.len())].matches('\n').count() + 1)
}
