//! One FMU instance: its variables, the sampled controller built from the
//! parameters at the end of initialization, and the co-simulation step.
//!
//! At a communication point t_k the master sets η, ν (and η_d, ν_d, τ_d
//! unless the FMU runs its own reference model) and reads τ: τ_k of (24),
//! (31) or (39) at t_k, a direct feedthrough of the inputs, as the sampled
//! controller computes it. `doStep(t_k, T)` then advances the law's state
//! over the period with τ_k and the inputs held, exactly as
//! `SampledController::step`, and the reference model by T.

use std::collections::BTreeMap;

use asv_fixed_time_c::controller::{
    AsvController, AsvControllerConfig, ASV_OBSERVER_PAPER, ASV_OBSERVER_UNIFORM,
};
use asv_fixed_time_core::control::{
    FixedTimeGains, Measurement, ObserverGains, ReachingGains, UniformObserverGains,
};
use asv_fixed_time_core::reference::{Desired, PeriodicThrust, ReferenceModel, ReferenceModelSpec};
use asv_fixed_time_core::vessel::{Vessel, VesselParams};
use nalgebra::Vector3;

use crate::variables::*;

/// What the controller computed for the current inputs: τ, s, the desired
/// state used, and the controller after the period.
#[derive(Clone)]
struct Pending {
    tau: Vector3<f64>,
    s: Vector3<f64>,
    desired: Desired,
    next: AsvController,
}

/// Where an instance is in the FMI 2.0 co-simulation state machine.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Phase {
    /// After fmi2Instantiate or fmi2Reset: parameters and inputs settable.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    Initialization,
    /// Stepping: parameters fixed.
    StepMode,
    /// After fmi2Terminate.
    Terminated,
}

/// One instance's whole state (cloned for `fmi2GetFMUstate`).
#[derive(Clone)]
pub struct Instance {
    phase: Phase,
    reals: BTreeMap<u32, f64>,
    law: i32,
    observer: i32,
    own_reference: bool,
    controller: Option<AsvController>,
    reference: Option<ReferenceModel<PeriodicThrust>>,
    pending: Option<Pending>,
    /// The current communication point.
    pub time: f64,
}

impl Default for Instance {
    fn default() -> Self {
        let mut reals = BTreeMap::new();
        let (mut law, mut observer, mut own) = (2, 0, true);
        for v in variables() {
            let start = v.start.unwrap_or(0.0);
            match (v.kind, v.vr) {
                (Type::Real, vr) => {
                    reals.insert(vr, start);
                }
                (Type::Integer, LAW) => law = start as i32,
                (Type::Integer, _) => observer = start as i32,
                (Type::Boolean, _) => own = start != 0.0,
            }
        }
        Self {
            phase: Phase::Instantiated,
            reals,
            law,
            observer,
            own_reference: own,
            controller: None,
            reference: None,
            pending: None,
            time: 0.0,
        }
    }
}

fn three(r: &BTreeMap<u32, f64>, vr: u32) -> [f64; 3] {
    core::array::from_fn(|i| r.get(&(vr + i as u32)).copied().unwrap_or(f64::NAN))
}

impl Instance {
    fn real(&self, vr: u32) -> f64 {
        self.reals.get(&vr).copied().unwrap_or(f64::NAN)
    }

    /// Whether `vr` is a Real of this model.
    pub fn has_real(&self, vr: u32) -> bool {
        self.reals.contains_key(&vr)
    }

