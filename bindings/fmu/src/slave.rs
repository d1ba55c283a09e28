//! The two models this binary implements, the controller and the CyberShip II
//! vessel, behind one interface the FMI functions call: the FMI 2.0
//! co-simulation state machine, the get/set of typed variables, the step.
//! Both FMUs carry the same shared object; `fmi2Instantiate` picks the model
//! by the GUID the master passes (each model's GUID is derived from its
//! variable table, [`crate::variable::guid_of`]).

use std::sync::OnceLock;

use crate::instance::Instance;
use crate::variable::{guid_of, Variable};
use crate::vessel::VesselInstance;

/// Where an instance is in the FMI 2.0 co-simulation state machine.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Phase {
    /// After fmi2Instantiate or fmi2Reset: parameters and inputs settable.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    Initialization,
    /// Stepping: parameters fixed.
    StepMode,
    /// After fmi2Terminate: outputs still readable (FMI 2.0 allows it).
    Terminated,
}

impl Phase {
    /// fmi2SetupExperiment's precondition and the start time's domain.
    ///
    /// # Errors
    ///
    /// A message if the instance is not [`Phase::Instantiated`] or `start` is
    /// not finite.
    pub fn check_setup(self, start: f64) -> Result<(), String> {
        if self != Phase::Instantiated {
            return Err(format!(
                "fmi2SetupExperiment is allowed only after fmi2Instantiate or fmi2Reset (the instance is {self:?})"
            ));
        }
        if !start.is_finite() {
            return Err(format!("startTime = {start}: must be finite"));
        }
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    ///
    /// # Errors
    ///
    /// A message if the instance is not [`Phase::Instantiated`].
    pub fn enter_initialization(&mut self) -> Result<(), String> {
        if *self != Phase::Instantiated {
            return Err("fmi2EnterInitializationMode is allowed only after fmi2Instantiate".into());
        }
        *self = Phase::Initialization;
        Ok(())
    }

    /// fmi2Terminate.
    ///
    /// # Errors
    ///
    /// A message if the instance is not in [`Phase::StepMode`].
    pub fn terminate(&mut self) -> Result<(), String> {
        if *self != Phase::StepMode {
            return Err("fmi2Terminate is allowed only in step mode".into());
        }
        *self = Phase::Terminated;
        Ok(())
    }

    /// fmi2ExitInitializationMode's precondition.
    ///
    /// # Errors
    ///
    /// A message if the instance is not in [`Phase::Initialization`].
    pub fn check_exit_initialization(self) -> Result<(), String> {
        if self != Phase::Initialization {
            return Err("fmi2ExitInitializationMode is allowed only in initialization mode".into());
        }
        Ok(())
    }

    /// fmi2DoStep's precondition, and that the master is at the FMU's time.
    ///
    /// # Errors
    ///
    /// A message if the instance is not in [`Phase::StepMode`], or if `t`
    /// differs from `now` by more than 1e-9 (1 + |t|).
    pub fn check_step(self, t: f64, now: f64) -> Result<(), String> {
        if self != Phase::StepMode {
            return Err(
                "fmi2DoStep is allowed only in step mode (after fmi2ExitInitializationMode)".into(),
            );
        }
        if (t - now).abs() > 1e-9 * (1.0 + t.abs()) {
            return Err(format!(
                "currentCommunicationPoint = {t}: the FMU is at t = {now}"
            ));
        }
        Ok(())
    }

    /// Whether a parameter may be set now (before initialization ends).
    ///
    /// # Errors
    ///
    /// A message naming `vr` in [`Phase::StepMode`] or [`Phase::Terminated`].
    pub fn parameters_settable(self, vr: u32) -> Result<(), String> {
        match self {
            Phase::Instantiated | Phase::Initialization => Ok(()),
            _ => Err(format!(
                "value reference {vr} is a fixed parameter: set it before fmi2ExitInitializationMode"
            )),
        }
    }
}

/// What the FMI functions ask of a model instance. Every error is a
/// message the master's logger receives with fmi2Error.
pub trait Slave {
    /// Where the instance is in the state machine.
    fn phase_mut(&mut self) -> &mut Phase;
    /// The instance's time (the current communication point).
    fn time_mut(&mut self) -> &mut f64;
    /// fmi2SetReal of one variable.
    ///
    /// # Errors
    ///
    /// A message if `vr` is no settable Real of the model (unknown, or an
    /// output), a parameter after initialization ([`Phase::parameters_settable`])
    /// or an input after fmi2Terminate.
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String>;
    /// fmi2GetReal of one variable.
    ///
    /// # Errors
    ///
    /// A message if `vr` is no Real of the model; for [`Instance`], also an
    /// output that cannot be computed now (before initialization mode, read
    /// out of order with direct feedthrough, an invalid parameter or a
    /// sample that fails).
    fn get_real(&mut self, vr: u32) -> Result<f64, String>;
    /// fmi2SetInteger of one variable.
    ///
    /// # Errors
    ///
    /// By default, a message that there is no Integer `vr`; [`Instance`] also
    /// refuses a parameter after initialization.
    fn set_integer(&mut self, vr: u32, _value: i32) -> Result<(), String> {
        Err(format!("no Integer with value reference {vr}"))
    }
    /// fmi2GetInteger of one variable.
    ///
    /// # Errors
    ///
    /// By default, a message that there is no Integer `vr`.
    fn integer(&self, vr: u32) -> Result<i32, String> {
        Err(format!("no Integer with value reference {vr}"))
    }
    /// fmi2SetBoolean of one variable.
    ///
    /// # Errors
    ///
    /// By default, a message that there is no Boolean `vr`; [`Instance`] also
    /// refuses a parameter after initialization.
    fn set_boolean(&mut self, vr: u32, _value: bool) -> Result<(), String> {
        Err(format!("no Boolean with value reference {vr}"))
    }
    /// fmi2GetBoolean of one variable.
    ///
    /// # Errors
    ///
    /// By default, a message that there is no Boolean `vr`.
    fn boolean(&self, vr: u32) -> Result<bool, String> {
        Err(format!("no Boolean with value reference {vr}"))
    }
    /// fmi2SetupExperiment: the start time.
    ///
    /// # Errors
    ///
    /// As [`Phase::check_setup`].
    fn setup(&mut self, start: f64) -> Result<(), String> {
        self.phase_mut().check_setup(start)?;
        *self.time_mut() = start;
        Ok(())
    }
    /// fmi2EnterInitializationMode.
    ///
    /// # Errors
    ///
    /// As [`Phase::enter_initialization`].
    fn enter_initialization(&mut self) -> Result<(), String> {
        self.phase_mut().enter_initialization()
    }
    /// fmi2ExitInitializationMode: builds the model from its parameters;
    /// returns a line for the `logEvents` category.
    ///
    /// # Errors
    ///
    /// A message if the instance is not in initialization mode
    /// ([`Phase::check_exit_initialization`]) or a parameter is invalid, named.
    fn initialize(&mut self) -> Result<String, String>;
    /// fmi2Terminate.
    ///
    /// # Errors
    ///
    /// As [`Phase::terminate`].
    fn terminate(&mut self) -> Result<(), String> {
        self.phase_mut().terminate()
    }
    /// fmi2DoStep(t, h).
    ///
    /// # Errors
    ///
    /// A message if the instance is not in step mode at `t` ([`Phase::check_step`]),
    /// `h` is not a step the model takes (one period for [`Instance`], finite and
    /// > 0 for [`VesselInstance`]), or the step fails (a non-finite input or state).
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String>;
}

/// Which of the two models.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Kind {
    /// The sampled controller (`AsvFixedTimeController`).
    Controller,
    /// The CyberShip II plant (`AsvCyberShip2`).
    Vessel,
}

