//! One controller FMU instance: its variables, the sampled controller built
//! from the parameters at the end of initialization, and the co-simulation
//! step.
//!
//! At a communication point t_k the master sets η, ν (and η_d, ν_d, τ_d
//! unless the FMU runs its own reference model); `doStep(t_k, T)` computes
//! the law (24), (31) or (39) from them and advances the law's state over
//! the period, exactly as `SampledController::step` with the `timing`
//! parameter's [`Timing`], and the reference model by T. When τ is output:
//!
//! - `timing = 1` (default), one period of delay: after `doStep(t_k)` the
//!   output τ is the one computed from the inputs of t_k, which the plant
//!   applies over [t_{k+1}, t_{k+2}); over [t_k, t_{k+1}) the law's state
//!   integrated the τ output before that step (zero before the first). τ
//!   does not depend on the inputs, so the order in which a master sets,
//!   steps and gets does not matter: right under libcosim's Jacobi master
//!   and under a Gauss–Seidel one alike. `s`, `eta_d_used`, `nu_d_used`
//!   are those of the last sample (before the first step, of the current
//!   inputs).
//! - `timing = 0`, direct feedthrough: τ_k of the inputs set at t_k is
//!   output before `doStep(t_k)`, and the step integrates it. Only a master
//!   that reads τ between setting the inputs and stepping (Gauss–Seidel)
//!   passes the plant that τ; an output read after a step and before new
//!   inputs, which is what a Jacobi master reads, is an error naming the
//!   timing instead of a τ from stale inputs.

use std::collections::BTreeMap;

use asv_fixed_time_c::controller::{
    AsvController, AsvControllerConfig, ASV_OBSERVER_PAPER, ASV_OBSERVER_UNIFORM,
};
use asv_fixed_time_core::control::{
    FixedTimeGains, Measurement, ObserverGains, ReachingGains, Timing, UniformObserverGains,
};
use asv_fixed_time_core::reference::{Desired, PeriodicThrust, ReferenceModel, ReferenceModelSpec};
use asv_fixed_time_core::vessel::{Vessel, VesselParams};
use nalgebra::Vector3;

use crate::slave::{Phase, Slave};
use crate::variable::Type;
use crate::variables::*;

/// What the controller computes from the current inputs: τ, s, the desired
/// state used, and the measurement.
#[derive(Clone)]
struct Pending {
    tau: Vector3<f64>,
    s: Vector3<f64>,
    desired: Desired,
    y: Measurement,
}

/// What the last `doStep` sampled, the outputs with one period of delay.
#[derive(Clone)]
struct Sampled {
    s: Vector3<f64>,
    desired: Desired,
}

/// One instance's whole state (cloned for `fmi2GetFMUstate`).
#[derive(Clone)]
pub struct Instance {
    phase: Phase,
    reals: BTreeMap<u32, f64>,
    law: i32,
    observer: i32,
    timing: i32,
    own_reference: bool,
    controller: Option<AsvController>,
    reference: Option<ReferenceModel<PeriodicThrust>>,
    pending: Option<Pending>,
    /// With one period of delay: the last step's sample.
    last: Option<Sampled>,
    /// Whether an input was set since the last step (with feedthrough, an
    /// output read otherwise comes from the last point's inputs).
    inputs_fresh: bool,
    /// The current communication point.
    pub time: f64,
}

