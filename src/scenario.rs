//! Scenarios: the Section 5 presets (errata R3) and user scenario files in TOML.
//!
//! A scenario names the law, its gains, the vessel, the initial conditions,
//! the disturbance, τ_d and the integration settings. Parsing rejects an
//! unknown key or a missing field, and validation rejects a value outside its
//! domain; both errors name the field and its line in the file.

use serde::{Deserialize, Serialize};

use crate::control::{
    ActuatorLimits, FixedTimeGains, FixedTimeLaw, Ftdo, FtdoIsmc, Ftuo, FtuoIsmc, InertiaModel,
    Ismc, ObserverGains, ObserverLaw, ReachingGains, ReachingLaw, SimulatedController,
    UniformObserverGains,
};
use crate::disturbance::{Disturbance, NoDisturbance, SinusoidalDisturbance};
use crate::error::ParameterError;
use crate::reference::PeriodicThrust;
use crate::sim::{
    ClosedLoop, InitialConditions, MeasurementNoise, SimConfig, SimulationError, Trace,
};
use crate::vessel::{Vessel, VesselParams};

/// Which control law of Section 4 a scenario runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Law {
    /// ISMC, eq. (24).
    #[serde(rename = "ismc")]
    Ismc,
    /// FTDO-ISMC, eqs. (29), (31).
    #[serde(rename = "ftdo-ismc")]
    FtdoIsmc,
    /// FTUO-ISMC, eqs. (37), (39).
    #[serde(rename = "ftuo-ismc")]
    FtuoIsmc,
    /// FTDO-ISMC (31) with the uniform observer in the slots of (29)
    /// (beyond the paper; gains in `[uniform_observer]`).
    #[serde(rename = "ftdo-ismc-uniform")]
    FtdoIsmcUniform,
    /// FTUO-ISMC (39) with the uniform observer in the slots of (37)
    /// (beyond the paper; gains in `[uniform_observer]`).
    #[serde(rename = "ftuo-ismc-uniform")]
    FtuoIsmcUniform,
}

impl Law {
    /// The name used in scenario files and by [`crate::control::Analysis::name`].
    pub fn name(&self) -> &'static str {
        match self {
            Law::Ismc => "ismc",
            Law::FtdoIsmc => "ftdo-ismc",
            Law::FtuoIsmc => "ftuo-ismc",
            Law::FtdoIsmcUniform => "ftdo-ismc-uniform",
            Law::FtuoIsmcUniform => "ftuo-ismc-uniform",
        }
    }
}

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

/// Single vessel parameters set on the plant (`[plant.set]`), after scaling.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VesselOverrides {
    /// Sets `m` of the plant.
    pub m: Option<f64>,
    /// Sets `i_z` of the plant.
    pub i_z: Option<f64>,
    /// Sets `x_g` of the plant.
    pub x_g: Option<f64>,
    /// Sets `x_u_dot` of the plant.
    pub x_u_dot: Option<f64>,
    /// Sets `y_v_dot` of the plant.
    pub y_v_dot: Option<f64>,
    /// Sets `y_r_dot` of the plant.
    pub y_r_dot: Option<f64>,
    /// Sets `n_v_dot` of the plant.
    pub n_v_dot: Option<f64>,
    /// Sets `n_r_dot` of the plant.
    pub n_r_dot: Option<f64>,
    /// Sets `x_u` of the plant.
    pub x_u: Option<f64>,
    /// Sets `x_abs_u_u` of the plant.
    pub x_abs_u_u: Option<f64>,
    /// Sets `x_uuu` of the plant.
    pub x_uuu: Option<f64>,
    /// Sets `y_v` of the plant.
    pub y_v: Option<f64>,
    /// Sets `y_abs_v_v` of the plant.
    pub y_abs_v_v: Option<f64>,
    /// Sets `y_abs_r_v` of the plant.
    pub y_abs_r_v: Option<f64>,
    /// Sets `y_r` of the plant.
    pub y_r: Option<f64>,
    /// Sets `y_abs_v_r` of the plant.
    pub y_abs_v_r: Option<f64>,
    /// Sets `y_abs_r_r` of the plant.
    pub y_abs_r_r: Option<f64>,
    /// Sets `n_v` of the plant.
    pub n_v: Option<f64>,
    /// Sets `n_abs_v_v` of the plant.
    pub n_abs_v_v: Option<f64>,
    /// Sets `n_abs_r_v` of the plant.
    pub n_abs_r_v: Option<f64>,
    /// Sets `n_r` of the plant.
    pub n_r: Option<f64>,
    /// Sets `n_abs_v_r` of the plant.
    pub n_abs_v_r: Option<f64>,
    /// Sets `n_abs_r_r` of the plant.
    pub n_abs_r_r: Option<f64>,
}