impl Kind {
    /// Both models.
    pub const ALL: [Kind; 2] = [Kind::Controller, Kind::Vessel];

    /// The model identifier: the binary's name inside the FMU.
    pub fn identifier(self) -> &'static str {
        match self {
            Kind::Controller => "AsvFixedTimeController",
            Kind::Vessel => "AsvCyberShip2",
        }
    }

    /// The variable table `modelDescription.xml` lists.
    pub fn variables(self) -> Vec<Variable> {
        match self {
            Kind::Controller => crate::variables::variables(),
            Kind::Vessel => crate::vessel_variables::variables(),
        }
    }

    /// The GUID: a digest of the identifier and the variable table, so a
    /// changed table changes it.
    pub fn guid(self) -> &'static str {
        static GUIDS: [OnceLock<String>; 2] = [OnceLock::new(), OnceLock::new()];
        let i = self as usize;
        GUIDS[i].get_or_init(|| guid_of(self.identifier(), &self.variables()))
    }

    /// The model whose GUID is `guid`.
    pub fn of_guid(guid: &[u8]) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.guid().as_bytes() == guid)
    }
}

/// One instance of either model (cloned for `fmi2GetFMUstate`).
#[derive(Clone)]
pub enum Model {
    /// The controller.
    Controller(Box<Instance>),
    /// The vessel.
    Vessel(VesselInstance),
}

impl Model {
    /// A new instance of `kind`, as after fmi2Instantiate.
    pub fn new(kind: Kind) -> Self {
        match kind {
            Kind::Controller => Model::Controller(Box::default()),
            Kind::Vessel => Model::Vessel(VesselInstance::default()),
        }
    }

    /// Which model this is.
    pub fn kind(&self) -> Kind {
        match self {
            Model::Controller(_) => Kind::Controller,
            Model::Vessel(_) => Kind::Vessel,
        }
    }

    /// The instance as the FMI functions drive it.
    pub fn slave(&mut self) -> &mut dyn Slave {
        match self {
            Model::Controller(i) => i.as_mut(),
            Model::Vessel(v) => v,
        }
    }
}