impl Default for Instance {
    fn default() -> Self {
        let mut reals = BTreeMap::new();
        let (mut law, mut observer, mut timing, mut own) = (2, 0, 1, true);
        for v in variables() {
            let start = v.start.unwrap_or(0.0);
            match (v.kind, v.vr) {
                (Type::Real, vr) => {
                    reals.insert(vr, start);
                }
                (Type::Integer, LAW) => law = start as i32,
                (Type::Integer, TIMING) => timing = start as i32,
                (Type::Integer, _) => observer = start as i32,
                (Type::Boolean, _) => own = start != 0.0,
            }
        }
        Self {
            phase: Phase::Instantiated,
            reals,
            law,
            observer,
            timing,
            own_reference: own,
            controller: None,
            reference: None,
            pending: None,
            last: None,
            inputs_fresh: true,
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

    /// The `timing` parameter as the core's [`Timing`], coded as the C
    /// ABI's `ASV_TIMING_*` and the corpus's `timing`.
    fn timing(&self) -> Result<Timing, String> {
        match self.timing {
            0 => Ok(Timing::Immediate),
            1 => Ok(Timing::OnePeriodDelay),
            other => Err(format!(
                "timing = {other}: must be 0 (direct feedthrough) or 1 (one period of delay)"
            )),
        }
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
        let c = AsvController::new(&model, &self.config()?)
            .map_err(|f| f.message)?
            .with_timing(self.timing()?);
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
                Phase::StepMode | Phase::Terminated => match self.controller.as_ref() {
                    Some(c) => (c, self.reference.as_ref()),
                    None => return Err("the controller is not initialized".into()),
                },
                Phase::Initialization => {
                    built = self.build()?;
                    (&built.0, built.1.as_ref())
                }
                Phase::Instantiated => {
                    return Err(
                        "outputs are computed from initialization mode on (fmi2EnterInitializationMode)".into(),
                    )
                }
            };
            let y = Measurement {
                eta: Vector3::from(three(&self.reals, ETA)),
                nu: Vector3::from(three(&self.reals, NU)),
            };
            let desired = self.desired(reference);
            let s = c.surface(&y, &desired);
            let tau = c
                .clone()
                .step(self.real(PERIOD), &y, &desired)
                .map_err(|e| format!("at t = {} s: {e}", self.time))?;
            self.pending = Some(Pending { tau, s, desired, y });
        }
        self.pending
            .as_ref()
            .ok_or_else(|| "no pending sample".into())
    }

    /// An output: τ, s, the desired state used (see the module's doc for
    /// when each is taken).
    fn output(&mut self, vr: u32) -> Result<f64, String> {
        let delayed = self.timing()? == Timing::OnePeriodDelay;
        let after_steps = matches!(self.phase, Phase::StepMode | Phase::Terminated);
        if !delayed && !self.inputs_fresh && after_steps {
            return Err(format!(
                "output value reference {vr} read at t = {} after fmi2DoStep and before this point's inputs were set: with timing = 0 (direct feedthrough) a master must set eta, nu, then read tau, then step (Gauss-Seidel); a Jacobi master such as libcosim reads after stepping and needs timing = 1 (one period of delay)",
                self.time
            ));
        }
        let i = (vr - TAU) as usize;
        if delayed && vr < S {
            // The τ the next period applies: computed at the last sample.
            return Ok(match &self.controller {
                Some(c) if self.phase != Phase::Initialization => c.pending_thrust()[i],
                _ => 0.0,
            });
        }
        let (s, desired) = match (&self.last, delayed) {
            (Some(last), true) => (last.s, last.desired),
            _ => {
                let p = self.pending()?;
                if vr < S {
                    return Ok(p.tau[i]);
                }
                (p.s, p.desired)
            }
        };
        Ok(match vr {
            _ if vr < ETA_D_USED => s[i - 3],
            _ if vr < NU_D_USED => desired.eta()[i - 6],
            _ if vr < NU_D_USED + 3 => desired.nu()[i - 9],
            _ => return Err(format!("no Real with value reference {vr}")),
        })
    }
}