    /// Sets a Real; inputs invalidate what was computed from them.
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        if !self.reals.contains_key(&vr) {
            return Err(format!("no Real with value reference {vr}"));
        }
        if (TAU..PERIOD).contains(&vr) {
            return Err(format!("value reference {vr} is an output"));
        }
        if vr >= PERIOD {
            self.parameters_settable(vr)?;
        } else if self.phase == Phase::Terminated {
            return Err("the instance is terminated".into());
        }
        self.reals.insert(vr, value);
        self.pending = None;
        Ok(())
    }

    /// Sets an Integer parameter.
    pub fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        self.parameters_settable(vr)?;
        match vr {
            LAW => self.law = value,
            OBSERVER_KIND => self.observer = value,
            _ => return Err(format!("no Integer with value reference {vr}")),
        }
        Ok(())
    }

    fn parameters_settable(&self, vr: u32) -> Result<(), String> {
        match self.phase {
            Phase::Instantiated | Phase::Initialization => Ok(()),
            _ => Err(format!(
                "value reference {vr} is a fixed parameter: set it before fmi2ExitInitializationMode"
            )),
        }
    }

    /// fmi2SetupExperiment: the start time, before initialization.
    pub fn setup(&mut self, start: f64) -> Result<(), String> {
        if self.phase != Phase::Instantiated {
            return Err("fmi2SetupExperiment is allowed only after fmi2Instantiate".into());
        }
        if !start.is_finite() {
            return Err(format!("startTime = {start}: must be finite"));
        }
        self.time = start;
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization(&mut self) -> Result<(), String> {
        if self.phase != Phase::Instantiated {
            return Err("fmi2EnterInitializationMode is allowed only after fmi2Instantiate".into());
        }
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<(), String> {
        if self.phase != Phase::StepMode {
            return Err("fmi2Terminate is allowed only in step mode".into());
        }
        self.phase = Phase::Terminated;
        Ok(())
    }

    /// Gets an Integer parameter.
    pub fn integer(&self, vr: u32) -> Result<i32, String> {
        match vr {
            LAW => Ok(self.law),
            OBSERVER_KIND => Ok(self.observer),
            _ => Err(format!("no Integer with value reference {vr}")),
        }
    }

    /// Sets the Boolean parameter.
    pub fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        self.parameters_settable(vr)?;
        if vr != OWN_REFERENCE {
            return Err(format!("no Boolean with value reference {vr}"));
        }
        self.own_reference = value;
        Ok(())
    }

    /// Gets the Boolean parameter.
    pub fn boolean(&self, vr: u32) -> Result<bool, String> {
        if vr != OWN_REFERENCE {
            return Err(format!("no Boolean with value reference {vr}"));
        }
        Ok(self.own_reference)
    }

    fn config(&self) -> Result<AsvControllerConfig, String> {
        let r = &self.reals;
        let f = |i: u32| self.real(FIXED_TIME + i);
        let g = |i: u32| self.real(REACHING + i);
        let paper = ObserverGains {
            lambda_1: three(r, OBSERVER),
            lambda_2: three(r, OBSERVER + 3),
            beta: three(r, OBSERVER + 6),
            gamma: three(r, OBSERVER + 9),
        };
        let (observer, uniform) = match self.observer {
            0 => (
                ASV_OBSERVER_PAPER,
                UniformObserverGains {
                    k_1: [1.0; 3],
                    k_2: [1.0; 3],
                    mu_1: [1.0; 3],
                    mu_2: [1.0; 3],
                },
            ),
            1 => (
                ASV_OBSERVER_UNIFORM,
                UniformObserverGains::matching(&paper).map_err(|e| e.to_string())?,
            ),
            other => {
                return Err(format!(
                    "observer = {other}: must be 0 (the paper's) or 1 (uniform)"
                ))
            }
        };
        Ok(AsvControllerConfig {
            law: u32::try_from(self.law)
                .map_err(|_| format!("law = {}: must be 0, 1 or 2", self.law))?,
            fixed_time: FixedTimeGains {
                rho: f(0),
                k1: f(1),
                k1_prime: f(2),
                k1_double_prime: f(3),
                k2: f(4),
                k2_prime: f(5),
                k2_double_prime: f(6),
            },
            reaching: ReachingGains {
                xi_1: g(0),
                xi_2: g(1),
                alpha: g(2),
                beta: g(3),
            },
            observer,
            paper_observer: paper,
            uniform_observer: uniform,
            max_substep: self.real(MAX_SUBSTEP),
        })
    }

    /// fmi2ExitInitializationMode: builds the controller and the reference
    /// model from the parameters; an error names the parameter.
    pub fn initialize(&mut self) -> Result<(), String> {
        if self.phase != Phase::Initialization {
            return Err("fmi2ExitInitializationMode is allowed only in initialization mode".into());
        }
        let (controller, reference) = self.build()?;
        self.controller = Some(controller);
        self.reference = reference;
        self.pending = None;
        self.phase = Phase::StepMode;
        Ok(())
    }

    /// The controller and the own reference model of the current parameters.
    #[allow(clippy::type_complexity)]
    fn build(&self) -> Result<(AsvController, Option<ReferenceModel<PeriodicThrust>>), String> {
        let period = self.real(PERIOD);
        if !(period.is_finite() && period > 0.0) {
            return Err(format!(
                "invalid parameter `period` = {period}: must be > 0"
            ));
        }
        let model = VesselParams::cybership2();
        let c = AsvController::new(&model, &self.config()?).map_err(|f| f.message)?;
        let reference = if self.own_reference {
            let start = three(&self.reals, REFERENCE_START);
            let nu = three(&self.reals, REFERENCE_START + 3);
            Some(
                ReferenceModel::new(ReferenceModelSpec {
                    model: Vessel::cybership2(),
                    thrust: PeriodicThrust::paper(),
                    t0: self.time,
                    eta_d: Vector3::from(start),
                    nu_d: Vector3::from(nu),
                    max_step: self.real(MAX_SUBSTEP),
                })
                .map_err(|e| e.to_string())?,
            )
        } else {
            None
        };
        Ok((c, reference))
    }

    fn desired(&self, reference: Option<&ReferenceModel<PeriodicThrust>>) -> Desired {
        match reference {
            Some(r) => r.desired(),
            None => Desired::of_model(
                &Vessel::cybership2(),
                Vector3::from(three(&self.reals, ETA_D)),
                Vector3::from(three(&self.reals, NU_D)),
                Vector3::from(three(&self.reals, TAU_D)),
            ),
        }
    }

    /// τ, s and the desired state for the current inputs (computed once per
    /// inputs). In initialization mode from a controller of the current
    /// parameters, built for the purpose and not kept.
    fn pending(&mut self) -> Result<&Pending, String> {
        if self.pending.is_none() {
            let built;
            let (c, reference) = match self.phase {
                Phase::StepMode => match self.controller.as_ref() {
                    Some(c) => (c, self.reference.as_ref()),
                    None => return Err("the controller is not initialized".into()),
                },
                Phase::Initialization => {
                    built = self.build()?;
                    (&built.0, built.1.as_ref())
                }
                Phase::Instantiated | Phase::Terminated => {
                    return Err(
                        "outputs are computed from initialization mode to termination".into(),
                    )
                }
            };
            let y = Measurement {
                eta: Vector3::from(three(&self.reals, ETA)),
                nu: Vector3::from(three(&self.reals, NU)),
            };
            let desired = self.desired(reference);
            let s = c.surface(&y, &desired);
            let mut next = c.clone();
            let tau = next
                .step(self.real(PERIOD), &y, &desired)
                .map_err(|e| format!("at t = {} s: {e}", self.time))?;
            self.pending = Some(Pending {
                tau,
                s,
                desired,
                next,
            });
        }
        self.pending
            .as_ref()
            .ok_or_else(|| "no pending sample".into())
    }

    /// A Real's value; outputs are computed from the current inputs.
    pub fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        if !(TAU..PERIOD).contains(&vr) {
            return self
                .reals
                .get(&vr)
                .copied()
                .ok_or_else(|| format!("no Real with value reference {vr}"));
        }
        let p = self.pending()?;
        let i = (vr - TAU) as usize;
        Ok(match vr {
            _ if vr < S => p.tau[i],
            _ if vr < ETA_D_USED => p.s[i - 3],
            _ if vr < NU_D_USED => p.desired.eta()[i - 6],
            _ if vr < NU_D_USED + 3 => p.desired.nu()[i - 9],
            _ => return Err(format!("no Real with value reference {vr}")),
        })
    }

    /// doStep(t, h): h must be one period; the law's state advances with
    /// the τ of the current inputs, the reference model by h.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        if self.phase != Phase::StepMode {
            return Err(
                "fmi2DoStep is allowed only in step mode (after fmi2ExitInitializationMode)".into(),
            );
        }
        let period = self.real(PERIOD);
        if (h - period).abs() > 1e-9 * period {
            return Err(format!("communicationStepSize = {h}: must equal the parameter period = {period} (a sampled controller)"));
        }
        if (t - self.time).abs() > 1e-9 * (1.0 + t.abs()) {
            return Err(format!(
                "currentCommunicationPoint = {t}: the FMU is at t = {}",
                self.time
            ));
        }
        let next = self.pending()?.next.clone();
        let mut reference = self.reference.clone();
        if let Some(r) = reference.as_mut() {
            r.advance(h).map_err(|e| e.to_string())?;
        }
        // Nothing is changed before everything has succeeded.
        self.controller = Some(next);
        self.reference = reference;
        self.pending = None;
        self.time = t + h;
        Ok(())
    }
}