impl VesselOverrides {
    /// Whether this sets the field `name`.
    fn names(&self, name: &str) -> bool {
        match name {
            "m" => self.m.is_some(),
            "i_z" => self.i_z.is_some(),
            "x_g" => self.x_g.is_some(),
            "x_u_dot" => self.x_u_dot.is_some(),
            "y_v_dot" => self.y_v_dot.is_some(),
            "y_r_dot" => self.y_r_dot.is_some(),
            "n_v_dot" => self.n_v_dot.is_some(),
            "n_r_dot" => self.n_r_dot.is_some(),
            "x_u" => self.x_u.is_some(),
            "x_abs_u_u" => self.x_abs_u_u.is_some(),
            "x_uuu" => self.x_uuu.is_some(),
            "y_v" => self.y_v.is_some(),
            "y_abs_v_v" => self.y_abs_v_v.is_some(),
            "y_abs_r_v" => self.y_abs_r_v.is_some(),
            "y_r" => self.y_r.is_some(),
            "y_abs_v_r" => self.y_abs_v_r.is_some(),
            "y_abs_r_r" => self.y_abs_r_r.is_some(),
            "n_v" => self.n_v.is_some(),
            "n_abs_v_v" => self.n_abs_v_v.is_some(),
            "n_abs_r_v" => self.n_abs_r_v.is_some(),
            "n_r" => self.n_r.is_some(),
            "n_abs_v_r" => self.n_abs_v_r.is_some(),
            "n_abs_r_r" => self.n_abs_r_r.is_some(),
            _ => false,
        }
    }

    fn apply(&self, p: &mut VesselParams) {
        if let Some(v) = self.m {
            p.m = v;
        }
        if let Some(v) = self.i_z {
            p.i_z = v;
        }
        if let Some(v) = self.x_g {
            p.x_g = v;
        }
        if let Some(v) = self.x_u_dot {
            p.x_u_dot = v;
        }
        if let Some(v) = self.y_v_dot {
            p.y_v_dot = v;
        }
        if let Some(v) = self.y_r_dot {
            p.y_r_dot = v;
        }
        if let Some(v) = self.n_v_dot {
            p.n_v_dot = v;
        }
        if let Some(v) = self.n_r_dot {
            p.n_r_dot = v;
        }
        if let Some(v) = self.x_u {
            p.x_u = v;
        }
        if let Some(v) = self.x_abs_u_u {
            p.x_abs_u_u = v;
        }
        if let Some(v) = self.x_uuu {
            p.x_uuu = v;
        }
        if let Some(v) = self.y_v {
            p.y_v = v;
        }
        if let Some(v) = self.y_abs_v_v {
            p.y_abs_v_v = v;
        }
        if let Some(v) = self.y_abs_r_v {
            p.y_abs_r_v = v;
        }
        if let Some(v) = self.y_r {
            p.y_r = v;
        }
        if let Some(v) = self.y_abs_v_r {
            p.y_abs_v_r = v;
        }
        if let Some(v) = self.y_abs_r_r {
            p.y_abs_r_r = v;
        }
        if let Some(v) = self.n_v {
            p.n_v = v;
        }
        if let Some(v) = self.n_abs_v_v {
            p.n_abs_v_v = v;
        }
        if let Some(v) = self.n_abs_r_v {
            p.n_abs_r_v = v;
        }
        if let Some(v) = self.n_r {
            p.n_r = v;
        }
        if let Some(v) = self.n_abs_v_r {
            p.n_abs_v_r = v;
        }
        if let Some(v) = self.n_abs_r_r {
            p.n_abs_r_r = v;
        }
    }
}

fn one() -> f64 {
    1.0
}

fn is_one(x: &f64) -> bool {
    *x == 1.0
}