impl Slave for Instance {
    /// Sets a Real; inputs invalidate what was computed from them.
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        if !self.reals.contains_key(&vr) {
            return Err(format!("no Real with value reference {vr}"));
        }
        if (TAU..PERIOD).contains(&vr) {
            return Err(format!("value reference {vr} is an output"));
        }
        if vr >= PERIOD {
            self.phase.parameters_settable(vr)?;
        } else if self.phase == Phase::Terminated {
            return Err("the instance is terminated".into());
        } else {
            self.inputs_fresh = true;
        }
        self.reals.insert(vr, value);
        self.pending = None;
        Ok(())
    }

    /// A Real's value; outputs are computed from the current inputs.
    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        if (TAU..PERIOD).contains(&vr) {
            self.output(vr)
        } else {
            self.reals
                .get(&vr)
                .copied()
                .ok_or_else(|| format!("no Real with value reference {vr}"))
        }
    }

    /// Sets an Integer parameter (what was computed from the old value is dropped).
    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        self.phase.parameters_settable(vr)?;
        match vr {
            LAW => self.law = value,
            OBSERVER_KIND => self.observer = value,
            TIMING => self.timing = value,
            _ => return Err(format!("no Integer with value reference {vr}")),
        }
        self.pending = None;
        Ok(())
    }

    fn integer(&self, vr: u32) -> Result<i32, String> {
        match vr {
            LAW => Ok(self.law),
            OBSERVER_KIND => Ok(self.observer),
            TIMING => Ok(self.timing),
            _ => Err(format!("no Integer with value reference {vr}")),
        }
    }

    /// Sets the Boolean parameter (what was computed from the old value is dropped).
    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        self.phase.parameters_settable(vr)?;
        if vr != OWN_REFERENCE {
            return Err(format!("no Boolean with value reference {vr}"));
        }
        self.own_reference = value;
        self.pending = None;
        Ok(())
    }

    fn boolean(&self, vr: u32) -> Result<bool, String> {
        if vr != OWN_REFERENCE {
            return Err(format!("no Boolean with value reference {vr}"));
        }
        Ok(self.own_reference)
    }

    fn phase_mut(&mut self) -> &mut Phase {
        &mut self.phase
    }

    fn time_mut(&mut self) -> &mut f64 {
        &mut self.time
    }

    /// Builds the controller and the reference model from the parameters;
    /// an error names the parameter.
    fn initialize(&mut self) -> Result<String, String> {
        self.phase.check_exit_initialization()?;
        let (controller, reference) = self.build()?;
        self.controller = Some(controller);
        self.reference = reference;
        self.pending = None;
        self.last = None;
        self.phase = Phase::StepMode;
        Ok(format!(
            "law {} (0 ISMC, 1 FTDO-ISMC, 2 FTUO-ISMC), observer {}, timing {} ({}), period {} s, max_substep {} s, own reference model {}, from t = {} s",
            self.law,
            self.observer,
            self.timing,
            if self.timing == 1 { "one period of delay" } else { "direct feedthrough" },
            self.real(PERIOD),
            self.real(MAX_SUBSTEP),
            self.own_reference,
            self.time
        ))
    }

    /// doStep(t, h): h must be one period; the law's state advances with
    /// the τ the plant receives over it, the reference model by h.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.phase.check_step(t, self.time)?;
        let period = self.real(PERIOD);
        // A master on an integer-nanosecond clock passes t_{k+1} − t_k in
        // f64, which differs from T by an ulp or so of t: late in a long
        // run (t ≈ 2^18 s at 50 Hz) that is more than 1e-9·T.
        let tolerance = 1e-9 * period + 8.0 * f64::EPSILON * (t.abs() + h.abs());
        if (h - period).abs() > tolerance {
            let whole = (h / period).round();
            let why = if whole >= 2.0 && (h - whole * period).abs() <= whole * tolerance {
                format!(
                    " ({whole} periods: the FMU would sample {whole} times while the master passes the plant one tau, so the law's state would integrate tau the plant never received; canHandleVariableCommunicationStepSize is false)"
                )
            } else {
                String::new()
            };
            return Err(format!(
                "communicationStepSize = {h}: must equal the parameter period = {period} (a sampled controller){why}"
            ));
        }
        let p = self.pending()?;
        let (y, desired, sampled) = (
            p.y,
            p.desired,
            Sampled {
                s: p.s,
                desired: p.desired,
            },
        );
        // The state advances over the h the master passed (a master on an
        // integer-nanosecond clock passes T within an ulp or so): τ, read
        // before the step with feedthrough, does not depend on it.
        let mut next = self
            .controller
            .clone()
            .ok_or("the controller is not initialized")?;
        next.step(h, &y, &desired)
            .map_err(|e| format!("at t = {t} s: {e}"))?;
        let mut reference = self.reference.clone();
        if let Some(r) = reference.as_mut() {
            r.advance(h).map_err(|e| e.to_string())?;
        }
        // Nothing is changed before everything has succeeded.
        self.controller = Some(next);
        self.reference = reference;
        self.pending = None;
        self.last = Some(sampled);
        self.inputs_fresh = false;
        self.time = t + h;
        Ok(())
    }
}