/// The plant the simulator integrates, as a deviation from the scenario's
/// nominal model (`[vessel]`, also accepted as `[model]`): the model-error
/// part of the paper's title. By default the plant is the model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Multiplies m, I_z and the added masses X_u̇, Y_v̇, Y_ṙ, N_v̇, N_ṙ (not x_g).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub inertia_scale: f64,
    /// Multiplies every damping coefficient of (12).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub damping_scale: f64,
    /// Single fields, set after the scaling.
    #[serde(default)]
    pub set: VesselOverrides,
}

impl Default for PlantSpec {
    fn default() -> Self {
        Self {
            inertia_scale: 1.0,
            damping_scale: 1.0,
            set: VesselOverrides::default(),
        }
    }
}

impl PlantSpec {
    /// The plant's parameters: `model` scaled, then the single fields set.
    /// Scales must be finite and > 0; the result is validated as a vessel.
    pub fn apply(&self, model: &VesselParams) -> Result<VesselParams, ParameterError> {
        crate::error::require_positive("inertia_scale", self.inertia_scale)?;
        crate::error::require_positive("damping_scale", self.damping_scale)?;
        let mut p = *model;
        p.m *= self.inertia_scale;
        p.i_z *= self.inertia_scale;
        p.x_u_dot *= self.inertia_scale;
        p.y_v_dot *= self.inertia_scale;
        p.y_r_dot *= self.inertia_scale;
        p.n_v_dot *= self.inertia_scale;
        p.n_r_dot *= self.inertia_scale;
        p.x_u *= self.damping_scale;
        p.x_abs_u_u *= self.damping_scale;
        p.x_uuu *= self.damping_scale;
        p.y_v *= self.damping_scale;
        p.y_abs_v_v *= self.damping_scale;
        p.y_abs_r_v *= self.damping_scale;
        p.y_r *= self.damping_scale;
        p.y_abs_v_r *= self.damping_scale;
        p.y_abs_r_r *= self.damping_scale;
        p.n_v *= self.damping_scale;
        p.n_abs_v_v *= self.damping_scale;
        p.n_abs_r_v *= self.damping_scale;
        p.n_r *= self.damping_scale;
        p.n_abs_v_r *= self.damping_scale;
        p.n_abs_r_r *= self.damping_scale;
        self.set.apply(&mut p);
        // A field the file sets in [plant.set] is named there; one that only
        // the scaling moved is named in [plant].
        p.validate().map_err(|e| {
            if self.set.names(e.field.name) {
                e.in_table("plant.set")
            } else {
                e
            }
        })?;
        Ok(p)
    }
}

/// A complete simulation scenario (one run).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Run name, used for file names.
    pub name: String,
    /// The law.
    pub law: Law,
    /// The nominal model of (10)–(12): what the laws know (ISMC and FTDO-ISMC
    /// its M, C, D; FTUO-ISMC only its M) and the reference model (13)–(14);
    /// CyberShip II by default. `[model]` is accepted for `[vessel]`.
    #[serde(default, alias = "model")]
    pub vessel: VesselParams,
    /// The plant the simulator integrates, as a deviation from the model
    /// (none: the plant is the model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plant: Option<PlantSpec>,
    /// Lemma 1 gains of u_n (23).
    pub fixed_time: FixedTimeGains,
    /// Reaching-law gains of (24).
    pub reaching: ReachingGains,
    /// Observer gains of (29) or (37) (FTDO-ISMC and FTUO-ISMC only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observer: Option<ObserverGains>,
    /// Gains of the uniform observer (the `-uniform` laws only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uniform_observer: Option<UniformObserverGains>,
    /// Initial conditions (Section 5, cases 1 and 2).
    pub initial: InitialConditions,
    /// d(t).
    pub disturbance: DisturbanceSpec,
    /// τ_d(t) of (13)–(14).
    #[serde(default)]
    pub reference: PeriodicThrust,
    /// Integration settings.
    pub sim: SimConfig,
    /// Magnitude limits on τ with anti-windup (beyond the paper; none by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuator: Option<ActuatorLimits>,
    /// Seeded noise and bias on the measured η, ν (beyond the paper; none by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<MeasurementNoise>,
}

fn prefix(table: &'static str, e: ParameterError) -> ParameterError {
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
/// ([`UniformObserverGains::matching`]); everything else as in the paper's run.
pub const UNIFORM_OBSERVER_RUNS: [&str; 2] = ["ftdo-ismc-uniform", "ftuo-ismc-uniform"];

/// Names of the five Section 5 runs, in report order.
pub const SECTION5_RUNS: [&str; 5] = [
    "ismc-case1",
    "ismc-case2",
    "ismc-disturbed",
    "ftdo-ismc",
    "ftuo-ismc",
];

impl Scenario {
    /// The Section 5 preset `name` (one of [`SECTION5_RUNS`]).
    pub fn preset(name: &str) -> Option<Scenario> {
        let k5 = |rho| FixedTimeGains::uniform(rho, 5.0);
        let reach = |xi, alpha| ReachingGains {
            xi_1: xi,
            xi_2: xi,
            alpha,
            beta: 2.0,
        };
        let base =
            |name: &str, law, fixed_time, reaching, observer, initial, disturbance| Scenario {
                name: name.to_string(),
                law,
                vessel: VesselParams::cybership2(),
                fixed_time,
                reaching,
                observer,
                uniform_observer: None,
                plant: None,
                initial,
                disturbance,
                reference: PeriodicThrust::paper(),
                sim: SECTION5_SIM,
                actuator: None,
                noise: None,
            };
        let case1 = InitialConditions::case1();
        Some(match name {
            "ismc-case1" => base(
                name,
                Law::Ismc,
                k5(0.7),
                reach(3.0, 0.5),
                None,
                case1,
                DisturbanceSpec::None,
            ),
            "ismc-case2" => base(
                name,
                Law::Ismc,
                k5(0.7),
                reach(3.0, 0.5),
                None,
                InitialConditions::case2(),
                DisturbanceSpec::None,
            ),
            // 5.2's ISMC under d(t), with FTDO-ISMC's controller gains, so the
            // disturbance estimate is the only difference.
            "ismc-disturbed" => base(
                name,
                Law::Ismc,
                k5(0.7),
                reach(4.0, 0.5),
                None,
                case1,
                DisturbanceSpec::paper(),
            ),
            "ftdo-ismc" => base(
                name,
                Law::FtdoIsmc,
                k5(0.7),
                reach(4.0, 0.5),
                Some(ObserverGains::section_5_2()),
                case1,
                DisturbanceSpec::paper(),
            ),
            "ftuo-ismc" => base(
                name,
                Law::FtuoIsmc,
                k5(0.3),
                reach(4.0, 0.1),
                Some(ObserverGains::section_5_3()),
                case1,
                DisturbanceSpec::paper(),
            ),
            "ftdo-ismc-uniform" | "ftuo-ismc-uniform" => {
                let paper = Scenario::preset(name.trim_end_matches("-uniform"))?;
                let gains = UniformObserverGains::matching(&paper.observer?).ok()?;
                Scenario {
                    name: name.to_string(),
                    law: if paper.law == Law::FtdoIsmc {
                        Law::FtdoIsmcUniform
                    } else {
                        Law::FtuoIsmcUniform
                    },
                    observer: None,
                    uniform_observer: Some(gains),
                    ..paper
                }
            }
            _ => return None,
        })
    }

    /// Parses a scenario file; errors name the key and line.
    pub fn from_toml(text: &str) -> Result<Scenario, ScenarioError> {
        let scenario: Scenario = toml::from_str(text).map_err(ScenarioError::Parse)?;
        if let Err(e) = scenario.validate() {
            let line = locate(text, &e.field.to_string());
            return Err(ScenarioError::Invalid { error: e, line });
        }
        Ok(scenario)
    }

    /// The scenario as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
    }

    /// Checks every value's domain by building the run's parts.
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.build().map(|_| ())
    }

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

    /// Builds and runs the scenario with its own settings.
    pub fn run(&self) -> Result<Trace, SimulationError> {
        self.run_with(&self.sim)
    }

    /// Runs the scenario's law sampled around its plant from its initial
    /// conditions ([`crate::sim::run_sampled`]: τ held over each period, the
    /// plant (6)–(7) by RK4 inside), under `limits` if given (the scenario's
    /// own `[actuator]` is not applied: the caller chooses).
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
    pub fn run_with(&self, config: &SimConfig) -> Result<Trace, SimulationError> {
        let built = self.build()?;
        built.closed_loop().run(&self.initial, config)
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

/// A scenario file that could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// Malformed TOML, an unknown key or a missing field (the message has the line).
    #[error("scenario file: {0}")]
    Parse(#[source] toml::de::Error),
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
